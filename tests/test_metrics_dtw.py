"""Specification of the DTW family (skpih.metrics).

Reference values come from tslearn (dtw, dtw_path, cdist_dtw) or from the
plain O(nm) dynamic programme written below (qdtw).
"""

import joblib
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from tslearn.metrics import cdist_dtw as ts_cdist_dtw
from tslearn.metrics import dtw as ts_dtw
from tslearn.metrics import dtw_path as ts_dtw_path
from tslearn.metrics._dtw import accumulated_matrix as ts_accumulated_matrix
from tslearn.metrics._masks import sakoe_chiba_mask

from skpih._utils.params import check_window
from skpih._utils.validation import MIN_ABS_VALUE
import _oracles as oracle  # tests/ is on sys.path
from _data import band, random_pose
from skpih._kernels.cost import DEPENDENT, POSE
from skpih._kernels.paths import aligned_path
from skpih.metrics import (
    cdist_dtw,
    dtw,
    dtw_path,
    dtw_per_axis,
    lb_keogh,
    qdtw,
)

RTOL = 1e-10

# random_pose walks in steps of a metre, beyond any robot's workspace: the
# converter's UnitWarning says so, incidentally to these tests
pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.UnitWarning")


def _ts_kwargs(window, n, m):
    radius = check_window(window, n, m)
    if radius < 0:
        return {}
    return {"global_constraint": "sakoe_chiba", "sakoe_chiba_radius": radius}


def _reference_qdtw(a, b, w, radius=-1, matrix=False):
    """The reference QDTW: its accumulated cost matrix, or the distance."""
    acc = oracle.acc_cost_pose(a, b, radius, w)
    return acc if matrix else np.sqrt(acc[-1, -1])


WINDOWS = [None, 0, 1, 3, 0.1, 0.5, 1.0, 50]


# ---------------------------------------------------------------------------
# equality with tslearn
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("d", [1, 3, 7])
@pytest.mark.parametrize("window", WINDOWS)
def test_dtw_and_path_equal_tslearn(d, window):
    rng = np.random.default_rng(d * 100 + WINDOWS.index(window))
    for _ in range(6):
        n, m = rng.integers(1, 40, size=2)
        a = rng.normal(size=(n, d)).cumsum(axis=0)
        b = rng.normal(size=(m, d)).cumsum(axis=0)
        kw = _ts_kwargs(window, n, m)
        expected = ts_dtw(a, b, **kw)
        assert dtw(a, b, **band(window)) == pytest.approx(expected, rel=RTOL)
        path, dist = dtw_path(a, b, **band(window))
        ts_path, ts_dist = ts_dtw_path(a, b, **kw)
        assert path == ts_path
        assert dist == pytest.approx(ts_dist, rel=RTOL)


def test_dtw_path_tie_breaking_on_integer_data():
    # integer-valued series produce many equal accumulated costs
    rng = np.random.default_rng(3)
    for _ in range(30):
        n, m = rng.integers(1, 15, size=2)
        a = rng.integers(0, 3, size=(n, 1)).astype(float)
        b = rng.integers(0, 3, size=(m, 1)).astype(float)
        assert dtw_path(a, b)[0] == ts_dtw_path(a, b)[0]
        kw = _ts_kwargs(1, n, m)
        assert dtw_path(a, b, radius=1)[0] == ts_dtw_path(a, b, **kw)[0]


@pytest.mark.parametrize("n, m", [(1, 1), (1, 1000), (1000, 1), (2, 300),
                                  (5, 5)])
@pytest.mark.parametrize("window", [None, 0, 2, 5000])
def test_dtw_edge_lengths(n, m, window):
    rng = np.random.default_rng(n + m)
    a, b = rng.normal(size=(n, 3)), rng.normal(size=(m, 3))
    expected = ts_dtw(a, b, **_ts_kwargs(window, n, m))
    assert dtw(a, b, **band(window)) == pytest.approx(expected, rel=RTOL)
    assert dtw(b, a, **band(window)) == pytest.approx(expected, rel=RTOL)


@pytest.mark.parametrize("d", [1, 3, 7])
@pytest.mark.parametrize("window", [None, 2, 0.3])
def test_cdist_dtw_equal_tslearn(d, window):
    rng = np.random.default_rng(d)
    X = [rng.normal(size=(rng.integers(2, 30), d)).cumsum(axis=0)
         for _ in range(7)]
    Y = [rng.normal(size=(rng.integers(2, 30), d)).cumsum(axis=0)
         for _ in range(4)]
    for A, B in ((X, None), (X, Y)):
        B_ = A if B is None else B
        expected = np.array([[ts_dtw(a, b, **_ts_kwargs(window, len(a),
                                                         len(b)))
                              for b in B_] for a in A])
        got = cdist_dtw(A, B, **band(window), layout="generic")
        np.testing.assert_allclose(got, expected, rtol=RTOL, atol=0)


@pytest.mark.parametrize("radius", [None, 0, 3])
def test_cdist_dtw_equal_tslearn_cdist(radius):
    rng = np.random.default_rng(11)
    X = rng.normal(size=(6, 20, 2)).cumsum(axis=1)
    X[2, 15:] = np.nan  # variable length through NaN end padding
    Y = rng.normal(size=(3, 25, 2)).cumsum(axis=1)
    kw = ({} if radius is None else
          {"global_constraint": "sakoe_chiba", "sakoe_chiba_radius": radius})
    np.testing.assert_allclose(cdist_dtw(X, radius=radius),
                               ts_cdist_dtw(X, **kw), rtol=RTOL, atol=0)
    np.testing.assert_allclose(cdist_dtw(X, Y, radius=radius),
                               ts_cdist_dtw(X, Y, **kw), rtol=RTOL, atol=0)


def test_cdist_symmetric_zero_diagonal_and_padding():
    rng = np.random.default_rng(5)
    X = [rng.normal(size=(n, 3)) for n in (4, 9, 1, 9, 6)]
    D = cdist_dtw(X)
    assert np.array_equal(D, D.T)
    assert np.all(np.diag(D) == 0)
    np.testing.assert_allclose(D, cdist_dtw(X, X), rtol=RTOL, atol=0)
    padded = np.full((5, 9, 3), np.nan)
    for i, x in enumerate(X):
        padded[i, :len(x)] = x
    assert np.array_equal(cdist_dtw(padded), D)


def _aligned(a, b, radius, kind, weight):
    """Cost and path (from (0, 0)) of the one path kernel."""
    n, m = len(a), len(b)
    codes = np.empty((n + m - 1) * min(n, m), dtype=np.int8)
    path = np.empty((n + m - 1, 2), dtype=np.int64)
    cost, n_steps, _ = aligned_path(np.ascontiguousarray(a), np.ascontiguousarray(b),
                                    radius, kind, weight, codes, path, np.inf)
    return cost, [tuple(p) for p in path[:n_steps][::-1].tolist()]


@pytest.mark.parametrize("window", [None, 0, 2, 0.5])
def test_path_kernel_costs_and_paths(window):
    # the alignments DBA and dtw_path build on: tslearn's accumulated costs
    # and paths; QDTW's against the plain dynamic programme
    rng = np.random.default_rng(6)
    for n, m in ((1, 1), (1, 9), (9, 1), (7, 12), (12, 7), (10, 10)):
        a, b = rng.normal(size=(n, 3)), rng.normal(size=(m, 3))
        radius = check_window(window, n, m)
        mask = (sakoe_chiba_mask(n, m, radius) if radius >= 0
                else np.ones((n, m), dtype=bool))
        expected = ts_accumulated_matrix(a, b, mask)
        cost, path = _aligned(a, b, radius, DEPENDENT, 0.0)
        np.testing.assert_allclose(cost, expected[-1, -1], rtol=RTOL, atol=0)
        assert path == ts_dtw_path(a, b, **_ts_kwargs(window, n, m))[0]
        pa, pb = random_pose(rng, n), random_pose(rng, m)
        cost, _ = _aligned(pa, pb, radius, POSE, 0.4)
        expected = _reference_qdtw(pa, pb, 0.4, radius, matrix=True)
        np.testing.assert_allclose(cost, expected[-1, -1], rtol=RTOL, atol=1e-12)


# ---------------------------------------------------------------------------
# per-axis DTW and QDTW
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("d, axes", [(3, 3), (7, 3), (1, 1), (2, 2), (5, 5)])
@pytest.mark.parametrize("window", [None, 0, 4, 0.2])
def test_dtw_per_axis_equals_tslearn_per_axis(d, axes, window):
    rng = np.random.default_rng(d + 7)
    for _ in range(4):
        n, m = rng.integers(1, 35, size=2)
        a = random_pose(rng, n) if d == 7 else rng.normal(size=(n, d))
        b = random_pose(rng, m) if d == 7 else rng.normal(size=(m, d))
        kw = _ts_kwargs(window, n, m)
        expected = np.sqrt(sum(ts_dtw(a[:, k], b[:, k], **kw) ** 2
                               for k in range(axes)))
        assert dtw_per_axis(a, b, **band(window)) == pytest.approx(
            expected, rel=RTOL)


def test_dtw_per_axis_generic_layout_for_seven_channels():
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=(12, 7)), rng.normal(size=(9, 7))
    expected = np.sqrt(sum(ts_dtw(a[:, k], b[:, k]) ** 2 for k in range(7)))
    assert dtw_per_axis(a, b, layout="generic") == pytest.approx(expected,
                                                                 rel=RTOL)


@pytest.mark.parametrize("w", [0.0, 0.3, 1.0, 10.0])
@pytest.mark.parametrize("window", [None, 0, 3])
def test_qdtw_equals_reference(w, window):
    rng = np.random.default_rng(int(w * 10) + 3)
    for _ in range(4):
        n, m = rng.integers(1, 25, size=2)
        a, b = random_pose(rng, n), random_pose(rng, m)
        expected = _reference_qdtw(a, b, w, check_window(window, n, m))
        got = qdtw(a, b, **band(window), orientation_weight=w)
        assert got == pytest.approx(expected, rel=RTOL, abs=1e-12)


def test_qdtw_sign_flip_invariance_and_order():
    rng = np.random.default_rng(8)
    a, b = random_pose(rng, 17), random_pose(rng, 23)
    ref = qdtw(a, b)
    a2, b2 = a.copy(), b.copy()
    a2[rng.random(17) < 0.5, 3:] *= -1
    b2[rng.random(23) < 0.5, 3:] *= -1
    assert qdtw(a2, b2) == pytest.approx(ref, rel=1e-12)
    xyzw = [0, 1, 2, 4, 5, 6, 3]
    assert qdtw(a[:, xyzw], b[:, xyzw], quaternion_order="xyzw") == \
        pytest.approx(ref, rel=1e-12)
    # without orientation, qdtw is dtw on the positions
    assert qdtw(a, b, orientation_weight=0) == pytest.approx(
        dtw(a[:, :3], b[:, :3]), rel=RTOL)


def test_qdtw_antipodal_and_identical_quaternions():
    p = np.zeros((1, 3))
    q = np.array([[0.5, 0.5, 0.5, 0.5]])
    a = np.hstack([p, q])
    assert qdtw(a, np.hstack([p, -q])) == 0.0
    assert qdtw(a, a) == 0.0


@pytest.mark.parametrize("angle", [1e-9, 1e-4, 0.5, np.pi / 2, np.pi])
def test_qdtw_angle_is_accurate(angle):
    # one rotation of `angle` about a random axis: qdtw is the angle itself
    rng = np.random.default_rng(0)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    q0 = rng.normal(size=4)
    q0 /= np.linalg.norm(q0)
    dq = np.r_[np.cos(angle / 2), np.sin(angle / 2) * axis]
    w0, v0, w1, v1 = q0[0], q0[1:], dq[0], dq[1:]
    q1 = np.r_[w1 * w0 - v1 @ v0, w1 * v0 + w0 * v1 + np.cross(v1, v0)]
    a = np.r_[np.zeros(3), q0][None]
    b = np.r_[np.zeros(3), q1][None]
    assert qdtw(a, b) == pytest.approx(angle, rel=1e-7)


def _unit_rows(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


def _rotated(q, angles, rng):
    """``q`` (k, 4) rotated by ``angles`` about random axes, random sign."""
    axes = _unit_rows(rng.normal(size=(len(angles), 3)))
    dq = np.hstack([np.cos(angles / 2)[:, None],
                    np.sin(angles / 2)[:, None] * axes])
    w0, v0, w1, v1 = q[:, :1], q[:, 1:], dq[:, :1], dq[:, 1:]
    out = np.hstack([w1 * w0 - np.sum(v1 * v0, axis=1, keepdims=True),
                     w1 * v0 + w0 * v1 + np.cross(v1, v0)])
    return _unit_rows(out) * rng.choice([-1.0, 1.0], size=(len(angles), 1))


def test_orientation_term_is_the_squared_geodesic_angle():
    # the kernels' orientation term against the oracle's arctan2 of the
    # chords, at every scale of angle: random rotations, tiny angles and
    # angles near pi, each quaternion in either hemisphere
    from skpih._kernels.cost import pose_angle_sq

    rng = np.random.default_rng(11)
    k = 600
    q = _unit_rows(rng.normal(size=(3 * k, 4)))
    others = np.vstack([
        _unit_rows(rng.normal(size=(k, 4))),
        _rotated(q[k:2 * k], 10.0 ** rng.uniform(-9, 0, k), rng),
        _rotated(q[2 * k:], np.pi - 10.0 ** rng.uniform(-8, -1, k), rng),
    ])
    got = np.array([pose_angle_sq(*a, *b) for a, b in zip(q, others)])
    expected = np.array([oracle.quaternion_angle(a, b) ** 2
                         for a, b in zip(q, others)])
    np.testing.assert_allclose(got, expected, rtol=1e-14, atol=0)
    for a in q[:20]:
        assert pose_angle_sq(*a, *a) == 0.0 and pose_angle_sq(*a, *-a) == 0.0


@pytest.mark.parametrize("metric", ["dtw_per_axis", "qdtw"])
def test_cdist_other_metrics_match_pairwise(metric):
    rng = np.random.default_rng(2)
    X = [random_pose(rng, n) for n in (5, 12, 8, 1)]
    Y = [random_pose(rng, n) for n in (7, 3)]
    single = {"dtw_per_axis": lambda a, b: dtw_per_axis(a, b, radius=2),
              "qdtw": lambda a, b: qdtw(a, b, radius=2,
                                        orientation_weight=0.5)}[metric]
    expected = np.array([[single(a, b) for b in Y] for a in X])
    got = cdist_dtw(X, Y, metric=metric, radius=2, orientation_weight=0.5)
    np.testing.assert_allclose(got, expected, rtol=RTOL, atol=0)
    expected_sym = np.array([[single(a, b) for b in X] for a in X])
    np.testing.assert_allclose(
        cdist_dtw(X, metric=metric, radius=2, orientation_weight=0.5),
        expected_sym, rtol=RTOL, atol=1e-300)


# ---------------------------------------------------------------------------
# properties
# ---------------------------------------------------------------------------

# accepted values: magnitudes below MIN_ABS_VALUE (refused when a whole
# trajectory holds nothing larger) drawn as 0
_elements = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False).map(
    lambda x: 0.0 if abs(x) < MIN_ABS_VALUE else x)


@st.composite
def _pair(draw, equal=False):
    d = draw(st.sampled_from([1, 2, 3]))
    n = draw(st.integers(1, 25))
    m = n if equal else draw(st.integers(1, 25))
    a = draw(arrays(np.float64, (n, d), elements=_elements))
    b = draw(arrays(np.float64, (m, d), elements=_elements))
    return a, b


_window = st.one_of(st.none(), st.integers(0, 30),
                    st.floats(0.0, 1.0, allow_nan=False))


@settings(max_examples=60, deadline=None)
@given(_pair(), _window)
def test_dtw_properties(pair, window):
    a, b = pair
    d_ab = dtw(a, b, **band(window))
    assert d_ab >= 0
    assert d_ab == dtw(b, a, **band(window))
    assert dtw(a, a, **band(window)) == 0.0
    assert lb_keogh(a, b, **band(window)) <= d_ab
    per_axis = dtw_per_axis(a, b, **band(window))
    assert per_axis >= 0 and per_axis == dtw_per_axis(b, a, **band(window))
    assert dtw_per_axis(a, a, **band(window)) == 0.0


def test_input_dtypes_and_memory_layouts():
    rng = np.random.default_rng(12)
    a, b = rng.normal(size=(9, 3)), rng.normal(size=(40, 6))[::2, ::2]
    expected = ts_dtw(a, b)
    ro = a.copy()
    ro.flags.writeable = False
    assert not b.flags.c_contiguous
    for x in (a, ro, np.asfortranarray(a)):
        assert dtw(x, b) == pytest.approx(expected, rel=RTOL)
    ints = rng.integers(-5, 5, size=(7, 2))
    assert dtw(ints, ints[::-1]) == pytest.approx(
        ts_dtw(ints.astype(float), ints[::-1].astype(float)), rel=RTOL)
    f32 = a.astype(np.float32)
    assert dtw(f32, b) == pytest.approx(ts_dtw(f32.astype(float), b),
                                        rel=RTOL)
    np.testing.assert_allclose(cdist_dtw([ro, b]), cdist_dtw([a, b]),
                               rtol=0, atol=0)


@settings(max_examples=40, deadline=None)
@given(_pair(equal=True))
def test_dtw_window_zero_is_euclidean_and_an_upper_bound(pair):
    a, b = pair
    euclidean = np.sqrt(((a - b) ** 2).sum())
    assert dtw(a, b, window=0) == pytest.approx(euclidean, rel=1e-12)
    assert dtw(a, b) <= dtw(a, b, window=0)


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 20), st.integers(1, 20), st.integers(0, 2**32 - 1),
       st.booleans())
def test_qdtw_properties(n, m, seed, flip):
    rng = np.random.default_rng(seed)
    a, b = random_pose(rng, n), random_pose(rng, m)
    value = qdtw(a, b)
    assert value >= 0 and value == pytest.approx(qdtw(b, a), rel=1e-12)
    assert qdtw(a, a) == 0.0
    if flip:
        b = b.copy()
        b[:, 3:] *= -1
        assert qdtw(a, b) == pytest.approx(value, rel=1e-12)


def test_lb_keogh_equals_euclidean_for_window_zero():
    rng = np.random.default_rng(4)
    a, b = rng.normal(size=(30, 3)), rng.normal(size=(30, 3))
    assert lb_keogh(a, b, window=0) == dtw(a, b, window=0)
    assert lb_keogh(a, a) == 0.0


# ---------------------------------------------------------------------------
# parallel and distributed
# ---------------------------------------------------------------------------


def _parallel_data():
    rng = np.random.default_rng(9)
    X = [random_pose(rng, int(n)) for n in rng.integers(5, 40, size=13)]
    Y = [random_pose(rng, int(n)) for n in rng.integers(5, 40, size=5)]
    return X, Y


@pytest.mark.parametrize("metric", ["dtw", "dtw_per_axis", "qdtw"])
def test_n_jobs_equals_serial(metric):
    X, Y = _parallel_data()
    for B in (None, Y):
        serial = cdist_dtw(X, B, metric=metric, window=0.3)
        assert np.array_equal(
            cdist_dtw(X, B, metric=metric, window=0.3, n_jobs=2), serial)


@pytest.mark.parametrize("n_jobs", [None, 1])
def test_one_block_runs_without_joblib_dispatch(monkeypatch, n_jobs):
    """A single block of rows (one worker) is computed in the calling
    thread, without a ``joblib.Parallel``; more blocks use one."""
    from skpih._core import distances
    from skpih.metrics import nearest_prototypes

    X, Y = _parallel_data()
    threaded = cdist_dtw(X, Y, window=0.3, n_jobs=2)
    near = nearest_prototypes(X, Y, n_jobs=2)

    def refuse(*args, **kwargs):
        raise AssertionError("joblib.Parallel used for one block")

    monkeypatch.setattr(distances, "Parallel", refuse)
    assert np.array_equal(cdist_dtw(X, Y, window=0.3, n_jobs=n_jobs), threaded)
    assert all(np.array_equal(a, b) for a, b in zip(
        nearest_prototypes(X, Y, n_jobs=n_jobs), near))
    with pytest.raises(AssertionError, match="one block"):
        cdist_dtw(X, Y, window=0.3, n_jobs=2)


def test_dask_backend_equals_serial():
    distributed = pytest.importorskip("dask.distributed")
    X, Y = _parallel_data()
    serial = cdist_dtw(X, metric="qdtw"), cdist_dtw(X, Y, radius=2)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2,
                                  processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster):
        with joblib.parallel_backend("dask"):
            distributed_ = (cdist_dtw(X, metric="qdtw"),
                            cdist_dtw(X, Y, radius=2))
    assert np.array_equal(distributed_[0], serial[0])
    assert np.array_equal(distributed_[1], serial[1])


# ---------------------------------------------------------------------------
# bad input
# ---------------------------------------------------------------------------


def test_channel_mismatch():
    with pytest.raises(ValueError, match="a has 3 channels but b has 2"):
        dtw(np.zeros((4, 3)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="a has 3 channels but b has 2"):
        dtw_per_axis(np.zeros((4, 3)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="X has 3 channels but Y has 2"):
        cdist_dtw([np.zeros((4, 3))], [np.zeros((4, 2))])


@pytest.mark.parametrize("band, error, match", [
    ({"window": "3"}, TypeError, "window must be None or a fraction in"),
    ({"window": True}, TypeError, "window must be None or a fraction in"),
    ({"window": -1}, ValueError, r"window is a fraction .* in \[0, 1\], got -1"),
    ({"window": 1.5}, ValueError, r"in \[0, 1\], got 1.5"),
    ({"window": float("nan")}, ValueError, r"in \[0, 1\], got nan"),
    ({"window": 3}, ValueError, "for a band of 3 samples pass radius=3"),
    ({"radius": "3"}, TypeError, "radius must be None or an int number of"),
    ({"radius": True}, TypeError, "radius must be None or an int number of"),
    ({"radius": 1.5}, TypeError, "radius must be None or an int number of"),
    ({"radius": -1}, ValueError, "radius must be >= 0"),
    ({"window": 0.5, "radius": 2}, ValueError, "give one of them"),
])
def test_bad_band(band, error, match):
    a = np.zeros((5, 2))
    for func in (lambda: dtw(a, a, **band),
                 lambda: dtw_path(a, a, **band),
                 lambda: lb_keogh(a, a, **band),
                 lambda: cdist_dtw([a, a], **band)):
        with pytest.raises(error, match=match):
            func()


def test_int_windows_zero_and_one_are_the_fractions():
    rng = np.random.default_rng(13)
    a, b = rng.normal(size=(12, 2)), rng.normal(size=(17, 2))
    assert dtw(a, b, window=1) == dtw(a, b, window=1.0) == dtw(a, b)
    assert dtw(a, b, window=0) == dtw(a, b, window=0.0) == dtw(a, b, radius=0)
    # a fraction of the longer length, rounded up: 0.2 of 17 is 4 samples
    assert dtw(a, b, window=0.2) == dtw(a, b, radius=4)


def test_bad_metric_and_weight():
    X = [np.zeros((3, 7))]
    with pytest.raises(ValueError, match="metric must be one of"):
        cdist_dtw(X, metric="euclidean")
    with pytest.raises(ValueError, match="orientation_weight must be"):
        cdist_dtw(X, metric="qdtw", orientation_weight=-1.0)
    with pytest.raises(TypeError, match="orientation_weight must be a real"):
        qdtw(X[0], X[0], orientation_weight="1")


def test_empty_and_nan_inside():
    with pytest.raises(ValueError, match="a is empty"):
        dtw([], [1.0, 2.0])
    with pytest.raises(ValueError, match="b has NaN or inf at sample 1"):
        dtw([1.0, 2.0], [1.0, np.nan, 2.0])
    with pytest.raises(ValueError, match="X is empty"):
        cdist_dtw([])
    with pytest.raises(ValueError, match=r"Y\[1\] has NaN or inf"):
        cdist_dtw([[1.0]], [[1.0], [np.inf, 1.0]])


def test_qdtw_needs_poses():
    with pytest.raises(ValueError, match="qdtw needs pose trajectories"):
        qdtw(np.zeros((3, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="metric='qdtw' needs pose"):
        cdist_dtw([np.zeros((3, 3))], metric="qdtw")
    with pytest.raises(ValueError, match="zero-norm quaternion"):
        qdtw(np.zeros((3, 7)), np.zeros((3, 7)))
