"""Flattening of multi-dimensional frames into feature vectors."""

import numpy as np

from ..base import BaseSequenceTransformer, PerFrameMixin, SkeletonMixin
from ..utils._docstrings import fill_doc
from ._common import LAYOUT_CONSTRAINT, SameFeatureNamesMixin

__all__ = ["FrameFlattener"]


@fill_doc
class FrameFlattener(SameFeatureNamesMixin, SkeletonMixin, PerFrameMixin, BaseSequenceTransformer):
    """Flatten every frame ``(J, C)`` into a feature vector ``(J * C,)``, joint by joint.

    sksom's maps flatten trailing frame dimensions themselves; this step is
    for scikit-learn's 2D transformers inside :class:`FrameWise` and for
    readable feature names (``left_hand_x``, ``left_hand_vx``, ...).

    Parameters
    ----------
    layout : str or SkeletonLayout, default=None
        Names the joints of frames that carry no layout; in a pipeline they
        carry the previous step's. The flat output frames carry none.

    %(frame_layout_attributes)s

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import FrameFlattener
    >>> flat = FrameFlattener(layout="msr_action3d").fit([np.zeros((4, 20, 3))])
    >>> flat.transform([np.zeros((4, 20, 3))])[0].shape
    (4, 60)
    >>> flat.get_feature_names_out()[:4].tolist()
    ['right_shoulder_x', 'right_shoulder_y', 'right_shoulder_z', 'left_shoulder_x']
    """

    _frame_ndim = None
    _layout_required = False
    _reads_positions = False  # flattens the derivatives of the dynamics alike

    _parameter_constraints = {"layout": [*LAYOUT_CONSTRAINT, None]}

    def __init__(self, *, layout=None):
        self.layout = layout

    def _transform(self, batch):
        # A view: inside a pipeline the frames are the step before's own array, and no
        # sksom step changes its input in place (a copy was 15 % of the default's
        # preprocessing in predict).
        return batch.with_frames(batch.flat_frames)

    def _output(self, batch):
        # A copy for the caller of transform: the frames may be the caller's own array.
        return batch.with_frames(np.array(batch.flat_frames)).to_container()
