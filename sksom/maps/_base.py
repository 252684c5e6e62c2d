"""Machinery shared by sksom's self-organizing maps.

:class:`BaseMap` holds everything that depends only on a fitted map — unit
weights on a grid — and not on how it was trained: the ``transform`` outputs,
``predict``, the quality measures, the U-matrix, hit counts and plots. A map
estimator subclasses it, trains in ``_fit`` and sets the fitted grid with
:meth:`BaseMap._set_grid` and ``weights_``.
"""

import threading
from numbers import Real

import numpy as np
from scipy.spatial import cKDTree
from sklearn.base import ClassNamePrefixFeaturesOutMixin
from sklearn.utils import gen_batches
from sklearn.utils.validation import check_is_fitted
from threadpoolctl import threadpool_limits

from ..base import BaseSequenceTransformer, PerFrameMixin
from ..utils._docstrings import fill_doc
from ..utils._sequences import last_frames
from ..utils._sklearn_compat import Interval, StrOptions, _check_feature_names_in, _fit_context
from ..utils._threads import blocks_in_threads, thread_buffer
from ._kernels import (
    RESPONSE_BLOCK,
    activity_exponents_by_products,
    distances_by_products,
    nearest_units,
    score_slack,
    train_online_epoch,
    winners_of_scores,
)

__all__ = ["BaseMap", "PreparedMap", "decay_schedule", "grid_coordinates"]

# Rows of a hexagonal grid are sqrt(3)/2 apart so that all six neighbours of
# a unit are at distance 1.
_HEX_ROW_STEP = np.sqrt(3.0) / 2.0
# Frames per block of the scatter matrix of init="pca": large enough for BLAS
# to run at full speed on F x F products, a few MB of temporaries.
_SCATTER_BLOCK = 16384
# Grid distances are exact small numbers; the slack only absorbs rounding of
# the hexagonal coordinates.
_ADJACENT = 1.0 + 1e-9


def grid_coordinates(n_rows, n_columns, topology="rectangular"):
    """Positions of the units of a grid, row-major, as ``(row, column)`` pairs.

    Parameters
    ----------
    n_rows, n_columns : int
        Grid size.
    topology : {"rectangular", "hexagonal"}, default="rectangular"
        On a hexagonal grid odd rows are shifted by half a unit and rows are
        ``sqrt(3)/2`` apart, so that every unit has six neighbours at distance 1.

    Returns
    -------
    coordinates : ndarray of shape (n_rows * n_columns, 2)

    Examples
    --------
    >>> from sksom.maps import grid_coordinates
    >>> grid_coordinates(2, 2).tolist()
    [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1.0]]
    """
    rows, columns = np.divmod(np.arange(n_rows * n_columns), n_columns)
    if topology == "hexagonal":
        return np.column_stack([rows * _HEX_ROW_STEP, columns + 0.5 * (rows % 2)])
    return np.column_stack([rows, columns]).astype(np.float64)


def decay_schedule(kind, start, final, steps, n_steps, rate=None):
    """Values of a decaying parameter (learning rate, radius) at given steps.

    Parameters
    ----------
    kind : {"exponential", "linear", "inverse"}
        ``"exponential"``: ``start * rate**t`` floored at ``final`` when
        ``rate`` is given (the thesis: ``rate=0.9999`` per update), otherwise
        geometric from ``start`` to ``final`` over ``n_steps``.
        ``"linear"``: straight from ``start`` to ``final``.
        ``"inverse"``: inverse time, ``start / (1 + c t / n_steps)`` with ``c``
        such that it ends at ``final`` (``final = start / 3`` is MiniSom's
        ``asymptotic_decay``).
    start, final : float
        Values at step 0 and from step ``n_steps`` on.
    steps : array-like of int
        Steps at which to evaluate.
    n_steps : int
        Length of the schedule; later steps keep the final value.
    rate : float, default=None
        Per-step factor of the exponential schedule.

    Returns
    -------
    values : ndarray of float, same shape as ``steps``

    Examples
    --------
    >>> from sksom.maps import decay_schedule
    >>> decay_schedule("linear", 1.0, 0.0, [0, 2, 4, 6], n_steps=4).tolist()
    [1.0, 0.5, 0.0, 0.0]
    >>> decay_schedule("exponential", 1.0, 0.5, [0, 1, 10], 4, rate=0.9).round(3).tolist()
    [1.0, 0.9, 0.5]
    """
    steps = np.asarray(steps, dtype=np.float64)
    fraction = np.minimum(steps / n_steps, 1.0)
    if kind == "linear":
        values = start + (final - start) * fraction
    elif kind == "inverse":
        values = start / (1.0 + (start / final - 1.0) * fraction)
    elif rate is not None:
        return np.maximum(start * rate**steps, final)
    else:
        values = start * (final / start) ** fraction
    # Exactly the final value once the schedule is over, whatever the rounding.
    return np.where(fraction >= 1.0, final, values)


@fill_doc
class BaseMap(ClassNamePrefixFeaturesOutMixin, PerFrameMixin, BaseSequenceTransformer):
    """Base class of self-organizing maps on frames of sequences.

    A subclass trains in ``_fit(batch, y)``: it sets ``self._rng`` from
    ``random_state``, calls :meth:`_set_grid` (again whenever the grid
    changes), sets ``weights_`` (``(n_units, n_features)``, units row-major on
    the grid; :meth:`_initial_weights` draws them by ``init``) and trains with
    :meth:`_train_online_epoch` or its own steps; ``_partial_fit(batch,
    first_call)`` trains one more pass for :meth:`partial_fit`. This class
    then provides the outputs (``transform``, ``predict``), the quality
    measures and the plots, all vectorised over every frame of every
    sequence. The parameters
    below are shared by all maps; subclasses add their own to
    ``_parameter_constraints``.

    Parameters
    ----------
    output : {"activation", "coordinates", "index", "distance", "prototype"}
        What ``transform`` returns for every frame: the activity of all units
        ``(n_units,)`` (the input of a next layer), the winner's grid
        coordinates ``(2,)`` (a trajectory on the map), the winner's index
        ``(1,)`` (as a float), the Euclidean distances to all units
        ``(n_units,)``, or the winner's weight vector ``(n_features,)`` — the
        prototype posture that stands for the frame (a trajectory in input
        space, quantised by the map).
    activation_scale : "auto" or float
        ``sigma`` of the activity ``y = exp(-s / sigma)``. ``"auto"`` is the
        mean distance ``r`` between the weights of adjacent units (the map's
        resolution) for the Euclidean net input, and ``r**2`` for the squared
        one, so that a unit one grid step from the winner has about
        ``exp(-1)`` of its activity either way.
    activation_distance : {"euclidean", "squared"}
        Net input ``s``: the distance ``||x - w||`` (the thesis) or its square.
    activation_contrast : float
        Exponent applied to the activity after normalisation (1 keeps it).
    activation_normalize : bool
        Whether to divide every frame's activities by their maximum, so the
        winner has activity 1.
    init : {"random", "sample", "pca"} or array-like
        Initial weights, see :meth:`_initial_weights`.
    dtype : {"float64", "float32"}
        Floating type of the weights, of the training and matching
        arithmetic and of the outputs; frames are converted to it.
    random_state : int, RandomState instance or None
        Seeds the initialisation and the training order.
    """

    _frame_ndim = None

    _parameter_constraints: dict = {
        "output": [StrOptions({"activation", "coordinates", "index", "distance", "prototype"})],
        "activation_scale": [StrOptions({"auto"}), Interval(Real, 0, None, closed="neither")],
        "activation_distance": [StrOptions({"euclidean", "squared"})],
        "activation_contrast": [Interval(Real, 0, None, closed="neither")],
        "activation_normalize": ["boolean"],
        "init": [StrOptions({"random", "sample", "pca"}), "array-like"],
        "dtype": [StrOptions({"float64", "float32"})],
        "random_state": ["random_state"],
    }

    # -- fitted grid -------------------------------------------------------

    def _set_grid(self, n_rows, n_columns, topology="rectangular"):
        """Record the fitted grid: ``grid_shape_`` and ``unit_coordinates_``."""
        self.grid_shape_ = (int(n_rows), int(n_columns))
        self.unit_coordinates_ = grid_coordinates(n_rows, n_columns, topology)
        self._row_step = _HEX_ROW_STEP if topology == "hexagonal" else 1.0
        # Fixed for a grid; transform needs them for the activation scale on every call.
        self._unit_pairs = cKDTree(self.unit_coordinates_).query_pairs(
            _ADJACENT, output_type="ndarray"
        )

    @property
    def n_units_(self):
        """Number of units of the fitted map."""
        return self.weights_.shape[0]

    def weights_grid(self):
        """The weights as an array ``(n_rows, n_columns, n_features)`` (a view)."""
        check_is_fitted(self)
        return self.weights_.reshape(*self.grid_shape_, -1)

    def _adjacent_pairs(self):
        """Index pairs ``(u, v)``, ``u < v``, of units at grid distance 1."""
        return self._unit_pairs

    def _adjacent_distances(self):
        """The adjacent pairs and the distances between their weights."""
        pairs = self._adjacent_pairs()
        gaps = self.weights_[pairs[:, 0]] - self.weights_[pairs[:, 1]]
        return pairs, np.linalg.norm(gaps, axis=1)

    # -- training helpers ----------------------------------------------------

    @_fit_context(prefer_skip_nested_validation=True)
    def partial_fit(self, X, y=None):
        """Continue training with one pass over ``X``.

        The first call on an unfitted map starts it from ``X``. What a pass
        trains is the map's own (its class's description says): an online
        epoch of the SOM, more fine-tuning at a fixed size of the growing grid.

        %(fit_parameters)s

        Returns
        -------
        self : object
            The updated map.
        """
        first_call = not hasattr(self, "weights_")
        batch = self._validate_sequences(X, reset=first_call)
        self._partial_fit(batch, first_call)
        return self

    def _initial_weights(self, X, n_rows, n_columns):
        """Initial weights of an ``n_rows × n_columns`` grid, drawn from ``self._rng``.

        ``init="random"``: uniform in the bounding box of ``X``; ``"sample"``:
        rows of ``X``; ``"pca"``: a regular grid on the plane of the first two
        principal components (± one standard deviation, the longer side of
        the grid along the first); an array: those weights, copied.
        """
        if not isinstance(self.init, str):
            weights = self._given_weights(n_rows, n_columns, X.shape[1])
        elif self.init == "random":
            weights = self._box_weights(X.min(axis=0), X.max(axis=0), n_rows * n_columns)
        elif self.init == "sample":
            weights = X[self._sample_indices(X.shape[0], n_rows * n_columns)]
        else:
            weights = self._pca_plane(X, n_rows, n_columns)
        return weights.astype(self.dtype, copy=False)

    def _box_weights(self, low, high, n_units):
        """``init="random"`` from the bounding box ``[low, high]`` of the frames."""
        return low + (high - low) * self._rng.uniform(size=(n_units, low.shape[0]))

    def _sample_indices(self, n_frames, n_units):
        """``init="sample"``: which of ``n_frames`` frames become the units."""
        return self._rng.choice(n_frames, size=n_units, replace=n_frames < n_units)

    def _given_weights(self, n_rows, n_columns, n_features):
        n_units = n_rows * n_columns
        weights = np.array(self.init, dtype=np.float64)  # a copy: training writes into it
        if weights.shape not in ((n_units, n_features), (n_rows, n_columns, n_features)):
            raise ValueError(
                f"init has shape {weights.shape}, but a {n_rows} x {n_columns} map "
                f"of {n_features} features needs ({n_units}, {n_features}) or "
                f"({n_rows}, {n_columns}, {n_features})."
            )
        if not np.all(np.isfinite(weights)):
            raise ValueError("init contains NaN or inf.")
        return weights.reshape(n_units, n_features)

    def _pca_plane(self, X, n_rows, n_columns):
        if X.shape[0] < 2:
            raise ValueError(f"init='pca' needs at least 2 frames, got n_samples = {X.shape[0]}.")
        mean = column_sums(X) / X.shape[0]
        return pca_plane(mean, scatter_matrix(X, mean), X.shape[0], n_rows, n_columns)

    def _train_online_epoch(self, X, order, alphas, sigmas, truncate, wins=None):
        """Online updates with ``X[order]``; returns their running quantization error.

        ``alphas`` and ``sigmas`` hold the learning rate and neighbourhood
        radius of every update; the Gaussian neighbourhood is cut at
        ``truncate`` radii. ``wins`` (int64, one per unit), when given,
        gains one per win of its unit.
        """
        if wins is None:
            wins = np.zeros(self.n_units_, dtype=np.int64)
        error_sum = train_online_epoch(
            self.weights_,
            self.unit_coordinates_,
            self.grid_shape_[1],
            self._row_step,
            X,
            order,
            alphas,
            sigmas,
            float(truncate),
            wins,
        )
        return error_sum / len(order)

    # -- matching ----------------------------------------------------------

    def _frames(self, X):
        """Validated frames of ``X`` as a table of the weights' dtype, and the batch."""
        check_is_fitted(self)
        batch = self._validate_sequences(X, reset=False)
        return _as_dtype(batch.flat_frames, self.weights_.dtype), batch

    def _nearest(self, frames, runner_up=False):
        """Winner and its squared distance of every frame, and the runner-up if asked."""
        n = frames.shape[0]
        first, first_d2 = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.float64)
        second = np.empty(n, dtype=np.int64) if runner_up else None
        nearest_units(frames, self.weights_, first, first_d2, second)
        return first, first_d2, second

    def _transform(self, batch):
        frames = _as_dtype(batch.flat_frames, self.weights_.dtype)
        if self.output in ("activation", "distance"):
            return batch.with_frames(self._unit_responses(frames))
        return batch.with_frames(self._winner_output(self._nearest(frames)[0]))

    def prepared(self):
        """This fitted map for many small calls: its transposed weights and activation scale.

        A map's ``transform`` transposes its weights and computes its
        automatic activation scale at every call, which for one frame costs
        more than the distances; the prepared map computes both once. It is
        a snapshot: refit or ``partial_fit`` the map, then prepare it again.

        Returns
        -------
        prepared : PreparedMap
        """
        check_is_fitted(self)
        return PreparedMap(self)

    def _winner_output(self, winners):
        """The per-frame output of ``output="index" | "prototype" | "coordinates"``."""
        if self.output == "index":
            # Float like every other output, so that padded containers can hold NaN.
            return winners[:, np.newaxis].astype(self.weights_.dtype)
        if self.output == "prototype":
            return self.weights_[winners]
        return self.unit_coordinates_[winners].astype(self.weights_.dtype, copy=False)

    def _unit_responses(self, frames, prepared=None):
        """Distances or activities of all units for every frame (``output``'s kind).

        ``prepared`` (:meth:`prepared`) can be given by a caller that
        prepared the map once.
        """
        out = np.empty((frames.shape[0], self.weights_.shape[0]), dtype=self.weights_.dtype)

        def copy(rows, responses):
            out[rows] = responses

        for _ in self._response_blocks(frames, copy, prepared):
            pass
        return out

    def _response_blocks(self, frames, function, prepared=None):
        """``(rows, function(rows, responses))`` for consecutive blocks of frames, in order.

        The responses (distances with ``output="distance"``, else activity)
        of a block of frames to all units are computed into a buffer of the
        thread's own and handed to ``function`` while they are in its core's
        cache, blocks side by side on the cores
        (:func:`~sksom.utils._threads.blocks_in_threads`): a caller that
        reduces them (a labelling layer's sums) never holds them for all
        frames. ``function`` must not keep the buffer; it runs on several
        threads at once for different rows. ``prepared`` is as for
        :meth:`_unit_responses`.
        """
        frames = _as_dtype(frames, self.weights_.dtype)
        prepared = PreparedMap(self) if prepared is None else prepared
        weights_t, unit_norms = prepared.weights_t, prepared.unit_norms
        euclidean = self.activation_distance == "euclidean"
        # exp(-s / scale) ** contrast in one exp: exp(-s * contrast / scale).
        factor = -self.activation_contrast / prepared.scale
        store = threading.local()

        def respond(rows):
            n_rows = rows.stop - rows.start
            block = thread_buffer(store, n_rows, weights_t.shape[1], weights_t.dtype)
            if self.output == "distance":
                distances_by_products(frames[rows], weights_t, unit_norms, block)
            else:
                # Subtracting the minimum net input divides by the maximum activity
                # without underflowing to 0 / 0 far from the map.
                activity_exponents_by_products(
                    frames[rows], weights_t, unit_norms, block, euclidean,
                    self.activation_normalize, factor,
                )  # fmt: skip
                np.exp(block, out=block)
            return function(rows, block)

        return blocks_in_threads(respond, frames.shape[0], RESPONSE_BLOCK)

    def _activation_scale(self):
        if self.activation_scale != "auto":
            return float(self.activation_scale)
        lengths = self._adjacent_distances()[1]
        resolution = float(lengths.mean()) if len(lengths) else 0.0
        # A single unit or a collapsed map has no resolution; fall back to 1.
        if resolution <= 0:
            return 1.0
        return resolution**2 if self.activation_distance == "squared" else resolution

    def get_feature_names_out(self, input_features=None):
        """Names of the output features.

        ``prototype`` output repeats the input's names (the weights live in
        input space); the other outputs are named after the class and an
        index (``somtransformer0``, ...).

        Parameters
        ----------
        input_features : array-like of str, default=None
            Names of the input features (only used by ``output="prototype"``).

        Returns
        -------
        feature_names_out : ndarray of str
        """
        check_is_fitted(self)
        if self.output == "prototype":
            return _check_feature_names_in(self, input_features)
        return super().get_feature_names_out(input_features)

    @property
    def _n_features_out(self):
        if self.output == "index":
            return 1
        if self.output == "coordinates":
            return 2
        if self.output == "prototype":
            return self.weights_.shape[1]
        return self.n_units_

    # -- public API beyond transform ---------------------------------------

    def predict(self, X):
        """Index of the winning unit of every frame.

        %(X_parameters)s

        Returns
        -------
        labels : ndarray of shape (n_samples,), or list of ndarray of shape (T_i,)
            For a 2D table one index per row; for sequences one array of
            indices per sequence (a padded array for padded input).
        """
        frames, batch = self._frames(X)
        winners = self._nearest(frames)[0]
        if batch.kind == "table":
            return winners
        return batch.with_frames(winners).to_container()

    def quantization_error(self, X):
        """Mean Euclidean distance of every frame to its winning unit.

        %(X_parameters)s

        Returns
        -------
        error : float
        """
        frames, _ = self._frames(X)
        return float(np.mean(np.sqrt(self._nearest(frames)[1])))

    def topographic_error(self, X):
        """Fraction of frames whose two best units are not adjacent on the grid.

        Adjacent means at grid distance 1: the four direct neighbours on a
        rectangular grid, the six on a hexagonal one.

        %(X_parameters)s

        Returns
        -------
        error : float
        """
        frames, _ = self._frames(X)
        first, _, second = self._nearest(frames, runner_up=True)
        if self.n_units_ == 1:
            return 0.0
        gaps = self.unit_coordinates_[first] - self.unit_coordinates_[second]
        return float(np.mean(np.hypot(gaps[:, 0], gaps[:, 1]) > _ADJACENT))

    def score(self, X, y=None):
        """Negative quantization error, so that larger is better.

        Parameters
        ----------
        %(X)s
        %(y_ignored)s

        Returns
        -------
        score : float
        """
        return -self.quantization_error(X)

    def hit_counts(self, X):
        """How many frames each unit wins, on the grid.

        %(X_parameters)s

        Returns
        -------
        counts : ndarray of shape (n_rows, n_columns)
        """
        frames, _ = self._frames(X)
        winners = self._nearest(frames)[0]
        return np.bincount(winners, minlength=self.n_units_).reshape(self.grid_shape_)

    def umatrix(self):
        """Mean distance of every unit's weights to those of its adjacent units.

        High values mark borders between clusters of the input, low values
        the inside of a cluster.

        Returns
        -------
        umatrix : ndarray of shape (n_rows, n_columns)
        """
        check_is_fitted(self)
        pairs, lengths = self._adjacent_distances()
        totals = np.zeros(self.n_units_)
        degree = np.zeros(self.n_units_)
        for side in (0, 1):
            totals += np.bincount(pairs[:, side], weights=lengths, minlength=self.n_units_)
            degree += np.bincount(pairs[:, side], minlength=self.n_units_)
        return (totals / np.maximum(degree, 1)).reshape(self.grid_shape_)

    def plot_map(self, values=None, *, ax=None, cmap="viridis", colorbar=True, label=None):
        """Draw one value per unit at the units' grid positions.

        Parameters
        ----------
        values : array-like of shape (n_rows, n_columns), default=None
            What to draw, e.g. ``umatrix()`` (the default) or ``hit_counts(X)``.
        ax : matplotlib Axes, default=None
            Where to draw; a new figure by default.
        cmap : str, default="viridis"
            Colour map.
        colorbar : bool, default=True
            Whether to add a colour bar.
        label : str, default=None
            The colour bar's label; by default it names the U-matrix, or says
            "value per unit" for other ``values``.

        Returns
        -------
        ax : matplotlib Axes
        """
        import matplotlib.pyplot as plt

        check_is_fitted(self)
        umatrix = values is None
        values = self.umatrix() if umatrix else np.asarray(values)
        if values.size != self.n_units_:
            raise ValueError(
                f"values has {values.size} entries but the map has {self.n_units_} units "
                f"(grid {self.grid_shape_})."
            )
        if ax is None:
            _, ax = plt.subplots()
        hexagonal = self._row_step != 1.0
        rows, columns = self.unit_coordinates_.T
        # Marker area in points²: the units fill the axes' width.
        width_points = ax.figure.get_figwidth() * 72 * ax.get_position().width
        size = (0.95 * width_points / (self.grid_shape_[1] + 1)) ** 2
        drawn = ax.scatter(
            columns, rows, c=values.ravel(), s=size, marker="h" if hexagonal else "s", cmap=cmap
        )
        ax.set_aspect("equal")
        ax.invert_yaxis()
        ax.set_xlabel("column")
        ax.set_ylabel("row")
        if colorbar:
            if label is None:
                label = "U-matrix (mean distance to neighbours)" if umatrix else "value per unit"
            ax.figure.colorbar(drawn, ax=ax, label=label)
        return ax

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.transformer_tags.preserves_dtype = ["float64"]
        return tags


class PreparedMap(PerFrameMixin):
    """A fitted map's transform on validated frames, with what it recomputes per call done once.

    Made by :meth:`BaseMap.prepared`; it has the sequence transformers'
    online interface (:meth:`look_back`, :meth:`transform_last`).
    """

    def __init__(self, som):
        self.som = som
        self.weights_t = np.ascontiguousarray(som.weights_.T)
        self.unit_norms = np.einsum("fu,fu->u", self.weights_t, self.weights_t)
        self.largest_norm = float(np.sqrt(self.unit_norms.max()))
        self.scale = som._activation_scale()

    def transform_last(self, batch, n_frames=1):
        """The map's output at the last ``n_frames`` frames of every sequence (not validated)."""
        batch = last_frames(batch, n_frames)
        som = self.som
        frames = _as_dtype(batch.flat_frames, self.weights_t.dtype)
        if som.output in ("activation", "distance"):
            return batch.with_frames(som._unit_responses(frames, self))
        return batch.with_frames(som._winner_output(self.winners(frames)))

    def winners(self, frames):
        """The winning unit of every row of ``frames`` (validated, in the weights' dtype)."""
        # The map's own winner search (nearest_units): ranked by ||w||^2 - 2 x.w, near-ties
        # settled by the distances themselves.
        scores = self.unit_norms - 2 * (frames @ self.weights_t)
        winners = np.empty(frames.shape[0], dtype=np.int64)
        slack = score_slack(frames, self.largest_norm)
        winners_of_scores(frames, self.som.weights_, scores, slack, winners, np.empty(len(winners)))
        return winners


def _as_dtype(frames, dtype):
    return np.ascontiguousarray(frames, dtype=dtype)


def column_sums(frames):
    """Per feature, the float64 sum over the frames (a moment for ``init="pca"``)."""
    return frames.sum(axis=0, dtype=np.float64)


def scatter_matrix(frames, mean):
    """``Σ (x - mean)(x - mean)ᵀ`` over the frames, block by block, in float64.

    Scatter matrices of disjoint parts of the frames (about the same mean)
    add up to that of the whole, so ``init="pca"`` needs no more memory
    than a block, and a cluster no gathering of frames.
    """
    scatter = np.zeros((frames.shape[1], frames.shape[1]))
    # Blocks are centred and multiplied in the frames' dtype (float32 BLAS for
    # float32 frames) and summed in float64. Products with a small F x F result
    # run faster on one BLAS thread than on several (only synchronisation).
    centre = mean.astype(frames.dtype)
    with threadpool_limits(limits=1, user_api="blas"):
        for rows in gen_batches(frames.shape[0], _SCATTER_BLOCK):
            centred = frames[rows] - centre
            scatter += centred.T @ centred
    return scatter


def pca_plane(mean, scatter, n_frames, n_rows, n_columns):
    """``init="pca"``: a regular grid on the plane of the two first principal axes.

    From the frames' ``mean`` and ``scatter`` matrix (:func:`scatter_matrix`):
    the grid spans ± one standard deviation along each axis, its longer side
    along the first. An eigenvector's sign is arbitrary; it is fixed (largest
    loading positive) so that the same frames give the same grid however
    they were summed, locally or on a cluster.
    """
    with threadpool_limits(limits=1, user_api="blas"):  # an F x F problem
        variances, vectors = np.linalg.eigh(scatter / (n_frames - 1))
    order = np.argsort(variances)[::-1][:2]
    spread = np.sqrt(np.maximum(variances[order], 0.0))
    components = vectors[:, order].T
    largest = np.argmax(np.abs(components), axis=1)
    components *= np.sign(components[np.arange(len(components)), largest])[:, None]
    axes = [0, 1] if n_rows >= n_columns else [1, 0]
    plane = np.zeros((2, mean.shape[0]))
    plane[: len(spread)] = components * spread[:, None]
    rows, columns = np.divmod(np.arange(n_rows * n_columns), n_columns)
    position = np.column_stack([_unit_interval(rows, n_rows), _unit_interval(columns, n_columns)])
    return mean + position[:, axes] @ plane


def _unit_interval(index, size):
    """Positions ``index`` of ``size`` evenly spread over [-1, 1] (0 alone)."""
    return np.linspace(-1.0, 1.0, size)[index] if size > 1 else np.zeros(len(index))
