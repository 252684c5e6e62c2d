"""Rounding bounds for the tests: tolerances derived from the computation, not from one CPU.

A result computed in floating point on another machine (another BLAS kernel, another
number of threads, another block size) differs from ours by its rounding, which depends on
the order of the sums. The bounds here hold for *any* order of summation (the standard
bound of a floating-point sum, Higham, *Accuracy and Stability of Numerical Algorithms*,
2002, ch. 3 and 4), so that a test built on them passes on any machine; and a decision
(an argmin, an argmax, a label) is compared only where its margin exceeds the bound.

Beside them, the one mark of the tests that read a real data set from ``SKSOM_DATA``.
"""

import os
from pathlib import Path

import numpy as np

__all__ = ["assert_equal_where_decided", "gamma", "needs_data_set", "sum_bound"]


def gamma(n_terms, dtype):
    """Higham's ``γ_n = n u / (1 - n u)`` for ``n_terms`` terms in ``dtype``.

    ``u`` is the unit roundoff (half the machine epsilon): a sum or dot product of
    ``n`` terms, in any order, is within ``γ_n Σ |terms|`` of the exact one.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils._testing import gamma
    >>> bool(gamma(10, np.float32) < 1e-6)
    True
    """
    nu = n_terms * np.finfo(dtype).eps / 2.0
    if nu >= 1.0:
        raise ValueError(f"{n_terms} terms in {np.dtype(dtype).name}: no rounding bound.")
    return nu / (1.0 - nu)


def sum_bound(abs_sum, n_terms, dtype):
    """Bound on the rounding of a sum of ``n_terms`` terms whose absolute values sum to ``abs_sum``.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.utils._testing import sum_bound
    >>> x = np.linspace(0.0, 1.0, 101)
    >>> bool(abs(x.sum() - 50.5) <= sum_bound(np.abs(x).sum(), len(x), np.float64))
    True
    """
    return gamma(n_terms, dtype) * np.asarray(abs_sum, dtype=np.float64)


def assert_equal_where_decided(actual, desired, margin, bound, min_decided=0.5):
    """Decisions equal wherever their ``margin`` exceeds the rounding ``bound``.

    Where ``actual`` and ``desired`` differ, the decision must have been a near-tie
    (``margin <= bound``): rounding may go either way there, on another machine. At
    least ``min_decided`` of the decisions must be decided (margin above the bound),
    so that the comparison cannot pass by having nothing to compare.

    Parameters
    ----------
    actual, desired : array-like
        The decisions (labels, winners), of the same shape.
    margin : array-like of float
        Per decision, the gap between the chosen and the next option.
    bound : float or array-like of float
        Per decision, the bound on the rounding of that gap.
    min_decided : float, default=0.5
        The smallest fraction of decisions that must be above the bound.

    Examples
    --------
    >>> from sksom.utils._testing import assert_equal_where_decided
    >>> assert_equal_where_decided([1, 2, 3], [1, 2, 4], margin=[0.5, 0.5, 1e-9], bound=1e-6)
    """
    actual, desired = np.asarray(actual), np.asarray(desired)
    margin = np.asarray(margin, dtype=np.float64)
    decided = margin > np.asarray(bound, dtype=np.float64)
    differ = actual != desired
    wrong = np.flatnonzero(differ & decided)
    if wrong.size:
        i = wrong[0]
        raise AssertionError(
            f"{wrong.size} decision(s) differ although their margin exceeds the rounding "
            f"bound; the first at {i}: {actual.flat[i].item()!r} against {desired.flat[i].item()!r}, "
            f"margin {margin.flat[i]:.3g}."
        )
    if decided.mean() < min_decided:
        raise AssertionError(
            f"only {decided.mean():.0%} of the decisions have a margin above the rounding "
            f"bound (at least {min_decided:.0%} expected): the comparison tests little."
        )


def needs_data_set(subfolder):
    """A pytest mark that skips a test unless ``$SKSOM_DATA/<subfolder>/`` exists.

    Examples
    --------
    >>> from sksom.utils._testing import needs_data_set
    >>> needs_data_set("msr_action3d").name
    'skipif'
    """
    import pytest  # only the tests call this; the package itself does not need pytest

    root = os.environ.get("SKSOM_DATA")
    return pytest.mark.skipif(
        not root or not (Path(root) / subfolder).is_dir(),
        reason=f"real-data test: set SKSOM_DATA to the folder that contains {subfolder}/",
    )
