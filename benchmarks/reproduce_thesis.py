"""Reproduce the thesis's MSR-Action3D experiments, and report them across subjects too.

Gharaee (2018), "Action in Mind", evaluated the SOM hierarchy with a random
stratified split (25% of every action held out for test) on two 10-action
sets and on all 20 actions. This script runs the default sksom hierarchy
(SOM-SOM and, where available, growing grids) under that protocol and under
the standard cross-subject protocol, and prints one table with the thesis's
published number beside every measured one (mean ± std over splits).

Attention is label-free, as everywhere in sksom: the arm joints for set 1
(one-arm actions), the joints that move most in the training data otherwise.

Usage::

    SKSOM_DATA=/path/to/data python benchmarks/reproduce_thesis.py            # everything
    SKSOM_DATA=/path/to/data python benchmarks/reproduce_thesis.py --splits 3 --sets set1
"""

import argparse
import sys
import time

from sksom.datasets import load_msr_action3d
from sksom.evaluation import compare_models
from sksom.model_selection import CrossSubjectSplit, ThesisSplit
from sksom.pipelines import MAP_KINDS, make_action_pipeline

# Published accuracies of the thesis (%), by (set, map kinds, features).
PUBLISHED = {
    ("set1", "som", "positions"): "83",
    ("set1", "som", "dynamics"): "88",
    ("set2", "som", "positions"): "86",
    ("set2", "som", "dynamics"): "90",
    ("set1", "growing_grid", "dynamics"): "93 (10 actions)",
    ("set2", "growing_grid", "dynamics"): "93 (10 actions)",
    ("all", "som", "dynamics"): "59.61",
    ("all", "growing_grid", "dynamics"): "71.2",
}
FEATURES = {"positions": (0,), "dynamics": (0, 1, 2)}
THESIS_SETS = ("set1", "set2", "all")
CROSS_SUBJECT_SETS = ("all", "AS1", "AS2", "AS3")


def _attention(subset):
    return {"joints": "arms"} if subset == "set1" else {"n_joints": 10}


def _models(subset, kinds, features, random_state):
    models = {}
    for kind in kinds:
        for feature in features:
            name = f"{kind}-{kind} {feature}"
            models[name] = make_action_pipeline(
                first=kind, second=kind, dynamics=FEATURES[feature],
                random_state=random_state, **_attention(subset),
            )  # fmt: skip
    return models


def _rows(protocol, subset, results, elapsed):
    for result in results:
        kind, feature = result.name.split("-")[0], result.name.split(" ")[1]
        published = PUBLISHED.get((subset, kind, feature), "") if protocol == "thesis" else ""
        accuracy = result.accuracy * 100
        yield (
            protocol,
            subset,
            result.name,
            f"{accuracy.mean():5.1f} ± {accuracy.std():4.1f}",
            f"{accuracy.min():5.1f}",
            published,
            f"{result.fit_time.mean():5.1f}",
            f"{elapsed:6.0f}",
        )


def _print_table(rows, stream):
    header = ("protocol", "actions", "model", "accuracy %", "worst split", "thesis %",
              "fit s", "wall s")  # fmt: skip
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    for line in [header, tuple("-" * w for w in widths), *rows]:
        print(" | ".join(str(x).ljust(w) for x, w in zip(line, widths, strict=True)), file=stream)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--splits", type=int, default=10, help="random splits of the thesis protocol")
    parser.add_argument("--sets", nargs="*", default=None, help="restrict to these action sets")
    parser.add_argument("--protocols", nargs="*", default=["thesis", "cross-subject"])
    parser.add_argument("--maps", nargs="*", default=None, help="map kinds (default: all available)")
    parser.add_argument("--features", nargs="*", default=list(FEATURES))
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    kinds = args.maps or list(MAP_KINDS)
    rows = []
    for protocol in args.protocols:
        sets = THESIS_SETS if protocol == "thesis" else CROSS_SUBJECT_SETS
        for subset in [s for s in sets if args.sets is None or s in args.sets]:
            data = load_msr_action3d(subset=subset)
            cv = (
                ThesisSplit(n_splits=args.splits, random_state=args.seed)
                if protocol == "thesis"
                else CrossSubjectSplit()
            )
            start = time.perf_counter()
            results = compare_models(
                _models(subset, kinds, args.features, args.seed),
                data.sequences, data.target, groups=data.subject, cv=cv, verbose=True,
            )  # fmt: skip
            rows.extend(_rows(protocol, subset, results, time.perf_counter() - start))
    _print_table(rows, sys.stdout)


if __name__ == "__main__":
    main()
