"""Small synthetic skeleton sequences in the MSR-Action3D layout for the tests."""

import numpy as np
from scipy.spatial.transform import Rotation

from sksom.skeleton import get_layout

MSR = get_layout("msr_action3d")

# A standing body facing -z, metres, y up; joints in MSR-Action3D order.
STANDING = np.array(
    [
        [-0.18, 0.45, 0.00], [0.18, 0.45, 0.00], [0.00, 0.50, 0.00], [0.00, 0.25, 0.04],
        [-0.12, 0.00, 0.00], [0.12, 0.00, 0.00], [0.00, 0.02, 0.05], [-0.22, 0.18, 0.00],
        [0.22, 0.18, 0.00], [-0.24, -0.05, 0.00], [0.24, -0.05, 0.00], [-0.25, -0.12, 0.00],
        [0.25, -0.12, 0.00], [-0.12, -0.45, 0.00], [0.12, -0.45, 0.00], [-0.12, -0.85, 0.00],
        [0.12, -0.85, 0.00], [-0.12, -0.90, -0.08], [0.12, -0.90, -0.08], [0.00, 0.70, 0.00],
    ]
)  # fmt: skip

LEFT_ARM = MSR.indices("left_arm")


def waving_sequence(rng, n_frames):
    """A body that waves its left arm, with sensor noise, somewhere in front of a sensor."""
    t = np.arange(n_frames)[:, None]
    frames = np.repeat(STANDING[None], n_frames, axis=0)
    swing = 0.15 * np.sin(0.4 * t + rng.uniform(0, 2 * np.pi))
    frames[:, LEFT_ARM[1:], 1] += swing * np.arange(1, 4)
    frames += rng.normal(scale=0.005, size=frames.shape)
    turn = Rotation.from_euler("y", rng.uniform(-60, 60), degrees=True).as_matrix()
    return frames @ turn.T + np.array([rng.uniform(-0.5, 0.5), 0.0, rng.uniform(2, 3)])


def waving_sequences(n_sequences=4, *, seed=0, min_frames=3, max_frames=12):
    rng = np.random.default_rng(seed)
    return [
        waving_sequence(rng, int(rng.integers(min_frames, max_frames + 1)))
        for _ in range(n_sequences)
    ]


def random_rigid_motion(rng):
    """A random rotation matrix and translation vector."""
    return Rotation.random(random_state=rng).as_matrix(), rng.normal(scale=3.0, size=3)


def moved(sequences, rotation, translation):
    return [seq @ rotation.T + translation for seq in sequences]
