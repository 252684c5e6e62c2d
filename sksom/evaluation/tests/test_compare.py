import io

import matplotlib
import numpy as np
import pytest
from sklearn.dummy import DummyClassifier
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import make_pipeline

from sksom.datasets import make_skeleton_actions
from sksom.evaluation import (
    compare_models,
    format_results,
    plot_confusion_matrix,
    plot_per_class_accuracy,
)
from sksom.features import TemporalResampler
from sksom.model_selection import ThesisSplit

matplotlib.use("Agg")


class SplitRecorder(DummyClassifier):
    """Remembers the labels it was trained on, to check that models share splits."""

    seen = []

    def fit(self, X, y):
        SplitRecorder.seen.append(tuple(y))
        return super().fit(X, y)


@pytest.fixture(scope="module")
def data():
    return make_skeleton_actions(n_subjects=3, n_repetitions=2, actions="AS1", random_state=0)


def test_models_are_scored_on_the_same_splits(data):
    SplitRecorder.seen = []
    models = {
        "a": make_pipeline(TemporalResampler(), SplitRecorder()),
        "b": make_pipeline(TemporalResampler(), SplitRecorder()),
    }
    cv = ThesisSplit(n_splits=3, random_state=0)
    results = compare_models(models, data.sequences, data.target, cv=cv)
    assert SplitRecorder.seen[0::2] == SplitRecorder.seen[1::2]
    assert all(len(r.accuracy) == 3 for r in results)
    np.testing.assert_array_equal(
        results[0].confusion.sum(axis=1), results[1].confusion.sum(axis=1)
    )


def test_results_measure_what_they_say(data):
    models = {"1-NN": make_pipeline(TemporalResampler(), KNeighborsClassifier(1))}
    progress = io.StringIO()
    (result,) = compare_models(
        models, data.sequences, data.target, cv=ThesisSplit(n_splits=2, random_state=0),
        verbose=True, stream=progress,
    )  # fmt: skip
    total = result.confusion.sum()
    np.testing.assert_allclose(
        np.trace(result.confusion) / total, result.accuracy.mean(), atol=0.05
    )
    assert np.all((result.per_class_accuracy >= 0) & (result.per_class_accuracy <= 1))
    assert np.all(result.fit_time > 0) and np.all(result.predict_time > 0)
    assert progress.getvalue().count("split") == 2
    table = format_results([result], reference={"1-NN": "0.5"})
    assert "1-NN" in table and "±" in table and "0.5" in table


def test_figures_draw_every_class(data):
    models = {"chance": make_pipeline(TemporalResampler(), DummyClassifier())}
    results = compare_models(models, data.sequences, data.target, cv=ThesisSplit(1, random_state=0))
    ax = plot_per_class_accuracy(results, action_names=data.action_names)
    image = ax.images[0].get_array()  # classes x models, each class's recall
    assert image.shape == (len(np.unique(data.target)), 1)
    np.testing.assert_array_equal(image[:, 0], results[0].per_class_accuracy)
    ax = plot_confusion_matrix(results[0], action_names=data.action_names)
    assert ax.images[0].get_array().shape == (8, 8)
