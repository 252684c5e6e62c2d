"""The private scikit-learn API that sksom uses, in one place.

scikit-learn may move or rename what it does not document; sksom imports
such names only from here (under their scikit-learn names), so that a new
scikit-learn release is met by changing this module alone.
``tests/test_layers.py`` fails on a private scikit-learn import anywhere else.
"""

from sklearn.base import _fit_context
from sklearn.model_selection._split import GroupsConsumerMixin
from sklearn.pipeline import _final_estimator_has
from sklearn.utils import _safe_indexing
from sklearn.utils._param_validation import (
    HasMethods,
    Hidden,
    Interval,
    InvalidParameterError,
    StrOptions,
    validate_parameter_constraints,
    validate_params,
)
from sklearn.utils._user_interface import _print_elapsed_time
from sklearn.utils.metaestimators import _safe_split
from sklearn.utils.validation import _check_feature_names_in

__all__ = [
    "GroupsConsumerMixin",
    "HasMethods",
    "Hidden",
    "Interval",
    "InvalidParameterError",
    "StrOptions",
    "_check_feature_names_in",
    "_final_estimator_has",
    "_fit_context",
    "_print_elapsed_time",
    "_safe_indexing",
    "_safe_split",
    "validate_parameter_constraints",
    "validate_params",
]
