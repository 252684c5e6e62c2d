"""The dtype option and the chunked batch epoch."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from sklearn.base import clone

from sksom.datasets import make_skeleton_actions
from sksom.maps import GrowingGridTransformer, SOMTransformer, _som, batch_statistics
from sksom.maps._kernels import _two_best, nearest_units, sum_by_unit
from sksom.utils._sklearn_compat import InvalidParameterError


@pytest.fixture(scope="module")
def sequences():
    return make_skeleton_actions(n_subjects=2, n_repetitions=1, random_state=0).sequences


MAPS = [
    SOMTransformer(6, 5, n_epochs=3, random_state=0),
    SOMTransformer(6, 5, algorithm="batch", init="pca", random_state=0),
    GrowingGridTransformer(max_units=20, random_state=0),
]


@pytest.mark.parametrize("som", MAPS, ids=["online", "batch", "growing"])
@pytest.mark.parametrize("output", ["activation", "coordinates", "index", "distance", "prototype"])
def test_float32_maps_compute_and_answer_in_float32(sequences, som, output):
    som32 = clone(som).set_params(dtype="float32", output=output).fit(sequences)
    som64 = clone(som).set_params(output=output).fit(sequences)
    assert som32.weights_.dtype == np.float32
    assert all(t.dtype == np.float32 for t in som32.transform(sequences))
    # Same map up to float32 rounding along the training: errors within 1 %.
    assert som32.quantization_error(sequences) == pytest.approx(
        som64.quantization_error(sequences), rel=0.01
    )


def test_kernels_specialise_on_float32_instead_of_converting():
    X = np.random.default_rng(0).normal(size=(50, 4)).astype(np.float32)
    weights = X[:6].copy()
    n = len(X)
    nearest_units(X, weights, np.empty(n, np.int64), np.empty(n), np.empty(n, np.int64))
    assert any("float32" in str(sig) for sig in _two_best.signatures)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_matching_by_products_finds_the_nearest_and_second_nearest_units(dtype, monkeypatch):
    # Blocks of 7 frames: several blocks (on threads for the winner alone) and a short last one.
    monkeypatch.setattr("sksom.maps._kernels._MATCH_BLOCK", 7)
    monkeypatch.setattr("sksom.maps._kernels.RESPONSE_BLOCK", 7)
    rng = np.random.default_rng(3)
    X, weights = rng.normal(size=(30, 5)).astype(dtype), rng.normal(size=(9, 5)).astype(dtype)
    before = weights.copy()
    d2 = ((X[:, None, :].astype(float) - weights[None].astype(float)) ** 2).sum(axis=2)
    ranked = np.argsort(d2, axis=1)
    n = len(X)
    first, first_d2, second = np.empty(n, np.int64), np.empty(n), np.empty(n, np.int64)
    nearest_units(X, weights, first, first_d2, second)
    assert_array_equal(first, ranked[:, 0])
    assert_array_equal(second, ranked[:, 1])
    assert_allclose(first_d2, d2[np.arange(n), ranked[:, 0]], rtol=1e-5)
    alone, alone_d2 = np.empty(n, np.int64), np.empty(n)
    nearest_units(X, weights, alone, alone_d2)
    assert_array_equal(alone, first)
    assert_allclose(alone_d2, first_d2, rtol=1e-5)
    assert_array_equal(weights, before)  # the ranking's -2 w is a copy


def _tied_map(dtype, seed):
    """Frames, and units sitting on some of them (in pairs, exactly or 1e-15 apart)."""
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(40, 6)).astype(dtype)
    on_frames = np.repeat(X[:5], 2, axis=0)
    on_frames[1::4] += dtype(1e-15) * rng.normal(size=on_frames[1::4].shape).astype(dtype)
    weights = np.concatenate([on_frames, rng.normal(size=(7, 6)).astype(dtype)])
    return X, weights[rng.permutation(len(weights))]


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_tied_units_win_the_same_way_in_any_batch(dtype, seed, monkeypatch):
    """Units on a frame (distance 0, or 1e-29 against 3e-17 that the expanded product
    cannot tell apart): the nearest by the distance itself wins, the lower index among
    equal distances, whether the frame is matched alone, in a block or among others."""
    monkeypatch.setattr("sksom.maps._kernels._MATCH_BLOCK", 7)
    monkeypatch.setattr("sksom.maps._kernels.RESPONSE_BLOCK", 7)
    X, weights = _tied_map(dtype, seed)
    # In the frames' dtype and the kernel's order per row: the same number in any batch.
    d2 = ((X[:, None, :] - weights[None]) ** 2).sum(axis=2)
    n = len(X)
    first, first_d2, second = np.empty(n, np.int64), np.empty(n), np.empty(n, np.int64)
    nearest_units(X, weights, first, first_d2, second)
    alone = np.empty(n, np.int64)
    for i in range(n):
        nearest_units(X[i : i + 1], weights, alone[i : i + 1], np.empty(1))
    assert_array_equal(alone, first)
    som = SOMTransformer(3, 3).fit(X)  # overwritten by the tied weights
    som.weights_ = weights
    assert_array_equal(som.predict(X), first)
    assert_array_equal([som.predict(X[i : i + 1])[0] for i in range(n)], first)
    assert_array_equal(som.predict(X[::-1]), first[::-1])
    # The winner's distance is the smallest; exact ties (duplicated units) go to the lower
    # index, and the runner-up is the other unit of a pair.
    smallest = d2.min(axis=1)
    assert np.all(d2[np.arange(n), first] <= smallest * (1 + 1e-5))
    exact = np.flatnonzero(smallest == 0.0)
    assert exact.size >= 5
    for i in exact:
        zeros = np.flatnonzero(d2[i] == 0.0)
        if len(zeros) > 1:
            assert first[i] == zeros[0] and second[i] == zeros[1]


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("distance", ["euclidean", "squared"])
def test_responses_in_blocks_on_threads_equal_the_formula(dtype, distance, monkeypatch):
    # Blocks of 7 frames, computed side by side on threads, and a short last one.
    monkeypatch.setattr("sksom.maps._base.RESPONSE_BLOCK", 7)
    rng = np.random.default_rng(1)
    X = rng.normal(size=(60, 4)).astype(dtype)
    som = SOMTransformer(3, 4, dtype=np.dtype(dtype).name, activation_distance=distance,
                         activation_normalize=True, random_state=0).fit(X)  # fmt: skip
    gaps = X[:, None, :].astype(float) - som.weights_[None].astype(float)
    d2 = (gaps**2).sum(axis=2)
    s = np.sqrt(d2) if distance == "euclidean" else d2
    scale = som._activation_scale()
    expected = np.exp(-som.activation_contrast * (s - s.min(axis=1, keepdims=True)) / scale)
    tolerance = 1e-4 if dtype == np.float32 else 1e-9
    assert_allclose(som.transform(X), expected, rtol=tolerance, atol=tolerance)
    distances = som.set_params(output="distance").transform(X)
    assert distances.dtype == dtype
    assert_allclose(distances, np.sqrt(d2), rtol=tolerance, atol=tolerance)


def test_float32_input_to_a_float64_map_is_matched_in_float64(sequences):
    som = SOMTransformer(4, 4, algorithm="batch", random_state=0).fit(sequences)
    as32 = [s.astype(np.float32) for s in sequences]
    assert som.transform(as32)[0].dtype == np.float64


def test_dtype_is_validated(sequences):
    with pytest.raises(InvalidParameterError, match="dtype"):
        SOMTransformer(dtype="float16").fit(sequences)


def test_partial_fit_keeps_the_fitted_dtype(sequences):
    som = SOMTransformer(4, 4, dtype="float32", random_state=0).fit(sequences)
    som.partial_fit(sequences)
    assert som.weights_.dtype == np.float32


def test_chunked_batch_epoch_equals_one_pass_exactly(sequences, monkeypatch):
    one_pass = SOMTransformer(5, 5, algorithm="batch", init="sample", random_state=0).fit(sequences)
    monkeypatch.setattr(_som, "_BATCH_CHUNK", 97)
    chunked = SOMTransformer(5, 5, algorithm="batch", init="sample", random_state=0).fit(sequences)
    assert_array_equal(chunked.weights_, one_pass.weights_)
    assert_array_equal(chunked.quantization_error_, one_pass.quantization_error_)


def test_batch_statistics_of_parts_add_up_to_the_whole(monkeypatch):
    rng = np.random.default_rng(0)
    X, weights = rng.normal(size=(300, 3)), rng.normal(size=(7, 3))
    monkeypatch.setattr(_som, "_BATCH_CHUNK", 64)
    distances = np.empty(300)
    sums, counts, distance_sum = batch_statistics(X, weights, distances)
    parts = [batch_statistics(X[:120], weights), batch_statistics(X[120:], weights)]
    assert_allclose(parts[0][0] + parts[1][0], sums, rtol=1e-12)
    assert_array_equal(parts[0][1] + parts[1][1], counts)
    assert parts[0][2] + parts[1][2] == pytest.approx(distance_sum, rel=1e-12)
    winners = np.argmin(((X[:, None] - weights) ** 2).sum(axis=2), axis=1)
    assert_allclose(sums, sum_by_unit(X, winners, 7)[0])
    assert_allclose(distances, np.linalg.norm(X - weights[winners], axis=1))
    assert distance_sum == pytest.approx(distances.sum())


@pytest.mark.parametrize("algorithm", ["batch", "online"])
def test_frame_stride_trains_on_every_kth_frame_of_each_sequence(sequences, algorithm):
    params = {"algorithm": algorithm, "init": "pca", "n_epochs": 3, "random_state": 0}
    strided = SOMTransformer(5, 4, frame_stride=3, **params).fit(sequences)
    by_hand = SOMTransformer(5, 4, **params).fit([s[::3] for s in sequences])
    assert_array_equal(strided.weights_, by_hand.weights_)
    # The map is still fitted to (and answers for) every frame.
    assert sum(len(p) for p in strided.predict(sequences)) == sum(len(s) for s in sequences)
