"""Does the growing grid learn faster than the SOM? Both maps side by side in one run.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.bench_growing_grid \
        [--max-units 900] [--n-joints 4] [--runs 1]

Frames: MSR-Action3D (all sequences, when ``SKSOM_DATA`` is set) or as many
generated sequences (``make_skeleton_actions``, 10 subjects × 3 repetitions of
the 20 actions), both through the project's preprocessing chain
``Pipeline(make_preprocessing(n_joints=...))`` (4 joints by motion energy,
positions + velocities + accelerations: 36 features).

The thesis claims the growing grid learns "much faster" than the SOM. Both
maps anneal (the SOM its radius and rate, the grid its size and then its
rate), so a map stopped half-way is not a map trained for half as long: the
cost of reaching a quantization error is the cost of the cheapest *complete*
training run that reaches it. The script therefore trains

- the growing grid (Fritzke's parameters) with stages and fine-tuning
  shortened by factors (``growth_steps``, ``fine_tuning_steps`` per unit),
- online SOMs of the growing grid's final shape (the thesis's schedule
  shape: exponential decay of rate 0.5 → 0.01 and radius half the grid → 1,
  uniform random initialisation) for 1 to 20 epochs, and batch SOMs (PCA
  initialisation) as a reference,

and reports for each its updates (frames presented), wall time (fastest of
``--runs``, numba compiled beforehand), and the final quantization and
topographic errors measured on all frames. Two summaries answer, for the
quantization error of each growing-grid run, what the fastest SOM run that
reaches it costs, and the other way round.
"""

import argparse
import os
import time
from functools import partial

import numpy as np
from sklearn.pipeline import Pipeline

from sksom.datasets import load_msr_action3d, make_skeleton_actions
from sksom.maps import GrowingGridTransformer, SOMTransformer
from sksom.pipelines import make_preprocessing

# (growth_steps, fine_tuning_steps) per unit: Fritzke's (30, 100), then shorter.
GROWTH_BUDGETS = ((30, 100), (10, 30), (3, 10), (1, 3))
SOM_EPOCHS = (1, 2, 5, 10, 20)
# The thesis's floor of the radius, and a smaller one that trades topographic
# for quantization error (the grid's own radius is 0.7, city-block).
SOM_SIGMA_FINALS = (1.0, 0.5)
BATCH_EPOCHS = (5, 10)


def frames(n_joints):
    """Preprocessed feature frames of MSR-Action3D or of generated actions, and their source."""
    if os.environ.get("SKSOM_DATA"):
        sequences, source = load_msr_action3d().sequences, "MSR-Action3D"
    else:
        sequences = make_skeleton_actions(10, 3, random_state=0).sequences
        source = "generated (make_skeleton_actions)"
    features = Pipeline(make_preprocessing(n_joints=n_joints)).fit_transform(sequences)
    return np.concatenate(features), source


def fastest(runs, make):
    """The map fitted by ``make()`` and the shortest of ``runs`` fit times."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fitted = make()
        times.append(time.perf_counter() - start)
    return fitted, min(times)


def growing_grid(X, max_units, growth, fine, neighborhood="gaussian"):
    return GrowingGridTransformer(
        max_units,
        growth_steps=growth,
        fine_tuning_steps=fine,
        neighborhood=neighborhood,
        output="index",
        random_state=0,
    ).fit(X)


def online_som(X, shape, n_epochs, sigma_final):
    return SOMTransformer(
        *shape, n_epochs=n_epochs, sigma_final=sigma_final, output="index", random_state=0
    ).fit(X)


def batch_som(X, shape, n_epochs, sigma_final):
    return SOMTransformer(
        *shape,
        algorithm="batch",
        init="pca",
        n_epochs=n_epochs,
        sigma_final=sigma_final,
        output="index",
        random_state=0,
    ).fit(X)


def row(X, label, fitted, seconds, updates):
    return {
        "label": label,
        "shape": fitted.grid_shape_,
        "updates": updates,
        "seconds": seconds,
        "qe": fitted.quantization_error(X),
        "te": fitted.topographic_error(X),
        "map": fitted,
    }


def warm_up(X):
    """Compile (or load from the cache) every numba kernel outside the timings."""
    small = X[:200]
    growing_grid(small, 9, 2, 2)
    growing_grid(small, 9, 2, 2, neighborhood="direct")
    online_som(small, (3, 3), 1, 1.0).quantization_error(small)
    batch_som(small, (3, 3), 1, 1.0).topographic_error(small)


def run(X, max_units, runs):
    grids = []
    for growth, fine in GROWTH_BUDGETS:
        for neighborhood in ("gaussian", "direct"):
            fitted, seconds = fastest(
                runs, partial(growing_grid, X, max_units, growth, fine, neighborhood)
            )
            label = f"growing grid {neighborhood}, steps/unit {growth}+{fine}"
            grids.append(row(X, label, fitted, seconds, fitted.n_updates_))
    shape = grids[0]["shape"]
    soms, batches = [], []
    for sigma_final in SOM_SIGMA_FINALS:
        for n_epochs in SOM_EPOCHS:
            fitted, seconds = fastest(runs, partial(online_som, X, shape, n_epochs, sigma_final))
            label = f"SOM online, {n_epochs} epochs, sigma_final {sigma_final}"
            soms.append(row(X, label, fitted, seconds, n_epochs * len(X)))
        for n_epochs in BATCH_EPOCHS:
            fitted, seconds = fastest(runs, partial(batch_som, X, shape, n_epochs, sigma_final))
            label = f"SOM batch, {n_epochs} epochs, sigma_final {sigma_final}"
            batches.append(row(X, label, fitted, seconds, n_epochs * len(X)))
    return grids, soms, batches


def print_runs(rows):
    print("| map | grid | updates | time (s) | QE | TE |")
    print("|---|---|---:|---:|---:|---:|")
    for r in rows:
        shape = "×".join(map(str, r["shape"]))
        print(
            f"| {r['label']} | {shape} | {r['updates']:,} | {r['seconds']:.3f} "
            f"| {r['qe']:.4f} | {r['te']:.3f} |"
        )


def print_cost(targets, candidates, names):
    """For every run in ``targets``, the fastest of ``candidates`` with a QE at most as high.

    The ratios are SOM / grid either way round: above 1, the grid is cheaper.
    """
    target, candidate = names
    print(
        f"| {target} | QE | TE | time (s) | fastest {candidate} with QE ≤ it | its QE | its TE "
        "| its time (s) | time SOM / grid | updates SOM / grid |"
    )
    print("|---|---:|---:|---:|---|---:|---:|---:|---:|---:|")
    for run in targets:
        mine = f"| {run['label']} | {run['qe']:.4f} | {run['te']:.3f} | {run['seconds']:.3f} "
        reaching = [c for c in candidates if c["qe"] <= run["qe"]]
        if not reaching:
            print(mine + "| none | | | | | |")
            continue
        best = min(reaching, key=lambda c: c["seconds"])
        som, grid = (best, run) if target == "grid" else (run, best)
        print(
            mine + f"| {best['label']} | {best['qe']:.4f} | {best['te']:.3f} "
            f"| {best['seconds']:.3f} | {som['seconds'] / grid['seconds']:.1f} "
            f"| {som['updates'] / grid['updates']:.1f} |"
        )


def print_curve(run):
    fitted = run["map"]
    growing = hasattr(fitted, "epoch_units_")
    units = fitted.epoch_units_ if growing else np.full(fitted.n_iter_, fitted.n_units_)
    points = ", ".join(
        f"{e:.3f}" + (f" ({n})" if n != fitted.n_units_ else "")
        for e, n in zip(fitted.quantization_error_, units)
    )
    print(f"- {run['label']}{' (units while growing)' if growing else ''}: {points}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--max-units", type=int, default=900)
    parser.add_argument("--n-joints", type=int, default=4)
    parser.add_argument("--runs", type=int, default=2)
    args = parser.parse_args()
    X, source = frames(args.n_joints)
    print(
        f"{source}: {X.shape[0]:,} frames × {X.shape[1]} features; "
        f"growing grid up to {args.max_units} units; fastest of {args.runs} run(s)\n"
    )
    warm_up(X)
    grids, soms, batches = run(X, args.max_units, args.runs)
    print("All maps' final errors, measured on all frames:\n")
    print_runs(grids + soms + batches)
    print("\nWhat each growing grid's quantization error costs the SOM (online or batch):\n")
    print_cost(grids, soms + batches, ("grid", "SOM"))
    print("\nWhat each SOM's quantization error costs the growing grid:\n")
    print_cost(soms + batches, grids, ("SOM", "grid"))
    print("\nLearning curves: running QE of every epoch (frames matched as they come)")
    print_curve(grids[0])
    print_curve(soms[len(SOM_EPOCHS) - 1])


if __name__ == "__main__":
    main()
