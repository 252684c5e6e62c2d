"""Work items computed side by side by threads, their results in order."""

import threading
from collections import deque
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from functools import cache
from itertools import chain, islice

import numba
import numpy as np
from sklearn.utils import gen_batches
from threadpoolctl import ThreadpoolController

__all__ = ["FEW_FRAMES", "blocks_in_threads", "in_threads", "single_threaded", "thread_buffer"]

# Calls of the online recognizer and the actor-object stream with at most this many frames
# run numba's kernels single-threaded: waking the threads costs more than a few frames' rows.
FEW_FRAMES = 32


def in_threads(function, items):
    """``function(item)`` for every item, in order, computed by threads side by side.

    As many threads as numba's thread count work on consecutive items, each
    with one BLAS thread, and at most one item per thread is computed ahead
    of the caller (so that memory holds a few results, not all of them). A
    result depends only on its item, not on the threads; an error is raised
    when its item's turn comes. A single item, or a single thread, runs on
    the calling thread. ``function`` must spend its time without the GIL
    (BLAS, numpy's loops, ``nogil`` kernels) for the threads to run at once.

    Parameters
    ----------
    function : callable
    items : iterable

    Yields
    ------
    result : object
        ``function(item)``, in the order of ``items``.
    """
    items = iter(items)
    head = list(islice(items, 2))
    n_threads = numba.get_num_threads()
    if n_threads <= 1 or len(head) < 2:
        for item in chain(head, items):
            yield function(item)
        return
    with _single_threaded_blas(), ThreadPoolExecutor(n_threads) as pool:
        pending = deque(pool.submit(function, item) for item in head)
        for item in items:
            if len(pending) > n_threads:
                yield pending.popleft().result()
            pending.append(pool.submit(function, item))
        while pending:
            yield pending.popleft().result()


def blocks_in_threads(function, n_rows, block):
    """``(rows, function(rows))`` for the consecutive blocks of ``n_rows`` rows, in order.

    :func:`in_threads` over blocks of rows: every core computes blocks of
    its own that stay in its cache from the first operation to the last,
    instead of every operation being split over the cores and passing
    through memory.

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
    return zip(batches, in_threads(function, batches))


def thread_buffer(store, n_rows, n_columns, dtype):
    """A ``(n_rows, n_columns)`` array kept per thread in ``store`` (a ``threading.local``).

    Reusing one buffer per thread saves the page faults of fresh memory at
    every block; the caller must not keep the array beyond its block.
    """
    buffer = getattr(store, "buffer", None)
    stale = buffer is None or buffer.shape[0] < n_rows or buffer.shape[1] != n_columns
    if stale or buffer.dtype != dtype:
        buffer = store.buffer = np.empty((n_rows, n_columns), dtype=dtype)
    return buffer[:n_rows]


_blas_lock = threading.Lock()
_blas_users = [0, None]  # threads' pools inside _single_threaded_blas, and the saved limits


@contextmanager
def _single_threaded_blas():
    """One BLAS thread while any pool of :func:`in_threads` runs (pools may nest or
    overlap: the first to enter sets the limit, the last to leave restores it)."""
    with _blas_lock:
        if _blas_users[0] == 0:
            _blas_users[1] = _blas_controller().limit(limits=1, user_api="blas")
        _blas_users[0] += 1
    try:
        yield
    finally:
        with _blas_lock:
            _blas_users[0] -= 1
            if _blas_users[0] == 0:
                _blas_users[1].restore_original_limits()


@cache
def _blas_controller():
    # Finding the loaded BLAS libraries takes milliseconds: once, not at every call.
    return ThreadpoolController()


@contextmanager
def single_threaded(active=True):
    """Run numba's parallel kernels on the calling thread only, while active.

    Waking a pool of threads for the few rows of one frame costs far more
    than the rows; numba's thread count is per calling thread, so other
    threads keep theirs.
    """
    if not active:
        yield
        return
    previous = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        yield
    finally:
        numba.set_num_threads(previous)
