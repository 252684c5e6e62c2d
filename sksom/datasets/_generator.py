"""The built-in dataset: a kinematic body performing MSR-Action3D's actions."""

from numbers import Integral, Real

import numpy as np
from sklearn.utils import Bunch, check_random_state
from sklearn.utils._param_validation import Interval, validate_params

from ._actions import ACTIONS, activity
from ._body import CHANNELS, LAYOUT, LEFT_COUNTERPART, forward_kinematics, sample_bone_lengths
from ._msr import ACTION_SUBSETS

__all__ = ["make_skeleton_actions"]

_MIN_FRAMES = 5
# Spread of a subject's style for one action, at variation=1: the gain of each
# joint angle (relative) and its offset while the action is under way (degrees).
_STYLE_GAIN = 0.3
_STYLE_BIAS = 15.0
_CANONICAL_CAMERA = {"yaw": 0.0, "lateral": 0.0, "floor": -1.0, "distance": 2.7}


def _channel(joint, channel):
    return LAYOUT.index(joint), CHANNELS.index(channel)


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


def _resolve_actions(actions):
    """Sorted action numbers from None, a subset name, or action numbers and names."""
    if actions is None:
        return np.array(sorted(ACTIONS))
    if isinstance(actions, str):
        if actions not in ACTION_SUBSETS:
            raise ValueError(
                f"Unknown action subset {actions!r}; known subsets: "
                f"{', '.join(ACTION_SUBSETS)}. Give a list for single actions."
            )
        return np.array(sorted(ACTION_SUBSETS[actions]))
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
    return np.maximum(np.rint(durations * frame_rate * tempo).astype(int), _MIN_FRAMES)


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
    offsets = np.concatenate([[0], np.cumsum(lengths)])
    t = (np.arange(offsets[-1]) - offsets[sequence]) / (lengths[sequence] - 1)
    a, b, lead, tail = a[sequence], b[sequence], lead[sequence], tail[sequence]
    warped = t + a * np.sin(2 * np.pi * t) / (2 * np.pi) + b * np.sin(4 * np.pi * t) / (4 * np.pi)
    return np.clip(warped * (1 + lead + tail) - lead, 0.0, 1.0), sequence


def _pose(phase, subject, action_index, actions, posture, style, amplitude):
    """Joint angles of every frame: the subject's posture plus the action, personalised.

    ``phase``, ``subject``, ``action_index`` and ``amplitude`` are per frame.
    ``style`` is the pair ``(gain, bias)`` of arrays ``(n_subjects, n_actions,
    n_joints, 4)``: each subject scales every channel an action moves by its
    gain, and shifts it by its bias while the action is under way. Returns
    ``(n_frames, n_joints, 4)`` angles, frame axis last in memory.
    """
    gain, bias = style
    angles = np.moveaxis(posture, 0, -1)[..., subject]
    for k, number in enumerate(actions):
        frames = np.flatnonzero(action_index == k)
        p, who, scale = phase[frames], subject[frames], amplitude[frames]
        under_way = activity(p)
        for (joint, channel), values in ACTIONS[number].trajectory(p).items():
            j, c = _channel(joint, channel)
            angles[j, c, frames] += (
                gain[who, k, j, c] * scale * values + bias[who, k, j, c] * under_way
            )
    return np.moveaxis(angles, -1, 0)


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


def _sample_lost_tracking(lengths, sequence, rng, probability):
    """Mask of lost frames: in some sequences, a burst of up to a quarter of it.

    At least two frames of every sequence are kept.
    """
    n = len(lengths)
    has_burst = rng.uniform(size=n) < probability
    burst = np.minimum(rng.randint(1, np.maximum(lengths // 4, 1) + 1), lengths - 2)
    burst = np.where(has_burst, burst, 0)
    start = rng.randint(0, lengths - burst + 1)
    offsets = np.concatenate([[0], np.cumsum(lengths)])
    position = np.arange(offsets[-1]) - offsets[sequence]
    return (position >= start[sequence]) & (position < start[sequence] + burst[sequence])


def _perform(actions, action_index, subject, rng, *, frame_rate, variation):
    """Subjects' bodies performing the actions, in the body frame.

    ``action_index`` (into ``actions``) and ``subject`` (from 0) describe every
    sequence. Returns the bone lengths ``(n_subjects, n_joints)``, the stacked
    frames ``(n_frames, n_joints, 3)`` and the length of every sequence.
    """
    n_subjects, n_sequences = subject.max() + 1, len(subject)
    shape = (n_subjects, len(actions), LAYOUT.n_joints, len(CHANNELS))
    bone_lengths = sample_bone_lengths(n_subjects, rng, variation=variation)
    posture = _sample_posture(n_subjects, rng, variation)
    # Style is handedness-free: a subject moves its right limbs as its left ones.
    style = (
        1.0 + _STYLE_GAIN * variation * rng.standard_normal(shape)[:, :, LEFT_COUNTERPART],
        _STYLE_BIAS * variation * rng.standard_normal(shape)[:, :, LEFT_COUNTERPART],
    )
    amplitude = 1.0 + 0.08 * variation * rng.standard_normal(n_sequences)
    durations = np.array([ACTIONS[a].duration for a in actions])[action_index]
    lengths = _sample_lengths(durations, subject, frame_rate, rng, variation, n_subjects)
    phase, sequence = _sample_phases(lengths, rng, variation)
    who = subject[sequence]
    angles = _pose(
        phase, who, action_index[sequence], actions, posture, style, amplitude[sequence]
    )
    return bone_lengths, forward_kinematics(angles, bone_lengths[who]), lengths


def _observe(body, lengths, rng, *, camera, noise, lost_tracking):
    """What the sensor records of body-frame sequences: frames and lost-frame mask."""
    sequence = np.repeat(np.arange(len(lengths)), lengths)
    cameras = _sample_cameras(len(lengths), rng, camera)
    lost = _sample_lost_tracking(lengths, sequence, rng, lost_tracking)
    frames = _to_sensor(body, cameras, sequence)
    if noise > 0:
        frames += noise * rng.standard_normal(frames.shape)
    # The sensor writes all-zero frames when it loses the skeleton.
    frames[lost] = 0.0
    return frames, lost


@validate_params(
    {
        "n_subjects": [Interval(Integral, 1, None, closed="left")],
        "n_repetitions": [Interval(Integral, 1, None, closed="left")],
        "actions": ["array-like", str, None],
        "frame_rate": [Interval(Real, 0, None, closed="neither")],
        "noise": [Interval(Real, 0, None, closed="left")],
        "lost_tracking": [Interval(Real, 0, 1, closed="both")],
        "variation": [Interval(Real, 0, None, closed="left")],
        "camera": ["boolean"],
        "random_state": ["random_state"],
        "return_X_y": ["boolean"],
    },
    prefer_skip_nested_validation=True,
)
def make_skeleton_actions(
    n_subjects=10,
    n_repetitions=3,
    *,
    actions=None,
    frame_rate=15.0,
    noise=0.01,
    lost_tracking=0.05,
    variation=1.0,
    camera=True,
    random_state=None,
    return_X_y=False,
):
    """Generate skeleton sequences of MSR-Action3D's actions by a kinematic body.

    A 20-joint body in the MSR-Action3D layout performs each action as a
    joint-angle trajectory; forward kinematics (vectorised over all frames)
    gives the joint positions, which a randomly placed sensor sees with noise
    and occasional lost tracking. Every subject has its own bone lengths,
    posture and style, every repetition its own speed, amplitude and timing.
    See ``docs/generator.md`` for the body, the actions and the measured
    difficulty.

    Parameters
    ----------
    n_subjects : int, default=10
        Number of subjects, numbered from 1. Bone lengths are constant within
        a subject and differ between subjects.
    n_repetitions : int, default=3
        Repetitions ("executions") of every action by every subject.
    actions : None, str or sequence of int or str, default=None
        Actions to generate: None for all 20, a subset name of
        :data:`~sksom.datasets.ACTION_SUBSETS` (``"AS1"``, ``"set1"``, ...), or
        MSR-Action3D action numbers (1-20) or names.
    frame_rate : float, default=15.0
        Frames per second. Sequence lengths scale with it (about 40 frames at
        15 fps, MSR-Action3D's rate).
    noise : float, default=0.01
        Standard deviation, in metres, of Gaussian sensor noise added to every
        coordinate. 0 gives exact positions.
    lost_tracking : float, default=0.05
        Probability that a sequence contains a burst of lost-tracking frames
        (all-zero frames, as the real sensor writes them) of up to a quarter
        of its length. 0 disables lost tracking.
    variation : float, default=1.0
        Scale of all subject and repetition variability: bone lengths,
        posture, style (per subject and action: gain and offset of every joint
        angle), speed, amplitude and timing warp. 0 makes every subject the
        same canonical body performing every action identically.
    camera : bool, default=True
        Whether each sequence gets a random camera pose: rotation of the
        subject about the vertical axis (15 degrees standard deviation),
        distance (2.3-3.1 m), lateral offset and floor height. False puts
        every subject facing the sensor at 2.7 m, the floor at ``y = -1``.
    random_state : int, RandomState instance or None, default=None
        Seed of all random choices; the same seed gives identical arrays.
    return_X_y : bool, default=False
        If True, return ``(sequences, target)`` instead of a Bunch.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        The fields of :func:`~sksom.datasets.load_msr_action3d`:

        - ``sequences``: list of float arrays ``(T_i, 20, 3)``, metres in the
          sensor frame (y up, z depth);
        - ``target``: int array, MSR-Action3D action numbers;
        - ``subject``, ``execution``: int arrays, numbered from 1;
        - ``ids``: array of str such as ``"a01_s01_e01"``;
        - ``action_names``: dict, action number to name (generated actions);
        - ``layout``: the ``"msr_action3d"`` :class:`~sksom.skeleton.SkeletonLayout`;
        - ``frame_rate``: float;
        - ``lost_frames``: int array, all-zero frames per sequence;
        - ``skipped``: empty list (nothing is ever skipped);
        - ``DESCR``: str.

        and ``bone_lengths``, the true ``(n_subjects, 20)`` bone length of
        every subject (the bone from each joint's parent; 0 at the root).
    (sequences, target) : tuple
        If ``return_X_y`` is True.

    Examples
    --------
    >>> from sksom.datasets import make_skeleton_actions
    >>> data = make_skeleton_actions(n_subjects=2, n_repetitions=1, random_state=0)
    >>> len(data.sequences), data.sequences[0].shape[1:], data.ids[:2].tolist()
    (40, (20, 3), ['a01_s01_e01', 'a01_s02_e01'])
    >>> X, y = make_skeleton_actions(n_subjects=2, actions="AS1", random_state=0,
    ...                              return_X_y=True)
    >>> sorted(set(y.tolist()))
    [2, 3, 5, 6, 10, 13, 18, 20]
    """
    rng = check_random_state(random_state)
    numbers = _resolve_actions(actions)
    action_index, subject, repetition = np.meshgrid(
        np.arange(len(numbers)), np.arange(n_subjects), np.arange(n_repetitions), indexing="ij"
    )
    action_index, subject, repetition = action_index.ravel(), subject.ravel(), repetition.ravel()
    bone_lengths, body, lengths = _perform(
        numbers, action_index, subject, rng, frame_rate=frame_rate, variation=variation
    )
    frames, lost = _observe(
        body, lengths, rng, camera=camera, noise=noise, lost_tracking=lost_tracking
    )
    sequences = np.split(frames, np.cumsum(lengths)[:-1])
    target = numbers[action_index]
    if return_X_y:
        return sequences, target
    data = Bunch(
        sequences=sequences,
        target=target,
        subject=subject + 1,
        execution=repetition + 1,
        ids=np.array(
            [
                f"a{a:02d}_s{s + 1:02d}_e{e + 1:02d}"
                for a, s, e in zip(target, subject, repetition, strict=True)
            ],
            dtype=str,
        ),
        action_names={int(a): ACTIONS[a].name for a in numbers},
        layout=LAYOUT,
        frame_rate=float(frame_rate),
        lost_frames=np.add.reduceat(lost, np.cumsum(lengths) - lengths).astype(np.int64),
        skipped=[],
        bone_lengths=bone_lengths,
    )
    data.DESCR = _describe(
        data, noise=noise, lost_tracking=lost_tracking, camera=camera, variation=variation
    )
    return data


def _describe(data, **settings):
    lengths = [len(s) for s in data.sequences]
    options = ", ".join(f"{k}={v!r}" for k, v in settings.items())
    return (
        "Synthetic skeleton actions (sksom.datasets.make_skeleton_actions): a kinematic "
        "20-joint body in the MSR-Action3D layout performing MSR-Action3D's actions as "
        "joint-angle trajectories, seen by a simulated depth sensor.\n\n"
        f"{len(lengths)} sequences of {len(data.action_names)} actions by "
        f"{len(np.unique(data.subject))} subjects, {sum(lengths)} frames "
        f"({min(lengths)} / {np.median(lengths):g} / {max(lengths)} min / median / max) "
        f"at {data.frame_rate:g} fps; {options}.\n"
        f"Lost-tracking (all-zero) frames: {int(data.lost_frames.sum())} in "
        f"{int(np.count_nonzero(data.lost_frames))} sequences.\n"
    )
