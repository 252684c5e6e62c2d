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
