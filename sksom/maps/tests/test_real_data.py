"""The SOM on real MSR-Action3D skeleton frames."""

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from sksom.maps import SOMTransformer
from sksom.utils import pad_sequences
from sksom.utils._testing import needs_data_set

pytestmark = needs_data_set("msr_action3d")


@pytest.fixture(scope="module")
def hip_centred_arm_waves():
    from sksom.datasets import load_msr_action3d

    sequences = load_msr_action3d(actions=[1, 2], subjects=[1, 2, 3]).sequences
    return [seq - seq[:, 6:7] for seq in sequences]  # joint 7 is the hip centre


def test_raw_skeleton_sequences_map_frame_by_frame(hip_centred_arm_waves):
    som = SOMTransformer(8, 8, algorithm="batch", init="pca", n_epochs=8, random_state=0)
    som.set_params(output="coordinates").fit(hip_centred_arm_waves)
    assert som.frame_shape_in_ == (20, 3) and som.n_features_in_ == 60
    listed = som.transform(hip_centred_arm_waves)
    assert [t.shape for t in listed] == [(len(s), 2) for s in hip_centred_arm_waves]
    padded = som.transform(pad_sequences(hip_centred_arm_waves))
    for trajectory, row in zip(listed, padded):
        assert_array_equal(row[: len(trajectory)], trajectory)
    # Postures change smoothly, so on an ordered map consecutive frames win the
    # same or neighbouring units (about 0.6 grid steps; 1.4 with shuffled units).
    steps = np.concatenate([np.abs(np.diff(t, axis=0)).max(axis=1) for t in listed])
    assert steps.mean() < 1.0
    assert som.topographic_error(hip_centred_arm_waves) < 0.3
