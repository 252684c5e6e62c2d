import numpy as np
import pytest
from sklearn.decomposition import PCA
from sklearn.preprocessing import StandardScaler

from sksom.preprocessing import FrameFlattener, FrameWise

from ._bodies import waving_sequences


def test_fits_the_clone_on_all_training_frames_and_maps_every_frame():
    sequences = waving_sequences(3)
    scaler = StandardScaler()
    framewise = FrameWise(scaler).fit(sequences)
    assert not hasattr(scaler, "mean_"), "the given estimator must stay unfitted"
    frames = np.concatenate(sequences).reshape(-1, 60)
    reference = StandardScaler().fit(frames)
    np.testing.assert_allclose(framewise.estimator_.mean_, reference.mean_)
    for seq, out in zip(sequences, framewise.transform(sequences)):
        np.testing.assert_allclose(out, reference.transform(seq.reshape(len(seq), -1)))


def test_feature_names_come_from_the_inner_estimator():
    sequences = waving_sequences(3, min_frames=8)
    pca = FrameWise(PCA(n_components=2)).fit(sequences)
    assert pca.get_feature_names_out().tolist() == ["pca0", "pca1"]
    assert pca.transform(sequences)[0].shape == (len(sequences[0]), 2)
    names = FrameFlattener(layout="msr_action3d").fit(sequences).get_feature_names_out()
    scaled = FrameWise(StandardScaler()).fit([s.reshape(len(s), -1) for s in sequences])
    assert scaled.get_feature_names_out(names).tolist() == names.tolist()


def test_nan_is_passed_to_an_estimator_that_allows_it():
    seq = np.array([[1.0, np.nan], [3.0, 2.0], [5.0, 4.0]])
    out = FrameWise(StandardScaler()).fit_transform([seq])[0]
    assert np.isnan(out[0, 1]) and np.isfinite(out[1:]).all()
    with pytest.raises(ValueError, match="Sequence 0 contains NaN"):
        FrameWise(PCA(n_components=1)).fit([seq])


@pytest.mark.parametrize("whiten", [False, True])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_a_pca_inside_projects_as_its_own_transform(whiten, dtype):
    """FrameWise projects with the PCA's formula itself (skipping sklearn's second check
    of validated frames): the values and dtype of ``PCA.transform``."""
    sequences = [s.astype(dtype) for s in waving_sequences(4, min_frames=6)]
    framewise = FrameWise(PCA(n_components=5, whiten=whiten)).fit(sequences)
    for seq, out in zip(sequences, framewise.transform(sequences)):
        expected = framewise.estimator_.transform(seq.reshape(len(seq), -1))
        assert out.dtype == expected.dtype
        tolerance = 1e-12 if dtype == np.float64 else 1e-4  # float32 products, cancelling
        np.testing.assert_allclose(out, expected, rtol=tolerance, atol=tolerance)


def _parts_fit(step, parts):
    """``step`` fitted from the moments of ``parts`` summed, as SequencePipeline fits it."""
    from sksom.utils import as_sequence_batch

    batches = [as_sequence_batch(part) for part in parts]
    step._validate_sequences(parts[0], reset=True)
    statistics = [step._fit_statistics(batch) for batch in batches]
    step._fit_from_statistics(tuple(map(sum, zip(*statistics))))
    return step


@pytest.mark.parametrize("whiten", [False, True])
def test_a_covariance_pca_from_summed_moments_equals_pca_on_all_frames(whiten):
    rng = np.random.default_rng(0)
    mixing = rng.normal(size=(6, 6))
    sequences = [rng.normal(size=(n, 6)) @ mixing + 3.0 for n in (40, 1, 17, 25)]
    pca = PCA(4, svd_solver="covariance_eigh", whiten=whiten)
    whole = FrameWise(pca).fit(sequences)
    parts = _parts_fit(FrameWise(pca), [sequences[:2], sequences[2:3], sequences[3:]])
    for attribute in ("mean_", "components_", "explained_variance_", "singular_values_"):
        np.testing.assert_allclose(
            getattr(parts.estimator_, attribute), getattr(whole.estimator_, attribute),
            rtol=1e-9, atol=1e-12, err_msg=attribute,
        )  # fmt: skip
    assert parts.estimator_.n_samples_ == whole.estimator_.n_samples_ == 83
    for a, b in zip(parts.transform(sequences), whole.transform(sequences)):
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-10)


def test_only_a_covariance_pca_is_fitted_from_moments():
    assert hasattr(FrameWise(PCA(3, svd_solver="covariance_eigh")), "_fit_statistics")
    for other in (PCA(3), PCA(0.9, svd_solver="covariance_eigh"), StandardScaler()):
        assert not hasattr(FrameWise(other), "_fit_statistics")


def test_moments_of_too_few_frames_keep_the_components_they_allow():
    sequences = [np.random.default_rng(1).normal(size=(3, 5))]
    with pytest.warns(UserWarning, match="at most 3 components"):
        step = _parts_fit(FrameWise(PCA(4, svd_solver="covariance_eigh")), [sequences])
    assert step.estimator_.components_.shape == (3, 5)
