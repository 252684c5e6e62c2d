"""Argument checks of the ``sksom`` command, run by argparse before any work starts.

Every check is an argparse ``type``: a bad value stops the command at parse
time, before data is generated or a model trained, with exit code 2 and one
line that names the option and the problem.
"""

import argparse
import os
from pathlib import Path

__all__ = [
    "OUTPUT_ROOT",
    "OneLineParser",
    "existing_dir",
    "existing_file",
    "fraction",
    "new_file",
    "output_dir",
    "non_negative_float",
    "non_negative_int",
    "positive_float",
    "positive_int",
]

# The commands' figures go to a folder of each command and data set in here, unless --out.
OUTPUT_ROOT = "sksom-output"


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (and exit code 2), not a usage dump."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _number(kind, text):
    try:
        return kind(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{'an integer' if kind is int else 'a number'} is needed, got {text!r}"
        ) from None


def _at_least(kind, low, strict):
    def check(text):
        value = _number(kind, text)
        if value < low or (strict and value == low) or value != value:  # NaN fails too
            raise argparse.ArgumentTypeError(f"must be {'>' if strict else '>='} {low}, got {text}")
        return value

    check.__name__ = f"{'positive' if strict else 'non-negative'} {kind.__name__}"
    return check


positive_int = _at_least(int, 0, strict=True)
non_negative_int = _at_least(int, 0, strict=False)
positive_float = _at_least(float, 0.0, strict=True)
non_negative_float = _at_least(float, 0.0, strict=False)


def fraction(text):
    """A number from 0 to 1."""
    value = _number(float, text)
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be between 0 and 1, got {text}")
    return value


def existing_file(text):
    """The path of a file that exists."""
    path = Path(text)
    if not path.is_file():
        raise argparse.ArgumentTypeError(
            f"{text} is a folder, not a file" if path.is_dir() else f"file {text} does not exist"
        )
    return path


def existing_dir(text):
    """The path of a folder that exists."""
    path = Path(text)
    if not path.is_dir():
        raise argparse.ArgumentTypeError(f"folder {text} does not exist")
    return path


def output_dir(text):
    """A folder to write into: it exists, or can be created inside a writable folder."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a file, not a folder")
    existing = next(p for p in (path.absolute(), *path.absolute().parents) if p.exists())
    if not existing.is_dir() or not os.access(existing, os.W_OK | os.X_OK):
        raise argparse.ArgumentTypeError(f"cannot write to {text}: {existing} is not writable")
    return path


def new_file(text):
    """The path of a file to write, in a folder that exists."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a folder; give a file name")
    if not path.parent.is_dir():
        raise argparse.ArgumentTypeError(f"folder {path.parent} does not exist")
    return path
