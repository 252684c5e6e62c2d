import pickle

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.model_selection import cross_val_score
from sklearn.pipeline import Pipeline

from sksom.datasets import make_skeleton_actions
from sksom.model_selection import CrossSubjectSplit, Int, OptunaSearchCV, search_space
from sksom.pipelines import make_action_pipeline, make_preprocessing, make_svm_baseline
from sksom.pipelines._testing import small_action_pipeline
from sksom.skeleton import get_layout


@pytest.fixture(scope="module")
def generated():
    data = make_skeleton_actions(n_subjects=4, n_repetitions=2, random_state=0)
    return data.sequences, data.target, data.subject


def _chance(y):
    return 1.0 / len(np.unique(y))


def _small_hierarchy(**options):
    """The ordered-vector hierarchy on smaller maps: the behaviour under test, at test speed."""
    return small_action_pipeline(12, 10, **options)


def _small_default(**options):
    """The default (likelihood) hierarchy on a smaller map."""
    return make_action_pipeline(first_n_rows=12, first_n_columns=12, random_state=0, **options)


def _small_pyramid(**options):
    """The pyramid hierarchy on a smaller map."""
    return make_action_pipeline(
        variant="pyramid", first_n_rows=12, first_n_columns=12, random_state=0, **options
    )


def test_preprocessing_steps_follow_the_options():
    names = [name for name, _ in make_preprocessing()]
    assert names == ["clean", "ego", "links", "dynamics", "flatten", "scale"]
    minimal = make_preprocessing(clean=False, ego=None, link_scaling=False, standardize=False)
    assert [name for name, _ in minimal] == ["dynamics", "flatten"]
    attention = dict(make_preprocessing(n_joints=5))["attention"]
    assert attention.n_joints == 5


def test_every_stage_parameter_is_reachable_for_tuning():
    pipe = make_action_pipeline(variant="ordered", random_state=0)
    assert {"encode__length", "label__learning_rate"} <= set(search_space(pipe))
    pipe.set_params(first__n_rows=7, encode__length="median", label__method="vote")
    params = pipe.get_params()
    assert (params["first__n_rows"], params["encode__length"]) == (7, "median")
    assert params["label__method"] == "vote"


def test_hierarchy_recognises_unseen_subjects_well_above_chance(generated):
    X, y, subjects = generated
    scores = cross_val_score(
        _small_hierarchy(), X, y, groups=subjects,
        cv=CrossSubjectSplit(train_subjects=(1, 3)),
    )  # fmt: skip
    assert scores.mean() > 3 * _chance(y)


def test_svm_baselines_beat_chance_across_subjects(generated):
    X, y, subjects = generated
    for kernel in ("rbf", "linear"):
        scores = cross_val_score(
            make_svm_baseline(kernel=kernel), X, y, groups=subjects,
            cv=CrossSubjectSplit(train_subjects=(1, 3)),
        )  # fmt: skip
        assert scores.mean() > 3 * _chance(y), kernel


def test_semi_supervised_hierarchy_learns_from_a_share_of_labels(generated):
    X, y, _ = generated
    y_partly = y.copy()
    rng = np.random.default_rng(0)
    y_partly[rng.uniform(size=len(y)) < 0.3] = -1
    pipe = _small_hierarchy().fit(X, y_partly)
    assert set(pipe.classes_) == set(np.unique(y))
    labelled = y_partly != -1
    assert np.mean(
        pipe.predict([X[i] for i in np.flatnonzero(~labelled)]) == y[~labelled]
    ) > 3 * _chance(y)


def test_fitted_hierarchy_survives_clone_and_pickle(generated):
    X, y, _ = generated
    pipe = _small_hierarchy().fit(X, y)
    restored = pickle.loads(pickle.dumps(pipe))
    np.testing.assert_array_equal(restored.predict(X[:10]), pipe.predict(X[:10]))
    fresh = clone(pipe).fit(X, y)
    np.testing.assert_array_equal(fresh.predict(X[:10]), pipe.predict(X[:10]))


def test_unknown_map_kind_is_a_clear_error():
    with pytest.raises(ValueError, match="Unknown map kind 'kohonen'"):
        make_action_pipeline(first="kohonen")
    with pytest.raises(ValueError, match="kernel must be"):
        make_svm_baseline(kernel="poly")


def test_the_thesis_encoding_by_grid_coordinates_also_learns(generated):
    X, y, subjects = generated
    pipe = _small_hierarchy(encoding="coordinates")
    assert pipe.named_steps["first"].output == "coordinates" and "project" not in pipe.named_steps
    scores = cross_val_score(
        pipe, X, y, groups=subjects, cv=CrossSubjectSplit(train_subjects=(1, 3))
    )
    assert scores.mean() > 2 * _chance(y)
    with pytest.raises(ValueError, match="Unknown encoding 'winners'"):
        make_action_pipeline(variant="ordered", encoding="winners")


def test_growing_grids_stand_in_for_both_maps(generated):
    X, y, subjects = generated
    pipe = _small_hierarchy(first="growing_grid", second="growing_grid")
    assert type(pipe.named_steps["first"]).__name__ == "GrowingGridTransformer"
    assert pipe.named_steps["second"].max_units == 100
    scores = cross_val_score(
        pipe, X, y, groups=subjects, cv=CrossSubjectSplit(train_subjects=(1, 3))
    )
    assert scores.mean() > 3 * _chance(y)


def test_the_hierarchy_tunes_over_the_space_its_stages_describe(generated):
    X, y, subjects = generated
    pipe = _small_hierarchy()
    space = search_space(pipe)
    assert {"first__n_rows", "dynamics__orders", "ego__method", "label__learning_rate"} <= set(
        space
    )
    small = {"first__n_rows": Int(6, 10), "first__n_columns": Int(6, 10),
             "second__n_rows": Int(6, 10), "second__n_columns": Int(6, 10)}  # fmt: skip
    search = OptunaSearchCV(
        pipe, small, n_trials=2, cv=CrossSubjectSplit(train_subjects=(1, 3)), storage=None,
        random_state=0,
    ).fit(X, y, groups=subjects)  # fmt: skip
    assert search.n_trials_ == 2 and search.best_score_ > 2 * _chance(y)
    assert 6 <= search.best_estimator_.named_steps["first"].n_rows <= 10


@pytest.mark.parametrize(
    ("make", "top"),
    [(_small_default, ["first", "label"]), (_small_pyramid, ["first", "pool", "label"])],
)
def test_frame_activity_variants_recognise_unseen_subjects_well_above_chance(generated, make, top):
    X, y, subjects = generated
    pipe = make()
    assert [name for name, _ in pipe.steps][-len(top) :] == top
    assert "ego" not in pipe.named_steps
    assert type(pipe.named_steps["dynamics"]).__name__ == "MovingPoseDescriptor"
    assert pipe.named_steps["first"].output == "activation"
    scores = cross_val_score(
        pipe, X, y, groups=subjects, cv=CrossSubjectSplit(train_subjects=(1, 3))
    )
    assert scores.mean() > 3 * _chance(y)


def test_default_labels_every_frames_activity():
    label = make_action_pipeline().named_steps["label"]
    assert type(label).__name__ == "MapLikelihoodClassifier"


def test_default_weighs_the_classes_by_their_training_shares(generated):
    # The combined selection's pick (select_defaults.py --combined): a class prior and a
    # sharper assignment than the pyramid's.
    X, y, _ = generated
    keep = np.flatnonzero((y != y[0]) | (np.arange(len(y)) % 2 == 0))  # one class at half
    pipe = _small_default().fit([X[i] for i in keep], y[keep])
    label = pipe.named_steps["label"]
    shares = [np.mean(y[keep] == c) for c in label.classes_]
    np.testing.assert_allclose(np.exp(label.class_log_prior_), shares, rtol=1e-12)
    contrast = {v: make_action_pipeline(variant=v).named_steps["first"].activation_contrast
                for v in ("likelihood", "pyramid")}  # fmt: skip
    assert contrast["likelihood"] > contrast["pyramid"]


@pytest.mark.parametrize("make", [_small_default, _small_pyramid])
def test_frame_activity_variants_learn_from_a_share_of_labels(generated, make):
    X, y, _ = generated
    y_partly = np.where(np.random.default_rng(0).uniform(size=len(y)) < 0.3, -1, y)
    pipe = make().fit(X, y_partly)
    assert set(pipe.classes_) == set(np.unique(y))


@pytest.mark.parametrize(
    "option",
    [
        {"second_n_rows": 5},
        {"second": "som"},
        {"length": 10},
        {"encoding": "coordinates"},
    ],
)
def test_frame_activity_variants_refuse_the_options_of_other_variants(option):
    with pytest.raises(ValueError, match="variant='likelihood' has no"):
        make_action_pipeline(**option)
    with pytest.raises(ValueError, match="variant='pyramid' has no"):
        make_action_pipeline(variant="pyramid", **option)


def test_likelihood_default_is_the_fast_first_map():
    # 40 components, float32 and every 2nd frame: the speed options chosen for the SOM.
    pipe = make_action_pipeline()
    assert pipe.named_steps["project"].estimator.n_components == 40
    first = pipe.named_steps["first"]
    assert (first.dtype, first.frame_stride) == ("float32", 2)
    # "all" keeps the frames; the growing grid, not measured with them, keeps its own.
    assert "project" not in make_action_pipeline(n_components="all").named_steps
    grid = make_action_pipeline(first="growing_grid")
    assert "project" not in grid.named_steps and grid.named_steps["first"].dtype == "float64"
    assert "project" in make_action_pipeline(first="growing_grid", n_components=10).named_steps


def test_likelihood_variant_projects_the_frames_before_the_map(generated):
    X, y, _ = generated
    pipe = _small_default(n_components=6)
    names = [name for name, _ in pipe.steps]
    assert names[-4:] == ["flatten", "project", "first", "label"]
    pipe.fit(X, y)
    # The map lives in the 6 principal components of the training frames.
    assert pipe.named_steps["project"].estimator_.n_components_ == 6
    assert pipe.named_steps["first"].weights_.shape == (144, 6)
    assert pipe.score(X, y) > 3 * _chance(y)
    with pytest.raises(ValueError, match="n_components must be a positive int or 'all'; got 0"):
        make_action_pipeline(n_components=0)
    with pytest.raises(ValueError, match="variant='pyramid' has no n_components"):
        make_action_pipeline(variant="pyramid", n_components=5)


@pytest.mark.parametrize("option", [{"levels": 2}, {"C": 1.0}, {"labelling": "softmax"}])
def test_likelihood_variant_refuses_the_pyramid_options(option):
    with pytest.raises(ValueError, match="variant='likelihood' has no"):
        make_action_pipeline(**option)


def test_ordered_variants_refuse_pyramid_options():
    with pytest.raises(ValueError, match="variant='ordered' has no levels"):
        make_action_pipeline(variant="ordered", levels=2)
    with pytest.raises(ValueError, match="Unknown variant 'deep'"):
        make_action_pipeline(variant="deep")


def test_thesis_variant_is_the_thesis_configuration():
    pipe = make_action_pipeline(variant="thesis")
    assert pipe.named_steps["first"].output == "coordinates"
    assert pipe.named_steps["encode"].length == "max"
    assert pipe.named_steps["label"].method == "delta"
    assert pipe.named_steps["dynamics"].orders == (0, 1, 2) and "ego" in pipe.named_steps


def test_moving_pose_dynamics_replace_the_derivatives(generated):
    X = generated[0][:4]
    pipe = Pipeline(make_preprocessing(dynamics="moving_pose"))
    moving_pose = pipe.fit(X).named_steps["dynamics"]
    assert type(moving_pose).__name__ == "MovingPoseDescriptor"
    assert moving_pose.origin_ == get_layout("msr_action3d").index("origin")
    # The arms alone, without the hip, carry no origin role: centred on their centroid.
    attended = Pipeline(make_preprocessing(dynamics="moving_pose", joints="arms")).fit(X)
    assert attended.named_steps["dynamics"].origin_ == "centroid"
    with pytest.raises(ValueError, match="window_length does not apply"):
        make_preprocessing(dynamics="moving_pose", window_length=5)
    with pytest.raises(ValueError, match="tuple of orders or 'moving_pose'"):
        make_preprocessing(dynamics="fourier")
