"""
====================================================================
Figures of docs/preprocessing.md: the ego-centred frame and dynamics
====================================================================

Run::

    SKSOM_DATA=/path/to/data python examples/plot_preprocessing.py [--out FOLDER]

Writes ``preprocessing_ego.png`` and ``preprocessing_dynamics.png`` to FOLDER
(default ``sksom-output/examples``); ``--out docs/images`` regenerates the
documentation's figures, which are drawn from the real MSR-Action3D data. Without
``SKSOM_DATA`` the same figures are drawn from the built-in generated actions.
"""

import argparse
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from sksom.datasets import load_msr_action3d, make_skeleton_actions  # noqa: E402
from sksom.preprocessing import DynamicsAugmenter, EgoCentricTransformer  # noqa: E402

COLOURS = ["tab:blue", "tab:orange", "tab:green"]


def draw_skeleton(ax, frame, layout, colour, label):
    for parent, child in layout.bones:
        ax.plot(*frame[[parent, child]].T, color=colour, lw=2)
    ax.scatter(*frame.T, color=colour, s=8, label=label)


def plot_ego(data, folder):
    """Three actors' first frames in the sensor's frame and in the two ego frames."""
    chosen = [np.flatnonzero(data.subject == s)[0] for s in (1, 5, 8)]
    frames = [data.sequences[i][:1] for i in chosen]
    # The third actor as seen by a sensor standing elsewhere (turned 50° about the vertical).
    turn = Rotation.from_euler("y", 50, degrees=True).as_matrix()
    frames[2] = frames[2] @ turn.T + np.array([0.8, 0.0, 0.5])
    labels = [f"subject {data.subject[i]}" for i in chosen]
    labels[2] += ", sensor moved"
    robust = EgoCentricTransformer(method="robust").fit_transform(frames)
    thesis = EgoCentricTransformer(method="thesis").fit_transform(frames)
    views = [
        ("sensor frame (x, z depth, y up)", frames, (0, 2, 1)),
        ("ego frame, robust", robust, (0, 1, 2)),
        ("ego frame, thesis (default)", thesis, (0, 1, 2)),
    ]
    fig = plt.figure(figsize=(13, 4.6))
    for k, (title, shown, order) in enumerate(views):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        for frame, colour, label in zip(shown, COLOURS, labels):
            draw_skeleton(ax, frame[0][:, order], data.layout, colour, label)
        ax.set_title(title)
        names = "xzy" if k == 0 else "XYZ"
        ax.set_xlabel(names[0]), ax.set_ylabel(names[1]), ax.set_zlabel(names[2])
        ax.set_box_aspect(np.ptp(np.concatenate([f[0][:, order] for f in shown]), axis=0))
        ax.view_init(elev=15, azim=-60)
        ax.tick_params(labelsize=7)
    fig.axes[0].legend(loc="upper left", fontsize=8)
    fig.suptitle(f"{data.name}, action 1 (high arm wave), first frame of three actors")
    fig.tight_layout()
    fig.savefig(folder / "preprocessing_ego.png", dpi=110)


def plot_dynamics(data, folder):
    """Height of the left hand in the ego frame, its velocity and acceleration."""
    sequence = data.sequences[0]
    hand = data.layout.index("left_hand")
    ego = EgoCentricTransformer().fit_transform([sequence])
    options = [
        ("central differences", {}),
        ("Savitzky-Golay, window 7", {"window_length": 7, "polyorder": 2}),
    ]
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.5), sharex=True)
    t = np.arange(len(sequence)) / data.frame_rate
    for name, kwargs in options:
        out = DynamicsAugmenter(frame_rate=data.frame_rate, **kwargs).fit_transform(ego)[0]
        for row, (ax, unit) in enumerate(zip(axes, ("m", "m/s", "m/s²"))):
            ax.plot(t, out[:, hand, 3 * row + 2], label=name)
            ax.set_ylabel(f"{('z', 'vz', 'az')[row]} ({unit})")
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"Left hand height in the ego frame and its dynamics ({data.ids[0]})")
    fig.tight_layout()
    fig.savefig(folder / "preprocessing_dynamics.png", dpi=110)


def high_arm_waves():
    """Action 1 of MSR-Action3D where SKSOM_DATA points at it, else the generated one."""
    if os.environ.get("SKSOM_DATA"):
        data = load_msr_action3d(actions=[1])
        data.name = "MSR-Action3D"
    else:
        print("SKSOM_DATA is not set: drawing the built-in generated actions instead")
        data = make_skeleton_actions(actions=[1], lost_tracking=0, random_state=0)
        data.name = "generated data"
    return data


def main():
    parser = argparse.ArgumentParser(description="Figures of the ego-centred frame and dynamics")
    parser.add_argument("--out", type=Path, default=Path("sksom-output/examples"))
    out = parser.parse_known_args()[0].out  # known args: sphinx-gallery runs it with its own
    data = high_arm_waves()
    out.mkdir(parents=True, exist_ok=True)
    plot_ego(data, out)
    plot_dynamics(data, out)
    print(f"figures written to {out}/preprocessing_ego.png and preprocessing_dynamics.png")


if __name__ == "__main__":
    main()
