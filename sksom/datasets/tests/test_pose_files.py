"""Readers of pose estimators' files, on files the tests write: OpenPose JSON, landmark CSV, arrays."""

import json

import numpy as np
import pytest

from sksom.datasets import read_keypoint_array, read_landmark_csv, read_openpose_folder
from sksom.preprocessing import LostTrackingInterpolator
from sksom.skeleton import BODY_25, COCO_17, MEDIAPIPE_POSE, MEDIAPIPE_POSE_2D


def _body(rng, n_joints, centre, scale=50.0):
    return centre + scale * rng.normal(size=(n_joints, 2))


def _write_openpose(folder, frames_of_people):
    """One ``*_keypoints.json`` a frame; ``frames_of_people``: lists of (J, 3) arrays."""
    folder.mkdir(exist_ok=True)
    for k, people in enumerate(frames_of_people):
        content = {"version": 1.3, "people": [
            {"person_id": [-1], "pose_keypoints_2d": p.ravel().tolist()} for p in people
        ]}  # fmt: skip
        (folder / f"clip_{k:012d}_keypoints.json").write_text(json.dumps(content))
    return folder


def test_openpose_folder_follows_and_keeps_the_person_who_moves(tmp_path):
    rng = np.random.default_rng(0)
    still = np.column_stack([_body(rng, 25, 600.0), np.full(25, 0.9)])
    actor = np.column_stack([_body(rng, 25, 200.0), np.full(25, 0.8)])
    frames, truth = [], []
    for t in range(12):
        moved = actor.copy()
        moved[:, 0] += 10.0 * t  # walks to the right
        moved[4, 2] = 0.0 if t == 5 else moved[4, 2]  # the right wrist not found once
        people = [still, moved] if t % 2 else [moved, still]  # OpenPose's order varies
        frames.append(people if t != 8 else [still])  # the actor not seen in frame 8
        truth.append(moved)
    data = read_openpose_folder(_write_openpose(tmp_path / "clip", frames))
    assert data.layout is BODY_25 and data.frames.shape == (12, 25, 2)
    assert data.n_tracks == 2 and data.n_people.tolist()[:3] == [2, 2, 2]
    for t in (0, 3, 11):
        np.testing.assert_allclose(data.frames[t], truth[t][:, :2])
    assert np.isnan(data.frames[8]).all() and np.isnan(data.frames[5, 4]).all()
    assert np.isfinite(np.delete(data.frames[5], 4, axis=0)).all()
    assert data.confidence[5, 4] == 0 and data.confidence[0, 0] == pytest.approx(0.8)
    assert np.isfinite(
        LostTrackingInterpolator(layout=data.layout).fit_transform([data.frames])[0]
    ).all()


def test_openpose_folder_bad_files_are_named(tmp_path):
    with pytest.raises(ValueError, match="no OpenPose \\*.json files"):
        read_openpose_folder(tmp_path)
    good = np.ones((25, 3))
    folder = _write_openpose(tmp_path / "bad", [[good], [good]])
    (folder / "clip_000000000001_keypoints.json").write_text('{"people": [\n  {"pose_')
    with pytest.raises(ValueError, match=r"clip_000000000001_keypoints.json, line 2: not JSON"):
        read_openpose_folder(folder)
    _write_openpose(folder, [[good], [good]])
    with pytest.raises(ValueError, match=r"person 0 has no pose_keypoints_2d of 51 numbers"):
        read_openpose_folder(folder, layout="coco17")
    (folder / "clip_000000000001_keypoints.json").write_text('{"version": 1.3}')
    with pytest.raises(ValueError, match="no 'people' list"):
        read_openpose_folder(folder)


def _landmark_rows(n_frames, n_joints, rng):
    values = rng.uniform(0, 1, size=(n_frames, n_joints, 4))
    values[..., 3] = rng.uniform(0.6, 1.0, size=(n_frames, n_joints))
    values[1, 3, 3] = 0.1  # one landmark not visible
    return values


@pytest.mark.parametrize("style", ["x_0", "x0", "nose_x", "numbered", "numbered+frame"])
def test_landmark_csv_named_or_numbered(tmp_path, style):
    rng = np.random.default_rng(1)
    values = _landmark_rows(3, 33, rng)
    quantities = ("x", "y", "z", "visibility")
    names = {
        "x_0": [f"{q}_{j}" for j in range(33) for q in quantities],
        "x0": [f"{q}{j}" for j in range(33) for q in quantities],
        "nose_x": [f"{name}_{q}" for name in MEDIAPIPE_POSE.joints for q in quantities],
    }
    lines = [",".join(f"{v:.17g}" for v in row.ravel()) for row in values]
    if style in names:
        lines = ["frame," + ",".join(names[style])] + [
            f"{k},{line}" for k, line in enumerate(lines)
        ]
    elif style == "numbered+frame":
        lines = [f"{k},{line}" for k, line in enumerate(lines)]
    path = tmp_path / "landmarks.csv"
    path.write_text("\n".join(lines) + "\n")
    image = read_landmark_csv(path)
    assert image.layout is MEDIAPIPE_POSE_2D and image.frames.shape == (3, 33, 2)
    np.testing.assert_array_equal(image.confidence, values[..., 3])
    expected = values[..., :2].copy()
    expected[1, 3] = np.nan
    np.testing.assert_array_equal(image.frames, expected)
    world = read_landmark_csv(path, layout="mediapipe_pose")
    assert world.frames.shape == (3, 33, 3)


_HEADER = ",".join(f"{q}_{j}" for j in range(33) for q in ("x", "y", "z", "visibility"))
_ROW = ",".join(["0.5"] * 132)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (f"{_HEADER}\n{_ROW}\n{_ROW[:-3]}oops\n", r"bad.csv, line 3: 'oops' is not a number"),
        (f"{_HEADER}\n{_ROW}\n{_ROW},0.5\n", r"line 3: 133 values, but line 2 has 132"),
        (f"{_HEADER.replace('x_7,', 'q_7,')}\n{_ROW}\n", r"line 1: no column for x_7"),
        (f"{_ROW[:-4]}\n", r"line 1: 131 values; .*132 values, or 133"),
    ],
)
def test_landmark_csv_bad_lines_are_named(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        read_landmark_csv(path)


def test_keypoint_arrays_npy_and_npz(tmp_path):
    rng = np.random.default_rng(2)
    keypoints = rng.normal(size=(5, 17, 3))
    keypoints[2, 1, 2] = 0.2  # confidence as the last channel
    np.save(tmp_path / "k.npy", keypoints)
    data = read_keypoint_array(tmp_path / "k.npy", layout="coco17", confidence="last_channel",
                               min_confidence=-np.inf)  # fmt: skip
    np.testing.assert_array_equal(data.frames, keypoints[..., :2])
    assert data.layout is COCO_17
    scores = np.full((5, 17), 0.9)
    scores[0, 0] = 0.1
    np.savez(tmp_path / "k.npz", keypoints=keypoints[..., :2], scores=scores)
    data = read_keypoint_array(tmp_path / "k.npz", layout="coco17", confidence="scores")
    assert np.isnan(data.frames[0, 0]).all() and np.isfinite(data.frames[1:]).all()
    with pytest.raises(ValueError, match=r"k.npy: keypoints of shape \(5, 17, 3\), but layout 'coco17' needs \(T, 17, 2\)"):  # fmt: skip
        read_keypoint_array(tmp_path / "k.npy", layout="coco17")
    with pytest.raises(ValueError, match=r"no array 'conf'; it holds keypoints, scores"):
        read_keypoint_array(tmp_path / "k.npz", layout="coco17", confidence="conf")
    (tmp_path / "x.npy").write_text("not numpy")
    with pytest.raises(ValueError, match=r"x.npy: not a numpy .npy or .npz file"):
        read_keypoint_array(tmp_path / "x.npy", layout="coco17")
