import numpy as np
import pytest

from sksom.preprocessing import LostTrackingInterpolator

from ._bodies import waving_sequences


def test_lost_frames_are_interpolated_linearly_within_their_sequence():
    line = np.arange(6.0)[:, None, None] * np.ones((1, 20, 3)) + 1.0
    damaged = line.copy()
    damaged[[1, 2]] = 0.0
    damaged[4, 3, 1] = np.nan
    out = LostTrackingInterpolator().fit_transform([damaged])[0]
    np.testing.assert_allclose(out, line)
    assert np.isnan(damaged[4, 3, 1]), "the input must not be modified"


def test_sequence_ends_copy_the_nearest_good_frame_of_the_same_sequence():
    first = np.full((3, 2), 7.0)
    second = np.array([[0.0, 0.0], [np.inf, 1.0], [2.0, 3.0], [4.0, 5.0], [0.0, 0.0]])
    out = LostTrackingInterpolator().fit_transform([first, second])
    np.testing.assert_allclose(out[1], [[2, 3], [2, 3], [2, 3], [4, 5], [4, 5]])
    np.testing.assert_allclose(out[0], first)


def test_nearest_method_copies_the_closer_good_frame():
    seq = np.array([[0.0], [1.0], [np.nan], [np.nan], [np.nan], [5.0]])
    out = LostTrackingInterpolator(method="nearest").fit_transform([seq])[0]
    np.testing.assert_allclose(out.ravel(), [1, 1, 1, 1, 5, 5])


def test_good_sequences_pass_unchanged():
    sequences = waving_sequences(2)
    for seq, out in zip(sequences, LostTrackingInterpolator().fit_transform(sequences)):
        np.testing.assert_array_equal(out, seq)


def test_a_sequence_without_good_frames_is_named():
    sequences = waving_sequences(3)
    sequences[1] = np.zeros_like(sequences[1])
    with pytest.raises(ValueError, match=r"sequence\(s\) 1 have no good frame"):
        LostTrackingInterpolator().fit_transform(sequences)


def test_the_cubic_fill_leaves_a_gap_with_the_velocity_of_the_track():
    """No kink where the fill meets the track (a straight line has one: an acceleration spike)."""
    track = 2 + np.sin(np.arange(24.0) / 3)[:, None]  # no all-zero (lost) frame
    damaged = track.copy()
    damaged[8:14] = np.nan
    cubic = LostTrackingInterpolator().fit_transform([damaged])[0]
    linear = LostTrackingInterpolator(method="linear").fit_transform([damaged])[0]
    own = np.abs(np.diff(track[:, 0], 2)).max()  # the track's largest second difference
    assert np.abs(np.diff(cubic[:, 0], 2)).max() <= 1.5 * own
    assert np.abs(np.diff(linear[:, 0], 2)).max() > 2 * own
    assert np.abs(cubic - track).max() < np.abs(linear - track).max()


def test_the_cubic_fill_is_linear_without_frames_beyond_the_gap():
    """A gap next to a sequence's end has no velocity there: its own slope stands in."""
    seq = np.array([[1.0], [np.nan], [np.nan], [4.0]])
    np.testing.assert_allclose(
        LostTrackingInterpolator().fit_transform([seq])[0].ravel(), [1, 2, 3, 4]
    )
