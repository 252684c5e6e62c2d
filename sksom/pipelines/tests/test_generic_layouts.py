"""Any skeleton works with the defaults: layouts without bones or roles, and feature tables."""

import numpy as np
import pytest
from sklearn.model_selection import cross_val_score

from sksom.datasets import make_skeleton_actions
from sksom.model_selection import CrossSubjectSplit
from sksom.pipelines import (
    make_action_pipeline,
    make_moving_pose_baseline,
    make_preprocessing,
    make_svm_baseline,
)
from sksom.skeleton import MSR_ACTION3D, SkeletonLayout

ARM_ACTIONS = (1, 2, 10, 11, 12, 16)  # actions that the hands and elbows tell apart
TRACKED = ["left_elbow", "right_elbow", "left_hand", "right_hand"]
POINTS = SkeletonLayout.generic(len(TRACKED))
CV = CrossSubjectSplit(train_subjects=(1, 3))


@pytest.fixture(scope="module")
def tracked_points():
    """Four tracked points of generated actions, seen by a fixed sensor: (T, 4, 3)."""
    data = make_skeleton_actions(
        n_subjects=4, n_repetitions=2, actions=ARM_ACTIONS, camera=False, random_state=0
    )
    columns = MSR_ACTION3D.indices(TRACKED)
    return [s[:, columns] for s in data.sequences], data.target, data.subject


def _models(layout):
    return {
        "hierarchy": make_action_pipeline(
            layout=layout, first_n_rows=8, first_n_columns=8, random_state=0
        ),
        "svm": make_svm_baseline(layout=layout),
        "moving pose": make_moving_pose_baseline(layout=layout),
    }


@pytest.mark.parametrize("name", ["hierarchy", "svm", "moving pose"])
def test_defaults_recognise_a_few_tracked_points_without_bones(tracked_points, name):
    X, y, subjects = tracked_points
    scores = cross_val_score(_models(POINTS)[name], X, y, groups=subjects, cv=CV)
    assert scores.mean() > 2.0 / len(ARM_ACTIONS)


@pytest.mark.parametrize("name", ["hierarchy", "svm", "moving pose"])
def test_defaults_take_feature_tables_without_a_layout(tracked_points, name):
    X, y, subjects = tracked_points
    tables = [s.reshape(len(s), -1) for s in X]  # (T, F): no joints at all
    scores = cross_val_score(_models(None)[name], tables, y, groups=subjects, cv=CV)
    assert scores.mean() > 2.0 / len(ARM_ACTIONS)


def test_preprocessing_keeps_the_steps_a_layout_supports():
    def names(**options):
        return [name for name, _ in make_preprocessing(**options)]

    assert names(layout=POINTS) == ["clean", "dynamics", "flatten", "scale"]
    assert names(layout=None) == ["clean", "dynamics", "flatten", "scale"]
    arms = SkeletonLayout("arms", TRACKED, [None, None, 0, 1])  # two trees, no roles
    assert names(layout=arms) == ["clean", "links", "dynamics", "flatten", "scale"]
    assert names(layout=POINTS, n_joints=2)[1] == "attention"
    with pytest.raises(ValueError, match="Attention .* picks joints of a skeleton layout"):
        make_preprocessing(layout=None, joints=[0, 1])
    assert "links" not in [name for name, _ in make_moving_pose_baseline(layout=POINTS).steps]


def test_link_scaling_of_a_forest_keeps_every_root(tracked_points):
    arms = SkeletonLayout("arms", TRACKED, [None, None, 0, 1])
    steps = dict(make_preprocessing(layout=arms))
    X = steps["clean"].fit_transform(tracked_points[0])  # lost frames have no bones to scale
    links = steps["links"].fit(X)
    scaled = np.concatenate(links.transform(X))
    raw = np.concatenate(X)
    np.testing.assert_array_equal(scaled[:, :2], raw[:, :2])  # the elbows, roots of two trees
    forearms = np.linalg.norm(scaled[:, 2:] - scaled[:, :2], axis=-1)
    np.testing.assert_allclose(forearms, np.broadcast_to(links.lengths_, forearms.shape))
