"""The neighbours head: the votes of the float64 nearest frames; the map-votes head: its
one-unit table gives what its pooled votes give."""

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


def _log_votes(head, nearest):
    n_classes, k = len(head.classes_), nearest.shape[1]
    votes = np.array([np.bincount(head.codes_[row], minlength=n_classes) for row in nearest])
    return np.log((votes + 0.5) / (k + 0.5 * n_classes))


@pytest.mark.parametrize("n_components", [None, 5])
def test_the_neighbours_votes_are_those_of_the_float64_nearest_frames(n_components):
    """Alone or with other frames; ties (a frame repeated 8 times) by training frame."""
    rng = np.random.default_rng(0)
    features = np.concatenate([rng.normal(size=(1000, 12)), np.repeat(np.eye(12), 8, axis=0)])
    labels = rng.integers(0, 4, size=len(features))
    head = FrameNeighbours(7, n_components).fit(features, labels)
    queries = np.concatenate([rng.normal(size=(300, 12)), np.eye(12)])
    expected = _log_votes(head, _float64_nearest(head, queries, 7))
    np.testing.assert_array_equal(head.log_proba(queries), expected)
    one_by_one = np.concatenate([head.log_proba(q[None]) for q in queries])
    np.testing.assert_array_equal(one_by_one, expected)


def test_a_copied_head_rebuilds_its_search():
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
