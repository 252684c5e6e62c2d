"""The ready-made models on 2-D keypoints of a 2-D layout: every variant fits and predicts."""

import dataclasses

import numpy as np
import pytest

import sksom
from sksom.datasets import make_skeleton_actions
from sksom.pipelines import (
    make_action_pipeline,
    make_moving_pose_baseline,
    make_preprocessing,
    make_svm_baseline,
)
from sksom.skeleton import COCO_17, MSR_ACTION3D

MSR_2D = dataclasses.replace(MSR_ACTION3D, name="msr_2d", n_dims=2)
# COCO's joints from MSR's: the same names, the face at the head.
_COCO_COLUMNS = [
    MSR_ACTION3D.index(j if j in MSR_ACTION3D.joints else "head") for j in COCO_17.joints
]


@pytest.fixture(scope="module")
def image_keypoints():
    """Generated actions seen by a pinhole camera: (x / z, y / z) of every joint."""
    data = make_skeleton_actions(n_subjects=2, n_repetitions=2, actions=[1, 2, 3], random_state=0)
    camera = [s + np.array([0.0, 0.0, 3.0]) for s in data.sequences]
    return [s[..., :2] / s[..., 2:] for s in camera], data.target


@pytest.mark.parametrize("variant", ["likelihood", "pyramid", "ordered", "thesis"])
def test_every_variant_fits_2d_keypoints_with_a_2d_layout(image_keypoints, variant):
    X, y = image_keypoints
    model = make_action_pipeline(
        variant=variant, layout=MSR_2D, first_n_rows=6, first_n_columns=6, random_state=0
    ).fit(X, y)
    assert model.score(X, y) > 1 / 3  # better than chance on its own training data
    assert model.named_steps["clean"].layout_in_ is MSR_2D


def test_coco_keypoints_through_the_hierarchy_and_the_baselines(image_keypoints, tmp_path):
    X, y = image_keypoints
    coco = [s[:, _COCO_COLUMNS] for s in X]
    names = [name for name, _ in make_preprocessing(layout=COCO_17)]
    assert names[:3] == ["clean", "ego", "dynamics"]  # no link scaling of image bones
    for model in (
        make_action_pipeline(layout=COCO_17, first_n_rows=6, first_n_columns=6, random_state=0),
        make_svm_baseline(layout=COCO_17),
        make_moving_pose_baseline(layout=COCO_17),
    ):
        predicted = model.fit(coco, y).predict(coco)
        assert set(predicted) <= set(y)
    path = tmp_path / "coco.skops"
    sksom.save(model, path)
    np.testing.assert_array_equal(sksom.load(path).predict(coco), predicted)


@pytest.mark.parametrize("layout", [MSR_2D, COCO_17], ids=lambda layout: layout.name)
def test_the_2d_default_adds_the_bones_depth_and_never_passes_a_nan(image_keypoints, layout):
    X, y = image_keypoints
    if layout is COCO_17:
        X = [s[:, _COCO_COLUMNS] for s in X]
    rng = np.random.default_rng(0)
    damaged = []
    for seq in X:
        copy = seq.copy()
        copy[rng.random(copy.shape[:2]) < 0.3] = np.nan
        damaged.append(copy)
    model = make_action_pipeline(layout=layout, first_n_rows=6, first_n_columns=6, random_state=0)
    names = [name for name, _ in model.steps]
    assert names[:3] == ["clean", "depth", "dynamics"]  # no ego frame, the bones' depth
    default = make_action_pipeline(layout=layout)
    assert default.named_steps["first"].n_rows == 70
    # The labelling layer also scores the thirds of the action (3-D: the whole only).
    label = default.named_steps["label"]
    assert (label.n_parts, label.weighting, label.fit_prior) == (3, "certainty", True)
    assert make_action_pipeline().named_steps["label"].n_parts == 1
    model.fit(damaged, y)
    Xt = damaged
    for name, step in model.steps[:-1]:
        Xt = step.transform(Xt)
        values = Xt if isinstance(Xt, np.ndarray) else np.concatenate([np.ravel(s) for s in Xt])
        assert np.isfinite(values).all(), f"NaN or inf after step {name!r}"


def test_the_depth_of_measured_3d_bones_is_refused():
    with pytest.raises(ValueError, match="needs a 2-D layout with bones, got 'msr_action3d'"):
        make_preprocessing(layout=MSR_ACTION3D, foreshortening=True)
