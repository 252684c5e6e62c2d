"""A labelling layer on every frame's map activity: each class a distribution over the units."""

from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, column_or_1d

from ..base import SequenceEstimatorMixin
from ..utils import check_targets
from ..utils._dask import add_statistics
from ..utils._search_space import Categorical, Float, Int
from ..utils._sklearn_compat import Interval, StrOptions, _fit_context
from ..utils._threads import blocks_in_threads
from ._labelling import ClassScoresMixin, _labelled_part, _softmax

__all__ = ["MapLikelihoodClassifier"]

# Frames per block of given activity, as a map's blocks (maps' RESPONSE_BLOCK): a
# 3600-unit block stays in a core's cache between the checks and the products.
_BLOCK = 256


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

    **Order.** With ``n_parts > 1`` it also knows *when* a posture happens:
    every class has a distribution ``p_k(u | c)`` for every one of
    ``n_parts`` equal parts of its actions' frames (the first third, the
    second, the last, ...), and a frame in part ``k`` of its sequence adds
    its log-likelihood under ``p_k`` to that under the whole action's
    ``p(u | c)`` — a temporal pyramid of two levels. A frame's part is its
    position in its sequence, so the order-free level is all that
    :meth:`frame_scores` (frames without a sequence around them) gives.

    **Certain frames.** With ``weighting="certainty"`` the mean over the
    frames is weighted: a frame counts by how much its own evidence tells
    the classes apart, ``1 - H(c | frame) / log(n_classes)`` (the entropy
    of its class posterior, classes equally likely), so that postures every
    class passes through — standing still before and after the action —
    count for little, as the discriminative frame weights of Moving Pose
    do. The weight is a function of the frame's own scores: nothing is
    learned for it.

    **Class frequencies.** Classes are equally likely unless
    ``fit_prior=True``: then every class's score adds the log of its share of
    the labelled training sequences, relative to the equal share,
    ``log(n_classes * n_c / n)``. The scores are the log-posterior of one
    typical frame (see :meth:`proba_from_scores`), so the prior counts once,
    as for one frame: a class seen in few training actions, whose
    distribution comes from few frames, is then not chosen on evidence that
    a frequent class explains nearly as well.

    **Scale.** It works on blocks of frames and never makes a frames × units
    temporary: a frame's division by its sum is applied to its class-sized
    results. Float32 activity is multiplied in float32 (scores equal to
    float64's to float32's rounding), sums over frames are float64. In a
    :class:`~sksom.pipelines.SequencePipeline` (what
    :func:`~sksom.pipelines.make_action_pipeline` returns) it reads the
    activity of the map before it block by block of a few hundred frames, as
    the map computes it on every core, so that the activity never leaves
    the cores' caches and is never held for more than a few blocks.

    **Semi-supervised use.** Sequences labelled ``-1`` are ignored, as by
    :class:`MapLabelClassifier`.

    Parameters
    ----------
    alpha : float, default=1e-3
        Pseudo-frames added to every unit of every class (additive
        smoothing), so that a unit a class never visited does not rule the
        class out.
    n_parts : int, default=1
        Equal temporal parts of every sequence with distributions of their
        own, scored beside the whole sequence's (see "Order"); 1 ignores
        when a frame happens.
    weighting : {"uniform", "certainty"}, default="uniform"
        Weights of the frames in a sequence's mean: equal, or by how certain
        each frame's class posterior is (see "Certain frames").
    fit_prior : bool, default=False
        Weigh the classes by their shares of the labelled training sequences
        (see "Class frequencies"); False takes them as equally likely.

    Attributes
    ----------
    classes_ : ndarray of shape (n_classes,)
        Class labels seen in ``fit`` (without the unlabelled marker -1).
    unit_probabilities_ : ndarray of shape (n_classes, `n_features_in_`)
        ``p(u | c)``: every row a distribution over the units.
    part_probabilities_ : ndarray of shape (n_parts, n_classes, `n_features_in_`)
        ``p_k(u | c)`` of every temporal part ``k`` (with ``n_parts=1``, the
        whole sequence's ``unit_probabilities_``).
    class_log_prior_ : ndarray of shape (n_classes,)
        Log of every class's share of the labelled training sequences, or
        of the equal share ``1 / n_classes`` without ``fit_prior``.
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
        "n_parts": [Interval(Integral, 1, None, closed="left")],
        "weighting": [StrOptions({"uniform", "certainty"})],
        "fit_prior": ["boolean"],
    }

    def __init__(self, alpha=1e-3, n_parts=1, weighting="uniform", fit_prior=False):
        self.alpha = alpha
        self.n_parts = n_parts
        self.weighting = weighting
        self.fit_prior = fit_prior

    def _search_space(self):
        return {
            "alpha": Float(1e-4, 1.0, log=True),
            "n_parts": Int(1, 4),
            "weighting": Categorical(("uniform", "certainty")),
            "fit_prior": Categorical((False, True)),
        }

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
        return self._fit_batches([batch], y)

    def _fit_batches(self, batches, y, activity_of=None):
        """Fit on consecutive batches of sequences that together hold all of ``y``'s.

        The streamed fit of :class:`~sksom.pipelines.SequencePipeline`: it
        hands over its chunks one at a time, validated (the first with
        ``reset=True``) or made by sksom's steps, and only their summed
        :meth:`_fit_statistics` are kept between them. With ``activity_of``
        (the fitted map before this layer) the batches are the map's input,
        and the map's activity is computed block by block
        (:meth:`_fit_statistics`).
        """
        y = column_or_1d(y, warn=True)
        check_classification_targets(y)
        self._set_classes(y)
        if activity_of is not None:
            self.n_features_in_ = activity_of.n_units_
            self.frame_shape_in_ = (activity_of.n_units_,)
        statistics, start = None, 0
        for batch in batches:
            stop = start + batch.n_sequences
            if stop > len(y):
                raise ValueError(
                    f"X has more sequences than y has labels ({len(y)}); every sequence needs "
                    "exactly one label."
                )
            batch_statistics = self._fit_statistics(batch, y[start:stop], activity_of)
            statistics = batch_statistics if statistics is None else add_statistics(
                statistics, batch_statistics
            )  # fmt: skip
            start = stop
        check_targets(y, start)
        self._fit_from_statistics(statistics)
        return self

    def _set_classes(self, y):
        """``classes_`` from all training labels (before any :meth:`_fit_statistics`)."""
        labelled = _labelled_part(y)
        if not labelled.any():
            raise ValueError("All samples are unlabelled (-1); at least one label is needed.")
        self.classes_ = np.unique(y[labelled])

    def _fit_statistics(self, batch, y, activity_of=None):
        """Every class's summed assignments over ``batch``'s frames, and its sequences.

        ``(counts, sequences)``: the summed assignments, shape (groups,
        n_units) (:meth:`_n_groups`), and every class's number of labelled
        sequences, shape (n_classes,).

        Counts of disjoint parts of the training sequences add up to those of
        the whole, so a cluster can reduce them part by part
        (:func:`~sksom.pipelines.fit_pipeline_distributed`); ``classes_``
        must be set from all labels first. With ``activity_of`` (a fitted
        map), ``batch`` holds the map's input frames, see :meth:`_block_results`.
        """
        y = np.asarray(y)
        labelled = _labelled_part(y)
        sequence_classes = np.full(batch.n_sequences, -1)
        sequence_classes[labelled] = np.searchsorted(self.classes_, y[labelled])
        frame_groups = self._frame_groups(batch, sequence_classes[batch.sequence_index])
        n_units = batch.flat_frames.shape[1] if activity_of is None else activity_of.n_units_
        counts = np.zeros((self._n_groups(), n_units))

        def class_sums(rows, activity):
            return self._block_group_sums(activity, frame_groups[rows])

        for _, block_counts in self._block_results(batch.flat_frames, class_sums, activity_of):
            counts += block_counts
        sequences = np.bincount(sequence_classes[labelled], minlength=len(self.classes_))
        return counts, sequences.astype(np.float64)

    def _n_groups(self):
        """Rows of the statistics: the classes, then with parts every part's classes."""
        n_classes = len(self.classes_)
        return n_classes * (1 + self.n_parts) if self.n_parts > 1 else n_classes

    def _frame_groups(self, batch, frame_classes):
        """Every frame's rows of the statistics, shape (n_frames, levels); -1: unlabelled."""
        if self.n_parts == 1:
            return frame_classes[:, None]
        n_classes = len(self.classes_)
        part_rows = n_classes * (1 + _frame_parts(batch, self.n_parts)) + frame_classes
        return np.column_stack([frame_classes, np.where(frame_classes < 0, -1, part_rows)])

    def _block_group_sums(self, activity, frame_groups):
        """Every group's summed assignments (activity / its sum) over a block of frames."""
        activity, totals = _faint_divided(activity, activity.sum(axis=1))
        # One product over the block's frames, each weighted by its groups and its inverse sum.
        inverse = np.divide(1, totals, where=totals > 0,
                            out=np.zeros(len(totals), dtype=activity.dtype))  # fmt: skip
        weights = np.zeros((len(activity), self._n_groups()), dtype=activity.dtype)
        for groups in frame_groups.T:
            labelled = groups >= 0
            weights[np.flatnonzero(labelled), groups[labelled]] = inverse[labelled]
        return weights.T @ activity

    def _fit_from_statistics(self, statistics):
        """The fitted distributions and ``class_log_prior_`` from summed :meth:`_fit_statistics`."""
        counts = statistics[0] + self.alpha
        probabilities = counts / counts.sum(axis=1, keepdims=True)
        n_classes = len(self.classes_)
        self.unit_probabilities_ = probabilities[:n_classes]
        parts = probabilities[n_classes:] if self.n_parts > 1 else self.unit_probabilities_
        self.part_probabilities_ = parts.reshape(self.n_parts, n_classes, -1)
        shares = np.ones(n_classes) / n_classes
        if self.fit_prior:
            shares = statistics[1] / statistics[1].sum()
        # Every class of classes_ has a labelled sequence (_set_classes): no share is 0.
        self.class_log_prior_ = np.log(shares)

    def _log_prior_ratio(self):
        """Every class's log prior relative to equally likely classes: 0 without ``fit_prior``."""
        return self.class_log_prior_ + np.log(len(self.classes_))

    @staticmethod
    def _block_results(frames, function, activity_of=None):
        """``(rows, function(rows, activity))`` of consecutive blocks of frames' activity.

        ``frames`` are the activity itself (non-negative, checked here), or
        with ``activity_of`` — the fitted map before this layer in a
        :class:`~sksom.pipelines.SequencePipeline` — the map's input, whose
        activity the map computes block by block in its cores' caches
        (``BaseMap._response_blocks``), never for all frames. Products are
        in the activity's dtype: float32 activity changes the results by
        float32's rounding only.
        """
        if activity_of is not None:
            return activity_of._response_blocks(frames, function)
        activity = _checked_activity(frames)
        return blocks_in_threads(lambda rows: function(rows, activity[rows]), len(activity), _BLOCK)

    def _class_scores(self, X):
        """Mean log-likelihood of every sequence's frames (those with activity) per class,
        plus its log prior ratio (:meth:`_log_prior_ratio`)."""
        check_is_fitted(self)
        return self._batch_scores(self._validate_sequences(X, reset=False))

    def _batch_scores(self, batch, activity_of=None):
        """:meth:`_class_scores` of a validated batch (a streamed pipeline's chunk).

        With ``activity_of`` (a fitted map), ``batch`` holds the map's input
        frames (see :meth:`_block_results`).
        """
        shape = batch.frame_shape if activity_of is None else (activity_of.n_units_,)
        if shape != tuple(self.frame_shape_in_):
            raise ValueError(
                f"X has frames of shape {shape}, but {type(self).__name__} was "
                f"fitted on frames of shape {tuple(self.frame_shape_in_)}."
            )
        parts = _frame_parts(batch, self.n_parts) if self.n_parts > 1 else None
        frame_scores, evidence = self._frame_scores(batch.flat_frames, activity_of, parts)
        # Sequences are consecutive runs of at least one frame: sums over each run.
        starts = batch.offsets[:-1]
        if self.weighting == "certainty":
            weights = _certainty(frame_scores, evidence)
            totals = np.add.reduceat(weights, starts)
            scores = np.add.reduceat(frame_scores * weights[:, None], starts, axis=0)
            return scores / np.where(totals > 0, totals, 1.0)[:, None] + self._log_prior_ratio()
        scores = np.add.reduceat(frame_scores, starts, axis=0)
        # The mean, not the sum: neighbouring frames repeat much of each other's evidence,
        # so that a product over all frames would be far too sure of itself.
        n_evidence = np.add.reduceat(evidence.astype(np.int64), starts)
        return scores / np.maximum(n_evidence, 1)[:, None] + self._log_prior_ratio()

    # -- the online interface: evidence frame by frame, without validation -----

    def frame_scores(self, activity):
        """Every frame's log-likelihood under every class: the evidence a sequence sums.

        A sequence's class scores (:meth:`decision_function`) are the mean of
        its frames' rows over the frames that carry evidence, so a caller that
        receives frames one at a time keeps a running sum and count (as
        :class:`~sksom.objects.ActorObjectStream` does) and turns their
        quotient into probabilities with :meth:`proba_from_scores`. The
        activity is not validated: this is for a caller that checked it once.
        With ``n_parts > 1`` these are the whole action's level only: a frame
        that arrives alone has no place in a sequence, so a stream's scores
        are those of ``n_parts=1``'s distributions; and they are the
        frames' own, to be averaged with equal weights, whatever ``weighting``.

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
        return self._frame_scores(activity)

    def _frame_scores(self, frames, activity_of=None, parts=None):
        """:meth:`frame_scores` of the activity, or of a map's input (:meth:`_block_results`).

        With ``parts`` (every frame's temporal part, :func:`_frame_parts`) a
        frame's scores add those under its part's distributions.
        """
        n_classes = len(self.classes_)
        scores = np.zeros((len(frames), n_classes))
        evidence = np.zeros(len(frames), dtype=bool)
        likelihood_matrices = {}

        def score(rows, activity):
            if activity.dtype not in likelihood_matrices:  # the same for every thread
                likelihood_matrices[activity.dtype] = self._likelihood_matrix(
                    activity.dtype, parts is not None
                )
            block_scores, evidence[rows] = _block_log_likelihoods(
                activity, likelihood_matrices[activity.dtype]
            )
            scores[rows] = block_scores[:, :n_classes]
            if parts is not None:
                by_part = block_scores[:, n_classes:].reshape(len(activity), self.n_parts, -1)
                scores[rows] += by_part[np.arange(len(activity)), parts[rows]]

        for _ in self._block_results(frames, score, activity_of):
            pass
        return scores, evidence

    def _likelihood_matrix(self, dtype, with_parts=False):
        """``p(u | c)`` as columns (then every part's ``p_k(u | c)``), and a column of ones:
        a block's product with it gives the frames' likelihoods times their sums, and the sums."""
        n_units = self.unit_probabilities_.shape[1]
        levels = [self.unit_probabilities_]
        if with_parts:
            levels += list(self.part_probabilities_)
        columns = np.hstack([*(level.T for level in levels), np.ones((n_units, 1))])
        return np.ascontiguousarray(columns, dtype=dtype)

    def proba_from_scores(self, scores):
        """Class probabilities from mean frame log-likelihoods, as :meth:`predict_proba`.

        The posterior of one typical frame: the softmax of the scores plus
        the log prior of every class (``class_log_prior_``; equal without
        ``fit_prior``).

        Parameters
        ----------
        scores : ndarray of shape (n_samples, n_classes)
            Mean frame log-likelihoods (see :meth:`frame_scores`).

        Returns
        -------
        proba : ndarray of shape (n_samples, n_classes)
        """
        check_is_fitted(self)
        return self._probabilities(scores + self._log_prior_ratio())

    def _probabilities(self, scores):
        # The posterior of one typical frame (the mean log-likelihood's softmax).
        return _softmax(scores, 1.0)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.classifier_tags.multi_class = True
        tags.input_tags.positive_only = True
        return tags


def _certainty(frame_scores, evidence):
    """Every frame's weight: 1 - the entropy of its class posterior / log(n_classes).

    0 for frames without evidence; 1 for all frames with evidence when there is one class.
    """
    n_classes = frame_scores.shape[1]
    if n_classes == 1:
        return evidence.astype(np.float64)
    posterior = _softmax(frame_scores, 1.0)
    entropy = -np.sum(posterior * np.log(np.maximum(posterior, np.finfo(np.float64).tiny)), axis=1)
    return np.where(evidence, np.clip(1.0 - entropy / np.log(n_classes), 0.0, 1.0), 0.0)


def _frame_parts(batch, n_parts):
    """Every frame's temporal part of its sequence, 0 to ``n_parts - 1``: equal shares."""
    lengths = batch.lengths
    position = np.arange(batch.n_frames) - np.repeat(batch.offsets[:-1], lengths)
    return (n_parts * position) // np.repeat(lengths, lengths)


def _checked_activity(frames):
    """``frames`` as a float array, or a ValueError if any activity is negative."""
    frames = np.asarray(frames)
    if frames.dtype not in (np.float32, np.float64):
        frames = frames.astype(np.float64)
    if frames.size and frames.min() < 0:
        raise ValueError(
            "Negative values in data passed to MapLikelihoodClassifier, which needs "
            "non-negative map activity (e.g. SOMTransformer(output='activation'))."
        )
    return frames


def _faint(totals, dtype):
    """Frames whose activity is so faint that its products with ``p(u | c)`` could underflow."""
    return (totals > 0) & (totals < np.sqrt(np.finfo(dtype).tiny))


def _faint_divided(activity, totals):
    """``(activity, totals)`` with the frames of faint activity divided by their sums.

    A frame's assignments are its activity divided by its sum ``totals``;
    the division is left to the class-sized results, so that no frames ×
    units temporary is made — except for faint frames (:func:`_faint`),
    which come divided by their sums already (``totals`` 1), in a copy.
    """
    faint = _faint(totals, activity.dtype)
    if faint.any():
        activity, totals = activity.copy(), totals.copy()
        activity[faint] = activity[faint] / totals[faint, None]
        totals[faint] = 1.0
    return activity, totals


def _block_log_likelihoods(activity, likelihood_matrix):
    """Every frame's log-likelihood under every class (0 without evidence), and its evidence.

    The last column of the products is every frame's sum (see
    ``_likelihood_matrix``); faint frames are multiplied again, divided by
    their sums first.
    """
    products = activity @ likelihood_matrix
    faint = _faint(products[:, -1], activity.dtype)
    if faint.any():
        products[faint] = (activity[faint] / products[faint, -1:]) @ likelihood_matrix
    evidence = products[:, -1] > 0
    scores = np.zeros((len(activity), likelihood_matrix.shape[1] - 1))
    scores[evidence] = np.log(products[evidence, :-1]) - np.log(products[evidence, -1:])
    return scores, evidence
