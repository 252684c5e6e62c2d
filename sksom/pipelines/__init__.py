"""Ready-made pipelines: the SOM hierarchy and the SVM baselines on shared preprocessing."""

from ._baselines import make_svm_baseline
from ._hierarchy import MAP_KINDS, make_action_pipeline
from ._preprocessing import make_preprocessing

__all__ = ["MAP_KINDS", "make_action_pipeline", "make_preprocessing", "make_svm_baseline"]
