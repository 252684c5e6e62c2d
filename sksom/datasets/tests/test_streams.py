import numpy as np
import pytest

from sksom.datasets import (
    make_action_stream,
    make_skeleton_actions,
    read_annotated_recording,
    read_segments,
)
from sksom.utils._lost_tracking import lost_frames


@pytest.fixture(scope="module")
def actions():
    data = make_skeleton_actions(n_subjects=1, n_repetitions=2, lost_tracking=0.2, random_state=0)
    return data.sequences, data.target


def test_realistic_streams_are_about_half_background(actions):
    sequences, target = actions
    stream = make_action_stream(sequences, target, idle="realistic", random_state=0)
    assert 0.35 <= np.mean(stream.labels == -1) <= 0.65
    lengths = np.diff([s[0] for s in stream.segments])
    assert lengths.max() - lengths.min() > 30  # gaps vary, up to seconds
    for (start, end, label), index in zip(stream.segments, stream.order):
        assert end - start + 1 == len(sequences[index]) and label == target[index]
        piece = stream.frames[start : end + 1]
        # Lost frames stay lost; the good ones are the action moved rigidly.
        np.testing.assert_array_equal(lost_frames(piece), lost_frames(sequences[index]))
        good = ~lost_frames(piece)
        bones = np.linalg.norm(piece[good, 1:] - piece[good, :1], axis=-1)
        original = sequences[index][good]
        np.testing.assert_allclose(
            bones, np.linalg.norm(original[:, 1:] - original[:, :1], axis=-1)
        )
    first = stream.order[0]
    np.testing.assert_array_equal(stream.frames[: len(sequences[first])], sequences[first])


def test_realistic_gaps_move_smoothly(actions):
    sequences, target = actions
    clean = [s[~lost_frames(s)] for s in sequences]
    stream = make_action_stream(clean, target, idle="realistic", random_state=1)
    step = np.linalg.norm(np.diff(stream.frames, axis=0), axis=-1).max(axis=1)
    gaps = stream.labels[1:] == -1
    # Walking 0.3 m in 0.5-6 s with sway: no frame jumps by more than 15 cm.
    assert step[gaps].max() < 0.15


def test_bad_idle_is_named(actions):
    sequences, target = actions
    with pytest.raises(ValueError, match="realistic"):
        make_action_stream(sequences, target, idle="lifelike")


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    "text, message",
    [
        ("3 10\n", "line 1: expected 'label first_frame last_frame'"),
        ("# ok\n3 10 x\n", "line 2: expected"),
        ("3 10 5\n", "line 1: frames must satisfy"),
        ("3 10 200\n", "line 1: last_frame 200 is beyond the recording's 100 frames"),
        ("-1 0 5\n", "line 1: label -1 is the background label"),
        ("3 0 20\n\n4 15 30\n", "lines 1 and 3: the segments overlap"),
    ],
)
def test_bad_labels_files_are_named(tmp_path, text, message):
    path = _write(tmp_path, "labels.txt", text)
    with pytest.raises(ValueError, match=message) as error:
        read_segments(path, n_frames=100)
    assert str(path) in str(error.value)


def test_labels_file_that_is_not_text(tmp_path):
    path = tmp_path / "labels.bin"
    path.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(ValueError, match="Cannot read the labels file"):
        read_segments(path)
    with pytest.raises(ValueError, match="Cannot read the labels file"):
        read_segments(tmp_path / "missing.txt")


def test_annotated_recording_round_trip(tmp_path, actions):
    sequences, target = actions
    stream = make_action_stream(sequences[:3], target[:3], idle=(4, 6), random_state=0)
    lines = "\n".join(
        " ".join(f"{v:.6f}" for v in joint) + " 1" for joint in stream.frames.reshape(-1, 3)
    )
    skeleton = _write(tmp_path, "rec_skeleton3D.txt", lines + "\n")
    labels = _write(
        tmp_path,
        "rec_labels.txt",
        "".join(f"{label} {s} {e}\n" for s, e, label in stream.segments[::-1]),
    )
    recording = read_annotated_recording(skeleton, labels)
    assert recording.segments == stream.segments
    np.testing.assert_array_equal(recording.labels, stream.labels)
    np.testing.assert_allclose(recording.frames, stream.frames, atol=1e-6)
