"""The fast causal front end against its definition through the steps' public methods."""

import numpy as np
import pytest
from sklearn.pipeline import Pipeline

from sksom.datasets import make_skeleton_actions
from sksom.online import CausalFrontEnd, make_stream_front_end
from sksom.pipelines._testing import small_action_pipeline
from sksom.preprocessing import FrameFlattener, LostTrackingInterpolator, MovingPoseDescriptor
from sksom.skeleton import MSR_ACTION3D
from sksom.utils._lost_tracking import forward_fill_lost, held_joints


@pytest.fixture(scope="module")
def data():
    bunch = make_skeleton_actions(
        n_subjects=2, n_repetitions=1, actions=[1, 13, 16], lost_tracking=0.0, random_state=0
    )
    return bunch.sequences, bunch.target


def _fitted(data, **options):
    X, y = data
    return small_action_pipeline(6, 5, **options).fit(X, y)


def _split(pipeline):
    names = [name for name, _ in pipeline.steps]
    return names.index("first"), names.index("encode")


def _defined_map_outputs(pipeline, frames, context):
    """Each frame's preprocessing: the public transform of its trailing context window."""
    first, encoder = _split(pipeline)
    windows = [frames[max(0, t - context + 1) : t + 1] for t in range(len(frames))]
    preprocessed = Pipeline(pipeline.steps[:first]).transform(windows)
    features = np.stack([window[-1] for window in preprocessed])
    return Pipeline(pipeline.steps[first:encoder]).transform(features)


# Each variant takes another path through the front end: differences at the last
# frame only, a smoothing filter on the windows, an ego frame per frame (whole
# windows), no ego frame (link scaling once per frame), attention and scaling steps,
# grid coordinates without a projection.
VARIANTS = {
    "default": {},
    "no ego frame": {"ego": None},
    "smoothed dynamics": {"window_length": 5},
    "ego per frame": {"per_sequence": False},
    "attention, standardised": {"joints": "arms", "standardize": True},
    "coordinates": {"encoding": "coordinates", "dynamics": (0, 1)},
}


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("context", [2, 40])
def test_map_outputs_equal_public_transform_of_context_windows(data, variant, context):
    pipeline = _fitted(data, **VARIANTS[variant])
    frames = np.concatenate(data[0][:2])
    front = CausalFrontEnd(pipeline, context)
    positions = np.arange(len(frames))
    fast = front.map_outputs(front.prepare(frames), front.window_starts(0, positions), positions)
    np.testing.assert_allclose(fast, _defined_map_outputs(pipeline, frames, context), atol=1e-9)


@pytest.mark.parametrize("kind", ["moving_pose", "map"])
@pytest.mark.parametrize("context", [2, 40])
def test_stream_front_ends_equal_public_transform_of_context_windows(data, kind, context):
    """The stream recognizer's front ends: all steps before no encoder, each a window's end."""
    X, _ = data
    pipeline = make_stream_front_end(kind, first_n_rows=5, first_n_columns=5, random_state=0).fit(X)
    frames = np.concatenate(X[:2])
    front = CausalFrontEnd(pipeline, context)
    positions = np.arange(len(frames))
    fast = front.map_outputs(front.prepare(frames), front.window_starts(0, positions), positions)
    windows = [frames[max(0, t - context + 1) : t + 1] for t in positions]
    defined = np.stack([out[-1] for out in pipeline.transform(windows)])
    np.testing.assert_allclose(fast, defined, atol=1e-9)
    # The moving pose looks back 5 frames, not the whole context.
    assert front.lookback == (min(context, 5) if kind == "moving_pose" else context)


def _with_gaps(frames, gaps):
    """A copy of ``frames`` with each ``(joint, start, stop)`` set to NaN."""
    frames = frames.copy()
    for joint, start, stop in gaps:
        frames[start:stop, joint] = np.nan
    return frames


@pytest.mark.parametrize("context", [3, 12, 40])
def test_a_closed_gap_is_refilled_in_the_window_as_the_cleaning_step_fills_it(data, context):
    """Each frame's output: its window held (a joint seen up to then holds its bone), every gap
    that has closed by the window's last frame given back as NaN, then the public transform."""
    X, _ = data
    pipeline = Pipeline([
        ("clean", LostTrackingInterpolator(pose_model=None)),  # a stream fills from the tracks
        ("moving_pose", MovingPoseDescriptor()),
        ("flatten", FrameFlattener()),
    ]).fit(X)  # fmt: skip
    frames = X[0][:60]
    # A hand and its wrist (its parent) gone over overlapping frames, a foot from the start.
    hand, wrist, foot = (MSR_ACTION3D.index(j) for j in ("left_hand", "left_wrist", "left_foot"))
    gappy = _with_gaps(frames, [(hand, 10, 22), (wrist, 15, 30), (foot, 0, 6), (hand, 50, 60)])
    front = CausalFrontEnd(pipeline, context)
    repaired, _ = forward_fill_lost(gappy, np.zeros(len(gappy), dtype=int), layout=front.layout)
    positions = np.arange(len(gappy))
    fast = front.map_outputs(
        front.prepare(repaired), front.window_starts(0, positions), positions, held_joints(gappy)
    )
    missing = np.isnan(gappy).any(axis=2)
    windows = []
    for t in positions:
        start = max(0, t - context + 1)
        window = repaired[start : t + 1].copy()
        seen_later = np.flip(np.logical_or.accumulate(~np.flip(missing[start : t + 1]), axis=0))
        window[missing[start : t + 1] & seen_later] = np.nan
        windows.append(window)
    defined = np.stack([out[-1] for out in pipeline.transform(windows)])
    np.testing.assert_allclose(fast, defined, atol=1e-9)
    # Without the mask the held joints stand: the outputs differ once a gap has closed.
    held = front.map_outputs(front.prepare(repaired), front.window_starts(0, positions), positions)
    assert not np.allclose(held[22:26], fast[22:26])
