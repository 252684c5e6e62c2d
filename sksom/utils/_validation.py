"""Validation of the frames a stream receives: numbers, one frame shape, plausible coordinates.

The stream recognizer and the actor-object stream validate frames once, where they enter;
the steps after that run without their own validation (``prepared`` forms). The errors name
the frame (counted from the stream's start) and the fix.
"""

import numpy as np

from ._sequences import MAX_FEATURE_MAGNITUDE

__all__ = ["checked_frame", "checked_frames"]


def checked_frames(frames, frame_shape, first_index, where, min_frames=0, *,
                   max_abs=MAX_FEATURE_MAGNITUDE, allow_missing=False):  # fmt: skip
    """``frames`` as a float array ``(n, *frame_shape)``, or a ValueError naming the bad frame.

    ``where`` completes the message (``"of the stream"``); frames are counted
    from ``first_index``. ``max_abs`` is the largest plausible coordinate (the
    front end's ``max_coordinate``: its skeleton layout's). ``allow_missing``:
    NaN marks a missing joint (a recognizer that holds it), only inf is bad.
    """
    frames = _as_numbers(frames, first_index, where)
    if frames.ndim != len(frame_shape) + 1 or frames.shape[1:] != frame_shape:
        raise ValueError(
            f"Frames {where} must have shape (n_frames, {', '.join(map(str, frame_shape))}); "
            f"got {frames.shape} at frame {first_index}."
        )
    if len(frames) < min_frames:
        raise ValueError(f"No frame {where}; at least {min_frames} needed.")
    values = frames.reshape(len(frames), -1)
    bad = np.isinf(values).any(axis=1) if allow_missing else ~np.isfinite(values).all(axis=1)
    if bad.any():
        raise ValueError(
            f"Frame {first_index + int(np.argmax(bad))} {where} contains "
            + ("inf; mark a missing joint with NaN" if allow_missing else "NaN or inf; mark")
            + " lost tracking with an all-zero frame instead."
        )
    huge = np.abs(frames.reshape(len(frames), -1)).max(axis=1, initial=0.0) > max_abs
    if huge.any():
        raise ValueError(
            f"Frame {first_index + int(np.argmax(huge))} {where} has a coordinate beyond "
            f"{max_abs:g} in absolute value: not a plausible position for the recognizer's "
            "skeleton layout (its max_coordinate); check the units and the parsing of the data."
        )
    return frames


def _as_numbers(frames, first_index, where):
    if isinstance(frames, (str, bytes)):
        raise TypeError(
            f"Frames {where} must be arrays of numbers, got the string {frames!r} at frame "
            f"{first_index}."
        )
    if np.iscomplexobj(frames):
        raise ValueError(
            f"Complex data not supported: frames {where} must be real coordinates (frame "
            f"{first_index} on)."
        )
    try:
        return np.asarray(frames, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise TypeError(
            f"Frames {where} must be arrays of numbers; frame {first_index} on could not be "
            f"read as numbers ({error})."
        ) from None


def checked_frame(frame, frame_shape, index):
    """One frame of a stream as a float array of ``frame_shape``, or an error naming it."""
    frame = _as_numbers(frame, index, "of the stream")
    if frame.shape != frame_shape:
        raise ValueError(
            f"Frame {index} of the stream has shape {frame.shape}, but the pipeline expects "
            f"frames of shape {frame_shape}."
        )
    return frame
