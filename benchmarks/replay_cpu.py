"""CPU time of ``sksom stream`` replaying a stream in real time: what waiting costs.

Usage::

    git archive d695311 sksom | tar -x -C /tmp/before   # the package to compare with
    flock /tmp/sksom-timing.lock python -m benchmarks.replay_cpu --peer /tmp/before

A robot's recognizer must leave the CPU to the robot: at 15 frames a second a
frame's work takes a few milliseconds, and the rest of the time the command
sleeps. Every row runs the real command (``python -m sksom.cli stream --model
M --speed 1``) in a fresh process with the sksom of one folder on
``PYTHONPATH``; the replay itself (``sksom.cli._stream._replay``, the loop
that waits for every frame and feeds it to the recognizer) is wrapped to
measure its wall time and its CPU time (``time.process_time``: every thread
of the process). The table shows CPU seconds per second of replay (the
target of issue #27: at most 0.1) and, with ``--peer``, the ratio of the
peer's to this tree's from the same run.

Pinned to one core (``taskset -c 0``), the BLAS and OpenMP libraries start no
other threads, and the code before used no more CPU than this tree's; the
spinning is that of pools with threads on other cores.

The model is trained once by this tree's command on generated data
(``--save-model``) and replayed by every row; ``--model`` reuses a saved one.
The stream is generated from an unseen subject's actions (``--actions``,
``--idle``). Nothing is written outside ``--output`` (default: a temporary
folder).
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ._common import REPOSITORY, in_fresh_process


def measure_replay(argv):
    """Run the command with its replay timed: the replay's wall and CPU time."""
    from sksom.cli import _stream, main

    inner, spent = _stream._replay, {}

    def timed(recognizer, frames, frame_rate, *args, **kwargs):
        wall, cpu = time.perf_counter(), time.process_time()
        try:
            return inner(recognizer, frames, frame_rate, *args, **kwargs)
        finally:
            spent["wall_s"] = time.perf_counter() - wall
            spent["cpu_s"] = time.process_time() - cpu
            spent["replayed_s"] = len(frames) / frame_rate

    _stream._replay = timed
    with open(os.devnull, "w") as quiet:
        stdout, sys.stdout = sys.stdout, quiet
        try:
            code = main(argv)
        finally:
            sys.stdout = stdout
    if code != 0:
        raise SystemExit(code)
    return spent


def _train(model, stream_options):
    print(f"training the model with this tree's command, saved to {model} ...", flush=True)
    subprocess.run(
        [sys.executable, "-m", "sksom.cli", "stream", "--speed", "0", "--save-model", str(model),
         *stream_options],
        check=True, stdout=subprocess.DEVNULL, env={**os.environ, "PYTHONPATH": REPOSITORY},
    )  # fmt: skip


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peer", help="also run the sksom in this folder (e.g. git archive)")
    parser.add_argument("--model", help="a model saved by sksom stream --save-model")
    parser.add_argument("--actions", nargs="+", default=["1", "10", "13"])
    parser.add_argument("--idle", nargs=2, default=["0", "15"], metavar=("LOW", "HIGH"))
    parser.add_argument("--frame-rate", default="15")
    parser.add_argument("--repeats", type=int, default=1, help="runs of every code")
    parser.add_argument("--output", default=None, help="folder for the model (default: temporary)")
    args = parser.parse_args(argv)
    output = Path(args.output or tempfile.mkdtemp(prefix="sksom-replay-"))
    output.mkdir(parents=True, exist_ok=True)
    model = Path(args.model) if args.model else output / "stream-model.skops"
    if not args.model:
        _train(model, ["--frame-rate", args.frame_rate])
    replay = ["stream", "--model", str(model), "--speed", "1", "--frame-rate", args.frame_rate,
              "--actions", *args.actions, "--idle", *args.idle]  # fmt: skip
    codes = {"this tree": None}
    if args.peer:
        codes["peer"] = str(Path(args.peer).resolve())
    cores = f"{len(os.sched_getaffinity(0))} of {os.cpu_count()} cores"  # taskset pins it
    print(f"\nsksom stream {' '.join(replay[3:])} (model {model.name}), on {cores}\n")
    print("| code | run | replayed s | wall s | CPU s | CPU s per replayed s |")
    print("|---|---|---|---|---|---|")
    per_second = {code: [] for code in codes}
    for run in range(args.repeats):
        for code, path in codes.items():
            r = in_fresh_process(measure_replay, replay, sksom_from=path)
            per_second[code].append(r["cpu_s"] / r["replayed_s"])
            print(
                f"| {code} | {run + 1} | {r['replayed_s']:.1f} | {r['wall_s']:.1f} "
                f"| {r['cpu_s']:.2f} | {per_second[code][-1]:.3f} |",
                flush=True,
            )
    if args.peer:
        ratio = min(per_second["peer"]) / min(per_second["this tree"])
        print(f"\npeer / this tree, CPU per replayed second (best runs): {ratio:.1f}x")
    print(f"load average (1 min) at the end: {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
