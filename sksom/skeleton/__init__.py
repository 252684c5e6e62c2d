"""Skeleton layouts: joint names, bones, roles and groups of sensor and pose-estimator skeletons."""

from ._builtin import (
    BODY_25,
    COCO_17,
    H36M_17,
    KINECT_V1,
    KINECT_V2,
    MEDIAPIPE_POSE,
    MEDIAPIPE_POSE_2D,
    MSR_ACTION3D,
    OPENNI,
)
from ._layout import ROLES, SkeletonLayout, available_layouts, get_layout, register_layout

__all__ = [
    "BODY_25",
    "COCO_17",
    "H36M_17",
    "KINECT_V1",
    "KINECT_V2",
    "MEDIAPIPE_POSE",
    "MEDIAPIPE_POSE_2D",
    "MSR_ACTION3D",
    "OPENNI",
    "ROLES",
    "SkeletonLayout",
    "available_layouts",
    "get_layout",
    "register_layout",
]
