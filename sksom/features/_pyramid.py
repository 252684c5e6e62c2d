"""Temporal pyramid of means and velocities: a fixed-length summary of a sequence."""

from numbers import Integral

import numpy as np
from scipy.sparse import csr_matrix

from ..base import BaseSequenceEncoder
from ..utils._docstrings import fill_doc
from ..utils._search_space import Int
from ..utils._sklearn_compat import Interval

__all__ = ["TemporalPyramid"]

# Samples per finest segment on the common time grid; enough for smooth segment means.
_SAMPLES_PER_SEGMENT = 4
# Windows encoded with a dense matrix on the frames they read rather than a sparse one.
_FEW_WINDOWS = 8


@fill_doc
class TemporalPyramid(BaseSequenceEncoder):
    """Means and mean velocities of every feature over a temporal pyramid.

    Level ``l`` (``0 .. levels - 1``) splits each sequence into ``2**l``
    segments of equal duration; every segment contributes the mean of each
    feature and, with ``velocity=True``, its mean rate of change per unit of
    normalised time (the whole sequence lasting 1). Sequences are first put on a
    common time grid by linear interpolation, so segments are never empty,
    even for sequences shorter than the finest level.

    Parameters
    ----------
    levels : int, default=3
        Pyramid levels; ``2**levels - 1`` segments in all.
    velocity : bool, default=True
        Add the mean velocity of every segment.

    %(frame_attributes)s

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.features import TemporalPyramid
    >>> ramp = np.linspace(0.0, 1.0, 9)[:, None]
    >>> TemporalPyramid(levels=2).fit_transform([ramp]).round(3)
    array([[0.5 , 1.  , 0.25, 1.  , 0.75, 1.  ]])
    """

    _parameter_constraints = {
        "levels": [Interval(Integral, 1, 8, closed="both")],
        "velocity": ["boolean"],
    }

    def __init__(self, levels=3, velocity=True):
        self.levels = levels
        self.velocity = velocity

    def _search_space(self):
        return {"levels": Int(1, 4)}

    def _encode(self, batch):
        return self.encode_windows(batch.flat_frames, batch.offsets[:-1], batch.lengths)

    def encode_windows(self, frames, starts, lengths):
        """The pyramid of every window ``frames[start : start + length]``, without validation.

        Windows may overlap, e.g. every prefix of a stream received so far: a
        window's row reads about ``2 ** levels * 8`` of its frames whatever
        its length, so an online caller gets the pyramid of a growing
        sequence at a constant cost per frame. The frames are not checked:
        this is for a caller that validated them once.

        Parameters
        ----------
        frames : ndarray of shape (n_frames, n_features)
            Feature frames, as the fitted encoder's input (flattened).
        starts, lengths : ndarray of int, shape (n_windows,)
            First frame and number of frames (at least 1) of every window.

        Returns
        -------
        features : ndarray of shape (n_windows, n_features_out)
        """
        n_fine, n_windows = 2 ** (self.levels - 1), len(starts)
        # The finest segments' statistics are linear in the frames: one sparse
        # matrix (a few dozen weights per window) times the frames, instead of
        # resampling every feature — for a map's activity, hundreds per frame.
        rows, columns, values = _finest_segment_weights(
            np.asarray(starts), np.asarray(lengths), n_fine, self.velocity
        )
        n_rows = n_windows * n_fine * (2 if self.velocity else 1)
        if n_windows <= _FEW_WINDOWS:
            # A stream's newest windows: a dense matrix on the few frames they read costs
            # less than building a sparse one.
            used, column = np.unique(columns, return_inverse=True)
            weights = np.zeros((n_rows, len(used)))
            np.add.at(weights, (rows, column), values)
            finest = weights.astype(frames.dtype) @ frames[used]
        else:
            weights = csr_matrix((values, (rows, columns)), shape=(n_rows, len(frames)))
            finest = np.asarray(weights.astype(frames.dtype) @ frames)
        finest = finest.reshape(n_windows, n_fine, -1)  # statistics side by side
        # A coarser segment is the mean of the finest segments it covers (of equal length).
        features = [
            finest.reshape(n_windows, 2**level, -1, finest.shape[-1]).mean(axis=2)
            for level in range(self.levels)
        ]
        rows = np.concatenate([f.reshape(n_windows, -1) for f in features], axis=1)
        return rows.astype(frames.dtype, copy=False)

    def _feature_names(self, names):
        """``l{level}s{segment}_{mean|vel}_{input feature}``."""
        statistics = ("mean", "vel") if self.velocity else ("mean",)
        return [
            f"l{level}s{segment}_{statistic}_{name}"
            for level in range(self.levels)
            for segment in range(2**level)
            for statistic in statistics
            for name in names
        ]


def _finest_segment_weights(starts, lengths, n_fine, velocity):
    """Weights ``(rows, frames, values)`` of the frames in the finest statistics.

    A sparse ``(n_windows * n_fine * k, n_frames)`` matrix as its triplets
    (repeated entries add up).

    Row ``(i, s, q)``: the mean (``q = 0``) or mean velocity (``q = 1``) over the
    finest segment ``s`` of window ``i`` of its linear interpolation on the
    common grid of ``_SAMPLES_PER_SEGMENT`` intervals per segment — the mean of
    the intervals' midpoints, and the rate of change across the segment per
    unit of normalised time.
    """
    per_segment = _SAMPLES_PER_SEGMENT
    n_samples = n_fine * per_segment + 1
    # Weights of the grid samples in every statistic: (n_fine * k, n_samples).
    on_grid = []
    for segment in range(n_fine):
        first, last = segment * per_segment, (segment + 1) * per_segment
        mean = np.zeros(n_samples)
        mean[first : last + 1] = 1.0 / per_segment
        mean[[first, last]] = 0.5 / per_segment
        on_grid.append(mean)
        if velocity:
            rate = np.zeros(n_samples)
            rate[[first, last]] = np.array([-1.0, 1.0]) * (n_samples - 1) / per_segment
            on_grid.append(rate)
    rows, samples = np.nonzero(np.array(on_grid))
    coefficients = np.array(on_grid)[rows, samples]
    # Each grid sample interpolates two frames of its sequence (resample_sequences).
    position = np.linspace(0.0, 1.0, n_samples)[None, :] * (lengths[:, None] - 1)
    before = np.floor(position).astype(np.int64)
    after = np.minimum(before + 1, lengths[:, None] - 1)
    weight = position - before
    start = starts[:, None]
    n_rows = len(on_grid)
    row = (np.arange(len(starts))[:, None] * n_rows + rows[None, :]).ravel()
    columns = np.concatenate(
        [(start + before)[:, samples].ravel(), (start + after)[:, samples].ravel()]
    )
    values = np.concatenate([
        (coefficients * (1.0 - weight[:, samples])).ravel(),
        (coefficients * weight[:, samples]).ravel(),
    ])  # fmt: skip
    return np.concatenate([row, row]), columns, values
