import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from sklearn.pipeline import make_pipeline

from sksom.maps import SOMTransformer
from sksom.maps._growing_grid import (
    GrowingGridTransformer,
    busiest_insertion,
    insert_between,
)
from sksom.maps._growing_kernels import train_city_block
from sksom.model_selection import search_space
from sksom.utils import pad_sequences


def _quick(**params):
    # Few units and short stages keep sklearn's checks fast.
    return GrowingGridTransformer(max_units=9, growth_steps=5, fine_tuning_steps=5, **params)


# -- insertion -----------------------------------------------------------------


def _grid_4x4():
    """Weights of a 4 × 4 grid on integer positions, rows stretched after row 1."""
    rows, columns = np.mgrid[0:4, 0:4].astype(float)
    rows[2:] += 5.0
    return np.stack([rows, columns], axis=-1)


@pytest.mark.parametrize(
    "busiest, expected",
    [
        ((1, 2), (0, 1)),  # its neighbour below is 6 away: a row between rows 1 and 2
        ((2, 0), (0, 1)),  # the neighbour above is 6 away
        ((0, 3), (0, 0)),  # all neighbours at 1: the first, the one above or below
    ],
)
def test_insertion_goes_towards_the_farthest_neighbour_of_the_busiest_unit(busiest, expected):
    wins = np.ones((4, 4), dtype=np.int64)
    wins[busiest] = 10
    assert busiest_insertion(_grid_4x4(), wins) == expected


def test_insertion_picks_a_column_when_the_far_neighbour_is_in_the_same_row():
    weights = _grid_4x4().transpose(1, 0, 2)  # stretched between columns 1 and 2
    wins = np.zeros((4, 4), dtype=np.int64)
    wins[3, 2] = 1
    assert busiest_insertion(weights, wins) == (1, 1)


@pytest.mark.parametrize("axis", [0, 1])
def test_inserted_units_interpolate_their_neighbours(axis):
    weights = np.random.default_rng(0).normal(size=(3, 4, 5))
    grown = insert_between(weights, axis, 1)
    assert grown.shape[axis] == weights.shape[axis] + 1
    assert_allclose(
        grown.take(2, axis=axis),
        (weights.take(1, axis=axis) + weights.take(2, axis=axis)) / 2,
    )
    assert_array_equal(np.delete(grown, 2, axis=axis), weights)


@pytest.mark.parametrize(
    "init, shape",
    [
        ([[0, 0], [0, 1], [3, 0], [3, 1]], (3, 2)),  # rows 3 apart, columns 1
        ([[0, 0], [0, 3], [1, 0], [1, 3]], (2, 3)),
    ],
)
def test_fit_inserts_between_the_farther_units(init, shape):
    # A learning rate of almost 0 keeps the initial weights, so the single
    # insertion (6 units at most) must interpolate them.
    init = np.array(init, dtype=float)
    X = init[np.random.default_rng(0).integers(4, size=200)]
    grid = GrowingGridTransformer(
        max_units=6, init=init, learning_rate=1e-9, learning_rate_final=1e-9, random_state=0
    ).fit(X)
    assert grid.grid_shape_ == shape and grid.n_insertions_ == 1
    start = init.reshape(2, 2, 2)
    axis = 0 if shape == (3, 2) else 1
    assert_allclose(grid.weights_grid(), insert_between(start, axis, 0), atol=1e-6)


# -- growth and fine-tuning ------------------------------------------------------


@pytest.mark.parametrize("neighborhood", ["gaussian", "direct"])
def test_grid_shape_follows_the_shape_of_the_data(square, neighborhood):
    params = {"max_units": 36, "neighborhood": neighborhood, "random_state": 0}
    flat = GrowingGridTransformer(**params).fit(square)
    long = GrowingGridTransformer(**params).fit(square * [4.0, 1.0])
    assert max(flat.grid_shape_) <= 1.5 * min(flat.grid_shape_)
    assert max(long.grid_shape_) >= 3 * min(long.grid_shape_)
    for grid, X in ((flat, square), (long, square * [4.0, 1.0])):
        assert 30 <= grid.n_units_ <= 36
        assert grid.topographic_error(X) < 0.05
        assert grid.n_insertions_ == sum(grid.grid_shape_) - 4


def test_target_error_stops_growth_early(square):
    full = GrowingGridTransformer(max_units=64, random_state=0).fit(square)
    early = GrowingGridTransformer(max_units=64, target_error=0.1, random_state=0).fit(square)
    assert early.n_units_ < full.n_units_
    assert early.n_growth_updates_ < full.n_growth_updates_
    # Growth stopped once a stage's running error reached the target, and
    # fine-tuning only lowers it further.
    assert early.quantization_error(square) <= 0.1


def test_fine_tuning_lowers_the_quantization_error(square):
    # A higher constant rate leaves the grown map jittery, which fine-tuning removes.
    params = {"max_units": 36, "learning_rate": 0.3, "random_state": 0}
    grown = GrowingGridTransformer(fine_tuning_steps=0, **params).fit(square)
    tuned = GrowingGridTransformer(fine_tuning_steps=100, **params).fit(square)
    assert tuned.grid_shape_ == grown.grid_shape_
    assert tuned.n_growth_updates_ == grown.n_growth_updates_ == grown.n_updates_
    assert tuned.n_updates_ == grown.n_updates_ + 100 * tuned.n_units_
    assert tuned.quantization_error(square) < 0.98 * grown.quantization_error(square)


def test_learning_curve_is_recorded_per_epoch(square):
    grid = GrowingGridTransformer(max_units=25, random_state=0).fit(square)
    n = grid.n_iter_
    assert grid.quantization_error_.shape == grid.epoch_updates_.shape == (n,)
    assert grid.epoch_updates_[-1] == grid.n_updates_
    assert_array_equal(np.diff(grid.epoch_updates_[:-1]), len(square))
    assert np.all(np.diff(grid.epoch_units_) >= 0) and grid.epoch_units_[-1] == grid.n_units_
    assert grid.quantization_error_[-1] < grid.quantization_error_[0]


def test_steps_per_unit_scales_the_stages(square):
    constant = GrowingGridTransformer(
        max_units=16,
        growth_steps=300,
        fine_tuning_steps=500,
        steps_per_unit=False,
        random_state=0,
    ).fit(square)
    # 6 stages of 300 updates (4 insertions to 4 × 4, a fifth would exceed 16) + 500.
    assert constant.grid_shape_ == (4, 4)
    assert constant.n_growth_updates_ == 5 * 300
    assert constant.n_updates_ == 5 * 300 + 500


def test_same_seed_same_weights_and_different_seed_different(square):
    def fit(seed):
        return GrowingGridTransformer(max_units=20, random_state=seed).fit(square)

    assert_array_equal(fit(3).weights_, fit(3).weights_)
    assert not np.array_equal(fit(3).weights_, fit(4).weights_)


def test_partial_fit_continues_fine_tuning_at_fixed_size(square):
    grid = GrowingGridTransformer(max_units=20, random_state=0)
    fitted = GrowingGridTransformer(max_units=20, random_state=0).fit(square)
    grid.partial_fit(square)
    assert_array_equal(grid.weights_, fitted.weights_)
    before = grid.weights_.copy()
    grid.partial_fit(square[:300])
    assert grid.grid_shape_ == fitted.grid_shape_
    assert grid.n_iter_ == fitted.n_iter_ + 1
    assert grid.n_updates_ == fitted.n_updates_ + 300
    moved = np.abs(grid.weights_ - before).max()
    # At learning_rate_final (0.005) one pass nudges the weights only a little.
    assert 0 < moved < 0.05


# -- the update kernel ---------------------------------------------------------


def test_direct_neighbourhood_moves_only_the_winner_and_its_four_neighbours():
    weights = np.zeros((9, 2))
    wins = np.zeros(9, dtype=np.int64)
    weights[4] = [0.1, 0.1]  # the centre of a 3 × 3 grid wins
    x = np.array([[1.0, 1.0]])
    train_city_block(weights, 3, x, np.array([0]), np.array([0.5]), 1.0, 1, wins)
    moved = np.abs(weights).sum(axis=1) > 0
    assert_array_equal(moved.reshape(3, 3), [[0, 1, 0], [1, 1, 1], [0, 1, 0]])
    assert_allclose(weights[4], 0.1 + 0.5 * 0.9)
    assert_allclose(weights[1], 0.5 * np.exp(-0.5))
    assert wins.tolist() == [0, 0, 0, 0, 1, 0, 0, 0, 0]


def test_gaussian_neighbourhood_uses_city_block_distance():
    weights = np.zeros((25, 1))
    weights[12] = 0.5  # the centre of a 5 × 5 grid wins
    before = weights.copy()
    wins = np.zeros(25, dtype=np.int64)
    train_city_block(weights, 5, np.ones((1, 1)), np.array([0]), np.array([1.0]), 1.0, 2, wins)
    rate = ((weights - before) / (1 - before))[:, 0].reshape(5, 5)
    assert_allclose(rate[2, 2], 1.0)
    assert_allclose(rate[1, 1], np.exp(-2.0))  # diagonal: d1 = 2, not sqrt(2)
    assert_allclose(rate[0, 2], np.exp(-2.0))
    assert rate[0, 0] == 0 and rate[0, 1] == 0  # d1 = 4 and 3: beyond the reach of 2


# -- interface shared with the SOM ----------------------------------------------


@pytest.mark.parametrize("output, width", [("coordinates", 2), ("index", 1), ("activation", None)])
def test_sequences_map_frame_by_frame_like_the_som(output, width):
    rng = np.random.default_rng(1)
    sequences = [rng.normal(size=(t, 4, 3)) for t in (5, 9, 1, 7)]
    grid = GrowingGridTransformer(max_units=9, output=output, random_state=0).fit(sequences)
    width = width or grid.n_units_
    listed = grid.transform(sequences)
    assert [t.shape for t in listed] == [(t, width) for t in (5, 9, 1, 7)]
    padded = grid.transform(pad_sequences(sequences))
    for seq, row in zip(listed, padded):
        assert_allclose(row[: len(seq)], seq)
        assert np.all(np.isnan(row[len(seq) :]))


def test_growing_grid_and_som_stand_in_for_each_other_in_a_pipeline(square):
    first = GrowingGridTransformer(max_units=16, output="coordinates", random_state=0)
    second = SOMTransformer(3, 3, n_epochs=2, random_state=0)
    pipe = make_pipeline(first, second).fit(square)
    assert pipe.transform(square).shape == (len(square), 9)
    swapped = make_pipeline(
        SOMTransformer(4, 4, n_epochs=2, output="coordinates", random_state=0),
        GrowingGridTransformer(max_units=9, random_state=0),
    ).fit(square)
    assert swapped.transform(square).shape == (len(square), swapped[-1].n_units_)
    assert swapped.get_feature_names_out().shape == (swapped[-1].n_units_,)


def test_quality_measures_and_plot(square):
    import matplotlib

    matplotlib.use("Agg")
    grid = GrowingGridTransformer(max_units=20, random_state=0).fit(square)
    hits = grid.hit_counts(square)
    assert hits.shape == grid.grid_shape_ and hits.sum() == len(square)
    assert grid.umatrix().shape == grid.grid_shape_
    assert grid.plot_map().collections
    indices = grid.set_params(output="index").transform(square)[:, 0]
    assert_array_equal(grid.predict(square), indices)


def test_search_space_names_real_parameters():
    space = search_space(GrowingGridTransformer())
    assert {"max_units", "growth_steps", "learning_rate", "sigma", "neighborhood"} <= set(space)


# -- bad input -----------------------------------------------------------------


@pytest.mark.parametrize(
    "params, X, match",
    [
        ({}, np.array([[0.0, np.nan], [1.0, 2.0]]), "NaN"),
        ({}, np.empty((0, 2)), "0 sample"),
        ({"max_units": 3}, np.ones((5, 2)), "max_units"),
        ({"learning_rate": 0.01, "learning_rate_final": 0.1}, np.ones((5, 2)), "decays"),
        ({"init": np.zeros((3, 2))}, np.ones((5, 2)), "init has shape"),
        ({"neighborhood": "ring"}, np.ones((5, 2)), "neighborhood"),
    ],
)
def test_bad_input_is_rejected_clearly(params, X, match):
    with pytest.raises(ValueError, match=match):
        GrowingGridTransformer(**params).fit(X)


def test_transform_rejects_frames_of_another_size(square):
    grid = GrowingGridTransformer(max_units=9, random_state=0).fit(square)
    with pytest.raises(ValueError, match="features"):
        grid.transform(np.ones((3, 3)))
    with pytest.raises(ValueError, match="features"):
        grid.partial_fit(np.ones((3, 3)))


def test_input_is_not_modified(square):
    X = square.copy()
    GrowingGridTransformer(max_units=9, random_state=0).fit(X)
    assert_array_equal(X, square)
