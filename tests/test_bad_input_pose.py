"""Bad input of 2-D keypoints, missing joints and pose-estimator files: a clear error each.

The cases of issue #26 (and #24's "(T, 20, 2) coordinates fit silently on a 3-D
layout"); the general bad-input cases are in ``tests/test_bad_input.py``.
"""

import dataclasses

import numpy as np
import pytest

from sksom.pipelines import make_action_pipeline, make_svm_baseline
from sksom.preprocessing import EgoCentricTransformer, LinkScaler, LostTrackingInterpolator
from sksom.skeleton import COCO_17, MSR_ACTION3D


def _walks(n_joints, n_dims, n_sequences=4, n_frames=12):
    rng = np.random.default_rng(0)
    steps = rng.normal(scale=0.05, size=(n_sequences, n_frames, n_joints, n_dims))
    return list(rng.normal(size=(n_sequences, 1, n_joints, n_dims)) + steps.cumsum(axis=1))


@pytest.mark.parametrize("variant", ["likelihood", "ordered"])
def test_2d_frames_with_the_default_3d_layout_are_an_error_not_a_silent_fit(variant):
    X, y = _walks(20, 2), [0, 1, 0, 1]
    model = make_action_pipeline(variant=variant, first_n_rows=3, first_n_columns=3)
    with pytest.raises(ValueError, match=r"2 coordinates per joint, but layout 'msr_action3d' is 3-D.*'coco17'"):  # fmt: skip
        model.fit(X, y)
    with pytest.raises(ValueError, match="2 coordinates per joint"):
        make_svm_baseline().fit(X, y)


@pytest.mark.parametrize("step", [LostTrackingInterpolator, EgoCentricTransformer, LinkScaler])
def test_3d_frames_with_a_2d_layout_are_an_error_that_names_the_step_and_layout(step):
    with pytest.raises(ValueError, match=rf"{step.__name__}: .*3 coordinates.*'coco17' is 2-D"):
        step(layout=COCO_17).fit(_walks(17, 3))


def test_a_2d_copy_of_a_3d_layout_is_the_fix_the_message_names():
    flat = dataclasses.replace(MSR_ACTION3D, name="msr_2d", n_dims=2)
    assert LinkScaler(layout=flat).fit(_walks(20, 2)).layout_in_.n_dims == 2


def test_realistic_gaps_need_depth_and_say_so():
    from sksom.online import make_action_stream

    with pytest.raises(ValueError, match=r"3-D frame; these frames have 2 coordinates.*idle as frames"):  # fmt: skip
        make_action_stream(_walks(17, 2, n_sequences=2), [0, 1], idle="realistic")
    stream = make_action_stream(_walks(17, 2, n_sequences=2), [0, 1], idle=(3, 5), random_state=0)
    assert stream.frames.shape[1:] == (17, 2)
