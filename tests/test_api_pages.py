"""Every public name has an entry in the API reference, so that a new one without a page fails.

The reference is written by ``docs/conf.py`` (``_api_page``) from the ``__all__`` of the
modules it documents. These tests check that it documents every public module of the
package (every module whose path has no underscore), every name the top-level ``sksom``
exports, and that each entry resolves to an object with documentation of its own: a
constant shows the docstring written after its assignment, not that of its type.
"""

import importlib
import importlib.util
import inspect
import shutil
from pathlib import Path

import pytest

import sksom

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = Path(sksom.__file__).parent
# Not part of the library's API: the command line sits on top of it, tests test it.
_NOT_API = {"cli", "tests", "conftest"}


def _load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def conf(tmp_path_factory):
    """docs/conf.py, staged as docs/build.py stages it (conf.py refuses to run in docs/)."""
    pytest.importorskip("sphinx")
    build = _load(ROOT / "docs" / "build.py", "sksom_docs_build")
    staged = tmp_path_factory.mktemp("docs")
    shutil.copy(ROOT / "docs" / "conf.py", staged)
    (staged / build.STAGED_MARK).touch()
    return _load(staged / "conf.py", "sksom_docs_conf")


@pytest.fixture(scope="module")
def entries(conf):
    """The API page's entries: module -> the names listed under it."""
    listed, module = {}, None
    for line in conf._api_page().splitlines():
        if line.startswith(".. currentmodule:: "):
            module = line.split("::")[1].strip()
            listed[module] = set()
        elif module and line.startswith("   ") and not line.lstrip().startswith(":"):
            listed[module].add(line.strip())
    return listed


def _public_modules(package=PACKAGE):
    """``sksom.<path>`` of every module file whose path has no underscore."""
    found = set()
    for path in package.rglob("*.py"):
        parts = path.relative_to(package.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if not any(part.startswith("_") or part in _NOT_API for part in parts[1:]):
            found.add(".".join(parts))
    return found - {"sksom"}


def test_every_public_module_has_a_section(entries):
    missing = sorted(_public_modules() - set(entries))
    assert not missing, f"add these modules to docs/conf.py's _PUBLIC_MODULES: {missing}"


def test_every_top_level_name_has_an_entry(entries):
    for name in sksom.__all__:
        if name == "__version__":  # a version string: the page's title shows it
            continue
        if name in sksom._SUBPACKAGES:
            assert f"sksom.{name}" in entries, name
            continue
        home = sksom._NAMES[name]
        if home.startswith("_"):
            assert name in entries["sksom"], name
        else:
            # A re-export is documented where it is defined, under its sub-package.
            assert name in entries[f"sksom.{home}"], f"{name} is not in sksom.{home}.__all__"


def _own_documentation(conf, module, name):
    try:
        value = getattr(importlib.import_module(module), name)
    except ImportError:  # an optional dependency (optuna) is missing: nothing to read
        return "optional"
    if inspect.isclass(value):
        return value.__dict__.get("__doc__")
    if callable(value) or inspect.ismodule(value):
        return value.__doc__
    return "\n".join(conf._documented_constant(f"{module}.{name}"))


def test_every_entry_has_documentation_of_its_own(conf, entries):
    undocumented = [
        f"{module}.{name}"
        for module, names in entries.items()
        for name in sorted(names)
        if not (_own_documentation(conf, module, name) or "").strip()
    ]
    assert not undocumented
    assert all(importlib.import_module(module).__doc__ for module in entries)


def test_the_checks_see_a_new_public_module_and_a_constant_without_a_docstring(
    conf, tmp_path, monkeypatch
):
    for module in ("__init__", "maps/__init__", "maps/_som", "maps/tools", "maps/tests/test_som",
                   "cli/__init__"):  # fmt: skip
        (tmp_path / "sksom" / f"{module}.py").parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / "sksom" / f"{module}.py").touch()
    assert _public_modules(tmp_path / "sksom") == {"sksom.maps", "sksom.maps.tools"}
    monkeypatch.setattr(sksom.utils, "UNDOCUMENTED", frozenset(), raising=False)
    assert not _own_documentation(conf, "sksom.utils", "UNDOCUMENTED")
