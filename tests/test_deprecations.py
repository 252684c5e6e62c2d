"""The old names still accepted (online): a FutureWarning naming the new one.

The pipelines' and ``ActorObjectClassifier``'s old names are gone; these go when the online
modules drop the shims.
"""

from pathlib import Path

import pytest

from sksom.objects import ActorObjectClassifier
from sksom.online import make_stream_front_end
from sksom.pipelines import make_action_pipeline, make_preprocessing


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


@pytest.mark.parametrize("old", ["object_rows", "object_columns", "object_epochs"])
def test_the_actor_object_classifiers_old_names_are_gone(old):
    with pytest.raises(TypeError, match=old):
        ActorObjectClassifier(**{old: 4})


def test_the_new_names_do_not_warn(recwarn):
    make_action_pipeline(variant="ordered", first_n_rows=4, second_n_epochs=3, window_length=5)
    make_stream_front_end(first_n_rows=4, first_n_columns=4)
    assert not [w for w in recwarn if issubclass(w.category, FutureWarning)]


def test_stream_front_end_first_shape():
    with pytest.warns(FutureWarning, match="'first_shape' was renamed"):
        front_end = make_stream_front_end(first_shape=(6, 7))
    first = front_end.named_steps["first"]
    assert (first.n_rows, first.n_columns) == (6, 7)


def _assert_points_at_this_file(caught):
    assert caught, "no FutureWarning"
    assert {Path(w.filename).resolve() for w in caught} == {Path(__file__).resolve()}


def test_the_warning_of_a_function_points_at_the_users_call():
    with pytest.warns(FutureWarning) as caught:
        make_stream_front_end(first_shape=(5, 6))
    _assert_points_at_this_file(caught)
