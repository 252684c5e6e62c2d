"""Utilities: the sequence contract and its helpers."""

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
    "offsets_from_lengths",
    "pack_sequences",
    "pad_sequences",
    "sequence_kind",
    "unpack_sequences",
    "unpad_sequences",
]
