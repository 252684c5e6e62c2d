"""What every real-data loader says when its data are not where it looks."""

import pytest

from sksom.datasets import load_msr_action3d, load_ntu_rgbd

# (loader, what it says of a folder that holds none of its files)
LOADERS = [
    (load_msr_action3d, r"No MSR-Action3D skeleton files .*\.$"),
    (load_ntu_rgbd, r"No NTU RGB\+D skeleton files"),
]


@pytest.mark.parametrize("loader, no_files", LOADERS)
def test_unset_data_missing_folder_and_folder_without_files_are_explained(
    loader, no_files, tmp_path, monkeypatch
):
    monkeypatch.delenv("SKSOM_DATA", raising=False)
    with pytest.raises(ValueError, match="SKSOM_DATA is not set"):
        loader()
    with pytest.raises(FileNotFoundError, match="does not exist"):
        loader(tmp_path / "nowhere")
    with pytest.raises(FileNotFoundError, match=no_files):
        loader(tmp_path)


@pytest.mark.parametrize("loader, subfolder", [(load_msr_action3d, "msr_action3d"),
                                               (load_ntu_rgbd, "ntu_rgbd")])  # fmt: skip
def test_sksom_data_at_the_data_set_folder_itself_says_to_use_its_parent(
    loader, subfolder, tmp_path, monkeypatch
):
    inside = tmp_path / subfolder
    inside.mkdir()
    monkeypatch.setenv("SKSOM_DATA", str(inside))
    with pytest.raises(FileNotFoundError) as error:
        loader()
    message = str(error.value)
    assert f"is the {subfolder}/ folder itself" in message
    assert message.endswith(f"SKSOM_DATA={tmp_path}")
    monkeypatch.setenv("SKSOM_DATA", str(tmp_path / "elsewhere"))
    with pytest.raises(FileNotFoundError, match=f"must be the folder that contains {subfolder}/"):
        loader()


@pytest.mark.parametrize("spelling", ["AS1", "as1", "As1"])
def test_subset_names_are_read_in_any_case(spelling, tmp_path, monkeypatch):
    from sksom.datasets import make_skeleton_actions

    data = make_skeleton_actions(n_subjects=1, n_repetitions=1, actions=spelling, random_state=0)
    assert sorted(set(data.target)) == [2, 3, 5, 6, 10, 13, 18, 20]
    # The MSR loader reads the name before it looks for files.
    with pytest.raises(FileNotFoundError, match="No MSR-Action3D skeleton files"):
        load_msr_action3d(tmp_path, subset=spelling)
    with pytest.raises(ValueError, match=r"Unknown action subset 'as9'.*\(in any case\)"):
        load_msr_action3d(tmp_path, subset="as9")
