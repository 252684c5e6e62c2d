"""Properties of the preprocessing layer on the real MSR-Action3D skeletons."""

import numpy as np
import pytest

from sksom.preprocessing import EgoCentricTransformer, LinkScaler, LostTrackingInterpolator
from sksom.utils import lost_frame_mask
from sksom.utils._testing import needs_data_set

from ._bodies import MSR, moved, random_rigid_motion
from .test_common import full_chain

pytestmark = needs_data_set("msr_action3d")


@pytest.fixture(scope="module")
def bend_with_lost_frames():
    from sksom.datasets import load_msr_action3d

    return load_msr_action3d(actions=[13], lost_tracking="keep")


@pytest.fixture(scope="module")
def clean_sequences(bend_with_lost_frames):
    return LostTrackingInterpolator().fit_transform(bend_with_lost_frames.sequences)


def test_cleaner_repairs_every_lost_frame_and_keeps_the_good_ones(
    bend_with_lost_frames, clean_sequences
):
    assert bend_with_lost_frames.lost_frames.sum() > 0
    for raw, clean in zip(bend_with_lost_frames.sequences, clean_sequences):
        lost = lost_frame_mask(raw)
        assert not lost_frame_mask(clean).any()
        np.testing.assert_array_equal(clean[~lost], raw[~lost])


@pytest.mark.parametrize("per_sequence", [False, True])
@pytest.mark.parametrize("method", ["robust", "thesis"])
def test_ego_frame_is_invariant_to_sensor_placement(clean_sequences, method, per_sequence):
    rng = np.random.default_rng(0)
    ego = EgoCentricTransformer(method=method, per_sequence=per_sequence).fit(clean_sequences)
    expected = ego.transform(clean_sequences)
    result = ego.transform(moved(clean_sequences, *random_rigid_motion(rng)))
    for a, b in zip(result, expected):
        np.testing.assert_allclose(a, b, atol=1e-9)
    frames = np.concatenate(expected)
    hips = frames[:, MSR.index("left_hip")] - frames[:, MSR.index("right_hip")]
    if per_sequence:
        # One frame per sequence: the hips lie along Y on average over each sequence.
        starts = np.cumsum([len(e) for e in expected])[:-1]
        mean_hips = np.stack([h.mean(axis=0) for h in np.split(hips, starts)])
        np.testing.assert_allclose(mean_hips[:, [0, 2]], 0, atol=1e-9)
    else:
        np.testing.assert_allclose(hips[:, [0, 2]], 0, atol=1e-9)


def test_link_scaler_maps_scaled_real_bodies_to_the_same_output(clean_sequences):
    scaler = LinkScaler().fit(clean_sequences)
    root = MSR.root
    for seq, out in zip(clean_sequences[:5], scaler.transform(clean_sequences[:5])):
        bigger = seq[:, [root]] + 1.3 * (seq - seq[:, [root]])
        np.testing.assert_allclose(scaler.transform([bigger])[0], out, atol=1e-9)


def test_whole_chain_gives_finite_standardised_features(bend_with_lost_frames):
    out = full_chain().fit_transform(bend_with_lost_frames.sequences)
    flat = np.concatenate(out)
    assert np.isfinite(flat).all()
    np.testing.assert_allclose(flat.mean(axis=0), 0, atol=1e-9)
