"""Renamed parameters: the old name works for one more release, with a FutureWarning.

An estimator keeps both names in ``__init__``, the old one defaulting to
:data:`DEPRECATED` (and allowed by ``Hidden(StrOptions({"deprecated"}))`` in
its constraints), and resolves them in ``fit`` with :func:`renamed_parameter`;
a function takes the old name as a keyword defaulting to :data:`DEPRECATED`
and resolves it the same way.
"""

import warnings

__all__ = ["DEPRECATED", "REMOVED_IN", "renamed_parameter"]

DEPRECATED = "deprecated"
"""Default of a renamed estimator parameter's old name: not given."""

REMOVED_IN = "0.2"
"""The release in which the old names go."""


def _warn(owner, old, new):
    warnings.warn(
        f"{owner}: {old!r} was renamed {new!r} in sksom 0.1 and will be removed in "
        f"{REMOVED_IN}; use {new} instead.",
        FutureWarning,
        stacklevel=4,
    )


def renamed_parameter(owner, old, old_value, new, new_value):
    """The value of a renamed parameter: the old name's, with a warning, if it was given.

    Parameters
    ----------
    owner : str
        The estimator's or function's name, for the message.
    old, new : str
        The old and the new name.
    old_value : object
        Value under the old name; :data:`DEPRECATED` when not given.
    new_value : object
        Value under the new name.

    Returns
    -------
    value : object

    Examples
    --------
    >>> import warnings
    >>> from sksom.utils._deprecation import renamed_parameter
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     renamed_parameter("SOM", "rows", 5, "n_rows", 10)
    5
    >>> caught[0].category.__name__
    'FutureWarning'
    """
    if isinstance(old_value, str) and old_value == DEPRECATED:
        return new_value
    _warn(owner, old, new)
    return old_value
