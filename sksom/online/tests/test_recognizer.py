import copy

import numpy as np
import pytest
from sklearn.exceptions import NotFittedError
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler

from sksom.online import (
    OnlineActionRecognizer,
    detection_delay,
    fit_on_windows,
    frame_accuracy,
    make_action_stream,
    segment,
    segment_f1,
)
from sksom.pipelines import make_action_pipeline

WINDOW = 10


@pytest.fixture(scope="module")
def data(three_actions):
    d = three_actions
    return d.X, d.y, d.X_test, d.y_test


@pytest.fixture(scope="module")
def pipeline(data):
    X, y, _, _ = data
    pipe = make_action_pipeline(variant="ordered", random_state=0).set_params(
        first__n_rows=8, first__n_columns=8, second__n_rows=8, second__n_columns=8
    )
    return pipe.fit(X, y)


@pytest.fixture(scope="module")
def windowed(pipeline, data):
    X, y, _, _ = data
    return fit_on_windows(pipeline, X, y, window=WINDOW)


@pytest.fixture(scope="module")
def stream(data):
    _, _, X_test, y_test = data
    return make_action_stream(X_test, y_test, idle=(10, 15), random_state=2)


def test_segments_match_clearly_separated_actions(windowed, stream):
    recognizer = OnlineActionRecognizer(windowed, window=WINDOW)
    labels, segments = segment(recognizer, stream.frames)
    assert frame_accuracy(stream.labels, labels) >= 0.7
    assert segment_f1(stream.segments, segments, iou=0.5) >= 0.6
    delay, detected = detection_delay(stream.segments, labels)
    assert detected == 1.0
    assert delay < 20
    # A model with shuffled labels must not find them: the score comes from recognition.
    assert segment_f1(stream.segments, [s._replace(label=-2) for s in segments]) == 0.0


def _frame_by_frame(recognizer, frames):
    return np.array([recognizer.update(frame) for frame in frames], dtype=object)


def test_update_frame_by_frame_equals_segment(windowed, stream):
    recognizer = OnlineActionRecognizer(windowed, window=WINDOW, min_confidence=0.5)
    labels, segments = segment(recognizer, stream.frames)
    assert recognizer.n_frames_ == 0  # segment() leaves the given recognizer alone
    online = _frame_by_frame(recognizer, stream.frames)
    np.testing.assert_array_equal(online, labels)
    found = recognizer.all_segments()
    assert [s[:3] for s in found] == [s[:3] for s in segments]
    np.testing.assert_allclose([s.confidence for s in found], [s.confidence for s in segments])
    assert found[:-1] == recognizer.segments_[: len(found) - 1]


@pytest.mark.parametrize("probability_window", [1, 4])
def test_update_many_in_any_chunks_equals_frame_by_frame(windowed, stream, probability_window):
    recognizer = OnlineActionRecognizer(
        windowed, window=WINDOW, probability_window=probability_window
    )
    whole = recognizer.update_many(stream.frames)
    one_by_one = _frame_by_frame(recognizer.reset(), stream.frames[:80])
    np.testing.assert_array_equal(one_by_one, whole[:80])
    recognizer.reset()
    cuts = np.sort(np.random.default_rng(0).choice(len(stream.frames), 12, replace=False))
    pieces = [recognizer.update_many(part) for part in np.split(stream.frames, cuts)]
    np.testing.assert_array_equal(np.concatenate(pieces), whole)


def test_map_outputs_do_not_depend_on_the_block(windowed, stream):
    # A projection after a prototype map is looked up per winner: BLAS would round the same
    # prototype's projection differently in blocks of other sizes, and the exact comparison
    # of key activations would see a change where the winner stays.
    front = OnlineActionRecognizer(windowed, window=WINDOW)._front
    prepared = front.prepare(stream.frames[:60])
    positions = np.arange(len(prepared))
    starts = front.window_starts(0, positions)
    block = front.map_outputs(prepared, starts, positions)
    alone = [
        front.map_outputs(prepared, starts[i : i + 1], positions[i : i + 1]) for i in positions
    ]
    np.testing.assert_array_equal(np.concatenate(alone), block)


def test_labels_are_causal(windowed, stream):
    recognizer = OnlineActionRecognizer(windowed, window=WINDOW)
    labels, _ = segment(recognizer, stream.frames)
    cut = len(stream.frames) // 2
    prefix, _ = segment(recognizer, stream.frames[:cut])
    np.testing.assert_array_equal(prefix, labels[:cut])


def test_reset_isolates_streams(windowed, stream, data):
    _, _, X_test, y_test = data
    other = make_action_stream(X_test, y_test, random_state=5).frames
    recognizer = OnlineActionRecognizer(windowed, window=WINDOW)
    recognizer.update_many(stream.frames)
    recognizer.reset()
    assert recognizer.n_frames_ == 0 and recognizer.segments_ == []
    after_reset = recognizer.update_many(other)
    fresh = OnlineActionRecognizer(windowed, window=WINDOW).update_many(other)
    np.testing.assert_array_equal(after_reset, fresh)


def test_lost_tracking_holds_the_last_good_frame(windowed, stream):
    frames = stream.frames[:120]
    held, lost = frames.copy(), frames.copy()
    held[40:46] = frames[39]
    lost[40:46] = 0.0
    recognizer = OnlineActionRecognizer(windowed, window=WINDOW)
    np.testing.assert_array_equal(segment(recognizer, lost)[0], segment(recognizer, held)[0])
    # Before the first good frame nothing is observed and nothing is said.
    leading = np.concatenate([np.zeros((7, *frames.shape[1:])), frames])
    labels, segments = segment(recognizer, leading)
    assert np.all(labels[:7] == -1)
    assert segments[0].start_frame >= 7
    np.testing.assert_array_equal(labels[7:], segment(recognizer, frames)[0])


@pytest.mark.parametrize(
    "bad, message",
    [
        (lambda f: f[:19], "shape"),
        (lambda f: np.where(np.arange(20)[:, None] == 3, np.nan, f), "NaN"),
        (lambda f: np.full_like(f, np.inf), "NaN or inf"),
    ],
)
def test_bad_frames_raise_and_leave_the_state_untouched(windowed, stream, bad, message):
    frames = stream.frames[:60]
    recognizer = OnlineActionRecognizer(windowed, window=WINDOW)
    before = recognizer.update_many(frames[:30])
    state = (recognizer.n_frames_, recognizer.label_, recognizer.confidence_)
    with pytest.raises(ValueError, match=message) as error:
        recognizer.update(bad(frames[30]))
    assert "Frame 30" in str(error.value) or "frame 30" in str(error.value)
    assert (recognizer.n_frames_, recognizer.label_, recognizer.confidence_) == state
    rest = recognizer.update_many(frames[30:])
    np.testing.assert_array_equal(np.concatenate([before, rest]), segment(recognizer, frames)[0])


def test_bad_frame_inside_a_batch_is_named(windowed, stream):
    frames = stream.frames[:20].copy()
    frames[13, 2, 1] = np.nan
    recognizer = OnlineActionRecognizer(windowed, window=WINDOW)
    with pytest.raises(ValueError, match="Frame 13 of the stream contains NaN"):
        recognizer.update_many(frames)
    assert recognizer.n_frames_ == 0


def test_parameters_and_pipeline_are_checked(pipeline):
    with pytest.raises(ValueError, match="window must be an integer >= 1"):
        OnlineActionRecognizer(pipeline, window=0)
    with pytest.raises(ValueError, match="min_confidence"):
        OnlineActionRecognizer(pipeline, min_confidence=1.5)
    with pytest.raises(ValueError, match="no step that encodes a sequence"):
        OnlineActionRecognizer(Pipeline([("scale", StandardScaler().fit([[0.0], [1.0]]))]))
    with pytest.raises(NotFittedError):
        OnlineActionRecognizer(make_action_pipeline(variant="ordered"))


def test_fit_on_windows_leaves_the_pipeline_alone(pipeline, data):
    X, y, _, _ = data
    weights = pipeline.named_steps["second"].weights_.copy()
    first = copy.deepcopy(pipeline.named_steps["first"].weights_)
    windowed = fit_on_windows(pipeline, X, y, window=WINDOW, stride=2)
    np.testing.assert_array_equal(pipeline.named_steps["second"].weights_, weights)
    np.testing.assert_array_equal(windowed.named_steps["first"].weights_, first)
    assert windowed.named_steps["second"] is not pipeline.named_steps["second"]
    second = windowed.named_steps["second"]
    assert second.get_params() == pipeline.named_steps["second"].get_params()
    np.testing.assert_array_equal(windowed.classes_, pipeline.classes_)


def test_fit_on_windows_reports_its_stages_when_verbose(pipeline, data, capsys):
    X, y, _, _ = data
    fit_on_windows(pipeline, X[:4], y[:4], window=WINDOW, stride=4)
    assert capsys.readouterr().out == ""

    fit_on_windows(pipeline, X[:4], y[:4], window=WINDOW, stride=4, verbose=True)
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("fit_on_windows: front end: 4 sequences")
    assert "second -> label on" in lines[1] and "windows" in lines[1]
    assert lines[-1].startswith("fit_on_windows: done (") and lines[-1].endswith("s so far)")


def test_windows_help_on_partial_actions(pipeline, windowed, data):
    """Trained on windows, the head names the first part of an action more often."""
    _, _, X_test, y_test = data
    halves = [s[: len(s) // 2] for s in X_test]
    whole = OnlineActionRecognizer(pipeline, window=WINDOW).predict_sequences(halves)[0]
    parts = OnlineActionRecognizer(windowed, window=WINDOW).predict_sequences(halves)[0]
    assert np.mean(parts == y_test) >= np.mean(whole == y_test)
    assert np.mean(parts == y_test) > 1 / 3


def test_smoothing_is_the_old_name_of_probability_window(windowed, stream):
    with pytest.warns(FutureWarning, match="'smoothing' was renamed 'probability_window'"):
        old = OnlineActionRecognizer(windowed, window=WINDOW, smoothing=4)
    new = OnlineActionRecognizer(windowed, window=WINDOW, probability_window=4)
    assert old.get_params() == new.get_params()
    assert old.update_many(stream.frames).tolist() == new.update_many(stream.frames).tolist()


def test_the_head_carries_its_window_and_context(pipeline, data, tmp_path):
    """Set once, in fit_on_windows: the recognizer reads them, a different value is an error."""
    import sksom

    X, y, _, _ = data
    windowed = fit_on_windows(pipeline, X[:6], y[:6], window=7, context=30, stride=4)
    assert (windowed.window_, windowed.context_) == (7, 30)
    recognizer = OnlineActionRecognizer(windowed)
    assert (recognizer.window, recognizer.context) == (7, 30)
    assert OnlineActionRecognizer(windowed, window=7, context=30).get_params() == (
        recognizer.get_params()
    )
    with pytest.raises(
        ValueError, match=r"window=10, but .* trained by fit_on_windows with window=7"
    ):
        OnlineActionRecognizer(windowed, window=10)
    with pytest.raises(ValueError, match=r"context=40, but .* with context=30.*context=None"):
        OnlineActionRecognizer(windowed, context=40)
    # A pipeline whose head saw whole sequences: the defaults, or any value given.
    untrained = OnlineActionRecognizer(pipeline)
    assert (untrained.window, untrained.context) == (10, 40)
    assert OnlineActionRecognizer(pipeline, window=7, context=30).window == 7
    # The values travel with a saved model.
    sksom.save(windowed, tmp_path / "windowed.skops")
    loaded = sksom.load(tmp_path / "windowed.skops")
    assert (OnlineActionRecognizer(loaded).window, OnlineActionRecognizer(loaded).context) == (
        7,
        30,
    )
