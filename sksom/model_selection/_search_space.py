"""Search spaces: the parameters of an estimator or pipeline worth tuning, with their ranges.

Each estimator describes its own ranges (``_search_space()``, made of
:class:`Int`, :class:`Float` and :class:`Categorical`); :func:`search_space`
collects them over a pipeline's steps, and the ``to_*`` functions give the
grids and distributions of scikit-learn's searches. Nothing here needs optuna.
"""

from sklearn.base import BaseEstimator

from ..utils._search_space import Categorical, Float, Int

__all__ = ["search_space", "to_param_distributions", "to_param_grid"]


def _sklearn_defaults():
    """Ranges for the sklearn estimators sksom pipelines and baselines use."""
    from sklearn.linear_model import LogisticRegression
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.svm import SVC, LinearSVC

    return {
        # gamma's default "scale" (1 / (n_features * X.var())) is a choice beside decades.
        SVC: {
            "C": Float(1e-2, 1e3, log=True),
            "gamma": Categorical(("scale", 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1.0)),
        },
        LinearSVC: {"C": Float(1e-4, 1e2, log=True)},
        LogisticRegression: {"C": Float(1e-4, 1e3, log=True)},
        KNeighborsClassifier: {"n_neighbors": Int(1, 15)},
    }


def _own_space(estimator):
    if hasattr(estimator, "_search_space"):
        return dict(estimator._search_space())
    for cls, space in _sklearn_defaults().items():
        if type(estimator) is cls:
            return dict(space)
    return {}


def search_space(estimator, overrides=None):
    """The parameters of an estimator (or pipeline) worth tuning, with their ranges.

    Every sksom estimator describes sensible ranges for its own parameters
    (its ``_search_space()`` method); common sklearn estimators get defaults
    here. For a pipeline or any meta-estimator the spaces of all nested
    estimators are collected under their ``set_params`` names
    (``"svc__C"``).

    Parameters
    ----------
    estimator : estimator instance
        The estimator or pipeline to tune.
    overrides : dict, default=None
        Entries that replace or extend the collected space; an entry whose
        value is ``None`` removes that parameter.

    Returns
    -------
    space : dict of str to Int, Float or Categorical

    Examples
    --------
    >>> from sklearn.pipeline import make_pipeline
    >>> from sklearn.svm import SVC
    >>> from sksom.model_selection import Categorical, search_space
    >>> pipe = make_pipeline(SVC())
    >>> sorted(search_space(pipe))
    ['svc__C', 'svc__gamma']
    >>> sorted(search_space(pipe, {"svc__gamma": None, "svc__kernel": Categorical(("rbf", "poly"))}))
    ['svc__C', 'svc__kernel']
    """
    space = _own_space(estimator)
    for name, value in estimator.get_params(deep=True).items():
        if isinstance(value, BaseEstimator):
            space.update({f"{name}__{p}": dim for p, dim in _own_space(value).items()})
    for name, dim in (overrides or {}).items():
        if dim is None:
            space.pop(name, None)
        elif isinstance(dim, (Int, Float, Categorical)):
            space[name] = dim
        elif isinstance(dim, (list, tuple)):
            space[name] = Categorical(tuple(dim))
        else:
            raise TypeError(
                f"Search-space entry {name!r} must be Int, Float, Categorical, a list of "
                f"choices or None; got {type(dim).__name__}."
            )
    valid = estimator.get_params(deep=True)
    unknown = sorted(name for name in space if name not in valid)
    if unknown:
        raise ValueError(
            f"Search space names parameters that {type(estimator).__name__} does not have: "
            f"{unknown}. Use set_params names such as 'step__param'."
        )
    return space


def to_param_grid(space, n_values=3):
    """A search space as ``param_grid`` for :class:`~sklearn.model_selection.GridSearchCV`.

    Parameters
    ----------
    space : dict
        As returned by :func:`search_space`.
    n_values : int, default=3
        Values per numeric parameter, spread over its range (log-spaced for
        log-scale ranges).

    Returns
    -------
    param_grid : dict of str to list

    Examples
    --------
    >>> from sksom.model_selection import Float, Int, to_param_grid
    >>> to_param_grid({"C": Float(0.1, 10, log=True), "k": Int(1, 5)})
    {'C': [0.1, 1.0, 10], 'k': [1, 3, 5]}
    """
    return {name: dim.grid(n_values) for name, dim in space.items()}


def to_param_distributions(space):
    """A search space as ``param_distributions`` for sklearn's ``RandomizedSearchCV``.

    Parameters
    ----------
    space : dict
        As returned by :func:`search_space`.

    Returns
    -------
    param_distributions : dict
        scipy.stats distributions for numeric ranges, lists for choices.

    Examples
    --------
    >>> from sksom.model_selection import Categorical, Float, to_param_distributions
    >>> dists = to_param_distributions({"C": Float(0.1, 10, log=True), "k": Categorical(("a", "b"))})
    >>> bool(0.1 <= dists["C"].rvs(random_state=0) <= 10), dists["k"]
    (True, ['a', 'b'])
    """
    return {name: dim.distribution() for name, dim in space.items()}
