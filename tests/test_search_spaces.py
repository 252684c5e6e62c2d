"""Every search space contains the parameters of the estimator it tunes, for every estimator.

OptunaSearchCV's first trial is the estimator's own parameters, so that tuning starts from
them and keeps them unless a trial beats them; a parameter outside its own range cannot be
that trial (the hierarchy's 60 x 60 first map was outside 8-40 rows, and tuning lost 0.37).
"""

import pytest
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC

from sksom.model_selection import search_space
from sksom.model_selection._search_space import _sklearn_defaults
from sksom.model_selection._tuning import _stored_params
from sksom.objects import ActorObjectClassifier
from sksom.pipelines import (
    MAP_KINDS,
    SequencePipeline,
    make_action_pipeline,
    make_moving_pose_baseline,
    make_preprocessing,
    make_svm_baseline,
)
from sksom.preprocessing import FrameWise
from sksom.utils.discovery import all_estimators

# The estimators whose __init__ needs an argument, built around one that has a space.
_WITH_ARGUMENTS = {
    "FrameWise": lambda: FrameWise(StandardScaler()),
    "OptunaSearchCV": lambda: _optuna_search(SVC()),
    "SequencePipeline": lambda: SequencePipeline(make_action_pipeline().steps),
}


def _optuna_search(estimator):
    from sksom.model_selection import OptunaSearchCV

    return OptunaSearchCV(estimator)


def _models():
    models = {}
    for name, cls in all_estimators():
        models[name] = _WITH_ARGUMENTS[name]() if name in _WITH_ARGUMENTS else cls()
    models |= {f"sklearn {cls.__name__}": cls() for cls in _sklearn_defaults()}
    for variant in ("likelihood", "ordered", "thesis", "pyramid"):
        for first in MAP_KINDS:
            models[f"hierarchy {variant} {first}"] = make_action_pipeline(
                variant=variant, first=first
            )
    models |= {f"svm baseline {k}": make_svm_baseline(kernel=k) for k in ("rbf", "linear")}
    models["moving pose baseline"] = make_moving_pose_baseline()
    models["preprocessing"] = Pipeline(make_preprocessing())  # its steps
    models["actor-object, logistic"] = ActorObjectClassifier(LogisticRegression())
    return models


MODELS = _models()


@pytest.mark.parametrize("name", list(MODELS))
def test_every_tuned_parameter_starts_inside_its_own_range(name):
    model = MODELS[name]
    space, params = search_space(model), model.get_params(deep=True)
    outside = {p: (params[p], dim) for p, dim in space.items() if params[p] not in dim}
    assert not outside, f"{name}: parameters outside their search space: {outside}"
    # ... so OptunaSearchCV's first trial is exactly the model's own parameters.
    assert len(_stored_params(space, params)) == len(space)


def test_the_estimators_with_a_search_space_are_all_checked():
    tuned = {name for name, model in MODELS.items() if search_space(model)}
    assert {"SOMTransformer", "GrowingGridTransformer", "hierarchy likelihood som"} <= tuned
    assert {name for name, _ in all_estimators()} <= set(MODELS)
