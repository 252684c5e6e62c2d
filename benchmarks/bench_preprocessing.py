"""Speed of the preprocessing chain and stability of the ego-centred frame.

Run::

    SKSOM_DATA=/path/to/data python -m benchmarks.bench_preprocessing

Prints two tables:

1. Frames per second of every step of the chain (cleaner -> ego -> link
   scaling -> joint selection -> dynamics -> flatten -> StandardScaler via
   FrameWise) on MSR-Action3D (real data if ``SKSOM_DATA`` is set, else
   synthetic sequences of the same size), next to the fit of a first-layer
   SOM on the chain's output (30x30, one update per frame: sksom's
   ``SOMTransformer`` when it exists, also with its default number of
   epochs, and MiniSom's ``train``), and the ratios. "% of SOM" is relative
   to the first SOM listed.
2. With real data only: the ego-frame definitions compared (frame-to-frame
   jitter of the axes, distance of the torso from its mean pose, angle of Z
   to the sensor's vertical, rotation-invariance error).
"""

import os
import time

import numpy as np
from scipy.spatial.transform import Rotation
from sklearn.preprocessing import StandardScaler

from sksom import preprocessing as pre
from sksom.preprocessing._ego import ego_axes
from sksom.skeleton import get_layout
from sksom.utils import as_sequence_batch

N_FRAMES, N_SEQUENCES, REPEATS = 23_478, 567, 3
MSR = get_layout("msr_action3d")


def load_sequences():
    if os.environ.get("SKSOM_DATA"):
        from sksom.datasets import load_msr_action3d

        data = load_msr_action3d(lost_tracking="keep")
        return data.sequences, "MSR-Action3D (real, lost frames kept)"
    rng = np.random.default_rng(0)
    lengths = rng.multinomial(N_FRAMES - N_SEQUENCES, np.full(N_SEQUENCES, 1 / N_SEQUENCES)) + 1
    body = rng.normal(scale=0.3, size=(20, 3))
    return (
        [body + rng.normal(scale=0.02, size=(n, 20, 3)) for n in lengths],
        "synthetic, MSR-Action3D-sized",
    )


def chain_steps():
    return [
        ("LostTrackingInterpolator", pre.LostTrackingInterpolator()),
        ("EgoCentricTransformer", pre.EgoCentricTransformer()),
        ("LinkScaler", pre.LinkScaler()),
        ("JointSelector(n_joints=10)", pre.JointSelector(n_joints=10)),
        ("DynamicsAugmenter(0, 1, 2)", pre.DynamicsAugmenter()),
        ("FrameFlattener", pre.FrameFlattener()),
        ("FrameWise(StandardScaler)", pre.FrameWise(StandardScaler())),
    ]


def best_time(function, repeats=REPEATS):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def time_chain(sequences):
    """Per step: seconds of ``fit_transform`` on the previous step's output, and of
    the computation alone (``_fit`` + ``_transform`` on an already validated batch)."""
    rows, data = [], sequences
    for name, step in chain_steps():
        seconds, output = best_time(lambda: step.fit_transform(data))
        batch = step._validate_sequences(data, reset=True)
        compute, _ = best_time(lambda: (step._fit(batch, None), step._transform(batch)))
        rows.append((name, seconds, compute))
        data = output
    return rows, data


def first_layer_som_fits(features):
    """Seconds of a 30x30 first-layer SOM fit, one update per frame, per implementation."""
    flat = np.concatenate(features)
    fits = []
    try:
        from sksom.maps import SOMTransformer
    except ImportError:
        pass
    else:
        # A first small fit compiles the map's kernels, so that no timing includes it.
        SOMTransformer(30, 30, n_epochs=1, random_state=0).fit(features[:2])
        for n_epochs in (1, SOMTransformer().n_epochs):
            som = SOMTransformer(30, 30, n_epochs=n_epochs, random_state=0)
            seconds = best_time(lambda: som.fit(features), 1)[0]
            fits.append((f"sksom SOMTransformer 30x30, {n_epochs} epoch(s)", seconds))
    from minisom import MiniSom

    minisom = MiniSom(30, 30, flat.shape[1], sigma=3.0, learning_rate=0.5, random_seed=0)
    fits.append(
        (
            f"MiniSom 30x30 train, {len(flat)} updates",
            best_time(lambda: minisom.train(flat, len(flat), random_order=True), 1)[0],
        )
    )
    return fits


def print_speed_table(sequences, source):
    n_frames = sum(len(s) for s in sequences)
    rows, features = time_chain(sequences)
    fits = first_layer_som_fits(features)
    reference = fits[0][1]
    total = sum(row[1] for row in rows)
    compute = sum(row[2] for row in rows)
    print(f"Preprocessing chain on {source}: {len(sequences)} sequences, {n_frames} frames")
    print(
        f"(best of {REPEATS} runs per step; output {features[0].shape[1]} features; "
        "'compute' leaves out validation and containers)"
    )
    print(f"{'step':<40} {'seconds':>9} {'frames/s':>12} {'% of SOM':>9} {'compute s':>10}")
    rows = rows + [("whole chain", total, compute)] + [(name, s, s) for name, s in fits]
    for name, seconds, compute_seconds in rows:
        print(
            f"{name:<40} {seconds:9.4f} {n_frames / seconds:12,.0f} "
            f"{100 * seconds / reference:8.2f}% {compute_seconds:10.4f}"
        )
    for name, seconds in fits:
        print(
            f"ratio chain / {name}: {total / seconds:.4f} "
            f"(compute only {compute / seconds:.4f}; target < 0.05)"
        )
    print()


def axis_jitter(axes, batch):
    """Rotation angle (degrees) between the axes of consecutive frames of a sequence."""
    within = ~batch.first_frame_mask[1:]
    relative = np.einsum("nck,nce->nke", axes[:-1], axes[1:])[within]
    cosine = (np.trace(relative, axis1=1, axis2=2) - 1) / 2
    return np.degrees(np.arccos(np.clip(cosine, -1, 1)))


def z_axis_jitter(axes, batch):
    within = ~batch.first_frame_mask[1:]
    cosine = np.einsum("nc,nc->n", axes[:-1, :, 2], axes[1:, :, 2])[within]
    return np.degrees(np.arccos(np.clip(cosine, -1, 1)))


def shoulder_spread(ego_batch):
    """RMS distance (cm) of the shoulders from their mean position in each sequence."""
    shoulders = ego_batch.frames[:, MSR.indices(["left_shoulder", "right_shoulder"])]
    sums = np.add.reduceat(shoulders, ego_batch.offsets[:-1], axis=0)
    means = sums / ego_batch.lengths[:, None, None]
    distance = np.linalg.norm(shoulders - means[ego_batch.sequence_index], axis=-1)
    return 100 * np.sqrt(np.mean(distance**2))


def invariance_error(ego, sequences):
    rotations = Rotation.random(len(sequences), random_state=0).as_matrix()
    shifts = np.random.default_rng(0).normal(scale=3.0, size=(len(sequences), 3))
    moved = [s @ r.T + t for s, r, t in zip(sequences, rotations, shifts)]
    return max(np.abs(a - b).max() for a, b in zip(ego.transform(sequences), ego.transform(moved)))


def print_ego_table(sequences):
    sequences = pre.LostTrackingInterpolator().fit_transform(sequences)
    batch = as_sequence_batch(sequences)
    origin, left, right = (
        batch.frames[:, MSR.index(j)] for j in ("origin", "left_hip", "right_hip")
    )
    across = (left - right) / np.linalg.norm(left - right, axis=1, keepdims=True)
    off_line = origin - right - np.einsum("nc,nc->n", origin - right, across)[:, None] * across
    print(
        "Hip centre off the hip line: median "
        f"{100 * np.median(np.linalg.norm(off_line, axis=1)):.1f} cm (of which vertical "
        f"{100 * np.median(np.abs(off_line[:, 1])):.1f} cm); hip width median "
        f"{100 * np.median(np.linalg.norm(left - right, axis=1)):.1f} cm"
    )
    print(f"Ego-frame definitions on {batch.n_frames} real frames (after the cleaner):")
    print(
        f"{'definition':<22} {'jitter med/p90 deg':>19} {'Z jitter med/p90':>17} "
        f"{'Z to vertical':>13} {'shoulder rms':>12} {'invariance':>10}"
    )
    definitions = [("thesis", "spine"), *(("robust", up) for up in ("spine", "neck", "head"))]
    for method, up in definitions:
        axes, _ = ego_axes(origin, left, right, batch.frames[:, MSR.index(up)], method=method)
        jitter, z_jitter = axis_jitter(axes, batch), z_axis_jitter(axes, batch)
        vertical = np.degrees(np.arccos(np.clip(np.abs(axes[:, 1, 2]), 0, 1)))
        ego = pre.EgoCentricTransformer(method=method, up=up).fit(sequences)
        spread = shoulder_spread(as_sequence_batch(ego.transform(sequences)))
        name = "thesis" if method == "thesis" else f"robust, up={up}"
        print(
            f"{name:<22} {np.median(jitter):9.2f} / {np.percentile(jitter, 90):6.2f} "
            f"{np.median(z_jitter):8.2f} / {np.percentile(z_jitter, 90):5.2f} "
            f"{np.median(vertical):11.1f}° {spread:9.2f} cm "
            f"{invariance_error(ego, sequences):10.1e}"
        )


def main():
    sequences, source = load_sequences()
    print_speed_table(sequences, source)
    if os.environ.get("SKSOM_DATA"):
        print_ego_table(sequences)
    else:
        print("Ego-frame comparison skipped: it needs the real data (set SKSOM_DATA).")


if __name__ == "__main__":
    main()
