"""Actions involving objects: the hybrid actor + object classifier against actor-only models.

Usage::

    python benchmarks/bench_objects.py [--seeds 0 1 2] [--repetitions 3]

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
"""

import argparse
import time

import numpy as np

from sksom.datasets import make_object_actions
from sksom.model_selection import CrossSubjectSplit
from sksom.objects import ActorObjectClassifier, hand_object_relations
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
    for seed in args.seeds:
        data = make_object_actions(
            n_repetitions=args.repetitions, n_objects=(2, 5), random_state=seed
        )
        for name, make in MODELS.items():
            results[name].append(evaluate(make(), data.scenes, data.action_object, data.subject))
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
    widths = [max(len(row[k]) for row in rows + [columns]) for k in range(len(columns))]
    for row in [columns, ["-" * w for w in widths]] + rows:
        print("| " + " | ".join(cell.ljust(w) for cell, w in zip(row, widths)) + " |")


if __name__ == "__main__":
    main()
