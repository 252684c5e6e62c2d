"""Cross-validation splitters of the action-recognition evaluation protocols."""

from numbers import Integral, Real

import numpy as np
from sklearn.model_selection import BaseCrossValidator
from sklearn.utils import check_random_state
from sklearn.utils.validation import column_or_1d

from ..utils._sklearn_compat import GroupsConsumerMixin, Interval, validate_parameter_constraints

__all__ = ["CrossSubjectSplit", "ThesisSplit"]


class _ValidatedSplitter(BaseCrossValidator):
    """Validates ``_parameter_constraints`` when splitting, not in ``__init__``."""

    _parameter_constraints = {}

    def _validate_params(self):
        validate_parameter_constraints(
            self._parameter_constraints,
            {name: getattr(self, name) for name in self._parameter_constraints},
            caller_name=type(self).__name__,
        )

    def split(self, X, y=None, groups=None):
        """Generate the indices of the train and test set of every split.

        Parameters
        ----------
        X : array-like of shape (n_samples, ...)
            The samples: a list of sequences, a padded array or a table.
        y : array-like of shape (n_samples,), default=None
            Class labels.
        groups : array-like of shape (n_samples,), default=None
            Group labels (subject ids) of the samples.

        Yields
        ------
        train : ndarray
            Indices of the training samples of the split.
        test : ndarray
            Indices of the test samples of the split.
        """
        self._validate_params()
        yield from super().split(X, y, groups)

    def get_n_splits(self, X=None, y=None, groups=None):
        """Number of splits.

        Parameters
        ----------
        X, y, groups : object
            Ignored; present for API consistency.

        Returns
        -------
        n_splits : int
            The number of splits :meth:`split` generates.
        """
        return self.n_splits


class CrossSubjectSplit(GroupsConsumerMixin, _ValidatedSplitter):
    """The fixed cross-subject protocol: train on some subjects, test on the others.

    One split. The training set holds the samples whose group (subject id) is
    in ``train_subjects``, the test set all the others, so no subject is ever
    seen both in training and at test. This is the standard protocol of
    MSR-Action3D (train on subjects 1, 3, 5, 7, 9; test on 2, 4, 6, 8, 10):
    a model is judged on people it has never seen, as it would be in use.

    Pass the subject of every sample as ``groups`` (for example
    ``groups=data.subject`` to :func:`~sklearn.model_selection.cross_val_score`).

    Parameters
    ----------
    train_subjects : array-like, default=(1, 3, 5, 7, 9)
        Group labels of the training subjects.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.model_selection import CrossSubjectSplit
    >>> subject = np.array([1, 2, 3, 4, 1, 2])
    >>> cv = CrossSubjectSplit()
    >>> [(train.tolist(), test.tolist()) for train, test in cv.split(subject, groups=subject)]
    [([0, 2, 4], [1, 3, 5])]
    >>> cv.get_n_splits()
    1
    """

    _parameter_constraints = {"train_subjects": ["array-like"]}
    n_splits = 1

    def __init__(self, train_subjects=(1, 3, 5, 7, 9)):
        self.train_subjects = train_subjects

    def _iter_test_masks(self, X, y=None, groups=None):
        if groups is None:
            raise ValueError(
                "CrossSubjectSplit needs the subject of every sample: pass groups= "
                "(e.g. groups=data.subject)."
            )
        groups = column_or_1d(groups)
        train = np.isin(groups, np.asarray(self.train_subjects))
        if not train.any() or train.all():
            side = "training" if not train.any() else "test"
            raise ValueError(
                f"CrossSubjectSplit: the {side} set is empty; train_subjects="
                f"{list(self.train_subjects)} and the groups hold subjects "
                f"{np.unique(groups).tolist()}."
            )
        yield ~train


class ThesisSplit(_ValidatedSplitter):
    """The thesis protocol: a random stratified test set of each class, repeated.

    Every split holds out ``round(test_size * n_c)`` samples of each class
    ``c`` (``n_c`` samples; halves round up), at least one and at most
    ``n_c - 1``, chosen at random; the other samples are the training set.
    This is the protocol of Gharaee (2018), "Action in Mind": 25% of every
    action held out for test. Unlike :class:`CrossSubjectSplit`, the same
    subjects appear in training and test, which makes scores higher than
    cross-subject scores.

    Parameters
    ----------
    n_splits : int, default=10
        Number of random splits.
    test_size : float, default=0.25
        Fraction of every class held out for test, in (0, 1).
    random_state : int, RandomState instance or None, default=None
        Seeds the random choice; an int gives the same splits at every call
        of :meth:`split`.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.model_selection import ThesisSplit
    >>> y = np.array([0] * 8 + [1] * 4)
    >>> cv = ThesisSplit(n_splits=3, random_state=0)
    >>> [np.bincount(y[test]).tolist() for _, test in cv.split(y, y)]
    [[2, 1], [2, 1], [2, 1]]
    """

    _parameter_constraints = {
        "n_splits": [Interval(Integral, 1, None, closed="left")],
        "test_size": [Interval(Real, 0, 1, closed="neither")],
        "random_state": ["random_state"],
    }

    def __init__(self, n_splits=10, test_size=0.25, random_state=None):
        self.n_splits = n_splits
        self.test_size = test_size
        self.random_state = random_state

    def _iter_test_indices(self, X, y=None, groups=None):
        if y is None:
            raise ValueError("ThesisSplit stratifies by class: pass the labels y.")
        classes, y_index, counts = np.unique(
            column_or_1d(y), return_inverse=True, return_counts=True
        )
        if counts.min() < 2:
            raise ValueError(
                f"ThesisSplit needs at least 2 samples per class (one for training, "
                f"one for test); class {classes[np.argmin(counts)].item()!r} has "
                f"{counts.min()}."
            )
        n_test = np.clip(np.floor(self.test_size * counts + 0.5).astype(int), 1, counts - 1)
        class_start = np.concatenate([[0], np.cumsum(counts)[:-1]])
        rng = check_random_state(self.random_state)
        for _ in range(self.n_splits):
            # Sorted by class, then by a random key: a random order within each class.
            order = np.lexsort((rng.random_sample(len(y_index)), y_index))
            rank_in_class = np.arange(len(order)) - class_start[y_index[order]]
            yield np.sort(order[rank_in_class < n_test[y_index[order]]])
