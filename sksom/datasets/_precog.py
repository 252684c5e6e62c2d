"""Loader of PRECOG 2016: continuous Kinect recordings of 5 actions in a row, labelled per frame."""

import os
import re
from numbers import Integral

import numpy as np
from sklearn.utils import Bunch

from ..skeleton import get_layout
from ..utils import lost_frame_mask
from ..utils._sklearn_compat import validate_params
from ._home import dataset_folder
from ._msr import frame_counts, skipped_text

__all__ = [
    "PRECOG_ACTION_NAMES",
    "PRECOG_TRAIN_PERSONS",
    "cut_out_actions",
    "load_precog",
]

PRECOG_ACTION_NAMES = {
    1: "right punch",
    2: "left punch",
    3: "front right kick",
    4: "front left kick",
    5: "side right kick",
    6: "side left kick",
    7: "back fist",
    8: "elbow strike",
}
"""Action label (as in the files) to action name; label 0 of the files is "no action"."""

PRECOG_TRAIN_PERSONS = (1, 2, 3, 4, 5, 6)
"""The training persons of the fixed cross-person split (persons 7-12 are the test set)."""

N_PERSONS = 12
N_SCRIPTS = 6
N_JOINTS = 20
_FILE_LABEL_NO_ACTION = 0
_FILE_PATTERN = re.compile(r"Seq(\d+)_(\d+)\.csv")


@validate_params(
    {
        "path": [str, os.PathLike, None],
        "persons": ["array-like", Integral, None],
        "background": [Integral],
    },
    prefer_skip_nested_validation=True,
)
def load_precog(path=None, *, persons=None, background=-1):
    """Load the continuous recordings of PRECOG 2016, labelled frame by frame.

    Reads the ``Seq<S>_<P>.csv`` files (scripted sequence S of 1-6 performed by
    person P of 1-12): a Kinect v1 recording of five actions in a row with
    the moments before, between and after them. Line 1 holds the 20 joint
    names; every later line is a frame of 20 ``x y z`` fields separated by
    ``;`` and the frame's label (0 no action, 1-8 the actions of
    :data:`PRECOG_ACTION_NAMES`).

    **Defects and their policy.** A recording whose frames are *all* all-zero
    (lost tracking: ``Seq2_10`` and ``Seq4_10`` hold no skeleton although
    their labels are set) is left out and reported in ``skipped``. Frames
    lost inside a recording are counted in ``lost_frames`` and kept, so that
    the labels stay aligned with the frames (the online recognizers hold the
    last good pose over them). A malformed line raises a ``ValueError``
    naming the file and the line.

    **Honest evaluation.** Every script S has one fixed order of actions, and
    every person performs all six: split by person, never by recording, and
    keep the order out of the model. The fixed split trains on
    :data:`PRECOG_TRAIN_PERSONS` (1-6) and tests on persons 7-12
    (``CrossSubjectSplit(PRECOG_TRAIN_PERSONS)`` with ``groups=data.person``);
    settings are chosen by leave-one-person-out inside the training persons
    (:class:`~sklearn.model_selection.LeaveOneGroupOut` with the same groups).

    Parameters
    ----------
    path : str or path-like, default=None
        Folder with the ``Seq<S>_<P>.csv`` files. By default
        ``$SKSOM_DATA/precog``.
    persons : array-like of int, default=None
        Persons (1-12) to load; all by default.
    background : int, default=-1
        The label given to "no action" frames (label 0 in the files), the
        background label of :mod:`sksom.online`; it must not be an action
        label 1-8.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        With the fields:

        - ``frames``: list of float64 arrays ``(T_i, 20, 3)``, one a recording,
          metres in the camera frame (Kinect v1 joint order,
          ``layout``);
        - ``labels``: list of int arrays ``(T_i,)``, every frame's action
          (1-8) or ``background``;
        - ``segments``: list of lists ``[(start, end, label), ...]``, the
          actions of each recording (both frames included, counted from 0);
        - ``person``, ``script``: int arrays (1-12, 1-6) of each recording;
        - ``ids``: array of str such as ``"Seq1_1"``;
        - ``action_names``: dict, action label to name;
        - ``background``: the "no action" label;
        - ``layout``: the ``"kinect_v1"`` :class:`~sksom.skeleton.SkeletonLayout`;
        - ``frame_rate``: None: the data set does not state it (its viewer
          replays at 25 frames a second; the Kinect v1 records at up to 30);
        - ``lost_frames``: int array, all-zero frames in each recording;
        - ``skipped``: list of ``(id, reason)`` of the files not returned;
        - ``DESCR``: a description of the data set and of this load.

    See Also
    --------
    cut_out_actions : the labelled actions as a segmented data set.

    Examples
    --------
    >>> from sksom.datasets import load_precog
    >>> data = load_precog()  # doctest: +SKIP
    >>> len(data.frames), data.frames[0].shape, data.segments[0][0]  # doctest: +SKIP
    (70, (232, 20, 3), (37, 73, 1))
    >>> data.skipped  # doctest: +SKIP
    [('Seq2_10', 'all 206 frames are all-zero (tracking lost)'), ...]
    """
    if background in PRECOG_ACTION_NAMES:
        raise ValueError(
            f"background={background} is an action label of PRECOG (1-8); use a label outside "
            "them such as -1 or 0."
        )
    folder = dataset_folder(path, "precog", "PRECOG 2016")
    wanted = _checked_persons(persons)
    files = [f for f in _list_files(folder) if wanted is None or f[2] in wanted]
    if not files:
        raise ValueError(f"No PRECOG recording in {folder} of persons {sorted(wanted)}.")
    return _read_all(folder, files, background)


def _checked_persons(persons):
    if persons is None:
        return None
    numbers = np.asarray(sorted(persons) if isinstance(persons, set) else persons).ravel()
    if (
        numbers.size == 0
        or not np.issubdtype(numbers.dtype, np.integer)
        or ((numbers < 1) | (numbers > N_PERSONS)).any()
    ):
        raise ValueError(
            f"persons must be a non-empty selection of integers from 1 to {N_PERSONS}; "
            f"got {numbers.tolist()}."
        )
    return frozenset(numbers.tolist())


def _list_files(folder):
    """Sorted ``(id, script, person, file)`` of the recordings in the folder."""
    files = []
    for file in folder.iterdir():
        match = _FILE_PATTERN.fullmatch(file.name)
        if match:
            script, person = map(int, match.groups())
            if 1 <= script <= N_SCRIPTS and 1 <= person <= N_PERSONS:
                files.append((file.stem, script, person, file))
    if not files:
        hint = f"; did you mean {folder / 'precog'}?" if (folder / "precog").is_dir() else "."
        raise FileNotFoundError(f"No PRECOG recordings (Seq<S>_<P>.csv) in {folder}{hint}")
    return sorted(files, key=lambda f: (f[2], f[1]))


def _read_file(file):
    """The frames ``(T, 20, 3)`` and file labels ``(T,)`` of one PRECOG csv file."""
    lines = file.read_text(encoding="utf-8").splitlines()
    rows = [(number, line) for number, line in enumerate(lines[1:], start=2) if line.strip()]
    if not rows:
        raise ValueError(f"{file}: no frame after the header line.")
    fields = N_JOINTS * 3 + 1
    values = []
    for number, line in rows:
        parts = line.replace(";", " ").split()
        try:
            if len(parts) != fields:
                raise ValueError
            values.append([float(part) for part in parts])
        except ValueError:
            raise ValueError(
                f"{file}, line {number}: expected {N_JOINTS} joints 'x y z' separated by ';' "
                f"and a label ({fields} numbers), got {line[:60]!r}..."
            ) from None
    table = np.array(values)
    labels = table[:, -1]
    if not np.isin(labels, range(9)).all():
        bad = int(np.flatnonzero(~np.isin(labels, range(9)))[0])
        raise ValueError(
            f"{file}, line {rows[bad][0]}: the label must be an integer 0-8, got {labels[bad]:g}."
        )
    return table[:, :-1].reshape(-1, N_JOINTS, 3), labels.astype(np.int64)


def _runs(labels, background):
    """``(start, end, label)`` of the runs of equal labels that are not ``background``."""
    change = np.flatnonzero(np.diff(labels)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change - 1, [len(labels) - 1]])
    return [
        (int(s), int(e), int(labels[s])) for s, e in zip(starts, ends) if labels[s] != background
    ]


def _read_all(folder, files, background):
    recordings, skipped = [], []
    for seq_id, script, person, file in files:
        frames, file_labels = _read_file(file)
        lost = lost_frame_mask(frames)
        if lost.all():
            skipped.append((seq_id, f"all {len(frames)} frames are all-zero (tracking lost)"))
            continue
        labels = np.where(file_labels == _FILE_LABEL_NO_ACTION, background, file_labels)
        recordings.append((seq_id, script, person, frames, labels, int(lost.sum())))
    ids, script, person, frames, labels, lost_frames = zip(*recordings)
    data = Bunch(
        frames=list(frames),
        labels=list(labels),
        segments=[_runs(y, background) for y in labels],
        person=np.array(person, dtype=np.int64),
        script=np.array(script, dtype=np.int64),
        ids=np.array(ids, dtype=str),
        action_names=dict(PRECOG_ACTION_NAMES),
        background=background,
        layout=get_layout("kinect_v1"),
        frame_rate=None,
        lost_frames=np.array(lost_frames, dtype=np.int64),
        skipped=skipped,
    )
    data.DESCR = _describe(folder, data)
    return data


def _describe(folder, data):
    labels = np.concatenate(data.labels)
    n_segments = sum(len(s) for s in data.segments)
    return (
        "PRECOG 2016 (D. Jardim, public repository DavidJardim/precog_dataset_16, MIT licence).\n"
        "Continuous Kinect v1 recordings: 6 scripted orders of 5 actions each, performed by "
        "12 persons, labelled frame by frame (8 actions and 'no action'); 20 joints, metres in "
        "the camera frame; the frame rate is not stated.\n"
        "Split by person (train 1-6, test 7-12, or leave one person out), never by recording: "
        "each script has one fixed order of actions.\n\n"
        f"Read from {folder}: {len(data.frames)} recordings of {len(np.unique(data.person))} "
        f"persons, {frame_counts(data.frames)}, {n_segments} action segments, "
        f"{np.mean(labels == data.background):.0%} of the frames 'no action' "
        f"(label {data.background}).\n"
        f"Lost-tracking (all-zero) frames kept in recordings: {int(data.lost_frames.sum())}.\n"
        f"Skipped files: {skipped_text(data.skipped)}.\n"
    )


def cut_out_actions(recordings):
    """The labelled actions of annotated recordings as a segmented data set.

    Every segment ``(start, end, label)`` of every recording becomes one
    sequence, for offline classification (for example the training set of
    an action pipeline, or the cut-out actions a stream recognizer is
    trained on).

    Parameters
    ----------
    recordings : Bunch
        With ``frames`` and ``segments`` (one list a recording), as
        :func:`load_precog` returns; ``person`` (or ``subject``),
        ``ids``, ``action_names`` and ``layout`` are carried over when present.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        ``sequences`` (list of ``(T_i, n_joints, 3)`` copies), ``target``,
        ``subject`` (the person of each action), ``recording`` (the index of
        its recording), ``start`` (its first frame there), ``ids`` (e.g.
        ``"Seq1_1:37-73"``), and ``action_names``, ``layout`` and ``skipped``
        (the recordings' skipped files).

    Examples
    --------
    >>> import numpy as np
    >>> from sklearn.utils import Bunch
    >>> from sksom.datasets import cut_out_actions
    >>> recordings = Bunch(frames=[np.zeros((10, 2, 3))], segments=[[(2, 4, 7), (6, 9, 8)]],
    ...                    person=np.array([3]))
    >>> actions = cut_out_actions(recordings)
    >>> [len(s) for s in actions.sequences], actions.target.tolist(), actions.subject.tolist()
    ([3, 4], [7, 8], [3, 3])
    """
    frames, segments = recordings["frames"], recordings["segments"]
    if len(frames) != len(segments):
        raise ValueError(
            f"recordings has {len(frames)} frame arrays but {len(segments)} segment lists; "
            "give one segment list a recording."
        )
    persons = recordings.get("person", recordings.get("subject"))
    persons = np.zeros(len(frames), dtype=np.int64) if persons is None else np.asarray(persons)
    ids = recordings.get("ids", [str(i) for i in range(len(frames))])
    rows = [
        (
            np.array(frames[r][start : end + 1]),
            label,
            persons[r],
            r,
            start,
            f"{ids[r]}:{start}-{end}",
        )
        for r in range(len(frames))
        for start, end, label, *_ in segments[r]
    ]
    if not rows:
        raise ValueError("recordings holds no labelled segment to cut out.")
    sequences, target, subject, recording, start, names = zip(*rows)
    return Bunch(
        sequences=list(sequences),
        target=np.array(target, dtype=np.int64),
        subject=np.array(subject, dtype=np.int64),
        recording=np.array(recording, dtype=np.int64),
        start=np.array(start, dtype=np.int64),
        ids=np.array(names, dtype=str),
        action_names=dict(recordings.get("action_names", {})),
        layout=recordings.get("layout"),
        skipped=list(recordings.get("skipped", [])),
    )
