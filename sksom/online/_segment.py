"""Offline segmentation of a recorded stream, identical to online recognition."""

import numpy as np

from ._recognizer import OnlineActionRecognizer, checked_frames

__all__ = ["segment"]

# Frames per call of update_many: bounds memory; the state carries over.
_CHUNK = 4096


def segment(recognizer, stream):
    """Label every frame of a recorded stream and list its segments.

    The stream is fed to a fresh recognizer with the settings of
    ``recognizer`` (whose own state is not touched), in chunks of frames,
    vectorised within each chunk. The result is what
    :meth:`OnlineActionRecognizer.update` gives frame by frame: every
    label and segment depends on earlier frames only.

    Parameters
    ----------
    recognizer : OnlineActionRecognizer
        Its pipeline and parameters are used.
    stream : array-like of shape (n_frames, n_joints, 3)
        Raw frames, all zeros where tracking was lost.

    Returns
    -------
    labels : ndarray of object, shape (n_frames,)
        Label shown at every frame (``unknown_label`` outside segments).
    segments : list of Segment
        All segments, the last one closed at the end of the stream.

    Examples
    --------
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.online import OnlineActionRecognizer, make_action_stream, segment
    >>> from sksom.pipelines import make_action_pipeline
    >>> data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 14],
    ...                              random_state=0)
    >>> pipe = make_action_pipeline(first_shape=(6, 6), second_shape=(4, 4), random_state=0)
    >>> recognizer = OnlineActionRecognizer(pipe.fit(data.sequences, data.target), window=10)
    >>> stream = make_action_stream(data.sequences, data.target, random_state=0)
    >>> labels, segments = segment(recognizer, stream.frames)
    >>> labels.shape == stream.labels.shape
    True
    """
    if not isinstance(recognizer, OnlineActionRecognizer):
        raise TypeError(
            f"recognizer must be an OnlineActionRecognizer, got {type(recognizer).__name__}."
        )
    fresh = OnlineActionRecognizer(**recognizer.get_params())
    stream = checked_frames(stream, fresh._front.frame_shape, 0, "of the stream")
    starts = range(0, len(stream), _CHUNK)
    labels = [fresh.update_many(stream[start : start + _CHUNK]) for start in starts]
    labels = np.concatenate(labels) if labels else np.empty(0, dtype=object)
    return labels, fresh.all_segments()
