import numpy as np
import pytest

from sksom.datasets import read_skeleton_file


def _values(n_frames, n_joints, n_columns, seed=0):
    return np.random.default_rng(seed).uniform(-3, 3, size=(n_frames, n_joints, n_columns))


def _write_lines(path, lines):
    path.write_text("\n".join(lines) + "\n")
    return path


def _write_joint_per_line(path, values):
    np.savetxt(path, values.reshape(-1, values.shape[-1]), fmt="%.17g")
    return path


def test_joint_per_line_round_trip_with_extra_columns(tmp_path):
    values = _values(5, 4, 4)
    path = _write_joint_per_line(tmp_path / "seq.txt", values)

    skeletons, extra = read_skeleton_file(path, n_joints=4, return_extra=True)

    assert skeletons.dtype == np.float64 and skeletons.shape == (5, 4, 3)
    np.testing.assert_array_equal(skeletons, values[:, :, :3])
    np.testing.assert_array_equal(extra, values[:, :, 3:])


def test_frame_per_line_reads_the_same_skeletons(tmp_path):
    values = _values(6, 3, 4, seed=1)
    joint_path = _write_joint_per_line(tmp_path / "joints.txt", values)
    frame_path = tmp_path / "frames.txt"
    np.savetxt(frame_path, values.reshape(6, -1), fmt="%.17g")

    by_joint = read_skeleton_file(joint_path, n_joints=3)
    by_frame = read_skeleton_file(frame_path, n_joints=3, format="frame_per_line")

    np.testing.assert_array_equal(by_frame, by_joint)


def test_coords_select_and_order_columns(tmp_path):
    values = _values(2, 2, 5, seed=2)
    path = _write_joint_per_line(tmp_path / "seq.txt", values)

    skeletons, extra = read_skeleton_file(path, n_joints=2, coords=(2, 0, 4), return_extra=True)

    np.testing.assert_array_equal(skeletons, values[:, :, [2, 0, 4]])
    np.testing.assert_array_equal(extra, values[:, :, [1, 3]])


def test_blank_lines_and_crlf_are_ignored(tmp_path):
    values = _values(2, 2, 3, seed=3)
    lines = [" ".join(f"{v:.17g}" for v in row) for row in values.reshape(-1, 3)]
    path = tmp_path / "seq.txt"
    path.write_bytes(("\r\n".join(lines[:2] + [""] + lines[2:]) + "\r\n\r\n").encode())

    np.testing.assert_array_equal(read_skeleton_file(path, n_joints=2), values)


def test_truncated_file_names_file_and_first_line_of_incomplete_frame(tmp_path):
    path = _write_joint_per_line(tmp_path / "cut.txt", _values(3, 4, 4))
    lines = path.read_text().splitlines()
    _write_lines(path, lines[:-2])

    with pytest.raises(ValueError, match=r"cut\.txt.*10 joint lines.*from line 9.*2 joint"):
        read_skeleton_file(path, n_joints=4)


@pytest.mark.parametrize(
    "bad_line, message",
    [
        ("1 2 3", r"bad\.txt, line 3: expected 4 values, found 3: '1 2 3'"),
        ("1 2 3 1 0", r"bad\.txt, line 3: expected 4 values, found 5"),
        ("1 2 x3 1", r"bad\.txt, line 3: 'x3' is not a number"),
        ("1,2,3,1", r"bad\.txt, line 3: expected 4 values, found 1"),
    ],
)
def test_malformed_line_names_the_line(tmp_path, bad_line, message):
    lines = ["1 2 3 1"] * 4
    lines[2] = bad_line
    path = _write_lines(tmp_path / "bad.txt", lines)

    with pytest.raises(ValueError, match=message):
        read_skeleton_file(path, n_joints=2)


def test_declared_column_count_is_enforced(tmp_path):
    path = _write_lines(tmp_path / "three.txt", ["1 2 3"] * 4)

    with pytest.raises(ValueError, match=r"three\.txt, line 1: expected 4 values, found 3"):
        read_skeleton_file(path, n_joints=2, n_columns=4)


def test_non_finite_value_names_the_line(tmp_path):
    path = _write_lines(tmp_path / "nan.txt", ["1 2 3", "", "1 nan 3"])

    with pytest.raises(ValueError, match=r"nan\.txt, line 3: a value is NaN or infinite"):
        read_skeleton_file(path, n_joints=1)


@pytest.mark.parametrize("content", ["", "  \n\n \t\n"])
def test_empty_file_is_a_clear_error(tmp_path, content):
    path = tmp_path / "empty.txt"
    path.write_text(content)

    with pytest.raises(ValueError, match=r"empty\.txt is empty"):
        read_skeleton_file(path)


def test_binary_file_is_a_clear_error(tmp_path):
    path = tmp_path / "image.png"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")

    with pytest.raises(ValueError, match=r"image\.png is not a text file"):
        read_skeleton_file(path)


def test_frame_per_line_needs_a_multiple_of_n_joints(tmp_path):
    path = _write_lines(tmp_path / "frames.txt", ["1 2 3 4 5 6 7"] * 2)

    with pytest.raises(ValueError, match=r"frames\.txt, line 1: 7 values .* n_joints=2"):
        read_skeleton_file(path, n_joints=2, format="frame_per_line")


@pytest.mark.parametrize("coords", [(0, 1, 3), (0, 0, 1), (), (0.0, 1.0, 2.0)])
def test_bad_coords_are_rejected(tmp_path, coords):
    path = _write_lines(tmp_path / "seq.txt", ["1 2 3"] * 2)

    with pytest.raises(ValueError, match="coords"):
        read_skeleton_file(path, n_joints=1, coords=coords)


def test_invalid_format_is_rejected(tmp_path):
    path = _write_lines(tmp_path / "seq.txt", ["1 2 3"])

    with pytest.raises(ValueError, match="format"):
        read_skeleton_file(path, n_joints=1, format="csv")


def test_single_line_file_gives_one_frame(tmp_path):
    path = _write_lines(tmp_path / "one.txt", ["1 2 3"])

    assert read_skeleton_file(path, n_joints=1).tolist() == [[[1.0, 2.0, 3.0]]]
