"""The hybrid actor + object architecture: what was done, and to which object."""

from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin, clone
from sklearn.dummy import DummyClassifier
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.utils import check_random_state
from sklearn.utils.validation import check_is_fitted

from ..features import TemporalPyramid
from ..maps import SOMTransformer
from ..skeleton import SkeletonLayout, get_layout
from ..utils import SequenceBatch
from ..utils._search_space import Float, Int
from ..utils._sklearn_compat import HasMethods, Interval, _fit_context
from ._relations import DISPLACEMENT, DISTANCE, candidate_relations
from ._scenes import check_scenes
from ._stream import ActorObjectStream

__all__ = ["ActorObjectClassifier"]

NO_OBJECT = -1
# Floor of the probabilities whose logarithms are fused, so that one path's
# certainty cannot veto the other's completely.
_PROBABILITY_FLOOR = 1e-6
# The pools of a candidate's frames: its map activity's means over the whole and each half,
# and the pyramid of its relations (pure functions of the frames: never fitted).
_ACTIVITY_MEANS = TemporalPyramid(levels=2, velocity=False)
_RELATION_PYRAMID = TemporalPyramid(levels=2)


def _check_targets(y, objects):
    """Action labels and object indices from ``y`` of shape (n, 2), checked per scene."""
    y = np.asarray(y)
    if y.ndim != 2 or y.shape[1] != 2:
        raise ValueError(
            f"y has shape {y.shape}; ActorObjectClassifier needs (n_scenes, 2): the action "
            "and the index of the object acted on (-1 for none) of every scene."
        )
    if y.shape[0] != len(objects):
        raise ValueError(f"y has {y.shape[0]} rows but X has {len(objects)} scenes.")
    actions, targets = y[:, 0], y[:, 1]
    try:
        target_index = targets.astype(np.int64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"The object column of y must hold integers: {exc}") from exc
    if not np.array_equal(target_index, targets.astype(np.float64)):
        raise ValueError("The object column of y must hold integers (-1 for no object).")
    for i, (k, track) in enumerate(zip(target_index, objects, strict=True)):
        if not NO_OBJECT <= k < track.shape[1]:
            raise ValueError(
                f"Scene {i}: the object acted on is {k}, but the scene has "
                f"{track.shape[1]} object(s); give an index in 0..K-1, or -1 for none."
            )
        if k >= 0 and np.isnan(track[:, k]).all():
            raise ValueError(f"Scene {i}: the object acted on ({k}) is never seen (all NaN).")
    return actions, target_index


def _log_softmax(scores):
    shifted = scores - scores.max(axis=1, keepdims=True)
    return shifted - np.log(np.exp(shifted).sum(axis=1, keepdims=True))


def _best_per_scene(values, scene, n_scenes):
    """Per scene, the index of its candidate with the largest value (-1 for none)."""
    order = np.lexsort((values, scene))
    sorted_scene = scene[order]
    last = np.append(sorted_scene[1:] != sorted_scene[:-1], True)
    best = np.full(n_scenes, -1, dtype=np.int64)
    best[sorted_scene[last]] = order[last]
    return best


def _within_scene(descriptors, scene):
    """Descriptors next to their gaps to the smallest and largest of their scene.

    Which object was acted on is a comparison between the objects of a scene:
    the one that came closest, or moved most, whatever the others did.
    """
    n_scenes = scene.max() + 1
    lowest = np.full((n_scenes, descriptors.shape[1]), np.inf)
    highest = np.full((n_scenes, descriptors.shape[1]), -np.inf)
    np.minimum.at(lowest, scene, descriptors)
    np.maximum.at(highest, scene, descriptors)
    return np.hstack([descriptors, descriptors - lowest[scene], descriptors - highest[scene]])


def _accuracy_of(column, name, what):
    """The method ``name``: the accuracy of one column of ``y`` (action or object).

    Both scores are one computation with one docstring but for ``what``.
    """

    def accuracy(self, X, y):
        return self._accuracies(X, y)[column]

    accuracy.__name__ = name
    accuracy.__qualname__ = f"ActorObjectClassifier.{name}"
    accuracy.__doc__ = f"""Accuracy of {what}.

    Parameters
    ----------
    X : list of (skeleton, objects) pairs
    y : array-like of shape (n_scenes, 2)

    Returns
    -------
    accuracy : float
    """
    return accuracy


class ActorObjectClassifier(ClassifierMixin, BaseEstimator):
    """Recognise an action and the object it acts on, from the actor and the objects.

    The hybrid architecture of Gharaee et al. (2017), "Online recognition of
    actions involving objects": two paths work side by side on a scene
    (see :class:`~sksom.objects.Scene`).

    - The **actor path** is any classifier of skeleton sequences, by default
      the SOM hierarchy of :func:`~sksom.pipelines.make_action_pipeline`. It
      sees the skeletons only.
    - The **object path** relates every object to the acting hand frame by
      frame (:func:`~sksom.objects.hand_object_relations`: offset, distance,
      the object's and the hand's motion, the object's displacement). The
      standardised relation frames of all objects train a self-organizing
      map (``object_n_rows × object_n_columns``, batch training). Each object is
      described by its activity on the map pooled over time (means over the
      whole scene and each half, and the peak), the temporal pyramid of its
      relations, its closest approach to the hand and its largest
      displacement. An *identifier* (logistic regression on the peak
      activity, approach and displacement, each also as its gap to the
      smallest and largest in the scene) gives every object the probability
      of being the one acted on: the object that moved with the hand, or
      that the hand reached, wins over objects that merely lay near its
      path. An *action regression* on the best object's descriptor gives the
      object actions' probabilities.

    The object path's action probabilities are those of the action
    regression times ``q``, the best object's probability of being acted
    on, and ``(1 - q)`` shared by the actions that acted on no object in the
    training scenes (manner actions such as a wave). The action is the class
    with the largest ``log p_actor + object_weight * log p_object``. The
    object is the object path's best one, or -1 when the action acted on no
    object in training or the scene has no object seen.

    The estimator takes scenes, not a feature table, so it is used on its
    own (the actor may be any Pipeline); it works with sklearn's splitters
    and ``cross_val_score``, and with :class:`~sksom.model_selection.OptunaSearchCV`
    (its search space and the actor's are collected). For online use,
    :meth:`predict_stream` gives the decision after every frame.

    Parameters
    ----------
    actor : classifier, default=None
        Classifier of skeleton sequences (fitted on a clone). Its
        ``predict_proba`` is used if it has one, else a softmax of its
        ``decision_function``, else its hard predictions. None for
        ``make_action_pipeline(layout=layout, random_state=...)``.
    layout : str or SkeletonLayout, default="msr_action3d"
        Layout of the skeletons.
    hands : tuple of str, default=("left_hand", "right_hand")
        Joints that can act on objects.
    object_n_rows, object_n_columns : int, default=8
        Grid size of the object path's map.
    object_n_epochs : int, default=10
        Batch-training epochs of that map.
    object_weight : float, default=1.0
        Weight of the object path in the action decision; 0 leaves the
        action to the actor path alone.
    C : float, default=1.0
        Inverse regularisation of the object path's two logistic regressions
        (the identifier and the action regression).
    random_state : int, RandomState instance or None, default=None
        Seeds the actor path (when built by default), the map and the
        regressions.

    Attributes
    ----------
    actor_ : classifier
        The fitted actor path.
    relation_scaler_ : StandardScaler
        Standardisation of the relation frames.
    object_map_ : SOMTransformer
        The object path's map.
    object_identifier_ : Pipeline
        Standardisation and logistic regression: the probability that an
        object is the one acted on.
    object_action_ : Pipeline
        Standardisation and logistic regression: the action from the
        acted-on object's descriptor (object actions only; a
        ``DummyClassifier`` when the training scenes have one such action).
    objectless_actions_ : ndarray
        Actions that acted on no object in most of their training scenes.
    classes_ : list of two ndarray
        The action classes and the object indices seen in ``y`` (-1 included
        when present), as sklearn's multi-output classifiers give them.

    See Also
    --------
    sksom.datasets.make_object_actions : Generated scenes to try it on.

    Examples
    --------
    >>> from sksom.datasets import make_object_actions
    >>> from sksom.objects import ActorObjectClassifier
    >>> from sksom.pipelines import make_svm_baseline
    >>> X, Y = make_object_actions(n_subjects=3, n_repetitions=2, random_state=0,
    ...                            return_X_y=True)
    >>> clf = ActorObjectClassifier(make_svm_baseline(), object_n_rows=5, object_n_columns=5,
    ...                             random_state=0).fit(X, Y)
    >>> clf.predict(X[:2]).shape
    (2, 2)
    >>> bool(clf.object_score(X, Y) > 0.9)
    True
    """

    _parameter_constraints = {
        "actor": [HasMethods(["fit", "predict"]), None],
        "layout": [str, SkeletonLayout],
        "hands": [tuple, list],
        "object_n_rows": [Interval(Integral, 1, None, closed="left")],
        "object_n_columns": [Interval(Integral, 1, None, closed="left")],
        "object_n_epochs": [Interval(Integral, 1, None, closed="left")],
        "object_weight": [Interval(Real, 0, None, closed="left")],
        "C": [Interval(Real, 0, None, closed="neither")],
        "random_state": ["random_state"],
    }

    def __init__(
        self,
        actor=None,
        *,
        layout="msr_action3d",
        hands=("left_hand", "right_hand"),
        object_n_rows=8,
        object_n_columns=8,
        object_n_epochs=10,
        object_weight=1.0,
        C=1.0,
        random_state=None,
    ):
        self.actor = actor
        self.layout = layout
        self.hands = hands
        self.object_n_rows = object_n_rows
        self.object_n_columns = object_n_columns
        self.object_n_epochs = object_n_epochs
        self.object_weight = object_weight
        self.C = C
        self.random_state = random_state

    def _search_space(self):
        return {
            "object_n_rows": Int(4, 12),
            "object_n_columns": Int(4, 12),
            "object_weight": Float(0.1, 10.0, log=True),
            "C": Float(1e-2, 1e2, log=True),
        }

    # -- fitting -------------------------------------------------------------

    @_fit_context(prefer_skip_nested_validation=False)
    def fit(self, X, y):
        """Fit both paths on training scenes.

        Parameters
        ----------
        X : list of (skeleton, objects) pairs
            Training scenes.
        y : array-like of shape (n_scenes, 2)
            Per scene the action and the index of the object acted on (-1
            for none), e.g. ``data.action_object`` of
            :func:`~sksom.datasets.make_object_actions`.

        Returns
        -------
        self : ActorObjectClassifier
        """
        skeletons, objects = self._check_scenes(X)
        actions, targets = _check_targets(y, objects)
        rng = check_random_state(self.random_state)
        seeds = rng.randint(np.iinfo(np.int32).max, size=4)
        self.classes_ = [np.unique(actions), np.unique(targets)]
        objectless = [np.mean(targets[actions == a] == NO_OBJECT) > 0.5 for a in self.classes_[0]]
        self.objectless_actions_ = self.classes_[0][np.asarray(objectless, dtype=bool)]
        self.actor_ = self._make_actor(seeds[0]).fit(skeletons, actions)
        candidates = candidate_relations(skeletons, objects, self.layout, self.hands)
        # Every object seen is an example: acted on, or not (all objects of a
        # scene with no object acted on are negatives).
        is_target = candidates.object == targets[candidates.scene]
        if np.unique(is_target).size < 2:
            raise ValueError(
                "Fitting needs scenes with an object acted on and at least one other object, "
                "to learn to tell them apart."
            )
        descriptors = self._fit_descriptors(candidates, seeds[1])
        self.object_identifier_ = self._make_regression(seeds[2]).fit(
            self._identity(descriptors, candidates.scene), is_target
        )
        object_actions = actions[candidates.scene[is_target]]
        # With a single action on objects there is nothing to regress.
        self.object_action_ = (
            self._make_regression(seeds[3])
            if np.unique(object_actions).size > 1
            else DummyClassifier(strategy="prior")
        ).fit(descriptors[is_target], object_actions)
        return self

    def _check_scenes(self, X):
        return check_scenes(X, n_joints=get_layout(self.layout).n_joints)

    def _make_actor(self, seed):
        if self.actor is not None:
            return clone(self.actor)
        from ..pipelines import make_action_pipeline

        return make_action_pipeline(layout=self.layout, random_state=seed)

    def _make_regression(self, seed):
        return make_pipeline(
            StandardScaler(), LogisticRegression(C=self.C, max_iter=2000, random_state=seed)
        )

    def _fit_descriptors(self, candidates, seed):
        self.relation_scaler_ = StandardScaler().fit(candidates.relations.frames)
        self.object_map_ = SOMTransformer(
            self.object_n_rows,
            self.object_n_columns,
            algorithm="batch",
            init="pca",
            n_epochs=self.object_n_epochs,
            output="activation",
            random_state=seed,
        ).fit(self.relation_scaler_.transform(candidates.relations.frames))
        return self._descriptors(candidates)

    def _descriptors(self, candidates):
        """What happened between each candidate and the hand, as one vector.

        The candidate's map activity pooled over time (means over the whole
        scene and its halves), the temporal pyramid of its standardised
        relations, then its peak activity on the map, its closest approach to
        the hand and its largest displacement: the last
        :meth:`_n_identity_features` columns are what the identifier compares.
        """
        relations = candidates.relations
        starts = relations.offsets[:-1]
        scaled, activity = self._frame_features(relations.frames)
        peaks = np.maximum.reduceat(activity, starts, axis=0)
        closest = np.minimum.reduceat(relations.frames[:, DISTANCE], starts)
        moved = np.maximum.reduceat(
            np.linalg.norm(relations.frames[:, DISPLACEMENT], axis=1), starts
        )
        return self._pooled(scaled, activity, starts, relations.lengths, (peaks, closest, moved))

    def _frame_features(self, relations, object_map=None):
        """Standardised relation frames and their activity on the object map.

        ``object_map``: the map's prepared form, for a caller that calls this
        for every frame (the stream); the frames are then not validated again.
        """
        scaled = self.relation_scaler_.transform(relations)
        if object_map is None:
            return scaled, self.object_map_.transform(scaled)
        table = SequenceBatch(scaled, np.array([0, len(scaled)]), "table")
        return scaled, object_map.transform_last(table, len(scaled)).frames

    @staticmethod
    def _pooled(scaled, activity, starts, lengths, extremes):
        """Descriptors of the windows ``[start, start + length)`` of the frames' features.

        ``extremes`` holds every window's peak activity, closest approach and
        largest displacement (running over the frames, or over the whole).
        """
        means = _ACTIVITY_MEANS.encode_windows(activity, starts, lengths)
        pyramid = _RELATION_PYRAMID.encode_windows(scaled, starts, lengths)
        return np.column_stack([means, pyramid, *extremes])

    def _n_identity_features(self):
        return self.object_map_.n_units_ + 2

    def _identity(self, descriptors, scene):
        """The identifier's input: peak activity, approach and displacement, compared
        within the scene."""
        return _within_scene(descriptors[:, -self._n_identity_features() :], scene)

    # -- prediction ----------------------------------------------------------

    def _object_path(self, skeletons, objects):
        """The object path's decision on every scene.

        Returns the index (in its scene) of the object most likely acted on,
        -1 for scenes with no object seen, and the log-probabilities
        ``(n_scenes, n_actions)`` of the actions: an object action in
        proportion to the chance ``q`` that the best object was acted on
        times the action regression's probability, an objectless action
        sharing ``1 - q``.
        """
        candidates = candidate_relations(skeletons, objects, self.layout, self.hands)
        descriptors = self._descriptors(candidates) if len(candidates.scene) else None
        return self._object_decision(
            descriptors, candidates.scene, candidates.object, len(skeletons)
        )

    def _object_decision(self, descriptors, scene, candidate, n_scenes):
        """The object path's decision from the descriptors of the candidates of every scene."""
        actions = self.classes_[0]
        best = np.full(n_scenes, -1, dtype=np.int64)
        acted_on = np.zeros(n_scenes)
        action_proba = np.zeros((n_scenes, len(actions)))
        if len(scene):
            chance = self.object_identifier_.predict_proba(self._identity(descriptors, scene))[:, 1]
            winner = _best_per_scene(chance, scene, n_scenes)
            seen = winner >= 0
            best[seen] = candidate[winner[seen]]
            acted_on[seen] = chance[winner[seen]]
            columns = np.searchsorted(actions, self.object_action_.classes_)
            action_proba[np.ix_(seen, columns)] = self.object_action_.predict_proba(
                descriptors[winner[seen]]
            )
        objectless = np.isin(actions, self.objectless_actions_)
        if objectless.any():
            action_proba *= acted_on[:, None]
            action_proba[:, objectless] += (1.0 - acted_on)[:, None] / objectless.sum()
        else:
            # Nothing to choose but object actions: a scene without objects is undecided.
            action_proba[best < 0] = 1.0
        return best, np.log(np.maximum(action_proba, _PROBABILITY_FLOOR))

    def _actor_log_proba(self, skeletons):
        actor = self.actor_
        if hasattr(actor, "predict_proba"):
            proba = actor.predict_proba(skeletons)
        elif hasattr(actor, "decision_function"):
            scores = actor.decision_function(skeletons)
            scores = np.column_stack([-scores, scores]) if scores.ndim == 1 else scores
            proba = np.exp(_log_softmax(scores))
        else:
            predicted = actor.predict(skeletons)
            proba = (predicted[:, None] == actor.classes_[None, :]).astype(np.float64)
        return self._action_log_proba(proba)

    def _action_log_proba(self, actor_proba):
        """The actor's probabilities ``(n, n_actor_classes)`` as log-probabilities of all
        actions (floored: an action the actor never saw is not ruled out)."""
        log_proba = np.full((len(actor_proba), len(self.classes_[0])), np.log(_PROBABILITY_FLOOR))
        log_proba[:, np.searchsorted(self.classes_[0], self.actor_.classes_)] = np.log(
            np.maximum(actor_proba, _PROBABILITY_FLOOR)
        )
        return log_proba

    def _decisions(self, actor_log_proba, best, object_log_proba):
        """Action and object of every scene from both paths' evidence."""
        fused = actor_log_proba + self.object_weight * object_log_proba
        actions = self.classes_[0][np.argmax(fused, axis=1)]
        target = np.where(np.isin(actions, self.objectless_actions_), NO_OBJECT, best)
        dtype = actions.dtype if actions.dtype.kind in "iu" else object
        return np.column_stack([actions.astype(dtype), target.astype(dtype)])

    def predict(self, X):
        """The action and the index of the object acted on, for every scene.

        Parameters
        ----------
        X : list of (skeleton, objects) pairs
            Scenes.

        Returns
        -------
        y : ndarray of shape (n_scenes, 2)
            Column 0 the action, column 1 the object index (-1 for none).
        """
        check_is_fitted(self)
        skeletons, objects = self._check_scenes(X)
        best, object_log_proba = self._object_path(skeletons, objects)
        return self._decisions(self._actor_log_proba(skeletons), best, object_log_proba)

    def predict_stream(self, scene, *, min_frames=3, context=40):
        """Classify a recorded scene online: the decision after every frame.

        The decisions of :class:`ActorObjectStream` fed the scene frame by
        frame, computed in one call: causal (the decision after frame ``t``
        depends on frames up to ``t`` only) and at a constant cost per frame.
        They are not :meth:`predict` on every prefix, which smooths,
        interpolates, turns the body frame and assigns the acting hand with
        all frames of the prefix (``docs/objects.md`` measures the
        difference). The actor needs per-frame evidence (the default actor,
        see :class:`ActorObjectStream`).

        Parameters
        ----------
        scene : (skeleton, objects) pair
            The frames observed so far.
        min_frames : int, default=3
            Frames of the first decision returned.
        context : int, default=40
            Frames of the trailing window the actor's preprocessing sees.

        Returns
        -------
        y : ndarray of shape (T - min_frames + 1, 2)
            Row ``t - min_frames``: action and object after frame ``t``.

        Raises
        ------
        TypeError
            If the actor has no per-frame evidence.
        """
        check_is_fitted(self)
        skeletons, objects = self._check_scenes([scene])
        n_frames = len(skeletons[0])
        if not 1 <= min_frames <= n_frames:
            raise ValueError(
                f"min_frames={min_frames}, but the scene has {n_frames} frames; "
                "give 1 <= min_frames <= n_frames."
            )
        stream = ActorObjectStream(self, min_frames=min_frames, context=context)
        return stream.update_many(skeletons[0], objects[0])[min_frames - 1 :]

    # -- scores --------------------------------------------------------------

    def _accuracies(self, X, y):
        predicted = self.predict(X)
        _, objects = self._check_scenes(X)
        actions, targets = _check_targets(y, objects)
        return (
            float(np.mean(predicted[:, 0] == actions)),
            float(np.mean(predicted[:, 1].astype(np.int64) == targets)),
        )

    action_score = _accuracy_of(0, "action_score", "the action (column 0 of ``y``)")
    object_score = _accuracy_of(
        1, "object_score", "the object acted on (column 1 of ``y``; -1 must be predicted as -1)"
    )

    def score(self, X, y, sample_weight=None):
        """Mean of the action accuracy and the object accuracy.

        Parameters
        ----------
        X : list of (skeleton, objects) pairs
        y : array-like of shape (n_scenes, 2)
        sample_weight : None
            Not supported; present for API consistency.

        Returns
        -------
        score : float
            ``(action_score + object_score) / 2``; both parts are available
            as :meth:`action_score` and :meth:`object_score`.
        """
        if sample_weight is not None:
            raise ValueError("ActorObjectClassifier.score does not support sample_weight.")
        return float(np.mean(self._accuracies(X, y)))

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.two_d_array = False
        tags.input_tags.allow_nan = True
        tags.target_tags.multi_output = True
        tags.target_tags.single_output = False
        tags.classifier_tags.multi_class = True
        return tags
