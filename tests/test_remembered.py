"""DTW results remembered by content (``skpih._core.remembered``): the
costs of pairs within a set, the nearest-series searches, and the fits and
experiments that use them.

The store may only ever return what the kernels compute: every matrix and
search through a store is compared bit for bit with the kernels' own, and
the symmetry the pairs rely on (a pair's cost whichever series comes first)
is checked on its own.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_array_equal

import skpih._core.distances as distances_module
from skpih._core.distances import accumulated_cdist, nearest
from skpih._core.remembered import (
    active_store,
    nearest_of,
    remembering,
    series_key,
    within_costs,
)
from skpih._kernels.cost import DEPENDENT, PER_CHANNEL, POSE
from skpih.classification import DBAPrototypeClassifier
from skpih.experiments._cache import SharedMemory
from skpih.experiments._protocol import seeded_call

from _data import FAST, make_set  # tests/ is on sys.path

KINDS = {DEPENDENT: (1, 3, 7), PER_CHANNEL: (1, 3), POSE: (7,)}


def _series(rng, n, d, kind):
    x = rng.normal(size=(n, d))
    if kind == POSE:
        x[:, 3:] /= np.linalg.norm(x[:, 3:], axis=1, keepdims=True)
    return x


@st.composite
def settings_and_sets(draw):
    """``(kind, window, weight, series)``: 2 to 6 series of one channel
    count, some of equal lengths (where orientation could matter)."""
    kind = draw(st.sampled_from(sorted(KINDS)))
    d = draw(st.sampled_from(KINDS[kind]))
    window = draw(st.one_of(st.none(), st.integers(0, 6),
                            st.sampled_from([0.1, 0.5, 1.0])))
    weight = draw(st.sampled_from([0.0, 0.5, 1.0]))
    lengths = draw(st.lists(st.sampled_from([2, 5, 9, 9, 17]), min_size=2,
                            max_size=6))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    return kind, window, weight, [_series(rng, n, d, kind) for n in lengths]


@settings(max_examples=60, deadline=None)
@given(settings_and_sets())
def test_kernel_pair_cost_is_symmetric_bit_for_bit(case):
    kind, window, weight, X = case
    a, b = X[0], X[1]
    ab = accumulated_cdist([a], [b], False, window, kind, weight, None)
    ba = accumulated_cdist([b], [a], False, window, kind, weight, None)
    assert ab[0, 0] == ba[0, 0]
    # and a set's matrix is the same computed once per pair or per entry
    full = accumulated_cdist(X, X, False, window, kind, weight, None)
    assert_array_equal(accumulated_cdist(X, None, True, window, kind,
                                         weight, None), full)


@settings(max_examples=60, deadline=None)
@given(settings_and_sets(), st.integers(0, 2**32 - 1))
def test_within_costs_equal_the_kernels_bit_for_bit(case, seed):
    """An empty store, a store holding some of the pairs (from a subset, in
    another order) and a full one all give the kernel's matrix."""
    kind, window, weight, X = case
    expected = accumulated_cdist(X, None, True, window, kind, weight, None)
    store = {}
    rng = np.random.default_rng(seed)
    subset = [X[i] for i in rng.permutation(len(X))[:rng.integers(0, len(X))]]
    with remembering(store):
        if len(subset) > 1:
            accumulated_cdist(subset, None, True, window, kind, weight, None)
        assert_array_equal(
            accumulated_cdist(X, None, True, window, kind, weight, None),
            expected)
        assert_array_equal(
            accumulated_cdist(X, None, True, window, kind, weight, None),
            expected)


def test_within_costs_compute_only_the_missing_pairs():
    rng = np.random.default_rng(0)
    X = [_series(rng, n, 3, DEPENDENT) for n in (8, 11, 13, 8)]
    calls = []

    def costs(series, setting, store):
        def compute():
            calls.append("all")
            return accumulated_cdist(series, None, True, None, DEPENDENT, 0.0,
                                     None)

        def compute_rows(i, js):
            calls.append((i, tuple(js)))
            return accumulated_cdist([series[i]], [series[j] for j in js],
                                     False, None, DEPENDENT, 0.0, None)[0]

        return within_costs(series, setting, store, compute, compute_rows)

    store = {}
    first = costs(X, ("setting",), store)
    assert calls == ["all"] and len(store) == 6
    calls.clear()
    assert_array_equal(costs(X, ("setting",), store), first)
    assert calls == []
    # a new series: only its pairs, as one row per known series
    Y = X + [_series(rng, 10, 3, DEPENDENT)]
    assert_array_equal(costs(Y, ("setting",), store), accumulated_cdist(
        Y, None, True, None, DEPENDENT, 0.0, None))
    assert calls == [(0, (4,)), (1, (4,)), (2, (4,)), (3, (4,))]
    # another setting shares nothing
    calls.clear()
    costs(X, ("other",), store)
    assert calls == ["all"]


@settings(max_examples=40, deadline=None)
@given(settings_and_sets(), st.booleans(), st.integers(0, 2**32 - 1))
def test_nearest_through_a_store_equals_the_search_bit_for_bit(
        case, prune, seed):
    """Queries searched before (some of them, among the same series) and
    new ones: indices, costs and DP runs are the search's own."""
    kind, window, weight, series = case
    metric = {DEPENDENT: "dtw", PER_CHANNEL: "dtw_per_axis", POSE: "qdtw"}[kind]
    rng = np.random.default_rng(seed)
    d = series[0].shape[1]
    queries = [_series(rng, n, d, kind) for n in (3, 9, 9, 14)] + series[:1]
    expected = nearest(queries, series, metric, window, prune, None, weight)
    store = {}
    with remembering(store):
        nearest(queries[1:3], series, metric, window, prune, None, weight)
        for _ in range(2):
            found = nearest(queries, series, metric, window, prune, None,
                            weight)
            for a, b in zip(found, expected):
                assert_array_equal(a, b)
                assert a.dtype == b.dtype


def test_nearest_of_searches_each_query_once_among_the_same_series():
    rng = np.random.default_rng(3)
    series = [_series(rng, n, 3, DEPENDENT) for n in (8, 10, 12)]
    queries = [_series(rng, n, 3, DEPENDENT) for n in (7, 9, 11)]
    searched = []

    def search_among(protos):
        def search(indices):
            searched.append(list(indices))
            return nearest([queries[i] for i in indices], protos, "dtw",
                           None, True, None, 0.0)
        return search

    store = {}
    first = nearest_of(queries[:2], series, ("s",), store, search_among(series))
    assert searched == [[0, 1]]
    found = nearest_of(queries, series, ("s",), store, search_among(series))
    assert searched == [[0, 1], [2]]
    for a, b in zip(found, nearest(queries, series, "dtw", None, True, None,
                                   0.0)):
        assert_array_equal(a, b)
    assert_array_equal(first[0], found[0][:2])
    # other series (one fewer, or in another order) or another setting: a
    # search of its own
    nearest_of(queries[:1], series[:2], ("s",), store, search_among(series[:2]))
    nearest_of(queries[:1], series[::-1], ("s",), store,
               search_among(series[::-1]))
    nearest_of(queries[:1], series, ("t",), store, search_among(series))
    assert searched[2:] == [[0], [0], [0]]


def test_series_key_tells_content_and_shape_apart():
    x = np.arange(6.0).reshape(3, 2)
    assert series_key(x) == series_key(x.copy())
    assert series_key(x) != series_key(x.reshape(2, 3))
    assert series_key(x) != series_key(x + 1e-300)
    assert series_key(np.asfortranarray(x)) == series_key(x)


def test_nothing_is_remembered_outside_a_block():
    assert active_store() is None
    rng = np.random.default_rng(1)
    X = [_series(rng, n, 3, DEPENDENT) for n in (6, 7, 8)]
    store = {}
    with remembering(store):
        assert active_store() is store
    assert active_store() is None
    accumulated_cdist(X, None, True, None, DEPENDENT, 0.0, None)
    assert store == {}


def test_classifier_within_distances_equal_pairwise():
    """The classifiers' within-set distances (the ``"auto"`` number of
    prototypes, the ``"neighbors"`` novelty score) computed once per pair
    equal the full matrix with its diagonal set to 0."""
    X, _ = make_set(["line", "arc"], 4, seed=2, pose=True)
    for metric in ("dtw_per_axis", "qdtw", "dtw"):
        clf = DBAPrototypeClassifier(metric=metric, window=4, **FAST)
        Q = [np.ascontiguousarray(x) for x in X]
        expected = clf._pairwise(Q, Q, "pose")
        np.fill_diagonal(expected, 0.0)
        assert_array_equal(clf._within(Q, "pose"), expected)


def _fit_predict(estimator, X, y):
    return estimator.fit(X, y).predict(X), estimator.prototypes_


def _count_kernel_calls(monkeypatch):
    """From now on, ``symmetric`` of every call of the cdist kernel, in a
    list (the calls that compute a set against itself are True)."""
    calls = []
    kernel = distances_module._kernel_cdist

    def counting(x_tr, y_tr, symmetric, *args):
        calls.append(symmetric)
        return kernel(x_tr, y_tr, symmetric, *args)

    monkeypatch.setattr(distances_module, "_kernel_cdist", counting)
    return calls


def test_experiment_calls_remember_pairs_and_give_the_same_fits(monkeypatch):
    """A call of the experiments (:func:`seeded_call`) fills its cache's
    store, and fits and predictions through a filled store equal those
    without."""
    X, y = make_set(["line", "arc", "lift"], 5, seed=4, pose=True)
    clf = DBAPrototypeClassifier(n_prototypes_per_class="auto", **FAST)
    memory = SharedMemory()
    predicted, _ = seeded_call(_fit_predict, clf, 0, memory, X, y)
    assert memory.remembered
    assert_array_equal(seeded_call(_fit_predict, clf, 0, SharedMemory(), X,
                                   y)[0], predicted)
    calls = _count_kernel_calls(monkeypatch)
    reused = seeded_call(_fit_predict, clf, 0, memory, X[:-1], y[:-1])
    assert calls and not any(calls)  # every pair within a set was known
    monkeypatch.undo()
    plain = _fit_predict(clf.set_params(random_state=0), X[:-1], y[:-1])
    assert_array_equal(reused[0], plain[0])
    for a, b in zip(reused[1], plain[1]):
        assert_array_equal(a, b)


@pytest.mark.parametrize("n_prototypes", [2, "auto"])
def test_kmeans_and_medoids_through_the_store_equal_plain(monkeypatch,
                                                          n_prototypes):
    """k-means seeding and the medoids of DBA's starts read their pairs
    from the store: the fits are those without a store, and the kernel
    computes each pair once."""
    X, y = make_set(["line", "arc"], 6, seed=5, pose=True)
    clf = DBAPrototypeClassifier(n_prototypes_per_class=n_prototypes,
                                 random_state=0, **FAST)
    plain = [clf.fit(X[:i], y[:i]).prototypes_ for i in (10, 12)]
    with remembering({}):
        stored = [clf.fit(X[:i], y[:i]).prototypes_ for i in (10, 12)]
        calls = _count_kernel_calls(monkeypatch)
        again = clf.fit(X[:10], y[:10]).prototypes_
    for a, b in zip(plain, stored):
        assert len(a) == len(b)
        for p, q in zip(a, b):
            assert_array_equal(p, q)
    for p, q in zip(again, plain[0]):
        assert_array_equal(p, q)
    # a refit on known data computes no set against itself again
    assert not any(calls)
