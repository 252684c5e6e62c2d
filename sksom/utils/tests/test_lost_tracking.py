"""The one rule of lost frames, and the causal hold of lost frames and missing joints."""

import numpy as np

from sksom.utils import lost_frame_mask, lost_skeleton_frame_mask
from sksom.utils._lost_tracking import forward_fill_lost, lost_frames


def test_lost_frames_follow_the_cleaning_steps_rule():
    skeletons = np.ones((4, 3, 3))
    skeletons[1, 0] = np.nan  # one joint missing: a usable frame
    skeletons[2] = np.nan  # no joint left
    skeletons[3] = 0.0  # a depth sensor's lost tracking
    assert lost_frames(skeletons).tolist() == [False, False, True, True]
    assert (lost_frames(skeletons) == lost_skeleton_frame_mask(skeletons)[0]).all()
    features = skeletons.reshape(4, -1)  # no joints to miss one by one: a NaN loses the frame
    assert lost_frames(features).tolist() == [False, True, True, True]
    assert (lost_frames(features) == lost_frame_mask(features)).all()


def test_forward_fill_holds_the_last_good_frame_of_the_same_stream():
    frames = np.arange(1.0, 7.0)[:, None, None] * np.ones((6, 2, 3))
    frames[[0, 2, 4]] = 0.0  # lost; frame 0 has nothing before it
    starts = np.array([0, 0, 0, 3, 3, 3])  # a second stream from frame 3
    repaired, observed = forward_fill_lost(frames, starts)
    assert observed.tolist() == [False, True, True, True, True, True]
    assert repaired[2, 0, 0] == 2.0 and repaired[4, 0, 0] == 4.0
    # A frame held from before the call observes the first stream's lost start.
    repaired, observed = forward_fill_lost(frames, starts, previous_good=np.full((2, 3), 9.0))
    assert observed.all() and repaired[0, 0, 0] == 9.0
