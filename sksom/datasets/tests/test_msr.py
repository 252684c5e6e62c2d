import os
from pathlib import Path

import numpy as np
import pytest

from sksom.datasets import (
    ACTION_SUBSETS,
    MSR_ACTION_NAMES,
    load_msr_action3d,
    read_skeleton_file,
)
from sksom.skeleton import get_layout
from sksom.utils._testing import needs_data_set

needs_real_data = needs_data_set("msr_action3d")


def _write_sequence(folder, seq_id, skeletons):
    confidence = np.ones(skeletons.shape[:2] + (1,))
    rows = np.concatenate([skeletons, confidence], axis=2).reshape(-1, 4)
    path = folder / f"{seq_id}_skeleton3D.txt"
    np.savetxt(path, rows, fmt="%.17g")
    return path


def _random_skeletons(rng, n_frames):
    return rng.uniform(-1, 3, size=(n_frames, 20, 3))


@pytest.fixture
def msr_folder(tmp_path):
    """A small fake MSR-Action3D: 3 actions x 3 subjects x 2 executions, with defects.

    ``a02_s02_e01`` is all zeros; ``a03_s03_e02`` has lost frames 1 and 3 of 5.
    """
    folder = tmp_path / "msr_action3d"
    folder.mkdir()
    rng = np.random.default_rng(0)
    written = {}
    for action in (1, 2, 3):
        for subject in (1, 2, 3):
            for execution in (1, 2):
                seq_id = f"a{action:02d}_s{subject:02d}_e{execution:02d}"
                written[seq_id] = _random_skeletons(rng, 3 + action + subject)
    written["a02_s02_e01"] = np.zeros((6, 20, 3))
    lost = _random_skeletons(rng, 5)
    lost[[1, 3]] = 0.0
    written["a03_s03_e02"] = lost
    for seq_id, skeletons in written.items():
        _write_sequence(folder, seq_id, skeletons)
    (folder / "README.txt").write_text("not a skeleton file")
    return folder, written


def test_bunch_fields_match_the_files(msr_folder):
    folder, written = msr_folder
    data = load_msr_action3d(folder, lost_tracking="keep")

    expected_ids = sorted(set(written) - {"a02_s02_e01"})
    assert data.ids.tolist() == expected_ids
    for seq_id, seq in zip(data.ids, data.sequences):
        assert seq.dtype == np.float64
        np.testing.assert_array_equal(seq, written[seq_id])
    assert data.target.tolist() == [int(i[1:3]) for i in expected_ids]
    assert data.subject.tolist() == [int(i[5:7]) for i in expected_ids]
    assert data.execution.tolist() == [int(i[9:11]) for i in expected_ids]
    assert data.action_names == MSR_ACTION_NAMES
    assert data.layout.joints == get_layout("msr_action3d").joints
    assert data.frame_rate == 15.0
    assert "a02_s02_e01" in data.DESCR


@pytest.mark.parametrize("policy", ["drop", "keep", "error"])
def test_all_zero_file_is_skipped_and_reported_under_every_policy(tmp_path, policy):
    folder = tmp_path / "msr"
    folder.mkdir()
    _write_sequence(folder, "a01_s01_e01", _random_skeletons(np.random.default_rng(1), 4))
    _write_sequence(folder, "a13_s09_e02", np.zeros((7, 20, 3)))

    data = load_msr_action3d(folder, lost_tracking=policy)

    assert data.ids.tolist() == ["a01_s01_e01"]
    assert [seq_id for seq_id, _ in data.skipped] == ["a13_s09_e02"]
    assert "all 7 frames are all-zero" in data.skipped[0][1]


def test_drop_removes_exactly_the_lost_frames(msr_folder):
    folder, written = msr_folder
    data = load_msr_action3d(folder, lost_tracking="drop")

    index = data.ids.tolist().index("a03_s03_e02")
    np.testing.assert_array_equal(data.sequences[index], written["a03_s03_e02"][[0, 2, 4]])
    assert data.lost_frames[index] == 2
    assert np.count_nonzero(data.lost_frames) == 1
    assert all(np.any(seq.reshape(len(seq), -1), axis=1).all() for seq in data.sequences)


def test_keep_leaves_the_zero_frames_and_counts_them(msr_folder):
    folder, written = msr_folder
    data = load_msr_action3d(folder, lost_tracking="keep")

    index = data.ids.tolist().index("a03_s03_e02")
    np.testing.assert_array_equal(data.sequences[index], written["a03_s03_e02"])
    assert data.lost_frames[index] == 2


def test_error_policy_names_the_file_and_frame(msr_folder):
    folder, _ = msr_folder
    with pytest.raises(ValueError, match=r"a03_s03_e02_skeleton3D\.txt: 2 of 5 .*frame 1"):
        load_msr_action3d(folder, lost_tracking="error")


def test_malformed_file_names_the_file_and_line(msr_folder):
    folder, _ = msr_folder
    path = folder / "a01_s01_e01_skeleton3D.txt"
    lines = path.read_text().splitlines()
    lines[6] = "0.1 0.2 zero 1"
    path.write_text("\n".join(lines) + "\n")

    with pytest.raises(ValueError, match=r"a01_s01_e01_skeleton3D\.txt, line 7: 'zero'"):
        load_msr_action3d(folder)


def test_truncated_file_names_the_file(msr_folder):
    folder, _ = msr_folder
    path = folder / "a02_s01_e02_skeleton3D.txt"
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:-3]) + "\n")

    with pytest.raises(ValueError, match=r"a02_s01_e02_skeleton3D\.txt: .*truncated"):
        load_msr_action3d(folder)


def test_a_three_column_file_is_malformed(msr_folder):
    folder, _ = msr_folder
    np.savetxt(folder / "a01_s01_e01_skeleton3D.txt", np.ones((40, 3)))

    with pytest.raises(ValueError, match=r"a01_s01_e01_skeleton3D\.txt, line 1: expected 4"):
        load_msr_action3d(folder)


def test_default_path_comes_from_sksom_data(msr_folder, monkeypatch):
    folder, _ = msr_folder
    monkeypatch.setenv("SKSOM_DATA", str(folder.parent))

    assert load_msr_action3d().ids.tolist() == load_msr_action3d(folder).ids.tolist()


def test_the_data_root_instead_of_its_msr_folder_gets_a_hint(msr_folder):
    folder, _ = msr_folder
    with pytest.raises(FileNotFoundError, match="did you mean .*msr_action3d"):
        load_msr_action3d(folder.parent)


def test_actions_and_subjects_select_sequences(msr_folder):
    folder, _ = msr_folder
    data = load_msr_action3d(folder, actions=[1, 3], subjects={2, 3})

    assert set(data.target) == {1, 3} and set(data.subject) == {2, 3}
    assert len(data.sequences) == 8
    assert load_msr_action3d(folder, actions=2).ids.tolist() == [
        "a02_s01_e01",
        "a02_s01_e02",
        "a02_s02_e02",
        "a02_s03_e01",
        "a02_s03_e02",
    ]


def test_subset_selects_its_actions(msr_folder):
    folder, _ = msr_folder
    data = load_msr_action3d(folder, subset="AS1")  # of actions 1-3, AS1 holds 2 and 3

    assert set(data.target) == {2, 3}


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"actions": [0, 2]}, "actions must be"),
        ({"actions": [21]}, "actions must be"),
        ({"actions": []}, "actions must be"),
        ({"actions": [1.5]}, "actions must be integers"),
        ({"subjects": [11]}, "subjects must be"),
        ({"actions": [1], "subset": "AS1"}, "either actions or subset"),
        ({"subset": "AS4"}, "subset"),
        ({"lost_tracking": "zero"}, "lost_tracking"),
        ({"actions": [1], "subjects": [4]}, "No MSR-Action3D sequence .* matches"),
    ],
)
def test_invalid_selection_is_rejected(msr_folder, kwargs, message):
    folder, _ = msr_folder
    with pytest.raises(ValueError, match=message):
        load_msr_action3d(folder, **kwargs)


def test_selection_with_only_skipped_files_is_an_error(tmp_path):
    _write_sequence(tmp_path, "a02_s02_e01", np.zeros((6, 20, 3)))

    with pytest.raises(ValueError, match="skipped: a02_s02_e01: all 6 frames"):
        load_msr_action3d(tmp_path)


def test_cvpr12_keeps_the_listed_ids(msr_folder):
    folder, _ = msr_folder
    with pytest.raises(FileNotFoundError, match="files_used_in_cvpr12_paper.txt"):
        load_msr_action3d(folder, cvpr12=True)
    (folder / "files_used_in_cvpr12_paper.txt").write_text("a01_s01_e01\na03_s02_e02")

    assert load_msr_action3d(folder, cvpr12=True).ids.tolist() == ["a01_s01_e01", "a03_s02_e02"]


def test_return_X_y_matches_the_bunch(msr_folder):
    folder, _ = msr_folder
    data = load_msr_action3d(folder)
    sequences, target = load_msr_action3d(folder, return_X_y=True)

    np.testing.assert_array_equal(target, data.target)
    assert all(np.array_equal(a, b) for a, b in zip(sequences, data.sequences))


def test_action_subsets_are_consistent():
    all_actions = set(ACTION_SUBSETS["all"])
    assert all_actions == set(MSR_ACTION_NAMES) == set(range(1, 21))
    assert set(ACTION_SUBSETS["set1"]) | set(ACTION_SUBSETS["set2"]) == all_actions
    assert not set(ACTION_SUBSETS["set1"]) & set(ACTION_SUBSETS["set2"])
    for name in ("AS1", "AS2", "AS3"):
        assert len(set(ACTION_SUBSETS[name])) == 8 and set(ACTION_SUBSETS[name]) <= all_actions


# Real data: the numbers below are those of the data README.


@pytest.fixture(scope="module")
def real_folder():
    return Path(os.environ["SKSOM_DATA"]) / "msr_action3d"


@pytest.fixture(scope="module")
def real_data(real_folder):
    return load_msr_action3d(real_folder)


@needs_real_data
def test_real_all_567_files_read_with_readme_frame_counts(real_folder):
    files = sorted(real_folder.glob("a??_s??_e??_skeleton3D.txt"))
    lengths = np.array([len(read_skeleton_file(f)) for f in files])

    assert len(files) == 567
    assert lengths.sum() == 23478
    assert (lengths.min(), np.median(lengths), lengths.max()) == (13, 39, 936)


@needs_real_data
def test_real_loader_keeps_566_and_reports_the_empty_file(real_folder, real_data):
    kept = load_msr_action3d(real_folder, lost_tracking="keep")
    dropped = real_data

    assert len(kept.sequences) == 566
    assert kept.skipped == dropped.skipped
    assert [seq_id for seq_id, _ in kept.skipped] == ["a13_s09_e02"]
    assert sum(len(s) for s in kept.sequences) == 23478 - 38
    np.testing.assert_array_equal(kept.lost_frames, dropped.lost_frames)
    assert np.count_nonzero(kept.lost_frames) == 19
    assert kept.lost_frames[kept.ids.tolist().index("a13_s09_e03")] == 740
    np.testing.assert_array_equal(
        [len(s) for s in dropped.sequences], [len(s) for s in kept.sequences] - kept.lost_frames
    )


@needs_real_data
def test_real_missing_subjects_are_those_of_the_readme(real_data):
    present = set(zip(real_data.target.tolist(), real_data.subject.tolist()))
    missing = {(a, s) for a in range(1, 21) for s in range(1, 11)} - present

    assert missing == {(a, 4) for a in range(1, 7)} | {(15, 3), (15, 4), (15, 5)}


@needs_real_data
@pytest.mark.parametrize("subset", sorted(ACTION_SUBSETS))
def test_real_subsets_give_their_actions(real_folder, subset):
    data = load_msr_action3d(real_folder, subset=subset)

    assert set(data.target.tolist()) == set(ACTION_SUBSETS[subset])


@needs_real_data
def test_real_cvpr12_selection_has_557_sequences(real_folder):
    assert len(load_msr_action3d(real_folder, cvpr12=True).sequences) == 557
