"""The ``sksom`` command line."""

import argparse
import sys
import time

from . import __version__
from .datasets import load_msr_action3d, make_skeleton_actions, summarize_dataset
from .datasets._msr import ACTION_SUBSETS
from .skeleton import available_layouts, get_layout

DESCRIPTION = """\
sksom recognises human actions in 3D skeleton sequences with hierarchical
self-organizing maps (after Gharaee, "Action in Mind", Lund 2018).

Start with `sksom demo`: it runs the main job on the built-in generated data.
Real MSR-Action3D data is found through the SKSOM_DATA environment variable
(the folder that contains msr_action3d/)."""


def _generated(args):
    bunch = make_skeleton_actions(n_subjects=args.n_subjects, random_state=args.seed)
    return bunch, f"Built-in generated data (random_state={args.seed})"


def _load(args):
    if args.data == "generated":
        return _generated(args)
    bunch = load_msr_action3d(args.path, subset=args.subset)
    return bunch, f"MSR-Action3D ({args.subset or 'all'} actions)"


def _cmd_demo(args):
    start = time.perf_counter()
    bunch, title = _generated(args)
    print(summarize_dataset(bunch, title=title))
    print(f"generated in {time.perf_counter() - start:.2f} s")
    return 0


def _cmd_data(args):
    start = time.perf_counter()
    bunch, title = _load(args)
    print(summarize_dataset(bunch, title=title))
    print(f"loaded in {time.perf_counter() - start:.2f} s")
    return 0


def _cmd_layouts(args):
    if args.name is None:
        for name in available_layouts():
            layout = get_layout(name)
            print(f"{name:<14s} {layout.n_joints:2d} joints")
        return 0
    layout = get_layout(args.name)
    parent_names = [layout.joints[p] if p >= 0 else "-" for p in layout.parents]
    print(f"{layout.name}: {layout.n_joints} joints (index, name, parent)")
    for index, (joint, parent) in enumerate(zip(layout.joints, parent_names, strict=True)):
        print(f"  {index:2d} {joint:<18s} {parent}")
    print("roles:  " + ", ".join(f"{role}={joint}" for role, joint in layout.roles.items()))
    print("groups: " + ", ".join(layout.groups))
    return 0


def _add_generated_options(parser):
    parser.add_argument(
        "--n-subjects", type=int, default=10, help="subjects to generate (default: 10)"
    )
    parser.add_argument(
        "--seed", type=int, default=0, help="random_state of the generator (default: 0)"
    )


def build_parser():
    """The argument parser of the ``sksom`` command."""
    parser = argparse.ArgumentParser(
        prog="sksom",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"sksom {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")

    demo = commands.add_parser(
        "demo",
        help="the main job on the built-in generated data",
        description="Generate the built-in skeleton-action data set and summarise it.",
    )
    _add_generated_options(demo)
    demo.set_defaults(handler=_cmd_demo)

    data = commands.add_parser(
        "data",
        help="summarise a data set (generated or real MSR-Action3D)",
        description="Load a data set and print its summary: sequences, frames, subjects, "
        "actions, lost-tracking frames and skipped files.",
    )
    data.add_argument(
        "--data",
        choices=["generated", "msr_action3d"],
        default="generated",
        help="which data set (default: generated)",
    )
    data.add_argument(
        "--path",
        default=None,
        help="folder of the *_skeleton3D.txt files (default: $SKSOM_DATA/msr_action3d)",
    )
    data.add_argument(
        "--subset",
        choices=sorted(ACTION_SUBSETS),
        default=None,
        help="MSR-Action3D action subset (default: all 20 actions)",
    )
    _add_generated_options(data)
    data.set_defaults(handler=_cmd_data)

    layouts = commands.add_parser(
        "layouts",
        help="list the built-in skeleton layouts, or show one",
        description="List the skeleton layouts, or show one's joints, roles and groups.",
    )
    layouts.add_argument("name", nargs="?", help="a layout name, e.g. msr_action3d")
    layouts.set_defaults(handler=_cmd_layouts)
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
    except (ValueError, FileNotFoundError) as exc:
        print(f"sksom {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
