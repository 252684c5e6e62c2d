"""Hyper-parameter tuning of any pipeline with Optuna and group-aware cross-validation."""

import hashlib
import itertools
import time
from copy import deepcopy
from numbers import Integral, Real

import numpy as np
import optuna
from joblib import Parallel, delayed
from sklearn.base import BaseEstimator, MetaEstimatorMixin, clone
from sklearn.metrics import check_scoring
from sklearn.model_selection import check_cv
from sklearn.utils import get_tags
from sklearn.utils.metaestimators import available_if
from sklearn.utils.validation import check_is_fitted, indexable

from ..utils._search_space import Categorical, Int
from ..utils._sklearn_compat import HasMethods, Interval, StrOptions, _fit_context, _safe_split
from ._params import format_params
from ._search_space import search_space

__all__ = ["OptunaSearchCV"]


def _fit_and_score(estimator, X, y, train, test, scorer, fit_params):
    X_train, y_train = _safe_split(estimator, X, y, train)
    X_test, y_test = _safe_split(estimator, X, y, test, train)
    start = time.perf_counter()
    estimator.fit(X_train, y_train, **fit_params)
    fit_time = time.perf_counter() - start
    return scorer(estimator, X_test, y_test), fit_time


def _outcome(trial, n_folds):
    """A finished trial in words: its score over its folds, or after how many it stopped."""
    state = trial.state.name.lower()
    if trial.state == optuna.trial.TrialState.COMPLETE:
        return f"score {trial.value:.4f} over {n_folds} folds"
    if trial.state == optuna.trial.TrialState.PRUNED:
        return f"pruned after {len(trial.intermediate_values)} of {n_folds} folds"
    return state


def _best_estimator_available(search):
    return search.refit and hasattr(search, "best_estimator_")


def _delegate(method):
    """A method of the search that forwards to the refitted best estimator."""

    def check(search):
        check_is_fitted(search, "best_estimator_")
        return hasattr(search.best_estimator_, method)

    def forward(self, X):
        return getattr(self.best_estimator_, method)(X)

    forward.__name__ = method
    forward.__doc__ = f"Call ``{method}`` of the best estimator (needs ``refit=True``)."
    return available_if(check)(forward)


class OptunaSearchCV(MetaEstimatorMixin, BaseEstimator):
    """Tune any estimator or pipeline with Optuna and cross-validation.

    Each trial draws parameters from the search space, scores them by
    cross-validation (with ``groups`` for subject-aware splitting) and,
    fold by fold, lets Optuna's pruner stop trials that fall behind. The best
    parameters are refitted on all the data.

    The estimator's own parameters are the first trial, and they stay the
    best unless a trial scores strictly higher, so tuning never returns a
    model that cross-validated worse than the estimator it was given.

    The study lives in memory unless a ``storage`` is given: fitting twice
    runs two independent searches, as scikit-learn's searches do. With a
    storage (any database URL that Optuna accepts; a PostgreSQL URL lets
    several machines work on one study, see ``docs/tuning.md``), each fit
    starts a new study there unless ``study_name`` names one to continue.

    Parameters
    ----------
    estimator : estimator instance
        The estimator or pipeline to tune.
    param_distributions : dict, default=None
        Overrides and extensions of the search space that the estimators
        describe themselves (see :func:`search_space`): values are
        :class:`Int`, :class:`Float`, :class:`Categorical`, a list of choices,
        or ``None`` to leave a parameter untuned.
    n_trials : int, default=20
        Trials to run in this call (a continued study adds them to its old ones).
    timeout : float, default=None
        Stop starting new trials after this many seconds.
    cv : int, cross-validation generator or iterable, default=5
        As in sklearn; pass e.g. ``CrossSubjectSplit()`` or ``GroupKFold`` and
        give ``groups`` to ``fit``.
    scoring : str or callable, default=None
        Score to maximise; the estimator's ``score`` by default.
    storage : str, optuna storage or None, default=None
        Where the study is kept: ``None`` in memory only, else an Optuna
        storage URL such as ``"sqlite:///studies.db"``.
    study_name : str, default=None
        The study to continue (or to share with other processes) in
        ``storage``: its trials so far are kept and ``n_trials`` more added;
        a name the storage does not hold starts that study. By default every
        fit starts a new study, named after the estimator and the search
        space with a number that the storage does not hold yet.
    pruner : {"median", "none"} or optuna pruner, default="median"
        Pruning of poor trials fold by fold; ``"median"`` is Optuna's
        ``MedianPruner`` with 5 start-up trials.
    n_jobs : int, default=1
        Trials run in parallel (threads of one process). For many processes or
        machines, start several searches on the same storage and study name.
    cv_n_jobs : int, default=1
        Folds of one trial run in parallel with joblib (use
        ``joblib.parallel_config(backend="dask")`` for a cluster). Parallel
        folds are reported together, so pruning then acts per trial.
    refit : bool, default=True
        Refit the best parameters on all data (``best_estimator_``).
    random_state : int, RandomState instance or None, default=None
        Seeds Optuna's TPE sampler.
    verbose : int, default=0
        1 prints one line per finished trial.

    Attributes
    ----------
    study_ : optuna.Study
        The study, with all its trials (including those of earlier runs).
    best_params_ : dict
        Best parameters found: the estimator's own ones unless a trial scored
        strictly higher.
    best_score_ : float
        Their mean cross-validated score.
    default_score_ : float or None
        The mean cross-validated score of the estimator's own parameters (the
        study's first trial); None if some of them lie outside the search
        space or their trial did not complete.
    best_estimator_ : estimator
        The estimator refitted with ``best_params_`` (when ``refit=True``).
    cv_results_ : dict of ndarray
        One entry per completed trial (``params``, ``mean_test_score``,
        ``std_test_score``, ``split{k}_test_score``, ``mean_fit_time``,
        ``number``), ready for ``pandas.DataFrame(search.cv_results_)``.
    search_space_ : dict
        The search space used.
    n_trials_ : int
        Trials of the study that completed (all runs).

    Examples
    --------
    >>> from sklearn.datasets import load_iris
    >>> from sklearn.svm import SVC
    >>> from sksom.model_selection import OptunaSearchCV
    >>> X, y = load_iris(return_X_y=True)
    >>> search = OptunaSearchCV(SVC(), n_trials=5, cv=3, storage=None, random_state=0)
    >>> search.fit(X, y).best_score_ > 0.8
    True
    >>> sorted(search.best_params_)
    ['C', 'gamma']
    """

    _parameter_constraints = {
        "estimator": [HasMethods(["fit"])],
        "param_distributions": [dict, None],
        "n_trials": [Interval(Integral, 1, None, closed="left")],
        "timeout": [Interval(Real, 0, None, closed="neither"), None],
        "cv": ["cv_object"],
        "scoring": [str, callable, None],
        "storage": [str, None, HasMethods(["create_new_study"])],
        "study_name": [str, None],
        "pruner": [StrOptions({"median", "none"}), HasMethods(["prune"])],
        "n_jobs": [Integral],
        "cv_n_jobs": [Integral, None],
        "refit": ["boolean"],
        "random_state": ["random_state"],
        "verbose": ["verbose"],
    }

    def __init__(
        self,
        estimator,
        param_distributions=None,
        *,
        n_trials=20,
        timeout=None,
        cv=5,
        scoring=None,
        storage=None,
        study_name=None,
        pruner="median",
        n_jobs=1,
        cv_n_jobs=1,
        refit=True,
        random_state=None,
        verbose=0,
    ):
        self.estimator = estimator
        self.param_distributions = param_distributions
        self.n_trials = n_trials
        self.timeout = timeout
        self.cv = cv
        self.scoring = scoring
        self.storage = storage
        self.study_name = study_name
        self.pruner = pruner
        self.n_jobs = n_jobs
        self.cv_n_jobs = cv_n_jobs
        self.refit = refit
        self.random_state = random_state
        self.verbose = verbose

    @_fit_context(prefer_skip_nested_validation=False)
    def fit(self, X, y=None, *, groups=None, **fit_params):
        """Run the trials, then refit the best parameters on all of ``X``.

        Parameters
        ----------
        X : collection of sequences or array-like
            Training data, in any form the estimator accepts.
        y : array-like of shape (n_samples,), default=None
            Targets.
        groups : array-like of shape (n_samples,), default=None
            Group of each sample (the subject) for group-aware splitters.
        **fit_params : dict
            Passed to the estimator's ``fit``.

        Returns
        -------
        self : OptunaSearchCV
        """
        X, y, groups = indexable(X, y, groups)
        self.search_space_ = search_space(self.estimator, self.param_distributions)
        if not self.search_space_:
            raise ValueError(
                f"Nothing to tune: {type(self.estimator).__name__} describes no search "
                "space; pass param_distributions."
            )
        cv = check_cv(self.cv, y, classifier=_is_classifier(self.estimator))
        splits = list(cv.split(X, y, groups))
        scorer = check_scoring(self.estimator, scoring=self.scoring)
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        self.study_ = self._create_study()
        # The estimator's own parameters are the first trial: the search starts from them.
        defaults = _stored_params(self.search_space_, self.estimator.get_params(deep=True))
        if defaults and not self.study_.trials:
            self.study_.enqueue_trial(defaults, skip_if_exists=True)
        objective = self._objective(X, y, splits, scorer, fit_params)
        self.study_.optimize(
            objective,
            n_trials=self.n_trials,
            timeout=self.timeout,
            n_jobs=self.n_jobs,
            callbacks=[self._reporter(len(splits))] if self.verbose else None,
        )
        completed = self.study_.get_trials(states=(optuna.trial.TrialState.COMPLETE,))
        if not completed:
            raise RuntimeError("No trial completed; see the study's failed trials.")
        self.n_trials_ = len(completed)
        self.cv_results_ = _cv_results(completed, len(splits))
        own = defaults if len(defaults) == len(self.search_space_) else None
        best, self.default_score_ = _best_and_own_score(completed, own)
        self.best_params_ = {
            name: dim.value_of(best.params, name) for name, dim in self.search_space_.items()
        }
        self.best_score_ = best.value
        if self.refit:
            self.best_estimator_ = clone(self.estimator).set_params(**self.best_params_)
            self.best_estimator_.fit(X, y, **fit_params)
        return self

    def _make_pruner(self):
        if isinstance(self.pruner, str):
            if self.pruner == "median":
                return optuna.pruners.MedianPruner(n_startup_trials=5)
            return optuna.pruners.NopPruner()
        return self.pruner

    def _create_study(self):
        seed = self.random_state
        if seed is not None and not isinstance(seed, Integral):
            seed = int(np.random.RandomState(seed).randint(2**31))  # RandomState → a seed
        study = optuna.create_study(
            storage=self.storage,
            study_name=self.study_name or self._new_study_name(),
            direction="maximize",
            sampler=optuna.samplers.TPESampler(seed=seed),
            pruner=self._make_pruner(),
            load_if_exists=self.study_name is not None,  # continued only when named
        )
        if study.trials and seed is not None:
            # A resumed study with the first run's seed would draw the first run's trials
            # again; a seed derived from (seed, trials so far) stays reproducible and new.
            resumed = np.random.SeedSequence([seed, len(study.trials)]).generate_state(1)[0]
            study.sampler = optuna.samplers.TPESampler(seed=int(resumed))
        return study

    def _new_study_name(self):
        """The estimator's class, a digest of the search, and the first number not yet taken."""
        description = repr(self.estimator) + repr(sorted(self.search_space_.items()))
        digest = hashlib.sha1(description.encode()).hexdigest()[:10]
        stem = f"{type(self.estimator).__name__}-{digest}"
        taken = set() if self.storage is None else set(optuna.get_all_study_names(self.storage))
        return next(f"{stem}-{k}" for k in itertools.count(1) if f"{stem}-{k}" not in taken)

    def _objective(self, X, y, splits, scorer, fit_params):
        def objective(trial):
            params = {name: dim.suggest(trial, name) for name, dim in self.search_space_.items()}
            trial.set_user_attr("params", _jsonable(params))
            estimator = clone(self.estimator).set_params(**params)
            if (self.cv_n_jobs or 1) == 1:
                results = []
                for fold, (train, test) in enumerate(splits):
                    results.append(
                        _fit_and_score(clone(estimator), X, y, train, test, scorer, fit_params)
                    )
                    trial.report(float(np.mean([score for score, _ in results])), fold)
                    if self.verbose:
                        print(
                            f"  trial #{trial.number}: fold {fold + 1} of {len(splits)} done, "
                            f"score {results[-1][0]:.4f} ({results[-1][1]:.0f} s)",
                            flush=True,
                        )
                    if trial.should_prune():
                        raise optuna.TrialPruned()
            else:
                results = Parallel(n_jobs=self.cv_n_jobs)(
                    delayed(_fit_and_score)(clone(estimator), X, y, train, test, scorer, fit_params)
                    for train, test in splits
                )
            scores = [float(score) for score, _ in results]
            trial.set_user_attr("split_scores", scores)
            trial.set_user_attr("fit_times", [float(t) for _, t in results])
            return float(np.mean(scores))

        return objective

    def _reporter(self, n_folds):
        """A callback that prints each finished trial: n of N, best so far, time left."""
        start, finished = time.perf_counter(), 0

        def report(study, trial):
            nonlocal finished
            finished += 1
            completed = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
            best = f"{study.best_value:.4f}" if completed else "none yet"
            elapsed = time.perf_counter() - start
            left = elapsed / finished * (self.n_trials - finished)
            print(f"trial {finished} of {self.n_trials} (#{trial.number}): "
                  f"{_outcome(trial, n_folds)}, best so far {best}; {elapsed:.0f} s, about "
                  f"{left:.0f} s left; {format_params(trial.user_attrs.get('params', {}))}",
                  flush=True)  # fmt: skip

        return report

    predict = _delegate("predict")
    predict_proba = _delegate("predict_proba")
    decision_function = _delegate("decision_function")
    transform = _delegate("transform")

    @available_if(_best_estimator_available)
    def score(self, X, y=None):
        """Score of the best estimator on ``X``, with the search's scoring."""
        scorer = check_scoring(self.best_estimator_, scoring=self.scoring)
        return scorer(self.best_estimator_, X, y)

    @property
    def classes_(self):
        check_is_fitted(self, "best_estimator_")
        return self.best_estimator_.classes_

    @property
    def n_features_in_(self):
        """Number of features the best estimator was fitted on."""
        check_is_fitted(self, "best_estimator_")
        return self.best_estimator_.n_features_in_

    def __sklearn_tags__(self):
        # The search is whatever kind of estimator it tunes (as sklearn's own searches).
        tags = super().__sklearn_tags__()
        inner = get_tags(self.estimator)
        tags.estimator_type = inner.estimator_type
        tags.classifier_tags = deepcopy(inner.classifier_tags)
        tags.regressor_tags = deepcopy(inner.regressor_tags)
        tags.transformer_tags = deepcopy(inner.transformer_tags)
        tags.input_tags = deepcopy(inner.input_tags)
        tags.target_tags = deepcopy(inner.target_tags)
        return tags


def _best_and_own_score(trials, own):
    """The best trial, the estimator's own parameters ``own`` winning a tie, and their score."""
    scores = [trial.value for trial in trials if own is not None and trial.params == own]
    best = max(trials, key=lambda trial: (trial.value, trial.params == own))
    return best, scores[0] if scores else None


def _stored_params(space, values):
    """Optuna's stored form of those ``values`` that lie inside the search space."""
    stored = {}
    for name, dim in space.items():
        if name not in values or values[name] not in dim:
            continue
        value = values[name]
        if isinstance(dim, Categorical) and not dim._storable:
            stored[f"{name}__index"] = dim.index(value)
        elif isinstance(dim, Categorical):
            stored[name] = value
        else:
            stored[name] = int(value) if isinstance(dim, Int) else float(value)
    return stored


def _is_classifier(estimator):
    return get_tags(estimator).estimator_type == "classifier"


def _jsonable(params):
    """Parameters as values Optuna's storage can keep (estimators become their repr)."""
    return {
        name: value if value is None or isinstance(value, (bool, int, float, str)) else repr(value)
        for name, value in params.items()
    }


def _cv_results(trials, n_splits):
    results = {
        "number": np.array([t.number for t in trials]),
        "params": [t.user_attrs["params"] for t in trials],
        "mean_test_score": np.array([t.value for t in trials]),
        "std_test_score": np.array([np.std(t.user_attrs["split_scores"]) for t in trials]),
        "mean_fit_time": np.array([np.mean(t.user_attrs["fit_times"]) for t in trials]),
    }
    for k in range(n_splits):
        results[f"split{k}_test_score"] = np.array(
            [t.user_attrs["split_scores"][k] for t in trials]
        )
    for name in sorted({n for t in trials for n in t.user_attrs["params"]}):
        results[f"param_{name}"] = np.array(
            [t.user_attrs["params"].get(name) for t in trials], dtype=object
        )
    return results
