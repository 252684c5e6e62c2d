"""The jobs behind the ``sksom`` command: train, evaluate, compare, tune."""

import time
from pathlib import Path

import numpy as np
from sklearn.model_selection import GroupKFold

from ..datasets import (
    PRECOG_TRAIN_PERSONS,
    cut_out_actions,
    load_msr_action3d,
    load_precog,
    make_skeleton_actions,
)
from ..evaluation import compare_models, format_results
from ..model_selection import CrossSubjectSplit, ThesisSplit, format_params
from ..pipelines import (
    MAP_KINDS,
    make_action_pipeline,
    make_covariance_baseline,
    make_moving_pose_baseline,
    make_svm_baseline,
)

__all__ = ["compare", "evaluate", "load_data", "make_cv", "tune"]


def load_data(name, *, subset=None, path=None, n_subjects=10, seed=0, cvpr12=False):
    """A dataset Bunch and its title: ``"generated"``, ``"msr_action3d"`` or ``"precog"``.

    ``cvpr12`` keeps the 557 MSR-Action3D sequences most papers use; PRECOG's
    recordings are given as their labelled actions cut out (``subject`` the person).
    """
    if name == "generated":
        bunch = make_skeleton_actions(n_subjects=n_subjects, actions=subset, random_state=seed)
        return bunch, f"generated data (random_state={seed}, {subset or 'all'} actions)"
    if name == "precog":
        if subset is not None or cvpr12:
            raise ValueError("--subset and --cvpr12 select MSR-Action3D sequences, not PRECOG's.")
        recordings = load_precog(path)
        return cut_out_actions(recordings), (
            f"PRECOG 2016 (the actions of {len(recordings.frames)} continuous recordings, cut out)"
        )
    bunch = load_msr_action3d(path, subset=subset, cvpr12=cvpr12)
    listed = ", the 557-sequence cvpr12 list" if cvpr12 else ""
    return bunch, f"MSR-Action3D ({subset or 'all'} actions{listed})"


def make_cv(protocol, *, n_splits=10, seed=0, data="msr_action3d"):
    """The splitter of a protocol name: ``"cross-subject"`` or ``"thesis"``.

    Cross-subject trains on the data set's standard training subjects (PRECOG:
    persons 1-6; the others: 1, 3, 5, 7, 9)."""
    if protocol == "cross-subject":
        return CrossSubjectSplit(PRECOG_TRAIN_PERSONS) if data == "precog" else CrossSubjectSplit()
    return ThesisSplit(n_splits=n_splits, random_state=seed)


def _layout_of(data):
    """The factories' ``layout`` option for the data set's skeletons (PRECOG's are Kinect v1's,
    not MSR-Action3D's: another joint order and other bones), none if it names no layout."""
    layout = getattr(data, "layout", None)
    return {} if layout is None else {"layout": layout}


def _models(kinds, seed, layout):
    models = {}
    for kind in kinds:
        if kind == "growing_grid":
            # A growing grid trains every unit it inserts with steps of its own, so its fit
            # grows with the square of its units: bounded by the default 60×60 map it takes
            # minutes. It is compared in the pyramid variant (900 units), as measured there.
            models[f"{kind} hierarchy (pyramid)"] = make_action_pipeline(
                first=kind, variant="pyramid", random_state=seed, **layout
            )
        else:
            models[f"{kind} hierarchy"] = make_action_pipeline(
                first=kind, random_state=seed, **layout
            )
    models["SVM (RBF)"] = make_svm_baseline(kernel="rbf", **layout)
    models["SVM (linear)"] = make_svm_baseline(kernel="linear", random_state=seed, **layout)
    models["Moving Pose (Zanfir et al. 2013)"] = make_moving_pose_baseline(**layout)
    models["Cov3DJ (Hussein et al. 2013)"] = make_covariance_baseline(random_state=seed, **layout)
    return models


def _confusion_text(result, names):
    labels = result.labels
    header = "true \\ predicted " + " ".join(f"{label:>3d}" for label in labels)
    lines = [header]
    for label, row in zip(labels, result.confusion, strict=True):
        name = names.get(int(label), "")[:13]
        lines.append(f"{label:>2d} {name:<13s} " + " ".join(f"{v:>3d}" for v in row))
    return "\n".join(lines)


def evaluate(data, title, cv, *, out, seed=0, first="som", verbose=False, echo=print):
    """Train the default hierarchy under a protocol; print accuracy and write figures.

    ``verbose`` adds the pipeline's own lines (every step as it trains).
    """
    echo(f"Evaluating the SOM hierarchy on {title}, {type(cv).__name__}")
    pipeline = make_action_pipeline(first=first, random_state=seed, **_layout_of(data))
    pipeline.set_params(verbose=verbose)
    (result,) = compare_models({f"{first} hierarchy": pipeline}, data.sequences, data.target,
                               groups=data.subject, cv=cv, verbose=True,
                               return_estimators=True)  # fmt: skip
    echo(format_results([result]))
    echo(_confusion_text(result, data.action_names))
    figures = _write_figures(data, cv, result, Path(out), echo)
    return result, figures


def pyplot_or_none(echo, what="figure"):
    """matplotlib's pyplot drawing to files (Agg), or None, said with ``echo``, without it."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        echo(f"matplotlib is not installed (pip install 'sksom[plot]'): no {what} written")
        return None
    return plt


def save_figure(fig, path):
    """Save a figure whole: the legends sit outside the axes, beyond a fixed layout's reach.

    Returns how to report it: the path, and whether it replaced a file.
    """
    replaced = Path(path).exists()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    return f"{path} (replaced the earlier file)" if replaced else str(path)


def echo_written(echo, written):
    """Print the paths written (and which of them replaced a file), one a line."""
    echo("figures written:" if len(written) > 1 else "figure written:")
    for line in written:
        echo(f"  {line}")


def _write_figures(data, cv, result, out, echo):
    """Draw the maps of the model fitted on the first split, and the confusion matrix."""
    plt = pyplot_or_none(echo, "figures")
    if plt is None:
        return []
    from ..evaluation import plot_class_hits, plot_confusion_matrix, plot_trajectory

    out.mkdir(parents=True, exist_ok=True)
    train, _ = next(iter(cv.split(data.sequences, data.target, data.subject)))
    sequences = [data.sequences[i] for i in train]
    target = np.asarray(data.target)[train]
    fitted = result.estimators[0]
    paths, written = [], []
    figures = [
        ("first_layer_trajectory.png", lambda ax: plot_trajectory(fitted, sequences[0], ax=ax,
                                                                  title=data.action_names.get(int(target[0]), ""))),
        ("second_layer_classes.png", lambda ax: plot_class_hits(fitted, sequences, target, ax=ax,
                                                                action_names=data.action_names)),
        ("confusion_matrix.png", lambda ax: plot_confusion_matrix(result, action_names=data.action_names, ax=ax)),
    ]  # fmt: skip
    if "second" not in fitted.named_steps:  # the likelihood and pyramid hierarchies have one map
        del figures[1]
    for name, draw in figures:
        fig, ax = plt.subplots(figsize=(8, 7), layout="constrained")
        draw(ax)
        written.append(save_figure(fig, out / name))
        plt.close(fig)
        paths.append(out / name)
    echo_written(echo, written)
    return paths


def compare(data, title, cv, *, out=None, seed=0, echo=print):
    """Hierarchies and SVM baselines under the same splits: a table and a per-class figure."""
    echo(f"Comparing models on {title}, {type(cv).__name__}")
    results = compare_models(_models(MAP_KINDS, seed, _layout_of(data)), data.sequences, data.target,
                             groups=data.subject, cv=cv, verbose=True)  # fmt: skip
    echo(format_results(results))
    if out is not None:
        _write_per_class(results, data, Path(out), echo)
    return results


def _write_per_class(results, data, out, echo):
    if pyplot_or_none(echo) is None:
        return
    from ..evaluation import plot_per_class_accuracy

    out.mkdir(parents=True, exist_ok=True)
    ax = plot_per_class_accuracy(results, action_names=data.action_names)
    echo_written(echo, [save_figure(ax.figure, out / "per_class_accuracy.png")])


def _inner_cv(cv, training_subjects):
    """Cross-validation inside a protocol's training part, for tuning without its test part."""
    if isinstance(cv, CrossSubjectSplit):
        n_subjects = len(np.unique(training_subjects))
        if n_subjects < 2:
            raise ValueError("Tuning across subjects needs at least two training subjects.")
        return GroupKFold(n_splits=n_subjects)  # leave one training subject out
    return ThesisSplit(n_splits=3, test_size=cv.test_size, random_state=cv.random_state)


def tune(data, title, cv, *, model, n_trials, timeout, storage, study_name, seed, out, echo=print):
    """Tune on the protocol's training part only, then score the kept model on its test part.

    The search cross-validates inside the first split's training sequences
    (leaving one training subject out for the cross-subject protocol), so the
    held-out test sequences play no part in choosing the parameters; it starts
    from the model's defaults and keeps them unless a trial beats their
    inner-CV score. The kept model is then scored on the test part once. The
    study is kept in ``storage``, by default the SQLite file
    ``sksom-studies.db`` in the folder ``out``.
    """
    from ..model_selection import OptunaSearchCV  # optuna is the optional tune extra

    layout = _layout_of(data)
    estimator = (
        make_action_pipeline(random_state=seed, **layout) if model == "hierarchy"
        else make_svm_baseline(**layout)
    )  # fmt: skip
    if storage is None:
        Path(out).mkdir(parents=True, exist_ok=True)
        database = (Path(out) / "sksom-studies.db").absolute()
        storage, kept_in = f"sqlite:///{database}", f"{database}"
    else:
        kept_in = storage
    train, test = next(iter(cv.split(data.sequences, data.target, data.subject)))
    sequences = [data.sequences[i] for i in train]
    target, subject = np.asarray(data.target)[train], np.asarray(data.subject)[train]
    inner = _inner_cv(cv, subject)
    echo(f"Tuning the {model} on {title}: {len(train)} training sequences, inner CV "
         f"{type(inner).__name__}, {n_trials} trials, the defaults first")  # fmt: skip
    start = time.perf_counter()
    search = OptunaSearchCV(
        estimator, n_trials=n_trials, timeout=timeout, cv=inner, storage=storage,
        study_name=study_name, random_state=seed, verbose=1,
    ).fit(sequences, target, groups=subject)  # fmt: skip
    test_score = search.score([data.sequences[i] for i in test], np.asarray(data.target)[test])
    name = search.study_.study_name
    own = search.default_score_
    own = "trial did not complete" if own is None else f"inner-CV score {own:.4f}"
    echo(f"best inner-CV score {search.best_score_:.4f} after {search.n_trials_} completed trials "
         f"({time.perf_counter() - start:.0f} s); the defaults' {own}")  # fmt: skip
    echo(f"study {name!r} kept in {kept_in} (--study-name {name} continues it)")
    kept_defaults = search.best_score_ == search.default_score_
    if kept_defaults:
        echo("warning: tuning did not beat the defaults' inner-CV score; keeping the defaults")
    kept = "the defaults" if kept_defaults else "the best tuned model"
    echo(f"held-out test score of {kept}, refitted on the training part: {test_score:.4f}")
    echo("parameters:\n  " + format_params(search.best_params_, sep="\n  "))
    return search, test_score
