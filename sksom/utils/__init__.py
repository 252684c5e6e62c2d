"""Utilities: the sequence contract and its helpers."""

from ._sequences import (
    SequenceBatch,
    as_sequence_batch,
    check_sequences,
    pack_sequences,
    pad_sequences,
    sequence_kind,
    unpack_sequences,
    unpad_sequences,
)

__all__ = [
    "SequenceBatch",
    "as_sequence_batch",
    "check_sequences",
    "pack_sequences",
    "pad_sequences",
    "sequence_kind",
    "unpack_sequences",
    "unpad_sequences",
]
