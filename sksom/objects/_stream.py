"""Frame-by-frame use of a fitted ActorObjectClassifier: causal, at a constant cost per frame."""

from numbers import Integral

import numpy as np
from sklearn.pipeline import Pipeline
from sklearn.utils.validation import check_is_fitted

from ..online import CausalFrontEnd
from ..skeleton import get_layout
from ..utils._sklearn_compat import Interval, validate_parameter_constraints
from ..utils._threads import FEW_FRAMES, single_threaded
from ..utils._validation import checked_frames
from ._relations import DISPLACEMENT, DISTANCE, RunningRelations

__all__ = ["ActorObjectStream"]

# Rows a growing buffer starts with; it doubles when full.
_FIRST_CAPACITY = 64


class ActorObjectStream:
    """Feed a fitted :class:`ActorObjectClassifier` one frame at a time, causally.

    Each :meth:`update` appends a skeleton frame and the objects' positions
    in it, and returns the decision on the scene so far. The decision after
    frame ``t`` depends on frames up to ``t`` only, and a frame costs the
    same whatever ``t``: nothing is recomputed from the start of the scene.

    - **Actor path.** The actor's steps before its labelling layer run
      through the causal front end of the stream recognizer
      (:class:`~sksom.online.StreamRecognizer`): a lost-tracking frame
      (all zeros) holds the last good one, and every step sees the trailing
      ``context`` frames (at most), so smoothing and differences look back
      only. The labelling layer's evidence is accumulated: for the default
      :class:`~sksom.hierarchy.MapLikelihoodClassifier`, the running mean of
      the frames' log-likelihoods (:meth:`~sksom.hierarchy.MapLikelihoodClassifier.frame_scores`).
      An actor without such per-frame evidence (a labelling layer of one
      vector per sequence: the ordered, thesis and pyramid variants of
      :func:`~sksom.pipelines.make_action_pipeline`, the SVM baselines on
      resampled sequences) is refused with a TypeError: it would have to
      read the whole scene again at every frame.
    - **Object path.** Every frame's hand–object relations are computed
      once, with the statistics accumulated so far: the running mean of the
      body's lateral direction, the hand that has come closest to each
      object so far, the last seen position of a missed object (an object
      becomes a candidate when first seen). The descriptors pool the
      relations received so far (running peak, approach and displacement;
      the temporal pyramids read a fixed number of the stored frames).

    The decision is therefore not :meth:`ActorObjectClassifier.predict` on
    the frames so far: that one smooths and differentiates symmetrically,
    interpolates gaps from both sides, and turns and assigns the hand with
    the whole scene. ``docs/objects.md`` measures how often they differ.
    :meth:`ActorObjectClassifier.predict_stream` gives the same decisions for
    a recorded scene in one call.

    Parameters
    ----------
    classifier : ActorObjectClassifier
        A fitted classifier whose actor is a pipeline with per-frame evidence
        (the default actor).
    min_frames : int, default=3
        Frames needed before the first decision; until then :meth:`update`
        returns None.
    context : int, default=40
        Frames of the trailing window the actor's preprocessing sees, as in
        :class:`~sksom.online.StreamRecognizer` (steps that declare a
        shorter look-back see only that).

    Attributes
    ----------
    n_frames_ : int
        Frames received since the last :meth:`reset`.

    Examples
    --------
    >>> from sksom.datasets import make_object_actions
    >>> from sksom.objects import ActorObjectClassifier, ActorObjectStream
    >>> from sksom.pipelines import make_action_pipeline
    >>> X, Y = make_object_actions(n_subjects=2, n_repetitions=2, random_state=0,
    ...                            return_X_y=True)
    >>> actor = make_action_pipeline(first_n_rows=6, first_n_columns=6, random_state=0)
    >>> clf = ActorObjectClassifier(actor, object_n_rows=4, object_n_columns=4,
    ...                             random_state=0).fit(X, Y)
    >>> stream = ActorObjectStream(clf)
    >>> skeleton, objects = X[0]
    >>> decisions = [stream.update(s, o) for s, o in zip(skeleton, objects)]
    >>> decisions[0] is None, bool((decisions[-1] == clf.predict_stream(X[0])[-1]).all())
    (True, True)
    """

    _parameter_constraints = {
        "min_frames": [Interval(Integral, 1, None, closed="left")],
        "context": [Interval(Integral, 1, None, closed="left")],
    }

    def __init__(self, classifier, *, min_frames=3, context=40):
        check_is_fitted(classifier)
        validate_parameter_constraints(
            self._parameter_constraints,
            {"min_frames": min_frames, "context": context},
            caller_name=type(self).__name__,
        )
        self.classifier = classifier
        self.min_frames, self.context = int(min_frames), int(context)
        self._actor = _ActorEvidence(classifier.actor_, self.context)
        self._layout = get_layout(classifier.layout)
        self.reset()

    def reset(self):
        """Forget the frames received: the next update starts a new scene.

        Returns
        -------
        self : ActorObjectStream
        """
        self._actor.reset()
        self._objects = None  # the object path, once the first frame tells how many objects
        self._n_frames = 0
        return self

    @property
    def n_frames_(self):
        return self._n_frames

    def update(self, skeleton_frame, objects_frame):
        """Add one frame and classify the scene so far.

        Parameters
        ----------
        skeleton_frame : array-like of shape (n_joints, 3)
            All zeros for lost tracking.
        objects_frame : array-like of shape (K, 3)
            The objects' positions in this frame (NaN for an object not
            seen); ``K`` stays the same within a scene.

        Returns
        -------
        decision : ndarray of shape (2,) or None
            Action and object index, or None before ``min_frames`` frames.

        Raises
        ------
        TypeError, ValueError
            Naming the frame: not numbers, a wrong shape, NaN / inf or an
            absurd coordinate in the skeleton, inf in an object's position,
            another number of objects than the scene began with. The state
            is left as it was.
        """
        decision = self.update_many(
            _one_frame(skeleton_frame, self._n_frames), _one_frame(objects_frame, self._n_frames)
        )[0]
        return None if self._n_frames < self.min_frames else decision

    def update_many(self, skeleton_frames, object_frames):
        """Add consecutive frames at once; the decision after each of them.

        The decisions, and the state after them, are those of :meth:`update`
        on every frame in turn (also for the frames before ``min_frames``,
        for which :meth:`update` returns None).

        Parameters
        ----------
        skeleton_frames : array-like of shape (n_frames, n_joints, 3)
        object_frames : array-like of shape (n_frames, K, 3)

        Returns
        -------
        decisions : ndarray of shape (n_frames, 2)
            Action and object index after every frame.
        """
        skeleton_frames = checked_frames(
            skeleton_frames,
            (self._layout.n_joints, 3),
            self._n_frames,
            "of the scene",
            min_frames=1,
            max_abs=self._actor.max_coordinate,
        )
        object_frames = self._checked_objects(object_frames, len(skeleton_frames))
        if self._objects is None:
            self._objects = _ObjectEvidence(self.classifier, self._layout, object_frames.shape[1])
        with single_threaded(len(skeleton_frames) <= FEW_FRAMES):
            actor_proba = self._actor.update(skeleton_frames)
            best, object_log_proba = self._objects.update(skeleton_frames, object_frames)
        self._n_frames += len(skeleton_frames)
        clf = self.classifier
        return clf._decisions(clf._action_log_proba(actor_proba), best, object_log_proba)

    def _checked_objects(self, object_frames, n_frames):
        first = self._n_frames
        try:
            object_frames = np.asarray(object_frames, dtype=np.float64)
        except (TypeError, ValueError) as error:
            raise TypeError(
                f"Object positions from frame {first} of the scene on could not be read as "
                f"numbers ({error})."
            ) from None
        if object_frames.ndim != 3 or object_frames.shape[::2] != (n_frames, 3):
            raise ValueError(
                f"Object positions from frame {first} of the scene must have shape "
                f"({n_frames}, K, 3) for {n_frames} frame(s); got {object_frames.shape}."
            )
        if self._objects is not None and object_frames.shape[1] != self._objects.n_objects:
            raise ValueError(
                f"Frame {first} has {object_frames.shape[1]} object(s), but the scene started "
                f"with {self._objects.n_objects}; call reset() for a new scene."
            )
        infinite = np.isinf(object_frames).any(axis=(1, 2))
        if infinite.any():
            raise ValueError(
                f"Frame {first + int(np.argmax(infinite))} of the scene has an object position "
                "that is inf; mark an object that was not seen with NaN."
            )
        return object_frames


def _one_frame(frame, index):
    """A single frame as a batch of one, or a TypeError naming it."""
    if isinstance(frame, (str, bytes)):
        raise TypeError(f"Frame {index} of the scene must be numbers, got the string {frame!r}.")
    return np.asarray(frame)[np.newaxis]


class _ActorEvidence:
    """The actor path of a stream: its labelling layer's evidence accumulated frame by frame."""

    def __init__(self, actor, context):
        steps = getattr(actor, "steps", None)
        label = steps[-1][1] if steps else None
        if label is None or not hasattr(label, "frame_scores"):
            raise TypeError(
                f"ActorObjectStream needs an actor whose labelling layer scores every frame "
                f"(frame_scores, e.g. the default make_action_pipeline(), "
                f"variant='likelihood'); got {_describe(actor)}. Its decision would need the "
                "whole scene again at every frame; use ActorObjectClassifier.predict on the "
                "scene, or an actor with per-frame evidence."
            )
        self._front = CausalFrontEnd(Pipeline(steps[:-1]), context)
        self._label = label
        self.max_coordinate = self._front.max_coordinate
        self.reset()

    def reset(self):
        self._stream = self._front.stream()
        self._sum = np.zeros(len(self._label.classes_))
        self._count = 0

    def update(self, frames):
        """The actor's class probabilities after each of the new (checked) frames."""
        outputs, observed, state = self._stream.outputs(frames)
        scores = np.zeros((len(frames), len(self._sum)))
        evidence = np.zeros(len(frames), dtype=bool)
        if outputs is not None:
            scores[observed], evidence[observed] = self._label.frame_scores(outputs)
        self._stream.commit(state)
        sums = self._sum + np.cumsum(scores, axis=0)
        counts = self._count + np.cumsum(evidence)
        self._sum, self._count = sums[-1], int(counts[-1])
        # The class scores of the frames so far: their mean frame score, as offline.
        return self._label.proba_from_scores(sums / np.maximum(counts, 1)[:, None])


def _describe(actor):
    steps = getattr(actor, "steps", None)
    if steps:
        return f"a pipeline ending in {type(steps[-1][1]).__name__}"
    return type(actor).__name__


class _ObjectEvidence:
    """The object path of a stream: relations, pooled descriptors and the decision so far."""

    def __init__(self, classifier, layout, n_objects):
        self._classifier = classifier
        self.n_objects = n_objects
        self._relations = RunningRelations(layout, classifier.hands, n_objects)
        self._map = classifier.object_map_.prepared()
        n_units = classifier.object_map_.n_units_
        self._scaled = [_GrowingRows(classifier.relation_scaler_.n_features_in_)
                        for _ in range(n_objects)]  # fmt: skip
        self._activity = [_GrowingRows(n_units) for _ in range(n_objects)]
        self._peaks = np.full((n_objects, n_units), -np.inf)
        self._closest = np.full(n_objects, np.inf)
        self._moved = np.full(n_objects, -np.inf)

    def update(self, skeleton_frames, object_frames):
        """Best object and the object path's action log-probabilities after each new frame."""
        relations, frame, candidate = self._relations.update(skeleton_frames, object_frames)
        descriptors = None
        if len(relations):
            scaled, activity = self._classifier._frame_features(relations, self._map)
            pooled = [
                self._pooled_so_far(k, rows, scaled[rows], activity[rows], relations[rows])
                for k in np.unique(candidate)
                for rows in [np.flatnonzero(candidate == k)]
            ]
            descriptors = np.empty((len(relations), pooled[0][1].shape[1]))
            for rows, values in pooled:
                descriptors[rows] = values
        return self._classifier._object_decision(
            descriptors, frame, candidate, len(skeleton_frames)
        )

    def _pooled_so_far(self, k, rows, scaled, activity, relations):
        """Descriptors of candidate ``k`` after each of its new frames (in time order)."""
        n_before = len(self._scaled[k])
        self._scaled[k].extend(scaled)
        self._activity[k].extend(activity)
        peaks = np.maximum(self._peaks[k], np.maximum.accumulate(activity, axis=0))
        closest = np.minimum(self._closest[k], np.minimum.accumulate(relations[:, DISTANCE]))
        moved = np.maximum(
            self._moved[k],
            np.maximum.accumulate(np.linalg.norm(relations[:, DISPLACEMENT], axis=1)),
        )
        self._peaks[k], self._closest[k], self._moved[k] = peaks[-1], closest[-1], moved[-1]
        lengths = n_before + np.arange(1, len(rows) + 1)
        return rows, self._classifier._pooled(
            self._scaled[k].rows, self._activity[k].rows, np.zeros_like(lengths), lengths,
            (peaks, closest, moved),
        )  # fmt: skip


class _GrowingRows:
    """Rows appended at amortised constant cost (the capacity doubles)."""

    def __init__(self, width):
        self._data = np.empty((_FIRST_CAPACITY, width))
        self._n = 0

    def __len__(self):
        return self._n

    def extend(self, rows):
        needed = self._n + len(rows)
        if needed > len(self._data):
            grown = np.empty((max(needed, 2 * len(self._data)), self._data.shape[1]))
            grown[: self._n] = self._data[: self._n]
            self._data = grown
        self._data[self._n : needed] = rows
        self._n = needed

    @property
    def rows(self):
        return self._data[: self._n]
