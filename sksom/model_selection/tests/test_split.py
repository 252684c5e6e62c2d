import numpy as np
import pytest
from sklearn.model_selection import GridSearchCV, cross_val_score, cross_validate
from sklearn.neighbors import KNeighborsClassifier

from sksom.model_selection import CrossSubjectSplit, ThesisSplit


@pytest.fixture
def table():
    """A labelled table: 3 classes of unequal size, 6 subjects."""
    rng = np.random.default_rng(0)
    y = np.repeat([0, 1, 2], [30, 17, 9])
    X = rng.normal(size=(len(y), 4)) + y[:, None]
    subject = rng.permutation(np.arange(len(y)) % 6 + 1)
    return X, y, subject


def _assert_partition(train, test, n_samples):
    assert not np.intersect1d(train, test).size
    np.testing.assert_array_equal(np.sort(np.concatenate([train, test])), np.arange(n_samples))


def test_cross_subject_never_mixes_subjects(table):
    X, y, subject = table
    splits = list(CrossSubjectSplit().split(X, y, groups=subject))

    assert len(splits) == CrossSubjectSplit().get_n_splits() == 1
    train, test = splits[0]
    _assert_partition(train, test, len(y))
    assert set(subject[train]) == {1, 3, 5}
    assert set(subject[test]) == {2, 4, 6}


def test_cross_subject_with_named_groups_and_sequences():
    sequences = [np.zeros((n, 20, 3)) for n in (3, 5, 2, 4)]
    groups = np.array(["ann", "bob", "ann", "cid"])
    cv = CrossSubjectSplit(train_subjects=["bob", "cid"])

    [(train, test)] = cv.split(sequences, groups=groups)

    assert train.tolist() == [1, 3] and test.tolist() == [0, 2]


def test_cross_subject_needs_groups(table):
    X, y, _ = table
    with pytest.raises(ValueError, match="pass groups="):
        list(CrossSubjectSplit().split(X, y))


@pytest.mark.parametrize("train_subjects, side", [((7, 8), "training"), (range(1, 7), "test")])
def test_cross_subject_empty_side_is_an_error(table, train_subjects, side):
    X, y, subject = table
    with pytest.raises(ValueError, match=f"the {side} set is empty"):
        list(CrossSubjectSplit(train_subjects=train_subjects).split(X, y, groups=subject))


def _expected_test_counts(y, test_size):
    counts = np.bincount(y)
    return np.clip(np.floor(test_size * counts + 0.5), 1, counts - 1).astype(int)


@pytest.mark.parametrize("test_size", [0.25, 0.1, 0.5, 0.9])
def test_thesis_split_holds_out_the_same_share_of_every_class(table, test_size):
    X, y, _ = table
    cv = ThesisSplit(n_splits=4, test_size=test_size, random_state=0)
    splits = list(cv.split(X, y))

    assert len(splits) == cv.get_n_splits() == 4
    for train, test in splits:
        _assert_partition(train, test, len(y))
        np.testing.assert_array_equal(np.bincount(y[test]), _expected_test_counts(y, test_size))


def test_thesis_split_quarter_of_each_class():
    y = np.repeat(["wave", "kick", "clap"], [8, 12, 2])
    [(train, test)] = ThesisSplit(n_splits=1, random_state=3).split(y, y)

    counts = dict(zip(*np.unique(y[test], return_counts=True)))
    assert counts == {"wave": 2, "kick": 3, "clap": 1}


def test_thesis_split_is_deterministic_by_random_state_and_varies_across_splits(table):
    X, y, _ = table

    def test_sets(random_state):
        cv = ThesisSplit(n_splits=3, random_state=random_state)
        return [test.tolist() for _, test in cv.split(X, y)]

    first = test_sets(7)
    assert first == test_sets(7)
    assert first != test_sets(8)
    assert len({tuple(t) for t in first}) == 3


def test_thesis_split_needs_labels_and_two_samples_per_class(table):
    X, y, _ = table
    with pytest.raises(ValueError, match="pass the labels y"):
        list(ThesisSplit().split(X))
    with pytest.raises(ValueError, match="class 5 has 1"):
        list(ThesisSplit().split(X[:31], np.r_[y[:30], 5]))


@pytest.mark.parametrize(
    "params", [{"n_splits": 0}, {"test_size": 0.0}, {"test_size": 1.0}, {"random_state": "x"}]
)
def test_thesis_split_rejects_invalid_parameters(table, params):
    X, y, _ = table
    with pytest.raises(ValueError, match=next(iter(params))):
        list(ThesisSplit(**params).split(X, y))


@pytest.mark.parametrize("cv", [CrossSubjectSplit(), ThesisSplit(n_splits=3, random_state=0)])
def test_splitters_work_in_cross_val_score_and_cross_validate(table, cv):
    X, y, subject = table
    estimator = KNeighborsClassifier(n_neighbors=3)

    scores = cross_val_score(estimator, X, y, groups=subject, cv=cv)
    parallel = cross_validate(estimator, X, y, groups=subject, cv=cv, n_jobs=2)

    assert len(scores) == cv.get_n_splits()
    np.testing.assert_allclose(parallel["test_score"], scores)


@pytest.mark.parametrize("cv", [CrossSubjectSplit(), ThesisSplit(n_splits=2, random_state=0)])
def test_splitters_work_in_grid_search(table, cv):
    X, y, subject = table
    search = GridSearchCV(KNeighborsClassifier(), {"n_neighbors": [1, 5]}, cv=cv)

    search.fit(X, y, groups=subject)

    assert search.n_splits_ == cv.get_n_splits()
    assert search.best_params_["n_neighbors"] in (1, 5)


def test_cross_subject_requests_groups_under_metadata_routing(table):
    import sklearn

    X, y, subject = table
    with sklearn.config_context(enable_metadata_routing=True):
        scores = cross_val_score(
            KNeighborsClassifier(), X, y, cv=CrossSubjectSplit(), params={"groups": subject}
        )
    assert scores.shape == (1,)
