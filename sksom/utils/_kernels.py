"""Numba kernels that more than one layer runs.

A frame's squared distances to a map's units are computed by the maps
(:func:`~sksom.maps._kernels.squared_distances`) and, inside their own compiled
searches, by the online heads: a numba kernel can only call another compiled
kernel, not a map's method, and the map's input validation would cost more than
the head's work on one frame. So the kernel lives here, below both.
"""

from numba import njit

__all__ = ["squared_distances_to"]


@njit(cache=True)
def squared_distances_to(x, weights_t, out):
    """``out[u] = ||x - w_u||²`` for weights stored feature-major ``(F, U)``.

    Feature-major weights make the inner loop run over contiguous units, which
    vectorises without reordering any sum.
    """
    out[:] = 0.0
    for f in range(weights_t.shape[0]):
        xf = x[f]
        for unit in range(weights_t.shape[1]):
            diff = xf - weights_t[f, unit]
            out[unit] += diff * diff
