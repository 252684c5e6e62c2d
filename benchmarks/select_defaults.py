"""Choose the defaults of the hierarchy, the SVM baselines and the preprocessing honestly.

The procedure behind every default of ``make_action_pipeline``, ``make_svm_baseline``
and their preprocessing, as a script you can rerun on your own data:

1. **Selection, inside the training subjects only.** Every option of a model is varied
   one at a time around the factory's defaults; each candidate is scored by
   leave-one-subject-out cross-validation *inside the training subjects* (1, 3, 5, 7, 9
   of MSR-Action3D's cross-subject protocol by default). The best value of every option
   is kept if it beats the default by more than one training sequence's worth
   (1 / the number of training sequences; otherwise the default stays), and the
   combination is scored the same way (if it scores below the best single change, that
   change alone is kept). The test subjects play no part.
2. **One test.** With ``--final``, the selected model is fitted on all training subjects
   and scored once on the test subjects — on all readable sequences and on the
   557-sequence list of the papers (``cvpr12=True``) — then over 5 random 5/5 subject
   splits (mean ± sd), on the action subsets AS1–AS3, and one fit on all sequences is
   timed.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.select_defaults                  # selection
    SKSOM_DATA=/path/to/data python -m benchmarks.select_defaults --final          # + test
    python -m benchmarks.select_defaults --data generated --models svm-linear      # no data needed
    python -m benchmarks.select_defaults --final --no-selection                    # defaults only

Inner scores are cached in ``--cache`` (a JSON file), so that a rerun only scores what
changed. The selection of the default models takes a few minutes on an idle 2-core machine.
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np
from sklearn.base import clone

from sksom.datasets import load_msr_action3d, make_skeleton_actions
from sksom.model_selection import CrossSubjectSplit
from sksom.pipelines import make_action_pipeline, make_svm_baseline

from ._common import (
    action_subsets,
    held_out_score,
    inner_score,
    markdown,
    random_subject_splits,
    subset,
)

# Per model: the factory, its fixed arguments, and the values tried for every option
# (the factory's default first). A grid size is one option: rows and columns together;
# an option with "__" is a parameter of a step (``set_params``).
_FIRST = "first_n_rows=first_n_columns"
MODELS = {
    "hierarchy": (make_action_pipeline, {}, {
        _FIRST: [60, 50, 70],
        "activation_contrast": [4.0, 8.0],
        "label__alpha": [1e-3, 1e-4, 1e-2],
        "ego": [None, "thesis"],
    }),
    # The default before its speed options (benchmarks/speed_options.py): the float64
    # map trained on all 180 features of every frame, for the scores beside the default's.
    "hierarchy-float64": (make_action_pipeline, {
        "n_components": "all", "first__dtype": "float64", "first__frame_stride": 1,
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
}  # fmt: skip
DEFAULT_MODELS = ("hierarchy", "hierarchy-pyramid", "svm-rbf", "svm-linear")
N_RANDOM_SPLITS = 5


def _with_seed(factory, fixed, params):
    options, step_params = {}, {}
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

    def __init__(self, data, train_subjects, path):
        train = np.isin(data.subject, train_subjects)
        self.X, self.y = subset(data, train)
        self.groups = np.asarray(data.subject)[train]
        self.path = path
        self.cache = json.loads(path.read_text()) if path and path.exists() else {}
        self.key_prefix = f"{data.name}|{tuple(train_subjects)}|"

    def __call__(self, name, params):
        factory, fixed, _ = MODELS[name]
        model = _with_seed(factory, fixed, params)
        # Keyed by every parameter of the model, so that a changed default is rescored.
        leaves = sorted(
            (k, v) for k, v in model.get_params().items() if not hasattr(v, "get_params")
        )
        key = self.key_prefix + repr(leaves)
        if key not in self.cache:
            self.cache[key] = inner_score(model, self.X, self.y, self.groups)
            if self.path:
                self.path.write_text(json.dumps(self.cache, indent=1))
        return self.cache[key]


def select(name, inner, echo=print):
    """One option at a time around the defaults; keep the best value of every option.

    The options that beat the defaults are then tried together; if together they score
    below the best of them alone (options that interact), that one alone is kept.
    """
    _, _, grid = MODELS[name]
    margin = 1 / len(inner.y)  # a smaller gain is one sequence, and keeps the default
    default_score = inner(name, {})
    echo(f"{name}: inner CV {default_score:.3f} with the defaults")
    chosen, alone, rows = {}, [], [(name, "defaults", "", default_score)]
    for option, values in grid.items():
        best_value, best_score = values[0], default_score
        for value in values[1:]:
            score = inner(name, {option: value})
            rows.append((name, option, repr(value), score))
            echo(f"  {option}={value!r}: {score:.3f}")
            if score > best_score + margin:
                best_value, best_score = value, score
        if best_value != values[0]:
            chosen[option] = best_value
            alone.append((best_score, {option: best_value}))
    if len(chosen) > 1:
        together = inner(name, chosen)
        rows.append((name, "together: " + _options_text(chosen), "", together))
        best_alone, option_alone = max(alone, key=lambda pair: pair[0])
        if together < best_alone:
            chosen = option_alone
    if chosen:
        rows.append((name, "selected: " + _options_text(chosen), "", inner(name, chosen)))
    return chosen, rows


def _options_text(options):
    return ", ".join(f"{k}={v!r}" for k, v in options.items())


def final_scores(model, data, data557, train_subjects):
    """Test subjects scored once; random subject splits; AS1-AS3; one timed full fit."""
    row = {"cross-subject": held_out_score(model, data, train_subjects)}
    if data557 is not None:
        row["cross-subject, 557"] = held_out_score(model, data557, train_subjects)
    random = [
        held_out_score(model, data557 or data, subjects)
        for subjects in random_subject_splits(N_RANDOM_SPLITS)
    ]
    row["5 random 5/5 splits (557)" if data557 else "5 random 5/5 splits"] = (
        f"{np.mean(random):.3f} ± {np.std(random):.3f}"
    )
    subsets = [
        held_out_score(model, part, train_subjects) for _, part in action_subsets(data557 or data)
    ]
    row["AS1 / AS2 / AS3"] = " / ".join(f"{s:.3f}" for s in subsets)
    row["AS average"] = float(np.mean(subsets))
    start = time.perf_counter()
    clone(model).fit(data.sequences, data.target)
    row["full fit s"] = f"{time.perf_counter() - start:.1f}"
    return row


def _load(name):
    if name == "generated":
        data = make_skeleton_actions(random_state=0)
        data.name = "generated"
        return data, None
    data, data557 = load_msr_action3d(), load_msr_action3d(cvpr12=True)
    data.name = "msr_action3d"
    return data, data557


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", default="msr_action3d", choices=("msr_action3d", "generated"))
    parser.add_argument("--models", nargs="*", default=list(DEFAULT_MODELS), choices=list(MODELS))
    parser.add_argument("--train-subjects", nargs="*", type=int,
                        default=list(CrossSubjectSplit().train_subjects))  # fmt: skip
    parser.add_argument("--final", action="store_true", help="score the test subjects once")
    parser.add_argument("--no-selection", action="store_true", help="keep the factory defaults")
    parser.add_argument("--cache", type=Path, default=None, help="JSON file of inner scores")
    args = parser.parse_args(argv)
    data, data557 = _load(args.data)
    inner = InnerScores(data, args.train_subjects, args.cache)
    print(f"{args.data}: {len(data.sequences)} sequences; selection inside training subjects "
          f"{args.train_subjects}")  # fmt: skip
    selection_rows, final_rows = [], []
    for name in args.models:
        chosen, rows = ({}, []) if args.no_selection else select(name, inner)
        selection_rows += rows
        if args.final:
            factory, fixed, _ = MODELS[name]
            model = _with_seed(factory, fixed, chosen)
            print(f"{name}: scoring {chosen or 'the defaults'} on the test subjects")
            final_rows.append({"model": name, "options": repr(chosen or "defaults"),
                               **final_scores(model, data, data557, args.train_subjects)})  # fmt: skip
    if selection_rows:
        print("\nInner CV (leave one training subject out), one option changed at a time:\n")
        print(markdown(("model", "option", "value", "inner CV accuracy"), selection_rows))
    if final_rows:
        print("\nTest subjects, scored once with the selected options:\n")
        header = list(final_rows[0])
        print(markdown(header, [[row.get(h, "") for h in header] for row in final_rows]))
        print("\nRandom splits (training subjects): "
              + ", ".join(map(str, random_subject_splits(N_RANDOM_SPLITS))))  # fmt: skip


if __name__ == "__main__":
    main()
