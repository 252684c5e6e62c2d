"""The ``sksom`` command: every subcommand runs and says what it did."""

import os
import subprocess
import sys
from importlib.metadata import entry_points

import pytest

from sksom.cli import main

needs_data = pytest.mark.skipif(
    not os.environ.get("SKSOM_DATA"),
    reason="SKSOM_DATA is not set: real MSR-Action3D tests need it",
)


def test_help_explains_the_commands(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--help"])
    assert exit_info.value.code == 0
    out = capsys.readouterr().out
    for command in ("demo", "evaluate", "compare", "tune", "data", "layouts"):
        assert command in out
    assert "SKSOM_DATA" in out


def test_console_script_points_at_main():
    (script,) = [e for e in entry_points(group="console_scripts") if e.name == "sksom"]
    assert script.load() is main
    result = subprocess.run(
        [sys.executable, "-m", "sksom.cli", "--version"], capture_output=True, text=True
    )
    assert result.returncode == 0 and result.stdout.startswith("sksom ")


def test_layouts_lists_and_shows(capsys):
    assert main(["layouts"]) == 0
    assert "kinect_v2" in capsys.readouterr().out
    assert main(["layouts", "openni"]) == 0
    out = capsys.readouterr().out
    assert "origin=torso" in out and "left_arm" in out


def test_data_summarises_generated_data(capsys):
    assert main(["data", "--n-subjects", "2"]) == 0
    out = capsys.readouterr().out
    assert "2 subjects: 1, 2" in out and "20 actions" in out


def test_demo_trains_tests_and_writes_figures(tmp_path, capsys):
    assert main(["demo", "--n-subjects", "4", "--out", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    assert "accuracy" in captured.out and "true \\ predicted" in captured.out
    assert "Processing first" in captured.out  # progress while it trains
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == ["confusion_matrix.png", "first_layer_trajectory.png"]  # one map by default


def test_compare_prints_one_row_per_model(tmp_path, capsys):
    assert main(["compare", "--n-subjects", "4", "--subset", "AS1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "SVM (RBF)" in out and "som hierarchy" in out and "macro-F1" in out
    assert (tmp_path / "per_class_accuracy.png").exists()


def test_tune_resumes_its_study(tmp_path, capsys):
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    args = ["tune", "--model", "svm", "--n-subjects", "4", "--subset", "AS1", "--trials", "2",
            "--storage", storage]  # fmt: skip
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "after 2 completed trials" in out and "held-out test score" in out
    assert main(args) == 0
    assert "after 4 completed trials" in capsys.readouterr().out


def test_missing_real_data_is_a_clear_error(monkeypatch, capsys):
    monkeypatch.delenv("SKSOM_DATA", raising=False)
    assert main(["data", "--data", "msr_action3d"]) == 2
    assert "SKSOM_DATA is not set" in capsys.readouterr().err


@needs_data
def test_data_summarises_the_real_dataset(capsys):
    assert main(["data", "--data", "msr_action3d"]) == 0
    out = capsys.readouterr().out
    assert "566 sequences" in out and "skipped a13_s09_e02" in out


@needs_data
def test_data_describes_precog(capsys):
    assert main(["data", "--data", "precog"]) == 0
    out = capsys.readouterr().out
    assert "the actions of 70 continuous recordings, cut out" in out
    assert "353 sequences" in out and "12 subjects" in out and "skipped Seq2_10" in out


def test_msr_subsets_are_refused_for_precog(capsys):
    assert main(["data", "--data", "precog", "--subset", "AS1"]) == 2
    assert "select MSR-Action3D sequences, not PRECOG's" in capsys.readouterr().err
