"""Shared docstring entries: filled everywhere, at the marker's indent, typos caught."""

import inspect
import re

import pytest

from sksom.utils._docstrings import SHARED_DOCS, fill_doc
from sksom.utils.discovery import _public_names

MARKER = re.compile(r"^\s*%\(\w+\)s\s*$", re.MULTILINE)


def _public_objects():
    for qualified, value in _public_names():
        if inspect.isclass(value):
            yield qualified, value
            for method_name, method in inspect.getmembers(value, callable):
                if not method_name.startswith("_") or method_name == "__init__":
                    yield f"{qualified}.{method_name}", method
        elif callable(value):
            yield qualified, value


def test_no_public_docstring_keeps_a_marker():
    unfilled = [name for name, obj in _public_objects() if MARKER.search(obj.__doc__ or "")]
    assert unfilled == []


def test_entries_are_filled_at_the_markers_indent():
    class Step:
        def fit(self, X, y=None):
            """Fit.

            Parameters
            ----------
            %(X_fit)s
            %(y_ignored)s
            """

    fill_doc(Step)
    lines = Step.fit.__doc__.splitlines()
    expected = ["Parameters", "----------"] + "\n".join(
        [SHARED_DOCS["X_fit"], SHARED_DOCS["y_ignored"]]
    ).splitlines()
    indent = "            "
    assert lines[2 : 2 + len(expected)] == [indent + line for line in expected]


def test_a_marker_inside_a_sentence_is_left_alone():
    def f():
        """A ratio of 10 %(X)s is not a marker line."""

    assert fill_doc(f).__doc__ == "A ratio of 10 %(X)s is not a marker line."


def test_an_unknown_name_fails_when_filled():
    def f():
        """Doc.

        %(no_such_entry)s
        """

    with pytest.raises(KeyError, match="no_such_entry"):
        fill_doc(f)
