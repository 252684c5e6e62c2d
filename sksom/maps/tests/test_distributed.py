"""Batch SOM fits and matching on a LocalCluster of two worker processes."""

import os
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from sksom.datasets import load_sequences, make_skeleton_actions, save_sequences
from sksom.maps import (
    GrowingGridTransformer,
    SOMTransformer,
    batch_statistics,
    fit_distributed,
    transform_distributed,
)
from sksom.maps._distributed import _moment_pca_plane
from sksom.utils._dask import reduce_partitions
from sksom.utils._testing import sum_bound


@pytest.fixture(scope="module")
def sequences():
    return make_skeleton_actions(n_subjects=2, n_repetitions=1, random_state=0).sequences


def _parts(sequences):
    return [sequences[:5], sequences[5:17], sequences[17:]]


@pytest.mark.parametrize("init", ["random", "sample"])
@pytest.mark.parametrize("topology", ["rectangular", "hexagonal"])
def test_cluster_fit_equals_local_fit(client, sequences, init, topology):
    params = {
        "algorithm": "batch",
        "init": init,
        "topology": topology,
        "n_epochs": 6,
        "random_state": 3,
    }
    on_cluster = fit_distributed(SOMTransformer(6, 5, **params), _parts(sequences), client=client)
    local = SOMTransformer(6, 5, **params).fit(sequences)
    assert_allclose(on_cluster.weights_, local.weights_, rtol=1e-10, atol=1e-12)
    assert_allclose(on_cluster.quantization_error_, local.quantization_error_, rtol=1e-10)
    assert (
        on_cluster.n_iter_ == local.n_iter_ and on_cluster.frame_shape_in_ == local.frame_shape_in_
    )
    assert_array_equal(on_cluster.predict(sequences)[3], local.predict(sequences)[3])


def test_cluster_epoch_in_float32_equals_the_local_epoch_to_rounding(client, sequences):
    """From the same float32 weights, the winners of an epoch are the same (a frame's winner
    depends on the frame and the map, not on its partition) and the statistics differ by the
    rounding of float64 sums over the frames in another order.

    Over many epochs float32 fits agree only as long as no frame is a near-tie: a sum that
    rounds one float32 ulp the other way can move such a frame to the other unit, and the
    maps part (the float64 fits are compared over all epochs above)."""
    params = {"algorithm": "batch", "init": "sample", "dtype": "float32", "random_state": 0}
    weights = SOMTransformer(5, 5, n_epochs=3, **params).fit(sequences).weights_
    parts = [[s.reshape(len(s), -1).astype(np.float32) for s in part] for part in _parts(sequences)]
    frames = [np.concatenate(part) for part in parts]
    X = np.concatenate(frames)
    on_cluster = reduce_partitions(client, batch_statistics, client.scatter(frames), weights)
    sums, counts, distance_sum = batch_statistics(X, weights)
    assert_array_equal(on_cluster[1], counts)
    # A float64 sum of n terms, in any order: within γ_n Σ|terms| of the exact sum.
    n = len(X)
    assert np.all(np.abs(on_cluster[0] - sums) <= 2 * sum_bound(np.abs(X).sum(axis=0), n, "f8"))
    assert abs(on_cluster[2] - distance_sum) <= 2 * sum_bound(distance_sum, n, "f8")
    # One epoch from the same start: the float64 means (equal to that rounding) stored in
    # float32 may round to neighbouring float32 numbers, one ulp (eps32 |w|) apart.
    one_epoch = {**params, "n_epochs": 1}
    fitted = fit_distributed(SOMTransformer(5, 5, **one_epoch), _parts(sequences), client=client)
    local = SOMTransformer(5, 5, **one_epoch).fit(sequences)
    assert fitted.weights_.dtype == np.float32
    assert_allclose(fitted.weights_, local.weights_, rtol=np.finfo(np.float32).eps, atol=1e-12)


def test_delayed_and_future_partitions(client, sequences):
    from dask import delayed

    parts = _parts(sequences)
    mixed = [delayed(list)(parts[0]), client.scatter([parts[1]])[0], parts[2]]
    params = {"algorithm": "batch", "init": "random", "random_state": 0}
    on_cluster = fit_distributed(SOMTransformer(4, 4, **params), mixed, client=client)
    local = SOMTransformer(4, 4, **params).fit(sequences)
    assert_allclose(on_cluster.weights_, local.weights_, rtol=1e-10, atol=1e-12)


def test_moment_pca_is_the_local_pca_plane(client):
    rng = np.random.default_rng(0)
    X = rng.normal(size=(400, 5)) @ rng.normal(size=(5, 5)) + 3.0
    local = SOMTransformer(4, 3, init="pca")._pca_plane(X, 4, 3)
    parts = client.scatter([X[:150], X[150:]])
    # Both fix the eigenvectors' signs the same way: the same grid, not a mirror of it.
    assert_allclose(_moment_pca_plane(client, parts, len(X), 4, 3), local, rtol=1e-10)


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_pca_fit_on_the_cluster_equals_the_local_fit(client, sequences, dtype):
    params = {
        "algorithm": "batch", "init": "pca", "dtype": dtype, "frame_stride": 2, "random_state": 0,
    }  # fmt: skip
    on_cluster = fit_distributed(SOMTransformer(6, 5, **params), _parts(sequences), client=client)
    local = SOMTransformer(6, 5, **params).fit(sequences)
    rtol = 1e-10 if dtype == "float64" else 1e-4
    assert_allclose(on_cluster.weights_, local.weights_, rtol=rtol, atol=rtol)
    assert_allclose(on_cluster.quantization_error_, local.quantization_error_, rtol=rtol)


@pytest.mark.parametrize("method", ["transform", "predict"])
def test_transform_maps_over_partitions(client, sequences, method):
    som = SOMTransformer(4, 4, algorithm="batch", output="coordinates", random_state=0)
    som.fit(sequences)
    results = client.gather(
        transform_distributed(som, _parts(sequences), method=method, client=client)
    )
    expected = getattr(som, method)(sequences)
    got = [t for part in results for t in part]
    assert len(got) == len(expected)
    for g, e in zip(got, expected):
        assert_array_equal(g, e)


def test_bad_input_errors(client, sequences):
    with pytest.raises(ValueError, match="algorithm='batch'"):
        fit_distributed(SOMTransformer(4, 4), _parts(sequences), client=client)
    with pytest.raises(TypeError, match="SOMTransformer"):
        fit_distributed(GrowingGridTransformer(), _parts(sequences), client=client)
    with pytest.raises(ValueError, match="empty"):
        fit_distributed(SOMTransformer(algorithm="batch"), [], client=client)
    other_shape = [sequences[:3], [s[:, :10] for s in sequences[3:6]]]
    with pytest.raises(ValueError, match="Partition 1 has frames of shape"):
        fit_distributed(SOMTransformer(algorithm="batch"), other_shape, client=client)
    som = SOMTransformer(3, 3, algorithm="batch", random_state=0).fit(sequences)
    with pytest.raises(ValueError, match="method must be"):
        transform_distributed(som, _parts(sequences), method="score", client=client)


def _read_counted(path, log):
    """A file reader that notes every call (in a file: the workers are other processes)."""
    with open(log, "a") as calls:
        calls.write(f"{path}\n")
    return load_sequences(path).sequences


def _files(tmp_path, sequences):
    paths = []
    for index, part in enumerate(_parts(sequences)):
        paths.append(str(tmp_path / f"part{index}.npz"))
        save_sequences(paths[-1], part, dtype="float64")
    return paths


def _worker_keys(client):
    return sum(client.run(lambda dask_worker: len(dask_worker.data)).values())


@pytest.mark.parametrize("scratch", [False, True])
def test_delayed_files_are_read_every_pass_and_dropped(client, sequences, tmp_path, scratch):
    from dask import delayed

    paths, log = _files(tmp_path, sequences), str(tmp_path / "reads.log")
    readers = [delayed(_read_counted, pure=False)(p, log) for p in paths]
    params = {"algorithm": "batch", "init": "pca", "n_epochs": 4, "random_state": 0}
    on_cluster = fit_distributed(
        SOMTransformer(4, 4, **params), readers, client=client,
        scratch=str(tmp_path) if scratch else None,
    )  # fmt: skip
    local = SOMTransformer(4, 4, **params).fit(sequences)
    assert_allclose(on_cluster.weights_, local.weights_, rtol=1e-10, atol=1e-12)
    reads = Path(log).read_text().splitlines()
    # Validation, the two moments of init="pca" and every epoch read each file again;
    # with scratch, only the validation reads it (the training frames come from disk).
    passes = 1 if scratch else 1 + 2 + 4
    assert sorted(reads) == sorted(paths * passes)
    assert _worker_keys(client) == 0  # nothing of the data is kept on the workers
    left = sorted([os.path.basename(p) for p in paths] + ["reads.log"])
    assert sorted(os.listdir(tmp_path)) == left  # the scratch files are removed
