"""The frame weights of benchmarks/pose_estimators.py --part weights."""

import numpy as np

from benchmarks.pose_estimators import (
    BoneDirections,
    _weighted_predictions,
    remove_in_runs,
    seen_weights,
)
from sksom.datasets import make_skeleton_actions
from sksom.pipelines import make_action_pipeline
from sksom.skeleton import SkeletonLayout


def test_seen_weights_are_shares_in_the_unit_interval():
    data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 2], random_state=0)
    damaged = remove_in_runs(data.sequences, 0.3, np.random.default_rng(0))
    for complete, sequence in zip(data.sequences, damaged, strict=True):
        joints = np.arange(1.0, sequence.shape[1] + 1)
        for radius, power in ((0, 1), (2, 1), (2, 2)):
            weights = seen_weights(sequence, joints, radius, power)
            assert weights.shape == (len(sequence),)
            assert np.all((weights >= 0) & (weights <= 1))
            np.testing.assert_array_equal(seen_weights(complete, joints, radius, power), 1.0)
        # A frame's own share: the weighted count of its joints seen.
        seen = ~np.isnan(sequence).any(axis=2)
        np.testing.assert_allclose(seen_weights(sequence, joints, 0), seen @ joints / joints.sum())


def test_weights_of_one_give_the_likelihood_layers_own_predictions():
    data = make_skeleton_actions(n_subjects=3, n_repetitions=2, actions=[1, 2, 13], random_state=0)
    pipe = make_action_pipeline(random_state=0, first_n_rows=6, first_n_columns=6)
    pipe.fit(data.sequences, data.target)
    activity = pipe[:-1].transform(data.sequences)
    ones = [np.ones(len(s)) for s in data.sequences]
    predicted = _weighted_predictions(
        pipe.named_steps["label"], activity, data.target, activity, ones, ones
    )
    np.testing.assert_array_equal(predicted, pipe.predict(data.sequences))


def test_bone_directions_ignore_the_images_scale_and_translation():
    arm = SkeletonLayout("arm", ["shoulder", "elbow", "hand"], [None, 0, 1], n_dims=2)
    rng = np.random.default_rng(0)
    seen = [rng.normal(size=(12, 3, 2))]
    moved = [4.0 * seen[0] + np.array([3.0, -2.0])]
    for in_plane in (False, True):
        step = BoneDirections(layout=arm, in_plane=in_plane)
        directions = step.fit_transform(seen)[0]
        # Equal to the rounding of a few operations on values of order one.
        np.testing.assert_allclose(step.fit_transform(moved)[0], directions, atol=1e-12)
        np.testing.assert_array_equal(directions[:, 0], 0.0)  # the root
        # A unit vector in space, or in the image beside the depth.
        unit = directions[:, 1:, :2] if in_plane else directions[:, 1:]
        np.testing.assert_allclose(np.linalg.norm(unit, axis=-1), 1.0, rtol=1e-12)
