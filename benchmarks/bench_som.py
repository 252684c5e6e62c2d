"""SOMTransformer against MiniSom and bare NumPy, side by side in one run.

Usage::

    python -m benchmarks.bench_som [--epochs 5] [--runs 2] [--large 1000000] [--msr]

On 23,000 frames of 36 and of 60 features (generated action-like trajectories,
or MSR-Action3D frames when ``SKSOM_DATA`` is set and ``--msr`` is given) and
a 30 × 30 map it measures, with equal numbers of updates:

- online training against MiniSom's ``train`` (same initial weights, the same
  inverse-time schedules of learning rate and radius, the same Gaussian),
- batch training against that MiniSom run, to the same or lower
  quantization error (PCA initialisation, the same inverse-time radius
  schedule: 8 epochs to the same floor of 1, and 6 epochs down to 0.7),
- ``transform`` (winner index) against a bare NumPy distance matrix + argmin,
- quantization and topographic error of both online maps, measured with the
  same functions,

then the peak memory of transforming ``--large`` frames, and the numba
compile time of the first call (cold cache) against a warm cache. Training
times are the fastest of ``--runs`` identical runs on both sides, transform
times the fastest of 3: the machine may be shared.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
import tracemalloc

import numpy as np

from sksom.maps import SOMTransformer

N_FRAMES = 23_000
GRID = 30
SIGMA = GRID / 2
LEARNING_RATE = 0.5


def action_like_frames(n_frames, n_features, seed=0, n_trajectories=60):
    """Frames along smooth random trajectories (sums of sinusoids) plus noise."""
    rng = np.random.default_rng(seed)
    t = rng.uniform(size=n_frames)
    which = rng.integers(n_trajectories, size=n_frames)
    amplitude = rng.normal(size=(n_trajectories, 3, n_features))
    frequency = rng.uniform(0.5, 3.0, size=(n_trajectories, 3, n_features))
    phase = rng.uniform(0, 2 * np.pi, size=(n_trajectories, 3, n_features))
    waves = amplitude[which] * np.sin(
        2 * np.pi * frequency[which] * t[:, None, None] + phase[which]
    )
    return waves.sum(axis=1) + 0.05 * rng.normal(size=(n_frames, n_features))


def msr_frames(n_features):
    """Hip-centred MSR-Action3D frames: 20 joints (60) or 4 joints with dynamics (36)."""
    from sksom.datasets import load_msr_action3d

    sequences = load_msr_action3d().sequences
    frames = []
    for seq in sequences:
        centred = seq - seq[:, 6:7]  # joint 7: hip centre
        if n_features == 60:
            frames.append(centred.reshape(len(seq), -1))
        else:
            ends = centred[:, [11, 12, 17, 18]].reshape(len(seq), -1)  # hands and feet
            velocity = np.gradient(ends, axis=0)
            frames.append(np.hstack([ends, velocity, np.gradient(velocity, axis=0)]))
    X = np.concatenate(frames)
    spread = X.std(axis=0)
    return (X - X.mean(axis=0)) / np.where(spread > 0, spread, 1.0)  # the hip centre is 0


def timed(function, *args, **kwargs):
    start = time.perf_counter()
    result = function(*args, **kwargs)
    return result, time.perf_counter() - start


def fastest(runs, run):
    """The result and the shortest time of ``runs`` calls of ``run()``.

    Training runs start from scratch with the same seed, so their results are
    equal; the minimum filters out the noise of other jobs on the machine.
    """
    results = [timed(run) for _ in range(runs)]
    return results[-1][0], min(seconds for _, seconds in results)


def minisom_map(X, n_epochs):
    """MiniSom's online map: from random samples, with inverse-time schedules."""
    from minisom import MiniSom

    peer = MiniSom(
        GRID,
        GRID,
        X.shape[1],
        sigma=SIGMA,
        learning_rate=LEARNING_RATE,
        decay_function="inverse_decay_to_zero",
        sigma_decay_function="inverse_decay_to_one",
        neighborhood_function="gaussian",
        random_seed=0,
    )
    peer.random_weights_init(X)
    initial = peer.get_weights().copy()
    peer.train(X, n_epochs * len(X), random_order=True)
    return initial, peer.get_weights()


def online_map(X, n_epochs, initial):
    """Our online map from the same start with the same schedules as MiniSom's."""
    return SOMTransformer(
        GRID,
        GRID,
        n_epochs=n_epochs,
        init=initial,
        learning_rate=LEARNING_RATE,
        # MiniSom's inverse_decay_to_zero ends at 1/101 of the start,
        # inverse_decay_to_one at 1: the same inverse-time curves.
        learning_rate_final=LEARNING_RATE / 101,
        sigma=SIGMA,
        sigma_final=1.0,
        decay="inverse",
        output="index",
        random_state=0,
    ).fit(X)


# (epochs, final radius) of the batch maps, with the online maps' inverse-time
# radius schedule: the same floor, and a shorter run to a smaller radius (lower
# quantization error, higher topographic error).
BATCH_RUNS = ((8, 1.0), (6, 0.7))


def batch_map(X, n_epochs, sigma_final):
    return SOMTransformer(
        GRID,
        GRID,
        algorithm="batch",
        n_epochs=n_epochs,
        init="pca",
        sigma=SIGMA,
        sigma_final=sigma_final,
        decay="inverse",
        output="index",
        random_state=0,
    ).fit(X)


def numpy_winners(X, weights):
    distances = np.einsum("ij,ij->i", X, X)[:, None] - 2 * X @ weights.T + (weights**2).sum(axis=1)
    return distances.argmin(axis=1)


def time_row(what, seconds, peer_seconds, target):
    """A row of times: ours, the peer's, and how many times faster ours is."""
    return (what, seconds, peer_seconds, peer_seconds / seconds, target)


def error_row(what, error, peer_error, target):
    """A row of map errors: ours, the peer's, and ours relative to the peer's."""
    return (what, error, peer_error, error / peer_error, target)


def batch_rows(X, runs, peer_time, peer_qe, peer_te):
    rows = []
    for n_epochs, sigma_final in BATCH_RUNS:
        batch, seconds = fastest(runs, lambda: batch_map(X, n_epochs, sigma_final))
        qe, te = batch.quantization_error(X), batch.topographic_error(X)
        rows += [
            time_row(
                f"batch, {n_epochs} epochs, sigma_final={sigma_final}, vs MiniSom online (s)",
                seconds, peer_time, ">= 20x",
            ),
            error_row("  quantization error: batch vs MiniSom online", qe, peer_qe, "<= 1.00"),
            error_row("  topographic error: batch vs MiniSom online", te, peer_te, "(info)"),
        ]  # fmt: skip
    return rows


def compare(X, n_epochs, runs, label):
    (initial, peer_weights), peer_time = fastest(runs, lambda: minisom_map(X, n_epochs))
    ours, our_time = fastest(runs, lambda: online_map(X, n_epochs, initial))
    peer = SOMTransformer(GRID, GRID, output="index").fit(X[:2])
    peer.weights_ = peer_weights.reshape(GRID * GRID, -1).copy()
    n_updates = n_epochs * len(X)
    winners, numpy_time = fastest(3, lambda: numpy_winners(X, ours.weights_))
    indices, transform_time = fastest(3, lambda: ours.transform(X))
    assert np.array_equal(indices[:, 0], winners)
    ours.set_params(output="activation")
    activation_time = fastest(3, lambda: ours.transform(X))[1]
    ours.set_params(output="index")
    qe, te = ours.quantization_error(X), ours.topographic_error(X)
    peer_qe, peer_te = peer.quantization_error(X), peer.topographic_error(X)
    rows = [
        time_row(
            f"online training, {n_updates:,} updates (s)", our_time, peer_time, ">= 5x MiniSom"
        ),
        (
            "  updates per second",
            n_updates / our_time,
            n_updates / peer_time,
            peer_time / our_time,
            "",
        ),
        *batch_rows(X, runs, peer_time, peer_qe, peer_te),
        time_row(
            "transform to winner index vs NumPy dist+argmin (s)",
            transform_time,
            numpy_time,
            ">= 0.50",
        ),
        time_row("transform to activations (n x 900) (s)", activation_time, numpy_time, "(info)"),
        error_row("quantization error, online, equal settings", qe, peer_qe, "<= 1.05"),
        error_row("topographic error, online, equal settings", te, peer_te, "<= 1.05"),
    ]
    return [(label, *row) for row in rows]


def peak_memory(n_frames, n_features):
    X = action_like_frames(n_frames, n_features, seed=1)
    som = SOMTransformer(GRID, GRID, n_epochs=1, output="index", random_state=0)
    som.fit(X[:N_FRAMES])
    results = []
    for output in ("index", "coordinates"):
        som.set_params(output=output)
        tracemalloc.start()
        _, seconds = timed(som.transform, X)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        results.append((output, peak / 2**20, seconds))
    return X.nbytes / 2**20, results


_FIRST_CALL = """
import time, numpy as np
start = time.perf_counter()
from sksom.maps import SOMTransformer
X = np.random.default_rng(0).normal(size=(50, 4))
for algorithm in ("online", "batch"):
    som = SOMTransformer(3, 3, n_epochs=1, algorithm=algorithm).fit(X)
for output in ("activation", "index"):
    som.set_params(output=output).transform(X)
print(time.perf_counter() - start)
"""


def first_call_seconds():
    """First import + fit + transform with a cold and then a warm numba cache."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        runs = [
            float(
                subprocess.run(
                    [sys.executable, "-c", _FIRST_CALL],
                    env=env,
                    check=True,
                    capture_output=True,
                    text=True,
                ).stdout
            )
            for _ in range(2)
        ]
    return runs


def print_table(rows):
    print("| data | measure | sksom | peer | ratio | target |")
    print("|---|---|---:|---:|---:|---|")
    for label, measure, ours, peer, ratio, target in rows:
        print(f"| {label} | {measure} | {ours:.4g} | {peer:.4g} | {ratio:.2f} | {target} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--epochs", type=int, default=5, help="online epochs (default 5)")
    parser.add_argument("--runs", type=int, default=2, help="training runs, fastest kept")
    parser.add_argument("--large", type=int, default=1_000_000, help="frames for the memory test")
    parser.add_argument("--msr", action="store_true", help="use MSR-Action3D from $SKSOM_DATA")
    args = parser.parse_args()

    cold, warm = first_call_seconds()
    # Warm this process's kernels so that no timing below includes compilation.
    SOMTransformer(3, 3, n_epochs=1, algorithm="batch").fit(np.zeros((5, 36))).transform(
        np.zeros((5, 36))
    )
    SOMTransformer(3, 3, n_epochs=1).fit(np.zeros((5, 36)))

    rows = []
    for n_features in (36, 60):
        if args.msr:
            X = msr_frames(n_features)
            label = f"MSR {len(X)} x {n_features}"
        else:
            X = action_like_frames(N_FRAMES, n_features)
            label = f"generated {len(X)} x {n_features}"
        rows += compare(X, args.epochs, args.runs, label)
    print(
        f"map {GRID} x {GRID}; MiniSom = minisom.MiniSom.train(random_order=True); "
        f"training times: fastest of {args.runs} runs, transform: of 3\n"
    )
    print_table(rows)

    input_mb, memory = peak_memory(args.large, 36)
    print(
        f"\ntransform of {args.large:,} frames x 36 (input {input_mb:.0f} MiB, a full "
        f"distance matrix would be {args.large * GRID * GRID * 8 / 2**20:,.0f} MiB):"
    )
    for output, peak_mb, seconds in memory:
        print(f"  output={output!r}: peak traced memory {peak_mb:.0f} MiB, {seconds:.2f} s")
    print(
        f"\nfirst call (import, fit online + batch, transform): cold numba cache {cold:.1f} s, "
        f"warm cache {warm:.1f} s"
    )


if __name__ == "__main__":
    main()
