"""The Kohonen self-organizing map (the thesis's SOM)."""

from numbers import Integral, Real

import numpy as np
from sklearn.utils import check_random_state

from ..utils._docstrings import fill_doc
from ..utils._search_space import Float, Int
from ..utils._sklearn_compat import Interval, StrOptions
from ._base import BaseMap, _as_dtype, decay_schedule
from ._kernels import (
    add_by_unit,
    nearest_units,
    neighborhood_means,
    rectangular_neighborhood_means,
)

# Frames per chunk of a batch epoch: the per-chunk temporaries (winners and
# their distances, 24 bytes a frame) stay at a few MB, and the per-chunk
# overhead (one transposed copy of the weights) is negligible beside
# matching this many frames.
_BATCH_CHUNK = 65536

__all__ = ["SOMTransformer"]


@fill_doc
class SOMTransformer(BaseMap):
    """Kohonen self-organizing map over the frames of sequences.

    An ``n_rows × n_columns`` grid of units with weights ``w`` in frame space.
    A frame ``x`` excites every unit by its distance ``s = ||x - w||``
    (activity ``y = exp(-s / sigma_a)``); the most active unit wins. Training
    moves every unit towards the frame, ``w += alpha(t) G(t) (x - w)``, with a
    Gaussian neighbourhood ``G = exp(-d² / (2 sigma(t)²))`` on the grid
    distance ``d`` to the winner; the radius ``sigma`` starts by covering the
    map and decays to ``sigma_final``, the learning rate ``alpha`` to
    ``learning_rate_final``. Raw skeleton frames are flattened.

    Read more in ``docs/maps.md``.

    Parameters
    ----------
    n_rows, n_columns : int, default=10
        Grid size.
    topology : {"rectangular", "hexagonal"}, default="rectangular"
        Grid of 4 or 6 direct neighbours per unit.
    algorithm : {"online", "batch"}, default="online"
        ``"online"``: one update per frame, frames in a new random order each
        epoch (the thesis). ``"batch"``: Kohonen's batch map; each epoch finds
        the winners of all frames, then sets every unit to the
        neighbourhood-weighted mean of the frames (no learning rate).
    n_epochs : int, default=10
        Passes over the training frames.
    frame_stride : int, default=1
        Train on every ``frame_stride``-th frame of each sequence (its
        first, then every ``frame_stride`` frames): consecutive frames at
        15–30 frames per second are nearly identical, so a stride of a few
        frames trains on nearly the same distribution in a fraction of the
        time (measured in ``docs/maps.md``). ``partial_fit`` uses every frame.
    learning_rate, learning_rate_final : float, default=0.5, 0.01
        Start and floor of ``alpha`` (online training only).
    sigma : float, default=None
        Start of the neighbourhood radius, in grid steps; by default half the
        longer side of the grid, so that it covers the map.
    sigma_final : float, default=1.0
        Floor of the radius.
    decay : {"exponential", "linear", "inverse"}, default="exponential"
        Shape of both schedules, see :func:`~sksom.maps.decay_schedule`.
    decay_rate : float, default=None
        Per-step factor of the exponential schedule, floored at the final
        values (the thesis: ``0.9999`` per update). By default the factor that
        reaches the final values at the end of training.
    decay_step : {"update", "epoch"}, default="update"
        Whether the schedules advance after every update or every epoch
        (then the last epoch uses the final values). Batch training always
        advances per epoch.
    neighborhood_truncate : float, default=4.0
        The neighbourhood is cut at this many radii (``G < 3.4e-4`` by
        default), so that a late update touches only the winner's vicinity.
    init : {"random", "sample", "pca"} or array-like, default="random"
        Initial weights: uniform in the bounding box of the training frames
        (the thesis), randomly chosen training frames, a regular grid on
        the plane of the two first principal components (± one standard
        deviation, the longer side of the grid along the first component),
        or given weights of shape ``(n_rows * n_columns, n_features)`` or
        ``(n_rows, n_columns, n_features)``.
    dtype : {"float64", "float32"}, default="float64"
        Floating type of the weights and of the training and matching
        arithmetic (frames are converted to it); the outputs have this type.
        ``"float32"`` halves the memory of the frames and the weights; the
        batch map's per-unit sums are accumulated in float64 either way. See
        ``docs/maps.md`` for where it changes results beyond rounding.
    output : {"activation", "coordinates", "index", "distance"}, default="activation"
        What ``transform`` returns per frame: the activities of all units,
        the winner's grid coordinates ``(row, column)``, the winner's index
        (as a float; :meth:`predict` gives integers), or the distances to all
        units.
    activation_scale : "auto" or float, default="auto"
        ``sigma_a`` of the activity. ``"auto"``: the mean distance between
        the weights of adjacent units.
    activation_distance : {"euclidean", "squared"}, default="euclidean"
        Net input ``s``: the distance (the thesis) or the squared distance.
    activation_contrast : float, default=1.0
        Exponent applied to the activities (after normalisation).
    activation_normalize : bool, default=False
        Divide each frame's activities by their maximum.
    random_state : int, RandomState instance or None, default=None
        Seeds the initialisation and the order of the frames. The same seed
        gives the same weights whatever the number of threads.

    %(frame_attributes)s
    weights_ : ndarray of shape (n_units, `n_features_in_`)
        Unit weights, row-major on the grid (:meth:`weights_grid` gives them
        as ``(n_rows, n_columns, n_features)``).
    grid_shape_ : tuple of int
        ``(n_rows, n_columns)``.
    unit_coordinates_ : ndarray of shape (n_units, 2)
        Grid position ``(row, column)`` of every unit (odd rows of a hexagonal
        grid are shifted by 1/2 and rows are ``sqrt(3)/2`` apart).
    n_iter_ : int
        Epochs trained (``fit`` plus ``partial_fit`` calls).
    quantization_error_ : ndarray of shape (`n_iter_`,)
        Per epoch, the mean distance of the frames to their winners at the
        moment they were matched (during the online pass, or before the batch
        step): a learning curve at no extra cost.
    feature_names_in_ : ndarray of shape (`n_features_in_`,)
        Names of the features, when ``X`` is a DataFrame.

    See Also
    --------
    sksom.maps.decay_schedule : The schedules of ``alpha`` and ``sigma``.

    Notes
    -----
    ``fit(X)`` equals ``n_epochs`` calls of ``partial_fit(X)`` on an unfitted
    map with the same ``random_state``: both draw the initial weights from the
    first data, then one random order per epoch, and follow a schedule
    planned for ``n_epochs`` passes over as many frames as the first call
    has. ``partial_fit`` always trains online; after the planned updates it
    continues at the final learning rate and radius.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.maps import SOMTransformer
    >>> X = np.random.default_rng(0).uniform(size=(500, 2))
    >>> som = SOMTransformer(n_rows=5, n_columns=5, output="coordinates", random_state=0)
    >>> som.fit_transform(X).shape
    (500, 2)
    >>> bool(som.quantization_error(X) < 0.15)
    True
    >>> [t.shape for t in som.set_params(output="index").transform([X[:7], X[7:10]])]
    [(7, 1), (3, 1)]
    """

    _parameter_constraints: dict = {
        **BaseMap._parameter_constraints,
        "n_rows": [Interval(Integral, 1, None, closed="left")],
        "n_columns": [Interval(Integral, 1, None, closed="left")],
        "topology": [StrOptions({"rectangular", "hexagonal"})],
        "algorithm": [StrOptions({"online", "batch"})],
        "n_epochs": [Interval(Integral, 1, None, closed="left")],
        "frame_stride": [Interval(Integral, 1, None, closed="left")],
        "learning_rate": [Interval(Real, 0, 1, closed="right")],
        "learning_rate_final": [Interval(Real, 0, 1, closed="left")],
        "sigma": [Interval(Real, 0, None, closed="neither"), None],
        "sigma_final": [Interval(Real, 0, None, closed="neither")],
        "decay": [StrOptions({"exponential", "linear", "inverse"})],
        "decay_rate": [Interval(Real, 0, 1, closed="neither"), None],
        "decay_step": [StrOptions({"update", "epoch"})],
        "neighborhood_truncate": [Interval(Real, 0, None, closed="neither")],
    }

    def __init__(
        self,
        n_rows=10,
        n_columns=10,
        *,
        topology="rectangular",
        algorithm="online",
        n_epochs=10,
        frame_stride=1,
        learning_rate=0.5,
        learning_rate_final=0.01,
        sigma=None,
        sigma_final=1.0,
        decay="exponential",
        decay_rate=None,
        decay_step="update",
        neighborhood_truncate=4.0,
        init="random",
        dtype="float64",
        output="activation",
        activation_scale="auto",
        activation_distance="euclidean",
        activation_contrast=1.0,
        activation_normalize=False,
        random_state=None,
    ):
        self.n_rows = n_rows
        self.n_columns = n_columns
        self.topology = topology
        self.algorithm = algorithm
        self.n_epochs = n_epochs
        self.frame_stride = frame_stride
        self.learning_rate = learning_rate
        self.learning_rate_final = learning_rate_final
        self.sigma = sigma
        self.sigma_final = sigma_final
        self.decay = decay
        self.decay_rate = decay_rate
        self.decay_step = decay_step
        self.neighborhood_truncate = neighborhood_truncate
        self.init = init
        self.dtype = dtype
        self.output = output
        self.activation_scale = activation_scale
        self.activation_distance = activation_distance
        self.activation_contrast = activation_contrast
        self.activation_normalize = activation_normalize
        self.random_state = random_state

    def _search_space(self):
        # Wide enough for the maps of make_action_pipeline (60 x 60 by default, contrast 4).
        space = {"n_rows": Int(8, 80), "n_columns": Int(8, 80), "n_epochs": Int(5, 30)}
        if self.output == "activation":
            space["activation_contrast"] = Float(0.1, 10.0, log=True)
        return space

    def _fit(self, batch, y):
        X = self._training_frames(batch)
        self._start(X)
        if self.algorithm == "batch":
            self._fit_batch(X)
        else:
            for _ in range(self.n_epochs):
                self._online_epoch(X)

    def _partial_fit(self, batch, first_call):
        # The first call initialises the map from X and plans the schedules for
        # n_epochs passes over len(X) frames (see the Notes).
        X = _as_dtype(batch.flat_frames, self.dtype if first_call else self.weights_.dtype)
        if first_call:
            self._start(X)
        self._online_epoch(X)

    # -- training ------------------------------------------------------------

    def _training_frames(self, batch):
        """The frames ``fit`` trains on: every ``frame_stride``-th of each sequence."""
        frames = batch.flat_frames
        if self.frame_stride > 1:
            position = np.arange(batch.n_frames) - np.repeat(batch.offsets[:-1], batch.lengths)
            frames = frames[position % self.frame_stride == 0]
        return _as_dtype(frames, self.dtype)

    def _start(self, X):
        self._begin(X.shape[0])
        self.weights_ = self._initial_weights(X, self.n_rows, self.n_columns)

    def _begin(self, n_frames):
        """Everything of the start of training but the initial weights."""
        self._check_schedules()
        self._rng = check_random_state(self.random_state)
        self._set_grid(self.n_rows, self.n_columns, self.topology)
        self.n_iter_ = 0
        self.quantization_error_ = np.empty(0)
        # The schedules run over n_epochs passes over the first data; the
        # position counts online updates made so far.
        self._planned_updates = self.n_epochs * n_frames
        self._updates_done = 0

    def _check_schedules(self):
        for name, start, final in (
            ("learning_rate", self.learning_rate, self.learning_rate_final),
            ("sigma", self._sigma_start(), self.sigma_final),
        ):
            if final > start:
                raise ValueError(
                    f"{name}_final={final} is larger than the start value {start}; "
                    "the schedules decay."
                )
            reaches_zero = self.decay == "linear" or (
                self.decay == "exponential" and self.decay_rate is not None
            )
            if final == 0 and not reaches_zero:
                raise ValueError(
                    f"{name}_final=0 needs decay='linear' or a decay_rate; this "
                    f"{self.decay} schedule never reaches 0."
                )

    def _sigma_start(self):
        if self.sigma is not None:
            return float(self.sigma)
        return max(max(self.n_rows, self.n_columns) / 2.0, self.sigma_final)

    def _schedule(self, start, final, steps, n_steps):
        return decay_schedule(self.decay, start, final, steps, n_steps, self.decay_rate)

    def _n_epoch_steps(self):
        # Per-epoch schedules reach the final values in the last epoch.
        return max(self.n_epochs - 1, 1)

    def _online_epoch(self, X):
        n = X.shape[0]
        if self.decay_step == "update":
            steps = np.arange(self._updates_done, self._updates_done + n)
            n_steps = self._planned_updates
        else:
            steps = np.full(n, self.n_iter_)
            n_steps = self._n_epoch_steps()
        alphas = self._schedule(self.learning_rate, self.learning_rate_final, steps, n_steps)
        sigmas = self._schedule(self._sigma_start(), self.sigma_final, steps, n_steps)
        order = self._rng.permutation(n)
        error = self._train_online_epoch(X, order, alphas, sigmas, self.neighborhood_truncate)
        self._finish_epoch(error, n)

    def _batch_sigmas(self):
        return self._schedule(
            self._sigma_start(), self.sigma_final, np.arange(self.n_epochs), self._n_epoch_steps()
        )

    def _fit_batch(self, X):
        # One distance per frame: the learning curve is numpy's mean of them.
        distances = np.empty(X.shape[0])
        for sigma in self._batch_sigmas():
            sums, counts, _ = batch_statistics(X, self.weights_, distances)
            self._batch_step(sums, counts, sigma)
            self._finish_epoch(np.mean(distances), X.shape[0])

    def _batch_step(self, sums, counts, sigma):
        """Kohonen's batch update of ``weights_`` from the per-unit statistics."""
        if self.topology == "rectangular":
            # The Gaussian factorises on a rectangular grid: two 1-D passes, the same means.
            rectangular_neighborhood_means(
                *self.grid_shape_, sums, counts, sigma, self.neighborhood_truncate, self.weights_
            )
        else:
            neighborhood_means(
                self.unit_coordinates_,
                sums,
                counts,
                sigma,
                self.neighborhood_truncate,
                self.weights_,
            )

    def _finish_epoch(self, error, n_frames):
        self.quantization_error_ = np.append(self.quantization_error_, error)
        self.n_iter_ += 1
        self._updates_done += n_frames


def batch_statistics(X, weights, distances=None):
    """Sufficient statistics of one batch-map epoch over the frames ``X``.

    Matches ``X`` against ``weights`` chunk by chunk, so that no temporary
    grows with ``len(X)``, and sums what the batch step needs. Statistics of
    disjoint parts of the frames add up to those of the whole (the map step
    of a distributed epoch).

    Parameters
    ----------
    X : ndarray of shape (n_frames, n_features)
        Frames, C-contiguous, of the dtype of ``weights``.
    weights : ndarray of shape (n_units, n_features)
        Unit weights.
    distances : ndarray of shape (n_frames,), default=None
        If given, receives every frame's distance to its winner.

    Returns
    -------
    sums : ndarray of shape (n_units, n_features)
        Per unit, the float64 sum of the frames it wins.
    counts : ndarray of shape (n_units,)
        Per unit, the number of frames it wins (as float64).
    distance_sum : float
        Sum of the frames' distances to their winners.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.maps import batch_statistics
    >>> X = np.array([[0.0, 0.0], [0.2, 0.0], [3.0, 4.0]])
    >>> sums, counts, distance_sum = batch_statistics(X, np.array([[0.0, 0.0], [3.0, 4.0]]))
    >>> sums.tolist(), counts.tolist(), round(distance_sum, 6)
    ([[0.2, 0.0], [3.0, 4.0]], [2.0, 1.0], 0.2)
    """
    n_units, n_features = weights.shape
    sums = np.zeros((n_units, n_features))
    counts = np.zeros(n_units)
    distance_sum = 0.0
    for start in range(0, X.shape[0], _BATCH_CHUNK):
        chunk = X[start : start + _BATCH_CHUNK]
        n = chunk.shape[0]
        winners, winner_d2 = np.empty(n, dtype=np.int64), np.empty(n)
        nearest_units(chunk, weights, winners, winner_d2)
        add_by_unit(chunk, winners, sums, counts)
        np.sqrt(winner_d2, out=winner_d2)
        if distances is not None:
            distances[start : start + n] = winner_d2
        distance_sum += float(winner_d2.sum())
    return sums, counts, distance_sum
