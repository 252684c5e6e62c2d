"""The sequence contract works unchanged with sklearn's composition and model-selection tools."""

import pickle

import numpy as np
import pytest
from joblib import Parallel, delayed
from sklearn.base import clone
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import GridSearchCV, GroupKFold, cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from sksom.features import TemporalResampler
from sksom.utils import pad_sequences


def _two_motions(n_per_class=20, seed=0):
    """Noisy sine vs. ramp trajectories of random lengths, four subjects."""
    rng = np.random.default_rng(seed)
    sequences, target = [], []
    for label in (0, 1):
        for _ in range(n_per_class):
            time = np.linspace(0, 1, rng.integers(8, 30))
            base = np.sin(2 * np.pi * time) if label == 0 else 2 * time - 1
            frames = base[:, None] * np.array([1.0, 0.5, -0.3]) + rng.normal(0, 0.3, (len(time), 3))
            sequences.append(frames)
            target.append(label)
    groups = np.tile(np.arange(4), n_per_class // 2)
    return sequences, np.array(target), groups


def _pipeline():
    return make_pipeline(TemporalResampler(n_frames=8), StandardScaler(), LogisticRegression())


def test_pipeline_on_list_and_padded_sequences_gives_the_same_predictions():
    X, y, _ = _two_motions()
    from_list = _pipeline().fit(X, y).predict(X)
    from_padded = _pipeline().fit(pad_sequences(X), y).predict(pad_sequences(X))
    np.testing.assert_array_equal(from_list, from_padded)
    assert np.mean(from_list == y) > 0.9


@pytest.mark.parametrize("n_jobs", [1, 2])
def test_cross_val_score_with_a_group_splitter(n_jobs):
    X, y, groups = _two_motions()
    scores = cross_val_score(_pipeline(), X, y, groups=groups, cv=GroupKFold(4), n_jobs=n_jobs)
    assert scores.shape == (4,) and scores.mean() > 0.8
    padded = cross_val_score(_pipeline(), pad_sequences(X), y, groups=groups, cv=GroupKFold(4))
    np.testing.assert_allclose(scores, padded)


def test_grid_search_tunes_sequence_stage_parameters():
    X, y, groups = _two_motions()
    search = GridSearchCV(
        _pipeline(), {"temporalresampler__n_frames": [2, 8]}, cv=GroupKFold(2)
    ).fit(X, y, groups=groups)
    assert search.best_params_["temporalresampler__n_frames"] in (2, 8)
    assert search.predict(X[:3]).shape == (3,)


def test_joblib_parallel_transforms_equal_sequential_ones():
    X, y, _ = _two_motions()
    resampler = TemporalResampler(n_frames=5).fit(X)
    chunks = [X[:10], X[10:25], X[25:]]
    parallel = Parallel(n_jobs=2)(delayed(resampler.transform)(chunk) for chunk in chunks)
    np.testing.assert_array_equal(np.vstack(parallel), resampler.transform(X))


def test_fitted_pipeline_survives_clone_and_pickle():
    X, y, _ = _two_motions()
    fitted = _pipeline().fit(X, y)
    restored = pickle.loads(pickle.dumps(fitted))
    np.testing.assert_array_equal(restored.predict(X), fitted.predict(X))
    assert clone(fitted).get_params()["temporalresampler__n_frames"] == 8
