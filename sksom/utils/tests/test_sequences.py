import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sksom.utils import (
    as_sequence_batch,
    check_sequences,
    check_targets,
    pack_sequences,
    pad_sequences,
    sequence_kind,
    unpack_sequences,
    unpad_sequences,
)

lengths_strategy = st.lists(st.integers(min_value=1, max_value=9), min_size=1, max_size=6)
frame_shapes = st.sampled_from([(3,), (1,), (4, 3), (2, 2)])


def _random_sequences(lengths, frame_shape, seed=0):
    rng = np.random.default_rng(seed)
    return [rng.normal(size=(t, *frame_shape)) for t in lengths]


def _on_random_shapes(max_examples):
    """Run a hypothesis test on ``max_examples`` drawn ``lengths`` and ``frame_shape``."""

    def decorate(test):
        drawn = given(lengths=lengths_strategy, frame_shape=frame_shapes)(test)
        return settings(max_examples=max_examples, deadline=None)(drawn)

    return decorate


@_on_random_shapes(40)
def test_pack_unpack_round_trip(lengths, frame_shape):
    seqs = _random_sequences(lengths, frame_shape)
    frames, offsets = pack_sequences(seqs)
    assert frames.shape == (sum(lengths), *frame_shape)
    assert offsets.tolist() == np.concatenate([[0], np.cumsum(lengths)]).tolist()
    for original, back in zip(seqs, unpack_sequences(frames, offsets), strict=True):
        np.testing.assert_array_equal(original, back)


@_on_random_shapes(40)
def test_pad_unpad_round_trip(lengths, frame_shape):
    seqs = _random_sequences(lengths, frame_shape)
    padded = pad_sequences(seqs)
    assert padded.shape == (len(lengths), max(lengths), *frame_shape)
    for original, back in zip(seqs, unpad_sequences(padded), strict=True):
        np.testing.assert_array_equal(original, back)


@_on_random_shapes(30)
def test_list_and_padded_input_give_the_same_batch(lengths, frame_shape):
    seqs = _random_sequences(lengths, frame_shape)
    from_list = as_sequence_batch(seqs)
    from_padded = as_sequence_batch(pad_sequences(seqs))
    np.testing.assert_array_equal(from_list.frames, from_padded.frames)
    np.testing.assert_array_equal(from_list.offsets, from_padded.offsets)
    assert (from_list.kind, from_padded.kind) == ("list", "padded")


def test_only_trailing_nan_frames_are_padding():
    padded = np.ones((1, 4, 2))
    padded[0, 1] = np.nan  # a lost frame inside the sequence, not padding
    padded[0, 3] = np.nan  # padding
    (seq,) = unpad_sequences(padded)
    assert seq.shape == (3, 2)
    with pytest.raises(ValueError, match="Sequence 0 contains NaN .* frame 1"):
        as_sequence_batch(padded)
    batch = as_sequence_batch(padded, ensure_finite=False)
    assert batch.lengths.tolist() == [3]


def test_partly_nan_trailing_frame_is_data_not_padding():
    padded = np.ones((1, 3, 2))
    padded[0, 2, 0] = np.nan
    assert unpad_sequences(padded)[0].shape == (3, 2)


def test_table_is_one_frame_per_row():
    table = np.arange(12.0).reshape(4, 3)
    batch = as_sequence_batch(table)
    assert batch.kind == "table"
    assert batch.lengths.tolist() == [1, 1, 1, 1]
    np.testing.assert_array_equal(batch.to_container(), table)


def test_nested_python_lists_are_tables_or_sequences_by_depth():
    assert sequence_kind([[1.0, 2.0]]) == "table"
    assert sequence_kind([[[1.0, 2.0]], [[3.0, 4.0], [5.0, 6.0]]]) == "list"
    seqs = check_sequences([[[1.0, 2.0]], [[3.0, 4.0], [5.0, 6.0]]])
    assert [s.shape for s in seqs] == [(1, 2), (2, 2)]


@pytest.mark.parametrize("kind", ["list", "padded", "table"])
def test_to_container_returns_the_input_kind(kind):
    seqs = _random_sequences([1, 1, 1], (3,))
    X = {"list": seqs, "padded": pad_sequences(seqs), "table": np.vstack(seqs)}[kind]
    batch = as_sequence_batch(X)
    out = batch.with_frames(batch.frames * 2).to_container()
    if kind == "list":
        assert isinstance(out, list) and len(out) == 3
    elif kind == "padded":
        assert out.shape == (3, 1, 3)
    else:
        assert out.shape == (3, 3)


def test_container_output_does_not_alias_the_input():
    seqs = _random_sequences([3, 2], (2,))
    out = as_sequence_batch(seqs).to_container()
    out[0][:] = 0
    assert not np.all(seqs[0] == 0)


def test_float32_is_kept_and_other_dtypes_become_float64():
    seqs32 = [np.ones((2, 3), dtype=np.float32)]
    assert as_sequence_batch(seqs32).frames.dtype == np.float32
    assert as_sequence_batch([np.ones((2, 3), dtype=int)]).frames.dtype == np.float64
    mixed = [np.ones((2, 3), dtype=np.float32), np.ones((2, 3))]
    assert as_sequence_batch(mixed).frames.dtype == np.float64


@pytest.mark.parametrize(
    "X, message",
    [
        ([], "X contains no sequences"),
        ([np.ones((3, 2)), np.ones((0, 2))], "Sequence 1 is empty"),
        ([np.ones((3, 2)), np.ones((3, 3))], "Sequence 1 has frames of shape \\(3,\\)"),
        ([np.ones((3, 2)), np.ones(3)], "Sequence 1 has shape \\(3,\\)"),
        ([np.ones((3, 2)), np.array([[1, np.inf]])], "Sequence 1 contains inf"),
        ([np.ones((2, 2)), [["a", "b"]]], "Sequence 1 cannot be read as a float array"),
        ([np.ones((2, 2)), np.ones((2, 2)) * 1j], "Sequence 1 cannot be read"),
        (np.full((2, 3, 2), np.nan), "Sequence 0 is empty"),
        (np.ones(5), "Reshape your data"),
        (np.array([[1.0, np.nan], [0.0, 0.0]]), "NaN or inf in 1 row\\(s\\) \\(sequence 0\\)"),
    ],
)
def test_errors_name_the_sequence_and_the_problem(X, message):
    with pytest.raises(ValueError, match=message):
        as_sequence_batch(X)


def test_frame_shape_and_frame_ndim_requirements():
    with pytest.raises(ValueError, match="estimator expects \\(4, 3\\)"):
        as_sequence_batch([np.ones((2, 5, 3))], frame_shape=(4, 3))
    with pytest.raises(ValueError, match="needs frames of shape \\(n_joints, n_coords\\)"):
        as_sequence_batch([np.ones((2, 5))], ensure_frame_ndim=2)
    with pytest.raises(ValueError, match="needs skeleton sequences"):
        as_sequence_batch(np.ones((2, 5)), ensure_frame_ndim=2)


def test_sparse_input_is_a_type_error():
    sparse = pytest.importorskip("scipy.sparse")
    with pytest.raises(TypeError, match="sparse"):
        as_sequence_batch(sparse.csr_matrix(np.eye(3)))


def test_validation_does_not_modify_the_input():
    seqs = [np.arange(6.0).reshape(3, 2), np.arange(4.0).reshape(2, 2)]
    copies = [s.copy() for s in seqs]
    batch = as_sequence_batch(seqs)
    batch.to_container()
    for s, c in zip(seqs, copies, strict=True):
        np.testing.assert_array_equal(s, c)


def test_batch_helpers():
    batch = as_sequence_batch([np.zeros((3, 2)), np.zeros((1, 2)), np.zeros((2, 2))])
    assert batch.sequence_index.tolist() == [0, 0, 0, 1, 2, 2]
    assert batch.first_frame_mask.tolist() == [True, False, False, True, True, False]
    assert batch.n_frames == 6 and batch.n_sequences == 3
    with pytest.raises(ValueError, match="do not match offsets"):
        batch.with_frames(np.zeros((5, 2)))


def test_pad_sequences_length_and_errors():
    assert pad_sequences([np.ones((2, 1))], length=4).shape == (1, 4, 1)
    with pytest.raises(ValueError, match="shorter than the longest"):
        pad_sequences([np.ones((3, 1))], length=2)
    with pytest.raises(ValueError, match="empty collection"):
        pad_sequences([])


def test_max_abs_names_sequence_frame_and_reason():
    seqs = [np.zeros((3, 2)), np.zeros((4, 2))]
    seqs[1][2, 0] = -5.0
    assert as_sequence_batch(seqs, max_abs=5.0).n_frames == 7  # the limit itself is allowed
    with pytest.raises(
        ValueError,
        match=r"Sequence 1 has values beyond \+-4 \(largest \|value\| 5\) "
        r"in 1 frame\(s\): frame 2\. because",
    ):
        as_sequence_batch(seqs, max_abs=4.0, limit_reason="because")


def test_max_abs_ignores_nan_and_inf_when_they_are_allowed():
    seq = np.array([[np.nan, 1.0], [np.inf, 2.0], [3.0, 4.0]])
    assert as_sequence_batch([seq], max_abs=10.0, ensure_finite=False).n_frames == 3
    with pytest.raises(ValueError, match="Sequence 0 has values beyond"):
        as_sequence_batch([seq * 10], max_abs=10.0, ensure_finite=False)


def test_max_abs_of_tables_and_float32():
    with pytest.raises(ValueError, match=r"Sequence 2 has values beyond \+-1 "):
        as_sequence_batch(np.array([[0.0], [1.0], [2.0]]), max_abs=1.0)
    # A limit beyond float32's range can never be exceeded: no overflow warning either.
    assert as_sequence_batch([np.ones((2, 2), np.float32)], max_abs=1e150).n_frames == 2


def test_zero_padded_skeletons_warn_and_nan_padded_do_not():
    skeletons = [np.ones((2, 4, 3)), np.ones((4, 4, 3))]
    padded = pad_sequences(skeletons, fill_value=0.0)
    with pytest.warns(
        UserWarning,
        match=r"padded array whose skeleton sequences end in "
        r"all-zero frames: sequence 0 \(2 frames\)\.",
    ):
        batch = as_sequence_batch(padded)
    assert batch.lengths.tolist() == [4, 4]  # zero frames are data, not padding
    with pytest.warns(UserWarning, match="list of sequences of one length"):
        as_sequence_batch(list(padded))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        as_sequence_batch(pad_sequences(skeletons))  # NaN padding
        as_sequence_batch(skeletons + [np.zeros((4, 4, 3))])  # lengths differ: no padding
        # Feature frames may be zero as data (a winner index, grid coordinates (0, 0)).
        as_sequence_batch(pad_sequences([np.ones((2, 3)), np.ones((4, 3))], fill_value=0.0))


@pytest.mark.parametrize("X", [iter([np.zeros((2, 2))]), (s for s in [np.zeros((2, 2))])])
def test_iterators_are_refused(X):
    with pytest.raises(TypeError, match=r"X is an iterator .*list\(X\)"):
        as_sequence_batch(X)


@pytest.mark.parametrize("X", [None, "walk.txt", {"a": np.zeros((2, 2))}, {1, 2}])
def test_things_that_are_not_collections_are_refused(X):
    with pytest.raises(TypeError, match="X must be a collection of sequences"):
        as_sequence_batch(X)


def test_one_skeleton_array_hint():
    with pytest.raises(ValueError, match=r"read as 5 sequences of feature frames.*pass \[X\]"):
        as_sequence_batch(np.zeros((5, 20, 3)), ensure_frame_ndim=2)


@pytest.mark.parametrize(
    "y, n, error, message",
    [
        ([1, 2], 3, ValueError, r"X has 3 sequence\(s\) but y has 2 label\(s\)"),
        ([1, "a"], 2, TypeError, "mixes labels of kinds number and str"),
        ([[1, "a"], [2, "b"]], 2, None, None),  # columns of one kind each
        ([[1, "a"], ["b", "c"]], 2, TypeError, "mixes labels of kinds number and str"),
        (np.array([1, 2]), 2, None, None),
        (None, 5, None, None),
        ("ab", 2, TypeError, "y must be a sequence of labels"),
        (7, 1, TypeError, "y must be a sequence of labels"),
    ],
)
def test_check_targets(y, n, error, message):
    if error is None:
        check_targets(y, n)
    else:
        with pytest.raises(error, match=message):
            check_targets(y, n)


def test_pad_and_pack_name_the_sequence_with_other_frames():
    for stack in (pad_sequences, pack_sequences):
        with pytest.raises(
            ValueError,
            match=r"Sequence 1 has shape \(2, 4\), but sequence 0 has "
            r"frames of shape \(3,\)",
        ):
            stack([np.zeros((2, 3)), np.zeros((2, 4))])


def test_an_object_array_of_sequences_is_a_list():
    ragged = np.empty(2, dtype=object)
    ragged[0], ragged[1] = np.zeros((2, 3)), np.ones((4, 3))
    assert sequence_kind(ragged) == "list"
    assert as_sequence_batch(ragged).lengths.tolist() == [2, 4]


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize(
    ("value", "problem"),
    [(np.nan, "contains NaN"), (-np.inf, "contains inf"), (-1e30, r"has values beyond \+-1e\+20")],
)
def test_one_bad_value_in_many_blocks_is_found_and_named(dtype, value, problem):
    # 150,000 frames: the value check runs over several blocks of frames.
    sequences = [np.ones((5000, 6), dtype) for _ in range(30)]
    sequences[23][4321, 5] = value
    with pytest.raises(ValueError, match=rf"Sequence 23 {problem}.*frame 4321"):
        as_sequence_batch(sequences, max_abs=1e20)
    sequences[23][4321, 5] = 1.0
    assert as_sequence_batch(sequences, max_abs=1e20).n_frames == 150_000
