"""The hybrid actor + object classifier."""

import numpy as np
import pytest
from numpy.testing import assert_array_equal
from sklearn.base import clone
from sklearn.model_selection import cross_val_score
from sklearn.utils import estimator_checks

from sksom.datasets import make_object_actions
from sksom.model_selection import CrossSubjectSplit, OptunaSearchCV, search_space
from sksom.objects import ActorObjectClassifier, hand_object_relations
from sksom.pipelines import make_action_pipeline, make_svm_baseline

from .conftest import TRAIN_SUBJECTS

# Object actions that move the object (reach only touches it).
MOVING = ("push", "pull", "lift", "put down")


def _small(**params):
    return ActorObjectClassifier(
        make_svm_baseline(), object_n_rows=5, object_n_columns=5, random_state=0, **params
    )


@pytest.fixture(scope="module")
def fitted(split):
    X_train, Y_train, _, _ = split
    return _small().fit(X_train, Y_train)


def test_predicts_action_and_object_of_unseen_subjects(fitted, split):
    _, _, X_test, Y_test = split
    predicted = fitted.predict(X_test)
    assert predicted.shape == (len(X_test), 2)
    assert fitted.object_score(X_test, Y_test) >= 0.95
    assert fitted.action_score(X_test, Y_test) >= 0.9
    assert fitted.score(X_test, Y_test) == pytest.approx(
        (fitted.action_score(X_test, Y_test) + fitted.object_score(X_test, Y_test)) / 2
    )


def test_the_object_that_moved_wins_over_a_nearer_one_at_rest(fitted, data):
    """A resting object beside the hand: nearer at the start and at its closest approach."""
    names = data.action_names
    tested = 0
    for i in np.flatnonzero(~np.isin(data.subject, TRAIN_SUBJECTS)):
        if names[data.target[i]] not in MOVING:
            continue
        skeleton, objects = data.scenes[i]
        decoy = skeleton[0, 12] + [0.0, 0.0, 0.02]
        with_decoy = np.concatenate(
            [objects, np.broadcast_to(decoy, (len(skeleton), 1, 3))], axis=1
        )
        distance = hand_object_relations([(skeleton, with_decoy)])[0][:, :, 3]
        target = data.target_object[i]
        if not (
            distance[0, -1] < distance[0, target]
            and np.nanmin(distance[:, -1]) < np.nanmin(distance[:, target])
        ):
            continue
        assert fitted.predict([(skeleton, with_decoy)])[0, 1] == target
        tested += 1
    assert tested >= 8


def test_reordering_the_objects_reorders_the_answer(fitted, split):
    _, _, X_test, Y_test = split
    rng = np.random.RandomState(0)
    orders = [rng.permutation(objects.shape[1]) for _, objects in X_test]
    shuffled = [(s, o[:, order]) for (s, o), order in zip(X_test, orders, strict=True)]
    before, after = fitted.predict(X_test), fitted.predict(shuffled)
    assert_array_equal(before[:, 0], after[:, 0])
    for b, a, order in zip(before[:, 1], after[:, 1], orders, strict=True):
        assert (b == -1 and a == -1) or order[a] == b


def test_missing_objects_and_a_varying_number_of_objects(fitted, data):
    """Trained on 2-4 objects, tested on 6 with long gaps; unseen objects are never chosen."""
    other = make_object_actions(
        n_subjects=2, n_repetitions=1, n_objects=6, missing_objects=1.0, random_state=5
    )
    assert all(np.isnan(o).any() for o in other.objects)
    assert fitted.object_score(other.scenes, other.action_object) >= 0.9
    never_seen = []
    for (skeleton, objects), target in zip(other.scenes, other.target_object, strict=True):
        objects = objects.copy()
        hidden = (target + 1) % objects.shape[1]
        objects[:, hidden] = np.nan
        never_seen.append(((skeleton, objects), hidden))
    predicted = fitted.predict([scene for scene, _ in never_seen])[:, 1]
    assert not np.any(predicted == [hidden for _, hidden in never_seen])


def test_a_scene_without_objects_gets_no_object(fitted, split):
    _, _, X_test, _ = split
    skeleton, _ = X_test[0]
    empty = (skeleton, np.zeros((len(skeleton), 0, 3)))
    hidden = (skeleton, np.full((len(skeleton), 2, 3), np.nan))
    assert_array_equal(fitted.predict([empty, hidden])[:, 1], [-1, -1])


def test_same_seed_same_model(split, fitted):
    X_train, Y_train, X_test, _ = split
    again = _small().fit(X_train, Y_train)
    assert_array_equal(again.predict(X_test), fitted.predict(X_test))
    assert_array_equal(again.object_map_.weights_, fitted.object_map_.weights_)


def test_without_the_object_path_the_actor_decides(fitted, split):
    _, _, X_test, _ = split
    actor_only = clone(fitted).set_params(object_weight=0.0)
    actor_only.__dict__.update({k: v for k, v in fitted.__dict__.items() if k.endswith("_")})
    expected = fitted.actor_.predict([skeleton for skeleton, _ in X_test])
    assert_array_equal(actor_only.predict(X_test)[:, 0], expected)


def test_input_is_not_modified(fitted, split):
    _, _, X_test, _ = split
    copies = [(s.copy(), o.copy()) for s, o in X_test]
    fitted.predict(X_test)
    for (s, o), (s0, o0) in zip(X_test, copies, strict=True):
        assert_array_equal(s, s0)
        assert_array_equal(o, o0)


def test_the_hierarchy_as_actor_path(split):
    X_train, Y_train, X_test, Y_test = split
    clf = ActorObjectClassifier(
        make_action_pipeline(variant="ordered", first_n_rows=5, first_n_columns=5,
                             second_n_rows=4, second_n_columns=4, random_state=0),
        object_n_rows=4, object_n_columns=4, random_state=0,
    ).fit(X_train, Y_train)  # fmt: skip
    assert [name for name, _ in clf.actor_.steps][-3:] == ["encode", "second", "label"]
    assert clf.object_score(X_test, Y_test) >= 0.9


def test_the_default_actor_is_built_for_the_classifiers_layout(split):
    """Without an actor, the hierarchy reads the skeletons with the classifier's layout (a
    Kinect v1 skeleton has another joint order than MSR-Action3D's: another hip centre)."""
    X_train, Y_train, _, _ = split
    clf = ActorObjectClassifier(
        layout="kinect_v1", object_n_rows=4, object_n_columns=4, random_state=0
    ).fit(X_train, Y_train)
    assert clf.actor_.named_steps["clean"].layout_in_.name == "kinect_v1"


def test_cross_val_score_across_subjects_and_tuning(data):
    scores = cross_val_score(
        _small(), data.scenes, data.action_object, groups=data.subject,
        cv=CrossSubjectSplit(train_subjects=TRAIN_SUBJECTS),
    )  # fmt: skip
    assert scores.shape == (1,) and 0.9 <= scores[0] <= 1.0
    space = search_space(_small(), {"actor__svm__C": None, "actor__svm__gamma": None})
    assert {"object_n_rows", "object_weight", "C"} <= set(space)
    search = OptunaSearchCV(
        _small(), param_distributions={k: None for k in search_space(_small()) if "actor" in k},
        n_trials=2, cv=CrossSubjectSplit(train_subjects=TRAIN_SUBJECTS), storage=None,
        random_state=0,
    )  # fmt: skip
    search.fit(data.scenes, data.action_object, groups=data.subject)
    assert search.predict(data.scenes[:3]).shape == (3, 2)
    assert len(search.classes_) == 2


@pytest.mark.parametrize(
    "Y, message",
    [
        (lambda Y: Y[:, 0], "y has shape"),
        (lambda Y: Y[:-1], "rows but X has"),
        (lambda Y: np.column_stack([Y[:, 0], Y[:, 1] + 0.5]), "integers"),
        (lambda Y: np.column_stack([Y[:, 0], np.full(len(Y), 9)]), "Scene 0: the object acted on"),
    ],
)
def test_bad_targets_are_named(split, Y, message):
    X_train, Y_train, _, _ = split
    with pytest.raises(ValueError, match=message):
        _small().fit(X_train, Y(Y_train))


def test_a_target_never_seen_is_an_error(split):
    X_train, Y_train, _, _ = split
    i = int(np.flatnonzero(Y_train[:, 1] >= 0)[0])
    skeleton, objects = X_train[i]
    objects = objects.copy()
    objects[:, Y_train[i, 1]] = np.nan
    X_bad = X_train[:i] + [(skeleton, objects)] + X_train[i + 1 :]
    with pytest.raises(ValueError, match=f"Scene {i}: the object acted on .* never seen"):
        _small().fit(X_bad, Y_train)


def test_bad_scenes_and_parameters(fitted, split):
    X_train, Y_train, X_test, _ = split
    with pytest.raises(TypeError, match="Scene 0 is a ndarray"):
        fitted.predict([skeleton for skeleton, _ in X_test])
    with pytest.raises(ValueError, match="object_weight"):
        _small(object_weight=-1.0).fit(X_train, Y_train)
    with pytest.raises(ValueError, match="tell them apart"):
        _small().fit(X_train, np.column_stack([Y_train[:, 0], np.full(len(Y_train), -1)]))


# sklearn's checks run on every estimator in tests/test_common.py; this classifier's input
# tags (scenes, a two-column target) leave only the cloning check there, so the API checks
# that need no data run here.
@pytest.mark.parametrize(
    "check",
    [
        "check_no_attributes_set_in_init",
        "check_estimator_repr",
        "check_do_not_raise_errors_in_init_or_set_params",
        "check_get_params_invariance",
        "check_set_params",
        "check_valid_tag_types",
        "check_estimator_tags_renamed",
        "check_parameters_default_constructible",
        "check_mixin_order",
    ],
)
def test_sklearn_api_checks_that_need_no_data(check):
    getattr(estimator_checks, check)("ActorObjectClassifier", ActorObjectClassifier())


def test_a_single_action_on_objects_and_string_labels():
    data = make_object_actions(
        n_subjects=2, n_repetitions=2, object_actions=["push"], random_state=1
    )
    names = np.array([data.action_names[a] for a in data.target], dtype=object)
    Y = np.column_stack([names, data.target_object]).astype(object)
    clf = _small().fit(data.scenes, Y)
    predicted = clf.predict(data.scenes)
    assert set(predicted[:, 0]) <= {"push", "high arm wave"}
    assert clf.object_score(data.scenes, Y) >= 0.9
