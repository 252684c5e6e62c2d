"""
=============================================
Skeletons of the built-in generated actions
=============================================

:func:`sksom.datasets.make_skeleton_actions` poses a kinematic 20-joint body
(the MSR-Action3D layout) along joint-angle trajectories. This example draws,
for a few actions, snapshots of one sequence as the sensor sees it from the
front (x to the right, y up), the path of both hands in colour, and, in the
bottom row, the same action by another subject under another camera pose.

Run ``python examples/plot_generated_actions.py [--out FOLDER]``: it writes
``generated_actions.png`` to FOLDER (default ``sksom-output/examples``).
matplotlib comes with the ``plot`` extra: ``pip install sksom[plot]``.
"""

import argparse
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from sksom.datasets import make_skeleton_actions

ACTIONS = [1, 2, 5, 9, 10, 11, 13, 15, 16, 19]
N_SNAPSHOTS = 5

data = make_skeleton_actions(
    n_subjects=2, n_repetitions=1, actions=ACTIONS, lost_tracking=0, random_state=0
)
layout = data.layout
hands = layout.indices("hands")

fig, axes = plt.subplots(2, len(ACTIONS), figsize=(2.0 * len(ACTIONS), 5.5), sharey="row")
for column, action in enumerate(ACTIONS):
    for row, subject in enumerate((1, 2)):
        ax = axes[row, column]
        (index,) = np.flatnonzero((data.target == action) & (data.subject == subject))
        skeletons = data.sequences[index]
        snapshots = np.linspace(0, len(skeletons) - 1, N_SNAPSHOTS).round().astype(int)
        for k, frame in enumerate(snapshots):
            shade = str(0.75 - 0.7 * k / (N_SNAPSHOTS - 1))
            for parent, child in layout.bones:
                ax.plot(*skeletons[frame][[parent, child], :2].T, color=shade, lw=1)
        for hand, colour in zip(hands, ("tab:red", "tab:blue"), strict=True):
            ax.plot(*skeletons[:, hand, :2].T, color=colour, lw=1.5)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_title(f"{data.action_names[action]}\n{data.ids[index]}", fontsize=8)
axes[0, 0].set_ylabel("y (m), subject 1")
axes[1, 0].set_ylabel("y (m), subject 2")
fig.suptitle("Generated actions: snapshots from light to dark; left hand red, right blue")
fig.tight_layout()

parser = argparse.ArgumentParser(description="Skeletons of the built-in generated actions")
parser.add_argument("--out", type=Path, default=Path("sksom-output/examples"))
out = parser.parse_known_args()[0].out  # known args: sphinx-gallery runs it with its own
out.mkdir(parents=True, exist_ok=True)
fig.savefig(out / "generated_actions.png", dpi=90)
print(f"figure written to {out / 'generated_actions.png'}")
