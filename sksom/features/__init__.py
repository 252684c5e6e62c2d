"""Sequence featurisers: fixed-length vectors from variable-length sequences."""

from ._covariance import CovarianceDescriptor
from ._fourier import FourierTemporalPyramid
from ._pyramid import TemporalPyramid
from ._resample import TemporalResampler, resample_sequences

__all__ = [
    "CovarianceDescriptor",
    "FourierTemporalPyramid",
    "TemporalPyramid",
    "TemporalResampler",
    "resample_sequences",
]
