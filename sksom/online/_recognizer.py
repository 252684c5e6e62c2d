"""Online recognition of actions in an unsegmented stream of skeleton frames."""

from numbers import Integral, Real

import numpy as np

from ..utils import MAX_FEATURE_MAGNITUDE
from ..utils._deprecation import DEPRECATED, renamed_parameter
from ._frontend import CausalFrontEnd, forward_fill_lost, key_mask, single_threaded
from ._segmenter import LabelSegmenter

__all__ = ["OnlineActionRecognizer", "check_int", "checked_frame", "checked_frames"]

# Calls with at most this many frames run numba kernels single-threaded.
_FEW_FRAMES = 32


def checked_frames(frames, frame_shape, first_index, where, min_frames=0, *,
                   max_abs=MAX_FEATURE_MAGNITUDE, allow_missing=False):  # fmt: skip
    """``frames`` as a float array ``(n, *frame_shape)``, or a ValueError naming the bad frame.

    ``where`` completes the message (``"of the stream"``); frames are counted
    from ``first_index``. ``max_abs`` is the largest plausible coordinate (the
    front end's ``max_coordinate``: its skeleton layout's). ``allow_missing``:
    NaN marks a missing joint (a recognizer that holds it), only inf is bad.
    """
    frames = _as_numbers(frames, first_index, where)
    if frames.ndim != len(frame_shape) + 1 or frames.shape[1:] != frame_shape:
        raise ValueError(
            f"Frames {where} must have shape (n_frames, {', '.join(map(str, frame_shape))}); "
            f"got {frames.shape} at frame {first_index}."
        )
    if len(frames) < min_frames:
        raise ValueError(f"No frame {where}; at least {min_frames} needed.")
    values = frames.reshape(len(frames), -1)
    bad = np.isinf(values).any(axis=1) if allow_missing else ~np.isfinite(values).all(axis=1)
    if bad.any():
        raise ValueError(
            f"Frame {first_index + int(np.argmax(bad))} {where} contains "
            + ("inf; mark a missing joint with NaN" if allow_missing else "NaN or inf; mark")
            + " lost tracking with an all-zero frame instead."
        )
    huge = np.abs(frames.reshape(len(frames), -1)).max(axis=1, initial=0.0) > max_abs
    if huge.any():
        raise ValueError(
            f"Frame {first_index + int(np.argmax(huge))} {where} has a coordinate beyond "
            f"{max_abs:g} in absolute value: not a plausible position for the recognizer's "
            "skeleton layout (its max_coordinate); check the units and the parsing of the data."
        )
    return frames


def _as_numbers(frames, first_index, where):
    if isinstance(frames, (str, bytes)):
        raise TypeError(
            f"Frames {where} must be arrays of numbers, got the string {frames!r} at frame "
            f"{first_index}."
        )
    if np.iscomplexobj(frames):
        raise ValueError(
            f"Complex data not supported: frames {where} must be real coordinates (frame "
            f"{first_index} on)."
        )
    try:
        return np.asarray(frames, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise TypeError(
            f"Frames {where} must be arrays of numbers; frame {first_index} on could not be "
            f"read as numbers ({error})."
        ) from None


def checked_frame(frame, frame_shape, index):
    """One frame of a stream as a float array of ``frame_shape``, or an error naming it."""
    frame = _as_numbers(frame, index, "of the stream")
    if frame.shape != frame_shape:
        raise ValueError(
            f"Frame {index} of the stream has shape {frame.shape}, but the pipeline expects "
            f"frames of shape {frame_shape}."
        )
    return frame


# window and context of a pipeline whose head was not trained on windows (fit_on_windows).
_UNTRAINED_DEFAULTS = {"window": 10, "context": 40}


def _trained_value(pipeline, name, given):
    """``window`` or ``context``: the head's (fit_on_windows), ``given`` only if they agree."""
    trained = getattr(pipeline, f"{name}_", None)
    if given is None:
        return _UNTRAINED_DEFAULTS[name] if trained is None else trained
    if trained is not None and given != trained:
        raise ValueError(
            f"{name}={given!r}, but the pipeline's head was trained by fit_on_windows with "
            f"{name}={trained}: it would classify windows unlike those it learnt. Leave "
            f"{name}=None to use the head's, or train the head again with "
            f"fit_on_windows(..., {name}={given!r})."
        )
    return given


def check_int(name, value, low):
    if not isinstance(value, Integral) or isinstance(value, bool) or value < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}.")
    return int(value)


class OnlineActionRecognizer:
    """Recognise and segment actions frame by frame with a fitted action pipeline.

    Every frame goes through the pipeline's steps causally (see
    ``docs/online.md``):

    1. **Lost tracking.** An all-zero frame is replaced by the last good
       frame since the last :meth:`reset`; before the first good frame
       nothing is observed (no label).
    2. **Preprocessing** (every step before the per-frame map ``first``) runs
       on the trailing ``context`` frames and keeps the last output frame:
       a per-sequence ego frame becomes the ego frame of the last
       ``context`` frames, central differences at a sequence's end become
       backward differences, so the features never look ahead.
    3. The **first map** turns the frame into its output (e.g. the winner's
       grid coordinates); a frame whose output differs from the previous
       frame's is a new **key activation**.
    4. At each new key activation the last ``window`` keys are encoded by
       the pipeline's encoder (same resampling to its fitted length) and
       classified by the steps after it (second map, labelling layer); the
       prediction holds until the next key. Its ``predict_proba`` maximum is
       the confidence.
    5. **Change rule.** A segment of a label opens once that label has been
       predicted for ``min_segment_length`` consecutive frames; it is dated
       back to the first of them and the previous segment closes on the
       frame before. Frames with confidence below ``min_confidence`` count as
       "no label": ``min_segment_length`` of them close the open segment.

    :func:`segment` runs the same code over a whole recorded stream at once
    and gives the same labels and segments.

    This is not a scikit-learn estimator: it wraps a fitted pipeline (train
    the pipeline, and the second layer on windows with
    :func:`fit_on_windows`, first) and holds the state of one stream.

    Parameters
    ----------
    pipeline : sklearn.pipeline.Pipeline
        A fitted action pipeline, e.g. from
        :func:`~sksom.pipelines.make_action_pipeline`; its last step needs
        ``predict_proba``. It is never modified; build a new recognizer
        after refitting it (it keeps quantities derived from the fitted steps,
        such as transposed map weights).
    window : int, default=None
        Key activations in the sliding window that is classified. None: the
        value the pipeline's head was trained with (``pipeline.window_``, set
        by :func:`fit_on_windows`), else 10. A value that differs from the
        head's is an error: the head would see windows it was not trained on.
    context : int, default=None
        Frames of the trailing window the preprocessing sees (at least 3 for
        accelerations). None: the head's (``pipeline.context_``), else 40; a
        value that differs from the head's is an error.
    min_segment_length : int, default=5
        Frames a new label must persist before it opens a segment (the
        shortest segment emitted).
    probability_window : int, default=1
        Key activations over which the class probabilities are averaged
        before the prediction (1: none).
    min_confidence : float, default=0.0
        Predictions less confident than this count as "no label".
    unknown_label : object, default=-1
        Label shown where no action is recognised.
    smoothing : int
        Deprecated: use ``probability_window``; removed in 0.2.

    Attributes
    ----------
    classes_ : ndarray
        Classes of the pipeline.
    segments_ : list of Segment
        Segments closed since the last reset, in order.
    n_frames_ : int
        Frames consumed since the last reset.

    Examples
    --------
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.online import OnlineActionRecognizer, make_action_stream
    >>> from sksom.pipelines import make_action_pipeline
    >>> data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions=[1, 14],
    ...                              random_state=0)
    >>> pipe = make_action_pipeline(variant="ordered", first_n_rows=6, first_n_columns=6,
    ...                             second_n_rows=4, second_n_columns=4, random_state=0)
    >>> pipe = pipe.fit(data.sequences, data.target)
    >>> recognizer = OnlineActionRecognizer(pipe, window=10)  # no head trained on windows
    >>> stream = make_action_stream(data.sequences, data.target, random_state=0)
    >>> labels = [recognizer.update(frame) for frame in stream.frames]
    >>> len(labels) == len(stream.frames) == recognizer.n_frames_
    True
    """

    def __init__(
        self,
        pipeline,
        *,
        window=None,
        context=None,
        min_segment_length=5,
        probability_window=1,
        min_confidence=0.0,
        unknown_label=-1,
        smoothing=DEPRECATED,
    ):
        self.pipeline = pipeline
        self.window = check_int("window", _trained_value(pipeline, "window", window), 1)
        self.context = check_int("context", _trained_value(pipeline, "context", context), 1)
        self.min_segment_length = check_int("min_segment_length", min_segment_length, 1)
        probability_window = renamed_parameter(
            type(self).__name__, "smoothing", smoothing, "probability_window", probability_window
        )
        self.probability_window = check_int("probability_window", probability_window, 1)
        if not isinstance(min_confidence, Real) or not 0.0 <= min_confidence <= 1.0:
            raise ValueError(f"min_confidence must be in [0, 1], got {min_confidence!r}.")
        self.min_confidence = float(min_confidence)
        self.unknown_label = unknown_label
        self._front = CausalFrontEnd(pipeline, self.context)
        self.classes_ = self._front.classes
        self._labels = np.array([*self.classes_.tolist(), unknown_label], dtype=object)
        self._segmenter = LabelSegmenter(self._labels, self.min_segment_length)
        self.reset()

    def get_params(self):
        """Parameters of this recognizer, to build another with the same settings."""
        return {
            "pipeline": self.pipeline,
            "window": self.window,
            "context": self.context,
            "min_segment_length": self.min_segment_length,
            "probability_window": self.probability_window,
            "min_confidence": self.min_confidence,
            "unknown_label": self.unknown_label,
        }

    def reset(self):
        """Start a new stream: forget every frame, key activation and segment.

        Returns
        -------
        self : OnlineActionRecognizer
        """
        self._history = None  # observed frames after front.prepare, at most context - 1
        self._held = None  # last good frame, held over lost tracking
        self._last_output = None
        self._keys = None  # last window - 1 key activations
        self._proba = np.empty((0, len(self.classes_)))  # last probability_window - 1 predictions
        self._unknown = len(self._labels) - 1
        self._code, self._confidence = self._unknown, 0.0
        self._segmenter.reset()
        return self

    # -- state ---------------------------------------------------------------

    @property
    def n_frames_(self):
        return self._segmenter.n_frames

    @property
    def segments_(self):
        return list(self._segmenter.closed)

    @property
    def label_(self):
        """Label of the open segment (``unknown_label`` if none)."""
        return self._labels[self._segmenter.code]

    @property
    def raw_label_(self):
        """Label predicted from the current window, before the change rule."""
        return self._labels[self._code]

    @property
    def confidence_(self):
        """Confidence of the current window's prediction (0 before any)."""
        return self._confidence

    def all_segments(self):
        """Closed segments plus the one still open, ending at the last frame.

        Returns
        -------
        segments : list of Segment
        """
        open_segment = self._segmenter.open_segment()
        return self.segments_ + ([open_segment] if open_segment is not None else [])

    def final_labels(self, shown):
        """Final label of every frame since the last reset, given the labels shown at them.

        The change rule revises nothing it has shown: a frame's final label is
        the one :meth:`update` showed at it.

        Parameters
        ----------
        shown : ndarray of object, shape (n_frames,)
            What :meth:`update` (or :meth:`update_many`) returned at every frame.

        Returns
        -------
        labels : ndarray of object, shape (n_frames,)
        """
        return np.asarray(shown, dtype=object)

    def fresh(self):
        """A recognizer with the same settings and a new stream's state."""
        return type(self)(**self.get_params())

    # -- consuming frames ----------------------------------------------------

    def update(self, frame):
        """Consume one frame; return the label shown at it.

        Parameters
        ----------
        frame : array-like of shape (n_joints, 3)
            Raw skeleton frame; all zeros for lost tracking.

        Returns
        -------
        label : object
            The open segment's label, or ``unknown_label``.

        Raises
        ------
        ValueError
            If the frame has the wrong shape or holds NaN / inf; the state is
            left as it was.
        """
        frame = checked_frame(frame, self._front.frame_shape, self.n_frames_)
        return self.update_many(frame[np.newaxis])[0]

    def update_many(self, frames):
        """Consume consecutive frames at once; return the label shown at each.

        The result, and the state after it, are those of :meth:`update`
        called on every frame in turn.

        Parameters
        ----------
        frames : array-like of shape (n_frames, n_joints, 3)

        Returns
        -------
        labels : ndarray of object, shape (n_frames,)

        Raises
        ------
        ValueError
            For no frame, or naming the first bad frame; the state is left as
            it was.
        """
        frames = self._checked(frames)
        n = len(frames)
        repaired, observed = forward_fill_lost(
            frames, np.zeros(n, dtype=np.int64), self._held, self._front.layout
        )
        codes = np.full(n, self._code)
        confidences = np.full(n, self._confidence)
        state = {}
        if observed.any():
            with single_threaded(n <= _FEW_FRAMES):
                state = self._predict(
                    repaired[observed], np.flatnonzero(observed), codes, confidences
                )
            state["_held"] = repaired[-1]
        shown = self._segmenter_codes(codes, confidences)
        for name, value in state.items():
            setattr(self, name, value)
        if n:
            self._code, self._confidence = int(codes[-1]), float(confidences[-1])
        return self._labels[shown]

    def _checked(self, frames):
        return checked_frames(
            frames,
            self._front.frame_shape,
            self.n_frames_,
            "of the stream",
            min_frames=1,
            max_abs=self._front.max_coordinate,
        )

    def _predict(self, observed_frames, positions, codes, confidences):
        """Predictions at the new key activations, spread over ``codes``.

        Writes into ``codes`` and ``confidences`` and returns the new state
        (assigned by the caller once everything has succeeded).
        """
        prepared = self._front.prepare(observed_frames)
        if self._history is not None:
            prepared = np.concatenate([self._history, prepared])
        at = np.arange(len(prepared) - len(observed_frames), len(prepared))
        outputs = self._front.map_outputs(prepared, self._front.window_starts(0, at), at)
        is_key = key_mask(outputs, np.zeros(len(outputs), dtype=np.int64), self._last_output)
        state = {
            "_history": prepared[max(0, len(prepared) - self.context + 1) :],
            "_last_output": outputs[-1],
        }
        if not is_key.any():
            return state
        keys = outputs[is_key]
        if self._keys is not None:
            keys = np.concatenate([self._keys, keys])
        ends = np.arange(len(keys) - is_key.sum(), len(keys)) + 1
        proba = self._front.predict_proba([keys[max(0, end - self.window) : end] for end in ends])
        proba, state["_proba"] = self._smoothed(proba)
        key_frames = positions[is_key]
        latest = np.searchsorted(key_frames, np.arange(len(codes)), side="right") - 1
        since_key = latest >= 0
        codes[since_key] = np.argmax(proba, axis=1)[latest[since_key]]
        confidences[since_key] = proba.max(axis=1)[latest[since_key]]
        state["_keys"] = keys[max(0, len(keys) - self.window + 1) :]
        return state

    def _smoothed(self, proba):
        """Mean probabilities over the last ``probability_window`` keys, and the rows to keep.

        The padding with NaN rows makes every key's mean the same computation
        whichever call of :meth:`update_many` it falls in.
        """
        if self.probability_window == 1:
            return proba, self._proba
        extended = np.concatenate([self._proba, proba])
        padded = np.concatenate(
            [np.full((self.probability_window - 1, proba.shape[1]), np.nan), extended]
        )
        windows = np.lib.stride_tricks.sliding_window_view(padded, self.probability_window, axis=0)
        means = np.nanmean(windows[len(self._proba) :], axis=-1)
        return means, extended[max(0, len(extended) - self.probability_window + 1) :]

    def _segmenter_codes(self, codes, confidences):
        doubtful = confidences < self.min_confidence
        return self._segmenter.feed(np.where(doubtful, self._unknown, codes), confidences)

    # -- whole sequences -----------------------------------------------------

    def predict_sequences(self, sequences):
        """Classify whole sequences, each from a reset, with this causal front end.

        Every key activation of a sequence is encoded (not only the last
        ``window``): the label given a known segmentation, the upper bound
        of online recognition. The recognizer's stream state is not touched.

        Parameters
        ----------
        sequences : list of array-like of shape (T_i, n_joints, 3)

        Returns
        -------
        labels : ndarray of shape (n_sequences,)
        confidences : ndarray of shape (n_sequences,)
        """
        checked = [
            checked_frames(
                s,
                self._front.frame_shape,
                0,
                f"of sequence {i}",
                min_frames=1,
                max_abs=self._front.max_coordinate,
            )
            for i, s in enumerate(sequences)
        ]
        keys = self._front.trajectories(checked)
        empty = [i for i, k in enumerate(keys) if len(k) == 0]
        if empty:
            raise ValueError(f"Sequence(s) {empty} have no good frame (all frames are all-zero).")
        proba = self._front.predict_proba(keys)
        return self.classes_[np.argmax(proba, axis=1)], proba.max(axis=1)
