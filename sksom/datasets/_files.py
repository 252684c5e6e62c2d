"""Sequences written to and read from one ``.npz`` file: the unit of data on disk for a cluster."""

import os

import numpy as np
from sklearn.utils import Bunch

from ..utils import as_sequence_batch, offsets_from_lengths, unpack_sequences
from ..utils._sklearn_compat import StrOptions, validate_params

__all__ = ["load_sequences", "save_sequences"]


@validate_params(
    {
        "path": [str, os.PathLike],
        "sequences": ["array-like"],
        "target": ["array-like", None],
        "subject": ["array-like", None],
        "dtype": [StrOptions({"float32", "float64"})],
    },
    prefer_skip_nested_validation=True,
)
def save_sequences(path, sequences, target=None, *, subject=None, dtype="float32"):
    """Write a collection of sequences, and their labels, to one ``.npz`` file.

    The frames of all sequences are stacked into one array in ``dtype``
    beside the sequences' lengths, so that :func:`load_sequences` reads the
    file with one read and no per-sequence objects on disk. A data set too
    large for memory is written as several such files (for example one per
    partition of a Dask cluster, see ``docs/maps.md``).

    Parameters
    ----------
    path : str or path-like
        The file to write (``.npz`` is appended by numpy if missing).
    sequences : list of array-like of shape (T_i, ...)
        The sequences, all with frames of one shape.
    target : array-like of shape (n_sequences,), default=None
        A label per sequence.
    subject : array-like of shape (n_sequences,), default=None
        The subject of every sequence.
    dtype : {"float32", "float64"}, default="float32"
        Precision of the stored frames (float32 halves the file and is the
        precision of the sensors).

    Examples
    --------
    >>> import tempfile, os
    >>> from sksom.datasets import load_sequences, make_skeleton_actions, save_sequences
    >>> data = make_skeleton_actions(n_subjects=1, n_repetitions=1, random_state=0)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = os.path.join(folder, "part0.npz")
    ...     save_sequences(path, data.sequences, data.target, subject=data.subject)
    ...     back = load_sequences(path)
    >>> len(back.sequences) == len(data.sequences), back.sequences[0].dtype
    (True, dtype('float32'))
    """
    batch = as_sequence_batch(sequences, ensure_finite=False)
    contents = {"frames": batch.frames.astype(dtype, copy=False), "lengths": batch.lengths}
    for name, values in (("target", target), ("subject", subject)):
        if values is not None:
            values = np.asarray(values)
            if values.shape != (batch.n_sequences,):
                raise ValueError(
                    f"{name} must have one value per sequence ({batch.n_sequences}); "
                    f"got shape {values.shape}."
                )
            contents[name] = values
    np.savez(path, **contents)


@validate_params({"path": [str, os.PathLike]}, prefer_skip_nested_validation=True)
def load_sequences(path):
    """Read the sequences and labels that :func:`save_sequences` wrote.

    Parameters
    ----------
    path : str or path-like
        A file written by :func:`save_sequences`.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        ``sequences`` (a list of views of one array of frames), ``lengths``,
        and ``target`` and ``subject`` when they were written (else None).

    Examples
    --------
    See :func:`save_sequences`.
    """
    with np.load(path, allow_pickle=False) as stored:
        frames, lengths = stored["frames"], stored["lengths"]
        labels = {name: stored.get(name) for name in ("target", "subject")}
    sequences = unpack_sequences(frames, offsets_from_lengths(lengths))
    return Bunch(sequences=sequences, lengths=lengths, **labels)
