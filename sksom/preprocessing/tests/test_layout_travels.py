"""The skeleton layout travels with the frames from one step to the next."""

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.pipeline import make_pipeline

from sksom.preprocessing import (
    DynamicsAugmenter,
    EgoCentricTransformer,
    FrameFlattener,
    JointSelector,
    LinkScaler,
    LostTrackingInterpolator,
    MovingPoseDescriptor,
)
from sksom.skeleton import get_layout
from sksom.utils import SkeletonArray, SkeletonSequences, carried_layout, pad_sequences

from ._bodies import waving_sequences

# Keeps the hips and the spine, so that the reduced layout still defines an ego frame.
KEPT = ["origin", "left_hip", "right_hip", "spine", "left_arm"]


@pytest.fixture(scope="module")
def sequences():
    return waving_sequences()


def _later_steps(layout):
    """Ego frame → link scaling → moving pose → dynamics → flattening."""
    return [
        EgoCentricTransformer(method="robust", layout=layout),
        LinkScaler(layout=layout),
        MovingPoseDescriptor(layout=layout),
        DynamicsAugmenter(orders=(0, 1), layout=layout),
        FrameFlattener(layout=layout),
    ]


def test_steps_after_a_joint_selector_see_the_reduced_layout(sequences):
    carried = make_pipeline(JointSelector(joints=KEPT), *_later_steps(None)).fit(sequences)
    # The same by hand, as before: plain lists between the steps, the reduced layout passed.
    selector = JointSelector(joints=KEPT).fit(sequences)
    X, names = list(selector.transform(sequences)), None
    for step in _later_steps(selector.layout_):
        X = list(step.fit_transform(X))
        names = step.get_feature_names_out(names)
    for got, expected in zip(carried.transform(sequences), X, strict=True):
        np.testing.assert_array_equal(got, expected)
    np.testing.assert_array_equal(carried.get_feature_names_out(), names)
    ego, moving_pose = carried.steps[1][1], carried.steps[3][1]
    assert ego.layout_in_ == selector.layout_
    assert ego.reference_joints_["origin"] == selector.layout_.index("origin") == 0
    assert moving_pose.origin_ == 0
    assert carried.get_feature_names_out()[:2].tolist() == ["hip_centre_x", "hip_centre_y"]


def test_a_layout_parameter_after_a_selection_is_not_needed_even_if_wrong(sequences):
    # The default layout="msr_action3d" of a later step has 20 joints; the frames carry 8.
    pipe = make_pipeline(JointSelector(joints=KEPT), LinkScaler()).fit(sequences)
    assert pipe[-1].layout_in_.n_joints == len(pipe[0].joints_)


@pytest.mark.parametrize("container", ["list", "padded"])
def test_chaining_transforms_by_hand_carries_the_layout(sequences, container):
    X = sequences if container == "list" else pad_sequences(sequences)
    selector = JointSelector(joints="arms").fit(X)
    reduced = selector.transform(X)
    assert isinstance(reduced, SkeletonSequences if container == "list" else SkeletonArray)
    assert carried_layout(reduced) == selector.layout_
    scaled = LinkScaler().fit_transform(reduced)
    assert carried_layout(scaled) == selector.layout_
    plain = np.asarray(reduced) if container == "padded" else list(reduced)
    by_hand = LinkScaler(layout=selector.layout_).fit_transform(plain)
    np.testing.assert_array_equal(pad_sequences(list(scaled)), pad_sequences(list(by_hand)))


def test_feature_frames_carry_no_layout(sequences):
    flat = FrameFlattener(layout="msr_action3d").fit_transform(sequences)
    assert type(flat) is list and carried_layout(flat) is None
    assert type(LostTrackingInterpolator(layout=None).fit_transform(sequences)) is list


def test_derived_arrays_and_parts_do_not_carry_the_layout(sequences):
    padded = JointSelector(joints="arms").fit_transform(pad_sequences(sequences))
    assert carried_layout(padded) is not None
    assert carried_layout(padded[:1]) is None and carried_layout(padded * 2) is None
    listed = JointSelector(joints="arms").fit_transform(sequences)
    assert carried_layout(listed[:1]) is None


def test_a_step_that_needs_a_layout_says_so_when_there_is_none(sequences):
    with pytest.raises(ValueError, match="LinkScaler needs a skeleton layout"):
        LinkScaler(layout=None).fit(sequences)


def test_transform_keeps_the_layout_of_fit(sequences):
    scaler = clone(LinkScaler()).fit(JointSelector(joints="arms").fit_transform(sequences))
    plain_arms = [s[:, get_layout("msr_action3d").indices("arms")] for s in sequences]
    out = scaler.transform(plain_arms)
    assert carried_layout(out) == scaler.layout_in_
