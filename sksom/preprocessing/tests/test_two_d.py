"""2-D keypoints (T, J, 2) through the skeleton steps: the image-plane ego frame and friends."""

import dataclasses

import numpy as np
import pytest

from sksom.pipelines import make_preprocessing
from sksom.preprocessing import (
    DynamicsAugmenter,
    EgoCentricTransformer,
    LinkScaler,
    MovingPoseDescriptor,
)
from sksom.skeleton import COCO_17, MEDIAPIPE_POSE

from ._bodies import MSR, waving_sequences

MSR_2D = dataclasses.replace(MSR, name="msr_2d", n_dims=2)
# COCO joints taken from the MSR body: (COCO joint, MSR joint).
_COCO_FROM_MSR = {
    "nose": "head", "left_eye": "head", "right_eye": "head", "left_ear": "head",
    "right_ear": "head", "left_shoulder": "left_shoulder", "right_shoulder": "right_shoulder",
    "left_elbow": "left_elbow", "right_elbow": "right_elbow", "left_wrist": "left_wrist",
    "right_wrist": "right_wrist", "left_hip": "left_hip", "right_hip": "right_hip",
    "left_knee": "left_knee", "right_knee": "right_knee", "left_ankle": "left_ankle",
    "right_ankle": "right_ankle",
}  # fmt: skip


def projected(sequences):
    """Pinhole image coordinates (x/z, y/z) of bodies in front of a camera, rows running down."""
    return [s[..., :2] / s[..., 2:] * np.array([1.0, -1.0]) for s in sequences]


def coco_keypoints(sequences):
    columns = [MSR.index(_COCO_FROM_MSR[j]) for j in COCO_17.joints]
    return [s[:, columns] for s in projected(sequences)]


def _in_plane(sequences, angle, scale, shift):
    c, s = np.cos(angle), np.sin(angle)
    turn = np.array([[c, -s], [s, c]])
    return [scale * seq @ turn.T + shift for seq in sequences]


@pytest.mark.parametrize("per_sequence", [True, False])
@pytest.mark.parametrize("layout", [MSR_2D, COCO_17], ids=lambda layout: layout.name)
@pytest.mark.parametrize("seed", range(4))
def test_the_image_plane_frame_ignores_rotation_translation_and_scale(per_sequence, layout, seed):
    rng = np.random.default_rng(seed)
    bodies = waving_sequences(3, seed=seed)
    X = projected(bodies) if layout is MSR_2D else coco_keypoints(bodies)
    moved = _in_plane(X, rng.uniform(-np.pi, np.pi), rng.uniform(0.1, 10), rng.normal(size=2))
    ego = EgoCentricTransformer(layout=layout, method="robust", per_sequence=per_sequence)
    out, out_moved = ego.fit_transform(X), ego.transform(moved)
    # Every output coordinate is a few torsos at most; float64 rounding of a few products.
    for a, b in zip(out, out_moved, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-10)


def test_the_image_plane_frame_is_in_torsos_with_the_hips_along_x_and_up_along_y():
    X = coco_keypoints(waving_sequences(2))
    ego = EgoCentricTransformer(layout=COCO_17, method="robust", per_sequence=False)
    for seq in ego.fit_transform(X):
        hips = seq[:, COCO_17.indices(["left_hip", "right_hip"])]
        shoulders = seq[:, COCO_17.indices(["left_shoulder", "right_shoulder"])]
        np.testing.assert_allclose(hips.mean(axis=1), 0, atol=1e-12)  # origin: their midpoint
        np.testing.assert_allclose(hips[:, 0, 1], 0, atol=1e-12)  # the hips on the x axis
        assert np.all(hips[:, 0, 0] > 0)  # the left hip on +x
        neck = shoulders.mean(axis=1)
        np.testing.assert_allclose(np.linalg.norm(neck, axis=1), 1, rtol=1e-12)  # one torso
        assert np.all(neck[:, 1] > 0)  # up is +y whichever way the image's rows run


def test_the_thesis_frame_needs_an_origin_off_the_hip_line():
    world = [np.random.default_rng(0).normal(size=(5, 33, 3))]
    with pytest.raises(ValueError, match="lies on its hip line.*method='robust'"):
        EgoCentricTransformer(layout=MEDIAPIPE_POSE).fit(world)
    steps = dict(make_preprocessing(layout=MEDIAPIPE_POSE))
    assert steps["ego"].method == "robust"
    assert dict(make_preprocessing())["ego"].method == "thesis"  # the MSR default unchanged


def test_moving_pose_centres_2d_keypoints_on_the_midpoint_of_the_hips():
    X = coco_keypoints(waving_sequences(2))
    mp = MovingPoseDescriptor(layout=COCO_17, sigma=None, normalize=False).fit(X)
    assert mp.origin_ == tuple(COCO_17.indices(["left_hip", "right_hip"]).tolist())
    for seq in mp.transform(X):
        hips = seq[:, COCO_17.indices(["left_hip", "right_hip"]), :2]
        np.testing.assert_allclose(hips.mean(axis=1), 0, atol=1e-14)
    assert mp.get_feature_names_out()[:3].tolist() == ["nose_x", "nose_y", "nose_vx"]


def test_link_scaling_and_dynamics_of_2d_keypoints():
    X = coco_keypoints(waving_sequences(3))
    scaler = LinkScaler(layout=COCO_17).fit(X)
    bones = COCO_17.bones
    for seq in scaler.transform(X):
        lengths = np.linalg.norm(seq[:, bones[:, 1]] - seq[:, bones[:, 0]], axis=-1)
        np.testing.assert_allclose(lengths, np.broadcast_to(scaler.lengths_, lengths.shape))
    dynamics = DynamicsAugmenter(orders=(0, 1), layout=COCO_17).fit(X)
    assert dynamics.transform(X)[0].shape[1:] == (17, 4)
    assert dynamics.get_feature_names_out()[:4].tolist() == [
        "nose_x", "nose_y", "nose_vx", "nose_vy"
    ]  # fmt: skip
