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
