"""Fritzke's growing grid: a self-organizing map that finds its own size."""

from numbers import Integral, Real

import numpy as np
from sklearn.utils import check_random_state

from ..utils._docstrings import fill_doc
from ..utils._search_space import Categorical, Float, Int
from ..utils._sklearn_compat import Interval, StrOptions
from ._base import BaseMap, _as_dtype, decay_schedule
from ._growing_kernels import train_city_block

__all__ = ["GrowingGridTransformer"]

# Fritzke's Gaussian is cut at 4 radii (G < 3.4e-4), as in the SOM.
_GAUSSIAN_TRUNCATE = 4.0


def busiest_insertion(weights_grid, wins_grid):
    """Where Fritzke's rule inserts: next to the busiest unit, towards its farthest neighbour.

    Parameters
    ----------
    weights_grid : ndarray of shape (n_rows, n_columns, n_features)
        Unit weights on the grid.
    wins_grid : ndarray of shape (n_rows, n_columns)
        Wins of every unit since the last insertion.

    Returns
    -------
    axis : {0, 1}
        0 to insert a row, 1 to insert a column.
    index : int
        The new row or column goes between ``index`` and ``index + 1``.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.maps._growing_grid import busiest_insertion
    >>> weights = np.array([[[0.0], [1.0]], [[5.0], [6.0]]])   # rows far apart
    >>> busiest_insertion(weights, np.array([[0, 3], [1, 0]]))
    (0, 0)
    """
    n_rows, n_columns = wins_grid.shape
    row, column = np.unravel_index(np.argmax(wins_grid), wins_grid.shape)
    neighbours = [
        (r, c)
        for r, c in ((row - 1, column), (row + 1, column), (row, column - 1), (row, column + 1))
        if 0 <= r < n_rows and 0 <= c < n_columns
    ]
    gaps = [np.linalg.norm(weights_grid[r, c] - weights_grid[row, column]) for r, c in neighbours]
    far_row, far_column = neighbours[int(np.argmax(gaps))]
    if far_row != row:
        return 0, int(min(row, far_row))
    return 1, int(min(column, far_column))


def insert_between(weights_grid, axis, index):
    """The grid with a new row or column between ``index`` and ``index + 1``.

    The new units' weights are the means of their two neighbours across it.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.maps._growing_grid import insert_between
    >>> insert_between(np.array([[[0.0], [4.0]], [[2.0], [6.0]]]), 1, 0)[..., 0].tolist()
    [[0.0, 2.0, 4.0], [2.0, 4.0, 6.0]]
    """
    middle = 0.5 * (weights_grid.take(index, axis=axis) + weights_grid.take(index + 1, axis=axis))
    return np.insert(weights_grid, index + 1, middle, axis=axis)


@fill_doc
class GrowingGridTransformer(BaseMap):
    """Fritzke's growing grid over the frames of sequences.

    A rectangular self-organizing map that starts as a 2 × 2 grid and grows
    whole rows and columns where the data needs units (B. Fritzke, "Growing
    Grid — a self-organizing network with constant neighborhood range and
    adaptation strength", Neural Processing Letters 2(5), 1995). Each update
    moves the units near the winner ``c``, ``w += alpha G (x - w)``, with
    ``G = exp(-d(u, c)² / (2 sigma²))`` of the city-block grid distance ``d``
    (Fritzke's ``d1``) and a radius ``sigma`` that never changes.

    - **Growth.** ``alpha = learning_rate`` is constant. Every unit counts its
      wins. After each stage of ``growth_steps`` updates (times the number of
      units when ``steps_per_unit``) the unit with most wins and its direct
      neighbour with the most distant weights get a new row or column between
      them, with interpolated weights, and the counters restart. Growth stops
      before an insertion would exceed ``max_units`` units, or when the mean
      winner distance of a stage is at most ``target_error``.
    - **Fine-tuning.** The size is fixed and ``alpha`` decays from
      ``learning_rate`` to ``learning_rate_final`` over ``fine_tuning_steps``
      updates (times the number of units when ``steps_per_unit``).

    Frames are drawn in epochs: passes over the training frames, each in a
    new random order, continued across phase boundaries. It shares the
    outputs, quality measures and plots of
    :class:`~sksom.maps.SOMTransformer`, so either map can stand in either
    layer of a pipeline. :meth:`partial_fit` on an unfitted grid is ``fit``
    (growth and fine-tuning); on a fitted one it keeps the size and continues
    the fine-tuning schedule, at ``learning_rate_final`` once it is over.
    Read more in ``docs/growing_grid.md``.

    Parameters
    ----------
    max_units : int, default=100
        Most units the grid may have.
    target_error : float, default=None
        Stop growing once a stage's mean winner distance is at most this.
    growth_steps : int, default=30
        Updates per growth stage (Fritzke's ``lambda_g``).
    fine_tuning_steps : int, default=100
        Updates of the fine-tuning phase (Fritzke's ``lambda_f``); 0 skips it.
    steps_per_unit : bool, default=True
        Multiply both step counts by the current number of units (Fritzke).
    learning_rate : float, default=0.1
        ``alpha`` while growing and at the start of fine-tuning (``epsilon_0``).
    learning_rate_final : float, default=0.005
        ``alpha`` at the end of fine-tuning (``epsilon_1``); also the rate of
        :meth:`partial_fit`.
    decay : {"exponential", "linear", "inverse"}, default="exponential"
        Shape of the fine-tuning schedule, see :func:`~sksom.maps.decay_schedule`
        (Fritzke: exponential).
    neighborhood : {"gaussian", "direct"}, default="gaussian"
        ``"gaussian"``: every unit within ``4 sigma`` grid steps (city-block)
        of the winner learns at ``alpha G``. ``"direct"``: only the winner
        (at ``alpha``) and its four direct grid neighbours (at
        ``alpha exp(-1 / (2 sigma²))``).
    sigma : float, default=0.7
        Constant neighbourhood radius in grid steps.
    init : {"sample", "random", "pca"} or array-like, default="sample"
        Weights of the starting 2 × 2 grid: random training frames
        (Fritzke), uniform in the bounding box of the frames, the plane of
        the two first principal components, or given weights of shape
        ``(4, n_features)`` or ``(2, 2, n_features)``.
    dtype : {"float64", "float32"}, default="float64"
        Floating type of the weights and of the training and matching
        arithmetic (frames are converted to it); the outputs have this type.
        See ``docs/maps.md`` for where ``"float32"`` changes results beyond
        rounding.
    output : {"activation", "coordinates", "index", "distance"}, default="activation"
        What ``transform`` returns per frame: the activities of all units,
        the winner's grid coordinates ``(row, column)``, the winner's index
        (as a float), or the distances to all units.
    activation_scale : "auto" or float, default="auto"
        ``sigma_a`` of the activity ``exp(-s / sigma_a)``. ``"auto"``: the
        mean distance between the weights of adjacent units.
    activation_distance : {"euclidean", "squared"}, default="euclidean"
        Net input ``s``: the distance or the squared distance.
    activation_contrast : float, default=1.0
        Exponent applied to the activities (after normalisation).
    activation_normalize : bool, default=False
        Divide each frame's activities by their maximum.
    random_state : int, RandomState instance or None, default=None
        Seeds the initialisation and the order of the frames.

    %(frame_attributes)s
    weights_ : ndarray of shape (n_units, `n_features_in_`)
        Unit weights, row-major on the grid.
    grid_shape_ : tuple of int
        Final ``(n_rows, n_columns)``.
    unit_coordinates_ : ndarray of shape (n_units, 2)
        Grid position ``(row, column)`` of every unit.
    n_insertions_ : int
        Rows and columns inserted while growing.
    n_growth_updates_ : int
        Updates of the growth phase.
    n_updates_ : int
        All updates (growth, fine-tuning and :meth:`partial_fit`).
    n_iter_ : int
        Epochs, the last of ``fit`` possibly partial, plus one per
        :meth:`partial_fit` call.
    quantization_error_ : ndarray of shape (`n_iter_`,)
        Per epoch, the mean distance of the frames to their winners when
        they were matched: the learning curve.
    epoch_updates_ : ndarray of shape (`n_iter_`,)
        Updates made by the end of every epoch.
    epoch_units_ : ndarray of shape (`n_iter_`,)
        Number of units at the end of every epoch.
    feature_names_in_ : ndarray of shape (`n_features_in_`,)
        Names of the features, when ``X`` is a DataFrame.

    See Also
    --------
    sksom.maps.SOMTransformer : The Kohonen map with a fixed size.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.maps import GrowingGridTransformer
    >>> X = np.random.default_rng(0).uniform(size=(2000, 2)) * [3.0, 1.0]
    >>> grid = GrowingGridTransformer(max_units=30, output="coordinates", random_state=0)
    >>> grid.fit_transform(X).shape
    (2000, 2)
    >>> grid.grid_shape_, grid.n_insertions_
    ((3, 10), 9)
    >>> bool(grid.quantization_error(X) < 0.2)
    True
    """

    _parameter_constraints: dict = {
        **BaseMap._parameter_constraints,
        "max_units": [Interval(Integral, 4, None, closed="left")],
        "target_error": [Interval(Real, 0, None, closed="left"), None],
        "growth_steps": [Interval(Integral, 1, None, closed="left")],
        "fine_tuning_steps": [Interval(Integral, 0, None, closed="left")],
        "steps_per_unit": ["boolean"],
        "learning_rate": [Interval(Real, 0, 1, closed="right")],
        "learning_rate_final": [Interval(Real, 0, 1, closed="right")],
        "decay": [StrOptions({"exponential", "linear", "inverse"})],
        "neighborhood": [StrOptions({"gaussian", "direct"})],
        "sigma": [Interval(Real, 0, None, closed="neither")],
    }

    def __init__(
        self,
        max_units=100,
        *,
        target_error=None,
        growth_steps=30,
        fine_tuning_steps=100,
        steps_per_unit=True,
        learning_rate=0.1,
        learning_rate_final=0.005,
        decay="exponential",
        neighborhood="gaussian",
        sigma=0.7,
        init="sample",
        dtype="float64",
        output="activation",
        activation_scale="auto",
        activation_distance="euclidean",
        activation_contrast=1.0,
        activation_normalize=False,
        random_state=None,
    ):
        self.max_units = max_units
        self.target_error = target_error
        self.growth_steps = growth_steps
        self.fine_tuning_steps = fine_tuning_steps
        self.steps_per_unit = steps_per_unit
        self.learning_rate = learning_rate
        self.learning_rate_final = learning_rate_final
        self.decay = decay
        self.neighborhood = neighborhood
        self.sigma = sigma
        self.init = init
        self.dtype = dtype
        self.output = output
        self.activation_scale = activation_scale
        self.activation_distance = activation_distance
        self.activation_contrast = activation_contrast
        self.activation_normalize = activation_normalize
        self.random_state = random_state

    def _search_space(self):
        return {
            # Wide enough for the grids of make_action_pipeline (up to 3600 units, 3 growth
            # and 10 fine-tuning steps per unit).
            "max_units": Int(16, 3600, log=True),
            "growth_steps": Int(2, 100, log=True),
            "fine_tuning_steps": Int(5, 300, log=True),
            "learning_rate": Float(0.02, 0.5, log=True),
            "sigma": Float(0.4, 2.0),
            "neighborhood": Categorical(("gaussian", "direct")),
        }

    def _fit(self, batch, y):
        X = _as_dtype(batch.flat_frames, self.dtype)
        self._start(X)
        self._grow(X)
        self._fine_tune(X)
        self._end_epoch()

    def _partial_fit(self, batch, first_call):
        if first_call:
            self._fit(batch, None)
            return
        X = _as_dtype(batch.flat_frames, self.weights_.dtype)
        self._order = self._rng.permutation(X.shape[0])
        self._position = 0
        self._present(X, X.shape[0], self._fine_tuning_rates)
        self._end_epoch()

    # -- phases --------------------------------------------------------------

    def _start(self, X):
        if self.learning_rate_final > self.learning_rate:
            raise ValueError(
                f"learning_rate_final={self.learning_rate_final} is larger than "
                f"learning_rate={self.learning_rate}; fine-tuning decays the rate."
            )
        self._rng = check_random_state(self.random_state)
        self._set_grid(2, 2)
        self.weights_ = self._initial_weights(X, 2, 2)
        self._wins = np.zeros(4, dtype=np.int64)
        self.n_insertions_ = 0
        self.n_updates_ = 0
        self.n_iter_ = 0
        self.quantization_error_ = np.empty(0)
        self.epoch_updates_ = np.empty(0, dtype=np.int64)
        self.epoch_units_ = np.empty(0, dtype=np.int64)
        self._order = self._rng.permutation(X.shape[0])
        self._position = 0
        self._epoch_error = 0.0

    def _steps(self, steps):
        return steps * self.n_units_ if self.steps_per_unit else steps

    def _grow(self, X):
        while True:
            error = self._present(X, self._steps(self.growth_steps), self._growth_rates)
            if self.target_error is not None and error <= self.target_error:
                break
            axis, index = busiest_insertion(
                self.weights_grid(), self._wins.reshape(self.grid_shape_)
            )
            if self.n_units_ + self.grid_shape_[1 - axis] > self.max_units:
                break
            self._insert(axis, index)
        self.n_growth_updates_ = self.n_updates_

    def _insert(self, axis, index):
        grid = insert_between(self.weights_grid(), axis, index)
        self.weights_ = np.ascontiguousarray(grid.reshape(-1, grid.shape[2]))
        self._set_grid(*grid.shape[:2])
        self._wins = np.zeros(self.n_units_, dtype=np.int64)
        self.n_insertions_ += 1

    def _fine_tune(self, X):
        self._fine_tuning_length = self._steps(self.fine_tuning_steps)
        self._present(X, self._fine_tuning_length, self._fine_tuning_rates)

    def _growth_rates(self, n):
        return np.full(n, float(self.learning_rate))

    def _fine_tuning_rates(self, n):
        if self._fine_tuning_length == 0:
            return np.full(n, float(self.learning_rate_final))
        done = self.n_updates_ - self.n_growth_updates_
        steps = np.arange(done, done + n)
        return decay_schedule(
            self.decay,
            self.learning_rate,
            self.learning_rate_final,
            steps,
            self._fine_tuning_length,
        )

    # -- the stream of updates ---------------------------------------------

    def _present(self, X, n_updates, rates):
        """``n_updates`` online updates at learning rates ``rates(k)``; their mean winner distance.

        Frames come from the current epoch's order; a finished epoch is
        recorded and the next one drawn. Each run of updates within an
        epoch is one call of the numba kernel.
        """
        sigma = float(self.sigma)
        reach = 1 if self.neighborhood == "direct" else int(_GAUSSIAN_TRUNCATE * sigma)
        error_sum, done = 0.0, 0
        while done < n_updates:
            if self._position == len(self._order):
                self._end_epoch()
                self._order = self._rng.permutation(X.shape[0])
            k = min(n_updates - done, len(self._order) - self._position)
            order = self._order[self._position : self._position + k]
            error = train_city_block(
                self.weights_, self.grid_shape_[1], X, order, rates(k), sigma, reach, self._wins
            )
            error_sum += error
            self._epoch_error += error
            self._position += k
            self.n_updates_ += k
            done += k
        return error_sum / max(n_updates, 1)

    def _end_epoch(self):
        """Record the epoch so far on the learning curve (nothing if it is empty)."""
        n = self._position
        if n == 0:
            return
        self.quantization_error_ = np.append(self.quantization_error_, self._epoch_error / n)
        self.epoch_updates_ = np.append(self.epoch_updates_, self.n_updates_)
        self.epoch_units_ = np.append(self.epoch_units_, self.n_units_)
        self.n_iter_ += 1
        self._position = 0
        self._epoch_error = 0.0
