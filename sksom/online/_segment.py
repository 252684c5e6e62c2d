"""Offline segmentation of a recorded stream, identical to online recognition."""

import numpy as np

__all__ = ["segment"]

# Frames per call of update_many: bounds memory; the state carries over.
_CHUNK = 4096
# What segment asks of a recognizer.
_PROTOCOL = ("fresh", "update_many", "all_segments", "final_labels")


def segment(recognizer, stream, *, return_shown=False):
    """Label every frame of a recorded stream and list its segments.

    The stream is fed to a fresh recognizer with the settings of
    ``recognizer`` (whose own state is not touched), in chunks of frames,
    vectorised within each chunk. The result is what ``update`` gives
    frame by frame: the label of a frame is the final one, decided ``lag``
    frames later (frames after the last one count as not yet seen: the last
    ``lag`` labels are those of the best path at the end).

    Parameters
    ----------
    recognizer : StreamRecognizer
        Its pipeline and parameters (and fitted head) are used, through its
        ``fresh``, ``update_many``, ``all_segments`` and ``final_labels``.
    stream : array-like of shape (n_frames, n_joints, 3)
        Raw frames, all zeros where tracking was lost.
    return_shown : bool, default=False
        Also return the label ``update`` shows at every frame.

    Returns
    -------
    labels : ndarray of object, shape (n_frames,)
        Label of every frame (``unknown_label`` outside segments).
    segments : list of Segment
        All segments, the last one closed at the end of the stream.
    shown : ndarray of object, shape (n_frames,)
        Only with ``return_shown``: the label shown online at every frame
        (the label of the moment, before the lag).

    Examples
    --------
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.online import StreamRecognizer, make_action_stream, segment
    >>> data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 14],
    ...                              random_state=0)
    >>> recognizer = StreamRecognizer(n_passes=1, random_state=0)
    >>> recognizer = recognizer.fit(data.sequences, data.target)
    >>> stream = make_action_stream(data.sequences, data.target, random_state=0)
    >>> labels, segments = segment(recognizer, stream.frames)
    >>> labels.shape == stream.labels.shape
    True
    """
    if not all(hasattr(recognizer, name) for name in _PROTOCOL):
        raise TypeError(
            f"recognizer must be a recognizer of sksom.online (a StreamRecognizer: methods "
            f"{', '.join(_PROTOCOL)}), got "
            f"{type(recognizer).__name__}."
        )
    fresh = recognizer.fresh()  # NotFittedError for a recognizer that was never fitted
    # Each chunk is validated by update_many, its frames counted from the stream's start; an
    # empty stream is one empty chunk, which it refuses by name, as it does what is no array.
    n_frames = len(stream) if hasattr(stream, "__len__") else 0
    chunks = [stream[start : start + _CHUNK] for start in range(0, max(n_frames, 1), _CHUNK)]
    shown = np.concatenate([fresh.update_many(chunk) for chunk in chunks])
    labels, segments = fresh.final_labels(shown), fresh.all_segments()
    if return_shown:
        return labels, segments, shown
    return labels, segments
