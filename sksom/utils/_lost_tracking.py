"""Lost tracking held causally: the last good frame over lost frames, a missing joint's last
seen position (or bone) over its gap. The online recognizer and the actor-object stream hold
frames so; the offline cleaning step fills them from both sides instead.
"""

import numpy as np

from ._sequences import lost_frame_mask, lost_skeleton_frame_mask

__all__ = ["forward_fill_lost", "held_joints", "lost_frames"]


def lost_frames(frames):
    """Mask of lost-tracking frames, by the one rule of sksom's lost frames.

    Skeleton frames ``(n, J, C)``: no joint left, every joint missing (NaN or
    inf) or the joints left all exactly zero
    (:func:`~sksom.utils.lost_skeleton_frame_mask`; a single NaN joint is a
    missing joint, not a lost frame). Other frames ``(n, ...)``: every value
    zero, or any NaN or inf (:func:`~sksom.utils.lost_frame_mask`: a feature
    vector has no joints to be missing one by one).
    """
    if frames.ndim == 3:
        return lost_skeleton_frame_mask(frames)[0]
    return lost_frame_mask(frames)


def forward_fill_lost(frames, starts, previous_good=None, layout=None):
    """Hold the last good frame of the same stream over lost-tracking frames.

    In skeleton frames ``(n, J, C)`` a single missing joint (NaN) holds its
    own last seen position in the stream, or with a ``layout`` its last seen
    offset from its parent joint (causal, as
    ``LostTrackingInterpolator(method="hold")`` without or with
    ``relative_to="parent"``); a joint not seen yet stays NaN for the
    pipeline's cleaning step.

    Parameters
    ----------
    frames : ndarray of shape (n_frames, ...)
        Frames of one or several streams, packed.
    starts : ndarray of int, shape (n_frames,)
        Index of the first frame of each frame's stream.
    previous_good : ndarray of shape frame_shape, default=None
        Good frame held from before ``frames`` (only for the first stream).
    layout : SkeletonLayout, default=None
        Layout whose tree carries missing joints along with their parents;
        None: they hold their positions.

    Returns
    -------
    repaired : ndarray of shape (n_frames, ...)
        A new array.
    observed : ndarray of bool, shape (n_frames,)
        False for lost frames that have no good frame before them.
    """
    lost = lost_frames(frames)
    index = np.arange(len(frames))
    held = np.maximum.accumulate(np.where(lost, -1, index))
    observed = held >= starts
    repaired = frames[np.maximum(held, 0)]
    if previous_good is not None:
        borrowed = ~observed & (starts == 0)
        repaired[borrowed] = previous_good
        observed |= borrowed
    if frames.ndim == 3:
        _hold_missing_joints(repaired, starts, previous_good, layout)
    return repaired, observed


def held_joints(frames):
    """Mask ``(n, J)`` of the joints :func:`forward_fill_lost` holds (NaN) in skeleton frames;
    None for other frames (nothing to re-fill)."""
    return np.isnan(frames).any(axis=2) if frames.ndim == 3 else None


def _hold_missing_joints(frames, starts, previous_good, layout):
    """Every NaN joint of ``frames`` (n, J, C), in place, at its last seen position, or at its
    parent plus its last seen offset from it (parents first, so they are repaired)."""
    missing = np.isnan(frames).any(axis=2)
    if not missing.any():
        return
    index = np.arange(len(frames))[:, None]
    held = np.maximum.accumulate(np.where(missing, -1, index), axis=0)
    seen = held >= starts[:, None]
    before = missing & ~seen & (starts == 0)[:, None] if previous_good is not None else None
    parents = layout.parents if layout is not None else (-1,) * frames.shape[1]
    order = layout.topological_order() if layout is not None else range(frames.shape[1])
    for joint in order:
        parent = parents[joint]
        rows = np.flatnonzero(missing[:, joint] & seen[:, joint])
        last = held[rows, joint]
        frames[rows, joint] = frames[last, joint]
        if parent >= 0:  # a parent not seen yet in the stream does not move it
            frames[rows, joint] += np.nan_to_num(frames[rows, parent] - frames[last, parent])
        if before is None:
            continue
        rows = before[:, joint]
        frames[rows, joint] = previous_good[joint]
        if parent >= 0:
            frames[rows, joint] += np.nan_to_num(frames[rows, parent] - previous_good[parent])
