"""A printable summary of a skeleton-action dataset Bunch."""

import numpy as np

__all__ = ["summarize_dataset"]


def summarize_dataset(bunch, *, title=None):
    """Describe a dataset Bunch in a few lines of text.

    Parameters
    ----------
    bunch : Bunch
        As returned by :func:`~sksom.datasets.load_msr_action3d` or
        :func:`~sksom.datasets.make_skeleton_actions`.
    title : str, default=None
        First line of the summary.

    Returns
    -------
    summary : str

    Examples
    --------
    >>> import numpy as np
    >>> from sklearn.utils import Bunch
    >>> from sksom.datasets import summarize_dataset
    >>> bunch = Bunch(sequences=[np.zeros((3, 20, 3)), np.zeros((5, 20, 3))],
    ...               target=np.array([1, 2]), subject=np.array([1, 2]),
    ...               action_names={1: "high arm wave", 2: "horizontal arm wave"})
    >>> print(summarize_dataset(bunch, title="tiny"))  # doctest: +NORMALIZE_WHITESPACE
    tiny
    2 sequences, 8 frames (3 / 4 / 5 frames min / median / max), 20 joints
    2 subjects: 1, 2
    2 actions:
       1 high arm wave              1
       2 horizontal arm wave        1
    """
    lengths = np.array([len(s) for s in bunch.sequences])
    target = np.asarray(bunch.target)
    subjects = np.unique(bunch.subject)
    names = bunch.get("action_names", {})
    lines = [title] if title else []
    lines.append(
        f"{len(lengths)} sequences, {lengths.sum()} frames "
        f"({lengths.min()} / {np.median(lengths):g} / {lengths.max()} frames min / median / max), "
        f"{bunch.sequences[0].shape[1]} joints"
    )
    lines.append(f"{len(subjects)} subjects: {', '.join(map(str, subjects))}")
    actions, counts = np.unique(target, return_counts=True)
    lines.append(f"{len(actions)} actions:")
    lines.extend(
        f"  {action:2d} {names.get(int(action), ''):<25s} {count:3d}"
        for action, count in zip(actions, counts, strict=True)
    )
    lost = np.asarray(bunch.get("lost_frames", []))
    if lost.size and lost.sum():
        lines.append(
            f"lost-tracking frames: {int(lost.sum())} in {int(np.count_nonzero(lost))} sequences"
        )
    for seq_id, reason in bunch.get("skipped", []):
        lines.append(f"skipped {seq_id}: {reason}")
    return "\n".join(lines)
