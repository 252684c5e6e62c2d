"""Scale of the pyramid hierarchy: speed, peak memory and accuracy from 10^4 frames up.

Three tables, every number from this script:

1. ``--sizes`` (default 10^4, 10^5, 378k frames): the full pyramid hierarchy
   (``make_action_pipeline(variant="pyramid", random_state=0)``, the default
   until #13 made ``"likelihood"`` the default) and its speed options, fitted
   on generated skeletons (``make_skeleton_actions``, 10 subjects, cached on
   disk) — each row in a fresh process, so that its peak RSS is its own. Fit
   and predict throughput (predict on the training sequences), peak RSS
   during the fit beside the raw input's size (float64 coordinates), the
   first map's quantization error and the accuracy on 4 other generated
   subjects. A log-log figure of time and peak memory against frames goes to
   ``--output``.
2. ``--options``: the speed options on MSR-Action3D (``$SKSOM_DATA``):
   leave-one-subject-out inside the training subjects 1, 3, 5, 7, 9 (what a
   default is chosen on) and the cross-subject test score (a check), fit
   time as a ratio to the float64 default in the same run.
3. ``--dtypes``: float32 against float64 for the online SOM, the batch SOM
   and the growing grid on 10^4 generated frames (three seeds; quantization
   and topographic error on the training frames, and how many frames keep
   their winner).
4. ``--cluster FRAMES``: the map-level fit of 10^7 generated frames on a
   2-worker ``LocalCluster`` (``fit_distributed``), the data written to one
   file per partition and read by the workers.

Fit times exclude numba's compilation (a warm-up fit on a few sequences
first). The machine's 2 cores are usually shared: compare rows of one run.

    python benchmarks/scale.py                         # table 1, figure in ./sksom-output/scale
    python benchmarks/scale.py --sizes 10000 --output /tmp/scale
    python benchmarks/scale.py --options               # table 2 (needs SKSOM_DATA)
    python benchmarks/scale.py --dtypes                # table 3
    python benchmarks/scale.py --cluster 10000000      # table 4

Generated data are cached under ``$TMPDIR/sksom_scale`` (``--cache``); the
package writes nothing into its own folders.
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
from sklearn.base import clone
from sklearn.decomposition import PCA
from sklearn.model_selection import LeaveOneGroupOut

from sksom.datasets import make_skeleton_actions
from sksom.maps import GrowingGridTransformer, SOMTransformer
from sksom.pipelines import make_action_pipeline
from sksom.preprocessing import FrameWise

# Speed options of the pyramid hierarchy: set_params of the map, or a projection
# of the frames before it (n principal components, fitted on the training frames).
OPTIONS = {
    "float64": {"first__dtype": "float64"},
    "float32 (default)": {"first__dtype": "float32"},
    "float32, stride 2": {"first__dtype": "float32", "first__frame_stride": 2},
    "float32, stride 4": {"first__dtype": "float32", "first__frame_stride": 4},
    "float32, 5 epochs": {"first__dtype": "float32", "first__n_epochs": 5},
    "float32, 40 components": {"first__dtype": "float32", "project": 40},
}
N_SUBJECTS = 10
FRAMES_PER_REPETITION = 8000  # about, for 10 subjects x 20 actions


def make_model(option):
    """The pyramid hierarchy with one speed option."""
    params = dict(OPTIONS[option])
    components = params.pop("project", None)
    model = make_action_pipeline(variant="pyramid", random_state=0).set_params(**params)
    if components is not None:
        position = [name for name, _ in model.steps].index("first")
        projection = FrameWise(PCA(components, svd_solver="covariance_eigh", random_state=0))
        model.steps.insert(position, ("project", projection))
    return model


def _peak_rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


# -- generated data, cached ----------------------------------------------------------


def _generated(cache, n_frames):
    """About ``n_frames`` generated frames of 10 subjects (a list of views of one array)."""
    path = os.path.join(cache, f"skeletons_{n_frames}.npz")
    if not os.path.exists(path):
        os.makedirs(cache, exist_ok=True)
        n_repetitions = max(1, round(n_frames / FRAMES_PER_REPETITION))
        data = make_skeleton_actions(
            n_subjects=N_SUBJECTS, n_repetitions=n_repetitions, random_state=0
        )
        np.savez(
            path,
            frames=np.concatenate(data.sequences),
            lengths=[len(s) for s in data.sequences],
            target=data.target,
        )
    stored = np.load(path)
    sequences = np.split(stored["frames"], np.cumsum(stored["lengths"])[:-1])
    return sequences, stored["target"]


def _test_subjects():
    """Four generated subjects no model is fitted on (another seed: other bodies)."""
    data = make_skeleton_actions(n_subjects=4, n_repetitions=2, random_state=1)
    return data.sequences, data.target


# -- table 1: sizes -----------------------------------------------------------------


def _run_size(cache, n_frames, option):
    """One fit at one size in this process; prints its measurements as JSON."""
    sequences, target = _generated(cache, n_frames)
    test_sequences, test_target = _test_subjects()
    make_model(option).fit(test_sequences[:40], test_target[:40])  # numba compiles here
    rss_before = _peak_rss_mb()
    model = make_model(option)
    start = time.perf_counter()
    model.fit(sequences, target)
    fit_s = time.perf_counter() - start
    rss_fit = _peak_rss_mb()
    start = time.perf_counter()
    model.predict(sequences)
    predict_s = time.perf_counter() - start
    frames = sum(len(s) for s in sequences)
    before_map = model[: [name for name, _ in model.steps].index("first")]
    qe = model.named_steps["first"].quantization_error(before_map.transform(test_sequences))
    print(
        json.dumps(
            {
                "frames": frames,
                "sequences": len(sequences),
                "option": option,
                "fit_s": fit_s,
                "predict_s": predict_s,
                "rss_before": rss_before,
                "rss_fit": rss_fit,
                "input_mb": frames * 60 * 8 / 2**20,
                "qe": qe,
                "accuracy": model.score(test_sequences, test_target),
            }
        )  # fmt: skip
    )


def _sizes_table(cache, sizes, options, output):
    print(
        "Pyramid hierarchy on generated skeletons (10 subjects); accuracy on 4 other subjects; "
        "peak RSS of the fit (fresh process per row, interpreter included)\n"
    )
    print(
        "| frames | sequences | option | fit s | fit frames/s | predict frames/s "
        "| input MB | RSS before fit MB | peak RSS MB | peak / input | QE | accuracy |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    for n_frames in sizes:
        # Generated (and cached) here, so that the measured processes only read the data.
        _generated(cache, n_frames)
        for option in options:
            out = subprocess.run(
                [sys.executable, __file__, "--cache", cache, "--one", str(n_frames), option],
                capture_output=True, text=True, check=True,
            ).stdout  # fmt: skip
            r = json.loads(out.strip().splitlines()[-1])
            rows.append(r)
            print(
                f"| {r['frames']:,} | {r['sequences']:,} | {option} | {r['fit_s']:.1f} "
                f"| {r['frames'] / r['fit_s']:,.0f} | {r['frames'] / r['predict_s']:,.0f} "
                f"| {r['input_mb']:.0f} | {r['rss_before']:.0f} | {r['rss_fit']:.0f} "
                f"| {r['rss_fit'] / r['input_mb']:.1f} "
                f"| {r['qe']:.4f} | {r['accuracy']:.3f} |",
                flush=True,
            )
    _figure(rows, output)


def _figure(rows, output):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(output, exist_ok=True)
    fig, (ax_time, ax_memory) = plt.subplots(1, 2, figsize=(10, 4))
    for option in dict.fromkeys(r["option"] for r in rows):
        mine = [r for r in rows if r["option"] == option]
        frames = [r["frames"] for r in mine]
        ax_time.plot(frames, [r["fit_s"] for r in mine], "o-", label=f"fit, {option}")
        ax_time.plot(frames, [r["predict_s"] for r in mine], "x--", label=f"predict, {option}")
        ax_memory.plot(frames, [r["rss_fit"] for r in mine], "o-", label=option)
    frames = sorted({r["frames"] for r in rows})
    input_mb = [n * 60 * 8 / 2**20 for n in frames]
    ax_memory.plot(frames, input_mb, "k:", label="input (float64 coordinates)")
    for ax, label in ((ax_time, "seconds"), (ax_memory, "peak RSS of the fit, MB")):
        ax.set(xscale="log", yscale="log", xlabel="frames", ylabel=label)
        ax.legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(output, "scale.png")
    fig.savefig(path, dpi=120)
    print(f"\nFigure: {path}")


# -- table 2: options on MSR-Action3D ---------------------------------------------------


def _options_table(options):
    from sksom.datasets import load_msr_action3d
    from sksom.model_selection import CrossSubjectSplit

    data = load_msr_action3d()
    X, y, groups = data.sequences, data.target, data.subject
    train, test = next(CrossSubjectSplit().split(X, y, groups))
    pick = lambda index: [X[i] for i in index]  # noqa: E731
    make_model("float32 (default)").fit(pick(train[:30]), y[train[:30]])  # numba compiles here
    print("MSR-Action3D: speed options of the pyramid hierarchy (one run, side by side)\n")
    print(
        "| option | inner LOSO accuracy (training subjects) | cross-subject test | fit s | fit time / float64 |"
    )
    print("|---|---|---|---|---|")
    reference = None
    for option in options:
        inner = []
        for fold_train, fold_test in LeaveOneGroupOut().split(train, groups=groups[train]):
            model = make_model(option).fit(pick(train[fold_train]), y[train[fold_train]])
            inner.append(model.score(pick(train[fold_test]), y[train[fold_test]]))
        start = time.perf_counter()
        model = make_model(option).fit(pick(train), y[train])
        fit_s = time.perf_counter() - start
        reference = fit_s if reference is None else reference
        print(
            f"| {option} | {np.mean(inner):.3f} | {model.score(pick(test), y[test]):.3f} "
            f"| {fit_s:.1f} | {fit_s / reference:.2f} |",
            flush=True,
        )


# -- table 3: float32 against float64, map by map ----------------------------------------


def _flat_frames(n_frames):
    """About ``n_frames`` generated frames flattened to (T, 60), sequences shuffled."""
    n_repetitions = int(np.ceil(n_frames / 40 / 200))
    data = make_skeleton_actions(n_subjects=10, n_repetitions=n_repetitions, random_state=0)
    lengths = np.array([len(s) for s in data.sequences])
    order = np.random.default_rng(0).permutation(len(lengths))
    order = order[: np.searchsorted(np.cumsum(lengths[order]), n_frames) + 1]
    return [data.sequences[i].reshape(lengths[i], -1) for i in order]


def _dtype_table():
    sequences = _flat_frames(10000)
    maps = {
        "online SOM 10x10": SOMTransformer(10, 10, n_epochs=5),
        "batch SOM 20x20 pca": SOMTransformer(20, 20, algorithm="batch", init="pca"),
        "growing grid <=100": GrowingGridTransformer(max_units=100),
    }
    print("float32 vs float64 on the 10^4-frame set (training frames), seeds 0-2\n")
    print("| map | seed | QE float64 | QE float32 | TE float64 | TE float32 | same winners |")
    print("|---|---|---|---|---|---|---|")
    for name, som in maps.items():
        for seed in range(3):
            fitted = [
                clone(som).set_params(dtype=dtype, random_state=seed).fit(sequences)
                for dtype in ("float64", "float32")
            ]
            winners = [np.concatenate(m.predict(sequences)) for m in fitted]
            qe = [m.quantization_error(sequences) for m in fitted]
            te = [m.topographic_error(sequences) for m in fitted]
            print(
                f"| {name} | {seed} | {qe[0]:.4f} | {qe[1]:.4f} | {te[0]:.4f} | {te[1]:.4f} "
                f"| {np.mean(winners[0] == winners[1]):.1%} |",
                flush=True,
            )


# -- table 4: 10^7 frames on a LocalCluster -----------------------------------------------


def _cluster_run(cache, n_frames, n_files):
    """fit_distributed of the first map on n_frames generated, preprocessed frames."""
    from distributed import Client, LocalCluster

    from sksom.maps import fit_distributed

    os.makedirs(cache, exist_ok=True)
    paths = [os.path.join(cache, f"cluster_{n_frames}_{i}.npy") for i in range(n_files)]
    preprocess = make_model("float32 (default)")[:4]  # clean, links, dynamics, flatten
    preprocess.fit(*_test_subjects())
    for index, path in enumerate(paths):
        if not os.path.exists(path):
            data = make_skeleton_actions(
                n_subjects=N_SUBJECTS, random_state=100 + index,
                n_repetitions=max(1, round(n_frames / n_files / FRAMES_PER_REPETITION)),
            )  # fmt: skip
            frames = np.concatenate(preprocess.transform(data.sequences)).astype(np.float32)
            np.save(path, frames)
    som = SOMTransformer(30, 30, algorithm="batch", init="pca", dtype="float32", random_state=0)
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, memory_limit="3GiB",
                     dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):  # fmt: skip
        start = time.perf_counter()
        parts = client.map(_memory_mapped, paths, pure=False)
        fit_distributed(som, parts, client=client)
        fit_s = time.perf_counter() - start
        workers = client.run(_peak_rss_mb)
    total = sum(np.load(p, mmap_mode="r").shape[0] for p in paths)
    print(f"| {total:,} | {n_files} | {fit_s:.0f} | {total * 10 / fit_s:,.0f} "
          f"| {max(workers.values()):.0f} | {_peak_rss_mb():.0f} |")  # fmt: skip


def _memory_mapped(path):
    # A table of frames, read lazily from disk by the worker that trains on it.
    return np.load(path, mmap_mode="r")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 378_000])
    parser.add_argument(
        "--option",
        nargs="+",
        choices=list(OPTIONS),
        default=["float64", "float32 (default)", "float32, 40 components"],
    )
    parser.add_argument("--options", action="store_true", help="table 2 (MSR-Action3D)")
    parser.add_argument("--dtypes", action="store_true", help="table 3 (float32, map by map)")
    parser.add_argument("--cluster", type=int, metavar="FRAMES", help="table 4")
    parser.add_argument("--files", type=int, default=20, help="partitions of table 4")
    parser.add_argument("--output", default=os.path.join("sksom-output", "scale"))
    parser.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "sksom_scale"))
    parser.add_argument("--one", nargs=2, metavar=("FRAMES", "OPTION"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        _run_size(args.cache, int(args.one[0]), args.one[1])
    elif args.options:
        _options_table(list(OPTIONS))
    elif args.dtypes:
        _dtype_table()
    elif args.cluster:
        print("| frames | files | fit s | frame-epochs/s | peak RSS worker MB | client MB |")
        print("|---|---|---|---|---|---|")
        _cluster_run(args.cache, args.cluster, args.files)
    else:
        _sizes_table(args.cache, args.sizes, args.option, args.output)


if __name__ == "__main__":
    main()
