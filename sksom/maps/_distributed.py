"""Batch SOM training and matching on a Dask cluster, the data on the workers or on disk.

A batch epoch only needs per-unit sums, counts and the summed winner
distance, and statistics of disjoint parts of the frames add up to those of
the whole (:func:`~sksom.maps.batch_statistics`). So every epoch sends the
weights to the workers, each worker reduces its partitions to these
statistics, and the client adds them and takes the batch step. The
initialisations need no frames either: the bounding box (``"random"``), the
number of frames and the chosen rows (``"sample"``) or the mean and scatter
matrix (``"pca"``). Partitions given as data or futures stay in the
workers' memory; partitions given as ``dask.delayed`` objects (readers of
files) are computed again by every pass and dropped, so that a worker holds
one partition at a time. Scheduling, transfer and fault tolerance are Dask's.
"""

import operator
import os
import shutil
import tempfile
from contextlib import contextmanager

import numpy as np
from sklearn.base import clone
from sklearn.utils.validation import check_is_fitted

from ..utils._dask import (
    dask_client,
    map_partitions,
    partition_sources,
    reduce_partitions,
    submit_partitions,
)
from ._base import column_sums, pca_plane, scatter_matrix
from ._som import SOMTransformer, batch_statistics

__all__ = ["fit_distributed", "transform_distributed"]


def fit_distributed(estimator, partitions, *, client=None, scratch=None):
    """Fit a batch :class:`SOMTransformer` on sequences partitioned over a Dask cluster.

    Each epoch only the weights go out to the workers and the per-unit
    statistics come back. The result equals ``estimator.fit`` on all
    partitions' sequences in order, with the same ``random_state``, up to
    the rounding of the sums (the partitions are summed separately),
    ``init="pca"`` included (both fix the principal axes' directions the
    same way).

    Partitions given as data or futures are validated once and kept in the
    workers' memory for all epochs. Partitions given as ``dask.delayed``
    objects (e.g. a reader of a file on shared storage) are *out of core*:
    every pass over the data (the initialisation's and every epoch's)
    computes them again on a worker and drops them after use, so that a
    worker's memory depends on the size of a partition, not of the data.
    With ``scratch``, their validated training frames are written to disk
    once instead, and every later pass reads them back.

    Parameters
    ----------
    estimator : SOMTransformer
        An estimator with ``algorithm="batch"`` (online training is one
        sequential update per frame, with nothing to distribute). It is
        fitted in place.
    partitions : sequence of Future, dask.delayed or sequence collections
        The training sequences in parts: futures or local collections
        (scattered) that are kept on the workers, or delayed objects that
        are computed again for every pass (see above). Every part is
        anything ``estimator.fit`` accepts.
    client : distributed.Client, default=None
        The cluster's client; by default the current one
        (``distributed.get_client()``).
    scratch : str or path-like, default=None
        A directory that every worker can read and write (shared storage on
        a multi-machine cluster). The training frames of the delayed
        partitions (strided and in the map's ``dtype``) are kept there
        between passes, one ``.npy`` file per partition in a fresh
        sub-directory that is removed when the fit ends. ``None`` computes
        the delayed partitions again for every pass.

    Returns
    -------
    estimator : SOMTransformer
        The fitted estimator.

    See Also
    --------
    transform_distributed : ``transform`` or ``predict`` over partitions.
    sksom.pipelines.fit_pipeline_distributed : The whole hierarchy on a cluster.

    Examples
    --------
    >>> import numpy as np
    >>> from distributed import Client, LocalCluster
    >>> from sksom.maps import SOMTransformer, fit_distributed
    >>> X = np.random.default_rng(0).uniform(size=(300, 2))
    >>> with LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster, \\
    ...         Client(cluster) as client:
    ...     som = fit_distributed(
    ...         SOMTransformer(4, 4, algorithm="batch", random_state=0), [X[:100], X[100:]]
    ...     )
    >>> local = SOMTransformer(4, 4, algorithm="batch", random_state=0).fit(X)
    >>> bool(np.allclose(som.weights_, local.weights_, rtol=1e-10))
    True
    """
    if not isinstance(estimator, SOMTransformer):
        raise TypeError(f"fit_distributed trains a SOMTransformer, got {type(estimator).__name__}.")
    estimator._validate_params()
    if estimator.algorithm != "batch":
        raise ValueError(
            f"fit_distributed needs algorithm='batch', got algorithm={estimator.algorithm!r}: "
            "online training updates the map frame after frame, which does not distribute."
        )
    client = dask_client(client)
    parts = partition_sources(client, partitions)
    with _scratch_directory(scratch) as directory:
        frames, infos = _training_sources(client, clone(estimator), parts, directory)
        _record_input(estimator, infos)
        sizes = np.array([info["n_frames"] for info in infos])
        n_frames = int(sizes.sum())
        estimator._begin(n_frames)
        estimator.weights_ = _distributed_initial_weights(estimator, client, frames, sizes)
        for sigma in estimator._batch_sigmas():
            weights = client.scatter(estimator.weights_, broadcast=True, hash=False)
            sums, counts, distance_sum = reduce_partitions(client, _statistics, frames, weights)
            estimator._batch_step(sums, counts, sigma)
            estimator._finish_epoch(distance_sum / n_frames, n_frames)
    return estimator


def transform_distributed(estimator, partitions, *, method="transform", client=None):
    """Apply a fitted map to every partition on a worker.

    Parameters
    ----------
    estimator : SOMTransformer or GrowingGridTransformer
        A fitted map (any :class:`~sksom.maps._base.BaseMap`); it is sent to
        the workers once.
    partitions : sequence of Future, dask.delayed or sequence collections
        As for :func:`fit_distributed`; a delayed partition is computed on
        the worker that applies the map to it.
    method : {"transform", "predict"}, default="transform"
        The estimator's method to apply.
    client : distributed.Client, default=None
        The cluster's client; by default the current one.

    Returns
    -------
    results : list of distributed.Future
        One per partition, in order: what ``getattr(estimator, method)``
        returns for it. ``client.gather(results)`` fetches them.
    """
    if method not in ("transform", "predict"):
        raise ValueError(f"method must be 'transform' or 'predict', got {method!r}.")
    check_is_fitted(estimator)
    client = dask_client(client)
    parts = partition_sources(client, partitions)
    remote = client.scatter(estimator, broadcast=True, hash=False)
    return submit_partitions(client, _apply, parts, remote, method)


# -- on the client -----------------------------------------------------------


@contextmanager
def _scratch_directory(scratch):
    """A fresh sub-directory of ``scratch`` for one fit, removed afterwards (None: none)."""
    if scratch is None:
        yield None
        return
    directory = tempfile.mkdtemp(prefix="sksom-fit-", dir=scratch)
    try:
        yield directory
    finally:
        shutil.rmtree(directory, ignore_errors=True)


def _training_sources(client, template, parts, directory):
    """Every partition's training frames as a source, and what ``fit`` records of it.

    Kept partitions keep their validated frames on the workers; delayed
    ones are validated again by every pass, or written once to ``directory``
    and read back.
    """
    from dask import delayed
    from distributed import Future

    kept = [isinstance(part, Future) for part in parts]
    paths = [
        None if directory is None or keep else os.path.join(directory, f"part-{index}.npy")
        for index, (part, keep) in enumerate(zip(parts, kept))
    ]
    validated = client.compute(
        [
            delayed(_validated_frames, pure=False)(template, part, keep, path)
            for part, keep, path in zip(parts, kept, paths)
        ]
    )
    infos = client.gather([client.submit(operator.getitem, v, 1, pure=False) for v in validated])
    frames = []
    for part, keep, path, result in zip(parts, kept, paths, validated):
        if keep:
            frames.append(client.submit(operator.getitem, result, 0, pure=False))
        elif path is not None:
            frames.append(delayed(np.load, pure=False)(path))
        else:
            frames.append(delayed(_training_frames, pure=False)(template, part))
    del validated  # the frames of the delayed partitions are dropped here
    return frames, infos


def _record_input(estimator, infos):
    """Set the input attributes of ``fit`` from the partitions' and check they agree."""
    first = infos[0]
    for index, info in enumerate(infos[1:], start=1):
        if info["frame_shape"] != first["frame_shape"]:
            raise ValueError(
                f"Partition {index} has frames of shape {info['frame_shape']}, "
                f"partition 0 of shape {first['frame_shape']}."
            )
        names, first_names = info["feature_names"], first["feature_names"]
        if (names is None) != (first_names is None) or (
            names is not None and not np.array_equal(names, first_names)
        ):
            raise ValueError(f"Partition {index} has other feature names than partition 0.")
    estimator.frame_shape_in_ = first["frame_shape"]
    estimator.n_features_in_ = first["n_features"]
    if first["feature_names"] is not None:
        estimator.feature_names_in_ = first["feature_names"]
    elif hasattr(estimator, "feature_names_in_"):
        del estimator.feature_names_in_


def _distributed_initial_weights(estimator, client, frames, sizes):
    """``init`` from summaries of the partitions, drawn from ``estimator._rng`` as locally."""
    n_rows, n_columns = estimator.n_rows, estimator.n_columns
    n_units, n_features = n_rows * n_columns, estimator.n_features_in_
    dtype = np.dtype(estimator.dtype)
    init = estimator.init
    filled = [part for part, size in zip(frames, sizes) if size > 0]
    if not isinstance(init, str):
        return estimator._initial_weights(np.empty((0, n_features), dtype), n_rows, n_columns)
    if init == "random":
        bounds = map_partitions(client, _bounds, filled)
        low = np.minimum.reduce([b[0] for b in bounds])
        high = np.maximum.reduce([b[1] for b in bounds])
        return estimator._box_weights(low, high, n_units).astype(dtype, copy=False)
    if init == "sample":
        chosen = estimator._sample_indices(int(sizes.sum()), n_units)
        owner = np.searchsorted(np.cumsum(sizes), chosen, side="right")
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        weights = np.empty((n_units, n_features), dtype=dtype)
        owners = np.unique(owner)
        rows = client.gather(
            [
                submit_partitions(client, _rows, [frames[p]], chosen[owner == p] - starts[p])[0]
                for p in owners
            ]
        )
        for p, part_rows in zip(owners, rows):
            weights[owner == p] = part_rows
        return weights
    return _moment_pca_plane(client, filled, int(sizes.sum()), n_rows, n_columns).astype(
        dtype, copy=False
    )


def _moment_pca_plane(client, frames, n_frames, n_rows, n_columns):
    """``init="pca"`` from the summed mean and scatter matrix of the partitions."""
    if n_frames < 2:
        raise ValueError(f"init='pca' needs at least 2 frames, got n_samples = {n_frames}.")
    (sums,) = reduce_partitions(client, _column_sums, frames)
    mean = sums / n_frames
    (scatter,) = reduce_partitions(client, _scatter_matrix, frames, mean)
    return pca_plane(mean, scatter, n_frames, n_rows, n_columns)


# -- on the workers ----------------------------------------------------------


def _validated_frames(template, part, keep, path):
    """A partition's training frames (kept, written to ``path``, or none) and what fit records."""
    estimator = clone(template)
    batch = estimator._validate_sequences(part, reset=True)
    frames = estimator._training_frames(batch)
    info = {
        "n_frames": frames.shape[0],
        "frame_shape": estimator.frame_shape_in_,
        "n_features": estimator.n_features_in_,
        "feature_names": getattr(estimator, "feature_names_in_", None),
    }
    if path is not None:
        np.save(path, frames)
    return (frames if keep else None), info


def _training_frames(template, part):
    """A partition's frames as the contiguous table training uses (validated again)."""
    estimator = clone(template)
    return estimator._training_frames(estimator._validate_sequences(part, reset=True))


def _statistics(frames, weights):
    return batch_statistics(frames, weights)


def _column_sums(frames):
    return (column_sums(frames),)


def _scatter_matrix(frames, mean):
    return (scatter_matrix(frames, mean),)


def _bounds(frames):
    return frames.min(axis=0), frames.max(axis=0)


def _rows(frames, indices):
    return frames[indices]


def _apply(part, estimator, method):
    return getattr(estimator, method)(part)
