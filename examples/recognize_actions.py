"""
======================================================================
Recognise actions of people the model has never seen, with few labels
======================================================================

Trains the default SOM hierarchy on generated skeletons of subjects 1, 3, 5, 7, 9, tests
it on the others, and repeats with only 30% of the training labels known: the maps
learn from every sequence, the labelling layer from the labelled ones. The figure shows
which actions the fully labelled model confuses.

    python examples/recognize_actions.py [--out FOLDER]

writes ``confusion_matrix.png`` to FOLDER (default ``sksom-output/examples``).
matplotlib comes with the ``plot`` extra: ``pip install sksom[plot]``.
"""

import argparse
from pathlib import Path

import numpy as np
from sklearn.metrics import ConfusionMatrixDisplay

from sksom.datasets import make_skeleton_actions
from sksom.model_selection import CrossSubjectSplit
from sksom.pipelines import make_action_pipeline


def plot_confusion(model, X_test, y_test, action_names, folder):
    names = [action_names[label] for label in model.classes_]
    display = ConfusionMatrixDisplay.from_predictions(
        y_test, model.predict(X_test), labels=model.classes_, display_labels=names,
        normalize="true", values_format=".1f", include_values=False, xticks_rotation=90,
    )  # fmt: skip
    display.im_.colorbar.set_label("fraction of the true action's sequences")
    display.ax_.set(title="Unseen subjects, all training labels", xlabel="recognised action",
                    ylabel="true action")  # fmt: skip
    display.figure_.set_size_inches(8, 7)
    display.figure_.tight_layout()
    display.figure_.savefig(folder / "confusion_matrix.png", dpi=100)
    return folder / "confusion_matrix.png"


def main():
    parser = argparse.ArgumentParser(description="The hierarchy on unseen subjects")
    parser.add_argument("--out", type=Path, default=Path("sksom-output/examples"),
                        help="folder for the figure (default: %(default)s)")  # fmt: skip
    out = parser.parse_known_args()[0].out  # known args: sphinx-gallery runs it with its own
    data = make_skeleton_actions(random_state=0)
    train, test = next(CrossSubjectSplit().split(data.sequences, groups=data.subject))
    X_train = [data.sequences[i] for i in train]
    X_test = [data.sequences[i] for i in test]
    y_train, y_test = data.target[train], data.target[test]

    model = make_action_pipeline(random_state=0).fit(X_train, y_train)
    print(f"all labels:        accuracy on unseen subjects {model.score(X_test, y_test):.3f}")
    out.mkdir(parents=True, exist_ok=True)
    figure = plot_confusion(model, X_test, y_test, data.action_names, out)

    rng = np.random.default_rng(0)
    y_partial = np.where(rng.uniform(size=len(y_train)) < 0.3, y_train, -1)
    model = make_action_pipeline(random_state=0).fit(X_train, y_partial)
    print(f"30% of the labels: accuracy on unseen subjects {model.score(X_test, y_test):.3f}")
    print(f"figure written to {figure}")


if __name__ == "__main__":
    main()
