"""Model selection: evaluation protocols as CV splitters, search spaces and Optuna tuning."""

from ._search_space import (
    Categorical,
    Float,
    Int,
    search_space,
    to_param_distributions,
    to_param_grid,
)
from ._split import CrossSubjectSplit, ThesisSplit
from ._tuning import OptunaSearchCV

__all__ = [
    "Categorical",
    "CrossSubjectSplit",
    "Float",
    "Int",
    "OptunaSearchCV",
    "ThesisSplit",
    "search_space",
    "to_param_distributions",
    "to_param_grid",
]
