"""Numba kernel of the growing grid's online updates.

The growing grid's neighbourhood is a Gaussian of the city-block grid
distance (Fritzke's ``d1``), which does not factorise into row and column
terms like the SOM's, so it has its own sequential update loop.
"""

import numpy as np
from numba import njit

from ._kernels import _count_win


@njit(cache=True)
def train_city_block(weights, n_columns, X, order, alphas, sigma, reach, wins):
    """Online updates with ``X[order]`` on a rectangular grid, in place.

    Sample ``X[order[t]]`` pulls every unit within city-block distance
    ``reach`` of its winner ``c`` towards it by
    ``alphas[t] * exp(-d1(u, c)² / (2 sigma²))``. Units are row-major with
    ``n_columns`` columns. Adds one to ``wins[c]`` for every win and returns
    the sum of the winners' distances when they won.
    """
    n_units, n_features = weights.shape
    n_rows = n_units // n_columns
    # exp(-d² / (2 sigma²)) for every city-block distance d within reach.
    gauss = np.exp(-(np.arange(reach + 1) ** 2) / (2.0 * sigma * sigma))
    error_sum = 0.0
    for t in range(order.shape[0]):
        x = X[order[t]]
        winner, distance = _count_win(x, weights, wins)
        error_sum += distance
        row0, col0 = winner // n_columns, winner % n_columns
        for row in range(max(0, row0 - reach), min(n_rows, row0 + reach + 1)):
            left = reach - abs(row - row0)
            for col in range(max(0, col0 - left), min(n_columns, col0 + left + 1)):
                rate = weights.dtype.type(alphas[t] * gauss[abs(row - row0) + abs(col - col0)])
                unit = row * n_columns + col
                for f in range(n_features):
                    weights[unit, f] += rate * (x[f] - weights[unit, f])
    return error_sum
