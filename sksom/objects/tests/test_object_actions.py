"""The generator of actions involving objects."""

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from sksom.datasets import OBJECT_ACTIONS, make_object_actions
from sksom.objects import hand_object_relations

CLEAN = {"noise": 0.0, "object_noise": 0.0, "lost_tracking": 0.0, "missing_objects": 0.0}


def _displacement(track):
    """Largest distance of every object from its first position, ``(K,)``."""
    return np.linalg.norm(track - track[:1], axis=2).max(axis=0)


def test_same_seed_gives_identical_scenes_and_another_seed_differs():
    first = make_object_actions(n_subjects=2, n_repetitions=1, n_objects=(2, 4), random_state=3)
    again = make_object_actions(n_subjects=2, n_repetitions=1, n_objects=(2, 4), random_state=3)
    other = make_object_actions(n_subjects=2, n_repetitions=1, n_objects=(2, 4), random_state=4)
    for (s1, o1), (s2, o2) in zip(first.scenes, again.scenes, strict=True):
        assert_array_equal(s1, s2)
        assert_array_equal(o1, o2)
    assert_array_equal(first.action_object, again.action_object)
    assert not all(
        s1.shape == s2.shape and np.allclose(s1, s2)
        for (s1, _), (s2, _) in zip(first.scenes, other.scenes, strict=True)
    )


def test_only_the_acted_on_object_moves():
    data = make_object_actions(n_subjects=3, n_repetitions=2, random_state=0, **CLEAN)
    names = data.action_names
    for (_, objects), action, target in zip(data.scenes, data.target, data.target_object):
        moved = _displacement(objects)
        at_rest = np.delete(moved, target) if target >= 0 else moved
        assert np.all(at_rest < 1e-9)
        if names[action] in ("push", "pull", "lift", "put down"):
            assert moved[target] > 0.1
        elif names[action] == "reach":
            assert moved[target] < 1e-9


def test_the_hand_touches_the_target_and_keeps_clear_of_the_others():
    data = make_object_actions(n_subjects=3, n_repetitions=2, random_state=1, **CLEAN)
    relations = hand_object_relations(data.scenes)
    for rel, target in zip(relations, data.target_object, strict=True):
        closest = rel[:, :, 3].min(axis=0)
        if target >= 0:
            assert closest[target] < 0.1
        others = np.delete(closest, target) if target >= 0 else closest
        assert np.all(others > 0.15)


def test_manner_actions_act_on_no_object_and_bunch_fields_agree():
    data = make_object_actions(n_subjects=2, n_repetitions=2, n_objects=(1, 5), random_state=0)
    wave = [k for k, name in data.action_names.items() if name == "high arm wave"]
    assert wave and sorted(data.object_actions) == sorted(set(data.action_names) - set(wave))
    assert np.all(data.target_object[np.isin(data.target, wave)] == -1)
    assert np.all(data.target_object[~np.isin(data.target, wave)] >= 0)
    assert_array_equal(data.action_object, np.column_stack([data.target, data.target_object]))
    assert_array_equal(data.n_objects, [o.shape[1] for o in data.objects])
    assert data.n_objects.min() >= 1 and data.n_objects.max() <= 5
    assert len(np.unique(data.n_objects)) > 1
    for (skeleton, objects), target, k in zip(data.scenes, data.target_object, data.n_objects):
        assert skeleton.shape[1:] == (20, 3) and objects.shape == (len(skeleton), k, 3)
        assert target < k


def test_missed_object_frames_are_nan_bursts():
    data = make_object_actions(n_subjects=2, n_repetitions=1, missing_objects=1.0, random_state=0)
    for objects in data.objects:
        missed = np.isnan(objects).any(axis=2)
        assert_array_equal(missed, np.isnan(objects).all(axis=2))
        assert missed.any(axis=0).all()
        assert (missed.sum(axis=0) <= len(objects) // 4).all()


def test_return_X_y_and_subsets():
    scenes, Y = make_object_actions(
        n_subjects=2, object_actions=["push", "lift"], manner_actions=[], random_state=0,
        return_X_y=True,
    )  # fmt: skip
    assert Y.shape == (len(scenes), 2) and set(Y[:, 0]) == {1, 2}
    assert np.all(Y[:, 1] >= 0)


@pytest.mark.parametrize(
    "params, message",
    [
        ({"n_objects": (3, 2)}, "n_objects"),
        ({"n_objects": (0, 2)}, "n_objects"),
        ({"object_actions": ["juggle"]}, "object_actions"),
        ({"object_actions": []}, "object_actions"),
        ({"manner_actions": ["moonwalk"]}, "Unknown action"),
    ],
)
def test_bad_parameters_are_named(params, message):
    with pytest.raises(ValueError, match=message):
        make_object_actions(n_subjects=1, n_repetitions=1, **params)


def test_every_object_action_is_generated():
    data = make_object_actions(n_subjects=1, n_repetitions=1, manner_actions=[], random_state=0)
    assert sorted(data.action_names.values()) == sorted(OBJECT_ACTIONS)
