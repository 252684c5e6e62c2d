"""The exact nearest-frame search: its float32 screening finds the float64 nearest frames."""

import pickle

import numpy as np
import pytest
from sklearn.neighbors import NearestNeighbors

from sksom.neighbors import FrameIndex, nearest_frames


def _float64_nearest(reference, queries, k):
    """Brute force: every reference frame's float64 distance, ties by reference frame."""
    distances = ((queries[:, None, :] - reference[None]) ** 2).sum(axis=2)
    return np.argsort(distances, axis=1, kind="stable")[:, :k]


def test_exact_neighbours_match_sklearns_brute_force_search():
    rng = np.random.default_rng(0)
    reference, queries = rng.normal(size=(700, 6)), rng.normal(size=(300, 6))
    expected = NearestNeighbors(n_neighbors=7, algorithm="brute").fit(reference)
    np.testing.assert_array_equal(
        nearest_frames(queries, reference, 7), expected.kneighbors(queries, return_distance=False)
    )


@pytest.mark.parametrize("offset", [0.0, 50.0])
def test_the_screened_search_finds_the_float64_neighbours_alone_or_in_blocks(offset):
    """Frames far from the origin too (the screening centres them): the same neighbours as
    a float64 search, a query searched alone or among 600 (more than a block)."""
    rng = np.random.default_rng(0)
    reference = rng.normal(size=(3000, 12)) + offset
    queries = rng.normal(size=(600, 12)) + offset
    index = FrameIndex(reference)
    expected = _float64_nearest(reference, queries, 7)
    one_by_one = np.concatenate([index.nearest(q[None], 7) for q in queries])
    np.testing.assert_array_equal(np.sort(one_by_one, axis=1), np.sort(expected, axis=1))
    np.testing.assert_array_equal(index.nearest(queries, 7), one_by_one)


def test_frames_closer_than_float32_resolves_keep_their_float64_order():
    """Neighbours whose distances float32 cannot tell apart are ranked in float64."""
    rng = np.random.default_rng(1)
    base = rng.normal(size=8)
    # Reference frames on a ray from the query, 1e-8 apart: their distances differ by about
    # 6e-14, which float64 resolves and float32 (about 6e-7 here) does not.
    steps = np.arange(40)[:, None] * 1e-8 * np.ones(8) / np.sqrt(8)
    reference = np.concatenate([base + 0.5 + steps, rng.normal(size=(200, 8))])
    query = (base + 0.5 - 1e-6)[None]
    np.testing.assert_array_equal(FrameIndex(reference).nearest(query, 3), [[0, 1, 2]])


def test_equal_reference_frames_are_chosen_by_index_in_any_block():
    reference = np.repeat(np.eye(3), 5, axis=0)  # each frame five times
    queries = np.eye(3)[[0, 1, 2, 1]]
    expected = [[0, 1, 2], [5, 6, 7], [10, 11, 12], [5, 6, 7]]
    np.testing.assert_array_equal(FrameIndex(reference).nearest(queries, 3), expected)
    np.testing.assert_array_equal(nearest_frames(queries[3:], reference, 3), expected[3:])


def test_neighbours_never_come_from_the_query_group_and_are_the_others_nearest():
    rng = np.random.default_rng(1)
    frames = rng.normal(size=(400, 3))
    groups = rng.integers(0, 9, size=400)
    found = nearest_frames(frames, frames, 5, query_groups=groups, reference_groups=groups)
    assert not np.any(groups[found] == groups[:, None])
    for i in (0, 123, 399):
        others = np.flatnonzero(groups != groups[i])
        np.testing.assert_array_equal(
            found[i], others[_float64_nearest(frames[others], frames[i : i + 1], 5)[0]]
        )
    with pytest.raises(ValueError, match="groups of both"):
        FrameIndex(frames).nearest(frames, 5, groups=groups)


def test_a_copied_index_keeps_only_its_frames_and_rebuilds_its_screening():
    rng = np.random.default_rng(2)
    index = FrameIndex(rng.normal(size=(100, 6)), groups=np.arange(100) % 4)
    assert set(index.__getstate__()) == {"reference", "groups"}
    copied = pickle.loads(pickle.dumps(index))
    queries = rng.normal(size=(20, 6))
    groups = np.arange(20) % 4
    np.testing.assert_array_equal(
        copied.nearest(queries, 4, groups=groups), index.nearest(queries, 4, groups=groups)
    )
