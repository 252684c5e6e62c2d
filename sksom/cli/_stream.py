"""The ``sksom stream`` command: replay a stream and recognise it as it plays."""

import time
from contextlib import contextmanager
from pathlib import Path

import joblib
import numba
import numpy as np
from sklearn.utils import Bunch
from threadpoolctl import threadpool_limits

from .._persistence import load, model_info, save
from ..datasets import (
    MSR_ACTION_NAMES,
    PRECOG_TRAIN_PERSONS,
    load_precog,
    make_skeleton_actions,
    read_annotated_recording,
    read_skeleton_file,
)
from ..online import (
    DECODERS,
    StreamRecognizer,
    detection_delay,
    edit_score,
    frame_accuracy,
    make_action_stream,
    segment_f1,
)
from ._args import (
    OUTPUT_ROOT,
    existing_file,
    new_file,
    non_negative_float,
    non_negative_int,
    output_dir,
    positive_float,
    positive_int,
)

__all__ = ["add_stream_command"]

_TRAIN_SUBJECTS = 8  # generated subjects 1-8 train the default model; subject 5 performs
# Preprocessing context of the stream recognizer the command trains (frames).
_STREAM_CONTEXT = 40
# The label of background frames, in the recordings' and the recognizers' labels.
_NO_ACTION = -1


def _generated(args):
    data = make_skeleton_actions(
        n_subjects=_TRAIN_SUBJECTS + 1,
        n_repetitions=3,
        actions=args.actions,
        random_state=args.seed,
    )
    train = data.subject <= _TRAIN_SUBJECTS
    X = [s for s, keep in zip(data.sequences, train) if keep]
    shown = [s for s, keep in zip(data.sequences, train) if not keep]
    return data, X, data.target[train], data.subject[train], shown, data.target[~train]


def _load_model(path, allow_pickle):
    """The model of ``--model``: an sksom model file, or a pickle only with ``--allow-pickle``."""
    if allow_pickle and not _is_model_file(path):
        return joblib.load(path)
    return load(path)


def _is_model_file(path):
    try:
        model_info(path)
    except ValueError:
        return False
    return True


def _check_inputs(args):
    """Read what the command was given before any training, so that a bad file fails now."""
    if args.idle is not None and args.idle[0] > args.idle[1]:
        raise ValueError(f"--idle: LOW must be <= HIGH; got {args.idle[0]} {args.idle[1]}.")
    if args.model is not None and not args.allow_pickle:
        try:
            model_info(args.model)
        except ValueError as exc:
            raise ValueError(f"--model: {exc} (--allow-pickle reads a pickle you trust)") from exc
    if args.labels is not None and args.file is None:
        raise ValueError("--labels: it annotates a recording given with --file")
    if args.file is not None:
        if args.labels is not None:
            read_annotated_recording(args.file, args.labels)
        else:
            read_skeleton_file(args.file)


def _model(args, data, X, y, groups):
    if args.model is not None:
        model = _load_model(args.model, args.allow_pickle)
        if not isinstance(model, StreamRecognizer):
            raise ValueError(
                f"--model {args.model}: holds a {type(model).__name__}, not a fitted "
                "StreamRecognizer; save one with --save-model (or sksom.save)."
            )
        return model, f"model {args.model}"
    start = time.perf_counter()
    print(
        f"training the stream recognizer on {len(X)} generated sequences: front end, "
        "training streams with realistic transitions, head and decoder ...",
        flush=True,
    )
    model = StreamRecognizer(
        decoder=args.decoder, lag=args.lag,
        context=_STREAM_CONTEXT if args.context is None else args.context,
        min_segment_length=args.min_segment_length, frame_rate=args.frame_rate,
        random_state=args.seed,
    ).fit(X, y, groups)  # fmt: skip
    print(f"  trained in {time.perf_counter() - start:.1f} s in all", flush=True)
    if args.save_model is not None:
        save(model, args.save_model)
        print(f"model saved to {args.save_model} (load it with --model)")
    return model, f"trained on generated subjects 1-{_TRAIN_SUBJECTS} ({len(X)} sequences)"


def _source(args, shown, target):
    if args.file is not None:
        if args.labels is not None:
            recording = read_annotated_recording(args.file, args.labels)
            return recording.frames, recording, f"file {args.file} with labels {args.labels}"
        return read_skeleton_file(args.file), None, f"file {args.file}"
    idle = "realistic" if args.idle is None else tuple(args.idle)
    stream = make_action_stream(
        shown, target, idle=idle, frame_rate=args.frame_rate, random_state=args.seed
    )
    return stream.frames, stream, f"generated stream of {len(stream.segments)} actions"


def _print_scores(truth, labels, segments, shown):
    """Segment F1, edit score, frame accuracy, background and delay against the truth."""
    delay, detected = detection_delay(truth.segments, shown)
    background = np.asarray(truth.labels) == _NO_ACTION
    print(
        f"segment F1@0.5 {segment_f1(truth.segments, segments):.1%}, edit score "
        f"{edit_score(truth.segments, segments):.1%}, frame accuracy "
        f"{frame_accuracy(truth.labels, labels):.1%} (action frames), "
        f"background shown as no action {np.mean(labels[background] == _NO_ACTION):.1%}; "
        f"{len(segments)} segments found, {len(truth.segments)} true; mean delay "
        f"{delay:.1f} frames, {detected:.0%} of the actions shown"
    )


def _name(label, names):
    """A label in words: ``no action`` for the background (-1), else its number and name."""
    if label == _NO_ACTION:
        return "no action"
    return f"{label} ({names[label]})" if label in names else str(label)


def _speed_words(speed):
    if speed == 0:
        return "as fast as possible"
    return "in real time" if speed == 1 else f"at {speed:g} times real time"


@contextmanager
def _one_thread():
    """BLAS, OpenMP and numba on the calling thread while a stream replays.

    A frame's work is far too small to share, and a pool's idle threads spin
    for a while after every call before they sleep: at 15 frames a second they
    never sleep, and a replay that mostly waits keeps a core busy.
    """
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        with threadpool_limits(limits=1):
            yield
    finally:
        numba.set_num_threads(threads)


def _replay(recognizer, frames, frame_rate, speed, names, true_labels=None):
    """Feed the frames at ``speed`` times real time, printing changes and segments.

    The label shown is printed when it changes, with the true label of the
    frame beside it when ``true_labels`` are known; at the end, the time and
    the CPU time the replay took.
    """
    shown = np.empty(len(frames), dtype=object)
    label, closed = recognizer.unknown_label, 0
    with _one_thread():
        start, cpu_start = time.perf_counter(), time.process_time()
        for i, frame in enumerate(frames):
            if speed > 0:
                time.sleep(max(0.0, start + i / (frame_rate * speed) - time.perf_counter()))
            shown[i] = recognizer.update(frame)
            if shown[i] != label:
                label = shown[i]
                _print_change(i, frame_rate, label, recognizer.confidence_, names, true_labels)
            for segment in recognizer.segments_[closed:]:
                _print_segment(segment, names)
            closed = len(recognizer.segments_)
        wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    for segment in recognizer.all_segments()[closed:]:
        _print_segment(segment, names)
    seconds = len(frames) / frame_rate
    print(
        f"replayed {seconds:.1f} s of stream in {wall:.1f} s using {cpu:.1f} s of CPU "
        f"({cpu / max(seconds, 1e-9):.2f} CPU seconds per second of stream)"
    )
    return shown


def _print_change(i, frame_rate, label, confidence, names, true_labels):
    truth = "" if true_labels is None else f"  true: {_name(true_labels[i], names)}"
    print(
        f"[{i / frame_rate:7.2f} s] frame {i:5d}  now: {_name(label, names):<28s} "
        f"confidence {confidence:.2f}{truth}"
    )


def _print_segment(segment, names):
    print(
        f"  segment frames {segment.start_frame}-{segment.end_frame}: "
        f"{_name(segment.label, names)}, confidence {segment.confidence:.2f}"
    )


def _precog(args):
    """Persons 1-6's whole recordings train; ``--recording`` of persons 7-12 is replayed."""
    data = load_precog()
    train = np.isin(data.person, PRECOG_TRAIN_PERSONS)
    held_out = data.ids[~train].tolist()
    name = args.recording or held_out[0]
    if name not in held_out:
        raise ValueError(
            f"--recording {name}: not a recording of the held-out persons 7-12 (the model "
            f"trains on persons 1-6); choose one of {', '.join(held_out[:6])}, ..."
        )
    print(f"training the stream recognizer on the {int(train.sum())} recordings of PRECOG's "
          "persons 1-6 (their real gaps are the background) ...", flush=True)  # fmt: skip
    model = StreamRecognizer(layout="kinect_v1", random_state=args.seed).fit(
        [f for f, keep in zip(data.frames, train) if keep],
        [y for y, keep in zip(data.labels, train) if keep],
    )
    i = data.ids.tolist().index(name)
    truth = Bunch(labels=data.labels[i], segments=data.segments[i])
    return model, data.frames[i], truth, data.action_names, f"PRECOG recording {name}"


def _cmd_stream(args):
    _check_inputs(args)
    if args.data == "precog":
        model, frames, truth, names, about = _precog(args)
        recognizer, about_model = model.fresh(), "trained on persons 1-6"
        source = f"precog-{args.recording or about.split()[-1]}"
    else:
        data, X, y, groups, shown, target = _generated(args)
        model, about_model = _model(args, data, X, y, groups)
        frames, truth, about = _source(args, shown, target)
        recognizer = model.fresh()
        names = {**MSR_ACTION_NAMES, **data.action_names}
        source = "generated" if args.file is None else args.file.stem
    print(
        f"{about}, {len(frames)} frames at {args.frame_rate:g} fps, replayed "
        f"{_speed_words(args.speed)}; {about_model}"
    )
    true_labels = None if truth is None else truth.labels
    shown_labels = _replay(recognizer, frames, args.frame_rate, args.speed, names, true_labels)
    if truth is not None:
        segments = recognizer.all_segments()
        labels = np.full(len(frames), _NO_ACTION, dtype=object)
        for found in segments:
            labels[found.start_frame : found.end_frame + 1] = found.label
        _print_scores(truth, labels, segments, shown_labels)
        rows = {"true": truth.labels, "recognised": labels, "shown online": shown_labels}
        _write_stream_figure(rows, args, names, source)
    return 0


def _write_stream_figure(rows, args, names, source):
    """The true, recognised and shown labels over time, in the stream's own output folder."""
    from ._jobs import echo_written, pyplot_or_none, save_figure

    plt = pyplot_or_none(print)
    if plt is None:
        return
    from ..evaluation import plot_stream_segments

    out = args.out if args.out is not None else Path(OUTPUT_ROOT) / f"stream-{source}"
    out.mkdir(parents=True, exist_ok=True)
    ax = plot_stream_segments(rows, frame_rate=args.frame_rate, action_names=names)
    echo_written(print, [save_figure(ax.figure, out / "stream_segments.png")])
    plt.close(ax.figure)


def add_stream_command(subparsers):
    """Add ``sksom stream`` to an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned; the command's
        handler is set as ``args.handler(args) -> int``.

    Returns
    -------
    parser : argparse.ArgumentParser
        The ``stream`` subcommand's parser.

    Examples
    --------
    >>> import argparse
    >>> from sksom.cli._stream import add_stream_command
    >>> parser = argparse.ArgumentParser(prog="sksom")
    >>> _ = add_stream_command(parser.add_subparsers(dest="command"))
    >>> args = parser.parse_args(["stream", "--speed", "0", "--actions", "1", "16"])
    >>> args.speed, args.actions, callable(args.handler)
    (0.0, [1, 16], True)
    """
    stream = subparsers.add_parser(
        "stream",
        help="replay a recorded or generated stream and recognise actions online",
        description="Replay a skeleton stream frame by frame at real speed, print the "
        "running label when it changes and every segment as it closes. Without --model, "
        "a model is first trained on generated data (a few seconds; the time taken is printed; "
        "--save-model keeps it for --model next time); "
        "without --file, the stream is generated from an unseen subject's actions. When the truth is "
        "known (a generated stream, or --labels), the true label is shown beside the "
        "recognised one, the recognition is scored, and a figure of both over time is written.",
    )
    stream.add_argument(
        "--model",
        type=existing_file,
        default=None,
        help="model file of a fitted StreamRecognizer, written by --save-model "
        "or sksom.save (default: train one)",
    )
    stream.add_argument(
        "--allow-pickle",
        action="store_true",
        help="let --model read a pickle/joblib file; pickles can run arbitrary "
        "code, so only for files you trust",
    )
    stream.add_argument(
        "--save-model",
        type=new_file,
        default=None,
        help="save the trained model to this file (sksom.save) for --model",
    )
    stream.add_argument(
        "--file",
        type=existing_file,
        default=None,
        help="skeleton text file to replay (MSR-Action3D format: one joint "
        "'x y z c' per line, 20 lines a frame)",
    )
    stream.add_argument(
        "--data",
        choices=["generated", "precog"],
        default="generated",
        help="generated: train on generated subjects, replay an unseen one; precog: train "
        "on PRECOG's persons 1-6 ($SKSOM_DATA/precog) and replay a recording of persons 7-12",
    )
    stream.add_argument(
        "--recording",
        default=None,
        help="--data precog: the recording to replay, e.g. Seq1_7 (default: the first "
        "held-out one)",
    )
    stream.add_argument(
        "--actions",
        type=int,
        nargs="+",
        default=[1, 10, 13, 14, 16],
        help="generated actions (default: 1 10 13 14 16)",
    )
    stream.add_argument(
        "--labels",
        type=existing_file,
        default=None,
        help="actions of the --file recording, one 'label first_frame "
        "last_frame' a line (frames from 0, both included): the recognition "
        "is scored at the end",
    )
    stream.add_argument(
        "--decoder",
        choices=DECODERS,
        default="hsmm",
        help="segmentation of a trained model: hsmm (duration-aware, default), "
        "hmm, change (change rule)",
    )
    stream.add_argument(
        "--lag",
        type=non_negative_int,
        default=15,
        help="frames after which a label is final (default: 15, 1 s)",
    )
    stream.add_argument(
        "--idle",
        type=non_negative_int,
        nargs=2,
        default=None,
        metavar=("LOW", "HIGH"),
        help="uniform idle frames between generated actions (default: realistic "
        "transitions of 0.5-6 s)",
    )
    stream.add_argument(
        "--frame-rate",
        type=positive_float,
        default=15.0,
        help="frames per second of the recording (default: 15)",
    )
    stream.add_argument(
        "--speed",
        type=non_negative_float,
        default=1.0,
        help="replay speed: 1 = real time (default), 2 = twice as fast, 0 = as fast as possible",
    )
    stream.add_argument(
        "--context",
        type=positive_int,
        default=None,
        help=f"preprocessing context of the trained model (frames; default {_STREAM_CONTEXT})",
    )
    stream.add_argument(
        "--min-segment-length",
        type=positive_int,
        default=5,
        help="frames a new label must last (default: 5)",
    )
    stream.add_argument(
        "--seed", type=non_negative_int, default=0, help="random_state (default: 0)"
    )
    stream.add_argument(
        "--out",
        type=output_dir,
        default=None,
        help=f"folder for the figure of the true and recognised segments, drawn when the truth "
        f"is known (default: {OUTPUT_ROOT}/stream-generated or {OUTPUT_ROOT}/stream-FILE)",
    )
    stream.set_defaults(handler=_cmd_stream)
    return stream
