"""The package's layers: which sub-packages may import which, whose private modules, and what
``import sksom`` loads."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import sksom

PACKAGE = Path(sksom.__file__).parent

# What each top-level module of sksom may import (docs/index.md draws the same layers).
# The estimators and the data structures they stand on never reach up to the tools built
# on them: tuning, datasets, ready-made pipelines, streams, the command line.
_GROUND = {"utils", "skeleton", "base"}
_ESTIMATORS = {"preprocessing", "maps", "hierarchy", "features", "neighbors"}
ALLOWED = {
    "utils": set(),
    "skeleton": set(),
    "base": {"utils", "skeleton"},
    **dict.fromkeys(_ESTIMATORS, _GROUND),
    "datasets": {"utils", "skeleton"},
    "model_selection": {"utils"},
    "evaluation": {"utils"},  # private scikit-learn API through utils._sklearn_compat
    "pipelines": _GROUND | _ESTIMATORS,
    # The recognizer builds its training streams with the generators of datasets.
    "online": _GROUND | _ESTIMATORS | {"datasets", "pipelines"},
    "objects": _GROUND | _ESTIMATORS | {"pipelines", "online"},
    "_persistence": {"skeleton", "utils", "__version__"},
    "cli": _GROUND | _ESTIMATORS | {"datasets", "model_selection", "evaluation", "pipelines",
                                    "online", "objects", "_persistence", "__version__"},
}  # fmt: skip


def _imported_subpackages(path):
    """The top-level sksom modules that the file at ``path`` imports."""
    module_parts = list(path.relative_to(PACKAGE).with_suffix("").parts)[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = module_parts[: len(module_parts) - node.level + 1]
            target = base + (node.module.split(".") if node.module else [])
            found.update(target[:1] if target else (alias.name for alias in node.names))
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("sksom."):
            found.add(node.module.split(".")[1])
        elif isinstance(node, ast.Import):
            found.update(a.name.split(".")[1] for a in node.names if a.name.startswith("sksom."))
    return found


def _library_files(subpackage):
    start = PACKAGE / subpackage
    files = start.rglob("*.py") if start.is_dir() else [start.with_suffix(".py")]
    return [f for f in files if "tests" not in f.relative_to(PACKAGE).parts]


@pytest.mark.parametrize("module", sorted(ALLOWED))
def test_each_module_imports_only_the_layers_below_it(module):
    for path in _library_files(module):
        upward = _imported_subpackages(path) - ALLOWED[module] - {module}
        assert not upward, f"{path.relative_to(PACKAGE)} imports {sorted(upward)}"


def test_every_module_of_the_package_has_a_place_in_the_layers():
    top = {p.stem for p in PACKAGE.glob("*.py")} | {
        p.parent.name for p in PACKAGE.glob("*/__init__.py")
    }
    # conftest.py holds pytest fixtures for the tests under sksom/, not library code.
    assert top - {"__init__", "_numba_cache", "conftest"} <= set(ALLOWED), sorted(
        top - set(ALLOWED)
    )


def _fake_module(tmp_path, monkeypatch, subpackage, code):
    """A module ``sksom/<subpackage>/_x.py`` of ``code`` in a fake package the checks read."""
    fake = tmp_path / "sksom"
    (fake / subpackage).mkdir(parents=True)
    source = fake / subpackage / "_x.py"
    source.write_text(code)
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", fake)
    return source


def test_the_layer_check_sees_relative_and_absolute_imports(tmp_path, monkeypatch):
    code = "from ..model_selection import Int\nimport sksom.datasets\nfrom . import _y\n"
    source = _fake_module(tmp_path, monkeypatch, "maps", code)
    assert _imported_subpackages(source) == {"model_selection", "datasets", "maps"}


def _absolute_imports(path):
    """``(module, names)`` of every import in the file at ``path``, relative ones resolved."""
    package = ["sksom", *path.relative_to(PACKAGE).with_suffix("").parts[:-1]]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            module = ".".join(base + (node.module.split(".") if node.module else []))
            yield module, [alias.name for alias in node.names]
        elif isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, []


def _package_files():
    return sorted(PACKAGE.rglob("*.py"))


def _private_imports_of_other_subpackages(path):
    """``<sub-package>.<private module>`` that the file imports from another sub-package.

    ``utils`` is exempt: its modules hold what every layer needs, private or not.
    """
    own = path.relative_to(PACKAGE).parts[0]
    found = set()
    for module, names in _absolute_imports(path):
        parts = module.split(".")
        candidates = [parts] + [parts + [name] for name in names]
        for target in candidates:
            outside = len(target) > 2 and target[0] == "sksom" and target[1] not in (own, "utils")
            if outside and target[2].startswith("_"):
                found.add(".".join(target[1:3]))
    return found


KNOWN_PRIVATE_IMPORTS = {}


def test_no_module_imports_another_subpackages_private_module():
    found = {}
    library = (p for p in _package_files() if "tests" not in p.relative_to(PACKAGE).parts)
    for path in library:
        private = _private_imports_of_other_subpackages(path)
        if private:
            found[path.relative_to(PACKAGE).as_posix()] = private
    assert found == KNOWN_PRIVATE_IMPORTS


def _private_sklearn_imports(path):
    """The private scikit-learn names or modules that the file imports."""
    found = set()
    for module, names in _absolute_imports(path):
        if module.split(".")[0] != "sklearn":
            continue
        if any(part.startswith("_") for part in module.split(".")):
            found.add(module)
        found.update(f"{module}.{name}" for name in names if name.startswith("_"))
    return found


def test_private_scikit_learn_api_only_through_the_compatibility_module():
    compat = PACKAGE / "utils" / "_sklearn_compat.py"
    found = {
        path.relative_to(PACKAGE).as_posix()
        for path in _package_files()
        if path != compat and _private_sklearn_imports(path)
    }
    assert not found, sorted(found)


def test_the_private_import_checks_see_relative_and_absolute_imports(tmp_path, monkeypatch):
    code = (
        "from ..maps._distributed import add\nfrom sksom.online import _frontend\n"
        "from ..utils._threads import in_threads\nfrom ._chunked import y\n"
        "from sklearn.base import _fit_context, clone\nimport sklearn.utils._param_validation\n"
    )
    source = _fake_module(tmp_path, monkeypatch, "pipelines", code)
    assert _private_imports_of_other_subpackages(source) == {
        "maps._distributed",
        "online._frontend",
    }
    assert _private_sklearn_imports(source) == {
        "sklearn.base._fit_context", "sklearn.utils._param_validation",
    }  # fmt: skip


def _modules_loaded_by(code):
    script = f"import sys\n{code}\nprint(' '.join(sorted(sys.modules)))"
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            check=True)  # fmt: skip
    return set(result.stdout.split())


def test_import_sksom_loads_no_subpackage_and_no_optuna():
    loaded = _modules_loaded_by("import sksom")
    assert "optuna" not in loaded
    assert not {m for m in loaded if m.startswith("sksom.") and m != "sksom._numba_cache"}


def test_importing_the_estimators_does_not_load_optuna():
    loaded = _modules_loaded_by(
        "import sksom.maps, sksom.preprocessing, sksom.hierarchy, sksom.pipelines, "
        "sksom.model_selection; from sksom.model_selection import CrossSubjectSplit"
    )
    assert "sksom.maps" in loaded
    assert "optuna" not in loaded


def test_top_level_names_resolve_lazily():
    for name in sksom.__all__:
        assert getattr(sksom, name) is not None
    assert sksom.SOMTransformer is sksom.maps.SOMTransformer
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        sksom.nope  # noqa: B018


def test_optuna_search_cv_is_reachable_where_it_was():
    pytest.importorskip("optuna")
    from sksom.model_selection import OptunaSearchCV
    from sksom.model_selection._tuning import OptunaSearchCV as defined

    assert OptunaSearchCV is defined


def test_tuning_without_optuna_says_which_extra_to_install():
    script = (
        "import sys; sys.modules['optuna'] = None\n"
        "import sksom.model_selection as ms\n"
        "try:\n    ms.OptunaSearchCV\nexcept ImportError as e:\n    print(e)\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert 'pip install "sksom[tune]"' in result.stdout, result.stderr
