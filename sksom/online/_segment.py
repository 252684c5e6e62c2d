"""Offline segmentation of a recorded stream, identical to online recognition."""

import numpy as np

from ._recognizer import OnlineActionRecognizer, checked_frames
from ._stream_recognizer import StreamRecognizer

__all__ = ["segment"]

# Frames per call of update_many: bounds memory; the state carries over.
_CHUNK = 4096


def segment(recognizer, stream, *, return_shown=False):
    """Label every frame of a recorded stream and list its segments.

    The stream is fed to a fresh recognizer with the settings of
    ``recognizer`` (whose own state is not touched), in chunks of frames,
    vectorised within each chunk. The result is what ``update`` gives
    frame by frame. For an :class:`OnlineActionRecognizer` the label of a
    frame is the one ``update`` shows at it; for a
    :class:`StreamRecognizer` it is the final one, decided ``lag`` frames
    later (frames after the last one count as not yet seen: the last
    ``lag`` labels are those of the best path at the end).

    Parameters
    ----------
    recognizer : OnlineActionRecognizer or StreamRecognizer
        Its pipeline and parameters (and fitted head) are used.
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
        (the same as ``labels`` for an :class:`OnlineActionRecognizer`).

    Examples
    --------
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.online import OnlineActionRecognizer, make_action_stream, segment
    >>> from sksom.pipelines import make_action_pipeline
    >>> data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 14],
    ...                              random_state=0)
    >>> pipe = make_action_pipeline(variant="ordered", first_n_rows=6, first_n_columns=6,
    ...                             second_n_rows=4, second_n_columns=4, random_state=0)
    >>> recognizer = OnlineActionRecognizer(pipe.fit(data.sequences, data.target), window=10)
    >>> stream = make_action_stream(data.sequences, data.target, random_state=0)
    >>> labels, segments = segment(recognizer, stream.frames)
    >>> labels.shape == stream.labels.shape
    True
    """
    if isinstance(recognizer, StreamRecognizer):
        fresh = recognizer.fresh()
        fresh._frame_shape()  # NotFittedError for a recognizer that was never fitted
    elif isinstance(recognizer, OnlineActionRecognizer):
        fresh = OnlineActionRecognizer(**recognizer.get_params())
    else:
        raise TypeError(
            f"recognizer must be an OnlineActionRecognizer or a StreamRecognizer, got "
            f"{type(recognizer).__name__}."
        )
    front = fresh._front
    # A StreamRecognizer holds a missing joint (NaN) at its last seen position.
    stream = checked_frames(stream, front.frame_shape, 0, "of the stream", min_frames=1,
                            max_abs=front.max_coordinate,
                            allow_missing=isinstance(fresh, StreamRecognizer))  # fmt: skip
    chunks = [stream[start : start + _CHUNK] for start in range(0, len(stream), _CHUNK)]
    pieces = [fresh.update_many(chunk) for chunk in chunks]
    shown = np.concatenate(pieces) if pieces else np.empty(0, dtype=object)
    segments = fresh.all_segments()
    labels = shown
    if isinstance(fresh, StreamRecognizer):
        labels = np.full(len(stream), fresh.unknown_label, dtype=object)
        for found in segments:
            labels[found.start_frame : found.end_frame + 1] = found.label
    if return_shown:
        return labels, segments, shown
    return labels, segments
