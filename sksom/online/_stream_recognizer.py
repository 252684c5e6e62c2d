"""A recognizer that segments real streams: background model, window head, decoder."""

import copy
from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator
from sklearn.decomposition import PCA
from sklearn.pipeline import Pipeline
from sklearn.utils import Bunch, check_random_state
from sklearn.utils.validation import check_is_fitted, column_or_1d

from ..datasets import REALISTIC_GAP_SECONDS, make_action_stream, reorder_actions
from ..maps import GrowingGridTransformer, SOMTransformer
from ..pipelines import make_action_pipeline, make_moving_pose_baseline, make_preprocessing
from ..preprocessing import (
    FrameWise,
    LostTrackingInterpolator,
)
from ..utils._sklearn_compat import Interval, StrOptions
from ..utils._threads import FEW_FRAMES, single_threaded
from ..utils._validation import checked_frame, checked_frames
from ._decoder import DurationViterbi
from ._evidence import FrameNeighbours, MapEvidence, MapVotes, WindowEvidence
from ._frontend import CausalFrontEnd
from ._segmenter import LabelSegmenter, runs

__all__ = ["DECODERS", "StreamRecognizer", "make_stream_front_end"]

DECODERS = ("hsmm", "hmm", "change")
"""The decoders of :class:`StreamRecognizer` (its ``decoder``)."""
HEADS = ("map_votes", "map", "window", "neighbours")
"""The evidence heads of :class:`StreamRecognizer` (its ``head``)."""
FIRST_MAPS = ("som", "growing_grid")

# Principal components of the frames the neighbours head searches in: the 180 moving-pose
# features searched among 15,000 training frames cost 1-2 ms a frame, 80 components half
# of it, for nearly the same segmentation (docs/online.md).
_SEARCH_COMPONENTS = 80
# Pseudo-frames added to every unit of every class's distribution (the map head), as in
# MapLikelihoodClassifier's default: a unit a class never visited does not rule it out.
_UNIT_PSEUDO_FRAMES = 1e-3
# The trailing windows (frames) of each head when scales=None: the map head's chosen by
# leave-one-person-out on PRECOG's training persons, the window head's on MSR-Action3D's
# training subjects (docs/online.md).
_HEAD_SCALES = {
    "map": (3, 9, 27, 81), "window": (5, 15, 45), "neighbours": (1,), "map_votes": (1,),
}  # fmt: skip
# The map-votes head's map when n_units="auto": a unit for every this many training frames
# (chosen by leave-one-person-out on PRECOG's training persons, docs/online.md).
_FRAMES_PER_UNIT = 3
# Votes the map-votes head's pooled unit counts are scaled to: those of the neighbours head.
_UNIT_VOTES = 10
# The SOM of the map-votes head ends with a radius of a third of a grid step: close to a
# vector quantiser, so that neighbouring units keep apart the postures they win.
_CODEBOOK_SIGMA_FINAL = 0.3
# Training streams are cut into streams of about this many actions.
_ACTIONS_PER_STREAM = 20
# The head is fitted on every n-th frame of the training streams: neighbouring frames'
# windows nearly coincide, and a third of them fit as well in a third of the time.
_FRAME_STRIDE = 3


# Missing joints of the stream front end's training sequences and of its closed gaps are
# filled linearly: inside PRECOG's training persons (one half trained, the other's recordings
# run, seeds 0 and 1), segment F1 0.401 against 0.367 for the offline default's cubic with
# 30 % of the joints missing, 0.520 and 0.521 with 10 %
# (benchmarks/pose_estimators.py --part stream_filling).
STREAM_FILL_METHOD = "linear"


def _up_to_first_map(pipeline):
    """The steps of an action pipeline up to its first map (named ``first``), activity out."""
    names = [name for name, _ in pipeline.steps]
    if "first" not in names:
        raise ValueError(
            f"head='map' needs a pipeline with a first map named 'first' (steps: {names}), "
            "e.g. make_action_pipeline() or make_action_pipeline(first='growing_grid')."
        )
    front = pipeline[: names.index("first") + 1]
    if getattr(front.steps[-1][1], "output", "activation") != "activation":
        front = copy.deepcopy(front)
        front.steps[-1][1].set_params(output="activation")
    return front


def make_stream_front_end(
    kind="map",
    *,
    layout="msr_action3d",
    first_n_rows=25,
    first_n_columns=25,
    n_components=20,
    random_state=None,
):
    """The front ends measured for the stream heads.

    ``kind="map"`` (for ``head="window"``): the thesis's preprocessing (ego
    frame per window, link scaling, positions, velocities and
    accelerations), a SOM of postures whose winners' prototypes are
    projected on their first ``n_components`` principal components -- the
    hierarchy up to its ordered vectors. ``kind="moving_pose"`` (for
    ``head="neighbours"``): lost frames filled, link scaling and the moving
    pose (:class:`~sksom.preprocessing.MovingPoseDescriptor`: the pose
    centred on the hip with its velocity and acceleration, each scaled to
    unit norm), flattened: the steps of
    :func:`~sksom.pipelines.make_moving_pose_baseline` before its vote, its
    lost joints filled linearly. Spelled out here so that the stream
    recognizer does not change when the offline defaults of
    :func:`~sksom.pipelines.make_action_pipeline` do. Fitted without labels.

    Parameters
    ----------
    kind : {"map", "moving_pose"}, default="map"
        Which front end, see above.
    layout : str or SkeletonLayout, default="msr_action3d"
        Layout of the skeletons (given to the first step; the later ones
        read it from the frames).
    first_n_rows, first_n_columns : int, default=25
        Grid size of the SOM of postures (step ``first``, ``kind="map"``).
    n_components : int, default=20
        Principal components of its prototypes (step ``project``).
    random_state : int, RandomState instance or None, default=None
        Seeds the map and the projection.

    Returns
    -------
    pipeline : sklearn.pipeline.Pipeline
    """
    if kind == "moving_pose":
        # The Moving Pose baseline's steps without its vote, its lost joints filled as the
        # stream re-fills them.
        front_end = make_moving_pose_baseline(layout=layout)[:-1]
        return front_end.set_params(clean__method=STREAM_FILL_METHOD)
    if kind != "map":
        raise ValueError(f"kind must be 'map' or 'moving_pose', got {kind!r}.")
    steps = make_preprocessing(
        layout=layout, ego="thesis", per_sequence=True, dynamics=(0, 1, 2), standardize=False
    )
    first = SOMTransformer(first_n_rows, first_n_columns, algorithm="batch", n_epochs=10,
                           init="pca", output="prototype", random_state=random_state)  # fmt: skip
    projection = FrameWise(PCA(n_components=n_components, random_state=random_state))
    return Pipeline([*steps, ("first", first), ("project", projection)])


class StreamRecognizer(BaseEstimator):
    """Recognise and segment actions in a continuous stream, saying "no action" between them.

    Each frame goes through a causal front end (lost tracking held, the
    preprocessing on the trailing ``context`` frames; see ``docs/online.md``
    and :func:`make_stream_front_end`), then:

    1. **Evidence** (:mod:`~sksom.online._evidence`) for the actions and the
       background: ``head="map"``, the first self-organizing map
       of the hierarchy: every frame's map activity is a soft assignment to
       the units, every class and the background a distribution over them
       (as :class:`~sksom.hierarchy.MapLikelihoodClassifier` has it offline),
       and the means of the frames' log likelihoods over trailing windows of
       ``scales`` frames go through a multinomial logistic regression;
       ``head="map_votes"`` (default), a self-organizing map of the
       training-stream frames' moving-pose features (``first``, ``n_units``)
       whose units count the classes of the training frames they win, a
       frame's evidence the counts of its ``n_best_units`` best units;
       ``head="neighbours"``, the votes of the ``n_neighbors`` nearest
       training-stream frames in the same features (no map; with
       ``evidence_weight=0.3, duration_fraction=0.5``, its own settings);
       ``head="window"``, a multinomial logistic regression on the front
       end's outputs sampled at ``points`` frames over each trailing window.
    2. **Decoder.** ``"hsmm"``: fixed-lag Viterbi over an explicit-duration
       HMM of the classes (:mod:`~sksom.online._decoder`), each class lasting
       at least ``duration_fraction`` times the 10th percentile of its
       training durations; ``"hmm"``: the same with no minimum duration;
       ``"change"``: a change rule on the frame-wise most likely class (a
       label opens a segment once it has lasted ``min_segment_length``
       frames, dated back to its first frame). With ``n_phases > 1`` every
       action is a left-to-right chain of phases (its first, middle and last
       third for 3), each with its own evidence and durations, so that the
       order of the postures within an action counts, not only which they are.

    :meth:`fit` learns everything from annotated recordings (their real
    gaps are the background) and/or cut-out actions, which it joins into
    training streams (``make_action_stream(idle="realistic")``, so about
    half of their frames are transitions between actions); it fits the
    front end's pipeline on the actions unless one is given, the head on
    every third frame of the streams (each frame labelled with its true
    class, ``unknown_label`` in gaps), and the decoder's class durations
    from the streams' true segments, with transitions that learn no order
    of the actions (:meth:`fit`).

    **Causality.** The label a decoder gives frame ``t`` is final at frame
    ``t + lag`` and depends on frames up to ``t + lag`` only (``"change"``:
    at ``t + min_segment_length - 1``, as segments are dated back). :meth:`update`
    returns the label shown *now*, at the newest frame (the end of the best
    path so far, with the evidence weighted by ``shown_evidence_weight``; it
    depends on frames up to ``t`` only); :attr:`segments_` and
    :func:`segment` give the final labels. Feeding a stream frame by frame,
    in chunks or at once gives the same shown labels and segments.

    Parameters
    ----------
    pipeline : sklearn.pipeline.Pipeline or None, default=None
        A fitted pipeline whose steps up to its first map (and any projection
        after it, up to an encoder if it has one) are the front end: an
        action pipeline, or a front end of :func:`make_stream_front_end`.
        ``head="map"``: an action pipeline with a first map named ``first``
        (a SOM or a growing grid, e.g. ``make_action_pipeline(first=
        "growing_grid")``), whose steps up to that map, with activity output,
        are the front end. None: :meth:`fit` fits ``make_action_pipeline()``
        on the training actions (``head="map"``),
        ``make_stream_front_end("moving_pose")`` (``"map_votes"``,
        ``"neighbours"``) or
        ``make_stream_front_end("map")`` (``"window"``).
    decoder : {"hsmm", "hmm", "change"}, default="hsmm"
    lag : int, default=15
        Frames after which a label is final (1 s at 15 fps), ``"hsmm"`` and
        ``"hmm"``.
    evidence_weight : float, default=0.5
        Weight of each frame's log posterior in the decoder of the final
        labels (consecutive frames' windows overlap, so their evidence is not
        independent). The default and ``duration_fraction``'s are the map-votes
        head's, chosen on the training subjects of MSR-Action3D and PRECOG
        (docs/online.md); the neighbours head's are 0.3 and 0.5 (and 0.7 for
        ``shown_evidence_weight``).
    shown_evidence_weight : float, default=1.5
        Weight of each frame's log posterior in the decoder of the label
        shown at the moment (``"hsmm"`` and ``"hmm"``): the same model decoded
        a second time, to the newest frame, trusting each frame more because
        no later frame will confirm it before it is shown. It changes what
        :meth:`update` returns, never the final labels and segments.
    duration_fraction : float, default=1.0
        Fraction of the 10th percentile of each class's training durations
        that the ``"hsmm"`` decoder makes its minimum duration.
    min_segment_length : int, default=5
        Frames a new label must persist, ``"change"`` only.
    n_phases : int, default=1
        Phases of every action, in time order: the head learns a class for
        each phase of each action (a training frame's phase its share of
        its action's frames), and the decoder passes through an action's
        phases in order. 1: an action is one class.
    head : {"map_votes", "neighbours", "map", "window"}, default="map_votes"
        The evidence, see above: the class counts of the best-matching units
        of a map of the training-stream frames, the votes of the nearest
        training-stream frames, the first map's class distributions over trailing
        windows, or a logistic regression on windows of map outputs.
    n_neighbors : int, default=10
        Voting training frames, ``head="neighbours"``.
    first : {"som", "growing_grid"}, default="som"
        The map of ``head="map_votes"``: a square
        :class:`~sksom.maps.SOMTransformer` (batch training, ending close to
        a vector quantiser) or a :class:`~sksom.maps.GrowingGridTransformer`
        that grows to at most ``n_units`` units.
    n_units : int or "auto", default="auto"
        Units of that map; ``"auto"``: one for every three training frames
        the head is fitted on.
    n_best_units : int, default=1
        Best-matching units whose class counts vote, ``head="map_votes"``.
    scales : tuple of int, default=None
        Trailing windows of the head, in frames, ``head="map"``, ``"window"``
        and ``"map_votes"`` (whose map then quantises the features of the
        frames sampled in them, a short trajectory, instead of one frame's).
        None: the head's own, ``(3, 9, 27, 81)`` for the map head (chosen by
        leave-one-person-out on PRECOG's training persons), ``(5, 15, 45)``
        for the window head and ``(1,)``, the frame alone, for the map-votes
        head (docs/online.md).
    points : int, default=4
        Frames sampled per window (``"map_votes"``: the distinct ones).
    C : float, default=0.1
        Inverse regularisation of the head's logistic regression (``"map"``
        and ``"window"``).
    context : int, default=40
        Frames the preprocessing sees.
    frame_rate : float, default=15.0
        Frames per second of the training streams' transitions.
    n_passes : int, default=2
        Training streams built from every training sequence (in different
        orders, with different transitions), and copies of every training
        recording, each with its actions in a random order (its gaps kept).
    unknown_label : int, default=-1
        Label of the background ("no action"), shown outside segments.
    layout : str or SkeletonLayout, default="msr_action3d"
        Skeleton layout of the front end fitted when ``pipeline`` is None.
    random_state : int, RandomState instance or None, default=None
        Seeds the training streams and the front end's pipeline.

    Attributes
    ----------
    classes_ : ndarray
        The actions' labels.
    action_of_code_ : ndarray of shape (n_classes * n_phases + 1,)
        The action code (index into ``classes_``; ``n_classes`` for the
        background) of every class of the head and the decoder, phase by
        phase of each action, the background last.
    head_ : FrameNeighbours, MapVotes, MapEvidence or WindowEvidence
    pipeline_ : sklearn.pipeline.Pipeline
        The fitted pipeline of the front end.
    segments_ : list of Segment
        Final segments closed since the last reset.
    n_frames_ : int
        Frames consumed since the last reset.

    Examples
    --------
    >>> from sksom.datasets import make_skeleton_actions
    >>> from sksom.online import (StreamRecognizer, make_action_stream, make_stream_front_end,
    ...                           segment)
    >>> data = make_skeleton_actions(n_subjects=3, n_repetitions=1, actions=[1, 14],
    ...                              random_state=0)
    >>> train = data.subject <= 2
    >>> X = [s for s, keep in zip(data.sequences, train) if keep]
    >>> front_end = make_stream_front_end(first_n_rows=6, first_n_columns=6, random_state=0).fit(X)
    >>> recognizer = StreamRecognizer(front_end, random_state=0).fit(X, data.target[train])
    >>> test = [s for s, keep in zip(data.sequences, train) if not keep]
    >>> stream = make_action_stream(test, data.target[~train], idle="realistic",
    ...                             random_state=0)
    >>> shown = [recognizer.update(frame) for frame in stream.frames]  # label now
    >>> labels, segments = segment(recognizer, stream.frames)          # final labels
    >>> len(shown) == len(labels) == len(stream.frames)
    True
    """

    def __init__(
        self,
        pipeline=None,
        *,
        decoder="hsmm",
        lag=15,
        evidence_weight=0.5,
        shown_evidence_weight=1.5,
        duration_fraction=1.0,
        min_segment_length=5,
        n_phases=1,
        head="map_votes",
        n_neighbors=10,
        first="som",
        n_units="auto",
        n_best_units=1,
        scales=None,
        points=4,
        C=0.1,
        context=40,
        frame_rate=15.0,
        n_passes=2,
        unknown_label=-1,
        layout="msr_action3d",
        random_state=None,
    ):
        self.pipeline = pipeline
        self.decoder = decoder
        self.lag = lag
        self.evidence_weight = evidence_weight
        self.shown_evidence_weight = shown_evidence_weight
        self.duration_fraction = duration_fraction
        self.min_segment_length = min_segment_length
        self.n_phases = n_phases
        self.head = head
        self.n_neighbors = n_neighbors
        self.first = first
        self.n_units = n_units
        self.n_best_units = n_best_units
        self.scales = scales
        self.points = points
        self.C = C
        self.context = context
        self.frame_rate = frame_rate
        self.n_passes = n_passes
        self.unknown_label = unknown_label
        self.layout = layout
        self.random_state = random_state

    _parameter_constraints = {
        "pipeline": [Pipeline, None],
        "decoder": [StrOptions(set(DECODERS))],
        "lag": [Interval(Integral, 0, None, closed="left")],
        "evidence_weight": [Interval(Real, 0, None, closed="neither")],
        "shown_evidence_weight": [Interval(Real, 0, None, closed="neither")],
        "duration_fraction": [Interval(Real, 0, None, closed="left")],
        "min_segment_length": [Interval(Integral, 1, None, closed="left")],
        "n_phases": [Interval(Integral, 1, None, closed="left")],
        "head": [StrOptions(set(HEADS))],
        "n_neighbors": [Interval(Integral, 1, None, closed="left")],
        "first": [StrOptions(set(FIRST_MAPS))],
        "n_units": [StrOptions({"auto"}), Interval(Integral, 4, None, closed="left")],
        "n_best_units": [Interval(Integral, 1, None, closed="left")],
        "scales": ["array-like", None],
        "points": [Interval(Integral, 1, None, closed="left")],
        "C": [Interval(Real, 0, None, closed="neither")],
        "context": [Interval(Integral, 1, None, closed="left")],
        "frame_rate": [Interval(Real, 0, None, closed="neither")],
        "n_passes": [Interval(Integral, 1, None, closed="left")],
        # Any label the actions do not use; fit checks that against y.
        "unknown_label": "no_validation",
        # A layout's name or a SkeletonLayout, resolved (and checked) by get_layout.
        "layout": "no_validation",
        "random_state": ["random_state"],
    }

    def _check_params(self):
        """The parameters by sklearn's constraints, then the window lengths one by one."""
        self._validate_params()
        scales = self._scales()
        if not len(scales) or any(
            not isinstance(s, Integral) or isinstance(s, bool) or s < 1 for s in scales
        ):
            raise ValueError(f"scales must be window lengths >= 1 frame, got {self.scales!r}.")

    # -- training ------------------------------------------------------------

    def fit(self, X, y, groups=None):
        """Train the front end (unless given), the head and the decoder.

        The training data can be actions cut out of recordings (each joined
        to the others by generated transitions, ``make_action_stream(
        idle="realistic")``), whole annotated recordings (their real gaps
        are the background and the transitions), or both.

        Parameters
        ----------
        X : list of array-like of shape (T_i, n_joints, 3)
            Training action sequences and/or recordings (training subjects
            only).
        y : array-like of length n_sequences
            For each element of ``X``: the label of a cut-out action (none
            equal to ``unknown_label``); or, for a recording, the label of
            every frame (an array of ``T_i`` labels, ``unknown_label`` for no
            action) or the list of its actions ``(start, end, label)`` (both
            frames included, counted from 0; an empty list: no action).
        groups : array-like of shape (n_sequences,), default=None
            Subject of every element: the cut-out actions of a subject are
            joined into its own training streams, as a recording would hold
            them. None: streams of about 20 random actions.

        Returns
        -------
        self : StreamRecognizer
        """
        self._check_params()
        X = [checked_frames(s, np.shape(s)[1:], 0, f"of sequence {i}", min_frames=1,
                            allow_missing=True)
             for i, s in enumerate(X)]  # fmt: skip
        X = self._joints_filled(X)
        actions, action_labels, recordings = self._training_data(X, y)
        rng = check_random_state(self.random_state)
        cut_X, cut_y = self._all_actions(X, actions, action_labels, recordings)
        self.classes_ = np.unique(cut_y)
        self.pipeline_, self.front_end_ = self._fitted_front_end(cut_X, cut_y, rng)
        streams = [
            *self._reordered(recordings, rng),
            *self._training_streams(X, actions, action_labels, groups, rng),
        ]
        codes = [self._codes(stream.labels) for stream in streams]
        self.action_of_code_ = np.append(
            np.repeat(np.arange(len(self.classes_)), self.n_phases), len(self.classes_)
        )
        phase_codes = [self._phase_codes(stream_codes) for stream_codes in codes]
        self._front = CausalFrontEnd(self.front_end_, self.context)
        if self.head == "map":
            self.head_ = self._fitted_map_head(streams, phase_codes)
        else:
            self.head_ = self._fitted_head(streams, phase_codes, rng)
        self._fit_decoder(codes, phase_codes)
        return self.reset()

    def _scales(self):
        """``scales``, or the head's own windows when it is None."""
        return _HEAD_SCALES.get(self.head) if self.scales is None else self.scales

    def _training_data(self, X, y):
        """Indices and labels of the cut-out actions, and the recordings as streams."""
        if len(y) != len(X):
            raise ValueError(f"X has {len(X)} sequences but y has {len(y)} labels.")
        actions, labels, recordings = [], [], []
        for i, (frames, target) in enumerate(zip(X, y)):
            if np.ndim(target) == 0:
                if target == self.unknown_label:
                    raise ValueError(
                        f"The label of sequence {i} equals unknown_label={self.unknown_label!r}, "
                        "which the recognizer keeps for the background; give a recording's "
                        "labels as an array of one label a frame."
                    )
                actions.append(i)
                labels.append(target)
            else:
                recordings.append(
                    Bunch(frames=frames, labels=self._frame_labels(frames, target, i))
                )
        return np.array(actions, dtype=np.int64), np.array(labels), recordings

    def _frame_labels(self, frames, target, index):
        """Every frame's label of a recording, from its labels or its segment list."""
        target = np.asarray(target, dtype=object)
        if target.ndim == 1 and len(target) == len(frames):
            return np.array(target.tolist())
        if target.size == 0 or (target.ndim == 2 and target.shape[1] >= 3):
            labels = np.full(len(frames), self.unknown_label, dtype=object)
            for start, end, label, *_ in target:
                if not 0 <= start <= end < len(frames):
                    raise ValueError(
                        f"Recording {index}: segment ({start}, {end}, {label!r}) is not within "
                        f"its {len(frames)} frames (frames are counted from 0, ends included)."
                    )
                labels[start : end + 1] = label
            return np.array(labels.tolist())
        raise ValueError(
            f"y[{index}] must be a label (a cut-out action), {len(frames)} labels (one per frame "
            f"of the recording) or a list of (start, end, label); got shape {target.shape}."
        )

    def _all_actions(self, X, actions, action_labels, recordings):
        """Every labelled action: the cut-out ones and those cut out of the recordings."""
        cut_X, cut_y = [X[i] for i in actions], list(action_labels)
        for recording in recordings:
            starts, lengths, labels = runs(recording.labels)
            for start, length, label in zip(starts, lengths, labels):
                if label != self.unknown_label:
                    cut_X.append(recording.frames[start : start + length])
                    cut_y.append(label)
        if not cut_X:
            raise ValueError("The training data holds no action: every frame is background.")
        return cut_X, np.array(cut_y)

    def _fitted_front_end(self, X, y, rng):
        """The fitted pipeline and the part of it the stream runs (up to its first map)."""
        if self.pipeline is not None:
            check_is_fitted(self.pipeline.steps[-1][1])
            pipeline = self.pipeline
        elif self.head == "map":
            pipeline = make_action_pipeline(layout=self.layout, random_state=rng.randint(2**31 - 1))
            pipeline.fit(X, y)
        else:
            kind = "map" if self.head == "window" else "moving_pose"
            front_end = make_stream_front_end(
                kind, layout=self.layout, random_state=rng.randint(2**31 - 1)
            )
            pipeline = front_end.fit(X)
        if self.head != "map":
            return pipeline, pipeline
        return pipeline, _up_to_first_map(pipeline)

    def _fitted_head(self, streams, codes, rng):
        """The map-votes, window or neighbours head, on every third frame of the training streams."""
        outputs, stream_of, observed = self._front.frame_outputs([s.frames for s in streams])
        rows = np.arange(0, len(outputs), _FRAME_STRIDE)
        if self.head == "map_votes":
            head = MapVotes(self._codebook(len(rows), rng), self.n_best_units, _UNIT_VOTES,
                            _SEARCH_COMPONENTS, self._scales(), self.points)  # fmt: skip
        elif self.head == "neighbours":
            head = FrameNeighbours(self.n_neighbors, _SEARCH_COMPONENTS)
        else:
            head = WindowEvidence(self._scales(), self.points, self.C)
        features = head.features(outputs, np.searchsorted(stream_of, stream_of)[rows], rows)
        return head.fit(features, np.concatenate(codes)[observed][rows])

    def _codebook(self, n_frames, rng):
        """The unfitted map of the map-votes head for ``n_frames`` training frames."""
        n_units = max(4, n_frames // _FRAMES_PER_UNIT) if self.n_units == "auto" else self.n_units
        seed = rng.randint(2**31 - 1)
        if self.first == "growing_grid":
            return GrowingGridTransformer(max_units=n_units, random_state=seed)
        side = max(2, round(np.sqrt(n_units)))
        return SOMTransformer(side, side, algorithm="batch", n_epochs=10, init="pca",
                              sigma_final=_CODEBOOK_SIGMA_FINAL, random_state=seed)  # fmt: skip

    def _fitted_map_head(self, streams, codes):
        """The map head: the classes' unit distributions, then its posterior, stream by stream.

        One stream's map activity at a time (frames x units would not fit in
        memory for all training streams), computed twice: for the unit
        distributions, then for the window features they give.
        """
        head = MapEvidence(self._scales(), _UNIT_PSEUDO_FRAMES, self.C)
        n_codes = len(self.action_of_code_)

        def activity(stream, stream_codes):
            outputs, _, observed = self._front.frame_outputs([stream.frames])
            return outputs, stream_codes[observed]

        head.fit_units(sum(
            MapEvidence.unit_counts(*activity(s, c), n_codes) for s, c in zip(streams, codes)
        ))  # fmt: skip
        features, labels = [], []
        for stream, stream_codes in zip(streams, codes):
            outputs, observed_codes = activity(stream, stream_codes)
            rows = np.arange(0, len(outputs), _FRAME_STRIDE)
            values = head.frame_values(outputs)
            features.append(head.features(values, np.zeros(len(rows), dtype=np.int64), rows))
            labels.append(observed_codes[rows])
        return head.fit(np.concatenate(features), np.concatenate(labels))

    def _reordered(self, recordings, rng):
        """``n_passes`` copies of every recording, each with its actions in a random order.

        The real gaps and durations stay; the order of the actions, which a
        script may fix, does not, so that the head's windows, which reach
        into the action before, cannot learn it.
        """
        return [
            Bunch(**dict(zip(("frames", "labels"), reorder_actions(
                recording.frames, recording.labels, background=self.unknown_label,
                random_state=rng.randint(2**31 - 1),
            ))))
            for _ in range(self.n_passes)
            for recording in recordings
        ]  # fmt: skip

    def _training_streams(self, X, actions, labels, groups, rng):
        """Generated streams of the cut-out actions (none if there are none)."""
        if not len(actions):
            return []
        if groups is None:
            groups = rng.permutation(len(X)) // _ACTIONS_PER_STREAM
        groups = column_or_1d(groups)
        if len(groups) != len(X):
            raise ValueError(f"X has {len(X)} sequences but groups has {len(groups)}.")
        groups = groups[actions]
        streams = []
        for _ in range(self.n_passes):
            for group in np.unique(groups):
                mine = np.flatnonzero(groups == group)
                streams.append(make_action_stream(
                    [X[actions[i]] for i in mine], labels[mine], idle=self._idle(X),
                    background=self.unknown_label, frame_rate=self.frame_rate,
                    random_state=rng.randint(2**31 - 1),
                ))  # fmt: skip
        return streams

    def _idle(self, X):
        """The training streams' gaps: realistic ones in 3-D; in 2-D, which has no depth to
        walk and turn in, plain transitions of the realistic gaps' range of lengths."""
        if np.shape(X[0])[-1] == 3:
            return "realistic"
        shortest, longest = REALISTIC_GAP_SECONDS
        return (round(shortest * self.frame_rate), round(longest * self.frame_rate))

    def _joints_filled(self, X):
        """Training sequences with every missing (NaN) joint filled from its own track.

        The training streams are built from these sequences (transitions
        between them included), so they must be complete. They are filled as
        the stream front end re-fills a gap once its joint reappears
        (linearly, bones along their parents), not held: a held joint jumps
        when it reappears, a spike in the velocities that the head would
        learn.
        """
        if not any(np.isnan(s).any() for s in X):
            return X
        layout = self.layout if self.pipeline is None else None
        # As the stream re-fills them: from the tracks only, as chosen for the stream.
        filling = LostTrackingInterpolator(
            method=STREAM_FILL_METHOD, layout=layout, pose_model=None
        )
        return list(filling.fit_transform(X))

    # -- consuming frames --------------------------------------------------------

    def _codes(self, labels):
        """Class codes of labels: the actions' indices, ``n_classes`` for the background."""
        background = labels == self.unknown_label
        codes = np.searchsorted(self.classes_, np.where(background, self.classes_[0], labels))
        codes[background] = len(self.classes_)
        return codes

    def _phase_codes(self, codes):
        """Every frame's class of the head and decoder: its action's phase, or the background.

        A frame ``i`` of an action run of ``n`` frames is in phase
        ``floor(n_phases * i / n)``, so the phases split the run into equal
        shares of its frames.
        """
        if self.n_phases == 1:
            return codes
        starts, lengths, run_codes = runs(codes)
        within = np.arange(len(codes)) - np.repeat(starts, lengths)
        phase = (self.n_phases * within) // np.repeat(lengths, lengths)
        background = codes == len(self.classes_)
        return np.where(background, len(self.action_of_code_) - 1, codes * self.n_phases + phase)

    def _fit_decoder(self, codes, phase_codes):
        """Durations of every class, and transitions that do not learn any order of actions.

        Durations are those of the training streams' runs (of every phase's
        run, with phases). Of the transitions only what holds for any order
        is learnt: how often an action is followed by "no action" rather than
        straight by another action, and how often each class starts a stream
        or follows a gap (its share of the actions). The next action after an
        action is any other, equally likely, so a scripted order of the
        training recordings is not learnt. An action's phases follow each
        other in order; only its last leaves it.
        """
        n_actions = len(self.classes_)
        background = n_actions
        durations = [[] for _ in self.action_of_code_]
        to_gap, to_action = 1.0, 1.0  # add-one: both stay possible
        frequency, first_gap = np.ones(n_actions), np.ones(2)
        for stream, stream_phases in zip(codes, phase_codes):
            _, lengths, classes = runs(stream_phases)
            for code, length in zip(classes, lengths):
                durations[code].append(length)
            _, lengths, classes = runs(stream)
            ends = classes[:-1] != background
            to_gap += np.count_nonzero(classes[1:][ends] == background)
            to_action += np.count_nonzero(classes[1:][ends] != background)
            np.add.at(frequency, classes[classes != background], 1)
            first_gap[int(classes[0] == background)] += 1
        share = frequency / frequency.sum()
        switch = np.zeros((n_actions + 1, n_actions + 1))
        gap = to_gap / (to_gap + to_action)
        switch[:n_actions, background] = gap
        switch[:n_actions, :n_actions] = (1 - gap) / max(n_actions - 1, 1)
        np.fill_diagonal(switch, 0.0)
        switch[background, :n_actions] = share
        if n_actions == 1:
            switch[0, background] = 1.0
        self.shortest_duration_ = np.array([np.percentile(d, 10) if d else 1 for d in durations])
        self.mean_duration_ = np.array([np.mean(d) if d else 1 for d in durations])
        start_gap = first_gap[1] / first_gap.sum()
        self.switch_, self.start_ = _with_phases(
            switch, np.append((1 - start_gap) * share, start_gap), self.n_phases
        )

    def _durations(self):
        """Minimum durations and stay probabilities of the decoder's classes."""
        fraction = 0.0 if self.decoder == "hmm" else self.duration_fraction
        minimum = np.maximum(1, (fraction * self.shortest_duration_).astype(np.int64))
        # A geometric tail after the minimum with the remaining mean duration.
        stay = 1.0 - 1.0 / np.maximum(self.mean_duration_ - minimum + 1, 1.0 + 1e-9)
        return minimum, stay

    # -- state -----------------------------------------------------------------

    def reset(self):
        """Start a new stream: forget every frame and segment.

        The decoder's parameters (``decoder``, ``lag``, ``evidence_weight``,
        ``shown_evidence_weight``, ``duration_fraction``, ``min_segment_length``)
        take effect here, so
        they can be changed with :meth:`set_params` without refitting.

        Returns
        -------
        self : StreamRecognizer
        """
        check_is_fitted(self, "head_")
        self._check_params()
        self._labels = np.array([*self.classes_.tolist(), self.unknown_label], dtype=object)
        self._background = len(self.action_of_code_) - 1  # the head's and decoder's code
        # A phase's evidence is its posterior over the action's share of it, 1 / n_phases: a
        # phase posterior that says nothing of the order then weighs an action as one class.
        self._phase_gain = np.log(self.n_phases) * (
            np.arange(self._background + 1) < self._background
        )
        self._stream = self._front.stream()
        self._outputs = None  # the head's frame values of the last lookback - 1 observed frames
        self._pending = np.empty((0, len(self._labels)))  # action posteriors, undecided frames
        self._viterbi = self._shown_viterbi = None
        if self.decoder == "change":
            self._segmenter = LabelSegmenter(self._labels, self.min_segment_length)
        else:
            model = (*self._durations(), self.switch_, self.start_, self.lag)
            self._viterbi, self._shown_viterbi = DurationViterbi(*model), DurationViterbi(*model)
            self._segmenter = LabelSegmenter(self._labels, 1)
        self._n_frames, self._confidence = 0, 0.0
        return self

    @property
    def n_frames_(self):
        return self._n_frames

    @property
    def segments_(self):
        return list(self._segmenter.closed)

    @property
    def confidence_(self):
        """Posterior of the label shown at the last frame (0 before any frame)."""
        return self._confidence

    def all_segments(self):
        """Final segments, plus those of the frames still within the lag, to the last frame.

        Returns
        -------
        segments : list of Segment
        """
        segmenter = copy.deepcopy(self._segmenter)
        if self._viterbi is not None and len(self._pending):
            pending = self.action_of_code_[self._viterbi.pending()]
            segmenter.feed(pending, self._confidences(self._pending, pending))
        open_segment = segmenter.open_segment()
        return list(segmenter.closed) + ([open_segment] if open_segment is not None else [])

    def final_labels(self, shown):
        """Final label of every frame since the last reset, given the labels shown at them.

        A frame's label is final ``lag`` frames after it; those of the last
        ``lag`` frames are the best path's at the last frame
        (:meth:`all_segments`), ``unknown_label`` between segments.

        Parameters
        ----------
        shown : ndarray of object, shape (n_frames,)
            What :meth:`update` (or :meth:`update_many`) returned at every
            frame; only their number is used.

        Returns
        -------
        labels : ndarray of object, shape (n_frames,)
        """
        labels = np.full(len(shown), self.unknown_label, dtype=object)
        for found in self.all_segments():
            labels[found.start_frame : found.end_frame + 1] = found.label
        return labels

    # -- consuming frames --------------------------------------------------------

    def update(self, frame):
        """Consume one frame; return the label shown at it (``unknown_label``: no action).

        Raises
        ------
        TypeError, ValueError
            If the frame is not numbers, has the wrong shape, holds inf or
            absurd coordinates; the state is left as it was. A joint given as
            NaN is missing in this frame: it holds its last seen bone, carried
            along by its parent joint, until it is seen again, when the
            frames that still reach the head fill its gap from both sides (a
            frame with no joint left is lost tracking).
        """
        frame = checked_frame(frame, self._frame_shape(), self.n_frames_)
        return self.update_many(frame[np.newaxis])[0]

    def update_many(self, frames):
        """Consume consecutive frames; return the label shown at each.

        The result, and the state after it, are those of :meth:`update` on
        every frame in turn.
        """
        shown = self._consume(frames)  # NotFittedError before any fitted attribute is read
        return self._labels[shown]

    def _frame_shape(self):
        # A stream's state exists once fit (or load) has reset it; sklearn's fitted check,
        # which costs more than a frame's link scaling, only to raise its error.
        if not hasattr(self, "_segmenter"):
            check_is_fitted(self, "head_")
        return self._front.frame_shape

    def _consume(self, frames):
        """Shown codes of the frames; the frames decided meanwhile go to the segmenter."""
        frames = checked_frames(
            frames,
            self._frame_shape(),
            self.n_frames_,
            "of the stream",
            min_frames=1,
            max_abs=self._front.max_coordinate,
            allow_missing=True,
        )
        with single_threaded(len(frames) <= FEW_FRAMES):
            log_posterior = self._log_posterior(frames)
        posterior = self._action_posterior(np.exp(log_posterior))
        log_posterior = log_posterior + self._phase_gain
        if self._viterbi is None:
            codes = np.argmax(posterior, axis=1)
            shown = self._segmenter.feed(codes, self._confidences(posterior, codes))
        else:
            _, decided = self._viterbi.feed(self.evidence_weight * log_posterior)
            decided = self.action_of_code_[decided]
            # The label of the moment: the newest frame's class on the best path of the same
            # model with less tempered evidence (its own final decisions are not used).
            shown = self._shown_viterbi.feed(self.shown_evidence_weight * log_posterior)[0]
            shown = self.action_of_code_[shown]
            pending = np.concatenate([self._pending, posterior])
            self._segmenter.feed(decided, self._confidences(pending[: len(decided)], decided))
            self._pending = pending[len(decided) :]
        self._n_frames += len(frames)
        self._confidence = float(posterior[-1, shown[-1]])
        return shown

    def _action_posterior(self, posterior):
        """Posterior of every action (and the background): the sum over its phases."""
        if self.n_phases == 1:
            return posterior
        return np.add.reduceat(posterior, np.arange(0, posterior.shape[1], self.n_phases), axis=1)

    def _log_posterior(self, frames):
        """Log posterior of every frame; before the first good frame, surely no action."""
        outputs, observed, state = self._stream.outputs(frames)
        n_observed = 0 if outputs is None else len(outputs)
        if n_observed < len(frames):
            log_posterior = np.full((len(frames), len(self.action_of_code_)), -np.inf)
            log_posterior[:, self._background] = 0.0
            if not n_observed:
                return log_posterior
        outputs = self.head_.frame_values(outputs)
        if self._outputs is not None:
            outputs = np.concatenate([self._outputs, outputs])
        # The kept outputs start at the stream's first one until lookback have arrived,
        # so windows reaching further back repeat that first frame, as in training.
        rows = np.arange(len(outputs) - n_observed, len(outputs))
        features = self.head_.features(outputs, np.zeros(n_observed, dtype=np.int64), rows)
        if n_observed == len(frames):  # every frame observed: the head's posterior is all
            log_posterior = self.head_.log_proba(features)
        else:
            log_posterior[observed] = self.head_.log_proba(features)
        self._stream.commit(state)
        self._outputs = outputs[max(0, len(outputs) - self.head_.lookback + 1) :]
        return log_posterior

    @staticmethod
    def _confidences(posterior, codes):
        return posterior[np.arange(len(codes)), codes]

    def __getstate__(self):
        """The parameters and fitted attributes only: the stream state is rebuilt on load."""
        state = super().__getstate__()
        return {name: value for name, value in state.items() if not name.startswith("_")}

    def __setstate__(self, state):
        # A recognizer saved before the map-votes head's parameters existed has their defaults.
        state = {"first": "som", "n_units": "auto", "n_best_units": 1, **state}
        super().__setstate__(state)
        if "head_" in state:
            self._front = CausalFrontEnd(self.front_end_, self.context)
            self.reset()

    def fresh(self):
        """A copy of this fitted recognizer with a new stream's state."""
        return copy.copy(self).reset()


def _with_phases(switch, start, n_phases):
    """Transitions and start probabilities of the classes split into left-to-right phases.

    ``switch`` and ``start`` are the actions' (the background last); every
    action becomes ``n_phases`` classes, each phase leaving only to the
    next, the last to what the action left to; the background enters and
    starts an action at its first phase.
    """
    if n_phases == 1:
        return switch, start
    n_actions = len(switch) - 1
    first = np.append(np.arange(n_actions) * n_phases, n_actions * n_phases)
    last = np.append(first[:-1] + n_phases - 1, first[-1])
    phased = np.zeros((first[-1] + 1, first[-1] + 1))
    phased[np.ix_(last, first)] = switch
    inner = np.setdiff1d(np.arange(first[-1]), last)
    phased[inner, inner + 1] = 1.0
    phased_start = np.zeros(first[-1] + 1)
    phased_start[first] = start
    return phased, phased_start
