"""Datasets: the real MSR-Action3D, NTU RGB+D and PRECOG loaders, skeleton and pose-estimator file readers, the built-in generators and unsegmented streams built from actions."""

from ._files import load_sequences, save_sequences
from ._generator import make_skeleton_actions
from ._msr import ACTION_SUBSETS, MSR_ACTION_NAMES, load_msr_action3d, subset_name
from ._ntu import (
    NTU_BENCHMARKS,
    NTU_MUTUAL_ACTIONS,
    NTUSkeletons,
    iter_ntu_rgbd,
    load_ntu_rgbd,
    parse_ntu_name,
    read_ntu_skeleton,
    write_ntu_skeleton,
)
from ._object_actions import OBJECT_ACTIONS, make_object_actions
from ._pose_files import read_keypoint_array, read_landmark_csv, read_openpose_folder
from ._precog import PRECOG_ACTION_NAMES, PRECOG_TRAIN_PERSONS, cut_out_actions, load_precog
from ._readers import read_skeleton_file
from ._recordings import read_annotated_recording, read_segments
from ._streams import make_action_stream, reorder_actions
from ._summary import summarize_dataset
from ._transitions import REALISTIC_GAP_SECONDS

__all__ = [
    "ACTION_SUBSETS",
    "MSR_ACTION_NAMES",
    "NTU_BENCHMARKS",
    "NTU_MUTUAL_ACTIONS",
    "OBJECT_ACTIONS",
    "PRECOG_ACTION_NAMES",
    "PRECOG_TRAIN_PERSONS",
    "REALISTIC_GAP_SECONDS",
    "NTUSkeletons",
    "cut_out_actions",
    "iter_ntu_rgbd",
    "load_msr_action3d",
    "load_ntu_rgbd",
    "load_precog",
    "load_sequences",
    "make_action_stream",
    "make_object_actions",
    "make_skeleton_actions",
    "parse_ntu_name",
    "read_annotated_recording",
    "read_keypoint_array",
    "read_landmark_csv",
    "read_ntu_skeleton",
    "read_openpose_folder",
    "read_segments",
    "read_skeleton_file",
    "reorder_actions",
    "save_sequences",
    "subset_name",
    "summarize_dataset",
    "write_ntu_skeleton",
]
