"""Does ``sksom tune`` help? Its chosen model against the defaults on held-out subjects.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.tuning                # 5 trials, seed 0
    SKSOM_DATA=/path/to/data python -m benchmarks.tuning --seeds 0 1    # a row per seed
    SKSOM_DATA=/path/to/data python -m benchmarks.tuning --data precog  # persons 1-6 / 7-12
    python -m benchmarks.tuning --data generated --model svm            # no data needed

Every row runs the job behind ``sksom tune`` (``sksom.cli._jobs.tune``) under the
cross-subject protocol (PRECOG: its actions cut out of the recordings, persons 1-6
train): the search cross-validates inside the training subjects only (leaving one
training subject out), starts from the model's defaults and keeps them unless a trial
beats their inner score. The choice is made there; the test subjects
play no part in it. Afterwards, for the record, the test subjects score the chosen
model, the defaults and the best of the other trials, each fitted on all training
subjects: the table shows whether the chosen model is behind the defaults on subjects
it has never seen (issue #24's target: never), and what the best trial that was not
chosen would have scored there.

The study is kept in a temporary SQLite file; nothing is written anywhere else.
"""

import argparse
import sys
import tempfile

import numpy as np
from sklearn.base import clone

from sksom.cli._jobs import load_data, make_cv, tune


def _held_out(estimator, data, train, test):
    """The test subjects' score of ``estimator`` fitted on the training subjects."""
    target = np.asarray(data.target)
    model = clone(estimator).fit([data.sequences[i] for i in train], target[train])
    return model.score([data.sequences[i] for i in test], target[test])


def _best_other_trial(search):
    """The best completed trial other than the defaults' (the study's first), or None."""
    own = search.study_.trials[0]
    others = [t for t in search.study_.trials if t.value is not None and t.number != own.number]
    return max(others, key=lambda t: t.value, default=None)


def run(data, title, *, name, model, n_trials, seed, echo):
    """One tuning run on data set ``name``; returns its row of the table as a dict."""
    cv = make_cv("cross-subject", data=name)  # training subjects 1, 3, 5, 7, 9; PRECOG 1-6
    with tempfile.TemporaryDirectory(prefix="sksom-tuning-") as folder:
        search, chosen = tune(
            data, title, cv, model=model, n_trials=n_trials, timeout=None, storage=None,
            study_name=None, seed=seed, out=folder, echo=echo,
        )  # fmt: skip
    train, test = next(iter(cv.split(data.sequences, data.target, data.subject)))
    # As sksom tune decides: the defaults win a tie, so an equal best score is theirs.
    kept_defaults = search.best_score_ == search.default_score_
    defaults = chosen if kept_defaults else _held_out(search.estimator, data, train, test)
    other = _best_other_trial(search)
    if other is None:
        other_held_out = None
    elif not kept_defaults and other.value == search.best_score_:
        other_held_out = chosen  # the chosen model is that trial
    else:
        params = {n: dim.value_of(other.params, n) for n, dim in search.search_space_.items()}
        other_held_out = _held_out(clone(search.estimator).set_params(**params), data, train, test)
    return {
        "seed": seed,
        "trials": search.n_trials_,
        "defaults_inner": search.default_score_,
        "best_other_inner": None if other is None else other.value,
        "chosen": "defaults" if kept_defaults else f"trial #{other.number}",
        "sigma": _chosen_sigma(search),
        "defaults_held_out": defaults,
        "best_other_held_out": other_held_out,
        "chosen_held_out": chosen,
    }


def _chosen_sigma(search):
    """The chosen model's time span of the frames' descriptor (the hierarchy's moving pose)."""
    chosen = clone(search.estimator).set_params(**search.best_params_)
    return chosen.get_params().get("dynamics__sigma")


def _cell(value):
    return "–" if value is None else f"{value:.3f}"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--data", choices=["msr_action3d", "precog", "generated"], default="msr_action3d"
    )
    parser.add_argument("--subset", default=None, help="MSR-Action3D action subset (default: all)")
    parser.add_argument("--model", choices=["hierarchy", "svm"], default="hierarchy")
    parser.add_argument("--trials", type=int, default=5, help="trials of every run (default: 5)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0], help="a run per seed")
    parser.add_argument("--n-subjects", type=int, default=10, help="subjects of generated data")
    parser.add_argument("--quiet", action="store_true", help="print only the table")
    args = parser.parse_args(argv)
    echo = (lambda *a, **k: None) if args.quiet else print
    rows = []
    for seed in args.seeds:
        data, title = load_data(
            args.data, subset=args.subset, n_subjects=args.n_subjects, seed=seed
        )
        rows.append(run(data, title, name=args.data, model=args.model, n_trials=args.trials,
                        seed=seed, echo=echo))  # fmt: skip
    print(f"\nsksom tune --model {args.model} --trials {args.trials} on {title}, "
          "cross-subject: inner CV leaves one training subject out; held-out = the test "
          "subjects, scored after the choice\n")  # fmt: skip
    print("| seed | trials | defaults' inner | best other trial's inner | chosen | chosen's sigma "
          "| defaults' held-out | best other trial's held-out | chosen's held-out |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['seed']} | {r['trials']} | {_cell(r['defaults_inner'])} "
              f"| {_cell(r['best_other_inner'])} | {r['chosen']} | {_cell(r['sigma'])} "
              f"| {_cell(r['defaults_held_out'])} "
              f"| {_cell(r['best_other_held_out'])} | {_cell(r['chosen_held_out'])} |")  # fmt: skip
    behind = [r["seed"] for r in rows if r["chosen_held_out"] < r["defaults_held_out"]]
    print(f"\nchosen model behind the defaults on held-out subjects: {len(behind)} of {len(rows)} "
          f"runs{' (seeds ' + ', '.join(map(str, behind)) + ')' if behind else ''}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
