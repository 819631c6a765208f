"""``temperature="auto"``: temperature scaling by the leave-one-out
log-likelihood of the training labels.

The references are computed here: the leave-one-out distances of the mean
(exact) from numpy means and a plain DTW, those of DBA from the public
``dba`` (exact, warm-started as the classifier does) or from tslearn's DTW
paths (the one-step average), the log-likelihood with
``scipy.special.log_softmax``, its maximum by a brute-force grid over ``T``.
"""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.special import log_softmax, softmax

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # tslearn warns about a missing h5py
    from tslearn.metrics import dtw_path

from skpih._core.averaging import (
    AveragingSpec,
    one_step_leave_one_out_averages,
)
from skpih.barycenters import dba
from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.classification import _state
from skpih.classification import _temperature
from skpih.classification._temperature import TEMPERATURE_RANGE, sample_indices

import _oracles as oracle  # tests/ is on sys.path
from _data import CLASSIFIERS, FAST, make_set, resampled, walk

MEAN = dict(FAST, averaging="mean", metric="dtw")
OFF = dict(n_kernels=None, n_waypoints=None)
GRID = np.geomspace(1e-4, 1e3, 5001)  # steps of 0.32 %


def _nll(temperature, distances, labels):
    """Mean negative log-likelihood of softmax(-d / T), by log_softmax."""
    log_p = log_softmax(-distances / temperature, axis=1)
    return -np.mean(log_p[np.arange(len(labels)), labels])


def _grid_optimum(distances, labels):
    """The best T of GRID (an inner point) and the NLL there."""
    nll = np.array([_nll(t, distances, labels) for t in GRID])
    best = int(np.argmin(nll))
    assert 0 < best < GRID.size - 1  # an inner optimum
    return GRID[best], nll[best]


def _assert_fitted_optimum(clf, distances, labels):
    best, nll = _grid_optimum(distances, labels)
    assert clf.temperature_ == pytest.approx(best, rel=0.01)
    assert _nll(clf.temperature_, distances, labels) <= nll + 1e-9


def _mean_loo_distances(X, y):
    """Each demonstration's DTW distance to every class's mean of resampled
    paths, its own class's mean taken without it (exact leave-one-out)."""
    classes = np.unique(y)
    paths = [resampled(x, 8, 30) for x in X]
    means = {c: np.mean([p for p, l in zip(paths, y) if l == c], axis=0)
             for c in classes}
    distances = np.empty((len(X), classes.size))
    for i, (p, label) in enumerate(zip(paths, y)):
        for k, c in enumerate(classes):
            if c == label:
                others = [q for j, (q, l) in enumerate(zip(paths, y))
                          if l == c and j != i]
                distances[i, k] = oracle.dtw(p, np.mean(others, axis=0))
            else:
                distances[i, k] = oracle.dtw(p, means[c])
    return distances, np.searchsorted(classes, y)


def _drifting_walks(seed, n_per_class=5):
    """2-D random walks of random lengths with a class-specific drift."""
    rng = np.random.default_rng(seed)
    X, y = [], []
    for label, drift in enumerate([(1.0, 0.0), (0.0, 1.0), (0.7, 0.7)]):
        for _ in range(n_per_class):
            n = int(rng.integers(12, 25))
            X.append(walk(rng, n, 2) + np.outer(np.arange(n), drift))
            y.append(label)
    return X, np.array(y)


def _one_step(support, others):
    """One DBA update of ``support`` from ``others``, by tslearn's paths."""
    sums = np.zeros_like(support)
    counts = np.zeros(len(support))
    for x in others:
        path, _ = dtw_path(support, x)
        for a, b in path:
            sums[a] += x[b]
            counts[a] += 1
    return sums / counts[:, None]


def _dba_loo_distances(clf, X, y, exact):
    """Resampling off, metric="dtw": each demonstration's DTW distance to
    every class's prototype, its own class's averaged without it - by the
    public dba warm-started from the class's prototype (``exact``) or by
    one update of that prototype (tslearn's paths)."""
    classes = clf.classes_
    distances = np.array([[oracle.dtw(x, p[~np.isnan(p[:, 0])])
                           for p in clf.prototypes_] for x in X])
    for i, (x, label) in enumerate(zip(X, y)):
        k = int(np.searchsorted(classes, label))
        start = clf.prototypes_[k][~np.isnan(clf.prototypes_[k][:, 0])]
        others = [t for j, (t, l) in enumerate(zip(X, y)) if l == label and j != i]
        average = (dba(others, init=start, max_iter=clf.max_iter, tol=clf.tol,
                       **OFF) if exact else _one_step(start, others))
        distances[i, k] = oracle.dtw(x, average)
    return distances, np.searchsorted(classes, y)


def test_auto_temperature_maximises_the_leave_one_out_likelihood():
    X, y = make_set(["line", "arc", "lift"], 4, seed=21, noise=1.2)
    clf = DBAPrototypeClassifier(**MEAN).fit(X, y)
    _assert_fitted_optimum(clf, *_mean_loo_distances(X, y))


def test_auto_temperature_of_dba_uses_the_one_step_leave_one_out_average():
    X, y = _drifting_walks(27)
    clf = DBAPrototypeClassifier(metric="dtw", max_iter=10, **OFF).fit(X, y)
    _assert_fitted_optimum(clf, *_dba_loo_distances(clf, X, y, exact=False))


@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_auto_temperature_reuses_the_exact_leave_one_out_of_the_novelty(
        monkeypatch):
    X, y = _drifting_walks(28)

    def refuse(*args, **kwargs):
        raise AssertionError("the one-step averages are not needed")

    monkeypatch.setattr(_state, "one_step_leave_one_out_averages", refuse)
    clf = DBAPrototypeClassifier(metric="dtw", max_iter=10,
                                 novelty_threshold="auto",
                                 novelty_score="prototype", **OFF).fit(X, y)
    _assert_fitted_optimum(clf, *_dba_loo_distances(clf, X, y, exact=True))


def test_auto_temperature_on_large_sets_uses_evenly_spread_demonstrations(
        monkeypatch):
    X, y = make_set(["line", "arc", "lift"], 6, seed=22, noise=2.0)
    distances, labels = _mean_loo_distances(X, y)
    monkeypatch.setattr(_temperature, "MAX_SAMPLES", 9)
    clf = DBAPrototypeClassifier(**MEAN).fit(X, y)
    keep = np.concatenate([np.flatnonzero(labels == k)[i] for k, i in
                           enumerate(sample_indices([6, 6, 6], 9))])
    assert keep.size == 9  # 3 of each class
    _assert_fitted_optimum(clf, distances[keep], labels[keep])
    # all 18 give another optimum
    assert _grid_optimum(distances, labels)[0] < 0.8 * clf.temperature_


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


def test_one_step_leave_one_out_average_is_one_dba_update_without_it():
    rng = np.random.default_rng(22)
    X = [walk(rng, n, 2) for n in (18, 22, 15, 20, 25)]
    spec = AveragingSpec(n_kernels=None, n_waypoints=None, max_iter=10)
    support = dba(X, n_kernels=None, n_waypoints=None, max_iter=10)
    averages = one_step_leave_one_out_averages(spec, X, "generic",
                                               (support, support))
    for i, average in enumerate(averages):
        sums = np.zeros_like(support)
        counts = np.zeros(len(support))
        for j, x in enumerate(X):
            if j == i:
                continue
            path, _ = dtw_path(support, x)
            for a, b in path:
                sums[a] += x[b]
                counts[a] += 1
        assert_allclose(average, sums / counts[:, None], rtol=1e-12)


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
def test_without_leave_one_out_the_median_own_class_distance(Classifier,
                                                             no_warnings):
    X, y = make_set(["line", "arc", "lift"], 3, seed=25, noise=0.1)
    # one demonstration per class: no leave-one-out distance
    single = Classifier(**FAST).fit(X[::3], y[::3])
    assert single.temperature_ == 1.0  # its own prototype: distance 0
    # one class (novelty on): the probabilities are 1 whatever T
    one = Classifier(novelty_threshold=1.0, **FAST).fit(X[:3], y[:3])
    own = one.transform(X[:3])[:, 0]
    assert one.temperature_ == pytest.approx(np.median(own), rel=1e-12)
    assert_allclose(one.predict_proba(X), 1.0)


def test_a_float_temperature_is_kept():
    X, y = make_set(["line", "arc"], 3, seed=26)
    for Classifier in (DBAPrototypeClassifier, RBFWeightClassifier):
        assert Classifier(temperature=0.5, **FAST).fit(X, y).temperature_ == 0.5
