import numpy as np
import pytest

from sksom.features import TemporalPyramid
from sksom.utils import pad_sequences


def test_linear_motion_has_segment_midpoint_means_and_constant_velocity():
    rng = np.random.default_rng(0)
    start, stop = rng.normal(size=(2, 3))
    motion = start + np.linspace(0, 1, 23)[:, None] * (stop - start)
    out = TemporalPyramid(levels=3).fit_transform([motion]).reshape(-1, 2, 3)
    centres = np.concatenate([[0.5], [0.25, 0.75], [0.125, 0.375, 0.625, 0.875]])
    np.testing.assert_allclose(out[:, 0], start + centres[:, None] * (stop - start))
    np.testing.assert_allclose(out[:, 1], np.tile(stop - start, (7, 1)))


def test_sequences_shorter_than_the_finest_level_still_work():
    out = TemporalPyramid(levels=4).fit_transform([np.array([[0.0], [1.0]]), np.array([[2.0]])])
    assert out.shape == (2, 2 * 15) and np.isfinite(out).all()
    np.testing.assert_allclose(out[1, 1::2], 0.0)  # a single frame does not move


def test_the_vector_does_not_depend_on_the_sampling_rate():
    slow = np.sin(np.linspace(0, 3, 300))[:, None]
    fast = np.sin(np.linspace(0, 3, 60))[:, None]
    out = TemporalPyramid(levels=3).fit_transform([slow, fast])
    np.testing.assert_allclose(out[0], out[1], atol=5e-3)


def test_list_and_padded_agree_and_names_match_the_output():
    rng = np.random.default_rng(1)
    seqs = [rng.normal(size=(t, 2)) for t in (3, 10)]
    pyramid = TemporalPyramid(levels=2).fit(seqs)
    np.testing.assert_array_equal(pyramid.transform(seqs), pyramid.transform(pad_sequences(seqs)))
    names = pyramid.get_feature_names_out(["a", "b"])
    assert len(names) == pyramid.transform(seqs).shape[1]
    assert names[:4].tolist() == ["l0s0_mean_a", "l0s0_mean_b", "l0s0_vel_a", "l0s0_vel_b"]
    with pytest.raises(ValueError, match="levels"):
        TemporalPyramid(levels=0).fit(seqs)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_overlapping_windows_are_the_pyramids_of_their_frames(dtype):
    """Every prefix of a stream at once (a sparse matrix), or a few at a time (a dense
    one on the frames they read), equals the pyramid of that prefix as a sequence."""
    frames = np.random.default_rng(0).normal(size=(40, 3)).astype(dtype)
    pyramid = TemporalPyramid(levels=3).fit([frames])
    lengths = np.arange(1, 41)
    every_prefix = pyramid.encode_windows(frames, np.zeros(40, dtype=np.int64), lengths)
    one_by_one = np.concatenate(
        [pyramid.encode_windows(frames, np.array([0]), np.array([n])) for n in lengths]
    )
    expected = pyramid.transform([frames[:n] for n in lengths])
    tolerance = 1e-5 if dtype == np.float32 else 1e-12
    assert every_prefix.dtype == one_by_one.dtype == dtype
    np.testing.assert_allclose(every_prefix, expected, rtol=tolerance, atol=tolerance)
    np.testing.assert_allclose(one_by_one, expected, rtol=tolerance, atol=tolerance)
