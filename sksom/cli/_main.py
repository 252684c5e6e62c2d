"""The ``sksom`` command line."""

import argparse
import sys
import time
from pathlib import Path

from .. import __version__
from ..datasets import ACTION_SUBSETS, PRECOG_TRAIN_PERSONS, subset_name, summarize_dataset
from ..model_selection import CrossSubjectSplit
from ..skeleton import available_layouts, get_layout
from ._args import (
    OUTPUT_ROOT,
    OneLineParser,
    existing_dir,
    non_negative_int,
    output_dir,
    positive_float,
    positive_int,
)
from ._stream import add_stream_command

DESCRIPTION = """\
sksom recognises human actions in 3D skeleton sequences with hierarchical
self-organizing maps (after Gharaee, "Action in Mind", Lund 2018).

Start with `sksom demo`: it trains the SOM hierarchy on the built-in generated
data, tests it on subjects it has never seen, and writes figures of its maps.
Real MSR-Action3D data is found through the SKSOM_DATA environment variable
(the folder that contains msr_action3d/): `sksom evaluate --data msr_action3d`.
Figures go to a folder of each command and data set in sksom-output/."""


# The cross-subject protocol's training subjects, as the help texts name them.
_MSR_TRAIN = CrossSubjectSplit().train_subjects
_PRECOG_TRAIN = f"{min(PRECOG_TRAIN_PERSONS)}-{max(PRECOG_TRAIN_PERSONS)}"


def _data_args(args):
    from ._jobs import load_data

    return load_data(
        args.data, subset=args.subset, path=args.path, n_subjects=args.n_subjects, seed=args.seed,
        cvpr12=args.cvpr12,
    )  # fmt: skip


def _cv(args):
    from ._jobs import make_cv

    return make_cv(args.protocol, n_splits=args.splits, seed=args.seed, data=args.data)


def _out(args):
    """The figures' folder: ``--out``, else the command's and data set's own in sksom-output/,
    so that one command's figures never replace another's."""
    if args.out is not None:
        return args.out
    parts = [args.command, getattr(args, "data", "generated"), getattr(args, "subset", None)]
    return Path(OUTPUT_ROOT) / "-".join(part for part in parts if part)


def _cmd_demo(args):
    from ._jobs import evaluate, load_data, make_cv

    start = time.perf_counter()
    data, title = load_data("generated", n_subjects=args.n_subjects, seed=args.seed)
    print(summarize_dataset(data, title=f"Built-in {title}"))
    evaluate(
        data, title, make_cv("cross-subject"), out=_out(args), seed=args.seed,
        verbose=args.verbose,
    )  # fmt: skip
    print(f"done in {time.perf_counter() - start:.1f} s")
    return 0


def _cmd_evaluate(args):
    from ._jobs import evaluate

    data, title = _data_args(args)
    evaluate(data, title, _cv(args), out=_out(args), seed=args.seed, verbose=args.verbose)
    return 0


def _cmd_compare(args):
    from ._jobs import compare

    data, title = _data_args(args)
    compare(data, title, _cv(args), out=_out(args), seed=args.seed)
    return 0


def _cmd_tune(args):
    from ._jobs import tune

    data, title = _data_args(args)
    tune(
        data, title, _cv(args), model=args.model, n_trials=args.trials, timeout=args.timeout,
        storage=args.storage, study_name=args.study_name, seed=args.seed, out=args.out,
    )  # fmt: skip
    return 0


def _cmd_data(args):
    start = time.perf_counter()
    data, title = _data_args(args)
    print(summarize_dataset(data, title=title))
    print(f"loaded in {time.perf_counter() - start:.2f} s")
    return 0


def _cmd_layouts(args):
    if args.name is None:
        for name in available_layouts():
            layout = get_layout(name)
            print(f"{name:<18s} {layout.n_joints:2d} joints, {_dims(layout)}")
        return 0
    layout = get_layout(args.name)
    print(f"{layout.name}: {layout.n_joints} joints, {_dims(layout)} (index, name, parent)")
    for index, (joint, parent) in enumerate(zip(layout.joints, layout.parents, strict=True)):
        print(f"  {index:2d} {joint:<18s} {layout.joints[parent] if parent >= 0 else '-'}")
    print("roles:  " + ", ".join(f"{role}={_role(joint)}" for role, joint in layout.roles.items()))
    print("groups: " + ", ".join(layout.groups))
    return 0


def _dims(layout):
    return "any dimension" if layout.n_dims is None else f"{layout.n_dims}-D"


def _role(joints):
    """A role's joint, or the midpoint of several as ``mid(a, b)``."""
    return joints if isinstance(joints, str) else f"mid({', '.join(joints)})"


def _subset(text):
    """An action subset's name in any case: ``as1`` is ``AS1``."""
    try:
        return subset_name(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _add_data_options(parser, *, protocol=True):
    parser.add_argument("--data", choices=["generated", "msr_action3d", "precog"], default="generated",
                        help="data set (default: generated; msr_action3d and precog read $SKSOM_DATA; "
                             "precog: the actions cut out of its recordings)")  # fmt: skip
    parser.add_argument("--path", type=existing_dir, default=None,
                        help="folder of the data set's files (default: $SKSOM_DATA/msr_action3d or "
                             "$SKSOM_DATA/precog)")  # fmt: skip
    parser.add_argument("--subset", type=_subset, default=None, metavar="{" + ",".join(ACTION_SUBSETS) + "}",
                        help="action subset, in any case: AS1-AS3 (cross-subject literature), "
                             "set1/set2 (thesis), all")  # fmt: skip
    parser.add_argument("--cvpr12", action="store_true",
                        help="MSR-Action3D: only the 557 sequences of files_used_in_cvpr12_paper.txt, "
                             "the list most papers report on")  # fmt: skip
    parser.add_argument("--n-subjects", type=positive_int, default=10,
                        help="subjects of generated data (default: %(default)s)")  # fmt: skip
    parser.add_argument("--seed", type=non_negative_int, default=0,
                        help="random_state of data, splits and models (default: %(default)s)")  # fmt: skip
    if protocol:
        parser.add_argument("--protocol", choices=["cross-subject", "thesis"], default="cross-subject",
                            help="cross-subject (default): train on subjects "
                                 f"{','.join(map(str, _MSR_TRAIN))} (precog: persons {_PRECOG_TRAIN}), "
                                 "test on the others; thesis: random 25%% of every class held out, "
                                 "--splits times")  # fmt: skip
        parser.add_argument("--splits", type=positive_int, default=10,
                            help="splits of the thesis protocol (default: %(default)s)")  # fmt: skip


def _add_output_options(parser):
    parser.add_argument("--out", type=output_dir, default=None,
                        help=f"folder for figures (default: {OUTPUT_ROOT}/COMMAND-DATA[-SUBSET], "
                             "e.g. sksom-output/evaluate-msr_action3d-AS1)")  # fmt: skip
    parser.add_argument("--verbose", action="store_true",
                        help="also print scikit-learn's progress of every pipeline step")  # fmt: skip


def _add_command(commands, name, handler, help, description, *, data=None, figures=False):
    """A subcommand: its data options (``"protocol"``: with the protocol, ``"data"``: without)
    and ``--out`` for figures, first, then its own arguments."""
    command = commands.add_parser(name, help=help, description=description)
    if data is not None:
        _add_data_options(command, protocol=data == "protocol")
    if figures:
        _add_output_options(command)
    command.set_defaults(handler=handler)
    return command


def build_parser():
    """The argument parser of the ``sksom`` command."""
    parser = OneLineParser(
        prog="sksom", description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--version", action="version", version=f"sksom {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")

    demo = _add_command(
        commands, "demo", _cmd_demo, "the main job: train and test the hierarchy on built-in data",
        "Generate the built-in data, train the default SOM hierarchy on subjects 1, 3, 5, 7, 9, "
        "test it on the others, print accuracy and a confusion matrix, and write figures of the "
        "maps and the confusion matrix.",
        figures=True,
    )  # fmt: skip
    demo.add_argument("--n-subjects", type=positive_int, default=10,
                      help="subjects to generate (default: %(default)s)")  # fmt: skip
    demo.add_argument("--seed", type=non_negative_int, default=0,
                      help="random_state of data and models (default: %(default)s)")  # fmt: skip
    _add_command(
        commands, "evaluate", _cmd_evaluate, "train and test the hierarchy under a protocol",
        "Train and test the default SOM hierarchy under an evaluation protocol; print accuracy "
        "and a confusion matrix and write figures.",
        data="protocol", figures=True,
    )  # fmt: skip
    _add_command(
        commands, "compare", _cmd_compare, "hierarchies, SVM baselines, Moving Pose and Cov3DJ side by side",
        "Run the SOM hierarchies, the SVM baselines and the published Moving Pose (Zanfir et al. "
        "2013) and Cov3DJ (Hussein et al. 2013) baselines on the same splits and print accuracy, macro-F1, fit time and predict time; write "
        "a per-class accuracy figure.",
        data="protocol", figures=True,
    )  # fmt: skip
    tune = _add_command(
        commands, "tune", _cmd_tune, "tune a model with Optuna",
        "Search the model's parameters with Optuna under the protocol, starting from the "
        "model's defaults, which are kept unless a trial beats them. Each run starts a new "
        "study in the SQLite file sksom-studies.db of --out (or in --storage), named in the "
        "output; --study-name continues one. The search "
        "cross-validates inside the training part (cross-subject: leave one training subject "
        f"out: {len(_MSR_TRAIN)} folds on msr_action3d, {len(PRECOG_TRAIN_PERSONS)} on precog; thesis: "
        "3 folds): a hierarchy trial on MSR-Action3D fits a model in "
        "seconds per fold (the default hierarchy fits all 566 sequences in about 2 s, "
        "benchmarks/fit_times.py), more for larger maps; an SVM trial takes seconds. A line is printed after every fold "
        "and every trial (trial n of N, the best score so far, an estimate of the time left).",
        data="protocol",
    )  # fmt: skip
    tune.add_argument("--model", choices=["hierarchy", "svm"], default="hierarchy",
                      help="the model to tune (default: %(default)s)")  # fmt: skip
    tune.add_argument("--trials", type=positive_int, default=20, help="trials to run (default: 20)")
    tune.add_argument(
        "--timeout", type=positive_float, default=None, help="stop after this many seconds"
    )
    tune.add_argument(
        "--out", type=output_dir, default="sksom-output",
        help="folder of the study's SQLite file sksom-studies.db (default: sksom-output)",
    )  # fmt: skip
    tune.add_argument("--storage", default=None,
                      help="Optuna storage URL (default: sksom-studies.db in --out)")  # fmt: skip
    tune.add_argument(
        "--study-name", default=None, help="continue this study (default: start a new one)"
    )
    _add_command(
        commands, "data", _cmd_data, "summarise a data set",
        "Load a data set and print its summary: sequences, frames, subjects, actions, "
        "lost-tracking frames and skipped files.",
        data="data",
    )  # fmt: skip
    layouts = _add_command(
        commands, "layouts", _cmd_layouts, "list the skeleton layouts, or show one",
        "List the skeleton layouts, or show one's joints, roles and groups.",
    )  # fmt: skip
    layouts.add_argument("name", nargs="?", help="a layout name, e.g. msr_action3d")

    add_stream_command(commands)
    return parser


def main(argv=None):
    """Run the ``sksom`` command; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        return args.handler(args)
    except (ValueError, TypeError, OSError, ImportError) as exc:
        print(f"sksom {args.command}: error: {exc}", file=sys.stderr)
        return 2
