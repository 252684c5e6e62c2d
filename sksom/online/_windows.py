"""Training of the layers after the encoder on windows of key activations."""

import copy
import time

import numpy as np
from sklearn.base import clone
from sklearn.pipeline import Pipeline
from sklearn.utils.validation import column_or_1d

from ._frontend import CausalFrontEnd
from ._recognizer import check_int, checked_frames

__all__ = ["fit_on_windows", "key_windows"]


def key_windows(trajectories, window, *, min_keys=1, stride=1):
    """Windows of key activations ending at every ``stride``-th key of each trajectory.

    A window holds the ``window`` keys up to and including its last one
    (fewer at the start of a trajectory: a partial action). Windows end at
    keys ``min_keys - 1, min_keys - 1 + stride, ...`` and always at the last
    key; a trajectory shorter than ``min_keys`` gives its whole self.

    Parameters
    ----------
    trajectories : list of ndarray of shape (K_i, d)
        Key activations of each sequence.
    window, min_keys, stride : int
        Window length, first window end and step between window ends, in keys.

    Returns
    -------
    windows : list of ndarray
        Views into ``trajectories``.
    source : ndarray of int
        Index of the trajectory each window comes from.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.online import key_windows
    >>> keys = np.arange(5.0)[:, None]
    >>> windows, source = key_windows([keys], 3, min_keys=2, stride=2)
    >>> [w.ravel().tolist() for w in windows]
    [[0.0, 1.0], [1.0, 2.0, 3.0], [2.0, 3.0, 4.0]]
    """
    windows, source = [], []
    for i, keys in enumerate(trajectories):
        last = len(keys) - 1
        ends = np.unique(np.append(np.arange(min(min_keys - 1, last), last + 1, stride), last))
        windows += [keys[max(0, end - window + 1) : end + 1] for end in ends]
        source += [i] * len(ends)
    return windows, np.array(source, dtype=np.int64)


def fit_on_windows(pipeline, X, y, *, window=10, context=40, min_keys=5, stride=1, verbose=False):
    """Refit the steps after a pipeline's encoder on windows of key activations.

    Online, the second map sees the last ``window`` key activations, which
    often hold only part of an action. This function shows it such windows
    in training: every training sequence goes through the same causal front
    end as :class:`OnlineActionRecognizer` (lost frames held, preprocessing
    on ``context`` trailing frames, first map), its key activations are cut
    into windows by :func:`key_windows` (each labelled with its sequence's
    label), the fitted encoder encodes them, and fresh clones of the steps
    after the encoder (second map, labelling layer) are fitted on them.

    Parameters
    ----------
    pipeline : sklearn.pipeline.Pipeline
        A fitted action pipeline. It is not modified.
    X : list of array-like of shape (T_i, n_joints, 3)
        Training sequences (those the pipeline was fitted on, or others from
        training subjects only).
    y : array-like of shape (n_sequences,)
        Their labels.
    window, context : int, default=10, 40
        Key activations per window and frames of the trailing context, as in
        :class:`OnlineActionRecognizer`. The returned pipeline carries them
        (``window_``, ``context_``) and the recognizer reads them from it.
    min_keys : int, default=5
        Keys of the shortest window, so that the second layer is not asked
        to name an action from one or two postures.
    stride : int, default=1
        Keys between consecutive window ends.
    verbose : bool, default=False
        Print each stage as it starts and how long the last one took (the
        head's fit grows with the number of windows, printed before it).

    Returns
    -------
    windowed : sklearn.pipeline.Pipeline
        A copy of ``pipeline`` up to the encoder, followed by the refitted
        steps (same names and parameters), with the attributes ``window_``
        and ``context_``: the values its head was trained with.

    Examples
    --------
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.online import fit_on_windows
    >>> from sksom.pipelines import make_action_pipeline
    >>> data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 14],
    ...                              random_state=0)
    >>> pipe = make_action_pipeline(variant="ordered", first_n_rows=6, first_n_columns=6,
    ...                             second_n_rows=4, second_n_columns=4, random_state=0)
    >>> pipe = pipe.fit(data.sequences, data.target)
    >>> windowed = fit_on_windows(pipe, data.sequences, data.target, window=10)
    >>> [name for name, _ in windowed.steps] == [name for name, _ in pipe.steps]
    True
    >>> windowed.window_, windowed.context_
    (10, 40)
    """
    window, context = check_int("window", window, 1), check_int("context", context, 1)
    min_keys, stride = check_int("min_keys", min_keys, 1), check_int("stride", stride, 1)
    front = CausalFrontEnd(pipeline, context)
    sequences = [
        checked_frames(
            s, front.frame_shape, 0, f"of sequence {i}", min_frames=1, max_abs=front.max_coordinate
        )
        for i, s in enumerate(X)
    ]
    y = column_or_1d(y, warn=True)
    if len(y) != len(sequences):
        raise ValueError(f"X has {len(sequences)} sequences but y has {len(y)} labels.")
    say = _Progress(verbose)
    say(f"front end: {len(sequences)} sequences, {sum(map(len, sequences))} frames")
    trajectories = front.trajectories(sequences)
    windows, source = key_windows(
        [t for t in trajectories if len(t)], window, min_keys=min_keys, stride=stride
    )
    labels = y[[i for i, t in enumerate(trajectories) if len(t)]][source]
    k = front.encoder_index
    head = Pipeline([(name, clone(step)) for name, step in pipeline.steps[k + 1 :]])
    say(f"fitting {' -> '.join(name for name, _ in head.steps)} on {len(windows)} windows")
    head.fit(front.encoder.transform(windows), labels)
    say("done")
    windowed = Pipeline(copy.deepcopy(pipeline.steps[: k + 1]) + head.steps)
    # The head is only right for the windows it saw: the recognizer takes them from here.
    windowed.window_, windowed.context_ = window, context
    return windowed


class _Progress:
    """Prints a stage and the time the previous one took, when asked to."""

    def __init__(self, verbose):
        self.verbose = verbose
        self.started = time.perf_counter()

    def __call__(self, stage):
        if self.verbose:
            now = time.perf_counter()
            print(f"fit_on_windows: {stage} ({now - self.started:.1f} s so far)", flush=True)
