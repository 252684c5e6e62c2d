"""Figures of evaluation results (matplotlib, from the ``plot`` extra)."""

import numpy as np

__all__ = ["plot_confusion_matrix", "plot_per_class_accuracy"]


def _axes(ax, figsize):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=figsize, layout="constrained")[1]


def _label_names(labels, names):
    names = names or {}
    return [f"{label} {names.get(int(label), '')}".strip() for label in labels]


def plot_per_class_accuracy(results, *, action_names=None, ax=None):
    """Bars of every model's per-class accuracy, side by side.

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
    """
    labels = results[0].labels
    ax = _axes(ax, (max(6, 0.6 * len(labels) * max(1, len(results) / 2)), 4))
    width = 0.8 / len(results)
    positions = np.arange(len(labels))
    for k, result in enumerate(results):
        ax.bar(positions + (k - (len(results) - 1) / 2) * width, result.per_class_accuracy,
               width, label=f"{result.name} ({result.accuracy.mean():.2f})")  # fmt: skip
    ax.set_xticks(positions, _label_names(labels, action_names), rotation=60, ha="right")
    ax.set_ylabel("accuracy (recall)")
    ax.set_ylim(0, 1.05)
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize="small")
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
    ax.set_xlabel("predicted")
    ax.set_ylabel("true")
    ax.set_title(f"{result.name}: accuracy {result.accuracy.mean():.3f}")
    ax.figure.colorbar(image, ax=ax, shrink=0.8)
    return ax
