"""The depth a 2-D skeleton lost, as its bones' foreshortening shows it."""

from numbers import Real

import numpy as np
from sklearn.utils.validation import check_is_fitted

from ..base import BaseSequenceTransformer, SkeletonMixin
from ..utils._sklearn_compat import Interval
from ._common import LAYOUT_CONSTRAINT, frame_feature_names, row_norms

__all__ = ["ForeshorteningDepth"]


class ForeshorteningDepth(SkeletonMixin, BaseSequenceTransformer):
    """Add to every joint of 2-D keypoints the depth of its bone, from the bone's foreshortening.

    In an image a bone of length ``L`` that points out of the image plane at
    an angle ``theta`` is seen ``L cos(theta)`` long: its projected length
    tells how far it points out of the plane, ``L sin(theta) = sqrt(L**2 -
    l**2)`` for a projected length ``l``, though not whether towards the
    camera or away. The true length of a bone is taken as the longest it is
    seen in its sequence (its ``quantile`` of lengths), as it is once the
    bone crosses the image plane; sequences differ in the person's size and
    distance, which this reference follows. Each joint gets a third
    coordinate: the depth of the bone from its parent, in the units of the
    image coordinates (a root gets 0). The output frames ``(J, 3)`` keep the
    2-D layout (their third value is not a position); put this step after
    the ego-centred frame and before the dynamics.

    The depth does not change when the image is translated, rotated or
    scaled (it is scaled with the image), and it only looks back at the
    frames before in the sequence when ``causal``: online, over the trailing
    context window.

    Parameters
    ----------
    quantile : float, default=1.0
        Quantile of a bone's projected lengths in its sequence taken as its
        true length (1: the longest; lower values resist a few frames where
        the estimator stretched the bone).
    causal : bool, default=False
        Take the reference over the frames up to each frame only (the
        running maximum; ``quantile`` must be 1), as a stream can.
    layout : str, SkeletonLayout or None, default=None
        Layout of frames that carry none; its bones are measured.

    Attributes
    ----------
    n_features_in_ : int
        Number of values of a frame.
    frame_shape_in_ : tuple of int
        ``(n_joints, 2)``.
    layout_in_ : SkeletonLayout
        Layout of the frames seen in ``fit``.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import ForeshorteningDepth
    >>> from sksom.skeleton import SkeletonLayout
    >>> arm = SkeletonLayout("arm", ["shoulder", "hand"], [None, 0], n_dims=2)
    >>> seen = np.array([[[0.0, 0], [5, 0]], [[0, 0], [3, 0]]])  # the arm turns towards us
    >>> ForeshorteningDepth(layout=arm).fit_transform([seen])[0][:, 1]
    array([[5., 0., 0.],
           [3., 0., 4.]])
    """

    _parameter_constraints = {
        "quantile": [Interval(Real, 0, 1, closed="right")],
        "causal": ["boolean"],
        "layout": [*LAYOUT_CONSTRAINT, None],
    }

    def __init__(self, *, quantile=1.0, causal=False, layout=None):
        self.quantile = quantile
        self.causal = causal
        self.layout = layout

    def _fit(self, batch, y):
        if batch.layout.n_dims != 2:
            raise ValueError(
                f"ForeshorteningDepth recovers the depth of 2-D keypoints; layout "
                f"{batch.layout.name!r} is {batch.layout.n_dims}-D, whose depth is measured."
            )
        if self.causal and self.quantile != 1:
            raise ValueError(
                f"causal=True takes the running maximum: quantile must be 1, got {self.quantile}."
            )

    def _transform(self, batch):
        frames = batch.frames
        bones = self.layout_in_.bones  # online batches carry no layout
        lengths = row_norms(frames[:, bones[:, 1]] - frames[:, bones[:, 0]])
        reference = self._reference(lengths, batch.offsets)
        depth = np.zeros(frames.shape[:2], dtype=frames.dtype)
        depth[:, bones[:, 1]] = np.sqrt(np.maximum(reference**2 - lengths**2, 0))
        return batch.with_frames(np.concatenate([frames, depth[..., None]], axis=2))

    def _reference(self, lengths, offsets):
        """Every bone's true length at every frame: from its sequence, or its past in it."""
        reference = np.empty_like(lengths)
        for start, end in zip(offsets[:-1], offsets[1:]):
            seen = lengths[start:end]
            if self.causal:
                reference[start:end] = np.maximum.accumulate(seen, axis=0)
            else:
                reference[start:end] = np.quantile(seen, self.quantile, axis=0)
        return reference

    def get_feature_names_out(self, input_features=None):
        """Names of the output features: every joint's two coordinates, then its ``_depth``.

        Parameters
        ----------
        input_features : array-like of str, default=None
            Input feature names (``joint_x``, ``joint_y`` by default).

        Returns
        -------
        feature_names_out : ndarray of str
        """
        check_is_fitted(self)
        names = frame_feature_names(self, input_features)
        depth = np.array([f"{joint}_depth" for joint in self.layout_in_.joints], dtype=object)
        return np.concatenate([names, depth[:, None]], axis=1).ravel()
