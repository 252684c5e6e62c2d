"""The depth of 2-D keypoints' bones from their foreshortening."""

import dataclasses

import numpy as np
import pytest

from sksom.preprocessing import ForeshorteningDepth
from sksom.skeleton import SkeletonLayout

from ._bodies import MSR, waving_sequences

MSR_2D = dataclasses.replace(MSR, name="msr_2d", n_dims=2)
ARM = SkeletonLayout("arm", ["shoulder", "elbow", "hand"], [None, 0, 1], n_dims=2)
# Every output value is a few bone lengths at most; a few float64 roundings of them.
ATOL = 1e-10


def _turning_arm(n_frames=30, seed=0):
    """A rigid arm seen from the front (x, y of 3-D points), both bones crossing the image
    plane in some frame; and the true depth of every bone in every frame."""
    rng = np.random.default_rng(seed)
    lengths = rng.uniform(0.5, 2.0, size=2)
    tilt = np.linspace(-1.2, 1.4, n_frames)[:, None] * rng.uniform(0.5, 1.0, size=2)
    tilt -= tilt[rng.integers(n_frames, size=2), [0, 1]]  # in the image plane in some frame
    turn = rng.uniform(-np.pi, np.pi, size=(n_frames, 2))  # the bone's direction in the image
    bones = lengths * np.stack(
        [np.cos(tilt) * np.cos(turn), np.cos(tilt) * np.sin(turn), np.sin(tilt)], axis=-1
    ).transpose(2, 0, 1)  # (3, T, 2): x, y, z of every bone
    shoulder = rng.normal(size=(n_frames, 3))
    joints = np.stack([shoulder, shoulder + bones[:, :, 0].T, shoulder + bones.sum(axis=2).T], 1)
    return joints[..., :2], np.abs(bones[2])


def _in_plane(sequences, angle, scale, shift):
    c, s = np.cos(angle), np.sin(angle)
    return [scale * seq @ np.array([[c, -s], [s, c]]).T + shift for seq in sequences]


def test_the_depth_of_a_bone_is_what_its_foreshortening_hides():
    seen, depth = _turning_arm()
    out = ForeshorteningDepth(layout=ARM).fit_transform([seen])[0]
    np.testing.assert_array_equal(out[..., :2], seen)  # the image coordinates stay
    np.testing.assert_array_equal(out[:, 0, 2], 0)  # a root has no bone
    np.testing.assert_allclose(out[:, 1:, 2], depth, atol=ATOL)


@pytest.mark.parametrize("causal", [False, True])
@pytest.mark.parametrize("seed", range(4))
def test_the_depth_ignores_the_image_planes_rotation_and_translation_and_scales_with_it(
    causal, seed
):
    rng = np.random.default_rng(seed)
    X = [s[..., :2] for s in waving_sequences(3, seed=seed)]
    scale = rng.uniform(0.1, 10)
    moved = _in_plane(X, rng.uniform(-np.pi, np.pi), scale, rng.normal(size=2))
    step = ForeshorteningDepth(layout=MSR_2D, causal=causal).fit(X)
    for a, b in zip(step.transform(X), step.transform(moved), strict=True):
        np.testing.assert_allclose(scale * a[..., 2], b[..., 2], atol=ATOL * scale)


def test_causal_depth_reads_no_later_frame():
    seen, _ = _turning_arm()
    step = ForeshorteningDepth(layout=ARM, causal=True).fit([seen])
    later = seen.copy()
    later[20:] *= 3.0  # the arm stretched later on
    np.testing.assert_array_equal(step.transform([seen])[0][:20], step.transform([later])[0][:20])
    whole = ForeshorteningDepth(layout=ARM).fit([seen])
    assert not np.array_equal(whole.transform([seen])[0][:20], whole.transform([later])[0][:20])


@pytest.mark.parametrize("quantile", [1.0, 0.9, 0.5])
def test_the_depth_is_finite_and_not_negative_even_for_bones_of_length_zero(quantile):
    X = [s[..., :2] for s in waving_sequences(3, seed=1)]
    X[0][:, 2] = X[0][:, 3]  # a joint on another: some bones of length zero
    for seq in ForeshorteningDepth(layout=MSR_2D, quantile=quantile).fit_transform(X):
        assert np.isfinite(seq).all() and (seq[..., 2] >= 0).all()


def test_the_depth_is_named_per_joint():
    step = ForeshorteningDepth(layout=ARM).fit([_turning_arm()[0]])
    names = step.get_feature_names_out()
    assert names[:3].tolist() == ["shoulder_x", "shoulder_y", "shoulder_depth"]


def test_depth_that_is_measured_or_a_causal_quantile_is_an_error():
    with pytest.raises(ValueError, match="layout 'msr_action3d' is 3-D, whose depth is measured"):
        ForeshorteningDepth(layout=MSR).fit(waving_sequences(1))
    with pytest.raises(ValueError, match="quantile must be 1"):
        ForeshorteningDepth(layout=ARM, causal=True, quantile=0.9).fit([_turning_arm()[0]])
