"""The time scale of the hierarchy's Moving Pose frames, inside the training subjects.

The Moving Pose descriptor smooths over ``sigma`` frames and differences over two, in
frames, not seconds: on data recorded at another frame rate it measures motion over
another time span. This script scores the default hierarchy by leave-one-subject-out
inside the training subjects of MSR-Action3D (1, 3, 5, 7, 9) and PRECOG (persons 1-6,
its actions cut out of the recordings) with every sequence kept whole or reduced to
every ``k``-th frame, and the descriptor's smoothing (``dynamics__sigma``,
``dynamics__radius``) scaled along. The test subjects play no part.

Beside the scores it prints what the frames of the two data sets' training subjects say of
their time scale, from the raw joints (frames with every joint at zero, lost tracking,
left out): the median number of frames of an action, the median speed of a joint per frame
(``|P(t+1) - P(t)|``), and the median ratio of the second difference to the first
(``|P(t+1) + P(t-1) - 2 P(t)| / |P(t+1) - P(t)|``, over a sequence's joints and frames).
The ratio is near 0 for motion that is smooth at the frame rate and near ``sqrt(3)`` for
independent noise at every frame: actions as long in frames with a larger ratio point to
tracking noise that a longer span of the descriptor smooths away, not to another frame rate.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.time_scale                 # both data sets
    SKSOM_DATA=/path/to/data python -m benchmarks.time_scale --data precog

About a minute per data set and row on the shared 2-core machine.
"""

import argparse

import numpy as np

from sksom.pipelines import make_action_pipeline

from ._common import inner_score, markdown, subset
from .select_defaults import _load, _with_seed

# (every k-th frame, sigma, radius) of the descriptor: the default, then longer spans.
SCALES = [(1, 1.0, 2), (1, 2.0, 4), (1, 4.0, 8), (2, 1.0, 2), (2, 2.0, 4)]


def scores(name, scales=SCALES):
    """Inner accuracy of the default hierarchy at every time scale on data set ``name``."""
    data = _load(name)
    train = np.isin(data.subject, data.train_subjects)
    X, y = subset(data, train)
    groups = np.asarray(data.subject)[train]
    rows = []
    for step, sigma, radius in scales:
        params = {"dynamics__sigma": sigma, "dynamics__radius": radius}
        model = _with_seed(make_action_pipeline, {}, params, data.options)
        accuracy = inner_score(model, [x[::step] for x in X], y, groups)
        rows.append((name, step, f"{sigma:g}", radius, accuracy))
        print(f"  {name}: every {step} frame(s), sigma {sigma}, radius {radius}: {accuracy:.3f}",
              flush=True)  # fmt: skip
    return rows


def motion_statistics(name):
    """``(name, frames, speed per frame, ratio of 2nd to 1st difference)``, medians."""
    data = _load(name)
    train = np.isin(data.subject, data.train_subjects)
    lengths, speeds, ratios = [], [], []
    for sequence in subset(data, train)[0]:
        tracked = sequence[np.any(sequence != 0, axis=(1, 2))]
        if len(tracked) < 3:
            continue
        first = np.linalg.norm(np.diff(tracked, axis=0), axis=2)
        second = np.linalg.norm(tracked[2:] + tracked[:-2] - 2 * tracked[1:-1], axis=2)
        lengths.append(len(sequence))
        speeds.append(np.median(first))
        ratios.append(np.median(second) / max(np.median(first), np.finfo(float).tiny))
    return (name, f"{np.median(lengths):g}", f"{np.median(speeds) * 1000:.1f} mm",
            float(np.median(ratios)))  # fmt: skip


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", nargs="+", default=["msr_action3d", "precog"],
                        choices=("msr_action3d", "precog"))  # fmt: skip
    parser.add_argument("--motion-only", action="store_true",
                        help="only the frames' motion statistics (no fits)")  # fmt: skip
    args = parser.parse_args(argv)
    print("\nThe training subjects' raw joints (medians):\n")
    header = ("data", "frames of an action", "joint speed per frame",
              "2nd / 1st difference")  # fmt: skip
    print(markdown(header, [motion_statistics(name) for name in args.data]))
    if args.motion_only:
        return
    rows = [row for name in args.data for row in scores(name)]
    header = ("data", "every k-th frame", "sigma", "radius", "inner LOSO accuracy")
    print("\nInner CV (leave one training subject out), the default hierarchy:\n")
    print(markdown(header, rows))


if __name__ == "__main__":
    main()
