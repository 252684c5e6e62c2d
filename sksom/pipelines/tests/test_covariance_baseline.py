import numpy as np
import pytest

from sksom.datasets import make_skeleton_actions
from sksom.pipelines import make_covariance_baseline
from sksom.utils._testing import gamma


@pytest.fixture(scope="module")
def split():
    data = make_skeleton_actions(n_subjects=4, n_repetitions=2, random_state=0)
    train = np.isin(data.subject, (1, 2))
    pick = lambda mask: ([data.sequences[i] for i in np.flatnonzero(mask)], data.target[mask])  # noqa: E731
    return pick(train), pick(~train)


def test_recognises_unseen_subjects_well_above_chance(split):
    (X, y), (X_test, y_test) = split
    accuracy = np.mean(make_covariance_baseline().fit(X, y).predict(X_test) == y_test)
    assert accuracy > 3.0 / len(np.unique(y))


@pytest.mark.parametrize("standardize", [False, True])
def test_projection_onto_the_training_span_keeps_every_inner_product(split, standardize):
    # A linear SVM sees its vectors only through inner products with the training
    # vectors (its weights are a combination of them, the bias absorbs the centring):
    # the projection keeps every such product, so it changes no decision, only the cost.
    (X, y), (X_test, _) = split
    model = make_covariance_baseline(standardize=standardize).fit(X, y)
    span = [name for name, _ in model.steps].index("span")
    train, test = model[:span].transform(X), model[:span].transform(X_test)
    centre = train.mean(axis=0)
    desired = (np.vstack([train, test]) - centre) @ (train - centre).T
    projected = model[span].transform(np.vstack([train, test])) @ model[span].transform(train).T
    # The eigendecomposition of the Gram matrix is exact to a few ulps of its largest
    # entry per term summed (backward stable), the products likewise.
    bound = 10 * gamma(len(train) + train.shape[1], np.float64) * np.abs(desired).max()
    np.testing.assert_allclose(projected, desired, rtol=0, atol=bound)
