import pytest
from sklearn.utils import Bunch

from sksom.datasets import make_skeleton_actions


@pytest.fixture(scope="session")
def three_actions():
    """Three clearly different actions, little variation; subjects 1-3 train, 4 tests."""
    bunch = make_skeleton_actions(
        n_subjects=4,
        n_repetitions=2,
        actions=[1, 13, 16],
        variation=0.3,
        noise=0.005,
        lost_tracking=0.0,
        camera=False,
        random_state=0,
    )
    train = bunch.subject <= 3
    return Bunch(
        X=[s for s, keep in zip(bunch.sequences, train) if keep],
        y=bunch.target[train],
        subject=bunch.subject[train],
        X_test=[s for s, keep in zip(bunch.sequences, train) if not keep],
        y_test=bunch.target[~train],
    )
