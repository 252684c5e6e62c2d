"""Evaluation: several models under one protocol, tables and figures of the results."""

from ._compare import ModelResult, compare_models, format_results
from ._maps import plot_class_hits, plot_trajectory
from ._plots import plot_confusion_matrix, plot_per_class_accuracy, plot_stream_segments

__all__ = [
    "ModelResult",
    "compare_models",
    "format_results",
    "plot_class_hits",
    "plot_confusion_matrix",
    "plot_per_class_accuracy",
    "plot_stream_segments",
    "plot_trajectory",
]
