"""Safe model files: every public estimator and pipeline survives sksom.save / sksom.load."""

import datetime
import importlib
import json
import os
import pickle
import stat
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from sklearn.model_selection import GroupKFold
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import FunctionTransformer, StandardScaler
from sklearn.svm import SVC

import sksom
from sksom import preprocessing as pre
from sksom._persistence import _STATE_CLASSES, _registered_types
from sksom.datasets import make_object_actions, make_skeleton_actions
from sksom.features import TemporalPyramid, TemporalResampler
from sksom.hierarchy import MapLabelClassifier, OrderedVectorEncoder
from sksom.maps import GrowingGridTransformer, SOMTransformer
from sksom.model_selection import Int
from sksom.objects import ActorObjectClassifier
from sksom.pipelines import make_svm_baseline
from sksom.pipelines._testing import small_action_pipeline
from sksom.utils.discovery import all_estimators


@pytest.fixture(scope="module")
def skeletons():
    return make_skeleton_actions(
        n_subjects=2, n_repetitions=1, actions=[1, 2, 3], random_state=0, return_X_y=True
    )


@pytest.fixture(scope="module")
def features(skeletons):
    X, y = skeletons
    return [s.reshape(len(s), -1)[:, :6] for s in X], y


def _small_hierarchy(**params):
    return small_action_pipeline(
        4, 3, first_n_epochs=1, second_n_epochs=2, n_components=3, **params
    )


# (estimator, data it is fitted on, the methods whose results must survive the round trip)
SKELETON_CASES = {
    "LostTrackingInterpolator": (pre.LostTrackingInterpolator(), ["transform"]),
    "EgoCentricTransformer": (pre.EgoCentricTransformer(), ["transform"]),
    "LinkScaler": (pre.LinkScaler(), ["transform"]),
    "JointSelector": (pre.JointSelector(n_joints=5), ["transform"]),
    "DynamicsAugmenter": (pre.DynamicsAugmenter(), ["transform"]),
    "FrameFlattener": (pre.FrameFlattener(), ["transform"]),
    "hierarchy": (_small_hierarchy(), ["predict", "predict_proba"]),
    "hierarchy-coordinates": (_small_hierarchy(encoding="coordinates"), ["predict"]),
    "hierarchy-growing-grid": (_small_hierarchy(first="growing_grid"), ["predict"]),
    "svm-baseline": (make_svm_baseline(), ["predict", "decision_function"]),
}
FEATURE_CASES = {
    "SOMTransformer": (SOMTransformer(3, 3, n_epochs=2, random_state=0), ["transform"]),
    "GrowingGridTransformer": (GrowingGridTransformer(max_units=6, random_state=0), ["transform"]),
    "FrameWise": (pre.FrameWise(StandardScaler()), ["transform"]),
    "TemporalResampler": (TemporalResampler(n_frames=5), ["transform"]),
    "TemporalPyramid": (TemporalPyramid(levels=2), ["transform"]),
    "OrderedVectorEncoder": (
        make_pipeline(
            SOMTransformer(3, 3, n_epochs=2, random_state=0), OrderedVectorEncoder(length=4)
        ),
        ["transform"],
    ),
    "MapLabelClassifier": (
        make_pipeline(TemporalResampler(n_frames=4), MapLabelClassifier(random_state=0)),
        ["predict", "predict_proba"],
    ),
}


def _round_trip(model, tmp_path, **load_options):
    path = sksom.save(model, tmp_path / "model.skops")
    return sksom.load(path, **load_options)


def _assert_same_results(model, loaded, X, methods):
    assert type(loaded) is type(model)
    for method in methods:
        before, after = getattr(model, method)(X), getattr(loaded, method)(X)
        if isinstance(before, list):
            assert len(before) == len(after)
            for b, a in zip(before, after):
                np.testing.assert_array_equal(a, b)
        else:
            np.testing.assert_array_equal(after, before)


CASES = {name: ("skeletons", *case) for name, case in SKELETON_CASES.items()} | {
    name: ("features", *case) for name, case in FEATURE_CASES.items()
}


@pytest.mark.parametrize("name", list(CASES))
def test_round_trip_is_bit_identical(name, request, tmp_path):
    data, model, methods = CASES[name]
    X, y = request.getfixturevalue(data)
    model.fit(X, y)
    _assert_same_results(model, _round_trip(model, tmp_path), X, methods)


def test_round_trip_of_the_object_classifier(tmp_path):
    data = make_object_actions(n_subjects=2, n_repetitions=1, n_objects=(2, 3), random_state=0)
    model = ActorObjectClassifier(
        make_svm_baseline(), object_n_rows=3, object_n_columns=3, random_state=0
    ).fit(data.scenes, data.action_object)
    _assert_same_results(model, _round_trip(model, tmp_path), data.scenes, ["predict"])


def test_round_trip_of_a_tuned_model_needs_its_other_types_named(features, tmp_path):
    pytest.importorskip("optuna", reason="OptunaSearchCV needs the tune extra")
    from skops.io import get_untrusted_types

    from sksom.model_selection import OptunaSearchCV

    X, y = features
    groups = np.arange(len(y)) % 2
    search = OptunaSearchCV(
        make_pipeline(TemporalResampler(), StandardScaler(), SVC()),
        {"temporalresampler__n_frames": Int(3, 6)}, n_trials=2, cv=GroupKFold(2),
        storage=None, random_state=0,
    ).fit(X, y, groups=groups)  # fmt: skip
    path = sksom.save(search, tmp_path / "search.skops")
    with pytest.raises(TypeError, match="types that sksom does not trust: .*optuna"):
        sksom.load(path)
    loaded = sksom.load(path, trusted=get_untrusted_types(file=path))
    np.testing.assert_array_equal(loaded.predict(X), search.predict(X))


def test_file_records_the_version_and_the_layout(skeletons, tmp_path):
    X, y = skeletons
    path = sksom.save(make_svm_baseline().fit(X, y), tmp_path / "m.skops")
    info = sksom.model_info(path)
    assert info["sksom_version"] == sksom.__version__
    assert info["layouts"] == ["msr_action3d"] and info["model"] == "Pipeline"


def _rewrite_info(path, **changes):
    with zipfile.ZipFile(path) as archive:
        members = {name: archive.read(name) for name in archive.namelist()}
    info = json.loads(members["sksom.json"]) | changes
    members["sksom.json"] = json.dumps(info).encode()
    with zipfile.ZipFile(path, "w") as archive:
        for name, content in members.items():
            archive.writestr(name, content)


@pytest.mark.parametrize(
    "changes", [{"sksom_version": "7.3.0"}, {"format": 99}], ids=["version", "format"]
)
def test_file_of_an_incompatible_version_is_refused_by_name(changes, tmp_path):
    path = sksom.save(TemporalResampler(n_frames=3).fit([np.zeros((4, 2))]), tmp_path / "m.skops")
    _rewrite_info(path, **changes)
    with pytest.raises(ValueError, match=r"was saved by sksom .*this is sksom"):
        sksom.load(path)


def test_a_pickle_is_never_loaded(tmp_path):
    path = tmp_path / "model.pkl"
    path.write_bytes(pickle.dumps(TemporalResampler()))
    with pytest.raises(ValueError, match="pickle .*arbitrary code"):
        sksom.load(path)


@pytest.mark.parametrize(
    "content, problem",
    [(b"just some text", "not an sksom model file"), (b"", "not an sksom model file")],
)
def test_a_file_that_is_not_a_model_is_refused(content, problem, tmp_path):
    path = tmp_path / "model.skops"
    path.write_bytes(content)
    with pytest.raises(ValueError, match=problem):
        sksom.load(path)


def test_a_plain_skops_file_is_refused_as_not_written_by_sksom(tmp_path):
    import skops.io

    path = tmp_path / "plain.skops"
    skops.io.dump(TemporalResampler(), path)
    with pytest.raises(ValueError, match="not written by sksom.save"):
        sksom.load(path)


def test_a_missing_file_or_folder_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        sksom.load(tmp_path / "nothing.skops")
    with pytest.raises(FileNotFoundError, match="folder .* does not exist"):
        sksom.save(TemporalResampler(), tmp_path / "no" / "m.skops")


def test_a_foreign_type_needs_trust_and_can_be_trusted(tmp_path):
    model = FunctionTransformer(np.abs, kw_args={"when": datetime.date(2020, 1, 1)})
    path = sksom.save(model, tmp_path / "m.skops")
    with pytest.raises(TypeError, match=r"does not trust: datetime\.date\. If you trust"):
        sksom.load(path)
    for trusted in (["datetime.date"], [datetime.date]):
        assert sksom.load(path, trusted=trusted).kw_args == model.kw_args


def test_saving_leaves_no_temporary_file(tmp_path):
    sksom.save(TemporalResampler(), tmp_path / "m.skops")
    assert [p.name for p in tmp_path.iterdir()] == ["m.skops"]


def _rewrite_schema(path, change):
    with zipfile.ZipFile(path) as archive:
        members = {name: archive.read(name) for name in archive.namelist()}
    members["schema.json"] = json.dumps(change(json.loads(members["schema.json"]))).encode()
    with zipfile.ZipFile(path, "w") as archive:
        for name, content in members.items():
            archive.writestr(name, content)


@pytest.mark.parametrize("module", ["sksom.cli.__main__", "sksom.cli._jobs"])
def test_a_file_naming_a_module_sksom_does_not_register_is_refused_before_any_import(
    module, tmp_path
):
    # Importing sksom.cli.__main__ used to run the command line with the host's arguments and
    # exit: the loader imported any sksom.* module a file named to check its class.
    path = sksom.save(TemporalResampler(n_frames=3).fit([np.zeros((4, 2))]), tmp_path / "m.skops")
    _rewrite_schema(path, lambda schema: schema | {"__module__": module, "__class__": "Anything"})
    script = (
        "import sys, sksom\n"
        f"try:\n    sksom.load({str(path)!r})\nexcept TypeError as error:\n    print(error)\n"
        "print(sorted(name for name in sys.modules if name.startswith('sksom.cli')))\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    refusal, imported = result.stdout.strip().splitlines()
    assert f"does not trust: {module}.Anything" in refusal and refusal.startswith(str(path))
    assert imported == "[]"


def test_the_registered_classes_are_the_public_estimators_and_the_classes_they_hold():
    registered = _registered_types()
    for _, cls in all_estimators():
        assert f"{cls.__module__}.{cls.__qualname__}" in registered
    for type_path in _STATE_CLASSES:  # each names a class where it is defined
        module, _, name = type_path.rpartition(".")
        cls = getattr(importlib.import_module(module), name)
        assert isinstance(cls, type) and (cls.__module__, cls.__qualname__) == (module, name)
    assert len(registered) == len(all_estimators()) + len(_STATE_CLASSES)


@pytest.mark.parametrize(
    "type_path",
    [
        "sksom.maps.SOMTransformer",  # a re-export, not where the class lives
        "sksom.maps._som.np",  # a module imported by sksom
        "sksom.cli._jobs.os.system",
        "sksom.evaluation._compare.ModelResult",  # a class of sksom that no model holds
        "sksom.datasets._ntu.NTUSkeletons",
        "sksomething.Evil",
        "sksom.nosuchmodule.Thing",
    ],
)
def test_a_type_sksom_does_not_register_is_not_trusted(type_path):
    assert type_path not in _registered_types()


@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
def test_model_files_get_the_permissions_of_any_file_the_user_writes(tmp_path, umask):
    model = sksom.SOMTransformer(2, 2, n_epochs=1, random_state=0).fit(np.eye(3))
    previous = os.umask(umask)
    try:
        path = sksom.save(model, tmp_path / "model.skops")
        (tmp_path / "plain.txt").write_text("any file")
    finally:
        os.umask(previous)
    mode = stat.S_IMODE(path.stat().st_mode)
    assert mode == 0o666 & ~umask == stat.S_IMODE((tmp_path / "plain.txt").stat().st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.skops", "plain.txt"]
