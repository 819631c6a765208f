"""``temperature="auto"``: temperature scaling by the log-likelihood of the
training labels.

The rule: each training demonstration's distance to every class's nearest
prototype, in sample, its own class's taken ``m / (m - 1)`` times farther
for a prototype averaged from ``m`` demonstrations (``inf`` for one, which
then says nothing); ``T`` maximises the mean log-likelihood of the labels
under ``softmax(-d / T)``. The references are computed here: the
distances from numpy means and a plain DTW (``_oracles``) or from the
public distances of :mod:`skpih.metrics`, the log-likelihood with
``scipy.special.log_softmax`` and its maximum by
``scipy.optimize.minimize_scalar`` over ``log T``.
"""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.optimize import minimize_scalar
from scipy.special import log_softmax, softmax

from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.classification import _temperature
from skpih.classification._temperature import TEMPERATURE_RANGE, sample_indices
from skpih.metrics import cdist_dtw, cdist_rbf_weight
from skpih.rbf import rbf_encode

import _oracles as oracle  # tests/ is on sys.path
from _data import CLASSIFIERS, FAST, make_set, resampled

MEAN = dict(FAST, averaging="mean", metric="dtw")
#: Noise of the demonstrations that overlaps the classes enough for the
#: likelihood to have an inner optimum (DTW aligns away more of it).
NOISE = {DBAPrototypeClassifier: 0.8, RBFWeightClassifier: 0.3}
#: The bracket of the reference search of ``log T``: far wider than the
#: distances of the data below.
BOUNDS = (np.log(1e-4), np.log(1e3))


def _nll(temperature, distances, labels):
    """Mean negative log-likelihood of softmax(-d / T), by log_softmax."""
    log_p = log_softmax(-distances / temperature, axis=1)
    return -np.mean(log_p[np.arange(len(labels)), labels])


def _reference_temperature(distances, labels):
    """The maximum-likelihood T of the rows with a finite own-class
    distance (an inner optimum of the bracket)."""
    keep = np.isfinite(distances[np.arange(labels.size), labels])
    distances, labels = distances[keep], labels[keep]
    result = minimize_scalar(lambda t: _nll(np.exp(t), distances, labels),
                             bounds=BOUNDS, method="bounded",
                             options={"xatol": 1e-10})
    # an inner optimum: clearly better than both ends of the bracket
    ends = [_nll(np.exp(t), distances, labels) for t in BOUNDS]
    assert result.fun < min(ends) - 1e-3, (result.x, result.fun, ends)
    return float(np.exp(result.x)), distances, labels


def _assert_fitted_optimum(clf, distances, labels):
    best, distances, labels = _reference_temperature(distances, labels)
    assert clf.temperature_ == pytest.approx(best, rel=1e-4)
    assert (_nll(clf.temperature_, distances, labels)
            <= _nll(best, distances, labels) + 1e-9)


def _scaled_own(per_class, labels, members):
    """``per_class`` with each row's own-class distance scaled by
    ``m / (m - 1)``, ``members`` the ``m`` of each row (``inf`` for 1)."""
    rows = per_class.copy()
    own = rows[np.arange(labels.size), labels]
    with np.errstate(divide="ignore", invalid="ignore"):
        rows[np.arange(labels.size), labels] = np.where(
            members > 1, own * members / (members - 1.0), np.inf)
    return rows


def _mean_distances(X, y):
    """Each demonstration's DTW distance to every class's mean of resampled
    paths (numpy means, a plain DTW), the class means, the class indices."""
    classes = np.unique(y)
    paths = [resampled(x, 8, 30) for x in X]
    means = [np.mean([p for p, label in zip(paths, y) if label == c], axis=0)
             for c in classes]
    distances = np.array([[oracle.dtw(p, m) for m in means] for p in paths])
    return distances, np.stack(means), np.searchsorted(classes, y)


def _prototype_distances(clf, X):
    """Distances of the training demonstrations, as the classifier compares
    them, to each of its prototypes, by the public distances."""
    if isinstance(clf, RBFWeightClassifier):
        return cdist_rbf_weight([rbf_encode(x, 8) for x in X],
                                [rbf_encode(p, 8) for p in clf.prototypes_])
    return cdist_dtw([resampled(x, 8, 30) for x in X], clf.prototypes_,
                     metric=clf.metric)


def _per_class(D, clf):
    """The distance to each class's nearest prototype."""
    return np.column_stack([D[:, clf.prototype_labels_ == c].min(axis=1)
                            for c in clf.classes_])


def test_auto_temperature_of_the_mean_maximises_the_likelihood():
    X, y = make_set(["line", "arc", "lift"], 4, seed=21, noise=1.2)
    clf = DBAPrototypeClassifier(**MEAN).fit(X, y)
    distances, means, labels = _mean_distances(X, y)
    assert_allclose(clf.prototypes_, means, atol=1e-12)
    members = np.bincount(labels)[labels]  # 4 each
    _assert_fitted_optimum(clf, _scaled_own(distances, labels, members),
                           labels)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_temperature_of_dba_prototypes_maximises_the_likelihood(
        Classifier):
    X, y = make_set(["line", "arc", "lift"], 5, seed=27,
                    noise=NOISE[Classifier])
    X, y = X[:-2], y[:-2]  # classes of 5, 5 and 3
    clf = Classifier(**FAST).fit(X, y)
    labels = np.searchsorted(clf.classes_, y)
    members = np.bincount(labels)[labels]
    per_class = _per_class(_prototype_distances(clf, X), clf)
    _assert_fitted_optimum(clf, _scaled_own(per_class, labels, members),
                           labels)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_temperature_with_several_prototypes_per_class(Classifier):
    # class "a" holds two motions of 4 and 3 demonstrations, one prototype
    # each; class "c" one demonstration, whose own distance says nothing
    noise = NOISE[Classifier]
    line, _ = make_set(["line"], 4, seed=30, noise=noise)
    dive, _ = make_set(["dive"], 3, seed=31, noise=noise)
    arc, _ = make_set(["arc"], 4, seed=32, noise=noise)
    lift, _ = make_set(["lift"], 1, seed=33, noise=noise)
    X = line + dive + arc + lift
    y = np.array(["a"] * 7 + ["b"] * 4 + ["c"])
    clf = Classifier(n_prototypes_per_class=2, random_state=0, **FAST).fit(X, y)
    D = _prototype_distances(clf, X)
    # the prototype of each demonstration: its nearest of its class's
    own = np.array([np.flatnonzero(clf.prototype_labels_ == label)[
        np.argmin(D[i, clf.prototype_labels_ == label])]
        for i, label in enumerate(y)])
    assert sorted(np.bincount(own[:7]).tolist())[-2:] == [3, 4]  # the motions
    members = np.bincount(own)[own]
    labels = np.searchsorted(clf.classes_, y)
    _assert_fitted_optimum(clf, _scaled_own(_per_class(D, clf), labels,
                                            members), labels)


def test_auto_temperature_on_large_sets_uses_evenly_spread_demonstrations(
        monkeypatch):
    X, y = make_set(["line", "arc", "lift"], 6, seed=22, noise=1.5)
    distances, _, labels = _mean_distances(X, y)
    distances = _scaled_own(distances, labels, np.full(labels.size, 6))
    monkeypatch.setattr(_temperature, "MAX_SAMPLES", 9)
    clf = DBAPrototypeClassifier(**MEAN).fit(X, y)
    keep = np.concatenate([np.flatnonzero(labels == k)[i] for k, i in
                           enumerate(sample_indices([6, 6, 6], 9))])
    assert keep.size == 9  # 3 of each class
    _assert_fitted_optimum(clf, distances[keep], labels[keep])
    # all 18 give another optimum
    best_of_all, _, _ = _reference_temperature(distances, labels)
    assert abs(np.log(best_of_all / clf.temperature_)) > 0.05


@pytest.mark.parametrize("sizes, max_samples", [
    ([3, 2], 10), ([10, 4], 7), ([1, 50, 7], 9), ([1000, 1000], 1000),
    ([5] * 300, 1000)])
def test_sample_indices_spread_over_every_class(sizes, max_samples):
    chosen = sample_indices(sizes, max_samples)
    total = sum(sizes)
    for n, indices in zip(sizes, chosen):
        assert indices.dtype.kind == "i"
        assert np.all(np.diff(indices) > 0)
        assert indices[0] == 0 and indices[-1] <= n - 1
        if total <= max_samples:
            assert indices.tolist() == list(range(n))
        else:
            assert 1 <= indices.size <= n
            assert indices.size == min(n, max(1, -(-n * max_samples // total)))
            if indices.size > 1:
                assert indices[-1] == n - 1


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_novelty_detection_does_not_change_the_temperature(Classifier):
    X, y = make_set(["line", "arc", "lift"], 4, seed=28, noise=0.8)
    plain = Classifier(**FAST).fit(X, y)
    for score in ("neighbors", "prototype"):
        novel = Classifier(novelty_threshold="auto", novelty_score=score,
                           **FAST).fit(X, y)
        assert novel.temperature_ == plain.temperature_


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_the_temperature_follows_the_rule_of_fit(Classifier):
    X, y = make_set(["line", "arc", "lift"], 4, seed=29, noise=0.8)
    assert not hasattr(Classifier(**FAST), "temperature_")
    clf = Classifier(**FAST).fit(X, y)
    # asked for after a change of the parameter: the rule in force at fit
    clf.set_params(temperature=0.5)
    assert clf.temperature_ == Classifier(**FAST).fit(X, y).temperature_
    assert clf.fit(X, y).temperature_ == 0.5


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_probabilities_use_the_fitted_temperature(Classifier):
    X, y = make_set(["line", "arc", "lift"], 4, seed=23, noise=0.1)
    clf = Classifier(**FAST).fit(X, y)
    fixed = Classifier(temperature=clf.temperature_, **FAST).fit(X, y)
    assert_allclose(clf.predict_proba(X), fixed.predict_proba(X), rtol=1e-12)
    assert_allclose(clf.predict_proba(X),
                    softmax(clf.decision_function(X) / clf.temperature_,
                            axis=1), rtol=1e-12)


@settings(max_examples=8, deadline=None)
@given(scale=st.floats(1e-3, 1e3))
def test_auto_temperature_follows_the_units_of_the_data(scale):
    X, y = make_set(["line", "arc"], 4, seed=24, noise=0.1)
    clf = DBAPrototypeClassifier(**MEAN).fit(X, y)
    scaled = DBAPrototypeClassifier(**MEAN).fit([scale * x for x in X], y)
    assert scaled.temperature_ == pytest.approx(scale * clf.temperature_,
                                                rel=1e-4)
    assert_allclose(scaled.predict_proba([scale * x for x in X]),
                    clf.predict_proba(X), atol=1e-4)


# degenerate cases: no warning, a finite temperature


@pytest.fixture
def no_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_perfect_separation_gives_the_smallest_searched_temperature(
        Classifier, no_warnings):
    a = np.column_stack([np.linspace(0, 1, 20)] * 3)
    X = [a, a, a[::-1], a[::-1]]
    clf = Classifier(**FAST).fit(X, [0, 0, 1, 1])
    distance = clf.transform([a])[0, 1]  # the only positive distance
    assert clf.temperature_ == pytest.approx(distance / TEMPERATURE_RANGE,
                                             rel=1e-4)
    proba = clf.predict_proba(X)
    assert np.all(np.isfinite(proba)) and proba.max(axis=1).min() > 0.99


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_identical_demonstrations_of_two_classes_give_one(Classifier,
                                                          no_warnings):
    a = np.column_stack([np.linspace(0, 1, 20)] * 3)
    clf = Classifier(**FAST).fit([a, a, a, a], [0, 0, 1, 1])
    assert clf.temperature_ == 1.0
    assert_allclose(clf.predict_proba([a]), [[0.5, 0.5]])


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_without_an_own_class_distance_the_median_own_class_distance(
        Classifier, no_warnings):
    X, y = make_set(["line", "arc", "lift"], 3, seed=25, noise=0.1)
    # one demonstration per class: each is its own prototype (distance 0),
    # whose scaled distance says nothing
    single = Classifier(**FAST).fit(X[::3], y[::3])
    assert single.temperature_ == 1.0
    # one class (novelty on): the probabilities are 1 whatever T
    one = Classifier(novelty_threshold=1.0, **FAST).fit(X[:3], y[:3])
    own = one.transform(X[:3])[:, 0]
    assert one.temperature_ == pytest.approx(np.median(own), rel=1e-12)
    assert_allclose(one.predict_proba(X), 1.0)


def test_a_float_temperature_is_kept():
    X, y = make_set(["line", "arc"], 3, seed=26)
    for Classifier in (DBAPrototypeClassifier, RBFWeightClassifier):
        assert Classifier(temperature=0.5, **FAST).fit(X, y).temperature_ == 0.5
