import numpy as np
import pytest

from sksom.preprocessing import JointSelector
from sksom.preprocessing._joints import motion_energy
from sksom.utils import as_sequence_batch

from ._bodies import LEFT_ARM, MSR, waving_sequences


@pytest.mark.parametrize(
    "joints, expected",
    [
        ("left_arm", ["left_shoulder", "left_elbow", "left_wrist", "left_hand"]),
        (["head", 12], ["head", "left_hand"]),
        ("hands", ["left_hand", "right_hand"]),
        (("origin", "arms"), ["hip_centre", *MSR.groups["left_arm"], *MSR.groups["right_arm"]]),
    ],
)
def test_given_joints_are_kept_in_the_given_order(joints, expected):
    sequences = waving_sequences(2)
    selector = JointSelector(joints=joints).fit(sequences)
    assert list(selector.layout_.joints) == expected
    assert [MSR.joints[j] for j in selector.joints_] == expected
    for seq, out in zip(sequences, selector.transform(sequences)):
        np.testing.assert_array_equal(out, seq[:, selector.joints_])
    names = selector.get_feature_names_out()
    assert names[:3].tolist() == [f"{expected[0]}_{q}" for q in "xyz"]


def test_n_joints_chooses_the_moving_joints_without_labels():
    sequences = waving_sequences(4)
    selector = JointSelector(n_joints=3).fit(sequences, y=np.arange(4))
    np.testing.assert_array_equal(selector.joints_, np.sort(LEFT_ARM[1:]))
    other_labels = JointSelector(n_joints=3).fit(sequences, y=np.zeros(4))
    np.testing.assert_array_equal(other_labels.joints_, selector.joints_)
    assert selector.motion_energy_.shape == (20,)


def test_motion_energy_never_spans_two_sequences():
    still = np.ones((4, 20, 3))
    batch = as_sequence_batch([still, 5 * still, -still])
    np.testing.assert_array_equal(motion_energy(batch), 0.0)


def test_no_selection_keeps_every_joint():
    selector = JointSelector().fit(waving_sequences(1))
    np.testing.assert_array_equal(selector.joints_, np.arange(20))


def test_bad_selections_are_clear_errors():
    sequences = waving_sequences(1)
    with pytest.raises(ValueError, match="either joints or n_joints"):
        JointSelector(joints="arms", n_joints=2).fit(sequences)
    with pytest.raises(ValueError, match="n_joints=21 exceeds the 20 joints"):
        JointSelector(n_joints=21).fit(sequences)
    with pytest.raises(ValueError, match="no joint or role 'tail'"):
        JointSelector(joints=["head", "tail"]).fit(sequences)
    with pytest.raises(ValueError, match="two or more frames"):
        JointSelector(n_joints=2).fit([np.zeros((1, 20, 3))])


def test_the_subset_layout_serves_later_skeleton_stages():
    from sksom.preprocessing import EgoCentricTransformer

    sequences = waving_sequences(2)
    selector = JointSelector(joints=["torso", "left_arm"]).fit(sequences)
    selected = selector.transform(sequences)
    ego = EgoCentricTransformer(layout=selector.layout_).fit(selected)
    names = ego.get_feature_names_out()
    assert names[0] == "hip_centre_x" and len(names) == 3 * len(selector.joints_)
    full = EgoCentricTransformer().fit_transform(sequences)
    for a, b in zip(ego.transform(selected), full):
        np.testing.assert_allclose(a, b[:, selector.joints_], atol=1e-12)
