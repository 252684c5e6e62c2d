"""The old names still accepted (online and objects): a FutureWarning naming the new one.

The pipelines' old names are gone; these go when their modules drop the shims.
"""

from pathlib import Path

import numpy as np
import pytest

from sksom.datasets import make_object_actions
from sksom.objects import ActorObjectClassifier
from sksom.online import make_stream_front_end
from sksom.pipelines import make_action_pipeline, make_preprocessing, make_svm_baseline


@pytest.mark.parametrize(
    "factory, old",
    [
        (make_action_pipeline, {"first_shape": (5, 6)}),
        (make_action_pipeline, {"second_epochs": 2}),
        (make_preprocessing, {"smoothing": 5}),
    ],
)
def test_the_pipelines_old_names_are_gone(factory, old):
    with pytest.raises(TypeError, match=next(iter(old))):
        factory(**old)


def test_the_new_names_do_not_warn(recwarn):
    make_action_pipeline(variant="ordered", first_n_rows=4, second_n_epochs=3, window_length=5)
    make_stream_front_end(first_n_rows=4, first_n_columns=4)
    assert not [w for w in recwarn if issubclass(w.category, FutureWarning)]


def test_stream_front_end_first_shape():
    with pytest.warns(FutureWarning, match="'first_shape' was renamed"):
        front_end = make_stream_front_end(first_shape=(6, 7))
    first = front_end.named_steps["first"]
    assert (first.n_rows, first.n_columns) == (6, 7)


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


def _assert_points_at_this_file(caught):
    assert caught, "no FutureWarning"
    assert {Path(w.filename).resolve() for w in caught} == {Path(__file__).resolve()}


def test_the_warning_of_a_function_points_at_the_users_call():
    with pytest.warns(FutureWarning) as caught:
        make_stream_front_end(first_shape=(5, 6))
    _assert_points_at_this_file(caught)


def test_the_warning_of_an_estimator_resolved_in_fit_points_at_the_users_call():
    X, Y = make_object_actions(n_subjects=2, n_repetitions=1, random_state=0, return_X_y=True)
    classifier = ActorObjectClassifier(make_svm_baseline(), object_rows=3, random_state=0)
    with pytest.warns(FutureWarning) as caught:
        classifier.fit(X, Y)
    _assert_points_at_this_file(caught)
