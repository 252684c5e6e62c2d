"""Speed and difficulty of the built-in data generator.

Prints the time to generate 1,000 sequences and the cross-subject accuracy of a
1-nearest-neighbour baseline (hip-centred, lost frames dropped, 20 resampled
frames) on raw sensor coordinates and ego-centred ones, over five seeds — and,
when ``SKSOM_DATA`` is set, the same baseline on the real MSR-Action3D data.

    python -m benchmarks.bench_generator
"""

import os
import time

import numpy as np
from sklearn.model_selection import cross_val_score
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import make_pipeline

from sksom.datasets import load_msr_action3d, make_skeleton_actions
from sksom.features import TemporalResampler
from sksom.model_selection import CrossSubjectSplit
from sksom.preprocessing import EgoCentricTransformer


def _hip_centred(sequences):
    kept = [s[np.any(s != 0, axis=(1, 2))] for s in sequences]
    return [s - s[:, [6]] for s in kept]


def _one_nn(data, ego):
    steps = [EgoCentricTransformer()] if ego else []
    model = make_pipeline(*steps, TemporalResampler(20), KNeighborsClassifier(1))
    X = _hip_centred(data.sequences)
    return cross_val_score(
        model, X, data.target, groups=data.subject, cv=CrossSubjectSplit()
    ).mean()


def main():
    make_skeleton_actions(n_subjects=1, n_repetitions=1)  # warm-up
    times = []
    for _ in range(5):
        start = time.perf_counter()
        data = make_skeleton_actions(n_subjects=10, n_repetitions=5, random_state=0)
        times.append(time.perf_counter() - start)
    print(f"{len(data.sequences)} sequences, {sum(map(len, data.sequences))} frames: "
          f"median {np.median(times):.3f} s over 5 runs")  # fmt: skip
    rows = []
    for seed in range(5):
        generated = make_skeleton_actions(random_state=seed)
        rows.append((_one_nn(generated, ego=False), _one_nn(generated, ego=True)))
    raw, ego = np.mean(rows, axis=0)
    print("1-NN across subjects (chance 0.05) | raw coordinates | ego-centred")
    print(f"generated, mean of 5 seeds         | {raw:.3f}           | {ego:.3f}")
    if os.environ.get("SKSOM_DATA"):
        real = load_msr_action3d()
        print(f"real MSR-Action3D                  | {_one_nn(real, False):.3f}           | "
              f"{_one_nn(real, True):.3f}")  # fmt: skip


if __name__ == "__main__":
    main()
