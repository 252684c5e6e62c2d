"""Unsegmented streams built by concatenating labelled action sequences."""

import numpy as np
from sklearn.utils import Bunch, check_random_state

from ._transitions import end_pose, realistic_gaps

__all__ = ["make_action_stream", "reorder_actions"]


def _idle_lengths(idle, n_gaps, rng):
    low, high = (idle, idle) if np.isscalar(idle) else tuple(idle)
    if not 0 <= low <= high:
        raise ValueError(
            f"idle must be frames >= 0 or a range (low, high) with low <= high; got {idle!r}."
        )
    return rng.randint(int(low), int(high) + 1, size=n_gaps)


def _good_end(sequence, last):
    """The last (or first) frame of a sequence that is not lost; zeros if none."""
    pose = end_pose(sequence, last)
    return np.zeros(sequence.shape[1:]) if pose is None else pose


def _transition(before, after, n_frames):
    """Frames moving linearly from pose ``before`` to pose ``after`` (both excluded)."""
    weight = (np.arange(1, n_frames + 1) / (n_frames + 1)).reshape(-1, *([1] * before.ndim))
    return (1 - weight) * before + weight * after


def make_action_stream(
    sequences,
    target,
    *,
    idle=0,
    shuffle=True,
    background=-1,
    frame_rate=15.0,
    random_state=None,
):
    """Concatenate labelled sequences into one unsegmented stream of frames.

    Parameters
    ----------
    sequences : list of array-like of shape (T_i, n_joints, 3)
        Action sequences, e.g. all test-subject sequences of a data set.
    target : array-like of shape (n_sequences,)
        Their labels.
    idle : int, (int, int) or "realistic", default=0
        Idle frames between consecutive actions: a fixed number, or a range
        ``(low, high)`` drawn from uniformly for every gap; these move the
        body linearly from the last good pose of one action to the first good
        pose of the next. ``"realistic"`` makes the stream look like a
        recording of a person doing one action after another
        (:func:`~sksom.datasets._transitions.realistic_gaps`, see
        ``docs/online.md``): gaps of 0.5-6 s (log-normal, median 2.5 s, about
        half of the frames), in which the person stands, sways, fidgets and
        walks and turns to where the next action is performed (every action
        after the first is moved on the floor and turned about the vertical
        ``y`` axis). Gap frames are labelled ``background``.
    shuffle : bool, default=True
        Concatenate in a random order rather than the given one.
    background : int, default=-1
        Label of idle frames.
    frame_rate : float, default=15.0
        Frames per second, the time scale of realistic gaps.
    random_state : int, RandomState instance or None, default=None
        Seeds the order, the gap lengths and their motion.

    Returns
    -------
    stream : :class:`~sklearn.utils.Bunch`
        ``frames`` ``(n_frames, n_joints, 3)``; ``labels`` ``(n_frames,)``, the
        true label of every frame; ``segments``, a list of
        ``(start_frame, end_frame, label)`` (both frames included) of every
        action; ``order``, the index of each action's sequence.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.online import make_action_stream
    >>> stream = make_action_stream([np.ones((3, 2, 3)), np.ones((2, 2, 3))], [7, 8],
    ...                             idle=1, shuffle=False)
    >>> stream.labels.tolist(), stream.segments
    ([7, 7, 7, -1, 8, 8], [(0, 2, 7), (4, 5, 8)])
    """
    sequences = [np.asarray(s, dtype=np.float64) for s in sequences]
    target = np.asarray(target)
    if not sequences or len(sequences) != len(target):
        raise ValueError(
            f"Need one label per sequence and at least one sequence; got {len(sequences)} "
            f"sequences and {len(target)} labels."
        )
    rng = check_random_state(random_state)
    order = rng.permutation(len(sequences)) if shuffle else np.arange(len(sequences))
    if isinstance(idle, str):
        if idle != "realistic":
            raise ValueError(f"idle must be frames, a range or 'realistic'; got {idle!r}.")
        placed, gap_frames = realistic_gaps([sequences[i] for i in order], frame_rate, rng)
    else:
        placed = [sequences[i] for i in order]
        gaps = _idle_lengths(idle, len(order) - 1, rng).tolist()
        gap_frames = [
            _transition(_good_end(before, last=True), _good_end(after, last=False), n)
            for before, after, n in zip(placed[:-1], placed[1:], gaps)
        ]
    pieces, labels, segments, start = [], [], [], 0
    for position, (index, sequence) in enumerate(zip(order, placed)):
        if position:
            gap = gap_frames[position - 1]
            pieces.append(gap)
            labels.append(np.full(len(gap), background))
            start += len(gap)
        pieces.append(sequence)
        labels.append(np.full(len(sequence), target[index]))
        segments.append((start, start + len(sequence) - 1, target[index].item()))
        start += len(sequence)
    return Bunch(
        frames=np.concatenate(pieces),
        labels=np.concatenate(labels),
        segments=segments,
        order=order,
    )


def reorder_actions(frames, labels, *, background=-1, random_state=None):
    """A recording with its actions in a random order, its gaps kept in their order.

    The actions (runs of labels other than ``background``) are permuted among
    the places of the actions; the gaps before, between and after them stay
    (the n-th gap is still the n-th), so the recording keeps its real gaps
    and durations but not the order of its actions (a scripted order is not
    there to be learnt). Where an action now follows a gap or an action it
    was not recorded after, the pose jumps.

    Parameters
    ----------
    frames : ndarray of shape (n_frames, ...)
    labels : ndarray of shape (n_frames,)
    background : int, default=-1
    random_state : int, RandomState instance or None, default=None

    Returns
    -------
    frames, labels : ndarray
        New arrays of the same shapes.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.online import reorder_actions
    >>> labels = np.array([-1, 1, 1, -1, 2, -1, -1, 3, 3, 3])
    >>> frames = np.arange(10.0)[:, None]
    >>> new_frames, new_labels = reorder_actions(frames, labels, random_state=1)
    >>> new_labels.tolist(), new_frames.ravel().tolist()
    ([-1, 1, 1, -1, 3, 3, 3, -1, -1, 2], [0.0, 1.0, 2.0, 3.0, 7.0, 8.0, 9.0, 5.0, 6.0, 4.0])
    """
    labels = np.asarray(labels)
    change = np.flatnonzero(labels[1:] != labels[:-1]) + 1
    starts, ends = np.r_[0, change], np.r_[change, len(labels)]
    pieces = [slice(start, end) for start, end in zip(starts, ends)]
    is_action = np.array([labels[p.start] != background for p in pieces])
    actions = [p for p, action in zip(pieces, is_action) if action]
    order = check_random_state(random_state).permutation(len(actions))
    moved = iter([actions[i] for i in order])
    placed = [next(moved) if action else p for p, action in zip(pieces, is_action)]
    rows = np.concatenate([np.arange(p.start, p.stop) for p in placed])
    return np.asarray(frames)[rows], labels[rows]
