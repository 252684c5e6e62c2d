"""Datasets: the real MSR-Action3D loader, skeleton file readers and the built-in generators."""

from ._generator import make_skeleton_actions
from ._msr import ACTION_SUBSETS, MSR_ACTION_NAMES, load_msr_action3d
from ._object_actions import OBJECT_ACTIONS, make_object_actions
from ._readers import read_skeleton_file
from ._summary import summarize_dataset

__all__ = [
    "ACTION_SUBSETS",
    "MSR_ACTION_NAMES",
    "OBJECT_ACTIONS",
    "load_msr_action3d",
    "make_object_actions",
    "make_skeleton_actions",
    "read_skeleton_file",
    "summarize_dataset",
]
