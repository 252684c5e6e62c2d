"""The built-in dataset: a kinematic body performing MSR-Action3D's actions."""

import numpy as np
from sklearn.utils import Bunch, check_random_state

from ..utils import offsets_from_lengths
from ..utils._sklearn_compat import validate_params
from ._actions import ACTIONS
from ._body import LAYOUT
from ._engine import (
    GENERATOR_CONSTRAINTS,
    design,
    observe,
    perform,
    resolve_actions,
    sequence_ids,
)

__all__ = ["make_skeleton_actions"]

# Spread of a subject's style for one action, at variation=1: the gain of each
# joint angle (relative) and its offset while the action is under way (degrees).
_STYLE_SPREAD = (0.3, 15.0)
# Relative spread of a repetition's amplitude, at variation=1.
_AMPLITUDE_SPREAD = 0.08


@validate_params(
    {**GENERATOR_CONSTRAINTS, "actions": ["array-like", str, None]},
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
    numbers = resolve_actions(actions)
    action_index, subject, repetition = design(len(numbers), n_subjects, n_repetitions)
    performance = perform(
        [ACTIONS[n] for n in numbers], action_index, subject, rng, frame_rate=frame_rate,
        variation=variation, style_spread=_STYLE_SPREAD, amplitude_spread=_AMPLITUDE_SPREAD,
    )  # fmt: skip
    frames, lost, _ = observe(
        performance, rng, camera=camera, noise=noise, lost_tracking=lost_tracking
    )
    offsets = offsets_from_lengths(performance.lengths)
    sequences = np.split(frames, offsets[1:-1])
    target = numbers[action_index]
    if return_X_y:
        return sequences, target
    data = Bunch(
        sequences=sequences,
        target=target,
        subject=subject + 1,
        execution=repetition + 1,
        ids=sequence_ids(target, subject, repetition),
        action_names={int(a): ACTIONS[a].name for a in numbers},
        layout=LAYOUT,
        frame_rate=float(frame_rate),
        lost_frames=np.add.reduceat(lost, offsets[:-1]).astype(np.int64),
        skipped=[],
        bone_lengths=performance.bone_lengths,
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
