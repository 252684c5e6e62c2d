"""Per-frame class evidence: windows of map outputs, or the nearest training frames.

``WindowEvidence`` (``head="window"``):

At frame ``t`` the head looks at the first map's outputs (the projected
prototypes of the winners) of the frames up to ``t`` over several trailing
windows (``scales``, in frames): each window is sampled at ``points`` evenly
spaced frames, newest last, and all samples are concatenated into one
vector -- an ordered vector of the recent postures at a short, a middle and
a long time scale. A multinomial logistic regression on these vectors gives
``p(class | window)`` for the actions and the background ("no action").

It is trained on every frame of training streams (actions with realistic
transitions between them), each labelled with the class of its frame, so
it sees partial actions, the ends of one action running into the next, and
every kind of background frame.

``MapEvidence`` (``head="map"``): the first self-organizing map of the
hierarchy does the work. Every frame's map activity, divided by its sum, is a
soft assignment ``q_t`` of the frame to the units; every class, the
background ("no action") included, is a distribution ``p(u | c)`` over the
units, learnt from the training frames' assignments (as the offline labelling
layer :class:`~sksom.hierarchy.MapLikelihoodClassifier` does), so a frame's
log likelihood under ``c`` is ``log sum_u q_t(u) p(u | c)``. Its mean over
each trailing window of ``scales`` frames gives one value per class and scale,
and a multinomial logistic regression on these few values turns them into a
calibrated posterior.

``MapVotes`` (``head="map_votes"``): a self-organizing map of the training
frames' per-frame features (the moving pose, on its first principal
components), large enough to quantise them finely, whose units are
labelled by the training frames they win (each frame's count shared among
its ``_TRAIN_BEST`` best units by their activity): the map as a learnt
codebook of postures, its units labelled as the thesis's labelling layer
does. A frame's evidence is the activity-weighted class counts of its
``n_best`` best-matching units, turned into ``n_votes`` votes with half a
vote added to every class, as the neighbours head's.

``FrameNeighbours`` (``head="neighbours"``): the votes of the ``n_neighbors``
nearest training-stream frames (Euclidean, on the first principal components
of the front end's per-frame features, e.g. the moving pose), with half a
vote added to every class.
"""

import numba
import numpy as np
from sklearn.base import clone
from sklearn.decomposition import PCA
from sklearn.linear_model import LogisticRegression
from sklearn.preprocessing import StandardScaler

from ..neighbors import FrameIndex
from ..utils._kernels import squared_distances_to

__all__ = ["FrameNeighbours", "MapEvidence", "MapVotes", "WindowEvidence", "window_features"]

# Votes added to every class: no class is ever impossible.
_PSEUDO_VOTES = 0.5
# Best units a training frame's count is shared among (the map-votes head), by their
# activity: a frame near a border between units labels both.
_TRAIN_BEST = 3


@numba.njit(cache=True, parallel=True)
def _nearest_units(X, weights_t, k):
    """The ``k`` best-matching units of every row of ``X`` and their squared distances.

    Ranked by distance, among equal distances the lower unit first. The
    distances of a row are those of :func:`~sksom.maps._kernels.squared_distances`;
    only the ``k`` best are kept, by insertion while scanning the units, so a
    stream's frame costs its distances and little after them.
    """
    units = np.empty((X.shape[0], k), dtype=np.int64)
    best = np.empty((X.shape[0], k))
    for i in numba.prange(X.shape[0]):
        d2 = np.empty(weights_t.shape[1])
        squared_distances_to(X[i], weights_t, d2)
        n_kept = 0
        for unit in range(len(d2)):
            d = d2[unit]
            if n_kept == k and d >= best[i, k - 1]:
                continue  # no better than the k-th (a tie: the lower unit, seen first, stays)
            j = min(n_kept, k - 1)
            while j > 0 and best[i, j - 1] > d:
                best[i, j], units[i, j] = best[i, j - 1], units[i, j - 1]
                j -= 1
            best[i, j], units[i, j] = d, unit
            n_kept = min(n_kept + 1, k)
    return units, best


def _sample_offsets(scales, points):
    """Frames back from the current one of every sample, scale after scale."""
    return np.concatenate(
        [np.round(np.linspace(scale - 1, 0, points)).astype(np.int64) for scale in scales]
    )


def window_features(outputs, first_row, rows, scales, points):
    """Multi-scale window vectors of the frames at ``rows``.

    Parameters
    ----------
    outputs : ndarray of shape (n, d)
        Map outputs of consecutive observed frames (one or several streams).
    first_row : ndarray of int, shape (m,)
        Row of the first frame of the stream of each frame in ``rows``;
        windows reaching before it repeat that frame.
    rows : ndarray of int, shape (m,)
        Frames whose window vectors are wanted.
    scales : sequence of int
        Window lengths in frames.
    points : int
        Samples per window.

    Returns
    -------
    features : ndarray of shape (m, len(scales) * points * d)
    """
    offsets = _sample_offsets(scales, points)
    sampled = np.maximum(rows[:, None] - offsets[None, :], first_row[:, None])
    return outputs[sampled].reshape(len(rows), -1)


def window_means(values, first_row, rows, scales):
    """Mean of ``values`` over the trailing windows of every scale ending at ``rows``.

    Windows reaching before their stream's first frame (``first_row``) are
    cut there. Returns ``(m, len(scales) * n_values)``, scale after scale.
    """
    sums = np.concatenate([np.zeros((1, values.shape[1])), np.cumsum(values, axis=0)])
    means = []
    for scale in scales:
        starts = np.maximum(rows - scale + 1, first_row)
        means.append((sums[rows + 1] - sums[starts]) / (rows + 1 - starts)[:, None])
    return np.hstack(means)


class _Head:
    """What every head does with the front end's per-frame outputs before its windows, and
    how it is copied: its fitted attributes only, the private ones derived from them
    (fast copies for the search) rebuilt by :meth:`_prepare` on load."""

    @staticmethod
    def frame_values(outputs):
        """The per-frame values a stream keeps for the windows: the outputs themselves."""
        return outputs

    def _prepare(self):
        """Derive the private attributes from the fitted ones: none by default."""

    def __getstate__(self):
        return {name: value for name, value in self.__dict__.items() if not name.startswith("_")}

    def __setstate__(self, state):
        self.__dict__.update(state)
        if "classes_" in state:
            self._prepare()


class _FrameHead(_Head):
    """A head whose evidence of a frame reads that frame's outputs alone."""

    lookback = 1

    @staticmethod
    def features(outputs, first_row, rows):
        return outputs[rows]


class _LinearSoftmax(_Head):
    """A multinomial logistic regression on features of trailing windows of ``scales`` frames.

    The features are standardised; the scaling is folded into the linear map.

    Parameters
    ----------
    scales : tuple of int
        Window lengths in frames.
    C : float
        Inverse regularisation strength of the logistic regression.
    """

    def __init__(self, scales, C):
        self.scales = tuple(int(s) for s in scales)
        self.C = float(C)

    @property
    def lookback(self):
        """Frames of per-frame values, up to the current one, a frame's evidence uses."""
        return max(self.scales)

    def fit(self, features, labels):
        """Fit on the window features and their classes (codes ``0 .. n_classes - 1``)."""
        scaler = StandardScaler().fit(features)
        model = LogisticRegression(C=self.C, max_iter=500)
        model.fit(scaler.transform(features), labels)
        # Fold the scaling into the linear map: one product per frame online.
        self.coef_ = (model.coef_ / scaler.scale_).T
        self.intercept_ = model.intercept_ - scaler.mean_ @ self.coef_
        self.classes_ = model.classes_
        return self

    def log_proba(self, features):
        """Log posterior ``(m, n_classes)`` of every feature vector."""
        scores = features @ self.coef_ + self.intercept_
        scores -= scores.max(axis=1, keepdims=True)
        return scores - np.log(np.exp(scores).sum(axis=1, keepdims=True))


class MapEvidence(_LinearSoftmax):
    """Class evidence from the first map's activity over trailing windows.

    Parameters
    ----------
    scales, C
        As :class:`_LinearSoftmax`'s.
    alpha : float
        Pseudo-frames added to every unit of every class's distribution.
    """

    def __init__(self, scales, alpha, C):
        super().__init__(scales, C)
        self.alpha = float(alpha)

    @staticmethod
    def unit_counts(activity, codes, n_classes):
        """Every class's summed assignments ``(n_classes, n_units)`` over frames of activity."""
        totals = activity.sum(axis=1, keepdims=True)
        assignments = np.divide(activity, totals, where=totals > 0,
                                out=np.zeros(activity.shape))  # fmt: skip
        membership = (codes[:, None] == np.arange(n_classes)).astype(np.float64)
        return membership.T @ assignments

    def fit_units(self, counts):
        """``p(u | c)`` from summed :meth:`unit_counts`; ``log_unit_probabilities_`` too."""
        counts = np.asarray(counts, dtype=np.float64) + self.alpha
        self.unit_probabilities_ = counts / counts.sum(axis=1, keepdims=True)
        return self

    def frame_values(self, activity):
        """Log likelihood ``(n, n_classes)`` of every frame's soft assignment under every class.

        A frame whose activity is zero everywhere (far from every unit at
        float32's range) has no evidence: equal values for every class.
        """
        activity = np.asarray(activity, dtype=np.float64)
        totals = activity.sum(axis=1, keepdims=True)
        likelihood = activity @ self.unit_probabilities_.T
        with np.errstate(divide="ignore", invalid="ignore"):
            values = np.log(likelihood / totals)
        values[~np.isfinite(values).all(axis=1)] = 0.0
        return values

    def features(self, values, first_row, rows):
        return window_means(values, first_row, rows, self.scales)


class WindowEvidence(_LinearSoftmax):
    """Multinomial logistic regression on multi-scale window vectors.

    Parameters
    ----------
    scales, C
        As :class:`_LinearSoftmax`'s.
    points : int
        Samples per window.
    """

    def __init__(self, scales, points, C):
        super().__init__(scales, C)
        self.points = int(points)

    def features(self, outputs, first_row, rows):
        return window_features(outputs, first_row, rows, self.scales, self.points)


class FrameNeighbours(_FrameHead):
    """Class evidence of a frame: the classes of its nearest training-stream frames.

    The frames are projected on their first ``n_components`` principal
    components (fitted on the training frames) before the search, which
    keeps the search within a frame's time budget. The search is
    :class:`~sksom.neighbors.FrameIndex`'s: exact in float64, screened in
    float32, ties by training frame.

    Parameters
    ----------
    n_neighbors : int
        Training frames that vote.
    n_components : int or None
        Principal components the search runs in; None: all features.
    """

    def __init__(self, n_neighbors, n_components):
        self.n_neighbors = int(n_neighbors)
        self.n_components = n_components

    def fit(self, features, labels):
        """Keep the training frames and their classes (codes ``0 .. n_classes - 1``)."""
        features = np.asarray(features, dtype=np.float64)
        self.mean_, self.projection_ = _principal_projection(features, self.n_components)
        self.reference_ = (features - self.mean_) @ self.projection_
        self.codes_ = np.asarray(labels, dtype=np.int64)
        self.classes_ = np.unique(self.codes_)
        self._prepare()
        return self

    def _prepare(self):
        """The search's index of the training frames."""
        self._index = FrameIndex(self.reference_)

    def log_proba(self, features):
        """Log of the smoothed vote fractions ``(m, n_classes)``."""
        queries = (np.asarray(features, dtype=np.float64) - self.mean_) @ self.projection_
        nearest = self._index.nearest(queries, min(self.n_neighbors, len(self.reference_)))
        n_classes, k = len(self.classes_), nearest.shape[1]
        cells = np.arange(len(queries))[:, None] * n_classes + self.codes_[nearest]
        votes = np.bincount(cells.ravel(), minlength=len(queries) * n_classes)
        votes = votes.reshape(len(queries), n_classes)
        return np.log((votes + _PSEUDO_VOTES) / (k + _PSEUDO_VOTES * n_classes))


def _principal_projection(features, n_components):
    """Mean and projection on the first ``n_components`` principal components (all: None)."""
    mean = features.mean(axis=0)
    if n_components is None or n_components >= features.shape[1]:
        return mean, np.eye(features.shape[1])
    # The covariance solver is deterministic: a fit does not depend on a seed.
    pca = PCA(n_components, svd_solver="covariance_eigh")
    return mean, pca.fit(features).components_.T


class MapVotes(_Head):
    """Class evidence of a frame: the labels of its best-matching units on a map of postures.

    The map (a :class:`~sksom.maps.SOMTransformer` or
    :class:`~sksom.maps.GrowingGridTransformer`, unfitted) is trained on the
    training frames' first ``n_components`` principal components; every
    unit then counts the classes of the training frames it wins, each
    frame's count shared among its ``_TRAIN_BEST`` best units in proportion
    to their activity ``exp(-(s - s_min) / sigma_a)`` (``s`` the distance,
    ``sigma_a`` the map's activation scale). A frame's evidence pools the
    counts of its ``n_best`` best units the same way, as fractions of
    ``n_votes`` votes, with half a vote added to every class.

    With ``scales`` other than ``(1,)`` a frame's features are those of the
    distinct frames sampled at ``points`` over each trailing window (the
    frames before a stream's first repeat it), newest last: the map then
    quantises short trajectories, as the thesis's second map does with
    ordered vectors of the first map's winners.

    Distances are computed row by row in a fixed order, so a frame's
    evidence does not depend on the frames computed with it.

    Parameters
    ----------
    map : SOMTransformer or GrowingGridTransformer
        The map, unfitted; cloned by :meth:`fit`.
    n_best : int
        Best-matching units whose counts vote.
    n_votes : float
        Votes the pooled counts are scaled to.
    n_components : int or None
        Principal components the map is trained on; None: all features.
    scales : tuple of int, default=(1,)
        Trailing windows in frames; ``(1,)``: the frame alone.
    points : int, default=1
        Frames sampled per window.
    """

    def __init__(self, map, n_best, n_votes, n_components, scales=(1,), points=1):
        self.map = map
        self.n_best = int(n_best)
        self.n_votes = float(n_votes)
        self.n_components = n_components
        self.scales = tuple(int(s) for s in scales)
        self.points = int(points)

    @property
    def lookback(self):
        """Frames of per-frame features, up to the current one, a frame's evidence uses."""
        return max(self.scales)

    def features(self, outputs, first_row, rows):
        """The per-frame features of the distinct frames sampled in the trailing windows.

        ``outputs`` are consecutive frames' features; windows reaching before
        ``first_row`` (each row's stream's first frame) repeat that frame.
        """
        offsets = np.unique(_sample_offsets(self.scales, self.points))[::-1]
        sampled = np.maximum(rows[:, None] - offsets[None, :], first_row[:, None])
        return outputs[sampled].reshape(len(rows), -1)

    def fit(self, features, labels):
        """Train the map on the frames, then count their classes (codes ``0 .. n_classes - 1``)."""
        features = np.asarray(features, dtype=np.float64)
        self.mean_, self.projection_ = _principal_projection(features, self.n_components)
        projected = (features - self.mean_) @ self.projection_
        self.map_ = clone(self.map).set_params(output="distance", dtype="float64")
        self.map_.fit(projected)
        # sigma_a of the map's own activity exp(-s / sigma_a).
        self.activation_scale_ = self.map_._activation_scale()
        self._weights_t = np.ascontiguousarray(self.map_.weights_.T)
        codes = np.asarray(labels, dtype=np.int64)
        self.classes_ = np.unique(codes)
        units, shares = self._best_units(projected, _TRAIN_BEST)
        self.unit_counts_ = np.zeros((len(self._weights_t[0]), len(self.classes_)))
        np.add.at(self.unit_counts_, (units, codes[:, None]), shares)
        self._prepare()
        return self

    def _prepare(self):
        """The feature-major weights the distances read, and every unit's evidence alone."""
        self._weights_t = np.ascontiguousarray(self.map_.weights_.T)
        # With one best unit a frame's evidence is its unit's: a table, looked up per frame.
        self._unit_log_votes = self._log_votes(self.unit_counts_) if self.n_best == 1 else None

    def _best_units(self, projected, k):
        """The ``k`` best units of every row ``(m, k)``, and their shares of its activity."""
        k = min(k, self._weights_t.shape[1])
        units, d2 = _nearest_units(np.ascontiguousarray(projected), self._weights_t, k)
        distances = np.sqrt(d2)
        activity = np.exp(-(distances - distances[:, :1]) / self.activation_scale_)
        return units, activity / activity.sum(axis=1, keepdims=True)

    def log_proba(self, features):
        """Log of the smoothed votes ``(m, n_classes)`` of every frame's best units."""
        projected = (np.asarray(features, dtype=np.float64) - self.mean_) @ self.projection_
        if self._unit_log_votes is not None:
            units, _ = _nearest_units(np.ascontiguousarray(projected), self._weights_t, 1)
            return self._unit_log_votes[units[:, 0]]
        units, shares = self._best_units(projected, self.n_best)
        return self._log_votes(np.einsum("mk,mkc->mc", shares, self.unit_counts_[units]))

    def _log_votes(self, pooled):
        """Log of the smoothed votes of pooled class counts ``(m, n_classes)``."""
        totals = pooled.sum(axis=1, keepdims=True)
        fractions = np.divide(pooled, totals, where=totals > 0, out=np.zeros(pooled.shape))
        n_classes = len(self.classes_)
        votes = self.n_votes * fractions + _PSEUDO_VOTES
        return np.log(votes / (self.n_votes + _PSEUDO_VOTES * n_classes))
