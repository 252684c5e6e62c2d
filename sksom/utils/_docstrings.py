"""Docstring entries that many estimators share, written once.

A docstring line that holds nothing but ``%(name)s`` is replaced, when the module
is imported, by the entry ``name`` of :data:`SHARED_DOCS`, indented as the marker
is: an entry, or a whole section (its heading included) where a method or step
needs nothing else in it. So the description of the sequence contract's ``X``, or of the attributes
every sequence step learns in ``fit``, is worded in one place, and a change of
that contract is one edit. Sphinx, ``help()`` and the doctests see the filled
text; an unknown name fails at import.
"""

import re
from textwrap import indent

_X_FIT = "X : list of array-like of shape (T_i, ...), or ndarray\n    Training sequences (any form of the sequence contract)."
_X = "X : list of array-like of shape (T_i, ...), or ndarray\n    Sequences (any form of the sequence contract)."
_Y_IGNORED = "y : None\n    Ignored."
_FRAME = (
    "n_features_in_ : int\n"
    "    Number of values of one input frame (all its coordinates).\n"
    "frame_shape_in_ : tuple of int\n"
    "    Shape of one input frame."
)
_LAYOUT_IN = "    Layout of the frames seen in ``fit``: the one they carried, else\n    ``layout``."

SHARED_DOCS = {
    # Entries, for sections that hold others too.
    "X_fit": _X_FIT,
    "X": _X,
    "y_ignored": _Y_IGNORED,
    # Whole sections, for the methods and steps that need nothing else in them.
    "fit_parameters": f"Parameters\n----------\n{_X_FIT}\n{_Y_IGNORED}",
    "X_parameters": f"Parameters\n----------\n{_X}",
    "frame_attributes": f"Attributes\n----------\n{_FRAME}",
    "frame_layout_attributes": (
        f"Attributes\n----------\n{_FRAME}\nlayout_in_ : SkeletonLayout or None\n{_LAYOUT_IN}"
    ),
    "skeleton_attributes": (
        "Attributes\n----------\n"
        "n_features_in_ : int\n"
        "    Number of values of one input frame (``n_joints * n_coords``).\n"
        "frame_shape_in_ : tuple of int\n"
        "    ``(n_joints, n_coords)``.\n"
        f"layout_in_ : SkeletonLayout\n{_LAYOUT_IN}"
    ),
    "skeleton_layout": (
        'layout : str, SkeletonLayout or None, default="msr_action3d"\n'
        "    Skeleton layout of frames that carry none (the user's own arrays);\n"
        "    frames from another skeleton step carry theirs\n"
        "    (:class:`~sksom.utils.SkeletonSequences`), which comes first.\n"
        "    ``None``: only such frames."
    ),
    "packed_frames": (
        "frames : ndarray of shape (n_frames, ...)\n"
        "    Packed frames.\n"
        "offsets : ndarray of shape (n_sequences + 1,)\n"
        "    Sequence boundaries."
    ),
}

_MARKER = re.compile(r"^(?P<indent>[ \t]*)%\((?P<name>\w+)\)s[ \t]*$", re.MULTILINE)


def _filled(docstring):
    return _MARKER.sub(lambda match: indent(SHARED_DOCS[match["name"]], match["indent"]), docstring)


def fill_doc(obj):
    """Fill the shared entries in ``obj``'s docstring and, for a class, its methods'.

    Parameters
    ----------
    obj : class or function
        Its docstring's lines ``%(name)s`` become ``SHARED_DOCS[name]``.

    Returns
    -------
    obj : class or function
        The same object, so that this serves as a decorator.

    Examples
    --------
    >>> from sksom.utils._docstrings import fill_doc
    >>> @fill_doc
    ... def fit(X, y=None):
    ...     '''Fit.
    ...
    ...     Parameters
    ...     ----------
    ...     %(y_ignored)s
    ...     '''
    >>> print(fit.__doc__.splitlines()[4].strip())
    y : None
    """
    targets = [obj]
    if isinstance(obj, type):
        targets += [member for member in vars(obj).values() if callable(member)]
    for target in targets:
        doc = getattr(target, "__doc__", None)  # None under python -OO
        if doc and "%(" in doc:
            target.__doc__ = _filled(doc)
    return obj
