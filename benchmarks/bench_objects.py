"""Actions involving objects: the hybrid actor + object classifier against actor-only models.

Usage::

    python -m benchmarks.bench_objects [--seeds 0 1 2] [--repetitions 3]

On scenes of :func:`~sksom.datasets.make_object_actions` (10 subjects, five
actions on objects and a wave, 2-5 objects per scene, default noise, lost
tracking and missed object frames), with the cross-subject protocol
(train on subjects 1, 3, 5, 7, 9; test on the others), it measures the
accuracy of the action, of the object acted on (-1 for none) and of both
together for:

- the actor-only SOM hierarchy (``make_action_pipeline``) and the actor-only
  SVM baseline (``make_svm_baseline``) on the skeletons; as they see no
  objects, their object is the one the hand came nearest to (-1 when the
  predicted action acted on no object in training);
- :class:`~sksom.objects.ActorObjectClassifier` with each of them as its
  actor path, given the same scenes.

A last column repeats the object accuracy on the same test scenes with one
more object added: a *decoy* resting 2 cm in front of the acting hand's
starting position, so that it is nearer to the hand than the acted-on
object both at the start and at the closest approach, but never moves.

Every model is fitted once per data seed; the table gives the mean over the
seeds (and the range), and the ratio of action accuracy to the actor-only
hierarchy's.

Two more tables compare the causal stream (``predict_stream``, the decisions
of :class:`~sksom.objects.ActorObjectStream`) of the hybrid with the
hierarchy actor against ``predict`` on the frames received so far (what the
stream computed before, re-predicting the whole prefix at every frame):

- the accuracy of both after a fraction of every test scene (25, 50, 75 and
  100% of its frames), and how often the stream's last decision is
  ``predict``'s on the whole scene;
- the time per frame of both, fed frame by frame, on scenes of a few lengths
  (a test scene's frames repeated), as the ratio of the old to the new from
  one run on the model of the first seed.
"""

import argparse
import math
import os
import time

import numpy as np

from sksom.datasets import make_object_actions
from sksom.model_selection import CrossSubjectSplit
from sksom.objects import ActorObjectClassifier, ActorObjectStream, hand_object_relations
from sksom.pipelines import make_action_pipeline, make_svm_baseline
from sksom.skeleton import get_layout

ACTING_HAND = get_layout("msr_action3d").index("left_hand")
DECOY_OFFSET = np.array([0.0, 0.0, 0.02])


class NearestObjectRule:
    """An actor-only classifier, plus the object nearest to the hand as the object."""

    def __init__(self, actor):
        self.actor = actor

    def fit(self, scenes, Y):
        self.actor.fit([skeleton for skeleton, _ in scenes], Y[:, 0])
        actions = np.unique(Y[:, 0])
        self.objectless_ = [a for a in actions if np.mean(Y[Y[:, 0] == a, 1] == -1) > 0.5]
        return self

    def predict(self, scenes):
        actions = self.actor.predict([skeleton for skeleton, _ in scenes])
        nearest = np.array(
            [
                np.argmin(np.nan_to_num(np.nanmin(rel[:, :, 3], axis=0), nan=np.inf))
                for rel in hand_object_relations(scenes)
            ]
        )
        return np.column_stack([actions, np.where(np.isin(actions, self.objectless_), -1, nearest)])


MODELS = {
    "hierarchy, actor only + nearest object": lambda: NearestObjectRule(
        make_action_pipeline(random_state=0)
    ),
    "SVM, actor only + nearest object": lambda: NearestObjectRule(make_svm_baseline()),
    "ActorObjectClassifier (hierarchy actor)": lambda: ActorObjectClassifier(random_state=0),
    "ActorObjectClassifier (SVM actor)": lambda: ActorObjectClassifier(
        make_svm_baseline(), random_state=0
    ),
}


def with_decoy(scene):
    """The scene plus a resting object just in front of the acting hand's first position."""
    skeleton, objects = scene
    decoy = np.broadcast_to(skeleton[0, ACTING_HAND] + DECOY_OFFSET, (len(skeleton), 1, 3))
    return skeleton, np.concatenate([objects, decoy], axis=1)


STREAMED = "ActorObjectClassifier (hierarchy actor)"
FRACTIONS = (0.25, 0.5, 0.75, 1.0)
STREAM_LENGTHS = (40, 100, 200, 400)


def stream_against_predict(model, scenes, Y):
    """Per test scene: right after each fraction (stream, prefix predict), and final agreement.

    Returns arrays ``(n, len(FRACTIONS), 2)`` of correct action / object for the
    stream and for ``predict`` on the prefix, and ``(n,)`` agreement at the end.
    """
    stream, prefix, agree = [], [], []
    for (skeleton, objects), target in zip(scenes, Y, strict=True):
        ends = [max(1, math.ceil(f * len(skeleton))) for f in FRACTIONS]
        online = model.predict_stream((skeleton, objects), min_frames=1)[np.array(ends) - 1]
        offline = model.predict([(skeleton[:t], objects[:t]) for t in ends])
        stream.append(online.astype(np.int64) == target)
        prefix.append(offline.astype(np.int64) == target)
        agree.append(bool((online[-1] == offline[-1]).all()))
    return np.array(stream), np.array(prefix), np.array(agree)


class PrefixStream:
    """The stream before the causal one: ``predict`` on all frames received, at every frame."""

    def __init__(self, classifier):
        self.classifier = classifier
        self.skeleton, self.objects = [], []

    def update(self, skeleton_frame, objects_frame):
        self.skeleton.append(skeleton_frame)
        self.objects.append(objects_frame)
        return self.classifier.predict([(np.stack(self.skeleton), np.stack(self.objects))])[0]


def seconds_per_frame(stream, skeleton, objects):
    start = time.perf_counter()
    for s, o in zip(skeleton, objects, strict=True):
        stream.update(s, o)
    return (time.perf_counter() - start) / len(skeleton)


def time_streams(model, scene):
    """Seconds per frame of the causal and the prefix stream on the scene repeated to lengths."""
    rows = []
    for length in STREAM_LENGTHS:
        skeleton, objects = (np.resize(a, (length, *a.shape[1:])) for a in scene)
        causal = seconds_per_frame(ActorObjectStream(model), skeleton, objects)
        prefix = seconds_per_frame(PrefixStream(model), skeleton, objects)
        rows.append((length, causal, prefix))
    return rows


def print_table(columns, rows):
    widths = [max(len(row[k]) for row in rows + [columns]) for k in range(len(columns))]
    for row in [columns, ["-" * w for w in widths]] + rows:
        print("| " + " | ".join(cell.ljust(w) for cell, w in zip(row, widths)) + " |")


def spread(values):
    values = np.asarray(values, dtype=np.float64)
    return f"{values.mean():.3f} ({values.min():.3f}-{values.max():.3f})"


def evaluate(model, scenes, Y, subject):
    train, test = next(CrossSubjectSplit().split(scenes, Y, subject))
    start = time.perf_counter()
    model.fit([scenes[i] for i in train], Y[train])
    predicted = model.predict([scenes[i] for i in test])
    elapsed = time.perf_counter() - start
    correct = predicted.astype(np.int64) == Y[test]
    decoyed = model.predict([with_decoy(scenes[i]) for i in test])[:, 1].astype(np.int64)
    return (
        correct[:, 0].mean(), correct[:, 1].mean(), correct.all(axis=1).mean(),
        np.mean(decoyed == Y[test, 1]), elapsed,
    )  # fmt: skip


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--repetitions", type=int, default=3)
    args = parser.parse_args()
    results = {name: [] for name in MODELS}
    streamed, timings = [], None
    for seed in args.seeds:
        data = make_object_actions(
            n_repetitions=args.repetitions, n_objects=(2, 5), random_state=seed
        )
        for name, make in MODELS.items():
            model = make()
            results[name].append(evaluate(model, data.scenes, data.action_object, data.subject))
            if name != STREAMED:
                continue
            test = np.flatnonzero(~np.isin(data.subject, (1, 3, 5, 7, 9)))
            test_scenes = [data.scenes[i] for i in test]
            streamed.append(stream_against_predict(model, test_scenes, data.action_object[test]))
            if timings is None:
                timings = time_streams(model, test_scenes[0])
    n_test = int(np.sum(~np.isin(data.subject, (1, 3, 5, 7, 9))))
    print(
        f"make_object_actions(n_repetitions={args.repetitions}, n_objects=(2, 5), "
        f"random_state={args.seeds}): {len(data.scenes)} scenes, "
        f"{len(data.action_names)} actions; cross-subject, {n_test} test scenes per seed."
    )
    columns = ["model", "action accuracy", "object accuracy", "both right",
               "object, with decoy", "action vs hierarchy", "fit + predict (s)"]  # fmt: skip
    reference = np.mean([r[0] for r in results["hierarchy, actor only + nearest object"]])
    rows = []
    for name, runs in results.items():
        runs = np.array(runs)
        mean = runs.mean(axis=0)
        rows.append(
            [name]
            + [f"{mean[k]:.3f} ({runs[:, k].min():.3f}-{runs[:, k].max():.3f})" for k in range(4)]
            + [f"{mean[0] / reference:.2f}", f"{mean[4]:.1f}"]
        )
    print_table(columns, rows)
    print(f"\nThe causal stream of {STREAMED} against predict on the frames so far "
          "(mean over the seeds, range in brackets):\n")  # fmt: skip
    columns = ["frames observed", "stream: action", "stream: object", "stream: both",
               "predict on them: action", "predict on them: object", "predict on them: both"]  # fmt: skip
    rows = []
    for j, fraction in enumerate(FRACTIONS):
        row = [f"{fraction:.0%}"]
        for which in (0, 1):  # stream, prefix predict
            per_seed = [runs[which][:, j] for runs in streamed]
            row += [spread([c[:, k].mean() for c in per_seed]) for k in (0, 1)]
            row.append(spread([c.all(axis=1).mean() for c in per_seed]))
        rows.append(row)
    print_table(columns, rows)
    agreement = spread([runs[2].mean() for runs in streamed])
    print(f"\nLast decision of the stream equal to predict on the whole scene: {agreement}.")
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"\nTime per frame fed frame by frame (one run, load average {load}):\n")
    columns = ["scene length (frames)", "causal stream (ms)", "predict on the prefix (ms)",
               "prefix / causal"]  # fmt: skip
    rows = [[str(n), f"{1e3 * causal:.2f}", f"{1e3 * prefix:.2f}", f"{prefix / causal:.1f}"]
            for n, causal, prefix in timings]  # fmt: skip
    print_table(columns, rows)


if __name__ == "__main__":
    main()
