"""RBF path encoding: closed forms, exactness, edge cases, bad input."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from skpih import quaternion as Q
from skpih._utils.validation import check_trajectory
from skpih._core.rbf import (
    decode,
    encode,
    grid_basis,
    kernel_matrix,
    path_parameter,
    resample,
)
from skpih.rbf import rbf_decode, rbf_encode


def referencekernel_matrix(s, n_kernels):
    """Normalised Gaussian kernels written out from their definition."""
    c = np.linspace(0.0, 1.0, n_kernels)
    sigma2 = (0.75 * (c[1] - c[0])) ** 2
    g = np.exp(-((np.asarray(s)[:, None] - c[None, :]) ** 2) / (2 * sigma2))
    return g / g.sum(axis=1, keepdims=True)


def smooth_curve(n, d=3, seed=0):
    t = np.linspace(0.0, 1.0, n)
    rng = np.random.default_rng(seed)
    a, f, p = rng.uniform(0.5, 2, d), rng.uniform(0.5, 2, d), rng.uniform(0, 6, d)
    return a * np.sin(2 * np.pi * f * t[:, None] + p)


def pose_trajectory(n, seed=0):
    """Smooth positions and a smoothly rotating unit quaternion (scalar first)."""
    t = np.linspace(0.0, 1.0, n)
    rotvec = np.column_stack([0.5 * t, np.sin(2 * t), 0.3 * t**2])
    q = Rotation.from_rotvec(rotvec).as_quat(scalar_first=True)
    return np.hstack([smooth_curve(n, 3, seed), q])


# -- basis -------------------------------------------------------------------


@pytest.mark.parametrize("n_kernels", [2, 5, 25, 60])
def test_basis_matches_its_definition(n_kernels):
    s = np.random.default_rng(0).uniform(0, 1, 40)
    np.testing.assert_allclose(
        kernel_matrix(s, n_kernels), referencekernel_matrix(s, n_kernels), rtol=1e-12, atol=1e-300
    )
    np.testing.assert_allclose(kernel_matrix(s, n_kernels).sum(axis=1), 1.0, rtol=1e-14)


def test_basis_never_underflows_with_many_kernels():
    b = kernel_matrix(np.linspace(0, 1, 1000), 400)
    assert np.isfinite(b).all()
    np.testing.assert_allclose(b.sum(axis=1), 1.0, rtol=1e-14)


def test_single_kernel_is_constant():
    np.testing.assert_array_equal(kernel_matrix(np.linspace(0, 1, 5), 1), np.ones((5, 1)))


def test_decode_basis_is_cached_and_read_only():
    b = grid_basis(25, 150)
    assert b is grid_basis(25, 150)
    assert not b.flags.writeable
    np.testing.assert_allclose(b, referencekernel_matrix(np.linspace(0, 1, 150), 25))


# -- path parameter --------------------------------------------------------


def test_time_parameter_is_normalised_index():
    traj = smooth_curve(7)
    np.testing.assert_allclose(
        path_parameter(traj, "time", "position"), np.arange(7) / 6, rtol=0, atol=1e-15
    )


@pytest.mark.parametrize("layout", ["pose", "position", "generic"])
def test_arc_length_parameter(layout):
    traj = pose_trajectory(50) if layout == "pose" else smooth_curve(50, 3)
    channels = traj[:, :3] if layout != "generic" else traj
    steps = [np.linalg.norm(channels[i + 1] - channels[i]) for i in range(49)]
    expected = np.concatenate([[0.0], np.cumsum(steps)]) / np.sum(steps)
    s = path_parameter(traj, "arc_length", layout)
    np.testing.assert_allclose(s, expected, rtol=1e-12)
    assert s[0] == 0.0 and s[-1] == 1.0


def test_arc_length_of_pose_ignores_orientation():
    traj = pose_trajectory(30)
    generic = path_parameter(traj, "arc_length", "generic")
    pose = path_parameter(traj, "arc_length", "pose")
    position = path_parameter(traj[:, :3], "arc_length", "position")
    np.testing.assert_array_equal(pose, position)
    assert not np.allclose(pose, generic)


def test_motionless_trajectory_falls_back_to_time_with_warning():
    still = np.tile([0.1, 0.2, 0.3], (20, 1))
    with pytest.warns(UserWarning, match=r"zero \(or non-finite\) arc length"):
        w = rbf_encode(still, n_kernels=5, parametrization="arc_length")
    np.testing.assert_allclose(w, rbf_encode(still, n_kernels=5), atol=1e-12)
    np.testing.assert_allclose(w, np.tile([0.1, 0.2, 0.3], (5, 1)), atol=1e-12)


def test_arc_length_spreads_waypoints_of_a_dwelling_trajectory():
    # dwell at the start: half of the samples barely move
    t = np.concatenate([np.full(100, 0.0), np.linspace(0.0, 1.0, 100)])
    traj = np.column_stack([t, 2 * t, np.zeros_like(t)])
    spread = {}
    for param in ("time", "arc_length"):
        out = rbf_decode(rbf_encode(traj, parametrization=param), n_waypoints=150)
        spread[param] = np.std(np.linalg.norm(np.diff(out, axis=0), axis=1))
    assert spread["arc_length"] < 0.5 * spread["time"]


# -- encoding --------------------------------------------------------------


def test_weights_are_the_least_squares_solution():
    traj = smooth_curve(300, 4, seed=1)
    a = referencekernel_matrix(np.linspace(0, 1, 300), 25)
    expected = np.linalg.lstsq(a, traj, rcond=None)[0]
    np.testing.assert_allclose(rbf_encode(traj), expected, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("n_kernels, n", [(1, 5), (2, 3), (25, 26), (200, 201)])
def test_time_weights_match_lstsq_for_all_sizes(n_kernels, n):
    traj = np.random.default_rng(n).normal(size=(n, 2))
    a = referencekernel_matrix(np.linspace(0, 1, n), n_kernels) if n_kernels > 1 else None
    a = np.ones((n, 1)) if a is None else a
    expected = np.linalg.lstsq(a, traj, rcond=None)[0]
    np.testing.assert_allclose(
        rbf_encode(traj, n_kernels=n_kernels), expected, rtol=1e-9, atol=1e-10
    )


@pytest.mark.parametrize("scale", [1e-9, 1.0, 1e6])
@pytest.mark.parametrize("parametrization", ["time", "arc_length"])
def test_magnitudes_and_duplicated_samples(scale, parametrization):
    rng = np.random.default_rng(3)
    traj = scale * np.repeat(np.cumsum(rng.normal(size=(60, 3)), axis=0), 3, axis=0)
    out = rbf_decode(rbf_encode(traj, parametrization=parametrization), 150)
    assert np.isfinite(out).all()
    assert np.abs(out).max() < 1.5 * np.abs(traj).max()
    smooth = scale * smooth_curve(300, 3)
    w = rbf_encode(smooth, parametrization=parametrization)
    s = path_parameter(smooth, parametrization, "position")
    back = referencekernel_matrix(s, 25) @ w  # the path at the samples' parameters
    assert np.abs(back - smooth).max() < 0.05 * scale


@settings(max_examples=30, deadline=None)
@given(st.integers(2, 40), st.integers(0, 10_000))
def test_as_many_kernels_as_samples_is_exact(n, seed):
    traj = np.random.default_rng(seed).normal(size=(n, 3))
    back = rbf_decode(rbf_encode(traj, n_kernels=n), n_waypoints=n)
    np.testing.assert_allclose(back, traj, atol=1e-8)


def test_as_many_kernels_as_samples_is_exact_under_arc_length():
    traj = smooth_curve(20, 3, seed=2)
    s = path_parameter(traj, "arc_length", "position")
    w = encode(traj, 20, "arc_length", "position")
    np.testing.assert_allclose(referencekernel_matrix(s, 20) @ w, traj, atol=1e-8)


@settings(max_examples=30, deadline=None)
@given(st.integers(200, 600), st.integers(0, 10_000))
def test_smooth_curve_is_reproduced(n, seed):
    traj = smooth_curve(n, 3, seed)
    back = rbf_decode(rbf_encode(traj, n_kernels=25), n_waypoints=n)
    scale = np.abs(traj).max()
    assert np.abs(back - traj).max() < 0.03 * scale


@pytest.mark.parametrize("parametrization", ["time", "arc_length"])
@pytest.mark.parametrize("n", [2, 3, 10])
def test_more_kernels_than_samples(n, parametrization):
    traj = smooth_curve(n, 3, seed=n)
    w = rbf_encode(traj, n_kernels=25, parametrization=parametrization)
    assert np.isfinite(w).all()
    s = path_parameter(traj, parametrization, "position")
    np.testing.assert_allclose(referencekernel_matrix(s, 25) @ w, traj, atol=1e-8)
    # between the samples the path stays near their linear interpolation
    out = rbf_decode(w, n_waypoints=101)
    lin = np.column_stack(
        [np.interp(np.linspace(0, 1, 101), s, traj[:, j]) for j in range(3)]
    )
    assert np.abs(out - lin).max() < 0.1 * np.abs(traj).max()


def test_two_samples_give_a_straight_line():
    traj = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]])
    out = rbf_decode(rbf_encode(traj), n_waypoints=11)
    line = np.linspace(0, 1, 11)[:, None] * traj[1]
    np.testing.assert_allclose(out, line, atol=0.01 * 3.0)  # 1 % of the range


@pytest.mark.parametrize("parametrization", ["time", "arc_length"])
def test_single_sample_is_a_constant_path(parametrization):
    sample = np.array([[0.4, -1.0, 2.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w = rbf_encode(sample, n_kernels=25, parametrization=parametrization)
    np.testing.assert_array_equal(w, np.repeat(sample, 25, axis=0))
    np.testing.assert_allclose(rbf_decode(w, n_waypoints=7), np.repeat(sample, 7, 0))


def test_univariate_and_generic_channels():
    series = np.sin(np.linspace(0, 3, 80))
    w = rbf_encode(series, n_kernels=12)
    assert w.shape == (12, 1)
    assert rbf_decode(w, n_waypoints=40).shape == (40, 1)
    generic = smooth_curve(80, 7)
    w = rbf_encode(generic, layout="generic")
    out = rbf_decode(w, n_waypoints=80, layout="generic")
    assert np.abs(out - generic).max() < 0.05  # quaternion columns not normalised


def test_input_kinds_give_identical_weights():
    traj = smooth_curve(60, 3)
    expected = rbf_encode(traj)
    readonly = traj.copy()
    readonly.flags.writeable = False
    fortran = np.asfortranarray(traj)
    strided = np.repeat(traj, 2, axis=0)[::2]
    padded = np.vstack([traj, np.full((5, 3), np.nan)])
    for x in (readonly, fortran, strided, padded, traj.tolist()):
        np.testing.assert_array_equal(rbf_encode(x), expected)
    single = traj.astype(np.float32)
    np.testing.assert_allclose(rbf_encode(single), rbf_encode(single.astype(float)))
    ints = np.arange(30).reshape(10, 3)
    np.testing.assert_array_equal(rbf_encode(ints), rbf_encode(ints.astype(float)))


# -- poses -------------------------------------------------------------------


def test_pose_decoding_gives_unit_quaternions_close_to_the_input():
    traj = pose_trajectory(400)
    out = rbf_decode(rbf_encode(traj), n_waypoints=400)
    np.testing.assert_allclose(np.linalg.norm(out[:, 3:], axis=1), 1.0, rtol=1e-14)
    assert Q.angle(out[:, 3:], traj[:, 3:]).max() < 0.02
    assert np.abs(out[:, :3] - traj[:, :3]).max() < 0.05


def test_pose_quaternion_order():
    traj = pose_trajectory(100)
    xyzw = traj.copy()
    xyzw[:, 3:] = Q.to_scipy_order(traj[:, 3:])
    w = rbf_encode(traj)
    w_xyzw = rbf_encode(xyzw, quaternion_order="xyzw")
    np.testing.assert_allclose(w_xyzw[:, 3:], Q.to_scipy_order(w[:, 3:]), rtol=1e-12)
    np.testing.assert_allclose(w_xyzw[:, :3], w[:, :3])
    out = rbf_decode(w_xyzw, n_waypoints=20, quaternion_order="xyzw")
    expected = rbf_decode(w, n_waypoints=20)
    np.testing.assert_allclose(Q.from_scipy_order(out[:, 3:]), expected[:, 3:])


@settings(max_examples=30, deadline=None)
@given(st.lists(st.booleans(), min_size=60, max_size=60))
def test_pose_encoding_is_invariant_to_quaternion_signs(flips):
    traj = pose_trajectory(60)
    flipped = traj.copy()
    flipped[np.array(flips), 3:] *= -1
    a = rbf_decode(rbf_encode(traj), n_waypoints=30)
    b = rbf_decode(rbf_encode(flipped), n_waypoints=30)
    np.testing.assert_allclose(a[:, :3], b[:, :3])
    np.testing.assert_allclose(Q.angle(a[:, 3:], b[:, 3:]), 0.0, atol=1e-7)


def test_private_helpers_agree_with_the_public_functions():
    traj, _ = check_trajectory(pose_trajectory(90))
    w = encode(traj, 25, "arc_length", "pose")
    np.testing.assert_array_equal(
        w, rbf_encode(traj, parametrization="arc_length")
    )
    np.testing.assert_array_equal(decode(w, 150, "pose"), rbf_decode(w))
    np.testing.assert_array_equal(
        resample(traj, 25, 150, "arc_length", "pose"), decode(w, 150, "pose")
    )


def test_zero_quaternion_weights_cannot_be_decoded():
    w = np.zeros((5, 7))
    with pytest.raises(ValueError, match="zero-norm quaternion at waypoint 0"):
        rbf_decode(w)


# -- bad input ---------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"n_kernels": 0}, "'n_kernels' parameter of rbf_encode"),
        ({"n_kernels": 2.5}, "'n_kernels' parameter of rbf_encode"),
        ({"parametrization": "index"}, "'parametrization' parameter of rbf_encode"),
        ({"layout": "pos"}, "'layout' parameter of rbf_encode"),
        ({"quaternion_order": "zyxw"}, "'quaternion_order' parameter of rbf_encode"),
        ({"layout": "pose"}, "layout='pose' needs 7 channels"),
    ],
)
def test_encode_bad_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        rbf_encode(smooth_curve(10), **kwargs)


def test_encode_bad_trajectories():
    with pytest.raises(TypeError, match="trajectory must be array-like of numbers"):
        rbf_encode("abc")
    with pytest.raises(ValueError, match="trajectory has NaN or inf at sample 1"):
        rbf_encode([[0.0, 0, 0], [np.nan, 0, 0], [1.0, 0, 0]])
    with pytest.raises(ValueError, match="trajectory is empty"):
        rbf_encode(np.zeros((0, 3)))
    with pytest.raises(ValueError, match="zero-norm quaternion at sample 0"):
        rbf_encode(np.zeros((4, 7)), layout="pose")


def test_decode_bad_input():
    with pytest.raises(ValueError, match="'n_waypoints' parameter of rbf_decode"):
        rbf_decode(np.ones((5, 3)), n_waypoints=0)
    with pytest.raises(ValueError, match="weights contains NaN rows"):
        rbf_decode(np.vstack([np.ones((5, 3)), np.full((1, 3), np.nan)]))
    with pytest.raises(ValueError, match="weights has NaN or inf at sample 1"):
        rbf_decode([[1.0, 1, 1], [np.inf, 1, 1], [1.0, 1, 1]])
    with pytest.raises(ValueError, match="layout='position' needs 3 channels"):
        rbf_decode(np.ones((5, 7)), layout="position")
    with pytest.raises(TypeError, match="weights must be array-like of numbers"):
        rbf_decode({"w": 1})


@settings(max_examples=30, deadline=None)
@given(n=st.integers(2, 160), extra=st.integers(1, 200), seed=st.integers(0, 10_000))
def test_more_kernels_than_samples_is_the_minimum_norm_correction(n, extra, seed):
    """The weights of the cached operator are the closed form of the
    documented fit: the linear interpolation of the samples at the kernel
    centres plus the minimum-norm correction that makes the path pass
    through the samples (LAPACK's gelsy, a solver other than numpy's)."""
    from scipy.linalg import lstsq

    n_kernels = n + extra
    traj = np.random.default_rng(seed).normal(size=(n, 2))
    s = np.linspace(0.0, 1.0, n)
    basis = referencekernel_matrix(s, n_kernels)
    centres = np.linspace(0.0, 1.0, n_kernels)
    prior = np.column_stack([np.interp(centres, s, traj[:, j]) for j in range(2)])
    correction = lstsq(basis, traj - basis @ prior, lapack_driver="gelsy")[0]
    w = rbf_encode(traj, n_kernels=n_kernels)
    scale = np.abs(prior).max() + np.abs(correction).max()
    np.testing.assert_allclose(w, prior + correction, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(basis @ w, traj, rtol=0, atol=1e-9 * np.abs(traj).max())


def test_arc_length_weights_in_a_gap_of_the_parameter_follow_the_path():
    # a path that dwells at both ends and crosses the middle in three
    # samples: most kernels have no sample near them; lstsq's default
    # cut-off let their weights run to 1e7 (a DBA barycenter of the adverse
    # preset); they must stay on the scale of the path
    s = np.concatenate([np.zeros(200), [0.3, 0.5, 0.7], np.ones(200)])
    s = s + 1e-6 * np.arange(s.size)  # strictly increasing, still clustered
    path = np.column_stack([s, s ** 2, np.sin(3 * s)])
    weights = rbf_encode(path, n_kernels=25, parametrization="arc_length")
    assert np.abs(weights).max() <= 2 * np.abs(path).max()
    decoded = rbf_decode(weights, 50)
    assert np.abs(decoded).max() <= 1.5 * np.abs(path).max()


def test_arc_length_dba_of_the_adverse_preset_stays_in_the_workspace():
    from skpih import dba
    from skpih.datasets import load_peg_in_hole

    data = load_peg_in_hole(preset="adverse")
    X = [x for x, label in zip(data.data, data.target) if label == data.target[0]]
    average = dba(X, parametrization="arc_length")
    low = np.min([x[:, :3].min(axis=0) for x in X], axis=0)
    high = np.max([x[:, :3].max(axis=0) for x in X], axis=0)
    assert (average[:, :3] >= low - 0.01).all() and (average[:, :3] <= high + 0.01).all()


def test_time_operators_are_cached_by_bytes_not_by_count():
    # recorded trajectories (and their beginnings) have hundreds of lengths:
    # the operators stay cached within a byte budget, not 128 of them
    from skpih._core import rbf

    rbf.grid_solver.cache_clear()
    for n in range(30, 330):
        rbf.grid_solver(25, n)
    assert len(rbf.grid_solver.cache) == 300
    assert rbf.grid_solver.cache.currsize <= rbf.SOLVER_CACHE_BYTES
    operator = rbf.grid_solver(25, 100)
    assert operator is rbf.grid_solver(25, 100) and not operator.flags.writeable
    basis = rbf.kernel_matrix(np.linspace(0.0, 1.0, 100), 25)
    y = np.random.default_rng(0).normal(size=(100, 3))
    np.testing.assert_allclose(operator @ y,
                               np.linalg.lstsq(basis, y, rcond=None)[0],
                               rtol=1e-9, atol=1e-12)
