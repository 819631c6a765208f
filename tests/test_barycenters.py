"""Barycenters: the arithmetic mean trajectory and DBA.

Reference values come from tslearn (DBA, DTW), scipy (rotation means) and the
RBF resampling of :mod:`skpih.rbf`, never from the code under test.
"""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from packaging.version import Version
from scipy.spatial.transform import Rotation

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # tslearn warns about a missing h5py
    import tslearn
    from tslearn.barycenters import dtw_barycenter_averaging
    from tslearn.metrics import GLOBAL_CONSTRAINT_CODE
    from tslearn.metrics import dtw as tslearn_dtw
    from tslearn.utils import to_time_series_dataset

from skpih._core.averaging import dba_core
from skpih._core.rbf import resample
from skpih._kernels.cost import DEPENDENT, POSE
from skpih._kernels.dba import accumulate_barycenter, accumulate_pose_barycenter
from skpih._kernels.paths import align_all, aligned_path
from skpih._utils.params import check_window
from skpih.barycenters import dba, mean_trajectory

import _oracles as oracle  # tests/ is on sys.path
from _data import band, curved_pose, walk


def _tslearn_cost(barycenter, X, radius=None):
    params = {} if radius is None else {
        "global_constraint": "sakoe_chiba", "sakoe_chiba_radius": radius}
    return sum(tslearn_dtw(barycenter, x, **params) ** 2 for x in X)


# ---------------------------------------------------------------------------
# DBA against tslearn
# ---------------------------------------------------------------------------


def _tslearn_dba_band(radius):
    """``metric_params`` of tslearn's DBA for a Sakoe-Chiba radius (None:
    no band). Before 0.11 its DBA passed them to its numba kernel as they
    were (the constraint's code); 0.11 converts the name itself."""
    if radius is None:
        return None
    new = Version(tslearn.__version__) >= Version("0.11")
    return {"global_constraint": "sakoe_chiba" if new
            else GLOBAL_CONSTRAINT_CODE["sakoe_chiba"],
            "sakoe_chiba_radius": radius}


@pytest.mark.parametrize("radius", [None, 4])
@pytest.mark.parametrize("d", [1, 3])
def test_dba_core_matches_tslearn(radius, d):
    rng = np.random.default_rng(d)
    # shorter and longer than the initial barycenter (38): both orientations
    # of the alignment sweep
    X = [walk(rng, n, d) for n in (30, 41, 36, 45, 12, 60)]
    init = walk(rng, 38, d)
    metric_params = _tslearn_dba_band(radius)
    expected = dtw_barycenter_averaging(
        to_time_series_dataset(X), init_barycenter=init, max_iter=6, tol=0.0,
        metric_params=metric_params,
    )
    barycenter, costs = dba_core(X, init, max_iter=6, tol=0.0,
                                  radius=-1 if radius is None else radius)
    np.testing.assert_allclose(barycenter, expected, atol=1e-6, rtol=0)
    assert len(costs) == 7
    np.testing.assert_allclose(costs[0], _tslearn_cost(init, X, radius),
                               rtol=1e-10)
    np.testing.assert_allclose(costs[-1], _tslearn_cost(expected, X, radius),
                               rtol=1e-10)


def _align(barycenter, X, radii, kind=DEPENDENT, weight=0.0, paths=None,
           n_steps=None):
    """Run the DBA step kernel.

    Returns ``(costs, paths, n_steps, offsets, n_cells)``.
    """
    offsets = np.cumsum([0] + [len(x) for x in X]).astype(np.int64)
    if paths is None:
        paths = np.empty((len(X), len(barycenter) + max(map(len, X)) - 1, 2),
                         dtype=np.int64)
        n_steps = np.zeros(len(X), dtype=np.int64)
    costs = np.empty(len(X))
    n_cells = align_all(barycenter, np.concatenate(X), offsets, radii, kind,
                         weight, paths, n_steps, np.full(len(X), np.inf),
                         costs)
    return costs, paths, n_steps, offsets, n_cells


def _series(rng, n, d, ties):
    if ties:  # small integers: many cells have several best predecessors
        return rng.integers(0, 3, size=(n, d)).astype(float)
    return rng.normal(size=(n, d))


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n_traj=st.integers(1, 5),
    d=st.integers(1, 4),
    window=st.sampled_from([None, 0, 1, 3, 0.2]),
    ties=st.booleans(),
)
def test_dba_step_kernel_equals_the_pairwise_dtw_kernels(seed, n_traj, d,
                                                         window, ties):
    """Costs and paths of a DBA step are those of the metrics' kernels.

    With ``ties`` the samples are small integers, so that the paths must
    break ties as tslearn does (diagonal, then up, then left). The
    barycenter is sometimes longer and sometimes shorter than a trajectory
    (the sweep then runs transposed).
    """
    rng = np.random.default_rng(seed)
    barycenter = _series(rng, int(rng.integers(1, 25)), d, ties)
    X = [_series(rng, int(rng.integers(1, 25)), d, ties)
         for _ in range(n_traj)]
    radii = np.array([check_window(window, len(barycenter), len(x))
                      for x in X], dtype=np.int64)
    expected_sums = np.zeros((len(barycenter), d))
    expected_counts = np.zeros(len(barycenter))
    expected_costs = np.zeros(n_traj)
    for k, x in enumerate(X):
        acc = oracle.acc_cost(barycenter, x, radii[k])
        expected_costs[k] = acc[-1, -1]
        for i, j in oracle.backtrack(acc):
            expected_sums[i] += x[j]
            expected_counts[i] += 1
    costs, paths, n_steps, offsets, _ = _align(barycenter, X, radii)
    sums, counts = accumulate_barycenter(barycenter, np.concatenate(X), offsets,
                                   paths, n_steps)
    np.testing.assert_array_equal(costs, expected_costs)
    np.testing.assert_array_equal(counts, expected_counts)
    np.testing.assert_allclose(sums, expected_sums, rtol=1e-12, atol=1e-12)


@settings(max_examples=80, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    d=st.integers(1, 3),
    window=st.sampled_from([None, 0, 2, 0.2]),
    ties=st.booleans(),
    shift=st.sampled_from([0.0, 0.01, 0.3, 3.0]),
)
def test_pruning_by_the_previous_paths_changes_nothing(seed, d, window, ties,
                                                       shift):
    """Bounded by the paths to a previous barycenter, costs and paths are
    exactly those of unpruned alignments (PrunedDTW is exact), in one sweep
    over at most the cells of an unpruned one (the bound is valid, so the
    sweep without it never runs)."""
    rng = np.random.default_rng(seed)
    n_b = int(rng.integers(1, 30))
    previous = _series(rng, n_b, d, ties)
    barycenter = previous + shift * rng.normal(size=previous.shape)
    if ties:
        barycenter = np.round(barycenter)
    X = [_series(rng, int(rng.integers(1, 30)), d, ties) for _ in range(4)]
    radii = np.array([check_window(window, n_b, len(x)) for x in X],
                     dtype=np.int64)
    _, paths, n_steps, _, _ = _align(previous, X, radii)
    pruned = _align(barycenter, X, radii, paths=paths, n_steps=n_steps)
    fresh = _align(barycenter, X, radii)
    np.testing.assert_array_equal(pruned[0], fresh[0])
    np.testing.assert_array_equal(pruned[2], fresh[2])
    assert pruned[4] <= fresh[4]
    for k in range(len(X)):
        np.testing.assert_array_equal(pruned[1][k, :pruned[2][k]],
                                      fresh[1][k, :fresh[2][k]])


@pytest.mark.parametrize("factor", [0.0, 0.5, 0.999999])
def test_a_bound_below_the_optimum_still_gives_the_optimum(factor):
    rng = np.random.default_rng(3)
    a, b = walk(rng, 40), walk(rng, 55)
    codes = np.empty(94 * 40, dtype=np.int8)
    path = np.empty((94, 2), dtype=np.int64)
    cost, n_steps, n_cells = aligned_path(a, b, -1, DEPENDENT, 0.0, codes,
                                           path, np.inf)
    assert n_cells == 40 * 55
    expected = path[:n_steps].copy()
    bounded, n_bounded, _ = aligned_path(a, b, -1, DEPENDENT, 0.0, codes,
                                          path, factor * cost)
    assert bounded == cost == oracle.acc_cost(a, b, -1)[-1, -1]
    np.testing.assert_array_equal(path[:n_bounded], expected)


def test_a_tight_bound_prunes_most_cells():
    """The bound of the optimal path itself leaves a band around it."""
    rng = np.random.default_rng(4)
    t = np.linspace(0.0, 1.0, 200)[:, None]
    a = np.hstack([np.sin(6 * t), np.cos(6 * t), t])
    b = np.hstack([np.sin(6 * t ** 1.3), np.cos(6 * t ** 1.3), t ** 1.3])
    b += 0.01 * rng.normal(size=b.shape)
    codes = np.empty(399 * 200, dtype=np.int8)
    path = np.empty((399, 2), dtype=np.int64)
    cost, n_steps, _ = aligned_path(a, b, -1, DEPENDENT, 0.0, codes, path,
                                     np.inf)
    expected = path[:n_steps].copy()
    bounded, n_bounded, n_cells = aligned_path(
        a, b, -1, DEPENDENT, 0.0, codes, path, cost * (1 + 1e-9))
    assert bounded == cost
    np.testing.assert_array_equal(path[:n_bounded], expected)
    assert n_cells < 0.5 * 200 * 200


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 30),
    m=st.integers(1, 30),
    window=st.sampled_from([None, 0, 2, 0.3]),
)
def test_aligned_path_is_tslearns_path_under_ties(seed, n, m, window):
    """The path of a pair of integer-valued series (many ties) is tslearn's."""
    from tslearn.metrics import dtw_path

    rng = np.random.default_rng(seed)
    a, b = _series(rng, n, 2, ties=True), _series(rng, m, 2, ties=True)
    radius = check_window(window, n, m)
    params = {} if radius < 0 else {
        "global_constraint": "sakoe_chiba", "sakoe_chiba_radius": radius}
    expected_path, expected_distance = dtw_path(a, b, **params)
    codes = np.empty((n + m - 1) * min(n, m), dtype=np.int8)
    path = np.empty((n + m - 1, 2), dtype=np.int64)
    cost, n_steps, _ = aligned_path(a, b, radius, DEPENDENT, 0.0, codes,
                                     path, np.inf)
    assert path[:n_steps][::-1].tolist() == [list(p) for p in expected_path]
    np.testing.assert_allclose(np.sqrt(cost), expected_distance, rtol=1e-12)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), window=st.sampled_from([None, 0, 3]),
       pruned=st.booleans())
def test_qdba_step_paths_are_the_qdtw_kernels_paths(seed, window, pruned):
    """The QDTW step aligns along the optimal QDTW paths (the reference's)."""
    rng = np.random.default_rng(seed)
    barycenter = curved_pose(rng, int(rng.integers(2, 20)))
    X = [curved_pose(rng, int(rng.integers(2, 20))) for _ in range(3)]
    radii = np.array([check_window(window, len(barycenter), len(x))
                      for x in X], dtype=np.int64)
    expected_sums = np.zeros((len(barycenter), 3))
    expected_costs = []
    expected_sets = [[] for _ in barycenter]
    for k, x in enumerate(X):
        acc = oracle.acc_cost_pose(barycenter, x, radii[k], 0.7)
        expected_costs.append(acc[-1, -1])
        for i, j in oracle.backtrack(acc):
            expected_sums[i] += x[j, :3]
            expected_sets[i].append(x[j, 3:])
    paths = n_steps = None
    if pruned:  # bounded by the paths to another barycenter
        previous = barycenter.copy()
        previous[:, :3] += 0.05 * rng.normal(size=(len(barycenter), 3))
        _, paths, n_steps, _, _ = _align(previous, X, radii, POSE, 0.7)
    costs, paths, n_steps, offsets, _ = _align(barycenter, X, radii, POSE,
                                               0.7, paths, n_steps)
    sums, quaternions, weights = accumulate_pose_barycenter(
        len(barycenter), np.concatenate(X), offsets, paths, n_steps)
    # the reference angle comes from numpy's arctan2, the kernels' from
    # their own arctan: equal to rounding
    np.testing.assert_allclose(costs, expected_costs, rtol=1e-12)
    np.testing.assert_allclose(sums, expected_sums, rtol=1e-12, atol=1e-12)
    for i, aligned in enumerate(expected_sets):
        used = weights[i] > 0
        np.testing.assert_array_equal(quaternions[i][used], aligned)


@pytest.mark.parametrize("window", [None, 3])
@pytest.mark.parametrize("scale", [1.0, 0.0])
def test_first_alignment_bounds_change_nothing(window, scale):
    """Bounds of the first alignments (the medoid's costs, or a bound that
    is too low) give the DBA of no bounds."""
    rng = np.random.default_rng(11)
    X = [walk(rng, n, 3) for n in (30, 41, 36, 45)]
    radius = -1 if window is None else window
    init = X[1]
    costs = [oracle.acc_cost(init, x, radius)[-1, -1] for x in X]
    expected = dba_core(X, init, max_iter=5, tol=0.0, radius=radius)
    bounded = dba_core(X, init, max_iter=5, tol=0.0, radius=radius,
                        bounds=scale * np.array(costs))
    np.testing.assert_array_equal(bounded[0], expected[0])
    assert bounded[1] == expected[1]


def test_dba_before_normalisation_is_tslearn_then_rbf():
    rng = np.random.default_rng(7)
    X = [walk(rng, n, 2) for n in (25, 33, 29)]
    init = X[1]
    expected = dtw_barycenter_averaging(
        to_time_series_dataset(X), init_barycenter=init, max_iter=4, tol=0.0)
    result = dba(X, init=1, max_iter=4, tol=0.0, n_kernels=12, n_waypoints=40)
    np.testing.assert_allclose(
        result, resample(expected, 12, 40, "time", "generic"), atol=1e-6)


def test_medoid_init_is_the_smallest_sum_of_squared_dtw():
    rng = np.random.default_rng(3)
    X = [walk(rng, n) for n in (20, 26, 23, 30, 21)]
    sums = [_tslearn_cost(x, X) for x in X]
    _, costs = dba(X, max_iter=1, return_cost=True)
    np.testing.assert_allclose(costs[0], min(sums), rtol=1e-10)


def test_random_init_is_deterministic_under_random_state():
    rng = np.random.default_rng(4)
    X = [walk(rng, n) for n in (20, 26, 23, 30, 21)]
    a = dba(X, init="random", random_state=5, n_kernels=8, n_waypoints=20)
    b = dba(X, init="random", random_state=5, n_kernels=8, n_waypoints=20)
    np.testing.assert_array_equal(a, b)


def test_init_array_of_another_length():
    rng = np.random.default_rng(5)
    X = [walk(rng, n) for n in (20, 26, 23)]
    init = walk(rng, 11)
    expected = dtw_barycenter_averaging(
        to_time_series_dataset(X), init_barycenter=init, max_iter=3, tol=0.0)
    result = dba(X, init=init, max_iter=3, tol=0.0, n_kernels=11,
                 n_waypoints=11)
    np.testing.assert_allclose(
        result, resample(expected, 11, 11, "time", "position"), atol=1e-6)


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n_traj=st.integers(1, 5),
    d=st.integers(1, 3),
    window=st.sampled_from([None, 0, 2, 0.3]),
)
def test_cost_never_increases(seed, n_traj, d, window):
    rng = np.random.default_rng(seed)
    X = [walk(rng, int(rng.integers(2, 20)), d) for _ in range(n_traj)]
    _, costs = dba(X, init="random", random_state=seed % 1000, **band(window),
                   max_iter=15, tol=0.0, n_kernels=4, n_waypoints=10,
                   return_cost=True)
    # with tol=0, iterations end early only on a rejected (cost-increasing)
    # update or a perfect fit: exact DBA must do all of them
    assert len(costs) == 16 or costs[-1] == 0.0
    assert np.all(np.diff(costs) <= 0.0)


def test_tol_stops_when_the_relative_decrease_is_small():
    rng = np.random.default_rng(6)
    X = [walk(rng, n) for n in (40, 46, 43, 50)]
    _, costs = dba(X, max_iter=50, tol=1e-3, return_cost=True)
    decreases = -np.diff(costs) / np.array(costs[:-1])
    assert len(costs) < 51
    assert decreases[-1] < 1e-3
    assert np.all(decreases[:-1] >= 1e-3)


# ---------------------------------------------------------------------------
# DBA: behaviour
# ---------------------------------------------------------------------------


def test_dba_of_one_trajectory_is_its_resampling():
    rng = np.random.default_rng(8)
    x = walk(rng, 37, 2)
    np.testing.assert_allclose(
        dba([x], n_kernels=10, n_waypoints=30),
        resample(x, 10, 30, "time", "generic"), atol=1e-12)


@pytest.mark.parametrize("orientation", ["markley", "qdtw"])
@pytest.mark.parametrize("parametrization", ["time", "arc_length"])
def test_dba_of_one_pose_is_its_resampling(orientation, parametrization):
    rng = np.random.default_rng(9)
    x = curved_pose(rng, 45)
    np.testing.assert_allclose(
        dba([x], orientation=orientation, parametrization=parametrization,
            n_kernels=10, n_waypoints=30),
        resample(x, 10, 30, parametrization, "pose"), atol=1e-10)


def test_dba_recovers_a_time_shifted_bump_that_the_mean_smears():
    t = np.linspace(0.0, 1.0, 200)

    def bump(centre, s=t):
        return np.exp(-(((s - centre) / 0.06) ** 2))

    X = [bump(0.35), bump(0.65)]
    truth = bump(0.5, np.linspace(0.0, 1.0, 150))[:, None]
    kwargs = dict(n_kernels=60, n_waypoints=150)
    barycenter = dba(X, **kwargs)
    mean = mean_trajectory(X, **kwargs)

    def error(candidate):  # shape error, insensitive to timing
        return tslearn_dtw(candidate, truth) / np.linalg.norm(truth)

    def peak_error(candidate):
        return abs(candidate.max() - truth.max()) / truth.max()

    assert error(barycenter) < 0.25 * error(mean)
    assert peak_error(barycenter) < 0.05
    assert peak_error(mean) > 0.4


@pytest.mark.parametrize("orientation", ["markley", "qdtw"])
def test_dba_pose_quaternions_are_unit_and_continuous(orientation):
    rng = np.random.default_rng(10)
    X = [curved_pose(rng, n) for n in (40, 52, 47)]
    result = dba(X, orientation=orientation, n_kernels=10, n_waypoints=25)
    q = result[:, 3:]
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) >= 0)


def test_markley_dba_orientation_is_the_mean_trajectory_orientation():
    rng = np.random.default_rng(11)
    X = [curved_pose(rng, n) for n in (40, 52, 47)]
    kwargs = dict(n_kernels=10, n_waypoints=25)
    np.testing.assert_allclose(dba(X, **kwargs)[:, 3:],
                               mean_trajectory(X, **kwargs)[:, 3:], atol=1e-12)


def test_markley_dba_positions_are_dba_of_the_positions():
    rng = np.random.default_rng(12)
    X = [curved_pose(rng, n) for n in (40, 52, 47)]
    kwargs = dict(n_kernels=10, n_waypoints=25, max_iter=5)
    np.testing.assert_allclose(dba(X, **kwargs)[:, :3],
                               dba([x[:, :3] for x in X], **kwargs),
                               atol=1e-12)


def test_qdtw_without_orientation_weight_aligns_positions_only():
    rng = np.random.default_rng(13)
    X = [curved_pose(rng, n) for n in (40, 52, 47)]
    kwargs = dict(n_kernels=10, n_waypoints=25, max_iter=5, tol=0.0)
    np.testing.assert_allclose(
        dba(X, orientation="qdtw", orientation_weight=0.0, **kwargs)[:, :3],
        dba(X, orientation="markley", **kwargs)[:, :3], atol=1e-10)


def test_qdtw_dba_keeps_only_improving_updates():
    rng = np.random.default_rng(14)
    X = [curved_pose(rng, n) for n in (30, 42, 37, 35)]
    _, costs = dba(X, orientation="qdtw", orientation_weight=2.0, max_iter=10,
                   tol=0.0, n_kernels=8, n_waypoints=20, return_cost=True)
    assert len(costs) > 2
    assert np.all(np.diff(costs) <= 0.0)
    assert costs[-1] < 0.7 * costs[0]


@pytest.mark.parametrize("orientation", ["markley", "qdtw"])
def test_dba_is_invariant_to_quaternion_sign_flips(orientation):
    rng = np.random.default_rng(15)
    X = [curved_pose(rng, n) for n in (40, 52, 47)]
    flipped = [x.copy() for x in X]
    flipped[0][:, 3:] *= -1
    flipped[2][20:, 3:] *= -1  # a jump in sign: validation makes it continuous
    kwargs = dict(orientation=orientation, n_kernels=10, n_waypoints=25)
    np.testing.assert_allclose(dba(flipped, **kwargs), dba(X, **kwargs),
                               atol=1e-12)


def test_dba_quaternion_order():
    rng = np.random.default_rng(16)
    X = [curved_pose(rng, n) for n in (30, 34)]
    xyzw = [x[:, [0, 1, 2, 4, 5, 6, 3]] for x in X]
    kwargs = dict(n_kernels=8, n_waypoints=20)
    np.testing.assert_allclose(
        dba(xyzw, quaternion_order="xyzw", **kwargs),
        dba(X, **kwargs)[:, [0, 1, 2, 4, 5, 6, 3]], atol=1e-12)


# ---------------------------------------------------------------------------
# mean trajectory
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("parametrization", ["time", "arc_length"])
def test_mean_of_identical_trajectories_is_the_resampling(parametrization):
    rng = np.random.default_rng(17)
    pose = curved_pose(rng, 33)
    np.testing.assert_allclose(
        mean_trajectory([pose] * 4, n_kernels=9, n_waypoints=21,
                        parametrization=parametrization),
        resample(pose, 9, 21, parametrization, "pose"), atol=1e-12)
    series = walk(rng, 33, 4)
    np.testing.assert_allclose(
        mean_trajectory([series] * 3, n_kernels=9, n_waypoints=21,
                        parametrization=parametrization),
        resample(series, 9, 21, parametrization, "generic"), atol=1e-12)


def test_mean_trajectory_matches_numpy_and_scipy_per_waypoint():
    rng = np.random.default_rng(18)
    X = [curved_pose(rng, n) for n in (30, 44, 38, 51)]
    result = mean_trajectory(X, n_kernels=8, n_waypoints=15)
    resampled = np.stack([resample(x, 8, 15, "time", "pose") for x in X])
    np.testing.assert_allclose(result[:, :3], resampled[:, :, :3].mean(axis=0),
                               atol=1e-12)
    for w in range(15):
        expected = Rotation.from_quat(resampled[:, w, 3:],
                                      scalar_first=True).mean()
        assert Rotation.from_quat(result[w, 3:], scalar_first=True).approx_equal(
            expected, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(result[:, 3:], axis=1), 1.0,
                               atol=1e-12)


def test_mean_trajectory_is_invariant_to_quaternion_sign_flips():
    rng = np.random.default_rng(19)
    X = [curved_pose(rng, n) for n in (30, 44, 38)]
    flipped = [x.copy() for x in X]
    flipped[0][:, 3:] *= -1
    np.testing.assert_allclose(mean_trajectory(flipped), mean_trajectory(X),
                               atol=1e-12)


def test_mean_trajectory_accepts_nan_padded_arrays():
    rng = np.random.default_rng(20)
    X = [walk(rng, n) for n in (20, 27)]
    padded = to_time_series_dataset(X)
    np.testing.assert_allclose(mean_trajectory(padded, n_waypoints=12),
                               mean_trajectory(X, n_waypoints=12), atol=1e-12)


# ---------------------------------------------------------------------------
# errors
# ---------------------------------------------------------------------------


@pytest.fixture
def walks():
    rng = np.random.default_rng(21)
    return [walk(rng, n) for n in (12, 15, 14)]


@pytest.mark.parametrize("init", [3, -1])
def test_bad_init_index(walks, init):
    with pytest.raises(ValueError, match="init"):
        dba(walks, init=init)


@pytest.mark.parametrize("init", ["first", True, None])
def test_bad_init_value(walks, init):
    with pytest.raises((ValueError, TypeError), match="init"):
        dba(walks, init=init)


def test_init_array_with_wrong_channel_count(walks):
    with pytest.raises(ValueError, match="init has 2 channels"):
        dba(walks, init=np.zeros((5, 2)))


def test_init_array_with_nan(walks):
    with pytest.raises(ValueError, match="init"):
        dba(walks, init=np.array([[0.0, 1.0, np.nan], [1.0, 1.0, 1.0]]))


def test_bad_orientation(walks):
    with pytest.raises(ValueError, match="orientation"):
        dba(walks, orientation="slerp")


def test_qdtw_needs_poses(walks):
    with pytest.raises(ValueError, match="orientation='qdtw'.*'position'"):
        dba(walks, orientation="qdtw")


@pytest.mark.parametrize("function", [dba, mean_trajectory])
def test_empty_set(function):
    with pytest.raises(ValueError, match="X is empty"):
        function([])


@pytest.mark.parametrize("max_iter", [0, -2, 1.5, "10"])
def test_bad_max_iter(walks, max_iter):
    with pytest.raises((ValueError, TypeError), match="max_iter"):
        dba(walks, max_iter=max_iter)


@pytest.mark.parametrize("tol", [-1e-3, "small"])
def test_bad_tol(walks, tol):
    with pytest.raises((ValueError, TypeError), match="tol"):
        dba(walks, tol=tol)


@pytest.mark.parametrize("window", [-1, 1.5, "wide"])
def test_bad_window(walks, window):
    with pytest.raises((ValueError, TypeError), match="window"):
        dba(walks, window=window)


@pytest.mark.parametrize("param, value", [
    ("n_kernels", 0), ("n_waypoints", 0), ("parametrization", "space"),
    ("layout", "quaternion"), ("quaternion_order", "zyxw"),
])
@pytest.mark.parametrize("function", [dba, mean_trajectory])
def test_bad_resampling_parameters(walks, function, param, value):
    with pytest.raises(ValueError, match=param):
        function(walks, **{param: value})


def test_bad_trajectory_is_named(walks):
    walks[1][3, 0] = np.inf
    with pytest.raises(ValueError, match=r"X\[1\]"):
        dba(walks)


# ---------------------------------------------------------------------------
# resampling off: n_kernels=None, n_waypoints=None
# ---------------------------------------------------------------------------

OFF = dict(n_kernels=None, n_waypoints=None)


def _tslearn_medoid(X, radius=None):
    """Index of the smallest sum of squared DTW distances, by tslearn."""
    sums = [_tslearn_cost(x, X, radius) for x in X]
    return int(np.argmin(sums))


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), d=st.sampled_from([1, 2, 5]),
       radius=st.sampled_from([None, 3]), max_iter=st.sampled_from([1, 5, 30]))
def test_dba_without_resampling_from_the_medoid_is_tslearns_dba(seed, d, radius,
                                                                max_iter):
    rng = np.random.default_rng(seed)
    X = [walk(rng, int(n), d) for n in rng.integers(15, 40, size=5)]
    medoid = _tslearn_medoid(X, radius)
    params = _tslearn_dba_band(radius) or {}
    expected = dtw_barycenter_averaging(
        to_time_series_dataset(X), init_barycenter=X[medoid], max_iter=max_iter,
        tol=0.0, metric_params=params)
    result = dba(X, max_iter=max_iter, tol=0.0, radius=radius, **OFF)
    assert result.shape == X[medoid].shape  # the initial barycenter's length
    np.testing.assert_allclose(result, expected, rtol=1e-12, atol=1e-12)


def test_dba_without_resampling_keeps_the_length_of_an_init_array():
    rng = np.random.default_rng(11)
    X = [walk(rng, n, 2) for n in (30, 34, 27)]
    init = walk(rng, 45, 2)
    expected = dtw_barycenter_averaging(to_time_series_dataset(X),
                                        init_barycenter=init, max_iter=6, tol=0.0)
    result = dba(X, init=init, max_iter=6, tol=0.0, **OFF)
    assert result.shape == (45, 2)
    np.testing.assert_allclose(result, expected, rtol=1e-12, atol=1e-12)


def test_markley_dba_without_resampling_averages_the_aligned_quaternions():
    """Positions: tslearn's DBA of the positions. Quaternions: at each
    barycenter sample, scipy's mean of the rotations that tslearn's path of
    the positions aligns to it."""
    from tslearn.metrics import dtw_path

    rng = np.random.default_rng(12)
    X = [curved_pose(rng, n) for n in (26, 31, 22, 28)]
    positions = [x[:, :3] for x in X]
    medoid = _tslearn_medoid(positions)
    expected = dtw_barycenter_averaging(to_time_series_dataset(positions),
                                        init_barycenter=positions[medoid],
                                        max_iter=30, tol=0.0)
    result = dba(X, max_iter=30, tol=0.0, **OFF)
    np.testing.assert_allclose(result[:, :3], expected, rtol=1e-12, atol=1e-12)
    aligned = [[] for _ in range(len(expected))]
    for x in X:
        path, _ = dtw_path(expected, x[:, :3])
        for i, j in path:
            aligned[i].append(x[j, 3:])
    for i, quaternions in enumerate(aligned):
        mean = Rotation.from_quat(np.array(quaternions), scalar_first=True).mean()
        got = Rotation.from_quat(result[i, 3:], scalar_first=True)
        assert (mean.inv() * got).magnitude() < 1e-9
    q = result[:, 3:]
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, rtol=1e-14)
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) >= 0)  # continuous


def test_qdtw_dba_without_resampling_has_the_medoid_length():
    rng = np.random.default_rng(13)
    X = [curved_pose(rng, n) for n in (26, 31, 22)]
    result, costs = dba(X, orientation="qdtw", return_cost=True, **OFF)
    assert result.shape[1] == 7 and result.shape[0] in {len(x) for x in X}
    np.testing.assert_allclose(np.linalg.norm(result[:, 3:], axis=1), 1.0, rtol=1e-14)
    assert costs[-1] <= costs[0]


def test_mean_without_resampling_is_the_sample_by_sample_mean():
    rng = np.random.default_rng(14)
    X = [walk(rng, 20, 3) for _ in range(4)]
    np.testing.assert_allclose(mean_trajectory(X, **OFF), np.mean(X, axis=0),
                               rtol=1e-15)
    poses = [curved_pose(rng, 15) for _ in range(5)]
    mean = mean_trajectory(poses, **OFF)
    np.testing.assert_allclose(mean[:, :3], np.mean([p[:, :3] for p in poses], axis=0),
                               rtol=1e-15)
    for i in range(15):
        expected = Rotation.from_quat(np.array([p[i, 3:] for p in poses]),
                                      scalar_first=True).mean()
        got = Rotation.from_quat(mean[i, 3:], scalar_first=True)
        assert (expected.inv() * got).magnitude() < 1e-9


def test_mean_without_resampling_refuses_different_lengths():
    rng = np.random.default_rng(15)
    X = [walk(rng, 20), walk(rng, 20), walk(rng, 17)]
    with pytest.raises(ValueError, match=r"X\[0\] has 20 samples, X\[2\] has 17"):
        mean_trajectory(X, **OFF)


@pytest.mark.parametrize("off", [dict(n_kernels=None), dict(n_waypoints=None)])
@pytest.mark.parametrize("function", [dba, mean_trajectory])
def test_resampling_is_turned_off_by_both_parameters_together(walks, function, off):
    with pytest.raises(ValueError, match="n_kernels and n_waypoints turn RBF "
                                         "resampling off together"):
        function(walks, **off)
