"""Specification of open-end DTW (``open_end=True`` in skpih.metrics).

The reference is the definition, brute force: the minimum over the prefixes
``b[:L]`` of the full DTW of ``a`` and that prefix, each full DTW from
tslearn (its accumulated matrix under an explicit band mask) or, for QDTW,
from the plain dynamic programme of tests/_oracles.py.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tslearn.metrics import dtw as ts_dtw
from tslearn.metrics._dtw import accumulated_matrix as ts_accumulated_matrix

import _oracles as oracle  # tests/ is on sys.path
from _data import band, random_pose
from skpih.metrics import cdist_dtw, dtw, dtw_per_axis, qdtw

# random_pose walks in steps of a metre, beyond any robot's workspace: the
# converter's UnitWarning says so, incidentally to these tests
pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.UnitWarning")

RTOL = 1e-10


def open_band(n, m, radius):
    """The open-end band: |i - j| <= r, widened below by max(0, n - m)."""
    i, j = np.indices((n, m))
    if radius < 0:
        return np.ones((n, m), dtype=bool)
    return (j >= i - radius - max(0, n - m)) & (j <= i + radius)


def brute_force_cost(a, b, radius=-1):
    """min over prefixes L of the full DTW cost of a and b[:L] (tslearn)."""
    mask = open_band(a.shape[0], b.shape[0], radius)
    costs = [ts_accumulated_matrix(a, b[:L], mask[:, :L])[-1, -1]
             for L in range(1, b.shape[0] + 1)]
    return min(costs)


lengths = st.integers(1, 14)


@settings(max_examples=60, deadline=None)
@given(n=lengths, m=lengths, d=st.integers(1, 3), seed=st.integers(0, 2**32 - 1),
       radius=st.one_of(st.none(), st.integers(0, 5)))
def test_open_end_dtw_is_the_best_prefix(n, m, d, seed, radius):
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=(n, d)), rng.normal(size=(m, d))
    r = -1 if radius is None else radius
    expected = np.sqrt(brute_force_cost(a, b, r))
    np.testing.assert_allclose(dtw(a, b, radius=radius, open_end=True),
                               expected, rtol=RTOL, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(n=lengths, m=lengths, seed=st.integers(0, 2**32 - 1))
def test_open_end_without_window_against_tslearns_dtw_of_each_prefix(n, m, seed):
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=(n, 2)), rng.normal(size=(m, 2))
    expected = min(ts_dtw(a, b[:L]) for L in range(1, m + 1))
    np.testing.assert_allclose(dtw(a, b, open_end=True), expected, rtol=RTOL)


def test_open_end_is_at_most_the_full_distance_and_zero_on_a_prefix():
    rng = np.random.default_rng(3)
    b = rng.normal(size=(40, 3))
    for n in (1, 10, 25, 40):
        assert dtw(b[:n], b, open_end=True) == 0.0
        assert dtw(b[:n], b, radius=2, open_end=True) == 0.0
    a = rng.normal(size=(15, 3))
    assert dtw(a, b, open_end=True) <= dtw(a, b)


@settings(max_examples=40, deadline=None)
@given(n=lengths, m=lengths, seed=st.integers(0, 2**32 - 1),
       radius=st.one_of(st.none(), st.integers(0, 4)),
       d=st.sampled_from([3, 1, 2, 4]))
def test_open_end_per_axis_shares_one_prefix_for_all_axes(n, m, seed, radius, d):
    # three channels: the kernel with the axes side by side; others: one
    # recurrence after the other
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=(n, d)), rng.normal(size=(m, d))
    r = -1 if radius is None else radius
    mask = open_band(n, m, r)
    per_prefix = [sum(ts_accumulated_matrix(a[:, [k]], b[:L, [k]], mask[:, :L])[-1, -1]
                      for k in range(d)) for L in range(1, m + 1)]
    np.testing.assert_allclose(
        dtw_per_axis(a, b, radius=radius, layout="generic", open_end=True),
        np.sqrt(min(per_prefix)), rtol=RTOL, atol=1e-12)


@settings(max_examples=25, deadline=None)
@given(n=lengths, m=lengths, seed=st.integers(0, 2**32 - 1),
       weight=st.sampled_from([0.0, 0.3, 2.0]))
def test_open_end_qdtw_against_the_oracle_of_each_prefix(n, m, seed, weight):
    rng = np.random.default_rng(seed)
    a, b = random_pose(rng, n), random_pose(rng, m)
    expected = min(oracle.qdtw(a, b[:L], orientation_weight=weight)
                   for L in range(1, m + 1))
    np.testing.assert_allclose(qdtw(a, b, orientation_weight=weight, open_end=True),
                               expected, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("metric", ["dtw", "dtw_per_axis", "qdtw"])
@pytest.mark.parametrize("window", [None, 3, 0.2])
def test_cdist_open_end_equals_the_pairs(metric, window):
    rng = np.random.default_rng(11)
    X = [random_pose(rng, n) for n in (4, 9, 15)]
    Y = [random_pose(rng, n) for n in (6, 12, 20, 3)]
    pair = {"dtw": dtw, "dtw_per_axis": dtw_per_axis, "qdtw": qdtw}[metric]
    expected = np.array([[pair(x, y, **band(window), open_end=True) for y in Y]
                         for x in X])
    got = cdist_dtw(X, Y, metric=metric, **band(window), open_end=True)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=0)
    np.testing.assert_array_equal(
        got, cdist_dtw(X, Y, metric=metric, **band(window), open_end=True,
                       n_jobs=2))
    within = cdist_dtw(X, metric=metric, **band(window), open_end=True)
    np.testing.assert_array_equal(np.diag(within), 0.0)
    assert within.shape == (3, 3)


def test_cdist_open_end_float_window_is_a_fraction_of_the_longer_length():
    rng = np.random.default_rng(5)
    a, b = rng.normal(size=(10, 2)), rng.normal(size=(30, 2))
    # 0.1 of 30 samples: radius 3
    assert cdist_dtw([a], [b], window=0.1, open_end=True)[0, 0] == \
        dtw(a, b, radius=3, open_end=True)


@pytest.mark.parametrize("bad", [1, "yes", None, np.array([True])])
def test_open_end_must_be_a_bool(bad):
    a = np.zeros((3, 2))
    for call in (lambda: dtw(a, a, open_end=bad),
                 lambda: cdist_dtw([a], [a], open_end=bad),
                 lambda: qdtw(random_pose(np.random.default_rng(0), 3),
                              random_pose(np.random.default_rng(1), 3),
                              open_end=bad)):
        with pytest.raises(TypeError, match=r"open_end must be a bool, got \w+\."):
            call()
