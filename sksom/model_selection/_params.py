"""Search parameters as text."""

from numbers import Integral, Real

__all__ = ["format_params"]


def format_params(params, sep=", "):
    """Parameters as ``name=value`` pairs, numbers rounded to 4 significant digits.

    How :class:`OptunaSearchCV` and ``sksom tune`` print a trial's or the best
    parameters.

    Parameters
    ----------
    params : dict
        Parameter names and values (``search.best_params_``).
    sep : str, default=", "
        Text between two pairs.

    Returns
    -------
    text : str
        The pairs sorted by name.

    Examples
    --------
    >>> from sksom.model_selection import format_params
    >>> format_params({"first__n_rows": 12, "label__C": 3.14159265})
    'first__n_rows=12, label__C=3.142'
    """
    return sep.join(f"{name}={_rounded(value)}" for name, value in sorted(params.items()))


def _rounded(value):
    if isinstance(value, Real) and not isinstance(value, (bool, Integral)):
        return f"{value:.4g}"
    return repr(value)
