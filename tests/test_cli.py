"""The ``sksom`` command: every subcommand runs and says what it did."""

import argparse
import importlib.util
import re
import subprocess
import sys
from contextlib import chdir as _in_folder
from importlib.metadata import entry_points
from pathlib import Path

import pytest
from sklearn.utils import Bunch

from sksom.cli import build_parser, main
from sksom.cli._jobs import _layout_of, _models
from sksom.pipelines import MAP_KINDS
from sksom.skeleton import get_layout
from sksom.utils._testing import needs_data_set


def _in_words(text):
    """No bare -1 for "no action", no x0/x1 for speeds, no number with over 5 significant digits."""
    assert not re.search(r"(^|\s)-1\b", text), "a -1 where words belong"
    assert not re.search(r"\bx[01]\b", text), "a speed as x0/x1"
    for whole, fraction in re.findall(r"(\d+)\.(\d+)", text):
        assert len((whole + fraction).lstrip("0")) <= 5, f"{whole}.{fraction} is not rounded"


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
    assert "origin=torso" in out and "left_arm" in out and "3-D" in out


def test_layouts_lists_the_pose_estimators_with_their_dimension(capsys):
    assert main(["layouts"]) == 0
    out = capsys.readouterr().out
    for name in ("coco17", "mediapipe_pose", "mediapipe_pose_2d", "body25", "h36m17"):
        assert name in out
    assert "17 joints, 2-D" in out
    assert main(["layouts", "coco17"]) == 0
    assert "origin=mid(left_hip, right_hip)" in capsys.readouterr().out


def test_data_summarises_generated_data(capsys):
    assert main(["data", "--n-subjects", "2"]) == 0
    out = capsys.readouterr().out
    assert "2 subjects: 1, 2" in out and "20 actions" in out


def test_demo_trains_tests_and_writes_figures(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["demo", "--n-subjects", "4"]) == 0
    captured = capsys.readouterr()
    assert "accuracy" in captured.out and "true \\ predicted" in captured.out
    assert "split 1/1  som hierarchy  accuracy" in captured.err  # progress while it trains
    assert "[Pipeline]" not in captured.out + captured.err  # scikit-learn's only with --verbose
    folder = Path("sksom-output", "demo-generated")
    written = sorted(p.name for p in folder.iterdir())
    assert written == ["confusion_matrix.png", "first_layer_trajectory.png"]  # one map by default
    for name in written:  # every path written is printed
        assert f"  {folder / name}\n" in captured.out
    assert "replaced" not in captured.out
    _in_words(captured.out + captured.err)


def test_commands_write_their_own_folders_and_name_what_they_replace(tmp_path, capsys):
    common = ["--n-subjects", "4", "--subset", "AS1"]
    with _in_folder(tmp_path):
        assert main(["compare", *common]) == 0
        assert main(["evaluate", *common, "--verbose"]) == 0
        out = capsys.readouterr().out
        assert "[Pipeline]" in out  # --verbose: scikit-learn's lines of every step
        folders = sorted(p.name for p in Path("sksom-output").iterdir())
        assert folders == ["compare-generated-AS1", "evaluate-generated-AS1"]
        assert main(["evaluate", *common, "--out", "mine"]) == 0
        assert main(["evaluate", *common, "--out", "mine"]) == 0
        captured = capsys.readouterr()
    assert f"  {Path('mine', 'confusion_matrix.png')} (replaced the earlier file)" in captured.out
    _in_words(captured.out + captured.err)


def test_compare_prints_one_row_per_model(tmp_path, capsys):
    assert main(["compare", "--n-subjects", "4", "--subset", "AS1", "--out", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    out = captured.out
    assert "SVM (RBF)" in out and "som hierarchy" in out and "macro-F1" in out
    assert "Cov3DJ (Hussein et al. 2013)" in out
    assert (tmp_path / "per_class_accuracy.png").exists()
    # The progress lines stay aligned, whatever the length of the models' names.
    progress = [line for line in captured.err.splitlines() if line.startswith("split ")]
    assert len(progress) == 6 and len({line.index(" accuracy ") for line in progress}) == 1
    _in_words(out + captured.err)


def test_tune_keeps_its_study_in_its_output_folder_and_names_it(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    args = ["tune", "--model", "svm", "--n-subjects", "4", "--subset", "AS1", "--trials", "2",
            "--out", "results"]  # fmt: skip
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "after 2 completed trials" in out and "held-out test score" in out
    assert "parameters:" in out
    _in_words(out)
    assert re.search(r"the defaults' inner-CV score \d\.\d{4}", out)
    database = (tmp_path / "results" / "sksom-studies.db").absolute()
    assert [p.name for p in tmp_path.iterdir()] == ["results"]  # nothing in the current folder
    name = re.search(rf"study '([^']+)' kept in {re.escape(str(database))} ", out).group(1)
    # A run again starts a study of its own; --study-name continues one.
    assert main(args) == 0
    assert "after 2 completed trials" in capsys.readouterr().out
    assert main([*args, "--study-name", name]) == 0
    assert "after 4 completed trials" in capsys.readouterr().out


def test_tune_warns_when_tuning_does_not_beat_the_defaults(tmp_path, capsys, monkeypatch):
    from sksom.model_selection import _tuning, search_space
    from sksom.pipelines import make_svm_baseline

    defaults = make_svm_baseline()
    tuned = list(search_space(defaults))

    def scores_below_the_defaults(estimator, *data):  # every trial but the defaults' first
        own = [estimator.get_params()[n] for n in tuned] == [
            defaults.get_params()[n] for n in tuned
        ]
        return (0.75 if own else 0.5), 0.0

    monkeypatch.setattr(_tuning, "_fit_and_score", scores_below_the_defaults)
    args = ["tune", "--model", "svm", "--n-subjects", "4", "--subset", "AS1", "--trials", "3",
            "--out", str(tmp_path)]  # fmt: skip
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "best inner-CV score 0.7500" in out and "the defaults' inner-CV score 0.7500" in out
    assert "warning: tuning did not beat the defaults' inner-CV score; keeping the defaults" in out
    assert "held-out test score of the defaults" in out


@pytest.mark.parametrize(
    "argv",
    [
        ["data", "--n-subjects", "2"],
        ["layouts"],
        ["layouts", "msr_action3d"],
        ["stream", "--speed", "0", "--actions", "1", "16", "--idle", "3", "3"],
    ],
    ids=lambda argv: " ".join(argv[:2]),
)
def test_the_other_commands_output_in_words(argv, tmp_path, capsys, monkeypatch):
    """The #27 target "-1, x0/x1, 16-digit floats in command output: none" for the commands
    not scanned above (demo, evaluate, compare and tune are)."""
    from sksom.cli import _stream

    monkeypatch.setattr(_stream, "_TRAIN_SUBJECTS", 2)  # a small stream model
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert captured.out
    _in_words(captured.out + captured.err)


def test_the_words_check_finds_what_it_looks_for():
    for text in ("now: -1", "speed x0", "accuracy 0.9047619047619048"):
        with pytest.raises(AssertionError):
            _in_words(text)
    _in_words("now: no action, as fast as possible, accuracy 0.905, frames 1-12, 0.003418")


def test_missing_real_data_is_a_clear_error(monkeypatch, capsys):
    monkeypatch.delenv("SKSOM_DATA", raising=False)
    assert main(["data", "--data", "msr_action3d"]) == 2
    assert "SKSOM_DATA is not set" in capsys.readouterr().err


@needs_data_set("msr_action3d")
def test_data_summarises_the_real_dataset(capsys):
    assert main(["data", "--data", "msr_action3d"]) == 0
    out = capsys.readouterr().out
    assert "566 sequences" in out and "skipped a13_s09_e02" in out


def test_subset_names_in_any_case_and_the_data_folder_fix(tmp_path, monkeypatch, capsys):
    assert main(["data", "--n-subjects", "1", "--subset", "as1"]) == 0
    assert "8 actions" in capsys.readouterr().out
    (tmp_path / "msr_action3d").mkdir()
    monkeypatch.setenv("SKSOM_DATA", str(tmp_path / "msr_action3d"))
    assert main(["data", "--data", "msr_action3d"]) == 2
    err = capsys.readouterr().err
    assert "is the msr_action3d/ folder itself" in err and f"SKSOM_DATA={tmp_path}" in err


@needs_data_set("precog")
def test_data_describes_precog(capsys):
    assert main(["data", "--data", "precog"]) == 0
    out = capsys.readouterr().out
    assert "the actions of 70 continuous recordings, cut out" in out
    assert "353 sequences" in out and "12 subjects" in out and "skipped Seq2_10" in out


def test_every_compared_model_reads_the_data_sets_layout():
    """PRECOG's skeletons are Kinect v1's: a model built for MSR-Action3D's layout would take
    another joint for the hip centre and rescale the wrong bones (0.83 instead of 0.92 for the
    hierarchy on PRECOG's test persons, when `sksom compare --data precog` did that)."""
    data = Bunch(layout=get_layout("kinect_v1"))
    for name, model in _models(MAP_KINDS, 0, _layout_of(data)).items():
        given = {
            getattr(value, "name", value) for key, value in model.get_params().items()
            if key.endswith("layout") and value is not None
        }  # fmt: skip
        assert given == {"kinect_v1"}, name
    assert _layout_of(Bunch()) == {}


def test_msr_subsets_are_refused_for_precog(capsys):
    assert main(["data", "--data", "precog", "--subset", "AS1"]) == 2
    assert "select MSR-Action3D sequences, not PRECOG's" in capsys.readouterr().err


def test_the_command_line_page_has_a_sample_of_every_command():
    page = (Path(__file__).resolve().parent.parent / "docs" / "cli.md").read_text()
    sampled = set(re.findall(r"<!-- sample: (\S+)", page))
    (commands,) = [a.choices for a in build_parser()._actions
                   if isinstance(a, argparse._SubParsersAction)]  # fmt: skip
    assert sampled >= {"--help", *commands}
    # Every sample holds output, as docs/_cli_samples.py writes it.
    assert not re.search(r"<!-- sample: .*? -->\n<!-- end sample -->", page)


def test_the_help_samples_of_the_command_line_page_are_todays(tmp_path, monkeypatch):
    """A help text changed without its sample on docs/cli.md (``python docs/_cli_samples.py``)
    fails here; the other samples hold timings of their run and are rewritten by the docs build."""
    docs = Path(__file__).resolve().parent.parent / "docs"
    spec = importlib.util.spec_from_file_location("cli_samples", docs / "_cli_samples.py")
    samples = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(samples)
    monkeypatch.setenv("COLUMNS", "80")  # argparse wraps at the terminal's width
    helps = [m for m in samples._SAMPLE.finditer(samples.PAGE.read_text()) if "--help" in m["args"]]
    assert len(helps) >= 2
    for match in helps:
        printed = samples.run(match["args"], tmp_path).rstrip()
        assert match["body"] == f"```text\n$ sksom {match['args']}\n{printed}\n```\n", match["args"]
