"""The default hierarchy fitted and applied on a LocalCluster of two worker processes."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from sklearn.base import clone

from sksom.datasets import load_sequences, make_skeleton_actions, save_sequences
from sksom.maps import SOMTransformer
from sksom.pipelines import (
    fit_pipeline_distributed,
    make_action_pipeline,
    make_svm_baseline,
    predict_pipeline_distributed,
)


@pytest.fixture(scope="module")
def data():
    return make_skeleton_actions(n_subjects=3, n_repetitions=1, random_state=0)


def _default(**params):
    """The default hierarchy on a small map, with chunks of a few sequences.

    Its map in float64 unless ``params`` say otherwise: then the cluster's fit equals the
    local one to 1e-10.
    """
    pipe = make_action_pipeline(first_n_rows=6, first_n_columns=5, random_state=0)
    return pipe.set_params(chunk_frames=300, **{"first__dtype": "float64", **params})


def _split(values, ends=(15, 40)):
    return [values[: ends[0]], values[ends[0] : ends[1]], values[ends[1] :]]


def _assert_same_fit(on_cluster, local, rtol):
    for name, attribute in [
        ("links", "lengths_"), ("first", "weights_"), ("label", "unit_probabilities_"),
        ("label", "class_log_prior_"),
    ]:  # fmt: skip
        assert_allclose(
            getattr(on_cluster.named_steps[name], attribute),
            getattr(local.named_steps[name], attribute),
            rtol=rtol, atol=rtol, err_msg=name,
        )  # fmt: skip
    assert_array_equal(
        on_cluster.named_steps["label"].classes_, local.named_steps["label"].classes_
    )
    # The default's projection, from the summed moments: the local PCA's to rounding.
    projections = [pipe.named_steps["project"].estimator_ for pipe in (on_cluster, local)]
    for attribute in ("mean_", "components_", "explained_variance_", "noise_variance_"):
        assert_allclose(
            *(getattr(pca, attribute) for pca in projections), rtol=rtol, atol=rtol,
            err_msg=attribute,
        )  # fmt: skip
    assert projections[0].n_samples_ == projections[1].n_samples_


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_default_hierarchy_on_the_cluster_equals_the_local_fit(client, data, dtype):
    params = {"first__dtype": dtype, "first__frame_stride": 2}
    on_cluster = fit_pipeline_distributed(
        _default(**params), _split(data.sequences), _split(data.target), client=client
    )
    local = _default(**params).fit(data.sequences, data.target)
    rtol = 1e-10 if dtype == "float64" else 1e-4
    _assert_same_fit(on_cluster, local, rtol=rtol)
    for method in ("predict", "predict_proba"):
        futures = predict_pipeline_distributed(
            on_cluster, _split(data.sequences), method=method, client=client
        )
        assert_allclose(
            np.concatenate(client.gather(futures)), getattr(local, method)(data.sequences),
            rtol=rtol,
        )  # fmt: skip


def test_the_pose_model_on_the_cluster_equals_the_local_fit(client):
    # Joints missing in runs: the cleaning step's pose model is a sum over the partitions.
    from sksom.preprocessing.tests.test_pose_model import (
        _skeleton_actions_with_missing_joints,
        assert_same_pose_model,
    )

    X, y = _skeleton_actions_with_missing_joints()
    parts, targets = _split(X, ends=(5, 9)), _split(y, ends=(5, 9))
    params = {"clean__pose_model": "blend", "first__frame_stride": 2}
    on_cluster = fit_pipeline_distributed(_default(**params), parts, targets, client=client)
    local = _default(**params).fit(X, y)
    assert_same_pose_model(
        on_cluster.named_steps["clean"], local.named_steps["clean"], sum(map(len, X))
    )
    _assert_same_fit(on_cluster, local, rtol=1e-10)


def test_class_prior_on_the_cluster_equals_the_local_fit(client, data):
    X, y = data.sequences[:-2], data.target[:-2]  # classes of unequal shares
    params = {"label__fit_prior": True}
    on_cluster = fit_pipeline_distributed(_default(**params), _split(X), _split(y), client=client)
    local = _default(**params).fit(X, y)
    _assert_same_fit(on_cluster, local, rtol=1e-10)
    assert np.ptp(local.named_steps["label"].class_log_prior_) > 0


def _read_sequences(path):
    return load_sequences(path).sequences


def test_files_read_by_the_workers_out_of_core(client, data, tmp_path):
    from dask import delayed

    paths = [str(tmp_path / f"part{i}.npz") for i in range(3)]
    for path, sequences, target in zip(paths, _split(data.sequences), _split(data.target)):
        save_sequences(path, sequences, target, dtype="float64")
    readers = [delayed(_read_sequences, pure=False)(path) for path in paths]
    targets = [load_sequences(path).target for path in paths]
    on_cluster = fit_pipeline_distributed(
        _default(), readers, targets, client=client, scratch=str(tmp_path)
    )
    _assert_same_fit(on_cluster, _default().fit(data.sequences, data.target), rtol=1e-10)
    assert sum(client.run(lambda dask_worker: len(dask_worker.data)).values()) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["part0.npz", "part1.npz", "part2.npz"]


def test_bad_input_errors(client, data):
    parts, targets = _split(data.sequences), _split(data.target)
    with pytest.raises(ValueError, match="2 label arrays for 3 partitions"):
        fit_pipeline_distributed(_default(), parts, targets[:2], client=client)
    with pytest.raises(ValueError, match="Partition 1 has 25 sequences but 24 labels"):
        fit_pipeline_distributed(
            _default(), parts, [targets[0], targets[1][:-1], targets[2]], client=client
        )
    with pytest.raises(ValueError, match="needs y"):
        fit_pipeline_distributed(_default(), parts, client=client)
    with pytest.raises(TypeError, match="Step 'scale' .* has no distributed fit"):
        fit_pipeline_distributed(make_svm_baseline(), parts, targets, client=client)
    with pytest.raises(TypeError, match="fits a Pipeline"):
        fit_pipeline_distributed(SOMTransformer(algorithm="batch"), parts, client=client)
    with pytest.raises(ValueError, match="method must be one of"):
        predict_pipeline_distributed(_default(), parts, method="score", client=client)


def test_sequences_round_trip_through_a_file(data, tmp_path):
    path = tmp_path / "part.npz"
    save_sequences(path, data.sequences, data.target, subject=data.subject)
    back = load_sequences(path)
    assert [len(s) for s in back.sequences] == [len(s) for s in data.sequences]
    assert back.sequences[3].dtype == np.float32
    assert_allclose(back.sequences[3], data.sequences[3], rtol=1e-6)
    assert_array_equal(back.target, data.target)
    assert_array_equal(back.subject, data.subject)
    with pytest.raises(ValueError, match="target must have one value per sequence"):
        save_sequences(path, data.sequences, data.target[:-1])
    save_sequences(path, data.sequences[:2])
    assert load_sequences(path).target is None


def test_ntu_files_as_out_of_core_partitions(client, tmp_path):
    from dask import delayed

    from sksom.datasets import NTUSkeletons, parse_ntu_name, write_ntu_skeleton

    rng = np.random.default_rng(0)
    files = []
    for index in range(12):
        name = f"S001C001P{index % 3 + 1:03d}R001A{index % 2 + 1:03d}.skeleton"
        files.append(str(tmp_path / f"{index:02d}" / name))
        (tmp_path / f"{index:02d}").mkdir()
        body = rng.normal(size=(25, 3)) + rng.normal(scale=0.05, size=(8 + index, 1, 25, 3))
        write_ntu_skeleton(files[-1], body)
    skeletons = NTUSkeletons(files)
    labels = np.array([parse_ntu_name(f)["action"] for f in files])
    # Lazy collections of files, listed (read) on a worker for every pass.
    readers = [delayed(list, pure=False)(skeletons[i : i + 4]) for i in (0, 4, 8)]
    targets = [labels[i : i + 4] for i in (0, 4, 8)]
    pipe = make_action_pipeline(layout="kinect_v2", first_n_rows=4, first_n_columns=4,
                                random_state=0).set_params(first__dtype="float64")  # fmt: skip
    on_cluster = fit_pipeline_distributed(clone(pipe), readers, targets, client=client)
    local = clone(pipe).fit(list(skeletons), labels)
    _assert_same_fit(on_cluster, local, rtol=1e-10)
