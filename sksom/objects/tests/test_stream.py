"""The causal object stream: ActorObjectStream and ActorObjectClassifier.predict_stream."""

import numpy as np
import pytest
from numpy.testing import assert_array_equal

import sksom.features._pyramid as pyramid_module
from sksom.objects import ActorObjectClassifier, ActorObjectStream
from sksom.pipelines import make_action_pipeline, make_svm_baseline
from sksom.skeleton import get_layout
from sksom.utils import SequenceBatch

LAYOUT = get_layout("msr_action3d")
LEFT_HAND, RIGHT_HAND = LAYOUT.index("left_hand"), LAYOUT.index("right_hand")


@pytest.fixture(scope="module")
def fitted(split):
    X_train, Y_train, _, _ = split
    # Order-free scores (n_parts=1): a frame's temporal part depends on where its action
    # ends, which a stream does not know, so only these are predict on every prefix.
    actor = make_action_pipeline(first_n_rows=8, first_n_columns=8, random_state=0)
    actor.set_params(label__n_parts=1)
    clf = ActorObjectClassifier(actor, object_n_rows=5, object_n_columns=5, random_state=0)
    return clf.fit(X_train, Y_train)


@pytest.fixture(scope="module")
def test_scenes(split):
    return split[2]


def test_predict_stream_is_the_stream_fed_frame_by_frame_or_in_chunks(fitted, test_scenes):
    skeleton, objects = test_scenes[5]
    stream = ActorObjectStream(fitted, min_frames=4)
    decisions = [stream.update(s, o) for s, o in zip(skeleton, objects, strict=True)]
    assert decisions[:3] == [None] * 3
    expected = fitted.predict_stream(test_scenes[5], min_frames=4)
    assert expected.shape == (len(skeleton) - 3, 2)
    assert_array_equal(np.array(decisions[3:]), expected)
    chunked = ActorObjectStream(fitted)
    parts = [
        chunked.update_many(skeleton[a:b], objects[a:b]) for a, b in ((0, 2), (2, 11), (11, None))
    ]
    assert_array_equal(np.concatenate(parts)[3:], expected)
    assert stream.n_frames_ == len(skeleton) and stream.reset().n_frames_ == 0
    with pytest.raises(ValueError, match="min_frames=0"):
        fitted.predict_stream(test_scenes[5], min_frames=0)


def test_a_decision_never_depends_on_later_frames(fitted, test_scenes):
    (skeleton, objects), (other_skeleton, other_objects) = test_scenes[2], test_scenes[9]
    t = 15
    n = min(len(skeleton), len(other_skeleton))
    changed = (
        np.concatenate([skeleton[:t], other_skeleton[t:n]]),
        np.concatenate([objects[:t, :1], other_objects[t:n, :1]]),
    )
    original = (skeleton[:n], objects[:n, :1])
    before, after = (
        fitted.predict_stream(original, min_frames=1),
        fitted.predict_stream(changed, min_frames=1),
    )
    assert_array_equal(before[:t], after[:t])
    assert not np.array_equal(before, after)  # the later frames did change the decisions


def _still_scene(skeleton, n_frames=40, seed=0):
    """One skeleton frame held still, and two objects nearer to the left hand than the right."""
    frame = skeleton[np.flatnonzero(skeleton.reshape(len(skeleton), -1).any(axis=1))[0]]
    left, right = frame[LEFT_HAND], frame[RIGHT_HAND]
    assert np.linalg.norm(left - right) > 0.2
    rng = np.random.default_rng(seed)
    towards = 0.1 * (right - left) / np.linalg.norm(right - left)
    moving = left - towards + np.cumsum(rng.normal(0.0, 0.004, (n_frames, 3)), axis=0)
    resting = np.broadcast_to(left - 2 * towards + [0.0, 0.0, 0.05], (n_frames, 3))
    return np.broadcast_to(frame, (n_frames, *frame.shape)).copy(), np.stack([moving, resting], 1)


def test_where_nothing_looks_ahead_the_stream_is_predict_on_every_prefix(fitted, test_scenes):
    """A still body (its smoothing, differences and turn are the same forwards and
    backwards), no lost frame, and every object nearest to the same hand throughout."""
    for i, (skeleton, _) in enumerate(test_scenes[:6]):
        still_skeleton, objects = _still_scene(skeleton, seed=i)
        stream = fitted.predict_stream((still_skeleton, objects), min_frames=1)
        prefixes = [(still_skeleton[:t], objects[:t]) for t in range(1, len(objects) + 1)]
        assert_array_equal(stream, fitted.predict(prefixes))


def test_the_work_of_a_frame_does_not_grow_with_the_frames_before(fitted, test_scenes, monkeypatch):
    """Rows in every batch, table and pyramid matrix of an update, early and late in a long scene."""
    skeleton, objects = test_scenes[0]
    repeats = 10
    long_skeleton = np.concatenate([skeleton] * repeats)
    long_objects = np.concatenate([objects] * repeats)
    sizes = []
    original_init = SequenceBatch.__post_init__
    original_weights = pyramid_module._finest_segment_weights
    label, object_map = fitted.actor_.steps[-1][1], fitted.object_map_
    original_scores, original_transform = label.frame_scores, object_map.transform

    def batch_spy(batch):
        sizes.append(len(batch.frames))
        original_init(batch)

    def weights_spy(*args):
        weights = original_weights(*args)
        sizes.append(len(weights[0]))
        return weights

    def scores_spy(activity):
        sizes.append(len(activity))
        return original_scores(activity)

    def transform_spy(X):
        sizes.append(len(X))
        return original_transform(X)

    monkeypatch.setattr(SequenceBatch, "__post_init__", batch_spy)
    monkeypatch.setattr(pyramid_module, "_finest_segment_weights", weights_spy)
    monkeypatch.setattr(label, "frame_scores", scores_spy)
    monkeypatch.setattr(object_map, "transform", transform_spy)
    stream = ActorObjectStream(fitted)
    largest = []
    for s, o in zip(long_skeleton, long_objects, strict=True):
        sizes.clear()
        stream.update(s, o)
        largest.append(max(sizes))
    early, late = max(largest[40:80]), max(largest[-40:])
    assert len(long_skeleton) > 4 * 80
    assert late <= early


def test_lost_tracking_and_missed_objects(fitted, test_scenes):
    skeleton, objects = (a.copy() for a in test_scenes[1])
    skeleton[:4] = 0.0  # nothing tracked at the start
    skeleton[10:14] = 0.0
    objects[:6, 0] = np.nan  # an object first seen at frame 6
    objects[20:25] = np.nan
    decisions = fitted.predict_stream((skeleton, objects), min_frames=1)
    assert len(decisions) == len(skeleton)
    assert set(decisions[:, 0]) <= set(fitted.classes_[0])
    assert set(decisions[:, 1]) <= set(range(-1, objects.shape[1]))


def test_bad_frames_are_named_and_leave_the_state(fitted, test_scenes):
    skeleton, objects = test_scenes[0]
    stream = ActorObjectStream(fitted)
    for s, o in zip(skeleton[:3], objects[:3], strict=True):
        stream.update(s, o)
    bad = skeleton[3].copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="Frame 3 of the scene contains NaN"):
        stream.update(bad, objects[3])
    with pytest.raises(ValueError, match="Frame 3 of the scene has a coordinate beyond"):
        stream.update(skeleton[3] * 1e6, objects[3])
    with pytest.raises(ValueError, match=r"shape \(n_frames, 20, 3\); got \(1, 19, 3\) at frame 3"):
        stream.update(skeleton[3, :19], objects[3])
    infinite = objects[3].copy()
    infinite[0, 2] = np.inf
    with pytest.raises(ValueError, match="Frame 3 of the scene has an object position that is inf"):
        stream.update(skeleton[3], infinite)
    with pytest.raises(ValueError, match="Frame 3 has 1 object"):
        stream.update(skeleton[3], objects[3, :1])
    with pytest.raises(TypeError, match="Frame 3 of the scene must be numbers"):
        stream.update("frame", objects[3])
    with pytest.raises(ValueError, match=r"must have shape \(1, K, 3\)"):
        stream.update(skeleton[3], objects[3, :, :2])
    assert stream.n_frames_ == 3
    rest = ActorObjectStream(fitted).update_many(skeleton[:3], objects[:3])
    assert_array_equal(
        stream.update(skeleton[3], objects[3]),
        fitted.predict_stream((skeleton[:4], objects[:4]), min_frames=4)[0],
    )
    assert len(rest) == 3


def test_an_actor_without_per_frame_evidence_is_refused(split):
    X_train, Y_train, X_test, _ = split
    clf = ActorObjectClassifier(
        make_svm_baseline(), object_n_rows=4, object_n_columns=4, random_state=0
    ).fit(X_train, Y_train)
    with pytest.raises(TypeError, match="scores every frame.*pipeline ending in SVC"):
        ActorObjectStream(clf)
    with pytest.raises(TypeError, match="frame_scores"):
        clf.predict_stream(X_test[0])
