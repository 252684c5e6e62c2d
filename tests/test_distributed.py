"""Scale-out for real: cross-validation of the hierarchy on a Dask cluster of worker processes."""

import numpy as np
import pytest
from joblib import parallel_config
from sklearn.model_selection import GroupKFold, cross_val_score

from sksom.datasets import make_skeleton_actions
from sksom.pipelines._testing import small_action_pipeline

distributed = pytest.importorskip(
    "distributed", reason="the 'distributed' extra (dask[distributed]) is not installed"
)


def test_hierarchy_cross_validates_under_joblibs_dask_backend():
    data = make_skeleton_actions(n_subjects=4, n_repetitions=2, random_state=0)
    pipe = small_action_pipeline(8, 6)
    pipe.set_params(label__max_iter=50)
    args = (pipe, data.sequences, data.target)
    kwargs = dict(groups=data.subject, cv=GroupKFold(2))
    local = cross_val_score(*args, **kwargs)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        with distributed.get_task_stream(client) as stream, parallel_config(backend="dask"):
            on_cluster = cross_val_score(*args, n_jobs=2, **kwargs)
    assert len(stream.data) > 0, "no task ran on the cluster's workers"
    np.testing.assert_allclose(on_cluster, local)
