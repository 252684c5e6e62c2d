import argparse
import os
import re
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


def test_stream_command_replays_a_generated_stream(tmp_path, capsys, monkeypatch):
    _small_model(monkeypatch)
    monkeypatch.chdir(tmp_path)
    args = _parse(["stream", "--speed", "0", "--actions", "1", "16", "--idle", "3", "3"])
    assert args.handler(args) == 0
    out = capsys.readouterr().out
    assert "training the stream recognizer on" in out and "trained in" in out
    assert "generated stream of 6 actions" in out and "replayed as fast as possible" in out
    assert "now: " in out and "segment frames " in out
    # Background in words, the true label beside the shown one, no bare -1 or x0.
    assert "no action" in out and "  true: 16 (jogging)" in out
    assert not re.search(r"(^|\s)-1\b", out) and not re.search(r"\bx[01]\b", out)
    assert "CPU seconds per second" in out
    # The figure of the true and recognised segments, in the command's own folder.
    figure = Path("sksom-output", "stream-generated", "stream_segments.png")
    assert figure.is_file() and f"  {figure}\n" in out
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
                   "--labels", str(labels), "--save-model", str(model),
                   "--out", str(tmp_path / "figures")])  # fmt: skip
    assert args.handler(args) == 0
    out = capsys.readouterr().out
    assert f"with labels {labels}" in out and "segment F1@0.5" in out
    assert (tmp_path / "figures" / "stream_segments.png").is_file()
    # The saved recognizer replays the same recording without training.
    args = _parse(["stream", "--speed", "0", "--file", str(skeleton), "--labels", str(labels),
                   "--model", str(model), "--out", str(tmp_path / "figures")])  # fmt: skip
    assert args.handler(args) == 0
    again = capsys.readouterr().out
    assert "training the stream recognizer" not in again
    assert "(replaced the earlier file)" in again  # the figure it wrote over is named
    scores = [line for line in out.splitlines() if line.startswith("segment F1")]
    assert scores == [line for line in again.splitlines() if line.startswith("segment F1")]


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


def test_stream_speeds_in_words():
    from sksom.cli._stream import _speed_words

    assert _speed_words(0) == "as fast as possible"
    assert _speed_words(1) == "in real time"
    assert _speed_words(2.5) == "at 2.5 times real time"


def test_replay_runs_on_one_thread_and_restores_the_pools():
    """While a stream replays, BLAS, OpenMP and numba run on the calling thread only (their
    idle threads spin between frames); the limits are restored after it."""
    import numba
    from threadpoolctl import threadpool_info

    from sksom.cli._stream import _one_thread

    before = numba.get_num_threads(), [p["num_threads"] for p in threadpool_info()]
    with _one_thread():
        assert numba.get_num_threads() == 1
        assert all(p["num_threads"] == 1 for p in threadpool_info())
    assert (numba.get_num_threads(), [p["num_threads"] for p in threadpool_info()]) == before


needs_precog = pytest.mark.skipif(
    not os.environ.get("SKSOM_DATA") or not (Path(os.environ["SKSOM_DATA"]) / "precog").is_dir(),
    reason="SKSOM_DATA is not set (or has no precog/): the PRECOG replay needs it",
)


@needs_precog
def test_stream_command_replays_a_held_out_precog_recording(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    args = _parse(["stream", "--data", "precog", "--recording", "Seq3_9", "--speed", "0"])
    assert args.handler(args) == 0
    out = capsys.readouterr().out
    assert "recordings of PRECOG's persons 1-6" in out and "PRECOG recording Seq3_9" in out
    assert "segment F1@0.5" in out and "5 true" in out and "true: " in out
    assert (tmp_path / "sksom-output" / "stream-precog-Seq3_9" / "stream_segments.png").is_file()


@needs_precog
def test_stream_command_refuses_a_training_recording():
    args = _parse(["stream", "--data", "precog", "--recording", "Seq1_1", "--speed", "0"])
    with pytest.raises(ValueError, match="not a recording of the held-out persons 7-12"):
        args.handler(args)


def test_stream_command_names_a_model_that_is_no_stream_recognizer(tmp_path):
    from sksom import save
    from sksom.pipelines import make_action_pipeline

    data = make_skeleton_actions(n_subjects=1, n_repetitions=1, actions=[1, 16], random_state=0)
    pipeline = make_action_pipeline(first_n_rows=3, first_n_columns=3, random_state=0)
    model = save(pipeline.fit(data.sequences, data.target), tmp_path / "pipeline.skops")
    args = _parse(["stream", "--speed", "0", "--actions", "1", "16", "--model", str(model)])
    with pytest.raises(ValueError, match="holds a SequencePipeline, not a fitted StreamRecognizer"):
        args.handler(args)
