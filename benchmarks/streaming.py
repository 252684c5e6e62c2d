"""Online recognition of unsegmented streams: segmentation, background and latency.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.streaming            # test subjects, once
    SKSOM_DATA=/path/to/data python -m benchmarks.streaming --select   # + the choice of settings
    SKSOM_DATA=/path/to/data python -m benchmarks.streaming --latency-only  # update's time only
    python -m benchmarks.streaming --generated                         # no real data needed
    SKSOM_DATA=/path/to/data python -m benchmarks.streaming --data precog [--lopo]

PRECOG 2016 (``--data precog``): real continuous recordings. Persons 1-6's whole
recordings train every model (their real gaps are the background), persons
7-12's recordings are scored once; ``--lopo`` adds leave-one-person-out over all
12 persons (mean ± sd over the left-out persons). Rows: the default
``StreamRecognizer()`` (the map-votes head), ``head="neighbours"`` (k-NN) and
``head="map"``, each also on the
test recordings with their actions reordered (``reorder_actions``: its gaps
kept; a model that learnt the scripted orders would lose there), the default
on a growing grid (``first="growing_grid"``), and the plain
reference (:class:`WindowReference`: window logistic regression with a
background class and a fixed-lag Viterbi on the same recordings); the
offline upper bound (each true test action classified whole by
``make_action_pipeline()``) and the latency.

Cross-subject protocol. Training subjects 1, 3, 5, 7, 9; for every test
subject (2, 4, 6, 8, 10) its sequences are concatenated in a random order
into one stream with realistic transitions (``make_action_stream(
idle="realistic")``: 0.5-6 s of standing, swaying, walking and turning
between actions, about half of the frames; lost-tracking frames kept).

Rows:

- ``StreamRecognizer`` with each decoder (``hsmm``: duration-aware fixed-lag
  Viterbi; ``hmm``: the same without minimum durations; ``change``: the
  change rule on the same evidence), all on one fitted head (the default
  ``head="map_votes"``: the class counts of the best-matching unit of a SOM
  of the training-stream frames' moving-pose features, background
  included, the training streams built from the training subjects'
  sequences);
- ``StreamRecognizer(head="neighbours")`` (votes of the nearest
  training-stream frames, no map) and ``head="map"``, with the decoder
  settings chosen for them (``NEIGHBOURS_HEAD``, ``MAP_HEAD``);
- ``StreamRecognizer(head="window")``: a logistic regression on windows of
  first-map outputs at three scales, with its own settings chosen the same
  way (``WINDOW_HEAD``);
- the upper bound: each true action classified whole, offline, by the
  default hierarchy ``make_action_pipeline()`` (true segmentation given).

Scores per test stream, then mean (and standard deviation) over the test
subjects: frame accuracy on action frames, background frames labelled "no
action", segment F1 at IoU 0.5, edit score, predicted / true segments, mean
delay from an action's start to the first frame ``update`` shows its label
(the label shown online, not the final one), and the fraction of actions
ever shown; and the quality of the shown labels themselves (the label of the
moment, before the lag): the fraction of action frames shown correctly and of
background frames shown as "no action". Latency: ``update`` timed frame by frame on one core
(``--latency-only``: only that, after fitting the default recognizer).

``--select`` first chooses the decoder settings by leave-one-training-subject-out
on streams of the training subjects only (the left-out subject's stream is
scored, the recognizer refitted on the other four): ``duration_fraction`` and
``evidence_weight`` (the final labels) by the best mean F1; then, with those,
``shown_evidence_weight`` (the label ``update`` shows at the moment) by the best
balanced accuracy of the shown labels (the mean of "shown acc" and "shown no
action") among the weights whose mean delay is at most ``MAX_DELAY`` frames. It
prints both tables and uses the choice; without it the recognizer's defaults
are used, which are that choice (docs/online.md).
"""

import os

for _variable in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import argparse
import itertools
import sys
import time

import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import LeaveOneGroupOut
from sklearn.preprocessing import StandardScaler
from sklearn.utils import Bunch

from sksom.datasets import (
    PRECOG_TRAIN_PERSONS,
    load_msr_action3d,
    load_precog,
    make_skeleton_actions,
)
from sksom.online import (
    StreamRecognizer,
    detection_delay,
    edit_score,
    frame_accuracy,
    make_action_stream,
    reorder_actions,
    segment,
    segment_f1,
)
from sksom.pipelines import make_action_pipeline

TRAIN_SUBJECTS = (1, 3, 5, 7, 9)
GRID = {"duration_fraction": (0.5, 1.0), "evidence_weight": (0.2, 0.3, 0.5)}
SHOWN_WEIGHTS = (0.3, 0.5, 0.7, 1.0, 1.5)
# Best units whose class counts vote (the map's activity as a soft assignment to them),
# scored by leave-one-person-out on PRECOG's training persons with --select.
N_BEST_UNITS = (1, 3, 5, 8)
# The delay target of issue #12: 1 s at 15 fps.
MAX_DELAY = 15.0
# The window head's own choice by the same procedure (docs/online.md).
WINDOW_HEAD = {
    "head": "window", "scales": (5, 15, 45), "C": 0.1, "duration_fraction": 0.5,
    "evidence_weight": 0.2, "shown_evidence_weight": 0.7,
}  # fmt: skip
# The heads that are not the default, with the decoder settings chosen for them
# (docs/online.md): the k-NN head's by --select on MSR-Action3D's training subjects when it
# was the default, the map head's windows on PRECOG's training persons.
_EARLIER_DECODER = {"evidence_weight": 0.3, "duration_fraction": 0.5, "shown_evidence_weight": 0.7}
NEIGHBOURS_HEAD = {"head": "neighbours", **_EARLIER_DECODER}
MAP_HEAD = {"head": "map", **_EARLIER_DECODER}
COLUMNS = [
    "frame acc", "no action", "F1@0.5", "edit", "pred/true", "delay", "detected", "shown acc",
    "shown no action",
]  # fmt: skip


def load(args):
    if args.generated:
        data = make_skeleton_actions(n_subjects=10, actions=args.subset, random_state=args.seed)
        return data, f"generated (make_skeleton_actions, {args.subset or 'all'} actions)"
    if not os.environ.get("SKSOM_DATA"):
        return None, None
    data = load_msr_action3d(subset=args.subset, lost_tracking="keep")
    return data, f"MSR-Action3D ({args.subset or 'all 20'} actions, lost-tracking frames kept)"


def subset(data, subjects):
    keep = np.isin(data.subject, subjects)
    return [s for s, k in zip(data.sequences, keep) if k], data.target[keep], data.subject[keep]


def subject_streams(data, subjects, args):
    streams = []
    for subject in subjects:
        X, y, _ = subset(data, [subject])
        idle = "realistic" if args.idle is None else tuple(args.idle)
        streams.append(make_action_stream(X, y, idle=idle, random_state=args.seed + int(subject)))
    return streams


def stream_scores(stream, labels, segments, shown):
    delay, detected = detection_delay(stream.segments, shown)
    return {
        "frame acc": frame_accuracy(stream.labels, labels),
        "no action": background_accuracy(stream.labels, labels),
        "F1@0.5": segment_f1(stream.segments, segments, iou=0.5),
        "edit": edit_score(stream.segments, segments),
        "pred/true": len(segments) / len(stream.segments),
        "delay": delay,
        "detected": detected,
        "shown acc": frame_accuracy(stream.labels, shown),
        "shown no action": background_accuracy(stream.labels, shown),
    }


def background_accuracy(y_true, y_pred):
    """Fraction of background frames labelled "no action"."""
    background = y_true == -1
    return float(np.mean(y_pred[background] == -1)) if background.any() else np.nan


def mean_scores(per_stream):
    return {c: (np.nanmean([s[c] for s in per_stream]), np.nanstd([s[c] for s in per_stream]))
            for c in COLUMNS}  # fmt: skip


def scored(recognizer, streams):
    per_stream = []
    for stream in streams:
        labels, segments, shown = segment(recognizer, stream.frames, return_shown=True)
        per_stream.append(stream_scores(stream, labels, segments, shown))
    return mean_scores(per_stream)


def given_true_segmentation(pipeline, streams):
    """Each true action classified whole: true boundaries, the offline hierarchy's labels."""
    per_stream = []
    for stream in streams:
        pieces = [stream.frames[s : e + 1] for s, e, _ in stream.segments]
        proba = pipeline.predict_proba(pieces)
        predicted, confidences = pipeline.classes_[proba.argmax(axis=1)], proba.max(axis=1)
        labels = np.full(len(stream.labels), -1, dtype=object)
        segments = []
        for (s, e, _), label, confidence in zip(stream.segments, predicted, confidences):
            labels[s : e + 1] = label
            segments.append((s, e, label, confidence))
        per_stream.append(stream_scores(stream, labels, segments, labels))
    return mean_scores(per_stream)


def with_settings(recognizer, **settings):
    return recognizer.fresh().set_params(**settings).reset()


def select(data, args):
    """Leave one training subject out: every setting scored on training subjects only.

    Returns the tables of both stages and the chosen settings: the final
    labels' settings by mean F1, then the shown weight by the balanced
    accuracy of the shown labels among the weights meeting ``MAX_DELAY``.
    """
    folds = []
    for left_out in TRAIN_SUBJECTS:
        rest = [s for s in TRAIN_SUBJECTS if s != left_out]
        X, y, groups = subset(data, rest)
        fitted = StreamRecognizer(random_state=args.seed).fit(X, y, groups)
        folds.append((fitted, subject_streams(data, [left_out], args)))
        print(f"  left out subject {left_out} fitted", flush=True)
    final = [dict(zip(GRID, values)) for values in itertools.product(*GRID.values())]
    rows = fold_means(folds, final)
    chosen = max(final, key=lambda settings: rows[settings_name(settings)]["F1@0.5"][0])
    shown = [{**chosen, "shown_evidence_weight": w} for w in SHOWN_WEIGHTS]
    shown_rows = fold_means(folds, shown)

    def balanced(settings):
        row = shown_rows[settings_name(settings)]
        return (row["shown acc"][0] + row["shown no action"][0]) / 2

    fast = [s for s in shown if shown_rows[settings_name(s)]["delay"][0] <= MAX_DELAY]
    return rows, shown_rows, max(fast or shown, key=balanced)


def settings_name(settings):
    return " ".join(f"{name}={value:g}" for name, value in settings.items())


def fold_means(folds, candidates):
    """Mean and spread over the left-out subjects of every candidate's scores."""
    rows = {}
    for settings in candidates:
        runs = [scored(with_settings(fitted, **settings), streams) for fitted, streams in folds]
        rows[settings_name(settings)] = {
            c: (np.mean([r[c][0] for r in runs]), np.std([r[c][0] for r in runs])) for c in COLUMNS
        }
    return rows


def latency(recognizer, frames):
    """CPU and wall-clock time of every ``update`` (ms)."""
    recognizer.reset()
    wall, cpu = np.empty(len(frames)), np.empty(len(frames))
    for i, frame in enumerate(frames):
        w, c = time.perf_counter(), time.thread_time()
        recognizer.update(frame)
        cpu[i], wall[i] = time.thread_time() - c, time.perf_counter() - w
    return 1e3 * wall, 1e3 * cpu


def print_table(rows):
    width = max(len(name) for name in rows) + 2
    print(f"{'model':<{width}}" + "".join(f"{c:>17}" for c in COLUMNS))
    for name, row in rows.items():
        cells = []
        for c in COLUMNS:
            mean, spread = row[c]
            if c in ("delay", "pred/true"):
                cells.append(f"{mean:8.2f} ±{spread:5.2f}")
            else:
                cells.append(f"{100 * mean:7.1f}% ±{100 * spread:4.1f}")
        print(f"{name:<{width}}" + "".join(f"{cell:>17}" for cell in cells))


# -- PRECOG: real continuous recordings ------------------------------------------


class WindowReference:
    """The plain reference: a window logistic regression with a background class, fixed-lag Viterbi.

    Every frame's features are the hip-centred joint positions at the frame and
    ``OFFSETS`` frames before it (a trailing window, clipped at the stream's
    start), standardised; a multinomial logistic regression over the actions
    and "no action" gives each frame's posterior, and a plain HMM (each class
    stays with the probability of its mean training duration, leaves to any
    other class equally likely) decodes it with a fixed lag of ``LAG`` frames.
    Trained on the same recordings as the recognizers.
    """

    OFFSETS = (0, 4, 8, 12, 16)
    LAG = 15

    def fit(self, recordings, labels):
        self.classes_ = np.unique(np.concatenate(labels))  # -1 (no action) first
        features = np.concatenate([self._features(r) for r in recordings])
        codes = np.searchsorted(self.classes_, np.concatenate(labels))
        self.scaler_ = StandardScaler().fit(features)
        self.model_ = LogisticRegression(C=1.0, max_iter=1000)
        self.model_.fit(self.scaler_.transform(features), codes)
        lengths = [[] for _ in self.classes_]
        for y in labels:
            change = np.flatnonzero(np.diff(y)) + 1
            for start, end in zip(np.r_[0, change], np.r_[change, len(y)]):
                lengths[np.searchsorted(self.classes_, y[start])].append(end - start)
        self.stay_ = np.array([1 - 1 / max(np.mean(n), 1 + 1e-9) for n in lengths])
        return self

    def _features(self, frames):
        centred = frames - frames[:, :1]  # joint 0 is the hip centre (Kinect v1)
        rows = np.arange(len(frames))
        sampled = [centred[np.maximum(rows - offset, 0)] for offset in self.OFFSETS]
        return np.concatenate(sampled, axis=1).reshape(len(frames), -1)

    def segment(self, frames):
        from sksom.online._decoder import DurationViterbi

        n = len(self.classes_)
        log_posterior = self.model_.predict_log_proba(
            self.scaler_.transform(self._features(frames))
        )
        viterbi = DurationViterbi(np.ones(n, dtype=np.int64), self.stay_,
                                  np.full((n, n), 1 / (n - 1)), np.full(n, 1 / n), self.LAG)  # fmt: skip
        shown, decided = viterbi.feed(log_posterior)
        codes = np.concatenate([decided, viterbi.pending()])
        labels = self.classes_[codes]
        return labels, labels_to_segments(labels), self.classes_[shown]


def labels_to_segments(labels):
    """``(start, end, label)`` of the runs of labels other than -1."""
    change = np.flatnonzero(labels[1:] != labels[:-1]) + 1
    starts, ends = np.r_[0, change], np.r_[change - 1, len(labels) - 1]
    return [(int(s), int(e), labels[s]) for s, e in zip(starts, ends) if labels[s] != -1]


def recording_scores(labels, segments, shown, true_labels, true_segments):
    stream = Bunch(labels=true_labels, segments=true_segments)
    found = [s[:3] for s in segments if s[2] != -1]
    return stream_scores(stream, np.asarray(labels), found, np.asarray(shown))


def scored_recordings(model, items):
    """Scores of a fitted recognizer (or the reference) on every recording of ``items``."""
    per_recording = []
    for frames, true_labels, true_segments in items:
        if isinstance(model, WindowReference):
            labels, segments, shown = model.segment(frames)
        else:
            labels, segments, shown = segment(model, frames, return_shown=True)
        per_recording.append(recording_scores(labels, segments, shown, true_labels, true_segments))
    return per_recording


DEFAULT_ROW = "StreamRecognizer() (default: labelled units of a map)"
NEIGHBOURS_ROW = "StreamRecognizer(head='neighbours') (k-NN votes, no map)"
MAP_ROW = "StreamRecognizer(head='map') (map windows)"


def precog_models(args):
    """The rows of the PRECOG table: name -> a function fitting it on recordings."""

    def recognizer(**settings):
        return lambda X, y: StreamRecognizer(layout="kinect_v1", random_state=args.seed,
                                             **settings).fit(X, y)  # fmt: skip

    return {
        DEFAULT_ROW: recognizer(),
        NEIGHBOURS_ROW: recognizer(**NEIGHBOURS_HEAD),
        MAP_ROW: recognizer(**MAP_HEAD),
        "StreamRecognizer(first='growing_grid') (the default on a growing grid)": recognizer(
            first="growing_grid"
        ),
        "plain reference (window logistic regression + fixed-lag Viterbi)": (
            lambda X, y: WindowReference().fit(X, y)
        ),
    }


def precog_split_rows(data, args, train, test):
    """Every model fitted on the ``train`` recordings and scored on the ``test`` ones."""
    X = [data.frames[i] for i in train]
    y = [data.labels[i] for i in train]
    items = [(data.frames[i], data.labels[i], data.segments[i]) for i in test]
    rows, fitted = {}, {}
    for name, fit in precog_models(args).items():
        start = time.perf_counter()
        model = fitted[name] = fit(X, y)
        print(f"  {name}: fitted in {time.perf_counter() - start:.0f} s", flush=True)
        rows[name] = scored_recordings(model, items)
        if name in (DEFAULT_ROW, NEIGHBOURS_ROW, MAP_ROW):
            reordered = [
                reorder_actions(frames, labels, random_state=args.seed + k)
                for k, (frames, labels, _) in enumerate(items)
            ]
            shuffled = [(f, y, labels_to_segments(y)) for f, y in reordered]
            rows[f"  the same, test actions reordered ({name.split()[0]})"] = scored_recordings(
                model, shuffled
            )
        if name == DEFAULT_ROW:
            default = model
    return rows, default, fitted


def draw_recording(models, data, index, path):
    """The figure of docs/online.md: a test recording's true and recognised segments over time."""
    try:
        from sksom.evaluation import plot_stream_segments
    except ImportError:  # the figure function of issue #27
        raise SystemExit("--figure needs sksom.evaluation.plot_stream_segments") from None
    import matplotlib

    matplotlib.use("Agg")
    rows = {"true": data.labels[index]}
    for name, model in models.items():
        rows[name] = segment(model, data.frames[index])[0]
    ax = plot_stream_segments(
        rows, frame_rate=25.0, action_names=data.action_names,
        title=f"PRECOG {data.ids[index]} (person {data.person[index]}, held out)",
    )  # fmt: skip
    ax.figure.savefig(path, dpi=120, bbox_inches="tight")
    print(f"figure written to {path}")


def offline_upper_bound(data, train, test, seed):
    """Each true action of the test recordings classified whole by the default hierarchy."""
    cut = [(data.frames[i][s : e + 1], label, i) for i in train for s, e, label in data.segments[i]]
    pipeline = make_action_pipeline(layout="kinect_v1", random_state=seed)
    pipeline.fit([c[0] for c in cut], [c[1] for c in cut])
    pieces = [(data.frames[i][s : e + 1], label) for i in test for s, e, label in data.segments[i]]
    predicted = pipeline.predict([p[0] for p in pieces])
    return float(np.mean(predicted == np.array([p[1] for p in pieces])))


def precog_select(data, args, train):
    """The decoder settings of the default, by leave-one-person-out inside the training persons.

    Every training person's recordings are scored by the default recognizer
    fitted on the other training persons' recordings, for every setting of
    ``GRID``; the test persons are not read.
    """
    folds = []
    for person in PRECOG_TRAIN_PERSONS:
        inner = train[data.person[train] != person]
        left_out = train[data.person[train] == person]
        fitted = precog_models(args)[DEFAULT_ROW]([data.frames[i] for i in inner],
                                                  [data.labels[i] for i in inner])  # fmt: skip
        items = [(data.frames[i], data.labels[i], data.segments[i]) for i in left_out]
        folds.append((fitted, items))
        print(f"  left out person {person} fitted", flush=True)
    rows = {}
    for values in itertools.product(*GRID.values()):
        settings = dict(zip(GRID, values))
        means = [mean_scores(scored_recordings(with_settings(fitted, **settings), items))
                 for fitted, items in folds]  # fmt: skip
        rows[settings_name(settings)] = {
            c: (np.mean([m[c][0] for m in means]), np.std([m[c][0] for m in means]))
            for c in COLUMNS
        }
    print_table(rows)
    best = max(rows, key=lambda name: rows[name]["F1@0.5"][0])
    print(f"best by mean F1@0.5: {best}\n")
    precog_select_best_units(data, args, train)


def precog_select_best_units(data, args, train):
    """``n_best_units`` of the default, by leave-one-person-out inside the training persons.

    Each setting is refitted on every fold (the other training persons' recordings); the
    per-person differences of F1@0.5 from one best unit say whether a mean gain is that of
    a few persons.
    """
    per_setting = {k: [] for k in N_BEST_UNITS}
    for person in PRECOG_TRAIN_PERSONS:
        inner = train[data.person[train] != person]
        left_out = train[data.person[train] == person]
        items = [(data.frames[i], data.labels[i], data.segments[i]) for i in left_out]
        for k in N_BEST_UNITS:
            fitted = StreamRecognizer(layout="kinect_v1", n_best_units=k,
                                      random_state=args.seed).fit(
                [data.frames[i] for i in inner], [data.labels[i] for i in inner]
            )  # fmt: skip
            per_setting[k].append(mean_scores(scored_recordings(fitted, items)))
    print("n_best_units of the default, the same folds (each setting refitted on every fold):")
    print_table({
        f"n_best_units={k}": {
            c: (np.mean([m[c][0] for m in means]), np.std([m[c][0] for m in means]))
            for c in COLUMNS
        }
        for k, means in per_setting.items()
    })  # fmt: skip
    first = per_setting[N_BEST_UNITS[0]]
    for k, means in per_setting.items():
        gains = [m["F1@0.5"][0] - b["F1@0.5"][0] for m, b in zip(means, first)]
        print(f"  n_best_units={k}: F1@0.5 minus n_best_units={N_BEST_UNITS[0]}'s, left-out "
              f"persons {list(PRECOG_TRAIN_PERSONS)}: {np.round(gains, 3).tolist()}")  # fmt: skip
    print()


# -- PRECOG: where the action frames' errors come from (training persons only) --------

# Frames from a true segment's start or end counted as its boundary.
BOUNDARY_FRAMES = 8
# The halves of the training persons: one trains, the other's recordings are run.
DIAGNOSIS_HALVES = (((1, 2, 3), (4, 5, 6)), ((4, 5, 6), (1, 2, 3)))
# Changes of the default scored by leave-one-person-out inside persons 1-6 (--diagnose):
# the map-votes head on short trajectories instead of one frame's features, every action as
# a left-to-right chain of phases (both refitted), and a longer lag of the final labels (the
# same fits).
DIAGNOSIS_HEADS = {"default": {}, "scales=(5,) points=2": {"scales": (5,), "points": 2},
                   "scales=(3, 9) points=2": {"scales": (3, 9), "points": 2},
                   "n_phases=2": {"n_phases": 2}, "n_phases=3": {"n_phases": 3}}  # fmt: skip
DIAGNOSIS_LAGS = (15, 25, 40)


def smoothed_marginals(recognizer, log_posterior):
    """Class of every frame by its posterior marginal under the recognizer's decoder model.

    Forward-backward over the whole recording (not causal) on the states of
    the ``"hsmm"`` decoder, with the evidence weighted as its final labels'
    are: the labelling that maximises the expected frame accuracy of that
    model, so a bound for any decoder of the same evidence.
    """
    from scipy.special import logsumexp

    from sksom.online._decoder import DurationViterbi

    model = DurationViterbi(*recognizer._durations(), recognizer.switch_, recognizer.start_, 1)
    n_states = len(model.state_class)
    transitions = np.full((n_states, n_states), -np.inf)
    for c in range(model.n_classes):
        chain = np.arange(model.first[c], model.last[c])
        transitions[chain, chain + 1] = 0.0
        transitions[model.last[c], model.last[c]] = model.log_stay[c]
        others = np.delete(np.arange(model.n_classes), c)
        transitions[model.last[c], model.first[others]] = model.log_switch[c, others]
    evidence = recognizer.evidence_weight * log_posterior[:, model.state_class]
    forward = np.empty_like(evidence)
    start = np.full(n_states, -np.inf)
    start[model.first] = model.log_start
    score = start + evidence[0]
    forward[0] = score - logsumexp(score)
    for t in range(1, len(evidence)):
        score = logsumexp(forward[t - 1][:, None] + transitions, axis=0) + evidence[t]
        forward[t] = score - logsumexp(score)
    backward = np.zeros_like(evidence)
    for t in range(len(evidence) - 1, 0, -1):
        score = logsumexp(transitions + (evidence[t] + backward[t])[None, :], axis=1)
        backward[t - 1] = score - score.max()
    states = forward + backward
    classes = np.full((len(evidence), model.n_classes), -np.inf)
    for c in range(model.n_classes):
        classes[:, c] = logsumexp(states[:, model.state_class == c], axis=1)
    return np.argmax(classes, axis=1)


def error_breakdown(recognizer, items, names):
    """Counts of the action frames' errors by kind, position and confused pair."""
    labels_of = np.append(recognizer.classes_, -1)
    counts = dict.fromkeys(
        ["frames", "right", "none, boundary", "none, inside", "other action, boundary",
         "other action, inside", "head right", "smoothed right", "background",
         "background kept"], 0,
    )  # fmt: skip
    majority = {"right": [0, 0], "no action": [0, 0], "another action": [0, 0]}
    by_tenth = np.zeros((3, 10))  # final errors, head errors, frames
    pairs, summed_right, n_segments = {}, 0, 0
    for frames, true, segments in items:
        labels = np.asarray(segment(recognizer, frames)[0], dtype=np.int64)
        log_posterior = recognizer.fresh()._log_posterior(frames)
        head = labels_of[np.argmax(log_posterior, axis=1)]
        smoothed = labels_of[smoothed_marginals(recognizer, log_posterior)]
        counts["background"] += np.count_nonzero(true == -1)
        counts["background kept"] += np.count_nonzero(labels[true == -1] == -1)
        for start, end, label in segments:
            at = np.arange(start, end + 1)
            found = labels[at]
            near = np.minimum(at - start, end - at) < BOUNDARY_FRAMES
            none, other = found == -1, (found != -1) & (found != label)
            counts["frames"] += len(at)
            counts["right"] += np.count_nonzero(found == label)
            counts["head right"] += np.count_nonzero(head[at] == label)
            counts["smoothed right"] += np.count_nonzero(smoothed[at] == label)
            counts["none, boundary"] += np.count_nonzero(none & near)
            counts["none, inside"] += np.count_nonzero(none & ~near)
            counts["other action, boundary"] += np.count_nonzero(other & near)
            counts["other action, inside"] += np.count_nonzero(other & ~near)
            for wrong in found[other]:
                pairs[label, wrong] = pairs.get((label, wrong), 0) + 1
            tenth = (at - start) * 10 // len(at)
            np.add.at(by_tenth[0], tenth, found != label)
            np.add.at(by_tenth[1], tenth, head[at] != label)
            np.add.at(by_tenth[2], tenth, 1)
            values, frequency = np.unique(found, return_counts=True)
            most = values[np.argmax(frequency)]
            kind = "right" if most == label else "no action" if most == -1 else "another action"
            majority[kind][0] += 1
            majority[kind][1] += np.count_nonzero(found != label)
            # The true segment classified by its frames' summed evidence (true boundaries).
            summed_right += (
                recognizer.classes_[np.argmax(log_posterior[at, :-1].sum(axis=0))] == label
            )
            n_segments += 1
    n = counts["frames"]
    print(
        f'  frame accuracy (action frames) {counts["right"] / n:.3f}; "no action" kept '
        f"{counts['background kept'] / counts['background']:.3f}; the action frames' errors:"
    )
    for kind in (
        "none, boundary",
        "none, inside",
        "other action, boundary",
        "other action, inside",
    ):
        print(f"    labelled {kind:<24} {counts[kind] / n:.3f} of the action frames")
    print(f"  (boundary: within {BOUNDARY_FRAMES} frames of the true segment's start or end)")
    print("  true segments by the label most of their frames get:")
    for kind, (segments_, wrong) in majority.items():
        print(
            f"    {kind:<15} {segments_ / n_segments:.3f} of the segments, their wrong frames "
            f"{wrong / n:.3f} of the action frames"
        )
    print(
        "  error rate by tenth of the true segment, final labels: "
        f"{np.round(by_tenth[0] / by_tenth[2], 2).tolist()}"
    )
    print(
        "  the same, the head's most likely class per frame:        "
        f"{np.round(by_tenth[1] / by_tenth[2], 2).tolist()}"
    )
    print(
        f"  the head's most likely class per frame: frame accuracy {counts['head right'] / n:.3f}; "
        f"true segments classified by their frames' summed evidence: {summed_right / n_segments:.3f}"
    )
    print(
        "  posterior marginals of the decoder's model, forward-backward over the whole "
        f"recording (a bound for any decoder of this evidence): {counts['smoothed right'] / n:.3f}"
    )
    top = sorted(pairs.items(), key=lambda item: -item[1])[:6]
    print("  most confused (true -> labelled, frames): " + "; ".join(
        f"{names[a]} -> {names[b]} {c}" for (a, b), c in top))  # fmt: skip


def precog_diagnose(data, args, train):
    """Where the action frames' errors come from, inside the training persons only."""
    for trained, run in DIAGNOSIS_HALVES:
        fit_on = train[np.isin(data.person[train], trained)]
        run_on = train[np.isin(data.person[train], run)]
        recognizer = precog_models(args)[DEFAULT_ROW]([data.frames[i] for i in fit_on],
                                                      [data.labels[i] for i in fit_on])  # fmt: skip
        items = [(data.frames[i], data.labels[i], data.segments[i]) for i in run_on]
        print(f"\nThe default, persons {trained} train, the recordings of persons {run} run:")
        error_breakdown(recognizer, items, data.action_names)
    print("\nChanges scored by leave-one-person-out inside persons 1-6 (mean ± sd over the six "
          "left-out persons of their recordings' mean):")  # fmt: skip
    rows, per_person = {}, {}
    for name, settings in DIAGNOSIS_HEADS.items():
        folds = []
        for person in PRECOG_TRAIN_PERSONS:
            inner = train[data.person[train] != person]
            left_out = train[data.person[train] == person]
            fitted = StreamRecognizer(layout="kinect_v1", random_state=args.seed,
                                      **settings).fit([data.frames[i] for i in inner],
                                                      [data.labels[i] for i in inner])  # fmt: skip
            folds.append((fitted, [(data.frames[i], data.labels[i], data.segments[i])
                                   for i in left_out]))  # fmt: skip
        lags = DIAGNOSIS_LAGS if name == "default" else DIAGNOSIS_LAGS[:1]
        for lag in lags:
            means = [mean_scores(scored_recordings(with_settings(fitted, lag=lag), items))
                     for fitted, items in folds]  # fmt: skip
            per_person[f"{name} lag={lag}"] = means
            rows[f"{name} lag={lag}"] = {
                c: (np.mean([m[c][0] for m in means]), np.std([m[c][0] for m in means]))
                for c in COLUMNS
            }
    print_table(rows)
    print_paired_gains(per_person, PAIRED_COLUMNS)


# The scores whose person-by-person gains over the default --diagnose prints.
PAIRED_COLUMNS = ("frame acc", "F1@0.5", "edit")


def print_paired_gains(per_person, columns):
    """Mean ± standard error of every row's paired differences from the first, person by person."""
    (base_name, base), *others = per_person.items()
    print(f"\nGains over {base_name!r}, person by person (mean ± standard error of the paired "
          "differences):")  # fmt: skip
    width = max(len(name) for name, _ in others) + 2
    for name, means in others:
        cells = []
        for c in columns:
            gains = np.array([m[c][0] - b[c][0] for m, b in zip(means, base, strict=True)])
            error = gains.std(ddof=1) / np.sqrt(len(gains))
            cells.append(f"{c} {gains.mean():+.3f} ± {error:.3f}")
        print(f"  {name:<{width}}" + "; ".join(cells))


def precog_main(args):
    data = load_precog()
    n_frames = sum(len(f) for f in data.frames)
    print(
        f"PRECOG 2016: {len(data.frames)} recordings of {len(np.unique(data.person))} persons, "
        f"{sum(len(s) for s in data.segments)} actions, {n_frames} frames, "
        f"{np.mean(np.concatenate(data.labels) == -1):.0%} no action; skipped "
        f"{[i for i, _ in data.skipped]}"
    )
    train = np.flatnonzero(np.isin(data.person, PRECOG_TRAIN_PERSONS))
    test = np.flatnonzero(~np.isin(data.person, PRECOG_TRAIN_PERSONS))
    if args.latency_only:
        # The default (the map-votes head) and the k-NN head, timed in one run.
        models = precog_models(args)
        streams = [Bunch(frames=data.frames[i]) for i in test]
        for name in list(models)[:2]:
            model = models[name]([data.frames[i] for i in train], [data.labels[i] for i in train])
            latency(model.fresh(), data.frames[test[0]][:100])  # compiled kernels loaded
            print(f"\n{name}:", end="")
            print_latency(model, streams, args)
        return 0
    if args.diagnose:
        precog_diagnose(data, args, train)
        return 0
    if args.select:
        print("\nLeave one training person out (persons 1-6; mean ± sd over the six left-out "
              "persons of their recordings' mean):")  # fmt: skip
        precog_select(data, args, train)
    print("\nPersons 1-6 train (whole recordings), 7-12 test (scored once; mean ± sd over the "
          f"{len(test)} test recordings):")  # fmt: skip
    rows, default, fitted = precog_split_rows(data, args, train, test)
    if args.figure:
        shown = {
            "map-votes head (default)": fitted[DEFAULT_ROW],
            "k-NN head": fitted[NEIGHBOURS_ROW],
        }
        draw_recording(shown, data, test[0], args.figure)
    print_table({name: mean_scores(per) for name, per in rows.items()})
    print(
        "offline, each true test action classified whole by make_action_pipeline(): "
        f"accuracy {offline_upper_bound(data, train, test, args.seed):.3f}"
    )
    print(f"default settings: {default.get_params(deep=False)}")
    if args.lopo:
        print("\nLeave one person out over all 12 persons (mean ± sd over the 12 left-out "
              "persons of their recordings' mean):")  # fmt: skip
        folds = {}
        for fold_train, fold_test in LeaveOneGroupOut().split(data.frames, groups=data.person):
            print(f" person {data.person[fold_test[0]]} left out", flush=True)
            fold_rows, *_ = precog_split_rows(data, args, fold_train, fold_test)
            for name, per in fold_rows.items():
                means = mean_scores(per)
                folds.setdefault(name, []).append({c: means[c][0] for c in COLUMNS})
        print_table({name: mean_scores(per) for name, per in folds.items()})
    print_latency(default, [Bunch(frames=data.frames[i]) for i in test], args)
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--generated", action="store_true", help="use make_skeleton_actions")
    parser.add_argument(
        "--data", choices=["msr_action3d", "precog"], default="msr_action3d",
        help="msr_action3d: streams built from its cut-out actions; precog: real recordings",
    )  # fmt: skip
    parser.add_argument(
        "--lopo", action="store_true", help="precog: also leave one person out over all 12"
    )
    parser.add_argument(
        "--diagnose", action="store_true",
        help="precog: where the action frames' errors come from, training persons only",
    )  # fmt: skip
    parser.add_argument(
        "--figure", default=None, help="precog: draw the first test recording's segments here"
    )
    parser.add_argument("--subset", default=None, help="action subset, e.g. AS1 (default: all)")
    parser.add_argument(
        "--idle",
        type=int,
        nargs=2,
        default=None,
        metavar=("LOW", "HIGH"),
        help="uniform idle gaps of LOW-HIGH frames instead of realistic ones",
    )
    parser.add_argument(
        "--select",
        action="store_true",
        help="choose the settings by leave-one-training-subject-out first",
    )
    parser.add_argument("--latency-frames", type=int, default=3000)
    parser.add_argument(
        "--latency-only",
        action="store_true",
        help="fit the default recognizer only and time update (a short run under the timing "
        "lock; the tables are deterministic and need none)",
    )
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

    if args.data == "precog" and not args.generated:
        if not os.environ.get("SKSOM_DATA"):
            print("SKSOM_DATA is not set: skipping the PRECOG streaming benchmark.")
            return 0
        return precog_main(args)
    data, title = load(args)
    if data is None:
        print(
            "SKSOM_DATA is not set: skipping the MSR-Action3D streaming benchmark "
            "(set it, or pass --generated)."
        )
        return 0
    settings = {}
    if args.select:
        print(
            "Leave-one-training-subject-out (subjects 1, 3, 5, 7, 9; mean ± sd over the "
            "five left-out subjects):"
        )
        rows, shown_rows, settings = select(data, args)
        print_table(rows)
        print("\nthe label shown at the moment, with the best of these by mean F1@0.5:")
        print_table(shown_rows)
        print(
            f"chosen: {settings} (F1@0.5, then the shown labels' balanced accuracy among "
            f"delays <= {MAX_DELAY:g})\n"
        )

    X, y, groups = subset(data, TRAIN_SUBJECTS)
    test_subjects = [s for s in np.unique(data.subject) if s not in TRAIN_SUBJECTS]
    streams = subject_streams(data, test_subjects, args)
    n_frames = sum(len(s.frames) for s in streams)
    background = np.mean(np.concatenate([s.labels for s in streams]) == -1)
    print(
        f"{title}: {len(X)} training sequences; {len(streams)} test streams, "
        f"{sum(len(s.segments) for s in streams)} actions, {n_frames} frames, "
        f"{background:.0%} background"
    )

    start = time.perf_counter()
    recognizer = StreamRecognizer(random_state=args.seed, **settings).fit(X, y, groups)
    fitted = time.perf_counter() - start
    if args.latency_only:
        latency(recognizer.fresh(), streams[0].frames[:100])  # compiled kernels loaded
        print_latency(recognizer, streams, args)
        return 0
    window_head = StreamRecognizer(random_state=args.seed, **WINDOW_HEAD).fit(X, y, groups)
    map_head = StreamRecognizer(random_state=args.seed, **MAP_HEAD).fit(X, y, groups)
    neighbours = StreamRecognizer(random_state=args.seed, **NEIGHBOURS_HEAD).fit(X, y, groups)
    pipeline = make_action_pipeline(random_state=args.seed).fit(X, y)
    print(
        f"stream recognizer (front end, head and decoder) fitted in {fitted:.1f} s; "
        f"{recognizer.get_params(deep=False)}"
    )

    rows = {}
    for decoder in ("hsmm", "hmm", "change"):
        rows[f"StreamRecognizer, decoder={decoder}"] = scored(
            with_settings(recognizer, decoder=decoder), streams
        )
    rows["StreamRecognizer, head=map, decoder=hsmm"] = scored(map_head, streams)
    rows["StreamRecognizer, head=neighbours, decoder=hsmm"] = scored(neighbours, streams)
    rows["StreamRecognizer, head=window, decoder=hsmm"] = scored(window_head, streams)
    rows["true segmentation given, hierarchy offline (upper bound)"] = given_true_segmentation(
        pipeline, streams
    )
    print("\nTest subjects (scored once; mean ± sd over the five test streams):")
    print_table(rows)
    print_latency(recognizer, streams, args)
    return 0


def print_latency(recognizer, streams, args):
    frames = np.concatenate([s.frames for s in streams])[: args.latency_frames]
    wall, cpu = latency(recognizer.fresh(), frames)
    print(
        f"\nStreamRecognizer.update() over {len(frames)} frames on one core (load average "
        f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores):"
    )
    for name, times in (("wall", wall), ("CPU", cpu)):
        p50, p99 = np.percentile(times, [50, 99])
        print(f"  {name:>4} time  p50 {p50:.2f} ms  p99 {p99:.2f} ms  max {times.max():.1f} ms")


if __name__ == "__main__":
    sys.exit(main())
