import re
import subprocess
import sys
import textwrap

import numpy as np
import optuna
import pytest
from sklearn.base import BaseEstimator, ClassifierMixin, clone
from sklearn.model_selection import GridSearchCV, GroupKFold, RandomizedSearchCV
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from sksom.datasets import make_skeleton_actions
from sksom.features import TemporalResampler
from sksom.model_selection import (
    Categorical,
    CrossSubjectSplit,
    Float,
    Int,
    OptunaSearchCV,
    search_space,
    to_param_distributions,
    to_param_grid,
)


class QualityProbe(ClassifierMixin, BaseEstimator):
    """Scores exactly its ``quality``, and 0 if a test subject was seen in training.

    The subject id is the first feature, so the probe can tell whether the
    splitting kept subjects apart.
    """

    def __init__(self, quality=0.5):
        self.quality = quality

    def fit(self, X, y):
        self.train_subjects_ = set(np.asarray(X)[:, 0].tolist())
        self.classes_ = np.unique(y)
        return self

    def predict(self, X):
        return np.full(len(X), self.classes_[0])

    def score(self, X, y):
        mixed = self.train_subjects_ & set(np.asarray(X)[:, 0].tolist())
        return 0.0 if mixed else float(self.quality)


def _probe_data(n=60):
    rng = np.random.default_rng(0)
    subjects = np.repeat(np.arange(1, 11), n // 10)
    X = np.column_stack([subjects, rng.normal(size=(n, 2))])
    return X, rng.integers(0, 2, n), subjects


def _pipeline():
    return make_pipeline(TemporalResampler(), StandardScaler(), KNeighborsClassifier())


@pytest.fixture(scope="module")
def generated():
    data = make_skeleton_actions(n_subjects=4, n_repetitions=2, random_state=0)
    sequences = [s - s[:, [6]] for s in data.sequences]  # hip-centred
    return sequences, data.target, data.subject


def test_search_space_is_collected_from_the_pipeline_steps():
    space = search_space(_pipeline())
    assert set(space) == {"temporalresampler__n_frames", "kneighborsclassifier__n_neighbors"}
    with pytest.raises(ValueError, match="does not have: \\['svc__C'\\]"):
        search_space(_pipeline(), {"svc__C": Float(1, 2)})
    with pytest.raises(TypeError, match="must be Int, Float, Categorical"):
        search_space(_pipeline(), {"kneighborsclassifier__n_neighbors": 3})


def test_tuning_runs_on_generated_sequences_and_continues_a_named_study(tmp_path, generated):
    X, y, subjects = generated
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    search = OptunaSearchCV(
        _pipeline(), {"temporalresampler__n_frames": Int(5, 15)}, n_trials=3,
        cv=GroupKFold(2), storage=storage, random_state=0,
    )  # fmt: skip
    search.fit(X, y, groups=subjects)
    assert search.n_trials_ == 3
    assert search.best_score_ > 1.5 / len(np.unique(y))  # well above chance
    assert search.predict(X[:4]).shape == (4,)
    assert set(search.best_params_) == set(search.search_space_)
    assert len(search.cv_results_["mean_test_score"]) == 3
    # The same search again is a new study in the storage, not a continuation of the first.
    again = clone(search).fit(X, y, groups=subjects)
    assert again.study_.study_name != search.study_.study_name and again.n_trials_ == 3
    # Continuing is asked for by naming the study.
    continued = (
        clone(search)
        .set_params(n_trials=2, study_name=search.study_.study_name, random_state=1)
        .fit(X, y, groups=subjects)
    )
    assert continued.study_.study_name == search.study_.study_name
    assert continued.n_trials_ == 5
    assert len(optuna.get_all_study_names(storage)) == 2


def test_the_study_stays_in_memory_and_fit_writes_no_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    X, y, subjects = _probe_data()
    search = OptunaSearchCV(
        QualityProbe(), {"quality": Float(0.0, 1.0)}, n_trials=2, cv=GroupKFold(2)
    )
    first = clone(search).fit(X, y, groups=subjects)
    second = clone(search).fit(X, y, groups=subjects)
    assert first.study_ is not second.study_
    assert len(first.study_.trials) == len(second.study_.trials) == 2  # two searches
    assert list(tmp_path.iterdir()) == []


def test_the_estimators_own_parameters_are_the_first_trial_and_kept_unless_beaten():
    X, y, subjects = _probe_data()
    # Every other quality scores less than the estimator's own 0.9.
    search = OptunaSearchCV(
        QualityProbe(quality=0.9), {"quality": Float(0.0, 0.9)}, n_trials=4, cv=GroupKFold(2),
        pruner="none", random_state=0,
    ).fit(X, y, groups=subjects)  # fmt: skip
    assert search.study_.trials[0].params == {"quality": 0.9}
    assert search.default_score_ == search.best_score_ == 0.9
    assert search.best_params_ == {"quality": 0.9}
    # A score equal to theirs does not replace them.
    tie = OptunaSearchCV(
        _ProbeWithKind(quality=0.5, kind="c"), {"kind": Categorical(("a", "b", "c"))},
        n_trials=6, cv=GroupKFold(2), pruner="none", random_state=0,
    ).fit(X, y, groups=subjects)  # fmt: skip
    assert tie.best_params_ == {"kind": "c"} and tie.default_score_ == 0.5
    # Own parameters outside the space given: no score of theirs.
    outside = OptunaSearchCV(
        QualityProbe(quality=0.95), {"quality": Float(0.0, 0.9)}, n_trials=2, cv=GroupKFold(2),
        random_state=0,
    ).fit(X, y, groups=subjects)  # fmt: skip
    assert outside.default_score_ is None


def test_group_aware_cross_validation_never_mixes_subjects():
    X, y, subjects = _probe_data()
    space = {"quality": Float(0.5, 1.0)}
    for cv in (CrossSubjectSplit(), GroupKFold(5)):
        search = OptunaSearchCV(
            QualityProbe(), space, n_trials=4, cv=cv, storage=None, random_state=0
        ).fit(X, y, groups=subjects)
        assert np.all(search.cv_results_["mean_test_score"] >= 0.5)


def test_poor_trials_are_pruned_fold_by_fold():
    X, y, subjects = _probe_data()
    search = OptunaSearchCV(
        QualityProbe(), {"quality": Categorical((0.1, 0.9))}, n_trials=20, cv=GroupKFold(5),
        storage=None, pruner=optuna.pruners.MedianPruner(n_startup_trials=2), random_state=0,
    ).fit(X, y, groups=subjects)  # fmt: skip
    states = [t.state for t in search.study_.trials]
    assert optuna.trial.TrialState.PRUNED in states
    assert search.best_params_ == {"quality": 0.9}
    no_pruning = OptunaSearchCV(
        QualityProbe(), {"quality": Categorical((0.1, 0.9))}, n_trials=8, cv=GroupKFold(5),
        storage=None, pruner="none", random_state=0,
    ).fit(X, y, groups=subjects)  # fmt: skip
    assert no_pruning.n_trials_ == 8


def test_parallel_trials_and_parallel_folds(generated):
    X, y, subjects = generated
    for n_jobs, cv_n_jobs in ((2, 1), (1, 2)):
        search = OptunaSearchCV(
            _pipeline(), n_trials=2, cv=GroupKFold(2), storage=None, n_jobs=n_jobs,
            cv_n_jobs=cv_n_jobs, random_state=0,
        ).fit(X, y, groups=subjects)  # fmt: skip
        assert search.n_trials_ == 2


def test_estimator_valued_choices_are_refitted_as_estimators():
    X, y, subjects = _probe_data()
    choices = (QualityProbe(0.2), QualityProbe(0.8))
    pipe = make_pipeline(StandardScaler(), QualityProbe())
    search = OptunaSearchCV(
        pipe, {"qualityprobe": Categorical(choices)}, n_trials=6, cv=GroupKFold(3),
        storage=None, pruner="none", random_state=0,
    ).fit(X, y, groups=subjects)  # fmt: skip
    assert search.best_params_["qualityprobe"].quality == 0.8


def test_two_processes_share_one_sqlite_study(tmp_path):
    storage = f"sqlite:///{tmp_path / 'shared.db'}"
    script = textwrap.dedent(
        f"""
        import numpy as np
        from sklearn.datasets import load_iris
        from sklearn.svm import SVC
        from sksom.model_selection import OptunaSearchCV
        X, y = load_iris(return_X_y=True)
        OptunaSearchCV(SVC(), n_trials=4, cv=3, storage={storage!r}, study_name="shared",
                       random_state=int(__import__("sys").argv[1])).fit(X, y)
        """
    )
    # Create the study (and the database schema) once, then start the workers on it.
    optuna.create_study(study_name="shared", storage=storage, direction="maximize")
    workers = [subprocess.Popen([sys.executable, "-c", script, str(seed)]) for seed in (0, 1)]
    assert [w.wait(timeout=300) for w in workers] == [0, 0]
    study = optuna.load_study(study_name="shared", storage=storage)
    finished = (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.PRUNED)
    assert len(study.trials) == 8 and all(t.state in finished for t in study.trials)
    assert {t.number for t in study.trials} == set(range(8))


def test_spaces_convert_for_sklearn_grid_and_randomized_search(generated):
    X, y, subjects = generated
    space = search_space(_pipeline())
    grid = GridSearchCV(_pipeline(), to_param_grid(space, n_values=2), cv=GroupKFold(2))
    grid.fit(X, y, groups=subjects)
    assert len(grid.cv_results_["params"]) == 4
    randomized = RandomizedSearchCV(
        _pipeline(), to_param_distributions(space), n_iter=3, cv=GroupKFold(2), random_state=0
    ).fit(X, y, groups=subjects)
    n_frames = randomized.cv_results_["param_temporalresampler__n_frames"]
    assert all(5 <= int(v) <= 40 for v in n_frames)


def test_nothing_to_tune_is_a_clear_error():
    with pytest.raises(ValueError, match="Nothing to tune"):
        OptunaSearchCV(StandardScaler(), storage=None).fit(np.ones((10, 2)))


def _probe_search(storage, n_trials, **params):
    space = {"quality": Float(0.0, 1.0), "kind": Categorical(("a", "b", "c"))}
    return OptunaSearchCV(
        _ProbeWithKind(quality=0.25, kind="b"), space, n_trials=n_trials, cv=GroupKFold(2),
        storage=storage, study_name="resume", random_state=0, pruner="none", **params,
    )  # fmt: skip


class _ProbeWithKind(QualityProbe):
    def __init__(self, quality=0.5, kind="a"):
        super().__init__(quality)
        self.kind = kind


def test_resumed_study_draws_new_trials_and_the_defaults_come_first(tmp_path):
    X, y, subjects = _probe_data()
    storage = f"sqlite:///{tmp_path / 'resume.db'}"
    first = _probe_search(storage, 3).fit(X, y, groups=subjects)
    assert first.study_.trials[0].params == {"quality": 0.25, "kind": "b"}
    resumed = _probe_search(storage, 3).fit(X, y, groups=subjects)
    params = [tuple(sorted(t.params.items())) for t in resumed.study_.trials]
    assert len(params) == 6 and len(set(params)) == 6  # nothing repeated after resuming
    assert resumed.study_.trials[3].params != first.study_.trials[1].params


def test_verbose_search_shows_trial_n_of_n_and_the_best_so_far(capsys):
    X, y, subjects = _probe_data()
    _probe_search(None, 2, verbose=1).fit(X, y, groups=subjects)
    out = capsys.readouterr().out
    assert "trial 1 of 2" in out and "trial 2 of 2" in out and "best so far" in out
    assert "fold 2 of 2 done" in out and "score " in out and "over 2 folds" in out
    # The parameters rounded to what matters: 4 significant digits.
    qualities = re.findall(r"quality=([0-9.e+-]+)", out)
    digits = [q.split("e")[0].replace(".", "").lstrip("0") for q in qualities]
    assert qualities and all(len(d) <= 4 for d in digits), out


def test_verbose_search_says_after_how_many_folds_a_trial_was_pruned(capsys):
    X, y, subjects = _probe_data()
    OptunaSearchCV(
        QualityProbe(), {"quality": Categorical((0.1, 0.9))}, n_trials=12, cv=GroupKFold(5),
        storage=None, pruner=optuna.pruners.MedianPruner(n_startup_trials=2), random_state=0,
        verbose=1,
    ).fit(X, y, groups=subjects)  # fmt: skip
    out = capsys.readouterr().out
    pruned = [int(n) for n in re.findall(r"pruned after (\d) of 5 folds", out)]
    assert pruned and all(1 <= n < 5 for n in pruned)
    assert "pruned" not in out.replace("pruned after", "")  # every pruned trial says when


def test_parameters_are_printed_rounded():
    from sksom.model_selection import format_params

    text = format_params({"C": 12.345678901, "gamma": 0.000123456789, "kind": "rbf", "n": 40})
    assert text == "C=12.35, gamma=0.0001235, kind='rbf', n=40"
