"""The causal front end of the stream recognizer and of the actor-object stream.

A fitted pipeline's steps before its encoder (all of them if it has none:
the preprocessing, the per-frame map ``first`` and any projection after it)
give every frame an output: what they give for the last frame of its
*trailing context window*, the frame and the ``context - 1`` frames before
it. Whatever the steps do with a sequence (per-sequence ego frames, central
differences, interpolation), a frame's output then depends on past frames
only.

Every step runs through the sequence transformers' online interface
(:meth:`~sksom.base.BaseSequenceTransformer.look_back`,
:meth:`~sksom.base.BaseSequenceTransformer.transform_last`, on its
:meth:`~sksom.base.BaseSequenceTransformer.prepared` form): frames are
validated once, where they enter the recognizer, and a window is not
recomputed whole. The leading steps that look back one frame run once per
frame (a stream keeps their output for its past frames); each later step
gives only the last frames of its window that the steps after it need (its
own look-back added to theirs), so with declared look-backs a frame costs the
same whatever the ``context``.

Lost-tracking frames (all zeros, or no joint left) are replaced by the last
good frame since the stream started; before the first good frame nothing is
observed. A single missing joint (NaN) holds its own last seen position, or,
when the cleaning step fills bones (``relative_to="parent"``), its last seen
offset from its parent, moving with it; one not seen yet in the stream is
left to the pipeline's cleaning step, which puts it on its parent joint.
Once the joint reappears, the steps that look back (velocities,
accelerations) would see the held joint jump to where it is now: given which
joints were held (``missing``), every window whose last frames hold a gap
that has closed by its last frame re-fills that gap from the frames around it
within the context window, as the cleaning step fills a gap offline (by its
method; bones, or positions), before those steps see it. A gap still open at
a window's last frame stays held: no output depends on a later frame.
"""

import numpy as np
from sklearn.utils.validation import check_is_fitted

from ..base import BaseSequenceEncoder, BaseSequenceTransformer, PerFrameMixin
from ..preprocessing import LostTrackingInterpolator
from ..utils import MAX_FEATURE_MAGNITUDE, SequenceBatch, offsets_from_lengths
from ..utils._lost_tracking import forward_fill_lost, held_joints
from ..utils._sequences import last_frames, window_rows

__all__ = ["CausalFrontEnd", "FrontEndState"]

# Frames per block of context windows: bounds the memory of vectorised runs.
_FRAMES_PER_BLOCK = 60_000


def _next_seen(missing):
    """Index of the first frame at or after each frame where each joint is seen (``n``: none)."""
    n = len(missing)
    seen_at = np.where(missing, n, np.arange(n)[:, None])
    return np.minimum.accumulate(seen_at[::-1], axis=0)[::-1]


def _coordinate_limit(steps):
    """Largest plausible absolute input value, as the pipeline's own validation has it.

    The first skeleton step's layout sets it (``max_coordinate``); the steps run
    here without their validation, so the stream checks it once, up front.
    """
    for step in steps:
        if getattr(step, "_frame_ndim", None) == 2 and hasattr(step, "_value_limit"):
            return step._value_limit()[0]
    return MAX_FEATURE_MAGNITUDE


class CausalFrontEnd:
    """A fitted pipeline's steps before any encoder, in their causal online form.

    Parameters
    ----------
    pipeline : sklearn.pipeline.Pipeline
        A fitted pipeline of sequence transformers: a stream front end of
        :func:`~sksom.online.make_stream_front_end`, an action pipeline up to
        its first map, or any action pipeline, whose steps before its encoder
        (if it has one) are taken.
    context : int
        Frames of the trailing window the preprocessing sees per frame.

    Attributes
    ----------
    frame_shape : tuple of int
        Shape of the raw frames the pipeline takes.
    max_coordinate : float
        Largest plausible absolute coordinate (its skeleton layout's).
    lookback : int
        Frames of a context window that a frame's output depends on.

    Examples
    --------
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.online import CausalFrontEnd, make_stream_front_end
    >>> X = make_skeleton_actions(n_subjects=1, n_repetitions=1, actions=[1, 14],
    ...                           random_state=0).sequences
    >>> front = CausalFrontEnd(make_stream_front_end("moving_pose").fit(X), context=40)
    >>> outputs, stream, observed = front.frame_outputs(X)
    >>> len(outputs) == int(observed.sum()), front.lookback
    (True, 5)
    """

    def __init__(self, pipeline, context):
        steps = list(getattr(pipeline, "steps", ()))
        if not steps:
            raise TypeError(
                f"pipeline must be a fitted sklearn Pipeline of named steps, got "
                f"{type(pipeline).__name__}."
            )
        check_is_fitted(steps[-1][1])
        encoders = [i for i, (_, s) in enumerate(steps) if isinstance(s, BaseSequenceEncoder)]
        k = encoders[0] if encoders else len(steps)
        self._split(_tabulated([_online_step(step) for _, step in steps[:k]]), context)
        entry = steps[0][1]
        self.frame_shape = tuple(getattr(entry, "frame_shape_in_", None) or (entry.n_features_in_,))
        self.max_coordinate = _coordinate_limit([step for _, step in steps])
        # Missing joints are held as the cleaning step fills them: bones or positions.
        bones = getattr(entry, "relative_to", None) == "parent"
        self._entry_layout = getattr(entry, "layout_in_", None)
        self.layout = self._entry_layout if bones else None
        self.context = context
        # Closed gaps of held joints are re-filled as the cleaning step fills them offline.
        self._refill = LostTrackingInterpolator(
            method=getattr(entry, "method", "linear"),
            relative_to="parent" if bones else None,
            layout=self.layout,
            pose_model=None,  # causal: a stream has no pose model's fit, and keeps its own fill
        )

    def _split(self, steps, context):
        """The leading steps that run once per frame, and the output frames each later one gives."""
        n_prefix = next((i for i, s in enumerate(steps) if s.look_back() != 1), len(steps))
        self._prefix, self._on_windows = steps[:n_prefix], steps[n_prefix:]
        # Walking back from the last step (one output frame): the frames a step must give
        # are those the steps after it need.
        self._frames_out, needed = [], 1
        for step in reversed(self._on_windows):
            self._frames_out.insert(0, needed)
            look_back = step.look_back()
            needed = None if look_back is None or needed is None else needed + look_back - 1
        # Frames of a window that its last output depends on.
        self.lookback = context if needed is None else min(context, needed)

    # -- frames to map outputs ---------------------------------------------

    def prepare(self, frames):
        """The leading steps that look back one frame, applied to repaired frames.

        Their output is what :meth:`map_outputs` takes (and what a stream keeps
        of its past frames): it does not depend on the context window.
        """
        # The layout travels with the frames, as offline: a joint not seen yet sits on its parent.
        batch = SequenceBatch(frames, np.array([0, len(frames)]), layout=self._entry_layout)
        for step in self._prefix:
            batch = step.transform_last(batch, len(frames))
        return batch.frames

    def map_outputs(self, prepared, window_starts, positions, missing=None):
        """Map output of the frames at ``positions``, each from its context window.

        Parameters
        ----------
        prepared : ndarray of shape (n, ...)
            Repaired frames after :meth:`prepare`.
        window_starts, positions : ndarray of int, shape (m,)
            The window of frame ``positions[j]`` is
            ``prepared[window_starts[j] : positions[j] + 1]``.
        missing : ndarray of bool, shape (n, n_joints), default=None
            Joints held in ``prepared`` (:func:`held_joints` of the frames
            before repair). A held joint seen again by a window's last frame
            is re-filled in that window from the frames around its gap.
            None: the held values stand.

        Returns
        -------
        outputs : ndarray of shape (m, n_outputs)
        """
        if not len(positions):
            return np.empty((0, 0))
        per_block = max(1, _FRAMES_PER_BLOCK // self.context)
        blocks = [slice(b, b + per_block) for b in range(0, len(positions), per_block)]
        # Re-filling works on skeleton frames: the leading steps must have kept the joints.
        if missing is not None and (prepared.ndim != 3 or prepared.shape[1] != missing.shape[1]):
            missing = None
        next_seen = None if missing is None or not missing.any() else _next_seen(missing)
        return np.concatenate([
            self._last_frames(prepared, window_starts[b], positions[b], missing, next_seen)
            for b in blocks
        ])  # fmt: skip

    def _last_frames(self, prepared, window_starts, positions, missing=None, next_seen=None):
        """Output of the last frame of every window, from its last ``lookback`` frames."""
        starts = np.maximum(window_starts, positions - self.lookback + 1)
        lengths = positions - starts + 1
        offsets = offsets_from_lengths(lengths)
        frames = prepared[window_rows(starts, lengths)]
        if next_seen is not None:
            self._refill_closed_gaps(frames, prepared, missing, next_seen, window_starts, starts,
                                     positions)  # fmt: skip
        batch = SequenceBatch(frames, offsets)
        for step, n_frames in zip(self._on_windows, self._frames_out):
            batch = step.transform_last(batch, n_frames)
        return last_frames(batch, 1).flat_frames

    def _refill_closed_gaps(self, frames, prepared, missing, next_seen, window_starts, starts,
                            positions):  # fmt: skip
        """In place: the windows' last frames (``frames``, from ``starts``) with every held joint
        whose gap closed by the window's last frame re-filled within its whole context window."""
        lengths = positions - starts + 1
        rows = window_rows(starts, lengths)
        end = np.repeat(positions, lengths)[:, None]
        closed = missing[rows] & (next_seen[rows] <= end)
        redo = np.flatnonzero(
            np.add.reduceat(closed.any(axis=1), offsets_from_lengths(lengths)[:-1])
        )
        if not redo.size:
            return
        full_lengths = positions[redo] - window_starts[redo] + 1
        full_rows = window_rows(window_starts[redo], full_lengths)
        full = prepared[full_rows].copy()
        gaps = missing[full_rows] & (
            next_seen[full_rows] <= np.repeat(positions[redo], full_lengths)[:, None]
        )
        full[gaps] = np.nan
        batch = SequenceBatch(full, offsets_from_lengths(full_lengths), layout=self.layout)
        filled = self._refill._transform(batch).frames
        # The last frames of each re-filled window go back where its frames were.
        tail = window_rows(offsets_from_lengths(full_lengths)[1:] - lengths[redo], lengths[redo])
        frames[window_rows(offsets_from_lengths(lengths)[redo], lengths[redo])] = filled[tail]

    def window_starts(self, first_observed, positions):
        """First frame of the context window ending at each position."""
        return np.maximum(first_observed, positions - self.context + 1)

    def stream(self):
        """A new stream's state: what :meth:`map_outputs` needs of the frames before a call.

        Returns
        -------
        state : FrontEndState
        """
        return FrontEndState(self)

    # -- whole sequences as streams -----------------------------------------

    def frame_outputs(self, sequences):
        """Map output of every observed frame of every sequence, each a stream from reset.

        Parameters
        ----------
        sequences : list of ndarray of shape (T_i, ...)
            Non-empty, finite raw sequences.

        Returns
        -------
        outputs : ndarray of shape (n_observed, n_outputs)
            Packed, sequence after sequence.
        stream : ndarray of int, shape (n_observed,)
            Sequence of every output row.
        observed : ndarray of bool, shape (sum T_i,)
            Frames that have an output (lost frames before a stream's first
            good frame have none).
        """
        lengths = np.array([len(s) for s in sequences])
        offsets = offsets_from_lengths(lengths)
        stream = np.repeat(np.arange(len(sequences)), lengths)
        frames = np.concatenate(sequences)
        repaired, observed = forward_fill_lost(frames, offsets[stream], layout=self.layout)
        # Unobserved frames only ever lead a stream: the observed ones of a stream
        # stay consecutive.
        stream = stream[observed]
        prepared = self.prepare(repaired[observed])
        positions = np.arange(len(prepared))
        first_observed = np.searchsorted(stream, stream)
        missing = held_joints(frames)
        outputs = self.map_outputs(
            prepared, self.window_starts(first_observed, positions), positions,
            None if missing is None else missing[observed],
        )  # fmt: skip
        return outputs, stream, observed


class FrontEndState:
    """One stream's memory of a :class:`CausalFrontEnd`, for consuming its frames call by call.

    It holds the last good frame (held over lost tracking) and the prepared
    frames, with their held joints, of the last ``context - 1`` observed frames:
    what the windows of the next frames reach back to. The stream recognizer and
    the actor-object stream keep one each (:meth:`CausalFrontEnd.stream`).
    """

    def __init__(self, front):
        self._front = front
        self._held = self._history = self._held_history = None

    def outputs(self, frames):
        """Map outputs of the observed frames among the next (checked, raw) frames.

        Nothing changes until :meth:`commit` is given the returned state, so
        that a caller that fails later leaves the stream as it was.

        Parameters
        ----------
        frames : ndarray of shape (n, ...)

        Returns
        -------
        outputs : ndarray of shape (n_observed, n_outputs) or None
            None when no frame is observed (no good frame yet in the stream).
        observed : ndarray of bool, shape (n,)
        state : tuple or None
            The state after the frames, for :meth:`commit`.
        """
        front = self._front
        repaired, observed = forward_fill_lost(
            frames, np.zeros(len(frames), dtype=np.int64), self._held, front.layout
        )
        n_observed = int(np.count_nonzero(observed))
        if not n_observed:
            return None, observed, None
        every = n_observed == len(frames)
        prepared = front.prepare(repaired if every else repaired[observed])
        missing = held_joints(frames)
        if missing is not None and not every:
            missing = missing[observed]
        if self._history is not None:
            prepared = np.concatenate([self._history, prepared])
            missing = None if missing is None else np.concatenate([self._held_history, missing])
        at = np.arange(len(prepared) - n_observed, len(prepared))
        outputs = front.map_outputs(prepared, front.window_starts(0, at), at, missing)
        # The windows of later frames reach back context - 1 frames, re-filled gaps included.
        history = prepared[max(0, len(prepared) - front.context + 1) :]
        held_history = None if missing is None else missing[len(missing) - len(history) :]
        return outputs, observed, (repaired[-1], history, held_history)

    def commit(self, state):
        """Take the state that :meth:`outputs` returned (None: no frame observed)."""
        if state is not None:
            self._held, self._history, self._held_history = state


def _online_step(step):
    """A pipeline step before the encoder in its prepared online form."""
    if not isinstance(step, BaseSequenceTransformer):
        raise TypeError(
            f"The online recognizer runs sksom sequence transformers only before the "
            f"encoder; got {type(step).__name__}."
        )
    return step.prepared()


def _tabulated(steps):
    """The steps, with a map of one output per unit and the per-frame steps after it as a table.

    Such a map (``output="prototype"``, ``"coordinates"`` or ``"index"``) gives one of
    ``n_units`` outputs, and per-frame steps after it (the ordered variant's projection)
    one of ``n_units`` results: computed once for every unit, they are looked up by the
    winner. Computed frame by frame instead, BLAS would round the same unit's result
    differently in blocks of other sizes: a frame's output would depend on how the
    stream was cut into calls.
    """
    for i, step in enumerate(steps):
        som = getattr(step, "som", None)
        if som is None or som.output not in ("prototype", "coordinates", "index"):
            continue
        after = steps[i + 1 :]
        per_frame = 0
        while per_frame < len(after) and after[per_frame].look_back() == 1:
            per_frame += 1
        outputs = som._winner_output(np.arange(som.n_units_))
        batch = SequenceBatch(outputs, np.arange(len(outputs) + 1), "table")
        for later in after[:per_frame]:
            batch = later.transform_last(batch)
        return [*steps[:i], _UnitTable(step, batch.frames), *after[per_frame:]]
    return steps


class _UnitTable(PerFrameMixin):
    """A prepared map and the per-frame steps after it, as their result for every unit."""

    def __init__(self, prepared_map, table):
        self.prepared_map = prepared_map
        self.table = table

    def transform_last(self, batch, n_frames=1):
        batch = last_frames(batch, n_frames)
        frames = np.ascontiguousarray(batch.flat_frames, dtype=self.prepared_map.weights_t.dtype)
        return batch.with_frames(self.table[self.prepared_map.winners(frames)])
