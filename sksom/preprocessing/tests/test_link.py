import numpy as np
import pytest

from sksom.preprocessing import LinkScaler

from ._bodies import MSR, waving_sequences

BONES = MSR.bones
ROOT = MSR.root


def bone_lengths(frames):
    return np.linalg.norm(frames[:, BONES[:, 1]] - frames[:, BONES[:, 0]], axis=-1)


def rebuilt_with_bone_factors(frames, factors):
    """The same posture with bone ``b`` ``factors[b]`` times as long."""
    rebuilt = frames.copy()
    for b, (parent, child) in enumerate(BONES):  # root to leaves: every parent placed first
        vector = frames[:, child] - frames[:, parent]
        rebuilt[:, child] = rebuilt[:, parent] + factors[b] * vector
    return rebuilt


@pytest.fixture
def sequences():
    return waving_sequences(3)


def test_learned_lengths_are_the_mean_training_bone_lengths(sequences):
    scaler = LinkScaler().fit(sequences)
    expected = bone_lengths(np.concatenate(sequences)).mean(axis=0)
    np.testing.assert_allclose(scaler.lengths_, expected)
    assert scaler.bone_names_[0].startswith("hip_centre-")


def test_every_output_bone_has_the_standard_length_and_its_direction(sequences):
    scaler = LinkScaler().fit(sequences)
    for seq, out in zip(sequences, scaler.transform(sequences)):
        np.testing.assert_allclose(bone_lengths(out), np.tile(scaler.lengths_, (len(seq), 1)))
        before = seq[:, BONES[:, 1]] - seq[:, BONES[:, 0]]
        after = out[:, BONES[:, 1]] - out[:, BONES[:, 0]]
        cosine = np.einsum("nbc,nbc->nb", before, after) / (
            np.linalg.norm(before, axis=-1) * np.linalg.norm(after, axis=-1)
        )
        np.testing.assert_allclose(cosine, 1.0)
        np.testing.assert_allclose(out[:, ROOT], seq[:, ROOT])


@pytest.mark.parametrize("seed", range(3))
def test_uniformly_and_per_bone_scaled_bodies_map_to_the_same_output(sequences, seed):
    rng = np.random.default_rng(seed)
    scaler = LinkScaler().fit(sequences)
    expected = scaler.transform(sequences)
    for seq, out in zip(sequences, expected):
        root = seq[:, [ROOT]]
        uniform = root + rng.uniform(0.5, 2.0) * (seq - root)
        per_bone = rebuilt_with_bone_factors(seq, rng.uniform(0.5, 2.0, size=len(BONES)))
        for scaled in (uniform, per_bone):
            np.testing.assert_allclose(scaler.transform([scaled])[0], out, atol=1e-12)


def test_given_lengths_are_used_and_checked(sequences):
    lengths = np.linspace(0.1, 0.3, len(BONES))
    out = LinkScaler(lengths=lengths).fit_transform(sequences)
    np.testing.assert_allclose(bone_lengths(out[0]), np.tile(lengths, (len(out[0]), 1)))
    with pytest.raises(ValueError, match="19 finite non-negative bone lengths"):
        LinkScaler(lengths=lengths[:5]).fit(sequences)
    with pytest.raises(ValueError, match="19 finite non-negative bone lengths"):
        LinkScaler(lengths=-lengths).fit(sequences)


def test_zero_length_bones_give_no_nan(sequences):
    seq = sequences[0].copy()
    left_hand, left_wrist = MSR.index("left_hand"), MSR.index("left_wrist")
    seq[:, left_hand] = seq[:, left_wrist]
    seq[1] = 0.0
    scaler = LinkScaler().fit([seq])
    out = scaler.transform([seq])[0]
    assert np.isfinite(out).all() and np.isfinite(scaler.lengths_).all()
    np.testing.assert_allclose(out[:, left_hand], out[:, left_wrist])
    np.testing.assert_allclose(out[1], 0.0)


def test_wrong_joint_count_is_a_clear_error(sequences):
    with pytest.raises(ValueError, match="frames have 21 joints but layout 'msr_action3d' has 20"):
        LinkScaler().fit([np.zeros((3, 21, 3))])
