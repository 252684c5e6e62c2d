"""The compiled preprocessing steps give the straightforward numpy formulas' values.

The references below are the formulas the steps computed before their
kernels: every quantity an array of all frames. The kernels must give the
same values to rounding, for every sequence length (shorter and longer than
the smoothing and difference windows), both float dtypes, skeleton and
feature frames, still poses and lost (all-zero) frames.
"""

import numpy as np
import pytest

from sksom.preprocessing import (
    LinkScaler,
    MovingPoseDescriptor,
    gaussian_smooth_sequences,
    sequence_derivative,
)
from sksom.utils import as_sequence_batch, offsets_from_lengths

from ._bodies import MSR, waving_sequences

TOLERANCE = {np.float64: 1e-12, np.float32: 2e-5}


def reference_smooth(frames, offsets, sigma, radius):
    lengths = np.diff(offsets)
    starts, ends = np.repeat(offsets[:-1], lengths), np.repeat(offsets[1:], lengths)
    index = np.arange(len(frames))
    trailing = (1,) * (frames.ndim - 1)
    total = np.zeros_like(frames)
    weight_sum = np.zeros(len(frames), dtype=frames.dtype)
    for shift in range(-radius, radius + 1):
        source = index + shift
        inside = (source >= starts) & (source < ends)
        weight = np.where(inside, np.exp(-0.5 * (shift / sigma) ** 2), 0.0).astype(frames.dtype)
        total += weight.reshape(-1, *trailing) * frames[np.where(inside, source, index)]
        weight_sum += weight
    return total / weight_sum.reshape(-1, *trailing)


def reference_moving_pose(frames, offsets, *, origin, sigma, radius, normalize, alpha, beta):
    if origin == "centroid":
        frames = frames - frames.mean(axis=1, keepdims=True)
    elif origin is not None:
        frames = frames - frames[:, [origin]]
    pose = frames if sigma is None else reference_smooth(frames, offsets, sigma, radius)
    parts = [
        pose, 2 * sequence_derivative(pose, offsets, 1), 4 * sequence_derivative(pose, offsets, 2)
    ]  # fmt: skip
    if normalize:
        norms = [np.sqrt((part.reshape(len(part), -1) ** 2).sum(axis=1)) for part in parts]
        floor = np.sqrt(np.finfo(frames.dtype).eps) * norms[0]
        parts = [_unit(part, norm, floor) for part, norm in zip(parts, norms)]
    parts[1] = parts[1] * frames.dtype.type(alpha)
    parts[2] = parts[2] * frames.dtype.type(beta)
    return np.concatenate(parts, axis=-1)


def _unit(part, norm, floor):
    scale = np.divide(1.0, norm, out=np.zeros_like(norm), where=norm > floor)
    return part * scale.reshape(-1, *(1,) * (part.ndim - 1))


def reference_link_scaling(frames, lengths):
    """Root position plus the stretched bone vectors on the path from the root to each joint."""
    bones = MSR.bones
    vectors = frames[:, bones[:, 1]] - frames[:, bones[:, 0]]
    norms = np.sqrt((vectors**2).sum(axis=-1))
    lengths = lengths.astype(frames.dtype)
    stretch = np.divide(lengths, norms, out=np.zeros_like(norms), where=norms > 0)
    stretched = vectors * stretch[..., None]
    return frames[:, MSR.tree_roots()] + np.einsum("jb,nbc->njc", _bone_paths(bones), stretched)


def _bone_paths(bones):
    """(J, B): 1 where bone b lies on the path from the root to joint j."""
    paths = np.zeros((MSR.n_joints, len(bones)))
    for joint in range(MSR.n_joints):
        node = joint
        while MSR.parents[node] >= 0:
            paths[joint, bones[:, 1] == node] = 1.0
            node = MSR.parents[node]
    return paths


def sequences_of_every_length(dtype, max_length=8, seed=0):
    """One waving body per length 1..max_length, a still pose and one with lost frames."""
    rng = np.random.default_rng(seed)
    sequences = [
        waving_sequences(1, seed=int(rng.integers(1000)), min_frames=n, max_frames=n)[0]
        for n in range(1, max_length + 1)
    ]
    sequences.append(np.repeat(sequences[-1][:1], 5, axis=0))  # no motion at all
    lost = sequences[-2].copy()
    lost[[0, 3]] = 0.0  # lost tracking, before cleaning: all-zero frames
    sequences.append(lost)
    return [s.astype(dtype) for s in sequences]


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("origin", ["auto", "centroid", None])
@pytest.mark.parametrize("sigma, radius", [(1.0, 2), (2.0, 4), (None, 2)])
@pytest.mark.parametrize("normalize", [True, False])
def test_moving_pose_equals_the_numpy_formulas(dtype, origin, sigma, radius, normalize):
    sequences = sequences_of_every_length(dtype, max_length=radius + 4)
    params = {"sigma": sigma, "radius": radius, "normalize": normalize, "alpha": 0.7, "beta": 0.3}
    mp = MovingPoseDescriptor(layout=MSR, origin=origin, **params).fit(sequences)
    batch = as_sequence_batch(sequences)
    expected = reference_moving_pose(
        batch.frames, batch.offsets, origin=mp.origin_, **params
    )  # fmt: skip
    out = np.concatenate(mp.transform(sequences))
    assert out.dtype == dtype
    np.testing.assert_allclose(out, expected, rtol=TOLERANCE[dtype], atol=TOLERANCE[dtype])


@pytest.mark.parametrize("sigma, radius", [(1.0, 2), (0.5, 1), (0.2, 1), (3.0, 6), (1.7, 3)])
def test_moving_pose_default_radius_is_two_sigma(sigma, radius):
    """Without a radius the Gaussian's window is two sigma wide on each side, rounded (at
    least one frame): the paper's five frames at sigma 1, wider when sigma is tuned; the
    look-back of the online path widens with it."""
    sequences = sequences_of_every_length(np.float64, max_length=radius + 4)
    default = MovingPoseDescriptor(layout=MSR, sigma=sigma).fit(sequences)
    given = MovingPoseDescriptor(layout=MSR, sigma=sigma, radius=radius).fit(sequences)
    for out, expected in zip(default.transform(sequences), given.transform(sequences)):
        np.testing.assert_array_equal(out, expected)
    assert default.look_back() == given.look_back()
    assert MovingPoseDescriptor(sigma=None).look_back() < default.look_back()


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_moving_pose_of_feature_frames_equals_the_numpy_formulas(dtype):
    sequences = [s.reshape(len(s), -1)[:, :7] for s in sequences_of_every_length(dtype)]
    mp = MovingPoseDescriptor().fit(sequences)
    batch = as_sequence_batch(sequences)
    expected = reference_moving_pose(
        batch.frames, batch.offsets, origin=None, sigma=1.0, radius=2, normalize=True,
        alpha=0.75, beta=0.6,
    )  # fmt: skip
    np.testing.assert_allclose(
        np.concatenate(mp.transform(sequences)), expected, rtol=TOLERANCE[dtype],
        atol=TOLERANCE[dtype],
    )  # fmt: skip


def test_moving_pose_of_a_collection_is_that_of_its_parts():
    """Sequences are independent: chunks of a collection (as a SequencePipeline cuts them)
    give the same frames bit for bit."""
    sequences = sequences_of_every_length(np.float64)
    mp = MovingPoseDescriptor(layout=MSR).fit(sequences)
    whole = np.concatenate(mp.transform(sequences))
    for cut in (1, 4, 7):
        parts = mp.transform(sequences[:cut]) + mp.transform(sequences[cut:])
        np.testing.assert_array_equal(np.concatenate(parts), whole)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("shape", [(), (3,), (4, 3)])
def test_gaussian_smoothing_equals_the_numpy_formula(dtype, shape):
    rng = np.random.default_rng(1)
    offsets = offsets_from_lengths([1, 2, 3, 5, 9])
    frames = rng.normal(size=(offsets[-1], *shape)).astype(dtype)
    for sigma, radius in [(1.0, 1), (1.5, 3), (0.5, 6)]:
        out = gaussian_smooth_sequences(frames, offsets, sigma, radius)
        assert out.shape == frames.shape and out.dtype == dtype
        expected = reference_smooth(frames, offsets, sigma, radius)
        np.testing.assert_allclose(out, expected, rtol=TOLERANCE[dtype], atol=TOLERANCE[dtype])


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_link_scaling_equals_the_numpy_formula(dtype):
    sequences = sequences_of_every_length(dtype)
    on_its_parent = sequences[3].copy()
    on_its_parent[:, MSR.bones[4, 1]] = on_its_parent[:, MSR.bones[4, 0]]  # a zero-length bone
    sequences.append(on_its_parent)
    scaler = LinkScaler().fit(sequences)
    frames = np.concatenate(sequences)
    out = np.concatenate(scaler.transform(sequences))
    assert out.dtype == dtype
    expected = reference_link_scaling(frames, scaler.lengths_)
    np.testing.assert_allclose(out, expected, rtol=TOLERANCE[dtype], atol=TOLERANCE[dtype])
    assert np.isfinite(out).all()
