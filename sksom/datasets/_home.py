"""Where real data sets live: the ``SKSOM_DATA`` folder, or a path the user gives."""

import os
from pathlib import Path


def dataset_folder(path, subfolder, title):
    """The folder of a data set: ``path``, or ``$SKSOM_DATA/<subfolder>`` when it is None."""
    if path is None:
        root = os.environ.get("SKSOM_DATA")
        if not root:
            raise ValueError(
                "No path given and the environment variable SKSOM_DATA is not set: set "
                f"SKSOM_DATA to the folder that contains {subfolder}/, or pass path=."
            )
        path = Path(root) / subfolder
        if not path.is_dir():
            raise FileNotFoundError(_not_in_root(Path(root), subfolder, title))
    folder = Path(path)
    if folder.is_file():
        raise NotADirectoryError(
            f"{folder} is a file; give the {title} folder that holds its files."
        )
    if not folder.is_dir():
        raise FileNotFoundError(f"{title} folder {folder} does not exist.")
    return folder


def _not_in_root(root, subfolder, title):
    """Why ``$SKSOM_DATA/<subfolder>`` is missing, and the fix."""
    if root.is_dir() and root.name == subfolder:
        return (
            f"SKSOM_DATA={root} is the {subfolder}/ folder itself; set SKSOM_DATA to the "
            f"folder that contains it: SKSOM_DATA={root.parent}"
        )
    return (
        f"{title} folder {root / subfolder} does not exist: SKSOM_DATA={root} must be the "
        f"folder that contains {subfolder}/ (or give the {title} folder itself as path=, or "
        "--path on the command line)."
    )
