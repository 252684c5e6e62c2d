"""in_threads / blocks_in_threads: items side by side on threads, results in order."""

import threading
import time

import numba
import numpy as np
import pytest
from threadpoolctl import threadpool_info

from sksom.utils._threads import blocks_in_threads, in_threads, thread_buffer

many_threads = pytest.mark.skipif(numba.get_num_threads() < 2, reason="needs numba threads >= 2")


def _blas_threads():
    return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]


@pytest.mark.parametrize(("n_rows", "block"), [(0, 4), (1, 4), (4, 4), (23, 4), (23, 100)])
def test_every_row_once_in_order(n_rows, block):
    results = list(blocks_in_threads(lambda rows: np.arange(n_rows)[rows].sum(), n_rows, block))
    starts = [rows.start for rows, _ in results]
    assert starts == sorted(starts)
    covered = np.concatenate([np.arange(n_rows)[rows] for rows, _ in results] or [[]])
    np.testing.assert_array_equal(covered, np.arange(n_rows))
    assert [value for _, value in results] == [np.arange(n_rows)[rows].sum() for rows, _ in results]


def test_results_in_order_whatever_finishes_first():
    def slow_first(item):
        time.sleep(0.02 if item == 0 else 0.0)
        return item * item

    assert list(in_threads(slow_first, range(9))) == [i * i for i in range(9)]


def test_one_item_runs_on_the_calling_thread():
    assert list(in_threads(lambda _: threading.get_ident(), [0])) == [threading.get_ident()]


@many_threads
def test_many_items_run_on_other_threads():
    threads = set(in_threads(lambda _: threading.get_ident(), range(20)))
    assert threading.get_ident() not in threads


@many_threads
def test_few_items_are_computed_ahead_of_the_caller():
    started = []

    def record(item):
        started.append(item)
        return item

    for item in in_threads(record, range(50)):
        # At most one item per thread besides the one just handed over.
        assert max(started) <= item + numba.get_num_threads() + 1


def test_an_error_reaches_the_caller_at_its_turn():
    def fail_at_eight(item):
        if item == 8:
            raise ValueError("item 8")
        return item

    seen = []
    with pytest.raises(ValueError, match="item 8"):
        for item in in_threads(fail_at_eight, range(40)):
            seen.append(item)
    assert seen == list(range(8))


@many_threads
def test_blas_is_single_threaded_inside_and_restored_after_nested_pools():
    before = _blas_threads()

    def inner(_):
        inside = _blas_threads()
        list(in_threads(lambda _: None, range(4)))  # a nested pool leaves the limit on
        return inside + _blas_threads()

    results = list(in_threads(inner, range(6)))
    assert all(threads == 1 for result in results for threads in result)
    assert _blas_threads() == before


def test_thread_buffer_is_reused_and_regrown():
    store = threading.local()
    first = thread_buffer(store, 5, 3, np.float32)
    assert first.shape == (5, 3) and first.dtype == np.float32
    assert np.shares_memory(thread_buffer(store, 4, 3, np.float32), first)
    assert thread_buffer(store, 9, 3, np.float32).shape == (9, 3)
    assert thread_buffer(store, 2, 3, np.float64).dtype == np.float64
