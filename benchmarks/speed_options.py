"""The speed options of the default hierarchy on MSR-Action3D: accuracy, and with --times their times.

Every option of ``benchmarks._scale.OPTIONS`` (``--option`` for some) is
measured from the float64 map trained on every frame of all features for 10
epochs (not from the default's float32 map of 40 components and every 2nd
frame): leave-one-subject-out inside the training subjects 1, 3, 5, 7, 9
(what a default is chosen on) and the cross-subject test score (a check),
cached in ``--cache``. ``--times`` (run it under the timing lock) adds the fit
time on the training subjects and the predict time on the test subjects, side
by side in one run (the fastest of ``--repeats`` rounds), as ratios to
float64. Needs ``$SKSOM_DATA``::

    python -m benchmarks.speed_options            # accuracies
    python -m benchmarks.speed_options --times    # ... with times (under the lock)
"""

import argparse
import json
import os
import time

import numpy as np
from sklearn.base import clone
from sklearn.model_selection import LeaveOneGroupOut

from sksom.datasets import load_msr_action3d
from sksom.model_selection import CrossSubjectSplit

from ._common import subset
from ._scale import OPTIONS, add_arguments, make_model

# Every option from the float64 map trained on all features of every frame for 10 epochs,
# whatever the factory's defaults (the likelihood variant's default projects on 40
# components, in float32, on every 2nd frame).
TABLE_BASE = {"first__dtype": "float64", "first__frame_stride": 1, "first__n_epochs": 10}
PROJECTING_VARIANTS = ("likelihood",)  # whose factory has n_components before the first map
TABLE_OPTIONS = [option for option in OPTIONS if option not in ("default", "former default")]


def _msr_cross_subject():
    """MSR-Action3D's training and test sequences of the cross-subject protocol."""
    data = load_msr_action3d()
    train = np.isin(data.subject, CrossSubjectSplit().train_subjects)
    return subset(data, train), subset(data, ~train), np.asarray(data.subject)[train]


def _option_model(option, variant):
    base = TABLE_BASE
    if variant in PROJECTING_VARIANTS:
        base = {**TABLE_BASE, "n_components": "all"}
    return make_model(option, variant, base=base)


def _accuracy_cache(cache):
    path = os.path.join(cache, "options_accuracy.json")
    return path, (json.loads(open(path).read()) if os.path.exists(path) else {})


def _model_key(model):
    # Every parameter of every step: a changed default is scored again.
    return repr(
        sorted((k, v) for k, v in model.get_params().items() if not hasattr(v, "get_params"))
    )


def options_accuracy(cache, options, variant):
    """Inner LOSO and test accuracy of every option, cached by the model's parameters.

    Deterministic (fixed seeds), so this needs no timing lock; the scores are kept in
    ``cache``/options_accuracy.json for the timed table.
    """
    (X, y), (X_test, y_test), groups = _msr_cross_subject()
    path, scores = _accuracy_cache(cache)
    print(f"MSR-Action3D: speed options of the {variant} hierarchy\n")
    print("| option | inner LOSO (training subjects) | cross-subject test |\n|---|---|---|")
    for option in options:
        model = _option_model(option, variant)
        key = _model_key(model)
        if key not in scores:
            inner = []
            for fold_train, fold_test in LeaveOneGroupOut().split(X, y, groups):
                fitted = clone(model).fit([X[i] for i in fold_train], y[fold_train])
                inner.append(fitted.score([X[i] for i in fold_test], y[fold_test]))
            test = clone(model).fit(X, y).score(X_test, y_test)
            # Read again before writing: another run may have added options meanwhile.
            scores = {**_accuracy_cache(cache)[1], key: {"inner": inner, "test": test}}
            os.makedirs(cache, exist_ok=True)
            with open(path, "w") as file:
                json.dump(scores, file, indent=1)
        print(f"| {option} | {_accuracy_cells(scores[key])} |", flush=True)


def _accuracy_cells(row):
    if row is None:
        return "– | –"
    return f"{np.mean(row['inner']):.3f} ± {np.std(row['inner']):.3f} | {row['test']:.3f}"


def options_times(cache, options, repeats, variant):
    """Fit and predict times of the options side by side, beside the cached accuracies."""
    (X, y), (X_test, _), _ = _msr_cross_subject()
    reference = "float64"
    options = [reference, *(option for option in options if option != reference)]
    for option in options:
        _option_model(option, variant).fit(X[:30], y[:30])  # numba compiles here
    fit_s, predict_s = {o: [] for o in options}, {o: [] for o in options}
    # Rounds of all options in turn, the fastest of each kept: the shared machine's load
    # changes over minutes, and every option sees the same rounds.
    for _ in range(repeats):
        for option in options:
            model = _option_model(option, variant)
            start = time.perf_counter()
            model.fit(X, y)
            fit_s[option].append(time.perf_counter() - start)
            start = time.perf_counter()
            model.predict(X_test)
            predict_s[option].append(time.perf_counter() - start)
    frames, test_frames = sum(map(len, X)), sum(map(len, X_test))
    print(f"MSR-Action3D cross-subject, {variant} hierarchy: fit on the {len(X)} training "
          f"sequences ({frames:,} frames), predict the {len(X_test)} test sequences "
          f"({test_frames:,} frames); fastest of {repeats} rounds; load average "
          f"{os.getloadavg()[0]:.1f}\n")  # fmt: skip
    print("| option | inner LOSO (training subjects) | cross-subject test | fit s | fit frames/s "
          "| fit time / float64 | predict frames/s | predict time / float64 |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    _, scores = _accuracy_cache(cache)
    fit_ref, predict_ref = min(fit_s[reference]), min(predict_s[reference])
    for option in options:
        row = scores.get(_model_key(_option_model(option, variant)))
        fit, predict = min(fit_s[option]), min(predict_s[option])
        print(f"| {option} | {_accuracy_cells(row)} | {fit:.2f} | {frames / fit:,.0f} "
              f"| {fit / fit_ref:.2f} | {test_frames / predict:,.0f} "
              f"| {predict / predict_ref:.2f} |", flush=True)  # fmt: skip


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--times", action="store_true", help="with fit and predict times")
    parser.add_argument("--repeats", type=int, default=3, help="timing rounds of --times")
    add_arguments(parser)
    args = parser.parse_args(argv)
    options = args.option or TABLE_OPTIONS
    if args.times:
        options_times(args.cache, options, args.repeats, args.variant)
    else:
        options_accuracy(args.cache, options, args.variant)


if __name__ == "__main__":
    main()
