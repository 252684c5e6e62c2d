import numpy as np
import pytest

from sksom.hierarchy import MapLikelihoodClassifier, _likelihood


def _visits(n_per_class=6, n_units=9, seed=0):
    """Sequences of unit activity; class k mostly activates units 3k..3k+2."""
    rng = np.random.default_rng(seed)
    X, y = [], []
    for label in range(3):
        for _ in range(n_per_class):
            n_frames = rng.integers(3, 9)
            activity = rng.uniform(0.0, 0.2, size=(n_frames, n_units))
            winners = 3 * label + rng.integers(0, 3, size=n_frames)
            activity[np.arange(n_frames), winners] = 1.0
            X.append(activity)
            y.append(label)
    return X, np.array(y)


def test_recognises_classes_by_the_units_their_frames_visit():
    X, y = _visits()
    X_test, y_test = _visits(seed=1)
    clf = MapLikelihoodClassifier().fit(X, y)
    assert clf.score(X_test, y_test) == 1.0
    np.testing.assert_allclose(clf.unit_probabilities_.sum(axis=1), 1.0)
    # Every class puts most of its mass on its own units.
    own = [clf.unit_probabilities_[k, 3 * k : 3 * k + 3].sum() for k in range(3)]
    assert min(own) > 0.5


def test_a_sequence_scores_the_mean_evidence_of_its_frames():
    X, y = _visits()
    clf = MapLikelihoodClassifier().fit(X, y)
    sequence = X[4]
    one_frame_each = [frame[None] for frame in sequence]
    np.testing.assert_allclose(
        clf.decision_function([sequence])[0], clf.decision_function(one_frame_each).mean(axis=0)
    )
    proba = clf.predict_proba([sequence])
    np.testing.assert_allclose(proba.sum(), 1.0)
    assert np.argmax(proba) == np.argmax(clf.decision_function([sequence]))


def test_only_the_shape_of_a_frames_activity_matters():
    X, y = _visits()
    scaled = [seq * np.arange(1, len(seq) + 1)[:, None] for seq in X]
    a, b = MapLikelihoodClassifier().fit(X, y), MapLikelihoodClassifier().fit(scaled, y)
    np.testing.assert_allclose(a.unit_probabilities_, b.unit_probabilities_)
    np.testing.assert_allclose(a.decision_function(X), b.decision_function(scaled))


def test_frames_without_activity_carry_no_evidence():
    X, y = _visits()
    clf = MapLikelihoodClassifier().fit(X, y)
    with_silence = [np.vstack([seq, np.zeros((2, seq.shape[1]))]) for seq in X]
    np.testing.assert_allclose(clf.decision_function(with_silence), clf.decision_function(X))
    refit = MapLikelihoodClassifier().fit(with_silence, y)
    np.testing.assert_allclose(refit.unit_probabilities_, clf.unit_probabilities_)


def test_unlabelled_sequences_are_ignored():
    X, y = _visits()
    y_partly = y.copy()
    y_partly[::4] = -1
    labelled = np.flatnonzero(y_partly != -1)
    semi = MapLikelihoodClassifier().fit(X, y_partly)
    only_labelled = MapLikelihoodClassifier().fit([X[i] for i in labelled], y[labelled])
    np.testing.assert_array_equal(semi.classes_, [0, 1, 2])
    np.testing.assert_allclose(semi.unit_probabilities_, only_labelled.unit_probabilities_)
    with pytest.raises(ValueError, match="All samples are unlabelled"):
        MapLikelihoodClassifier().fit(X, np.full(len(X), -1))


def test_negative_activity_is_refused():
    X, y = _visits()
    with pytest.raises(ValueError, match="Negative values"):
        MapLikelihoodClassifier().fit([seq - 0.5 for seq in X], y)


def test_smoothing_keeps_unvisited_units_from_ruling_a_class_out():
    X = [np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 0.0, 1.0]])]
    clf = MapLikelihoodClassifier(alpha=0.5).fit(X, ["a", "b"])
    assert np.all(clf.unit_probabilities_ > 0)
    # Unit 1, which no class visited, is equally likely under both.
    np.testing.assert_allclose(clf.predict_proba([np.array([[0.0, 1.0, 0.0]])]), 0.5)


def test_scores_are_the_mean_frame_log_likelihood():
    X, y = _visits()
    clf = MapLikelihoodClassifier().fit(X, y)
    for sequence, scores in zip(X, clf.decision_function(X)):
        assignments = sequence / sequence.sum(axis=1, keepdims=True)
        expected = np.log(assignments @ clf.unit_probabilities_.T).mean(axis=0)
        np.testing.assert_allclose(scores, expected, rtol=1e-12)


def test_blocks_of_frames_that_split_sequences_change_nothing(monkeypatch):
    X, y = _visits()
    whole = MapLikelihoodClassifier().fit(X, y)
    monkeypatch.setattr(_likelihood, "_BLOCK", 3)  # blocks of 3 frames: sequences split
    split = MapLikelihoodClassifier().fit(X, y)
    np.testing.assert_allclose(split.unit_probabilities_, whole.unit_probabilities_, rtol=1e-12)
    np.testing.assert_allclose(split.decision_function(X), whole.decision_function(X), rtol=1e-12)


def test_float32_activity_gives_the_float64_answers_to_float32_rounding():
    X, y = _visits()
    exact = MapLikelihoodClassifier().fit(X, y)
    single = MapLikelihoodClassifier().fit([seq.astype(np.float32) for seq in X], y)
    np.testing.assert_allclose(single.unit_probabilities_, exact.unit_probabilities_, rtol=1e-5)
    scores = single.decision_function([seq.astype(np.float32) for seq in X])
    np.testing.assert_allclose(scores, exact.decision_function(X), rtol=1e-5)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_faint_activity_is_as_good_as_any(dtype):
    # So faint that its products with p(u | c) would underflow without the division first.
    X, y = _visits()
    faint = 1e-300 if dtype == np.float64 else 1e-35
    clf = MapLikelihoodClassifier().fit(X, y)
    faint_X = [(seq * faint).astype(dtype) for seq in X]
    np.testing.assert_allclose(
        MapLikelihoodClassifier().fit(faint_X, y).unit_probabilities_,
        clf.unit_probabilities_,
        rtol=1e-4,
    )
    np.testing.assert_allclose(clf.decision_function(faint_X), clf.decision_function(X), rtol=1e-4)


# -- order: distributions per temporal part (n_parts) -----------------------------------


def _up_and_down(n_per_class=4, n_units=4, seed=0):
    """Two classes over the same units in opposite orders: "up" visits 0 then 3, "down" 3 then 0."""
    rng = np.random.default_rng(seed)
    X, y = [], []
    for label, (first, last) in (("up", (0, 3)), ("down", (3, 0))):
        for _ in range(n_per_class):
            half = rng.integers(3, 7)
            activity = rng.uniform(0.0, 0.1, size=(2 * half, n_units))
            activity[:half, first] = activity[half:, last] = 1.0
            X.append(activity)
            y.append(label)
    return X, np.array(y)


def test_one_part_is_the_order_free_classifier():
    X, y = _visits()
    clf = MapLikelihoodClassifier(n_parts=1).fit(X, y)
    np.testing.assert_array_equal(clf.part_probabilities_, clf.unit_probabilities_[None])
    assert MapLikelihoodClassifier().n_parts == 1
    reversed_X = [sequence[::-1] for sequence in X]
    # Sums over the same frames in another order: equal to float64 rounding.
    np.testing.assert_allclose(clf.decision_function(reversed_X), clf.decision_function(X),
                               rtol=1e-12)  # fmt: skip


def test_parts_tell_actions_apart_by_when_their_postures_happen():
    X, y = _up_and_down()
    X_test, y_test = _up_and_down(seed=1)
    order_free = MapLikelihoodClassifier().fit(X, y)
    ordered = MapLikelihoodClassifier(n_parts=2).fit(X, y)
    assert ordered.score(X_test, y_test) == 1.0
    # Without parts the two classes visit the same units: a reversed action scores alike.
    reversed_X = [sequence[::-1] for sequence in X_test]
    np.testing.assert_allclose(order_free.decision_function(reversed_X),
                               order_free.decision_function(X_test), rtol=1e-12)  # fmt: skip
    assert ordered.score(reversed_X, y_test) == 0.0
    assert ordered.part_probabilities_.shape == (2, 2, 4)
    np.testing.assert_allclose(ordered.part_probabilities_.sum(axis=-1), 1.0)


def test_a_frame_scores_under_the_whole_action_and_under_its_part():
    X, y = _visits()
    clf = MapLikelihoodClassifier(n_parts=3).fit(X, y)
    for sequence, scores in zip(X, clf.decision_function(X)):
        assignments = sequence / sequence.sum(axis=1, keepdims=True)
        parts = (3 * np.arange(len(sequence))) // len(sequence)
        by_part = np.einsum("tu,tcu->tc", assignments, clf.part_probabilities_[parts])
        whole = assignments @ clf.unit_probabilities_.T
        np.testing.assert_allclose(scores, (np.log(whole) + np.log(by_part)).mean(axis=0),
                                   rtol=1e-12)  # fmt: skip
    # One frame alone (a stream's) has no place in a sequence: the whole action's level.
    frame_scores, _ = clf.frame_scores(X[0])
    np.testing.assert_allclose(frame_scores, np.log(X[0] / X[0].sum(axis=1, keepdims=True)
                                                    @ clf.unit_probabilities_.T))  # fmt: skip


def test_parts_are_those_of_the_sequences_not_of_a_padded_array():
    from sksom.utils import pad_sequences

    X, y = _visits()
    clf = MapLikelihoodClassifier(n_parts=3)
    padded = pad_sequences(X)
    np.testing.assert_allclose(clf.fit(padded, y).decision_function(padded),
                               clf.fit(X, y).decision_function(X), rtol=1e-12)  # fmt: skip


def test_parts_of_sequences_split_over_blocks_change_nothing(monkeypatch):
    X, y = _visits()
    whole = MapLikelihoodClassifier(n_parts=3).fit(X, y)
    monkeypatch.setattr(_likelihood, "_BLOCK", 3)
    split = MapLikelihoodClassifier(n_parts=3).fit(X, y)
    np.testing.assert_allclose(split.part_probabilities_, whole.part_probabilities_, rtol=1e-12)
    np.testing.assert_allclose(split.decision_function(X), whole.decision_function(X), rtol=1e-12)


def test_unlabelled_sequences_add_to_no_part():
    X, y = _visits()
    y_partly = y.copy()
    y_partly[::4] = -1
    labelled = np.flatnonzero(y_partly != -1)
    semi = MapLikelihoodClassifier(n_parts=2).fit(X, y_partly)
    only = MapLikelihoodClassifier(n_parts=2).fit([X[i] for i in labelled], y[labelled])
    np.testing.assert_allclose(semi.part_probabilities_, only.part_probabilities_)


# -- certain frames: weighting="certainty" ----------------------------------------------


def test_frames_every_class_explains_alike_count_for_nothing_under_certainty():
    X, y = _visits()
    n_units = X[0].shape[1]
    # Activity spread evenly over all units: equally likely under every class.
    with_ambiguous = [np.vstack([seq, np.ones((3, n_units))]) for seq in X]
    certain = MapLikelihoodClassifier(weighting="certainty").fit(X, y)
    np.testing.assert_allclose(certain.decision_function(with_ambiguous),
                               certain.decision_function(X), rtol=1e-12)  # fmt: skip
    uniform = MapLikelihoodClassifier().fit(X, y)
    assert not np.allclose(uniform.decision_function(with_ambiguous), uniform.decision_function(X))


def test_certainty_weights_the_mean_by_one_minus_the_posterior_entropy():
    X, y = _visits()
    clf = MapLikelihoodClassifier(weighting="certainty", n_parts=2).fit(X, y)
    reference = MapLikelihoodClassifier(n_parts=2).fit(X, y)
    for sequence, scores in zip(X, clf.decision_function(X)):
        assignments = sequence / sequence.sum(axis=1, keepdims=True)
        parts = (2 * np.arange(len(sequence))) // len(sequence)
        frames = np.log(assignments @ reference.unit_probabilities_.T) + np.log(
            np.einsum("tu,tcu->tc", assignments, reference.part_probabilities_[parts])
        )
        posterior = np.exp(frames - frames.max(axis=1, keepdims=True))
        posterior /= posterior.sum(axis=1, keepdims=True)
        weights = 1 + (posterior * np.log(posterior)).sum(axis=1) / np.log(3)
        np.testing.assert_allclose(scores, weights @ frames / weights.sum(), rtol=1e-10)
    np.testing.assert_array_equal(clf.unit_probabilities_, reference.unit_probabilities_)


def test_one_class_weights_every_frame_with_evidence_alike():
    X = [np.array([[1.0, 0.0], [0.0, 0.0], [0.2, 0.8]])]
    certain = MapLikelihoodClassifier(weighting="certainty").fit(X, ["only"])
    np.testing.assert_allclose(certain.decision_function(X),
                               MapLikelihoodClassifier().fit(X, ["only"]).decision_function(X))  # fmt: skip


# -- class frequencies: fit_prior ------------------------------------------------------


def test_the_prior_adds_every_class_share_of_the_labelled_sequences():
    X, y = _visits()
    keep = np.flatnonzero((y != 2) | (np.arange(len(y)) % 3 == 0))  # class 2: a third left
    X, y = [X[i] for i in keep], y[keep]
    y_partly = y.copy()
    y_partly[0] = -1  # unlabelled: no share
    prior = MapLikelihoodClassifier(fit_prior=True).fit(X, y_partly)
    equal = MapLikelihoodClassifier().fit(X, y_partly)
    shares = np.bincount(y_partly[1:]) / (len(y) - 1)
    np.testing.assert_allclose(np.exp(prior.class_log_prior_), shares, rtol=1e-12)
    np.testing.assert_allclose(np.exp(equal.class_log_prior_), 1 / 3, rtol=1e-12)
    np.testing.assert_array_equal(prior.unit_probabilities_, equal.unit_probabilities_)
    np.testing.assert_allclose(prior.decision_function(X),
                               equal.decision_function(X) + np.log(3 * shares), rtol=1e-12)  # fmt: skip


def test_the_prior_decides_frames_two_classes_explain_alike_for_the_frequent_one():
    X, y = _visits()
    keep = np.flatnonzero((y != 2) | (np.arange(len(y)) % 6 == 0))
    X, y = [X[i] for i in keep], y[keep]
    n_units = X[0].shape[1]
    # Between class 1's units and the rare class 2's: a little closer to class 2's.
    between = np.zeros((1, n_units))
    between[0, 3:6], between[0, 6:9] = 0.9, 1.0
    prior = MapLikelihoodClassifier(fit_prior=True).fit(X, y)
    equal = MapLikelihoodClassifier().fit(X, y)
    assert equal.predict([between])[0] == 2
    assert prior.predict([between])[0] == 1
    # The online interface gives the same posterior from the frames' own scores.
    scores, _ = prior.frame_scores(between)
    np.testing.assert_allclose(prior.proba_from_scores(scores), prior.predict_proba([between]))


def test_the_prior_adds_up_over_batches_of_sequences():
    X, y = _visits()
    keep = np.flatnonzero((y != 0) | (np.arange(len(y)) % 2 == 0))
    X, y = [X[i] for i in keep], y[keep]
    whole = MapLikelihoodClassifier(fit_prior=True).fit(X, y)
    # As a SequencePipeline streams its chunks: validated, the first with reset=True.
    split = MapLikelihoodClassifier(fit_prior=True)
    batches = [split._validate_sequences(X[:5], reset=True),
               split._validate_sequences(X[5:], reset=False)]  # fmt: skip
    split._fit_batches(batches, y)
    np.testing.assert_allclose(split.class_log_prior_, whole.class_log_prior_, rtol=1e-12)
