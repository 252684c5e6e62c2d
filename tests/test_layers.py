"""The package's layers: which sub-packages may import which, and what ``import sksom`` loads."""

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
    "evaluation": set(),
    "pipelines": _GROUND | _ESTIMATORS,
    "online": _GROUND | _ESTIMATORS | {"pipelines"},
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


def test_the_layer_check_sees_relative_and_absolute_imports(tmp_path, monkeypatch):
    fake = tmp_path / "sksom"
    (fake / "maps").mkdir(parents=True)
    source = fake / "maps" / "_x.py"
    source.write_text(
        "from ..model_selection import Int\nimport sksom.datasets\nfrom . import _y\n"
    )
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", fake)
    assert _imported_subpackages(source) == {"model_selection", "datasets", "maps"}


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
