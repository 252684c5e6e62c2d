"""float32 against float64, map by map: the online SOM, the batch SOM and the growing grid.

On 10^4 generated frames (three seeds): quantization and topographic error on
the training frames, and how many frames keep their winner::

    python -m benchmarks.map_dtypes
"""

import argparse

import numpy as np
from sklearn.base import clone

from sksom.datasets import make_skeleton_actions
from sksom.maps import GrowingGridTransformer, SOMTransformer


def _flat_frames(n_frames):
    """About ``n_frames`` generated frames flattened to (T, 60), sequences shuffled."""
    n_repetitions = int(np.ceil(n_frames / 40 / 200))
    data = make_skeleton_actions(n_subjects=10, n_repetitions=n_repetitions, random_state=0)
    lengths = np.array([len(s) for s in data.sequences])
    order = np.random.default_rng(0).permutation(len(lengths))
    order = order[: np.searchsorted(np.cumsum(lengths[order]), n_frames) + 1]
    return [data.sequences[i].reshape(lengths[i], -1) for i in order]


def dtype_table():
    sequences = _flat_frames(10000)
    maps = {
        "online SOM 10x10": SOMTransformer(10, 10, n_epochs=5),
        "batch SOM 20x20 pca": SOMTransformer(20, 20, algorithm="batch", init="pca"),
        "growing grid <=100": GrowingGridTransformer(max_units=100),
    }
    print("float32 vs float64 on the 10^4-frame set (training frames), seeds 0-2\n")
    print("| map | seed | QE float64 | QE float32 | TE float64 | TE float32 | same winners |")
    print("|---|---|---|---|---|---|---|")
    for name, som in maps.items():
        for seed in range(3):
            fitted = [
                clone(som).set_params(dtype=dtype, random_state=seed).fit(sequences)
                for dtype in ("float64", "float32")
            ]
            winners = [np.concatenate(m.predict(sequences)) for m in fitted]
            qe = [m.quantization_error(sequences) for m in fitted]
            te = [m.topographic_error(sequences) for m in fitted]
            print(
                f"| {name} | {seed} | {qe[0]:.4f} | {qe[1]:.4f} | {te[0]:.4f} | {te[1]:.4f} "
                f"| {np.mean(winners[0] == winners[1]):.1%} |",
                flush=True,
            )


def main(argv=None):
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    dtype_table()


if __name__ == "__main__":
    main()
