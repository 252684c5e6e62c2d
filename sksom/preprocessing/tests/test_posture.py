"""Posture features: relative joint positions and the moving pose descriptor."""

import itertools

import numpy as np
import pytest

from sksom.preprocessing import (
    LinkScaler,
    MovingPoseDescriptor,
    RelativeJointPositions,
    gaussian_smooth_sequences,
)
from sksom.skeleton import SkeletonLayout
from sksom.utils import as_sequence_batch

from ._bodies import MSR, moved, random_rigid_motion, waving_sequences


@pytest.fixture
def sequences():
    return waving_sequences(5, seed=11, min_frames=2, max_frames=14)


def _transformed(transformer, sequences):
    return np.concatenate(transformer.fit(sequences).transform(sequences))


@pytest.mark.parametrize("kind", ["difference", "distance"])
def test_relative_positions_ignore_where_the_body_stands(kind, sequences):
    rng = np.random.default_rng(0)
    _, shift = random_rigid_motion(rng)
    before = _transformed(RelativeJointPositions(kind=kind), sequences)
    after = _transformed(RelativeJointPositions(kind=kind), moved(sequences, np.eye(3), shift))
    np.testing.assert_allclose(before, after, atol=1e-9)


def test_joint_distances_ignore_rotation_and_differences_turn_with_it(sequences):
    rotation, shift = random_rigid_motion(np.random.default_rng(1))
    turned = moved(sequences, rotation, shift)
    np.testing.assert_allclose(
        _transformed(RelativeJointPositions(kind="distance"), sequences),
        _transformed(RelativeJointPositions(kind="distance"), turned), atol=1e-9,
    )  # fmt: skip
    differences = _transformed(RelativeJointPositions(), sequences).reshape(-1, 190, 3)
    turned_differences = _transformed(RelativeJointPositions(), turned).reshape(-1, 190, 3)
    np.testing.assert_allclose(differences @ rotation.T, turned_differences, atol=1e-9)


def test_relative_positions_hold_every_pair_once(sequences):
    rjp = RelativeJointPositions().fit(sequences)
    frame = sequences[0][0]
    out = rjp.transform([sequences[0]])[0][0].reshape(-1, 3)
    i, j = 7, 12  # right elbow, left hand
    row = np.flatnonzero((rjp.pairs_[:, 0] == i) & (rjp.pairs_[:, 1] == j))[0]
    np.testing.assert_allclose(out[row], frame[i] - frame[j])
    assert len(rjp.pairs_) == len({tuple(p) for p in rjp.pairs_.tolist()}) == 190
    names = RelativeJointPositions(layout=MSR).fit(sequences).get_feature_names_out()
    assert names[3 * row] == "right_elbow-left_hand_x"


def test_relative_positions_need_two_joints():
    with pytest.raises(ValueError, match="at least two joints"):
        RelativeJointPositions().fit([np.zeros((3, 1, 3))])


def test_moving_pose_ignores_where_the_body_stands(sequences):
    rng = np.random.default_rng(2)
    _, shift = random_rigid_motion(rng)
    for origin in ("auto", "centroid", "left_hand"):
        mp = MovingPoseDescriptor(layout=MSR, origin=origin)
        np.testing.assert_allclose(
            _transformed(mp, sequences), _transformed(mp, moved(sequences, np.eye(3), shift)),
            atol=1e-9,
        )  # fmt: skip


def test_moving_pose_turns_with_the_body(sequences):
    rotation, shift = random_rigid_motion(np.random.default_rng(3))
    mp = MovingPoseDescriptor(layout=MSR)
    before = _transformed(mp, sequences).reshape(-1, 20, 9)  # per joint: pose, dP, d2P
    after = _transformed(mp, moved(sequences, rotation, shift)).reshape(-1, 20, 9)
    for part in range(3):
        np.testing.assert_allclose(
            before[..., 3 * part : 3 * part + 3] @ rotation.T,
            after[..., 3 * part : 3 * part + 3], atol=1e-9,
        )  # fmt: skip


def test_moving_pose_origin_is_the_hip_centre_and_sequences_stay_apart(sequences):
    mp = MovingPoseDescriptor(layout=MSR, sigma=None).fit(sequences)
    assert mp.origin_ == MSR.index("hip_centre")
    together = mp.transform(sequences)
    for seq, out in zip(sequences, together):
        np.testing.assert_allclose(mp.transform([seq])[0], out)
        np.testing.assert_allclose(out[:, MSR.index("hip_centre"), :3], 0, atol=1e-12)


def test_normalized_moving_pose_parts_have_unit_norm(sequences):
    out = _transformed(MovingPoseDescriptor(layout=MSR, alpha=1.0, beta=1.0), sequences)
    for part in range(3):
        norms = np.linalg.norm(out[..., 3 * part : 3 * part + 3].reshape(len(out), -1), axis=1)
        np.testing.assert_allclose(norms, 1.0)


def test_moving_pose_of_a_still_pose_has_no_motion(sequences):
    still = [np.repeat(s[:1], len(s), axis=0) for s in sequences]
    out = np.concatenate(MovingPoseDescriptor(layout=MSR).fit(still).transform(still))
    np.testing.assert_allclose(out[..., 3:], 0, atol=1e-12)


def test_moving_pose_weights_scale_velocity_and_acceleration(sequences):
    base = _transformed(MovingPoseDescriptor(alpha=1.0, beta=1.0, origin=None), sequences)
    weighted = _transformed(MovingPoseDescriptor(alpha=0.5, beta=2.0, origin=None), sequences)
    np.testing.assert_allclose(weighted[..., :3], base[..., :3])
    np.testing.assert_allclose(weighted[..., 3:6], 0.5 * base[..., 3:6])
    np.testing.assert_allclose(weighted[..., 6:], 2.0 * base[..., 6:])


def test_moving_pose_without_a_layout_or_roles_centres_on_the_centroid():
    points = SkeletonLayout("points", ["a", "b", "c", "d"], [None, 0, 0, 0])
    seq = np.random.default_rng(4).normal(size=(6, 4, 3))
    for layout in (None, points):
        mp = MovingPoseDescriptor(layout=layout).fit([seq])
        assert mp.origin_ == "centroid"
        np.testing.assert_allclose(mp.transform([seq])[0][:, :, :3].mean(axis=1), 0, atol=1e-12)
    with pytest.raises(ValueError, match="names a joint"):
        MovingPoseDescriptor(origin="hip").fit([seq])


def test_smoothing_keeps_constants_and_never_crosses_sequences():
    rng = np.random.default_rng(5)
    lengths = [1, 2, 7, 3]
    offsets = np.concatenate([[0], np.cumsum(lengths)])
    constants = np.repeat(rng.normal(size=(len(lengths), 2)), lengths, axis=0)
    np.testing.assert_allclose(gaussian_smooth_sequences(constants, offsets, 1.0, 2), constants)
    noisy = rng.normal(size=(offsets[-1], 2))
    smoothed = gaussian_smooth_sequences(noisy, offsets, 1.0, 2)
    for start, stop in itertools.pairwise(offsets):
        alone = gaussian_smooth_sequences(noisy[start:stop], np.array([0, stop - start]), 1.0, 2)
        np.testing.assert_allclose(smoothed[start:stop], alone)
    assert smoothed[offsets[2] : offsets[3]].std() < noisy[offsets[2] : offsets[3]].std()


def test_moving_pose_after_link_scaling_sees_standard_limbs(sequences):
    scaled = LinkScaler(lengths=np.ones(19)).fit_transform(sequences)
    out = (
        MovingPoseDescriptor(layout=MSR, sigma=None, normalize=False).fit(scaled).transform(scaled)
    )
    pose = np.concatenate(out)[..., :3]
    bones = MSR.bones
    np.testing.assert_allclose(
        np.linalg.norm(pose[:, bones[:, 1]] - pose[:, bones[:, 0]], axis=-1), 1.0
    )


@pytest.mark.parametrize("n_frames", [1, 2])
def test_prepared_moving_pose_gives_a_window_the_same_values_in_any_batch(sequences, n_frames):
    """The weighted sums of the prepared step do not depend on the other windows.

    So an online stream gets the same features frame by frame and in chunks; the
    batch mixes windows long enough for the sums with shorter ones.
    """
    prepared = MovingPoseDescriptor(layout=MSR).fit(sequences).prepared()
    windows = [s[-length:] for s in sequences for length in (1, 4, 6, len(s))]
    together = prepared.transform_last(as_sequence_batch(windows), n_frames)
    alone = [prepared.transform_last(as_sequence_batch([w]), n_frames).frames for w in windows]
    np.testing.assert_array_equal(together.frames, np.concatenate(alone))
    np.testing.assert_array_equal(together.lengths, [min(len(w), n_frames) for w in windows])
