"""Fixtures shared by the test modules under ``sksom/``."""

import pytest


@pytest.fixture(scope="module")
def client():
    """A Dask client of a LocalCluster of two single-threaded worker processes."""
    distributed = pytest.importorskip(
        "distributed", reason="the 'distributed' extra (dask[distributed]) is not installed"
    )
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        yield client
