"""Reproduce the thesis's MSR-Action3D experiments, and report them across subjects too.

Gharaee (2018), "Action in Mind", evaluated the SOM hierarchy with a random
stratified split (25% of every action held out for test) on two 10-action
sets and on all 20 actions. This script runs, under that protocol and under the
standard cross-subject protocol, with the thesis's published number beside every
measured one (mean ± std over splits):

- ``defaults``: the default hierarchy, ``make_action_pipeline()``, plain defaults;
- ``ordered``: the thesis's layers (ordered vectors, second map, delta rule) with
  prototype encoding, ``variant="ordered"``, plain;
- ``ordered+attention``: the same with per-set attention: the arm joints for set 1
  (one-arm actions), the 10 joints that move most in the training data otherwise
  (label-free, chosen per set by hand: a per-dataset tweak, shown for comparison);
- ``thesis``: the thesis's configuration, ``variant="thesis"`` (grid coordinates).

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.reproduce_thesis            # everything
    SKSOM_DATA=/path/to/data python -m benchmarks.reproduce_thesis --splits 3 --sets set1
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
VARIANTS = ("defaults", "ordered", "ordered+attention", "thesis")


def _attention(subset):
    return {"joints": "arms"} if subset == "set1" else {"n_joints": 10}


def _models(subset, kinds, features, variants, random_state):
    """``{name: (pipeline, key of the published number)}`` for one action set."""
    models = {}
    for kind in kinds:
        if "defaults" in variants:
            model = make_action_pipeline(first=kind, random_state=random_state)
            models[f"{kind} hierarchy (defaults)"] = (model, None)
        for feature in features:
            for variant in [v for v in variants if v != "defaults"]:
                options = _attention(subset) if variant == "ordered+attention" else {}
                model = make_action_pipeline(
                    first=kind, second=kind, variant=variant.split("+")[0],
                    dynamics=FEATURES[feature], random_state=random_state, **options,
                )  # fmt: skip
                models[f"{kind}-{kind} {variant} {feature}"] = (model, (subset, kind, feature))
    return models


def _rows(protocol, subset, results, keys, elapsed):
    for result in results:
        key = keys[result.name]
        published = PUBLISHED.get(key, "") if protocol == "thesis" and key else ""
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
    """A Markdown table, for docs/reproduction.md."""
    header = ("protocol", "actions", "model", "accuracy %", "worst split", "thesis %",
              "fit s", "wall s")  # fmt: skip
    print("| " + " | ".join(header) + " |", file=stream)
    print("|" + " --- |" * len(header), file=stream)
    for row in rows:
        print("| " + " | ".join(str(x).strip() for x in row) + " |", file=stream)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--splits", type=int, default=10, help="random splits of the thesis protocol"
    )
    parser.add_argument("--sets", nargs="*", default=None, help="restrict to these action sets")
    parser.add_argument("--protocols", nargs="*", default=["thesis", "cross-subject"])
    parser.add_argument(
        "--maps", nargs="*", default=None, help="map kinds (default: all available)"
    )
    parser.add_argument("--features", nargs="*", default=["dynamics"], choices=list(FEATURES))
    parser.add_argument("--variants", nargs="*", default=list(VARIANTS), choices=list(VARIANTS))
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
            models = _models(subset, kinds, args.features, args.variants, args.seed)
            results = compare_models(
                {name: model for name, (model, _) in models.items()},
                data.sequences, data.target, groups=data.subject, cv=cv, verbose=True,
            )  # fmt: skip
            keys = {name: key for name, (_, key) in models.items()}
            rows.extend(_rows(protocol, subset, results, keys, time.perf_counter() - start))
    _print_table(rows, sys.stdout)


if __name__ == "__main__":
    main()
