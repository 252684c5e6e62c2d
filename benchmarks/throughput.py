"""Where the default hierarchy's time and memory go: fit, map training, predict, preprocessing.

At ``--sizes`` generated frames and, with ``$SKSOM_DATA``, on MSR-Action3D's
22,365 real frames (all 566 sequences), each row in a process of its own:
the fit, the part of it that is the first map's training
(``SOMTransformer._fit``), predict (on the training sequences), the
preprocessing's ``transform`` alone (a plain ``Pipeline``'s: every step
validates its input and returns a list of sequences) and the preprocessing as
predict runs it (chunks, validated once: the steps' ``_transform`` and the
first step's validation, timed inside a second predict), as throughput; the
fit's peak RSS above the RSS just before it (data loaded, numba compiled)
beside the raw input. ``--peer DIR`` runs every row also with the sksom
package found in ``DIR``, in the same run, for ratios::

    git archive COMMIT sksom | tar -x -C /tmp/before   # the package to compare with
    python -m benchmarks.throughput --sizes 100000 --option default "former default" --peer /tmp/before
"""

import argparse
import os
import time

from sksom.maps import SOMTransformer

from ._common import in_fresh_process, rss_mb
from ._scale import add_arguments, generated, make_model, timed_fit_predict, unseen_subjects


def _timed(cls, method):
    """Wrap ``cls.method`` to add its time to the returned one-item list."""
    spent, inner = [0.0], getattr(cls, method)

    def timed(*args, **kwargs):
        start = time.perf_counter()
        try:
            return inner(*args, **kwargs)
        finally:
            spent[0] += time.perf_counter() - start

    setattr(cls, method, timed)
    return spent


def _data(cache, n_frames):
    if n_frames == 0:  # MSR-Action3D, all 566 sequences
        from sksom.datasets import load_msr_action3d

        data = load_msr_action3d()
        return data.sequences, data.target
    return generated(cache, n_frames)


def run_throughput(cache, n_frames, option, variant):
    """One fit and predict in this process: its measurements."""
    sequences, target = _data(cache, n_frames)
    warm_up = unseen_subjects()
    make_model(option, variant).fit(warm_up[0][:40], warm_up[1][:40])  # numba compiles here
    rss_before = rss_mb()
    model = make_model(option, variant)
    map_training_s = _timed(SOMTransformer, "_fit")
    fit_s, rss_fit, predict_s = timed_fit_predict(model, sequences, target)
    preprocessing = model[: [name for name, _ in model.steps].index("first")]
    start = time.perf_counter()
    preprocessing.transform(sequences)
    preprocess_s = time.perf_counter() - start
    in_predict = [_timed(type(preprocessing.steps[0][1]), "_validate_sequences")]
    in_predict += [_timed(cls, "_transform") for cls in {type(s) for _, s in preprocessing.steps}]
    model.predict(sequences)
    preprocess_in_predict_s = sum(spent[0] for spent in in_predict)
    frames = sum(len(s) for s in sequences)
    return {
        "frames": frames, "fit_s": fit_s, "map_training_s": map_training_s[0],
        "predict_s": predict_s, "preprocess_s": preprocess_s, "rss_before": rss_before,
        "preprocess_in_predict_s": preprocess_in_predict_s,
        "rss_fit": rss_fit, "input_mb": frames * 60 * 8 / 2**20,
        "accuracy": model.score(sequences, target),
    }  # fmt: skip


def throughput_table(cache, sizes, options, peer, variant):
    print(
        f"Where the time and memory of variant={variant!r} go, on 2 shared cores (fresh process "
        "per row; predict on the training sequences)\n"
    )
    print(
        "| data | frames | code | option | fit s | first map's training s | rest of the fit s "
        "| fit frames/s | predict frames/s | preprocessing frames/s "
        "| preprocessing in predict frames/s | input MB "
        "| fit peak − before MB | ÷ input | training accuracy |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    codes = {"this tree": None}
    if peer:
        codes["peer"] = os.path.abspath(peer)
    datasets = [(n, "generated") for n in sizes]
    if os.environ.get("SKSOM_DATA"):
        datasets.append((0, "MSR-Action3D"))
    for n_frames, name in datasets:
        if n_frames:
            generated(cache, n_frames)  # here: the measured processes only read the data
        for option in options:
            for code, path in codes.items():
                r = in_fresh_process(run_throughput, cache, n_frames, option, variant,
                                     sksom_from=path)  # fmt: skip
                growth = r["rss_fit"] - r["rss_before"]
                print(
                    f"| {name} | {r['frames']:,} | {code} | {option} | {r['fit_s']:.1f} "
                    f"| {r['map_training_s']:.1f} | {r['fit_s'] - r['map_training_s']:.1f} "
                    f"| {r['frames'] / r['fit_s']:,.0f} | {r['frames'] / r['predict_s']:,.0f} "
                    f"| {r['frames'] / r['preprocess_s']:,.0f} "
                    f"| {r['frames'] / r['preprocess_in_predict_s']:,.0f} | {r['input_mb']:.0f} "
                    f"| {growth:.0f} | {growth / r['input_mb']:.1f} | {r['accuracy']:.3f} |",
                    flush=True,
                )
    print(f"\nload average (1 min) at the end: {os.getloadavg()[0]:.1f}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100_000])
    parser.add_argument("--peer", help="also run every row with the sksom package in this folder")
    add_arguments(parser)
    args = parser.parse_args(argv)
    throughput_table(args.cache, args.sizes, args.option or ["default"], args.peer, args.variant)


if __name__ == "__main__":
    main()
