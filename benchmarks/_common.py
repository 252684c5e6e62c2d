"""What the benchmark scripts share: the evaluation protocol, tables, memory, fresh processes."""

import json
import os
import resource
import subprocess
import sys

import numpy as np
from sklearn.base import clone
from sklearn.model_selection import GroupKFold
from sklearn.utils import Bunch

from sksom.datasets import ACTION_SUBSETS

REPOSITORY = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# -- the protocol: fit on training subjects, score the others once ---------------------


def subset(data, mask):
    """The sequences and targets of ``data`` where ``mask`` holds."""
    return [data.sequences[i] for i in np.flatnonzero(mask)], np.asarray(data.target)[mask]


def held_out_score(model, data, train_subjects):
    """Fit on the training subjects, score once on the others."""
    train = np.isin(data.subject, train_subjects)
    fitted = clone(model).fit(*subset(data, train))
    X_test, y_test = subset(data, ~train)
    return float(np.mean(fitted.predict(X_test) == y_test))


def inner_score(model, X, y, groups):
    """Mean accuracy leaving one training subject out at a time."""
    scores = []
    for fit_idx, val_idx in GroupKFold(n_splits=len(np.unique(groups))).split(X, y, groups):
        fitted = clone(model).fit([X[i] for i in fit_idx], y[fit_idx])
        scores.append(np.mean(fitted.predict([X[i] for i in val_idx]) == y[val_idx]))
    return float(np.mean(scores))


def action_subsets(data, names=("AS1", "AS2", "AS3")):
    """``(name, part)`` of the named action subsets of ``data``, subjects kept."""
    for name in names:
        mask = np.isin(data.target, ACTION_SUBSETS[name])
        yield name, Bunch(sequences=[data.sequences[i] for i in np.flatnonzero(mask)],
                          target=np.asarray(data.target)[mask],
                          subject=np.asarray(data.subject)[mask])  # fmt: skip


def random_subject_splits(n_splits, seed=0, subjects=tuple(range(1, 11))):
    """Training subjects of ``n_splits`` random splits of ``subjects`` in halves (1-10: 5/5)."""
    rng = np.random.default_rng(seed)
    subjects = np.asarray(subjects)
    return [tuple(sorted(rng.choice(subjects, len(subjects) // 2, replace=False).tolist()))
            for _ in range(n_splits)]  # fmt: skip


def markdown(header, rows):
    """A Markdown table; floats with 3 decimals."""
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for row in rows:
        lines.append(
            "| " + " | ".join(f"{v:.3f}" if isinstance(v, float) else str(v) for v in row) + " |"
        )
    return "\n".join(lines)


# -- memory of this process (Linux) -----------------------------------------------------


def peak_rss_mb():
    """The process's peak resident memory, MB: since the last reset_peak_rss, or its start."""
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def reset_peak_rss():
    """Start the peak of peak_rss_mb from the memory resident now (Linux: clear_refs 5), so
    that a fit's peak is its own, not that of loading its data."""
    with open("/proc/self/clear_refs", "w") as clear_refs:
        clear_refs.write("5")


def rss_mb():
    """The process's resident memory now (not its peak), MB."""
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


# -- a measurement in a process of its own ----------------------------------------------

_CALL = (
    "import importlib, json, sys\n"
    "module, name, args = json.loads(sys.argv[1])\n"
    "result = getattr(importlib.import_module(module), name)(*args)\n"
    "print(json.dumps(result))\n"
)


def in_fresh_process(function, *args, sksom_from=None, env=None):
    """``function(*args)`` (JSON in, JSON out) computed by a new interpreter.

    For measurements that must not share a process: a peak RSS of its own,
    numba compiled afresh, thread settings of its own (``env``). ``function``
    is a module-level function of a benchmark module; its result must be
    JSON. ``sksom_from``: a folder whose ``sksom`` the new process imports
    instead of this repository's (e.g. ``git archive COMMIT sksom | tar -x -C
    DIR``), to compare two versions in one run.
    """
    module = sys.modules[function.__module__].__spec__.name  # "benchmarks.x", also as __main__
    path = [sksom_from, REPOSITORY] if sksom_from else [REPOSITORY]
    environment = {**os.environ, **(env or {}), "PYTHONPATH": os.pathsep.join(path)}
    call = json.dumps([module, function.__name__, list(args)])
    # -P: the working directory's sksom must not come before sksom_from's.
    done = subprocess.run([sys.executable, "-P", "-c", _CALL, call], env=environment,
                          capture_output=True, text=True)  # fmt: skip
    if done.returncode:
        raise RuntimeError(f"{module}.{function.__name__}{tuple(args)} failed:\n"
                           f"{done.stderr[-3000:]}")  # fmt: skip
    return json.loads(done.stdout.strip().splitlines()[-1])
