"""Side-by-side evaluation of several models under one protocol and the same splits."""

import sys
import time
from dataclasses import dataclass, field

import numpy as np
from sklearn.base import clone
from sklearn.metrics import confusion_matrix, f1_score

from ..utils._sklearn_compat import _safe_indexing

__all__ = ["ModelResult", "compare_models", "format_results"]


@dataclass
class ModelResult:
    """What :func:`compare_models` measured for one model over all splits.

    Attributes
    ----------
    name : str
        The model's name.
    accuracy, macro_f1 : ndarray of shape (n_splits,)
        Test accuracy and macro-averaged F1 of every split.
    fit_time : ndarray of shape (n_splits,)
        Seconds to fit, per split.
    predict_time : ndarray of shape (n_splits,)
        Seconds to predict one test sequence, per split (the split's total
        divided by its number of test sequences).
    labels : ndarray
        Class labels, in the order of the rows of ``confusion``.
    confusion : ndarray of shape (n_classes, n_classes)
        Confusion matrix summed over the splits (rows: true class).
    estimators : list of estimator
        The model fitted on every split, when ``return_estimators=True``.
    """

    name: str
    accuracy: np.ndarray = field(default_factory=lambda: np.empty(0))
    macro_f1: np.ndarray = field(default_factory=lambda: np.empty(0))
    fit_time: np.ndarray = field(default_factory=lambda: np.empty(0))
    predict_time: np.ndarray = field(default_factory=lambda: np.empty(0))
    labels: np.ndarray = field(default_factory=lambda: np.empty(0))
    confusion: np.ndarray = field(default_factory=lambda: np.empty((0, 0)))
    estimators: list = field(default_factory=list)

    @property
    def per_class_accuracy(self):
        """Recall of every class over all splits, in the order of ``labels``."""
        totals = self.confusion.sum(axis=1)
        return np.divide(
            np.diag(self.confusion), totals, out=np.zeros(len(totals)), where=totals > 0
        )


def compare_models(
    models, X, y, *, groups=None, cv, verbose=False, stream=None, return_estimators=False
):
    """Fit and score several models on exactly the same splits.

    Parameters
    ----------
    models : dict of str to estimator
        The models to compare, by name. Each is cloned for every split.
    X : collection of sequences
        Samples, in any form the models accept.
    y : array-like of shape (n_samples,)
        Class labels.
    groups : array-like of shape (n_samples,), default=None
        Subject of every sample, for group-aware splitters.
    cv : cross-validation splitter
        E.g. :class:`~sksom.model_selection.CrossSubjectSplit` or
        :class:`~sksom.model_selection.ThesisSplit`.
    verbose : bool, default=False
        Print a line for every fit (split, model, accuracy, time).
    stream : file-like, default=None
        Where progress goes; standard error by default.
    return_estimators : bool, default=False
        Keep the fitted model of every split in ``ModelResult.estimators``.

    Returns
    -------
    results : list of ModelResult
        One per model, in the order of ``models``.

    See Also
    --------
    format_results : The results as a table of means and spreads.
    plot_per_class_accuracy : The results' accuracy per class, as bars.

    Examples
    --------
    >>> from sklearn.dummy import DummyClassifier
    >>> from sklearn.neighbors import KNeighborsClassifier
    >>> from sklearn.pipeline import make_pipeline
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.evaluation import compare_models
    >>> from sksom.features import TemporalResampler
    >>> from sksom.model_selection import CrossSubjectSplit
    >>> data = make_skeleton_actions(n_subjects=4, n_repetitions=1, random_state=0)
    >>> models = {"chance": make_pipeline(TemporalResampler(), DummyClassifier()),
    ...           "1-NN": make_pipeline(TemporalResampler(), KNeighborsClassifier(1))}
    >>> results = compare_models(models, data.sequences, data.target, groups=data.subject,
    ...                          cv=CrossSubjectSplit(train_subjects=(1, 3)))
    >>> [r.name for r in results], bool(results[1].accuracy.mean() > results[0].accuracy.mean())
    (['chance', '1-NN'], True)
    """
    y = np.asarray(y)
    labels = np.unique(y)
    splits = list(cv.split(X, y, groups))
    stream = sys.stderr if stream is None else stream
    results = {name: _empty_result(name, labels, len(splits)) for name in models}
    width = max(map(len, models), default=0)  # the progress lines' columns stay aligned
    for k, (train, test) in enumerate(splits):
        X_train, X_test = _safe_indexing(X, train), _safe_indexing(X, test)
        for name, model in models.items():
            result = results[name]
            fitted = clone(model)
            _score_split(result, k, fitted, X_train, y[train], X_test, y[test])
            if return_estimators:
                result.estimators.append(fitted)
            if verbose:
                print(
                    f"split {k + 1}/{len(splits)}  {name:<{width}s}  accuracy "
                    f"{result.accuracy[k]:.3f}  fit {result.fit_time[k]:.1f} s",
                    file=stream,
                    flush=True,
                )
    return list(results.values())


def _empty_result(name, labels, n_splits):
    return ModelResult(
        name=name,
        accuracy=np.zeros(n_splits),
        macro_f1=np.zeros(n_splits),
        fit_time=np.zeros(n_splits),
        predict_time=np.zeros(n_splits),
        labels=labels,
        confusion=np.zeros((len(labels), len(labels)), dtype=np.int64),
    )


def _score_split(result, k, model, X_train, y_train, X_test, y_test):
    start = time.perf_counter()
    model.fit(X_train, y_train)
    result.fit_time[k] = time.perf_counter() - start
    start = time.perf_counter()
    predicted = model.predict(X_test)
    result.predict_time[k] = (time.perf_counter() - start) / len(y_test)
    result.accuracy[k] = np.mean(predicted == y_test)
    result.macro_f1[k] = f1_score(y_test, predicted, average="macro", labels=result.labels)
    result.confusion += confusion_matrix(y_test, predicted, labels=result.labels)


def _mean_std(values, scale=1.0, digits=3):
    values = np.asarray(values) * scale
    if len(values) == 1:
        return f"{values[0]:.{digits}f}"
    return f"{values.mean():.{digits}f} ± {values.std():.{digits}f}"


def format_results(results, *, reference=None):
    """The results as a plain-text table, one row per model.

    Parameters
    ----------
    results : list of ModelResult
        As returned by :func:`compare_models`.
    reference : dict of str to str, default=None
        A published or reference number per model name, printed beside the
        measured accuracy.

    Returns
    -------
    table : str
    """
    header = ["model", "accuracy", "macro-F1", "fit time (s)", "predict (ms/seq)"]
    if reference is not None:
        header.insert(2, "reference")
    rows = []
    for r in results:
        row = [
            r.name,
            _mean_std(r.accuracy),
            _mean_std(r.macro_f1),
            _mean_std(r.fit_time, digits=2),
            _mean_std(r.predict_time, scale=1e3, digits=3),
        ]
        if reference is not None:
            row.insert(2, reference.get(r.name, ""))
        rows.append(row)
    widths = [max(len(str(x)) for x in column) for column in zip(header, *rows, strict=True)]
    lines = [
        " | ".join(str(x).ljust(w) for x, w in zip(line, widths, strict=True))
        for line in [header, *rows]
    ]
    lines.insert(1, "-+-".join("-" * w for w in widths))
    return "\n".join(lines)
