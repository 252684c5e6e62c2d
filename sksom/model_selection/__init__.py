"""Model selection: cross-validation splitters of the evaluation protocols."""

from ._split import CrossSubjectSplit, ThesisSplit

__all__ = ["CrossSubjectSplit", "ThesisSplit"]
