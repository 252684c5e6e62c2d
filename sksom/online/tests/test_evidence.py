"""The neighbours head: its float32-screened search finds the float64 nearest frames; the
map-votes head: its one-unit table gives what its pooled votes give."""

import pickle

import numpy as np
import pytest

from sksom.maps import SOMTransformer
from sksom.online._evidence import FrameNeighbours, MapVotes


def _float64_nearest(head, queries, k):
    """Brute force: every training frame's float64 distance, ties by training frame."""
    projected = (queries - head.mean_) @ head.projection_
    distances = ((projected[:, None, :] - head.reference_[None]) ** 2).sum(axis=2)
    return np.argsort(distances, axis=1, kind="stable")[:, :k]


def _votes(head, nearest):
    n_classes = len(head.classes_)
    return np.array([np.bincount(head.codes_[row], minlength=n_classes) for row in nearest])


@pytest.mark.parametrize("n_components", [None, 5])
def test_the_screened_search_finds_the_float64_neighbours(n_components):
    rng = np.random.default_rng(0)
    features = rng.normal(size=(3000, 12))
    labels = rng.integers(0, 4, size=3000)
    head = FrameNeighbours(7, n_components).fit(features, labels)
    queries = rng.normal(size=(600, 12))  # more than a block of queries
    expected = _float64_nearest(head, queries, 7)
    projected = (queries - head.mean_) @ head.projection_
    found = np.concatenate([head._nearest(projected[i : i + 1]) for i in range(len(queries))])
    np.testing.assert_array_equal(np.sort(found, axis=1), np.sort(expected, axis=1))
    n_classes = len(head.classes_)
    log_votes = np.log((_votes(head, expected) + 0.5) / (7 + 0.5 * n_classes))
    np.testing.assert_array_equal(head.log_proba(queries), log_votes)


def test_frames_closer_than_float32_resolves_keep_their_float64_order():
    """Neighbours whose distances float32 cannot tell apart are ranked in float64."""
    rng = np.random.default_rng(1)
    base = rng.normal(size=8)
    # Training frames on a ray from the query, 1e-8 apart: their distances differ by about
    # 6e-14, which float64 resolves and float32 (about 6e-7 here) does not.
    steps = np.arange(40)[:, None] * 1e-8 * np.ones(8) / np.sqrt(8)
    features = np.concatenate([base + 0.5 + steps, rng.normal(size=(200, 8))])
    labels = np.r_[[0, 1, 2], np.full(37, 3), rng.integers(0, 4, 200)]
    head = FrameNeighbours(3, None).fit(features, labels)
    query = (base + 0.5 - 1e-6)[None]
    projected = (query - head.mean_) @ head.projection_
    np.testing.assert_array_equal(np.sort(head._nearest(projected)[0]), [0, 1, 2])
    np.testing.assert_array_equal(
        head.log_proba(query), np.log([[1.5, 1.5, 1.5, 0.5]] / np.float64(5))
    )


def test_equal_training_frames_are_chosen_by_index_in_any_block():
    features = np.repeat(np.eye(3), 5, axis=0)  # each frame five times
    labels = np.arange(15) % 4
    head = FrameNeighbours(3, None).fit(features, labels)
    queries = np.eye(3)[[0, 1, 2, 1]]
    projected = (queries - head.mean_) @ head.projection_
    np.testing.assert_array_equal(
        head._nearest(projected), [[0, 1, 2], [5, 6, 7], [10, 11, 12], [5, 6, 7]]
    )
    one_by_one = np.concatenate([head.log_proba(q[None]) for q in queries])
    np.testing.assert_array_equal(head.log_proba(queries), one_by_one)


def test_a_copied_head_rebuilds_its_float32_screening():
    rng = np.random.default_rng(2)
    head = FrameNeighbours(4, 3).fit(rng.normal(size=(100, 6)), rng.integers(0, 3, 100))
    state = head.__getstate__()
    assert not any(name.startswith("_") for name in state)
    copied = pickle.loads(pickle.dumps(head))
    queries = rng.normal(size=(20, 6))
    np.testing.assert_array_equal(copied.log_proba(queries), head.log_proba(queries))


def test_the_map_votes_table_is_the_pooled_votes_of_the_best_unit():
    """One best unit: the table lookup, row by row or at once, is the pooled votes bit for bit,
    and survives a copy."""
    rng = np.random.default_rng(3)
    som = SOMTransformer(5, 5, algorithm="batch", n_epochs=5, init="pca", random_state=0)
    head = MapVotes(som, 1, 10, 4).fit(rng.normal(size=(400, 6)), rng.integers(0, 3, 400))
    queries = rng.normal(size=(50, 6))
    projected = (queries - head.mean_) @ head.projection_
    units, shares = head._best_units(projected, 1)
    pooled = head._log_votes(np.einsum("mk,mkc->mc", shares, head.unit_counts_[units]))
    np.testing.assert_array_equal(head.log_proba(queries), pooled)
    one_by_one = np.concatenate([head.log_proba(q[None]) for q in queries])
    np.testing.assert_array_equal(one_by_one, pooled)
    copied = pickle.loads(pickle.dumps(head))
    np.testing.assert_array_equal(copied.log_proba(queries), pooled)


@pytest.mark.parametrize("k", [1, 3, 25])
def test_the_best_units_are_those_of_the_sorted_distances(k):
    """The kept best units are the k nearest, by distance, the lower unit first among equal
    ones (a map with a repeated prototype has such ties), with their squared distances."""
    rng = np.random.default_rng(4)
    som = SOMTransformer(5, 5, algorithm="batch", n_epochs=5, init="pca", random_state=0)
    head = MapVotes(som, k, 10, None).fit(rng.normal(size=(300, 4)), rng.integers(0, 3, 300))
    head.map_.weights_[7] = head.map_.weights_[3]  # two units at one place
    head._prepare()
    queries = np.vstack([rng.normal(size=(40, 4)), head.map_.weights_[3] + 1e-3])
    weights = head.map_.weights_
    d2 = ((queries[:, None, :] - weights[None]) ** 2).sum(axis=2)
    units, shares = head._best_units(queries, k)
    np.testing.assert_array_equal(units, np.argsort(d2, axis=1, kind="stable")[:, :k])
    assert units[-1, 0] == 3 and (k == 1 or units[-1, 1] == 7)
    np.testing.assert_allclose(shares.sum(axis=1), 1.0)


def test_the_map_votes_window_features_are_the_sampled_frames_clipped_at_the_stream_start():
    """scales=(1,): a frame's own features; a trailing window: the distinct sampled frames,
    newest last, the stream's first frame repeated before it, whatever the other streams."""
    som = SOMTransformer(3, 3, random_state=0)
    outputs = np.arange(20.0).reshape(10, 2)  # two streams: rows 0-5 and 6-9
    first_row = np.array([0, 0, 6, 6])
    rows = np.array([1, 5, 6, 9])
    alone = MapVotes(som, 1, 10, None)
    np.testing.assert_array_equal(alone.features(outputs, first_row, rows), outputs[rows])
    assert alone.lookback == 1
    # Offsets 4, 3, 1, 0 and 2, 0 of a 5- and a 3-frame window: 4, 3, 2, 1, 0 once each.
    windows = MapVotes(som, 1, 10, None, scales=(5, 3), points=4)
    expected = [[0, 0, 0, 0, 1], [1, 2, 3, 4, 5], [6, 6, 6, 6, 6], [6, 6, 7, 8, 9]]
    np.testing.assert_array_equal(
        windows.features(outputs, first_row, rows), outputs[expected].reshape(4, -1)
    )
    assert windows.lookback == 5
