import numpy as np
import pytest

from sksom.utils._testing import assert_equal_where_decided, gamma, sum_bound


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_sum_bound_holds_for_sums_in_any_order(dtype):
    rng = np.random.default_rng(0)
    x = (rng.normal(size=5000) * 10.0 ** rng.uniform(-3, 3, size=5000)).astype(dtype)
    exact = np.sum(x.astype(np.longdouble))  # not exact, but ~1e-19 relative: far below
    bound = sum_bound(np.abs(x).sum(dtype=np.float64), len(x), dtype)
    for order in (np.arange(len(x)), np.argsort(x), rng.permutation(len(x))):
        # numpy's pairwise sum and a sequential one (cumsum), in the dtype.
        for total in (np.sum(x[order]), np.cumsum(x[order])[-1]):
            assert abs(float(total) - float(exact)) <= bound
    assert gamma(len(x), dtype) < 1e-2


def test_gamma_refuses_a_sum_without_bound():
    with pytest.raises(ValueError, match="no rounding bound"):
        gamma(2**24, np.float32)


def test_decided_labels_must_agree_and_near_ties_may_not():
    assert_equal_where_decided([1, 2, 3], [1, 2, 4], margin=[1.0, 1.0, 1e-9], bound=1e-6)
    with pytest.raises(AssertionError, match="first at 2: 3 against 4"):
        assert_equal_where_decided([1, 2, 3], [1, 2, 4], margin=[1.0, 1.0, 1e-3], bound=1e-6)
    with pytest.raises(AssertionError, match="tests little"):
        assert_equal_where_decided([1, 2, 3], [1, 2, 3], margin=[1e-9] * 3, bound=1e-6)
