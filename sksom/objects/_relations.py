"""Hand–object relations over time: the input of the object path.

For every object of every scene (a *candidate* for the object acted on),
each frame gives the object's position relative to the acting hand, their
distance, the object's and the hand's motion, and the object's displacement
since the first frame. Horizontal directions are measured in a frame turned
with the body (its hips and shoulders, once per scene), so the relations do
not depend on where the camera stands.
"""

from dataclasses import dataclass

import numpy as np

from ..preprocessing import LostTrackingInterpolator
from ..skeleton import get_layout
from ..utils import SequenceBatch, offsets_from_lengths
from ..utils._lost_tracking import forward_fill_lost
from ._scenes import check_scenes

__all__ = ["RELATION_FEATURES", "hand_object_relations"]

RELATION_FEATURES = (
    "offset_x", "offset_y", "offset_z", "distance",
    "object_velocity_x", "object_velocity_y", "object_velocity_z",
    "hand_velocity_x", "hand_velocity_y", "hand_velocity_z",
    "displacement_x", "displacement_y", "displacement_z",
)  # fmt: skip
"""Names of the relation features of one frame, in order.

``offset``: object minus acting hand; ``distance``: its length;
``object_velocity`` / ``hand_velocity``: change since the previous frame
(0 in the first frame); ``displacement``: object minus its first position.
Vectors are in the body-turned frame: ``x`` lateral, ``y`` up, ``z`` the
horizontal direction perpendicular to them.
"""

DISTANCE = RELATION_FEATURES.index("distance")
DISPLACEMENT = [RELATION_FEATURES.index(f"displacement_{c}") for c in "xyz"]


@dataclass(frozen=True)
class Candidates:
    """Relation sequences of all objects seen in a collection of scenes.

    Attributes
    ----------
    relations : SequenceBatch
        One sequence of :data:`RELATION_FEATURES` frames per candidate.
    scene : ndarray of shape (n_candidates,)
        Scene of every candidate.
    object : ndarray of shape (n_candidates,)
        Index of every candidate among its scene's objects.
    n_scenes : int
        Number of scenes (some may have no candidate).
    """

    relations: SequenceBatch
    scene: np.ndarray
    object: np.ndarray
    n_scenes: int


def _turn_joints(layout):
    """Left and right joints whose differences give the body's lateral direction."""
    pairs = [("left_hip", "right_hip"), ("left_shoulder", "right_shoulder")]
    return [layout.index(a) for a, _ in pairs], [layout.index(b) for _, b in pairs]


def _lateral(frames, joints):
    """Horizontal lateral vector ``(n, 2)`` (x, z) of every skeleton frame."""
    left, right = joints
    return (frames[:, left] - frames[:, right]).sum(axis=1)[:, [0, 2]]


def _unit_turn(lateral):
    """Rows of ``lateral`` ``(n, 2)`` as unit vectors; the camera's x axis where they are 0."""
    norm = np.linalg.norm(lateral, axis=1, keepdims=True)
    return np.divide(lateral, norm, out=np.tile([1.0, 0.0], (len(lateral), 1)), where=norm > 0)


def _body_turn(skeletons, layout):
    """Per scene, the unit horizontal lateral direction ``(n, 2)`` (x, z) of the body."""
    joints = _turn_joints(layout)
    return _unit_turn(np.stack([_lateral(s, joints).mean(axis=0) for s in skeletons]))


def _turned(vectors, turn):
    """Vectors ``(n, ..., 3)`` in the body-turned frame, ``turn`` ``(n, 2)`` per row."""
    shape = turn.shape[:1] + (1,) * (vectors.ndim - 2)
    c, s = turn[:, 0].reshape(shape), turn[:, 1].reshape(shape)
    x, y, z = vectors[..., 0], vectors[..., 1], vectors[..., 2]
    return np.stack([c * x + s * z, y, c * z - s * x], axis=-1)


def _frame_steps(frames, offsets):
    """Differences to the previous frame of the same sequence (0 at the first frame)."""
    steps = np.zeros_like(frames)
    steps[1:] = frames[1:] - frames[:-1]
    steps[offsets[:-1]] = 0.0
    return steps


def _candidate_tracks(objects):
    """Every seen object's track, packed candidate after candidate, and its bookkeeping."""
    tracks, scene, index = [], [], []
    for i, track in enumerate(objects):
        seen = np.flatnonzero(~np.isnan(track).all(axis=(0, 2)))
        tracks.extend(np.moveaxis(track[:, seen], 1, 0))
        scene.extend([i] * len(seen))
        index.extend(seen)
    return tracks, np.asarray(scene, dtype=np.int64), np.asarray(index, dtype=np.int64)


def candidate_relations(skeletons, objects, layout, hands):
    """Relation sequences of every object that is seen at least once.

    ``skeletons`` and ``objects`` are validated lists (see
    :func:`~sksom.objects.check_scenes`). Lost skeleton frames and missed
    object frames are interpolated within their own track first.
    """
    layout = get_layout(layout)
    # Fitted on the scenes it cleans, also at predict: from the tracks only, learning nothing.
    skeletons = LostTrackingInterpolator(layout=layout, pose_model=None).fit_transform(skeletons)
    tracks, scene, index = _candidate_tracks(objects)
    n_features = len(RELATION_FEATURES)
    if not tracks:
        empty = SequenceBatch(np.zeros((0, n_features)), np.zeros(1, dtype=np.int64))
        return Candidates(empty, scene, index, len(skeletons))
    tracks = LostTrackingInterpolator().fit_transform(tracks)
    lengths = np.array([len(t) for t in tracks])
    offsets = offsets_from_lengths(lengths)
    obj = np.concatenate(tracks)
    scene_offsets = offsets_from_lengths([len(s) for s in skeletons])
    frame_of = scene_offsets[np.repeat(scene, lengths)] + (
        np.arange(offsets[-1]) - np.repeat(offsets[:-1], lengths)
    )
    hand_joints = [layout.index(h) for h in hands]
    all_hands = np.concatenate(skeletons)[:, hand_joints][frame_of]
    # The acting hand of a candidate is the one that comes closest to it.
    distances = np.linalg.norm(obj[:, None] - all_hands, axis=2)
    closest = np.minimum.reduceat(distances, offsets[:-1], axis=0)
    acting = np.repeat(np.argmin(closest, axis=1), lengths)
    hand = all_hands[np.arange(len(obj)), acting]
    turn = np.repeat(_body_turn(skeletons, layout)[scene], lengths, axis=0)
    relations = _relation_frames(
        obj, hand, _frame_steps(obj, offsets), _frame_steps(hand, offsets),
        obj - np.repeat(obj[offsets[:-1]], lengths, axis=0), turn,
    )  # fmt: skip
    return Candidates(SequenceBatch(relations, offsets), scene, index, len(skeletons))


def _relation_frames(obj, hand, obj_step, hand_step, displacement, turn):
    """:data:`RELATION_FEATURES` rows from positions, steps and displacements ``(n, 3)``."""
    offset = obj - hand
    return np.concatenate(
        [
            _turned(offset, turn),
            np.linalg.norm(offset, axis=1, keepdims=True),
            _turned(obj_step, turn),
            _turned(hand_step, turn),
            _turned(displacement, turn),
        ],
        axis=1,
    )


def _held(frames, seen, previous):
    """Every object's last seen position in every frame.

    ``frames`` ``(n, K, 3)`` where ``seen`` ``(n, K)``, else the last earlier
    seen one, else ``previous`` ``(K, 3)``, held from before these frames.
    """
    index = np.arange(len(frames))[:, None]
    last = np.maximum.accumulate(np.where(seen, index, -1), axis=0)
    held = frames[np.maximum(last, 0), np.arange(seen.shape[1])]
    held[last < 0] = np.broadcast_to(previous, held.shape)[last < 0]
    return held


class RunningRelations:
    """Relation frames of one scene received frame by frame, each from the frames up to it.

    The causal counterpart of :func:`candidate_relations`: a frame's
    relations are computed once, when it arrives, and never change. The
    body turn is the running mean of the lateral direction so far, an
    object's acting hand the hand that has come closest to it so far, a
    lost skeleton frame holds the last good one and a missed object frame
    the object's last seen position. An object becomes a candidate at the
    first frame where it and a skeleton have been seen; its velocity is 0
    and its displacement measured from there. The work of a frame does not
    depend on the frames before it.

    Parameters
    ----------
    layout : SkeletonLayout
    hands : sequence of str
        Joints that can act.
    n_objects : int
        Objects of the scene.
    """

    def __init__(self, layout, hands, n_objects):
        self._hand_joints = [layout.index(h) for h in hands]
        self._turn_joints = _turn_joints(layout)
        n_hands = len(self._hand_joints)
        self._skeleton = None  # last good skeleton frame
        self._hands = np.zeros((n_hands, 3))  # the hands in the previous frame
        self._lateral = np.zeros(2)  # sum of the lateral directions so far
        self._objects = np.full((n_objects, 3), np.nan)  # last seen positions
        self._first = np.full((n_objects, 3), np.nan)  # positions at the candidates' first frame
        self._closest = np.full((n_objects, n_hands), np.inf)  # closest approach of every hand
        self._active = np.zeros(n_objects, dtype=bool)  # objects that are candidates

    def update(self, skeleton_frames, object_frames):
        """Relations of consecutive new frames.

        Parameters
        ----------
        skeleton_frames : ndarray of shape (n, n_joints, 3)
            Checked frames; all zeros for lost tracking.
        object_frames : ndarray of shape (n, n_objects, 3)
            Checked positions; NaN where an object was not seen.

        Returns
        -------
        relations : ndarray of shape (m, 13)
            One row per candidate and frame, frame after frame (candidates in
            order within a frame).
        frame, candidate : ndarray of int, shape (m,)
            The new frame (0 .. n - 1) and the object of every row.
        """
        n = len(skeleton_frames)
        skeletons, has_skeleton = forward_fill_lost(
            skeleton_frames, np.zeros(n, dtype=np.int64), self._skeleton
        )
        objects = _held(object_frames, ~np.isnan(object_frames).any(axis=2), self._objects)
        active = has_skeleton[:, None] & ~np.isnan(objects).any(axis=2)
        # The turn and the closest approaches so far, frame by frame.
        lateral = _lateral(np.where(has_skeleton[:, None, None], skeletons, 0.0), self._turn_joints)
        lateral_sums = self._lateral + np.cumsum(lateral, axis=0)
        hands = skeletons[:, self._hand_joints]
        distances = np.linalg.norm(objects[:, :, None] - hands[:, None], axis=3)
        distances[~active] = np.inf
        closest = np.minimum(self._closest, np.minimum.accumulate(distances, axis=0))
        acting = np.argmin(closest, axis=2)
        # Each frame's acting hand in this frame and in the frame before.
        before = np.concatenate([self._hands[None], hands[:-1]])
        frame_index = np.arange(n)[:, None]
        hand, hand_before = hands[frame_index, acting], before[frame_index, acting]
        objects_before = np.concatenate([self._objects[None], objects[:-1]])
        was_active = np.concatenate([self._active[None], active[:-1]])
        starts = active & ~was_active
        objects_at_start = objects[np.argmax(starts, axis=0), np.arange(len(self._active))]
        first = np.where(self._active[:, None], self._first, objects_at_start)
        frame, candidate = np.nonzero(active)
        moving = ~starts[frame, candidate, None]
        relations = _relation_frames(
            objects[frame, candidate], hand[frame, candidate],
            np.where(moving, objects[frame, candidate] - objects_before[frame, candidate], 0.0),
            np.where(moving, hand[frame, candidate] - hand_before[frame, candidate], 0.0),
            objects[frame, candidate] - first[candidate],
            _unit_turn(lateral_sums[frame]),
        )  # fmt: skip
        if has_skeleton[-1]:
            self._skeleton, self._hands = skeletons[-1], hands[-1]
        self._lateral, self._objects, self._closest = lateral_sums[-1], objects[-1], closest[-1]
        self._first, self._active = first, active[-1]
        return relations, frame, candidate


def hand_object_relations(X, *, layout="msr_action3d", hands=("left_hand", "right_hand")):
    """Hand–object relation features of every object in every frame of every scene.

    Parameters
    ----------
    X : list of (skeleton, objects) pairs
        Scenes (see :class:`~sksom.objects.Scene`).
    layout : str or SkeletonLayout, default="msr_action3d"
        Layout of the skeletons.
    hands : tuple of str, default=("left_hand", "right_hand")
        Joints (names or roles) that can act; each object is related to the
        one that comes closest to it.

    Returns
    -------
    relations : list of ndarray of shape (T_i, K_i, 13)
        :data:`RELATION_FEATURES` of every object in every frame; all NaN for
        an object never seen in its scene.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.objects import hand_object_relations
    >>> skeleton = np.tile(np.linspace(0, 1, 20)[:, None], (4, 1, 3))
    >>> objects = np.full((4, 2, 3), np.nan)
    >>> objects[:, 0] = skeleton[:, 12] + [0.0, 0.0, 0.1]
    >>> relations = hand_object_relations([(skeleton, objects)])[0]
    >>> relations.shape, float(relations[0, 0, 3].round(3)), bool(np.isnan(relations[:, 1]).all())
    ((4, 2, 13), 0.1, True)
    """
    skeletons, objects = check_scenes(X, n_joints=get_layout(layout).n_joints)
    candidates = candidate_relations(skeletons, objects, layout, hands)
    out = [np.full(track.shape[:2] + (len(RELATION_FEATURES),), np.nan) for track in objects]
    for sequence, i, k in zip(
        candidates.relations.to_list(), candidates.scene, candidates.object, strict=True
    ):
        out[i][:, k] = sequence
    return out
