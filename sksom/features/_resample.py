"""Fixed-length vectors from variable-length sequences by temporal resampling."""

from numbers import Integral

import numpy as np

from ..base import BaseSequenceEncoder
from ..utils._docstrings import fill_doc
from ..utils._search_space import Int
from ..utils._sklearn_compat import Interval

__all__ = ["TemporalResampler", "resample_sequences"]


def resample_sequences(batch, n_frames):
    """Linearly interpolate every sequence of a batch at ``n_frames`` equally spaced times.

    Parameters
    ----------
    batch : SequenceBatch
        Validated sequences.
    n_frames : int
        Number of output frames per sequence. A one-frame sequence repeats
        its frame.

    Returns
    -------
    resampled : ndarray of shape (n_sequences, n_frames) + frame_shape
    """
    lengths = batch.lengths
    # Position of each output sample on each sequence's own time axis 0 .. T_i - 1.
    position = np.linspace(0.0, 1.0, n_frames)[None, :] * (lengths[:, None] - 1)
    before = np.floor(position).astype(np.int64)
    after = np.minimum(before + 1, lengths[:, None] - 1)
    frames = batch.frames
    # In the frames' dtype: float32 frames (a float32 map's activity) need no float64
    # temporaries, which for n_units features per sample are the bulk of the memory.
    weight = (position - before).astype(frames.dtype)
    weight = weight.reshape(*position.shape, *(1,) * len(batch.frame_shape))
    start = batch.offsets[:-1, None]
    return (1 - weight) * frames[start + before] + weight * frames[start + after]


@fill_doc
class TemporalResampler(BaseSequenceEncoder):
    """Resample every sequence to a fixed number of frames and flatten it.

    The simplest fixed-length representation of an action: each sequence is
    linearly interpolated at ``n_frames`` equally spaced times from its first
    to its last frame, and the frames are concatenated into one vector. It
    feeds the SVM baselines and any sklearn classifier.

    Parameters
    ----------
    n_frames : int, default=20
        Number of frames each sequence is resampled to.

    %(frame_attributes)s

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.features import TemporalResampler
    >>> X = [np.arange(5.0)[:, None], np.arange(3.0)[:, None]]
    >>> TemporalResampler(n_frames=3).fit_transform(X)
    array([[0., 2., 4.],
           [0., 1., 2.]])
    """

    _parameter_constraints = {"n_frames": [Interval(Integral, 1, None, closed="left")]}

    def __init__(self, n_frames=20):
        self.n_frames = n_frames

    def _search_space(self):
        return {"n_frames": Int(5, 40)}

    def _encode(self, batch):
        resampled = resample_sequences(batch, self.n_frames)
        return resampled.reshape(batch.n_sequences, -1).astype(batch.frames.dtype, copy=False)

    def _feature_names(self, names):
        """``t{k}_{input feature}``."""
        return [f"t{k}_{name}" for k in range(self.n_frames) for name in names]
