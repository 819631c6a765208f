"""Specification of the nearest-prototype search (skpih.metrics).

The reference is an exhaustive search: the row-wise argmin of the distance
matrix (tslearn's cdist_dtw for metric="dtw").
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tslearn.metrics import cdist_dtw as ts_cdist_dtw

from skpih.metrics import cdist_dtw, nearest_prototypes

from _data import band, random_pose  # tests/ is on sys.path

# random_pose walks in steps of a metre, beyond any robot's workspace: the
# converter's UnitWarning says so, incidentally to these tests
pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.UnitWarning")


def _poses(rng, lengths):
    return [random_pose(rng, n) for n in lengths]


def _clustered(rng, n_proto, n_query, length=30, d=3):
    """Prototypes around a few shapes; queries are noisy prototypes."""
    centres = rng.normal(size=(4, length, d)).cumsum(axis=1)
    protos = [centres[i % 4] + 0.5 * rng.normal(size=(length, d))
              for i in range(n_proto)]
    queries = [protos[rng.integers(n_proto)][: length - rng.integers(0, 5)]
               + 0.1 * rng.normal(size=(1, d)) for _ in range(n_query)]
    return queries, protos


@pytest.mark.parametrize("metric", ["dtw", "dtw_per_axis", "qdtw"])
@pytest.mark.parametrize("window", [None, 0, 3, 0.2])
def test_pruned_equals_unpruned_and_exhaustive(metric, window):
    rng = np.random.default_rng(len(metric) + int((window or 0) * 10))
    X = _poses(rng, rng.integers(3, 25, size=12))
    P = _poses(rng, rng.integers(3, 25, size=40))
    kw = dict(metric=metric, **band(window), orientation_weight=0.7)
    idx, dist, n_done = nearest_prototypes(X, P, return_n_computed=True, **kw)
    idx0, dist0, n_all = nearest_prototypes(X, P, prune=False,
                                            return_n_computed=True, **kw)
    assert np.array_equal(idx, idx0)
    assert np.array_equal(dist, dist0)
    assert np.all(n_all == len(P)) and np.all(n_done <= len(P))
    assert np.all(n_done >= 1)
    D = cdist_dtw(X, P, **kw)
    assert np.array_equal(idx0, np.argmin(D, axis=1))
    np.testing.assert_allclose(dist0, D.min(axis=1), rtol=1e-12, atol=0)


def test_matches_tslearn_exhaustive_search():
    rng = np.random.default_rng(0)
    queries, protos = _clustered(rng, 60, 25)
    D = ts_cdist_dtw(queries, protos)
    idx, dist = nearest_prototypes(queries, protos)
    assert np.array_equal(idx, np.argmin(D, axis=1))
    np.testing.assert_allclose(dist, D.min(axis=1), rtol=1e-10, atol=0)


@pytest.mark.parametrize("metric", ["dtw", "dtw_per_axis"])
def test_many_prototypes_pruning_skips_work(metric):
    rng = np.random.default_rng(1)
    queries, protos = _clustered(rng, 300, 30)
    idx, dist, n_done = nearest_prototypes(queries, protos, metric=metric,
                                           radius=5, return_n_computed=True)
    idx0, dist0 = nearest_prototypes(queries, protos, metric=metric,
                                     radius=5, prune=False)
    assert np.array_equal(idx, idx0) and np.array_equal(dist, dist0)
    # the bounds do their job on clustered data (a count, not a timing)
    assert n_done.sum() < 0.5 * len(queries) * len(protos)


def test_ties_go_to_lowest_index():
    rng = np.random.default_rng(2)
    base = [rng.normal(size=(10, 3)) for _ in range(3)]
    # prototypes 1, 4 and 6 are the same series; 5 is a time-warped copy
    protos = [base[0], base[1], base[2], base[0] + 5, base[1],
              np.repeat(base[1], 2, axis=0), base[1]]
    queries = [base[1] + 0.01, base[1]]
    for prune in (True, False):
        idx, dist = nearest_prototypes(queries, protos, prune=prune)
        assert idx.tolist() == [1, 1]
        assert dist[1] == 0.0


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 8), st.integers(1, 30), st.integers(0, 2**32 - 1),
       st.sampled_from([None, 0, 2, 0.5]),
       st.sampled_from(["dtw", "dtw_per_axis", "qdtw"]))
def test_pruning_never_changes_the_result(n_query, n_proto, seed, window,
                                          metric):
    rng = np.random.default_rng(seed)
    # integer-valued positions make exact ties between prototypes likely
    X = [np.round(x) for x in _poses(rng, rng.integers(1, 12, size=n_query))]
    P = [np.round(p) for p in _poses(rng, rng.integers(1, 12, size=n_proto))]
    for x in X + P:
        x[:, 3:] = [1.0, 0.0, 0.0, 0.0]
    kw = dict(metric=metric, **band(window))
    idx, dist = nearest_prototypes(X, P, **kw)
    idx0, dist0 = nearest_prototypes(X, P, prune=False, **kw)
    assert np.array_equal(idx, idx0) and np.array_equal(dist, dist0)
    D = cdist_dtw(X, P, **kw)
    assert np.array_equal(idx0, np.argmin(D, axis=1))


def test_n_jobs_equals_serial():
    rng = np.random.default_rng(3)
    queries, protos = _clustered(rng, 50, 40)
    serial = nearest_prototypes(queries, protos, return_n_computed=True)
    threaded = nearest_prototypes(queries, protos, n_jobs=2,
                                  return_n_computed=True)
    for s, t in zip(serial, threaded):
        assert np.array_equal(s, t)


def test_bad_input():
    X = [np.zeros((4, 3))]
    with pytest.raises(ValueError, match="metric must be one of"):
        nearest_prototypes(X, X, metric="rbf")
    with pytest.raises(TypeError, match="prune must be a bool"):
        nearest_prototypes(X, X, prune="yes")
    with pytest.raises(ValueError,
                       match="X has 3 channels but prototypes has 2"):
        nearest_prototypes(X, [np.zeros((4, 2))])
    with pytest.raises(ValueError, match="prototypes is empty"):
        nearest_prototypes(X, [])
    with pytest.raises(ValueError, match="radius must be >= 0"):
        nearest_prototypes(X, X, radius=-2)
    with pytest.raises(ValueError, match="pass radius=2"):
        nearest_prototypes(X, X, window=2)
    with pytest.raises(ValueError, match="metric='qdtw' needs pose"):
        nearest_prototypes(X, X, metric="qdtw")


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 30),
       window=st.sampled_from([None, 0, 2, 0.3]))
def test_envelopes_are_the_band_extremes(seed, n, window):
    """Each row of a prototype's envelope is the max / min of the samples
    its band row meets (tslearn's band, from the reference module)."""
    from _oracles import band as _band  # tests/ is on sys.path
    from skpih._core.distances import _envelopes
    from skpih._utils.params import check_window

    rng = np.random.default_rng(seed)
    protos = [rng.normal(size=(int(rng.integers(1, 30)), 3)) for _ in range(4)]
    flat = np.concatenate(protos)
    offsets = np.cumsum([0] + [len(p) for p in protos]).astype(np.int64)
    radii = np.array([check_window(window, n, len(p)) for p in protos],
                     dtype=np.int64)
    upper, lower = _envelopes(flat, offsets, n, radii)
    for c, proto in enumerate(protos):
        for i in range(n):
            lo, hi = _band(i, n, len(proto), radii[c])
            np.testing.assert_array_equal(upper[c, i],
                                          proto[lo:hi + 1].max(axis=0))
            np.testing.assert_array_equal(lower[c, i],
                                          proto[lo:hi + 1].min(axis=0))
