"""Loader of the MSR-Action3D skeleton dataset (Li, Zhang and Liu, CVPR Workshops 2010)."""

import os
import re
import warnings
from numbers import Integral

import numpy as np
from sklearn.utils import Bunch

from ..skeleton import get_layout
from ..utils import lost_frame_mask
from ..utils._sklearn_compat import StrOptions, validate_params
from ._home import dataset_folder
from ._readers import read_skeleton_file

__all__ = ["ACTION_SUBSETS", "MSR_ACTION_NAMES", "load_msr_action3d"]

MSR_ACTION_NAMES = {
    1: "high arm wave",
    2: "horizontal arm wave",
    3: "hammer",
    4: "hand catch",
    5: "forward punch",
    6: "high throw",
    7: "draw x",
    8: "draw tick",
    9: "draw circle",
    10: "hand clap",
    11: "two-hand wave",
    12: "side boxing",
    13: "bend",
    14: "forward kick",
    15: "side kick",
    16: "jogging",
    17: "tennis swing",
    18: "tennis serve",
    19: "golf swing",
    20: "pick up and throw",
}
"""Action number (as in the file names) to action name."""

ACTION_SUBSETS = {
    "AS1": (2, 3, 5, 6, 10, 13, 18, 20),
    "AS2": (1, 4, 7, 8, 9, 11, 12, 14),
    "AS3": (6, 14, 15, 16, 17, 18, 19, 20),
    "set1": (1, 2, 3, 4, 5, 6, 7, 8, 9, 17),
    "set2": (10, 11, 12, 13, 14, 15, 16, 18, 19, 20),
    "all": tuple(range(1, 21)),
}
"""Named action subsets: ``AS1``-``AS3`` of the cross-subject literature, the
thesis's ``set1`` (one-arm actions) and ``set2``, and ``all`` 20 actions."""


def subset_name(name):
    """The name of :data:`ACTION_SUBSETS` that ``name`` spells in any case.

    Parameters
    ----------
    name : str
        A subset's name in any case (``"as1"``, ``"SET1"``).

    Returns
    -------
    name : str
        The key of :data:`ACTION_SUBSETS`.

    Raises
    ------
    ValueError
        If ``name`` names no subset; the message lists the known ones.

    Examples
    --------
    >>> from sksom.datasets import subset_name
    >>> subset_name("as1"), subset_name("SET2")
    ('AS1', 'set2')
    """
    known = {key.casefold(): key for key in ACTION_SUBSETS}
    if not isinstance(name, str) or name.casefold() not in known:
        raise ValueError(
            f"Unknown action subset {name!r}; known subsets: {', '.join(ACTION_SUBSETS)} "
            "(in any case). Give a list of action numbers for single actions."
        )
    return known[name.casefold()]


N_SUBJECTS = 10
N_EXECUTIONS = 3
FRAME_RATE = 15.0
CVPR12_FILE = "files_used_in_cvpr12_paper.txt"
_FILE_PATTERN = re.compile(r"a(\d\d)_s(\d\d)_e(\d\d)_skeleton3D\.txt")
_LOST_TRACKING_POLICIES = ("drop", "keep", "error")


@validate_params(
    {
        "path": [str, os.PathLike, None],
        "actions": ["array-like", Integral, None],
        "subset": [str, None],
        "subjects": ["array-like", Integral, None],
        "lost_tracking": [StrOptions(set(_LOST_TRACKING_POLICIES))],
        "cvpr12": ["boolean"],
        "return_X_y": ["boolean"],
    },
    prefer_skip_nested_validation=True,
)
def load_msr_action3d(
    path=None,
    *,
    actions=None,
    subset=None,
    subjects=None,
    lost_tracking="drop",
    cvpr12=False,
    return_X_y=False,
):
    """Load the MSR-Action3D skeleton sequences.

    Reads the ``aAA_sSS_eEE_skeleton3D.txt`` files of the dataset (action AA,
    subject SS, execution EE; one joint ``x y z confidence`` per line, 20
    lines a frame) in the order of their ids.

    **Defects and their policy.** When the sensor loses the person, the file
    holds a frame whose 20 joints are all ``(0, 0, 0)``. Such *lost-tracking
    frames* are counted per sequence (``lost_frames``) and handled by
    ``lost_tracking``:

    - ``"drop"`` removes them (the default: the remaining frames keep their
      order, so the sequence is shorter but has no jumps to the origin);
    - ``"keep"`` leaves the zero frames in place, for a later cleaning stage
      that wants to know where tracking was lost;
    - ``"error"`` raises a ``ValueError`` naming the first file that has any.

    A file whose frames are *all* lost (``a13_s09_e02`` in the dataset) holds
    no skeleton at all: it is skipped under every policy and reported in
    ``skipped``. A malformed or truncated file raises a ``ValueError`` that
    names the file and the line; it is never skipped silently.

    Parameters
    ----------
    path : str or path-like, default=None
        Folder with the skeleton files. By default
        ``$SKSOM_DATA/msr_action3d``.
    actions : array-like of int, default=None
        Action numbers (1-20) to load; all by default. Exclusive with
        ``subset``.
    subset : {"AS1", "AS2", "AS3", "set1", "set2", "all"}, default=None
        A named action subset from :data:`ACTION_SUBSETS`, in any case.
    subjects : array-like of int, default=None
        Subject numbers (1-10) to load; all by default.
    lost_tracking : {"drop", "keep", "error"}, default="drop"
        What to do with all-zero (lost-tracking) frames, see above.
    cvpr12 : bool, default=False
        Keep only the sequence ids listed in
        ``files_used_in_cvpr12_paper.txt`` (the 557 sequences most later
        papers use); the file must be in ``path``.
    return_X_y : bool, default=False
        Return ``(sequences, target)`` instead of the Bunch.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        With the fields:

        - ``sequences``: list of float64 arrays ``(T_i, 20, 3)``, metres in the
          sensor frame (y up, z the depth from the sensor);
        - ``target``: int array, the action number (1-20) of each sequence;
        - ``subject``, ``execution``: int arrays (1-10, 1-3);
        - ``ids``: array of str such as ``"a01_s01_e01"``;
        - ``action_names``: dict, action number to name (all 20 actions);
        - ``layout``: the ``"msr_action3d"`` :class:`~sksom.skeleton.SkeletonLayout`;
        - ``frame_rate``: 15.0 frames per second;
        - ``lost_frames``: int array, the number of lost-tracking frames found
          in each returned sequence (before ``"drop"`` removed them);
        - ``skipped``: list of ``(id, reason)`` of the files not returned;
        - ``DESCR``: a description of the dataset and of this load.
    (sequences, target) : tuple
        Only when ``return_X_y=True``.

    Examples
    --------
    >>> from sksom.datasets import load_msr_action3d
    >>> data = load_msr_action3d(subset="AS1")  # doctest: +SKIP
    >>> len(data.sequences), data.sequences[0].shape  # doctest: +SKIP
    (225, (34, 20, 3))
    >>> data.skipped  # doctest: +SKIP
    [('a13_s09_e02', 'all 38 frames are all-zero (tracking lost)')]
    """
    wanted_actions = _selected_actions(actions, subset)
    folder = dataset_folder(path, "msr_action3d", "MSR-Action3D")
    wanted_subjects = _checked_numbers(subjects, "subjects", N_SUBJECTS)
    files = _list_files(folder)
    if cvpr12:
        kept_ids = _read_cvpr12_ids(folder)
        files = [f for f in files if f[0] in kept_ids]
    files = [
        f
        for f in files
        if (wanted_actions is None or f[1] in wanted_actions)
        and (wanted_subjects is None or f[2] in wanted_subjects)
    ]
    if not files:
        raise ValueError(
            f"No MSR-Action3D sequence in {folder} matches actions={_shown(wanted_actions)}, "
            f"subjects={_shown(wanted_subjects)}, cvpr12={cvpr12}."
        )
    return _read_all(folder, files, lost_tracking, return_X_y)


def _shown(numbers):
    return "all" if numbers is None else sorted(numbers)


def _selected_actions(actions, subset):
    if actions is not None and subset is not None:
        raise ValueError("Give either actions or subset, not both.")
    if subset is not None:
        return frozenset(ACTION_SUBSETS[subset_name(subset)])
    return _checked_numbers(actions, "actions", len(MSR_ACTION_NAMES))


def _checked_numbers(numbers, name, largest):
    if numbers is None:
        return None
    if isinstance(numbers, (set, frozenset)):
        numbers = sorted(numbers)
    numbers = np.asarray(numbers).ravel()
    if numbers.size and not np.issubdtype(numbers.dtype, np.integer):
        raise ValueError(f"{name} must be integers from 1 to {largest}; got {numbers.tolist()}.")
    outside = numbers[(numbers < 1) | (numbers > largest)]
    if numbers.size == 0 or outside.size:
        raise ValueError(
            f"{name} must be a non-empty selection of integers from 1 to {largest}; "
            f"got {numbers.tolist()}."
        )
    return frozenset(numbers.tolist())


def _in_dataset_ranges(action, subject, execution):
    return (
        1 <= action <= len(MSR_ACTION_NAMES)
        and 1 <= subject <= N_SUBJECTS
        and 1 <= execution <= N_EXECUTIONS
    )


def _list_files(folder):
    """Sorted ``(id, action, subject, execution, file)`` of the skeleton files.

    Files named like the dataset's but with numbers outside its ranges (``a21``,
    ``s00``, ...) are not MSR-Action3D sequences: they are left out, with a warning.
    """
    files, outside = [], []
    for file in sorted(folder.iterdir()):
        match = _FILE_PATTERN.fullmatch(file.name)
        if match:
            action, subject, execution = map(int, match.groups())
            if not _in_dataset_ranges(action, subject, execution):
                outside.append(file.name)
                continue
            files.append((file.name[: -len("_skeleton3D.txt")], action, subject, execution, file))
    if outside:
        warnings.warn(
            f"{folder}: ignored {len(outside)} file(s) whose numbers are outside "
            f"MSR-Action3D's ranges (actions 1-{len(MSR_ACTION_NAMES)}, subjects 1-{N_SUBJECTS}, "
            f"executions 1-{N_EXECUTIONS}): {', '.join(outside[:5])}"
            f"{', ...' if len(outside) > 5 else ''}.",
            UserWarning,
            stacklevel=3,
        )
    if not files:
        hint = (
            f"; did you mean {folder / 'msr_action3d'}?"
            if (folder / "msr_action3d").is_dir()
            else "."
        )
        raise FileNotFoundError(
            f"No MSR-Action3D skeleton files (aAA_sSS_eEE_skeleton3D.txt) in {folder}{hint}"
        )
    return files


def _read_cvpr12_ids(folder):
    listing = folder / CVPR12_FILE
    if not listing.is_file():
        raise FileNotFoundError(f"cvpr12=True needs {CVPR12_FILE} in {folder}.")
    return frozenset(listing.read_text().split())


def _apply_lost_tracking(file, skeletons, policy):
    """The sequence after the policy and the number of lost frames, or a skip reason."""
    lost = lost_frame_mask(skeletons)
    n_lost = int(lost.sum())
    if n_lost == len(skeletons):
        return None, n_lost, f"all {n_lost} frames are all-zero (tracking lost)"
    if n_lost and policy == "error":
        raise ValueError(
            f"{file}: {n_lost} of {len(skeletons)} frames are all-zero (lost tracking), "
            f"first at frame {int(np.argmax(lost))}; use lost_tracking='drop' or 'keep'."
        )
    if n_lost and policy == "drop":
        skeletons = skeletons[~lost]
    return skeletons, n_lost, None


def _read_all(folder, files, policy, return_X_y):
    sequences, kept, lost_frames, skipped = [], [], [], []
    for seq_id, action, subject, execution, file in files:
        skeletons = read_skeleton_file(file, n_joints=20, n_columns=4)
        skeletons, n_lost, reason = _apply_lost_tracking(file, skeletons, policy)
        if reason is not None:
            skipped.append((seq_id, reason))
            continue
        sequences.append(skeletons)
        kept.append((seq_id, action, subject, execution))
        lost_frames.append(n_lost)
    if not kept:
        raise ValueError(
            f"Every selected file of {folder} was skipped: "
            + "; ".join(f"{i}: {r}" for i, r in skipped)
        )
    ids, target, subject, execution = zip(*kept)
    if return_X_y:
        return sequences, np.array(target, dtype=np.int64)
    data = Bunch(
        sequences=sequences,
        target=np.array(target, dtype=np.int64),
        subject=np.array(subject, dtype=np.int64),
        execution=np.array(execution, dtype=np.int64),
        ids=np.array(ids, dtype=str),
        action_names=dict(MSR_ACTION_NAMES),
        layout=get_layout("msr_action3d"),
        frame_rate=FRAME_RATE,
        lost_frames=np.array(lost_frames, dtype=np.int64),
        skipped=skipped,
    )
    data.DESCR = _describe(folder, data, policy)
    return data


def frame_counts(arrays):
    """``"N frames (min / median / max ...)"`` of a list of sequences or recordings."""
    lengths = [len(a) for a in arrays]
    return (
        f"{sum(lengths)} frames ({min(lengths)} / {np.median(lengths):g} / {max(lengths)} "
        "min / median / max)"
    )


def skipped_text(skipped):
    """The ``(id, reason)`` of skipped files in one line, or ``"none"``."""
    return "; ".join(f"{i}: {r}" for i, r in skipped) or "none"


def _describe(folder, data, policy):
    frames = frame_counts(data.sequences)
    skipped = skipped_text(data.skipped)
    return (
        "MSR-Action3D skeletons (W. Li, Z. Zhang, Z. Liu, 'Action recognition based on a "
        "bag of 3D points', CVPR Workshops 2010).\n"
        "20 actions by 10 subjects, 2-3 executions each, recorded at 15 frames per second "
        "by a depth sensor; 20 joints per frame, metres in the sensor frame.\n\n"
        f"Read from {folder}: {len(data.sequences)} sequences of "
        f"{len(np.unique(data.target))} actions and {len(np.unique(data.subject))} "
        f"subjects, {frames}.\n"
        f"Lost-tracking (all-zero) frames: {int(data.lost_frames.sum())} in "
        f"{int(np.count_nonzero(data.lost_frames))} sequences, policy {policy!r}.\n"
        f"Skipped files: {skipped}.\n"
    )
