import numpy as np
import pytest

from sksom.online import detection_delay, edit_score, make_action_stream, segment_f1
from sksom.online._segmenter import LabelSegmenter

LABELS = np.array(["a", "b", "c", None], dtype=object)  # code 3: unknown


def _feed(codes, min_length, chunks=None):
    segmenter = LabelSegmenter(LABELS, min_length)
    codes = np.asarray(codes)
    confidences = np.linspace(0.5, 1.0, len(codes))
    parts = np.split(np.arange(len(codes)), [] if chunks is None else chunks)
    shown = np.concatenate([segmenter.feed(codes[p], confidences[p]) for p in parts])
    return shown, segmenter


def test_short_flickers_stay_inside_the_open_segment():
    codes = [0] * 6 + [1] * 2 + [0] * 6 + [2] * 5
    shown, segmenter = _feed(codes, min_length=3)
    assert [s[:3] for s in segmenter.closed] == [(0, 13, "a")]
    assert segmenter.open_segment()[:3] == (14, 18, "c")
    # The change is shown once the new code has lasted min_length frames.
    assert shown.tolist() == [3, 3] + [0] * 14 + [2] * 3


def test_unknown_closes_a_segment_without_opening_one():
    shown, segmenter = _feed([1] * 4 + [3] * 4 + [1] * 4, min_length=2)
    assert [s[:3] for s in segmenter.closed] == [(0, 3, "b")]
    assert segmenter.open_segment()[:3] == (8, 11, "b")
    assert shown[5:7].tolist() == [3, 3]


def test_segment_confidence_is_the_mean_over_its_own_label():
    segmenter = LabelSegmenter(LABELS, 1)
    segmenter.feed(np.array([0, 0, 0, 1]), np.array([0.2, 0.4, 0.6, 0.9]))
    assert segmenter.closed[0].confidence == pytest.approx(0.4)


@pytest.mark.parametrize("seed", range(5))
def test_any_chunking_gives_the_same_segments(seed):
    rng = np.random.default_rng(seed)
    codes = np.repeat(rng.integers(0, 4, 40), rng.integers(1, 6, 40))
    whole, reference = _feed(codes, min_length=3)
    cuts = np.sort(rng.choice(np.arange(1, len(codes)), 7, replace=False))
    chunked, segmenter = _feed(codes, min_length=3, chunks=cuts)
    np.testing.assert_array_equal(chunked, whole)
    assert segmenter.open_segment() == reference.open_segment() or (
        segmenter.open_segment()[:3] == reference.open_segment()[:3]
    )
    found, expected = segmenter.closed, reference.closed
    assert [s[:3] for s in found] == [s[:3] for s in expected]
    np.testing.assert_allclose([s[3] for s in found], [s[3] for s in expected])


def test_segment_scores():
    truth = [(0, 9, 1), (20, 29, 2)]
    assert segment_f1(truth, truth) == 1.0 and edit_score(truth, truth) == 1.0
    shifted = [(6, 15, 1), (26, 35, 2)]  # IoU 4/16
    assert segment_f1(truth, shifted) == 0.0
    assert segment_f1(truth, shifted, iou=0.2) == 1.0
    assert segment_f1(truth, [(0, 9, 2), (20, 29, 1)]) == 0.0
    # One true segment cannot be matched twice.
    assert segment_f1([(0, 9, 1)], [(0, 9, 1), (0, 8, 1)]) == pytest.approx(2 / 3)
    assert edit_score(truth, [(0, 9, 1)]) == 0.5
    y_pred = np.full(30, -1)
    y_pred[23:30] = 2
    assert detection_delay(truth, y_pred) == (3.0, 0.5)


def test_stream_concatenates_sequences_with_idle_transitions():
    rng = np.random.default_rng(0)
    sequences = [rng.normal(size=(n, 4, 3)) for n in (5, 8, 6)]
    stream = make_action_stream(sequences, [3, 1, 2], idle=(2, 4), random_state=0)
    assert len(stream.frames) == len(stream.labels)
    for (start, end, label), index in zip(stream.segments, stream.order):
        np.testing.assert_array_equal(stream.frames[start : end + 1], sequences[index])
        assert np.all(stream.labels[start : end + 1] == label)
    gaps = [b[0] - a[1] - 1 for a, b in zip(stream.segments, stream.segments[1:])]
    assert all(2 <= g <= 4 for g in gaps)
    assert np.sum(stream.labels == -1) == sum(gaps)
    with pytest.raises(ValueError, match="idle"):
        make_action_stream(sequences, [3, 1, 2], idle=(4, 2))
