"""Figures of evaluation results (matplotlib, from the ``plot`` extra)."""

import numpy as np

__all__ = ["plot_confusion_matrix", "plot_per_class_accuracy", "plot_stream_segments"]


def _axes(ax, figsize):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=figsize, layout="constrained")[1]


def _label_names(labels, names):
    names = names or {}
    return [f"{label} {names.get(int(label), '')}".strip() for label in labels]


def _wrapped(text, width=16):
    import textwrap

    return "\n".join(textwrap.wrap(text, width)) or text


def plot_per_class_accuracy(results, *, action_names=None, ax=None):
    """Every model's per-class accuracy, side by side: a classes × models heat map.

    Each cell holds the class's accuracy (recall) under one model, written
    in it; a column is a model, its mean accuracy in parentheses after its name.

    Parameters
    ----------
    results : list of ModelResult
        From :func:`~sksom.evaluation.compare_models` (same labels for all).
    action_names : dict, default=None
        Name of every class label, for the tick labels.
    ax : matplotlib Axes, default=None
        Where to draw; a new figure by default.

    Returns
    -------
    ax : matplotlib Axes

    See Also
    --------
    compare_models : The cross-validated results this draws.
    plot_confusion_matrix : One result's confusions, class against class.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.evaluation import ModelResult, plot_per_class_accuracy
    >>> results = [ModelResult(name, accuracy=np.array([0.7]), labels=np.array([1, 2]),
    ...                        confusion=np.array(confusion))
    ...            for name, confusion in [("a", [[9, 1], [4, 4]]), ("b", [[7, 3], [0, 8]])]]
    >>> ax = plot_per_class_accuracy(results, action_names={1: "wave", 2: "clap"})
    >>> ax.images[0].get_array().shape, ax.get_title()
    ((2, 2), 'Accuracy of every class (recall), per model')
    """
    labels = results[0].labels
    matrix = np.column_stack([result.per_class_accuracy for result in results])
    ax = _axes(ax, (2.5 + 1.3 * len(results), 1.5 + 0.32 * len(labels)))
    image = ax.imshow(matrix, cmap="viridis", vmin=0, vmax=1, aspect="auto")
    for (row, column), value in np.ndenumerate(matrix):
        ax.text(column, row, f"{value:.2f}", ha="center", va="center", fontsize="x-small",
                color="black" if value > 0.5 else "white")  # fmt: skip
    names = [_wrapped(f"{r.name} ({r.accuracy.mean():.2f})") for r in results]
    ax.set_xticks(range(len(results)), names, fontsize="small")
    ax.xaxis.tick_top()
    ax.set_yticks(range(len(labels)), _label_names(labels, action_names), fontsize="small")
    ax.set_xlabel("model (mean accuracy)")
    ax.xaxis.set_label_position("top")
    ax.set_ylabel("true class")
    ax.set_title("Accuracy of every class (recall), per model")
    ax.figure.colorbar(image, ax=ax, shrink=0.8, label="fraction of the class recognised")
    return ax


def plot_confusion_matrix(result, *, action_names=None, ax=None, normalize=True):
    """The confusion matrix of one model, summed over splits.

    Parameters
    ----------
    result : ModelResult
        From :func:`~sksom.evaluation.compare_models`.
    action_names : dict, default=None
        Name of every class label, for the tick labels.
    ax : matplotlib Axes, default=None
        Where to draw; a new figure by default.
    normalize : bool, default=True
        Show each row as fractions of its true class.

    Returns
    -------
    ax : matplotlib Axes
    """
    matrix = result.confusion.astype(float)
    if normalize:
        totals = matrix.sum(axis=1, keepdims=True)
        matrix = np.divide(matrix, totals, out=np.zeros_like(matrix), where=totals > 0)
    ax = _axes(ax, (7, 6))
    image = ax.imshow(matrix, cmap="Blues", vmin=0, vmax=1 if normalize else None)
    names = _label_names(result.labels, action_names)
    ax.set_xticks(range(len(names)), names, rotation=60, ha="right", fontsize="small")
    ax.set_yticks(range(len(names)), names, fontsize="small")
    ax.set_xlabel("predicted class")
    ax.set_ylabel("true class")
    ax.set_title(f"Confusion matrix of the {result.name} (accuracy {result.accuracy.mean():.3f})")
    ax.figure.colorbar(image, ax=ax, shrink=0.8,
                       label="fraction of the true class" if normalize else "sequences")  # fmt: skip
    return ax


def _runs(labels):
    """``(start, stop, label)`` of every run of equal labels."""
    labels = np.asarray(labels, dtype=object)
    if labels.size == 0:
        return []
    changes = np.flatnonzero(labels[1:] != labels[:-1]) + 1
    starts = np.concatenate([[0], changes])
    stops = np.concatenate([changes, [labels.size]])
    return [(int(a), int(b), labels[a]) for a, b in zip(starts, stops, strict=True)]


def plot_stream_segments(rows, *, frame_rate=15.0, action_names=None, background=-1, ax=None,
                         title="True and recognised actions over time"):  # fmt: skip
    """A stream's label of every frame over time, one row per labelling: true, recognised, ...

    Every action gets its colour, the same in every row and named in the key;
    background frames (``background``, "no action") are left white, so that a
    row reads as the segments it holds.

    Parameters
    ----------
    rows : dict of str to array-like of shape (n_frames,)
        Name of each row (``"true"``, ``"recognised"``, ``"shown online"``)
        and the label of every frame in it.
    frame_rate : float, default=15.0
        Frames per second, for the time axis.
    action_names : dict, default=None
        Name of every class label, for the key.
    background : object, default=-1
        The label of frames with no action.
    ax : matplotlib Axes, default=None
        Where to draw; a new figure by default.
    title : str, default="True and recognised actions over time"
        The axes' title.

    Returns
    -------
    ax : matplotlib Axes

    See Also
    --------
    sksom.online.segment : The labels of a recognizer over a recorded stream.
    sksom.online.segment_f1 : The score of its segments against the true ones.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.evaluation import plot_stream_segments
    >>> true = np.array([-1] * 10 + [3] * 20 + [-1] * 5 + [7] * 15)
    >>> recognised = np.array([-1] * 12 + [3] * 20 + [-1] * 5 + [7] * 13)
    >>> ax = plot_stream_segments({"true": true, "recognised": recognised},
    ...                           action_names={3: "hammer", 7: "draw x"})
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['3 hammer', '7 draw x', 'no action']
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    runs = {name: _runs(labels) for name, labels in rows.items()}
    classes = sorted({label for r in runs.values() for *_, label in r if label != background})
    # tab10's colours are the most distinct; tab20 pairs them with lighter ones for more.
    colours = plt.get_cmap("tab10" if len(classes) <= 10 else "tab20")
    colour = {label: colours(k) for k, label in enumerate(classes)}
    ax = _axes(ax, (9, 2.4 + 0.5 * len(rows)))
    for y, row_runs in enumerate(runs.values()):
        spans = [(a / frame_rate, (b - a) / frame_rate, label) for a, b, label in row_runs
                 if label != background]  # fmt: skip
        ax.broken_barh([(a, w) for a, w, _ in spans], (y - 0.4, 0.8),
                       facecolors=[colour[label] for *_, label in spans], edgecolor="k", lw=0.3)  # fmt: skip
    n_frames = max((len(labels) for labels in rows.values()), default=0)
    ax.set_xlim(0, max(n_frames, 1) / frame_rate)
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_yticks(range(len(rows)), list(rows))
    ax.set_xlabel("time (s)")
    ax.set_title(title)
    handles = [Patch(color=colour[label], label=name) for label, name
               in zip(classes, _label_names(classes, action_names), strict=True)]  # fmt: skip
    handles.append(Patch(facecolor="white", edgecolor="k", lw=0.3, label="no action"))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.12 - 0.25 / len(rows)),
              ncol=min(len(handles), 6), fontsize="small", title="action")  # fmt: skip
    return ax
