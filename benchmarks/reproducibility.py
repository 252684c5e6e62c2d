"""How the documented accuracies of the default hierarchy reproduce: threads, BLAS kernels, seeds.

The default ``make_action_pipeline()`` is fitted on MSR-Action3D's training subjects and
scored once on the test subjects (all readable sequences, the 557-sequence list, and the
action subsets AS1-AS3 of that list), exactly as ``benchmarks.select_defaults --final`` scores
it. Every run is a fresh process with its own environment:

- ``NUMBA_NUM_THREADS`` = ``OMP_NUM_THREADS`` = ``OPENBLAS_NUM_THREADS`` = 1 or 2: a
  threaded sum in another order;
- ``OPENBLAS_CORETYPE``: another BLAS kernel, as another CPU would choose (those this
  CPU cannot run are skipped; the kernel that runs is read back with threadpoolctl);
- ``random_state`` of the model: another, equally valid, fit;
- rounding: every input coordinate moved by one float32 unit roundoff (``x (1 ± 2⁻²⁴)``,
  the sign drawn per coordinate), the size of the rounding by which another CPU's
  arithmetic (its vector width, its BLAS kernel) differs from this one's in the float32
  map. This CPU cannot run every other CPU's code (AVX-512 here), so this is how the
  spread on another CPU is measured.

The first table lists every run; the second the spread a user sees: over the thread
counts and BLAS kernels at the documented seed (another machine's threads and BLAS),
over the seeds (another random state), and over the rounding perturbations (another
CPU's rounding).

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.reproducibility
    SKSOM_DATA=/path/to/data python -m benchmarks.reproducibility --seeds 0 --perturbations 0
"""

import argparse
import json
import os
import subprocess
import sys

import numpy as np

from sksom.datasets import load_msr_action3d
from sksom.model_selection import CrossSubjectSplit
from sksom.pipelines import make_action_pipeline

from ._common import action_subsets, held_out_score, in_fresh_process, markdown

KERNELS = ("Haswell", "SkylakeX", "Zen", "Sandybridge", "Prescott")
SCORES = ("cross-subject", "cross-subject, 557", "AS1", "AS2", "AS3")


def _perturbed(data, seed):
    """``data`` with every coordinate times ``1 ± u``, ``u`` float32's unit roundoff."""
    rng = np.random.default_rng(seed)
    u = np.finfo(np.float32).eps / 2
    data.sequences = [s * (1.0 + u * rng.choice([-1.0, 1.0], size=s.shape)) for s in data.sequences]
    return data


def scores(seed, perturbation=None):
    """The documented test scores of the default hierarchy with ``random_state=seed``.

    With ``perturbation`` (a seed), the inputs are moved by one float32 rounding first.
    """
    data, data557 = load_msr_action3d(), load_msr_action3d(cvpr12=True)
    if perturbation is not None:
        data, data557 = _perturbed(data, perturbation), _perturbed(data557, perturbation)
    train = CrossSubjectSplit().train_subjects
    model = make_action_pipeline(random_state=seed)
    row = {"cross-subject": held_out_score(model, data, train)}
    row["cross-subject, 557"] = held_out_score(model, data557, train)
    for subset, part in action_subsets(data557):
        row[subset] = held_out_score(model, part, train)
    return row


def _blas_kernel():
    from threadpoolctl import threadpool_info

    return ",".join(
        i.get("architecture", "?") for i in threadpool_info() if i["user_api"] == "blas"
    )


def measured_run(seed, perturbation):
    """The scores of one run, with the BLAS kernel and the threads it ran with."""
    import numba

    row = scores(seed, perturbation)
    return {"kernel": _blas_kernel(), "numba threads": numba.get_num_threads(), **row}


def _environment(threads, kernel):
    env = dict(os.environ)
    env.update({name: str(threads) for name in
                ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")})  # fmt: skip
    if kernel is not None:
        env["OPENBLAS_CORETYPE"] = kernel
    return env


def _runnable(kernel):
    """Whether this CPU runs the BLAS kernel (an unsupported one dies of SIGILL)."""
    probe = "import numpy as np; a = np.ones((64, 64)); (a @ a).sum(); (a.astype('f4') @ a).sum()"
    done = subprocess.run([sys.executable, "-c", probe], env=_environment(1, kernel),
                          capture_output=True)  # fmt: skip
    return done.returncode == 0


def _run(seed, threads, kernel, perturbation=None):
    return in_fresh_process(measured_run, seed, perturbation, env=_environment(threads, kernel))


def _spread(values):
    values = np.asarray(values)
    return f"{values.min():.3f}–{values.max():.3f} (±{(values.max() - values.min()) / 2:.3f})"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", nargs="*", type=int, default=[0, 1, 2])
    parser.add_argument("--threads", nargs="*", type=int, default=[1, 2])
    parser.add_argument("--kernels", nargs="*", default=list(KERNELS))
    parser.add_argument("--perturbations", type=int, default=4, help="runs with rounding moved")
    args = parser.parse_args(argv)
    kernels = [k for k in args.kernels if _runnable(k)]
    print(f"BLAS kernels this CPU runs: {kernels} (of {args.kernels})")
    runs = []
    base = (args.threads[-1], kernels[0])
    plan = [(args.seeds[0], t, k, None) for t in args.threads for k in kernels]
    plan += [(seed, *base, None) for seed in args.seeds[1:]]
    plan += [(args.seeds[0], *base, p) for p in range(args.perturbations)]
    for seed, threads, kernel, perturbation in plan:
        row = {"seed": seed, "threads": threads, "OPENBLAS_CORETYPE": kernel,
               "rounding moved": "-" if perturbation is None else perturbation,
               **_run(seed, threads, kernel, perturbation)}  # fmt: skip
        print(json.dumps(row), flush=True)
        runs.append(row)
    header = ["seed", "threads", "OPENBLAS_CORETYPE", "kernel", "rounding moved", *SCORES]
    print("\nEvery run (default hierarchy, test subjects scored once):\n")
    print(markdown(header, [[r[h] for h in header] for r in runs]))
    unperturbed = [r for r in runs if r["rounding moved"] == "-"]
    groups = {
        f"{len(args.threads) * len(kernels)} thread/BLAS settings, seed {args.seeds[0]}":
            [r for r in unperturbed if r["seed"] == args.seeds[0]],
        f"seeds {args.seeds}, {base[0]} threads, {base[1]}":
            [r for r in unperturbed if (r["threads"], r["OPENBLAS_CORETYPE"]) == base],
        f"{args.perturbations} roundings moved and the unmoved, seed {args.seeds[0]}":
            [r for r in runs if r["seed"] == args.seeds[0]
             and (r["threads"], r["OPENBLAS_CORETYPE"]) == base],
    }  # fmt: skip
    print("\nSpread (min–max, ± half the range):\n")
    rows = [[name, *[_spread([r[s] for r in group]) for s in SCORES]]
            for name, group in groups.items() if group]  # fmt: skip
    print(markdown(["over", *SCORES], rows))


if __name__ == "__main__":
    main()
