"""Online recognition of unsegmented streams: accuracy, segmentation and latency.

Usage::

    SKSOM_DATA=/path/to/data python benchmarks/streaming.py
    python benchmarks/streaming.py --generated   # no real data needed

Cross-subject protocol: the hierarchy (``make_action_pipeline`` defaults) is
fitted on subjects 1, 3, 5, 7, 9 and its second map + labelling layer are
refitted on windows of key activations (``fit_on_windows``). For every test
subject (2, 4, 6, 8, 10) its sequences are concatenated in a random order,
with idle transitions between actions, into one unsegmented stream (lost-
tracking frames are kept in it). Each stream is segmented by
``OnlineActionRecognizer`` (``segment``, identical to frame-by-frame
``update``) and scored on the pooled streams:

- frame accuracy: action frames whose shown label is right (idle frames are
  not counted);
- F1@0.5: segment F1 at IoU >= 0.5 (Lea et al. 2017);
- edit: 1 - normalised Levenshtein distance of the segment label sequences;
- delay: mean frames from an action's start to its first correct label, and
  the fraction of actions ever labelled correctly.

The same rows for the model given the true segmentation (each true segment
classified whole from a reset: the upper bound), for the head trained on
whole sequences instead of windows, and for the offline, non-causal
``pipeline.predict`` on the test sequences. Latency: ``update`` timed frame
by frame on one core (numba, BLAS and the process pinned to one thread).
"""

import os

for _variable in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import argparse
import sys
import time

import numpy as np

from sksom.datasets import load_msr_action3d, make_skeleton_actions
from sksom.online import (
    OnlineActionRecognizer,
    detection_delay,
    edit_score,
    fit_on_windows,
    frame_accuracy,
    make_action_stream,
    segment,
    segment_f1,
)
from sksom.online._frontend import CausalFrontEnd, forward_fill_lost
from sksom.pipelines import make_action_pipeline

TRAIN_SUBJECTS = (1, 3, 5, 7, 9)


def load(args):
    if args.generated:
        data = make_skeleton_actions(n_subjects=10, actions=args.subset, random_state=args.seed)
        return data, f"generated (make_skeleton_actions, {args.subset or 'all'} actions)"
    if not os.environ.get("SKSOM_DATA"):
        return None, None
    data = load_msr_action3d(subset=args.subset, lost_tracking="keep")
    return data, f"MSR-Action3D ({args.subset or 'all 20'} actions, lost-tracking frames kept)"


def split(data):
    train = np.isin(data.subject, TRAIN_SUBJECTS)
    X = [s for s, keep in zip(data.sequences, train) if keep]
    return X, data.target[train], ~train


def test_streams(data, test, args):
    streams = []
    for subject in np.unique(data.subject[test]):
        mine = np.flatnonzero(test & (data.subject == subject))
        streams.append(
            make_action_stream(
                [data.sequences[i] for i in mine],
                data.target[mine],
                idle=tuple(args.idle),
                random_state=args.seed + int(subject),
            )
        )
    return streams


def pooled(streams, results):
    """All streams' true labels, shown labels and segments on one frame axis."""
    truth, shown, true_segments, found = [], [], [], []
    offset = 0
    for stream, (labels, segments) in zip(streams, results):
        truth.append(stream.labels)
        shown.append(labels)
        true_segments += [(s + offset, e + offset, label) for s, e, label in stream.segments]
        found += [(s + offset, e + offset, label) for s, e, label, *_ in segments]
        offset += len(stream.labels)
    return np.concatenate(truth), np.concatenate(shown), true_segments, found


def scores(streams, results):
    truth, shown, true_segments, found = pooled(streams, results)
    delay, detected = detection_delay(true_segments, shown)
    return {
        "frame acc": frame_accuracy(truth, shown),
        "F1@0.5": segment_f1(true_segments, found, iou=0.5),
        "edit": edit_score(true_segments, found),
        "delay": delay,
        "detected": detected,
        "segments": f"{len(found)}/{len(true_segments)}",
    }


def segment_all(recognizer, streams):
    return [segment(recognizer, stream.frames) for stream in streams]


def given_true_segmentation(recognizer, streams):
    """Each true segment classified whole: true boundaries, the model's labels."""
    results = []
    for stream in streams:
        pieces = [stream.frames[s : e + 1] for s, e, _ in stream.segments]
        labels, confidences = recognizer.predict_sequences(pieces)
        shown = np.full(len(stream.labels), recognizer.unknown_label, dtype=object)
        segments = []
        for (s, e, _), label, confidence in zip(stream.segments, labels, confidences):
            shown[s : e + 1] = label
            segments.append((s, e, label, confidence))
        results.append((shown, segments))
    return results


def latency(recognizer, frames):
    """Wall-clock and CPU time of every ``update`` (ms), and sustained frames/s.

    CPU time counts only this thread's own work, so it stays meaningful on
    a machine busy with other processes; wall time is what a caller waits.
    """
    recognizer.reset()
    wall, cpu = np.empty(len(frames)), np.empty(len(frames))
    start = time.perf_counter()
    for i, frame in enumerate(frames):
        w, c = time.perf_counter(), time.thread_time()
        recognizer.update(frame)
        cpu[i], wall[i] = time.thread_time() - c, time.perf_counter() - w
    rate = len(frames) / (time.perf_counter() - start)
    return 1e3 * wall, 1e3 * cpu, rate


def cpu_ms(function, repeats=300):
    function()
    times = np.empty(repeats)
    for i in range(repeats):
        start = time.thread_time()
        function()
        times[i] = time.thread_time() - start
    return 1e3 * np.percentile(times, [50, 99])


def part_costs(pipeline, frames, context, window):
    """CPU time of the two parts of an update: frame to map output, window to probabilities."""
    front = CausalFrontEnd(pipeline, context)
    recent = forward_fill_lost(frames[:context], np.zeros(context, dtype=np.int64))[0]
    history = front.prepare(recent[:-1])
    last = np.array([context - 1])

    def frame_to_output():
        prepared = np.concatenate([history, front.prepare(recent[-1:])])
        return front.map_outputs(prepared, np.array([0]), last)

    to_output = cpu_ms(frame_to_output)
    keys = front.trajectories([frames[: 4 * context]])[0][:window]
    to_proba = cpu_ms(lambda: front.predict_proba([keys]))
    return to_output, to_proba


def print_table(rows):
    columns = ["frame acc", "F1@0.5", "edit", "delay", "detected", "segments"]
    width = max(len(name) for name in rows) + 2
    print(f"{'model':<{width}}" + "".join(f"{c:>11}" for c in columns))
    for name, row in rows.items():
        cells = []
        for c in columns:
            value = row.get(c, "")
            if isinstance(value, float):
                value = f"{value:.1f}" if c == "delay" else f"{100 * value:.1f}%"
            cells.append(f"{value!s:>11}")
        print(f"{name:<{width}}" + "".join(cells))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--generated", action="store_true", help="use make_skeleton_actions")
    parser.add_argument("--subset", default=None, help="action subset, e.g. AS1 (default: all)")
    parser.add_argument("--idle", type=int, nargs=2, default=(5, 15), metavar=("LOW", "HIGH"),
                        help="idle frames between actions (default: 5 15)")
    parser.add_argument("--window", type=int, default=10, help="key activations per window")
    parser.add_argument("--context", type=int, default=40, help="preprocessing context (frames)")
    parser.add_argument("--min-segment-length", type=int, default=5)
    parser.add_argument("--smoothing", type=int, default=1, help="keys averaged (default: 1)")
    parser.add_argument("--min-confidence", type=float, default=0.0)
    parser.add_argument("--latency-frames", type=int, default=3000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

    data, title = load(args)
    if data is None:
        print("SKSOM_DATA is not set: skipping the MSR-Action3D streaming benchmark "
              "(set it, or pass --generated).")
        return 0
    X, y, test = split(data)
    streams = test_streams(data, test, args)
    n_frames = sum(len(s.frames) for s in streams)
    print(f"{title}: {len(X)} training sequences; {len(streams)} test streams, "
          f"{sum(len(s.segments) for s in streams)} actions, {n_frames} frames "
          f"(idle {args.idle[0]}-{args.idle[1]} frames between actions)")

    start = time.perf_counter()
    pipeline = make_action_pipeline(random_state=args.seed).fit(X, y)
    fitted = time.perf_counter() - start
    windowed = fit_on_windows(pipeline, X, y, window=args.window, context=args.context)
    windows_fitted = time.perf_counter() - start - fitted
    print(f"pipeline fitted in {fitted:.1f} s, second layer on windows in {windows_fitted:.1f} s")
    settings = {
        "window": args.window,
        "context": args.context,
        "min_segment_length": args.min_segment_length,
        "smoothing": args.smoothing,
        "min_confidence": args.min_confidence,
    }
    online = OnlineActionRecognizer(windowed, **settings)
    whole = OnlineActionRecognizer(pipeline, **settings)

    rows = {}
    start = time.perf_counter()
    rows["online, head trained on windows"] = scores(streams, segment_all(online, streams))
    segmented = time.perf_counter() - start
    rows["online, head trained on sequences"] = scores(streams, segment_all(whole, streams))
    rows["true segmentation, windows head"] = scores(
        streams, given_true_segmentation(online, streams)
    )
    rows["true segmentation, sequences head"] = scores(
        streams, given_true_segmentation(whole, streams)
    )
    X_test = [s for s, keep in zip(data.sequences, test) if keep]
    offline = float(np.mean(pipeline.predict(X_test) == data.target[test]))
    rows["offline pipeline.predict (non-causal)"] = {"frame acc": offline}
    print()
    print_table(rows)

    frames = np.concatenate([s.frames for s in streams])[: args.latency_frames]
    wall, cpu, rate = latency(online, frames)
    print()
    print(f"update() over {len(frames)} frames on one core (load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores):")
    for name, times in (("wall", wall), ("CPU", cpu)):
        p50, p99 = np.percentile(times, [50, 99])
        print(f"  {name:>4} time  p50 {p50:.2f} ms  p99 {p99:.2f} ms  max {times.max():.1f} ms")
    print(f"  {rate:.0f} frames/s sustained by update(); {n_frames / segmented:.0f} frames/s "
          "by segment()")
    to_output, to_proba = part_costs(windowed, frames, args.context, args.window)
    print(f"  CPU time p50 / p99 of the parts: frame -> first-map output {to_output[0]:.2f} / "
          f"{to_output[1]:.2f} ms (every frame); window -> class probabilities "
          f"{to_proba[0]:.2f} / {to_proba[1]:.2f} ms (at each new key activation)")
    print("offline row: sequence accuracy of the full-sequence pipeline on the test sequences.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
