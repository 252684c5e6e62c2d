"""The preprocessing layer: from raw skeleton sequences to map-ready feature frames.

Every step is a scikit-learn transformer over the sequence contract of
:mod:`sksom.utils`; a typical chain is::

    LostTrackingInterpolator -> EgoCentricTransformer -> LinkScaler
    -> JointSelector -> DynamicsAugmenter -> FrameFlattener
    -> FrameWise(StandardScaler())
"""

from ._clean import LostTrackingInterpolator
from ._dynamics import DynamicsAugmenter, sequence_derivative
from ._ego import EgoCentricTransformer
from ._flatten import FrameFlattener
from ._foreshortening import ForeshorteningDepth
from ._framewise import FrameWise
from ._joints import JointSelector
from ._link import LinkScaler
from ._moving_pose import MovingPoseDescriptor, gaussian_smooth_sequences
from ._relative import RelativeJointPositions, joint_pairs

__all__ = [
    "DynamicsAugmenter",
    "EgoCentricTransformer",
    "FrameFlattener",
    "ForeshorteningDepth",
    "FrameWise",
    "JointSelector",
    "LinkScaler",
    "LostTrackingInterpolator",
    "MovingPoseDescriptor",
    "RelativeJointPositions",
    "gaussian_smooth_sequences",
    "joint_pairs",
    "sequence_derivative",
]
