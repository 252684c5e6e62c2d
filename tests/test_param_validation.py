"""Every public estimator validates its parameters through scikit-learn's ``_parameter_constraints``.

For each estimator that ``all_estimators`` finds, the constraints name exactly the
parameters of ``__init__`` (none unchecked, none left over from a rename), and
scikit-learn's ``check_param_validation`` passes: a value of a wrong type, or of the right
type out of range, makes every fit method raise scikit-learn's ``InvalidParameterError``
naming the parameter, before any data is read. A new estimator needs nothing here unless
its ``__init__`` has a required argument (then it gets an entry in ``REQUIRED``).
"""

import inspect

import pytest
from sklearn.linear_model import LogisticRegression
from sklearn.preprocessing import StandardScaler
from sklearn.utils.estimator_checks import check_param_validation

from sksom.features import TemporalPyramid
from sksom.hierarchy import MapLabelClassifier
from sksom.maps import SOMTransformer
from sksom.utils.discovery import all_estimators

ESTIMATORS = dict(all_estimators())

# The required arguments of the estimators that have any. The pipeline's steps include an
# encoder, so that its chunked fit (not only the plain Pipeline's) is the one checked.
REQUIRED = {
    "FrameWise": lambda: {"estimator": StandardScaler()},
    "OptunaSearchCV": lambda: {"estimator": LogisticRegression()},
    "SequencePipeline": lambda: {
        "steps": [
            ("first", SOMTransformer(3, 4, n_epochs=2)),
            ("pool", TemporalPyramid(levels=2)),
            ("label", MapLabelClassifier()),
        ]
    },
}


def _init_parameters(cls):
    signature = inspect.signature(cls.__init__)
    return {
        name: parameter
        for name, parameter in signature.parameters.items()
        if name != "self"
        and parameter.kind not in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD)
    }


def _instance(name):
    return ESTIMATORS[name](**REQUIRED.get(name, dict)())


@pytest.mark.parametrize("name", sorted(ESTIMATORS))
def test_constraints_name_exactly_the_init_parameters(name):
    cls = ESTIMATORS[name]
    assert set(cls._parameter_constraints) == set(_init_parameters(cls)), (
        f"{name}._parameter_constraints must have one entry per __init__ parameter"
    )


@pytest.mark.parametrize("name", sorted(ESTIMATORS))
def test_bad_parameters_raise_sklearns_invalid_parameter_error(name):
    check_param_validation(name, _instance(name))


def test_required_arguments_are_those_of_the_estimators():
    with_required = {
        name
        for name, cls in ESTIMATORS.items()
        if any(p.default is inspect.Parameter.empty for p in _init_parameters(cls).values())
    }
    assert set(REQUIRED) == with_required
