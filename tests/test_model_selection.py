"""Tests of skpih.model_selection.LeaveTypesOut and the open-set scores."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sklearn.model_selection import GridSearchCV, check_cv, cross_val_score
from sklearn.pipeline import make_pipeline

from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.metrics import open_set_score, open_set_scorer
from skpih.model_selection import LeaveTypesOut
from skpih.preprocessing import QuaternionHemisphere

from _data import FAST, make_set  # tests/ is on sys.path

pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.CalibrationWarning")


# ------------------------------------------------------------ LeaveTypesOut
@settings(max_examples=60, deadline=None)
@given(counts=st.lists(st.integers(2, 9), min_size=2, max_size=7),
       data=st.data())
def test_splits_leave_whole_types_out_and_hold_out_the_rest(counts, data):
    n_types = data.draw(st.integers(1, len(counts) - 1))
    n_splits = data.draw(st.integers(1, 8))
    test_size = data.draw(st.one_of(st.floats(0.01, 0.99), st.integers(1, 10)))
    seed = data.draw(st.integers(0, 2**31 - 1))
    y = np.repeat([f"type-{i}" for i in range(len(counts))], counts)
    cv = LeaveTypesOut(n_types=n_types, n_splits=n_splits,
                       test_size=test_size, random_state=seed)
    splits = list(cv.split(np.zeros(len(y)), y))
    assert len(splits) == n_splits == cv.get_n_splits()
    for train, test in splits:
        assert np.array_equal(np.sort(np.r_[train, test]), np.arange(len(y)))
        assert np.all(np.diff(train) > 0) and np.all(np.diff(test) > 0)
        left_out = np.setdiff1d(y, y[train])
        assert left_out.size == n_types
        for label, n in zip(*np.unique(y, return_counts=True)):
            held = np.sum(y[test] == label)
            if label in left_out:
                assert held == n  # every correction of a left-out type
            else:
                k = test_size if isinstance(test_size, int) else round(test_size * n)
                assert held == min(max(k, 1), n - 1)


@pytest.mark.parametrize("n_types, n_classes", [(1, 4), (2, 4), (2, 5), (3, 7)])
def test_left_out_types_rotate_evenly(n_types, n_classes):
    y = np.repeat(np.arange(n_classes), 3)
    for seed in range(5):
        cv = LeaveTypesOut(n_types=n_types, n_splits=2 * n_classes,
                           random_state=seed)
        times = np.zeros(n_classes, int)
        for train, test in cv.split(y, y):
            left_out = np.setdiff1d(y, y[train])
            assert left_out.size == n_types  # never one type twice in a split
            times[left_out] += 1
        assert times.max() - times.min() <= 1, times
    # one type out, as many splits as types: each type exactly once
    cv = LeaveTypesOut(n_splits=n_classes, random_state=0)
    left = [np.setdiff1d(y, y[train])[0] for train, _ in cv.split(y, y)]
    assert sorted(left) == list(range(n_classes))


def test_integer_seed_repeats_the_splits_and_seeds_differ():
    y = np.repeat(["a", "b", "c", "d"], 6)
    a = [t.tolist() for _, t in LeaveTypesOut(random_state=1).split(y, y)]
    b = [t.tolist() for _, t in LeaveTypesOut(random_state=1).split(y, y)]
    c = [t.tolist() for _, t in LeaveTypesOut(random_state=2).split(y, y)]
    assert a == b and a != c
    rng = np.random.RandomState(0)  # a RandomState advances between calls
    cv = LeaveTypesOut(random_state=rng)
    assert [t.tolist() for _, t in cv.split(y, y)] != [
        t.tolist() for _, t in cv.split(y, y)]


@pytest.mark.parametrize("params, match", [
    ({"n_types": 0}, "n_types must be an int >= 1, got 0"),
    ({"n_types": 1.0}, "n_types must be an int >= 1, got 1.0"),
    ({"n_splits": 0}, "n_splits must be an int >= 1, got 0"),
    ({"n_splits": True}, "n_splits must be an int >= 1, got True"),
    ({"test_size": 0.0}, "test_size must be a float in \\(0, 1\\)"),
    ({"test_size": 1.0}, "test_size must be a float in \\(0, 1\\)"),
    ({"test_size": 0}, "test_size must be a float in \\(0, 1\\)"),
    ({"test_size": "0.3"}, "got '0.3'"),
    ({"test_size": np.nan}, "test_size must be a float"),
])
def test_bad_parameters_are_named(params, match):
    y = np.repeat(["a", "b", "c"], 3)
    with pytest.raises(ValueError, match=match):
        list(LeaveTypesOut(**params).split(y, y))


def test_data_that_cannot_be_split_are_refused():
    y = np.repeat(["a", "b", "c"], 3)
    with pytest.raises(ValueError, match="n_types=3 leaves no known type: y "
                                         "has 3 error type"):
        list(LeaveTypesOut(n_types=3).split(y, y))
    with pytest.raises(ValueError, match=r"\['d'\] has 1"):
        list(LeaveTypesOut().split(np.append(y, "d"), np.append(y, "d")))
    with pytest.raises(ValueError, match="different lengths: 8 trajectories, 9"):
        list(LeaveTypesOut().split(y[:-1], y))


def test_splitter_plugs_into_scikit_learn():
    cv = LeaveTypesOut(n_types=2, n_splits=3, random_state=0)
    assert check_cv(cv) is cv
    assert repr(cv) == ("LeaveTypesOut(n_splits=3, n_types=2, random_state=0, "
                        "test_size=0.3)")


# ------------------------------------------------------------ open_set_score
def test_open_set_score_closed_forms():
    y = ["a", "a", "b", "b", "c", "c"]  # "c" unseen
    known = ["a", "b"]
    def score(pred):
        return open_set_score(y, pred, known_labels=known, novelty_label="novel")
    assert score(["a", "a", "b", "b", "novel", "novel"]) == 1.0
    assert score(["novel"] * 6) == 0.5  # rejecting everything
    assert score(["a", "a", "b", "b", "a", "b"]) == 0.5  # rejecting nothing
    assert score(["a", "b", "b", "novel", "novel", "a"]) == pytest.approx(
        (2 / 4 + 1 / 2) / 2)
    # one group only: its accuracy
    assert open_set_score(["a", "b"], ["a", "novel"], known_labels=known,
                          novelty_label="novel") == 0.5
    assert open_set_score(["c"], ["novel"], known_labels=known,
                          novelty_label="novel") == 1.0
    # numeric labels with -1 for novel; labels are not cast
    assert open_set_score([0, 1, 7], [0, -1, -1], known_labels=[0, 1],
                          novelty_label=-1) == pytest.approx(0.75)


def test_open_set_score_refuses_bad_input():
    with pytest.raises(ValueError, match="different lengths: 2 and 1"):
        open_set_score(["a", "b"], ["a"], known_labels=["a"], novelty_label="n")
    with pytest.raises(ValueError, match="empty"):
        open_set_score([], [], known_labels=["a"], novelty_label="n")
    with pytest.raises(ValueError, match="novelty_label='a' is one of known"):
        open_set_score(["a"], ["a"], known_labels=["a"], novelty_label="a")


# ------------------------------------------------------------ open_set_scorer
@pytest.fixture(scope="module")
def open_set_data():
    X, y = make_set(["line", "arc", "lift", "dive"], 8, seed=3, pose=True)
    return X, y


def test_scorer_is_open_set_score_of_predict(open_set_data):
    X, y = open_set_data
    known = y != "dive"
    clf = RBFWeightClassifier(novelty_threshold="auto", novelty_alpha=0.2,
                              **FAST).fit([t for t, k in zip(X, known) if k],
                                          y[known])
    pred = clf.predict(X)
    expected = 0.5 * (np.mean(pred[known] == y[known])
                      + np.mean(pred[~known] == "novel"))
    assert open_set_scorer(clf, X, y) == pytest.approx(expected)
    pipe = make_pipeline(QuaternionHemisphere(), clf).fit(
        [t for t, k in zip(X, known) if k], y[known])
    assert open_set_scorer(pipe, X, y) == pytest.approx(
        open_set_scorer(pipe[-1], pipe[0].transform(X), y))
    with pytest.raises(ValueError, match="needs a classifier with novelty"):
        open_set_scorer(RBFWeightClassifier(**FAST).fit(X, y), X, y)


def test_grid_search_rewards_a_threshold_on_left_out_types(open_set_data):
    X, y = open_set_data
    cv = LeaveTypesOut(n_splits=4, random_state=0)
    grid = GridSearchCV(
        DBAPrototypeClassifier(novelty_threshold="auto", **FAST),
        {"novelty_threshold": [np.inf, "auto"]},
        cv=cv, scoring=open_set_scorer,
    ).fit(X, y)
    scores = dict(zip(map(str, grid.cv_results_["param_novelty_threshold"]),
                      grid.cv_results_["mean_test_score"]))
    # an infinite threshold flags nothing: half the score at most; the
    # conformal one flags the left-out types
    assert scores["inf"] <= 0.5
    assert scores["auto"] > 0.85
    assert grid.best_params_ == {"novelty_threshold": "auto"}
    manual = cross_val_score(DBAPrototypeClassifier(novelty_threshold="auto",
                                                    **FAST),
                             X, y, cv=cv, scoring=open_set_scorer)
    np.testing.assert_allclose(manual.mean(), scores["auto"])
