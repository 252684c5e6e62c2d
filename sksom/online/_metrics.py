"""Scores of a stream's segmentation: frames, segments and detection delay."""

import numpy as np

__all__ = ["detection_delay", "edit_score", "frame_accuracy", "segment_f1"]


def frame_accuracy(y_true, y_pred, *, background=-1):
    """Fraction of action frames (true label not ``background``) labelled correctly.

    Examples
    --------
    >>> from sksom.online import frame_accuracy
    >>> frame_accuracy([1, 1, -1, 2], [1, 2, 2, 2])
    0.6666666666666666
    """
    y_true, y_pred = np.asarray(y_true), np.asarray(y_pred, dtype=object)
    action = y_true != background
    return float(np.mean(y_pred[action] == y_true[action])) if action.any() else float("nan")


def _iou(a, b):
    overlap = min(a[1], b[1]) - max(a[0], b[0]) + 1
    union = max(a[1], b[1]) - min(a[0], b[0]) + 1
    return max(overlap, 0) / union


def segment_f1(true_segments, predicted_segments, *, iou=0.5):
    """F1 of predicted segments matched to true ones at an overlap threshold.

    Segments are ``(start_frame, end_frame, label, ...)`` with both frames
    included. Each predicted segment, in order, is a true positive when the
    unmatched true segment of its label it overlaps most has an
    intersection over union of at least ``iou`` (then that true segment is
    matched); every other predicted segment is a false positive, every
    unmatched true segment a false negative (Lea et al., CVPR 2017).

    Examples
    --------
    >>> from sksom.online import segment_f1
    >>> segment_f1([(0, 9, 1), (10, 19, 2)], [(0, 8, 1), (9, 12, 2), (13, 19, 2)])
    0.8
    """
    matched = np.zeros(len(true_segments), dtype=bool)
    hits = 0
    for predicted in predicted_segments:
        overlaps = [
            _iou(predicted, true) if true[2] == predicted[2] and not matched[i] else 0.0
            for i, true in enumerate(true_segments)
        ]
        if overlaps and max(overlaps) >= iou:
            matched[int(np.argmax(overlaps))] = True
            hits += 1
    if not true_segments and not predicted_segments:
        return 1.0
    return 2 * hits / (len(true_segments) + len(predicted_segments))


def edit_score(true_segments, predicted_segments):
    """One minus the normalised Levenshtein distance between the segments' label sequences.

    Examples
    --------
    >>> from sksom.online import edit_score
    >>> edit_score([(0, 9, 1), (10, 19, 2)], [(0, 9, 1), (10, 12, 3), (13, 19, 2)])
    0.6666666666666667
    """
    a = [s[2] for s in true_segments]
    b = [s[2] for s in predicted_segments]
    if not a and not b:
        return 1.0
    distance = np.arange(len(b) + 1, dtype=np.int64)
    for i, label in enumerate(a, start=1):
        substitution = distance[:-1] + (np.array(b, dtype=object) != label)
        row = np.empty_like(distance)
        row[0] = i
        for j in range(1, len(b) + 1):
            row[j] = min(distance[j] + 1, row[j - 1] + 1, substitution[j - 1])
        distance = row
    return 1.0 - int(distance[-1]) / max(len(a), len(b))


def detection_delay(true_segments, y_pred):
    """Frames from each action's start to its first frame labelled correctly.

    Parameters
    ----------
    true_segments : list of (start_frame, end_frame, label, ...)
        The true actions.
    y_pred : array-like of shape (n_frames,)
        The label shown at every frame.

    Returns
    -------
    mean_delay : float
        Mean delay over the detected actions (NaN if none).
    detected : float
        Fraction of actions labelled correctly at one frame at least.

    Examples
    --------
    >>> from sksom.online import detection_delay
    >>> detection_delay([(0, 3, 1), (4, 7, 2)], [-1, -1, 1, 1, 1, 1, 1, 1])
    (2.0, 0.5)
    """
    y_pred = np.asarray(y_pred, dtype=object)
    delays = []
    for start, end, label, *_ in true_segments:
        hits = np.flatnonzero(y_pred[start : end + 1] == label)
        if len(hits):
            delays.append(hits[0])
    detected = len(delays) / len(true_segments) if true_segments else float("nan")
    return (float(np.mean(delays)) if delays else float("nan")), detected
