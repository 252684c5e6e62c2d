"""Single missing joints (NaN) filled from their own track; a frame without joints stays lost."""

import numpy as np
import pytest

from sksom.preprocessing import LostTrackingInterpolator
from sksom.skeleton import COCO_17, SkeletonLayout
from sksom.utils import mark_missing_joints

from ._bodies import MSR, waving_sequences

ARM = SkeletonLayout("arm", ["shoulder", "elbow", "hand"], [None, 0, 1], n_dims=2)


def _ramp(n_frames=6, n_joints=3, n_dims=2):
    """Every joint moving on its own straight line: linear fills are exact."""
    t = np.arange(n_frames, dtype=np.float64)[:, None, None]
    return 1.0 + t * (1 + np.arange(n_joints * n_dims)).reshape(1, n_joints, n_dims)


@pytest.mark.parametrize("method", ["linear", "nearest", "hold"])
def test_a_missing_joint_comes_from_its_own_track_and_the_rest_stays(method):
    line = _ramp()
    damaged = line.copy()
    damaged[2:4, 1] = np.nan  # the elbow lost for two frames
    cleaner = LostTrackingInterpolator(pose_model=None, layout=ARM, method=method, relative_to=None)
    out = cleaner.fit_transform([damaged])[0]
    np.testing.assert_array_equal(out[:, [0, 2]], line[:, [0, 2]])
    expected = {
        "linear": line[2:4, 1],
        "nearest": line[[1, 4], 1],
        "hold": line[[1, 1], 1],
    }[method]
    np.testing.assert_allclose(out[2:4, 1], expected, rtol=1e-15)
    assert np.isnan(damaged[2, 1]).all(), "the input must not be modified"


def test_hold_is_causal_and_the_start_takes_the_first_value_seen():
    damaged = _ramp()
    damaged[0, 2] = damaged[4:, 2] = np.nan
    cleaner = LostTrackingInterpolator(pose_model=None, layout=ARM, method="hold", relative_to=None)
    out = cleaner.fit_transform([damaged])[0]
    np.testing.assert_array_equal(out[4:, 2], np.repeat(damaged[3:4, 2], 2, axis=0))
    np.testing.assert_array_equal(out[0, 2], damaged[1, 2])


@pytest.mark.parametrize("method", ["linear", "nearest", "hold"])
def test_a_missing_joint_is_carried_by_its_parent_with_its_bone_filled(method):
    rng = np.random.default_rng(0)
    bones = rng.normal(size=(2, 2))  # the arm's two bones, rigid
    shoulder = np.cumsum(rng.normal(size=(8, 2)), axis=0)  # the body moving anyhow
    arm = np.stack([shoulder, shoulder + bones[0], shoulder + bones.sum(axis=0)], axis=1)
    damaged = arm.copy()
    damaged[2:5, 1] = np.nan  # the elbow hidden, then the hand too
    damaged[3:7, 2] = np.nan
    damaged[7, 2] = np.nan  # the hand hidden at the end: only one side
    out = LostTrackingInterpolator(pose_model=None, layout=ARM, method=method).fit_transform(
        [damaged]
    )[0]
    np.testing.assert_allclose(out, arm, rtol=1e-13, atol=1e-13)
    positions = LostTrackingInterpolator(
        pose_model=None, layout=ARM, method=method, relative_to=None
    )
    assert not np.allclose(positions.fit_transform([damaged])[0], arm)


def test_bones_are_filled_from_the_repaired_parent_and_unseen_joints_stay_on_it():
    damaged = _ramp(6, 3, 2)
    damaged[:, 2] = np.nan  # the hand never seen
    damaged[1:3, 1] = np.nan
    out = LostTrackingInterpolator(pose_model=None, layout=ARM, method="hold").fit_transform(
        [damaged]
    )[0]
    bone = damaged[0, 1] - damaged[0, 0]
    np.testing.assert_allclose(out[1:3, 1], damaged[1:3, 0] + bone, rtol=1e-15)
    np.testing.assert_array_equal(out[:, 2], out[:, 1])


def test_a_frame_without_any_joint_is_lost_tracking_and_interpolated_whole():
    line = _ramp()
    damaged = line.copy()
    damaged[2] = np.nan
    damaged[3] = 0.0
    out = LostTrackingInterpolator(pose_model=None, layout=ARM).fit_transform([damaged])[0]
    np.testing.assert_allclose(out, line, rtol=1e-15)


def test_a_joint_never_seen_in_its_sequence_sits_on_its_parent_a_root_on_the_centroid():
    seq = _ramp()
    seq[:, 2] = np.nan  # the hand never seen: on the elbow
    out = LostTrackingInterpolator(pose_model=None, layout=ARM).fit_transform([seq, _ramp()])
    np.testing.assert_array_equal(out[0][:, 2], seq[:, 1])
    np.testing.assert_array_equal(out[1], _ramp())  # the other sequence's hand is its own
    rootless = _ramp()
    rootless[:, 0] = np.nan
    out = LostTrackingInterpolator(pose_model=None, layout=ARM).fit_transform([rootless])[0]
    np.testing.assert_allclose(out[:, 0], rootless[:, 1:].mean(axis=1))


def test_a_sequence_whose_every_frame_is_empty_is_named():
    empty = np.full((4, 3, 2), np.nan)
    with pytest.raises(ValueError, match=r"sequence\(s\) 1 have no good frame"):
        LostTrackingInterpolator(pose_model=None, layout=ARM).fit_transform([_ramp(), empty])


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("method", ["linear", "nearest", "hold"])
@pytest.mark.parametrize("pose_model", [None, "blend"])
def test_random_missing_joints_leave_no_nan_and_good_joints_untouched(seed, method, pose_model):
    rng = np.random.default_rng(seed)
    sequences = waving_sequences(4, seed=seed, min_frames=1)
    damaged = []
    for seq in sequences:
        copy = seq.copy()
        copy[rng.random(seq.shape[:2]) < rng.uniform(0, 0.9)] = np.nan
        damaged.append(copy)
    damaged[0][0] = np.nan  # a lost frame at the start, if the sequence has others
    if len(damaged[0]) == 1:
        damaged[0] = sequences[0].copy()
    out = LostTrackingInterpolator(pose_model=pose_model, method=method).fit_transform(damaged)
    for before, after in zip(damaged, out, strict=True):
        assert np.isfinite(after).all()
        good = np.isfinite(before).all(axis=2)
        np.testing.assert_array_equal(after[good], before[good])


def test_confidences_beside_the_coordinates_or_as_their_last_channel():
    seq = _ramp(4, 17, 2)
    confidence = np.full((4, 17), 0.9)
    confidence[1, 5] = 0.2
    beside = mark_missing_joints([seq], [confidence], min_confidence=0.5)[0]
    assert (
        np.isnan(beside[1, 5]).all() and np.isfinite(np.delete(beside.reshape(-1, 2), 22, 0)).all()
    )
    channel = np.concatenate([seq, confidence[..., None]], axis=2)
    np.testing.assert_array_equal(mark_missing_joints([channel], "last_channel")[0], beside)
    out = LostTrackingInterpolator(pose_model=None, layout=COCO_17).fit_transform([beside])[0]
    np.testing.assert_allclose(out, seq, rtol=1e-15)
    assert np.isfinite(channel).all(), "the input must not be modified"


@pytest.mark.parametrize(
    "args, message",
    [
        (
            ([np.zeros((3, 2, 2))], [np.zeros((3, 3))]),
            r"confidence\[0\] has shape \(3, 3\).*\(3, 2\) expected",
        ),
        (([np.zeros((3, 2, 2))], []), "X has 1 sequences but confidence has 0"),
        (([np.zeros((3, 2, 1))], "last_channel"), "confidence as the last of C >= 2"),
        (([np.zeros((3, 2))], "last_channel"), r"Sequence 0 has shape \(3, 2\)"),
        (([np.zeros((3, 2, 2))], "first_channel"), "'last_channel'; got 'first_channel'"),
    ],
)
def test_bad_confidences_are_named(args, message):
    with pytest.raises(ValueError, match=message):
        mark_missing_joints(*args)


def test_msr_layout_keeps_its_lost_frames_rule():
    seq = waving_sequences(1)[0]
    damaged = seq.copy()
    damaged[1] = 0.0
    out = LostTrackingInterpolator(pose_model=None, layout=MSR).fit_transform([damaged])[0]
    assert np.isfinite(out).all() and not np.any(np.all(out == 0, axis=(1, 2)))
