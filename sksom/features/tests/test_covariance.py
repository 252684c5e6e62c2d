import numpy as np
import pytest
from scipy.stats import special_ortho_group

from sksom.features import CovarianceDescriptor
from sksom.features._covariance import _frame_bounds, _windows
from sksom.utils import pad_sequences
from sksom.utils._testing import gamma


def _random_sequences(rng, n=5, n_features=4):
    return [rng.normal(size=(int(rng.integers(2, 40)), n_features)) for _ in range(n)]


@pytest.mark.parametrize(("levels", "overlap", "n_windows"), [(1, True, 1), (3, True, 11),
                                                              (3, False, 7)])  # fmt: skip
def test_output_size_names_and_list_equals_padded(levels, overlap, n_windows):
    rng = np.random.default_rng(0)
    X = _random_sequences(rng)
    cov = CovarianceDescriptor(levels=levels, overlap=overlap).fit(X)
    out = cov.transform(X)
    assert out.shape == (5, n_windows * 4 * 5 // 2)
    assert len(set(cov.get_feature_names_out())) == out.shape[1]
    np.testing.assert_allclose(out, cov.transform(pad_sequences(X)))


def test_whole_sequence_window_is_numpys_covariance():
    rng = np.random.default_rng(1)
    x = rng.normal(size=(23, 3))
    out = CovarianceDescriptor(levels=1).fit_transform([x])[0]
    np.testing.assert_allclose(out, np.cov(x, rowvar=False)[np.triu_indices(3)])


def test_translation_changes_nothing_and_a_rotation_turns_the_matrices():
    rng = np.random.default_rng(2)
    x = rng.normal(size=(30, 3))
    rotation = special_ortho_group.rvs(3, random_state=3)
    cov = CovarianceDescriptor(levels=2).fit([x])
    base, moved, turned = cov.transform([x, x + [5.0, -2.0, 1.0], x @ rotation.T])
    # Shifting every frame leaves each window's covariance unchanged, to the rounding of
    # sums of 30 products of centred coordinates (the shifted ones below 8 in size).
    bound = 4 * gamma(len(x), np.float64) * (np.abs(x).max() + 5.0) ** 2
    np.testing.assert_allclose(moved, base, rtol=0, atol=bound)
    # A rotation R maps every covariance C to R C R^T: same trace, same eigenvalues.
    upper = np.triu_indices(3)
    for w in range(3):
        full = np.zeros((2, 3, 3))
        full[:, upper[0], upper[1]] = np.stack([base, turned])[:, w * 6 : (w + 1) * 6]
        full = full + np.triu(full, 1).transpose(0, 2, 1)
        # Rotating and decomposing are backward stable: a few ulps of the largest entry.
        eig_bound = 20 * gamma(3 * 3, np.float64) * np.abs(full).max()
        np.testing.assert_allclose(*np.linalg.eigvalsh(full), rtol=0, atol=eig_bound)


def test_windows_say_when_features_move_together():
    # Two features that move together in the first half and against each other in the
    # second: the whole sequence's covariance is near zero, the halves' are not.
    t = np.linspace(-1.0, 1.0, 40)
    a = np.concatenate([t[:20], t[:20]])
    b = np.concatenate([t[:20], -t[:20]])
    out = CovarianceDescriptor(levels=2, overlap=False).fit_transform([np.c_[a, b]])[0]
    whole, first, second = out.reshape(3, 3)[:, 1]  # cov(a, b) per window
    assert abs(whole) < 0.1 * first and first > 0 > second


def test_windows_cover_the_sequence_with_at_least_two_frames():
    for levels, overlap in [(3, True), (4, False)]:
        windows = _windows(levels, overlap)
        assert windows[0] == (0.0, 1.0) and max(end for _, end in windows) == 1.0
        for n_frames in (2, 3, 7, 100):
            for begin, stop in _frame_bounds(windows, n_frames):
                assert begin >= 0 and stop <= n_frames and stop - begin >= 2
