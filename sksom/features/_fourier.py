"""Fourier temporal pyramid: low-frequency spectra of a sequence and of its parts."""

from numbers import Integral

import numpy as np

from ..base import BaseSequenceEncoder
from ..utils._docstrings import fill_doc
from ..utils._search_space import Int
from ..utils._sklearn_compat import Interval
from ._resample import resample_sequences

__all__ = ["FourierTemporalPyramid"]


@fill_doc
class FourierTemporalPyramid(BaseSequenceEncoder):
    """Magnitudes of the low-frequency Fourier coefficients over a temporal pyramid.

    The Fourier temporal pyramid of Wang et al. (CVPR 2012): level ``l``
    (``0 .. levels - 1``) splits each sequence into ``2**l`` segments of
    equal duration; the Fourier transform of every feature over every
    segment keeps its ``n_coefficients`` lowest frequencies (the first one is
    the segment's mean). Magnitudes only, so a small shift in time changes
    little, and the high frequencies — sensor noise — are dropped. Every
    sequence is first put on a common time grid by linear interpolation, so
    segments are never empty and sequences of any length give the same
    number of features.

    Parameters
    ----------
    levels : int, default=3
        Pyramid levels; ``2**levels - 1`` segments in all.
    n_coefficients : int, default=4
        Lowest-frequency coefficients kept per segment and feature.

    %(frame_attributes)s

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.features import FourierTemporalPyramid
    >>> t = np.linspace(0.0, 1.0, 31)[:, None]
    >>> wave = np.hstack([np.ones_like(t), np.cos(2 * np.pi * t)])  # a constant, one cycle
    >>> ftp = FourierTemporalPyramid(levels=1, n_coefficients=3).fit([wave])
    >>> ftp.transform([wave]).round(2)  # per feature: |mean|, then frequencies 1 and 2
    array([[1. , 0. , 0. , 0. , 0.5, 0. ]])
    >>> ftp.get_feature_names_out(["c", "w"])[:3].tolist()
    ['l0s0_f0_c', 'l0s0_f1_c', 'l0s0_f2_c']
    """

    _parameter_constraints = {
        "levels": [Interval(Integral, 1, 6, closed="both")],
        "n_coefficients": [Interval(Integral, 1, None, closed="left")],
    }

    def __init__(self, levels=3, n_coefficients=4):
        self.levels = levels
        self.n_coefficients = n_coefficients

    def _search_space(self):
        return {"levels": Int(1, 4), "n_coefficients": Int(1, 8)}

    def _encode(self, batch):
        # The finest segments need 2 samples per kept frequency (Nyquist); their grid
        # points do not overlap, so each segment is a plain slice of the common grid.
        samples = 2 * self.n_coefficients
        n_grid = samples * 2 ** (self.levels - 1)
        # Each sample stands for the middle of its slot of time, so segments split evenly.
        grid = _slot_centres(batch, n_grid).reshape(batch.n_sequences, n_grid, -1)
        features = [
            _segment_spectra(grid, 2**level, self.n_coefficients) for level in range(self.levels)
        ]
        return np.concatenate(features, axis=1).astype(batch.frames.dtype, copy=False)

    def _feature_names(self, names):
        """``l{level}s{segment}_f{frequency}_{input feature}``."""
        return [
            f"l{level}s{segment}_f{k}_{name}"
            for level in range(self.levels)
            for segment in range(2**level)
            for name in names
            for k in range(self.n_coefficients)
        ]


def _slot_centres(batch, n_grid):
    """Every sequence sampled at the centres of ``n_grid`` equal slots of its duration."""
    fine = resample_sequences(batch, 2 * n_grid + 1)
    return fine[:, 1::2]


def _segment_spectra(grid, n_segments, n_coefficients):
    """``(n, n_segments * F * n_coefficients)``: per segment and feature, the lowest |FFT|."""
    n, n_grid, n_features = grid.shape
    segments = grid.reshape(n, n_segments, n_grid // n_segments, n_features)
    # Dividing by the segment's length makes the first coefficient the segment's mean.
    spectra = np.abs(np.fft.rfft(segments, axis=2))[:, :, :n_coefficients] / segments.shape[2]
    return spectra.transpose(0, 1, 3, 2).reshape(n, -1)
