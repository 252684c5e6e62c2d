"""A Pipeline that runs its per-frame steps chunk by chunk of sequences."""

from numbers import Integral

import numpy as np
from sklearn.metrics import accuracy_score
from sklearn.pipeline import Pipeline
from sklearn.utils.metaestimators import available_if
from sklearn.utils.validation import check_is_fitted

from ..base import BaseSequenceEncoder, BaseSequenceTransformer, SequenceEstimatorMixin
from ..utils import (
    SequenceBatch,
    as_sequence_batch,
    sequence_kind,
    unpad_sequences,
)
from ..utils._dask import add_statistics
from ..utils._docstrings import fill_doc
from ..utils._sklearn_compat import Interval, _final_estimator_has, _print_elapsed_time
from ..utils._threads import in_threads

__all__ = ["SequencePipeline"]


@fill_doc
class SequencePipeline(Pipeline):
    """A :class:`~sklearn.pipeline.Pipeline` whose per-frame steps stream chunks of sequences.

    The steps before the first encoder (the step that turns every sequence
    into one row, such as :class:`~sksom.features.TemporalPyramid`) work
    frame by frame; their outputs — for a map's activity ``n_units`` values
    per frame — are by far the largest arrays of a hierarchy, although only
    the encoder's per-sequence rows are needed. This pipeline runs those
    steps on chunks of consecutive sequences of about ``chunk_frames``
    frames and keeps only the encoder's rows, so that memory is bounded by
    the input and the per-sequence outputs, not by frames × units. A final
    step that labels sequences from all their frames
    (:class:`~sksom.hierarchy.MapLikelihoodClassifier`) takes the chunks
    itself: it sums its class-by-unit statistics over them in ``fit`` and
    scores each chunk's sequences in ``predict``. The results equal those
    of a plain ``Pipeline`` with the same steps, and a bad sequence is named
    by its index in the whole collection.

    ``fit`` does the same for every step that learns nothing from the
    frames but their shape (:class:`~sksom.preprocessing.FrameFlattener`,
    the Moving Pose descriptor, a temporal pyramid, ...: fitted on the first
    chunk). A step whose fit is a sum over the frames (the link scaler's bone
    lengths, a PCA's moments with ``svd_solver="covariance_eigh"``) is fitted
    from its statistics summed chunk by chunk. A step that learns from all
    its input at once (a map) is fitted on it, computed chunk by chunk into
    one array in the map's ``dtype``, and the chunks after the last such
    step start from its input instead of running the steps before it again.
    Steps after the encoder get the rows as in a ``Pipeline``. Without an
    encoder or a streamed final step, with fit parameters or with
    ``memory`` it is a plain ``Pipeline``. The steps, their names and ``set_params`` are those
    of ``Pipeline``.

    Parameters
    ----------
    steps : list of (str, estimator)
        As for :class:`~sklearn.pipeline.Pipeline`.
    chunk_frames : int, default=8192
        Frames per chunk (whole sequences, at least one per chunk): for a
        900-unit map's activity in float32 about 30 MB per chunk. A streamed
        final step reads the activity of the map before it block by block,
        as the map computes it, so that the default hierarchy never holds
        more than a few blocks of it.
    transform_input, memory, verbose
        As for :class:`~sklearn.pipeline.Pipeline`.

    Attributes
    ----------
    named_steps : Bunch
        The steps by name, as for ``Pipeline``.

    Examples
    --------
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.pipelines import make_action_pipeline
    >>> data = make_skeleton_actions(n_subjects=2, n_repetitions=1, random_state=0)
    >>> pipe = make_action_pipeline(variant="pyramid", first_n_rows=6, first_n_columns=6, random_state=0)
    >>> type(pipe).__name__, pipe.chunk_frames
    ('SequencePipeline', 8192)
    >>> small = pipe.set_params(chunk_frames=200).fit(data.sequences, data.target)
    >>> small.predict(data.sequences[:3]).shape
    (3,)
    """

    _parameter_constraints: dict = {
        **Pipeline._parameter_constraints,
        "chunk_frames": [Interval(Integral, 1, None, closed="left")],
    }

    def __init__(
        self, steps, *, chunk_frames=8192, transform_input=None, memory=None, verbose=False
    ):
        super().__init__(steps, transform_input=transform_input, memory=memory, verbose=verbose)
        self.chunk_frames = chunk_frames

    # -- fit ---------------------------------------------------------------

    def fit(self, X, y=None, **params):
        """Fit all steps, the per-frame ones chunk by chunk of sequences.

        Parameters
        ----------
        %(X_fit)s
        y : array-like of shape (n_sequences,), default=None
            Targets, for the steps after the encoder.
        **params
            Fit parameters of the steps (``step__param``); with any, the
            pipeline fits as a plain ``Pipeline``.

        Returns
        -------
        self : SequencePipeline
        """
        # Before the steps are read to choose the path, so that bad steps are named as such.
        self._validate_params()
        if not self._streams(params) or self.memory is not None:
            return super().fit(X, y, **params)
        self._validate_steps()
        frame_steps = self._frame_steps()
        last_stacked = max(
            (position for position, (_, step) in enumerate(frame_steps) if _needs_stacked(step)),
            default=None,
        )
        # Chunks come from `source` through fitted[start:]: from X, and after the last step
        # that learns from all its input at once from that input (no preprocessing again).
        fitted, source, start = [], X, 0
        for position, (index, step) in enumerate(frame_steps):
            with _print_elapsed_time("Pipeline", self._log_message(index)):
                if _learns_only_shapes(step):
                    first_chunk = _through(_first_chunk(source, self.chunk_frames), fitted[start:])
                    step.fit(_input_of(step, first_chunk))
                elif _fits_from_sums(step):
                    step._validate_params()
                    batches = self._final_batches(source, fitted[start:], reset=True, to=step)
                    step._fit_from_statistics(_summed_statistics(step, batches))
                else:
                    # Its whole input, in the dtype it computes in; dropped once it is fitted
                    # unless no later step learns from all frames (no two stacked inputs).
                    stacked = self._stacked(source, fitted[start:], getattr(step, "dtype", None))
                    step.fit(_input_of(step, stacked), y)
                    if position == last_stacked:
                        source, start = stacked, position
                    del stacked
            fitted.append(step)
        steps = fitted[start:]
        if self._streams_to_final():
            steps, activity_of = _split_activity_map(steps)
            batches = self._final_batches(source, steps, reset=activity_of is None, to=activity_of)
            with _print_elapsed_time("Pipeline", self._log_message(len(self.steps) - 1)):
                self.steps[-1][1]._fit_batches(batches, y, activity_of)
            return self
        rows = self._rows(source, steps)
        for index in range(self._encoder_index() + 1, len(self.steps)):
            step = self.steps[index][1]
            if step is None or step == "passthrough":
                continue
            with _print_elapsed_time("Pipeline", self._log_message(index)):
                if index < len(self.steps) - 1:
                    rows = step.fit_transform(rows, y)
                else:
                    step.fit(rows, y)
        return self

    def _stacked(self, X, steps, dtype):
        """``steps`` applied to all of ``X``, chunk by chunk, into one SequenceBatch."""
        if not steps:
            return X
        frames, offsets, start = None, [np.zeros(1, dtype=np.int64)], 0
        for part in self._chunks_through(X, steps):
            part = as_sequence_batch(part, ensure_finite=False)
            if frames is None:
                # Per-frame steps keep the frames' count, so the first chunk sizes the whole.
                dtype = part.frames.dtype if dtype is None else np.dtype(dtype)
                frames = np.empty((_n_frames(X), *part.frame_shape), dtype=dtype)
            frames[start : start + part.n_frames] = part.frames
            offsets.append(part.offsets[1:] + start)
            start += part.n_frames
        return SequenceBatch(frames, np.concatenate(offsets), "list", part.layout)

    # -- the per-sequence rows -----------------------------------------------

    def _encoder_index(self):
        """Position of the first step that encodes each sequence as one row, or None."""
        for index, (_, step) in enumerate(self.steps):
            if isinstance(step, BaseSequenceEncoder):
                return index
        return None

    def _streams_to_final(self):
        """Whether the final step takes the frames' chunks itself (a streamed labeller).

        Such a step (:class:`~sksom.hierarchy.MapLikelihoodClassifier`) labels
        sequences from all their frames: it has ``_fit_batches`` and
        ``_batch_scores`` and gets the chunks of every step before it.
        """
        final = self.steps[-1][1]
        return self._encoder_index() is None and hasattr(final, "_batch_scores")

    def _frame_steps(self):
        """``(index, step)`` of the per-frame steps and the encoder, without passthrough steps.

        Up to the encoder, or all but a streamed final step.
        """
        end = len(self.steps) - 1 if self._streams_to_final() else self._encoder_index() + 1
        steps = self.steps[:end]
        return [(i, step) for i, (_, step) in enumerate(steps) if step not in (None, "passthrough")]

    def _chunks_through(self, X, steps):
        """Every chunk of ``X`` through ``steps``, in order, chunks side by side on the cores
        (:func:`~sksom.utils._threads.in_threads`): the preprocessing's kernels run on one
        core each."""
        return in_threads(lambda indexed: _through(indexed[1], steps, indexed[0]),
                          _indexed_chunks(X, self.chunk_frames))  # fmt: skip

    def _final_batches(self, X, steps, *, reset=False, to=None):
        """The chunks of ``X`` through ``steps``, as validated batches for the final step.

        Batches made by sksom's steps are passed on as they are; the first one
        is validated with ``reset`` in ``fit`` (the final step learns the
        frames' shape from it), and anything else is validated — by the step
        ``to`` they are the input of, by default the final step.
        """
        to = self.steps[-1][1] if to is None else to

        def validated(first, data, reset=False):
            if reset or not isinstance(data, SequenceBatch):
                return to._validate_sequences(data, reset=reset, first_index=first)
            return data

        chunks = _indexed_chunks(X, self.chunk_frames)
        if reset:  # before any other chunk is validated against what it records
            first, chunk = next(chunks)
            yield validated(first, _through(chunk, steps, first), reset=True)

        def batch(indexed_chunk):
            first, chunk = indexed_chunk
            return validated(first, _through(chunk, steps, first))

        yield from in_threads(batch, chunks)

    def _rows(self, X, steps):
        """The last of ``steps`` (an encoder)'s rows of ``X``, chunk by chunk, into one array."""
        rows, start = None, 0
        for part in self._chunks_through(X, steps):
            if rows is None:  # written in place: no list of parts beside the whole
                rows = np.empty((_n_sequences(X, part), *part.shape[1:]), dtype=part.dtype)
            rows[start : start + len(part)] = part
            start += len(part)
        return rows

    def _after_encoder(self, X):
        """``X`` through every step but the last: the per-frame ones chunk by chunk."""
        check_is_fitted(self)
        rows = self._rows(X, [step for _, step in self._frame_steps()])
        for _, step in self.steps[self._encoder_index() + 1 : -1]:
            if step is not None and step != "passthrough":
                rows = step.transform(rows)
        return rows

    def _streams(self, params):
        """Whether to stream: an encoder before the final step or a streamed final step,
        and no routed parameters."""
        encoder = self._encoder_index()
        before_final = encoder is not None and encoder < len(self.steps) - 1
        return (before_final or self._streams_to_final()) and not params

    def _final(self, method, X, params):
        """The final estimator's ``method`` on the streamed rows (else Pipeline's own)."""
        if not self._streams(params):
            return getattr(super(), method)(X, **params)
        final = self.steps[-1][1]
        if self._streams_to_final():
            check_is_fitted(self)
            steps, activity_of = _split_activity_map([step for _, step in self._frame_steps()])
            batches = self._final_batches(X, steps, to=activity_of)
            return final._from_scores(
                method, np.concatenate([final._batch_scores(b, activity_of) for b in batches])
            )
        return getattr(final, method)(self._after_encoder(X))

    @available_if(_final_estimator_has("predict"))
    def predict(self, X, **params):
        """Predict with the final estimator; see :meth:`sklearn.pipeline.Pipeline.predict`."""
        return self._final("predict", X, params)

    @available_if(_final_estimator_has("predict_proba"))
    def predict_proba(self, X, **params):
        """Class probabilities; see :meth:`sklearn.pipeline.Pipeline.predict_proba`."""
        return self._final("predict_proba", X, params)

    @available_if(_final_estimator_has("decision_function"))
    def decision_function(self, X, **params):
        """Class scores; see :meth:`sklearn.pipeline.Pipeline.decision_function`."""
        return self._final("decision_function", X, params)

    @available_if(_final_estimator_has("score"))
    def score(self, X, y=None, sample_weight=None, **params):
        """Score of the final estimator; see :meth:`sklearn.pipeline.Pipeline.score`."""
        if not self._streams(params) or sample_weight is not None:
            return super().score(X, y, sample_weight=sample_weight, **params)
        if self._streams_to_final():
            return accuracy_score(y, self.predict(X))
        return self.steps[-1][1].score(self._after_encoder(X), y)


def _split_activity_map(steps):
    """``(steps before it, map)`` when the last of ``steps`` is a map's activity, else
    ``(steps, None)``.

    A streamed final step reads such a map's activity block by block as the
    map computes it from its input (``BaseMap._response_blocks``), so that
    the activity of a chunk's frames is never held at once.
    """
    last = steps[-1] if steps else None
    if getattr(last, "output", None) == "activation" and hasattr(last, "_response_blocks"):
        return steps[:-1], last
    return steps, None


def _fits_from_sums(step):
    """Whether ``step`` is fitted from statistics summed over parts of its input (then chunk
    by chunk): the link scaler's bone lengths, a PCA's moments."""
    return hasattr(step, "_fit_statistics") and hasattr(step, "_fit_from_statistics")


def _needs_stacked(step):
    """Whether ``step`` learns from all its input at once (a map): it gets it stacked."""
    return not (_learns_only_shapes(step) or _fits_from_sums(step))


def _summed_statistics(step, batches):
    """``step._fit_statistics`` of every batch, added up."""
    total = None
    for batch in batches:
        statistics = step._fit_statistics(batch, None)
        total = statistics if total is None else add_statistics(total, statistics)
    return total


def _learns_only_shapes(step):
    """Whether ``fit`` learns nothing from the frames but their shape (then a chunk will do)."""
    stateless = (BaseSequenceTransformer._fit, BaseSequenceEncoder._fit)
    return type(step)._fit in stateless or not getattr(step, "_fit_reads_frames", True)


def _lengths(X):
    """Frames of every sequence of ``X`` (for a padded array, at most ``T_max``)."""
    if isinstance(X, SequenceBatch):
        return X.lengths
    if sequence_kind(X) == "list":
        return np.array([len(sequence) for sequence in X])
    return np.full(len(X), np.shape(X)[1])


def _n_sequences(X, first_part):
    """Sequences of ``X``; a table (any array-like, one chunk) has its first part's rows."""
    if isinstance(X, SequenceBatch):
        return X.n_sequences
    return len(first_part) if sequence_kind(X) == "table" else len(X)


def _n_frames(X):
    kind = "list" if isinstance(X, SequenceBatch) else sequence_kind(X)
    if kind == "table":
        return len(X)
    if kind == "padded":  # without the padding
        return sum(len(sequence) for sequence in unpad_sequences(np.asarray(X)))
    return int(_lengths(X).sum())


def _chunks(X, chunk_frames):
    """Consecutive sequences of ``X`` of about ``chunk_frames`` frames, in the form of ``X``.

    A 2D table (one frame a sequence, any array-like or DataFrame) is one chunk.
    """
    return (chunk for _, chunk in _indexed_chunks(X, chunk_frames))


def _indexed_chunks(X, chunk_frames):
    """The chunks of :func:`_chunks` as ``(first, chunk)``, ``first`` the index in ``X``
    of the chunk's first sequence."""
    if not isinstance(X, SequenceBatch) and sequence_kind(X) == "table":
        yield 0, X
        return
    ends = np.cumsum(_lengths(X))
    if len(ends) == 0:  # no sequence: one chunk, which the first step refuses by name
        yield 0, X
        return
    start = 0
    while start < len(ends):
        reached = (ends[start - 1] if start else 0) + chunk_frames
        stop = max(start + 1, int(np.searchsorted(ends, reached, side="right")))
        yield start, _sequences(X, start, stop)
        start = stop


def _first_chunk(X, chunk_frames):
    return next(_chunks(X, chunk_frames))


def _sequences(X, start, stop):
    if isinstance(X, SequenceBatch):
        offsets = X.offsets[start : stop + 1]
        frames = X.frames[offsets[0] : offsets[-1]]
        return SequenceBatch(frames, offsets - offsets[0], "list", X.layout)
    return X[start:stop]


def _input_of(step, data):
    """``data`` as ``step`` takes it: sksom's steps take stacked batches as they are."""
    if isinstance(data, SequenceBatch) and not isinstance(step, SequenceEstimatorMixin):
        return data.to_container()
    return data


def _through(chunk, steps, first=0):
    """A chunk through fitted per-frame steps: a SequenceBatch, or an encoder's rows.

    The first sksom step validates the chunk (naming a bad sequence by its
    index ``first + i`` in the whole collection); the next ones take the batch
    it made as it is, without checking or converting it again.
    """
    data, checked = chunk, False
    for step in steps:
        if not isinstance(step, SequenceEstimatorMixin):
            data, checked = step.transform(_input_of(step, data)), False
            continue
        batch = data if checked else step._validate_sequences(data, reset=False, first_index=first)
        if isinstance(step, BaseSequenceEncoder):
            return step._encode(batch)
        data, checked = step._transform(batch), True
    return data
