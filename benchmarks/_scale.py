"""What the scale benchmarks share: the speed options, the generated data, the rows' figure.

``scale``, ``scale_cluster``, ``speed_options`` and ``throughput`` measure the
default hierarchy (``make_action_pipeline(random_state=0)``, ``--variant``
for another) with one speed option of :data:`OPTIONS` at a time.
"""

import json
import os
import tempfile
import time

from sksom.datasets import load_sequences, make_skeleton_actions, save_sequences
from sksom.pipelines import make_action_pipeline

from ._common import peak_rss_mb, reset_peak_rss

# Speed options of the hierarchy: set_params of the map, or the factory's projection of
# the frames before it (n_components principal components, fitted on the training frames).
OPTIONS = {
    "default": {},
    # The likelihood default before its speed options: float64, every frame, all features.
    "former default": {"first__dtype": "float64", "first__frame_stride": 1, "n_components": "all"},
    "float64": {"first__dtype": "float64"},
    "float32": {"first__dtype": "float32"},
    "stride 2": {"first__frame_stride": 2},
    "stride 3": {"first__frame_stride": 3},
    "stride 4": {"first__frame_stride": 4},
    "5 epochs": {"first__n_epochs": 5},
    "20 components": {"n_components": 20},
    "40 components": {"n_components": 40},
    "60 components": {"n_components": 60},
    "float32, stride 2": {"first__dtype": "float32", "first__frame_stride": 2},
    "float32, stride 4": {"first__dtype": "float32", "first__frame_stride": 4},
    "float32, 5 epochs": {"first__dtype": "float32", "first__n_epochs": 5},
    "float32, 20 components": {"first__dtype": "float32", "n_components": 20},
    "float32, 40 components": {"first__dtype": "float32", "n_components": 40},
    "float32, stride 2, 20 components": {
        "first__dtype": "float32", "first__frame_stride": 2, "n_components": 20,
    },
    "float32, stride 2, 40 components": {
        "first__dtype": "float32", "first__frame_stride": 2, "n_components": 40,
    },
    "float32, stride 4, 20 components": {
        "first__dtype": "float32", "first__frame_stride": 4, "n_components": 20,
    },
}  # fmt: skip
N_SUBJECTS = 10
FRAMES_PER_REPETITION = 8000  # about, for 10 subjects x 20 actions
DEFAULT_CACHE = os.path.join(tempfile.gettempdir(), "sksom_scale")
DEFAULT_OUTPUT = os.path.join("sksom-output", "scale")


def make_model(option, variant="likelihood", base=None):
    """The hierarchy of ``variant`` with one speed option.

    ``base``: options set first, which the option's override; ``n_components`` goes to
    the factory, the others to ``set_params``.
    """
    params = {**(base or {}), **OPTIONS[option]}
    factory = {"n_components": params.pop("n_components")} if "n_components" in params else {}
    model = make_action_pipeline(variant=variant, random_state=0, **factory)
    return model.set_params(**params)


def add_arguments(parser, cache=True, output=False):
    """The options every scale script takes; ``--output`` where it draws the figure."""
    parser.add_argument("--option", nargs="+", choices=list(OPTIONS), default=None,
                        help="speed options of the table")  # fmt: skip
    parser.add_argument("--variant", default="likelihood", help="of make_action_pipeline")
    if cache:
        parser.add_argument("--cache", default=DEFAULT_CACHE, help="generated data, scores")
    if output:
        parser.add_argument("--output", default=DEFAULT_OUTPUT, help="rows.jsonl and the figure")


def report_row(output, variant, row, second, predict_frames, memory_cells):
    """Save ``row`` to ``output``/rows.jsonl and print it as a row of the scale tables.

    The tables of ``scale`` and ``scale_cluster`` differ in their second column (sequences,
    parts), in the frames predict ran on and in their peak-memory columns.
    """
    save_row(output, row, variant)
    cells = (
        f"{row['frames']:,}", second, row["option"], f"{row['fit_s']:.1f}",
        f"{row['frames'] / row['fit_s']:,.0f}", f"{predict_frames / row['predict_s']:,.0f}",
        f"{row['input_mb']:.0f}", *memory_cells, f"{row['qe']:.4f}", f"{row['accuracy']:.3f}",
    )  # fmt: skip
    # At once: a long run shows its rows as they come.
    print("| " + " | ".join(cells) + " |", flush=True)


# -- generated data ------------------------------------------------------------------


def generated(cache, n_frames):
    """About ``n_frames`` generated frames of 10 subjects (a list of views of one array)."""
    path = os.path.join(cache, f"skeletons_{n_frames}.npz")
    if not os.path.exists(path):
        os.makedirs(cache, exist_ok=True)
        data = make_skeleton_actions(
            n_subjects=N_SUBJECTS, n_repetitions=repetitions(n_frames), random_state=0
        )
        save_sequences(path, data.sequences, data.target, dtype="float64")
    stored = load_sequences(path)
    return stored.sequences, stored.target


def repetitions(n_frames):
    return max(1, round(n_frames / FRAMES_PER_REPETITION))


def unseen_subjects():
    """Four generated subjects no model is fitted on (another seed: other bodies)."""
    data = make_skeleton_actions(n_subjects=4, n_repetitions=2, random_state=1)
    return data.sequences, data.target


def quality(model, test_sequences, test_target):
    """The first map's quantization error and the accuracy on the test subjects."""
    before_map = model[: [name for name, _ in model.steps].index("first")]
    qe = model.named_steps["first"].quantization_error(before_map.transform(test_sequences))
    return {"qe": qe, "accuracy": model.score(test_sequences, test_target)}


def timed_fit_predict(model, sequences, target):
    """Fit, then predict the same sequences: both wall times and the peak RSS after the fit."""
    reset_peak_rss()
    start = time.perf_counter()
    model.fit(sequences, target)
    fit_s = time.perf_counter() - start
    rss_fit = peak_rss_mb()
    start = time.perf_counter()
    model.predict(sequences)
    return fit_s, rss_fit, time.perf_counter() - start


# -- the figure, from all rows measured into --output -----------------------------------


def save_row(output, row, variant):
    os.makedirs(output, exist_ok=True)
    with open(os.path.join(output, "rows.jsonl"), "a") as rows:
        rows.write(json.dumps({**row, "variant": variant}) + "\n")


def figure(output):
    """Log-log time and peak memory against frames of every row in ``output``/rows.jsonl."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(os.path.join(output, "rows.jsonl")) as lines:
        rows = [json.loads(line) for line in lines]
    fig, (ax_time, ax_memory) = plt.subplots(1, 2, figsize=(10, 4))
    for where, option in dict.fromkeys((r["where"], r["option"]) for r in rows):
        mine = sorted((r for r in rows if (r["where"], r["option"]) == (where, option)),
                      key=lambda r: r["frames"])  # fmt: skip
        frames = [r["frames"] for r in mine]
        label = f"{where}, {option}"
        ax_time.plot(frames, [r["fit_s"] for r in mine], "o-", label=f"fit, {label}")
        # Cluster runs predict on their first parts: the time for all frames at that rate.
        predict_s = [
            r["predict_s"] * r["frames"] / r.get("predict_frames", r["frames"]) for r in mine
        ]
        ax_time.plot(frames, predict_s, "x--", label=f"predict, {label}")
        memory = "per worker" if where == "cluster" else "process"
        ax_memory.plot(frames, [r["rss_fit"] for r in mine], "o-", label=f"{label} ({memory})")
    frames = sorted({r["frames"] for r in rows})
    ax_memory.plot(frames, [n * 60 * 8 / 2**20 for n in frames], "k:",
                   label="input (float64 coordinates)")  # fmt: skip
    for ax, label in ((ax_time, "seconds"), (ax_memory, "peak RSS of the fit, MB")):
        ax.set(xscale="log", yscale="log", xlabel="frames", ylabel=label)
        ax.legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(output, "scale.png")
    fig.savefig(path, dpi=120)
    print(f"\nFigure: {path}")
