"""Missing joints from the seen joints of their frame: the pose model learned in ``fit``."""

import numpy as np
import pytest

from sksom.datasets import make_skeleton_actions
from sksom.pipelines import make_action_pipeline
from sksom.preprocessing import LostTrackingInterpolator
from sksom.skeleton import SkeletonLayout
from sksom.utils import pad_sequences
from sksom.utils._testing import gamma

# Three joints that move on their own and a fourth at the middle of the first two.
QUAD = SkeletonLayout("quad", ["a", "b", "c", "middle"], [None, 0, 0, 0], n_dims=2)
MODELS = ["conditional", "blend"]


def _bodies(n_sequences, n_frames, seed):
    """Sequences whose joints wander at random, the fourth always between the first two."""
    rng = np.random.default_rng(seed)
    sequences = []
    for _ in range(n_sequences):
        free = np.cumsum(rng.normal(scale=0.3, size=(n_frames, 3, 2)), axis=0)
        free += rng.normal(scale=3.0, size=(1, 3, 2))  # every body somewhere else
        sequences.append(np.concatenate([free, free[:, :2].mean(axis=1, keepdims=True)], 1))
    return sequences


def _damaged(sequences, seed, share=0.15):
    """Copies with single joints removed in runs of 3-8 frames, the first frame whole."""
    rng = np.random.default_rng(seed)
    damaged = [s.copy() for s in sequences]
    for seq in damaged:
        for joint in range(seq.shape[1]):
            for start in rng.integers(1, len(seq) - 1, size=max(1, int(share * len(seq) / 5))):
                seq[start : start + rng.integers(3, 9), joint] = np.nan
    return damaged


@pytest.mark.parametrize("pose_model", MODELS)
def test_complete_frames_come_out_exactly_as_they_went_in(pose_model):
    train = _damaged(_bodies(6, 40, seed=0), seed=1)
    cleaner = LostTrackingInterpolator(layout=QUAD, pose_model=pose_model).fit(train)
    complete = _bodies(3, 20, seed=2)
    for before, after in zip(complete, cleaner.transform(complete), strict=True):
        np.testing.assert_array_equal(after, before)


@pytest.mark.parametrize("pose_model", MODELS)
def test_a_joint_predictable_from_the_others_is_recovered_better_than_by_its_track(pose_model):
    train = _damaged(_bodies(8, 60, seed=3), seed=4)
    test = _bodies(1, 60, seed=5)[0]
    damaged = test.copy()
    damaged[10:40, 3] = np.nan  # the middle joint hidden for a long time
    track = LostTrackingInterpolator(layout=QUAD, pose_model=None).fit(train)
    track = track.transform([damaged])[0]
    pose = LostTrackingInterpolator(layout=QUAD, pose_model=pose_model).fit(train)
    out = pose.transform([damaged])[0]
    np.testing.assert_array_equal(out[:, :3], test[:, :3])  # seen joints untouched

    def error(filled):
        return np.abs(filled[10:40, 3] - test[10:40, 3]).max()

    # The middle is a linear function of the seen joints: only the covariance's
    # shrinkage and the track's guesses in the training frames keep the pose model from exact.
    assert error(out) < 0.1 * error(track)
    assert not np.isnan(out).any()


def test_a_short_gap_trusts_the_track_more_when_blended():
    # A joint not predictable from the others (all wander apart), hidden for one frame:
    # the blend stays nearer the track's fill than the pose model's mean does.
    rng = np.random.default_rng(6)
    train = [np.cumsum(rng.normal(size=(50, 4, 2)), axis=0) for _ in range(6)]
    test = np.cumsum(rng.normal(scale=0.01, size=(30, 4, 2)), axis=0)
    damaged = test.copy()
    damaged[15, 2] = np.nan
    track, conditional, blend = (
        LostTrackingInterpolator(layout=QUAD, pose_model=model).fit(train).transform([damaged])[0]
        for model in (None, "conditional", "blend")
    )
    assert np.linalg.norm(blend[15, 2] - track[15, 2]) < np.linalg.norm(
        conditional[15, 2] - track[15, 2]
    )


@pytest.mark.parametrize("pose_model", MODELS)
def test_the_model_is_learned_from_the_fit_data_only(pose_model):
    train = _damaged(_bodies(6, 40, seed=7), seed=8)
    cleaner = LostTrackingInterpolator(layout=QUAD, pose_model=pose_model).fit(train)
    learned = cleaner.pose_mean_.copy(), cleaner.pose_covariance_.copy()
    test = _damaged(_bodies(3, 30, seed=9), seed=10)
    alone = cleaner.transform(test[:1])[0]
    together = cleaner.transform(test)[0]
    # Transforming learns nothing, and a sequence is filled the same beside others.
    np.testing.assert_array_equal(cleaner.pose_mean_, learned[0])
    np.testing.assert_array_equal(cleaner.pose_covariance_, learned[1])
    # Frames with the same missing joints are solved together, so beside others a
    # sequence's fill may round otherwise (BLAS blocks by rows): within the rounding of
    # sums over the frame's coordinates, twice (the gain's solve, its product).
    n_coords = alone.shape[1] * alone.shape[2]
    bound = n_coords * gamma(n_coords**2, np.float64) * np.abs(alone).max()
    np.testing.assert_allclose(together, alone, rtol=0, atol=bound)
    refitted = LostTrackingInterpolator(layout=QUAD, pose_model=pose_model).fit(test)
    assert not np.allclose(refitted.transform(test[:1])[0], alone)


@pytest.mark.parametrize("pose_model", MODELS)
def test_a_list_and_its_padded_array_are_filled_alike(pose_model):
    sequences = _damaged(_bodies(4, 30, seed=11), seed=12)
    sequences = [s[: 20 + 3 * i] for i, s in enumerate(sequences)]
    for s in sequences:
        s[-1] = np.nan_to_num(s[-1], nan=1.0)  # no trailing frame that reads as padding
    cleaner = LostTrackingInterpolator(layout=QUAD, pose_model=pose_model)
    from_list = cleaner.fit(sequences).transform(sequences)
    padded = pad_sequences(sequences)
    from_padded = LostTrackingInterpolator(layout=QUAD, pose_model=pose_model)
    from_padded = from_padded.fit(padded).transform(padded)
    for i, seq in enumerate(from_list):
        np.testing.assert_array_equal(from_padded[i, : len(seq)], seq)


def test_the_online_path_keeps_the_tracks_causal_fill():
    train = _damaged(_bodies(6, 40, seed=13), seed=14)
    stream = _damaged(_bodies(1, 30, seed=15), seed=16)
    track = LostTrackingInterpolator(layout=QUAD, pose_model=None).fit(train)
    pose = LostTrackingInterpolator(layout=QUAD, pose_model="blend").fit(train)
    batch = pose._validate_sequences(stream, reset=False)
    np.testing.assert_array_equal(
        pose.transform_last(batch, 5).frames, track.transform_last(batch, 5).frames
    )


def _skeleton_actions_with_missing_joints(seed=0):
    """Generated actions with single joints missing in runs (a tenth of the joint-frames)."""
    data = make_skeleton_actions(n_subjects=2, n_repetitions=1, random_state=seed)
    rng = np.random.default_rng(seed)
    damaged = []
    for seq in data.sequences:
        seq = seq.copy()
        for joint in range(seq.shape[1]):
            for start in rng.integers(0, len(seq), size=max(1, len(seq) // 50)):
                seq[start : start + rng.integers(3, 9), joint] = np.nan
        damaged.append(seq)
    return damaged, data.target


def assert_same_pose_model(actual, desired, n_frames):
    """Pose models equal to the rounding of sums over ``n_frames`` frames in another order.

    Every sum of ``p_i p_j`` over the frames rounds within ``γ_n Σ |p_i p_j|``, at most
    ``γ_n sqrt(Σ p_i² Σ p_j²)`` (Cauchy-Schwarz); the mean, the mean's product and the ridge
    add rounding of the same size, hence the factor 4.
    """
    g = gamma(n_frames, np.float64)
    squares = np.diag(desired.pose_covariance_) + desired.pose_mean_**2  # Σ p_i² / n, about
    _assert_within(actual.pose_mean_, desired.pose_mean_, 4 * g * np.sqrt(squares))
    _assert_within(
        actual.pose_covariance_,
        desired.pose_covariance_,
        4 * g * np.sqrt(np.outer(squares, squares)),
    )
    # A square root of a sum of squares: half the sum's relative rounding, and one more.
    _assert_within(actual.track_drift_, desired.track_drift_, 2 * g * desired.track_drift_)


def _assert_within(actual, desired, bound):
    excess = np.abs(actual - desired) - bound
    assert excess.max() <= 0, f"beyond the rounding bound by up to {excess.max():.3g}"


def test_the_pose_model_summed_chunk_by_chunk_equals_the_whole_fit(monkeypatch):
    X, y = _skeleton_actions_with_missing_joints()
    chunks = []
    statistics = LostTrackingInterpolator._fit_statistics

    def recording(self, batch, y=None):
        chunks.append(batch.n_sequences)
        return statistics(self, batch, y)

    monkeypatch.setattr(LostTrackingInterpolator, "_fit_statistics", recording)
    chunked = make_action_pipeline(first_n_rows=5, first_n_columns=5, random_state=0)
    chunked.set_params(clean__pose_model="blend", chunk_frames=100).fit(X, y)
    assert len(chunks) > 1 and sum(chunks) == len(X)  # summed over chunks, not all at once
    monkeypatch.undo()
    whole = LostTrackingInterpolator(pose_model="blend").fit(X)
    assert_same_pose_model(chunked.named_steps["clean"], whole, sum(map(len, X)))
    # Summed by hand over three parts, as a cluster reduces partitions.
    parts = [X[:5], X[5:6], X[6:]]
    summed = LostTrackingInterpolator(pose_model="blend")
    summed._validate_sequences(parts[0], reset=True)
    statistics = [summed._fit_statistics(summed._validate_sequences(p, reset=False)) for p in parts]
    summed._fit_from_statistics(tuple(map(sum, zip(*statistics, strict=True))))
    assert_same_pose_model(summed, whole, sum(map(len, X)))


def test_without_a_pose_model_the_cleaning_learns_only_shapes():
    # Then chunked and distributed fits fit it on a first chunk, not from sums.
    assert not hasattr(LostTrackingInterpolator(pose_model=None), "_fit_statistics")
    assert hasattr(LostTrackingInterpolator(pose_model="blend"), "_fit_statistics")
    assert not LostTrackingInterpolator(pose_model=None)._fit_reads_frames


def test_feature_frames_fit_no_pose_model():
    cleaner = LostTrackingInterpolator(pose_model="blend").fit([np.ones((5, 3))])
    assert not hasattr(cleaner, "pose_covariance_")
