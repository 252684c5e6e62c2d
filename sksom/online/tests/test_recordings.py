"""StreamRecognizer trained on annotated recordings, and the map head."""

import numpy as np
import pytest

from sksom.online import (
    StreamRecognizer,
    make_action_stream,
    reorder_actions,
    segment,
    segment_f1,
)
from sksom.pipelines import make_action_pipeline

SMALL_MAP = {"first_n_rows": 6, "first_n_columns": 6}


def _recording(actions, labels, gaps):
    """Actions with the given gap frames after each but the last; labels -1 in the gaps."""
    pieces, frame_labels = [], []
    for i, (action, label) in enumerate(zip(actions, labels)):
        pieces.append(action)
        frame_labels.append(np.full(len(action), label))
        if i < len(gaps):
            pieces.append(gaps[i])
            frame_labels.append(np.full(len(gaps[i]), -1))
    return np.concatenate(pieces), np.concatenate(frame_labels)


@pytest.fixture(scope="module")
def recordings(three_actions):
    """One generated recording a training subject, its real-looking gaps, and a test one."""
    d = three_actions
    train = []
    for subject in np.unique(d.subject):
        mine = np.flatnonzero(d.subject == subject)
        stream = make_action_stream([d.X[i] for i in mine], d.y[mine], idle="realistic",
                                    random_state=int(subject))  # fmt: skip
        train.append(stream)
    test = make_action_stream(d.X_test, d.y_test, idle="realistic", random_state=7)
    return train, test


@pytest.fixture(scope="module")
def map_pipeline(three_actions):
    d = three_actions
    return make_action_pipeline(**SMALL_MAP, random_state=0).fit(d.X, d.y)


@pytest.fixture(scope="module")
def map_recognizer(recordings, map_pipeline):
    train, _ = recordings
    return StreamRecognizer(map_pipeline, head="map", random_state=0).fit(
        [s.frames for s in train], [s.labels for s in train]
    )


def test_labels_and_segment_lists_train_the_same_recognizer(recordings, map_pipeline):
    train, _ = recordings
    frames = [s.frames for s in train]
    by_labels = StreamRecognizer(map_pipeline, head="map", random_state=0).fit(
        frames, [s.labels for s in train]
    )
    by_segments = StreamRecognizer(map_pipeline, head="map", random_state=0).fit(
        frames, [s.segments for s in train]
    )
    np.testing.assert_array_equal(by_labels.head_.coef_, by_segments.head_.coef_)
    np.testing.assert_array_equal(by_labels.switch_, by_segments.switch_)


def test_the_map_head_segments_a_held_out_recording(map_recognizer, recordings):
    _, test = recordings
    labels, segments = segment(map_recognizer, test.frames)
    found = [s[:3] for s in segments]
    assert segment_f1(test.segments, found) >= 0.8
    assert np.mean(labels[test.labels == -1] == -1) >= 0.8


def test_the_map_head_frame_by_frame_equals_segment(map_recognizer, recordings):
    _, test = recordings
    recognizer = map_recognizer.fresh()
    shown = np.array([recognizer.update(frame) for frame in test.frames[:120]])
    _, _, expected = segment(map_recognizer, test.frames[:120], return_shown=True)
    np.testing.assert_array_equal(shown, expected)


def test_the_order_of_the_actions_in_the_recordings_is_not_learnt(three_actions, map_pipeline):
    # The same actions and the same gaps, the actions in two different orders: the decoder
    # (durations, transitions, start) must be the same, so no scripted order is learnt.
    d = three_actions
    rng = np.random.default_rng(0)
    gaps = [rng.normal(d.X[0][0], 0.01, size=(n, *d.X[0].shape[1:])) for n in (9, 14, 6, 11)]
    order = np.concatenate([np.flatnonzero(d.y == label)[:2] for label in np.unique(d.y)])[:5]
    recordings = [_recording([d.X[i] for i in o], d.y[o], gaps) for o in (order, order[::-1])]
    fitted = [
        StreamRecognizer(map_pipeline, head="map", random_state=0).fit([frames], [labels])
        for frames, labels in recordings
    ]
    for name in ("switch_", "start_", "shortest_duration_", "mean_duration_"):
        np.testing.assert_array_equal(getattr(fitted[0], name), getattr(fitted[1], name))
    actions = len(fitted[0].classes_)
    off_diagonal = fitted[0].switch_[:actions, :actions][~np.eye(actions, dtype=bool)]
    assert np.all(off_diagonal == off_diagonal[0])  # any next action equally likely


def test_recordings_and_cut_out_actions_mix(three_actions, recordings, map_pipeline):
    d = three_actions
    train, test = recordings
    recognizer = StreamRecognizer(map_pipeline, head="map", random_state=0).fit(
        [train[0].frames, *d.X], [train[0].labels, *d.y]
    )
    assert recognizer.classes_.tolist() == sorted(set(d.y))
    labels, _ = segment(recognizer, test.frames)
    assert labels.shape == test.labels.shape


def test_the_growing_grid_works_as_the_map(three_actions, recordings):
    d = three_actions
    train, test = recordings
    grid = make_action_pipeline(first="growing_grid", variant="pyramid", random_state=0)
    grid.set_params(first__max_units=36).fit(d.X, d.y)
    recognizer = StreamRecognizer(grid, head="map", random_state=0).fit(
        [s.frames for s in train], [s.labels for s in train]
    )
    _, segments = segment(recognizer, test.frames)
    assert segment_f1(test.segments, [s[:3] for s in segments]) >= 0.6


@pytest.mark.parametrize(
    "y, message",
    [
        ([np.zeros(3)], r"y\[0\] must be a label .* 50 labels"),
        ([[(10, 60, 1)]], r"segment \(10, 60, 1\) is not within its 50 frames"),
        ([np.full(50, -1)], "holds no action"),
    ],
)
def test_bad_recording_labels_are_named(map_pipeline, y, message):
    frames = np.random.default_rng(0).normal(size=(50, 20, 3))
    with pytest.raises(ValueError, match=message):
        StreamRecognizer(map_pipeline, head="map").fit([frames], y)


def test_a_pipeline_without_a_first_map_is_refused_for_the_map_head(three_actions):
    d = three_actions
    from sksom.online import make_stream_front_end

    front = make_stream_front_end("moving_pose").fit(d.X)
    with pytest.raises(ValueError, match="needs a pipeline with a first map named 'first'"):
        StreamRecognizer(front, head="map").fit(d.X, d.y)


@pytest.mark.parametrize("seed", range(5))
def test_reorder_actions_moves_whole_actions_and_keeps_the_gaps(seed):
    rng = np.random.default_rng(seed)
    lengths = rng.integers(1, 6, size=9)
    labels = np.repeat(np.where(np.arange(9) % 2 == seed % 2, -1, rng.integers(1, 4, 9)), lengths)
    frames = np.arange(len(labels), dtype=float)[:, None] * np.ones((1, 3))
    new_frames, new_labels = reorder_actions(frames, labels, random_state=seed)

    # the gaps stay, in their order, between the same numbers of actions
    np.testing.assert_array_equal(new_frames[new_labels == -1], frames[labels == -1])
    is_gap = np.r_[True, np.diff(labels == -1) != 0]
    assert (labels[is_gap] == -1).tolist() == (
        new_labels[np.r_[True, np.diff(new_labels == -1) != 0]] == -1
    ).tolist()
    assert sorted(new_frames[:, 0].tolist()) == frames[:, 0].tolist()  # every frame once
    # every frame keeps its own label: whole actions move
    np.testing.assert_array_equal(labels[new_frames[:, 0].astype(int)], new_labels)
    assert not np.shares_memory(new_frames, frames)
