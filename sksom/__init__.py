"""sksom: action recognition from 3D skeleton sequences with hierarchical self-organizing maps.

The package follows scikit-learn's conventions: every stage of the architecture
is a transformer or an estimator that works on collections of sequences (see
:mod:`sksom.utils` for the sequence contract) and composes in a
:class:`~sklearn.pipeline.Pipeline`.
"""

from . import datasets, model_selection, skeleton, utils
from .skeleton import SkeletonLayout, get_layout

__version__ = "0.1.0.dev0"

__all__ = [
    "SkeletonLayout",
    "__version__",
    "datasets",
    "get_layout",
    "model_selection",
    "skeleton",
    "utils",
]
