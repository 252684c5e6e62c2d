"""scikit-learn's estimator checks on small, quick maps."""

from sklearn.utils.estimator_checks import parametrize_with_checks

from sksom.maps import SOMTransformer


def _quick(**params):
    # Small grids and few epochs keep the checks fast; the defaults are tested elsewhere.
    return SOMTransformer().set_params(n_rows=3, n_columns=4, n_epochs=2, **params)


@parametrize_with_checks(
    [
        _quick(),
        _quick(algorithm="batch", init="pca", output="coordinates"),
        _quick(topology="hexagonal", init="sample", output="index", decay="inverse"),
        _quick(output="distance", decay="linear", decay_step="epoch"),
    ]
)
def test_sklearn_compatible(estimator, check):
    check(estimator)
