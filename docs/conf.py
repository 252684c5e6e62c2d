"""Sphinx configuration of sksom's documentation: the user guide (the Markdown pages),
the API reference (built from every sub-package's ``__all__``) and the example gallery.

Build it with ``python docs/build.py`` (the ``docs`` extra), which builds from a copy of
``docs/`` and ``examples/`` so that the generated pages never land in the source tree.
"""

import ast
import importlib
import inspect
from pathlib import Path

from sphinx.errors import ConfigError
from sphinx.util import logging

import sksom

logger = logging.getLogger(__name__)

if not (Path(__file__).parent / ".staged-by-build-py").exists():
    raise ConfigError(
        "build the documentation with `python docs/build.py [OUTPUT]`: a sphinx run on docs/ "
        "itself would write the API pages and the example gallery into the source tree"
    )

project = "sksom"
author = "sksom developers"
copyright = "2026, sksom developers"
release = version = sksom.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "auto_examples/*.ipynb", "auto_examples/*.py"]
templates_path = ["_templates"]
html_theme = "alabaster"
html_static_path = []

autosummary_generate = True
# sklearn's metadata-routing setters are generated on every estimator; sklearn documents them.
autodoc_default_options = {
    "exclude-members": ",".join(
        f"set_{method}_request"
        for method in (
            "fit",
            "partial_fit",
            "predict",
            "predict_proba",
            "score",
            "split",
            "transform",
            "inverse_transform",
            "decision_function",
        )
    )
}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]

sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    # Every example runs (those on real data fall back to generated data without SKSOM_DATA).
    "filename_pattern": r"\.py$",
    "download_all_examples": False,
    "within_subsection_order": "FileNameSortKey",
}

# The API reference lists exactly what each sub-package exports, so that a new public name
# is documented by construction and a removed one disappears.
_SUBPACKAGES = sorted(sksom._SUBPACKAGES)
# The public modules that are not sub-packages (no underscore in their path), from theirs.
_PUBLIC_MODULES = ("base", "utils.discovery")


def _own_top_level_names():
    """The names that only the top level ``sksom`` exports (not a sub-package's re-export)."""
    return sorted(name for name, home in sksom._NAMES.items() if home.startswith("_"))


def _summary(module, members):
    return [f".. currentmodule:: {module}", "", ".. autosummary::", "   :toctree: generated",
            "   :nosignatures:", "", *(f"   {member}" for member in members), ""]  # fmt: skip


def _section(title, module, members):
    title = f"``{title}``"
    header = [title, "-" * len(title), "", f".. automodule:: {module}", "   :no-members:", ""]
    return header + _summary(module, members)


def _api_page():
    lines = ["API reference", "=============", ""]
    lines += [
        "Every public name of every sub-package and public module, from its ``__all__``.",
        "The top-level ``sksom`` re-exports the most used ones, and defines the model files'",
        "functions.",
        "",
    ]
    lines += _section("sksom", "sksom", _own_top_level_names())
    for name in sorted([*_SUBPACKAGES, *_PUBLIC_MODULES]):
        module = importlib.import_module(f"sksom.{name}")
        lines += _section(f"sksom.{name}", f"sksom.{name}", sorted(module.__all__))
    return "\n".join(lines)


def _write_api_page(app, config):
    (Path(app.srcdir) / "api.rst").write_text(_api_page())


def _assigned_names(statement):
    targets = statement.targets if isinstance(statement, ast.Assign) else [statement.target]
    return {target.id for target in targets if isinstance(target, ast.Name)}


def _docstring_after_assignment(module, attribute):
    """The string that follows ``attribute = ...`` at the top of ``module``'s source."""
    body = ast.parse(inspect.getsource(module)).body
    for statement, following in zip(body, body[1:]):
        if (
            isinstance(statement, (ast.Assign, ast.AnnAssign))
            and attribute in _assigned_names(statement)
            and isinstance(following, ast.Expr)
            and isinstance(following.value, ast.Constant)
            and isinstance(following.value.value, str)
        ):
            return inspect.cleandoc(following.value.value)
    return None


def _documented_constant(qualified_name):
    """The docstring written after a public constant where it is defined: autodoc looks for
    it only in the module that the API names (the sub-package), not in the private module
    that defines the constant."""
    package_name, _, attribute = qualified_name.rpartition(".")
    package = importlib.import_module(package_name)
    for _, module in inspect.getmembers(package, inspect.ismodule):
        # getattr: a test folder imported by pytest is a namespace package, without a file.
        if module.__name__.startswith(package_name + ".") and getattr(module, "__file__", None):
            docstring = _docstring_after_assignment(module, attribute)
            if docstring is not None:
                return docstring.splitlines()
    logger.warning(f"the public constant {qualified_name} has no docstring where it is "
                   "defined: write one after its assignment")  # fmt: skip
    return []


def _constant_docstring(app, what, name, obj, options, lines):
    # Without this, autodoc shows the docstring of the constant's type (frozenset, dict, ...).
    if what == "data":
        lines[:] = _documented_constant(name)


def setup(app):
    app.connect("config-inited", _write_api_page)  # before the sources are listed
    app.connect("autodoc-process-docstring", _constant_docstring)
