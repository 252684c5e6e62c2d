import argparse
import os
from pathlib import Path

import pytest

from sksom.cli._stream import add_stream_command
from sksom.datasets import make_skeleton_actions
from sksom.online import make_action_stream


def _parse(argv):
    parser = argparse.ArgumentParser(prog="sksom")
    add_stream_command(parser.add_subparsers(dest="command"))
    return parser.parse_args(argv)


def _small_model(monkeypatch):
    """A small model keeps the tests fast."""
    from sksom.cli import _stream as _cli

    monkeypatch.setattr(_cli, "_TRAIN_SUBJECTS", 2)


def test_stream_command_replays_a_generated_stream(capsys, monkeypatch):
    _small_model(monkeypatch)
    args = _parse(["stream", "--speed", "0", "--actions", "1", "16", "--idle", "3", "3"])
    assert args.handler(args) == 0
    out = capsys.readouterr().out
    assert "training the stream recognizer on" in out and "trained in" in out
    assert "generated stream of 6 actions" in out
    assert "now: " in out and "segment frames " in out
    assert "segment F1@0.5" in out and "edit score" in out and "mean delay" in out


def test_stream_command_scores_an_annotated_recording(tmp_path, capsys, monkeypatch):
    _small_model(monkeypatch)
    data = make_skeleton_actions(n_subjects=1, n_repetitions=1, actions=[1, 16], random_state=3)
    stream = make_action_stream(data.sequences, data.target, idle="realistic", random_state=0)
    skeleton = tmp_path / "recording.txt"
    rows = stream.frames.reshape(-1, 3)
    skeleton.write_text("".join(f"{x:.5f} {y:.5f} {z:.5f} 1\n" for x, y, z in rows))
    labels = tmp_path / "labels.txt"
    labels.write_text("".join(f"{label} {s} {e}\n" for s, e, label in stream.segments))
    model = tmp_path / "model.skops"
    args = _parse(["stream", "--speed", "0", "--actions", "1", "16", "--file", str(skeleton),
                   "--labels", str(labels), "--save-model", str(model)])  # fmt: skip
    assert args.handler(args) == 0
    out = capsys.readouterr().out
    assert f"with labels {labels}" in out and "segment F1@0.5" in out
    # The saved recognizer replays the same recording without training.
    args = _parse(["stream", "--speed", "0", "--file", str(skeleton), "--labels", str(labels),
                   "--model", str(model)])  # fmt: skip
    assert args.handler(args) == 0
    again = capsys.readouterr().out
    assert "training the stream recognizer" not in again
    assert again.splitlines()[-1] == out.splitlines()[-1]


def test_stream_command_names_a_bad_labels_file(tmp_path):
    skeleton = tmp_path / "recording.txt"
    skeleton.write_text("0.1 0.2 2.0 1\n" * 20 * 5)
    labels = tmp_path / "labels.txt"
    labels.write_text("3 0 2\n4 2 4 extra\n")
    args = _parse(["stream", "--file", str(skeleton), "--labels", str(labels)])
    with pytest.raises(ValueError, match=f"{labels}, line 2: expected"):
        args.handler(args)
    args = _parse(["stream", "--labels", str(labels)])
    with pytest.raises(ValueError, match="--labels: it annotates a recording given with --file"):
        args.handler(args)


def test_stream_command_rejects_a_missing_model_file(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        _parse(["stream", "--model", str(tmp_path / "missing.skops")])
    assert exit_info.value.code == 2
    assert "missing.skops does not exist" in capsys.readouterr().err


needs_precog = pytest.mark.skipif(
    not os.environ.get("SKSOM_DATA") or not (Path(os.environ["SKSOM_DATA"]) / "precog").is_dir(),
    reason="SKSOM_DATA is not set (or has no precog/): the PRECOG replay needs it",
)


@needs_precog
def test_stream_command_replays_a_held_out_precog_recording(capsys):
    args = _parse(["stream", "--data", "precog", "--recording", "Seq3_9", "--speed", "0"])
    assert args.handler(args) == 0
    out = capsys.readouterr().out
    assert "recordings of PRECOG's persons 1-6" in out and "PRECOG recording Seq3_9" in out
    assert "segment F1@0.5" in out and "5 true" in out


@needs_precog
def test_stream_command_refuses_a_training_recording():
    args = _parse(["stream", "--data", "precog", "--recording", "Seq1_1", "--speed", "0"])
    with pytest.raises(ValueError, match="not a recording of the held-out persons 7-12"):
        args.handler(args)
