"""Checks every public sksom estimator passes, found by ``all_estimators`` (covered by construction).

Two families of checks run on each estimator:

- scikit-learn's ``parametrize_with_checks``, with the checks an estimator cannot pass
  listed, with their reasons, in ``_expected_failures``; every public estimator runs them
  at its defaults too, unless listed in ``NOT_AT_DEFAULTS`` or ``SKIPPED_BY_SKLEARN``
  with the reason;
- sksom's own: the sequence contract (a list and the same sequences NaN-padded give the
  same result), output feature names, no input modified, determinism for a fixed
  ``random_state``, and a safe-file round trip (``sksom.save`` / ``sksom.load``).

A new estimator needs nothing here if it can be built with its defaults and fitted on
small skeleton or feature sequences; otherwise it gets an entry in ``QUICK_INSTANCES``.
"""

import dataclasses
import importlib
import inspect
import pkgutil
import warnings
from pathlib import Path

import numpy as np
import pytest
from sklearn.base import BaseEstimator, clone, is_classifier
from sklearn.decomposition import PCA
from sklearn.exceptions import SkipTestWarning
from sklearn.linear_model import LogisticRegression
from sklearn.preprocessing import StandardScaler
from sklearn.utils.estimator_checks import (
    check_methods_subset_invariance,
    estimator_checks_generator,
    parametrize_with_checks,
)

import sksom
from sksom.base import BaseSequenceTransformer, SequenceEstimatorMixin
from sksom.datasets import make_object_actions, make_skeleton_actions
from sksom.utils import as_sequence_batch, pad_sequences
from sksom.utils.discovery import all_estimators

ESTIMATORS = dict(all_estimators())
# For estimators of 2-D keypoints: the skeletons' x, y (_data_for).
MSR_2D = dataclasses.replace(sksom.skeleton.MSR_ACTION3D, name="msr_2d", n_dims=2)


# Instances small enough for sklearn's checks; every parameter the defaults would make
# slow (map sizes, epochs) is cut down. Estimators not listed are built with defaults.
QUICK_INSTANCES = {
    "SOMTransformer": lambda c: [
        c(n_rows=3, n_columns=4, n_epochs=2),
        c(n_rows=3, n_columns=4, n_epochs=2, algorithm="batch", init="pca",
          output="coordinates"),
        c(n_rows=3, n_columns=4, n_epochs=2, topology="hexagonal", init="sample",
          output="index", decay="inverse"),
        c(n_rows=3, n_columns=4, n_epochs=2, output="distance", decay="linear",
          decay_step="epoch"),
    ],
    "GrowingGridTransformer": lambda c: [
        c(max_units=9, growth_steps=5, fine_tuning_steps=5),
        c(max_units=9, growth_steps=5, fine_tuning_steps=5, neighborhood="direct",
          output="coordinates", init="pca"),
        c(max_units=9, growth_steps=5, fine_tuning_steps=5, output="index", init="random",
          steps_per_unit=False, decay="linear"),
        c(max_units=9, growth_steps=5, fine_tuning_steps=5, output="distance",
          target_error=0.5, decay="inverse"),
    ],
    "MapLabelClassifier": lambda c: [c(max_iter=20), c(method="vote"), c(method="softmax")],
    "OrderedVectorEncoder": lambda c: [c(length=3), c()],
    "FrameWise": lambda c: [c(StandardScaler()), c(PCA(n_components=1))],
    "DynamicsAugmenter": lambda c: [
        c(), c(orders=(1,), scheme="backward", frame_rate=15.0), c(window_length=5),
    ],
    "TemporalPyramid": lambda c: [c(levels=2), c(velocity=False)],
    "TemporalResampler": lambda c: [c(n_frames=4)],
    "FourierTemporalPyramid": lambda c: [c(), c(levels=1, n_coefficients=2)],
    "CovarianceDescriptor": lambda c: [c(), c(levels=2, overlap=False)],
    "FrameVoteClassifier": lambda c: [c(), c(3, weighting="uniform", time_weight=1.0)],
    "JointSelector": lambda c: [c(), c(n_joints=5), c(joints="arms")],
    "ForeshorteningDepth": lambda c: [c(layout=MSR_2D), c(layout=MSR_2D, causal=True)],
    "OptunaSearchCV": lambda c: [c(LogisticRegression(), n_trials=2, cv=2, storage=None)],
    "SequencePipeline": lambda c: [
        c([("first", sksom.maps.SOMTransformer(3, 4, n_epochs=2, algorithm="batch",
                                               random_state=0)),
           ("pool", sksom.features.TemporalPyramid(levels=2)),
           ("label", sksom.hierarchy.MapLabelClassifier("softmax"))], chunk_frames=7),
    ],
}  # fmt: skip


def _instances(name):
    cls = ESTIMATORS[name]
    made = QUICK_INSTANCES.get(name, lambda c: [c()])(cls)
    for estimator in made:
        if "random_state" in estimator.get_params():
            estimator.set_params(random_state=0)
    return made


ALL_INSTANCES = [est for name in ESTIMATORS for est in _instances(name)]

# Estimators whose scikit-learn checks do not run at their defaults, and why. Every other
# public estimator is checked at its defaults too (a required argument, such as
# FrameWise's estimator or a pipeline's steps, given; random_state fixed).
NOT_AT_DEFAULTS = {
    "OptunaSearchCV": (
        "a search at its defaults runs 20 trials of 5 folds for every fit the checks make "
        "(over 50): checked with 2 trials of 2 folds, which changes how long it searches, "
        "not what it is"
    ),
}

# Estimators whose input scikit-learn's checks cannot make, so that they skip all but the
# cloning check, and where their checks run instead.
SKIPPED_BY_SKLEARN = {
    "ActorObjectClassifier": (
        "it learns from scenes (a skeleton sequence and its objects) and a two-column target, "
        "no input the checks can make; the checks that need no data run in "
        "sksom/objects/tests/test_hybrid.py"
    ),
}


def _at_defaults(estimator):
    """Whether every parameter that has a default is at it (random_state aside)."""
    params = estimator.get_params(deep=False)
    signature = inspect.signature(type(estimator).__init__)
    return all(
        repr(params[name]) == repr(parameter.default)
        for name, parameter in signature.parameters.items()
        if parameter.default is not inspect.Parameter.empty and name != "random_state"
    )


def _at_defaults_instance(name):
    """An instance at the defaults, if no quick instance is one: the quick ones' required
    arguments, every other parameter at its default."""
    made = _instances(name)
    if name in NOT_AT_DEFAULTS or any(_at_defaults(est) for est in made):
        return []
    defaults = clone(made[0]).set_params(**{
        parameter: value.default
        for parameter, value in inspect.signature(ESTIMATORS[name].__init__).parameters.items()
        if value.default is not inspect.Parameter.empty and parameter != "random_state"
    })  # fmt: skip
    return [defaults]


# The quick instances, and the defaults of the estimators that have none at them: the
# maps' defaults (60 × 60 units; a growing grid of up to 3600) take most of the time.
CHECKED_INSTANCES = ALL_INSTANCES + [
    est for name in ESTIMATORS for est in _at_defaults_instance(name)
]

# -- scikit-learn's checks ---------------------------------------------------------------

_NEEDS_SKELETONS = (
    "fits on a 2D table, but the estimator needs skeleton frames (n_joints, 3) and rejects "
    "a table with a ValueError by design; the behaviour is checked on skeletons below"
)
_SKELETON_TABLE_CHECKS = (
    "check_dict_unchanged", "check_dont_overwrite_parameters", "check_dtype_object",
    "check_estimators_dtypes", "check_estimators_fit_returns_self", "check_estimators_nan_inf",
    "check_estimators_overwrite_params", "check_estimators_pickle",
    "check_f_contiguous_array_estimator", "check_fit2d_1feature", "check_fit2d_1sample",
    "check_fit2d_predict1d", "check_fit_check_is_fitted", "check_fit_idempotent",
    "check_fit_score_takes_y", "check_methods_sample_order_invariance",
    "check_methods_subset_invariance", "check_n_features_in",
    "check_n_features_in_after_fitting", "check_pipeline_consistency",
    "check_positive_only_tag_during_fit", "check_readonly_memmap_input",
    "check_transformer_data_not_an_array", "check_transformer_general",
    "check_transformer_preserve_dtypes",
)  # fmt: skip
_ZERO_ROWS_ARE_LOST = (
    "the check's table has all-zero rows; each row is a one-frame sequence, so such a row "
    "is a sequence without any good frame, which the cleaner rejects by design"
)
_UNLABELLED_MARKER = (
    "y == -1 marks unlabelled samples (sklearn's semi-supervised convention); this check "
    "uses -1 as an ordinary class"
)
_VOTE_NEEDS_A_MAP = (
    "method='vote' labels map units by their wins; the check's 2-feature data is a 'map' "
    "of 2 units, fewer than its 3 classes"
)
_LIKELIHOOD_NEEDS_A_MAP = (
    "the classes are distributions over map units; the check's 2-feature blobs are a 'map' "
    "of 2 units, on which 3 classes differ only by how strongly each unit is active"
)
_NEGATIVE_IS_NOT_ACTIVITY = (
    "the check feeds negative values despite the positive_only tag; negative map activity is "
    "refused with a ValueError by design"
)


_NEEDS_ACTION_SEQUENCES = (
    "StreamRecognizer fits on skeleton action sequences (frames (n_joints, 3)), from which it "
    "builds training streams, and has no predict or transform; tables, sparse and empty data "
    "are rejected with a ValueError by design (its behaviour: sksom/online/tests)"
)
_STREAM_RECOGNIZER_CHECKS = (
    *_SKELETON_TABLE_CHECKS, "check_estimators_empty_data_messages",
    "check_estimator_sparse_tag", "check_estimator_sparse_array", "check_estimator_sparse_matrix",
)  # fmt: skip


_PIPELINE_FITS_ITS_STEPS = (
    "a Pipeline fits the estimators of its `steps` parameter in place (scikit-learn marks the "
    "same check as an expected failure of its own Pipeline)"
)


def _expected_failures(estimator):
    name = type(estimator).__name__
    if name == "SequencePipeline":
        return {
            "check_estimators_overwrite_params": _PIPELINE_FITS_ITS_STEPS,
            "check_classifiers_classes": _UNLABELLED_MARKER,
        }
    if name == "StreamRecognizer":
        return dict.fromkeys(_STREAM_RECOGNIZER_CHECKS, _NEEDS_ACTION_SEQUENCES)
    if getattr(estimator, "_frame_ndim", None) == 2:
        return dict.fromkeys(_SKELETON_TABLE_CHECKS, _NEEDS_SKELETONS)
    if name == "LostTrackingInterpolator":
        return dict.fromkeys(("check_estimators_dtypes", "check_estimators_pickle"),
                             _ZERO_ROWS_ARE_LOST)  # fmt: skip
    if name == "MapLikelihoodClassifier":
        return {
            "check_classifiers_classes": _UNLABELLED_MARKER,
            "check_classifiers_train": _LIKELIHOOD_NEEDS_A_MAP,
            "check_decision_proba_consistency": _NEGATIVE_IS_NOT_ACTIVITY,
        }
    if name == "MapLabelClassifier":
        failed = {"check_classifiers_classes": _UNLABELLED_MARKER}
        if estimator.method == "vote":
            failed["check_classifiers_train"] = _VOTE_NEEDS_A_MAP
        return failed
    return {}


@parametrize_with_checks(CHECKED_INSTANCES, expected_failed_checks=_expected_failures)
def test_sklearn_estimator_checks(estimator, check):
    check(estimator)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("name", ["SOMTransformer", "GrowingGridTransformer"])
def test_maps_at_their_defaults_are_subset_invariant(name, seed):
    """At the defaults a growing grid's units sit on training frames (init="sample") in
    tied pairs; a row's winner must not depend on the batch it is matched in."""
    check_methods_subset_invariance(name, ESTIMATORS[name](random_state=seed))


# -- sksom's own checks --------------------------------------------------------------------


@pytest.fixture(scope="module")
def skeleton_data():
    return make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 2, 3],
                                 random_state=0, return_X_y=True)  # fmt: skip


def _sequence_instances():
    return [est for est in ALL_INSTANCES if isinstance(est, SequenceEstimatorMixin)]


def _id(estimator):
    return repr(estimator).replace("\n", "").replace(" ", "")


def _data_for(estimator, skeleton_data):
    """Skeleton sequences for estimators that take them, else short feature sequences
    (their magnitudes for estimators of non-negative input, such as map activity)."""
    X, y = skeleton_data
    if getattr(estimator.get_params().get("layout"), "n_dims", 3) == 2:
        return [s[..., :2].copy() for s in X], y
    if getattr(estimator, "_frame_ndim", None) == 2 or "layout" in estimator.get_params():
        return [s.copy() for s in X], y
    features = [s.reshape(len(s), -1)[:, :6].copy() for s in X]
    if estimator.__sklearn_tags__().input_tags.positive_only:
        features = [np.abs(s) for s in features]
    return features, y


def _fitted_output(estimator, X, y):
    fitted = clone(estimator).fit(X, y)
    if hasattr(fitted, "transform"):
        return fitted, fitted.transform(X)
    return fitted, fitted.predict(X)


def _assert_same_output(a, b):
    if isinstance(a, list) or isinstance(b, list):
        a, b = pad_sequences(list(a)), pad_sequences(list(b))
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


@pytest.mark.parametrize("estimator", _sequence_instances(), ids=_id)
def test_list_and_padded_input_agree(estimator, skeleton_data):
    X, y = _data_for(estimator, skeleton_data)
    _, from_list = _fitted_output(estimator, X, y)
    _, from_padded = _fitted_output(estimator, pad_sequences(X), y)

    if isinstance(from_list, list):
        assert isinstance(from_padded, np.ndarray) and from_padded.shape[0] == len(X)
        for i, seq in enumerate(from_list):
            np.testing.assert_allclose(from_padded[i, : len(seq)], seq, rtol=1e-12, atol=1e-12)
            assert np.isnan(from_padded[i, len(seq) :]).all()
    else:
        np.testing.assert_allclose(from_padded, from_list, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("estimator", _sequence_instances(), ids=_id)
def test_input_is_not_modified_and_fits_are_deterministic(
    estimator, skeleton_data, tmp_path, monkeypatch
):
    X, y = _data_for(estimator, skeleton_data)
    before = [s.copy() for s in X]
    monkeypatch.chdir(tmp_path)

    _, first = _fitted_output(estimator, X, y)
    _, second = _fitted_output(estimator, X, y)

    for seq, original in zip(X, before):
        np.testing.assert_array_equal(seq, original)
    _assert_same_output(first, second)
    assert list(tmp_path.iterdir()) == []  # nothing written into the current folder


def _fit_data(estimator, skeleton_data):
    """Data any public estimator fits on: scenes and their (action, object) pairs for the
    actor-object classifier, a table for the classifiers of vectors, else ``_data_for``'s."""
    name = type(estimator).__name__
    if name == "ActorObjectClassifier":
        data = make_object_actions(n_subjects=2, n_repetitions=1, random_state=0)
        return data.scenes, data.action_object
    X, y = _data_for(estimator, skeleton_data)
    if name in ("MapLabelClassifier", "OptunaSearchCV"):  # one vector per sequence
        return np.abs(np.array([s[0] for s in X])), y
    return X, y


@pytest.mark.parametrize(
    "estimator", [_instances(name)[0] for name in ESTIMATORS], ids=lambda e: type(e).__name__
)
def test_fit_writes_no_file(estimator, skeleton_data, tmp_path, monkeypatch):
    """The #24 target 'files written by fit of any estimator: none' (a search's study, a
    cache, a log): fitted in an empty current folder, every public estimator leaves it empty."""
    X, y = _fit_data(estimator, skeleton_data)
    monkeypatch.chdir(tmp_path)
    clone(estimator).fit(X, y)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "estimator",
    [e for e in _sequence_instances() if hasattr(e, "get_feature_names_out")],
    ids=_id,
)
def test_feature_names_match_the_output_width(estimator, skeleton_data):
    X, y = _data_for(estimator, skeleton_data)
    fitted, out = _fitted_output(estimator, X, y)

    names = fitted.get_feature_names_out()
    # One vector per sequence, or sequences of frames; skeleton frames (J, 3) are named
    # element by element, as they are flattened.
    frame_shape = out[0].shape[1:] if isinstance(out, list) else out.shape[1:]
    width = int(np.prod(frame_shape))
    assert len(names) == width and len(set(names)) == len(names)
    assert all(isinstance(n, str) for n in names)


@pytest.mark.parametrize("estimator", _sequence_instances(), ids=_id)
def test_safe_file_round_trip_keeps_the_results(estimator, skeleton_data, tmp_path):
    X, y = _data_for(estimator, skeleton_data)
    fitted, out = _fitted_output(estimator, X, y)

    sksom.save(fitted, tmp_path / "model.skops")
    loaded = sksom.load(tmp_path / "model.skops")

    again = loaded.transform(X) if hasattr(loaded, "transform") else loaded.predict(X)
    _assert_same_output(out, again)
    if is_classifier(fitted) and hasattr(fitted, "predict_proba"):
        np.testing.assert_array_equal(fitted.predict_proba(X), loaded.predict_proba(X))


# -- discovery -----------------------------------------------------------------------------


def test_every_subpackage_is_known_to_the_package():
    folders = {p.parent.name for p in Path(sksom.__file__).parent.glob("*/__init__.py")}
    # The command line sits on top of the library and is not part of its API.
    public = {f for f in folders if not f.startswith("_") and f not in ("tests", "cli")}
    assert public <= set(sksom._SUBPACKAGES), sorted(public - set(sksom._SUBPACKAGES))


def test_discovery_finds_every_public_estimator_once():
    names = [name for name, _ in all_estimators()]
    assert names == sorted(set(names))
    for expected in (
        "SOMTransformer",
        "GrowingGridTransformer",
        "OrderedVectorEncoder",
        "MapLabelClassifier",
        "EgoCentricTransformer",
        "DynamicsAugmenter",
    ):
        assert expected in names  # fmt: skip
    for name, cls in all_estimators():
        assert getattr(importlib.import_module(cls.__module__), cls.__name__) is cls, name


def _estimator_classes_in_every_module():
    """Estimator classes with public names in any module of sksom, private ones included,
    found without ``all_estimators``; the ``Base*`` classes are bases to derive from."""
    found = set()
    for module_info in pkgutil.walk_packages(sksom.__path__, "sksom."):
        if ".tests" in module_info.name or module_info.name == "sksom.cli.__main__":
            continue
        try:
            module = importlib.import_module(module_info.name)
        except ImportError:  # an optional dependency, as all_estimators leaves it out
            continue
        for name, value in vars(module).items():
            if (
                inspect.isclass(value) and issubclass(value, BaseEstimator)
                and value.__module__.startswith("sksom.") and not name.startswith(("_", "Base"))
            ):  # fmt: skip
                found.add(value)
    return found


def test_every_public_estimator_is_checked_by_sklearn_at_its_defaults():
    """The #24 target: check_estimator on every public estimator at its defaults, all pass
    (the checks they cannot pass by design listed in _expected_failures) or are listed."""
    assert _estimator_classes_in_every_module() == set(ESTIMATORS.values())
    checked = {type(est).__name__ for est in CHECKED_INSTANCES}
    assert checked == set(ESTIMATORS)
    at_defaults = {type(est).__name__ for est in CHECKED_INSTANCES if _at_defaults(est)}
    assert sorted(set(ESTIMATORS) - at_defaults) == sorted(NOT_AT_DEFAULTS)
    assert set(NOT_AT_DEFAULTS) <= set(ESTIMATORS) | {"OptunaSearchCV"}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SkipTestWarning)  # the skipped: the point here
        n_checks = {
            type(est).__name__: len(list(estimator_checks_generator(est)))
            for est in CHECKED_INSTANCES
        }
    assert sorted(name for name, n in n_checks.items() if n < 10) == sorted(SKIPPED_BY_SKLEARN)


def test_discovery_filters_by_kind_and_rejects_unknown_kinds():
    classifiers = dict(all_estimators(type_filter="classifier"))
    assert "MapLabelClassifier" in classifiers and "SOMTransformer" not in classifiers
    assert "SOMTransformer" in dict(all_estimators(type_filter=["transformer"]))
    with pytest.raises(ValueError, match="type_filter must be one of"):
        all_estimators(type_filter="forest")


def test_quick_instances_name_real_estimators():
    assert set(QUICK_INSTANCES) <= set(ESTIMATORS) | {"OptunaSearchCV"}


@pytest.fixture(scope="module")
def tracked_data():
    """Skeleton sequences without lost frames (which the online front end holds first)."""
    return make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 2, 3],
                                 lost_tracking=0.0, random_state=1, return_X_y=True)  # fmt: skip


def _random_windows(sequences, rng, n_windows=12):
    """Windows of 1-30 frames ending anywhere in the sequences, some shorter than a look-back."""
    windows = []
    for _ in range(n_windows):
        seq = sequences[rng.integers(len(sequences))]
        end = rng.integers(1, len(seq) + 1)
        windows.append(seq[max(0, end - rng.integers(1, 31)) : end])
    return windows


@pytest.mark.parametrize(
    "estimator",
    [est for est in ALL_INSTANCES if isinstance(est, BaseSequenceTransformer)],
    ids=_id,
)
@pytest.mark.parametrize("n_frames", [1, 3])
def test_transform_last_equals_the_end_of_transform(estimator, tracked_data, n_frames):
    """The online interface of every sequence transformer, prepared or not, on random windows."""
    X, y = _data_for(estimator, tracked_data)
    fitted = clone(estimator).fit(X, y)
    windows = _random_windows(X, np.random.default_rng(0))
    batch = as_sequence_batch(windows)
    expected = [out[-n_frames:] for out in fitted.transform(windows)]
    look_back = fitted.look_back()
    assert look_back is None or (isinstance(look_back, int) and look_back >= 1)
    for step in (fitted, fitted.prepared()):
        assert step.look_back() == look_back
        tail = step.transform_last(batch, n_frames)
        np.testing.assert_array_equal(tail.lengths, [len(e) for e in expected])
        np.testing.assert_allclose(tail.frames, np.concatenate(expected), rtol=1e-10, atol=1e-10)
