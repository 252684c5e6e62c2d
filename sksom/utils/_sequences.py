"""The sequence contract shared by every sksom estimator.

A *collection* of action sequences comes in one of three forms:

``"list"``
    A list (or tuple) of float arrays, time first: raw skeletons ``(T_i, J, 3)``
    or feature frames ``(T_i, F)``. Sequences may differ in length.
``"padded"``
    One array ``(n, T_max, ...)`` of three or more dimensions, in which trailing
    all-NaN frames of a sequence are padding.
``"table"``
    A plain 2D table ``(n, F)``, read as ``n`` sequences of one frame each, so
    that scikit-learn's estimator checks and tabular tools work unchanged.

Padding is NaN: an all-zero skeleton frame is data (lost tracking), so skeleton
sequences that end in all-zero frames draw a warning when they come as a padded
array or as a list of sequences of one length (the traces of zero padding).
Finite values beyond a limit are rejected, naming sequence and frame: the
skeleton estimators take it from their layout
(:attr:`~sksom.skeleton.SkeletonLayout.max_coordinate`, 1e4 by default),
the others use :data:`MAX_FEATURE_MAGNITUDE`.

Internally every form is converted once into a :class:`SequenceBatch`: all
frames stacked into one array plus the offsets where each sequence starts, so
that estimators work on all frames at once instead of looping over them.

Skeleton frames may come with their layout: the skeleton steps return a
:class:`SkeletonSequences` (a list) or a :class:`SkeletonArray` (a padded
array), which carry the layout of their frames to the next step, so that a
step after a :class:`~sksom.preprocessing.JointSelector` sees the reduced
layout without being told.
"""

import numbers
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, replace

import numpy as np

_FLOAT_DTYPES = (np.float64, np.float32)

MAX_FEATURE_MAGNITUDE = 1e150
"""Largest absolute value sksom accepts in feature frames: beyond it, the
squared distances of the maps overflow to inf."""


# with_frames's default: the layout stays where the joints stay.
_SAME_JOINTS = object()


@dataclass(frozen=True, eq=False)
class SequenceBatch:
    """Frames of a collection of sequences, stacked for vectorised work.

    Parameters
    ----------
    frames : ndarray of shape (n_frames_total,) + frame_shape
        All frames, sequence after sequence. It may share memory with the
        user's input: estimators must never write into it.
    offsets : ndarray of shape (n_sequences + 1,)
        Sequence ``i`` is ``frames[offsets[i]:offsets[i + 1]]``.
    kind : {"list", "padded", "table"}
        The container the collection came in; :meth:`to_container` returns
        the same kind.
    layout : SkeletonLayout, default=None
        Layout of skeleton frames ``(J, C)`` (``J`` its joints), or ``None``;
        :meth:`to_container` hands it on with the frames.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import as_sequence_batch
    >>> batch = as_sequence_batch([np.zeros((3, 2)), np.ones((2, 2))])
    >>> batch.n_sequences, batch.lengths.tolist(), batch.frame_shape
    (2, [3, 2], (2,))
    """

    frames: np.ndarray
    offsets: np.ndarray
    kind: str = "list"
    layout: object = None

    def __post_init__(self):
        if self.layout is not None and not _has_joints_of(self.frames, self.layout):
            raise ValueError(
                f"Frames of shape {self.frame_shape} are not skeleton frames of layout "
                f"{self.layout.name!r} ({self.layout.n_joints} joints)."
            )

    @property
    def n_sequences(self):
        return len(self.offsets) - 1

    @property
    def n_frames(self):
        return int(self.offsets[-1])

    @property
    def lengths(self):
        # A subtraction, not np.diff: the online front end asks for it several times a frame.
        offsets = np.asarray(self.offsets)
        return offsets[1:] - offsets[:-1]

    @property
    def frame_shape(self):
        return self.frames.shape[1:]

    @property
    def flat_frames(self):
        """Frames as a 2D array ``(n_frames_total, n_features)``."""
        return self.frames.reshape(self.frames.shape[0], -1)

    @property
    def sequence_index(self):
        """Index of the sequence each frame belongs to."""
        return np.repeat(np.arange(self.n_sequences), self.lengths)

    @property
    def first_frame_mask(self):
        """Boolean mask of the frames that start a sequence."""
        mask = np.zeros(self.n_frames, dtype=bool)
        mask[self.offsets[:-1]] = True
        return mask

    def sequence(self, i):
        """Frames of sequence ``i`` (a view)."""
        return self.frames[self.offsets[i] : self.offsets[i + 1]]

    def to_list(self):
        """The sequences as a list of arrays (views into :attr:`frames`)."""
        return unpack_sequences(self.frames, self.offsets)

    def with_frames(self, frames, offsets=None, *, layout=_SAME_JOINTS):
        """A batch of the same kind holding new frames (same offsets by default).

        The layout stays with frames that still have its joints (a step that
        moves, repairs or differentiates joints keeps their names) and goes
        with any other frames (features); ``layout`` sets a new one, e.g.
        the subset a joint selection leaves. Frames with another number of
        values per joint than the layout's coordinates (positions and their
        derivatives side by side) carry it as a layout of any dimension: they
        are no longer positions of that layout.
        """
        offsets = self.offsets if offsets is None else np.asarray(offsets, dtype=np.int64)
        if frames.shape[0] != offsets[-1]:
            raise ValueError(
                f"{frames.shape[0]} frames do not match offsets ending at {offsets[-1]}."
            )
        if layout is _SAME_JOINTS:
            kept = self.layout is not None and _has_joints_of(frames, self.layout)
            layout = self.layout if kept else None
            if kept and layout.n_dims not in (None, frames.shape[2]):
                layout = replace(layout, n_dims=None)
        return SequenceBatch(frames, offsets, self.kind, layout)

    def to_container(self):
        """The collection in the form it arrived in (list, padded array or table).

        Skeleton frames with a layout come as a :class:`SkeletonSequences` or
        a :class:`SkeletonArray`, which hand the layout on to the next step.
        """
        if self.kind == "table" and np.all(self.lengths == 1):
            return self.flat_frames
        if self.kind == "padded":
            padded = pad_sequences(self.to_list())
            return padded if self.layout is None else SkeletonArray(padded, self.layout)
        sequences = [np.array(seq) for seq in self.to_list()]
        return sequences if self.layout is None else SkeletonSequences(sequences, self.layout)


def _has_joints_of(frames, layout):
    """Whether stacked frames are skeleton frames ``(J, C)`` of the layout's joints."""
    return frames.ndim == 3 and frames.shape[1] == layout.n_joints


class SkeletonSequences(list):
    """A list of skeleton sequences that carries the layout of their frames.

    The skeleton steps return it for a list input; the next step reads the
    layout from it instead of from its own ``layout`` parameter. It is a
    plain list otherwise: indexing a part of it (e.g. for cross-validation)
    gives a plain list, without the layout.

    Parameters
    ----------
    sequences : iterable of ndarray of shape (T_i, J, C)
        The sequences.
    layout : SkeletonLayout
        Layout of their frames (``J`` joints).

    See Also
    --------
    SkeletonArray : The padded counterpart.
    carried_layout : The layout a collection carries, if any.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.skeleton import get_layout
    >>> from sksom.utils import SkeletonSequences, carried_layout
    >>> X = SkeletonSequences([np.zeros((4, 20, 3))], get_layout("msr_action3d"))
    >>> carried_layout(X).name, carried_layout(list(X))
    ('msr_action3d', None)
    """

    def __init__(self, sequences, layout):
        super().__init__(sequences)
        self.layout = layout


class SkeletonArray(np.ndarray):
    """A padded array of skeleton sequences that carries the layout of their frames.

    The padded counterpart of :class:`SkeletonSequences`. Only the array a
    step returns carries the layout: views, copies and results of arithmetic
    are plain in what they hold (``layout`` is ``None``), since their joints
    may no longer be the layout's.

    Parameters
    ----------
    array : ndarray of shape (n, T_max, J, C)
        The padded sequences.
    layout : SkeletonLayout
        Layout of their frames (``J`` joints).

    See Also
    --------
    SkeletonSequences : The list counterpart.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.skeleton import get_layout
    >>> from sksom.utils import SkeletonArray, carried_layout
    >>> X = SkeletonArray(np.zeros((2, 4, 20, 3)), get_layout("msr_action3d"))
    >>> carried_layout(X).name, carried_layout(X[:1])
    ('msr_action3d', None)
    """

    def __new__(cls, array, layout):
        carrier = np.asarray(array).view(cls)
        carrier.layout = layout
        return carrier

    def __array_finalize__(self, obj):
        self.layout = None


def carried_layout(X):
    """The layout a collection carries (the output of a skeleton step), else ``None``.

    Parameters
    ----------
    X : object
        Anything; only :class:`SkeletonSequences`, :class:`SkeletonArray` and
        :class:`SequenceBatch` carry a layout.

    Returns
    -------
    layout : SkeletonLayout or None

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import LinkScaler
    >>> from sksom.utils import carried_layout
    >>> X = [np.random.default_rng(0).normal(size=(3, 20, 3))]
    >>> carried_layout(LinkScaler().fit_transform(X)).name, carried_layout(X)
    ('msr_action3d', None)
    """
    if isinstance(X, (SkeletonSequences, SkeletonArray, SequenceBatch)):
        return X.layout
    return None


def sequence_kind(X):
    """Tell which form of the sequence contract ``X`` uses.

    Parameters
    ----------
    X : object
        A collection of sequences.

    Returns
    -------
    kind : {"list", "padded", "table"}
        ``"list"`` for a list or tuple whose items have at least two
        dimensions, ``"padded"`` for an array of three or more dimensions,
        ``"table"`` for anything else (a 2D table, or input that the 2D
        validation will reject with its own message).

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import sequence_kind
    >>> sequence_kind([np.zeros((4, 20, 3))]), sequence_kind(np.zeros((2, 5, 3)))
    ('list', 'padded')
    >>> sequence_kind([[1.0, 2.0], [3.0, 4.0]])
    'table'
    """
    not_a_collection = X is None or isinstance(X, (str, bytes, dict, set, frozenset))
    if not_a_collection and not hasattr(X, "tocsr"):  # sparse DOK arrays are dicts
        raise TypeError(
            f"X must be a collection of sequences: a list of arrays (n_frames, ...), a "
            f"padded array (n, T_max, ...) or a 2D table; got {type(X).__name__}."
        )
    if isinstance(X, SequenceBatch):
        return "list"  # already stacked: sequences one after the other
    if isinstance(X, Iterator):
        raise TypeError(
            f"X is an iterator ({type(X).__name__}); sksom reads a collection more than once "
            "(a pipeline fits and then transforms it), so pass a list: list(X)."
        )
    ragged_array = isinstance(X, np.ndarray) and X.dtype == object and X.ndim == 1
    if isinstance(X, (list, tuple)) or ragged_array:  # an object array of arrays is a list
        if len(X) == 0:
            return "list"
        try:
            first_ndim = np.ndim(X[0])
        except ValueError:
            first_ndim = 2  # ragged nested lists: a sequence whose conversion fails later
        return "list" if first_ndim >= 2 else "table"
    ndim = getattr(X, "ndim", None)
    if ndim is not None and ndim >= 3:
        return "padded"
    return "table"


def _result_dtype(arrays, dtype):
    if dtype is not None and not isinstance(dtype, (list, tuple)):
        return np.dtype(dtype)
    candidates = _FLOAT_DTYPES if dtype is None else tuple(dtype)
    dtypes = {np.asarray(a).dtype for a in arrays}
    if len(dtypes) == 1 and next(iter(dtypes)) in candidates:
        return next(iter(dtypes))
    return np.dtype(candidates[0])


def _as_float_sequence(seq, i):
    if hasattr(seq, "toarray") or hasattr(seq, "tocsr"):
        raise TypeError(f"Sequence {i} is a sparse matrix; sksom needs dense arrays.")
    try:
        arr = np.asarray(seq)
        if np.iscomplexobj(arr):
            raise ValueError("complex values are not supported")
        if arr.dtype not in _FLOAT_DTYPES:
            arr = arr.astype(np.float64)
    except (TypeError, ValueError) as exc:
        raise type(exc)(f"Sequence {i} cannot be read as a float array: {exc}") from exc
    if arr.ndim < 2:
        raise ValueError(
            f"Sequence {i} has shape {arr.shape}; a sequence must be time first with "
            "at least two dimensions: (n_frames, n_features) or (n_frames, n_joints, 3)."
        )
    return arr


def check_items_are_sequences(X):
    """Name the first item of the list ``X`` that is not a sequence (fewer than 2 dimensions)."""
    for i, item in enumerate(X):
        _as_float_sequence(item, i)


def _check_frames(sequences, frame_shape, min_frames, ensure_frame_ndim, first_index=0):
    expected = sequences[0].shape[1:] if frame_shape is None else tuple(frame_shape)
    for i, seq in enumerate(sequences, start=first_index):
        if seq.shape[1:] != expected:
            # Frames (3,) where (J, 3) are expected: one skeleton array read as J-frame sequences
            # (counted in the whole X, not in this part of it, so no count).
            hint = _one_sequence_hint(None, seq.shape[1:], len(expected))
            raise ValueError(
                f"Sequence {i} has frames of shape {seq.shape[1:]}, but "
                f"{'the estimator expects' if frame_shape is not None else f'sequence {first_index} has'} "
                f"{expected}; all frames must have the same shape.{hint}"
            )
        if seq.shape[0] < min_frames:
            problem = "is empty" if seq.shape[0] == 0 else f"has {seq.shape[0]} frame(s)"
            raise ValueError(f"Sequence {i} {problem}; at least {min_frames} frame(s) needed.")
    if ensure_frame_ndim is not None and len(expected) != ensure_frame_ndim:
        wanted = "(n_features,)" if ensure_frame_ndim == 1 else "(n_joints, n_coords)"
        raise ValueError(
            f"Frames have shape {expected}, but this estimator needs frames of shape "
            f"{wanted}.{_one_sequence_hint(len(sequences), expected, ensure_frame_ndim)}"
        )


def _one_sequence_hint(n_sequences, frame_shape, ensure_frame_ndim):
    """How one skeleton array was read, when feature frames came where skeleton frames belong."""
    if ensure_frame_ndim != 2 or len(frame_shape) != 1:
        return ""
    counted = "" if n_sequences is None else f"{n_sequences} "
    return (
        f" X was read as {counted}sequences of feature frames: one array "
        "(n_frames, n_joints, 3) is read as n_frames padded sequences of n_joints frames. "
        "If X is one skeleton sequence, pass [X]; a padded collection of skeleton sequences "
        "has shape (n_sequences, T_max, n_joints, 3)."
    )


_FINITE_CHECK_CHUNK = 65536  # frames per block: bounds the temporary of the exact check


def _block_fails(block, ensure_finite, max_abs):
    """Whether a block may hold a bad value (then the per-sequence pass names it).

    The smallest and the largest value tell it in two SIMD passes without a
    temporary, as NaN propagates through both and inf is the largest or the
    smallest: checking a map's activity (10⁸ values) costs a read of it, not
    the boolean arrays of ``isfinite`` and ``abs > max_abs``.
    """
    if block.size == 0:
        return False
    low, high = float(block.min()), float(block.max())
    if np.isfinite(low) and np.isfinite(high):
        return max_abs is not None and max(-low, high) > max_abs
    if ensure_finite or max_abs is None:
        return ensure_finite
    # NaN or inf is allowed here but hides the finite values beside it from min and max.
    return bool((np.abs(block[np.isfinite(block)]) > max_abs).any())


def _check_values(batch, ensure_finite, max_abs, limit_reason, first_index=0):
    """One pass over all frames in blocks; only on failure, find the sequences to name."""
    flat = batch.flat_frames
    if max_abs is not None and max_abs >= float(np.finfo(flat.dtype).max):
        max_abs = None  # no finite value of this dtype exceeds it
    for start in range(0, flat.shape[0], _FINITE_CHECK_CHUNK):
        if _block_fails(flat[start : start + _FINITE_CHECK_CHUNK], ensure_finite, max_abs):
            break
    else:
        return
    for i in range(batch.n_sequences):
        if ensure_finite:
            _check_finite_sequence(batch.sequence(i), first_index + i)
        if max_abs is not None:
            _check_magnitude_sequence(batch.sequence(i), first_index + i, max_abs, limit_reason)


def _shown_frames(frames):
    return ", ".join(map(str, frames[:5])) + (", ..." if len(frames) > 5 else "")


def _check_magnitude_sequence(seq, i, max_abs, limit_reason):
    flat = seq.reshape(seq.shape[0], -1)
    too_large = np.isfinite(flat) & (np.abs(flat) > max_abs)
    bad = too_large.any(axis=1)
    if bad.any():
        frames = np.flatnonzero(bad)
        largest = np.abs(flat[too_large]).max()
        raise ValueError(
            f"Sequence {i} has values beyond +-{max_abs:g} (largest |value| {largest:.3g}) "
            f"in {len(frames)} frame(s): frame {_shown_frames(frames)}. {limit_reason}"
        )


def _check_finite_sequence(seq, i):
    bad = ~np.isfinite(seq.reshape(seq.shape[0], -1)).all(axis=1)
    if bad.any():
        frames = np.flatnonzero(bad)
        what = "NaN" if np.isnan(seq[bad]).any() else "inf"
        raise ValueError(
            f"Sequence {i} contains {what} (NaN or inf) in {len(frames)} frame(s): "
            f"frame {_shown_frames(frames)}."
        )


def _unpad_one(seq):
    finite_or_value = ~np.isnan(seq.reshape(seq.shape[0], -1)).all(axis=1)
    kept = np.flatnonzero(finite_or_value)
    length = kept[-1] + 1 if len(kept) else 0
    return seq[:length]


def _trailing_zero_frames(seq):
    nonzero = np.flatnonzero(seq.reshape(seq.shape[0], int(np.prod(seq.shape[1:]))).any(axis=1))
    return seq.shape[0] - (nonzero[-1] + 1 if len(nonzero) else 0)


def _warn_zero_padding(sequences, container, first_index=0):
    """Warn when skeleton sequences end in all-zero frames: sksom's padding is NaN.

    Only skeleton frames ``(J, C)``: for them an all-zero frame means lost tracking, and
    feature frames (a map's winner index or grid coordinates) can be zero as data.
    """
    if sequences[0].ndim < 3:
        return
    runs = [
        (i, _trailing_zero_frames(seq), len(seq)) for i, seq in enumerate(sequences, first_index)
    ]
    # Data followed by zeros looks like padding; an all-zero sequence is lost tracking.
    padded = [(i, n) for i, n, length in runs if 0 < n < length]
    if padded:
        shown = ", ".join(f"{i} ({n} frames)" for i, n in padded[:5])
        warnings.warn(
            f"X is {container} whose skeleton sequences end in all-zero frames: sequence {shown}"
            f"{', ...' if len(padded) > 5 else ''}. sksom pads with NaN and reads all-zero "
            "frames as data (lost tracking, for skeletons); pad with np.nan "
            "(sksom.utils.pad_sequences) or pass a list of sequences.",
            UserWarning,
            stacklevel=5,
        )


def unpad_sequences(padded):
    """Split a NaN-padded array ``(n, T_max, ...)`` into a list of sequences.

    Only trailing all-NaN frames are padding; NaN elsewhere is kept as data.

    Parameters
    ----------
    padded : array-like of shape (n_sequences, T_max, ...)
        Padded collection.

    Returns
    -------
    sequences : list of ndarray
        Views into ``padded``, one per sequence, without the padding.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import unpad_sequences
    >>> padded = np.full((2, 3, 1), np.nan)
    >>> padded[0, :3] = 1.0; padded[1, :1] = 2.0
    >>> [s.shape for s in unpad_sequences(padded)]
    [(3, 1), (1, 1)]
    """
    padded = np.asarray(padded)
    if padded.ndim < 3:
        raise ValueError(
            f"A padded collection has shape (n, T_max, ...) with at least three "
            f"dimensions; got shape {padded.shape}."
        )
    return [_unpad_one(seq) for seq in padded]


def _check_same_frame_shape(sequences):
    for i, seq in enumerate(sequences):
        if seq.ndim == 0 or seq.shape[1:] != sequences[0].shape[1:]:
            raise ValueError(
                f"Sequence {i} has shape {seq.shape}, but sequence 0 has frames of shape "
                f"{sequences[0].shape[1:]}; all frames must have the same shape."
            )


def pad_sequences(sequences, *, length=None, fill_value=np.nan):
    """Stack sequences of different lengths into one padded array.

    Parameters
    ----------
    sequences : list of array-like of shape (T_i, ...)
        Sequences with the same frame shape.
    length : int, default=None
        Length of the padded time axis; by default the longest sequence's.
    fill_value : float, default=np.nan
        Value of the padding frames.

    Returns
    -------
    padded : ndarray of shape (n_sequences, length, ...)

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import pad_sequences
    >>> pad_sequences([np.ones((2, 1)), np.ones((1, 1))])[:, :, 0]
    array([[ 1.,  1.],
           [ 1., nan]])
    """
    sequences = [np.asarray(s) for s in sequences]
    if not sequences:
        raise ValueError("Cannot pad an empty collection of sequences.")
    _check_same_frame_shape(sequences)
    longest = max(s.shape[0] for s in sequences)
    length = longest if length is None else length
    if length < longest:
        raise ValueError(f"length={length} is shorter than the longest sequence ({longest}).")
    dtype = np.result_type(*sequences, np.float32)
    padded = np.full((len(sequences), length) + sequences[0].shape[1:], fill_value, dtype=dtype)
    for i, seq in enumerate(sequences):
        padded[i, : seq.shape[0]] = seq
    return padded


def pack_sequences(sequences):
    """Stack a list of sequences into one frame array plus offsets.

    Parameters
    ----------
    sequences : list of array-like of shape (T_i, ...)
        Sequences with the same frame shape.

    Returns
    -------
    frames : ndarray of shape (sum(T_i), ...)
        All frames, sequence after sequence.
    offsets : ndarray of shape (n_sequences + 1,)
        Sequence ``i`` is ``frames[offsets[i]:offsets[i + 1]]``.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import pack_sequences
    >>> frames, offsets = pack_sequences([np.zeros((3, 2)), np.ones((2, 2))])
    >>> frames.shape, offsets.tolist()
    ((5, 2), [0, 3, 5])
    """
    sequences = [np.asarray(s) for s in sequences]
    if not sequences:
        raise ValueError("Cannot pack an empty collection of sequences.")
    _check_same_frame_shape(sequences)
    return np.concatenate(sequences, axis=0), offsets_from_lengths([s.shape[0] for s in sequences])


def offsets_from_lengths(lengths):
    """Offsets of sequences stacked one after the other: ``[0, T_0, T_0 + T_1, ...]``.

    Parameters
    ----------
    lengths : array-like of int of shape (n_sequences,)
        Frames of every sequence.

    Returns
    -------
    offsets : ndarray of int64 of shape (n_sequences + 1,)
        Sequence ``i`` is ``frames[offsets[i]:offsets[i + 1]]``.

    Examples
    --------
    >>> from sksom.utils import offsets_from_lengths
    >>> offsets_from_lengths([3, 2, 4]).tolist()
    [0, 3, 5, 9]
    """
    lengths = np.asarray(lengths, dtype=np.int64).reshape(-1)
    offsets = np.zeros(len(lengths) + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    return offsets


def lost_frame_mask(frames):
    """Frames whose values are all zero or that hold any NaN / inf.

    Depth sensors write a frame of zeros when they lose the person (sksom's mark
    of lost tracking); NaN and inf come from failed conversions. Either way the
    whole frame is unusable.

    This is the rule for frames of features. In skeleton frames ``(n, J, C)``
    a NaN joint is one missing joint and the frame is lost only when no joint
    is left (:func:`lost_skeleton_frame_mask`); the cleaning step and the
    online front end apply that rule to skeleton frames and this one to all
    others.

    Parameters
    ----------
    frames : ndarray of shape (n_frames, ...)

    Returns
    -------
    lost : ndarray of bool of shape (n_frames,)

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import lost_frame_mask
    >>> frames = np.ones((3, 2, 3))
    >>> frames[1] = 0.0
    >>> frames[2, 0, 0] = np.nan
    >>> lost_frame_mask(frames).tolist()
    [False, True, True]
    """
    flat = frames.reshape(frames.shape[0], -1)
    return ~np.isfinite(flat).all(axis=1) | ~flat.any(axis=1)


def lost_skeleton_frame_mask(frames):
    """Skeleton frames with no tracked joint: every joint missing or all the rest zero.

    A joint is missing when any of its coordinates is NaN or inf (a pose
    estimator's joint it did not find); a frame is lost when no joint is left,
    or when the joints left are all exactly zero (a depth sensor's lost
    tracking), whichever marks it.

    Parameters
    ----------
    frames : ndarray of shape (n_frames, J, C)

    Returns
    -------
    lost : ndarray of bool of shape (n_frames,)
    missing : ndarray of bool of shape (n_frames, J)
        The missing joints.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import lost_skeleton_frame_mask
    >>> frames = np.ones((3, 2, 2))
    >>> frames[1, 0] = np.nan  # one joint missing
    >>> frames[2] = [[np.nan, np.nan], [0.0, 0.0]]  # no joint left
    >>> lost, missing = lost_skeleton_frame_mask(frames)
    >>> lost.tolist(), missing.sum(axis=1).tolist()
    ([False, False, True], [0, 1, 1])
    """
    missing = ~np.isfinite(frames).all(axis=2)
    present = np.where(missing[..., None], 0, frames)
    lost = ~present.reshape(len(frames), -1).any(axis=1)
    return lost, missing


def unpack_sequences(frames, offsets):
    """Split a packed frame array back into a list of sequences.

    Parameters
    ----------
    frames : ndarray of shape (n_frames_total, ...)
        Packed frames.
    offsets : array-like of shape (n_sequences + 1,)
        Start of each sequence, and the total number of frames last.

    Returns
    -------
    sequences : list of ndarray
        Views into ``frames``.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import unpack_sequences
    >>> [s.tolist() for s in unpack_sequences(np.arange(5.0)[:, None], [0, 3, 5])]
    [[[0.0], [1.0], [2.0]], [[3.0], [4.0]]]
    """
    offsets = np.asarray(offsets)
    return [frames[offsets[i] : offsets[i + 1]] for i in range(len(offsets) - 1)]


def window_rows(starts, lengths):
    """Concatenated ``arange(start, start + length)`` of every window.

    Parameters
    ----------
    starts, lengths : ndarray of int, shape (n_windows,)

    Returns
    -------
    rows : ndarray of int, shape (lengths.sum(),)

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils._sequences import window_rows
    >>> window_rows(np.array([0, 5]), np.array([2, 3])).tolist()
    [0, 1, 5, 6, 7]
    """
    offsets = offsets_from_lengths(lengths)
    return np.arange(offsets[-1]) - np.repeat(offsets[:-1] - starts, lengths)


def last_frames(batch, n_frames):
    """The last ``min(n_frames, length)`` frames of every sequence of a batch.

    Parameters
    ----------
    batch : SequenceBatch
    n_frames : int

    Returns
    -------
    tail : SequenceBatch
        ``batch`` itself when no sequence is longer.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import as_sequence_batch
    >>> from sksom.utils._sequences import last_frames
    >>> batch = as_sequence_batch([np.arange(4.0)[:, None], np.arange(1.0)[:, None]])
    >>> tail = last_frames(batch, 2)
    >>> tail.lengths.tolist(), tail.frames.ravel().tolist()
    ([2, 1], [2.0, 3.0, 0.0])
    """
    lengths = batch.lengths
    if lengths.max(initial=0) <= n_frames:
        return batch
    lengths = np.minimum(lengths, n_frames)
    offsets = offsets_from_lengths(lengths)
    rows = window_rows(batch.offsets[1:] - lengths, lengths)
    return batch.with_frames(batch.frames[rows], offsets)


def _convert_table(X, dtype):
    if hasattr(X, "toarray") or hasattr(X, "tocsr"):
        raise TypeError("A sparse matrix was passed, but sksom needs dense data: use X.toarray().")
    try:
        arr = np.asarray(X)
        if np.iscomplexobj(arr):
            raise ValueError("Complex data not supported.")
        arr = arr.astype(_result_dtype([arr], dtype), copy=False)
    except (TypeError, ValueError) as exc:
        raise type(exc)(f"X cannot be read as a float array: {exc}") from exc
    if arr.ndim != 2:
        raise ValueError(
            f"Expected a collection of sequences or a 2D array, got an array of shape "
            f"{arr.shape}. Reshape your data either using array.reshape(-1, 1) if your "
            "data has a single feature or array.reshape(1, -1) if it contains a single "
            "sample."
        )
    return arr


def _collect_sequences(X, kind, dtype, first_index):
    if kind == "list":
        if len(X) == 0:
            raise ValueError("X contains no sequences; at least one is needed.")
        sequences = [_as_float_sequence(s, i) for i, s in enumerate(X, first_index)]
        if len(sequences) > 1 and len({len(s) for s in sequences}) == 1:
            _warn_zero_padding(sequences, "a list of sequences of one length", first_index)
        result = _result_dtype(sequences, dtype)
        return [s.astype(result, copy=False) for s in sequences]
    if kind == "padded":
        arr = np.asarray(X)
        if np.iscomplexobj(arr):
            raise ValueError("Complex data not supported.")
        arr = arr.astype(_result_dtype([arr], dtype), copy=False)
        if arr.shape[0] == 0:
            raise ValueError("X contains no sequences; at least one is needed.")
        sequences = unpad_sequences(arr)
        _warn_zero_padding(sequences, "a padded array", first_index)
        return sequences
    table = _convert_table(X, dtype)
    return table


def as_sequence_batch(
    X,
    *,
    dtype=_FLOAT_DTYPES,
    frame_shape=None,
    ensure_frame_ndim=None,
    min_frames=1,
    ensure_finite=True,
    max_abs=None,
    limit_reason="",
    first_index=0,
):
    """Validate a collection of sequences and stack its frames.

    Parameters
    ----------
    X : list of array-like, ndarray of shape (n, T_max, ...) or (n, F), or SequenceBatch
        The collection, in any form of the sequence contract, or already
        stacked (it is checked and passed on without a copy).
    dtype : dtype or tuple of dtypes, default=(np.float64, np.float32)
        Result dtype; with a tuple the input's dtype is kept when it is one of
        them, otherwise the first is used.
    frame_shape : tuple of int, default=None
        Required shape of every frame (for example the fitted one).
    ensure_frame_ndim : int, default=None
        Required number of frame dimensions: 1 for feature frames ``(F,)``,
        2 for skeleton frames ``(J, 3)``.
    min_frames : int, default=1
        Minimum number of frames of every sequence.
    ensure_finite : bool, default=True
        Whether NaN and inf are errors. Padding is removed first either way.
    max_abs : float, default=None
        Largest absolute finite value allowed; ``None`` for no limit.
    limit_reason : str, default=""
        Why the limit holds, for the error message.
    first_index : int, default=0
        Index of ``X``'s first sequence in the messages: a part of a larger
        collection (a chunk of consecutive sequences) names the sequences by
        their index in the whole.

    Returns
    -------
    batch : SequenceBatch
        Validated frames. They may share memory with ``X``.

    Raises
    ------
    ValueError
        Naming the offending sequence (its index) and the problem.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import as_sequence_batch
    >>> as_sequence_batch(np.zeros((4, 3))).lengths.tolist()
    [1, 1, 1, 1]
    >>> as_sequence_batch([np.zeros((2, 3)), np.zeros((2, 4))])
    Traceback (most recent call last):
    ...
    ValueError: Sequence 1 has frames of shape (4,), but sequence 0 has (3,); all frames must have the same shape.
    """
    if isinstance(X, SequenceBatch):
        return _checked_batch(X, dtype, frame_shape, min_frames, ensure_frame_ndim,
                              ensure_finite, max_abs, limit_reason, first_index)  # fmt: skip
    kind = sequence_kind(X)
    collected = _collect_sequences(X, kind, dtype, first_index)
    if kind == "table":
        table = collected
        if table.shape[0] == 0:
            raise ValueError(
                f"Found array with 0 sample(s) (shape={table.shape}) while a minimum of 1 "
                "is required."
            )
        if frame_shape is not None and table.shape[1:] != tuple(frame_shape):
            raise ValueError(
                f"X has {table.shape[1]} features per frame, but the estimator expects "
                f"frames of shape {tuple(frame_shape)}."
            )
        if ensure_frame_ndim is not None and ensure_frame_ndim != 1:
            raise ValueError(
                f"A 2D table has frames of shape {table.shape[1:]}, but this estimator "
                "needs skeleton sequences with frames of shape (n_joints, n_coords)."
            )
        if ensure_finite:
            bad = ~np.isfinite(table).all(axis=1)
            if bad.any():
                rows = np.flatnonzero(bad)
                raise ValueError(
                    f"Input contains NaN or inf in {len(rows)} row(s) (sequence "
                    f"{', '.join(map(str, rows[:5]))}{', ...' if len(rows) > 5 else ''})."
                )
        offsets = np.arange(table.shape[0] + 1, dtype=np.int64)
        batch = SequenceBatch(table, offsets, "table")
        _check_values(batch, False, max_abs, limit_reason)
        return batch
    _check_frames(collected, frame_shape, min_frames, ensure_frame_ndim, first_index)
    batch = SequenceBatch(*pack_sequences(collected), kind)
    _check_values(batch, ensure_finite, max_abs, limit_reason, first_index)
    return batch


def _checked_batch(batch, dtype, frame_shape, min_frames, ensure_frame_ndim, ensure_finite,
                   max_abs, limit_reason, first_index):  # fmt: skip
    """A stacked batch passed on (between the steps of a pipeline), checked, not copied."""
    frames = batch.frames.astype(_result_dtype([batch.frames], dtype), copy=False)
    batch = SequenceBatch(frames, batch.offsets, "list", batch.layout)
    _check_frames(batch.to_list(), frame_shape, min_frames, ensure_frame_ndim, first_index)
    _check_values(batch, ensure_finite, max_abs, limit_reason, first_index)
    return batch


def check_sequences(X, **kwargs):
    """Validate a collection of sequences and return it as a list of arrays.

    Parameters
    ----------
    X : list of array-like, ndarray of shape (n, T_max, ...) or (n, F)
        The collection, in any form of the sequence contract.
    **kwargs
        Options of :func:`as_sequence_batch` (``dtype``, ``frame_shape``,
        ``ensure_frame_ndim``, ``min_frames``, ``ensure_finite``, ``max_abs``,
        ``limit_reason``).

    Returns
    -------
    sequences : list of ndarray
        One float array per sequence, padding removed.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import check_sequences
    >>> [s.shape for s in check_sequences([np.zeros((5, 20, 3)), np.zeros((7, 20, 3))])]
    [(5, 20, 3), (7, 20, 3)]
    >>> check_sequences([np.zeros((5, 3)), np.full((2, 3), np.nan)])
    Traceback (most recent call last):
    ...
    ValueError: Sequence 1 contains NaN (NaN or inf) in 2 frame(s): frame 0, 1.
    """
    return as_sequence_batch(X, **kwargs).to_list()


def _label_kind(label):
    if isinstance(label, str):
        return "str"
    if isinstance(label, (numbers.Number, np.bool_)):
        return "number"
    return type(label).__name__


def check_targets(y, n_sequences=None):
    """Check that ``y`` has one label per sequence, all of one kind.

    Parameters
    ----------
    y : array-like of shape (n_sequences,) or (n_sequences, n_outputs), or None
        Labels of the sequences; ``None`` passes.
    n_sequences : int, default=None
        Number of sequences in ``X``; ``None`` checks only the kinds of labels.

    Raises
    ------
    ValueError
        ``y`` has not one label per sequence.
    TypeError
        A column of ``y`` mixes strings with numbers (NumPy would silently
        turn them all into strings).

    Examples
    --------
    >>> from sksom.utils import check_targets
    >>> check_targets([1, "a"], 2)
    Traceback (most recent call last):
    ...
    TypeError: y mixes labels of kinds number and str (e.g. 1 and 'a'); use one kind: all str or all numbers.
    """
    if y is None:  # unsupervised; an estimator that needs labels says so itself
        return
    homogeneous = isinstance(y, np.ndarray) and y.dtype != object
    # dtype=object keeps every label as given: NumPy would turn [1, "a"] into strings.
    labels = y if homogeneous or isinstance(y, str) else np.asarray(y, dtype=object)
    if isinstance(labels, str) or labels.ndim == 0:
        raise TypeError(
            f"y must be a sequence of labels, one per sequence; got {type(y).__name__}."
        )
    if n_sequences is not None and labels.shape[0] != n_sequences:
        raise ValueError(
            f"X has {n_sequences} sequence(s) but y has {labels.shape[0]} label(s); every "
            "sequence needs exactly one label."
        )
    if homogeneous:
        return
    for column in labels.reshape(len(labels), -1).T:
        examples = {}
        for label in column:
            examples.setdefault(_label_kind(label), label)
        if len(examples) > 1:
            kinds = sorted(examples)
            raise TypeError(
                f"y mixes labels of kinds {' and '.join(kinds)} (e.g. "
                f"{' and '.join(repr(examples[k]) for k in kinds)}); use one kind: all str "
                "or all numbers."
            )
