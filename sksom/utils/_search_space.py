"""Search spaces: the ranges of parameters worth tuning, described by the estimators themselves."""

import math
from dataclasses import dataclass
from numbers import Real

import numpy as np
from scipy import stats
from sklearn.base import BaseEstimator

__all__ = [
    "Categorical",
    "Float",
    "Int",
    "search_space",
    "to_param_distributions",
    "to_param_grid",
]


@dataclass(frozen=True)
class Int:
    """An integer parameter in ``[low, high]``, optionally on a log scale.

    Examples
    --------
    >>> from sksom.model_selection import Int
    >>> Int(2, 32, log=True)
    Int(low=2, high=32, log=True, step=1)
    """

    low: int
    high: int
    log: bool = False
    step: int = 1

    def __post_init__(self):
        _check_range(self.low, self.high, self.log)

    def __contains__(self, value):
        return (
            _is_number(value)
            and float(value).is_integer()
            and self.low <= value <= self.high
            and (value - self.low) % self.step == 0
        )

    def suggest(self, trial, name):
        return trial.suggest_int(name, self.low, self.high, log=self.log, step=self.step)

    def value_of(self, trial_params, name):
        """The value a finished trial's ``params`` hold for this parameter."""
        return trial_params[name]

    def grid(self, n):
        """Up to ``n`` values spread over the range (for grid search)."""
        values = _spread(self.low, self.high, n, self.log)
        return sorted({int(round(v)) for v in values})

    def distribution(self):
        """A scipy.stats distribution over the range (for random search)."""
        return _LogInt(self) if self.log else stats.randint(self.low, self.high + 1)


@dataclass(frozen=True)
class Float:
    """A float parameter in ``[low, high]``, optionally on a log scale.

    Examples
    --------
    >>> from sksom.model_selection import Float
    >>> Float(1e-3, 1e2, log=True).grid(3)
    [0.001, 0.316..., 100.0]
    """

    low: float
    high: float
    log: bool = False

    def __post_init__(self):
        _check_range(self.low, self.high, self.log)

    def __contains__(self, value):
        return _is_number(value) and self.low <= value <= self.high

    def suggest(self, trial, name):
        return trial.suggest_float(name, self.low, self.high, log=self.log)

    def value_of(self, trial_params, name):
        """The value a finished trial's ``params`` hold for this parameter."""
        return trial_params[name]

    def grid(self, n):
        """``n`` values spread over the range (for grid search)."""
        return _spread(self.low, self.high, n, self.log)

    def distribution(self):
        """A scipy.stats distribution over the range (for random search)."""
        if self.log:
            return stats.loguniform(self.low, self.high)
        return stats.uniform(self.low, self.high - self.low)


@dataclass(frozen=True)
class Categorical:
    """A parameter that takes one of a few values.

    Examples
    --------
    >>> from sksom.model_selection import Categorical
    >>> Categorical(("rbf", "linear")).grid(5)
    ['rbf', 'linear']
    """

    choices: tuple

    def __post_init__(self):
        if len(self.choices) == 0:
            raise ValueError("Categorical needs at least one choice.")
        object.__setattr__(self, "choices", tuple(self.choices))

    def __contains__(self, value):
        return self.index(value) is not None

    def index(self, value):
        """The position of ``value`` among the choices (same type, equal), or None."""
        return next((i for i, c in enumerate(self.choices) if _same_choice(c, value)), None)

    @property
    def _storable(self):
        # Optuna stores only None, bool, int, float and str choices; others go by index.
        return all(c is None or isinstance(c, (bool, int, float, str)) for c in self.choices)

    def suggest(self, trial, name):
        if self._storable:
            return trial.suggest_categorical(name, self.choices)
        index = trial.suggest_categorical(f"{name}__index", list(range(len(self.choices))))
        return self.choices[index]

    def value_of(self, trial_params, name):
        """The value a finished trial's ``params`` hold for this parameter."""
        if self._storable:
            return trial_params[name]
        return self.choices[trial_params[f"{name}__index"]]

    def grid(self, n):
        return list(self.choices)

    def distribution(self):
        return list(self.choices)


class _LogInt:
    """Integers drawn log-uniformly, with the ``rvs`` that RandomizedSearchCV calls."""

    def __init__(self, dim):
        self._float = stats.loguniform(dim.low, dim.high + 1)
        self._dim = dim

    def rvs(self, size=None, random_state=None):
        values = np.floor(self._float.rvs(size=size, random_state=random_state)).astype(int)
        return np.clip(values, self._dim.low, self._dim.high)


def _is_number(value):
    return isinstance(value, Real) and not isinstance(value, bool)


def _same_choice(choice, value):
    try:
        return type(choice) is type(value) and bool(choice == value)
    except (TypeError, ValueError):  # e.g. arrays, whose == is elementwise
        return False


def _check_range(low, high, log):
    if not low <= high:
        raise ValueError(f"A range needs low <= high, got [{low}, {high}].")
    if log and low <= 0:
        raise ValueError(f"A log-scale range needs low > 0, got {low}.")


def _spread(low, high, n, log):
    if n == 1 or low == high:
        return [low]
    if log:
        step = (math.log(high) - math.log(low)) / (n - 1)
        return [low] + [math.exp(math.log(low) + k * step) for k in range(1, n - 1)] + [high]
    return [low + k * (high - low) / (n - 1) for k in range(n)]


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
    >>> from sklearn.preprocessing import StandardScaler
    >>> from sklearn.svm import SVC
    >>> from sksom.model_selection import Categorical, search_space
    >>> pipe = make_pipeline(StandardScaler(), SVC())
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
