"""Sequence featurisers: fixed-length vectors from variable-length sequences."""

from ._pyramid import TemporalPyramid
from ._resample import TemporalResampler, resample_sequences

__all__ = ["TemporalPyramid", "TemporalResampler", "resample_sequences"]
