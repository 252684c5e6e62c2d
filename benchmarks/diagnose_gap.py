"""Where the default hierarchy loses to Moving Pose, inside the training subjects only.

Leave-one-subject-out inside the training subjects of a data set (PRECOG persons 1-6 by
default; never its test persons), every fold fits the default hierarchy and Moving Pose
and, to tell the stages apart, three frame-vote kNNs (Moving Pose's classifier,
``FrameVoteClassifier(5)``) that see what the hierarchy sees:

- ``knn features``: the hierarchy's own frames (its Moving Pose descriptor projected on
  40 principal components, the first map's input), with Moving Pose's temporal location;
- ``knn features, no time``: the same without it (the hierarchy ignores when a frame
  happens);
- ``knn winners, no time``: every frame, training and held-out, replaced by its winning
  unit's prototype — the frames as the map quantises them.

If the kNN on the features separates what the hierarchy confuses, the features are not
the limit; if the kNN on the winners loses it too, the first map's resolution is; if only
the hierarchy loses it, its labelling layer (the class distributions over the units) is.

Then the first map's resolution, fitted on all training subjects: training frames per
unit, the share of units that any training frame wins, how many units a frame's soft
assignment spreads over (``exp`` of its entropy), and for the pairs the hierarchy
confuses most how much their class distributions over the units overlap
(``sum_u min(p(u|a), p(u|b))``) and the share of a class's winning units that the other
class's frames also win.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.diagnose_gap                  # PRECOG
    SKSOM_DATA=/path/to/data python -m benchmarks.diagnose_gap --data msr_action3d
    SKSOM_DATA=/path/to/data python -m benchmarks.diagnose_gap \
        --option activation_contrast=4.0 label__fit_prior=False      # the default before

PRECOG takes about two minutes on the shared 2-core machine; MSR-Action3D about ten.
"""

import argparse
import ast

import numpy as np
from sklearn.model_selection import GroupKFold

from sksom.neighbors import FrameVoteClassifier
from sksom.pipelines import make_action_pipeline, make_moving_pose_baseline

from ._common import markdown, subset
from .select_defaults import _load, _with_seed

MODELS = ("hierarchy", "moving pose", "knn features", "knn features, no time",
          "knn winners, no time")  # fmt: skip
# The pairs of the table: the hierarchy's most frequent confusions.
N_PAIRS = 8


def _hierarchy(data, options):
    """The default hierarchy with ``options`` (factory options, or step parameters with __)."""
    return _with_seed(make_action_pipeline, {}, options, data.options)


def _fold_predictions(data, X_fit, y_fit, X_val, options):
    """Every model's predictions of ``X_val`` after fitting on ``X_fit``."""
    hierarchy = _hierarchy(data, options).fit(X_fit, y_fit)
    moving_pose = make_moving_pose_baseline(**data.options).fit(X_fit, y_fit)
    features = hierarchy[:-2]  # every step before the first map
    first = hierarchy.named_steps["first"]
    F_fit, F_val = features.transform(X_fit), features.transform(X_val)
    W_fit = [first.weights_[w] for w in first.predict(F_fit)]
    W_val = [first.weights_[w] for w in first.predict(F_val)]

    def knn(time_weight, train, test):
        return FrameVoteClassifier(5, time_weight=time_weight).fit(train, y_fit).predict(test)

    return {
        "hierarchy": hierarchy.predict(X_val),
        "moving pose": moving_pose.predict(X_val),
        "knn features": knn(1.0, F_fit, F_val),
        "knn features, no time": knn(0.0, F_fit, F_val),
        "knn winners, no time": knn(0.0, W_fit, W_val),
    }


def loso_predictions(data, options):
    """``(y, groups, {model: predictions})`` leaving one training subject out at a time."""
    train = np.isin(data.subject, data.train_subjects)
    X, y = subset(data, train)
    groups = np.asarray(data.subject)[train]
    predictions = {name: np.empty_like(y) for name in MODELS}
    for fit_idx, val_idx in GroupKFold(n_splits=len(np.unique(groups))).split(X, y, groups):
        fold = _fold_predictions(
            data, [X[i] for i in fit_idx], y[fit_idx], [X[i] for i in val_idx], options
        )
        for name, predicted in fold.items():
            predictions[name][val_idx] = predicted
        print(f"  held out subject {groups[val_idx[0]]}: " + ", ".join(
            f"{name} {np.mean(p == y[val_idx]):.3f}" for name, p in fold.items()), flush=True)  # fmt: skip
    return y, groups, predictions


def accuracy_rows(y, groups, predictions):
    """Mean ± sd over the held-out subjects of every model's accuracy."""
    rows = []
    for name, predicted in predictions.items():
        per_subject = [np.mean(predicted[groups == g] == y[groups == g]) for g in np.unique(groups)]
        rows.append((name, float(np.mean(per_subject)), f"± {np.std(per_subject):.3f}"))
    return rows


def confused_pairs(y, predictions, n_pairs=N_PAIRS):
    """The hierarchy's most frequent (true, predicted) confusions, with every model's count."""
    hierarchy = predictions["hierarchy"]
    wrong = hierarchy != y
    pairs, counts = np.unique(np.column_stack([y[wrong], hierarchy[wrong]]), axis=0,
                              return_counts=True)  # fmt: skip
    order = np.argsort(-counts, kind="stable")[:n_pairs]
    return [tuple(pairs[i]) for i in order]


def map_statistics(data, pairs, options):
    """The first map's resolution on all training subjects, and the pairs' overlap."""
    train = np.isin(data.subject, data.train_subjects)
    X, y = subset(data, train)
    hierarchy = _hierarchy(data, options).fit(X, y)
    first, label = hierarchy.named_steps["first"], hierarchy.named_steps["label"]
    frames = hierarchy[:-2].transform(X)
    winners = first.predict(frames)
    all_winners = np.concatenate(winners)
    n_frames = len(all_winners)
    trained_on = sum(len(range(0, len(f), first.frame_stride)) for f in frames)
    activity = first.transform(frames[:: max(1, len(frames) // 40)])  # a sample of sequences
    q = np.concatenate(activity).astype(np.float64)
    q /= q.sum(axis=1, keepdims=True)
    spread = np.exp(-np.sum(q * np.log(np.maximum(q, 1e-300)), axis=1))
    summary = [
        ("training frames", n_frames),
        ("frames the map trains on (frame_stride)", trained_on),
        ("units", first.n_units_),
        ("training frames per unit", f"{n_frames / first.n_units_:.2f}"),
        ("share of units some training frame wins", f"{np.unique(all_winners).size / first.n_units_:.3f}"),
        ("units a frame's soft assignment spreads over (median exp entropy)", f"{np.median(spread):.1f}"),
    ]  # fmt: skip
    classes = list(label.classes_)
    units_of = {c: set(np.concatenate([w for w, t in zip(winners, y) if t == c])) for c in classes}
    p = label.unit_probabilities_
    pair_rows = []
    for true, predicted in pairs:
        a, b = classes.index(true), classes.index(predicted)
        overlap = float(np.minimum(p[a], p[b]).sum())
        shared = len(units_of[true] & units_of[predicted]) / len(units_of[true])
        pair_rows.append((true, predicted, overlap, shared))
    return summary, pair_rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", default="precog", choices=("precog", "msr_action3d"))
    parser.add_argument("--option", nargs="*", default=[], metavar="NAME=VALUE",
                        help="options of the hierarchy, e.g. label__fit_prior=False")  # fmt: skip
    args = parser.parse_args(argv)
    options = {}
    for option in args.option:
        name, _, value = option.partition("=")
        options[name] = ast.literal_eval(value)
    data = _load(args.data)
    names = data.action_names
    print(f"{data.name}: leave one of the training subjects {data.train_subjects} out; "
          f"the hierarchy: the default{' with ' + repr(options) if options else ''}")  # fmt: skip
    y, groups, predictions = loso_predictions(data, options)
    print("\nAccuracy, leave one training subject out (mean ± sd over the held-out subjects):\n")
    print(markdown(("model", "accuracy", "sd"), accuracy_rows(y, groups, predictions)))
    print("\nPer class: the share of its held-out sequences every model recognises:\n")
    rows = [(f"{c} {names[c]}", int(np.sum(y == c)),
             *(float(np.mean(predictions[m][y == c] == c)) for m in MODELS))
            for c in np.unique(y)]  # fmt: skip
    print(markdown(("class", "sequences", *MODELS), rows))
    pairs = confused_pairs(y, predictions)
    summary, pair_rows = map_statistics(data, pairs, options)
    print("\nThe hierarchy's most frequent confusions (true -> predicted, held-out sequences), "
          "every model's count of the same confusion, and the first map's overlap of the two "
          "classes (fitted on all training subjects):\n")  # fmt: skip
    overlap = {(t, p): (o, s) for t, p, o, s in pair_rows}
    rows = [(f"{names[t]} -> {names[p]}",
             *(int(np.sum((y == t) & (predictions[m] == p))) for m in MODELS),
             *overlap[(t, p)]) for t, p in pairs]  # fmt: skip
    header = (
        "confusion",
        *MODELS,
        "overlap of the unit distributions",
        "share of true's units won by predicted",
    )
    print(markdown(header, rows))
    print("\nThe first map, fitted on all training subjects:\n")
    print(markdown(("", "value"), summary))


if __name__ == "__main__":
    main()
