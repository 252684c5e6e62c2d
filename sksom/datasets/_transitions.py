"""Realistic transitions between actions: what a person does between two actions.

In a real recording the actions are a minority of the frames: between them
the person stands, sways, fidgets, walks to another spot and turns. This
module builds such gaps between consecutive action sequences:

- **where**: every action after the first is performed somewhere else on the
  floor (a random walk of the body's position, 0.3 m a step) and facing
  another way (turned about the vertical ``y`` axis through its centre, up
  to 30 degrees from the sensor); the sequence is moved there rigidly, lost
  (all-zero) frames stay zero;
- **how long**: log-normal, median 2.5 s, between 0.5 and 6 s, so that about
  half of a stream's frames are background;
- **what**: the person first stands in the last pose of the action, then
  walks (a smooth move of the body, with the bob of the steps) and turns
  to the next spot while the posture blends into the first pose of the next
  action, then stands again; throughout, the whole body sways slowly and
  every joint moves a little on its own (smoothed noise).
"""

import numpy as np

from ..utils._lost_tracking import lost_frames

__all__ = ["REALISTIC_GAP_SECONDS", "end_pose", "realistic_gaps"]

_UP = 1  # the vertical axis of the sensor frame (MSR-Action3D, generated data)
_MEDIAN_GAP_S, _GAP_SPREAD = 2.5, 0.5
REALISTIC_GAP_SECONDS = (0.5, 6.0)
"""The shortest and the longest realistic gap between two actions, in seconds."""
_STEP_M, _MAX_YAW_RAD = 0.3, np.radians(30)
_SWAY_M, _FIDGET_M, _BOB_M, _STEP_HZ = 0.015, 0.01, 0.02, 2.0


def _good_frames(sequence):
    return sequence[~lost_frames(sequence)]


def _centre(sequence):
    good = _good_frames(sequence)
    return good.reshape(-1, 3).mean(axis=0) if len(good) else np.zeros(3)


def _yaw_matrix(angle):
    """Rotation about the vertical axis."""
    c, s = np.cos(angle), np.sin(angle)
    horizontal = [axis for axis in range(3) if axis != _UP]
    rotation = np.eye(3)
    rotation[np.ix_(horizontal, horizontal)] = [[c, -s], [s, c]]
    return rotation


def _placements(n, rng):
    """Floor offset ``(n, 3)`` and yaw ``(n,)`` of every action; the first stays put."""
    steps = rng.normal(0.0, _STEP_M, size=(n, 3))
    steps[:, _UP] = 0.0
    steps[0] = 0.0
    offsets = np.cumsum(steps, axis=0)
    offsets -= offsets.mean(axis=0) * (n > 1)  # stay in front of the sensor
    offsets[0] = 0.0
    yaws = rng.uniform(-_MAX_YAW_RAD, _MAX_YAW_RAD, size=n)
    yaws[0] = 0.0
    return offsets, yaws


def _placed(sequence, offset, yaw):
    """The sequence turned about its centre and moved; lost frames stay zero."""
    centre = _centre(sequence)
    moved = (sequence - centre) @ _yaw_matrix(yaw).T + centre + offset
    moved[lost_frames(sequence)] = 0.0
    return moved


def _smooth_noise(n, shape, scale, frame_rate, rng):
    """Noise of standard deviation ``scale`` varying over about a second."""
    width = max(1, int(frame_rate))
    raw = rng.normal(size=(n + width - 1, *shape))
    kernel = np.hanning(width + 2)[1:-1]
    smoothed = np.apply_along_axis(np.convolve, 0, raw, kernel / np.sqrt(kernel @ kernel), "valid")
    return scale * smoothed


def _gap_lengths(n, frame_rate, rng):
    seconds = rng.lognormal(np.log(_MEDIAN_GAP_S), _GAP_SPREAD, size=n)
    seconds = np.clip(seconds, *REALISTIC_GAP_SECONDS)
    return np.maximum(1, np.round(seconds * frame_rate)).astype(int)


def _gap(before, after, n, frame_rate, rng):
    """``n`` frames from pose ``before`` to pose ``after`` (poses, centres and yaws)."""
    (pose_a, centre_a, yaw_a), (pose_b, centre_b, yaw_b) = before, after
    # Stand, walk (and blend the posture), stand: the walk takes 30-80% of the gap.
    walk = max(1, round(n * rng.uniform(0.3, 0.8)))
    first = rng.randint(0, n - walk + 1)
    t = np.clip((np.arange(n) - first + 1) / (walk + 1), 0.0, 1.0)
    w = t * t * (3 - 2 * t)  # smooth start and stop
    canonical_a = (pose_a - centre_a) @ _yaw_matrix(-yaw_a).T
    canonical_b = (pose_b - centre_b) @ _yaw_matrix(-yaw_b).T
    posture = (1 - w)[:, None, None] * canonical_a + w[:, None, None] * canonical_b
    yaw = (1 - w) * yaw_a + w * yaw_b
    centre = (1 - w)[:, None] * centre_a + w[:, None] * centre_b
    rotations = np.stack([_yaw_matrix(angle) for angle in yaw])
    frames = np.einsum("tjk,tlk->tjl", posture, rotations) + centre[:, None]
    walking = (t > 0) & (t < 1)
    bob = _BOB_M * np.abs(np.sin(np.pi * _STEP_HZ * np.arange(n) / frame_rate)) * walking
    frames[:, :, _UP] += bob[:, None]
    frames += _smooth_noise(n, (1, 3), _SWAY_M, frame_rate, rng)
    frames += _smooth_noise(n, pose_a.shape, _FIDGET_M, frame_rate, rng)
    return frames


def end_pose(sequence, last):
    """The last (or first) frame of a sequence that is not lost; None if every frame is."""
    good = _good_frames(sequence)
    if not len(good):
        return None
    return good[-1] if last else good[0]


def realistic_gaps(sequences, frame_rate, rng):
    """Move consecutive actions apart and build the gaps between them.

    Parameters
    ----------
    sequences : list of ndarray of shape (T_i, n_joints, 3)
        The actions in stream order.
    frame_rate : float
        Frames per second.
    rng : numpy.random.RandomState

    Returns
    -------
    placed : list of ndarray
        The sequences moved to their spots (the first one unchanged).
    gaps : list of ndarray of shape (n_i, n_joints, 3)
        The frames between consecutive actions.
    """
    if not frame_rate > 0:
        raise ValueError(f"frame_rate must be > 0, got {frame_rate!r}.")
    if sequences and np.shape(sequences[0])[-1] != 3:
        raise ValueError(
            "idle='realistic' walks and turns the body between actions in the sensor's 3-D "
            f"frame; these frames have {np.shape(sequences[0])[-1]} coordinates per joint "
            "(2-D keypoints have no depth to turn in): give idle as frames or a range."
        )
    offsets, yaws = _placements(len(sequences), rng)
    placed = sequences[:1] + [_placed(*args) for args in zip(sequences[1:], offsets[1:], yaws[1:])]
    lengths = _gap_lengths(len(sequences) - 1, frame_rate, rng)
    gaps = []
    for i, n in enumerate(lengths):
        a, b = end_pose(placed[i], last=True), end_pose(placed[i + 1], last=False)
        if a is None or b is None:  # an action without a good frame: tracking lost
            gaps.append(np.zeros((n, *placed[i].shape[1:])))
            continue
        gaps.append(
            _gap(
                (a, _centre(a[None]), yaws[i]),
                (b, _centre(b[None]), yaws[i + 1]),
                n,
                frame_rate,
                rng,
            )
        )
    return placed, gaps
