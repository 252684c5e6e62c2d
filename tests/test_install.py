"""How the package is installed: the README's set-up gives the package wherever it is imported."""

import subprocess
import sys
from pathlib import Path

import sksom

REPOSITORY = Path(__file__).resolve().parents[1]


def test_import_from_the_folder_above_a_clone_named_sksom(tmp_path):
    # A clone named sksom/ in the current folder is a folder without __init__.py on
    # sys.path's first entry: an import hook that comes after sys.path (setuptools' editable
    # finder for flat layouts) lost to it, and `import sksom` gave an empty namespace package.
    (tmp_path / "sksom").symlink_to(REPOSITORY, target_is_directory=True)
    script = "import sksom; print(sksom.__file__); print(sksom.__version__)"
    result = subprocess.run(
        [sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True
    )
    assert result.returncode == 0, result.stderr
    file, version = result.stdout.split()
    assert Path(file).resolve() == Path(sksom.__file__).resolve()
    assert version == sksom.__version__
