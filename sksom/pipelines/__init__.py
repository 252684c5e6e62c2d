"""Ready-made pipelines: the SOM hierarchy, the SVM baselines and a published baseline."""

from ._baselines import make_covariance_baseline, make_svm_baseline
from ._chunked import SequencePipeline
from ._distributed import fit_pipeline_distributed, predict_pipeline_distributed
from ._hierarchy import MAP_KINDS, make_action_pipeline
from ._moving_pose import make_moving_pose_baseline
from ._preprocessing import make_preprocessing

__all__ = [
    "MAP_KINDS",
    "SequencePipeline",
    "fit_pipeline_distributed",
    "make_action_pipeline",
    "make_moving_pose_baseline",
    "make_preprocessing",
    "make_covariance_baseline",
    "make_svm_baseline",
    "predict_pipeline_distributed",
]
