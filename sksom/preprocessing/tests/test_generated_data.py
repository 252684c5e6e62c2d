"""Invariance properties of the preprocessing layer on sksom's generated actions."""

import numpy as np
import pytest

from sksom.datasets import make_skeleton_actions
from sksom.preprocessing import EgoCentricTransformer, LinkScaler

from ._bodies import MSR, moved, random_rigid_motion
from .test_common import full_chain


@pytest.fixture(scope="module")
def generated():
    return make_skeleton_actions(
        n_subjects=2, n_repetitions=1, actions=[1, 13, 16], lost_tracking=1.0, random_state=0
    )


@pytest.mark.parametrize("options", [{}, {"method": "thesis"}, {"per_sequence": True}])
def test_ego_frame_ignores_where_the_camera_stands(generated, options):
    sequences = generated.sequences
    ego = EgoCentricTransformer(**options).fit(sequences)
    expected = ego.transform(sequences)
    result = ego.transform(moved(sequences, *random_rigid_motion(np.random.default_rng(1))))
    for a, b in zip(result, expected):
        np.testing.assert_allclose(a, b, atol=1e-9)


def test_link_scaling_removes_the_actor_size(generated):
    sequences = generated.sequences
    scaler = LinkScaler().fit(sequences)
    root = MSR.root
    smaller = [s[:, [root]] + 0.8 * (s - s[:, [root]]) for s in sequences]
    for a, b in zip(scaler.transform(smaller), scaler.transform(sequences)):
        np.testing.assert_allclose(a, b, atol=1e-9)


def test_whole_chain_is_finite_on_generated_data_with_lost_tracking(generated):
    assert generated.lost_frames.sum() > 0
    out = full_chain().fit_transform(generated.sequences)
    assert all(np.isfinite(s).all() for s in out)
