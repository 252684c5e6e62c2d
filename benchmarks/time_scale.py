"""The time scale of the hierarchy's Moving Pose frames, inside the training subjects.

The Moving Pose descriptor smooths over ``sigma`` frames and differences over two, in
frames, not seconds: on data recorded at another frame rate it measures motion over
another time span. This script scores the default hierarchy by leave-one-subject-out
inside the training subjects of MSR-Action3D (1, 3, 5, 7, 9) and PRECOG (persons 1-6,
its actions cut out of the recordings) with every sequence kept whole or reduced to
every ``k``-th frame, and the descriptor's smoothing (``dynamics__sigma``,
``dynamics__radius``) scaled along. The test subjects play no part.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.time_scale                 # both data sets
    SKSOM_DATA=/path/to/data python -m benchmarks.time_scale --data precog

About a minute per data set and row on the shared 2-core machine.
"""

import argparse

import numpy as np

from sksom.pipelines import make_action_pipeline

from ._common import inner_score, markdown, subset
from .select_defaults import _load, _with_seed

# (every k-th frame, sigma, radius) of the descriptor: the default, then longer spans.
SCALES = [(1, 1.0, 2), (1, 2.0, 4), (1, 4.0, 8), (2, 1.0, 2), (2, 2.0, 4)]


def scores(name, scales=SCALES):
    """Inner accuracy of the default hierarchy at every time scale on data set ``name``."""
    data = _load(name)
    train = np.isin(data.subject, data.train_subjects)
    X, y = subset(data, train)
    groups = np.asarray(data.subject)[train]
    rows = []
    for step, sigma, radius in scales:
        params = {"dynamics__sigma": sigma, "dynamics__radius": radius}
        model = _with_seed(make_action_pipeline, {}, params, data.options)
        accuracy = inner_score(model, [x[::step] for x in X], y, groups)
        rows.append((name, step, f"{sigma:g}", radius, accuracy))
        print(f"  {name}: every {step} frame(s), sigma {sigma}, radius {radius}: {accuracy:.3f}",
              flush=True)  # fmt: skip
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", nargs="+", default=["msr_action3d", "precog"],
                        choices=("msr_action3d", "precog"))  # fmt: skip
    args = parser.parse_args(argv)
    rows = [row for name in args.data for row in scores(name)]
    header = ("data", "every k-th frame", "sigma", "radius", "inner LOSO accuracy")
    print("\nInner CV (leave one training subject out), the default hierarchy:\n")
    print(markdown(header, rows))


if __name__ == "__main__":
    main()
