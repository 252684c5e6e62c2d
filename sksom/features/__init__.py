"""Sequence featurisers: fixed-length vectors from variable-length sequences."""

from ._resample import TemporalResampler, resample_sequences

__all__ = ["TemporalResampler", "resample_sequences"]
