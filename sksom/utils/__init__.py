"""Utilities: the sequence contract and its helpers."""

from ._missing import mark_missing_joints
from ._sequences import (
    MAX_FEATURE_MAGNITUDE,
    SequenceBatch,
    SkeletonArray,
    SkeletonSequences,
    as_sequence_batch,
    carried_layout,
    check_sequences,
    check_targets,
    lost_frame_mask,
    lost_skeleton_frame_mask,
    offsets_from_lengths,
    pack_sequences,
    pad_sequences,
    sequence_kind,
    unpack_sequences,
    unpad_sequences,
)

__all__ = [
    "MAX_FEATURE_MAGNITUDE",
    "SequenceBatch",
    "SkeletonArray",
    "SkeletonSequences",
    "as_sequence_batch",
    "carried_layout",
    "check_sequences",
    "check_targets",
    "lost_frame_mask",
    "lost_skeleton_frame_mask",
    "mark_missing_joints",
    "offsets_from_lengths",
    "pack_sequences",
    "pad_sequences",
    "sequence_kind",
    "unpack_sequences",
    "unpad_sequences",
]
