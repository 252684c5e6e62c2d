"""The causal front end shared by the online recognizer and window training.

A fitted action pipeline is cut into four parts by walking its steps:

``frame_steps``
    Everything before the per-frame map (``first``): the preprocessing. Each
    frame's features are computed by these steps' public ``transform`` on a
    *trailing context window*, the frame and the ``context - 1`` frames before
    it, and only the window's last output frame is kept. Whatever the steps
    do with a sequence (per-sequence ego frames, central differences,
    interpolation), a frame's features then depend on past frames only.
``map_steps``
    The per-frame map and any step after it up to the encoder, applied to
    each frame's features alone.
``encoder``
    The step that turns a sequence into one vector (an
    :class:`~sksom.base.BaseSequenceEncoder`, the ``OrderedVectorEncoder``).
``head``
    The steps after the encoder (second map, labelling layer).

Lost-tracking frames (all zeros) are replaced by the last good frame since
the stream started; before the first good frame nothing is observed.
"""

import copy
from contextlib import contextmanager

import numba
import numpy as np
from sklearn import config_context
from sklearn.utils.validation import check_is_fitted

from ..base import BaseSequenceEncoder

__all__ = ["CausalFrontEnd", "forward_fill_lost", "key_mask", "lost_frames", "single_threaded"]

# Frames per block of context windows: bounds the memory of vectorised runs.
_FRAMES_PER_BLOCK = 60_000


@contextmanager
def single_threaded(active=True):
    """Run numba's parallel kernels on the calling thread only, while active.

    Waking a pool of threads for the few rows of one frame costs far more
    than the rows; numba's thread count is per calling thread, so other
    threads keep theirs.
    """
    if not active:
        yield
        return
    previous = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        yield
    finally:
        numba.set_num_threads(previous)


def lost_frames(frames):
    """Mask of lost-tracking frames: every value is exactly zero."""
    return ~frames.reshape(frames.shape[0], -1).any(axis=1)


def forward_fill_lost(frames, starts, previous_good=None):
    """Hold the last good frame of the same stream over lost-tracking frames.

    Parameters
    ----------
    frames : ndarray of shape (n_frames, ...)
        Frames of one or several streams, packed.
    starts : ndarray of int, shape (n_frames,)
        Index of the first frame of each frame's stream.
    previous_good : ndarray of shape frame_shape, default=None
        Good frame held from before ``frames`` (only for the first stream).

    Returns
    -------
    repaired : ndarray of shape (n_frames, ...)
        A new array.
    observed : ndarray of bool, shape (n_frames,)
        False for lost frames that have no good frame before them.
    """
    lost = lost_frames(frames)
    index = np.arange(len(frames))
    held = np.maximum.accumulate(np.where(lost, -1, index))
    observed = held >= starts
    repaired = frames[np.maximum(held, 0)]
    if previous_good is not None:
        borrowed = ~observed & (starts == 0)
        repaired[borrowed] = previous_good
        observed |= borrowed
    return repaired, observed


class CausalFrontEnd:
    """A fitted action pipeline split into its causal online parts.

    Parameters
    ----------
    pipeline : sklearn.pipeline.Pipeline
        A fitted pipeline with one sequence encoder (e.g. ``encode``); the
        step named ``first`` (or, without one, the step just before the
        encoder) is the per-frame map.
    context : int
        Frames of the trailing window the preprocessing sees per frame.
    """

    def __init__(self, pipeline, context):
        steps = list(getattr(pipeline, "steps", ()))
        if not steps:
            raise TypeError(
                f"pipeline must be a fitted sklearn Pipeline of named steps, got "
                f"{type(pipeline).__name__}."
            )
        check_is_fitted(steps[-1][1])
        names = [name for name, _ in steps]
        encoders = [i for i, (_, s) in enumerate(steps) if isinstance(s, BaseSequenceEncoder)]
        if not encoders:
            raise ValueError(
                f"pipeline has no step that encodes a sequence into one vector (steps: "
                f"{names}); the online recognizer needs e.g. an OrderedVectorEncoder."
            )
        k = encoders[0]
        first = names.index("first") if "first" in names[:k] else k - 1
        if first < 0:
            raise ValueError(f"pipeline has no per-frame map before its encoder {names[k]!r}.")
        if not hasattr(steps[-1][1], "predict_proba"):
            raise ValueError(
                f"The last step {names[-1]!r} of the pipeline has no predict_proba; the "
                "online recognizer needs it for the confidence."
            )
        self.frame_steps = [step for _, step in steps[:first]]
        self.map_steps = [_with_fixed_activation_scale(step) for _, step in steps[first:k]]
        self.encoder = steps[k][1]
        self.encoder_index = k
        self.head = [_with_fixed_activation_scale(step) for _, step in steps[k + 1 :]]
        self.classes = steps[-1][1].classes_
        entry = steps[0][1]
        self.frame_shape = tuple(
            getattr(entry, "frame_shape_in_", None) or (entry.n_features_in_,)
        )
        self.context = context

    # -- frames to map outputs ---------------------------------------------

    def map_outputs(self, frames, window_starts, positions):
        """Map output of the frames at ``positions``, each from its context window.

        Parameters
        ----------
        frames : ndarray of shape (n, *frame_shape)
            Repaired frames.
        window_starts, positions : ndarray of int, shape (m,)
            The window of frame ``positions[j]`` is
            ``frames[window_starts[j] : positions[j] + 1]``.

        Returns
        -------
        outputs : ndarray of shape (m, n_outputs)
        """
        if not len(positions):
            return np.empty((0, 0))
        features = []
        per_block = max(1, _FRAMES_PER_BLOCK // self.context)
        for block in range(0, len(positions), per_block):
            chunk = slice(block, block + per_block)
            windows = [frames[s : e + 1] for s, e in zip(window_starts[chunk], positions[chunk])]
            features.append(self._last_frames(windows))
        return self._through(self.map_steps, [np.concatenate(features)])[0]

    def _last_frames(self, windows):
        transformed = self._through(self.frame_steps, windows)
        return np.stack([np.asarray(w)[-1] for w in transformed])

    @staticmethod
    def _through(steps, X):
        # Inputs were validated once on entry; skip sklearn's repeated checks.
        with config_context(assume_finite=True, skip_parameter_validation=True):
            for step in steps:
                X = step.transform(X)
        return X

    def window_starts(self, first_observed, positions):
        """First frame of the context window ending at each position."""
        return np.maximum(first_observed, positions - self.context + 1)

    # -- key activations to class probabilities -----------------------------

    def predict_proba(self, key_windows):
        """Class probabilities of windows of key activations (one per window)."""
        with config_context(assume_finite=True, skip_parameter_validation=True):
            X = self.encoder.transform(key_windows)
            for step in self.head[:-1]:
                X = step.transform(X)
            return self.head[-1].predict_proba(X)

    # -- whole sequences as streams -----------------------------------------

    def trajectories(self, sequences):
        """Key activations of every sequence, each processed as a stream from reset.

        Parameters
        ----------
        sequences : list of ndarray of shape (T_i, *frame_shape)
            Non-empty, finite raw sequences.

        Returns
        -------
        keys : list of ndarray of shape (K_i, n_outputs)
            Empty for a sequence without any good frame.
        """
        lengths = np.array([len(s) for s in sequences])
        offsets = np.concatenate([[0], np.cumsum(lengths)])
        stream = np.repeat(np.arange(len(sequences)), lengths)
        repaired, observed = forward_fill_lost(np.concatenate(sequences), offsets[stream])
        # Unobserved frames only ever lead a stream.
        first_observed = offsets[:-1] + np.bincount(stream[~observed], minlength=len(sequences))
        positions = np.flatnonzero(observed)
        stream = stream[positions]
        outputs = self.map_outputs(
            repaired, self.window_starts(first_observed[stream], positions), positions
        )
        is_key = key_mask(outputs, stream)
        counts = np.bincount(stream[is_key], minlength=len(sequences))
        return np.split(outputs[is_key], np.cumsum(counts)[:-1])


def _with_fixed_activation_scale(step):
    """The step, or a copy whose automatic activation scale is fixed to its value.

    A map with ``activation_scale="auto"`` recomputes the scale from its
    weights (all adjacent unit pairs) at every ``transform``: for one frame
    that dwarfs the frame's own work. The copy gives the same output.
    """
    scale = getattr(step, "_activation_scale", None)
    if getattr(step, "activation_scale", None) != "auto" or scale is None:
        return step
    return copy.deepcopy(step).set_params(activation_scale=scale())


def key_mask(outputs, stream, previous=None):
    """Frames whose map output differs from the previous frame of the same stream.

    Parameters
    ----------
    outputs : ndarray of shape (n, d)
        Map outputs of consecutive observed frames.
    stream : ndarray of int, shape (n,)
        Stream of every frame; a new stream always starts with a key.
    previous : ndarray of shape (d,), default=None
        Output of the frame before ``outputs[0]``, in the same stream.
    """
    changed = np.ones(len(outputs), dtype=bool)
    changed[1:] = np.any(outputs[1:] != outputs[:-1], axis=1) | (stream[1:] != stream[:-1])
    if previous is not None and len(outputs):
        changed[0] = bool(np.any(outputs[0] != previous))
    return changed
