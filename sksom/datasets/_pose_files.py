"""Readers of pose estimators' files: OpenPose JSON folders, landmark CSVs, keypoint arrays.

Each returns one sequence in sksom's contract, ``(T, J, C)`` with a missing
joint as NaN, its confidences ``(T, J)`` beside it and its skeleton layout.
"""

import csv
import json
import re
from pathlib import Path

import numpy as np
from sklearn.utils import Bunch

from ..skeleton import get_layout

__all__ = ["read_keypoint_array", "read_landmark_csv", "read_openpose_folder"]


def _result(frames, confidence, layout, path, min_confidence, **extra):
    """The reader's Bunch: coordinates with joints below ``min_confidence`` as NaN."""
    frames = frames.copy()
    frames[~(confidence >= min_confidence)] = np.nan
    return Bunch(frames=frames, confidence=confidence, layout=layout, path=str(path), **extra)


# -- OpenPose -----------------------------------------------------------------


def read_openpose_folder(path, *, layout="body25", min_confidence=0.05):
    """Read a folder of OpenPose JSON files (``--write_json``), one file a frame.

    The files are read in the order of their names (OpenPose numbers them).
    People are followed from frame to frame (by OpenPose's ``person_id`` where
    it tracked them, else each person joins the track whose last pose is
    nearest, within the size of that pose), and one track is returned, chosen
    as :func:`read_ntu_skeleton` chooses a body: the one that moves most (the
    summed variance of its joints), then the one tracked longest. Frames where
    that person is not seen are lost tracking (every joint NaN).

    Parameters
    ----------
    path : str or path-like
        The folder of ``*.json`` files.
    layout : str or SkeletonLayout, default="body25"
        The keypoints' layout (``"body25"``; ``"coco17"`` for a COCO model
        writing 17 keypoints); every person's ``pose_keypoints_2d`` must have
        ``3 * n_joints`` values, ``x, y, c`` per joint.
    min_confidence : float, default=0.05
        Keypoints with a lower confidence are missing (OpenPose writes
        ``0, 0, 0`` for a keypoint it did not find).

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        ``frames`` (T, J, 2) pixel coordinates, NaN where missing;
        ``confidence`` (T, J); ``layout``; ``path``; ``files`` (the frames'
        file names); ``n_people`` (people seen in each frame); ``n_tracks``.

    Raises
    ------
    ValueError
        For a folder without JSON files, a file that is not JSON (naming its
        line) or whose people's keypoints do not fit the layout.
    """
    layout = get_layout(layout)
    folder = Path(path)
    files = sorted(folder.glob("*.json"))
    if not files:
        raise ValueError(f"{folder}: no OpenPose *.json files in this folder.")
    people = [_openpose_people(file, layout.n_joints) for file in files]
    tracks = _follow(people)
    chosen = _most_moving(tracks)
    frames = np.full((len(files), layout.n_joints, 2), np.nan)
    confidence = np.zeros((len(files), layout.n_joints))
    for frame, keypoints in tracks[chosen].items():
        frames[frame], confidence[frame] = keypoints[:, :2], keypoints[:, 2]
    return _result(
        frames, confidence, layout, folder, min_confidence, files=[f.name for f in files],
        n_people=np.array([len(p) for p in people]), n_tracks=len(tracks),
    )  # fmt: skip


def _openpose_people(file, n_joints):
    """``(person_id, keypoints (J, 3))`` of every person of one OpenPose file."""
    text = file.read_text()
    try:
        content = json.loads(text)
    except json.JSONDecodeError as error:
        raise ValueError(f"{file}, line {error.lineno}: not JSON ({error.msg}).") from None
    if not isinstance(content, dict) or not isinstance(content.get("people"), list):
        raise ValueError(f"{file}: no 'people' list; not an OpenPose --write_json file.")
    people = []
    for k, person in enumerate(content["people"]):
        values = person.get("pose_keypoints_2d") if isinstance(person, dict) else None
        try:
            keypoints = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError):
            keypoints = np.empty(0)
        if keypoints.ndim != 1 or keypoints.size != 3 * n_joints:
            raise ValueError(
                f"{file}: person {k} has no pose_keypoints_2d of {3 * n_joints} numbers "
                f"(x, y, c for each of the layout's {n_joints} joints); pass the layout of the "
                "OpenPose model that wrote it."
            )
        person_id = person.get("person_id", -1)
        person_id = person_id[0] if isinstance(person_id, list) else person_id
        people.append((person_id, keypoints.reshape(n_joints, 3)))
    return people


def _follow(people):
    """Tracks ``{frame: keypoints}``: OpenPose's ids, else the nearest last pose in reach."""
    tracks, ids, last = [], {}, []
    for frame, persons in enumerate(people):
        taken = set()
        for person_id, keypoints in persons:
            if person_id not in (-1, None):
                track = ids.setdefault(person_id, len(tracks))
            else:
                track = _nearest_track(keypoints, last, taken)
            if track is None or track >= len(tracks):
                track = len(tracks)
                tracks.append({})
                last.append(keypoints)
            tracks[track][frame] = keypoints
            last[track] = keypoints
            taken.add(track)
    return tracks


def _nearest_track(keypoints, last, taken):
    """The free track whose last pose is nearest, if it is within that pose's size."""
    best, best_distance = None, np.inf
    for track, previous in enumerate(last):
        both = (keypoints[:, 2] > 0) & (previous[:, 2] > 0)
        if track in taken or not both.any():
            continue
        distance = np.linalg.norm(keypoints[both, :2] - previous[both, :2], axis=1).mean()
        seen = previous[previous[:, 2] > 0, :2]
        size = np.linalg.norm(seen.max(axis=0) - seen.min(axis=0))
        if distance <= size and distance < best_distance:
            best, best_distance = track, distance
    return best


def _most_moving(tracks):
    """Index of the track that moves most (summed variance of its found joints), then longest."""

    def motion(track):
        keypoints = np.stack(list(track.values()))
        xy = np.where(keypoints[..., 2:] > 0, keypoints[..., :2], np.nan)
        with np.errstate(invalid="ignore"):
            variance = np.nanvar(xy, axis=0) if len(xy) > 1 else np.zeros(1)
        return float(np.nansum(variance)), len(track)

    return max(range(len(tracks)), key=lambda k: motion(tracks[k]))


# -- landmark CSV ---------------------------------------------------------------

_QUANTITIES = {"x": 0, "y": 1, "z": 2, "visibility": 3, "v": 3}
_NAMED = [
    re.compile(r"^(?P<q>x|y|z|visibility|v)_?(?P<j>\w+?)$"),
    re.compile(r"^(?P<j>\w+?)_(?P<q>x|y|z|visibility|v)$"),
]


def read_landmark_csv(path, *, layout="mediapipe_pose_2d", min_visibility=0.5):
    """Read a per-frame landmark CSV as MediaPipe users write it: one line a frame.

    Columns ``x, y, z, visibility`` of every landmark, either **named** in a
    header line (``x_0, y_0, z_0, visibility_0, ...``, ``x0``, or with the
    landmark's name, ``nose_x`` / ``x_nose``; other columns such as ``frame``
    or ``timestamp`` are ignored) or **numbered**: no header, four values a
    landmark in the layout's order, after an optional frame-number column.

    Parameters
    ----------
    path : str or path-like
        The CSV file.
    layout : str or SkeletonLayout, default="mediapipe_pose_2d"
        The landmarks' layout: ``"mediapipe_pose_2d"`` keeps ``x, y`` (the
        image landmarks), ``"mediapipe_pose"`` ``x, y, z`` (world landmarks).
    min_visibility : float, default=0.5
        Landmarks with a lower visibility are missing (MediaPipe's default
        threshold); a file without a visibility column counts every landmark
        as visible.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        ``frames`` (T, J, n_dims), NaN where missing; ``confidence`` (T, J),
        the visibilities; ``layout``; ``path``.

    Raises
    ------
    ValueError
        Naming the file and line of a value that is not a number or of a line
        with another number of values, and the columns that are missing.
    """
    layout = get_layout(layout)
    path = Path(path)
    with path.open(newline="") as handle:
        rows = [row for row in csv.reader(handle) if any(cell.strip() for cell in row)]
    if not rows:
        raise ValueError(f"{path}: no lines; a landmark CSV has one line a frame.")
    header = None if _is_numbers(rows[0]) else [cell.strip() for cell in rows[0]]
    body = rows[1:] if header else rows
    first_line = 2 if header else 1
    values = _numbers(body, path, first_line)
    columns = (
        _named_columns(header, layout, path) if header else _numbered_columns(values, layout, path)
    )
    n_dims = layout.n_dims or 3
    frames = np.stack([values[:, columns[:, c]] for c in range(n_dims)], axis=2)
    visible = columns[:, 3] >= 0
    confidence = np.ones(frames.shape[:2])
    confidence[:, visible] = values[:, columns[visible, 3]]
    return _result(frames, confidence, layout, path, min_visibility)


def _is_numbers(row):
    try:
        [float(cell) for cell in row]
    except ValueError:
        return False
    return True


def _numbers(rows, path, first_line):
    widths = {len(row) for row in rows}
    if len(widths) > 1:
        width = len(rows[0])
        k = next(k for k, row in enumerate(rows) if len(row) != width)
        raise ValueError(
            f"{path}, line {first_line + k}: {len(rows[k])} values, but line {first_line} has "
            f"{width}; every frame needs the same columns."
        )
    try:
        return np.array(rows, dtype=np.float64).reshape(len(rows), -1)
    except ValueError:
        for k, row in enumerate(rows):
            for cell in row:
                try:
                    float(cell)
                except ValueError:
                    raise ValueError(
                        f"{path}, line {first_line + k}: {cell.strip()!r} is not a number."
                    ) from None
        raise


def _named_columns(header, layout, path):
    """Column of (x, y, z, visibility) of every joint (-1: none) from the header's names."""
    columns = np.full((layout.n_joints, 4), -1)
    for index, name in enumerate(header):
        match = next((m for m in (p.match(name.lower()) for p in _NAMED) if m), None)
        if match is None:
            continue
        joint = match["j"]
        if joint.isdigit():
            joint = int(joint)
        elif joint not in layout.joints:
            continue
        if isinstance(joint, int) and joint >= layout.n_joints:
            raise ValueError(
                f"{path}, line 1: column {name!r} names landmark {joint}, but layout "
                f"{layout.name!r} has {layout.n_joints}; pass the layout of the file."
            )
        columns[layout.index(joint), _QUANTITIES[match["q"]]] = index
    needed = "xyz"[: layout.n_dims or 3]
    absent = [f"{q}_{j}" for j in range(layout.n_joints) for c, q in enumerate(needed)
              if columns[j, c] < 0]  # fmt: skip
    if absent:
        shown = ", ".join(absent[:6]) + (", ..." if len(absent) > 6 else "")
        raise ValueError(
            f"{path}, line 1: no column for {shown} ({len(absent)} of the {needed} columns of "
            f"layout {layout.name!r}'s {layout.n_joints} landmarks)."
        )
    return columns


def _numbered_columns(values, layout, path):
    """Columns of a file without a header: 4 values a landmark, after an optional frame column."""
    width = 4 * layout.n_joints
    if values.shape[1] not in (width, width + 1):
        raise ValueError(
            f"{path}, line 1: {values.shape[1]} values; a landmark CSV without a header has "
            f"x, y, z, visibility for each of layout {layout.name} ({layout.n_joints}) "
            f"landmarks ({width} values, or {width + 1} after a frame number)."
        )
    start = values.shape[1] - width
    return start + np.arange(width).reshape(layout.n_joints, 4)


# -- arrays ---------------------------------------------------------------------


def read_keypoint_array(path, *, layout, key=None, confidence=None, min_confidence=0.5):
    """Read keypoints saved by numpy: a ``.npy`` array or an array of a ``.npz`` file.

    Parameters
    ----------
    path : str or path-like
        A ``.npy`` file of shape ``(T, J, C)``, or a ``.npz`` file.
    layout : str or SkeletonLayout
        The keypoints' layout; ``C`` must be its ``n_dims`` (or one more with
        ``confidence="last_channel"``).
    key : str, default=None
        The array of a ``.npz`` file: by default its only array, or the one
        named ``keypoints``.
    confidence : str, default=None
        ``"last_channel"``: the keypoints' last channel is their confidence;
        the name of a ``.npz`` array ``(T, J)`` of confidences beside them;
        None: every keypoint is confident (NaN keypoints are still missing).
    min_confidence : float, default=0.5
        Keypoints with a lower confidence are missing.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        ``frames`` (T, J, n_dims), NaN where missing; ``confidence`` (T, J);
        ``layout``; ``path``.
    """
    layout = get_layout(layout)
    path = Path(path)
    try:
        stored = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as error:
        raise ValueError(f"{path}: not a numpy .npy or .npz file ({error}).") from None
    if isinstance(stored, np.lib.npyio.NpzFile):
        with stored:
            keypoints = _npz_array(stored, key, path)
            scores = None
            if confidence not in (None, "last_channel"):
                scores = np.asarray(_npz_array(stored, confidence, path), dtype=np.float64)
    else:
        keypoints, scores = stored, None
        if confidence not in (None, "last_channel"):
            raise ValueError(f"{path}: a .npy file holds one array; confidence={confidence!r} "
                             "names an array of a .npz file.")  # fmt: skip
    keypoints = np.asarray(keypoints, dtype=np.float64)
    extra = confidence == "last_channel"
    n_dims = layout.n_dims or (keypoints.shape[-1] - extra)
    expected = (layout.n_joints, n_dims + extra)
    if keypoints.ndim != 3 or keypoints.shape[1:] != expected:
        raise ValueError(
            f"{path}: keypoints of shape {keypoints.shape}, but layout {layout.name!r} needs "
            f"(T, {expected[0]}, {expected[1]})"
            + (" with the confidence as the last channel" if extra else "")
            + "; pass the layout of the file (or confidence='last_channel')."
        )
    if extra:
        keypoints, scores = keypoints[..., :-1], keypoints[..., -1]
    if scores is None:
        scores = np.ones(keypoints.shape[:2])
    if scores.shape != keypoints.shape[:2]:
        raise ValueError(
            f"{path}: confidence of shape {scores.shape} for keypoints of shape "
            f"{keypoints.shape}; ({keypoints.shape[0]}, {keypoints.shape[1]}) expected."
        )
    return _result(keypoints, scores, layout, path, min_confidence)


def _npz_array(stored, key, path):
    names = list(stored.files)
    if key is None:
        key = names[0] if len(names) == 1 else "keypoints"
    if key not in names:
        raise ValueError(f"{path}: no array {key!r}; it holds {', '.join(names)}. Pass key=.")
    return stored[key]
