"""blocks_in_threads: blocks side by side on threads, results in the blocks' order."""

import threading

import numba
import numpy as np
import pytest

from sksom.utils._threads import blocks_in_threads, thread_buffer


@pytest.mark.parametrize(("n_rows", "block"), [(0, 4), (1, 4), (4, 4), (23, 4), (23, 100)])
def test_every_row_once_in_order(n_rows, block):
    results = list(blocks_in_threads(lambda rows: np.arange(n_rows)[rows].sum(), n_rows, block))
    starts = [rows.start for rows, _ in results]
    assert starts == sorted(starts)
    covered = np.concatenate([np.arange(n_rows)[rows] for rows, _ in results] or [[]])
    np.testing.assert_array_equal(covered, np.arange(n_rows))
    assert [value for _, value in results] == [np.arange(n_rows)[rows].sum() for rows, _ in results]


def test_one_block_runs_on_the_calling_thread():
    threads = [t for _, t in blocks_in_threads(lambda rows: threading.get_ident(), 3, 4)]
    assert threads == [threading.get_ident()]


@pytest.mark.skipif(numba.get_num_threads() < 2, reason="needs numba threads >= 2")
def test_many_blocks_run_on_other_threads():
    threads = {t for _, t in blocks_in_threads(lambda rows: threading.get_ident(), 40, 2)}
    assert threading.get_ident() not in threads


def test_an_error_in_a_block_reaches_the_caller():
    def fail_at_eight(rows):
        if rows.start == 8:
            raise ValueError("block 8")
        return rows.start

    with pytest.raises(ValueError, match="block 8"):
        list(blocks_in_threads(fail_at_eight, 40, 2))


def test_thread_buffer_is_reused_and_regrown():
    store = threading.local()
    first = thread_buffer(store, 5, 3, np.float32)
    assert first.shape == (5, 3) and first.dtype == np.float32
    assert np.shares_memory(thread_buffer(store, 4, 3, np.float32), first)
    assert thread_buffer(store, 9, 3, np.float32).shape == (9, 3)
    assert thread_buffer(store, 2, 3, np.float64).dtype == np.float64
