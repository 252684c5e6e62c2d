"""The frame-vote classifier."""

import numpy as np
import pytest

from sksom.neighbors import FrameVoteClassifier
from sksom.utils import pad_sequences


def _two_class_sequences(rng, n_per_class=4):
    """Class "a" rises from 0 to 1, class "b" falls from 1 to 0; lengths differ."""
    sequences, labels = [], []
    for label, sign in (("a", 1.0), ("b", -1.0)):
        for _ in range(n_per_class):
            t = np.linspace(0.0, 1.0, int(rng.integers(5, 12)))[:, None]
            ramp = 0.5 + sign * (t - 0.5)
            sequences.append(np.hstack([ramp, t * 0]) + rng.normal(0, 0.02, (len(t), 2)))
            labels.append(label)
    return sequences, np.array(labels)


def test_discriminative_weights_are_measured_on_other_sequences_only():
    # Two far-apart, identical pairs of sequences with opposite labels: a frame's own
    # sequence would make it look typical of its class; only the other sequences count.
    seq = np.linspace(0, 1, 6)[:, None]
    X = [seq, seq + 0.001, seq + 10, seq + 10.001]
    clf = FrameVoteClassifier(n_neighbors=3).fit(X, ["a", "b", "c", "c"])
    weights = clf.frame_weights_.reshape(4, 6)
    np.testing.assert_array_equal(weights[:2], 0.0)
    np.testing.assert_array_equal(weights[2:], 1.0)
    uniform = FrameVoteClassifier(3, weighting="uniform").fit(X, [0, 1, 2, 2])
    assert np.all(uniform.frame_weights_ == 1)


def test_sequences_are_recognised_and_containers_do_not_matter():
    rng = np.random.default_rng(2)
    X_train, y_train = _two_class_sequences(rng)
    X_test, y_test = _two_class_sequences(rng, n_per_class=3)
    clf = FrameVoteClassifier(n_neighbors=3, time_weight=1.0).fit(X_train, y_train)
    assert np.mean(clf.predict(X_test) == y_test) == 1.0
    np.testing.assert_allclose(clf.predict_proba(X_test), clf.predict_proba(pad_sequences(X_test)))
    np.testing.assert_allclose(clf.predict_proba(X_test).sum(axis=1), 1.0)


def test_time_tells_apart_sequences_that_share_their_poses():
    # The same poses in opposite order: only the frames' place in time differs.
    t = np.linspace(0.0, 1.0, 9)[:, None]
    X = [np.hstack([t, t]), np.hstack([t, t])[::-1]]
    untimed = FrameVoteClassifier(2, weighting="uniform", time_weight=0.0).fit(X, ["up", "down"])
    timed = FrameVoteClassifier(1, weighting="uniform", time_weight=5.0).fit(X, ["up", "down"])
    query = [np.hstack([t, t])[::2] + 0.01]
    assert timed.predict(query).tolist() == ["up"]
    np.testing.assert_allclose(untimed.predict_proba(query), 0.5)


def test_one_label_per_sequence_is_required():
    with pytest.raises(ValueError, match="2 sequence.s. but y has 3 label"):
        FrameVoteClassifier().fit([np.zeros((3, 2)), np.ones((2, 2))], [0, 1, 1])
