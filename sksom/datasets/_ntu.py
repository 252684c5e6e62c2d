"""Reader and loader of NTU RGB+D / NTU RGB+D 120 skeleton files (Shahroudy et al., CVPR 2016).

A ``.skeleton`` file is plain text: the number of frames, then per frame the
number of bodies and per body one line of ten body values (tracking id, clipped
edges, hand confidences and states, restriction, lean, tracking state), the
number of joints (25) and one line per joint of twelve values: ``x y z`` in
metres (camera space), depth-image ``x y``, colour-image ``x y``, the joint's
orientation quaternion ``w x y z`` and its tracking state.
"""

import os
import re
from collections.abc import Sequence
from numbers import Integral
from pathlib import Path

import numpy as np
from sklearn.utils import Bunch

from ..skeleton import get_layout
from ..utils._sklearn_compat import Interval, StrOptions, validate_params
from ._home import dataset_folder

__all__ = [
    "NTU_BENCHMARKS",
    "NTU_MUTUAL_ACTIONS",
    "NTUSkeletons",
    "iter_ntu_rgbd",
    "load_ntu_rgbd",
    "parse_ntu_name",
    "read_ntu_skeleton",
    "write_ntu_skeleton",
]

N_JOINTS = 25
FRAME_RATE = 30.0
_BODY_VALUES = 10
_JOINT_VALUES = 12
_NAME_PATTERN = re.compile(r"S(\d{3})C(\d{3})P(\d{3})R(\d{3})A(\d{3})")
_FIELDS = ("setup", "camera", "subject", "replication", "action")

_TRAIN_SUBJECTS_60 = (1, 2, 4, 5, 8, 9, 13, 14, 15, 16, 17, 18, 19, 25, 27, 28, 31, 34, 35, 38)
_TRAIN_SUBJECTS_120 = _TRAIN_SUBJECTS_60 + (
    45, 46, 47, 49, 50, 52, 53, 54, 55, 56, 57, 58, 59, 70, 74, 78, 80, 81, 82, 83, 84, 85,
    86, 89, 91, 92, 93, 94, 95, 97, 98, 100, 103,
)  # fmt: skip

NTU_BENCHMARKS = {
    "cross-subject": ("subject", frozenset(_TRAIN_SUBJECTS_60)),
    "cross-view": ("camera", frozenset({2, 3})),
    "cross-subject-120": ("subject", frozenset(_TRAIN_SUBJECTS_120)),
    "cross-setup": ("setup", frozenset(range(2, 33, 2))),
}
"""The published protocols: the field of the file name that decides, and its training values.

NTU RGB+D (60 actions): ``"cross-subject"`` trains on 20 named subjects and
``"cross-view"`` on cameras 2 and 3. NTU RGB+D 120: ``"cross-subject-120"``
trains on 53 named subjects and ``"cross-setup"`` on the even setup numbers.
"""

NTU_MUTUAL_ACTIONS = frozenset([*range(50, 61), *range(106, 121)])
"""Action numbers performed by two people (A050-A060 and A106-A120)."""


def parse_ntu_name(name):
    """The setup, camera, subject, replication and action numbers of an NTU file name.

    Parameters
    ----------
    name : str or path-like
        A file name or path such as ``"S001C002P003R002A013.skeleton"``.

    Returns
    -------
    fields : dict
        ``setup``, ``camera``, ``subject``, ``replication`` and ``action``, as ints.

    Examples
    --------
    >>> from sksom.datasets import parse_ntu_name
    >>> parse_ntu_name("S001C002P003R002A013.skeleton")
    {'setup': 1, 'camera': 2, 'subject': 3, 'replication': 2, 'action': 13}
    """
    match = _NAME_PATTERN.search(Path(name).name)
    if match is None:
        raise ValueError(
            f"{name!r} is not an NTU RGB+D sample name (SsssCcccPpppRrrrAaaa, "
            "e.g. S001C002P003R002A013.skeleton)."
        )
    return dict(zip(_FIELDS, map(int, match.groups())))


def _int_at(lines, index, path, what):
    if index >= len(lines):
        raise ValueError(f"{path}: the file ends at line {len(lines)}; {what} was expected.")
    try:
        return int(lines[index])
    except ValueError:
        raise ValueError(
            f"{path}, line {index + 1}: {what} must be a whole number; got {lines[index]!r}."
        ) from None


def _count_at(lines, index, path, what):
    count = _int_at(lines, index, path, what)
    if count < 0:
        raise ValueError(f"{path}, line {index + 1}: {what} must be 0 or more; got {count}.")
    return count


def _body_records(lines, path):
    """Per body appearance ``(frame, tracking id, first joint line)``, from the file's structure.

    The loop walks headers only (one step per body and frame); the joint values are
    converted afterwards in one vectorised call.
    """
    n_frames = _count_at(lines, 0, path, "the number of frames")
    records, line = [], 1
    for frame in range(n_frames):
        n_bodies = _count_at(lines, line, path, f"the body count of frame {frame}")
        line += 1
        for _ in range(n_bodies):
            if line >= len(lines) or len(lines[line].split()) != _BODY_VALUES:
                raise ValueError(
                    f"{path}, line {line + 1}: frame {frame} needs a line of "
                    f"{_BODY_VALUES} body values."
                )
            body_id = lines[line].split()[0]
            n_joints = _int_at(lines, line + 1, path, f"the joint count of frame {frame}")
            if n_joints != N_JOINTS:
                raise ValueError(
                    f"{path}, line {line + 2}: frame {frame} has {n_joints} joints; "
                    f"NTU skeletons have {N_JOINTS}."
                )
            if line + 2 + N_JOINTS > len(lines):
                raise ValueError(
                    f"{path}: the file ends at line {len(lines)}, inside the joint lines of "
                    f"frame {frame} (lines {line + 3} to {line + 2 + N_JOINTS}): it is cut short."
                )
            records.append((frame, body_id, line + 2))
            line += 2 + N_JOINTS
    extra = next((i for i in range(line, len(lines)) if lines[i].strip()), None)
    if extra is not None:
        raise ValueError(
            f"{path}, line {extra + 1}: more text after the last of the {n_frames} frames that "
            f"line 1 announces ({lines[extra].strip()[:40]!r}): the frame count is wrong or "
            "the file has trailing garbage."
        )
    return n_frames, records


def _joint_values(lines, records, path):
    """``(n_records, 25, 3)`` coordinates of every body appearance."""
    if not records:
        return np.empty((0, N_JOINTS, 3))
    starts = np.array([r[2] for r in records])
    joint_lines = [line for s in starts for line in lines[s : s + N_JOINTS]]
    try:
        values = np.loadtxt(joint_lines, dtype=np.float64, ndmin=2)
        values = values.reshape(len(records), N_JOINTS, _JOINT_VALUES)
    except ValueError:
        _raise_bad_joint_line(lines, starts, path)
    coords = values[:, :, :3]
    if not np.isfinite(coords).all():
        bad = int(np.flatnonzero(~np.isfinite(coords).all(axis=2).ravel())[0])
        raise ValueError(f"{path}, line {starts[bad // N_JOINTS] + bad % N_JOINTS + 1}: "
                         "a joint coordinate is not finite.")  # fmt: skip
    return coords


def _raise_bad_joint_line(lines, starts, path):
    for start in starts:
        for i in range(start, start + N_JOINTS):
            fields = lines[i].split()
            try:
                [float(f) for f in fields]
            except ValueError:
                fields = []
            if len(fields) != _JOINT_VALUES:
                raise ValueError(
                    f"{path}, line {i + 1}: a joint line needs {_JOINT_VALUES} numbers; "
                    f"got {lines[i].strip()!r}."
                )
    raise AssertionError("unreachable: some joint line failed to convert")  # pragma: no cover


def _rank_bodies(records, coords):
    """Tracking ids by decreasing motion: the summed variance of their joints over time.

    The actor moves; a second tracked "body" that is furniture, a reflection or a
    passer-by mostly does not. Ties (a body seen once) go to the longer-tracked one.
    """
    ids = np.array([r[1] for r in records])
    ranking = []
    for body_id in dict.fromkeys(ids):
        track = coords[ids == body_id]
        ranking.append((-float(track.var(axis=0).sum()), -len(track), body_id))
    return [str(body_id) for *_, body_id in sorted(ranking)]


@validate_params(
    {
        "path": [str, os.PathLike],
        "n_bodies": [Interval(Integral, 1, None, closed="left")],
        "return_info": ["boolean"],
    },
    prefer_skip_nested_validation=True,
)
def read_ntu_skeleton(path, *, n_bodies=1, return_info=False):
    """Read one NTU RGB+D ``.skeleton`` file as a skeleton sequence.

    The Kinect v2 tracks up to six bodies and gives each a tracking id. The
    ``n_bodies`` returned are the ids that **move most**: ranked by the summed
    variance of their 25 joints' coordinates over the frames they are tracked
    in (longer tracks first on ties), so that a still background "body" is not
    taken for the actor. With ``n_bodies=2`` (the two-person actions,
    :data:`NTU_MUTUAL_ACTIONS`) the more moving body comes first. A frame in
    which a returned body is not tracked holds zeros for its joints — sksom's
    mark of lost tracking, which :class:`~sksom.preprocessing.LostTrackingInterpolator`
    fills in.

    Parameters
    ----------
    path : str or path-like
        The ``.skeleton`` file.
    n_bodies : int, default=1
        Number of bodies to return, joint after joint: the frames have
        ``25 * n_bodies`` joints.
    return_info : bool, default=False
        Also return a dict: ``body_ids`` (the returned tracking ids, in order),
        ``tracked_frames`` (frames each was tracked in) and ``n_bodies_seen``.

    Returns
    -------
    skeletons : ndarray of shape (n_frames, 25 * n_bodies, 3)
        Camera-space coordinates in metres, float64.
    info : dict
        Only when ``return_info=True``.

    Raises
    ------
    ValueError
        If the file does not follow the format (the message names the file
        and line) or tracks no body in any frame.

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from sksom.datasets import read_ntu_skeleton, write_ntu_skeleton
    >>> bodies = np.zeros((4, 2, 25, 3))
    >>> bodies[:, 0] = np.random.default_rng(0).normal(size=(4, 25, 3))  # moves
    >>> bodies[:2, 1] = 1.0                                              # still, 2 frames
    >>> path = os.path.join(tempfile.mkdtemp(), "S001C001P001R001A001.skeleton")
    >>> write_ntu_skeleton(path, bodies, body_ids=["7", "8"])
    >>> skeletons, info = read_ntu_skeleton(path, return_info=True)
    >>> skeletons.shape, info["body_ids"], info["n_bodies_seen"]
    ((4, 25, 3), ['7'], 2)
    """
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except UnicodeDecodeError:
        raise ValueError(f"{path} is not a text file; NTU .skeleton files are text.") from None
    n_frames, records = _body_records(lines, path)
    coords = _joint_values(lines, records, path)
    if not records:
        raise ValueError(f"{path}: no body is tracked in any of its {n_frames} frames.")
    chosen = _rank_bodies(records, coords)[:n_bodies]
    frames = np.array([r[0] for r in records])
    ids = np.array([r[1] for r in records])
    skeletons = np.zeros((n_frames, n_bodies, N_JOINTS, 3))
    for slot, body_id in enumerate(chosen):
        mine = ids == body_id
        skeletons[frames[mine], slot] = coords[mine]
    skeletons = skeletons.reshape(n_frames, n_bodies * N_JOINTS, 3)
    if not return_info:
        return skeletons
    info = {
        "body_ids": chosen,
        "tracked_frames": [int(np.count_nonzero(ids == b)) for b in chosen],
        "n_bodies_seen": len(set(ids.tolist())),
    }
    return skeletons, info


def write_ntu_skeleton(path, bodies, *, body_ids=None):
    """Write skeletons as an NTU RGB+D ``.skeleton`` file (for tests, benchmarks, conversions).

    Parameters
    ----------
    path : str or path-like
        The file to write.
    bodies : array-like of shape (n_frames, n_bodies, 25, 3)
        Camera-space coordinates; a body whose joints are all zero (or NaN)
        in a frame is not tracked in that frame. The columns NTU stores beside
        the coordinates (image positions, orientations) are written as zeros,
        tracking states as 2 (tracked).
    body_ids : sequence of str, optional
        Tracking id of each body; by default ``"1"``, ``"2"``, ...

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from sksom.datasets import read_ntu_skeleton, write_ntu_skeleton
    >>> walk = np.random.default_rng(1).normal(size=(3, 1, 25, 3))
    >>> path = os.path.join(tempfile.mkdtemp(), "S001C001P001R001A001.skeleton")
    >>> write_ntu_skeleton(path, walk)
    >>> np.allclose(read_ntu_skeleton(path), walk[:, 0])
    True
    """
    bodies = np.asarray(bodies, dtype=np.float64)
    if bodies.ndim != 4 or bodies.shape[2:] != (N_JOINTS, 3):
        raise ValueError(
            f"bodies must have shape (n_frames, n_bodies, {N_JOINTS}, 3); got {bodies.shape}."
        )
    n_frames, n_bodies = bodies.shape[:2]
    body_ids = [str(i + 1) for i in range(n_bodies)] if body_ids is None else list(body_ids)
    if len(body_ids) != n_bodies:
        raise ValueError(f"{len(body_ids)} body_ids for {n_bodies} bodies.")
    finite = np.nan_to_num(bodies)
    tracked = finite.reshape(n_frames, n_bodies, -1).any(axis=2)
    out = [str(n_frames)]
    for frame in range(n_frames):
        present = np.flatnonzero(tracked[frame])
        out.append(str(len(present)))
        for b in present:
            out.append(f"{body_ids[b]} 0 0 0 0 0 0 0 0 2")
            out.append(str(N_JOINTS))
            out.extend(f"{x:.7g} {y:.7g} {z:.7g} 0 0 0 0 0 0 0 0 2" for x, y, z in finite[frame, b])
    Path(path).write_text("\n".join(out) + "\n")


class NTUSkeletons(Sequence):
    """The sequences of a list of NTU files, each read when it is indexed.

    Indexing with an int reads one file; with a slice, a boolean mask or an
    array of indices it gives another lazy collection. ``list(...)`` reads
    them all (the form sksom's estimators take).
    """

    def __init__(self, files, n_bodies=1):
        self.files = list(files)
        self.n_bodies = n_bodies

    def __len__(self):
        return len(self.files)

    def __getitem__(self, index):
        if isinstance(index, Integral):
            return read_ntu_skeleton(self.files[index], n_bodies=self.n_bodies)
        if isinstance(index, slice):
            return NTUSkeletons(self.files[index], self.n_bodies)
        picked = np.arange(len(self))[np.asarray(index)]
        return NTUSkeletons([self.files[i] for i in picked], self.n_bodies)

    def __repr__(self):
        return f"NTUSkeletons({len(self)} files, n_bodies={self.n_bodies})"


def _list_files(folder, actions, exclude):
    files = sorted(
        (f for f in folder.rglob("*.skeleton") if _NAME_PATTERN.fullmatch(f.stem)),
        key=lambda f: f.stem,
    )
    if not files:
        raise FileNotFoundError(
            f"No NTU RGB+D skeleton files (SsssCcccPpppRrrrAaaa.skeleton) in {folder} "
            "or its sub-folders."
        )
    excluded = {Path(e).stem for e in exclude}
    files = [f for f in files if f.stem not in excluded]
    if actions is not None:
        wanted = {int(a) for a in np.atleast_1d(actions)}
        files = [f for f in files if parse_ntu_name(f)["action"] in wanted]
    if not files:
        raise ValueError(f"No NTU RGB+D file of {folder} matches actions={actions}.")
    return files


def iter_ntu_rgbd(path=None, *, actions=None, n_bodies=1, exclude=()):
    """Yield ``(sample name, fields, skeletons)`` of an NTU folder, one file at a time.

    For data sets too large to hold in memory: each file is read when the
    iteration reaches it (see :func:`read_ntu_skeleton` for the body rule).
    Files that track no body are skipped.

    Parameters
    ----------
    path, actions, n_bodies, exclude
        As in :func:`load_ntu_rgbd`.

    Yields
    ------
    name : str
        The sample name, such as ``"S001C002P003R002A013"``.
    fields : dict
        Its setup, camera, subject, replication and action numbers.
    skeletons : ndarray of shape (n_frames, 25 * n_bodies, 3)

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from sksom.datasets import iter_ntu_rgbd, write_ntu_skeleton
    >>> folder = tempfile.mkdtemp()
    >>> for name in ("S001C001P001R001A001", "S001C002P002R001A002"):
    ...     write_ntu_skeleton(os.path.join(folder, name + ".skeleton"),
    ...                        np.random.default_rng(0).normal(size=(5, 1, 25, 3)))
    >>> [(name, fields["action"], s.shape) for name, fields, s in iter_ntu_rgbd(folder)]
    [('S001C001P001R001A001', 1, (5, 25, 3)), ('S001C002P002R001A002', 2, (5, 25, 3))]
    """
    for file in _list_files(dataset_folder(path, "ntu_rgbd", "NTU RGB+D"), actions, exclude):
        try:
            skeletons = read_ntu_skeleton(file, n_bodies=n_bodies)
        except ValueError as error:
            if "no body is tracked" not in str(error):
                raise
            continue
        yield file.stem, parse_ntu_name(file), skeletons


@validate_params(
    {
        "path": [str, os.PathLike, None],
        "benchmark": [StrOptions(set(NTU_BENCHMARKS))],
        "actions": ["array-like", Integral, None],
        "n_bodies": [Interval(Integral, 1, None, closed="left")],
        "exclude": ["array-like"],
        "lazy": ["boolean"],
    },
    prefer_skip_nested_validation=True,
)
def load_ntu_rgbd(
    path=None, *, benchmark="cross-subject", actions=None, n_bodies=1, exclude=(), lazy=True
):
    """Load NTU RGB+D (60 or 120) skeletons with the split of a published benchmark.

    The sample's setup, camera, subject, replication and action come from its
    file name (``SsssCcccPpppRrrrAaaa.skeleton``); the training part of each
    benchmark from :data:`NTU_BENCHMARKS`. The files are searched in ``path``
    and its sub-folders. By default (``lazy=True``) nothing but the names is
    read: ``sequences`` reads a file when it is indexed, as befits a data set
    of 10⁷ frames; ``list(data.sequences)`` or ``lazy=False`` reads them all.

    Parameters
    ----------
    path : str or path-like, default=None
        Folder of the ``.skeleton`` files; by default ``$SKSOM_DATA/ntu_rgbd``.
    benchmark : {"cross-subject", "cross-view", "cross-subject-120", "cross-setup"}, \
default="cross-subject"
        The protocol whose training part ``train`` marks.
    actions : array-like of int, default=None
        Keep only these action numbers (1-120); by default all.
    n_bodies : int, default=1
        Bodies per frame (see :func:`read_ntu_skeleton`); 2 for the two-person
        actions of :data:`NTU_MUTUAL_ACTIONS`.
    exclude : array-like of str, default=()
        Sample names to leave out, for example the published list of samples
        with missing skeletons.
    lazy : bool, default=True
        Read each file only when it is indexed.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        ``sequences`` (an :class:`NTUSkeletons` when lazy, else a list of
        arrays ``(T_i, 25 * n_bodies, 3)``), ``target`` (action numbers),
        ``subject``, ``camera``, ``setup``, ``replication``, ``ids`` (sample
        names), ``files``, ``train`` (bool, the benchmark's training part),
        ``benchmark``, ``layout`` (``"kinect_v2"`` for one body, else None),
        ``frame_rate`` (30.0) and ``DESCR``. When not lazy, files that track no
        body are left out and listed in ``skipped``.

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from sksom.datasets import load_ntu_rgbd, write_ntu_skeleton
    >>> folder = tempfile.mkdtemp()
    >>> for name in ("S001C001P001R001A001", "S001C001P003R001A001"):
    ...     write_ntu_skeleton(os.path.join(folder, name + ".skeleton"),
    ...                        np.random.default_rng(0).normal(size=(5, 1, 25, 3)))
    >>> data = load_ntu_rgbd(folder)
    >>> data.subject.tolist(), data.train.tolist(), data.sequences[0].shape
    ([1, 3], [True, False], (5, 25, 3))
    """
    folder = dataset_folder(path, "ntu_rgbd", "NTU RGB+D")
    files = _list_files(folder, actions, exclude)
    skipped = []
    if lazy:
        sequences = NTUSkeletons(files, n_bodies)
    else:
        sequences, kept = [], []
        for file in files:
            try:
                sequences.append(read_ntu_skeleton(file, n_bodies=n_bodies))
                kept.append(file)
            except ValueError as error:
                if "no body is tracked" not in str(error):
                    raise
                skipped.append((file.stem, "no body is tracked"))
        files = kept
    fields = {name: np.array([parse_ntu_name(f)[name] for f in files], dtype=np.int64)
              for name in _FIELDS}  # fmt: skip
    field, training_values = NTU_BENCHMARKS[benchmark]
    data = Bunch(
        sequences=sequences,
        target=fields["action"],
        subject=fields["subject"],
        camera=fields["camera"],
        setup=fields["setup"],
        replication=fields["replication"],
        ids=np.array([f.stem for f in files], dtype=str),
        files=files,
        train=np.isin(fields[field], sorted(training_values)),
        benchmark=benchmark,
        layout=get_layout("kinect_v2") if n_bodies == 1 else None,
        frame_rate=FRAME_RATE,
        skipped=skipped,
    )
    data.DESCR = (
        "NTU RGB+D skeletons (A. Shahroudy, J. Liu, T.-T. Ng, G. Wang, 'NTU RGB+D: A large "
        "scale dataset for 3D human activity analysis', CVPR 2016; NTU RGB+D 120, Liu et al., "
        "TPAMI 2019). Kinect v2, 25 joints, 30 frames per second.\n"
        f"Listed from {folder}: {len(files)} samples of {len(np.unique(data.target))} actions "
        f"and {len(np.unique(data.subject))} subjects; benchmark {benchmark!r}: "
        f"{int(data.train.sum())} training and {int((~data.train).sum())} test samples; "
        f"{n_bodies} body(ies) per frame.\n"
    )
    return data
