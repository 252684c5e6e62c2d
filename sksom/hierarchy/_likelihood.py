"""A labelling layer on every frame's map activity: each class a distribution over the units."""

from numbers import Real

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin, _fit_context
from sklearn.utils._param_validation import Interval
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, column_or_1d

from ..base import SequenceEstimatorMixin
from ..utils import check_targets
from ..utils._search_space import Float
from ._labelling import ClassScoresMixin, _labelled_part, _softmax

__all__ = ["MapLikelihoodClassifier"]


class MapLikelihoodClassifier(
    ClassScoresMixin, SequenceEstimatorMixin, ClassifierMixin, BaseEstimator
):
    """Label sequences by how likely their frames' map activity is under every class.

    A labelling layer for the first map's activity of *every frame*
    (``SOMTransformer(output="activation")``), instead of one vector per
    sequence. Every frame's activity, divided by its sum, is a soft
    assignment ``q_t`` of the frame to the map's units. Each class ``c`` is a
    distribution ``p(u | c)`` over the units — the share of its training
    frames' assignments that every unit received (plus ``alpha`` pseudo-frames
    per unit) — so that a frame's likelihood under the class is
    ``sum_u q_t(u) p(u | c)``. A sequence gets the class under which its
    frames are jointly most likely (frames taken as independent, classes
    equally likely): ``argmax_c sum_t log sum_u q_t(u) p(u | c)``. Scores and
    probabilities use the mean over the frames instead of the sum (the same
    ranking), as neighbouring frames largely repeat each other.

    It labels postures, not summaries of sequences: a frame that matches a
    unit that only one class visits counts for that class wherever it occurs,
    as the training frames vote in a nearest-neighbour classifier, but the
    map's units stand in for the frames. Frames whose activity is zero
    everywhere carry no evidence.

    **Semi-supervised use.** Sequences labelled ``-1`` are ignored, as by
    :class:`MapLabelClassifier`.

    Parameters
    ----------
    alpha : float, default=1e-3
        Pseudo-frames added to every unit of every class (additive
        smoothing), so that a unit a class never visited does not rule the
        class out.

    Attributes
    ----------
    classes_ : ndarray of shape (n_classes,)
        Class labels seen in ``fit`` (without the unlabelled marker -1).
    unit_probabilities_ : ndarray of shape (n_classes, `n_features_in_`)
        ``p(u | c)``: every row a distribution over the units.
    n_features_in_ : int
        Number of map units (values of a frame; frames of other shapes are
        flattened).
    frame_shape_in_ : tuple of int
        Shape of a frame.

    See Also
    --------
    MapLabelClassifier : The labelling layer on one activity vector per sample.
    sksom.neighbors.FrameVoteClassifier : Votes of the nearest training frames themselves.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.hierarchy import MapLikelihoodClassifier
    >>> wave = [np.array([[1.0, 0.2, 0.0], [0.8, 0.4, 0.0]])]  # 2 frames, 3 units
    >>> kick = [np.array([[0.0, 0.3, 1.0], [0.1, 0.2, 0.9], [0.0, 0.1, 1.0]])]
    >>> clf = MapLikelihoodClassifier().fit(wave + kick, ["wave", "kick"])
    >>> clf.predict([np.array([[0.9, 0.1, 0.1]]), np.array([[0.0, 0.5, 0.7]])]).tolist()
    ['wave', 'kick']
    """

    _parameter_constraints = {
        "alpha": [Interval(Real, 0, None, closed="neither")],
    }

    def __init__(self, alpha=1e-3):
        self.alpha = alpha

    def _search_space(self):
        return {"alpha": Float(1e-4, 1.0, log=True)}

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y):
        """Learn every class's distribution over the units.

        Parameters
        ----------
        X : list of array-like of shape (T_i, n_units), or ndarray
            Non-negative map activity of every frame of every sequence.
        y : array-like of shape (n_sequences,)
            Label of every sequence; ``-1`` marks an unlabelled one.

        Returns
        -------
        self : MapLikelihoodClassifier
        """
        batch = self._validate_sequences(X, reset=True)
        check_targets(y, batch.n_sequences)
        y = column_or_1d(y, warn=True)
        check_classification_targets(y)
        self._set_classes(y)
        self._fit_from_statistics(self._fit_statistics(batch, y))
        return self

    def _set_classes(self, y):
        """``classes_`` from all training labels (before any :meth:`_fit_statistics`)."""
        labelled = _labelled_part(y)
        if not labelled.any():
            raise ValueError("All samples are unlabelled (-1); at least one label is needed.")
        self.classes_ = np.unique(y[labelled])

    def _fit_statistics(self, batch, y):
        """Every class's summed assignments over ``batch``'s frames, shape (n_classes, n_units).

        Counts of disjoint parts of the training sequences add up to those of
        the whole, so a cluster can reduce them part by part
        (:func:`~sksom.pipelines.fit_pipeline_distributed`); ``classes_``
        must be set from all labels first.
        """
        y = np.asarray(y)
        labelled = _labelled_part(y)
        sequence_classes = np.full(batch.n_sequences, -1)
        sequence_classes[labelled] = np.searchsorted(self.classes_, y[labelled])
        frame_classes = sequence_classes[batch.sequence_index]
        # Every class's summed assignments, as one matrix product over the frames.
        membership = frame_classes[None, :] == np.arange(len(self.classes_))[:, None]
        return (membership.astype(np.float64) @ self._assignments(batch.flat_frames),)

    def _fit_from_statistics(self, statistics):
        """``unit_probabilities_`` from summed :meth:`_fit_statistics`."""
        counts = statistics[0] + self.alpha
        self.unit_probabilities_ = counts / counts.sum(axis=1, keepdims=True)

    @staticmethod
    def _assignments(activity):
        """Every frame's activity divided by its sum; all-zero frames stay zero."""
        activity = np.asarray(activity, dtype=np.float64)
        if np.any(activity < 0):
            raise ValueError(
                "Negative values in data passed to MapLikelihoodClassifier, which needs "
                "non-negative map activity (e.g. SOMTransformer(output='activation'))."
            )
        totals = activity.sum(axis=1, keepdims=True)
        return np.divide(activity, totals, out=np.zeros_like(activity), where=totals > 0)

    def _class_scores(self, X):
        """Mean log-likelihood of every sequence's frames (those with activity) per class."""
        check_is_fitted(self)
        batch = self._validate_sequences(X, reset=False)
        frame_scores, evidence = self.frame_scores(batch.flat_frames)
        scores = np.zeros((batch.n_sequences, len(self.classes_)))
        np.add.at(scores, batch.sequence_index, frame_scores)
        # The mean, not the sum: neighbouring frames repeat much of each other's evidence,
        # so that a product over all frames would be far too sure of itself.
        n_evidence = np.bincount(batch.sequence_index[evidence], minlength=batch.n_sequences)
        return scores / np.maximum(n_evidence, 1)[:, None]

    # -- the online interface: evidence frame by frame, without validation -----

    def frame_scores(self, activity):
        """Every frame's log-likelihood under every class: the evidence a sequence sums.

        A sequence's class scores (:meth:`decision_function`) are the mean of
        its frames' rows over the frames that carry evidence, so a caller that
        receives frames one at a time keeps a running sum and count (as
        :class:`~sksom.objects.ActorObjectStream` does) and turns their
        quotient into probabilities with :meth:`proba_from_scores`. The
        activity is not validated: this is for a caller that checked it once.

        Parameters
        ----------
        activity : ndarray of shape (n_frames, n_units)
            Non-negative map activity of frames, as the fitted layer's input.

        Returns
        -------
        scores : ndarray of shape (n_frames, n_classes)
            Log-likelihood of every frame under every class (0 for frames
            without evidence).
        evidence : ndarray of bool, shape (n_frames,)
            Frames whose activity is not zero everywhere.
        """
        check_is_fitted(self)
        assignments = self._assignments(activity)
        evidence = assignments.sum(axis=1) > 0
        scores = np.zeros((len(assignments), len(self.classes_)))
        scores[evidence] = np.log(assignments[evidence] @ self.unit_probabilities_.T)
        return scores, evidence

    def proba_from_scores(self, scores):
        """Class probabilities from class scores, as :meth:`predict_proba` makes them.

        Parameters
        ----------
        scores : ndarray of shape (n_samples, n_classes)
            Mean frame log-likelihoods (see :meth:`frame_scores`).

        Returns
        -------
        proba : ndarray of shape (n_samples, n_classes)
        """
        return self._probabilities(scores)

    def _probabilities(self, scores):
        # The posterior of one typical frame (the mean log-likelihood's softmax).
        return _softmax(scores, 1.0)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.classifier_tags.multi_class = True
        tags.input_tags.positive_only = True
        return tags
