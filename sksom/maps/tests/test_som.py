import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal

from sksom.maps import SOMTransformer, decay_schedule, grid_coordinates
from sksom.maps._base import BaseMap
from sksom.maps._kernels import (
    neighborhood_means,
    rectangular_neighborhood_means,
    sum_by_unit,
    train_online_epoch,
)
from sksom.utils import pad_sequences
from sksom.utils._testing import gamma


@pytest.fixture(scope="module")
def square(square):
    # The first 1500 of the shared points (the same draws): the online tests fit many maps.
    return square[:1500]


@pytest.fixture(scope="module")
def skeletons():
    rng = np.random.default_rng(1)
    return [rng.normal(size=(t, 4, 3)) for t in (5, 9, 1, 7)]


def _ordering_r2(som):
    """R² of a linear fit of the weights on the grid coordinates (1 = flat, ordered sheet)."""
    design = np.column_stack([som.unit_coordinates_, np.ones(som.n_units_)])
    fitted = design @ np.linalg.lstsq(design, som.weights_, rcond=None)[0]
    residual = ((som.weights_ - fitted) ** 2).sum()
    return 1 - residual / ((som.weights_ - som.weights_.mean(axis=0)) ** 2).sum()


# -- convergence -------------------------------------------------------------


@pytest.mark.parametrize(
    "params",
    [
        {"algorithm": "online"},
        {"algorithm": "online", "topology": "hexagonal", "decay": "inverse"},
        {"algorithm": "online", "decay_rate": 0.999, "learning_rate_final": 0.02},
        {"algorithm": "batch", "n_epochs": 15, "sigma_final": 0.5},
    ],
)
def test_uniform_square_gives_ordered_grid(square, params):
    som = SOMTransformer(8, 8, random_state=0, **params).fit(square)
    assert som.topographic_error(square) < 0.05
    # 64 units quantise the unit square to about half their spacing of 1/8.
    assert som.quantization_error(square) < 0.08
    assert _ordering_r2(som) > 0.9
    hits = som.hit_counts(square)
    assert hits.shape == (8, 8) and hits.sum() == len(square) and hits.min() > 0


@pytest.mark.parametrize("algorithm", ["online", "batch"])
def test_pca_init_on_a_rectangle_gives_an_ordered_elongated_grid(square, algorithm):
    X = square * [2.0, 1.0]
    som = SOMTransformer(10, 5, init="pca", algorithm=algorithm, n_epochs=15, sigma_final=0.5)
    som.fit(X)
    assert som.topographic_error(X) < 0.05
    assert _ordering_r2(som) > 0.9
    grid = som.weights_grid()
    # The long side of the grid spans the long side of the data (rows 0.2 apart).
    assert np.ptp(grid[:, 2, 0]) > 1.5 and np.ptp(grid[5, :, 1]) > 0.6


def test_training_lowers_the_error_curve(square):
    som = SOMTransformer(6, 6, n_epochs=8, random_state=0).fit(square)
    assert som.quantization_error_.shape == (8,)
    assert som.quantization_error_[-1] < 0.5 * som.quantization_error_[0]


def test_unfolded_map_has_lower_topographic_error_than_a_shuffled_one(square):
    som = SOMTransformer(8, 8, random_state=0).fit(square)
    twisted = SOMTransformer(8, 8, random_state=0).fit(square)
    twisted.weights_ = np.random.default_rng(0).permutation(twisted.weights_)
    assert som.topographic_error(square) < 0.05 < 0.5 < twisted.topographic_error(square)


# -- the update rule, neighbourhood and schedules ------------------------------


@pytest.mark.parametrize("topology, row_step", [("rectangular", 1.0), ("hexagonal", 0.75**0.5)])
@pytest.mark.parametrize("winner", [24, 17, 0])
def test_online_update_follows_the_gaussian_neighbourhood(topology, row_step, winner):
    coords = grid_coordinates(7, 7, topology)
    weights = np.zeros((49, 2))
    weights[winner] = [0.5, 0.5]
    x = np.ones((1, 2))
    before = weights.copy()
    alpha, sigma, truncate = 0.3, 1.5, 2.0
    wins = np.zeros(49, dtype=np.int64)
    args = (x, np.array([0]), np.array([alpha]), np.array([sigma]), truncate, wins)
    train_online_epoch(weights, coords, 7, row_step, *args)
    assert wins[winner] == 1 and wins.sum() == 1
    d2 = ((coords - coords[winner]) ** 2).sum(axis=1)
    rate = np.where(d2 <= (truncate * sigma) ** 2, alpha * np.exp(-d2 / (2 * sigma**2)), 0.0)
    assert_allclose(weights, before + rate[:, None] * (x - before))
    assert np.all(weights[d2 > 9] == 0) and np.sum(d2 > 9) > 5  # beyond the cut nothing moves


def test_batch_step_with_tiny_radius_is_a_kmeans_step():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(200, 3))
    units = rng.integers(0, 6, size=200)
    units[:6] = np.arange(6)  # every unit holds a sample
    sums, counts = sum_by_unit(X, units, 6)
    weights = np.zeros((6, 3))
    neighborhood_means(grid_coordinates(2, 3), sums, counts, 0.01, 4.0, weights)
    expected = np.array([X[units == u].mean(axis=0) for u in range(6)])
    assert_allclose(weights, expected)


def test_batch_step_keeps_units_without_samples_in_reach():
    X = np.ones((4, 2))
    weights = np.full((3, 2), 7.0)
    sums, counts = sum_by_unit(X, np.zeros(4, dtype=np.int64), 3)
    neighborhood_means(grid_coordinates(1, 3), sums, counts, 0.1, 4.0, weights)
    assert_allclose(weights, [[1, 1], [7, 7], [7, 7]])


@settings(max_examples=60, deadline=None)
@given(
    n_rows=st.integers(1, 12),
    n_columns=st.integers(1, 12),
    sigma=st.floats(0.05, 20.0),
    truncate=st.floats(0.3, 8.0),
    seed=st.integers(0, 2**16),
)
def test_rectangular_batch_step_equals_the_unit_by_unit_sums(
    n_rows, n_columns, sigma, truncate, seed
):
    # The two 1-D passes keep the disc of the truncation: the same terms as summing
    # over every pair of units, so the same means to rounding, units out of reach kept.
    rng = np.random.default_rng(seed)
    n_units = n_rows * n_columns
    counts = rng.integers(0, 3, size=n_units) * rng.integers(0, 2, size=n_units)
    sums = rng.normal(size=(n_units, 3)) * counts[:, None]
    start = rng.normal(size=(n_units, 3))
    expected, separable = start.copy(), start.copy()
    coordinates = grid_coordinates(n_rows, n_columns)
    neighborhood_means(coordinates, sums, counts.astype(float), sigma, truncate, expected)
    rectangular_neighborhood_means(
        n_rows, n_columns, sums, counts.astype(float), sigma, truncate, separable
    )
    assert_allclose(separable, expected, rtol=1e-12, atol=1e-12)


def test_rectangular_batch_step_cuts_the_neighbourhood_at_a_disc():
    # On a 9 x 9 grid with one sample in the centre (4, 4) and a cut at radius 3, the
    # corners of the 7 x 7 box around it are out of reach and keep their weights.
    sums, counts = np.zeros((81, 1)), np.zeros(81)
    sums[40], counts[40] = 5.0, 1.0
    weights = np.full((81, 1), -1.0)
    rectangular_neighborhood_means(9, 9, sums, counts, 1.0, 3.0, weights)
    distance = np.hypot(*(grid_coordinates(9, 9) - [4, 4]).T)
    assert_allclose(weights[distance <= 3, 0], 5.0)
    assert_array_equal(weights[distance > 3, 0], -1.0)
    assert weights[1 * 9 + 1, 0] == -1.0 and weights[1 * 9 + 4, 0] == pytest.approx(5.0)


@pytest.mark.parametrize("topology", ["rectangular", "hexagonal"])
def test_batch_fit_equals_the_unit_by_unit_batch_step(square, topology, monkeypatch):
    som = SOMTransformer(6, 5, algorithm="batch", topology=topology, init="pca", n_epochs=6)
    fitted = som.fit(square).weights_
    monkeypatch.setattr(
        SOMTransformer,
        "_batch_step",
        lambda self, sums, counts, sigma: neighborhood_means(
            self.unit_coordinates_, sums, counts, sigma, self.neighborhood_truncate, self.weights_
        ),
    )
    assert_allclose(som.fit(square).weights_, fitted, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("kind", ["exponential", "linear", "inverse"])
def test_schedules_decay_from_start_to_final(kind):
    values = decay_schedule(kind, 2.0, 0.1, np.arange(101), n_steps=100)
    assert values[0] == 2.0 and values[-1] == pytest.approx(0.1)
    assert np.all(np.diff(values) < 0)
    assert_array_equal(decay_schedule(kind, 2.0, 0.1, [150, 1000], n_steps=100), [0.1, 0.1])


def test_thesis_schedule_multiplies_per_update_down_to_the_floor():
    values = decay_schedule("exponential", 0.5, 0.01, np.arange(60000), 10, rate=0.9999)
    assert_allclose(values[:3], [0.5, 0.5 * 0.9999, 0.5 * 0.9999**2])
    floor_step = int(np.ceil(np.log(0.01 / 0.5) / np.log(0.9999)))
    assert values[floor_step - 1] > 0.01 and np.all(values[floor_step:] == 0.01)


def test_inverse_schedule_ending_at_a_third_is_minisoms_asymptotic_decay():
    t = np.arange(1000)
    assert_allclose(decay_schedule("inverse", 0.5, 0.5 / 3, t, 1000), 0.5 / (1 + t / 500))


class _Spy:
    """Records the schedules that reach the online kernel."""

    def __init__(self, monkeypatch):
        self.alphas, self.sigmas = [], []
        original = BaseMap._train_online_epoch

        def spy(som, X, order, alphas, sigmas, truncate, wins=None):
            self.alphas.append(alphas.copy())
            self.sigmas.append(sigmas.copy())
            return original(som, X, order, alphas, sigmas, truncate, wins)

        monkeypatch.setattr(BaseMap, "_train_online_epoch", spy)


def test_per_update_schedule_starts_covering_the_map_and_ends_at_the_floors(square, monkeypatch):
    spy = _Spy(monkeypatch)
    SOMTransformer(10, 6, n_epochs=3, random_state=0).fit(square[:300])
    alphas, sigmas = np.concatenate(spy.alphas), np.concatenate(spy.sigmas)
    assert len(alphas) == 900
    assert sigmas[0] == 5.0 and alphas[0] == 0.5
    assert np.all(np.diff(alphas) < 0) and np.all(np.diff(sigmas) < 0)
    assert alphas[-1] == pytest.approx(0.01, rel=0.01)
    assert sigmas[-1] == pytest.approx(1.0, rel=0.01)


def test_per_epoch_schedule_is_constant_within_an_epoch(square, monkeypatch):
    spy = _Spy(monkeypatch)
    SOMTransformer(4, 4, n_epochs=3, decay="linear", decay_step="epoch", random_state=0).fit(
        square[:50]
    )
    assert [len(np.unique(a)) for a in spy.alphas] == [1, 1, 1]
    firsts = [a[0] for a in spy.alphas]
    assert firsts == [0.5, pytest.approx(0.255), 0.01]  # the last epoch is at the floor


def test_schedules_must_decay(square):
    with pytest.raises(ValueError, match="sigma_final=3.*larger than the start"):
        SOMTransformer(4, 4, sigma=2.0, sigma_final=3.0).fit(square)
    for decay in ("exponential", "inverse"):
        with pytest.raises(ValueError, match="learning_rate_final=0 needs decay='linear'"):
            SOMTransformer(4, 4, learning_rate_final=0.0, decay=decay).fit(square)
    SOMTransformer(4, 4, learning_rate_final=0.0, decay="linear", n_epochs=1).fit(square)
    SOMTransformer(4, 4, learning_rate_final=0.0, decay_rate=0.99, n_epochs=1).fit(square)


# -- initialisation and grids -------------------------------------------------------


def _initial_weights(X, n_rows, n_columns, init):
    """Weights after an epoch with a negligible learning rate: the initial ones."""
    som = SOMTransformer(n_rows, n_columns, n_epochs=1, init=init, random_state=0)
    return som.set_params(learning_rate=1e-12, learning_rate_final=1e-12).fit(X).weights_


def test_initialisations(square):
    X = square * [3.0, 1.0] + [10.0, -5.0]
    low, high = X.min(axis=0), X.max(axis=0)
    uniform = _initial_weights(X, 5, 4, "random")
    assert np.all((uniform >= low) & (uniform <= high))
    samples = _initial_weights(X, 5, 4, "sample")
    nearest = np.abs(samples[:, None] - X[None]).sum(axis=2).min(axis=1)
    assert np.all(nearest < 1e-6)
    plane = _initial_weights(X, 5, 4, "pca").reshape(5, 4, 2)
    # The long side of the grid spans the long axis of the data, centred on the mean.
    assert np.ptp(plane[:, 0, 0]) > 2 * np.ptp(plane[0, :, 0])
    assert_allclose(plane.mean(axis=(0, 1)), X.mean(axis=0), atol=1e-6)


def test_given_initial_weights_are_copied_and_checked(square):
    start = np.random.default_rng(0).uniform(size=(3, 4, 2))
    som = SOMTransformer(3, 4, n_epochs=1, init=start, random_state=0)
    som.set_params(learning_rate=1e-9, learning_rate_final=1e-9).fit(square)
    assert_allclose(som.weights_, start.reshape(12, 2), atol=1e-5)
    assert not np.shares_memory(som.weights_, start)
    with pytest.raises(ValueError, match=r"init has shape \(3, 4, 2\), but a 4 x 3 map"):
        SOMTransformer(4, 3, init=start).fit(square)
    with pytest.raises(ValueError, match="init contains NaN"):
        SOMTransformer(3, 4, init=np.full((12, 2), np.nan)).fit(square)


def test_pca_init_needs_two_frames():
    with pytest.raises(ValueError, match="n_samples = 1"):
        SOMTransformer(2, 2, init="pca").fit(np.ones((1, 3)))


def test_hexagonal_grid_has_six_neighbours_inside():
    som = SOMTransformer(5, 5, topology="hexagonal", n_epochs=1, random_state=0)
    som.fit(np.random.default_rng(0).normal(size=(50, 2)))
    pairs = som._adjacent_pairs()
    degree = np.bincount(pairs.ravel(), minlength=25).reshape(5, 5)
    assert np.all(degree[1:-1, 1:-1] == 6)
    rect = SOMTransformer(5, 5, n_epochs=1).fit(np.zeros((3, 2)))._adjacent_pairs()
    assert np.all(np.bincount(rect.ravel()).reshape(5, 5)[1:-1, 1:-1] == 4)


# -- outputs -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def fitted(square):
    return SOMTransformer(6, 5, n_epochs=3, random_state=0).fit(square)


def test_outputs_agree_with_each_other(fitted, square):
    X = square[:100]
    winners = fitted.predict(X)
    distances = fitted.set_params(output="distance").transform(X)
    assert_allclose(distances, np.linalg.norm(X[:, None] - fitted.weights_[None], axis=2))
    assert_array_equal(winners, distances.argmin(axis=1))
    activation = fitted.set_params(output="activation").transform(X)
    assert_array_equal(activation.argmax(axis=1), winners)
    assert_array_equal(fitted.set_params(output="index").transform(X)[:, 0], winners)
    coordinates = fitted.set_params(output="coordinates").transform(X)
    assert_array_equal(coordinates, fitted.unit_coordinates_[winners])
    assert_allclose(fitted.quantization_error(X), distances.min(axis=1).mean())
    fitted.set_params(output="activation")


def test_activation_options(fitted, square):
    X = square[:50]
    distance = fitted.set_params(output="distance").transform(X)
    auto = fitted.set_params(output="activation").transform(X)
    # "auto": the mean distance between the weights of grid neighbours.
    grid = fitted.weights_grid()
    steps = [np.diff(grid, axis=0), np.diff(grid, axis=1)]
    resolution = np.concatenate([np.linalg.norm(s, axis=2).ravel() for s in steps]).mean()
    assert_allclose(auto, np.exp(-distance / resolution))
    squared = fitted.set_params(activation_distance="squared", activation_scale=0.1)
    assert_allclose(squared.transform(X), np.exp(-(distance**2) / 0.1))
    sharp = fitted.set_params(
        activation_distance="euclidean", activation_normalize=True, activation_contrast=3.0
    ).transform(X)
    normalised = np.exp(-distance / 0.1) / np.exp(-distance / 0.1).max(axis=1, keepdims=True)
    assert_allclose(sharp, normalised**3)
    assert_allclose(sharp.max(axis=1), 1.0)
    fitted.set_params(activation_scale="auto", activation_normalize=False, activation_contrast=1.0)


def test_normalised_activation_survives_frames_far_from_the_map(fitted):
    far = np.full((2, 2), 1e6)
    activation = fitted.set_params(activation_normalize=True).transform(far)
    fitted.set_params(activation_normalize=False)
    assert_allclose(activation.max(axis=1), 1.0)


def test_feature_names_follow_the_output(fitted):
    assert len(fitted.get_feature_names_out()) == 30
    assert list(fitted.set_params(output="coordinates").get_feature_names_out()) == [
        "somtransformer0",
        "somtransformer1",
    ]
    fitted.set_params(output="activation")


def test_umatrix_peaks_at_the_gap_between_two_clusters():
    rng = np.random.default_rng(0)
    X = np.concatenate([rng.normal(0, 0.1, (200, 1)), rng.normal(10, 0.1, (200, 1))])
    som = SOMTransformer(1, 8, n_epochs=5, random_state=0).fit(X)
    umatrix = som.umatrix()[0]
    winners = som.predict(X)
    left, right = np.unique(winners[:200]), np.unique(winners[200:])
    # The largest U-matrix values sit on the two units either side of the gap,
    # which lies between the two clusters' winners.
    top_two = np.sort(np.argsort(umatrix)[-2:])
    assert top_two[1] - top_two[0] == 1
    assert left.max() <= top_two[0] < top_two[1] <= right.min() or (
        right.max() <= top_two[0] < top_two[1] <= left.min()
    )


def test_plot_map_draws_one_marker_per_unit(fitted, square):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = fitted.plot_map(fitted.hit_counts(square), label="hits")
    assert ax.collections[0].get_offsets().shape == (30, 2)
    assert ax.collections[0].colorbar.ax.get_ylabel() == "hits"  # every colour bar labelled
    ax = fitted.plot_map()
    assert ax.collections[0].colorbar.ax.get_ylabel() == "U-matrix (mean distance to neighbours)"
    with pytest.raises(ValueError, match="values has 3 entries but the map has 30 units"):
        fitted.plot_map(np.ones(3))
    plt.close("all")


# -- sequences --------------------------------------------------------------------------


@pytest.mark.parametrize("output, width", [("activation", 12), ("coordinates", 2), ("index", 1)])
def test_sequences_in_every_container(skeletons, output, width):
    som = SOMTransformer(3, 4, n_epochs=2, output=output, random_state=0).fit(skeletons)
    assert som.n_features_in_ == 12 and som.frame_shape_in_ == (4, 3)
    listed = som.transform(skeletons)
    assert [t.shape for t in listed] == [(len(s), width) for s in skeletons]
    padded = som.transform(pad_sequences(skeletons))
    assert padded.shape == (4, 9, width)
    for seq, out, pad in zip(skeletons, listed, padded):
        assert_array_equal(pad[: len(seq)], out)
        assert np.all(np.isnan(pad[len(seq) :]))
    table = np.concatenate([s.reshape(len(s), -1) for s in skeletons])
    with pytest.raises(ValueError, match="frames of shape"):
        som.transform(table)  # fitted on skeleton frames
    flat = SOMTransformer(3, 4, n_epochs=2, output=output, random_state=0).fit(table)
    assert_array_equal(flat.weights_, som.weights_)
    assert_array_equal(flat.transform(table), np.concatenate(listed))
    predicted = som.predict(skeletons)
    assert [p.shape for p in predicted] == [(len(s),) for s in skeletons]
    assert_array_equal(np.concatenate(predicted), flat.predict(table))


def test_fit_on_list_equals_fit_on_padded(skeletons):
    a = SOMTransformer(3, 3, n_epochs=2, random_state=0).fit(skeletons)
    b = SOMTransformer(3, 3, n_epochs=2, random_state=0).fit(pad_sequences(skeletons))
    assert_array_equal(a.weights_, b.weights_)


# -- determinism and partial_fit ------------------------------------------------------------


@pytest.mark.parametrize("algorithm", ["online", "batch"])
def test_same_seed_same_weights_whatever_the_thread_count(square, algorithm):
    def weights(seed, threads):
        before = numba.get_num_threads()
        numba.set_num_threads(threads)
        try:
            som = SOMTransformer(6, 6, n_epochs=3, algorithm=algorithm, random_state=seed)
            return som.fit(square).weights_
        finally:
            numba.set_num_threads(before)

    reference = weights(0, numba.config.NUMBA_NUM_THREADS)
    assert_array_equal(weights(0, 1), reference)
    assert not np.allclose(weights(1, 1), reference)


def test_fit_equals_n_epochs_partial_fits(square):
    params = dict(n_rows=5, n_columns=5, n_epochs=4, random_state=3)
    fitted = SOMTransformer(**params).fit(square)
    streamed = SOMTransformer(**params)
    for _ in range(4):
        streamed.partial_fit(square)
    assert_array_equal(streamed.weights_, fitted.weights_)
    assert_array_equal(streamed.quantization_error_, fitted.quantization_error_)
    assert streamed.n_iter_ == fitted.n_iter_ == 4


@pytest.mark.parametrize("algorithm", ["online", "batch"])
def test_partial_fit_after_fit_fine_tunes_at_the_floors(square, algorithm, monkeypatch):
    som = SOMTransformer(5, 5, n_epochs=3, algorithm=algorithm, random_state=0).fit(square)
    before = som.weights_.copy()
    error = som.quantization_error(square)
    spy = _Spy(monkeypatch)
    som.partial_fit(square[:300])
    assert som.n_iter_ == 4
    assert_array_equal(spy.alphas[0], 0.01)
    assert_array_equal(spy.sigmas[0], 1.0)
    assert not np.array_equal(som.weights_, before)
    assert som.quantization_error(square) < 1.1 * error


def test_partial_fit_rejects_a_new_feature_count(square):
    som = SOMTransformer(3, 3).partial_fit(square)
    with pytest.raises(ValueError, match="3 features"):
        som.partial_fit(np.ones((5, 3)))


# -- bad input --------------------------------------------------------------------------------


def test_bad_input_errors(fitted, skeletons):
    with pytest.raises(ValueError, match="3 features"):
        fitted.transform(np.ones((4, 3)))
    with pytest.raises(ValueError, match="NaN"):
        fitted.transform(np.array([[0.0, np.nan]]))
    bad = [s.copy() for s in skeletons]
    bad[2][0, 1, 1] = np.nan
    with pytest.raises(ValueError, match="Sequence 2 contains NaN"):
        SOMTransformer(2, 2).fit(bad)
    with pytest.raises(ValueError, match="no sequences"):
        SOMTransformer(2, 2).fit([])
    with pytest.raises(ValueError, match="Sequence 1 is empty"):
        SOMTransformer(2, 2).fit([np.ones((3, 2)), np.ones((0, 2))])
    with pytest.raises(ValueError, match="0 sample"):
        SOMTransformer(2, 2).fit(np.ones((0, 2)))
    with pytest.raises(ValueError, match="n_rows"):
        SOMTransformer(0, 2).fit(np.ones((3, 2)))


def test_inputs_are_not_modified(skeletons):
    copies = [s.copy() for s in skeletons]
    som = SOMTransformer(3, 3, n_epochs=2, random_state=0).fit(skeletons)
    som.partial_fit(skeletons)
    som.transform(skeletons)
    for seq, copy in zip(skeletons, copies):
        assert_array_equal(seq, copy)


def test_float32_input_gives_the_float64_result(square):
    som = SOMTransformer(4, 4, n_epochs=2, random_state=0).fit(square)
    # The cast moves a frame by at most u |x| (u: float32's unit roundoff), hence every
    # distance (1-Lipschitz in x) and the winner's; the expanded product's float64
    # rounding, under the square root near a unit, adds sqrt(2 γ_3) (|x| + |w|) to each.
    # The activity exp(-c (s - s_min) / scale) moves by 2 c shift / scale, relatively.
    x_norm = np.linalg.norm(square, axis=1).max()
    w_norm = np.linalg.norm(som.weights_, axis=1).max()
    shift = np.finfo(np.float32).eps / 2 * x_norm + np.sqrt(2 * gamma(3, "f8")) * (x_norm + w_norm)
    rtol = 2 * shift * som.activation_contrast / som._activation_scale()
    assert rtol < 1e-5  # the bound is tight enough to test something
    assert_allclose(som.transform(square.astype(np.float32)), som.transform(square), rtol=rtol)


def test_prototype_output_is_the_winners_weight_vector():
    X = np.random.default_rng(0).normal(size=(300, 3))
    som = SOMTransformer(4, 4, n_epochs=3, output="prototype", random_state=0).fit(X)
    winners = som.predict(X)
    np.testing.assert_array_equal(som.transform(X), som.weights_[winners])
    sequences = [X[:10], X[10:25]]
    out = som.transform(sequences)
    assert [o.shape for o in out] == [(10, 3), (15, 3)]
    assert list(som.get_feature_names_out(["a", "b", "c"])) == ["a", "b", "c"]


def test_automatic_activation_scale_follows_the_net_input():
    X = np.random.default_rng(1).uniform(size=(400, 2))
    euclidean = SOMTransformer(5, 5, n_epochs=3, random_state=0).fit(X)
    squared = SOMTransformer(5, 5, n_epochs=3, activation_distance="squared", random_state=0).fit(X)
    resolution = euclidean._activation_scale()
    assert squared._activation_scale() == pytest.approx(resolution**2)
    # Either way a unit one resolution away from a frame has exp(-1) of the winner's activity.
    for som in (euclidean, squared):
        frame = som.weights_[:1] + [[resolution, 0.0]]
        activity = som.transform(frame)[0]
        assert activity[0] == pytest.approx(np.exp(-1.0))
