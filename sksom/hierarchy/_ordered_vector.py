"""Ordered vector representation: a trajectory of winners as one fixed-length pattern."""

from numbers import Integral

import numpy as np

from ..base import BaseSequenceEncoder
from ..utils import SequenceBatch, offsets_from_lengths
from ..utils._search_space import Categorical
from ..utils._sklearn_compat import Interval, StrOptions

__all__ = ["OrderedVectorEncoder", "key_activations"]


def key_activations(batch):
    """Merge consecutive repeats of every trajectory into its key activations.

    A frame is a key activation when it differs from the frame before it in
    the same sequence; the first frame of every sequence always is. A unit may
    recur later in the trajectory.

    Parameters
    ----------
    batch : SequenceBatch
        Trajectories, e.g. winner grid coordinates ``(T_i, 2)``.

    Returns
    -------
    keys : SequenceBatch
        The key activations of every sequence, same kind as ``batch``.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import as_sequence_batch
    >>> from sksom.hierarchy import key_activations
    >>> path = np.array([[0, 0], [0, 0], [1, 0], [1, 0], [0, 0]])
    >>> key_activations(as_sequence_batch([path])).frames.tolist()
    [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]
    """
    flat = batch.flat_frames
    changed = np.ones(batch.n_frames, dtype=bool)
    changed[1:] = np.any(flat[1:] != flat[:-1], axis=1)
    is_key = changed | batch.first_frame_mask
    counts = np.add.reduceat(is_key.astype(np.int64), batch.offsets[:-1])
    return SequenceBatch(batch.frames[is_key], offsets_from_lengths(counts), batch.kind)


def resample_by_arc_length(keys, n_points):
    """Points at equal arc-length spacing along every sequence's polyline.

    Parameters
    ----------
    keys : SequenceBatch
        Key activations (consecutive points differ).
    n_points : int
        Points per sequence; the first and last key are always kept. A
        sequence of a single key repeats it.

    Returns
    -------
    points : ndarray of shape (n_sequences, n_points, n_features)
    """
    points = keys.flat_frames
    lengths = keys.lengths
    starts = keys.offsets[:-1]
    step = np.zeros(keys.n_frames)
    step[1:] = np.linalg.norm(points[1:] - points[:-1], axis=1)
    step[starts] = 0.0
    arc = np.cumsum(step)
    arc -= np.repeat(arc[starts], lengths)  # arc length from each sequence's first key
    total = arc[keys.offsets[1:] - 1]
    targets = np.linspace(0.0, 1.0, n_points)[None, :] * total[:, None]
    # Make arc positions increase across sequences so one searchsorted serves all of them.
    shift = np.arange(keys.n_sequences, dtype=float) * (total.max() + 1.0)
    global_arc = arc + np.repeat(shift, lengths)
    global_targets = targets + shift[:, None]
    segment = np.searchsorted(global_arc, global_targets, side="right") - 1
    last_start = starts[:, None] + np.maximum(lengths[:, None] - 2, 0)
    segment = np.clip(segment, starts[:, None], last_start)
    following = np.minimum(segment + 1, (keys.offsets[1:] - 1)[:, None])
    span = global_arc[following] - global_arc[segment]
    with np.errstate(invalid="ignore", divide="ignore"):
        weight = np.where(span > 0, (global_targets - global_arc[segment]) / span, 0.0)
    weight = np.clip(weight, 0.0, 1.0)[..., None]
    return (1.0 - weight) * points[segment] + weight * points[following]


class OrderedVectorEncoder(BaseSequenceEncoder):
    """Encode a trajectory of map winners as one ordered pattern vector.

    The first map turns every posture frame into its winning unit, so an
    action becomes a trajectory of grid coordinates. Consecutive repeats
    merge into *key activations*; the path through them is resampled to
    ``L`` points at equal arc-length spacing and flattened to ``L * d``
    values (``d = 2`` for grid coordinates). Equal arc-length spacing makes
    the vector independent of how long the actor lingered on a posture, and
    so of the frame rate.

    Parameters
    ----------
    length : int or {"max", "mean", "median"}, default="max"
        ``L``, the number of points per vector. A string takes that statistic
        of the training sequences' key-activation counts, learned in ``fit``
        from training data only (``"max"`` is the thesis's choice).

    Attributes
    ----------
    length_ : int
        The ``L`` in use.
    n_features_in_ : int
        Dimension ``d`` of one trajectory point.
    frame_shape_in_ : tuple of int
        Shape of one trajectory point.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.hierarchy import OrderedVectorEncoder
    >>> walk = [np.array([[0, 0], [0, 0], [0, 2], [2, 2]]), np.array([[1, 1]])]
    >>> OrderedVectorEncoder(length=3).fit_transform(walk)
    array([[0., 0., 0., 2., 2., 2.],
           [1., 1., 1., 1., 1., 1.]])
    """

    _parameter_constraints = {
        "length": [
            Interval(Integral, 1, None, closed="left"),
            StrOptions({"max", "mean", "median"}),
        ],
    }

    def __init__(self, length="max"):
        self.length = length

    def _search_space(self):
        return {"length": Categorical(("max", "mean", "median", 10, 20, 30))}

    def _fit(self, batch, y):
        if isinstance(self.length, str):
            counts = key_activations(batch).lengths
            statistic = {"max": np.max, "mean": np.mean, "median": np.median}[self.length]
            self.length_ = max(int(round(statistic(counts))), 1)
        else:
            self.length_ = int(self.length)

    def _encode(self, batch):
        points = resample_by_arc_length(key_activations(batch), self.length_)
        return points.reshape(batch.n_sequences, -1).astype(batch.frames.dtype, copy=False)

    def _feature_names(self, names):
        """``k{point}_{input feature}``."""
        return [f"k{k}_{name}" for k in range(self.length_) for name in names]
