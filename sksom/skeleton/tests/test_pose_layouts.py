"""The pose estimators' layouts against the joint lists and links their projects publish."""

import re

import numpy as np
import pytest

from sksom.skeleton import (
    BODY_25,
    COCO_17,
    H36M_17,
    MEDIAPIPE_POSE,
    MEDIAPIPE_POSE_2D,
    SkeletonLayout,
    get_layout,
)

# The published names, verbatim, in the published order.
COCO_KEYPOINTS = [
    "nose", "left_eye", "right_eye", "left_ear", "right_ear", "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
    "right_hip", "left_knee", "right_knee", "left_ankle", "right_ankle",
]  # fmt: skip
# COCO's "skeleton" field, 1-based.
COCO_SKELETON = [
    (16, 14), (14, 12), (17, 15), (15, 13), (12, 13), (6, 12), (7, 13), (6, 7), (6, 8),
    (7, 9), (8, 10), (9, 11), (2, 3), (1, 2), (1, 3), (2, 4), (3, 5), (4, 6), (5, 7),
]  # fmt: skip
MEDIAPIPE_LANDMARKS = [
    "NOSE", "LEFT_EYE_INNER", "LEFT_EYE", "LEFT_EYE_OUTER", "RIGHT_EYE_INNER", "RIGHT_EYE",
    "RIGHT_EYE_OUTER", "LEFT_EAR", "RIGHT_EAR", "MOUTH_LEFT", "MOUTH_RIGHT",
    "LEFT_SHOULDER", "RIGHT_SHOULDER", "LEFT_ELBOW", "RIGHT_ELBOW", "LEFT_WRIST",
    "RIGHT_WRIST", "LEFT_PINKY", "RIGHT_PINKY", "LEFT_INDEX", "RIGHT_INDEX", "LEFT_THUMB",
    "RIGHT_THUMB", "LEFT_HIP", "RIGHT_HIP", "LEFT_KNEE", "RIGHT_KNEE", "LEFT_ANKLE",
    "RIGHT_ANKLE", "LEFT_HEEL", "RIGHT_HEEL", "LEFT_FOOT_INDEX", "RIGHT_FOOT_INDEX",
]  # fmt: skip
MEDIAPIPE_CONNECTIONS = [
    (0, 1), (1, 2), (2, 3), (3, 7), (0, 4), (4, 5), (5, 6), (6, 8), (9, 10), (11, 12),
    (11, 13), (13, 15), (15, 17), (15, 19), (15, 21), (17, 19), (12, 14), (14, 16),
    (16, 18), (16, 20), (16, 22), (18, 20), (11, 23), (12, 24), (23, 24), (23, 25),
    (24, 26), (25, 27), (26, 28), (27, 29), (28, 30), (29, 31), (30, 32), (27, 31), (28, 32),
]  # fmt: skip
BODY_25_PARTS = [
    "Nose", "Neck", "RShoulder", "RElbow", "RWrist", "LShoulder", "LElbow", "LWrist",
    "MidHip", "RHip", "RKnee", "RAnkle", "LHip", "LKnee", "LAnkle", "REye", "LEye", "REar",
    "LEar", "LBigToe", "LSmallToe", "LHeel", "RBigToe", "RSmallToe", "RHeel",
]  # fmt: skip
BODY_25_PAIRS = [
    (1, 8), (1, 2), (1, 5), (2, 3), (3, 4), (5, 6), (6, 7), (8, 9), (9, 10), (10, 11),
    (8, 12), (12, 13), (13, 14), (1, 0), (0, 15), (15, 17), (0, 16), (16, 18), (14, 19),
    (19, 20), (14, 21), (11, 22), (22, 23), (11, 24),
]  # fmt: skip
H36M_JOINTS = [
    "Hip", "RHip", "RKnee", "RFoot", "LHip", "LKnee", "LFoot", "Spine", "Thorax",
    "Neck/Nose", "Head", "LShoulder", "LElbow", "LWrist", "RShoulder", "RElbow", "RWrist",
]  # fmt: skip
H36M_PARENTS = [-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 9, 8, 11, 12, 8, 14, 15]

# sksom's names for the published ones that its snake_case rule does not give.
RENAMED = {"Hip": "hip_centre", "Neck/Nose": "neck_nose", "MidHip": "mid_hip"}


def _snake_case(name):
    """A published joint name in sksom's spelling: LShoulder -> left_shoulder."""
    if name in RENAMED:
        return RENAMED[name]
    if name.isupper() or name.islower():  # MediaPipe's enum, COCO's names
        return name.lower()
    name = re.sub(r"^L(?=[A-Z])", "left_", re.sub(r"^R(?=[A-Z])", "right_", name))
    return re.sub(r"(?<=[a-z])(?=[A-Z])", "_", name).lower()


PUBLISHED = {
    "coco17": (COCO_17, COCO_KEYPOINTS, [(a - 1, b - 1) for a, b in COCO_SKELETON]),
    "mediapipe_pose": (MEDIAPIPE_POSE, MEDIAPIPE_LANDMARKS, MEDIAPIPE_CONNECTIONS),
    "body25": (BODY_25, BODY_25_PARTS, BODY_25_PAIRS),
    "h36m17": (
        H36M_17,
        H36M_JOINTS,
        [(p, j) for j, p in enumerate(H36M_PARENTS) if p >= 0],
    ),  # fmt: skip
}


@pytest.mark.parametrize("name", PUBLISHED)
def test_joints_are_the_published_ones_in_the_published_order(name):
    layout, joints, _ = PUBLISHED[name]
    assert layout.joints == tuple(_snake_case(j) for j in joints)
    assert get_layout(name) is layout


@pytest.mark.parametrize("name", PUBLISHED)
def test_bones_are_published_links_forming_a_forest_that_spans_each_connected_part(name):
    layout, joints, links = PUBLISHED[name]
    published = {frozenset(link) for link in links}
    bones = {frozenset(bone) for bone in layout.bones.tolist()}
    assert bones <= published
    # A forest: one tree per connected part of the published links, every joint in one.
    parts = _connected_parts(len(joints), links)
    assert len(layout.bones) == layout.n_joints - parts
    assert len(layout.roots) == parts


def _connected_parts(n_joints, links):
    part = list(range(n_joints))

    def find(j):
        while part[j] != j:
            j = part[j]
        return j

    for a, b in links:
        part[find(a)] = find(b)
    return len({find(j) for j in range(n_joints)})


@pytest.mark.parametrize("layout", [COCO_17, MEDIAPIPE_POSE, BODY_25, H36M_17])
def test_roles_and_groups_that_the_steps_use(layout):
    for role in ("origin", "left_hip", "right_hip", "neck", "head", "left_hand", "right_foot"):
        assert layout.has_role(role), role
    for group in ("left_arm", "right_leg", "arms", "legs", "torso", "hands", "extremities"):
        assert len(layout.indices(group)) > 0, group
    left, right = layout.role_joints("left_hip"), layout.role_joints("right_hip")
    assert layout.joints[left[0]] == "left_hip" and layout.joints[right[0]] == "right_hip"


def test_the_hip_centre_of_a_keypoint_skeleton_is_the_midpoint_of_its_hips():
    for layout in (COCO_17, MEDIAPIPE_POSE):
        hips = layout.indices(["left_hip", "right_hip"]).tolist()
        assert layout.role_joints("origin").tolist() == hips
        with pytest.raises(ValueError, match="midpoint of left_hip, right_hip.*role_joints"):
            layout.index("origin")
    assert BODY_25.role_joints("origin").tolist() == [BODY_25.index("mid_hip")]


def test_dimensions_two_d_image_keypoints_three_d_world_joints():
    assert (COCO_17.n_dims, BODY_25.n_dims, MEDIAPIPE_POSE_2D.n_dims) == (2, 2, 2)
    assert (MEDIAPIPE_POSE.n_dims, H36M_17.n_dims) == (3, 3)
    assert MEDIAPIPE_POSE_2D.joints == MEDIAPIPE_POSE.joints
    assert MEDIAPIPE_POSE_2D != MEDIAPIPE_POSE  # the dimension is part of the layout


def test_a_subset_keeps_the_dimension_and_a_midpoint_role_only_with_all_its_joints():
    arms = COCO_17.subset(["left_hip", "right_hip", "left_arm"])
    assert arms.n_dims == 2 and arms.has_role("origin")
    assert not COCO_17.subset(["left_hip", "left_arm"]).has_role("origin")


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(n_dims=4), "n_dims must be 2, 3 or None"),
        (dict(roles={"origin": ("a", "q")}), "unknown joint 'q'"),
        (dict(roles={"origin": ()}), "unknown joint no joint"),
    ],
)
def test_bad_dimensions_and_midpoints_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        SkeletonLayout("bad", ["a", "b"], [None, 0], **kwargs)


def test_check_dims_names_the_layout_and_the_fix():
    COCO_17.check_dims(2, who="x")
    SkeletonLayout.generic(3).check_dims(7, who="x")  # points of any dimension
    with pytest.raises(ValueError, match=r"reader: .* 3 coordinates .* 'coco17' is 2-D"):
        COCO_17.check_dims(3, who="reader")
    assert np.array_equal(H36M_17.role_joints("left_wrist"), [13])
