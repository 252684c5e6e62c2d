"""The labelling layer: a single-layer network that names the second map's clusters."""

from numbers import Integral, Real

import numba
import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.linear_model import LogisticRegression
from sklearn.utils import check_random_state
from sklearn.utils.metaestimators import available_if
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data
from threadpoolctl import threadpool_limits

from ..utils import check_targets
from ..utils._search_space import Float, Int
from ..utils._sklearn_compat import Interval, StrOptions, _fit_context

__all__ = ["MapLabelClassifier"]

UNLABELLED = -1


@numba.njit(cache=True)
def _delta_rule(weights, X, targets, order, learning_rate):
    """Online delta rule ``w += β (t − w·x) x`` with rows kept at unit length."""
    n_classes, n_features = weights.shape
    for sample in order:
        x = X[sample]
        for c in range(n_classes):
            output = 0.0
            for f in range(n_features):
                output += weights[c, f] * x[f]
            step = learning_rate * (targets[sample, c] - output)
            norm = 0.0
            for f in range(n_features):
                weights[c, f] += step * x[f]
                norm += weights[c, f] * weights[c, f]
            if norm > 0.0:
                norm = np.sqrt(norm)
                for f in range(n_features):
                    weights[c, f] /= norm


def _unit_rows(X):
    norms = np.linalg.norm(X, axis=1, keepdims=True)
    return np.divide(X, norms, out=np.zeros_like(X), where=norms > 0)


def _softmax(scores, temperature):
    shifted = (scores - scores.max(axis=1, keepdims=True)) / temperature
    exp = np.exp(shifted)
    return exp / exp.sum(axis=1, keepdims=True)


def _labelled_part(y):
    """Mask of labelled samples: integer labels equal to -1 mark unlabelled ones."""
    y = np.asarray(y)
    if y.dtype.kind in "iuf":
        return y != UNLABELLED
    return np.ones(y.shape[0], dtype=bool)


class ClassScoresMixin:
    """``decision_function``, ``predict_proba`` and ``predict`` from a matrix of class scores.

    A classifier implements ``_class_scores(X)`` — validated input to one score per
    sample and class, the higher the likelier — and ``_probabilities(scores)``.
    """

    def decision_function(self, X):
        """Class scores of every sample.

        Parameters
        ----------
        X : array-like
            Samples to score, in the form ``fit`` takes them.

        Returns
        -------
        scores : ndarray of shape (n_samples, n_classes), or (n_samples,) for two classes
            For two classes, the score of ``classes_[1]`` minus that of ``classes_[0]``.
        """
        return self._from_scores("decision_function", self._class_scores(X))

    def predict_proba(self, X):
        """Probability of every class for every sample (a softmax of the class scores).

        Parameters
        ----------
        X : array-like
            Samples to give probabilities for, as ``fit`` takes them.

        Returns
        -------
        proba : ndarray of shape (n_samples, n_classes)
        """
        return self._from_scores("predict_proba", self._class_scores(X))

    def predict(self, X):
        """The class of every sample.

        Parameters
        ----------
        X : array-like
            Samples to classify, in the form ``fit`` takes them.

        Returns
        -------
        labels : ndarray of shape (n_samples,)
        """
        return self._from_scores("predict", self._class_scores(X))

    def _from_scores(self, method, scores):
        """What ``method`` (predict, predict_proba, decision_function) answers for the scores."""
        if method == "predict":
            return self.classes_[np.argmax(scores, axis=1)]
        if method == "predict_proba":
            return self._probabilities(scores)
        if len(self.classes_) == 2:
            return scores[:, 1] - scores[:, 0]
        return scores


class MapLabelClassifier(ClassScoresMixin, ClassifierMixin, BaseEstimator):
    """Third layer of the hierarchy: label the second map's activity with classes.

    The second map clusters action patterns without labels; this layer
    learns which class each region of the map stands for. It takes the map's
    activation vector of every sample (``SOMTransformer(output="activation")``
    gives it).

    - ``method="delta"`` (the thesis): a single-layer network with one output
      per class, ``o = W x̂`` on the unit-normalised activation ``x̂``, trained
      online by the delta rule ``w_c += β (t_c − o_c) x̂`` with every row of
      ``W`` kept at unit length, for ``max_iter`` epochs in random order.
    - ``method="vote"``: every unit takes the majority label of the training
      samples it wins; a sample gets the label of the most active labelled
      unit, so unlabelled units defer to the nearest labelled one.
    - ``method="softmax"``: the same single-layer network with softmax
      outputs ``p = softmax(W x + b)`` on the activity as given, trained to
      convergence on the cross-entropy (the delta rule's error term, summed
      over all samples, with an L2 penalty ``1 / (2 C) ||W||²``): multinomial
      logistic regression. It weighs every unit by how much it tells the
      classes apart instead of by its activity alone.

    **Semi-supervised use.** Samples labelled ``-1`` are ignored by this layer,
    while the unsupervised maps before it in a
    :class:`~sklearn.pipeline.Pipeline` still learn from them: fit the whole
    pipeline on all sequences with ``y`` set to ``-1`` where the label is
    unknown.

    Parameters
    ----------
    method : {"delta", "vote", "softmax"}, default="delta"
        Learning rule, see above.
    learning_rate : float, default=0.1
        ``β`` of the delta rule.
    max_iter : int, default=100
        Epochs of the delta rule; iterations of the softmax network's L-BFGS
        optimiser.
    C : float, default=1.0
        Inverse strength of the L2 penalty of ``method="softmax"``.
    softmax_temperature : float, default=0.1
        Temperature of the softmax that turns the class outputs (cosines in
        ``[-1, 1]`` for the delta rule) into ``predict_proba``; the softmax
        network's probabilities are its own outputs.
    random_state : int, RandomState instance or None, default=None
        Seeds the initial weights and the sample order.

    Attributes
    ----------
    classes_ : ndarray of shape (n_classes,)
        Class labels seen in ``fit`` (without the unlabelled marker -1).
    coef_ : ndarray of shape (n_classes, `n_features_in_`)
        Unit-length weight rows of the delta-rule network (``method="delta"``),
        or the weights of the softmax network (``method="softmax"``).
    intercept_ : ndarray of shape (n_classes,)
        Biases of the softmax network (``method="softmax"``).
    unit_votes_ : ndarray of shape (`n_features_in_`, n_classes)
        Labelled training samples each unit won, per class (``method="vote"``).
    unit_labels_ : ndarray of shape (`n_features_in_`,)
        Index into ``classes_`` of every unit's label, -1 for units that won
        no labelled sample (``method="vote"``).
    n_iter_ : int
        Epochs run.
    n_features_in_ : int
        Number of map units.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.hierarchy import MapLabelClassifier
    >>> activation = np.array([[1.0, 0.1, 0.0], [0.9, 0.2, 0.1], [0.0, 0.2, 1.0], [0.1, 0.1, 0.8]])
    >>> clf = MapLabelClassifier(random_state=0).fit(activation, ["wave", "wave", "kick", "kick"])
    >>> clf.predict([[0.8, 0.0, 0.1], [0.0, 0.3, 0.9]]).tolist()
    ['wave', 'kick']
    >>> MapLabelClassifier(method="vote").fit(activation, [0, -1, 1, -1]).predict(activation).tolist()
    [0, 0, 1, 1]
    >>> softmax = MapLabelClassifier("softmax").fit(activation, ["wave", "wave", "kick", "kick"])
    >>> softmax.predict([[0.8, 0.0, 0.1], [0.0, 0.3, 0.9]]).tolist()
    ['wave', 'kick']
    """

    _parameter_constraints = {
        "method": [StrOptions({"delta", "vote", "softmax"})],
        "learning_rate": [Interval(Real, 0, None, closed="neither")],
        "max_iter": [Interval(Integral, 1, None, closed="left")],
        "C": [Interval(Real, 0, None, closed="neither")],
        "softmax_temperature": [Interval(Real, 0, None, closed="neither")],
        "random_state": ["random_state"],
    }

    def __init__(
        self,
        method="delta",
        *,
        learning_rate=0.1,
        max_iter=100,
        C=1.0,
        softmax_temperature=0.1,
        random_state=None,
    ):
        self.method = method
        self.learning_rate = learning_rate
        self.max_iter = max_iter
        self.C = C
        self.softmax_temperature = softmax_temperature
        self.random_state = random_state

    def _search_space(self):
        if self.method == "vote":
            return {}
        if self.method == "softmax":
            return {"C": Float(0.01, 100.0, log=True)}
        return {"learning_rate": Float(0.01, 0.5, log=True), "max_iter": Int(20, 300, log=True)}

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y):
        """Fit the labelling layer.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_units)
            Activation of the map's units for every sample.
        y : array-like of shape (n_samples,)
            Class labels; ``-1`` marks an unlabelled sample, which is ignored.

        Returns
        -------
        self : MapLabelClassifier
        """
        check_targets(y)
        # float32 is kept: a float32 map's pooled activity, the largest array of a
        # hierarchy's fit, gets no float64 copy.
        X, y = validate_data(self, X, y, reset=True, dtype=[np.float64, np.float32])
        X, y = self._labelled(X, y)
        self.classes_ = np.unique(y)
        self._rng = check_random_state(self.random_state)
        if self.method == "vote":
            self._fit_votes(X, y)
            self.n_iter_ = 1
        elif self.method == "softmax":
            self._fit_softmax(X, y)
        else:
            self.coef_ = _unit_rows(self._rng.uniform(size=(len(self.classes_), X.shape[1])))
            self.n_iter_ = 0
            self._run_delta_rule(X, y, self.max_iter)
        return self

    def _fit_softmax(self, X, y):
        if len(self.classes_) == 1:
            # One class: nothing to tell apart, and LogisticRegression refuses it.
            self.coef_ = np.zeros((1, X.shape[1]))
            self.intercept_ = np.zeros(1)
            self.n_iter_ = 0
            return
        # L-BFGS makes many small BLAS calls on vectors of n_classes x n_features:
        # threaded BLAS only adds synchronisation (about 10x slower on 2 shared
        # cores, benchmarks/throughput.py), as in scikit-learn's own KMeans.
        with threadpool_limits(limits=1, user_api="blas"):
            network = LogisticRegression(C=self.C, max_iter=self.max_iter).fit(X, y)
        if len(self.classes_) == 2:  # sklearn keeps one row for two classes
            self.coef_ = np.vstack([-network.coef_, network.coef_]) / 2
            self.intercept_ = np.concatenate([-network.intercept_, network.intercept_]) / 2
        else:
            self.coef_, self.intercept_ = network.coef_, network.intercept_
        self.n_iter_ = int(network.n_iter_.max())

    @available_if(lambda self: self.method == "delta")
    def partial_fit(self, X, y, classes=None):
        """Run one more epoch of the delta rule on a batch of samples (``method="delta"``).

        Parameters
        ----------
        X : array-like of shape (n_samples, n_units)
            Activation of the map's units.
        y : array-like of shape (n_samples,)
            Class labels; ``-1`` marks an unlabelled sample.
        classes : array-like of shape (n_classes,), default=None
            All classes; required on the first call.

        Returns
        -------
        self : MapLabelClassifier
        """
        first_call = not hasattr(self, "classes_")
        if first_call:
            self._validate_params()
            if classes is None:
                raise ValueError("classes must be passed on the first call to partial_fit.")
        check_targets(y)
        X, y = self._labelled(*validate_data(self, X, y, reset=first_call, dtype=np.float64))
        if first_call:
            self.classes_ = np.unique(np.asarray(classes)[_labelled_part(classes)])
            self._rng = check_random_state(self.random_state)
            self.coef_ = _unit_rows(self._rng.uniform(size=(len(self.classes_), X.shape[1])))
            self.n_iter_ = 0
        unknown = np.setdiff1d(y, self.classes_)
        if unknown.size:
            raise ValueError(f"partial_fit got labels {unknown.tolist()} not in classes_.")
        self._run_delta_rule(X, y, 1)
        return self

    def _labelled(self, X, y):
        check_classification_targets(y)
        keep = _labelled_part(y)
        if not keep.any():
            raise ValueError("All samples are unlabelled (-1); at least one label is needed.")
        if keep.all():
            return X, y
        return X[keep], y[keep]

    def _run_delta_rule(self, X, y, epochs):
        targets = (y[:, None] == self.classes_[None, :]).astype(np.float64)
        order = np.concatenate([self._rng.permutation(len(X)) for _ in range(epochs)])
        weights = np.array(self.coef_, dtype=np.float64, order="C")
        inputs = np.ascontiguousarray(_unit_rows(X), dtype=np.float64)
        _delta_rule(weights, inputs, targets, order, float(self.learning_rate))
        self.coef_ = weights
        self.n_iter_ += epochs

    def _fit_votes(self, X, y):
        winners = np.argmax(X, axis=1)
        class_index = np.searchsorted(self.classes_, y)
        votes = np.zeros((X.shape[1], len(self.classes_)), dtype=np.int64)
        np.add.at(votes, (winners, class_index), 1)
        self.unit_votes_ = votes
        self.unit_labels_ = np.where(votes.sum(axis=1) > 0, np.argmax(votes, axis=1), -1)

    def _class_scores(self, X):
        check_is_fitted(self)
        return self._scores(validate_data(self, X, reset=False, dtype=np.float64))

    def _scores(self, X):
        """Class scores of validated activations (callers that validated once use it)."""
        if self.method == "delta":
            return _unit_rows(X) @ self.coef_.T
        if self.method == "softmax":
            return X @ self.coef_.T + self.intercept_
        # Each class scores its most active labelled unit; classes without a unit score lowest.
        floor = X.min(axis=1, keepdims=True) - 1.0
        scores = np.repeat(floor, len(self.classes_), axis=1)
        for c in range(len(self.classes_)):
            units = self.unit_labels_ == c
            if units.any():
                scores[:, c] = X[:, units].max(axis=1)
        return scores

    def prepared(self):
        """This fitted layer for many small calls: ``predict_proba`` without validation.

        For a caller that validated the activations once (the online
        recognizer, at every key activation).

        Returns
        -------
        prepared : object with ``predict_proba(X)``
        """
        check_is_fitted(self)
        return _PreparedLabelling(self)

    def _probabilities(self, scores):
        return _softmax(scores, 1.0 if self.method == "softmax" else self.softmax_temperature)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.classifier_tags.multi_class = True
        return tags


class _PreparedLabelling:
    """A fitted :class:`MapLabelClassifier`'s ``predict_proba`` on validated activations."""

    def __init__(self, layer):
        self.layer = layer

    def predict_proba(self, X):
        return self.layer._probabilities(self.layer._scores(X))
