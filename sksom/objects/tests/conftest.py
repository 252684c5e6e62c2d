"""Scenes shared by the tests of the hybrid classifier and its stream."""

import numpy as np
import pytest

from sksom.datasets import make_object_actions

TRAIN_SUBJECTS = (1, 3)


def _take(scenes, mask):
    return [scenes[i] for i in np.flatnonzero(mask)]


@pytest.fixture(scope="session")
def data():
    return make_object_actions(n_subjects=4, n_repetitions=2, n_objects=(2, 4), random_state=0)


@pytest.fixture(scope="session")
def split(data):
    """Training scenes and targets (subjects 1 and 3), then test scenes and targets."""
    train = np.isin(data.subject, TRAIN_SUBJECTS)
    return (
        _take(data.scenes, train), data.action_object[train],
        _take(data.scenes, ~train), data.action_object[~train],
    )  # fmt: skip
