"""Skeleton layouts: joint names, bones, roles and groups of depth-sensor skeletons."""

from ._builtin import KINECT_V1, KINECT_V2, MSR_ACTION3D, OPENNI
from ._layout import ROLES, SkeletonLayout, available_layouts, get_layout, register_layout

__all__ = [
    "KINECT_V1",
    "KINECT_V2",
    "MSR_ACTION3D",
    "OPENNI",
    "ROLES",
    "SkeletonLayout",
    "available_layouts",
    "get_layout",
    "register_layout",
]
