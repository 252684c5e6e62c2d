"""Bad input to the online recognizer: exact error type, message naming the problem.

The checks themselves belong to ``sksom.online`` (issue #12); these cases complete the
bad-input suite of ``tests/test_bad_input.py``.
"""

import numpy as np
import pytest
from sklearn.exceptions import NotFittedError

from sksom.datasets import make_skeleton_actions
from sksom.online import StreamRecognizer, segment
from sksom.pipelines import make_action_pipeline
from sksom.skeleton import get_layout


@pytest.fixture(scope="module")
def two_actions():
    data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 14], random_state=0)
    return data.sequences, data.target


@pytest.fixture(scope="module")
def recognizer(two_actions):
    X, y = two_actions
    return StreamRecognizer(n_passes=1, random_state=0).fit(X, y)


@pytest.mark.parametrize(
    "frames, error, message",
    [
        ("abc", TypeError, "arrays of numbers, got the string 'abc' at frame 0"),
        (np.full((20, 3), 1e300), ValueError, "Frame 0 of the stream has a coordinate beyond"),
        (np.full((20, 3), 2.1e9), ValueError, "Frame 0 of the stream has a coordinate beyond"),
        (np.zeros((15, 3)), ValueError, r"shape \(15, 3\), but the pipeline expects .*\(20, 3\)"),
        (np.full((20, 3), np.inf), ValueError, "Frame 0 of the stream contains inf"),
    ],
    ids=["text", "absurd", "int32-overflow", "other-joints", "inf"],
)
def test_update_names_the_frame_and_the_problem(recognizer, frames, error, message):
    recognizer.reset()
    with pytest.raises(error, match=message):
        recognizer.update(frames)


def test_update_many_of_no_frames(recognizer):
    with pytest.raises(ValueError, match="No frame of the stream; at least 1 needed"):
        recognizer.update_many(np.zeros((0, 20, 3)))


def test_lag_must_be_a_non_negative_integer(two_actions):
    X, y = two_actions
    with pytest.raises(ValueError, match="'lag' parameter of StreamRecognizer must be"):
        StreamRecognizer(lag=-1).fit(X, y)


def test_the_stream_and_the_pipeline_share_one_coordinate_limit(recognizer, two_actions):
    # 5e4 is beyond the MSR layout's max_coordinate (1e4) but far from overflowing: the
    # offline pipeline rejects it, so the recognizer must not answer it confidently.
    implausible = np.full((1, 20, 3), 5e4)
    limit = recognizer._front.max_coordinate

    offline = make_action_pipeline(first_n_rows=4, first_n_columns=4, random_state=0)
    offline.fit(*two_actions)
    with pytest.raises(ValueError, match="values beyond"):
        offline.predict([np.concatenate([implausible] * 3)])
    recognizer.reset()
    with pytest.raises(ValueError, match=f"coordinate beyond {limit:g}"):
        recognizer.update(implausible[0])
    assert limit == get_layout("msr_action3d").max_coordinate


def test_unfitted_stream_recognizer_update_many_is_not_fitted(two_actions):
    X, _ = two_actions
    with pytest.raises(NotFittedError, match="StreamRecognizer"):
        StreamRecognizer().update_many(X[0])


def test_segment_of_something_else_than_a_recognizer_is_a_clear_error(two_actions):
    X, _ = two_actions
    with pytest.raises(TypeError, match="recognizer must be a recognizer of sksom.online"):
        segment(object(), X[0])


def test_segment_of_no_frames_is_a_clear_error(recognizer):
    with pytest.raises(ValueError, match="No frame of the stream; at least 1 needed"):
        segment(recognizer, np.empty((0, 20, 3)))


@pytest.mark.parametrize("head", ["map_votes", "neighbours", "map", "window"])
def test_two_fits_with_one_random_state_are_bit_identical(two_actions, head):
    X, y = two_actions
    first, second = (
        StreamRecognizer(head=head, n_passes=1, random_state=0).fit(X, y) for _ in range(2)
    )
    stream = np.concatenate(X)
    for name, value in vars(first.head_).items():
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(value, getattr(second.head_, name), err_msg=name)
    if head == "map_votes":  # and the map's weights
        np.testing.assert_array_equal(first.head_.map_.weights_, second.head_.map_.weights_)
    assert (segment(first, stream)[0] == segment(second, stream)[0]).all()
    # Every frame's log posterior, to the bit (what the decoders and the confidences read).
    np.testing.assert_array_equal(
        first.fresh()._log_posterior(stream), second.fresh()._log_posterior(stream)
    )
