"""Published skeleton-only baselines, reproduced on the papers' protocol and beyond.

For each baseline the script

1. chooses the settings the paper does not fix by leave-one-subject-out cross-validation
   inside the training subjects (1, 3, 5, 7, 9) of the 557-sequence list — the test
   subjects play no part — and prints the inner scores;
2. scores the chosen model once on the test subjects (2, 4, 6, 8, 10), next to the
   paper's number;
3. scores the same model on all 566 sequences, over 5 random 5/5 subject splits
   (mean ± sd), and on the action subsets AS1, AS2, AS3 (their average).

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.published_baselines
    SKSOM_DATA=/path/to/data python -m benchmarks.published_baselines --quick   # no selection: defaults

About 15 minutes on one core (the selection and the ablations are most of it).
"""

import argparse
import itertools
import time

import numpy as np
from sklearn.base import clone
from sklearn.preprocessing import StandardScaler

from sksom.datasets import load_msr_action3d
from sksom.model_selection import CrossSubjectSplit
from sksom.pipelines import make_covariance_baseline, make_moving_pose_baseline

from ._common import action_subsets, held_out_score, inner_score, random_subject_splits, subset

PAPERS = {
    "Moving Pose": {
        "factory": make_moving_pose_baseline,
        # Zanfir, Leordeanu, Sminchisescu, ICCV 2013: MSR-Action3D, all 20 actions,
        # cross-subject (subjects 1, 3, 5, 7, 9 for training), 557 sequences.
        "published": 0.917,
        "protocol": "all 20 actions",
        "source": "Zanfir et al., ICCV 2013, MSR-Action3D comparison table (all 20 actions)",
        "grid": {"vote__n_neighbors": (1, 3, 5, 10), "vote__time_weight": (0.0, 1.0, 2.0)},
        # Each part of the chosen model taken out in turn, scored inside the training
        # subjects only: what every design choice is worth.
        "ablations": {
            "parts not scaled to unit norm": {"normalize": False},
            "uniform frame weights": {"weighting": "uniform"},
            "no link scaling": {"link_scaling": False},
            "no temporal smoothing": {"sigma": None},
        },
    },
    "Cov3DJ": {
        "factory": make_covariance_baseline,
        # Hussein, Torki, Gowayyed, El-Saban, IJCAI 2013: MSR-Action3D, the action
        # subsets AS1-AS3 cross-subject (subjects 1, 3, 5, 7, 9 for training), L = 3 with
        # overlap: 88.04 / 89.29 / 94.29, average 90.53.
        "published": 0.9053,
        "protocol": "AS average",
        "source": "Hussein et al., IJCAI 2013, MSR-Action3D table (Cov3DJ, L=3, overlap)",
        "grid": {
            "svm__C": (1e-3, 1e-2, 1.0, 100.0),
            "standardize": ("passthrough", StandardScaler()),
        },
        "ablations": {
            "no overlap": {"overlap": False},
            "one level (the whole sequence)": {"levels": 1},
            "no link scaling": {"link_scaling": False},
            "ego-centred frame": {"ego": "thesis"},
        },
    },
}

N_RANDOM_SPLITS = 5


def select(model, grid, data, train_subjects, echo=print):
    """The grid point with the best leave-one-training-subject-out score (first on a tie)."""
    train = np.isin(data.subject, train_subjects)
    X, y = subset(data, train)
    groups = np.asarray(data.subject)[train]
    best, best_score = {}, -np.inf
    for values in itertools.product(*grid.values()):
        params = dict(zip(grid, values, strict=True))
        score = inner_score(clone(model).set_params(**params), X, y, groups)
        echo(f"  inner CV {score:.4f}  {params}")
        if score > best_score + 1e-12:
            best, best_score = params, score
    return best, best_score


def ablate(paper, params, data, train_subjects, echo=print):
    """Inner-CV score of the chosen model with one option changed at a time."""
    train = np.isin(data.subject, train_subjects)
    X, y = subset(data, train)
    groups = np.asarray(data.subject)[train]
    for label, options in paper["ablations"].items():
        model = paper["factory"](**options).set_params(**params)
        echo(f"  inner CV {inner_score(model, X, y, groups):.4f}  ablation: {label}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="skip the selection, use defaults")
    parser.add_argument("--baselines", nargs="+", choices=sorted(PAPERS), default=list(PAPERS),
                        help="the baselines to run (default: all)")  # fmt: skip
    args = parser.parse_args(argv)
    standard = CrossSubjectSplit().train_subjects
    data557 = load_msr_action3d(cvpr12=True)
    data566 = load_msr_action3d()
    print(f"MSR-Action3D: {len(data557.sequences)} sequences (cvpr12 list), "
          f"{len(data566.sequences)} (all readable files)")  # fmt: skip
    rows = []
    for name, paper in ((name, PAPERS[name]) for name in args.baselines):
        start = time.perf_counter()
        model = paper["factory"]()
        if not args.quick:
            print(f"{name}: selection inside training subjects {standard} (557 list)")
            params, inner = select(model, paper["grid"], data557, standard)
            model.set_params(**params)
            print(f"  chosen {params} (inner CV {inner:.4f})")
            ablate(paper, params, data557, standard)
        cross_subject = held_out_score(model, data557, standard)
        all_566 = held_out_score(model, data566, standard)
        splits = random_subject_splits(N_RANDOM_SPLITS)
        random = [held_out_score(model, data557, subjects) for subjects in splits]
        subsets = [held_out_score(model, part, standard) for _, part in action_subsets(data557)]
        rows.append((name, paper, cross_subject, all_566, random, splits, subsets))
        print(f"  done in {time.perf_counter() - start:.0f} s")
    print()
    print("| baseline | paper (557, cross-subject; its protocol) | ours, 557, cross-subject | ours, 566, "
          "cross-subject | ours, 5 random 5/5 subject splits (557) | AS1 / AS2 / AS3 (557) "
          "| AS average |")  # fmt: skip
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name, paper, cross_subject, all_566, random, _, subsets in rows:
        print(f"| {name} | {paper['published']:.3f} ({paper['protocol']}) | {cross_subject:.3f} | {all_566:.3f} | "
              f"{np.mean(random):.3f} ± {np.std(random):.3f} | "
              f"{' / '.join(f'{s:.3f}' for s in subsets)} | {np.mean(subsets):.3f} |")  # fmt: skip
    print()
    for name, paper, *_ in rows:
        print(f"{name}: published number from {paper['source']}.")
    print("Random splits (training subjects): " + ", ".join(map(str, rows[0][5])))


if __name__ == "__main__":
    main()
