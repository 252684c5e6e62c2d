"""Build sksom's HTML documentation without writing into the source tree.

Sphinx writes its generated pages (the API reference, the example gallery and the
gallery's figures and outputs) into its source folder, and the gallery runs the examples
there. This script copies ``docs/`` and ``examples/`` into a temporary folder, builds
from that copy and removes it, so the repository stays exactly as it was::

    python docs/build.py                     # into sksom's per-user cache folder
    python docs/build.py OUTPUT -W --keep-going   # a folder of your own; sphinx options

It prints where ``index.html`` is. The examples that read real data run where
``SKSOM_DATA`` is set; the others run on the built-in generated data. The command-line
page's samples are produced afresh in the copy by running the commands
(``_cli_samples.py``).
"""

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

import platformdirs
from sphinx.cmd.build import build_main

REPOSITORY = Path(__file__).resolve().parent.parent
# What an earlier in-tree build may have left: never copied into the staged sources.
_GENERATED = ("_build", "generated", "auto_examples", "api.rst", "sg_execution_times.rst")
STAGED_MARK = ".staged-by-build-py"


def default_output():
    return Path(platformdirs.user_cache_dir("sksom")) / "docs" / "html"


def stage_sources(staging):
    """Copy the docs and the examples side by side, as conf.py expects them."""
    shutil.copytree(REPOSITORY / "docs", staging / "docs",
                    ignore=shutil.ignore_patterns(*_GENERATED, "__pycache__"))  # fmt: skip
    shutil.copytree(REPOSITORY / "examples", staging / "examples",
                    ignore=shutil.ignore_patterns("sksom-output", "__pycache__"))  # fmt: skip
    (staging / "docs" / STAGED_MARK).touch()
    return staging / "docs"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", type=Path, default=default_output(),
                        help="folder for the HTML pages (default: %(default)s)")  # fmt: skip
    args, sphinx_options = parser.parse_known_args(argv)
    with tempfile.TemporaryDirectory(prefix="sksom-docs-") as staging:
        source = stage_sources(Path(staging))
        from _cli_samples import write_samples  # beside this script, so on sys.path

        write_samples(source / "cli.md")
        status = build_main(["-b", "html", *sphinx_options, str(source), str(args.output)])
    if status == 0:
        print(f"documentation: {args.output.resolve() / 'index.html'}")
    return status


if __name__ == "__main__":
    sys.exit(main())
