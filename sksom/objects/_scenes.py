"""Scenes: a skeleton sequence together with the tracks of the objects around it.

A *scene* is one sample of an action involving objects: a pair
``(skeleton, objects)`` of a skeleton sequence ``(T, J, 3)`` and the 3D
positions of ``K`` objects in the same frames, ``(T, K, 3)``. ``K`` may
differ between scenes (``K = 0`` is a scene without objects); NaN marks an
object the tracker missed in a frame. A collection of scenes is a plain list
of such pairs, so that scikit-learn's splitters and ``cross_val_score``
index it like any list of samples. :class:`Scene` names the two fields of a
pair; any 2-tuple or list works the same.
"""

from typing import NamedTuple

import numpy as np

from ..utils import check_sequences

__all__ = ["Scene", "check_scenes", "make_scenes"]


class Scene(NamedTuple):
    """One sample: a skeleton sequence and the object tracks of the same frames.

    Parameters
    ----------
    skeleton : array-like of shape (T, n_joints, 3)
        Joint positions, time first.
    objects : array-like of shape (T, K, 3)
        Positions of ``K`` objects in the same frames and coordinate frame;
        NaN where an object was not seen.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.objects import Scene
    >>> scene = Scene(np.zeros((5, 20, 3)), np.zeros((5, 2, 3)))
    >>> scene.objects.shape, len(scene)
    ((5, 2, 3), 2)
    """

    skeleton: np.ndarray
    objects: np.ndarray


def make_scenes(sequences, objects):
    """Pair skeleton sequences with their object tracks into a list of scenes.

    Parameters
    ----------
    sequences : list of array-like of shape (T_i, n_joints, 3)
        Skeleton sequences.
    objects : list of array-like of shape (T_i, K_i, 3)
        Object tracks of every sequence.

    Returns
    -------
    scenes : list of Scene

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.objects import make_scenes
    >>> scenes = make_scenes([np.zeros((4, 20, 3))], [np.ones((4, 3, 3))])
    >>> scenes[0].skeleton.shape, scenes[0].objects.shape
    ((4, 20, 3), (4, 3, 3))
    """
    if len(sequences) != len(objects):
        raise ValueError(
            f"{len(sequences)} skeleton sequences but {len(objects)} object tracks; "
            "give one object array per sequence."
        )
    return [Scene(s, o) for s, o in zip(sequences, objects, strict=True)]


def _unpack_scene(scene, i):
    if isinstance(scene, np.ndarray) or not isinstance(scene, (tuple, list)) or len(scene) != 2:
        raise TypeError(
            f"Scene {i} is a {type(scene).__name__}, not a (skeleton, objects) pair; "
            "a collection of scenes is a list of pairs (see sksom.objects.make_scenes)."
        )
    return scene


def _as_object_track(objects, i, n_frames):
    try:
        track = np.asarray(objects, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise type(exc)(f"Scene {i}: objects cannot be read as a float array: {exc}") from exc
    if track.ndim != 3 or track.shape[2] != 3:
        raise ValueError(
            f"Scene {i}: objects have shape {track.shape}; expected (n_frames, n_objects, 3)."
        )
    if track.shape[0] != n_frames:
        raise ValueError(
            f"Scene {i}: objects have {track.shape[0]} frames but the skeleton has {n_frames}."
        )
    if np.isinf(track).any():
        raise ValueError(f"Scene {i}: object positions contain inf; mark missing ones with NaN.")
    return track


def check_scenes(X, *, n_joints=None):
    """Validate a collection of scenes and split it into skeletons and object tracks.

    Parameters
    ----------
    X : list of (skeleton, objects) pairs
        Scenes, see :class:`Scene`.
    n_joints : int, default=None
        Required number of joints of every skeleton frame.

    Returns
    -------
    skeletons : list of ndarray of shape (T_i, n_joints, 3)
        The skeleton sequences (lost-tracking frames kept as they are).
    objects : list of ndarray of shape (T_i, K_i, 3)
        Float64 object tracks, NaN where an object was not seen.

    Raises
    ------
    TypeError, ValueError
        Naming the scene and the problem.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.objects import check_scenes
    >>> skeletons, objects = check_scenes([(np.zeros((3, 20, 3)), np.zeros((3, 2, 3)))])
    >>> skeletons[0].shape, objects[0].shape
    ((3, 20, 3), (3, 2, 3))
    >>> check_scenes([(np.zeros((3, 20, 3)), np.zeros((4, 2, 3)))])
    Traceback (most recent call last):
    ...
    ValueError: Scene 0: objects have 4 frames but the skeleton has 3.
    """
    if isinstance(X, np.ndarray) or not isinstance(X, (list, tuple)):
        raise TypeError(
            f"Expected a list of (skeleton, objects) scenes, got {type(X).__name__}; "
            "see sksom.objects.make_scenes."
        )
    if len(X) == 0:
        raise ValueError("X contains no scenes; at least one is needed.")
    pairs = [_unpack_scene(scene, i) for i, scene in enumerate(X)]
    # Lost skeleton frames are all-zero (or NaN); the object path repairs them.
    skeletons = check_sequences(
        [skeleton for skeleton, _ in pairs],
        ensure_frame_ndim=2,
        ensure_finite=False,
        frame_shape=None if n_joints is None else (n_joints, 3),
    )
    objects = [
        _as_object_track(track, i, len(skeleton))
        for i, ((_, track), skeleton) in enumerate(zip(pairs, skeletons, strict=True))
    ]
    return skeletons, objects
