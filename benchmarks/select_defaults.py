"""Choose the defaults of the hierarchy, the SVM baselines and the preprocessing honestly.

The procedure behind every default of ``make_action_pipeline``, ``make_svm_baseline``
and their preprocessing, as a script you can rerun on your own data:

1. **Selection, inside the training subjects only, across data sets.** Every option of
   a model is varied one at a time around the factory's defaults; each candidate is
   scored by leave-one-subject-out cross-validation *inside the training subjects* of
   every data set of ``--data``: subjects 1, 3, 5, 7, 9 of MSR-Action3D's cross-subject
   protocol and persons 1-6 of PRECOG (its actions cut out of the recordings) by
   default. A candidate's score is the *worse* of its inner scores, so that a change
   which wins one data set and loses the other is not rewarded; every data set's score
   is printed beside it. The best value of every option is kept if it beats the
   default by more than one training sequence's worth of the smallest data set (1 / its
   training sequences; otherwise the default stays), and the combination is scored the
   same way (if it scores below the best single change, that change alone is kept).
   The data sets of ``--also`` are scored and printed but take no part in the rule: by
   default ``generic8``, MSR-Action3D reduced to its 8 arm points (shoulders, elbows,
   wrists, hands) under ``SkeletonLayout.generic(8)`` — no bones, no body roles — where
   a default that needs a Kinect body is seen to fail; ``msr_2d`` (MSR-Action3D through
   a pinhole camera, 2-D keypoints, ``--also msr_2d``) shows what a change does to the
   2-D default, which the same factory builds. The test subjects play no part.
   ``--combined`` replaces this for the models of ``CANDIDATES`` (the hierarchy) by a
   selection declared before any score is made (:func:`select_combined`, which prints
   its rule first): a few candidates, each a set of options from the diagnosis of
   ``benchmarks/diagnose_gap.py``, are tried in every combination; a combination's
   score is the worse of its inner scores on *every* data set loaded (the rule's and
   ``--also``'s: MSR-Action3D, PRECOG and generic8), and it must beat the default's
   by more than one standard error of its paired fold differences from the default.
2. **One test.** With ``--final``, the selected model is fitted on all training subjects
   of every data set and scored once on its test subjects — for MSR-Action3D on all
   readable sequences and on the 557-sequence list of the papers (``cvpr12=True``) —
   then over 5 random subject splits (half of the subjects each; mean ± sd), on MSR's
   action subsets AS1–AS3, and one fit on all of MSR's sequences is timed. The
   ``moving-pose`` model (the reproduced baseline, ``benchmarks/published_baselines.py``
   chooses its settings) gives the baseline's rows under the same protocol.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.select_defaults                  # selection
    SKSOM_DATA=/path/to/data python -m benchmarks.select_defaults --final          # + test
    python -m benchmarks.select_defaults --data generated --models svm-linear      # no data needed
    python -m benchmarks.select_defaults --final --no-selection                    # defaults only
    python -m benchmarks.select_defaults --final --no-selection --models moving-pose   # the baseline
    SKSOM_DATA=/path/to/data python -m benchmarks.select_defaults --combined --models hierarchy [--final]

Inner scores are cached in ``--cache`` (a JSON file), so that a rerun only scores what
changed. The hierarchy's selection on the three data sets (``--models hierarchy
hierarchy-parts hierarchy-parts-certainty``) took 12 minutes on the shared 2-core machine
at a load of about 6; ``--combined --models hierarchy --final`` (8 combinations on three
data sets, then the pick's test scores) about 5 minutes on a quiet one.
"""

import argparse
import itertools
import json
import time
from pathlib import Path

import numpy as np
from sklearn.base import clone
from sklearn.model_selection import GroupKFold
from sklearn.utils import Bunch

from sksom.datasets import (
    PRECOG_TRAIN_PERSONS,
    cut_out_actions,
    load_msr_action3d,
    load_precog,
    make_skeleton_actions,
)
from sksom.model_selection import CrossSubjectSplit
from sksom.pipelines import make_action_pipeline, make_moving_pose_baseline, make_svm_baseline
from sksom.skeleton import SkeletonLayout

from ._common import (
    action_subsets,
    held_out_score,
    inner_score,
    markdown,
    random_subject_splits,
    subset,
)
from .pose_estimators import image_layout, pinhole

# Per model: the factory, its fixed arguments, and the values tried for every option
# (the factory's default first). A grid size is one option: rows and columns together;
# an option with "__" is a parameter of a step (``set_params``).
_FIRST = "first_n_rows=first_n_columns"
MODELS = {
    "hierarchy": (make_action_pipeline, {}, {
        _FIRST: [60, 50, 70],
        "activation_contrast": [8.0, 4.0],
        "label__alpha": [1e-3, 1e-4, 1e-2],
        "label__fit_prior": [True, False],
        "label__n_parts": [1, 2, 3],
        "label__weighting": ["uniform", "certainty"],
        "ego": [None, "thesis"],
        "link_scaling": [None, False],
        "standardize": [False, True],
    }),
    # The default before its speed options (benchmarks/speed_options.py): the float64
    # map trained on all 180 features of every frame, for the scores beside the default's.
    "hierarchy-float64": (make_action_pipeline, {
        "n_components": "all", "first__dtype": "float64", "first__frame_stride": 1,
    }, {}),
    # The likelihood layer with distributions per third of the action beside the whole's
    # (MapLikelihoodClassifier's n_parts), the rule's choice inside, for rows beside the default.
    "hierarchy-parts": (make_action_pipeline, {"label__n_parts": 3}, {}),
    # ... and its frames weighted by the certainty of their class posteriors.
    "hierarchy-parts-certainty": (make_action_pipeline, {
        "label__n_parts": 3, "label__weighting": "certainty",
    }, {}),
    "hierarchy-pyramid": (make_action_pipeline, {"variant": "pyramid"}, {
        _FIRST: [30, 20, 40],
        "activation_contrast": [4.0, 2.0, 8.0],
        "levels": [3, 2, 4],
        "C": [10.0, 1.0, 100.0],
        "dynamics": ["moving_pose", (0, 1, 2)],
        "ego": [None, "thesis"],
    }),
    "hierarchy-ordered": (make_action_pipeline, {"variant": "ordered"}, {
        _FIRST: [25, 30],
        "n_components": [20, 10],
        "length": [20, "max"],
        "dynamics": [(0, 1, 2), "moving_pose"],
    }),
    "svm-rbf": (make_svm_baseline, {"kernel": "rbf"}, {
        "C": [10.0, 1.0, 100.0],
        "dynamics": ["moving_pose", (0, 1), (0, 1, 2)],
        "ego": [None, "thesis"],
    }),
    "svm-linear": (make_svm_baseline, {"kernel": "linear", "random_state": 0}, {
        "C": [1e-4, 1e-3, 1e-2],
        "dynamics": ["moving_pose", (0, 1), (0, 1, 2)],
        "ego": [None, "thesis"],
    }),
    # The reproduced baseline with the settings published_baselines.py chose, for its rows
    # beside the defaults' on every data set.
    "moving-pose": (make_moving_pose_baseline, {}, {}),
}  # fmt: skip
# The candidates of the combined selection (--combined), each a set of options that a
# finding of benchmarks/diagnose_gap.py (PRECOG persons 1-6, leave one person out) calls for:
CANDIDATES = {
    "hierarchy": {
        # The rare elbow strike (5 of 151 training actions in a fold) took 12 actions of
        # other classes that Moving Pose's kNN, which weighs classes by their frames, gets
        # right: the classes' shares of the training actions as their prior.
        "prior": {"label__fit_prior": True},
        # Side kicks taken for front kicks of the same leg (14 actions; Moving Pose 3):
        # the kNN on the same features separates them with the frames' time (11 -> 6
        # confusions), and the frames that tell them apart are few among shared ones.
        "order + certainty": {"label__n_parts": 3, "label__weighting": "certainty"},
        # The kNN on the winners' prototypes beats the hierarchy on PRECOG (0.851 against
        # 0.828) although the first map has 1.6 training frames per unit: a frame's soft
        # assignment spreads over a median 23 units; a sharper one stays nearer its winner.
        "sharper assignment": {"activation_contrast": 8.0},
    },
}
# The defaults the combined selection started from, before its pick (prior + sharper
# assignment) became the factory's default: a rerun scores the same models as the run that
# chose (docs/evaluation.md), and its "default" row is that starting point.
COMBINED_BASE = {"hierarchy": {"activation_contrast": 4.0, "label__fit_prior": False}}
DEFAULT_MODELS = ("hierarchy", "hierarchy-pyramid", "svm-rbf", "svm-linear")
N_RANDOM_SPLITS = 5
# MSR-Action3D's arm points (0-based): shoulders, elbows, wrists, hands.
ARM_POINTS = (0, 1, 7, 8, 9, 10, 11, 12)


def _with_seed(factory, fixed, params, data_options=None):
    options, step_params = dict(data_options or {}), {}
    for option, value in {**fixed, **params}.items():
        if "__" in option:
            step_params[option] = value
        else:
            options.update(dict.fromkeys(option.split("="), value))  # "a=b": both get the value
    if factory is make_action_pipeline:
        options.setdefault("random_state", 0)
    return factory(**options).set_params(**step_params)


class InnerScores:
    """Leave-one-training-subject-out scores, cached in a JSON file by model parameters."""

    def __init__(self, data, path, cache):
        train = np.isin(data.subject, data.train_subjects)
        self.X, self.y = subset(data, train)
        self.groups = np.asarray(data.subject)[train]
        self.options = data.options
        self.path = path
        self.cache = cache  # shared by the data sets' InnerScores, which write it in turn
        self.key_prefix = f"{data.name}|{tuple(data.train_subjects)}|"

    def __call__(self, name, params):
        factory, fixed, _ = MODELS[name]
        model = _with_seed(factory, fixed, params, self.options)
        # Keyed by every parameter of the model, so that a changed default is rescored.
        leaves = sorted(
            (k, v) for k, v in model.get_params().items() if not hasattr(v, "get_params")
        )
        key = self.key_prefix + repr(leaves)
        if key not in self.cache:
            self.cache[key] = self._score(model)
            if self.path:
                self.path.write_text(json.dumps(self.cache, indent=1))
        return self.cache[key]

    def _score(self, model):
        return inner_score(model, self.X, self.y, self.groups)


class WorseOf:
    """The worse of the inner scores of the rule's data sets; those of ``also`` beside them."""

    def __init__(self, rule, also=()):
        self.rule, self.also = list(rule), list(also)
        # A smaller gain than one training sequence of the smallest data set keeps the default.
        self.margin = 1 / min(len(inner.y) for inner in self.rule)

    def __call__(self, name, params):
        """``(the worse of the rule's scores, every data set's score)``."""
        scores = [inner(name, params) for inner in self.rule + self.also]
        return min(scores[: len(self.rule)]), scores


def inner_fold_scores(model, X, y, groups):
    """Accuracy on every held-out training subject (``inner_score`` is their mean)."""
    scores = []
    for fit_idx, val_idx in GroupKFold(n_splits=len(np.unique(groups))).split(X, y, groups):
        fitted = clone(model).fit([X[i] for i in fit_idx], y[fit_idx])
        scores.append(float(np.mean(fitted.predict([X[i] for i in val_idx]) == y[val_idx])))
    return scores


class InnerFoldScores(InnerScores):
    """:class:`InnerScores` fold by fold: the paired differences need every fold's score."""

    def __init__(self, data, path, cache):
        super().__init__(data, path, cache)
        self.name = data.name
        self.key_prefix = "folds|" + self.key_prefix

    def _score(self, model):
        return inner_fold_scores(model, self.X, self.y, self.groups)


COMBINED_RULE = """\
Rule, declared before any score: every combination of the candidates (the default: none of
them) is scored by leave-one-subject-out inside the training subjects of {sets}. Its
score is the worse of its mean accuracies on these data sets. It beats the default if its
score exceeds the default's by more than one standard error of the paired fold differences
(combination - default, sd with ddof=1 / sqrt(folds)) on the data set of its worse score.
Of the combinations that beat the default, the one with the highest score is picked (a
tie: the one with fewer candidates); if none does, the default stays. Only the pick's test
subjects are scored (--final), once."""


def _standard_error(differences):
    return float(np.std(differences, ddof=1) / np.sqrt(len(differences)))


def select_combined(name, inners, echo=print):
    """The pre-declared selection: every combination of ``CANDIDATES[name]``, see COMBINED_RULE.

    ``inners`` are :class:`InnerFoldScores` of every data set of the rule. Returns the
    options of the pick (from ``COMBINED_BASE``) and one table row per combination.
    """
    candidates, base = CANDIDATES[name], COMBINED_BASE.get(name, {})
    echo(COMBINED_RULE.format(sets=", ".join(inner.name for inner in inners)))
    echo("Candidates: " + "; ".join(f"{c}: {_options_text(o)}" for c, o in candidates.items()))
    combinations = [combo for size in range(len(candidates) + 1)
                    for combo in itertools.combinations(candidates, size)]  # fmt: skip
    folds = {}
    for combo in combinations:
        params = {
            **base,
            **{option: value for c in combo for option, value in candidates[c].items()},
        }
        folds[combo] = [inner(name, params) for inner in inners]
        echo(f"  {' + '.join(combo) or 'none'}: "
             + " / ".join(f"{np.mean(f):.3f}" for f in folds[combo]))  # fmt: skip
    default = folds[()]
    default_score = min(np.mean(f) for f in default)
    rows, beating = [], []
    for combo in combinations:
        means = [float(np.mean(f)) for f in folds[combo]]
        worst = int(np.argmin(means))
        # One standard error of the paired fold differences on every data set (printed
        # beside the rule's, which is that of the data set of the worse score).
        errors = [_standard_error(np.subtract(f, d)) for f, d in zip(folds[combo], default)]
        margin = errors[worst]
        gain = means[worst] - default_score
        beats = bool(combo) and gain > margin
        if beats:
            beating.append((means[worst], -len(combo), combo))
        rows.append((" + ".join(combo) or "none", *means, means[worst], f"{gain:+.3f}",
                     f"{margin:.3f}", " / ".join(f"{e:.3f}" for e in errors),
                     "yes" if beats else "no"))  # fmt: skip
    pick = max(beating)[2] if beating else ()
    chosen = {**base, **{option: value for c in pick for option, value in candidates[c].items()}}
    echo(f"Pick: {' + '.join(pick) or 'the default'}"
         + (f" ({_options_text(chosen)})" if chosen else ""))  # fmt: skip
    return chosen, rows


def select(name, inner, echo=print):
    """One option at a time around the defaults; keep the best value of every option.

    ``inner`` is a :class:`WorseOf`: a candidate's score is the worse of its data sets'.
    The options that beat the defaults are then tried together; if together they score
    below the best of them alone (options that interact), that one alone is kept.
    """
    _, _, grid = MODELS[name]

    def scored(option, value, params):
        score, scores = inner(name, params)
        rows.append((name, option, value, *scores, score))
        echo(f"  {option} {value}: " + " / ".join(f"{s:.3f}" for s in scores)
             + f" -> {score:.3f}")  # fmt: skip
        return score

    rows = []
    default_score = scored("defaults", "", {})
    chosen, alone = {}, []
    for option, values in grid.items():
        best_value, best_score = values[0], default_score
        for value in values[1:]:
            score = scored(option, repr(value), {option: value})
            if score > best_score + inner.margin:
                best_value, best_score = value, score
        if best_value != values[0]:
            chosen[option] = best_value
            alone.append((best_score, {option: best_value}))
    if len(chosen) > 1:
        together = scored("together: " + _options_text(chosen), "", chosen)
        best_alone, option_alone = max(alone, key=lambda pair: pair[0])
        if together < best_alone:
            chosen = option_alone
    if chosen:
        scored("selected: " + _options_text(chosen), "", chosen)
    return chosen, rows


def _options_text(options):
    return ", ".join(f"{k}={v!r}" for k, v in options.items())


def final_scores(model, data):
    """Test subjects scored once; random subject splits; MSR's AS1-AS3 and a timed full fit."""
    train_subjects = data.train_subjects
    row = {"cross-subject": held_out_score(model, data, train_subjects)}
    data557 = data.get("data557")
    if data557 is not None:
        row["cross-subject, 557"] = held_out_score(model, data557, train_subjects)
    subjects = np.unique(data.subject)
    random = [
        held_out_score(model, data557 or data, split)
        for split in random_subject_splits(N_RANDOM_SPLITS, subjects=subjects)
    ]
    row["5 random splits (MSR: 557)"] = f"{np.mean(random):.3f} ± {np.std(random):.3f}"
    if data.name == "msr_action3d":
        subsets = [
            held_out_score(model, part, train_subjects)
            for _, part in action_subsets(data557 or data)
        ]
        row["AS1 / AS2 / AS3"] = " / ".join(f"{s:.3f}" for s in subsets)
        row["AS average"] = float(np.mean(subsets))
        start = time.perf_counter()
        clone(model).fit(data.sequences, data.target)
        row["full fit s"] = f"{time.perf_counter() - start:.1f}"
    return row


def _echo(text):
    print(text, flush=True)  # progress of a long selection, also into a file


DATA_SETS = ("msr_action3d", "precog", "generic8", "msr_2d", "generated")


def _load(name, train_subjects=None):
    """The data set ``name`` with its ``train_subjects`` and its factories' ``options``."""
    if name == "generated":
        data = make_skeleton_actions(random_state=0)
        data.data557 = None
    elif name == "precog":
        data = cut_out_actions(load_precog())
        data.data557 = None
    else:
        data, data557 = load_msr_action3d(), load_msr_action3d(cvpr12=True)
        if name == "generic8":
            data, data557 = _arm_points(data), _arm_points(data557)
        if name == "msr_2d":
            data, data557 = _image_keypoints(data), _image_keypoints(data557)
        data.data557 = data557
    data.name = name
    data.train_subjects = list(train_subjects or _train_subjects(name))
    data.options = {"layout": data.layout} if name in ("precog", "generic8", "msr_2d") else {}
    return data


def _train_subjects(name):
    return PRECOG_TRAIN_PERSONS if name == "precog" else CrossSubjectSplit().train_subjects


def _arm_points(data):
    """MSR-Action3D reduced to its 8 arm points, as tracked points without a body model."""
    return Bunch(sequences=[s[:, ARM_POINTS] for s in data.sequences], target=data.target,
                 subject=data.subject, layout=SkeletonLayout.generic(len(ARM_POINTS)))  # fmt: skip


def _image_keypoints(data):
    """MSR-Action3D through a pinhole camera at the sensor, as a pose estimator's 2-D
    keypoints: a selection made on 3-D data sets is seen to change the 2-D default too."""
    return Bunch(sequences=pinhole(data.sequences), target=data.target, subject=data.subject,
                 layout=image_layout(data.layout))  # fmt: skip


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--data",
        nargs="+",
        default=["msr_action3d", "precog"],
        choices=DATA_SETS,
        help="data sets of the worse-of rule",
    )
    parser.add_argument(
        "--also",
        nargs="*",
        default=None,
        choices=DATA_SETS,
        help="data sets scored beside, outside the rule (default: generic8 with msr_action3d)",
    )
    parser.add_argument("--models", nargs="*", default=list(DEFAULT_MODELS), choices=list(MODELS))
    parser.add_argument(
        "--train-subjects",
        nargs="*",
        type=int,
        default=None,
        help="training subjects of a single --data set (default: its protocol's)",
    )
    parser.add_argument("--final", action="store_true", help="score the test subjects once")
    parser.add_argument("--no-selection", action="store_true", help="keep the factory defaults")
    parser.add_argument(
        "--combined",
        action="store_true",
        help="the pre-declared selection over every combination of CANDIDATES, on all data sets",
    )
    parser.add_argument("--cache", type=Path, default=None, help="JSON file of inner scores")
    args = parser.parse_args(argv)
    if args.train_subjects and len(args.data) + len(args.also) > 1:
        parser.error("--train-subjects applies to a single data set (--data X --also).")
    if args.also is None:
        args.also = ["generic8"] if "msr_action3d" in args.data else []
    also = [name for name in args.also if name not in args.data]
    sets = [_load(name, args.train_subjects) for name in args.data + also]
    cache = json.loads(args.cache.read_text()) if args.cache and args.cache.exists() else {}
    inners = [InnerScores(data, args.cache, cache) for data in sets]
    inner = WorseOf(inners[: len(args.data)], inners[len(args.data) :])
    if args.combined and (args.no_selection or set(args.models) - set(CANDIDATES)):
        parser.error(f"--combined selects {', '.join(CANDIDATES)} only, and needs a selection.")
    for data in sets:
        beside = data.name not in args.data and not args.combined  # --combined: all in the rule
        print(f"{data.name}: {len(data.sequences)} sequences; selection inside training "
              f"subjects {data.train_subjects}" + (" (beside the rule)" if beside else ""))  # fmt: skip
    fold_inners = [InnerFoldScores(data, args.cache, cache) for data in sets]
    selection_rows, combined_rows, final_rows = [], [], []
    for name in args.models:
        if args.combined:
            chosen, rows = select_combined(name, fold_inners, _echo)
            combined_rows += [(name, *row) for row in rows]
        else:
            chosen, rows = ({}, []) if args.no_selection else select(name, inner, _echo)
            selection_rows += rows
        if args.final:
            factory, fixed, _ = MODELS[name]
            print(f"{name}: scoring {chosen or 'the defaults'} on the test subjects")
            for data in sets:
                model = _with_seed(factory, fixed, chosen, data.options)
                final_rows.append({"data": data.name, "model": name,
                                   "options": repr(chosen or "defaults"),
                                   **final_scores(model, data)})  # fmt: skip
    if selection_rows:
        print("\nInner CV (leave one training subject out), one option changed at a time; "
              "the rule's score is the worse of " + " and ".join(args.data) + ":\n")  # fmt: skip
        header = ("model", "option", "value", *(d.name for d in sets), "worse of the rule's")
        print(markdown(header, selection_rows))
    if combined_rows:
        print("\nInner CV (leave one training subject out), every combination of the candidates; "
              "the score is the worse of " + ", ".join(d.name for d in sets) + ":\n")  # fmt: skip
        header = ("model", "candidates", *(d.name for d in sets), "worse", "gain",
                  "margin (1 SE)", "1 SE on each", "beats the default")  # fmt: skip
        print(markdown(header, combined_rows))
    if final_rows:
        print("\nTest subjects, scored once with the selected options:\n")
        header = list(dict.fromkeys(h for row in final_rows for h in row))
        print(markdown(header, [[row.get(h, "") for h in header] for row in final_rows]))
        for data in sets:
            splits = random_subject_splits(N_RANDOM_SPLITS, subjects=np.unique(data.subject))
            print(f"\nRandom splits of {data.name} (training subjects): "
                  + ", ".join(map(str, splits)))  # fmt: skip


if __name__ == "__main__":
    main()
