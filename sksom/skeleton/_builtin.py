"""Built-in skeleton layouts of common depth sensors and datasets.

Joint names are lower-case with underscores; "left" and "right" are as each
dataset names them.
"""

from ._layout import SkeletonLayout, register_layout

__all__ = ["KINECT_V1", "KINECT_V2", "MSR_ACTION3D", "OPENNI"]


def _body_groups(arm, leg, torso):
    """The groups every built-in layout has, from one arm's and one leg's joints.

    ``arm`` and ``leg`` name the joints without their side (``"elbow"``):
    ``left_arm``, ``right_arm``, ``left_leg``, ``right_leg``, their unions
    ``arms`` and ``legs``, the ``torso`` as given, ``hands``, ``feet`` and
    ``extremities``; so attention by group reads the same on every layout.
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
        "hands": ["left_hand", "right_hand"],
        "feet": ["left_foot", "right_foot"],
        "extremities": ["head", "left_hand", "right_hand", "left_foot", "right_foot"],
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

register_layout(MSR_ACTION3D, aliases=("msr", "msr-action3d"))
register_layout(KINECT_V1, aliases=("kinect", "utkinect"))
register_layout(KINECT_V2, aliases=("ntu", "ntu_rgbd"))
register_layout(OPENNI, aliases=("nite",))
