"""Model selection: evaluation protocols as CV splitters, search spaces and Optuna tuning.

The splitters and search spaces need nothing beyond scikit-learn;
:class:`OptunaSearchCV` needs the ``tune`` extra (``pip install "sksom[tune]"``)
and imports optuna only when it is first used.
"""

from ..utils._search_space import Categorical, Float, Int
from ._params import format_params
from ._search_space import search_space, to_param_distributions, to_param_grid
from ._split import CrossSubjectSplit, ThesisSplit

__all__ = [
    "Categorical",
    "CrossSubjectSplit",
    "Float",
    "Int",
    "OptunaSearchCV",
    "ThesisSplit",
    "format_params",
    "search_space",
    "to_param_distributions",
    "to_param_grid",
]


def __getattr__(name):
    if name == "OptunaSearchCV":
        try:
            from ._tuning import OptunaSearchCV
        except ModuleNotFoundError as error:
            if error.name != "optuna":
                raise
            raise ImportError(
                "OptunaSearchCV needs optuna, which sksom installs only with the tune extra: "
                'pip install "sksom[tune]"'
            ) from error
        return OptunaSearchCV
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return __all__
