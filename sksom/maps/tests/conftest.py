"""Fixtures shared by the tests of the maps."""

import numpy as np
import pytest


@pytest.fixture(scope="module")
def square():
    """2000 points uniform on the unit square (seed 0): data a 2-D map spreads over evenly."""
    return np.random.default_rng(0).uniform(size=(2000, 2))
