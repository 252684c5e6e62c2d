"""Fitted pipeline steps in the form the online front end runs them.

The recognizer runs every step once per frame, and the public ``transform`` of
a step (sequence contract, ``validate_data``, fitted checks, container round
trip) costs 0.1-0.4 ms a call, far more than one frame's arithmetic. Frames
are validated once where they enter the recognizer; after that each step is
run through its internal per-batch method, on a
:class:`~sksom.utils.SequenceBatch`:

- sksom sequence transformers through ``_transform``;
- a :class:`~sksom.preprocessing.FrameWise` PCA as its projection
  ``(X - mean_) @ components_.T`` (the formula of sklearn's ``PCA``);
- a difference :class:`~sksom.preprocessing.DynamicsAugmenter` followed by
  frame-wise steps only, at the last frame of each window only
  (:class:`LastDifferences`);
- maps through their distances to all units, with the weights transposed
  once here (the map's kernels transpose them at every call, which for one
  frame costs more than the distances) and the automatic activation scale
  computed once (the map recomputes it from all adjacent units every call);
- the labelling layer through its scores of already validated activations.

:func:`lookback` says how many frames of its input, up to the current one,
a step's output at the current frame depends on: this is what lets the
front end run the preprocessing on the last few frames of a context window
instead of all of them.
"""

import numpy as np
from sklearn.decomposition import PCA

from ..base import BaseSequenceTransformer
from ..hierarchy import MapLabelClassifier
from ..maps._base import BaseMap
from ..maps._kernels import squared_distances
from ..preprocessing import (
    DynamicsAugmenter,
    EgoCentricTransformer,
    FrameFlattener,
    FrameWise,
    JointSelector,
    LinkScaler,
    LostTrackingInterpolator,
)
from ..preprocessing._dynamics import _STENCILS, _WINDOWS
from ..preprocessing._ego import ego_axes
from ..utils import SequenceBatch

__all__ = [
    "LastDifferences",
    "WindowEgoFrame",
    "batch_function",
    "is_per_frame",
    "lookback",
    "probability_function",
    "window_rows",
]

# Steps whose output frame depends on its own input frame only. The
# interpolator is one here because lost frames are held before it runs.
_PER_FRAME = (LostTrackingInterpolator, LinkScaler, JointSelector, FrameFlattener, FrameWise)

# Frames a finite difference at the end of a window uses (3-point one-sided).
_DIFFERENCE_FRAMES = 3

_REFERENCE_ROLES = ("origin", "left_hip", "right_hip", "up")


def is_per_frame(step):
    return isinstance(step, _PER_FRAME)


def lookback(step, context):
    """Frames of its input up to the current one that a step's last output depends on.

    Steps not known to look back less see the whole ``context``.
    """
    if is_per_frame(step):
        return 1
    if isinstance(step, DynamicsAugmenter):
        return step.window_length or _DIFFERENCE_FRAMES
    return context


class MapResponses:
    """A fitted map's ``_transform`` with its transposed weights and activation scale
    computed once (the map recomputes both at every call, which for one frame
    costs more than the distances).
    """

    def __init__(self, som):
        self.som = som
        self.weights_t = np.ascontiguousarray(som.weights_.T)
        self.scale = som._activation_scale()

    def __call__(self, batch):
        som = self.som
        frames = np.ascontiguousarray(batch.flat_frames, dtype=np.float64)
        if som.output in ("activation", "distance"):
            return batch.with_frames(som._unit_responses(frames, self.weights_t, self.scale))
        d2 = np.empty((batch.n_frames, self.weights_t.shape[1]))
        squared_distances(frames, self.weights_t, d2)
        # argmin picks the first nearest unit, as the map's own winner search does.
        return batch.with_frames(som._winner_output(np.argmin(d2, axis=1)))


def _pca_projection(pca):
    components_t = pca.components_.T
    centre = pca.mean_.reshape(1, -1) @ components_t
    scale = None
    if pca.whiten:
        scale = np.sqrt(pca.explained_variance_)
        scale[scale < np.finfo(scale.dtype).eps] = np.finfo(scale.dtype).eps

    def project(batch):
        projected = batch.flat_frames @ components_t
        projected -= centre
        if scale is not None:
            projected /= scale
        return batch.with_frames(projected)

    return project


def batch_function(step):
    """``SequenceBatch -> SequenceBatch`` doing what the fitted step's ``transform`` does."""
    if isinstance(step, FrameWise) and isinstance(step.estimator_, PCA):
        return _pca_projection(step.estimator_)
    if isinstance(step, BaseMap):
        return MapResponses(step)
    if isinstance(step, BaseSequenceTransformer):
        return step._transform
    raise TypeError(
        f"The online recognizer runs sksom sequence transformers only before the "
        f"encoder; got {type(step).__name__}."
    )


def probability_function(steps):
    """``table -> class probabilities`` doing what the fitted steps after the encoder do."""
    *middle, last = steps
    functions = [_table_function(step) for step in middle]
    if isinstance(last, MapLabelClassifier):

        def classify(X):
            return last._probabilities(last._scores(X))

    else:
        classify = last.predict_proba

    def predict_proba(X):
        for function in functions:
            X = function(X)
        return classify(X)

    return predict_proba


def _table_function(step):
    if not isinstance(step, BaseMap):
        return step.transform
    responses = MapResponses(step)
    return lambda X: responses(SequenceBatch(X, np.arange(len(X) + 1), "table")).frames


class LastDifferences:
    """A difference-based :class:`~sksom.preprocessing.DynamicsAugmenter` at the last frames.

    Gives the last frame of every sequence of what the step's ``_transform``
    gives, computed there only: the last row of the same finite-difference
    stencils, applied in the same order.
    """

    def __init__(self, dynamics):
        self.dynamics = dynamics
        self.orders = dynamics._checked_orders()

    @staticmethod
    def applies_to(step):
        return isinstance(step, DynamicsAugmenter) and step.window_length is None

    def __call__(self, batch):
        frames, ends = batch.frames, batch.offsets[1:]
        parts = [self._derivative(frames, ends, batch.lengths, order) for order in self.orders]
        return np.concatenate(parts, axis=-1)

    def _derivative(self, frames, ends, lengths, order):
        if order == 0:
            return frames[ends - 1]
        wanted = _WINDOWS[self.dynamics.scheme][order][0]
        width = np.minimum(wanted, lengths)
        derivative = np.zeros((len(ends), *frames.shape[1:]), dtype=frames.dtype)
        for w in np.unique(width):
            if (order, w) not in _STENCILS:
                continue  # too few samples: the derivative stays 0
            sel = width == w
            weights = _STENCILS[(order, w)][w - 1].astype(frames.dtype)
            derivative[sel] = sum(weights[k] * frames[ends[sel] - w + k] for k in range(w))
        if self.dynamics.frame_rate is not None:
            derivative *= frames.dtype.type(self.dynamics.frame_rate**order)
        return derivative


class WindowEgoFrame:
    """A per-sequence ego frame, fixed from the reference joints of a context window.

    :class:`~sksom.preprocessing.EgoCentricTransformer` with
    ``per_sequence=True`` averages the reference joints over the sequence; on
    a context window that is their mean over the window's frames, summed in
    the same order, so the frames in it get the transformer's own output.
    """

    def __init__(self, ego):
        self.ego = ego
        self.joints = np.array([ego.reference_joints_[role] for role in _REFERENCE_ROLES])

    @staticmethod
    def applies_to(step):
        return isinstance(step, EgoCentricTransformer) and step.per_sequence

    def frames(self, prepared, window_starts, positions):
        """Origin ``(m, 3)`` and axes ``(m, 3, 3)`` of each window."""
        lengths = positions - window_starts + 1
        rows = window_rows(window_starts, lengths)
        refs = prepared[rows[:, None], self.joints]
        starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
        means = np.add.reduceat(refs, starts, axis=0) / lengths[:, None, None]
        axes, good = ego_axes(*means.transpose(1, 0, 2), method=self.ego.method)
        axes = np.where(good[:, None, None], axes, np.eye(3, dtype=prepared.dtype))
        return means[:, 0], axes

    @staticmethod
    def apply(frames, origin, axes):
        """Frames in ego frames given per frame: origin ``(n, 3)``, axes ``(n, 3, 3)``."""
        return np.matmul(frames - origin[:, None], axes).astype(frames.dtype, copy=False)


def window_rows(starts, lengths):
    """Concatenated ``arange(start, start + length)`` of every window."""
    offsets = np.concatenate([[0], np.cumsum(lengths)])
    return np.arange(offsets[-1]) - np.repeat(offsets[:-1] - starts, lengths)
