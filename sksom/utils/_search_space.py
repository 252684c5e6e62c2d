"""The ranges of a search space: what an estimator's ``_search_space()`` is made of.

Every estimator layer describes the parameters worth tuning with these, so they
sit in ``utils``; collecting an estimator's space and turning it into sklearn's
grids and distributions is :mod:`sksom.model_selection`'s (``_search_space.py``
there), which exports these under its name.
"""

import math
from dataclasses import dataclass
from numbers import Real

import numpy as np
from scipy import stats

__all__ = ["Categorical", "Float", "Int"]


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
