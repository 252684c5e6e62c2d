"""The scene container and the hand–object relations."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from sksom.datasets import make_object_actions
from sksom.objects import RELATION_FEATURES, Scene, check_scenes, hand_object_relations, make_scenes


@pytest.fixture(scope="module")
def scenes():
    # No lost skeleton frames: a camera move would turn their zeros into positions.
    return make_object_actions(
        n_subjects=2, n_repetitions=1, n_objects=(2, 4), lost_tracking=0.0, random_state=0
    )


def _turn_and_shift(points, degrees, shift):
    """Points turned about the vertical (y) axis and shifted: another camera pose."""
    a = np.radians(degrees)
    rotation = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    return points @ rotation.T + shift


def test_scene_pairs_plain_tuples_and_make_scenes_agree(scenes):
    skeletons, objects = check_scenes(scenes.scenes)
    named = make_scenes(scenes.sequences, scenes.objects)
    assert all(isinstance(s, Scene) for s in named)
    again_skeletons, again_objects = check_scenes(named)
    for a, b in zip(objects, again_objects, strict=True):
        assert_array_equal(a, b)
    assert len(skeletons) == len(again_skeletons) == len(scenes.scenes)


@pytest.mark.parametrize(
    "scene, error, message",
    [
        (np.zeros((3, 20, 3)), TypeError, "Scene 1 is a ndarray, not a \\(skeleton, objects\\)"),
        ((np.zeros((3, 20, 3)),), TypeError, "Scene 1 is a tuple"),
        ((np.zeros((3, 20, 3)), np.zeros((3, 2))), ValueError, "Scene 1: objects have shape"),
        ((np.zeros((3, 20, 3)), np.zeros((4, 2, 3))), ValueError, "Scene 1: objects have 4"),
        ((np.zeros((3, 20, 3)), np.full((3, 1, 3), np.inf)), ValueError, "Scene 1: .* inf"),
        ((np.zeros((3, 20, 3)), [["a"]]), ValueError, "Scene 1: objects cannot be read"),
        ((np.zeros((3, 19, 3)), np.zeros((3, 1, 3))), ValueError, "Sequence 1 has frames"),
    ],
)
def test_bad_scenes_are_named(scene, error, message):
    good = (np.ones((3, 20, 3)), np.ones((3, 1, 3)))
    with pytest.raises(error, match=message):
        check_scenes([good, scene], n_joints=20)


@pytest.mark.parametrize("X", [np.zeros((2, 3, 20, 3)), [], "scenes"])
def test_a_collection_must_be_a_nonempty_list(X):
    with pytest.raises((TypeError, ValueError), match="scene"):
        check_scenes(X)


def test_make_scenes_needs_one_track_per_sequence():
    with pytest.raises(ValueError, match="2 skeleton sequences but 1 object"):
        make_scenes([np.zeros((2, 20, 3))] * 2, [np.zeros((2, 1, 3))])


def test_input_is_not_modified(scenes):
    copies = [(s.copy(), o.copy()) for s, o in scenes.scenes]
    hand_object_relations(scenes.scenes)
    for (s, o), (s0, o0) in zip(scenes.scenes, copies, strict=True):
        assert_array_equal(s, s0)
        assert_array_equal(o, o0)


def test_relations_do_not_depend_on_the_camera(scenes):
    moved = [
        (_turn_and_shift(s, 35.0, [0.3, -0.1, 0.5]), _turn_and_shift(o, 35.0, [0.3, -0.1, 0.5]))
        for s, o in scenes.scenes
    ]
    for a, b in zip(hand_object_relations(scenes.scenes), hand_object_relations(moved)):
        assert_allclose(a, b, atol=1e-9)


def test_relations_are_consistent_and_missing_frames_are_filled(scenes):
    skeleton, objects = scenes.scenes[0]
    objects = objects.copy()
    objects[5:9, 0] = np.nan  # missed for a few frames
    objects[:, 1] = np.nan  # never seen
    relations = hand_object_relations([(skeleton, objects)])[0]
    assert relations.shape == objects.shape[:2] + (len(RELATION_FEATURES),)
    assert np.isnan(relations[:, 1]).all()
    seen = np.delete(relations, 1, axis=1)
    assert np.isfinite(seen).all()
    assert_allclose(np.linalg.norm(seen[..., :3], axis=-1), seen[..., 3])
    assert_allclose(seen[0, :, 4:], 0.0)  # no motion and no displacement in the first frame


def test_a_scene_without_objects_has_no_relations(scenes):
    skeleton, _ = scenes.scenes[0]
    relations = hand_object_relations([(skeleton, np.zeros((len(skeleton), 0, 3)))])
    assert relations[0].shape == (len(skeleton), 0, len(RELATION_FEATURES))
