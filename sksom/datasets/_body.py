"""A kinematic 20-joint body in the MSR-Action3D layout, posed by joint angles.

The body frame has its origin at the hip centre, ``X`` towards the joints the
dataset calls "left", ``Y`` up and ``Z`` forward (the way the subject faces).
Every joint carries a local rotation made of four angles (in degrees), applied
to the bones below it::

    R = Ry(yaw) @ Rx(pitch) @ Rz(roll) @ Ry(twist)

Angles are anatomical: joints of the "right" side mirror those of the "left"
side, so the same angles pose both sides symmetrically. Positive ``pitch``
bends the trunk forward and, for shoulders and hips, lowers a limb backwards
(use :func:`limb` for the usual elevation / azimuth / flexion).
"""

import numpy as np

from ..skeleton import get_layout

__all__ = [
    "CHANNELS",
    "LAYOUT",
    "LEFT_COUNTERPART",
    "forward_kinematics",
    "limb",
    "mirror",
    "sample_bone_lengths",
]

LAYOUT = get_layout("msr_action3d")
CHANNELS = ("yaw", "pitch", "roll", "twist")

# Mean length (metres) of the bone from each joint's parent to the joint, and
# its direction in the body frame at rest. Both are read off the real
# MSR-Action3D recordings (per-subject medians), "left" side only: the right
# side mirrors it. The Kinect tracker puts the hip centre behind the spine, so
# the spine-to-neck bone leans forward.
_LEFT_BONES = {
    "spine": (0.21, (0.0, 1.0, -0.05)),
    "left_hip": (0.22, (0.86, -0.02, 0.5)),
    "neck": (0.28, (0.0, 1.0, 0.7)),
    "left_shoulder": (0.22, (0.82, -0.25, -0.5)),
    "head": (0.24, (0.0, 1.0, 0.0)),
    "left_elbow": (0.27, (0.25, -1.0, 0.1)),
    "left_wrist": (0.29, (-0.05, -1.0, 0.3)),
    "left_hand": (0.07, (-0.1, -1.0, 0.15)),
    "left_knee": (0.55, (-0.12, -1.0, -0.06)),
    "left_ankle": (0.42, (0.0, -1.0, -0.18)),
    "left_foot": (0.17, (0.05, -0.25, 1.0)),
}
_FEET = [LAYOUT.index(j) for j in ("left_ankle", "right_ankle", "left_foot", "right_foot")]


def _mirrored_name(joint):
    if joint.startswith("left_"):
        return "right_" + joint[5:]
    if joint.startswith("right_"):
        return "left_" + joint[6:]
    return joint


LEFT_COUNTERPART = np.array(
    [LAYOUT.index(_mirrored_name(j)) if j.startswith("right_") else i
     for i, j in enumerate(LAYOUT.joints)]
)  # fmt: skip
"""For every joint, the index of its left-side counterpart (itself if not on the right)."""


def _rest_bones():
    """Mean bone lengths ``(J,)`` and unit rest directions ``(J, 3)``; zero at the root."""
    lengths = np.zeros(LAYOUT.n_joints)
    directions = np.zeros((LAYOUT.n_joints, 3))
    for joint, (length, direction) in _LEFT_BONES.items():
        direction = np.asarray(direction) / np.linalg.norm(direction)
        lengths[LAYOUT.index(joint)] = length
        directions[LAYOUT.index(joint)] = direction
        if joint.startswith("left_"):
            lengths[LAYOUT.index(_mirrored_name(joint))] = length
            directions[LAYOUT.index(_mirrored_name(joint))] = direction * (-1.0, 1.0, 1.0)
    return lengths, directions


MEAN_BONE_LENGTHS, REST_DIRECTIONS = _rest_bones()

# Mirroring a pose through the body's X = 0 plane keeps pitch and flips the
# other angles; right-side joints store anatomical angles, so flip them in FK.
_ANATOMICAL_SIGNS = np.where(
    np.array([j.startswith("right_") for j in LAYOUT.joints])[:, None],
    np.array([-1.0, 1.0, -1.0, -1.0]),
    1.0,
)


def mirror(pose):
    """The same pose on the other side: ``left_*`` channels become ``right_*``.

    Parameters
    ----------
    pose : dict
        Maps ``(joint, channel)`` to angles. Angles are anatomical, so a
        mirrored pose keeps its values.
    """
    return {(_mirrored_name(joint), channel): v for (joint, channel), v in pose.items()}


def limb(side, kind, *, elevation=None, azimuth=None, flexion=None, twist=None):
    """Pose of one arm or leg as ``(joint, channel)`` angles in degrees.

    Only the angles given appear in the pose.

    Parameters
    ----------
    side : {"left", "right"}
    kind : {"arm", "leg"}
    elevation : float or ndarray, optional
        Raise of the upper limb from hanging down: 90 points it forward
        (azimuth 0) or outwards (azimuth 90), 180 straight up.
    azimuth : float or ndarray, optional
        Swing about the vertical axis, positive outwards.
    flexion : float or ndarray, optional
        Elbow flexion (forearm forward / up) or knee flexion (shin backward).
    twist : float or ndarray, optional
        Rotation of the upper limb about its own axis.
    """
    upper, middle, flexion_sign = {
        "arm": ("shoulder", "elbow", -1.0),
        "leg": ("hip", "knee", 1.0),
    }[kind]
    channels = {
        (f"{side}_{upper}", "yaw"): (azimuth, 1.0),
        (f"{side}_{upper}", "pitch"): (elevation, -1.0),
        (f"{side}_{upper}", "twist"): (twist, 1.0),
        (f"{side}_{middle}", "pitch"): (flexion, flexion_sign),
    }
    return {key: sign * np.asarray(v) for key, (v, sign) in channels.items() if v is not None}


_AXES = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}
_HAS_CHILDREN = frozenset(LAYOUT.parents) - {-1}


def _turned(orientation, angle, axis):
    """``orientation @ R(axis, angle)`` for ``(n, 3, 3)`` orientations, ``(n,)`` degrees.

    A rotation about one local axis only mixes two columns, so no rotation
    matrix is built.
    """
    i, k = _AXES[axis]
    c, s = np.cos(np.radians(angle))[:, None], np.sin(np.radians(angle))[:, None]
    turned = np.array(orientation)
    turned[:, :, i] = c * orientation[:, :, i] + s * orientation[:, :, k]
    turned[:, :, k] = c * orientation[:, :, k] - s * orientation[:, :, i]
    return turned


def forward_kinematics(angles, bone_lengths):
    """Joint positions of posed bodies, standing on the floor ``Y = 0``.

    Parameters
    ----------
    angles : ndarray of shape (n_frames, n_joints, 4)
        Anatomical local rotation angles (degrees) of every joint, in
        :data:`CHANNELS` order. Fastest when its frame axis is the last in
        memory, such as ``np.moveaxis(a, -1, 0)`` of a C-ordered
        ``(n_joints, 4, n_frames)`` array ``a``.
    bone_lengths : ndarray of shape (n_frames, n_joints)
        Length of the bone from each joint's parent (ignored at the root).

    Returns
    -------
    positions : ndarray of shape (n_frames, n_joints, 3)
        Body-frame positions, shifted up or down so that the lowest ankle or
        foot joint of each frame touches the floor (the supporting foot stays
        on the ground when the other one kicks, knees bend or the trunk bends).
    """
    # Joint-major views: every per-joint slice below is contiguous.
    angles = np.moveaxis(angles, 0, -1) * _ANATOMICAL_SIGNS[..., None]
    bone_lengths = np.moveaxis(bone_lengths, 0, -1)
    n_frames = angles.shape[-1]
    positions, orientation = {}, {-1: np.broadcast_to(np.eye(3), (n_frames, 3, 3))}
    for j in LAYOUT.topological_order():
        parent = LAYOUT.parents[j]
        if parent < 0:
            positions[j] = np.zeros((n_frames, 3))
        else:
            bone = np.einsum("nab,b->na", orientation[parent], REST_DIRECTIONS[j])
            positions[j] = positions[parent] + bone * bone_lengths[j, :, None]
        # R = Ry(yaw) Rx(pitch) Rz(roll) Ry(twist), applied factor by factor;
        # leaves and angles that stay zero (most, in most actions) cost nothing.
        orientation[j] = orientation[parent]
        if j in _HAS_CHILDREN:
            for angle, axis in zip(angles[j], "yxzy", strict=True):
                if np.any(angle):
                    orientation[j] = _turned(orientation[j], angle, axis)
    positions = np.stack([positions[j] for j in range(LAYOUT.n_joints)], axis=1)
    positions[..., 1] -= positions[:, _FEET, 1].min(axis=1, keepdims=True)
    return positions


def sample_bone_lengths(n_subjects, random_state, *, variation=1.0):
    """Bone lengths ``(n_subjects, n_joints)`` of random, left-right symmetric bodies.

    Each subject gets an overall size (5% standard deviation) and, per bone
    (the same for both sides), its own proportion (another 5%), both scaled
    by ``variation``.
    """
    size = 1.0 + 0.05 * variation * random_state.standard_normal((n_subjects, 1))
    proportions = 1.0 + 0.05 * variation * random_state.standard_normal(
        (n_subjects, LAYOUT.n_joints)
    )
    factors = np.clip(size * proportions[:, LEFT_COUNTERPART], 0.6, 1.4)
    return factors * MEAN_BONE_LENGTHS
