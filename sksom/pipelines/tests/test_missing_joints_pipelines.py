"""Missing joints through the ready-made models: no step after the cleaning ever sees a NaN."""

import numpy as np
import pytest

from sksom.datasets import make_skeleton_actions
from sksom.online import StreamRecognizer, make_action_stream
from sksom.pipelines import make_action_pipeline, make_moving_pose_baseline, make_svm_baseline
from sksom.preprocessing import LostTrackingInterpolator
from sksom.skeleton import MSR_ACTION3D
from sksom.utils._lost_tracking import forward_fill_lost


def _with_missing_joints(sequences, rng, fraction):
    damaged = []
    for seq in sequences:
        copy = np.array(seq, dtype=np.float64)
        copy[rng.random(copy.shape[:2]) < fraction] = np.nan
        copy[rng.integers(len(copy))] = np.nan  # and a frame with no joint at all
        damaged.append(copy)
    return damaged


@pytest.fixture(scope="module")
def actions():
    data = make_skeleton_actions(n_subjects=2, n_repetitions=2, actions=[1, 2, 13], random_state=0)
    return data.sequences, data.target


def _hierarchy(variant):
    second = {"second_n_rows": 4, "second_n_columns": 4} if variant in ("ordered", "thesis") else {}
    return lambda: make_action_pipeline(
        variant=variant, first_n_rows=5, first_n_columns=5, random_state=0, **second
    )


MODELS = {
    **{variant: _hierarchy(variant) for variant in ("likelihood", "pyramid", "ordered", "thesis")},
    "svm": make_svm_baseline,
    "moving pose": make_moving_pose_baseline,
}


@pytest.mark.parametrize("seed", range(2))
@pytest.mark.parametrize("fraction", [0.1, 0.5])
@pytest.mark.parametrize("name", MODELS)
def test_no_nan_reaches_any_step_after_the_cleaning(actions, name, fraction, seed):
    X, y = actions
    damaged = _with_missing_joints(X, np.random.default_rng(seed), fraction)
    model = MODELS[name]().fit(damaged, y)
    Xt = damaged
    for step_name, step in model.steps[:-1]:
        Xt = step.transform(Xt)
        values = Xt if isinstance(Xt, np.ndarray) else np.concatenate([np.ravel(s) for s in Xt])
        assert np.isfinite(values).all(), f"NaN or inf after step {step_name!r}"
    assert set(model.predict(damaged)) <= set(y)


@pytest.mark.parametrize("relative_to", ["parent", None])
def test_the_stream_holds_a_missing_joint_as_the_causal_cleaning_does(relative_to):
    rng = np.random.default_rng(0)
    frames = make_skeleton_actions(n_subjects=1, n_repetitions=1, actions=[1], random_state=0)
    seq = _with_missing_joints(frames.sequences, rng, 0.3)[0]
    seq[0] = frames.sequences[0][0]  # every joint seen in the first frame
    layout = MSR_ACTION3D if relative_to else None
    held, observed = forward_fill_lost(seq, np.zeros(len(seq), dtype=np.int64), layout=layout)
    # The causal cleaning: the tracks' hold, without the (offline) pose model.
    causal = LostTrackingInterpolator(method="hold", relative_to=relative_to, pose_model=None)
    causal = causal.fit_transform([seq])
    assert observed.all()
    # The same sums in another order: equal up to a rounding of the coordinates.
    scale = np.abs(held).max()
    np.testing.assert_allclose(held, causal[0], rtol=0, atol=8 * np.finfo(float).eps * scale)


def test_the_stream_recognizer_takes_frames_with_missing_joints(actions):
    X, y = actions
    recognizer = StreamRecognizer(random_state=0).fit(X, y)
    stream = make_action_stream(X, y, random_state=0)
    frames = _with_missing_joints([stream.frames], np.random.default_rng(1), 0.2)[0]
    frames[5, :, 0] = np.inf
    with pytest.raises(ValueError, match="Frame 5 of the stream contains inf; mark a missing joint with NaN"):  # fmt: skip
        recognizer.fresh().update_many(frames)
    frames[5] = np.nan
    one_call = recognizer.fresh().update_many(frames)
    fresh = recognizer.fresh()
    by_frame = [fresh.update(frame) for frame in frames]
    np.testing.assert_array_equal(one_call, by_frame)
    assert set(one_call) <= {*y, recognizer.unknown_label}


def test_the_stream_recognizer_learns_from_sequences_with_missing_joints(actions):
    X, y = actions
    damaged = _with_missing_joints(X, np.random.default_rng(2), 0.2)
    recognizer = StreamRecognizer(random_state=0).fit(damaged, y)
    stream = make_action_stream(X, y, random_state=0)
    shown = recognizer.fresh().update_many(stream.frames)
    # Its training streams are built from the sequences: a NaN there would leave only
    # the background, which is what it showed before the training joints were held.
    assert set(shown) - {recognizer.unknown_label}
    assert np.isnan(damaged[0]).any(), "the training sequences must not be modified"


def test_the_stream_never_fills_a_joint_from_the_pose_model(actions, monkeypatch):
    # The offline default blends the pose model in; a stream keeps the tracks' causal fill,
    # in its training sequences and its frames alike.
    def pose_fill(*args, **kwargs):
        raise AssertionError("a joint of the stream was filled from the pose model")

    monkeypatch.setattr("sksom.preprocessing._clean._conditionals", pose_fill)
    X, y = actions
    rng = np.random.default_rng(3)
    recognizer = StreamRecognizer(random_state=0).fit(_with_missing_joints(X, rng, 0.2), y)
    stream = make_action_stream(X, y, random_state=0)
    frames = _with_missing_joints([stream.frames], rng, 0.2)[0]
    assert set(recognizer.fresh().update_many(frames)) <= {*y, recognizer.unknown_label}
    with pytest.raises(AssertionError, match="pose model"):  # the offline default does
        make_action_pipeline(first_n_rows=5, first_n_columns=5).fit(
            _with_missing_joints(X, rng, 0.2), y
        ).predict(_with_missing_joints(X, rng, 0.2))
