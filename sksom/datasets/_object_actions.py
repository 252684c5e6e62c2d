"""Generated actions involving objects: the kinematic body acting on objects on a table."""

from numbers import Integral, Real

import numpy as np
from sklearn.utils import Bunch, check_random_state

from ..utils import offsets_from_lengths
from ..utils._sklearn_compat import Interval, validate_params
from ._actions import ACTIONS, Action, _keyed
from ._body import LAYOUT
from ._engine import (
    GENERATOR_CONSTRAINTS,
    design,
    observe,
    perform,
    resolve_actions,
    sample_bursts,
    sequence_ids,
)

__all__ = ["OBJECT_ACTIONS", "make_object_actions"]

# Spread of a subject's style (at variation=1): relative gain of every joint
# angle and its offset (degrees) while the action is under way. Smaller than
# make_skeleton_actions's, so that the hand still meets the table.
_STYLE_SPREAD = (0.15, 6.0)
# Where the hand holds an object, from the hand joint, in the body frame (m).
_GRIP_OFFSET = np.array([0.0, -0.04, 0.05])
# Table region of the distractors, body frame (m): lateral X, forward Z, and
# the smallest distance between two objects' rest positions and between a
# resting object and the hand.
_TABLE_X = (-0.45, 0.55)
_TABLE_Z = (0.3, 0.8)
_MIN_SEPARATION = 0.15
_HAND_CLEARANCE = 0.2
_PLACEMENT_TRIES = 200
# The acting hand first.
_HANDS = [LAYOUT.index("left_hand"), LAYOUT.index("right_hand")]


def _left_arm(times, elevation, flexion, lean=None):
    """The left arm's elevation and flexion keyed at ``times`` (degrees).

    ``lean``: keys of a forward lean of the hips and legs together, for the
    actions that move an object along the table.
    """
    channels = {"left_arm__elevation": elevation, "left_arm__flexion": flexion}
    if lean is not None:
        channels.update(hip_centre__pitch=lean, legs__elevation=lean)
    return _keyed(times, **channels)


# name, key times, the left arm's elevation and flexion, lean, duration (s), contact phases
_OBJECT_LIBRARY = [
    ("reach", [0, 0.4, 0.6, 1], [0, 30, 30, 0], [0, 30, 30, 0], None, 2.4, (0.5, 0.5)),
    ("push", [0, 0.3, 0.7, 1], [0, 30, 70, 0], [0, 30, 5, 0], [0, 0, 30, 0], 2.6, (0.3, 0.7)),
    ("pull", [0, 0.3, 0.7, 1], [0, 70, 30, 0], [0, 5, 30, 0], [0, 30, 0, 0], 2.6, (0.3, 0.7)),
    ("lift", [0, 0.35, 0.75, 1], [0, 30, 40, 40], [0, 30, 65, 65], None, 2.4, (0.35, 1.0)),
    ("put down", [0, 0.25, 0.65, 1], [40, 40, 30, 0], [65, 65, 30, 0], None, 2.4, (0.0, 0.65)),
]  # fmt: skip

OBJECT_ACTIONS = {
    name: Action(name, _left_arm(times, elevation, flexion, lean), duration, contact)
    for name, times, elevation, flexion, lean, duration, contact in _OBJECT_LIBRARY
}
"""The actions on objects, by name: arm trajectory, duration (s), contact phases."""


def _catalogue(object_actions, manner_actions):
    """Names, trajectories, durations and contact intervals of the generated actions.

    Object actions come first, then the manner actions (MSR-Action3D motions
    with no object, contact ``None``).
    """
    unknown = [name for name in object_actions if name not in OBJECT_ACTIONS]
    if unknown or len(object_actions) == 0:
        raise ValueError(
            f"object_actions must name some of {', '.join(map(repr, OBJECT_ACTIONS))}; "
            f"got {list(object_actions)!r}."
        )
    entries = [OBJECT_ACTIONS[name] for name in dict.fromkeys(object_actions)]
    manner = resolve_actions(manner_actions) if len(manner_actions) else []
    return entries + [ACTIONS[n] for n in manner]


def _contact_frames(phase, offsets, kind, catalogue):
    """Per sequence, the first and last frame (absolute) of the contact with the object.

    Manner actions get the interval of their first frame; it is not used.
    """
    start, stop = offsets[:-1].copy(), offsets[:-1].copy()
    for i, k in enumerate(kind):
        contact = catalogue[k].contact
        if contact is None:
            continue
        p = phase[offsets[i] : offsets[i + 1]]
        start[i] += min(np.searchsorted(p, contact[0]), len(p) - 1)
        stop[i] += max(np.searchsorted(p, contact[1], side="right") - 1, start[i] - offsets[i])
    return start, stop


def _target_track(hand, offsets, start, stop):
    """The acted-on object: at rest, then held at the hand from ``start`` to ``stop``."""
    sequence = np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))
    held = np.clip(np.arange(offsets[-1]), start[sequence], stop[sequence])
    return hand[held] + _GRIP_OFFSET


def _place_distractors(anchors, hands, offsets, n_objects, rng):
    """Rest positions ``(n_sequences, K_max, 3)`` of objects on the table.

    ``anchors`` are the acted-on objects' rest positions (one per sequence,
    setting the table height). Objects keep apart from each other, from the
    anchor and from the paths of both hands ``(n_frames, 2, 3)``, acting hand
    first (the hands never pass through them).
    Positions beyond a sequence's ``n_objects`` are NaN. Rejection sampling.
    """
    n, k_max = len(anchors), int(n_objects.max())
    placed = np.full((n, k_max + 1, 3), np.nan)
    placed[:, 0] = anchors
    for i in range(n):
        held = hands[offsets[i] : offsets[i + 1]]
        path = np.concatenate([held[:, 0] + _GRIP_OFFSET, held.reshape(-1, 3)])
        for k in range(1, n_objects[i] + 1):
            spots = np.column_stack(
                [
                    rng.uniform(*_TABLE_X, _PLACEMENT_TRIES),
                    np.full(_PLACEMENT_TRIES, anchors[i, 1]),
                    rng.uniform(*_TABLE_Z, _PLACEMENT_TRIES),
                ]
            )
            apart = np.linalg.norm(
                spots[:, None, [0, 2]] - placed[i, None, :k][..., [0, 2]], axis=2
            ).min(axis=1)
            clear = np.linalg.norm(spots[:, None] - path[None], axis=2).min(axis=1)
            # The first spot that fits, or on a crowded table the roomiest one.
            margin = np.minimum(apart / _MIN_SEPARATION, clear / _HAND_CLEARANCE)
            fits = np.flatnonzero(margin >= 1.0)
            placed[i, k] = spots[fits[0] if fits.size else np.argmax(margin)]
    return placed[:, 1:]


def _object_tracks(hands, offsets, kind, catalogue, phase, n_objects, rng):
    """Body-frame tracks ``(n_frames, K_max, 3)`` of all objects, and the target's index.

    Padding objects (beyond a sequence's ``n_objects``) are NaN. In a manner
    action every object is a distractor and the target index is -1.
    """
    lengths = np.diff(offsets)
    sequence = np.repeat(np.arange(len(lengths)), lengths)
    start, stop = _contact_frames(phase, offsets, kind, catalogue)
    acts_on_object = np.array([catalogue[k].acts_on_object for k in kind])
    starts_held = np.array([catalogue[k].starts_held for k in kind])
    target = _target_track(hands[:, 0], offsets, start, stop)
    # The acted-on object rests where the hand takes it, or leaves it when it
    # starts in the hand; a scene with no acted-on object borrows another
    # scene's table (its height and the free spot).
    anchors = target[np.where(starts_held, stop, start)]
    borrowed = rng.choice(np.flatnonzero(acts_on_object), size=len(kind))
    anchors = np.where(acts_on_object[:, None], anchors, anchors[borrowed])
    n_distractors = n_objects - acts_on_object
    distractors = _place_distractors(anchors, hands, offsets, n_distractors, rng)
    k_max = int(n_objects.max())
    tracks = np.full((offsets[-1], k_max, 3), np.nan)
    tracks[:, : distractors.shape[1]] = distractors[sequence]
    target_index = np.where(acts_on_object, rng.randint(0, np.maximum(n_objects, 1)), -1)
    # Put the target at its index: shift the distractors after it by one.
    for i in np.flatnonzero(acts_on_object):
        frames = slice(offsets[i], offsets[i + 1])
        t, k = target_index[i], n_objects[i]
        tracks[frames, t + 1 : k] = distractors[i, t : k - 1]
        tracks[frames, t] = target[frames]
    return tracks, target_index


def _sample_missing(lengths, n_objects, rng, probability):
    """Mask ``(n_frames, K_max)`` of object frames the tracker missed (bursts, as for skeletons)."""
    k_max = int(n_objects.max())
    per_track = np.repeat(lengths, k_max)
    track = np.repeat(np.arange(len(per_track)), per_track)
    bursts = sample_bursts(per_track, rng, probability)
    # Bursts come track after track; the mask is frame-major, object-minor.
    scene, k = np.divmod(track, k_max)
    starts = offsets_from_lengths(per_track)
    frame = offsets_from_lengths(lengths)[scene] + np.arange(len(track)) - starts[track]
    missing = np.zeros((lengths.sum(), k_max), dtype=bool)
    missing[frame[bursts], k[bursts]] = True
    return missing


@validate_params(
    {
        **GENERATOR_CONSTRAINTS,
        "n_objects": [Interval(Integral, 1, None, closed="left"), tuple],
        "object_actions": ["array-like", None],
        "manner_actions": ["array-like"],
        "object_noise": [Interval(Real, 0, None, closed="left")],
        "missing_objects": [Interval(Real, 0, 1, closed="both")],
    },
    prefer_skip_nested_validation=True,
)
def make_object_actions(
    n_subjects=10,
    n_repetitions=3,
    *,
    n_objects=4,
    object_actions=None,
    manner_actions=("high arm wave",),
    frame_rate=15.0,
    noise=0.01,
    object_noise=0.005,
    lost_tracking=0.05,
    missing_objects=0.1,
    variation=1.0,
    camera=True,
    random_state=None,
    return_X_y=False,
):
    """Generate actions on objects: the kinematic body acting on one of K objects.

    The body of :func:`make_skeleton_actions` stands at a table with ``K``
    objects on it and acts on one of them with its left hand (MSR-Action3D's
    "left"): it reaches for it (touches it without moving it), pushes it away,
    pulls it closer, lifts it or puts it down. The acted-on object is at rest
    until the hand takes it, moves with the hand while held, and rests where
    the hand leaves it; the other objects (distractors) rest at random places
    on the table all along. Manner actions (MSR-Action3D motions such as a
    wave) act on no object. A randomly placed sensor sees the body and the
    objects, with noise, lost skeleton tracking (all-zero frames) and missed
    object frames (NaN). See ``docs/objects.md``.

    Parameters
    ----------
    n_subjects : int, default=10
        Number of subjects, numbered from 1; each has its own bone lengths,
        posture and style.
    n_repetitions : int, default=3
        Repetitions of every action by every subject.
    n_objects : int or tuple of (int, int), default=4
        Objects in every scene, or the inclusive range ``(low, high)`` from
        which every scene draws its own number (``low >= 1``).
    object_actions : list of str, default=None
        Actions on objects, among ``"reach"``, ``"push"``, ``"pull"``,
        ``"lift"``, ``"put down"``; None for all five.
    manner_actions : list of int or str, default=("high arm wave",)
        MSR-Action3D actions (numbers or names) performed with no object;
        empty for none.
    frame_rate : float, default=15.0
        Frames per second.
    noise : float, default=0.01
        Standard deviation (m) of the sensor noise on every joint coordinate.
    object_noise : float, default=0.005
        Standard deviation (m) of the noise on every object coordinate.
    lost_tracking : float, default=0.05
        Probability that a sequence has a burst of all-zero skeleton frames.
    missing_objects : float, default=0.1
        Probability that an object's track has a burst of missed (NaN) frames
        of up to a quarter of the sequence.
    variation : float, default=1.0
        Scale of the subject and repetition variability (0: all identical).
    camera : bool, default=True
        Random camera pose per sequence, as in :func:`make_skeleton_actions`.
    random_state : int, RandomState instance or None, default=None
        Seed of all random choices; the same seed gives identical arrays.
    return_X_y : bool, default=False
        If True, return ``(scenes, Y)``: the list of ``(skeleton, objects)``
        pairs and the ``(n, 2)`` array of action and object index.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        - ``sequences``: list of float arrays ``(T_i, 20, 3)``, sensor frame;
        - ``objects``: list of float arrays ``(T_i, K_i, 3)``, the objects'
          positions in the same frame, NaN where the tracker missed one;
        - ``scenes``: list of ``(skeleton, objects)`` pairs, the input of
          :class:`~sksom.objects.ActorObjectClassifier`;
        - ``target``: int array, the action (numbered from 1, see ``action_names``);
        - ``target_object``: int array, index of the acted-on object, -1 for none;
        - ``action_object``: int array ``(n, 2)``, ``target`` and ``target_object``;
        - ``n_objects``: int array, ``K_i`` of every scene;
        - ``subject``, ``execution``: int arrays, numbered from 1;
        - ``ids``: array of str such as ``"a01_s01_e01"``;
        - ``action_names``: dict, action number to name;
        - ``object_actions``: sorted list of the action numbers that act on an object;
        - ``layout``, ``frame_rate``, ``lost_frames``, ``DESCR``.
    (scenes, Y) : tuple
        If ``return_X_y`` is True.

    Examples
    --------
    >>> from sksom.datasets import make_object_actions
    >>> data = make_object_actions(n_subjects=2, n_repetitions=1, random_state=0)
    >>> len(data.scenes), data.action_names
    (12, {1: 'reach', 2: 'push', 3: 'pull', 4: 'lift', 5: 'put down', 6: 'high arm wave'})
    >>> skeleton, objects = data.scenes[0]
    >>> skeleton.shape[1:], objects.shape[1:], int(data.target_object[-1])
    ((20, 3), (4, 3), -1)
    """
    rng = check_random_state(random_state)
    catalogue = _catalogue(
        list(OBJECT_ACTIONS) if object_actions is None else list(object_actions),
        list(manner_actions),
    )
    low, high = _object_range(n_objects)
    kind, subject, repetition = design(len(catalogue), n_subjects, n_repetitions)
    n = len(kind)
    performance = perform(
        catalogue, kind, subject, rng, frame_rate=frame_rate, variation=variation,
        style_spread=_STYLE_SPREAD, amplitude_spread=None,
    )  # fmt: skip
    lengths = performance.lengths
    offsets = offsets_from_lengths(lengths)
    n_objects_per_scene = rng.randint(low, high + 1, size=n)
    tracks, target_object = _object_tracks(
        performance.body[:, _HANDS], offsets, kind, catalogue, performance.phase,
        n_objects_per_scene, rng,
    )  # fmt: skip
    frames, lost, objects = observe(
        performance, rng, camera=camera, noise=noise, lost_tracking=lost_tracking,
        tracks=tracks, track_noise=object_noise,
        missed_tracks=lambda rng: _sample_missing(lengths, n_objects_per_scene, rng,
                                                  missing_objects),
    )  # fmt: skip
    sequences = np.split(frames, offsets[1:-1])
    object_tracks = [
        np.ascontiguousarray(track[:, :k])
        for track, k in zip(np.split(objects, offsets[1:-1]), n_objects_per_scene, strict=True)
    ]
    target = kind + 1
    action_object = np.column_stack([target, target_object])
    scenes = list(zip(sequences, object_tracks, strict=True))
    if return_X_y:
        return scenes, action_object
    data = Bunch(
        sequences=sequences,
        objects=object_tracks,
        scenes=scenes,
        target=target,
        target_object=target_object,
        action_object=action_object,
        n_objects=n_objects_per_scene,
        subject=subject + 1,
        execution=repetition + 1,
        ids=sequence_ids(target, subject, repetition),
        action_names={k + 1: action.name for k, action in enumerate(catalogue)},
        object_actions=[k + 1 for k, action in enumerate(catalogue) if action.acts_on_object],
        layout=LAYOUT,
        frame_rate=float(frame_rate),
        lost_frames=np.add.reduceat(lost, offsets[:-1]).astype(np.int64),
    )
    data.DESCR = (
        "Synthetic actions involving objects (sksom.datasets.make_object_actions): "
        f"{n} scenes of {len(catalogue)} actions by {n_subjects} subjects, "
        f"{low}-{high} objects per scene, {int(lengths.sum())} frames at {frame_rate:g} fps."
    )
    return data


def _object_range(n_objects):
    if isinstance(n_objects, tuple):
        if (
            len(n_objects) != 2
            or not all(isinstance(k, Integral) for k in n_objects)
            or not 1 <= n_objects[0] <= n_objects[1]
        ):
            raise ValueError(
                f"n_objects must be an int >= 1 or a range (low, high) with "
                f"1 <= low <= high; got {n_objects!r}."
            )
        return int(n_objects[0]), int(n_objects[1])
    return int(n_objects), int(n_objects)
