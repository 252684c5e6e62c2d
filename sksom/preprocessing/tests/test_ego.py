import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sksom.preprocessing import EgoCentricTransformer
from sksom.skeleton import SkeletonLayout

from ._bodies import MSR, STANDING, moved, random_rigid_motion, waving_sequences

LEFT_HIP, RIGHT_HIP, ORIGIN, SPINE = (
    MSR.index(j) for j in ("left_hip", "right_hip", "origin", "spine")
)
OPTIONS = [
    {"method": "robust"},
    {"method": "robust", "up": "neck"},
    {"method": "thesis"},
    {"method": "robust", "per_sequence": True},
    {"method": "thesis", "per_sequence": True},
]


@pytest.mark.parametrize("options", OPTIONS)
@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_rotation_and_translation_leave_output_unchanged(options, seed):
    rng = np.random.default_rng(seed)
    sequences = waving_sequences(3, seed=seed % 1000)
    ego = EgoCentricTransformer(**options).fit(sequences)
    expected = ego.transform(sequences)
    result = ego.transform(moved(sequences, *random_rigid_motion(rng)))
    for a, b in zip(result, expected):
        np.testing.assert_allclose(a, b, atol=1e-9)


@pytest.mark.parametrize("options", OPTIONS)
def test_output_is_a_right_handed_rigid_motion_of_the_input(options):
    seq = waving_sequences(1)[0]
    out = EgoCentricTransformer(**options).fit_transform([seq])[0]
    # Distances and the orientation of every joint triple are kept.
    a, b, c = (seq[:, j] - seq[:, ORIGIN] for j in (LEFT_HIP, SPINE, 19))
    ao, bo, co = (out[:, j] - out[:, ORIGIN] for j in (LEFT_HIP, SPINE, 19))
    np.testing.assert_allclose(np.linalg.norm(ao, axis=1), np.linalg.norm(a, axis=1))
    triple = np.einsum("nc,nc->n", np.cross(a, b), c)
    np.testing.assert_allclose(np.einsum("nc,nc->n", np.cross(ao, bo), co), triple, atol=1e-12)


def test_robust_axes_follow_hips_and_spine():
    out = EgoCentricTransformer(method="robust", per_sequence=False).fit_transform(
        waving_sequences(2)
    )
    for seq in out:
        np.testing.assert_allclose(seq[:, ORIGIN], 0, atol=1e-12)
        hips = seq[:, LEFT_HIP] - seq[:, RIGHT_HIP]
        np.testing.assert_allclose(hips[:, [0, 2]], 0, atol=1e-12)
        assert np.all(hips[:, 1] > 0)
        assert np.allclose(seq[:, SPINE, 0], 0) and np.all(seq[:, SPINE, 2] > 0)


def test_thesis_axes_put_the_hip_line_below_the_origin():
    out = EgoCentricTransformer(method="thesis", per_sequence=False).fit_transform(
        waving_sequences(2)
    )
    for seq in out:
        hips = seq[:, [LEFT_HIP, RIGHT_HIP]]
        np.testing.assert_allclose(hips[..., 0], 0, atol=1e-12)
        np.testing.assert_allclose(hips[:, 0, 2], hips[:, 1, 2], atol=1e-12)
        assert np.all(hips[:, 0, 2] < 0)


def test_per_frame_removes_body_motion_and_per_sequence_keeps_it():
    steps = np.linspace(0, 1, 6)[:, None, None] * np.array([0.3, 0.0, -0.4])
    walking = STANDING[None] + steps
    per_frame = EgoCentricTransformer(per_sequence=False).fit_transform([walking])[0]
    np.testing.assert_allclose(per_frame, per_frame[[0]].repeat(6, axis=0), atol=1e-12)
    per_sequence = EgoCentricTransformer(per_sequence=True).fit_transform([walking])[0]
    travelled = np.linalg.norm(per_sequence[-1, ORIGIN] - per_sequence[0, ORIGIN])
    assert travelled == pytest.approx(0.5)


def test_degenerate_frame_reuses_the_nearest_good_frame_axes():
    seq = np.repeat(STANDING[None], 4, axis=0) @ np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0.0]])
    seq = seq.copy()
    seq[2, LEFT_HIP] = seq[2, RIGHT_HIP]  # coincident hips: no Y axis
    seq[3] = 0.0  # lost frame
    out = EgoCentricTransformer(method="robust", per_sequence=False).fit_transform([seq])[0]
    assert np.isfinite(out).all()
    kept = np.setdiff1d(np.arange(20), [LEFT_HIP])
    np.testing.assert_allclose(out[2, kept], out[1, kept], atol=1e-12)
    np.testing.assert_allclose(out[3], 0)


def test_a_lost_reference_joint_at_the_sensor_origin_makes_the_frame_degenerate():
    seq = waving_sequences(1, min_frames=4)[0]
    damaged = seq.copy()
    damaged[1, SPINE] = 0.0
    ego = EgoCentricTransformer(method="robust", per_sequence=False)
    out = ego.fit_transform([seq, damaged])
    axes_of_frame_0 = np.linalg.lstsq(out[0][0] - out[0][0, ORIGIN], seq[0] - seq[0, ORIGIN])[0]
    expected = (damaged[1] - damaged[1, ORIGIN]) @ axes_of_frame_0.T
    np.testing.assert_allclose(out[1][1], expected, atol=1e-9)


def test_sequence_without_any_good_frame_is_only_translated():
    seq = np.repeat(STANDING[None], 3, axis=0).copy()
    seq[:, LEFT_HIP] = seq[:, RIGHT_HIP]
    for per_sequence in (False, True):
        out = EgoCentricTransformer(per_sequence=per_sequence).fit_transform([seq])[0]
        np.testing.assert_allclose(out, seq - seq[:, [ORIGIN]], atol=1e-12)


def test_float32_frames_stay_float32_and_finite():
    seq = waving_sequences(1)[0].astype(np.float32)
    out = EgoCentricTransformer().fit_transform([seq])[0]
    assert out.dtype == np.float32 and np.isfinite(out).all()


def test_up_defaults_to_neck_without_a_spine():
    body = SkeletonLayout(
        "body", ["hip", "left_hip", "right_hip", "neck"], [None, 0, 0, 0], roles={"origin": "hip"}
    )
    frame = np.array([[[0.0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 0, 1]]])
    ego = EgoCentricTransformer(layout=body).fit([frame])
    assert ego.reference_joints_["up"] == 3


def test_clear_errors_for_bad_skeletons():
    seq = waving_sequences(1)[0]
    with pytest.raises(ValueError, match="frames have 19 joints but layout 'msr_action3d'"):
        EgoCentricTransformer().fit([seq[:, :19]])
    with pytest.raises(
        ValueError, match="2 coordinates per joint, but layout .msr_action3d. is 3-D"
    ):
        EgoCentricTransformer().fit([seq[..., :2]])
    no_hips = SkeletonLayout("line", ["a", "b"], [None, 0], roles={"origin": "a"})
    with pytest.raises(ValueError, match="no joint for the role"):
        EgoCentricTransformer(layout=no_hips).fit([np.zeros((2, 2, 3))])
    with pytest.raises(ValueError, match="no joint or role 'chin'"):
        EgoCentricTransformer(up="chin").fit([seq])
    with pytest.raises(ValueError, match="needs skeleton sequences"):
        EgoCentricTransformer().fit(np.zeros((3, 60)))
    fitted = EgoCentricTransformer().fit([seq])
    with pytest.raises(ValueError, match="frames of shape"):
        fitted.transform([seq[:, :19]])


def test_feature_names_name_joints_and_coordinates():
    ego = EgoCentricTransformer().fit(waving_sequences(1))
    names = ego.get_feature_names_out()
    assert names.shape == (60,)
    assert names[[0, 1, 2, 36]].tolist() == [
        "right_shoulder_x", "right_shoulder_y", "right_shoulder_z", "left_hand_x",
    ]  # fmt: skip
