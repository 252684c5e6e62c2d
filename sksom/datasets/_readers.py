"""Readers for skeleton sequences stored as whitespace-separated text files."""

import io
import os
from numbers import Integral

import numpy as np

from ..utils._sklearn_compat import Interval, StrOptions, validate_params

__all__ = ["read_skeleton_file"]


@validate_params(
    {
        "path": [str, os.PathLike],
        "n_joints": [Interval(Integral, 1, None, closed="left")],
        "format": [StrOptions({"joint_per_line", "frame_per_line"})],
        "coords": ["array-like"],
        "n_columns": [Interval(Integral, 1, None, closed="left"), None],
        "return_extra": ["boolean"],
    },
    prefer_skip_nested_validation=True,
)
def read_skeleton_file(
    path,
    *,
    n_joints=20,
    format="joint_per_line",
    coords=(0, 1, 2),
    n_columns=None,
    return_extra=False,
):
    """Read one skeleton sequence from a whitespace-separated text file.

    Two layouts of the numbers are understood:

    ``"joint_per_line"``
        Every line is one joint (``x y z`` plus any further columns, such as
        the confidence flag of MSR-Action3D); ``n_joints`` consecutive lines
        make one frame.
    ``"frame_per_line"``
        Every line is one frame: ``n_joints`` groups of ``n_columns`` values,
        joint after joint.

    Blank lines are ignored. The file is parsed in one vectorised call; only
    when that fails is it scanned line by line, to name the offending line.

    Parameters
    ----------
    path : str or path-like
        The text file.
    n_joints : int, default=20
        Number of joints of a frame.
    format : {"joint_per_line", "frame_per_line"}, default="joint_per_line"
        How the values are laid out in lines (see above).
    coords : sequence of int, default=(0, 1, 2)
        Columns of a joint's values that hold its coordinates, in the order
        they are returned.
    n_columns : int, default=None
        Number of values per joint. By default it is inferred from the first
        line (``"joint_per_line"``: its number of values; ``"frame_per_line"``:
        its number of values divided by ``n_joints``). Every line must agree.
    return_extra : bool, default=False
        Also return the columns not listed in ``coords`` (for example the
        confidence column).

    Returns
    -------
    skeletons : ndarray of shape (n_frames, n_joints, len(coords))
        Joint coordinates, float64, time first.
    extra : ndarray of shape (n_frames, n_joints, n_columns - len(coords))
        The other columns, in file order; only when ``return_extra=True``.

    Raises
    ------
    ValueError
        If the file is empty, is not text, has a line with the wrong number
        of values or a value that is not a finite number, or (joint per line)
        ends with an incomplete frame. The message names the file and, where
        there is one, the line.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from sksom.datasets import read_skeleton_file
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> path = folder / "two_frames.txt"
    >>> _ = path.write_text("0 1 2 1\\n3 4 5 0\\n6 7 8 1\\n9 10 11 1\\n")
    >>> skeletons, confidence = read_skeleton_file(path, n_joints=2, return_extra=True)
    >>> skeletons.shape, confidence[..., 0].tolist()
    ((2, 2, 3), [[1.0, 0.0], [1.0, 1.0]])
    >>> read_skeleton_file(path, n_joints=3)
    Traceback (most recent call last):
    ...
    ValueError: ...two_frames.txt: 4 joint lines are not a multiple of n_joints=3: ...line 4...
    >>> import shutil; shutil.rmtree(folder)
    """
    text = _read_text(path)
    values = _parse_table(path, text, n_joints, format, n_columns)
    frames = _to_frames(path, text, values, n_joints, format)
    coords = _check_coords(coords, frames.shape[2])
    skeletons = np.ascontiguousarray(frames[:, :, coords])
    if not return_extra:
        return skeletons
    others = np.setdiff1d(np.arange(frames.shape[2]), coords)
    return skeletons, np.ascontiguousarray(frames[:, :, others])


def _read_text(path):
    try:
        with open(path, encoding="utf-8") as file:
            text = file.read()
    except UnicodeDecodeError as exc:
        raise ValueError(f"{os.fspath(path)} is not a text file: {exc}") from exc
    if not text.strip():
        raise ValueError(f"{os.fspath(path)} is empty: it holds no skeleton data.")
    return text


def _parse_table(path, text, n_joints, format, n_columns):
    expected = None
    if n_columns is not None:
        expected = n_columns * (n_joints if format == "frame_per_line" else 1)
    try:
        values = np.loadtxt(io.StringIO(text), dtype=np.float64, ndmin=2, comments=None)
    except ValueError:
        values = None
    if values is None or (expected is not None and values.shape[1] != expected):
        _raise_first_bad_line(path, text, expected)
    if format == "frame_per_line" and values.shape[1] % n_joints:
        raise ValueError(
            f"{os.fspath(path)}, line {_data_line_numbers(text)[0]}: {values.shape[1]} "
            f"values per line are not a multiple of n_joints={n_joints}."
        )
    if not np.isfinite(values).all():
        row = int(np.flatnonzero(~np.isfinite(values).all(axis=1))[0])
        raise ValueError(
            f"{os.fspath(path)}, line {_data_line_numbers(text)[row]}: a value is NaN or "
            "infinite; skeleton files must hold finite numbers."
        )
    return values


def _data_line_numbers(text):
    """1-based numbers of the lines that hold data (blank lines are skipped)."""
    return [number for number, line in enumerate(text.splitlines(), 1) if line.strip()]


def _raise_first_bad_line(path, text, expected):
    # Only reached when the vectorised parse failed: a slow scan names the line.
    for number, line in enumerate(text.splitlines(), 1):
        tokens = line.split()
        if not tokens:
            continue
        if expected is None:
            expected = len(tokens)
        if len(tokens) != expected:
            raise ValueError(
                f"{os.fspath(path)}, line {number}: expected {expected} values, found "
                f"{len(tokens)}: {line.strip()!r}."
            )
        for token in tokens:
            try:
                float(token)
            except ValueError:
                raise ValueError(
                    f"{os.fspath(path)}, line {number}: {token!r} is not a number."
                ) from None
    raise ValueError(f"{os.fspath(path)} cannot be read as a table of numbers.")


def _to_frames(path, text, values, n_joints, format):
    if format == "frame_per_line":
        return values.reshape(values.shape[0], n_joints, -1)
    n_lines = values.shape[0]
    if n_lines % n_joints:
        last_start = _data_line_numbers(text)[n_lines - n_lines % n_joints]
        raise ValueError(
            f"{os.fspath(path)}: {n_lines} joint lines are not a multiple of "
            f"n_joints={n_joints}: the last frame, from line {last_start}, has only "
            f"{n_lines % n_joints} joint(s) (truncated file?)."
        )
    return values.reshape(n_lines // n_joints, n_joints, values.shape[1])


def _check_coords(coords, n_columns):
    coords = np.asarray(coords)
    if (
        coords.ndim != 1
        or coords.size == 0
        or not np.issubdtype(coords.dtype, np.integer)
        or len(np.unique(coords)) != coords.size
    ):
        raise ValueError(f"coords must be distinct column indices; got {coords.tolist()}.")
    if coords.min() < 0 or coords.max() >= n_columns:
        raise ValueError(
            f"coords {coords.tolist()} are out of range for joints of {n_columns} "
            "value(s) per joint."
        )
    return coords
