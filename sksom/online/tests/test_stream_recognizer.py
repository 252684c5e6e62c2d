import numpy as np
import pytest

import sksom
from sksom.datasets._transitions import realistic_gaps
from sksom.online import (
    StreamRecognizer,
    edit_score,
    frame_accuracy,
    make_action_stream,
    make_stream_front_end,
    segment,
    segment_f1,
)

DECODERS = ["hsmm", "hmm", "change"]
RECOGNIZERS = [*DECODERS, "neighbours", "map_votes", "map_votes_windows", "map_votes_phases"]


@pytest.fixture(scope="module")
def data(three_actions):
    d = three_actions
    return d.X, d.y, d.subject, d.X_test, d.y_test


@pytest.fixture(scope="module")
def front_end(data):
    X, *_ = data
    return make_stream_front_end(first_n_rows=8, first_n_columns=8, random_state=0).fit(X)


@pytest.fixture(scope="module")
def stream(data):
    *_, X_test, y_test = data
    return make_action_stream(X_test, y_test, idle="realistic", random_state=3)


@pytest.fixture(scope="module")
def by_decoder(front_end, data):
    """One recognizer per decoder on the window head, the default map-votes head, k-NN."""
    X, y, groups, *_ = data
    fitted = {
        decoder: StreamRecognizer(
            front_end,
            head="window",
            scales=(5, 15, 45),
            decoder=decoder,
            n_passes=3,
            random_state=0,
        ).fit(X, y, groups)
        for decoder in DECODERS
    }
    fitted["map_votes"] = StreamRecognizer(n_passes=3, random_state=0).fit(X, y, groups)
    # The map-votes head on short trajectories (the frame and those 2 and 8 before it).
    fitted["map_votes_windows"] = StreamRecognizer(
        scales=(3, 9), points=2, n_passes=3, random_state=0
    ).fit(X, y, groups)
    fitted["map_votes_phases"] = StreamRecognizer(n_phases=3, n_passes=3, random_state=0).fit(
        X, y, groups
    )
    # The k-NN head with the decoder settings chosen for it.
    earlier = {"evidence_weight": 0.3, "duration_fraction": 0.5, "shown_evidence_weight": 0.7}
    fitted["neighbours"] = StreamRecognizer(
        head="neighbours", **earlier, n_passes=3, random_state=0
    ).fit(X, y, groups)
    return fitted


@pytest.mark.parametrize("head", ["hsmm", "neighbours", "map_votes", "map_votes_phases"])
def test_segments_clearly_separated_actions_with_background(by_decoder, stream, head):
    labels, segments = segment(by_decoder[head], stream.frames)
    assert frame_accuracy(stream.labels, labels) >= 0.7
    background = stream.labels == -1
    assert np.mean(labels[background] == -1) >= 0.8
    assert segment_f1(stream.segments, segments, iou=0.5) >= 0.6
    assert edit_score(stream.segments, segments) >= 0.6
    assert len(segments) <= 1.5 * len(stream.segments)
    # Shuffled labels score nothing: the score comes from recognition.
    assert segment_f1(stream.segments, [s._replace(label=-2) for s in segments]) == 0.0


@pytest.mark.parametrize("decoder", RECOGNIZERS)
def test_update_frame_by_frame_equals_segment(by_decoder, stream, decoder):
    recognizer = by_decoder[decoder].fresh()
    frames = stream.frames[:300]
    shown = np.array([recognizer.update(frame) for frame in frames], dtype=object)
    labels, segments, shown_offline = segment(recognizer, frames, return_shown=True)
    np.testing.assert_array_equal(shown, shown_offline)
    found = recognizer.all_segments()
    assert [s[:3] for s in found] == [s[:3] for s in segments]
    np.testing.assert_allclose([s.confidence for s in found], [s.confidence for s in segments])
    # The final labels are those of the segments.
    from_segments = np.full(len(frames), -1, dtype=object)
    for s in segments:
        from_segments[s.start_frame : s.end_frame + 1] = s.label
    np.testing.assert_array_equal(labels, from_segments)


@pytest.mark.parametrize("decoder", RECOGNIZERS)
def test_chunks_equal_frame_by_frame(by_decoder, stream, decoder):
    recognizer = by_decoder[decoder].fresh()
    whole = recognizer.update_many(stream.frames)
    segments = recognizer.all_segments()
    recognizer.reset()
    cuts = np.sort(np.random.default_rng(0).choice(np.arange(1, len(stream.frames)), 9, False))
    pieces = [recognizer.update_many(part) for part in np.split(stream.frames, cuts)]
    np.testing.assert_array_equal(np.concatenate(pieces), whole)
    found = recognizer.all_segments()
    assert [s[:3] for s in found] == [s[:3] for s in segments]
    np.testing.assert_allclose([s.confidence for s in found], [s.confidence for s in segments])


@pytest.mark.parametrize("decoder", RECOGNIZERS)
def test_a_label_is_final_after_the_lag(by_decoder, stream, data, decoder):
    recognizer = by_decoder[decoder]
    lag = recognizer.lag if decoder != "change" else recognizer.min_segment_length - 1
    *_, X_test, y_test = data
    other = make_action_stream(X_test[::-1], y_test[::-1], idle="realistic", random_state=9)
    labels = segment(recognizer, stream.frames)[0]
    for t in (40, 150, 260):
        changed = np.concatenate([stream.frames[: t + lag + 1], other.frames[:200]])
        np.testing.assert_array_equal(segment(recognizer, changed)[0][: t + 1], labels[: t + 1])


@pytest.mark.parametrize("decoder", RECOGNIZERS)
def test_the_shown_label_depends_on_past_frames_only(by_decoder, stream, data, decoder):
    *_, X_test, y_test = data
    other = make_action_stream(X_test[::-1], y_test[::-1], idle="realistic", random_state=9)
    shown = segment(by_decoder[decoder], stream.frames, return_shown=True)[2]
    for t in (40, 150, 260):
        changed = np.concatenate([stream.frames[: t + 1], other.frames[:100]])
        now = segment(by_decoder[decoder], changed, return_shown=True)[2]
        np.testing.assert_array_equal(now[: t + 1], shown[: t + 1])


@pytest.mark.parametrize("decoder", ["hsmm", "neighbours"])
def test_the_shown_weight_changes_the_shown_labels_only(by_decoder, stream, decoder):
    fitted = by_decoder[decoder]
    labels, segments, shown = segment(fitted, stream.frames, return_shown=True)
    same = fitted.fresh().set_params(shown_evidence_weight=fitted.evidence_weight).reset()
    same_labels, same_segments, same_shown = segment(same, stream.frames, return_shown=True)
    np.testing.assert_array_equal(same_labels, labels)
    assert [s[:3] for s in same_segments] == [s[:3] for s in segments]
    # With one weight, the label shown at t is the end of the final decoding's best path
    # over the frames up to t.
    for t in (40, 150, 260):
        assert segment(same, stream.frames[: t + 1])[0][-1] == same_shown[t]


@pytest.mark.parametrize("head", ["hsmm", "neighbours", "map_votes", "map_votes_phases"])
def test_idle_frames_open_no_segment(by_decoder, data, head):
    *_, X_test, _ = data
    # A person standing, swaying, walking and turning between spots: background only.
    pose = X_test[0][-1:]
    placed, gaps = realistic_gaps([pose] * 5, 15.0, np.random.RandomState(0))
    idle = np.concatenate([piece for pair in zip(placed, gaps + [pose[:0]]) for piece in pair])
    labels, segments = segment(by_decoder[head], idle)
    assert segments == []
    assert np.all(labels == -1)


def test_the_map_votes_rank_the_true_class_first(by_decoder, stream):
    """Most action frames' evidence puts their own class first; the units are labelled."""
    recognizer = by_decoder["map_votes"]
    assert recognizer.head == "map_votes"  # the default
    head = recognizer.head_
    outputs, _, observed = recognizer._front.frame_outputs([stream.frames])
    best = head.classes_[np.argmax(head.log_proba(outputs), axis=1)]
    codes = recognizer._codes(stream.labels[observed])
    action = codes < len(recognizer.classes_)
    assert np.mean(best[action] == codes[action]) >= 0.7
    # One row of class counts a unit of the map.
    assert head.unit_counts_.min() >= 0
    assert head.map_.n_units_ == len(head.unit_counts_)


def test_the_growing_grid_works_as_the_map(data, stream):
    X, y, groups, *_ = data
    recognizer = StreamRecognizer(
        head="map_votes", first="growing_grid", n_units=60, n_passes=3, random_state=0
    ).fit(X, y, groups)
    assert type(recognizer.head_.map_).__name__ == "GrowingGridTransformer"
    assert recognizer.head_.map_.n_units_ <= 60
    labels, segments = segment(recognizer, stream.frames)
    assert frame_accuracy(stream.labels, labels) >= 0.6
    assert segment_f1(stream.segments, segments, iou=0.5) >= 0.5


def test_lost_tracking_holds_the_last_good_frame(by_decoder, stream):
    recognizer = by_decoder["hsmm"]
    frames = stream.frames[:200]
    held, lost = frames.copy(), frames.copy()
    held[60:70] = frames[59]
    lost[60:70] = 0.0
    np.testing.assert_array_equal(segment(recognizer, lost)[0], segment(recognizer, held)[0])
    leading = np.concatenate([np.zeros((7, *frames.shape[1:])), frames])
    labels, segments = segment(recognizer, leading)
    assert np.all(labels[:7] == -1)
    assert all(s.start_frame >= 7 for s in segments)


def test_fit_checks_its_inputs(front_end, data):
    X, y, *_ = data
    with pytest.raises(ValueError, match="'decoder' parameter of StreamRecognizer"):
        StreamRecognizer(front_end, decoder="crf").fit(X, y)
    with pytest.raises(ValueError, match="unknown_label"):
        StreamRecognizer(front_end).fit(X, np.where(y == y[0], -1, y))
    with pytest.raises(ValueError, match="scales"):
        StreamRecognizer(front_end, scales=(0, 5)).fit(X, y)
    with pytest.raises(ValueError, match="'head' parameter of StreamRecognizer"):
        StreamRecognizer(front_end, head="forest").fit(X, y)
    with pytest.raises(ValueError, match="'first' parameter"):
        StreamRecognizer(head="map_votes", first="kmeans").fit(X, y)
    with pytest.raises(ValueError, match="'n_units' parameter"):
        StreamRecognizer(head="map_votes", n_units=2).fit(X, y)
    with pytest.raises(ValueError, match="'lag' parameter"):
        StreamRecognizer(lag=-1).fit(X, y)


def test_decoder_settings_are_checked_when_they_take_effect(by_decoder):
    """set_params without refitting: reset applies the decoder's settings, and checks them."""
    recognizer = by_decoder["hsmm"].fresh().set_params(evidence_weight=0.0)
    with pytest.raises(ValueError, match="'evidence_weight' parameter"):
        recognizer.reset()


def test_settings_of_the_decoder_apply_without_refitting(by_decoder, stream):
    fitted = by_decoder["hsmm"]
    hmm = fitted.fresh().set_params(decoder="hmm").reset()
    np.testing.assert_array_equal(
        segment(hmm, stream.frames)[0], segment(by_decoder["hmm"], stream.frames)[0]
    )


def test_saved_recognizer_gives_the_same_segments(by_decoder, stream, tmp_path):
    recognizer = by_decoder["hsmm"]
    loaded = sksom.load(sksom.save(recognizer, tmp_path / "recognizer.skops"))
    found, expected = segment(loaded, stream.frames)[1], segment(recognizer, stream.frames)[1]
    assert [s[:3] for s in found] == [s[:3] for s in expected]
    np.testing.assert_allclose([s.confidence for s in found], [s.confidence for s in expected])


@pytest.mark.parametrize(
    "bad, error, message",
    [
        ("abc", TypeError, "numbers"),
        (np.full((20, 3), 2.1e9), ValueError, "coordinate beyond"),
        (np.full((20, 3), 1e300), ValueError, "coordinate beyond"),
        ([[1, 2, 3]] * 19, ValueError, "shape"),
    ],
)
def test_bad_frames_are_named(by_decoder, stream, bad, error, message):
    recognizer = by_decoder["hsmm"].fresh()
    recognizer.update_many(stream.frames[:5])
    with pytest.raises(error, match=message) as raised:
        recognizer.update(bad)
    assert "rame 5" in str(raised.value)
    assert recognizer.n_frames_ == 5
    with pytest.raises(ValueError, match="at least 1"):
        recognizer.update_many(np.empty((0, 20, 3)))
    assert recognizer.n_frames_ == 5


def test_missing_joints_in_any_chunks_equal_frame_by_frame(by_decoder, stream):
    """Gaps re-filled once their joint reappears depend on the frames only, not on the calls."""
    recognizer = by_decoder["neighbours"].fresh()
    frames = stream.frames[:200].copy()
    rng = np.random.default_rng(0)
    for joint, start in zip(rng.integers(0, frames.shape[1], 12), rng.integers(0, 190, 12)):
        frames[start : start + rng.integers(2, 12), joint] = np.nan
    by_frame = np.array([recognizer.update(frame) for frame in frames], dtype=object)
    recognizer.reset()
    cuts = np.sort(rng.choice(np.arange(1, len(frames)), 9, replace=False))
    pieces = [recognizer.update_many(part) for part in np.split(frames, cuts)]
    np.testing.assert_array_equal(np.concatenate(pieces), by_frame)


def test_phases_split_every_action_run_into_equal_shares(by_decoder):
    recognizer = by_decoder["map_votes_phases"]
    n_actions, background = len(recognizer.classes_), len(recognizer.classes_)
    codes = np.array([background] * 3 + [0] * 7 + [2] * 3 + [background] * 2 + [1] * 9)
    phases = recognizer._phase_codes(codes)
    assert phases.tolist() == [3 * n_actions] * 3 + [0, 0, 0, 1, 1, 2, 2] + [6, 7, 8] + [
        3 * n_actions
    ] * 2 + [3, 3, 3, 4, 4, 4, 5, 5, 5]
    np.testing.assert_array_equal(recognizer.action_of_code_[phases], codes)


def test_an_actions_phases_follow_each_other_in_order(by_decoder):
    one, phased = by_decoder["map_votes"], by_decoder["map_votes_phases"]
    n_actions = len(one.classes_)
    first = np.append(np.arange(n_actions) * 3, 3 * n_actions)
    last = np.append(first[:-1] + 2, first[-1])
    switch = phased.switch_
    # Only an action's last phase leaves it, to what the action leaves to; the others
    # pass to the next phase.
    np.testing.assert_array_equal(switch[np.ix_(last, first)], one.switch_)
    for phase in np.setdiff1d(np.arange(3 * n_actions), last):
        assert switch[phase].tolist() == np.eye(len(switch))[phase + 1].tolist()
    np.testing.assert_array_equal(phased.start_[first], one.start_)
    assert phased.start_.sum() == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(switch.sum(axis=1), 1.0, atol=1e-12)


def test_phases_tell_apart_actions_that_differ_only_in_order(three_actions):
    """Two actions made of the same two movements in opposite orders: their frames and
    velocities are alike, so one class an action cannot tell them apart; phases can."""
    d = three_actions
    first = [s for s, label in zip(d.X, d.y) if label == 1]
    second = [s for s, label in zip(d.X, d.y) if label == 13]
    X = [np.concatenate(pair) for pair in zip(first, second)]
    X += [np.concatenate(pair) for pair in zip(second, first)]
    y = np.repeat([0, 1], len(first))
    groups = np.tile(d.subject[d.y == 1], 2)
    test_first = [s for s, label in zip(d.X_test, d.y_test) if label == 1]
    test_second = [s for s, label in zip(d.X_test, d.y_test) if label == 13]
    X_test = [np.concatenate(p) for p in zip(test_first, test_second)]
    X_test += [np.concatenate(p) for p in zip(test_second, test_first)]
    stream = make_action_stream(
        X_test, np.repeat([0, 1], len(test_first)), idle="realistic", random_state=0
    )
    accuracy = {}
    for n_phases in (1, 2):
        recognizer = StreamRecognizer(n_phases=n_phases, n_passes=3, random_state=0)
        labels = segment(recognizer.fit(X, y, groups), stream.frames)[0]
        action = stream.labels != -1
        accuracy[n_phases] = np.mean(labels[action] == stream.labels[action])
    assert accuracy[2] >= 0.8
    assert accuracy[2] >= accuracy[1] + 0.15
