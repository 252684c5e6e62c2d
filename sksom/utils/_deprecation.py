"""Renamed parameters: the old name works for one more release, with a FutureWarning.

An estimator keeps both names in ``__init__``, the old one defaulting to
:data:`DEPRECATED` (and allowed by ``Hidden(StrOptions({"deprecated"}))`` in
its constraints), and resolves them in ``fit`` with :func:`renamed_parameter`;
a function takes the old name as a keyword defaulting to :data:`DEPRECATED`
and resolves it the same way.
"""

import sys
import warnings
from pathlib import Path

__all__ = ["DEPRECATED", "REMOVED_IN", "renamed_parameter"]

DEPRECATED = "deprecated"
"""Default of a renamed estimator parameter's old name: not given."""

REMOVED_IN = "0.2"
"""The release in which the old names go."""


_PACKAGE = Path(__file__).resolve().parents[1]


def _is_library_frame(frame):
    """Whether a frame runs sksom's own code, or the fit wrapper sklearn puts around it."""
    filename = frame.f_code.co_filename
    # "<stdin>", "<doctest ...>": the user's code, whatever the working directory.
    path = None if filename.startswith("<") else Path(filename).resolve()
    in_sksom = (
        path is not None
        and path.is_relative_to(_PACKAGE)
        and "tests" not in path.relative_to(_PACKAGE).parts
    )
    fit_wrapper = frame.f_code.co_name == "wrapper" and frame.f_globals.get("__name__") == (
        "sklearn.base"
    )
    return in_sksom or fit_wrapper


def _user_stack_level():
    """``stacklevel`` that points a warning raised by :func:`_warn` at the user's call.

    An old name reaches :func:`_warn` through different depths of sksom (a function's
    helper, an estimator's ``fit`` under sklearn's ``_fit_context``), so no fixed level
    names the line of the user's code that passed it.
    """
    frame, level = sys._getframe(1), 1  # _warn's frame, the level warnings.warn calls 1
    while frame.f_back is not None and _is_library_frame(frame):
        frame, level = frame.f_back, level + 1
    return level


def _warn(owner, old, new):
    warnings.warn(
        f"{owner}: {old!r} was renamed {new!r} in sksom 0.1 and will be removed in "
        f"{REMOVED_IN}; use {new} instead.",
        FutureWarning,
        stacklevel=_user_stack_level(),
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
