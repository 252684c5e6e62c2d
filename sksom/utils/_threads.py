"""Blocks of rows computed side by side by threads, their results in order."""

from concurrent.futures import ThreadPoolExecutor
from functools import cache

import numba
import numpy as np
from sklearn.utils import gen_batches
from threadpoolctl import ThreadpoolController

__all__ = ["blocks_in_threads", "thread_buffer"]


def blocks_in_threads(function, n_rows, block):
    """``(rows, function(rows))`` for the consecutive blocks of ``n_rows`` rows, in order.

    The blocks run on as many threads as numba's thread count, each thread
    with one BLAS thread: every core computes blocks of its own that stay
    in its cache from the first operation to the last, instead of every
    operation being split over the cores and passing through memory. A
    block's result depends only on its rows, not on the threads. One block
    runs on the calling thread (no pool to wake for a few frames).
    ``function`` must spend its time without the GIL (BLAS, numpy's loops,
    ``nogil`` kernels).

    Parameters
    ----------
    function : callable
        Called with a ``slice`` of rows.
    n_rows : int
    block : int
        Rows per block.

    Yields
    ------
    rows : slice
    result : object
        What ``function(rows)`` returned.
    """
    batches = list(gen_batches(n_rows, block)) if n_rows else []
    n_threads = min(numba.get_num_threads(), len(batches))
    if n_threads <= 1:
        for rows in batches:
            yield rows, function(rows)
        return
    with _blas_controller().limit(limits=1, user_api="blas"), ThreadPoolExecutor(n_threads) as pool:
        yield from zip(batches, pool.map(function, batches))


@cache
def _blas_controller():
    # Finding the loaded BLAS libraries takes milliseconds: once, not at every call.
    return ThreadpoolController()


def thread_buffer(store, n_rows, n_columns, dtype):
    """A ``(n_rows, n_columns)`` array kept per thread in ``store`` (a ``threading.local``).

    Reusing one buffer per thread saves the page faults of fresh memory at
    every block; the caller must not keep the array beyond its block.
    """
    buffer = getattr(store, "buffer", None)
    if (
        buffer is None
        or buffer.shape[0] < n_rows
        or buffer.shape[1] != n_columns
        or buffer.dtype != dtype
    ):
        buffer = store.buffer = np.empty((n_rows, n_columns), dtype=dtype)
    return buffer[:n_rows]
