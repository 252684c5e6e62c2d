"""Bad and edge-case input: every case gets the exact error type and a message naming the problem.

Three parts: the sequence contract on every public sequence estimator (found by
``all_estimators``), specific cases of the pipelines, classifiers, layouts, readers and
model files, and the command line, which must stop before any work with exit code 2 and
one line.

Issue #24's list of bad inputs, item by item, and the test of each:

- ``fit([], [])``, ``predict([])`` (default and ordered variants):
  ``test_no_sequence_to_fit_or_predict_is_named``; every sequence estimator:
  ``test_sequence_contract_errors[...-no-sequences]``.
- one ``(T, 20, 3)`` array to ``predict``:
  ``test_one_skeleton_array_to_predict_says_how_it_was_read``; to
  ``LostTrackingInterpolator.fit_transform``:
  ``test_one_skeleton_array_to_the_cleaner_says_how_it_was_read``.
- a 1-D array as one sequence: ``test_a_one_dimensional_array_among_the_sequences_is_named``.
- ``(T, 20, 2)`` coordinates on the default 3-D layout: ``tests/test_bad_input_pose.py``
  (``test_2d_frames_with_the_default_3d_layout_are_an_error_not_a_silent_fit``).
- an unfitted ``StreamRecognizer().update_many``, ``segment`` of no frames, and two fits
  with one ``random_state``: ``tests/test_bad_input_online.py``.
- NTU ``.skeleton`` files cut inside a frame's joints, with a negative frame count, more
  frames than the count, or text after the last frame:
  ``test_ntu_file_that_breaks_the_format_is_named_at_its_line`` and
  ``test_ntu_load_does_not_skip_a_file_with_a_negative_count``.
- model files that are joblib or pickle files, empty, truncated, corrupted, or without
  ``schema.json``: ``test_model_file_that_is_not_a_whole_model_names_the_file_and_the_reason``
  (a crafted file naming a module: ``tests/test_persistence.py``).
- the growing grid's subset invariance at its defaults: ``tests/test_common.py``.
"""

import dataclasses
import io
import pickle
import warnings
import zipfile

import joblib
import numpy as np
import pytest
from sklearn.preprocessing import StandardScaler

import sksom
from sksom.base import SequenceEstimatorMixin
from sksom.cli import main
from sksom.datasets import (
    load_msr_action3d,
    load_ntu_rgbd,
    make_skeleton_actions,
    read_ntu_skeleton,
    read_skeleton_file,
)
from sksom.features import TemporalResampler
from sksom.hierarchy import MapLabelClassifier
from sksom.maps import SOMTransformer
from sksom.pipelines import make_action_pipeline, make_svm_baseline
from sksom.pipelines._testing import small_action_pipeline
from sksom.preprocessing import (
    EgoCentricTransformer,
    FrameWise,
    LinkScaler,
    LostTrackingInterpolator,
)
from sksom.skeleton import SkeletonLayout, get_layout
from sksom.utils.discovery import all_estimators


@pytest.fixture(scope="module")
def skeletons():
    X, y = make_skeleton_actions(
        n_subjects=2, n_repetitions=1, actions=[1, 2], random_state=0, return_X_y=True
    )
    return [s.astype(np.float64) for s in X], y


def _small_hierarchy(**params):
    return small_action_pipeline(
        4, 3, first_n_epochs=1, second_n_epochs=1, n_components=3, **params
    )


# -- the sequence contract, on every public sequence estimator ---------------------------

QUICK = {
    "SOMTransformer": lambda c: c(3, 3, n_epochs=1, random_state=0),
    "GrowingGridTransformer": lambda c: c(max_units=6, growth_steps=2, fine_tuning_steps=2,
                                          random_state=0),
    "FrameWise": lambda c: c(StandardScaler()),
    "OrderedVectorEncoder": lambda c: c(length=3),
    "TemporalResampler": lambda c: c(n_frames=4),
    "ForeshorteningDepth": lambda c: c(layout=dataclasses.replace(
        get_layout("msr_action3d"), name="msr_2d", n_dims=2)),
}  # fmt: skip
SEQUENCE_ESTIMATORS = {
    name: cls for name, cls in all_estimators() if issubclass(cls, SequenceEstimatorMixin)
}


def _make(name):
    cls = SEQUENCE_ESTIMATORS[name]
    return QUICK.get(name, lambda c: c())(cls)


def _with(X, i, frame, value):
    X = [s.copy() for s in X]
    X[i][frame] = value
    return X


def _fit(name, X, y):
    return _make(name).fit(X, y)


def _output(estimator, X):
    return estimator.transform(X) if hasattr(estimator, "transform") else estimator.predict(X)


# (case, what it does to (name, X, y), error type, what the message must say)
CONTRACT_CASES = {
    "generator": (lambda n, X, y: _fit(n, (s for s in X), y), TypeError,
                  r"X is an iterator \(generator\).*list\(X\)"),
    "no-sequences": (lambda n, X, y: _fit(n, [], None), ValueError,
                     "X contains no sequences"),
    "nan-frame": (lambda n, X, y: _fit(n, _with(X, 1, 3, np.nan), y), ValueError,
                  r"Sequence 1 contains NaN .* frame 3"),
    "absurd-magnitude": (lambda n, X, y: _fit(n, _with(X, 1, 2, 1e300), y), ValueError,
                         r"Sequence 1 has values beyond .*frame 2"),
    "labels-count": (lambda n, X, y: _fit(n, X, y[:-1]), ValueError,
                     r"X has 4 sequence\(s\) but y has 3 label\(s\)"),
    "mixed-label-kinds": (lambda n, X, y: _fit(n, X, [1, "a", 2, "b"]), TypeError,
                          "y mixes labels of kinds number and str"),
    "text-values": (lambda n, X, y: _fit(n, [np.full((3, 20, 3), "x")], None), ValueError,
                    "Sequence 0 cannot be read as a float array"),
    "ragged-frames": (lambda n, X, y: _fit(n, [X[0], X[1][:, :5]], None), ValueError,
                      r"Sequence 1 has frames of shape \(5, 3\), but sequence 0 has \(20, 3\)"),
    "other-frames-at-transform": (
        lambda n, X, y: _output(_fit(n, X, y), [X[0][:, :5]]), ValueError,
        r"Sequence 0 has frames of shape \(5, 3\), but the estimator expects \(20, 3\)"),
    "complex-values": (lambda n, X, y: _fit(n, [X[0] * 1j], None), ValueError, "complex"),
}  # fmt: skip


def _applies(name, case):
    # LostTrackingInterpolator's job is to repair NaN frames; FrameWise passes NaN on to an
    # inner estimator that allows it (StandardScaler here).
    passes_nan = name in ("LostTrackingInterpolator", "FrameWise")
    return not (case == "nan-frame" and passes_nan)


@pytest.mark.parametrize(
    "name, case",
    [(n, c) for n in SEQUENCE_ESTIMATORS for c in CONTRACT_CASES if _applies(n, c)],
)
def test_sequence_contract_errors(name, case, skeletons):
    action, error, message = CONTRACT_CASES[case]
    X, y = skeletons
    X, y = X[:4], y[:4]
    if getattr(_make(name).get_params().get("layout"), "n_dims", 3) == 2:
        X = [s[..., :2] for s in X]  # 2-D keypoints for a step of 2-D keypoints
        message = message.replace(r", 3\)", r", 2\)")
    if _make(name).__sklearn_tags__().input_tags.positive_only:
        X = [np.abs(s) for s in X]  # e.g. map activity: valid data but for the case's fault
    with pytest.raises(error, match=message):
        action(name, X, y)


def test_lost_tracking_repairs_nan_instead_of_failing(skeletons):
    X, _ = skeletons
    repaired = _fit("LostTrackingInterpolator", _with(X, 1, 3, np.nan), None).transform(X)
    assert all(np.isfinite(s).all() for s in repaired)


# -- one sequence passed as the whole collection ------------------------------------------


@pytest.mark.parametrize("model", ["hierarchy", "svm", "ego"])
def test_one_skeleton_array_as_X_says_pass_a_list(model, skeletons):
    X, _ = skeletons
    estimator = {"hierarchy": _small_hierarchy(), "svm": make_svm_baseline(),
                 "ego": EgoCentricTransformer()}[model]  # fmt: skip
    with pytest.raises(ValueError, match=r"one skeleton sequence, pass \[X\]"):
        estimator.fit(X[0], np.zeros(len(X[0])))


def test_a_list_of_single_frames_says_what_was_read(skeletons):
    X, _ = skeletons
    with pytest.raises(ValueError, match=rf"read as {len(X[0])} sequences of feature frames"):
        EgoCentricTransformer().fit(list(X[0]))


@pytest.mark.parametrize("variant", ["likelihood", "ordered"])
def test_one_skeleton_array_to_predict_says_how_it_was_read(variant, skeletons):
    X, y = skeletons
    model = _fitted_variant(variant, X, y)
    with pytest.raises(ValueError, match=r"expects \(20, 3\).* X was read as .* pass \[X\]"):
        model.predict(X[0])


def test_one_skeleton_array_to_the_cleaner_says_how_it_was_read(skeletons):
    X, _ = skeletons
    one = X[0].copy()
    one[4] = 0.0  # a frame the sensor lost: read as a "sequence" of 20 lost "frames"
    with pytest.raises(ValueError, match=r"sequence\(s\) 4 have no good frame.* pass \[X\]"):
        LostTrackingInterpolator().fit_transform(one)


# -- no sequence, and a sequence of one dimension ------------------------------------------


def _fitted_variant(variant, X, y):
    if variant == "ordered":
        return _small_hierarchy().fit(X, y)
    return make_action_pipeline(first_n_rows=4, first_n_columns=4, random_state=0).fit(X, y)


@pytest.mark.parametrize("variant", ["likelihood", "ordered"])
def test_no_sequence_to_fit_or_predict_is_named(variant, skeletons):
    X, y = skeletons
    unfitted = make_action_pipeline(variant=variant)
    with pytest.raises(ValueError, match="X contains no sequences; at least one is needed"):
        unfitted.fit([], [])
    with pytest.raises(ValueError, match="X contains no sequences; at least one is needed"):
        _fitted_variant(variant, X, y).predict([])


@pytest.mark.parametrize("position", [0, 2], ids=["first", "later"])
@pytest.mark.parametrize("model", ["hierarchy", "svm", "cleaner"])
def test_a_one_dimensional_array_among_the_sequences_is_named(model, position, skeletons):
    X, y = skeletons
    sequences = list(X[:3])
    sequences[position] = np.zeros(60)  # one frame's values, without the time axis
    estimator = {"hierarchy": make_action_pipeline(), "svm": make_svm_baseline(),
                 "cleaner": LostTrackingInterpolator()}[model]  # fmt: skip
    message = rf"Sequence {position} has shape \(60,\); a sequence must be time first"
    with pytest.raises(ValueError, match=message):
        estimator.fit(sequences, y[:3])


# -- pipelines -----------------------------------------------------------------------------


def test_label_count_fails_before_any_map_trains(skeletons, monkeypatch):
    X, y = skeletons

    def trained(*args, **kwargs):
        raise AssertionError("a map trained before the labels were checked")

    monkeypatch.setattr(SOMTransformer, "_fit", trained)
    expected = rf"X has {len(X)} sequence\(s\) but y has {len(X) - 1} label\(s\)"
    with pytest.raises(ValueError, match=expected):
        _small_hierarchy().fit(X, y[:-1])


@pytest.mark.parametrize(
    "params, message",
    [
        (
            {"variant": "ordered", "n_components": 0},
            "n_components must be a positive int or 'all'; got 0",
        ),
        (
            {"variant": "ordered", "n_components": 2.5},
            "n_components must be a positive int or 'all'; got 2.5",
        ),
        ({"first_n_rows": 0}, "first_n_rows must be a positive int; got 0"),
        (
            {"variant": "ordered", "second_n_columns": 2.5},
            "second_n_columns must be a positive int",
        ),
        ({"first_n_columns": "big"}, "first_n_columns must be a positive int; got 'big'"),
        ({"first": "kohonen"}, "Unknown map kind 'kohonen'"),
        ({"variant": "ordered", "encoding": "winners"}, "Unknown encoding 'winners'"),
    ],
)
def test_action_pipeline_parameters_are_named(params, message):
    with pytest.raises(ValueError, match=message):
        make_action_pipeline(**params)


def test_short_sequences_fit_with_a_smaller_projection(skeletons):
    X, y = skeletons
    two_frames = [s[:2] for s in X]
    n = 2 * len(X)
    with pytest.warns(
        UserWarning,
        match=rf"allow at most {n} components; PCA keeps {n} instead "
        r"of n_components=20",
    ):
        model = small_action_pipeline(4, 3, first_n_epochs=1, second_n_epochs=1)
        model.fit(two_frames, y)
    assert model.named_steps["project"].estimator_.n_components_ == n
    assert set(model.predict(two_frames)) <= set(y)


def test_absurd_coordinates_are_refused_at_predict(skeletons):
    X, y = skeletons
    model = make_svm_baseline().fit(X, y)
    with pytest.raises(ValueError, match=r"Sequence 0 has values beyond .*1e\+300"):
        model.predict_proba([np.full_like(X[0], 1e300)]) if hasattr(
            model, "predict_proba"
        ) else model.predict([np.full_like(X[0], 1e300)])


def test_int32_overflow_in_one_frame_is_named_with_the_layout(skeletons):
    X, y = skeletons
    with pytest.raises(
        ValueError,
        match=r"Sequence 2 has values beyond \+-10000 \(largest "
        r"\|value\| 2.15e\+09\).*frame 5.*'msr_action3d'",
    ):
        _small_hierarchy().fit(_with(X, 2, 5, np.float64(2**31 - 1)), y)


def test_the_coordinate_limit_is_the_layouts_and_configurable(skeletons):
    X, _ = skeletons
    tight = dataclasses.replace(get_layout("msr_action3d"), max_coordinate=1.0)
    with pytest.raises(ValueError, match=r"beyond \+-1 .*the limit is the layout's max_coordinate"):
        LinkScaler(layout=tight).fit(X)
    loose = dataclasses.replace(get_layout("msr_action3d"), max_coordinate=1e12)
    assert len(LinkScaler(layout=loose).fit_transform(_with(X, 0, 0, 2.1e9))) == len(X)


@pytest.mark.parametrize("limit", [0, -1.0, "big"])
def test_a_layout_limit_must_be_positive(limit):
    with pytest.raises(ValueError, match="max_coordinate must be a positive number"):
        SkeletonLayout("arm", ["a", "b"], [None, 0], max_coordinate=limit)


def test_a_zero_padded_array_warns_that_padding_is_nan(skeletons):
    X, _ = skeletons
    padded = np.zeros((2, 80, 20, 3))
    padded[0, : len(X[0])], padded[1, : len(X[1])] = X[0], X[1]
    message = rf"end in all-zero frames: sequence 0 \({80 - len(X[0])} frames\).*pads with NaN"
    with pytest.warns(UserWarning, match=message):
        FrameWise(StandardScaler()).fit(padded)


def test_nan_padding_does_not_warn(skeletons):
    X, _ = skeletons
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        FrameWise(StandardScaler()).fit(
            sksom.utils.pad_sequences([s.reshape(len(s), -1) for s in X])
        )


def test_a_layout_with_other_joints_is_named(skeletons):
    X, _ = skeletons
    with pytest.raises(ValueError, match="frames have 15 joints but layout 'msr_action3d' has 20"):
        EgoCentricTransformer().fit([s[:, :15] for s in X])


# -- the labelling layer -------------------------------------------------------------------


def test_labelling_layer_mixed_label_kinds():
    with pytest.raises(TypeError, match="y mixes labels of kinds number and str"):
        MapLabelClassifier().fit(np.eye(3), np.array([1, "a", 2], dtype=object))


def test_labelling_layer_all_unlabelled():
    with pytest.raises(ValueError, match=r"All samples are unlabelled \(-1\)"):
        MapLabelClassifier().fit(np.eye(3), [-1, -1, -1])


def test_labelling_layer_partial_fit_needs_classes():
    with pytest.raises(ValueError, match="classes must be passed on the first call"):
        MapLabelClassifier().partial_fit(np.eye(3), [0, 1, 0])


def test_labelling_layer_partial_fit_unknown_label():
    clf = MapLabelClassifier().partial_fit(np.eye(3), [0, 1, 0], classes=[0, 1])
    with pytest.raises(ValueError, match=r"labels \[7\] not in classes_"):
        clf.partial_fit(np.eye(3), [0, 7, 0])


# -- readers -------------------------------------------------------------------------------


def _write_msr(folder, name, frames):
    rows = np.concatenate([frames.reshape(-1, 3), np.ones((frames.size // 3, 1))], axis=1)
    np.savetxt(folder / f"{name}_skeleton3D.txt", rows, fmt="%.4f")


@pytest.fixture
def msr_folder(tmp_path, skeletons):
    X, _ = skeletons
    folder = tmp_path / "msr_action3d"
    folder.mkdir()
    for action in (1, 2):
        _write_msr(folder, f"a{action:02d}_s01_e01", X[action - 1][:10])
    return folder


def test_reader_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="nothing.txt"):
        read_skeleton_file(tmp_path / "nothing.txt")


def test_reader_names_the_bad_line(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("1 2 3 1\n" * 5 + "1 two 3 1\n" + "1 2 3 1\n" * 14)
    with pytest.raises(ValueError, match=r"bad.txt.*line 6"):
        read_skeleton_file(path)


def test_reader_truncated_frame(tmp_path):
    path = tmp_path / "short.txt"
    path.write_text("1 2 3 1\n" * 30)
    with pytest.raises(ValueError, match=r"short.txt.*30"):
        read_skeleton_file(path)


def _ntu_lines(n_frames=4):
    """An NTU .skeleton file of one body, as lines: the frame count, then 28 lines a frame
    (body count, body values, joint count, 25 joint lines)."""
    rng = np.random.default_rng(0)
    lines = [str(n_frames)]
    for _ in range(n_frames):
        lines += ["1", "72057594037931691 0 1 1 1 1 0 -0.1 0.05 2", "25"]
        lines += [" ".join(f"{v:.4f}" for v in rng.normal(size=12)) for _ in range(25)]
    return lines


NTU_FILES = {
    # case: (the lines, given a good 4-frame file's; what the message must say)
    "cut inside frame 3's joints": (
        lambda lines: lines[: 1 + 3 * 28 + 3 + 10],
        r"ends at line 98, inside the joint lines of frame 3 \(lines 89 to 113\)",
    ),
    "negative frame count": (
        lambda lines: ["-3", *lines[1:]],
        r"line 1: the number of frames must be 0 or more",
    ),
    "negative body count": (
        lambda lines: [*lines[:29], "-2", *lines[30:]],
        r"line 30: the body count of frame 1 must be 0 or more; got -2",
    ),
    "more frames than the header says": (
        lambda lines: ["3", *lines[1:]],
        r"line 86: more text after the last of the 3 frames",
    ),
    "trailing garbage": (
        lambda lines: [*lines, "end of recording"],
        r"line 114: more text after the last of the 4 frames .*'end of recording'",
    ),
}


@pytest.mark.parametrize("case", list(NTU_FILES))
def test_ntu_file_that_breaks_the_format_is_named_at_its_line(case, tmp_path):
    edit, message = NTU_FILES[case]
    path = tmp_path / "S001C001P001R001A001.skeleton"
    path.write_text("\n".join(edit(_ntu_lines())) + "\n")
    with pytest.raises(ValueError, match=message) as error:
        read_ntu_skeleton(path)
    assert str(error.value).startswith(str(path))


def test_ntu_load_does_not_skip_a_file_with_a_negative_count(tmp_path):
    folder = tmp_path / "ntu_rgbd"
    folder.mkdir()
    (folder / "S001C001P001R001A001.skeleton").write_text("\n".join(_ntu_lines()) + "\n")
    (folder / "S001C001P002R001A001.skeleton").write_text("-3\n")
    with pytest.raises(ValueError, match=r"P002R001A001.skeleton, line 1: the number of frames"):
        load_ntu_rgbd(folder, lazy=False)


@pytest.mark.parametrize("name", ["a21_s01_e01", "a00_s01_e01", "a01_s11_e01", "a01_s01_e00"])
def test_msr_files_outside_the_datasets_ranges_warn_and_are_left_out(name, msr_folder, skeletons):
    X, _ = skeletons
    _write_msr(msr_folder, name, X[0][:10])
    with pytest.warns(
        UserWarning,
        match=rf"ignored 1 file\(s\) whose numbers are outside "
        rf"MSR-Action3D's ranges .*{name}",
    ):
        data = load_msr_action3d(msr_folder)
    assert name not in data.ids and set(data.target) == {1, 2}


def test_msr_path_that_is_a_file(tmp_path):
    path = tmp_path / "a01_s01_e01_skeleton3D.txt"
    path.write_text("1 2 3 1\n")
    with pytest.raises(NotADirectoryError, match="is a file; give the MSR-Action3D folder"):
        load_msr_action3d(path)


def test_msr_needs_a_folder(monkeypatch):
    monkeypatch.delenv("SKSOM_DATA", raising=False)
    with pytest.raises(ValueError, match="SKSOM_DATA is not set"):
        load_msr_action3d()


def test_msr_action_out_of_range(msr_folder):
    with pytest.raises(
        ValueError,
        match=r"actions must be a non-empty selection of integers "
        r"from 1 to 20; got \[21\]",
    ):
        load_msr_action3d(msr_folder, actions=[21])


# -- model files ---------------------------------------------------------------------------


def _saved_model(folder):
    return sksom.save(TemporalResampler(n_frames=3).fit([np.zeros((4, 2))]), folder / "m.skops")


def _with_members(folder, members):
    """A zip archive holding ``members`` ({name: bytes}), as a crafted or damaged file would."""
    path = folder / "crafted.skops"
    with zipfile.ZipFile(path, "w") as archive:
        for name, content in members.items():
            archive.writestr(name, content)
    return path


def _members(path):
    with zipfile.ZipFile(path) as archive:
        return {name: archive.read(name) for name in archive.namelist()}


def _flip_a_byte_of_the_schema(data):
    damaged = bytearray(data)
    damaged[data.index(b'"__class__"') + 3] ^= 0x20  # inside schema.json's stored bytes
    return bytes(damaged)


MODEL_FILES = {
    # case: (what the file holds, given a good model file's bytes and members; the reason)
    "empty": (lambda data, members: b"", r"is empty \(0 bytes\)"),
    "random bytes": (lambda data, members: bytes(range(256)) * 4, "neither a skops archive"),
    "text": (lambda data, members: b"weights", "neither a skops archive .*nor a pickle"),
    "pickle": (lambda data, members: pickle.dumps({"weights": [1, 2]}), "is a pickle .*arbitrary"),
    "joblib": (lambda data, members: _joblib_bytes(), "is a pickle .*joblib.dump"),
    "compressed joblib": (
        lambda data, members: _joblib_bytes(compress=3),
        "is a compressed pickle .*arbitrary",
    ),
    "cut in half": (lambda data, members: data[: len(data) // 2], "cut short or damaged"),
    "end cut off": (lambda data, members: data[:-10], "cut short or damaged"),
    "a byte changed": (
        lambda data, members: _flip_a_byte_of_the_schema(data),
        "schema.json fails its CRC-32",
    ),
    "zip of other files": ({"notes.txt": b"hello"}, "has no sksom.json: it was not written"),
    "no schema.json": (
        lambda data, members: {"sksom.json": members["sksom.json"]},
        "has no schema.json",
    ),
    "schema.json not JSON": (
        lambda data, members: members | {"schema.json": b"{not json"},
        "skops cannot read the model's description in schema.json",
    ),
    "schema.json not a description": (
        lambda data, members: members | {"schema.json": b"[1, 2]"},
        "skops cannot read the model's description in schema.json",
    ),
    "sksom.json not JSON": (
        lambda data, members: members | {"sksom.json": b"{"},
        "sksom.json is damaged",
    ),
}


def _joblib_bytes(**options):
    buffer = io.BytesIO()
    joblib.dump({"weights": [1, 2]}, buffer, **options)
    return buffer.getvalue()


@pytest.mark.parametrize("case", list(MODEL_FILES))
def test_model_file_that_is_not_a_whole_model_names_the_file_and_the_reason(case, tmp_path):
    good = _saved_model(tmp_path)
    content, reason = MODEL_FILES[case]
    content = content(good.read_bytes(), _members(good)) if callable(content) else content
    if isinstance(content, dict):
        path = _with_members(tmp_path, content)
    else:
        path = tmp_path / "model.skops"
        path.write_bytes(content)
    with pytest.raises(ValueError, match=reason) as error:
        sksom.load(path)
    assert str(error.value).startswith(str(path))


def test_model_file_missing(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"Model file .*gone.skops does not exist"):
        sksom.load(tmp_path / "gone.skops")


# -- the command line: one line, exit code 2, before any work ------------------------------


@pytest.fixture
def no_training(monkeypatch):
    """Any training or data generation fails the test: the CLI must stop before it."""
    from sksom.cli import _jobs
    from sksom.cli import _stream as _cli

    def never(*args, **kwargs):
        raise AssertionError("the command started working before checking its arguments")

    monkeypatch.setattr(_cli, "make_skeleton_actions", never)  # stream: data come first
    monkeypatch.setattr(_jobs, "load_data", never)  # demo, evaluate, compare, tune, data


def _stderr_line(capsys):
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    return err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["stream", "--frame-rate", "0"], "argument --frame-rate: must be > 0.0, got 0"),
        (["stream", "--frame-rate", "fast"], "argument --frame-rate: a number is needed"),
        (["stream", "--speed", "-1"], "argument --speed: must be >= 0.0, got -1"),
        (["stream", "--file", "/no/such/file.txt"], "file /no/such/file.txt does not exist"),
        (["stream", "--model", "/no/such/model.skops"], "model.skops does not exist"),
        (["stream", "--context", "-3"], "argument --context: must be > 0, got -3"),
        (["stream", "--idle", "-1", "4"], "argument --idle: must be >= 0, got -1"),
        (["stream", "--save-model", "/no/such/dir/m.skops"], "folder /no/such/dir does not exist"),
        (["demo", "--n-subjects", "0"], "argument --n-subjects: must be > 0, got 0"),
        (["demo", "--seed", "-5"], "argument --seed: must be >= 0, got -5"),
        (["tune", "--trials", "0"], "argument --trials: must be > 0, got 0"),
        (["tune", "--timeout", "0"], "argument --timeout: must be > 0.0, got 0"),
        (["evaluate", "--splits", "0"], "argument --splits: must be > 0, got 0"),
        (["data", "--path", "/no/such/folder"], "folder /no/such/folder does not exist"),
        (["stream", "--no-such-option"], "unrecognized arguments: --no-such-option"),
        (["demo", "--out", __file__], "is a file, not a folder"),
        (["compare", "--out", f"{__file__}/figures"], "is not writable"),
    ],
)
def test_cli_rejects_bad_arguments_at_once(argv, message, capsys, no_training):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    assert message in _stderr_line(capsys)


@pytest.mark.parametrize(
    "content, message",
    [
        (b"not a model", "is not an sksom model file"),
        (pickle.dumps({"a": 1}), "is a pickle (as pickle.dump and joblib.dump write)"),
    ],
)
def test_cli_rejects_a_model_file_that_is_not_a_model(
    content, message, tmp_path, capsys, no_training
):
    path = tmp_path / "model.skops"
    path.write_bytes(content)
    assert main(["stream", "--model", str(path), "--speed", "0"]) == 2
    line = _stderr_line(capsys)
    assert message in line and line.startswith("sksom stream: error: --model")


def test_cli_rejects_an_idle_range_upside_down(capsys, no_training):
    assert main(["stream", "--idle", "5", "2", "--speed", "0"]) == 2
    assert "--idle: LOW must be <= HIGH; got 5 2" in _stderr_line(capsys)


def test_cli_rejects_a_skeleton_file_that_is_not_one(tmp_path, capsys, no_training):
    path = tmp_path / "stream.txt"
    path.write_text("hello world\n")
    assert main(["stream", "--file", str(path), "--speed", "0"]) == 2
    assert "stream.txt" in _stderr_line(capsys)
