"""Repair of frames where the sensor lost track of the body."""

import numpy as np
from sklearn.utils._param_validation import StrOptions

from ..base import BaseSequenceTransformer, SkeletonMixin
from ..utils import lost_frame_mask
from ..utils._sequences import _one_sequence_hint
from ._common import LAYOUT_CONSTRAINT, SameFeatureNamesMixin, nearest_good_frame

__all__ = ["LostTrackingInterpolator"]


class LostTrackingInterpolator(SameFeatureNamesMixin, SkeletonMixin, BaseSequenceTransformer):
    """Replace lost-tracking frames by interpolation from the good frames around them.

    A frame is *lost* when all its values are zero (what depth sensors record
    when they lose the person) or when any value is NaN or inf. Each lost
    frame is rebuilt from the nearest good frames of its own sequence, never
    from a neighbouring sequence: linearly between the good frames before and
    after it, or by copying the nearest good frame (``method="nearest"``, and
    always at the ends of a sequence, where there is only one side).

    Works on any frames: raw skeletons ``(T, J, 3)`` or feature frames
    ``(T, F)``. Put it first in a pipeline, before any step that computes
    with the joint positions.

    Parameters
    ----------
    method : {"linear", "nearest"}, default="linear"
        How lost frames inside a sequence are filled.
    layout : str, SkeletonLayout or None, default="msr_action3d"
        Layout of skeleton frames that carry none (see
        :class:`~sksom.utils.SkeletonSequences`): it names the output
        features (``left_hand_x``) and travels on with the frames, so as the
        first step of a pipeline it gives every later step its layout.
        Feature frames ``(T, F)`` ignore it.

    Attributes
    ----------
    n_features_in_ : int
        Number of values of a frame.
    frame_shape_in_ : tuple of int
        Shape of a frame seen in ``fit``.
    layout_in_ : SkeletonLayout or None
        Layout of the frames seen in ``fit``: the one they carried, else
        ``layout``; the output frames carry it on.

    Raises
    ------
    ValueError
        In ``transform``, naming every sequence that has no good frame at all.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import LostTrackingInterpolator
    >>> seq = np.array([[1.0, 1.0], [0.0, 0.0], [np.nan, 2.0], [4.0, 4.0]])
    >>> LostTrackingInterpolator().fit_transform([seq])[0]
    array([[1., 1.],
           [2., 2.],
           [3., 3.],
           [4., 4.]])
    """

    _ensure_finite = False
    _frame_ndim = None
    _layout_required = False

    _parameter_constraints = {
        "method": [StrOptions({"linear", "nearest"})],
        "layout": [*LAYOUT_CONSTRAINT, None],
    }

    def __init__(self, *, method="linear", layout="msr_action3d"):
        self.method = method
        self.layout = layout

    def look_back(self):
        """One frame, for streams whose lost frames were held before (the online front end).

        A good frame is its own output; a lost last frame would borrow the
        nearest good one, arbitrarily far back, so a caller running this on a
        stream's last frames holds the last good frame over lost ones first.

        Returns
        -------
        n_frames : int
        """
        return 1

    def _transform(self, batch):
        frames = batch.frames
        lost = lost_frame_mask(frames)
        if not lost.any():
            return batch.with_frames(frames.copy())
        previous, following, nearest = nearest_good_frame(~lost, batch.offsets)
        hopeless = np.unique(batch.sequence_index[nearest < 0])
        if hopeless.size:
            shown = ", ".join(map(str, hopeless[:10])) + (", ..." if hopeless.size > 10 else "")
            # One skeleton array (T, J, 3) reads as T sequences of J frames (3,): say so.
            padded = batch.kind == "padded"
            hint = _one_sequence_hint(None, batch.frame_shape, 2) if padded else ""
            raise ValueError(
                f"{type(self).__name__}: sequence(s) {shown} have no good frame (every "
                f"frame is all-zero or non-finite); drop them before cleaning.{hint}"
            )
        repaired = frames.copy()
        repaired[lost] = frames[nearest[lost]]
        if self.method == "linear":
            inside = np.flatnonzero(lost & (previous >= 0) & (following >= 0))
            repaired[inside] = _interpolate(frames, previous[inside], following[inside], inside)
        return batch.with_frames(repaired)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags


def _interpolate(frames, before, after, at):
    """Frames at positions ``at``, linear between the frames ``before`` and ``after``."""
    weight = ((at - before) / (after - before)).astype(frames.dtype)
    weight = weight.reshape((-1,) + (1,) * (frames.ndim - 1))
    return (1 - weight) * frames[before] + weight * frames[after]
