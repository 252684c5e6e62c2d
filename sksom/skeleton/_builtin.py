"""Built-in skeleton layouts of common depth sensors, pose estimators and datasets.

Joint names are lower-case with underscores; "left" and "right" are as each
dataset names them (the person's own left for the pose estimators).

The pose estimators' joint orders are those their projects publish:

- ``coco17``: the 17 keypoints of the COCO keypoint challenge (Lin et al.,
  "Microsoft COCO", ECCV 2014; ``person_keypoints`` of the annotation files,
  cocodataset.org/#format-data), which MMPose, YOLO-pose and most 2-D
  estimators output.
- ``mediapipe_pose`` / ``mediapipe_pose_2d``: MediaPipe Pose's 33 landmarks
  (BlazePose, Bazarevsky et al. 2020; ``PoseLandmark`` and
  ``POSE_CONNECTIONS`` of google/mediapipe), the metric world landmarks and
  the image landmarks.
- ``body25``: OpenPose's BODY_25 (Cao et al., TPAMI 2019; ``doc/02_output.md``
  of CMU-Perceptual-Computing-Lab/openpose), without its "background" part.
- ``h36m17``: the 17 joints of Human3.6M (Ionescu et al., TPAMI 2014) that 3-D
  lifting models use, in the order and tree of VideoPose3D (Pavllo et al.,
  CVPR 2019; ``h36m_skeleton``).
"""

from dataclasses import replace

from ._layout import SkeletonLayout, register_layout


def _body_groups(arm, leg, torso, *, hand="hand", foot="foot", head="head"):
    """The groups every built-in layout has, from one arm's and one leg's joints.

    ``arm`` and ``leg`` name the joints without their side (``"elbow"``):
    ``left_arm``, ``right_arm``, ``left_leg``, ``right_leg``, their unions
    ``arms`` and ``legs``, the ``torso`` as given, ``hands``, ``feet`` and
    ``extremities``; so attention by group reads the same on every layout.
    ``hand``, ``foot`` and ``head`` name the joints that stand for them on a
    skeleton without a hand joint (a pose estimator's wrist).
    """
    limbs = {"arm": arm, "leg": leg}
    groups = {
        f"{side}_{limb}": [f"{side}_{joint}" for joint in joints]
        for limb, joints in limbs.items()
        for side in ("left", "right")
    }
    for limb in limbs:
        groups[f"{limb}s"] = [*groups[f"left_{limb}"], *groups[f"right_{limb}"]]
    return {
        **groups,
        "torso": list(torso),
        "hands": [f"left_{hand}", f"right_{hand}"],
        "feet": [f"left_{foot}", f"right_{foot}"],
        "extremities": [head, f"left_{hand}", f"right_{hand}", f"left_{foot}", f"right_{foot}"],
    }


def _side_roles(hand, foot, head):
    """The roles of the extremities on a skeleton whose hand and foot joints are named so."""
    return {
        "head": head,
        **{f"{side}_hand": f"{side}_{hand}" for side in ("left", "right")},
        **{f"{side}_foot": f"{side}_{foot}" for side in ("left", "right")},
    }


# A pose estimator's skeleton has no hip-centre or neck joint of its own: its hip centre
# is the midpoint of the hips (where a depth sensor's hip centre is, up to its depth
# behind the hip line), its neck the midpoint of the shoulders.
_MIDPOINT_ROLES = {
    "origin": ("left_hip", "right_hip"),
    "neck": ("left_shoulder", "right_shoulder"),
}


# MSR-Action3D was recorded with a Kinect v1: the same limbs.
_KINECT_V1_LIMBS = {
    "arm": ["shoulder", "elbow", "wrist", "hand"],
    "leg": ["hip", "knee", "ankle", "foot"],
}

# The joint tables are laid out by hand, several names a line, so the formatter skips them.
# fmt: off
MSR_ACTION3D = SkeletonLayout(
    "msr_action3d",
    joints=[
        "right_shoulder", "left_shoulder", "neck", "spine", "right_hip",
        "left_hip", "hip_centre", "right_elbow", "left_elbow", "right_wrist",
        "left_wrist", "right_hand", "left_hand", "right_knee", "left_knee",
        "right_ankle", "left_ankle", "right_foot", "left_foot", "head",
    ],
    # Bones of the dataset's README as a tree rooted at the hip centre (joint 7).
    parents=[2, 2, 3, 6, 6, 6, None, 0, 1, 7, 8, 9, 10, 4, 5, 13, 14, 15, 16, 2],
    roles={"origin": "hip_centre"},
    groups=_body_groups(
        **_KINECT_V1_LIMBS,
        torso=["hip_centre", "spine", "neck", "head", "left_hip", "right_hip"],
    ),
)
# fmt: on
"""MSR-Action3D's 20 joints in the order of its files (a Kinect v1, its own joint order)."""

# fmt: off
KINECT_V1 = SkeletonLayout(
    "kinect_v1",
    joints=[
        "hip_centre", "spine", "shoulder_centre", "head", "left_shoulder",
        "left_elbow", "left_wrist", "left_hand", "right_shoulder", "right_elbow",
        "right_wrist", "right_hand", "left_hip", "left_knee", "left_ankle",
        "left_foot", "right_hip", "right_knee", "right_ankle", "right_foot",
    ],
    parents=[None, 0, 1, 2, 2, 4, 5, 6, 2, 8, 9, 10, 0, 12, 13, 14, 0, 16, 17, 18],
    roles={"origin": "hip_centre", "neck": "shoulder_centre"},
    groups=_body_groups(
        **_KINECT_V1_LIMBS,
        torso=["hip_centre", "spine", "shoulder_centre", "head", "left_hip", "right_hip"],
    ),
)
# fmt: on
"""The Kinect v1 SDK's 20 joints (``NUI_SKELETON_POSITION_INDEX`` order); also PRECOG, UTKinect."""

# fmt: off
KINECT_V2 = SkeletonLayout(
    "kinect_v2",
    joints=[
        "spine_base", "spine_mid", "neck", "head", "left_shoulder", "left_elbow",
        "left_wrist", "left_hand", "right_shoulder", "right_elbow", "right_wrist",
        "right_hand", "left_hip", "left_knee", "left_ankle", "left_foot",
        "right_hip", "right_knee", "right_ankle", "right_foot", "spine_shoulder",
        "left_hand_tip", "left_thumb", "right_hand_tip", "right_thumb",
    ],
    parents=[
        None, 0, 20, 2, 20, 4, 5, 6, 20, 8, 9, 10, 0, 12, 13, 14, 0, 16, 17, 18,
        1, 7, 6, 11, 10,
    ],
    roles={"origin": "spine_base", "spine": "spine_mid"},
    groups=_body_groups(
        arm=["shoulder", "elbow", "wrist", "hand", "hand_tip", "thumb"],
        leg=["hip", "knee", "ankle", "foot"],
        torso=[
            "spine_base", "spine_mid", "spine_shoulder", "neck", "head", "left_hip",
            "right_hip",
        ],
    ),
)
# fmt: on
"""The Kinect v2 SDK's 25 joints (``JointType`` order), as in NTU RGB+D."""

# fmt: off
OPENNI = SkeletonLayout(
    "openni",
    joints=[
        "head", "neck", "torso", "left_shoulder", "left_elbow", "left_hand",
        "right_shoulder", "right_elbow", "right_hand", "left_hip", "left_knee",
        "left_foot", "right_hip", "right_knee", "right_foot",
    ],
    parents=[1, 2, None, 1, 3, 4, 1, 6, 7, 2, 9, 10, 2, 12, 13],
    # NITE has no hip centre: the torso joint is its stomach and the way up.
    roles={"origin": "torso"},
    groups=_body_groups(
        arm=["shoulder", "elbow", "hand"],
        leg=["hip", "knee", "foot"],
        torso=["torso", "neck", "head", "left_hip", "right_hip"],
    ),
)
# fmt: on
"""The 15 joints of OpenNI / NITE skeletons, which have no hip centre."""

# fmt: off
COCO_17 = SkeletonLayout(
    "coco17",
    joints=[
        "nose", "left_eye", "right_eye", "left_ear", "right_ear", "left_shoulder",
        "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist",
        "left_hip", "right_hip", "left_knee", "right_knee", "left_ankle", "right_ankle",
    ],
    # COCO's published skeleton has cycles (the torso's four sides, the face's triangle);
    # the tree keeps every limb and the torso's sides from the hips, rooted at the left hip
    # with the right hip on it, and hangs the face from the shoulders through the ears
    # (without the shoulders' link and the eyes' links to each other and to the right of
    # the nose).
    parents=[1, 3, 4, 5, 6, 11, 12, 5, 6, 7, 8, None, 11, 11, 12, 13, 14],
    roles={**_MIDPOINT_ROLES, **_side_roles("wrist", "ankle", "nose")},
    groups=_body_groups(
        arm=["shoulder", "elbow", "wrist"], leg=["hip", "knee", "ankle"],
        torso=["left_shoulder", "right_shoulder", "left_hip", "right_hip"],
        hand="wrist", foot="ankle", head="nose",
    ),
    n_dims=2,
)
# fmt: on
"""COCO's 17 image keypoints (2-D), as MMPose, YOLO-pose and most 2-D estimators give them."""

# fmt: off
MEDIAPIPE_POSE = SkeletonLayout(
    "mediapipe_pose",
    joints=[
        "nose", "left_eye_inner", "left_eye", "left_eye_outer", "right_eye_inner",
        "right_eye", "right_eye_outer", "left_ear", "right_ear", "mouth_left",
        "mouth_right", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
        "left_wrist", "right_wrist", "left_pinky", "right_pinky", "left_index",
        "right_index", "left_thumb", "right_thumb", "left_hip", "right_hip", "left_knee",
        "right_knee", "left_ankle", "right_ankle", "left_heel", "right_heel",
        "left_foot_index", "right_foot_index",
    ],
    # MediaPipe's POSE_CONNECTIONS without the links that close a cycle (shoulder to
    # shoulder, pinky to index, heel to foot index). Its face is not connected to the body:
    # a tree of its own rooted at the nose, and the mouth's two corners another.
    parents=[
        None, 0, 1, 2, 0, 4, 5, 3, 6, None, 9, 23, 24, 11, 12, 13, 14, 15, 16, 15, 16, 15,
        16, None, 23, 23, 24, 25, 26, 27, 28, 27, 28,
    ],
    roles={**_MIDPOINT_ROLES, **_side_roles("wrist", "foot_index", "nose")},
    groups=_body_groups(
        arm=["shoulder", "elbow", "wrist", "pinky", "index", "thumb"],
        leg=["hip", "knee", "ankle", "heel", "foot_index"],
        torso=["left_shoulder", "right_shoulder", "left_hip", "right_hip"],
        hand="wrist", foot="foot_index", head="nose",
    ),
    n_dims=3,
)
# fmt: on
"""MediaPipe Pose's 33 landmarks as its metric 3-D world landmarks."""

MEDIAPIPE_POSE_2D = replace(MEDIAPIPE_POSE, name="mediapipe_pose_2d", n_dims=2)
"""MediaPipe Pose's 33 landmarks in the image (x, y), as its normalised landmarks give them."""

# fmt: off
BODY_25 = SkeletonLayout(
    "body25",
    joints=[
        "nose", "neck", "right_shoulder", "right_elbow", "right_wrist", "left_shoulder",
        "left_elbow", "left_wrist", "mid_hip", "right_hip", "right_knee", "right_ankle",
        "left_hip", "left_knee", "left_ankle", "right_eye", "left_eye", "right_ear",
        "left_ear", "left_big_toe", "left_small_toe", "left_heel", "right_big_toe",
        "right_small_toe", "right_heel",
    ],
    # OpenPose's body part pairs of BODY_25: a tree rooted at the mid hip.
    parents=[
        1, 8, 1, 2, 3, 1, 5, 6, None, 8, 9, 10, 8, 12, 13, 0, 0, 15, 16, 14, 19, 14, 11,
        22, 11,
    ],
    roles={"origin": "mid_hip", **_side_roles("wrist", "big_toe", "nose")},
    groups=_body_groups(
        arm=["shoulder", "elbow", "wrist"],
        leg=["hip", "knee", "ankle", "big_toe", "small_toe", "heel"],
        torso=["mid_hip", "neck", "nose", "left_hip", "right_hip"],
        hand="wrist", foot="big_toe", head="nose",
    ),
    n_dims=2,
)
# fmt: on
"""OpenPose's 25 BODY_25 keypoints in the image (2-D)."""

# fmt: off
H36M_17 = SkeletonLayout(
    "h36m17",
    joints=[
        "hip_centre", "right_hip", "right_knee", "right_foot", "left_hip", "left_knee",
        "left_foot", "spine", "thorax", "neck_nose", "head", "left_shoulder",
        "left_elbow", "left_wrist", "right_shoulder", "right_elbow", "right_wrist",
    ],
    parents=[None, 0, 1, 2, 0, 4, 5, 0, 7, 8, 9, 8, 11, 12, 8, 14, 15],
    roles={"origin": "hip_centre", "neck": "thorax", **_side_roles("wrist", "foot", "head")},
    groups=_body_groups(
        arm=["shoulder", "elbow", "wrist"], leg=["hip", "knee", "foot"],
        torso=["hip_centre", "spine", "thorax", "neck_nose", "head", "left_hip", "right_hip"],
        hand="wrist",
    ),
    n_dims=3,
)
# fmt: on
"""The 17 joints of Human3.6M in 3-D, as 3-D lifting models output them."""

register_layout(MSR_ACTION3D, aliases=("msr", "msr-action3d"))
register_layout(KINECT_V1, aliases=("kinect", "utkinect"))
register_layout(KINECT_V2, aliases=("ntu", "ntu_rgbd"))
register_layout(OPENNI, aliases=("nite",))
register_layout(COCO_17, aliases=("coco", "coco-17", "yolo_pose", "mmpose"))
register_layout(MEDIAPIPE_POSE, aliases=("mediapipe", "blazepose"))
register_layout(MEDIAPIPE_POSE_2D, aliases=("mediapipe_2d",))
register_layout(BODY_25, aliases=("openpose", "body_25"))
register_layout(H36M_17, aliases=("h36m", "human36m"))
