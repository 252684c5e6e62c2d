"""Work spread over a Dask cluster: partitions as sources, one task per partition, sums.

The helpers of :func:`sksom.maps.fit_distributed` and
:func:`sksom.pipelines.fit_pipeline_distributed`; dask and distributed (the
``distributed`` extra) are imported only when one of them is called.
"""

import numpy as np

__all__ = [
    "add_statistics",
    "dask_client",
    "map_partitions",
    "partition_sources",
    "reduce_partitions",
    "submit_partitions",
]


def dask_client(client):
    """``client``, or the Dask client of the current context."""
    if client is not None:
        return client
    from distributed import get_client

    try:
        return get_client()
    except ValueError as error:
        raise ValueError(
            "No Dask client: pass client=, or create a distributed.Client first."
        ) from error


def partition_sources(client, partitions):
    """The partitions as futures (kept on the workers) or delayed objects (out of core)."""
    from dask import is_dask_collection
    from distributed import Future

    partitions = list(partitions)
    if not partitions:
        raise ValueError("partitions is empty: there is nothing to train on.")
    sources = []
    for part in partitions:
        if isinstance(part, Future) or is_dask_collection(part):
            sources.append(part)
        else:
            # Wrapped, so that a list of sequences becomes one future, not one per sequence.
            sources.append(client.scatter([part], hash=False)[0])
    return sources


def submit_partitions(client, function, sources, *args):
    """Futures of ``function(part, *args)``, one task per source, each computed on a worker.

    A delayed source is computed anew for its task (a fresh key every call),
    so that nothing of it stays on the workers once the task's result is
    released.
    """
    from dask import delayed

    return client.compute([delayed(function, pure=False)(part, *args) for part in sources])


def map_partitions(client, function, sources, *args):
    """``function(part, *args)`` of every source, gathered in order."""
    return client.gather(submit_partitions(client, function, sources, *args))


def reduce_partitions(client, function, sources, *args):
    """The sum of ``function(part, *args)`` (a tuple of arrays) over the sources.

    The sums are added on the workers, pairwise in a fixed tree over the
    partitions' order (the same rounding every run), so that neither the
    client nor a worker holds one result per partition.
    """
    from dask import delayed

    level = [delayed(function, pure=False)(part, *args) for part in sources]
    while len(level) > 1:
        pairs = [level[i : i + 2] for i in range(0, len(level), 2)]
        level = [delayed(add_statistics, pure=False)(*pair) if len(pair) == 2 else pair[0]
                 for pair in pairs]  # fmt: skip
    return client.compute(level[0]).result()


def add_statistics(first, second):
    """The element-wise sum of two tuples of statistics (new arrays)."""
    return tuple(np.add(a, b) for a, b in zip(first, second))
