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


def _smoothed(path, window):
    """A moving average of the path's points over ``window`` frames (shorter at the ends)."""
    if window <= 1 or len(path) < 3:
        return path.astype(float)
    kernel = np.ones(min(window, len(path)))
    counts = np.convolve(np.ones(len(path)), kernel, mode="same")
    return np.column_stack([np.convolve(c, kernel, mode="same") / counts for c in path.T])


def plot_trajectory(pipeline, sequence, *, step="first", ax=None, title="", smooth=5):
    """One action's path of winners drawn on the U-matrix of the first map.

    The winners of consecutive frames can lie far apart on the map; the path
    is drawn smoothed (a moving average of ``smooth`` frames), coloured by
    time with arrows along it and a colour bar of frames, over the faint
    winners themselves.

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
    smooth : int, default=5
        Frames of the moving average; 1 draws the winners' path as it is.

    Returns
    -------
    ax : matplotlib Axes
    """
    from matplotlib.collections import LineCollection

    before, som = _split_at(pipeline, step)
    frames = before.transform([sequence])
    winners = som.unit_coordinates_[np.asarray(som.predict(frames)[0]).astype(int)]
    path = _smoothed(winners, smooth)
    time = np.arange(len(path))
    ax = _axes(ax, (8, 6.5))
    image = ax.imshow(som.umatrix(), cmap="bone_r", origin="upper")
    ax.figure.colorbar(image, ax=ax, shrink=0.8, label="U-matrix (mean distance to neighbours)")
    ax.scatter(winners[:, 1], winners[:, 0], s=16, color="white", edgecolor="k", lw=0.5,
               zorder=2, label="winner of a frame")  # fmt: skip
    points = path[:, ::-1]  # (column, row): x, y
    line = LineCollection(np.stack([points[:-1], points[1:]], axis=1), cmap="plasma", lw=2.5,
                          zorder=3)  # fmt: skip
    line.set_array(time[:-1])
    ax.add_collection(line)
    ax.figure.colorbar(line, ax=ax, shrink=0.8, label="frame (time along the path)")
    _arrows(ax, points, line)
    ax.plot(*points[0], "o", ms=10, mfc="none", mec="tab:green", mew=2, label="start", zorder=4)
    ax.plot(*points[-1], "s", ms=10, mfc="none", mec="tab:blue", mew=2, label="end", zorder=4)
    ax.legend(loc="upper right", fontsize="small")
    smoothing = f"\nsmoothed over {smooth} frames, on the U-matrix" if smooth > 1 else ""
    ax.set_title(f"First map: the path of winners{' — ' + title if title else ''}{smoothing}")
    ax.set_xlabel("column")
    ax.set_ylabel("row")
    return ax


def _arrows(ax, points, line, n_arrows=8):
    """Arrowheads along the path, in its colour, showing which way time runs."""
    steps = np.diff(points, axis=0)
    moving = np.flatnonzero(np.hypot(*steps.T) > 1e-9)
    for i in moving[np.linspace(0, len(moving) - 1, min(n_arrows, len(moving))).astype(int)]:
        ax.annotate("", xy=points[i + 1], xytext=points[i], zorder=4,
                    arrowprops={"arrowstyle": "-|>", "color": line.cmap(line.norm(i)),
                                "lw": 0, "mutation_scale": 16})  # fmt: skip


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
    ax.set_xlabel("column")
    ax.set_ylabel("row")
    legend = ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize="x-small",
                       title="class")  # fmt: skip
    for handle in legend.legend_handles:
        handle.set_sizes([40])
    return ax
