"""Safe model files: :func:`save` and :func:`load` on top of skops.

A pickle runs arbitrary code when it is loaded, so sksom never reads one
silently. :func:`save` writes a `skops <https://skops.readthedocs.io>`_ file
(a zip archive that describes the objects instead of pickling them) plus a
small ``sksom.json`` member with the sksom version, the file format and the
skeleton layout the model was fitted for. :func:`load` trusts, besides what
skops trusts by default (numpy, scipy and scikit-learn types), only the
classes sksom registers: its public estimators and the few classes they hold.
A type a file names is compared with those names before anything is imported,
so a file cannot make the loader import a module; any other type must be named
by the caller.
"""

import bz2
import functools
import json
import lzma
import os
import re
import secrets
import zipfile
import zlib
from pathlib import Path

import skops.io as sio

from .skeleton import SkeletonLayout

__all__ = ["load", "model_info", "save"]

FILE_FORMAT = 1
_INFO_MEMBER = "sksom.json"
_SCHEMA_MEMBER = "schema.json"  # skops's description of the objects
_PICKLE_PROTOCOL_MARK = 0x80  # first byte of every pickle of protocol 2 or later
_ZIP_MARK = b"PK\x03\x04"  # first bytes of a zip archive, whose directory is at its end
# The classes besides the public estimators that sksom's models hold in their parameters or
# fitted state: a skeleton layout, the stream recognizer's heads, and a search's splitters
# and search-space types. Names, not imports: a file's types are compared with them.
_STATE_CLASSES = (
    "sksom.skeleton._layout.SkeletonLayout",
    "sksom.online._evidence.FrameNeighbours",
    "sksom.online._evidence.MapEvidence",
    "sksom.online._evidence.MapVotes",
    "sksom.online._evidence.WindowEvidence",
    "sksom.model_selection._split.CrossSubjectSplit",
    "sksom.model_selection._split.ThesisSplit",
    "sksom.utils._search_space.Categorical",
    "sksom.utils._search_space.Float",
    "sksom.utils._search_space.Int",
)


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
        The file is empty, a pickle (compressed or not), cut short, or not a
        model file written by :func:`save`; the message names the file and
        the reason.
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(f"{path} is a folder, not a model file.")
    if not path.is_file():
        raise FileNotFoundError(f"Model file {path} does not exist.")
    _check_is_a_zip_archive(path)
    with _open_archive(path) as archive:
        members = archive.namelist()
        if _INFO_MEMBER not in members:
            raise ValueError(
                f"{path} has no {_INFO_MEMBER}: it was not written by sksom.save. A plain skops "
                "file can be read with skops.io.load after checking its types."
            )
        if _SCHEMA_MEMBER not in members:
            raise ValueError(
                f"{path} has no {_SCHEMA_MEMBER} (the description of the model that skops "
                "writes): the file is damaged or was not written by sksom.save. Save the model "
                "again."
            )
        try:
            info = json.loads(archive.read(_INFO_MEMBER))
        except (ValueError, zipfile.BadZipFile, zlib.error) as exc:
            raise ValueError(f"{path}: {_INFO_MEMBER} is damaged ({exc}).") from exc
    if not isinstance(info, dict) or "sksom_version" not in info:
        raise ValueError(f"{path}: {_INFO_MEMBER} does not name the sksom version that wrote it.")
    return info


def _check_is_a_zip_archive(path):
    """Refuse, with the reason, a file that is not a whole zip archive (a skops file is one)."""
    with open(path, "rb") as stream:
        head = stream.read(4096)
    if not head:
        raise ValueError(
            f"{path} is empty (0 bytes), not an sksom model file: it was probably cut off while "
            "being written or copied. Save the model again."
        )
    kind = _pickle_kind(head)
    if kind:
        raise ValueError(
            f"{path} is {kind}, not an sksom model file. Loading a pickle can run arbitrary "
            "code, so sksom.load refuses it; if you trust the file, load it with joblib.load "
            "yourself, and re-save the model with sksom.save."
        )
    if zipfile.is_zipfile(path):
        return
    if head.startswith(_ZIP_MARK):
        raise ValueError(
            f"{path} is a zip archive that is cut short or damaged (its directory, at the end "
            "of the file, is missing): it was probably truncated while being written or copied. "
            "Copy or save the model again."
        )
    raise ValueError(
        f"{path} is not an sksom model file: it is neither a skops archive (what sksom.save "
        "writes) nor a pickle. Check the file's name, or save the model with sksom.save."
    )


def _pickle_kind(head):
    """What kind of pickle the bytes ``head`` start, or None if they start none."""
    if head[0] == _PICKLE_PROTOCOL_MARK:
        return "a pickle (as pickle.dump and joblib.dump write)"
    # joblib compresses with zlib, gzip, bz2, xz or lzma (compress=...): look inside.
    decompressors = (
        zlib.decompressobj(zlib.MAX_WBITS | 32),  # zlib or gzip header
        bz2.BZ2Decompressor(),
        lzma.LZMADecompressor(),  # xz or lzma-alone
    )
    for decompressor in decompressors:
        try:
            start = decompressor.decompress(head, 1)
        except (zlib.error, OSError, EOFError, lzma.LZMAError):  # not that format
            continue
        if start and start[0] == _PICKLE_PROTOCOL_MARK:
            return "a compressed pickle (as joblib.dump(..., compress=...) writes)"
    return None


def _open_archive(path):
    try:
        return zipfile.ZipFile(path)
    except zipfile.BadZipFile as exc:
        raise ValueError(f"{path} is a damaged zip archive ({exc}). Save the model again.") from exc


def _check_members_intact(path):
    """Refuse a file whose members fail their checksums, before skops reads any of them."""
    with _open_archive(path) as archive:
        try:
            damaged = archive.testzip()
        except (zipfile.BadZipFile, zlib.error, EOFError, OSError) as exc:
            damaged, reason = True, str(exc)
        else:
            reason = f"its member {damaged} fails its CRC-32 check"
    if damaged:
        raise ValueError(
            f"{path} is damaged: {reason}. The file changed after it was written (a bad copy "
            "or download?); copy or save the model again."
        )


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


@functools.cache
def _registered_types():
    """The sksom classes that :func:`load` trusts, as ``"module.Class"`` names.

    They are sksom's public estimators (``sksom.utils.discovery.all_estimators``)
    and the few other classes those hold: a skeleton layout, the stream
    recognizer's heads, a search's splitters and search-space types. A class
    merely defined somewhere under ``sksom.`` is not among them.
    """
    from .utils.discovery import all_estimators  # imports sksom's own sub-packages only

    estimators = {_type_path(cls) for _, cls in all_estimators()}
    return frozenset(estimators.union(_STATE_CLASSES))


def _type_path(t):
    return t if isinstance(t, str) else f"{t.__module__}.{t.__qualname__}"


def _read_described_objects(path, read, **options):
    """``read(path, **options)`` of skops, a description it cannot follow named as damage."""
    try:
        return read(file=path, **options)
    except (KeyError, AttributeError, TypeError, ValueError, IndexError) as exc:
        raise ValueError(
            f"{path} is damaged: skops cannot read the model's description in "
            f"{_SCHEMA_MEMBER} ({type(exc).__name__}: {exc}). Save the model again."
        ) from exc


def load(path, *, trusted=None):
    """Load a model saved by :func:`save`, trusting only the types sksom registers.

    Every type the file names is compared, by name, with the classes sksom
    registers (its public estimators, as ``sksom.utils.discovery.all_estimators``
    lists them, and the few classes they hold), what skops trusts by default
    and ``trusted``, before anything is imported or built: a file cannot make
    the loader import a module that it names.

    Parameters
    ----------
    path : str or path-like
        A file written by :func:`save`.
    trusted : list of str or type, default=None
        Further types the file may hold (``"module.Class"`` names, or the
        classes themselves), beyond sksom's registered classes and what skops
        trusts by default. Inspect a file's other types with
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
        The file is empty, a pickle, cut short or damaged, not an sksom model
        file, or was saved by an incompatible sksom version; the message
        names the file and the reason.
    TypeError
        The file holds types that are neither registered by sksom nor in
        ``trusted``.
    """
    info = model_info(path)
    _check_compatible(path, info)
    _check_members_intact(path)
    extra = {_type_path(t) for t in (trusted or ())}
    untrusted = _read_described_objects(path, sio.get_untrusted_types)
    unknown = sorted(set(untrusted) - extra - _registered_types())
    if unknown:
        raise TypeError(
            f"{path} holds types that sksom does not trust: {', '.join(unknown)}. If you trust "
            "them, pass them explicitly: sksom.load(path, trusted=[...])."
        )
    return _read_described_objects(path, sio.load, trusted=untrusted)
