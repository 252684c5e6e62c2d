"""The generator engine: a kinematic body performs actions, and a simulated sensor records them.

Both built-in generators (:func:`~sksom.datasets.make_skeleton_actions` and
:func:`~sksom.datasets.make_object_actions`) are this engine with a catalogue of
:class:`~sksom.datasets._actions.Action` objects: :func:`perform` samples the subjects
(bone lengths, posture, style) and the repetitions (speed, timing warp, amplitude) and
poses the body; :func:`observe` places a sensor per sequence and adds noise and lost
tracking.
"""

from collections import namedtuple
from numbers import Integral, Real

import numpy as np

from ..utils import offsets_from_lengths
from ..utils._sklearn_compat import Interval
from ._actions import ACTIONS, activity
from ._body import CHANNELS, LAYOUT, LEFT_COUNTERPART, forward_kinematics, sample_bone_lengths
from ._msr import ACTION_SUBSETS, subset_name

MIN_FRAMES = 5
# The parameters every generator built on this engine takes, as validate_params checks them.
GENERATOR_CONSTRAINTS = {
    "n_subjects": [Interval(Integral, 1, None, closed="left")],
    "n_repetitions": [Interval(Integral, 1, None, closed="left")],
    "frame_rate": [Interval(Real, 0, None, closed="neither")],
    "noise": [Interval(Real, 0, None, closed="left")],
    "lost_tracking": [Interval(Real, 0, 1, closed="both")],
    "variation": [Interval(Real, 0, None, closed="left")],
    "camera": ["boolean"],
    "random_state": ["random_state"],
    "return_X_y": ["boolean"],
}
_CANONICAL_CAMERA = {"yaw": 0.0, "lateral": 0.0, "floor": -1.0, "distance": 2.7}

# Rest posture of every subject (degrees), before its personal offsets: arms a
# little away from the body, elbows and knees slightly bent.
_REST_POSTURE = {
    ("left_shoulder", "pitch"): -5.0,
    ("right_shoulder", "pitch"): -5.0,
    ("left_elbow", "pitch"): -10.0,
    ("right_elbow", "pitch"): -10.0,
    ("left_knee", "pitch"): 3.0,
    ("right_knee", "pitch"): 3.0,
}
# Standard deviation (degrees) of each subject's posture offsets; a subject's
# offsets are the same on both sides.
_POSTURE_SPREAD = {
    ("hip_centre", "pitch"): 3.0,
    ("spine", "pitch"): 5.0,
    ("neck", "pitch"): 4.0,
    ("head", "pitch"): 5.0,
    ("shoulder", "pitch"): 4.0,
    ("elbow", "pitch"): 6.0,
    ("knee", "pitch"): 2.0,
}

Performance = namedtuple("Performance", "bone_lengths body lengths phase sequence")
"""What :func:`perform` returns: per subject bone lengths, body-frame frames
``(n_frames, n_joints, 3)``, per sequence lengths, per frame phase and sequence index."""


def _channel(joint, channel):
    return LAYOUT.index(joint), CHANNELS.index(channel)


def resolve_actions(actions):
    """Sorted MSR action numbers from None, a subset name, or action numbers and names."""
    if actions is None:
        return np.array(sorted(ACTIONS))
    if isinstance(actions, str):
        return np.array(sorted(ACTION_SUBSETS[subset_name(actions)]))
    by_name = {a.name: number for number, a in ACTIONS.items()}
    numbers = []
    for action in actions:
        if isinstance(action, str) and action in by_name:
            numbers.append(by_name[action])
        elif isinstance(action, Integral) and not isinstance(action, bool) and action in ACTIONS:
            numbers.append(int(action))
        else:
            raise ValueError(
                f"Unknown action {action!r}: give MSR-Action3D action numbers 1-20 or names "
                f"such as {ACTIONS[1].name!r}."
            )
    if not numbers:
        raise ValueError("`actions` is empty: give at least one action.")
    return np.array(sorted(set(numbers)))


def design(n_kinds, n_subjects, n_repetitions):
    """Kind, subject and repetition (from 0) of every sequence, kind-major."""
    grids = np.meshgrid(
        np.arange(n_kinds), np.arange(n_subjects), np.arange(n_repetitions), indexing="ij"
    )
    return tuple(grid.ravel() for grid in grids)


def sequence_ids(target, subject, repetition):
    """MSR-style ids ``aAA_sSS_eEE`` (subject and repetition from 0)."""
    return np.array(
        [f"a{a:02d}_s{s + 1:02d}_e{e + 1:02d}" for a, s, e in zip(target, subject, repetition,
                                                                   strict=True)],
        dtype=str,
    )  # fmt: skip


def _sample_posture(n_subjects, rng, variation):
    """Per-subject rest angles ``(n_subjects, n_joints, 4)``, left-right symmetric."""
    posture = np.zeros((n_subjects, LAYOUT.n_joints, len(CHANNELS)))
    for (joint, channel), value in _REST_POSTURE.items():
        posture[(slice(None), *_channel(joint, channel))] = value
    for (part, channel), spread in _POSTURE_SPREAD.items():
        offset = spread * variation * rng.standard_normal(n_subjects)
        sides = [part] if part in LAYOUT.joints else [f"left_{part}", f"right_{part}"]
        for joint in sides:
            posture[(slice(None), *_channel(joint, channel))] += offset
    return posture


def _sample_lengths(durations, subject, frame_rate, rng, variation, n_subjects):
    """Frames per sequence: typical duration times subject and repetition speed."""
    subject_tempo = np.exp(0.15 * variation * rng.standard_normal(n_subjects))
    repetition_tempo = np.exp(0.18 * variation * rng.standard_normal(len(durations)))
    tempo = np.clip(subject_tempo[subject] * repetition_tempo, 0.5, 2.2)
    return np.maximum(np.rint(durations * frame_rate * tempo).astype(int), MIN_FRAMES)


def _sample_phases(lengths, rng, variation):
    """Action phase of every frame, with a smooth monotone warp and rest at the ends.

    The warp ``t + a sin(2 pi t) / (2 pi) + b sin(4 pi t) / (4 pi)`` is monotone
    for ``|a| + |b| < 1``; the slack stretches the time axis so that a sequence
    may start a little before the movement or stop a little after it.
    """
    n = len(lengths)
    a, b = (0.3 * variation * rng.uniform(-1, 1, n) for _ in range(2))
    a, b = np.clip(a, -0.45, 0.45), np.clip(b, -0.45, 0.45)
    lead, tail = (0.12 * min(variation, 1.0) * rng.uniform(0, 1, n) for _ in range(2))
    sequence = np.repeat(np.arange(n), lengths)
    offsets = offsets_from_lengths(lengths)
    t = (np.arange(offsets[-1]) - offsets[sequence]) / (lengths[sequence] - 1)
    a, b, lead, tail = a[sequence], b[sequence], lead[sequence], tail[sequence]
    warped = t + a * np.sin(2 * np.pi * t) / (2 * np.pi) + b * np.sin(4 * np.pi * t) / (4 * np.pi)
    return np.clip(warped * (1 + lead + tail) - lead, 0.0, 1.0), sequence


def _pose(phase, subject, kind, catalogue, posture, style, amplitude):
    """Joint angles of every frame: the subject's posture plus the action, personalised.

    ``phase``, ``subject``, ``kind`` and ``amplitude`` are per frame. ``style``
    is the pair ``(gain, bias)`` of arrays ``(n_subjects, n_kinds, n_joints, 4)``:
    each subject scales every channel an action moves by its gain, and shifts it
    by its bias while the action is under way. Returns ``(n_frames, n_joints, 4)``
    angles.
    """
    gain, bias = style
    angles = np.moveaxis(posture, 0, -1)[..., subject]
    for k, action in enumerate(catalogue):
        frames = np.flatnonzero(kind == k)
        p, who, scale = phase[frames], subject[frames], amplitude[frames]
        under_way = activity(p)
        for (joint, channel), values in action.trajectory(p).items():
            j, c = _channel(joint, channel)
            angles[j, c, frames] += (
                gain[who, k, j, c] * scale * values + bias[who, k, j, c] * under_way
            )
    return np.moveaxis(angles, -1, 0)


def perform(catalogue, kind, subject, rng, *, frame_rate, variation, style_spread,
            amplitude_spread):  # fmt: skip
    """Subjects' bodies performing the catalogue's actions, in the body frame.

    ``kind`` (into ``catalogue``) and ``subject`` (from 0) describe every
    sequence. ``style_spread`` is the ``(gain, bias)`` spread of a subject's
    style at ``variation=1`` (relative gain of every joint angle, and its offset
    in degrees while the action is under way); ``amplitude_spread`` the relative
    spread of a repetition's amplitude, or None for none.
    """
    n_subjects, n_sequences = subject.max() + 1, len(subject)
    shape = (n_subjects, len(catalogue), LAYOUT.n_joints, len(CHANNELS))
    bone_lengths = sample_bone_lengths(n_subjects, rng, variation=variation)
    posture = _sample_posture(n_subjects, rng, variation)
    # Style is handedness-free: a subject moves its right limbs as its left ones.
    gain_spread, bias_spread = style_spread
    style = (
        1.0 + gain_spread * variation * rng.standard_normal(shape)[:, :, LEFT_COUNTERPART],
        bias_spread * variation * rng.standard_normal(shape)[:, :, LEFT_COUNTERPART],
    )
    amplitude = np.ones(n_sequences)
    if amplitude_spread is not None:
        amplitude += amplitude_spread * variation * rng.standard_normal(n_sequences)
    durations = np.array([action.duration for action in catalogue])[kind]
    lengths = _sample_lengths(durations, subject, frame_rate, rng, variation, n_subjects)
    phase, sequence = _sample_phases(lengths, rng, variation)
    who = subject[sequence]
    angles = _pose(phase, who, kind[sequence], catalogue, posture, style, amplitude[sequence])
    body = forward_kinematics(angles, bone_lengths[who])
    return Performance(bone_lengths, body, lengths, phase, sequence)


def _sample_cameras(n, rng, camera):
    """Camera pose per sequence: yaw (degrees), lateral offset, floor height, distance.

    The poses are drawn even when ``camera`` is False, so that switching the
    camera off changes nothing else.
    """
    poses = {
        "yaw": np.clip(15.0 * rng.standard_normal(n), -45.0, 45.0),
        "lateral": -0.15 + 0.1 * rng.standard_normal(n),
        "floor": -1.0 + 0.06 * rng.standard_normal(n),
        "distance": rng.uniform(2.3, 3.1, n),
    }
    if not camera:
        return {key: np.full(n, value) for key, value in _CANONICAL_CAMERA.items()}
    return poses


def _to_sensor(body, cameras, sequence):
    """Body-frame positions to the sensor frame (y up, z depth away from the sensor).

    The subject faces the sensor, so the body's forward axis is the sensor's
    ``-z``; the camera's yaw turns the subject about the vertical axis.
    """
    yaw = np.radians(cameras["yaw"])[sequence, None]
    c, s = np.cos(yaw), np.sin(yaw)
    x, y, z = body[..., 0], body[..., 1], -body[..., 2]
    return np.stack(
        [
            c * x + s * z + cameras["lateral"][sequence, None],
            y + cameras["floor"][sequence, None],
            -s * x + c * z + cameras["distance"][sequence, None],
        ],
        axis=-1,
    )


def sample_bursts(lengths, rng, probability):
    """Mask of frames in bursts: in some sequences, up to a quarter of it.

    At least two frames of every sequence stay out of the burst.
    """
    n = len(lengths)
    sequence = np.repeat(np.arange(n), lengths)
    has_burst = rng.uniform(size=n) < probability
    burst = np.minimum(rng.randint(1, np.maximum(lengths // 4, 1) + 1), lengths - 2)
    burst = np.where(has_burst, burst, 0)
    start = rng.randint(0, lengths - burst + 1)
    position = np.arange(len(sequence)) - offsets_from_lengths(lengths)[sequence]
    return (position >= start[sequence]) & (position < start[sequence] + burst[sequence])


def observe(performance, rng, *, camera, noise, lost_tracking, tracks=None,
            track_noise=0.0, missed_tracks=None):  # fmt: skip
    """What the sensor records of a performance: frames, lost-frame mask, and tracks.

    Every sequence gets a camera pose (see :func:`_sample_cameras`); the sensor
    adds Gaussian noise and writes all-zero frames where it loses the skeleton
    (bursts, see :func:`sample_bursts`). ``tracks`` are other body-frame points
    recorded with the skeleton (objects, ``(n_frames, K, 3)``): they get the same
    camera, their own noise, and NaN where ``missed_tracks(rng)`` (called after
    the lost frames are drawn) says the tracker missed them.
    """
    lengths, sequence = performance.lengths, performance.sequence
    cameras = _sample_cameras(len(lengths), rng, camera)
    frames = _to_sensor(performance.body, cameras, sequence)
    seen = None if tracks is None else _to_sensor(tracks, cameras, sequence)
    lost = sample_bursts(lengths, rng, lost_tracking)
    missed = None if missed_tracks is None else missed_tracks(rng)
    if noise > 0:
        frames += noise * rng.standard_normal(frames.shape)
    if seen is not None and track_noise > 0:
        seen += track_noise * rng.standard_normal(seen.shape)
    frames[lost] = 0.0
    if missed is not None:
        seen[missed] = np.nan
    return frames, lost, seen
