"""The k-nearest-neighbours classifier under DTW.

Exactness against tslearn's and aeon's 1-NN DTW on aeon's shipped UCR sets,
the neighbours and votes against a brute-force reference (tslearn's DTW),
novelty by the nearest training demonstration, early recognition against
the training demonstrations, partial_fit and scikit-learn's checks.
"""

import warnings

import numpy as np
import pytest
from aeon.classification.distance_based import (
    KNeighborsTimeSeriesClassifier as AeonKNN,
)
from aeon.datasets import load_classification
from sklearn.utils.estimator_checks import parametrize_with_checks

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # tslearn warns about a missing h5py
    from tslearn.metrics import cdist_dtw as tslearn_cdist_dtw
    from tslearn.metrics import dtw as tslearn_dtw
    from tslearn.neighbors import KNeighborsTimeSeriesClassifier as TslearnKNN

from skpih import DTWNeighborsClassifier
from skpih.datasets import from_aeon


def _ucr(name):
    X, y = load_classification(name, split="train")
    Xt, yt = load_classification(name, split="test")
    return X, np.asarray(y), Xt, np.asarray(yt)


@pytest.mark.parametrize("name", ["GunPoint", "ItalyPowerDemand", "ArrowHead"])
def test_one_neighbour_equals_tslearn_and_aeon(name):
    X, y, Xt, yt = _ucr(name)
    ours = DTWNeighborsClassifier(metric="dtw").fit(from_aeon(X), y).predict(
        from_aeon(Xt))
    theirs = TslearnKNN(n_neighbors=1, metric="dtw").fit(
        np.swapaxes(X, 1, 2), y).predict(np.swapaxes(Xt, 1, 2))
    aeon = AeonKNN(n_neighbors=1, distance="dtw").fit(X, y).predict(Xt)
    assert np.array_equal(ours, theirs)
    assert np.array_equal(ours, aeon)


def _walks(seed=0, n=24, length=30):
    rng = np.random.default_rng(seed)
    X = [np.cumsum(rng.normal(size=(length + i % 5, 2)), axis=0)
         + 2.0 * (i % 3) for i in range(n)]
    return X, np.array(["a", "b", "c"])[np.arange(n) % 3]


def _reference(X_train, X_query):
    """tslearn's DTW of every query and demonstration."""
    return np.array([[tslearn_dtw(q, x) for x in X_train] for q in X_query])


@pytest.mark.parametrize("k", [1, 3, 5])
def test_kneighbors_are_the_nearest_by_tslearns_dtw(k):
    X, y = _walks()
    queries, _ = _walks(seed=1, n=6)
    clf = DTWNeighborsClassifier(metric="dtw", n_neighbors=k).fit(X, y)
    distances, indices = clf.kneighbors(queries)
    reference = _reference(X, queries)
    expected = np.argsort(reference, axis=1, kind="stable")[:, :k]
    np.testing.assert_array_equal(indices, expected)
    np.testing.assert_allclose(
        distances, np.take_along_axis(reference, expected, axis=1),
        rtol=1e-12)


def test_kneighbors_of_the_training_set_leave_each_out():
    X, y = _walks()
    clf = DTWNeighborsClassifier(metric="dtw", n_neighbors=2).fit(X, y)
    distances, indices = clf.kneighbors()
    reference = tslearn_cdist_dtw(
        np.array([np.pad(x, ((0, 34 - len(x)), (0, 0)),
                         constant_values=np.nan) for x in X]))
    np.fill_diagonal(reference, np.inf)
    expected = np.argsort(reference, axis=1, kind="stable")[:, :2]
    np.testing.assert_array_equal(indices, expected)
    assert not np.any(indices == np.arange(len(X))[:, None])


@pytest.mark.parametrize("weights", ["uniform", "distance"])
def test_votes_follow_the_neighbours(weights):
    X, y = _walks()
    queries, _ = _walks(seed=2, n=9)
    clf = DTWNeighborsClassifier(metric="dtw", n_neighbors=5,
                                 weights=weights).fit(X, y)
    reference = _reference(X, queries)
    nearest = np.argsort(reference, axis=1, kind="stable")[:, :5]
    expected = np.zeros((len(queries), 3))
    for i, row in enumerate(nearest):
        for j in row:
            expected[i, "abc".index(y[j])] += (
                1.0 if weights == "uniform" else 1.0 / reference[i, j])
    expected /= expected.sum(axis=1, keepdims=True)
    np.testing.assert_allclose(clf.predict_proba(queries), expected,
                               rtol=1e-9)
    assert np.array_equal(clf.predict(queries),
                          clf.classes_[np.argmax(expected, axis=1)])


def test_a_demonstration_at_distance_zero_decides_a_distance_vote():
    X, y = _walks()
    clf = DTWNeighborsClassifier(metric="dtw", n_neighbors=5,
                                 weights="distance").fit(X, y)
    assert np.array_equal(clf.predict(X), y)
    proba = clf.predict_proba(X)
    assert np.all(proba.max(axis=1) == 1.0)


def test_too_many_neighbours_are_refused():
    X, y = _walks(n=6)
    clf = DTWNeighborsClassifier().fit(X, y)
    with pytest.raises(ValueError, match="n_neighbors <= n_samples_fit"):
        clf.kneighbors(X[:1], n_neighbors=7)
    with pytest.raises(ValueError, match="n_neighbors <= n_samples_fit"):
        clf.kneighbors(n_neighbors=6)


def test_novelty_score_is_the_distance_to_the_nearest_demonstration():
    X, y = _walks()
    queries, _ = _walks(seed=3, n=6)
    clf = DTWNeighborsClassifier(metric="dtw",
                                 novelty_threshold="auto").fit(X, y)
    reference = _reference(X, queries)
    nearest = np.argmin(reference, axis=1)
    scales = clf.novelty_scales_[np.searchsorted(clf.classes_, y[nearest])]
    np.testing.assert_allclose(-clf.score_samples(queries),
                               reference.min(axis=1) / scales, rtol=1e-9)


def test_calibration_is_each_demonstrations_nearest_other_over_its_scale():
    X, y = _walks()
    clf = DTWNeighborsClassifier(metric="dtw",
                                 novelty_threshold="auto").fit(X, y)
    reference = _reference(X, X)
    np.fill_diagonal(reference, np.inf)
    raw, nearest = reference.min(axis=1), np.argmin(reference, axis=1)
    expected = []
    for i in range(len(X)):
        own = np.flatnonzero(y == y[i])
        against = np.flatnonzero(y == y[nearest[i]])
        scale = np.median(raw[against[against != i]])
        expected.append(raw[i] / scale)
    np.testing.assert_allclose(clf.calibration_scores_, np.sort(expected),
                               rtol=1e-9)
    assert own.size  # every class holds demonstrations


def test_a_float_threshold_is_strict():
    X, y = _walks()
    clf = DTWNeighborsClassifier(metric="dtw").fit(X, y)
    query = [X[0] + 0.5]
    distance = clf.kneighbors(query, n_neighbors=1)[0][0, 0]
    at = clf.set_params(novelty_threshold=distance).fit(X, y)
    assert at.predict(query)[0] != "novel"  # equal: not novel
    below = clf.set_params(novelty_threshold=distance * (1 - 1e-6)).fit(X, y)
    assert below.predict(query)[0] == "novel"


def test_a_held_out_class_is_novel_and_known_queries_are_not():
    X, y = _walks(n=36)
    known = y != "c"
    clf = DTWNeighborsClassifier(metric="dtw", novelty_threshold="auto",
                                 novelty_alpha=0.1).fit(
        [x for x, k in zip(X, known) if k], y[known])
    novel = [x + 30.0 for x, k in zip(X, known) if not k]
    assert np.all(clf.predict(novel) == "novel")
    assert np.all(clf.novelty_pvalues(novel) <= 0.1)


# ten demonstrations at first: novelty_alpha=0.05 is out of reach
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_partial_fit_equals_fit_on_all_data():
    X, y = _walks()
    queries, _ = _walks(seed=4, n=6)
    whole = DTWNeighborsClassifier(metric="dtw", n_neighbors=3,
                                   novelty_threshold="auto").fit(X, y)
    parts = DTWNeighborsClassifier(metric="dtw", n_neighbors=3,
                                   novelty_threshold="auto")
    parts.partial_fit(X[:10], y[:10]).partial_fit(X[10:], y[10:])
    np.testing.assert_array_equal(parts.kneighbors(queries)[1],
                                  whole.kneighbors(queries)[1])
    np.testing.assert_array_equal(parts.calibration_scores_,
                                  whole.calibration_scores_)
    np.testing.assert_array_equal(parts.predict(queries),
                                  whole.predict(queries))


def test_prefix_scores_are_open_end_distances_to_the_demonstrations():
    X, y = _walks()
    clf = DTWNeighborsClassifier(metric="dtw").fit(X, y)
    prefixes = [x[:12] for x in X[:6]]
    reference = np.array([[min(tslearn_dtw(p, x[:j]) for j in
                               range(1, len(x) + 1)) for x in X]
                          for p in prefixes])
    expected = np.column_stack([-reference[:, y == c].min(axis=1)
                                for c in "abc"])
    np.testing.assert_allclose(clf.decision_function_prefix(prefixes),
                               expected, rtol=1e-9)
    assert np.array_equal(clf.predict_prefix(prefixes),
                          clf.classes_[np.argmax(expected, axis=1)])


@parametrize_with_checks([DTWNeighborsClassifier(),
                          DTWNeighborsClassifier(n_neighbors=3,
                                                 weights="distance"),
                          DTWNeighborsClassifier(n_kernels=8, n_waypoints=20,
                                                 metric="dtw")])
# scikit-learn's check of a NaN target casts it to an integer first
@pytest.mark.filterwarnings(
    "ignore:invalid value encountered in cast:RuntimeWarning")
def test_scikit_learn_checks(estimator, check):
    check(estimator)
