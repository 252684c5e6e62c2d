import numpy as np
import pytest
from sklearn.model_selection import LeaveOneGroupOut

from sksom.datasets import (
    PRECOG_ACTION_NAMES,
    PRECOG_TRAIN_PERSONS,
    cut_out_actions,
    load_precog,
)
from sksom.model_selection import CrossSubjectSplit
from sksom.utils._testing import needs_data_set

needs_real_data = needs_data_set("precog")
HEADER = "; ".join(f"Joint{j}" for j in range(20))


def _write_recording(folder, name, frames, labels):
    lines = [HEADER]
    for frame, label in zip(frames, labels, strict=True):
        joints = ";".join(" ".join(f"{v:.17g}" for v in joint) for joint in frame)
        lines.append(f"{joints};{label}")
    (folder / f"{name}.csv").write_text("\n".join(lines) + "\n")


@pytest.fixture
def precog_folder(tmp_path):
    """Scripts 1-2 by persons 1-2, in the files' labels (0 no action); Seq2_2 all zeros."""
    folder = tmp_path / "precog"
    folder.mkdir()
    rng = np.random.default_rng(0)
    written = {}
    for script in (1, 2):
        for person in (1, 2):
            labels = np.array([0, 0, 3, 3, 3, 0, 5, 5, 2, 2, 0][: 9 + person])
            frames = rng.uniform(-1, 3, size=(len(labels), 20, 3))
            written[f"Seq{script}_{person}"] = (frames, labels)
    written["Seq2_2"] = (np.zeros_like(written["Seq2_2"][0]), written["Seq2_2"][1])
    for name, (frames, labels) in written.items():
        _write_recording(folder, name, frames, labels)
    (folder / "README.original.md").write_text("not a recording")
    return folder, written


def test_recordings_match_the_files_and_no_action_is_the_background(precog_folder):
    folder, written = precog_folder
    data = load_precog(folder)

    assert data.ids.tolist() == ["Seq1_1", "Seq2_1", "Seq1_2"]
    assert data.person.tolist() == [1, 1, 2]
    assert data.script.tolist() == [1, 2, 1]
    for name, frames, labels in zip(data.ids, data.frames, data.labels, strict=True):
        np.testing.assert_array_equal(frames, written[name][0])
        np.testing.assert_array_equal(labels, np.where(written[name][1] == 0, -1, written[name][1]))
    assert data.segments[0] == [(2, 4, 3), (6, 7, 5), (8, 9, 2)]
    assert data.action_names == PRECOG_ACTION_NAMES
    assert data.layout.name == "kinect_v1"
    assert data.background == -1


def test_all_zero_recording_is_left_out_with_the_reason(precog_folder):
    folder, _ = precog_folder
    data = load_precog(folder)

    assert data.skipped == [("Seq2_2", "all 11 frames are all-zero (tracking lost)")]
    assert "Seq2_2" in data.DESCR


def test_background_label_can_be_chosen_but_not_an_action(precog_folder):
    folder, written = precog_folder
    data = load_precog(folder, background=0)
    np.testing.assert_array_equal(data.labels[0], written["Seq1_1"][1])
    with pytest.raises(ValueError, match="background=3 is an action label"):
        load_precog(folder, background=3)


def test_persons_selects_recordings_and_is_checked(precog_folder):
    folder, _ = precog_folder
    assert load_precog(folder, persons=[2]).ids.tolist() == ["Seq1_2"]
    with pytest.raises(ValueError, match="integers from 1 to 12"):
        load_precog(folder, persons=[13])


def test_malformed_line_names_the_file_and_line(tmp_path):
    folder = tmp_path / "precog"
    folder.mkdir()
    (folder / "Seq1_1.csv").write_text(HEADER + "\n" + ";".join(["1 2 3"] * 19) + ";0\n")
    with pytest.raises(ValueError, match=r"Seq1_1.csv, line 2: expected 20 joints"):
        load_precog(folder)
    (folder / "Seq1_1.csv").write_text(HEADER + "\n" + ";".join(["1 2 3"] * 20) + ";9\n")
    with pytest.raises(ValueError, match=r"line 2: the label must be an integer 0-8, got 9"):
        load_precog(folder)


def test_a_folder_without_recordings_is_reported(tmp_path):
    with pytest.raises(FileNotFoundError, match="No PRECOG recordings"):
        load_precog(tmp_path)


def test_cut_out_actions_are_the_labelled_frames_of_their_person(precog_folder):
    folder, _ = precog_folder
    data = load_precog(folder)
    actions = cut_out_actions(data)

    n_segments = sum(len(s) for s in data.segments)
    assert len(actions.sequences) == len(actions.target) == n_segments
    for seq, label, person, r, start in zip(
        actions.sequences, actions.target, actions.subject, actions.recording, actions.start
    ):
        assert (data.labels[r][start : start + len(seq)] == label).all()
        np.testing.assert_array_equal(seq, data.frames[r][start : start + len(seq)])
        assert person == data.person[r]
        assert not np.shares_memory(seq, data.frames[r])
    assert actions.ids[0] == "Seq1_1:2-4"


def test_cut_out_actions_without_segments_is_an_error():
    from sklearn.utils import Bunch

    with pytest.raises(ValueError, match="no labelled segment"):
        cut_out_actions(Bunch(frames=[np.zeros((3, 20, 3))], segments=[[]]))


@needs_real_data
def test_real_precog_has_its_documented_size_and_defects():
    data = load_precog()
    assert len(data.frames) == 70
    assert [i for i, _ in data.skipped] == ["Seq2_10", "Seq4_10"]
    assert sum(len(f) for f in data.frames) + 206 + 229 == 19219
    assert sorted(np.unique(np.concatenate(data.labels)).tolist()) == [-1, *range(1, 9)]
    for labels, segments in zip(data.labels, data.segments, strict=True):
        labelled = np.zeros(len(labels), dtype=bool)
        for start, end, _ in segments:
            labelled[start : end + 1] = True
        assert (labelled == (labels != -1)).all()


@needs_real_data
def test_real_precog_splits_never_share_a_person():
    data = load_precog()
    splits = [
        *CrossSubjectSplit(PRECOG_TRAIN_PERSONS).split(data.frames, groups=data.person),
        *LeaveOneGroupOut().split(data.frames, groups=data.person),
    ]
    assert len(splits) == 13
    for train, test in splits:
        assert not set(data.person[train]) & set(data.person[test])
        # every script is on both sides: only the persons are held out
        assert set(data.script[test]) <= set(data.script[train])
