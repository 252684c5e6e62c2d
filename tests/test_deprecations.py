"""Renamed parameters keep working for one release, with a FutureWarning naming the new one."""

from pathlib import Path

import numpy as np
import pytest

from sksom.datasets import make_object_actions, make_skeleton_actions
from sksom.objects import ActorObjectClassifier
from sksom.online import make_stream_front_end
from sksom.pipelines import make_action_pipeline, make_preprocessing, make_svm_baseline


def _leaf_params(pipeline):
    params = pipeline.get_params().items()
    return {k: v for k, v in params if k != "steps" and not hasattr(v, "get_params")}


@pytest.mark.parametrize(
    "old, new, message",
    [
        ({"first_shape": (5, 6)}, {"first_n_rows": 5, "first_n_columns": 6},
         "'first_shape' was renamed 'first_n_rows and first_n_columns'"),
        ({"variant": "ordered", "second_shape": (4, 3)},
         {"variant": "ordered", "second_n_rows": 4, "second_n_columns": 3}, "'second_shape'"),
        ({"first_epochs": 3}, {"first_n_epochs": 3}, "'first_epochs' was renamed 'first_n_epochs'"),
        ({"variant": "ordered", "second_epochs": 2}, {"variant": "ordered", "second_n_epochs": 2},
         "'second_epochs' was renamed 'second_n_epochs'"),
        ({"variant": "ordered", "smoothing": 5}, {"variant": "ordered", "window_length": 5},
         "'smoothing' was renamed 'window_length'"),
    ],
)  # fmt: skip
def test_action_pipeline_old_names(old, new, message):
    with pytest.warns(FutureWarning, match=message):
        pipe = make_action_pipeline(**old)
    assert _leaf_params(pipe) == _leaf_params(make_action_pipeline(**new))


def test_the_old_names_are_checked_like_the_new():
    with (
        pytest.warns(FutureWarning),
        pytest.raises(ValueError, match=r"first_shape must be a pair \(n_rows, n_columns\)"),
    ):
        make_action_pipeline(first_shape=(5,))
    with pytest.warns(FutureWarning), pytest.raises(ValueError, match="first_n_rows must be"):
        make_action_pipeline(first_shape=(0, 5))


def test_the_new_names_do_not_warn(recwarn):
    make_action_pipeline(variant="ordered", first_n_rows=4, second_n_epochs=3, window_length=5)
    make_stream_front_end(first_n_rows=4, first_n_columns=4)
    assert not [w for w in recwarn if issubclass(w.category, FutureWarning)]


def test_preprocessing_smoothing_is_window_length():
    with pytest.warns(FutureWarning, match="make_preprocessing: 'smoothing' was renamed"):
        steps = dict(make_preprocessing(smoothing=7))
    assert steps["dynamics"].window_length == 7


def test_stream_front_end_first_shape():
    with pytest.warns(FutureWarning, match="'first_shape' was renamed"):
        front_end = make_stream_front_end(first_shape=(6, 7))
    assert (front_end.named_steps["first"].n_rows, front_end.named_steps["first"].n_columns) == (
        6,
        7,
    )


def test_actor_object_classifier_old_map_names():
    X, Y = make_object_actions(n_subjects=3, n_repetitions=2, random_state=0, return_X_y=True)
    old = ActorObjectClassifier(
        make_svm_baseline(), object_rows=4, object_columns=3, object_epochs=2, random_state=0
    )
    assert old.get_params()["object_rows"] == 4  # stored as given, resolved in fit
    with pytest.warns(FutureWarning) as caught:
        old.fit(X, Y)
    assert sorted(str(w.message).split("'")[1] for w in caught) == [
        "object_columns", "object_epochs", "object_rows",
    ]  # fmt: skip
    new = ActorObjectClassifier(
        make_svm_baseline(), object_n_rows=4, object_n_columns=3, object_n_epochs=2,
        random_state=0,
    ).fit(X, Y)  # fmt: skip
    assert (old.object_map_.n_rows, old.object_map_.n_columns) == (4, 3)
    assert old.object_map_.n_epochs == 2
    np.testing.assert_array_equal(old.predict(X), new.predict(X))


def test_a_pipeline_built_with_old_names_fits_the_maps_it_was_asked_for():
    data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 2], random_state=0)
    with pytest.warns(FutureWarning):
        pipe = make_action_pipeline(first_shape=(4, 3), first_epochs=1, random_state=0)
    assert pipe.fit(data.sequences, data.target).named_steps["first"].weights_.shape[0] == 12


def _assert_points_at_this_file(caught):
    assert caught, "no FutureWarning"
    assert {Path(w.filename).resolve() for w in caught} == {Path(__file__).resolve()}


def test_the_warning_of_a_function_points_at_the_users_call():
    with pytest.warns(FutureWarning) as caught:
        make_action_pipeline(first_shape=(5, 6), first_epochs=3)
    _assert_points_at_this_file(caught)


def test_the_warning_of_an_estimator_resolved_in_fit_points_at_the_users_call():
    X, Y = make_object_actions(n_subjects=2, n_repetitions=1, random_state=0, return_X_y=True)
    classifier = ActorObjectClassifier(make_svm_baseline(), object_rows=3, random_state=0)
    with pytest.warns(FutureWarning) as caught:
        classifier.fit(X, Y)
    _assert_points_at_this_file(caught)
