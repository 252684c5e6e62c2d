"""Figures of a fitted hierarchy's maps: trajectories on the first map, classes on the second."""

import numpy as np

from ._plots import _axes

__all__ = ["plot_class_hits", "plot_trajectory"]


def _split_at(pipeline, step):
    names = [name for name, _ in pipeline.steps]
    if step not in names:
        raise ValueError(f"The pipeline has no step {step!r}; its steps are {names}.")
    index = names.index(step)
    return pipeline[:index], pipeline.steps[index][1]


def plot_trajectory(pipeline, sequence, *, step="first", ax=None, title=""):
    """One action's path of winners drawn on the U-matrix of the first map.

    Parameters
    ----------
    pipeline : fitted Pipeline
        A hierarchy such as :func:`~sksom.pipelines.make_action_pipeline` builds.
    sequence : ndarray of shape (T, n_joints, 3)
        A raw skeleton sequence.
    step : str, default="first"
        Name of the map step.
    ax : matplotlib Axes, default=None
        Where to draw; a new figure by default.
    title : str, default=""
        Added to the axes' title.

    Returns
    -------
    ax : matplotlib Axes
    """
    before, som = _split_at(pipeline, step)
    frames = before.transform([sequence])
    path = som.unit_coordinates_[np.asarray(som.predict(frames)[0]).astype(int)]
    ax = _axes(ax, (7, 6))
    image = ax.imshow(som.umatrix(), cmap="bone_r", origin="upper")
    ax.figure.colorbar(image, ax=ax, shrink=0.8, label="U-matrix (mean distance to neighbours)")
    ax.plot(path[:, 1], path[:, 0], "-", color="tab:red", lw=1.5, alpha=0.8)
    ax.scatter(path[:, 1], path[:, 0], c=np.arange(len(path)), cmap="autumn", s=18, zorder=3)
    ax.plot(path[0, 1], path[0, 0], "o", ms=10, mfc="none", mec="tab:green", mew=2, label="start")
    ax.plot(path[-1, 1], path[-1, 0], "s", ms=10, mfc="none", mec="tab:blue", mew=2, label="end")
    ax.legend(loc="upper right", fontsize="small")
    ax.set_title(f"First map: the trajectory of winners{' — ' + title if title else ''}")
    ax.set_xlabel("column")
    ax.set_ylabel("row")
    return ax


def plot_class_hits(pipeline, sequences, target, *, step="second", ax=None, action_names=None):
    """The second map's units coloured by the class of the actions they win.

    Each unit shows the majority class of the training sequences it wins
    (colour) and how many it wins (marker size); grey dots are units that
    win none.

    Parameters
    ----------
    pipeline : fitted Pipeline
        A hierarchy such as :func:`~sksom.pipelines.make_action_pipeline` builds.
    sequences : list of ndarray
        Raw skeleton sequences.
    target : array-like of shape (n_sequences,)
        Their classes.
    step : str, default="second"
        Name of the map step.
    ax : matplotlib Axes, default=None
        Where to draw; a new figure by default.
    action_names : dict, default=None
        Name of every class label, for the legend.

    Returns
    -------
    ax : matplotlib Axes
    """
    import matplotlib.pyplot as plt

    before, som = _split_at(pipeline, step)
    winners = np.asarray(som.predict(before.transform(sequences))).astype(int).ravel()
    target = np.asarray(target)
    classes = np.unique(target)
    votes = np.zeros((som.n_units_, len(classes)), dtype=int)
    np.add.at(votes, (winners, np.searchsorted(classes, target)), 1)
    hits = votes.sum(axis=1)
    ax = _axes(ax, (8, 7))
    coords = som.unit_coordinates_
    colours = plt.get_cmap("tab20", len(classes))
    ax.scatter(coords[hits == 0, 1], coords[hits == 0, 0], s=6, color="lightgrey")
    names = action_names or {}
    for k, label in enumerate(classes):
        mine = (hits > 0) & (np.argmax(votes, axis=1) == k)
        if mine.any():
            ax.scatter(coords[mine, 1], coords[mine, 0], s=30 + 25 * hits[mine], color=colours(k),
                       label=f"{label} {names.get(int(label), '')}".strip(), edgecolor="k", lw=0.3)  # fmt: skip
    ax.invert_yaxis()
    ax.set_aspect("equal")
    ax.set_title("Second map: the class each unit wins (size: number of actions)")
    legend = ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize="x-small")
    for handle in legend.legend_handles:
        handle.set_sizes([40])
    return ax
