"""Temporal pyramid of means and velocities: a fixed-length summary of a sequence."""

from numbers import Integral

import numpy as np
from sklearn.utils._param_validation import Interval

from ..base import BaseSequenceEncoder
from ..utils._search_space import Int
from ._resample import resample_sequences

__all__ = ["TemporalPyramid"]

# Samples per finest segment on the common time grid; enough for smooth segment means.
_SAMPLES_PER_SEGMENT = 4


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

    Attributes
    ----------
    n_features_in_ : int
        Number of features of one (flattened) input frame.
    frame_shape_in_ : tuple of int
        Shape of one input frame.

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
        n_segments = 2 ** (self.levels - 1)
        n_samples = n_segments * _SAMPLES_PER_SEGMENT + 1
        grid = resample_sequences(batch, n_samples).reshape(batch.n_sequences, n_samples, -1)
        # Midpoints of the grid's intervals carry the finest segments' means exactly
        # for piecewise-linear motion; their differences are the velocities.
        midpoints = 0.5 * (grid[:, 1:] + grid[:, :-1])
        velocity = np.diff(grid, axis=1) * (n_samples - 1)
        statistics = (midpoints, velocity) if self.velocity else (midpoints,)
        features = [
            _segment_means(statistics, 2**level).reshape(batch.n_sequences, -1)
            for level in range(self.levels)
        ]
        return np.concatenate(features, axis=1).astype(batch.frames.dtype, copy=False)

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


def _segment_means(statistics, n_segments):
    """Per segment, the mean of each statistic, side by side: ``(n, n_segments, k * F)``."""
    means = [
        values.reshape(values.shape[0], n_segments, -1, values.shape[-1]).mean(axis=2)
        for values in statistics
    ]
    return np.concatenate(means, axis=2)
