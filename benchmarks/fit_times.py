"""Fit times of the hierarchy's variants on all of MSR-Action3D, side by side in one run.

Timings on a shared machine vary with its load, so the variants are fitted in turn,
``--repeats`` rounds, in one process: compare the rows of one run, not runs. Every fit
is on all 566 readable sequences (the issue's "full fit" target: under 30 s on 2 cores).

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.fit_times
    SKSOM_DATA=/path/to/data python -m benchmarks.fit_times --repeats 3
"""

import argparse
import os
import time

from sklearn.base import clone

from sksom.datasets import load_msr_action3d
from sksom.pipelines import make_action_pipeline

MODELS = {
    "default (likelihood, 60×60: 40 components, float32, every 2nd frame)": (
        make_action_pipeline(random_state=0)
    ),
    "default with a float64 map on all features of every frame (the default before)": (
        make_action_pipeline(n_components="all", random_state=0).set_params(
            first__dtype="float64", first__frame_stride=1
        )
    ),
    'variant="pyramid" (30×30)': make_action_pipeline(variant="pyramid", random_state=0),
}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args(argv)
    data = load_msr_action3d()
    times = {name: [] for name in MODELS}
    for _ in range(args.repeats):
        for name, model in MODELS.items():
            start = time.perf_counter()
            clone(model).fit(data.sequences, data.target)
            times[name].append(time.perf_counter() - start)
    print(f"{len(data.sequences)} sequences; load average {os.getloadavg()[0]:.1f} at the end\n")
    print("| model | fit s, each round |")
    print("| --- | --- |")
    for name, seconds in times.items():
        print(f"| {name} | {' / '.join(f'{s:.1f}' for s in seconds)} |")


if __name__ == "__main__":
    main()
