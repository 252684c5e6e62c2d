import re

import numpy as np
import pytest
from scipy.spatial.distance import cdist

from sksom.datasets import ACTION_SUBSETS, MSR_ACTION_NAMES, make_skeleton_actions
from sksom.datasets._actions import ACTIONS
from sksom.skeleton import get_layout
from sksom.utils._testing import needs_data_set

LAYOUT = get_layout("msr_action3d")
LOADER_FIELDS = {
    "sequences", "target", "subject", "execution", "ids", "action_names", "layout",
    "frame_rate", "lost_frames", "skipped", "DESCR",
}  # fmt: skip
EXACT = {"noise": 0.0, "lost_tracking": 0.0}


def _tracked(skeletons):
    return skeletons[np.any(skeletons != 0, axis=(1, 2))]


def _resampled(skeletons, n_frames=20):
    t = np.linspace(0, len(skeletons) - 1, n_frames)
    i = np.minimum(np.floor(t).astype(int), len(skeletons) - 2)
    w = (t - i)[:, None, None]
    return skeletons[i] * (1 - w) + skeletons[i + 1] * w


def _facing_sensor(skeletons):
    """Skeletons turned about the vertical axis so the hips lie along +x."""
    left, right = LAYOUT.index("left_hip"), LAYOUT.index("right_hip")
    hips = np.mean(skeletons[:, left] - skeletons[:, right], axis=0)
    angle = np.arctan2(hips[2], hips[0])
    c, s = np.cos(angle), np.sin(angle)
    return skeletons @ np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]).T


def _baseline_features(sequences, ego_centred):
    features = []
    for skeletons in sequences:
        skeletons = _tracked(skeletons)
        skeletons = skeletons - skeletons[:, [LAYOUT.index("hip_centre")]]
        if ego_centred:
            skeletons = _facing_sensor(skeletons)
        features.append(_resampled(skeletons).ravel())
    return np.array(features)


def cross_subject_1nn_accuracy(data, *, ego_centred=False):
    """1-NN accuracy, train subjects 1, 3, 5, 7, 9, test the others.

    Each sequence is hip-centred (optionally turned to face the sensor), its
    all-zero frames dropped, resampled to 20 frames and flattened.
    """
    features = _baseline_features(data.sequences, ego_centred)
    train = data.subject % 2 == 1
    nearest = cdist(features[~train], features[train]).argmin(axis=1)
    return np.mean(data.target[train][nearest] == data.target[~train])


def _bone_lengths(skeletons):
    bones = LAYOUT.bones
    return np.linalg.norm(skeletons[:, bones[:, 1]] - skeletons[:, bones[:, 0]], axis=-1)


@pytest.fixture(scope="module")
def small():
    return make_skeleton_actions(n_subjects=3, n_repetitions=2, random_state=0)


def test_bunch_has_the_loader_fields_and_consistent_shapes(small):
    assert set(small) >= LOADER_FIELDS
    n = len(small.sequences)
    assert n == 20 * 3 * 2
    for field in ("target", "subject", "execution", "ids", "lost_frames"):
        assert len(small[field]) == n, field
    for skeletons in small.sequences:
        assert skeletons.dtype == np.float64 and skeletons.ndim == 3
        assert skeletons.shape[1:] == (20, 3) and np.isfinite(skeletons).all()
    assert small.layout == LAYOUT
    assert small.skipped == [] and small.frame_rate == 15.0
    assert set(small.subject.tolist()) == {1, 2, 3}
    assert set(small.execution.tolist()) == {1, 2}
    assert small.action_names == MSR_ACTION_NAMES
    assert isinstance(small.DESCR, str) and "ynthetic" in small.DESCR
    assert small.bone_lengths.shape == (3, 20)


def test_ids_agree_with_target_subject_and_execution(small):
    assert len(set(small.ids.tolist())) == len(small.ids)
    rows = zip(small.ids, small.target, small.subject, small.execution, strict=True)
    for seq_id, a, s, e in rows:
        assert re.fullmatch(r"a\d\d_s\d\d_e\d\d", seq_id)
        assert seq_id == f"a{a:02d}_s{s:02d}_e{e:02d}"


def test_return_X_y_gives_the_bunch_sequences_and_target(small):
    X, y = make_skeleton_actions(n_subjects=3, n_repetitions=2, random_state=0, return_X_y=True)
    np.testing.assert_array_equal(y, small.target)
    assert len(X) == len(small.sequences)
    for a, b in zip(X, small.sequences, strict=True):
        np.testing.assert_array_equal(a, b)


def test_same_seed_gives_identical_arrays_and_other_seeds_differ():
    def generate(seed):
        return make_skeleton_actions(n_subjects=2, n_repetitions=1, random_state=seed)

    a, b, c = generate(7), generate(7), generate(8)
    for x, y in zip(a.sequences, b.sequences, strict=True):
        np.testing.assert_array_equal(x, y)
    from_state = generate(np.random.RandomState(7))
    np.testing.assert_array_equal(from_state.sequences[0], a.sequences[0])
    assert any(
        x.shape != z.shape or not np.allclose(x, z)
        for x, z in zip(a.sequences, c.sequences, strict=True)
    )


def test_bone_lengths_are_constant_within_a_subject_and_differ_across_subjects():
    data = make_skeleton_actions(n_subjects=4, n_repetitions=2, random_state=1, **EXACT)
    joints = LAYOUT.bones[:, 1]
    for subject in range(1, 5):
        frames = np.concatenate(
            [s for s, who in zip(data.sequences, data.subject, strict=True) if who == subject]
        )
        measured = _bone_lengths(frames)
        np.testing.assert_allclose(
            measured, np.broadcast_to(data.bone_lengths[subject - 1, joints], measured.shape),
            rtol=1e-9,
        )  # fmt: skip
    true = data.bone_lengths[:, joints]
    distinct = np.abs(true[:, None] - true[None]).max(axis=-1)
    assert np.all(distinct[~np.eye(4, dtype=bool)] > 0.005)


def test_bodies_are_left_right_symmetric():
    data = make_skeleton_actions(n_subjects=3, n_repetitions=1, random_state=2)
    for side in ("hip", "shoulder", "elbow", "wrist", "hand", "knee", "ankle", "foot"):
        np.testing.assert_allclose(
            data.bone_lengths[:, LAYOUT.index(f"left_{side}")],
            data.bone_lengths[:, LAYOUT.index(f"right_{side}")],
        )


def test_noise_is_gaussian_with_the_requested_spread():
    exact = make_skeleton_actions(n_subjects=2, n_repetitions=1, random_state=3, **EXACT)
    noisy = make_skeleton_actions(
        n_subjects=2, n_repetitions=1, random_state=3, noise=0.02, lost_tracking=0
    )
    residual = np.concatenate(noisy.sequences) - np.concatenate(exact.sequences)
    assert residual.std() == pytest.approx(0.02, rel=0.05)
    assert abs(residual.mean()) < 0.002


def test_lost_tracking_frames_are_all_zero_counted_and_only_when_enabled():
    never = make_skeleton_actions(n_subjects=2, n_repetitions=2, random_state=4, lost_tracking=0)
    assert not any(np.any(np.all(s == 0, axis=(1, 2))) for s in never.sequences)
    assert not never.lost_frames.any()

    always = make_skeleton_actions(n_subjects=2, n_repetitions=2, random_state=4, lost_tracking=1)
    for skeletons, n_lost in zip(always.sequences, always.lost_frames, strict=True):
        zero = np.all(skeletons == 0, axis=(1, 2))
        partly_zero = np.any(skeletons == 0, axis=(1, 2))
        assert zero.sum() == n_lost >= 1
        np.testing.assert_array_equal(zero, partly_zero)
        assert len(skeletons) - n_lost >= 2
        # one burst: the lost frames are consecutive
        lost_at = np.flatnonzero(zero)
        assert lost_at[-1] - lost_at[0] + 1 == n_lost

    sometimes = make_skeleton_actions(random_state=4)
    assert 0 < np.count_nonzero(sometimes.lost_frames) < len(sometimes.sequences) / 4


def _hip_centres_and_yaw(data):
    frames = np.concatenate(data.sequences)
    hips = frames[:, LAYOUT.index("left_hip")] - frames[:, LAYOUT.index("right_hip")]
    return frames[:, LAYOUT.index("hip_centre")], np.degrees(np.arctan2(hips[:, 2], hips[:, 0]))


def test_canonical_camera_puts_every_subject_facing_the_sensor_at_a_fixed_place():
    data = make_skeleton_actions(
        n_subjects=3, n_repetitions=1, camera=False, random_state=5, **EXACT
    )
    centre, yaw = _hip_centres_and_yaw(data)
    np.testing.assert_allclose(centre[:, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(centre[:, 2], 2.7)
    np.testing.assert_allclose(yaw, 0.0, atol=1e-9)
    feet = LAYOUT.indices(["left_ankle", "right_ankle", "feet"])
    feet = np.concatenate(data.sequences)[:, feet, 1]
    np.testing.assert_allclose(feet.min(axis=1), -1.0)


def test_random_camera_moves_and_turns_the_subject_rigidly():
    canonical = make_skeleton_actions(
        n_subjects=3, n_repetitions=2, camera=False, random_state=6, **EXACT
    )
    seen = make_skeleton_actions(n_subjects=3, n_repetitions=2, random_state=6, **EXACT)
    centre, yaw = _hip_centres_and_yaw(seen)
    assert centre[:, 2].std() > 0.1 and centre[:, 0].std() > 0.03
    assert centre[:, 2].min() > 2.0 and centre[:, 2].max() < 3.5
    assert yaw.std() > 5.0
    # Only the camera differs: distances between joints are the same.
    for a, b in zip(canonical.sequences, seen.sequences, strict=True):
        assert not np.allclose(a, b)
        np.testing.assert_allclose(
            np.linalg.norm(a[:, :, None] - a[:, None], axis=-1),
            np.linalg.norm(b[:, :, None] - b[:, None], axis=-1),
            atol=1e-12,
        )


def test_sequence_lengths_vary_with_speed_like_msr_action3d():
    data = make_skeleton_actions(random_state=7)
    lengths = np.array([len(s) for s in data.sequences])
    assert 30 <= np.median(lengths) <= 50
    assert lengths.min() >= 10 and lengths.max() <= 120
    for action in np.unique(data.target):
        assert len(np.unique(lengths[data.target == action])) > 1

    fixed = make_skeleton_actions(n_subjects=2, variation=0, random_state=7)
    fixed_lengths = np.array([len(s) for s in fixed.sequences])
    for action in np.unique(fixed.target):
        expected = round(ACTIONS[action].duration * 15)
        assert set(fixed_lengths[fixed.target == action].tolist()) == {expected}

    faster = make_skeleton_actions(n_subjects=2, variation=0, frame_rate=30, random_state=7)
    ratio = np.array([len(s) for s in faster.sequences]) / fixed_lengths
    np.testing.assert_allclose(ratio, 2.0, atol=0.05)


def test_without_variation_every_subject_performs_identically():
    data = make_skeleton_actions(
        n_subjects=3, n_repetitions=2, variation=0, camera=False, random_state=8, **EXACT
    )
    for action in np.unique(data.target):
        first, *others = [
            s for s, a in zip(data.sequences, data.target, strict=True) if a == action
        ]
        for other in others:
            np.testing.assert_allclose(other, first)


def test_every_action_is_distinct_and_moves():
    data = make_skeleton_actions(n_subjects=1, n_repetitions=1, variation=0, camera=False, **EXACT)
    features = _baseline_features(data.sequences, ego_centred=False).reshape(20, 20, -1, 3)
    motion = np.linalg.norm(features - features[:, :1], axis=-1).max(axis=(1, 2))
    assert np.all(motion > 0.2)
    gaps = cdist(features.reshape(20, -1), features.reshape(20, -1)) / np.sqrt(20 * 20)
    assert np.all(gaps[~np.eye(20, dtype=bool)] > 0.02)


def test_one_arm_actions_move_the_arm_msr_action3d_calls_left():
    data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions="set1", random_state=9)
    for skeletons in data.sequences:
        skeletons = _tracked(skeletons)
        skeletons = skeletons - skeletons[:, [LAYOUT.index("hip_centre")]]
        spread = skeletons.std(axis=0).sum(axis=-1)
        assert spread[LAYOUT.index("left_hand")] > 2 * spread[LAYOUT.index("right_hand")]


@pytest.mark.parametrize(
    ("actions", "expected"),
    [
        (None, list(range(1, 21))),
        ("AS1", list(ACTION_SUBSETS["AS1"])),
        ([5, 1, 5], [1, 5]),
        (["bend", "draw x", 2], [2, 7, 13]),
        (np.array([20, 19]), [19, 20]),
    ],
)
def test_actions_are_chosen_by_subset_number_or_name(actions, expected):
    data = make_skeleton_actions(n_subjects=1, n_repetitions=1, actions=actions, random_state=0)
    assert data.target.tolist() == expected
    assert sorted(data.action_names) == expected


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"n_subjects": 0}, "n_subjects"),
        ({"n_repetitions": 1.5}, "n_repetitions"),
        ({"frame_rate": 0}, "frame_rate"),
        ({"noise": -0.1}, "noise"),
        ({"lost_tracking": 1.5}, "lost_tracking"),
        ({"variation": -1}, "variation"),
        ({"camera": "yes"}, "camera"),
        ({"random_state": "seed"}, "random_state"),
        ({"actions": [21]}, "Unknown action 21"),
        ({"actions": ["moonwalk"]}, "Unknown action 'moonwalk'"),
        ({"actions": [True]}, "Unknown action True"),
        ({"actions": "AS9"}, "Unknown action subset 'AS9'"),
        ({"actions": []}, "empty"),
    ],
)
def test_bad_parameters_raise_clear_errors(params, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        make_skeleton_actions(**{"n_subjects": 1, "n_repetitions": 1, **params})


def test_cross_subject_nearest_neighbour_is_realistically_hard():
    """Clearly above chance (5%), clearly below 100%; the camera makes it harder."""
    raw, ego = [], []
    for seed in range(3):
        data = make_skeleton_actions(random_state=seed)
        raw.append(cross_subject_1nn_accuracy(data))
        ego.append(cross_subject_1nn_accuracy(data, ego_centred=True))
    assert 0.5 <= np.mean(raw) <= 0.85
    assert np.mean(ego) > np.mean(raw) + 0.02
    assert all(e >= r for r, e in zip(raw, ego, strict=True))


@needs_data_set("msr_action3d")
def test_bodies_and_lengths_resemble_the_real_recordings():
    from sksom.datasets import load_msr_action3d

    real = load_msr_action3d(actions=[1, 10, 13, 16])
    generated = make_skeleton_actions(actions=[1, 10, 13, 16], random_state=0)

    def summary(data):
        frames = np.concatenate([_tracked(s) for s in data.sequences])
        lengths = np.array([len(s) for s in data.sequences])
        return np.median(_bone_lengths(frames), axis=0), np.median(lengths), frames

    real_bones, real_length, real_frames = summary(real)
    bones, length, frames = summary(generated)
    np.testing.assert_allclose(bones, real_bones, rtol=0.15)
    assert length == pytest.approx(real_length, rel=0.25)
    hip = LAYOUT.index("hip_centre")
    np.testing.assert_allclose(
        np.median(frames[:, hip], axis=0), np.median(real_frames[:, hip], axis=0), atol=0.15
    )
