"""Safe model files: :func:`save` and :func:`load` on top of skops.

A pickle runs arbitrary code when it is loaded, so sksom never reads one
silently. :func:`save` writes a `skops <https://skops.readthedocs.io>`_ file
(a zip archive that describes the objects instead of pickling them) plus a
small ``sksom.json`` member with the sksom version, the file format and the
skeleton layout the model was fitted for. :func:`load` trusts only sksom's
own classes besides what skops trusts by default (numpy, scipy and
scikit-learn types); any other type in the file must be named by the caller.
"""

import importlib
import json
import os
import re
import secrets
import zipfile
from pathlib import Path

import skops.io as sio

from .skeleton import SkeletonLayout

__all__ = ["load", "model_info", "save"]

FILE_FORMAT = 1
_INFO_MEMBER = "sksom.json"
_PICKLE_PROTOCOL_MARK = 0x80  # first byte of every pickle of protocol 2 or later
_SKSOM_CLASS_PATH = re.compile(r"sksom(\.[A-Za-z_]\w*)+")


def _sksom_version():
    from . import __version__  # sksom/__init__ imports this module: read it at call time

    return __version__


def _release_series(version):
    """``"0.1"`` for ``"0.1.0.dev0"``: files load within one major.minor series."""
    match = re.match(r"(\d+)\.(\d+)", version)
    return match.group(0) if match else version


def _layout_names(model):
    if not hasattr(model, "get_params"):
        return []
    names = []
    for key, value in model.get_params(deep=True).items():
        if key == "layout" or key.endswith("__layout"):
            name = value.name if isinstance(value, SkeletonLayout) else value
            if isinstance(name, str) and name not in names:
                names.append(name)
    return names


def save(model, path):
    """Save a model to a safe skops file that :func:`load` reads back.

    Parameters
    ----------
    model : object
        A fitted estimator or pipeline (or any object skops can describe).
    path : str or path-like
        The file to write (``.skops`` by convention). It is written to a
        temporary file first and replaced in one step, so an interrupted save
        never leaves a half-written model.

    Returns
    -------
    path : pathlib.Path
        The file written.

    Examples
    --------
    >>> import numpy as np, sksom, tempfile, os
    >>> model = sksom.SOMTransformer(3, 3, n_epochs=2, random_state=0).fit(np.eye(4))
    >>> path = sksom.save(model, os.path.join(tempfile.mkdtemp(), "som.skops"))
    >>> np.array_equal(sksom.load(path).transform(np.eye(4)), model.transform(np.eye(4)))
    True
    """
    path = Path(path)
    if not path.parent.is_dir():
        raise FileNotFoundError(
            f"Cannot save the model to {path}: folder {path.parent} does not exist."
        )
    info = {
        "sksom_version": _sksom_version(),
        "format": FILE_FORMAT,
        "model": type(model).__name__,
        "layouts": _layout_names(model),
    }
    temporary = _new_temporary(path)
    try:
        sio.dump(model, temporary)
        with zipfile.ZipFile(temporary, "a") as archive:
            archive.writestr(_INFO_MEMBER, json.dumps(info, indent=2))
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise
    return path


def _new_temporary(path):
    """A new empty file beside ``path``, to be renamed to it once written whole.

    Created with mode 0o666 less the umask, as any file the user writes (not
    ``mkstemp``'s 0o600: a lab shares its model files).
    """
    temporary = path.parent / f".{path.name}.{secrets.token_hex(8)}.tmp"  # O_EXCL: never shared
    os.close(os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    return temporary


def model_info(path):
    """What an sksom model file says about itself, without loading the model.

    Parameters
    ----------
    path : str or path-like
        A file written by :func:`save`.

    Returns
    -------
    info : dict
        ``sksom_version`` (the version that wrote it), ``format``, ``model``
        (the class name) and ``layouts`` (the skeleton layouts it was fitted
        for).

    Raises
    ------
    FileNotFoundError
        The file does not exist.
    ValueError
        The file is a pickle, or not a model file written by :func:`save`.
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(f"{path} is a folder, not a model file.")
    if not path.is_file():
        raise FileNotFoundError(f"Model file {path} does not exist.")
    with open(path, "rb") as stream:
        first = stream.read(1)
    if first and first[0] == _PICKLE_PROTOCOL_MARK:
        raise ValueError(
            f"{path} is a pickle (or joblib) file, not an sksom model file. Loading a pickle "
            "can run arbitrary code, so sksom.load refuses it; if you trust the file, load it "
            "with joblib.load yourself, or re-save the model with sksom.save."
        )
    if not zipfile.is_zipfile(path):
        raise ValueError(f"{path} is not an sksom model file (sksom.save writes a skops archive).")
    with zipfile.ZipFile(path) as archive:
        if _INFO_MEMBER not in archive.namelist():
            raise ValueError(
                f"{path} has no {_INFO_MEMBER}: it was not written by sksom.save. A plain skops "
                "file can be read with skops.io.load after checking its types."
            )
        try:
            info = json.loads(archive.read(_INFO_MEMBER))
        except ValueError as exc:
            raise ValueError(f"{path}: {_INFO_MEMBER} is damaged ({exc}).") from exc
    if not isinstance(info, dict) or "sksom_version" not in info:
        raise ValueError(f"{path}: {_INFO_MEMBER} does not name the sksom version that wrote it.")
    return info


def _check_compatible(path, info):
    saved = str(info["sksom_version"])
    current = _sksom_version()
    if info.get("format") != FILE_FORMAT or _release_series(saved) != _release_series(current):
        raise ValueError(
            f"{path} was saved by sksom {saved} (file format {info.get('format')}); this is "
            f"sksom {current} (format {FILE_FORMAT}). Model files load only in the sksom "
            f"release series that wrote them ({_release_series(saved)}.x): install that "
            "version to load it, or train the model again."
        )


def _is_sksom_class(type_path):
    """Whether ``type_path`` names a class defined in sksom itself (not a re-exported name)."""
    if not _SKSOM_CLASS_PATH.fullmatch(type_path) or ".tests" in type_path:
        return False
    module_name, _, name = type_path.rpartition(".")
    try:
        obj = getattr(importlib.import_module(module_name), name)
    except (ImportError, AttributeError):
        return False
    return isinstance(obj, type) and obj.__module__ == module_name and obj.__qualname__ == name


def _type_path(t):
    return t if isinstance(t, str) else f"{t.__module__}.{t.__qualname__}"


def load(path, *, trusted=None):
    """Load a model saved by :func:`save`, trusting only sksom's own types.

    Parameters
    ----------
    path : str or path-like
        A file written by :func:`save`.
    trusted : list of str or type, default=None
        Further types the file may hold (``"module.Class"`` names, or the
        classes themselves), beyond sksom's own classes and what skops trusts
        by default. Inspect a file's other types with
        ``skops.io.get_untrusted_types(file=path)`` before trusting them.

    Returns
    -------
    model : object
        The saved model.

    Raises
    ------
    FileNotFoundError
        The file does not exist.
    ValueError
        The file is a pickle, is not an sksom model file, or was saved by an
        incompatible sksom version.
    TypeError
        The file holds types that are neither sksom's nor in ``trusted``.
    """
    info = model_info(path)
    _check_compatible(path, info)
    extra = {_type_path(t) for t in (trusted or ())}
    untrusted = sio.get_untrusted_types(file=path)
    unknown = [t for t in untrusted if t not in extra and not _is_sksom_class(t)]
    if unknown:
        raise TypeError(
            f"{path} holds types that sksom does not trust: {', '.join(unknown)}. If you trust "
            "them, pass them explicitly: sksom.load(path, trusted=[...])."
        )
    return sio.load(path, trusted=untrusted)
