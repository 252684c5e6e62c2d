"""Sequence classification by votes of the nearest training frames."""

from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, column_or_1d

from ..base import SequenceEstimatorMixin
from ..utils import check_targets
from ..utils._docstrings import fill_doc
from ..utils._sklearn_compat import Interval, StrOptions, _fit_context
from ._search import nearest_frames

__all__ = ["FrameVoteClassifier"]


@fill_doc
class FrameVoteClassifier(SequenceEstimatorMixin, ClassifierMixin, BaseEstimator):
    """Classify a sequence by the votes of its frames' nearest training frames.

    The non-parametric classifier of the Moving Pose framework (Zanfir,
    Leordeanu and Sminchisescu, ICCV 2013): every training frame keeps its
    sequence's label; every frame of a sequence to classify finds its
    ``n_neighbors`` nearest training frames, and each of them votes for its
    class with its *discriminative weight*. The votes of all frames of the
    sequence are summed; the class with most votes wins.

    The weight of a training frame says how typical it is of its own class
    rather than of poses every action shares (standing still, say): with
    ``weighting="discriminative"`` it is the fraction of its ``n_neighbors``
    nearest training frames *from other sequences* that carry its label,
    estimated on the training data alone. ``weighting="uniform"`` gives every
    frame weight 1 (a plain frame-wise kNN vote).

    The search is exact: time grows with the product of the numbers of
    query and training frames (on MSR-Action3D's 557 sequences, about 11,000
    training frames, fitting takes seconds and a test sequence about 20 ms).
    For much larger training sets, keep every few frames of each sequence.

    Parameters
    ----------
    n_neighbors : int, default=10
        Nearest training frames that every frame consults, for the vote and
        for the weights.
    weighting : {"discriminative", "uniform"}, default="discriminative"
        Weight of a training frame's vote, see above.
    time_weight : float, default=0.0
        The paper's temporal location of a frame: every frame is extended by
        ``time_weight`` times its relative position in its sequence (0 at
        the first frame, 1 at the last) before the neighbour search, so that
        frames match frames at a similar point of the action. 0 ignores time.

    %(frame_attributes)s
    classes_ : ndarray of shape (n_classes,)
        Class labels.
    frames_ : ndarray of shape (n_training_frames, n_features + 1)
        Training frames, flattened, each followed by its weighted time.
    frame_classes_ : ndarray of int, shape (n_training_frames,)
        Index into ``classes_`` of every training frame's label.
    frame_weights_ : ndarray of shape (n_training_frames,)
        Vote weight of every training frame.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.neighbors import FrameVoteClassifier
    >>> rng = np.random.default_rng(0)
    >>> up = [np.linspace(0, 1, 8)[:, None] + rng.normal(0, 0.05, (8, 1)) for _ in range(3)]
    >>> down = [s[::-1] + 2.0 for s in up]
    >>> clf = FrameVoteClassifier(n_neighbors=3).fit(up + down, ["up"] * 3 + ["down"] * 3)
    >>> clf.predict([np.linspace(0, 1, 5)[:, None], np.linspace(3, 2, 6)[:, None]]).tolist()
    ['up', 'down']
    """

    _parameter_constraints = {
        "n_neighbors": [Interval(Integral, 1, None, closed="left")],
        "weighting": [StrOptions({"discriminative", "uniform"})],
        "time_weight": [Interval(Real, 0, None, closed="left")],
    }

    def __init__(self, n_neighbors=10, *, weighting="discriminative", time_weight=0.0):
        self.n_neighbors = n_neighbors
        self.weighting = weighting
        self.time_weight = time_weight

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y):
        """Store the training frames and learn their vote weights.

        Parameters
        ----------
        %(X_fit)s
        y : array-like of shape (n_sequences,)
            Label of every sequence.

        Returns
        -------
        self : object
            Fitted classifier.
        """
        batch = self._validate_sequences(X, reset=True)
        check_targets(y, batch.n_sequences)
        y = column_or_1d(y, warn=True)
        check_classification_targets(y)
        self.classes_, sequence_classes = np.unique(y, return_inverse=True)
        self.frames_ = self._searched_frames(batch)
        self.frame_classes_ = sequence_classes[batch.sequence_index]
        self.frame_weights_ = self._frame_weights(batch.sequence_index)
        return self

    def _searched_frames(self, batch):
        """Flat frames, each followed by its weighted relative time in its sequence."""
        starts = np.repeat(batch.offsets[:-1], batch.lengths)
        spans = np.repeat(np.maximum(batch.lengths - 1, 1), batch.lengths)
        time = (np.arange(batch.n_frames) - starts) / spans
        return np.column_stack([batch.flat_frames.astype(np.float64), self.time_weight * time])

    def _frame_weights(self, sequence_index):
        n_others = len(sequence_index) - np.bincount(sequence_index).max()
        if self.weighting == "uniform" or n_others == 0:
            return np.ones(len(self.frames_))
        neighbours = nearest_frames(
            self.frames_, self.frames_, min(self.n_neighbors, n_others),
            query_groups=sequence_index, reference_groups=sequence_index,
        )  # fmt: skip
        return np.mean(self.frame_classes_[neighbours] == self.frame_classes_[:, None], axis=1)

    def _votes(self, X):
        check_is_fitted(self)
        batch = self._validate_sequences(X, reset=False)
        frames = self._searched_frames(batch)
        neighbours = nearest_frames(frames, self.frames_, min(self.n_neighbors, len(self.frames_)))
        votes = np.zeros((batch.n_sequences, len(self.classes_)))
        rows = np.broadcast_to(batch.sequence_index[:, None], neighbours.shape)
        np.add.at(votes, (rows, self.frame_classes_[neighbours]), self.frame_weights_[neighbours])
        return votes

    def predict_proba(self, X):
        """Share of the weighted votes of every class.

        %(X_parameters)s

        Returns
        -------
        proba : ndarray of shape (n_sequences, n_classes)
            A sequence whose frames found only zero-weight neighbours gets
            equal shares.
        """
        votes = self._votes(X)
        totals = votes.sum(axis=1, keepdims=True)
        uniform = np.full_like(votes, 1.0 / votes.shape[1])
        return np.divide(votes, totals, out=uniform, where=totals > 0)

    def predict(self, X):
        """The class with most weighted votes of every sequence.

        %(X_parameters)s

        Returns
        -------
        y_pred : ndarray of shape (n_sequences,)
        """
        votes = self._votes(X)
        return self.classes_[np.argmax(votes, axis=1)]
