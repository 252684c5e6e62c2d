"""Joints that a pose estimator was not confident about, as missing joints (NaN)."""

import numbers

import numpy as np

__all__ = ["mark_missing_joints"]


def mark_missing_joints(X, confidence, *, min_confidence=0.5):
    """Sequences with every joint of low confidence set to NaN: missing in that frame only.

    Pose estimators give a confidence (OpenPose) or a visibility (MediaPipe)
    per joint and frame. sksom's cleaning step,
    :class:`~sksom.preprocessing.LostTrackingInterpolator`, fills a missing
    (NaN) joint from its own track, so a joint below ``min_confidence`` is
    marked so here; a frame left with no joint is lost tracking.

    Parameters
    ----------
    X : sequence of array-like of shape (T_i, J, C) or (T_i, J, C + 1)
        The sequences' coordinates (with the confidence as their last channel
        for ``confidence="last_channel"``).
    confidence : sequence of array-like of shape (T_i, J), or "last_channel"
        The confidence of every joint in every frame, beside the coordinates;
        ``"last_channel"``: the last value of every joint of ``X`` is its
        confidence (OpenPose's ``x, y, c``), which the output leaves out.
    min_confidence : float, default=0.5
        Joints with a lower confidence are missing (MediaPipe's default
        threshold of visibility; OpenPose writes 0 for a joint it did not
        find).

    Returns
    -------
    sequences : list of ndarray of shape (T_i, J, C)
        New float arrays; ``X`` is not modified.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils import mark_missing_joints
    >>> keypoints = np.array([[[10.0, 20, 0.9], [30, 40, 0.1]]])  # x, y, confidence
    >>> mark_missing_joints([keypoints], "last_channel")[0]
    array([[[10., 20.],
            [nan, nan]]])
    """
    if not isinstance(min_confidence, numbers.Real) or not np.isfinite(min_confidence):
        raise ValueError(f"min_confidence must be a finite number; got {min_confidence!r}.")
    from_channel = isinstance(confidence, str)
    if from_channel and confidence != "last_channel":
        raise ValueError(
            f"confidence must be arrays (T, J) beside the coordinates or 'last_channel'; "
            f"got {confidence!r}."
        )
    if not from_channel and len(confidence) != len(X):
        raise ValueError(f"X has {len(X)} sequences but confidence has {len(confidence)}.")
    marked = []
    for i, seq in enumerate(X):
        coordinates = np.array(seq, dtype=np.float64)
        if coordinates.ndim != 3 or (from_channel and coordinates.shape[2] < 2):
            raise ValueError(
                f"Sequence {i} has shape {coordinates.shape}; skeleton sequences (T, J, C) are "
                + (
                    "needed, with the confidence as the last of C >= 2."
                    if from_channel
                    else "needed."
                )
            )
        if from_channel:
            coordinates, scores = coordinates[..., :-1], coordinates[..., -1]
        else:
            scores = np.asarray(confidence[i], dtype=np.float64)
            if scores.shape != coordinates.shape[:2]:
                raise ValueError(
                    f"confidence[{i}] has shape {scores.shape}, but sequence {i} has "
                    f"{coordinates.shape[0]} frames of {coordinates.shape[1]} joints: "
                    f"({coordinates.shape[0]}, {coordinates.shape[1]}) expected."
                )
        coordinates = np.ascontiguousarray(coordinates)
        coordinates[~(scores >= min_confidence)] = np.nan  # a NaN confidence is missing too
        marked.append(coordinates)
    return marked
