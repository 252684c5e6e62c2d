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

``--product`` asks whether two spans together suit every data set: the default hierarchy
with the descriptor's ``sigma`` 1 and 4 (the window ``radius`` two sigma), and the two
fitted side by side with their class scores summed (a product of the two maps' frame
likelihoods), fold by fold on MSR-Action3D, PRECOG and generic8 (MSR-Action3D's 8 arm
points as tracked points), each against the default with its paired differences' standard
error.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.time_scale                 # both data sets
    SKSOM_DATA=/path/to/data python -m benchmarks.time_scale --data precog
    SKSOM_DATA=/path/to/data python -m benchmarks.time_scale --product \
        --data msr_action3d precog generic8

About a minute per data set and row on the shared 2-core machine.
"""

import argparse

import numpy as np
from sklearn.model_selection import GroupKFold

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


# The two spans of --product: the default's and PRECOG's best above.
PRODUCT_SIGMAS = (1.0, 4.0)


def product_rows(name, sigmas=PRODUCT_SIGMAS):
    """Fold by fold on ``name``'s training subjects: every span alone and their product.

    Rows ``(name, model, mean accuracy, folds, mean ± SE of the paired differences from
    the first span alone)``.
    """
    data = _load(name)
    train = np.isin(data.subject, data.train_subjects)
    X, y = subset(data, train)
    groups = np.asarray(data.subject)[train]
    names = [f"sigma {sigma:g}" for sigma in sigmas] + [" x ".join(f"sigma {s:g}" for s in sigmas)]
    folds = {model: [] for model in names}
    for fit_idx, val_idx in GroupKFold(n_splits=len(np.unique(groups))).split(X, y, groups):
        summed = 0.0
        for model, sigma in zip(names, sigmas):
            fitted = _with_seed(make_action_pipeline, {}, {"dynamics__sigma": sigma},
                                data.options).fit([X[i] for i in fit_idx], y[fit_idx])  # fmt: skip
            scores = fitted.decision_function([X[i] for i in val_idx])
            folds[model].append(np.mean(fitted.classes_[scores.argmax(1)] == y[val_idx]))
            summed = summed + scores
        folds[names[-1]].append(np.mean(fitted.classes_[summed.argmax(1)] == y[val_idx]))
        print(f"  {name}: fold {len(folds[names[0]])} " + " / ".join(
            f"{folds[m][-1]:.3f}" for m in names), flush=True)  # fmt: skip
    base = np.array(folds[names[0]])
    rows = []
    for model, values in folds.items():
        gains = np.array(values) - base
        error = gains.std(ddof=1) / np.sqrt(len(gains))
        rows.append((name, model, float(np.mean(values)), " ".join(f"{v:.3f}" for v in values),
                     f"{gains.mean():+.3f} ± {error:.3f}"))  # fmt: skip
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
                        choices=("msr_action3d", "precog", "generic8"))  # fmt: skip
    parser.add_argument("--product", action="store_true",
                        help="two spans alone and their product, fold by fold")  # fmt: skip
    parser.add_argument("--motion-only", action="store_true",
                        help="only the frames' motion statistics (no fits)")  # fmt: skip
    args = parser.parse_args(argv)
    if args.product:
        rows = [row for name in args.data for row in product_rows(name)]
        header = ("data", "model", "inner LOSO accuracy", "folds", "less sigma 1 (± 1 SE)")
        print("\nInner CV (leave one training subject out), the default hierarchy:\n")
        print(markdown(header, rows))
        return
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
