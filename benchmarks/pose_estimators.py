"""What 2-D keypoints and missing joints cost: MSR-Action3D through a pinhole camera, joints removed.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators               # MSR and PRECOG
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --part msr    # MSR only
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --seeds 0 1 2
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --part select  # 2-D choices
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --part filling  # missing joints
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --part stream_filling --seeds 0 1
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --part diagnose --seeds 0 1 2
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --part weights --seeds 0 1 2
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --part joint_error --seeds 0
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --part directions
    SKSOM_DATA=/path/to/data python -m benchmarks.pose_estimators --part labelling
    python -m benchmarks.pose_estimators --compare-folds ONE.log OTHER.log  # two filling runs

MSR-Action3D, cross-subject (train on subjects 1, 3, 5, 7, 9, test once on the
others; every setting is a default, none chosen on the test subjects):

- ``3-D``: the sensor's skeletons (metres), the ``msr_action3d`` layout;
- ``2-D``: the same joints through a pinhole camera at the sensor, ``(x / z,
  y / z)``, with a 2-D copy of the layout (``n_dims=2``), as a pose estimator
  on the sensor's colour image would see them;
- ``... 10 % / 30 % missing``: joints removed (NaN) in the training and the
  test sequences, in runs of 4-12 frames (as occlusions are) placed at random
  in every joint's track until about that fraction of the joint-frames is
  gone (the fraction reached is printed); the cleaning step fills them from
  the joint's own track blended with its pose model (``--pose-model`` sets
  another filling, ``none`` the tracks only).

Models: the default hierarchy (``make_action_pipeline``), the SVM baseline and
the Moving Pose baseline, each with the layout of the data. Every row is the
mean ± std over ``--seeds`` (the model's ``random_state`` and the removal of
joints; the baselines are deterministic, so their spread on complete data is 0).

``--part select`` compares the 2-D choices (ego frame, the depth of the bones
from their foreshortening, the first map's size, then the moving pose's
weights and smoothing and the projection around the 2-D default) by leave-one-subject-out on
the training subjects only (the test subjects are not read). The hierarchy is
deterministic given its data (PCA initialisation, batch training), so one seed
is enough for complete data. ``--part filling`` compares the filling of
missing joints the same way, in 3-D and 2-D with 10 % and 30 % of the joints
missing; there ``--seeds`` also draws the missing joints.

PRECOG 2016 (``--part precog``): the ``StreamRecognizer`` trained on the
labelled actions cut out of the recordings of persons 1-6 and run on the
continuous recordings of persons 7-12, complete and with joints removed as
above (training and test); frame accuracy on the action frames and segment F1
at IoU 0.5, mean ± std over the seeds. ``--part stream_filling`` compares how
the stream recognizer fills missing joints inside the training persons only:
trained on the actions of persons 1-3, run on the recordings of persons 4-6,
and the reverse.

``--part diagnose`` looks into the hierarchy's loss in 3-D with 10 % of the
joints missing, per seed and filling: the test sequences it loses against
complete data (true and predicted actions), how often their most moving joints
are missing against the sequences kept, and the accuracy with joints missing
in the training or the test sequences only. It reads the test subjects, to
explain a result, not to choose anything.

``--part joint_error`` measures the fillings on the joints themselves: fitted on the
training subjects but subject 1, the hidden joints of subject 1 against their true positions.

``--part directions`` asks inside the training subjects, fold by fold against
the 2-D default, whether bones' directions in place of the joints' positions
help 2-D keypoints; ``--part labelling`` the same for the likelihood layer's round-5
defaults (activation contrast 8 and the class prior, chosen on 3-D data sets) against the
labelling the 2-D defaults were chosen with. ``--compare-folds`` reads two saved ``--part filling``
outputs (their ``folds`` lines) and prints their differences fold by fold.

``--part weights`` asks, inside the training subjects (leave-one-subject-out,
3-D, 10 % missing), whether frames whose joints were filled should count
less: a frame weight (the share of the joints seen in the frames its moving
pose reads) in the likelihood layer's class counts and in its mean over a
sequence's frames, or the first map trained on the frames seen (nearly)
whole only.
"""

import argparse
import dataclasses
import time
from unittest import mock

import numpy as np
from sklearn.base import clone
from sklearn.model_selection import LeaveOneGroupOut, cross_val_score

from sksom.datasets import PRECOG_TRAIN_PERSONS, cut_out_actions, load_msr_action3d, load_precog
from sksom.online import StreamRecognizer, _stream_recognizer, frame_accuracy, segment, segment_f1
from sksom.pipelines import make_action_pipeline, make_moving_pose_baseline, make_svm_baseline
from sksom.preprocessing import ForeshorteningDepth

TRAIN_SUBJECTS = (1, 3, 5, 7, 9)
RUN_LENGTHS = (4, 12)  # frames of a run of a missing joint: uniform in this range


def pinhole(sequences):
    """Image coordinates ``(x / z, y / z)`` of a camera at the sensor; lost frames stay NaN."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return [s[..., :2] / s[..., 2:] for s in sequences]


def image_layout(layout):
    """The 2-D copy of MSR-Action3D's layout that the pinhole image's keypoints have."""
    return dataclasses.replace(layout, name="msr_action3d_2d", n_dims=2)


def remove_in_runs(sequences, fraction, rng):
    """Copies of the sequences with runs of every joint's track set to NaN.

    Runs of ``RUN_LENGTHS`` frames start at random frames, as many per track
    as cover ``fraction`` of it on average once overlaps are counted (``n =
    -(T + L_max - 1) / L * log(1 - fraction)`` for runs of mean length ``L``
    that may start up to ``L_max - 1`` frames before the track).
    """
    mean_length = np.mean(RUN_LENGTHS)
    reach = RUN_LENGTHS[1] - 1
    removed = []
    for seq in sequences:
        n_frames, n_joints = seq.shape[:2]
        n_runs = rng.poisson(-(n_frames + reach) / mean_length * np.log1p(-fraction), size=n_joints)
        joints = np.repeat(np.arange(n_joints), n_runs)
        # Runs may start before the first frame, so the ends of a track are covered as often.
        starts = rng.integers(-RUN_LENGTHS[1] + 1, n_frames, size=len(joints))
        lengths = rng.integers(RUN_LENGTHS[0], RUN_LENGTHS[1] + 1, size=len(joints))
        ends = np.clip(starts + lengths, 0, n_frames + 1)
        starts = np.clip(starts, 0, None)
        missing = np.zeros((n_frames + 2, n_joints), dtype=np.int64)
        np.add.at(missing, (starts, joints), 1)
        np.add.at(missing, (ends, joints), -1)
        copy = np.array(seq, dtype=np.float64)
        copy[missing.cumsum(axis=0)[:n_frames] > 0] = np.nan
        removed.append(copy)
    return removed


def missing_fraction(sequences):
    return np.mean(np.concatenate([np.isnan(s).any(axis=2).ravel() for s in sequences]))


def _msr_data(data):
    """(dims, sequences, layout): the sensor's 3-D skeletons and their pinhole image."""
    layout_2d = image_layout(data.layout)
    return [("3-D", data.sequences, data.layout), ("2-D", pinhole(data.sequences), layout_2d)]


def msr_conditions(data, fractions, seed):
    """(name, sequences, layout) of every MSR condition, joints removed with ``seed``."""
    for dims, sequences, layout in _msr_data(data):
        yield dims, sequences, layout
        for fraction in fractions:
            rng = np.random.default_rng([seed, round(100 * fraction)])
            yield f"{dims} {fraction:.0%} missing", remove_in_runs(sequences, fraction, rng), layout


def msr_models(layout, seed, pose_model=None):
    """The models, their missing joints filled with ``pose_model`` (the cleaning step's;
    ``"none"``: from the tracks only; ``None``: the cleaning step's default)."""
    models = {
        "hierarchy": make_action_pipeline(layout=layout, random_state=seed),
        "SVM": make_svm_baseline(layout=layout, random_state=seed),
        "Moving Pose": make_moving_pose_baseline(layout=layout),
    }
    if pose_model is None:
        return models
    pose_model = None if pose_model == "none" else pose_model
    return {name: model.set_params(clean__pose_model=pose_model) for name, model in models.items()}


def run_msr(seeds, fractions, pose_model=None):
    data = load_msr_action3d()
    train = np.isin(data.subject, TRAIN_SUBJECTS)
    scores, reached = {}, {}
    for seed in seeds:
        for name, sequences, layout in msr_conditions(data, fractions, seed):
            X_train = [s for s, t in zip(sequences, train, strict=True) if t]
            X_test = [s for s, t in zip(sequences, train, strict=True) if not t]
            reached.setdefault(name, []).append(missing_fraction(sequences))
            for model_name, model in msr_models(layout, seed, pose_model).items():
                start = time.perf_counter()
                model.fit(X_train, data.target[train])
                score = model.score(X_test, data.target[~train])
                scores.setdefault((name, model_name), []).append(score)
                print(f"  seed {seed} {name:<18s} {model_name:<12s} {score:.3f} "
                      f"({time.perf_counter() - start:.0f} s)", flush=True)  # fmt: skip
    _print_table(
        "MSR-Action3D cross-subject (train 1,3,5,7,9 / test 2,4,6,8,10), accuracy",
        scores, reached, seeds,
    )  # fmt: skip


def _print_table(title, scores, reached, seeds, columns=("accuracy",)):
    print(f"\n{title}, mean ± std over seeds {', '.join(map(str, seeds))}")
    models = list(dict.fromkeys(model for _, model in scores))
    print(f"| data | joints missing | {' | '.join(models)} |")
    print("|---|---|" + "---|" * len(models))
    for name in reached:
        complete = name.split()[0]
        cells = []
        for model in models:
            values = np.asarray(scores[name, model])
            cell = f"{values.mean():.3f} ± {values.std():.3f}"
            if name != complete:
                cell += f" ({100 * (values.mean() - np.mean(scores[complete, model])):+.1f})"
            cells.append(cell)
        print(f"| {name} | {100 * np.mean(reached[name]):.1f} % | {' | '.join(cells)} |")


# The 2-D choices compared inside the training subjects (--part select): options of
# make_action_pipeline, then parameters of its steps (set_params).
_MAP_60 = {"first_n_rows": 60, "first_n_columns": 60}  # the 3-D default's first map
CHOICES_2D = {
    "no ego frame, link scaling (the 3-D default)": (
        {"ego": None, "link_scaling": True, "foreshortening": False, **_MAP_60}, {},
    ),
    "ego frame in the image, link scaling": (
        {"ego": "robust", "link_scaling": True, "foreshortening": False, **_MAP_60}, {},
    ),
    "ego frame in the image (the former 2-D default)": (
        {"ego": "robust", "foreshortening": False, **_MAP_60}, {},
    ),
    "no ego frame": ({"ego": None, "foreshortening": False, **_MAP_60}, {}),
    "ego frame in the image, bone depth": (
        {"ego": "robust", "foreshortening": True, **_MAP_60}, {},
    ),
    "no ego frame, bone depth": ({"ego": None, "foreshortening": True, **_MAP_60}, {}),
    "no ego frame, bone depth from the longest": (
        {"ego": None, "foreshortening": True, **_MAP_60}, {"depth__quantile": 1.0},
    ),
    "no ego frame, bone depth from the 75 % quantile": (
        {"ego": None, "foreshortening": True, **_MAP_60}, {"depth__quantile": 0.75},
    ),
    "no ego frame, bone depth, first map 70 x 70 (the 2-D default)": ({}, {}),
    "no ego frame, bone depth, first map 80 x 80": (
        {"first_n_rows": 80, "first_n_columns": 80}, {},
    ),
    # Around the 2-D default: the moving pose's weights and smoothing, the projection.
    "the 2-D default, velocity weight 0.5": ({}, {"dynamics__alpha": 0.5}),
    "the 2-D default, velocity weight 1.0": ({}, {"dynamics__alpha": 1.0}),
    "the 2-D default, acceleration weight 0.3": ({}, {"dynamics__beta": 0.3}),
    "the 2-D default, acceleration weight 0.9": ({}, {"dynamics__beta": 0.9}),
    "the 2-D default, smoothing sigma 1.5": ({}, {"dynamics__sigma": 1.5}),
    "the 2-D default, 30 principal components": ({}, {"project__estimator__n_components": 30}),
    "the 2-D default, 50 principal components": ({}, {"project__estimator__n_components": 50}),
    # Round 3, around the 2-D default: the ego frame, attention, the map's activity and size.
    "the 2-D default with the ego frame in the image": ({"ego": "robust"}, {}),
    "the 2-D default, the 15 most moving joints": ({"n_joints": 15}, {}),
    "the 2-D default, activation contrast 8": ({"activation_contrast": 8.0}, {}),
    "the 2-D default, first map 75 x 75": ({"first_n_rows": 75, "first_n_columns": 75}, {}),
    "the 2-D default, bone depth from the 95 % quantile": ({}, {"depth__quantile": 0.95}),
    "the 2-D default, likelihood smoothing 0.01": ({}, {"label__alpha": 1e-2}),
}  # fmt: skip

# How missing joints are filled (LostTrackingInterpolator), inside the training subjects.
CHOICES_MISSING = {
    "bones, cubic, blended with the pose model (the default)": {"clean__pose_model": "blend"},
    "bones, cubic, the pose model's conditional mean": {"clean__pose_model": "conditional"},
    "bones, cubic, tracks only": {"clean__pose_model": None},
    "bones, linear, tracks only": {"clean__method": "linear", "clean__pose_model": None},
    "positions, linear, tracks only": {
        "clean__relative_to": None, "clean__method": "linear", "clean__pose_model": None,
    },
}  # fmt: skip


def _inner_scores(X, data, train, seeds, options, step_params):
    """Leave-one-subject-out accuracies of every fold and seed, inside the training subjects."""
    return [
        cross_val_score(
            make_action_pipeline(random_state=seed, **options).set_params(**step_params), X,
            data.target[train], groups=data.subject[train], cv=LeaveOneGroupOut(),
        )
        for seed in seeds
    ]  # fmt: skip


def _two_d_training():
    """``(data, X, train, layout)``: the training subjects' sequences through the pinhole camera."""
    data = load_msr_action3d()
    train = np.isin(data.subject, TRAIN_SUBJECTS)
    X = [s for s, t in zip(pinhole(data.sequences), train, strict=True) if t]
    return data, X, train, image_layout(data.layout)


def run_select(seeds):
    """The 2-D choices by leave-one-subject-out on the training subjects only."""
    data, X, train, layout = _two_d_training()
    print("\n2-D choices, leave-one-subject-out on the training subjects 1, 3, 5, 7, 9")
    print("| preprocessing | inner accuracy (mean ± std over folds and seeds) |")
    print("|---|---|")
    for name, (options, step_params) in CHOICES_2D.items():
        scores = _inner_scores(X, data, train, seeds, {"layout": layout, **options}, step_params)
        print(f"| {name} | {np.mean(scores):.3f} ± {np.std(scores):.3f} |", flush=True)


class BoneDirections(ForeshorteningDepth):
    """Every joint with a parent as its bone's direction as the image shows it, a root at
    zero: the bone's image offset and its foreshortening depth (:class:`ForeshorteningDepth`'s)
    over the bone's true length, ``(dx, dy, depth) / L``, a unit vector in space up to the
    depth's sign; or, ``in_plane``, the unit vector in the image ``(dx, dy) / l`` beside
    ``depth / L``. Unlike positions it ignores the person's size and distance and the
    image's translation (``--part directions``; a trial, not a library step)."""

    def __init__(self, *, quantile=1.0, causal=False, layout=None, in_plane=False):
        super().__init__(quantile=quantile, causal=causal, layout=layout)
        self.in_plane = in_plane

    def _transform(self, batch):
        frames = super()._transform(batch).frames  # x, y and the bone's depth
        bones = self.layout_in_.bones
        bone = frames[:, bones[:, 1]] - frames[:, bones[:, 0]]
        bone[..., 2] = frames[:, bones[:, 1], 2]
        true = np.sqrt((bone**2).sum(axis=-1, keepdims=True))  # the reference where l < L
        directions = np.divide(bone, true, out=np.zeros_like(bone), where=true > 0)
        if self.in_plane:
            seen = np.sqrt((bone[..., :2] ** 2).sum(axis=-1, keepdims=True))
            directions[..., :2] = np.divide(
                bone[..., :2], seen, out=np.zeros_like(seen.repeat(2, -1)), where=seen > 0
            )
        out = np.zeros_like(frames)
        out[:, bones[:, 1]] = directions
        return batch.with_frames(out)


def compare_two_d_folds(title, variants):
    """Leave-one-subject-out on the training subjects, every variant (step parameters of
    the 2-D default, the first the reference) fold by fold against the first; one seed, as
    the hierarchy is deterministic given its data. The paired differences' standard error
    (sd with ddof=1 / sqrt(folds)) is the margin a variant must beat."""
    data, X, train, layout = _two_d_training()
    scores = {
        name: _inner_scores(X, data, train, [0], {"layout": layout}, params)[0]
        for name, params in variants.items()
    }
    print(f"\n{title}, leave-one-subject-out on the training subjects 1, 3, 5, 7, 9")
    print("| variant | inner accuracy (mean ± std over folds) | folds | less the first | 1 SE |")
    print("|---|---|---|---|---|")
    base = scores[next(iter(variants))]
    for name, values in scores.items():
        diff = values - base
        error = diff.std(ddof=1) / np.sqrt(len(diff))
        print(f"| {name} | {values.mean():.3f} ± {values.std():.3f} | "
              f"{' '.join(f'{v:.3f}' for v in values)} | {diff.mean():+.4f} ± {diff.std():.4f} | "
              f"{error:.4f} |")  # fmt: skip


def run_directions():
    """The 2-D default against bone directions in place of its positions."""
    depth = make_action_pipeline(layout=_two_d_training()[3]).named_steps["depth"]
    compare_two_d_folds("2-D bone directions", {
        "the 2-D default (positions and bone depth)": {},
        "bone directions (dx, dy, depth) / L": {"depth": BoneDirections(**depth.get_params())},
        "bone directions in the image (dx, dy) / l, depth / L": {
            "depth": BoneDirections(**depth.get_params(), in_plane=True)
        },
    })  # fmt: skip


# The likelihood layer's round-5 defaults (select_defaults.py --combined, chosen on 3-D data
# sets) against the labelling the 2-D defaults were chosen with (--part select), and round
# 5's third candidate, the thirds of the action with frames weighted by their certainty.
# Rule, declared before these rows were scored: a row replaces the 2-D default if its gain
# exceeds one standard error of the paired fold differences; else the default stays.
LABELLING_2D = {
    "the 2-D default (activation contrast 8, class prior)": {},
    "activation contrast 4": {"first__activation_contrast": 4.0},
    "classes equally likely": {"label__fit_prior": False},
    "contrast 4, classes equally likely (before round 5)": {
        "first__activation_contrast": 4.0, "label__fit_prior": False,
    },
    "thirds of the action, frames weighted by certainty": {
        "label__n_parts": 3, "label__weighting": "certainty",
    },
}  # fmt: skip


def run_labelling():
    """The 2-D default's labelling layer, round 5's against the one before it."""
    compare_two_d_folds("2-D labelling layer", LABELLING_2D)


def run_filling(seeds, fractions, fillings=None):
    """The filling of missing joints by leave-one-subject-out on the training subjects only
    (the rows of ``CHOICES_MISSING`` whose name holds one of ``fillings``; all by default)."""
    data = load_msr_action3d()
    train = np.isin(data.subject, TRAIN_SUBJECTS)
    conditions = [
        (f"{dims} {fraction:.0%} missing", sequences, layout, fraction)
        for dims, sequences, layout in _msr_data(data)
        for fraction in fractions
    ]
    print("\nMissing joints, leave-one-subject-out on the training subjects 1, 3, 5, 7, 9")
    print(f"| filling | {' | '.join(name for name, *_ in conditions)} |")
    print("|---|" + "---|" * len(conditions))
    for name, step_params in CHOICES_MISSING.items():
        if fillings and not any(part in name for part in fillings):
            continue
        cells = []
        for condition, sequences, layout, fraction in conditions:
            X = [s for s, t in zip(sequences, train, strict=True) if t]
            scores = []
            for seed in seeds:
                damaged = remove_in_runs(
                    X, fraction, np.random.default_rng([seed, round(100 * fraction)])
                )
                folds = _inner_scores(damaged, data, train, [seed], {"layout": layout}, step_params)
                # Every fold's score, so that two fillings can be compared fold by fold.
                print(f"  folds | {name} | {condition} | seed {seed} | "
                      + " ".join(f"{score:.4f}" for score in folds[0]), flush=True)  # fmt: skip
                scores += folds
            cells.append(f"{np.mean(scores):.3f} ± {np.std(scores):.3f}")
        print(f"| {name} | {' | '.join(cells)} |", flush=True)


def compare_fold_logs(log, baseline, fillings=None):
    """Two ``--part filling`` runs fold by fold: for every filling and condition that both
    printed, the paired differences ``log - baseline`` over the (fold, seed) scores, mean ±
    std (the spread, against which a difference is noise). With ``fillings`` (two parts of
    names), the filling of ``log`` that holds the first against that of ``baseline`` that
    holds the second (the two may be one run)."""

    def folds(path, part=None):
        scores = {}
        with open(path) as lines:
            for line in lines:
                if line.lstrip().startswith("folds |"):
                    _, name, condition, seed, values = (part.strip() for part in line.split("|"))
                    if part is None or part in name:
                        key = (name if part is None else part, condition, seed)
                        scores[key] = np.array(values.split(), dtype=float)
        return scores

    first, second = fillings or (None, None)
    ours, theirs = folds(log, first), folds(baseline, second)
    if fillings:  # one key for both sides
        theirs = {(first, *key[1:]): values for key, values in theirs.items()}
    versus = f" ({first} against {second})" if fillings else ""
    print(f"\nFold by fold, {log} less {baseline}{versus} (mean ± std over folds and seeds)")
    print("| filling | condition | pairs | difference |")
    print("|---|---|---|---|")
    for name, condition in dict.fromkeys((name, condition) for name, condition, _ in ours):
        keys = [k for k in ours if k[:2] == (name, condition) and k in theirs]
        if keys:
            diff = np.concatenate([ours[k] - theirs[k] for k in keys])
            print(f"| {name} | {condition} | {len(diff)} | {diff.mean():+.4f} ± {diff.std():.4f} |")


def run_joint_error(seeds, fractions, held=1):
    """How far the filled joints are from the truth: fitted on the training subjects but
    ``held``, its sequences' hidden joints against their true positions (root mean square
    and median distance, in the data's units), per filling of ``CHOICES_MISSING`` that the
    cleaning step alone decides."""
    data = load_msr_action3d()
    train = np.isin(data.subject, TRAIN_SUBJECTS)
    fit = data.subject[train] != held
    print(f"\nFilled joints against the truth, fitted on the training subjects but {held}")
    print("| data | filling | root mean square error | median error |")
    print("|---|---|---|---|")
    for dims, sequences, layout in _msr_data(data):
        X = [s for s, t in zip(sequences, train, strict=True) if t]
        truth = [s for s, f in zip(X, fit, strict=True) if not f]
        for fraction in fractions:
            for name, step_params in CHOICES_MISSING.items():
                errors = []
                for seed in seeds:
                    rng = np.random.default_rng([seed, round(100 * fraction)])
                    damaged = remove_in_runs(X, fraction, rng)
                    cleaner = make_action_pipeline(layout=layout).set_params(**step_params)[0]
                    cleaner.fit([s for s, f in zip(damaged, fit, strict=True) if f])
                    hidden = [s for s, f in zip(damaged, fit, strict=True) if not f]
                    for out, true, seq in zip(
                        cleaner.transform(hidden), truth, hidden, strict=True
                    ):
                        gone = np.isnan(seq).any(axis=2)
                        errors.append(np.linalg.norm(out[gone] - true[gone], axis=1))
                errors = np.concatenate(errors)
                print(f"| {dims} {fraction:.0%} missing | {name} | {np.sqrt(np.mean(errors**2)):.4f} "
                      f"| {np.median(errors):.4f} |", flush=True)  # fmt: skip


def seen_weights(sequence, joint_weights, radius=2, power=1):
    """Every frame's weight: the share of its joints seen (NaN-free) over the ``2 radius + 1``
    frames around it (the frames its moving pose reads), joints weighted by ``joint_weights``;
    1 for a frame whose neighbourhood is complete, 0 when nothing in it was seen."""
    seen = ~np.isnan(sequence).any(axis=2)
    padded = np.pad(seen.astype(np.float64), ((radius, radius), (0, 0)), mode="edge")
    window = np.mean([padded[k : k + len(seen)] for k in range(2 * radius + 1)], axis=0)
    return (window @ (joint_weights / joint_weights.sum())) ** power


def _weighted_predictions(label, activity_train, y_train, activity_test, w_train, w_test):
    """The likelihood layer with frame weights in its class counts and its frames' mean."""
    classes = np.searchsorted(label.classes_, y_train)
    counts = np.zeros_like(label.unit_probabilities_)
    for activity, weights, c in zip(activity_train, w_train, classes, strict=True):
        activity = np.asarray(activity, dtype=np.float64)
        totals = activity.sum(axis=1)
        evidence = totals > 0
        counts[c] += (weights[evidence, None] * activity[evidence]).T @ (1 / totals[evidence])
    counts += label.alpha
    probabilities = counts / counts.sum(axis=1, keepdims=True)
    predicted = []
    for activity, weights in zip(activity_test, w_test, strict=True):
        activity = np.asarray(activity, dtype=np.float64)
        totals = activity.sum(axis=1)
        evidence = totals > 0
        log_likelihood = np.log((activity[evidence] / totals[evidence, None]) @ probabilities.T)
        frame_weights = weights[evidence]
        mean = frame_weights @ log_likelihood / max(frame_weights.sum(), np.finfo(float).tiny)
        predicted.append(label.classes_[np.argmax(mean)])
    return np.array(predicted)


# Frame weights from the missing joints (--part weights): (radius, power, joints).
WEIGHTS = {
    "none (the default)": None,
    "share of the joints seen around the frame": (2, 1, "all"),
    "its square": (2, 2, "all"),
    "share of the joints seen, joints weighted by their motion": (2, 1, "moving"),
    "share of the joints seen in the frame itself, squared": (0, 2, "all"),
}
MAP_SEEN = (0.9, 0.95)  # the first map trained on frames with at least this share seen


def run_weights(seeds, fraction=0.1):
    """3-D, ``fraction`` missing: frames whose joints were filled counting less, inside the
    training subjects (leave-one-subject-out on 1, 3, 5, 7, 9)."""
    data = load_msr_action3d()
    train = np.isin(data.subject, TRAIN_SUBJECTS)
    X = [s for s, t in zip(data.sequences, train, strict=True) if t]
    y, groups = data.target[train], data.subject[train]
    scores = {}
    for seed in seeds:
        damaged = remove_in_runs(X, fraction, np.random.default_rng([seed, round(100 * fraction)]))
        for held in np.unique(groups):
            fit, test = groups != held, groups == held
            D_fit = [s for s, t in zip(damaged, fit, strict=True) if t]
            D_test = [s for s, t in zip(damaged, test, strict=True) if t]
            pipe = make_action_pipeline(layout=data.layout, random_state=seed).fit(D_fit, y[fit])
            features, label = pipe[:-1], pipe.named_steps["label"]
            activity_fit, activity_test = features.transform(D_fit), features.transform(D_test)
            # The joints' motion: their mean speed in the filled training sequences.
            filled = pipe.named_steps["clean"].transform(D_fit)
            motion = np.mean([np.linalg.norm(np.diff(np.asarray(f), axis=0), axis=2).mean(axis=0)
                              for f in filled], axis=0)  # fmt: skip
            for name, weighting in WEIGHTS.items():
                if weighting is None:
                    predicted = pipe.predict(D_test)
                else:
                    radius, power, joints = weighting
                    joint_weights = motion if joints == "moving" else np.ones_like(motion)
                    w_fit, w_test = (
                        [seen_weights(s, joint_weights, radius, power) for s in D]
                        for D in (D_fit, D_test)
                    )
                    predicted = _weighted_predictions(
                        label, activity_fit, y[fit], activity_test, w_fit, w_test
                    )
                scores.setdefault(name, []).append(np.mean(predicted == y[test]))
            # The first map trained on the frames whose joints were (nearly) all seen.
            before_map = pipe[:-2]
            frames_fit = [np.asarray(f) for f in before_map.transform(D_fit)]
            frames_test = before_map.transform(D_test)
            for share in MAP_SEEN:
                kept = [
                    f[seen_weights(s, np.ones(s.shape[1]), 0) >= share]
                    for f, s in zip(frames_fit, D_fit, strict=True)
                ]
                first = clone(pipe.named_steps["first"]).fit([k for k in kept if len(k) >= 2])
                layer = clone(label).fit(first.transform(frames_fit), y[fit])
                name = f"first map trained on frames with >= {share:.0%} of the joints seen"
                scores.setdefault(name, []).append(
                    layer.score(first.transform(frames_test), y[test])
                )
    print(f"\n3-D, {fraction:.0%} missing: frame weights, leave-one-subject-out on the training "
          f"subjects 1, 3, 5, 7, 9, seeds {', '.join(map(str, seeds))}")  # fmt: skip
    print("| frames with filled joints | inner accuracy (mean ± std over folds and seeds) |")
    print("|---|---|")
    for name, values in scores.items():
        print(f"| {name} | {np.mean(values):.3f} ± {np.std(values):.3f} |", flush=True)


def run_precog(seeds, fractions):
    data = load_precog()
    train = np.isin(data.person, PRECOG_TRAIN_PERSONS)
    actions = cut_out_actions(data)
    train_actions = np.isin(actions.subject, PRECOG_TRAIN_PERSONS)
    test_frames = [f for f, t in zip(data.frames, train, strict=True) if not t]
    test_labels = [lab for lab, t in zip(data.labels, train, strict=True) if not t]
    test_segments = [s for s, t in zip(data.segments, train, strict=True) if not t]
    accuracy, f1, reached = {}, {}, {}
    for seed in seeds:
        for fraction in (0.0, *fractions):
            name = "3-D" if fraction == 0 else f"3-D {fraction:.0%} missing"
            rng = np.random.default_rng([seed, round(100 * fraction)])
            X = [s for s, t in zip(actions.sequences, train_actions, strict=True) if t]
            streams = test_frames
            if fraction:
                X, streams = (
                    remove_in_runs(X, fraction, rng),
                    remove_in_runs(streams, fraction, rng),
                )
            reached.setdefault(name, []).append(missing_fraction(streams))
            start = time.perf_counter()
            recognizer = StreamRecognizer(layout=data.layout, random_state=seed).fit(
                X, actions.target[train_actions], actions.subject[train_actions]
            )
            found = [segment(recognizer, stream) for stream in streams]
            labels = np.concatenate([labels for labels, _ in found])
            accuracy.setdefault((name, "frame accuracy"), []).append(
                frame_accuracy(np.concatenate(test_labels), labels)
            )
            f1.setdefault((name, "segment F1"), []).append(
                np.mean([segment_f1(true, got) for true, (_, got) in zip(test_segments, found)])
            )
            print(f"  seed {seed} {name:<18s} frame accuracy {accuracy[name, 'frame accuracy'][-1]:.3f} "
                  f"segment F1 {f1[name, 'segment F1'][-1]:.3f} ({time.perf_counter() - start:.0f} s)",
                  flush=True)  # fmt: skip
    _print_table(
        "PRECOG 2016, StreamRecognizer, train persons 1-6 / test recordings of persons 7-12",
        {**accuracy, **f1}, reached, seeds,
    )  # fmt: skip


def run_stream_filling(seeds, fractions):
    """The stream's filling of missing joints, inside PRECOG's training persons only."""
    data = load_precog()
    actions = cut_out_actions(data)
    halves = ((1, 2, 3), (4, 5, 6))
    print("\nStream recognizer, PRECOG training persons: one half trained, the other's recordings")
    print(f"| filling | {' | '.join(f'segment F1, {f:.0%} missing' for f in fractions)} |")
    print("|---|" + "---|" * len(fractions))
    for method in ("linear", "cubic"):
        cells = []
        for fraction in fractions:
            f1 = []
            for trained, run in (halves, halves[::-1]):
                mine = np.isin(actions.subject, trained)
                recordings = np.isin(data.person, run)
                for seed in seeds:
                    rng = np.random.default_rng([seed, round(100 * fraction)])
                    X = remove_in_runs(
                        [s for s, t in zip(actions.sequences, mine, strict=True) if t],
                        fraction,
                        rng,
                    )
                    streams = remove_in_runs(
                        [f for f, t in zip(data.frames, recordings, strict=True) if t],
                        fraction,
                        rng,
                    )
                    # The stream front end's cleaning, its re-fill and its training sequences.
                    with mock.patch.object(_stream_recognizer, "STREAM_FILL_METHOD", method):
                        recognizer = StreamRecognizer(layout=data.layout, random_state=seed).fit(
                            X, actions.target[mine], actions.subject[mine]
                        )
                    truth = [s for s, t in zip(data.segments, recordings, strict=True) if t]
                    found = [segment(recognizer, stream)[1] for stream in streams]
                    f1.append(np.mean([segment_f1(t, g) for t, g in zip(truth, found)]))
            cells.append(f"{np.mean(f1):.3f} ± {np.std(f1):.3f}")
        print(f"| {method} | {' | '.join(cells)} |", flush=True)


def run_diagnose(seeds):
    """Where the hierarchy loses with 10 % of the 3-D joints missing (reads the test subjects)."""
    data = load_msr_action3d()
    train = np.isin(data.subject, TRAIN_SUBJECTS)
    y_train, y_test = data.target[train], data.target[~train]

    def predicted(sequences_train, sequences_test, seed, method):
        model = make_action_pipeline(layout=data.layout, random_state=seed)
        model.set_params(clean__method=method).fit(sequences_train, y_train)
        return model.predict(sequences_test)

    def split(sequences):
        return (
            [s for s, t in zip(sequences, train, strict=True) if t],
            [s for s, t in zip(sequences, train, strict=True) if not t],
        )

    complete_train, complete_test = split(data.sequences)
    # The three joints that travel furthest in each complete test sequence: the acting ones.
    travel = [np.linalg.norm(np.diff(s, axis=0), axis=2).sum(axis=0) for s in complete_test]
    moving = [np.argsort(t)[-3:] for t in travel]
    print("\n3-D, 10 % missing: test sequences lost against complete data")
    for method in ("linear", "cubic"):
        complete = predicted(complete_train, complete_test, 0, method) == y_test
        for seed in seeds:
            damaged = remove_in_runs(data.sequences, 0.1, np.random.default_rng([seed, 10]))
            damaged_train, damaged_test = split(damaged)
            pred = predicted(damaged_train, damaged_test, seed, method)
            right = pred == y_test
            lost = complete & ~right
            kept = complete & right
            gone = np.array([np.isnan(s[:, m, 0]).mean() for s, m in zip(damaged_test, moving)])
            confusions = ", ".join(f"{t}->{p}" for t, p in zip(y_test[lost], pred[lost]))
            only_train = np.mean(predicted(damaged_train, complete_test, seed, method) == y_test)
            only_test = np.mean(predicted(complete_train, damaged_test, seed, method) == y_test)
            print(
                f"  {method:<6s} seed {seed}: accuracy {right.mean():.3f} (complete "
                f"{complete.mean():.3f}); {lost.sum()} lost ({confusions}), {np.sum(~complete & right)}"
                f" gained; most moving joints missing in {100 * gone[lost].mean():.1f} % of the "
                f"lost sequences' frames, {100 * gone[kept].mean():.1f} % of the kept; missing in "
                f"training only {only_train:.3f}, in test only {only_test:.3f}",
                flush=True,
            )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--part",
        choices=[
            "msr",
            "precog",
            "all",
            "select",
            "filling",
            "stream_filling",
            "diagnose",
            "weights",
            "joint_error",
            "directions",
            "labelling",
        ],
        default="all",
    )
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--fractions", type=float, nargs="+", default=[0.1, 0.3])
    parser.add_argument(
        "--pose-model",
        choices=["none", "conditional", "blend"],
        help="--part msr: LostTrackingInterpolator's pose_model, 'none' the tracks only "
        "(default: the library's, 'blend')",
    )
    parser.add_argument(
        "--fillings",
        nargs="+",
        help="--part filling: only the fillings whose name holds one; --compare-folds: the "
        "two fillings compared (a part of each name)",
    )
    parser.add_argument(
        "--compare-folds", nargs=2, metavar=("LOG", "BASELINE"),
        help="compare two saved --part filling outputs fold by fold (runs nothing else)",
    )  # fmt: skip
    args = parser.parse_args()
    if args.compare_folds:
        compare_fold_logs(*args.compare_folds, args.fillings)
        return
    if args.part == "select":
        run_select(args.seeds)
    if args.part == "filling":
        run_filling(args.seeds, args.fractions, args.fillings)
    if args.part == "stream_filling":
        run_stream_filling(args.seeds, args.fractions)
    if args.part == "diagnose":
        run_diagnose(args.seeds)
    if args.part == "joint_error":
        run_joint_error(args.seeds, args.fractions)
    if args.part == "directions":
        run_directions()
    if args.part == "labelling":
        run_labelling()
    if args.part == "weights":
        run_weights(args.seeds)
    if args.part in ("msr", "all"):
        run_msr(args.seeds, args.fractions, args.pose_model)
    if args.part in ("precog", "all"):
        run_precog(args.seeds, args.fractions)


if __name__ == "__main__":
    main()
