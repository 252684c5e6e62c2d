"""Discovery of sksom's public estimators, for common tests and for users' own checks."""

import importlib
import inspect

from sklearn.base import (
    BaseEstimator,
    ClassifierMixin,
    ClusterMixin,
    RegressorMixin,
    TransformerMixin,
)

__all__ = ["all_estimators"]

_TYPE_MIXINS = {
    "classifier": ClassifierMixin,
    "regressor": RegressorMixin,
    "transformer": TransformerMixin,
    "cluster": ClusterMixin,
}


def _public_names():
    """Every public name of sksom's sub-packages, as ``(qualified name, value)`` pairs."""
    import sksom

    for subpackage in sksom._SUBPACKAGES:
        module = importlib.import_module(f"sksom.{subpackage}")
        for name in module.__all__:
            try:
                value = getattr(module, name)
            except ImportError:  # an optional dependency (e.g. optuna for OptunaSearchCV)
                continue
            yield f"sksom.{subpackage}.{name}", value


def _public_classes():
    for qualified, value in _public_names():
        if inspect.isclass(value):
            yield qualified.rsplit(".", 1)[1], value


def all_estimators(type_filter=None):
    """Every public estimator class of sksom, as ``(name, class)`` pairs sorted by name.

    The estimators are the classes that a sub-package exports in its ``__all__``
    and that derive from scikit-learn's ``BaseEstimator``; abstract bases and
    classes whose optional dependency is missing are left out.

    Parameters
    ----------
    type_filter : {"classifier", "regressor", "transformer", "cluster"} or list of them, \
default=None
        Keep only the estimators of these kinds (by their scikit-learn mixin).

    Returns
    -------
    estimators : list of (str, type)

    Examples
    --------
    >>> from sksom.utils.discovery import all_estimators
    >>> names = [name for name, _ in all_estimators()]
    >>> "SOMTransformer" in names and "MapLabelClassifier" in names
    True
    >>> "SOMTransformer" in dict(all_estimators(type_filter="classifier"))
    False
    """
    if type_filter is None:
        mixins = ()
    else:
        kinds = [type_filter] if isinstance(type_filter, str) else list(type_filter)
        unknown = sorted(set(kinds) - set(_TYPE_MIXINS))
        if unknown:
            raise ValueError(
                f"type_filter must be one of {sorted(_TYPE_MIXINS)} or a list of them; "
                f"got {unknown}."
            )
        mixins = tuple(_TYPE_MIXINS[k] for k in kinds)
    found = {}
    for name, cls in _public_classes():
        if not issubclass(cls, BaseEstimator) or inspect.isabstract(cls):
            continue
        if mixins and not issubclass(cls, mixins):
            continue
        found[name] = cls
    return sorted(found.items())
