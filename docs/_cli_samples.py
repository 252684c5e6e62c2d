"""The sample output of every ``sksom`` command in docs/cli.md, produced by running them.

Every sample of the page sits between ``<!-- sample: ARGS -->`` and
``<!-- end sample -->``, ARGS being the command's arguments; this script runs
each command (``sksom.cli.main``, in this process, on generated data, with
``SKSOM_DATA`` unset) in a temporary folder, so that its figures and files go
there, and puts what it printed between the markers::

    python docs/_cli_samples.py              # rewrite the samples of docs/cli.md
    python docs/_cli_samples.py PAGE         # of another copy (docs/build.py: the staged one)

Timings and scores in the output are those of the run: on generated data,
with settings chosen to be fast, not the documented results.
"""

import argparse
import contextlib
import io
import os
import re
import shlex
import sys
import tempfile
from pathlib import Path

PAGE = Path(__file__).resolve().parent / "cli.md"
_SAMPLE = re.compile(
    r"(?P<start><!-- sample: (?P<args>.*?) -->\n)(?P<body>.*?)(?P<end><!-- end sample -->)", re.S
)


@contextlib.contextmanager
def _session(folder):
    """Run in ``folder`` without real data; restore the working folder and SKSOM_DATA."""
    cwd, data = os.getcwd(), os.environ.pop("SKSOM_DATA", None)
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(cwd)
        if data is not None:
            os.environ["SKSOM_DATA"] = data


def run(args, folder):
    """What ``sksom ARGS`` prints (stdout and stderr, in order), run in ``folder``."""
    from sksom.cli import main

    output = io.StringIO()
    with (
        _session(folder),
        contextlib.redirect_stdout(output),
        contextlib.redirect_stderr(output),
        contextlib.suppress(SystemExit),  # --help exits after printing
    ):
        main(shlex.split(args))
    return output.getvalue().replace(str(folder) + os.sep, "")


def write_samples(page=PAGE):
    """Run every command of ``page`` and write its output between its markers."""
    text = Path(page).read_text()

    def sample(match):
        with tempfile.TemporaryDirectory(prefix="sksom-cli-") as folder:
            print(f"sksom {match['args']}", file=sys.stderr, flush=True)
            out = run(match["args"], Path(folder).resolve())
        block = f"```text\n$ sksom {match['args']}\n{out.rstrip()}\n```\n"
        return match["start"] + block + match["end"]

    Path(page).write_text(_SAMPLE.sub(sample, text))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("page", nargs="?", type=Path, default=PAGE)
    write_samples(parser.parse_args(argv).page)


if __name__ == "__main__":
    main()
