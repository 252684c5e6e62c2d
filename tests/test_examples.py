"""Examples write only into the output folder they are given (or name by default)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _run(script, cwd, *args):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, check=True)  # fmt: skip


def test_generated_actions_figure_goes_to_the_named_folder(tmp_path):
    pytest.importorskip("matplotlib")
    out = _run("plot_generated_actions.py", tmp_path, "--out", "figures").stdout
    assert (tmp_path / "figures" / "generated_actions.png").is_file()
    assert "figures/generated_actions.png" in out
    assert [p.name for p in tmp_path.iterdir()] == ["figures"]


def test_generated_actions_default_folder_is_sksom_output(tmp_path):
    pytest.importorskip("matplotlib")
    _run("plot_generated_actions.py", tmp_path)
    assert (tmp_path / "sksom-output" / "examples" / "generated_actions.png").is_file()


# Without SKSOM_DATA the example draws the generated actions: the same two figures.
def test_preprocessing_figures_never_overwrite_the_docs_by_default(tmp_path):
    pytest.importorskip("matplotlib")
    _run("plot_preprocessing.py", tmp_path)
    written = sorted(p.name for p in (tmp_path / "sksom-output" / "examples").iterdir())
    assert written == ["preprocessing_dynamics.png", "preprocessing_ego.png"]
