"""Base classes and mixins of sksom's estimators.

Every sksom estimator that takes sequences converts its input once, in
:meth:`SequenceEstimatorMixin._validate_sequences`, into a
:class:`~sksom.utils.SequenceBatch`; subclasses then work on all frames at
once and never see the container the user chose.
"""

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_is_fitted, validate_data

from .skeleton import get_layout
from .utils import (
    MAX_FEATURE_MAGNITUDE,
    as_sequence_batch,
    carried_layout,
    check_targets,
    sequence_kind,
)
from .utils._docstrings import fill_doc
from .utils._sequences import check_items_are_sequences, last_frames
from .utils._sklearn_compat import _check_feature_names_in, _fit_context

__all__ = [
    "BaseSequenceEncoder",
    "BaseSequenceTransformer",
    "PerFrameMixin",
    "SequenceEstimatorMixin",
    "SkeletonMixin",
]


class SequenceEstimatorMixin:
    """Validation of sequence collections for sksom estimators.

    Class attributes a subclass may set:

    ``_frame_ndim``
        1 if the estimator needs feature frames ``(F,)``, 2 for skeleton
        frames ``(J, C)``, ``None`` for either.
    ``_ensure_finite``
        ``False`` for estimators that repair NaN / inf themselves.
    """

    _frame_ndim = None
    _ensure_finite = True

    def _value_limit(self, layout=None):
        """Largest plausible absolute value of the input, and why, for the error message."""
        return (
            MAX_FEATURE_MAGNITUDE,
            "Beyond it the squared distances of sksom's maps overflow.",
        )

    def _input_layout(self, X, *, reset):
        """Layout of the frames of ``X``; only skeleton steps have one (SkeletonMixin)."""
        return None

    def _validate_sequences(self, X, *, reset, first_index=0):
        """Check ``X`` against the sequence contract and the fitted frame shape.

        ``first_index`` is the index of ``X``'s first sequence in the messages
        (for a chunk of a larger collection). On ``reset`` it records ``n_features_in_`` (the flattened frame size),
        ``frame_shape_in_`` and, for DataFrames, ``feature_names_in_``; for
        skeleton steps also ``layout_in_``, which the batch then carries.
        """
        kind = sequence_kind(X)
        expected_shape = None if reset else self.frame_shape_in_
        layout = self._input_layout(X, reset=reset)
        max_abs, limit_reason = self._value_limit(layout)
        if kind == "table":
            try:
                X = validate_data(
                    self,
                    X,
                    reset=reset,
                    dtype=[np.float64, np.float32],
                    ensure_all_finite=False,
                )
            except ValueError:
                # A list whose first item is 1-D reads as a table; rows of different shapes
                # mean a list of sequences with a sequence of one dimension: name it.
                if isinstance(X, (list, tuple)):
                    check_items_are_sequences(X)
                raise
            batch = as_sequence_batch(
                X,
                ensure_frame_ndim=self._frame_ndim,
                ensure_finite=self._ensure_finite,
                max_abs=max_abs,
                limit_reason=limit_reason,
            )
        else:
            batch = as_sequence_batch(
                X,
                frame_shape=expected_shape,
                ensure_frame_ndim=self._frame_ndim,
                ensure_finite=self._ensure_finite,
                max_abs=max_abs,
                limit_reason=limit_reason,
                first_index=first_index,
            )
            validate_data(
                self,
                batch.flat_frames,
                reset=reset,
                ensure_all_finite=False,
                dtype=None,
                skip_check_array=True,
            )
        if reset:
            self.frame_shape_in_ = batch.frame_shape
        elif batch.frame_shape != tuple(self.frame_shape_in_):
            raise ValueError(
                f"X has frames of shape {batch.frame_shape}, but {type(self).__name__} "
                f"was fitted on frames of shape {tuple(self.frame_shape_in_)}."
            )
        layout = self._checked_layout(layout, batch.frame_shape, reset=reset)
        return batch if layout is None else batch.with_frames(batch.frames, layout=layout)

    def _checked_layout(self, layout, frame_shape, *, reset):
        """The layout the batch carries on; only skeleton steps keep one (SkeletonMixin)."""
        return None


class SkeletonMixin:
    """The skeleton layout of estimators on skeleton frames ``(J, C)``.

    The layout is resolved once, in ``fit``: the one the input carries (the
    output of an earlier skeleton step, see
    :class:`~sksom.utils.SkeletonSequences`), else the ``layout`` parameter.
    It is kept as ``layout_in_``, checked against the frames' joints, and the
    batch carries it to ``_fit`` / ``_transform`` and on to the next step.

    ``_layout_required``
        ``True`` if the step cannot work without a layout (``layout=None``
        and input without one is then an error); ``False`` if a layout only
        names the features.
    ``_reads_positions``
        ``True`` if the step reads its frames as joint positions, whose
        coordinates per joint must then be the layout's ``n_dims``;
        ``False`` for a step that takes any values per joint (flattening).
    """

    _frame_ndim = 2
    _layout_required = True
    _reads_positions = True

    def _input_layout(self, X, *, reset):
        if not reset:
            return self.layout_in_
        layout = carried_layout(X)
        if layout is None and self.layout is not None:
            layout = get_layout(self.layout)
        return layout

    def _value_limit(self, layout=None):
        layout = getattr(self, "layout_in_", None) if layout is None else layout
        if layout is None:
            return super()._value_limit()
        return (
            layout.max_coordinate,
            f"Coordinates this large are not plausible for layout {layout.name!r} (an int32 "
            "overflow, or a unit error?); the limit is the layout's max_coordinate.",
        )

    def _checked_layout(self, layout, frame_shape, *, reset):
        if not reset:
            return self.layout_in_
        if layout is None and self._layout_required:
            raise ValueError(
                f"{type(self).__name__} needs a skeleton layout: the input carries none "
                "(it does not come from a skeleton step) and layout=None."
            )
        self.layout_in_ = None if layout is None else self._layout_of_frames(layout, frame_shape)
        return self.layout_in_

    def _layout_of_frames(self, layout, frame_shape):
        """The layout, checked against the frames' joints; None for feature frames."""
        if len(frame_shape) != 2 and not self._layout_required:
            return None  # feature frames have no joints for a layout to name
        if layout.n_joints != frame_shape[0]:
            raise ValueError(
                f"{type(self).__name__}: frames have {frame_shape[0]} joints but layout "
                f"{layout.name!r} has {layout.n_joints}. Pass the layout of the frames this "
                "step receives."
            )
        if self._reads_positions:
            layout.check_dims(frame_shape[1], who=type(self).__name__)
        return layout


@fill_doc
class _BaseSequenceFitTransform(SequenceEstimatorMixin, TransformerMixin, BaseEstimator):
    """Validation, parameter checks and fitted checks shared by sequence transformers."""

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y=None):
        """Fit the transformer on a collection of sequences.

        %(fit_parameters)s

        Returns
        -------
        self : object
            Fitted transformer.
        """
        self._fit_validated(X, y)
        return self

    @_fit_context(prefer_skip_nested_validation=True)
    def fit_transform(self, X, y=None):
        """Fit on a collection of sequences and transform it, validating it once.

        %(fit_parameters)s

        Returns
        -------
        Xt : list of ndarray, or ndarray
            The transformed collection (see the subclass).
        """
        return self._output(self._fit_validated(X, y))

    def transform(self, X):
        """Transform a collection of sequences.

        %(X_parameters)s

        Returns
        -------
        Xt : list of ndarray, or ndarray
            The transformed collection (see the subclass).
        """
        check_is_fitted(self)
        batch = self._validate_sequences(X, reset=False)
        return self._output(batch)

    def _fit_validated(self, X, y):
        batch = self._validate_sequences(X, reset=True)
        # Before any training: a pipeline's first step catches what its last would.
        check_targets(y, batch.n_sequences)
        self._fit(batch, y)
        return batch

    def _fit(self, batch, y):
        """Learn from the validated training batch; stateless by default."""

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.transformer_tags.preserves_dtype = ["float64", "float32"]
        return tags


class BaseSequenceTransformer(_BaseSequenceFitTransform):
    """Base class of transformers that map sequences to sequences.

    Subclasses implement ``_fit(batch, y)`` (optional) and ``_transform(batch)``,
    which returns a new :class:`~sksom.utils.SequenceBatch`; this class does
    the validation, the fitted checks and the conversion back to the user's
    container (list, padded array or table).
    """

    def _output(self, batch):
        return self._transform(batch).to_container()

    def _transform(self, batch):
        raise NotImplementedError

    # -- the online interface: a sequence's last frames, without validation ----

    def look_back(self):
        """Frames of a sequence, up to its last, that the last output frame depends on.

        None (the default): possibly all of them. A step that declares less
        lets an online caller run it on the last few frames of a window only.

        Returns
        -------
        n_frames : int or None
        """
        return None

    def transform_last(self, batch, n_frames=1):
        """The last ``n_frames`` output frames of every sequence of a validated batch.

        What :meth:`transform` gives at the end of every sequence, computed
        from its last ``n_frames + look_back() - 1`` frames (all of them
        when :meth:`look_back` is None). The frames are not validated: this
        is for a caller that checked them once, e.g. the online front end,
        which calls it for every frame of a stream.

        Parameters
        ----------
        batch : SequenceBatch
            Validated sequences, as the fitted step's input.
        n_frames : int, default=1
            Output frames wanted from the end of every sequence (all of a
            shorter sequence).

        Returns
        -------
        tail : SequenceBatch
            The last ``min(n_frames, length)`` output frames of every sequence.
        """
        look_back = self.look_back()
        if look_back is not None:
            batch = last_frames(batch, n_frames + look_back - 1)
        tail = self._transform(batch)
        # Looking back one frame, a step gives as many frames as it got: those wanted.
        return tail if look_back == 1 else last_frames(tail, n_frames)

    def prepared(self):
        """This fitted step in the form that runs fastest on many small batches.

        It has :meth:`look_back` and :meth:`transform_last`; a step whose
        transform recomputes something from its fitted attributes at every
        call (a map's transposed weights) computes it once here. Here: the
        step itself.
        """
        return self


class PerFrameMixin:
    """For sequence transformers whose output frame depends on its own input frame only."""

    def look_back(self):
        """One frame: every output frame comes from its own input frame.

        Returns
        -------
        n_frames : int
        """
        return 1


class BaseSequenceEncoder(_BaseSequenceFitTransform):
    """Base class of transformers that turn each sequence into one fixed-length vector.

    Subclasses implement ``_fit(batch, y)`` (optional), ``_encode(batch)``,
    which returns an array ``(n_sequences, n_features_out)``, and
    ``_feature_names(names)``, the output names in the order of ``_encode``'s
    columns from the names of an input frame's features. The output is a 2D
    table whatever the input container, ready for any sklearn estimator.
    """

    def _output(self, batch):
        return self._encode(batch)

    def _encode(self, batch):
        raise NotImplementedError

    def get_feature_names_out(self, input_features=None):
        """Names of the output features, built from those of an input frame.

        Parameters
        ----------
        input_features : array-like of str, default=None
            Names of the flattened input frame's features; ``x0, x1, ...`` by default.

        Returns
        -------
        feature_names_out : ndarray of str
            One name per output column, in the pattern the class documents.
        """
        check_is_fitted(self)
        names = _check_feature_names_in(self, input_features)
        return np.array(self._feature_names(names), dtype=object)

    def _feature_names(self, names):
        raise NotImplementedError
