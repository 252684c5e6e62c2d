"""The whole hierarchy fitted and applied on a Dask cluster, partition by partition.

Every step is fitted from the partitions where they are, on the workers, in
the pipeline's order; only fitted steps and per-part statistics travel:

- a step that learns nothing from the frames but their shape (cleaning, the
  Moving Pose descriptor, flattening) is fitted on the first chunk of the
  first partition, as :class:`SequencePipeline` fits it locally;
- a step whose fit is a sum over the frames (``_fit_statistics``: the
  cleaning step's pose model, the link scaler's bone lengths, the likelihood
  layer's class-by-unit counts) is a
  map-reduce: every worker sums its partitions chunk by chunk, the client
  adds the sums;
- a projection on principal components (``FrameWise(PCA(k,
  svd_solver="covariance_eigh"))``, the default's ``project`` step) is fitted
  from the frames' summed count, sums and products ``XᵀX``, the moments that
  the covariance's eigenvectors come from;
- a batch SOM is fitted by :func:`sksom.maps.fit_distributed`, each partition's
  map input computed on a worker from the partition and the fitted steps
  before it.
"""

import numpy as np
from sklearn.base import clone
from sklearn.pipeline import Pipeline
from sklearn.utils.validation import check_is_fitted, column_or_1d

from ..maps import SOMTransformer, fit_distributed
from ..utils import SequenceBatch
from ..utils._dask import (
    add_statistics,
    dask_client,
    partition_sources,
    reduce_partitions,
    submit_partitions,
)
from ._chunked import (
    _chunks,
    _input_of,
    _learns_only_shapes,
    _lengths,
    _split_activity_map,
    _through,
)

__all__ = ["fit_pipeline_distributed", "predict_pipeline_distributed"]

_DEFAULT_CHUNK_FRAMES = 8192
_METHODS = ("predict", "predict_proba", "decision_function")


def fit_pipeline_distributed(pipeline, partitions, y=None, *, client=None, scratch=None):
    """Fit a hierarchy, e.g. ``make_action_pipeline()``, on partitions on a Dask cluster.

    The steps are fitted in order, each from all partitions, without the
    frames leaving the workers: steps that learn only the frames' shape on
    the first chunk of the first partition; the link scaler's bone lengths
    and the likelihood layer's class-by-unit counts as sums over the
    partitions (each worker sums its partitions chunk by chunk of
    ``pipeline.chunk_frames`` frames, so that the map's activity exists for
    one chunk at a time); the first map (a batch
    :class:`~sksom.maps.SOMTransformer`) by :func:`~sksom.maps.fit_distributed`,
    every partition's map input computed on a worker by the fitted steps
    before it. The result equals ``pipeline.fit`` on all partitions'
    sequences in order to the rounding of the sums (tested on the default
    hierarchy).

    Partitions given as ``dask.delayed`` objects (readers of files) are
    computed again for every pass over the data and dropped, so that a
    worker's memory depends on the size of a partition and of a chunk, not
    on the size of the data; with ``scratch``, the map's training frames are
    written to disk once instead of being computed again for every epoch.

    Parameters
    ----------
    pipeline : Pipeline
        A pipeline (e.g. :func:`make_action_pipeline`'s default) whose steps
        are shape-only steps, steps with additive fit statistics, projections
        ``FrameWise(PCA(k, svd_solver="covariance_eigh"))`` and batch SOMs;
        other steps raise a TypeError naming them. Fitted in place:
        its steps are replaced by their fitted versions, as by ``fit``.
    partitions : sequence of Future, dask.delayed or sequence collections
        The training sequences in parts, as for
        :func:`~sksom.maps.fit_distributed`.
    y : sequence of array-like, default=None
        One label array per partition (one label per sequence of it); local
        arrays (labels are small).
    client : distributed.Client, default=None
        The cluster's client; by default the current one.
    scratch : str or path-like, default=None
        A directory that every worker can read and write, for the map's
        training frames between epochs (see
        :func:`~sksom.maps.fit_distributed`); ``None`` computes them again
        from the partitions for every epoch.

    Returns
    -------
    pipeline : Pipeline
        The fitted pipeline.

    See Also
    --------
    predict_pipeline_distributed : ``predict`` over partitions.
    sksom.maps.fit_distributed : The first map alone.

    Examples
    --------
    >>> from distributed import Client, LocalCluster
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.pipelines import (
    ...     fit_pipeline_distributed, make_action_pipeline, predict_pipeline_distributed)
    >>> data = make_skeleton_actions(n_subjects=2, n_repetitions=1, random_state=0)
    >>> parts, y = [data.sequences[:20], data.sequences[20:]], [data.target[:20], data.target[20:]]
    >>> pipe = make_action_pipeline(first_n_rows=6, first_n_columns=6, random_state=0)
    >>> with LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster, \\
    ...         Client(cluster) as client:
    ...     pipe = fit_pipeline_distributed(pipe, parts, y)
    ...     predicted = client.gather(predict_pipeline_distributed(pipe, parts))
    >>> [len(p) for p in predicted]
    [20, 20]
    """
    if not isinstance(pipeline, Pipeline):
        raise TypeError(
            f"fit_pipeline_distributed fits a Pipeline, got {type(pipeline).__name__}; "
            "fit a single map with sksom.maps.fit_distributed."
        )
    pipeline._validate_params()
    pipeline._validate_steps()
    client = dask_client(client)
    parts = partition_sources(client, partitions)
    targets = _partition_targets(y, len(parts))
    chunk_frames = getattr(pipeline, "chunk_frames", _DEFAULT_CHUNK_FRAMES)
    fitted = []
    for index, (name, step) in enumerate(pipeline.steps):
        if step is None or step == "passthrough":
            continue
        # Sent once per step: the small fitted steps, not the data.
        before = client.scatter([fitted], broadcast=True, hash=False)[0]
        if isinstance(step, SOMTransformer):
            inputs = [_delayed(_map_input)(part, before) for part in parts]
            step = fit_distributed(step, inputs, client=client, scratch=scratch)
        elif hasattr(step, "_fit_statistics"):
            step = _fit_from_sums(client, step, parts, targets, before, chunk_frames)
        elif _learns_only_shapes(step):
            step = client.compute(
                _delayed(_fitted_on_first_chunk)(parts[0], step, before, chunk_frames)
            ).result()
        else:
            raise TypeError(
                f"Step {name!r} ({type(step).__name__}) learns from all frames and has no "
                "distributed fit: fit_pipeline_distributed fits shape-only steps, steps with "
                "additive statistics (LostTrackingInterpolator, LinkScaler, "
                "MapLikelihoodClassifier), FrameWise(PCA("
                "n_components=int, svd_solver='covariance_eigh')) and batch SOMs."
            )
        pipeline.steps[index] = (name, step)
        fitted.append(step)
    return pipeline


def predict_pipeline_distributed(pipeline, partitions, *, method="predict", client=None):
    """Apply a fitted pipeline to every partition on a worker, chunk by chunk.

    Parameters
    ----------
    pipeline : Pipeline
        A fitted pipeline; it is sent to the workers once.
    partitions : sequence of Future, dask.delayed or sequence collections
        As for :func:`fit_pipeline_distributed`; a delayed partition is
        computed on the worker that applies the pipeline to it.
    method : {"predict", "predict_proba", "decision_function"}, default="predict"
        The pipeline's method; it is applied to chunks of about
        ``pipeline.chunk_frames`` frames (whole sequences) and the rows are
        stacked, so that a worker holds one chunk's map activity at a time.
    client : distributed.Client, default=None
        The cluster's client; by default the current one.

    Returns
    -------
    results : list of distributed.Future
        One per partition, in order: the method's rows for its sequences.
    """
    if method not in _METHODS:
        raise ValueError(f"method must be one of {', '.join(_METHODS)}; got {method!r}.")
    check_is_fitted(pipeline)
    client = dask_client(client)
    parts = partition_sources(client, partitions)
    remote = client.scatter([pipeline], broadcast=True, hash=False)[0]
    chunk_frames = getattr(pipeline, "chunk_frames", _DEFAULT_CHUNK_FRAMES)
    return submit_partitions(client, _applied_in_chunks, parts, remote, method, chunk_frames)


# -- on the client -----------------------------------------------------------


def _delayed(function):
    from dask import delayed

    return delayed(function, pure=False)


def _partition_targets(y, n_parts):
    if y is None:
        return [None] * n_parts
    targets = [column_or_1d(np.asarray(labels)) for labels in y]
    if len(targets) != n_parts:
        raise ValueError(f"y has {len(targets)} label arrays for {n_parts} partitions.")
    return targets


def _fit_from_sums(client, step, parts, targets, before, chunk_frames):
    """``step`` fitted from its ``_fit_statistics`` summed over all partitions."""
    template = client.compute(
        _delayed(_validated_on_first_chunk)(parts[0], step, before, chunk_frames)
    ).result()
    if hasattr(template, "_set_classes"):  # a classifier: its classes come from all labels
        if any(labels is None for labels in targets):
            raise ValueError(f"{type(step).__name__} needs y: one label array per partition.")
        template._set_classes(np.concatenate(targets))
    remote = client.scatter([template], broadcast=True, hash=False)[0]
    sources = [(index, part, labels) for index, (part, labels) in enumerate(zip(parts, targets))]
    template._fit_from_statistics(
        reduce_partitions(client, _partition_statistics, sources, remote, before, chunk_frames)
    )
    return template


# -- on the workers ----------------------------------------------------------


def _map_input(part, steps):
    """A partition through the fitted steps before the map, as one SequenceBatch."""
    return _through(part, steps)


def _fitted_on_first_chunk(part, step, steps, chunk_frames):
    chunk = _through(next(_chunks(part, chunk_frames)), steps)
    return clone(step).fit(_input_of(step, chunk))


def _validated_on_first_chunk(part, step, steps, chunk_frames):
    """A clone of ``step`` with the input attributes of ``fit`` (shape, layout, names)."""
    template = clone(step)
    template._validate_sequences(_through(next(_chunks(part, chunk_frames)), steps), reset=True)
    return template


def _partition_statistics(source, template, steps, chunk_frames):
    """``template._fit_statistics`` summed over the chunks of one partition."""
    index, part, labels = source
    if labels is not None and len(labels) != len(_lengths(part)):
        raise ValueError(
            f"Partition {index} has {len(_lengths(part))} sequences but {len(labels)} labels in y."
        )
    # A map's activity goes to the likelihood layer block by block, as in SequencePipeline.
    steps, activity_of = _split_activity_map(steps)
    receiver, extra = (template, ()) if activity_of is None else (activity_of, (activity_of,))
    statistics, start = None, 0
    for chunk, batch in _chunk_batches(part, receiver, steps, chunk_frames):
        stop = start + len(_lengths(chunk))
        chunk_statistics = template._fit_statistics(
            batch, None if labels is None else labels[start:stop], *extra
        )
        start = stop
        statistics = (
            chunk_statistics if statistics is None else add_statistics(statistics, chunk_statistics)
        )
    return statistics


def _chunk_batches(part, template, steps, chunk_frames):
    """Every chunk of a partition, and it through the fitted ``steps`` as a batch ``template``
    takes it."""
    for chunk in _chunks(part, chunk_frames):
        data = _through(chunk, steps)
        trusted = steps and isinstance(data, SequenceBatch)  # made by sksom's fitted steps
        yield chunk, (data if trusted else template._validate_sequences(data, reset=False))


def _applied_in_chunks(part, pipeline, method, chunk_frames):
    rows = [getattr(pipeline, method)(chunk) for chunk in _chunks(part, chunk_frames)]
    return np.concatenate(rows)
