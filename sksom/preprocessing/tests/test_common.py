"""Behaviour every preprocessing transformer shares: containers, copies, pickling, pipelines."""

import pickle

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from sksom import preprocessing as pre
from sksom.utils import pad_sequences

from ._bodies import waving_sequences

TRANSFORMERS = [
    pre.LostTrackingInterpolator(),
    pre.LostTrackingInterpolator(pose_model="blend"),
    pre.EgoCentricTransformer(),
    pre.EgoCentricTransformer(method="thesis", per_sequence=True),
    pre.LinkScaler(),
    pre.JointSelector(n_joints=5),
    pre.JointSelector(joints="arms"),
    pre.DynamicsAugmenter(),
    pre.DynamicsAugmenter(window_length=5, scheme="backward", frame_rate=15.0),
    pre.FrameFlattener(),
    pre.FrameWise(StandardScaler()),
    pre.RelativeJointPositions(),
    pre.RelativeJointPositions(kind="distance", layout="msr_action3d"),
    pre.MovingPoseDescriptor(layout="msr_action3d"),
    pre.MovingPoseDescriptor(sigma=None, origin="centroid"),
]


def _id(estimator):
    return repr(estimator).replace("\n", "").replace(" ", "")


@pytest.fixture
def sequences():
    return waving_sequences(4, seed=3, min_frames=4, max_frames=9)


@pytest.mark.parametrize("transformer", TRANSFORMERS, ids=_id)
def test_list_and_padded_input_give_the_same_output(transformer, sequences):
    from_list = clone(transformer).fit(sequences).transform(sequences)
    padded = pad_sequences(sequences)
    from_padded = clone(transformer).fit(padded).transform(padded)
    assert isinstance(from_list, list) and isinstance(from_padded, np.ndarray)
    assert from_padded.shape[:2] == padded.shape[:2]
    for i, seq in enumerate(from_list):
        np.testing.assert_allclose(from_padded[i, : len(seq)], seq)
        assert np.isnan(from_padded[i, len(seq) :]).all()


@pytest.mark.parametrize("transformer", TRANSFORMERS, ids=_id)
def test_input_is_never_modified(transformer, sequences):
    copies = [s.copy() for s in sequences]
    outputs = clone(transformer).fit(sequences).transform(sequences)
    for before, after, out in zip(copies, sequences, outputs):
        np.testing.assert_array_equal(before, after)
        assert not np.shares_memory(out, after)


@pytest.mark.parametrize("transformer", TRANSFORMERS, ids=_id)
def test_pickled_transformer_gives_the_same_output(transformer, sequences):
    fitted = clone(transformer).fit(sequences)
    restored = pickle.loads(pickle.dumps(fitted))
    for a, b in zip(fitted.transform(sequences), restored.transform(sequences)):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("transformer", TRANSFORMERS, ids=_id)
def test_feature_names_match_the_output_size(transformer, sequences):
    fitted = clone(transformer).fit(sequences)
    out = fitted.transform(sequences)[0]
    names = fitted.get_feature_names_out()
    assert len(names) == out[0].size == len(set(names))


@pytest.mark.parametrize("transformer", TRANSFORMERS, ids=_id)
def test_float32_stays_float32(transformer, sequences):
    sequences32 = [s.astype(np.float32) for s in sequences]
    out = clone(transformer).fit(sequences32).transform(sequences32)
    assert all(s.dtype == np.float32 for s in out)


def full_chain():
    return make_pipeline(
        pre.LostTrackingInterpolator(),
        pre.EgoCentricTransformer(),
        pre.LinkScaler(),
        pre.JointSelector(joints="left_arm"),
        pre.DynamicsAugmenter(orders=(0, 1)),
        pre.FrameFlattener(),
        pre.FrameWise(StandardScaler()),
    )


def test_the_whole_chain_runs_in_a_pipeline_with_readable_names(sequences):
    damaged = [s.copy() for s in sequences]
    damaged[0][1] = 0.0
    chain = full_chain().fit(damaged)
    out = chain.transform(damaged)
    assert [s.shape for s in out] == [(len(s), 24) for s in sequences]
    assert all(np.isfinite(s).all() for s in out)
    names = chain.get_feature_names_out()
    assert names[:6].tolist() == [f"left_shoulder_{q}" for q in ("x", "y", "z", "vx", "vy", "vz")]
    assert names[-1] == "left_hand_vz"
    flat = np.concatenate(out)
    np.testing.assert_allclose(flat.mean(axis=0), 0, atol=1e-9)


def test_the_chain_learns_nothing_from_the_data_it_transforms(sequences):
    chain = full_chain().fit(sequences[:2])
    before = [s.copy() for s in chain.transform(sequences[:2])]
    chain.transform(sequences[2:])
    for a, b in zip(before, chain.transform(sequences[:2])):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("transformer", TRANSFORMERS, ids=_id)
def test_fit_returns_self_records_the_frame_shape_and_refits_the_same(transformer, sequences):
    estimator = clone(transformer)
    assert estimator.fit(sequences) is estimator
    assert estimator.n_features_in_ == 60 and estimator.frame_shape_in_ == (20, 3)
    first = estimator.transform(sequences)
    second = estimator.fit(sequences).transform(sequences)
    for a, b in zip(first, second):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize(
    "transformer", [pre.EgoCentricTransformer(), pre.LinkScaler(), pre.JointSelector()], ids=_id
)
def test_skeleton_steps_name_a_layout_that_does_not_fit(transformer, sequences):
    with pytest.raises(ValueError, match="frames have 15 joints but layout 'msr_action3d'"):
        clone(transformer).fit([s[:, :15] for s in sequences])
    with pytest.raises(ValueError, match="Unknown skeleton layout 'msr3d'"):
        clone(transformer).set_params(layout="msr3d").fit(sequences)


def test_flattened_output_is_never_a_view_of_the_input(sequences):
    # Equal-length sequences as one padded array: the validated frames are the array itself.
    n = min(len(s) for s in sequences)
    padded = np.stack([s[:n] for s in sequences])
    for X in (padded, [s[:n] for s in sequences]):
        out = pre.FrameFlattener().fit(X).transform(X)
        assert not any(np.shares_memory(o, x) for o in out for x in X)
        np.testing.assert_array_equal(np.asarray(out), np.asarray(X).reshape(len(X), n, -1))
