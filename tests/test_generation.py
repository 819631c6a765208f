"""Tests of skpih.generation: the generator, its regressors, the evaluation.

Reference values come from closed-form families of corrections (positions
and orientations written with scipy's rotations, not with the generator's
maps) or from independent code (scikit-learn's LinearRegression, skpih.rbf).
"""

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.linear_model import LinearRegression
from sklearn.utils._param_validation import InvalidParameterError

from skpih.datasets import HOLE_POSITION, INSERTION_DEPTH, make_peg_in_hole
from skpih.generation import (
    LocallyWeightedRegression,
    PrototypeGenerator,
    StrategyGenerator,
    check_insertion,
    evaluate_leave_type_out,
    summarize_leave_type_out,
)
from skpih.rbf import rbf_decode, rbf_encode

GOAL = np.array([0.45, 0.0, 0.28, 0.0, 1.0, 0.0, 0.0])
GOAL_ROTATION = Rotation.from_quat([1.0, 0.0, 0.0, 0.0])  # scipy order: 180 deg about x
#: (position offset m, rotation vector rad) of the training error types
OFFSETS = [
    ((-0.01, 0.01, 0.0), (0.0, 0.0, 0.0)),
    ((0.01, 0.0, 0.0), (0.0, 0.0, 0.0)),
    ((0.0, -0.01, 0.0), (0.17, 0.0, 0.0)),
    ((0.01, 0.01, 0.0), (0.0, -0.17, 0.0)),
    ((-0.01, -0.01, 0.0), (0.0, 0.0, 0.17)),
    ((0.0, 0.01, 0.0), (-0.1, 0.1, 0.0)),
]
#: a new error pose outside the training offsets: a regression alone would
#: extrapolate, the learned profile carries the linear dependence
NEW_OFFSET = (np.array([0.02, -0.015, 0.0]), np.array([0.25, 0.02, -0.03]))


def correction(offset, rotvec, n_samples=200, *, cross=0.0, hump=0.03):
    """A closed-form correction from the error pose ``goal + offset`` (rotated
    by ``rotvec``) to ``GOAL``: the offset decays as ``1 - (3 s^2 - 2 s^3)``,
    a hump ``hump sin^2(pi s)`` rises in z, the orientation follows the
    geodesic to the goal with ``cos^2(pi s / 2)``; ``cross`` adds a lateral
    bump proportional to the tilt (linear in the rotation vector)."""
    offset, rotvec = np.asarray(offset, float), np.asarray(rotvec, float)
    s = np.linspace(0.0, 1.0, n_samples)
    decay = 1.0 - (3.0 * s**2 - 2.0 * s**3)
    bump = np.sin(np.pi * s) ** 2
    position = GOAL[:3] + decay[:, None] * offset + (hump * bump)[:, None] * [0, 0, 1]
    position += cross * bump[:, None] * np.array([rotvec[1], -rotvec[0], 0.0])
    turn = np.cos(0.5 * np.pi * s) ** 2
    quat = (Rotation.from_rotvec(turn[:, None] * rotvec) * GOAL_ROTATION).as_quat()
    quat = quat[:, [3, 0, 1, 2]]
    quat[quat @ GOAL[3:] < 0] *= -1.0
    return np.hstack([position, quat])


def training_set(**kwargs):
    X, y = [], []
    for k, (offset, rotvec) in enumerate(OFFSETS):
        for n in (200, 260):  # two lengths: the path parameter is the time fraction
            X.append(correction(offset, rotvec, n, **kwargs))
            y.append(f"type{k}")
    return X, np.array(y)


def rotation_angles(q1, q2):
    return 2.0 * np.arccos(np.clip(np.abs((q1 * q2).sum(axis=-1)), 0.0, 1.0))


@pytest.fixture(scope="module")
def fitted():
    X, y = training_set()
    return StrategyGenerator(average="mean", random_state=0).fit(X, y)


# --------------------------------------------------------- closed forms
@pytest.mark.parametrize("average", ["dba", "mean"])
def test_linear_family_is_reproduced_for_a_new_offset(average):
    # corrections that take the offset out with a common profile: exact for
    # a new offset, up to the RBF encoding (measured on the true path itself)
    X, y = training_set()
    gen = StrategyGenerator(average=average, random_state=0).fit(X, y)
    truth = correction(*NEW_OFFSET, n_samples=150)
    trajectory, _ = gen.generate(truth[0], GOAL, n_waypoints=150)
    encoding = np.abs(rbf_decode(rbf_encode(correction(*NEW_OFFSET), 25), 150)
                      - truth)[:, :3].max()
    tolerance = 3.0 * encoding
    assert np.abs(trajectory[:, :3] - truth[:, :3]).max() <= tolerance
    assert rotation_angles(trajectory[:, 3:], truth[:, 3:]).max() <= tolerance / 0.01
    # the nearest training type's path is far outside that tolerance
    nearest = correction(*OFFSETS[1], n_samples=150)
    assert np.abs(nearest[:, :3] - truth[:, :3]).max() > 50 * tolerance


def test_linear_regressor_reproduces_any_linear_dependence():
    # a lateral bump proportional to the tilt is linear in the task
    # parameters but not a shared profile: LinearRegression recovers it
    X, y = training_set(cross=0.1)
    truth = correction(*NEW_OFFSET, n_samples=150, cross=0.1)
    gen = StrategyGenerator(regressor=LinearRegression(), average="mean").fit(X, y)
    trajectory, _ = gen.generate(truth[0], GOAL, n_waypoints=150)
    encoding = np.abs(rbf_decode(rbf_encode(correction(*NEW_OFFSET, cross=0.1), 25), 150)
                      - truth)[:, :3].max()
    assert np.abs(trajectory[:, :3] - truth[:, :3]).max() <= 3.0 * encoding
    # without the cross term in the model (the profile alone) it is missed
    profile_only = StrategyGenerator(regressor=LinearRegression(), average="mean")
    profile_only.fit(*training_set(cross=0.0))
    missed, _ = profile_only.generate(truth[0], GOAL, n_waypoints=150)
    assert np.abs(missed[:, :3] - truth[:, :3]).max() > 30 * encoding


def test_constant_duration_is_reproduced_and_times_are_seconds():
    X, y = training_set()
    X = [x[:301] if len(x) >= 301 else rbf_decode(rbf_encode(x), 301) for x in X]
    gen = StrategyGenerator(average="mean", sampling_rate=100.0).fit(X, y)
    _, times = gen.generate(X[0][0], n_waypoints=31)
    np.testing.assert_allclose(times, np.linspace(0.0, 3.0, 31), rtol=0, atol=1e-9)


def test_duration_follows_the_sampling_rate():
    X, y = training_set()  # 200 and 260 samples: 1.99 s and 2.59 s at 100 Hz
    slow = StrategyGenerator(average="mean", sampling_rate=50.0).fit(X, y)
    fast = StrategyGenerator(average="mean", sampling_rate=100.0).fit(X, y)
    start = X[0][0]
    ratio = slow.generate(start)[1][-1] / fast.generate(start)[1][-1]
    assert ratio == pytest.approx(2.0, rel=1e-6)
    assert 1.99 <= fast.generate(start)[1][-1] <= 2.59


# --------------------------------------------------------- invariants
poses = st.tuples(
    st.floats(-0.03, 0.03), st.floats(-0.03, 0.03), st.floats(-0.01, 0.03),
    st.floats(-0.35, 0.35), st.floats(-0.35, 0.35), st.floats(-0.35, 0.35),
)


def pose_from(values, base=GOAL):
    dx, dy, dz, rx, ry, rz = values
    rotation = Rotation.from_rotvec([rx, ry, rz]) * GOAL_ROTATION
    quat = rotation.as_quat()[[3, 0, 1, 2]]
    return np.concatenate([base[:3] + [dx, dy, dz], quat])


@settings(max_examples=25)
@given(start=poses, flip=st.booleans())
def test_generated_quaternions_are_unit(fitted, start, flip):
    start_pose = pose_from(start)
    if flip:
        start_pose[3:] *= -1.0  # the same rotation
    trajectory, _ = fitted.generate(start_pose)
    np.testing.assert_allclose(np.linalg.norm(trajectory[:, 3:], axis=1), 1.0,
                               rtol=0, atol=1e-12)


@settings(max_examples=25)
@given(start=poses, goal=poses, n_waypoints=st.integers(2, 300))
def test_path_starts_at_the_error_pose_and_ends_at_the_goal(fitted, start, goal,
                                                            n_waypoints):
    start_pose, goal_pose = pose_from(start), pose_from(goal)
    trajectory, times = fitted.generate(start_pose, goal_pose, n_waypoints=n_waypoints)
    assert trajectory.shape == (n_waypoints, 7) and times.shape == (n_waypoints,)
    np.testing.assert_allclose(trajectory[0, :3], start_pose[:3], rtol=0, atol=1e-9)
    np.testing.assert_allclose(trajectory[-1, :3], goal_pose[:3], rtol=0, atol=1e-9)
    assert rotation_angles(trajectory[0, 3:], start_pose[3:]) <= 1e-7
    assert rotation_angles(trajectory[-1, 3:], goal_pose[3:]) <= 1e-7
    assert times[0] == 0.0 and np.all(np.diff(times) > 0)
    # no jump onto the fixed ends: the first and last steps are not longer
    # than a typical step (the blend starts and stops at rest)
    if n_waypoints >= 10:
        steps = np.linalg.norm(np.diff(trajectory[:, :3], axis=0), axis=1)
        assert max(steps[0], steps[-1]) <= np.median(steps) + 1e-12


def test_default_goal_is_the_mean_end_pose(fitted):
    X, _ = training_set()
    trajectory, _ = fitted.generate(X[3][0])
    ends = np.array([x[-1] for x in X])
    np.testing.assert_allclose(trajectory[-1, :3], ends[:, :3].mean(axis=0), atol=1e-12)
    # all ends are GOAL: the Markley mean is its rotation
    assert rotation_angles(trajectory[-1, 3:], GOAL[3:]) <= 1e-7


def test_quaternions_are_continuous_along_the_path(fitted):
    trajectory, _ = fitted.generate(pose_from((0.02, -0.02, 0.0, 0.3, -0.2, 0.3)))
    q = trajectory[:, 3:]
    assert np.all((q[1:] * q[:-1]).sum(axis=1) > 0.99)


# --------------------------------------------------------- uncertainty
def smooth_family():
    """Types whose hump height is a smooth (quadratic) function of the
    offset: a regression has something to learn."""
    X, y = [], []
    grid = [(-0.01, -0.01), (-0.01, 0.0), (-0.01, 0.01), (0.0, -0.01),
            (0.0, 0.01), (0.01, -0.01), (0.01, 0.0), (0.01, 0.01)]
    for k, (dx, dy) in enumerate(grid):
        hump = 0.03 + 40.0 * (dx**2 + dy**2) + 0.5 * dx
        for n in (200, 240):
            X.append(correction((dx, dy, 0.0), (0.0, 0.0, 0.0), n, hump=hump))
            y.append(k)
    return X, np.array(y)


@pytest.mark.parametrize("regressor", ["gp", "kernel_ridge", "lwr"])
def test_uncertainty_grows_away_from_the_data(regressor):
    X, y = smooth_family()
    gen = StrategyGenerator(regressor=regressor, average="mean", random_state=0).fit(X, y)
    levels = []
    for distance in (0.01, 0.03, 0.06, 0.12):  # the data span +-0.01 m
        start = pose_from((distance, 0.0, 0.0, 0.0, 0.0, 0.0))
        trajectory, _, std = gen.generate(start, return_std=True)
        assert std.shape == (len(trajectory),)
        assert std[0] == 0.0 and std[-1] == 0.0  # the ends are fixed
        levels.append(std.max())
    if regressor == "gp":
        # the predictive std rises to the prior's level and stays there
        assert np.all(np.diff(levels) >= -1e-12) and levels[-1] > 1.5 * levels[0]
    else:  # the distance-based measure grows without bound
        assert np.all(np.diff(levels) > 0), levels


def test_distance_based_uncertainty_is_zero_at_a_demonstrated_pose():
    X, y = smooth_family()
    gen = StrategyGenerator(regressor="lwr", average="mean").fit(X, y)
    _, _, std = gen.generate(X[2][0], return_std=True)  # a training type's pose
    assert std.max() == pytest.approx(0.0, abs=1e-12)


# --------------------------------------------------------- strategies
def two_strategy_set():
    """Every type is corrected by lifting (4 cm, three corrections) or by
    sliding (no lift, one correction)."""
    X, y = [], []
    for k, (offset, rotvec) in enumerate(OFFSETS):
        for j, hump in enumerate((0.04, 0.04, 0.04, 0.0)):
            X.append(correction(offset, rotvec, 200 + 20 * j, hump=hump))
            y.append(k)
    return X, np.array(y)


def test_auto_modes_follow_one_strategy_instead_of_their_average():
    X, y = two_strategy_set()
    start = correction(*NEW_OFFSET)[0]
    baseline_z = correction(*NEW_OFFSET, n_samples=150, hump=0.0)[:, 2]
    auto = StrategyGenerator(average="mean", random_state=0).fit(X, y)
    pooled = StrategyGenerator(average="mean", n_modes=1).fit(X, y)
    assert auto.n_modes_ == 2 and pooled.n_modes_ == 1
    # strategy labels separate lifts from slides exactly
    humps = np.array([0.04, 0.04, 0.04, 0.0] * len(OFFSETS))
    assert len(set(zip(auto.modes_, humps))) == 2
    lift_auto = (auto.generate(start)[0][:, 2] - baseline_z).max()
    lift_pooled = (pooled.generate(start)[0][:, 2] - baseline_z).max()
    assert lift_auto == pytest.approx(0.04, abs=1e-3)   # the dominant strategy
    assert lift_pooled == pytest.approx(0.03, abs=1e-3)  # 3/4 of it: neither


def test_one_path_gives_one_strategy():
    X, y = training_set()
    assert StrategyGenerator(average="mean").fit(X, y).n_modes_ == 1


# --------------------------------------------------------- input errors
def test_fit_errors_name_the_argument():
    X, y = training_set()
    gen = StrategyGenerator(average="mean")
    with pytest.raises(ValueError, match=r"X\[1\] must have shape \(n_samples, 7\)"):
        gen.fit([X[0], X[1][:, :6]] + X[2:], y)
    bad = [x.copy() for x in X]
    bad[2][5, 1] = np.nan
    with pytest.raises(ValueError, match=r"X\[2\] holds NaN or inf at sample 5"):
        gen.fit(bad, y)
    bad = [x.copy() for x in X]
    bad[0][3, 3:] *= 2.0
    with pytest.raises(ValueError, match=r"X\[0\] holds a quaternion of norm 2"):
        gen.fit(bad, y)
    with pytest.raises(ValueError, match="y must be 1-D with one label per"):
        gen.fit(X, y[:-1])
    with pytest.raises(ValueError, match="task_params has 11 rows for 12"):
        gen.fit(X, y, task_params=np.zeros((11, 2)))
    with pytest.raises(ValueError, match="task_params must be a 2-D array"):
        gen.fit(X, y, task_params=np.zeros((12, 2, 1)))
    params = np.random.default_rng(0).normal(size=(12, 2))
    params[4, 1] = np.nan
    with pytest.raises(ValueError, match="task_params must be finite"):
        gen.fit(X, y, task_params=params)
    with pytest.raises(ValueError, match="X holds no trajectory"):
        gen.fit([], [])


def test_a_failed_fit_leaves_the_generator_unfitted():
    X, y = training_set()
    gen = StrategyGenerator(average="mean")
    with pytest.raises(ValueError, match="task_params"):
        gen.fit(X, y, task_params=np.zeros((3, 2)))
    with pytest.raises(NotFittedError):
        gen.generate(X[0][0])


def test_fewer_than_two_types_is_an_error():
    X, y = training_set()
    with pytest.raises(ValueError, match="1 distinct error type; at least two"):
        StrategyGenerator().fit(X[:2], y[:2])
    with pytest.raises(ValueError, match="1 correction; at least two"):
        StrategyGenerator().fit(X[:1])
    StrategyGenerator(average="mean").fit(X[:2])  # two corrections, no labels: fine


def test_nan_padded_array_is_accepted():
    X, y = training_set()
    padded = np.full((len(X), 260, 7), np.nan)
    for i, x in enumerate(X):
        padded[i, :len(x)] = x
    a = StrategyGenerator(average="mean", random_state=0).fit(padded, y)
    b = StrategyGenerator(average="mean", random_state=0).fit(X, y)
    start = correction(*NEW_OFFSET)[0]
    np.testing.assert_array_equal(a.generate(start)[0], b.generate(start)[0])


def test_generate_errors_name_the_argument(fitted):
    with pytest.raises(ValueError, match=r"start_pose must be one pose of shape \(7,\)"):
        fitted.generate(GOAL[:6])
    with pytest.raises(ValueError, match="start_pose must be finite"):
        fitted.generate(np.r_[np.nan, GOAL[1:]])
    with pytest.raises(ValueError, match="goal_pose holds a quaternion of norm"):
        fitted.generate(GOAL, np.r_[GOAL[:3], 0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="task_params must be None"):
        fitted.generate(GOAL, task_params=[0.0] * 6)
    with pytest.raises(ValueError, match="n_waypoints must be an int >= 2"):
        fitted.generate(GOAL, n_waypoints=1)


def test_given_task_params_are_required_at_generate_and_checked():
    X, y = training_set()
    params = np.array([[k, k % 2] for k in range(len(OFFSETS)) for _ in (0, 1)], float)
    gen = StrategyGenerator(average="mean").fit(X, y, task_params=params)
    assert gen.task_params_given_ and gen.n_task_params_ == 2
    with pytest.raises(ValueError, match="task_params is required"):
        gen.generate(X[0][0])
    with pytest.raises(ValueError, match="task_params has 3 columns, but the generator"):
        gen.generate(X[0][0], task_params=[1.0, 0.0, 2.0])
    with pytest.raises(ValueError, match="task_params must be finite"):
        gen.generate(X[0][0], task_params=[np.inf, 0.0])
    trajectory, _ = gen.generate(X[0][0], task_params=[2.5, 0.5])
    np.testing.assert_allclose(trajectory[0], X[0][0], atol=1e-12)


# --------------------------------------------------------- scikit-learn
def test_parameters_are_keyword_only_and_not_validated_in_init():
    with pytest.raises(TypeError):
        StrategyGenerator("gp")  # noqa: the parameters are keyword-only
    gen = StrategyGenerator(n_modes=0, regressor="nope")  # stored, not checked
    assert gen.get_params()["n_modes"] == 0
    with pytest.raises(InvalidParameterError, match="n_modes"):
        StrategyGenerator(n_modes=0).fit(*training_set())
    with pytest.raises(InvalidParameterError, match="regressor"):
        StrategyGenerator(regressor="nope").fit(*training_set())


def test_get_set_params_and_clone(fitted):
    params = fitted.get_params()
    assert set(params) == {"regressor", "average", "n_modes", "n_neighbors",
                           "n_kernels", "sampling_rate", "random_state"}
    copy = clone(fitted)
    assert copy.get_params() == params
    assert not hasattr(copy, "goal_pose_")
    copy.set_params(n_kernels=15, regressor=LinearRegression())
    assert copy.n_kernels == 15 and isinstance(copy.regressor, LinearRegression)
    assert fitted.n_kernels == 25


def test_not_fitted_error_before_fit():
    with pytest.raises(NotFittedError):
        StrategyGenerator().generate(GOAL)


def test_fitted_attributes_end_with_an_underscore(fitted):
    fresh = set(vars(StrategyGenerator()))
    learned = [k for k in vars(fitted) if k not in fresh and not k.startswith("_")]
    assert learned and all(k.endswith("_") for k in learned)


def test_pickle_round_trip_generates_the_same_path(fitted):
    start = pose_from((0.01, 0.02, 0.0, 0.1, 0.0, 0.0))
    again = pickle.loads(pickle.dumps(fitted))
    np.testing.assert_array_equal(again.generate(start)[0], fitted.generate(start)[0])


def test_fit_is_deterministic_under_random_state():
    X, y = two_strategy_set()
    start = correction(*NEW_OFFSET)[0]
    a = StrategyGenerator(average="mean", random_state=3).fit(X, y).generate(start)[0]
    b = StrategyGenerator(average="mean", random_state=3).fit(X, y).generate(start)[0]
    np.testing.assert_array_equal(a, b)


# --------------------------------------------------------- LWR
def test_lwr_is_exact_on_affine_functions():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(30, 3))
    Y = X @ rng.normal(size=(3, 2)) + [1.0, -2.0]
    queries = rng.normal(size=(5, 3))
    for bandwidth in (0.7, 2.0, 10.0):
        lwr = LocallyWeightedRegression(bandwidth=bandwidth, alpha=0.0).fit(X, Y)
        expected = LinearRegression().fit(X, Y).predict(queries)
        np.testing.assert_allclose(lwr.predict(queries), expected, atol=1e-9)


def test_lwr_with_a_wide_bandwidth_is_ridge_regression():
    from sklearn.linear_model import Ridge

    rng = np.random.default_rng(1)
    X, y = rng.normal(size=(40, 2)), rng.normal(size=40)
    lwr = LocallyWeightedRegression(bandwidth=1e6, alpha=2.0).fit(X, y)
    expected = Ridge(alpha=2.0).fit(X, y).predict(X[:4])
    np.testing.assert_allclose(lwr.predict(X[:4]), expected, atol=1e-8)
    assert lwr.predict(X[:4]).shape == (4,)


# --------------------------------------------------------- baseline
@pytest.mark.parametrize("average", ["dba", "mean"])
def test_prototype_baseline_starts_at_the_pose_and_ends_at_the_goal(average):
    X, y = training_set()
    base = PrototypeGenerator(average=average).fit(X, y)
    start = pose_from((0.02, 0.0, 0.0, 0.0, 0.1, 0.0))
    trajectory, times = base.generate(start, GOAL)
    np.testing.assert_allclose(trajectory[0, :3], start[:3], atol=1e-12)
    np.testing.assert_allclose(trajectory[-1, :3], GOAL[:3], atol=1e-12)
    assert rotation_angles(trajectory[0, 3:], start[3:]) <= 1e-7
    assert times[-1] == pytest.approx(np.median([1.99, 2.59]))


def test_translated_prototype_is_the_nearest_average_shifted():
    X, y = training_set()
    base = PrototypeGenerator(average="mean", shift="translate").fit(X, y)
    start = X[2][0] + np.r_[0.001, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    trajectory, _ = base.generate(start)
    # the nearest type is type1: the mean of its two resampled corrections,
    # translated to start at the new pose
    average = np.mean([rbf_decode(rbf_encode(x), 150)[:, :3] for x in X[2:4]], axis=0)
    expected = average + (start[:3] - average[0])
    np.testing.assert_allclose(trajectory[:, :3], expected, atol=1e-12)
    # its end is off the goal by the start offset, to the encoding error
    assert np.linalg.norm(trajectory[-1, :3] - GOAL[:3]) == pytest.approx(
        np.linalg.norm(start[:3] - average[0]), abs=1e-4)


# --------------------------------------------------------- geometric check
def vertical_insertion(x_offset=0.0, end_height=-INSERTION_DEPTH, peg_length=0.15):
    """The flange descending straight down with the peg vertical, the tip
    from 5 cm above the entrance to ``end_height`` (relative to it)."""
    heights = np.linspace(0.05, end_height, 100)
    tip = np.column_stack([np.full(100, HOLE_POSITION[0] + x_offset),
                           np.full(100, HOLE_POSITION[1]),
                           HOLE_POSITION[2] + heights])
    flange = tip + [0.0, 0.0, peg_length]  # peg along -z of the base
    return np.hstack([flange, np.tile([0.0, 1.0, 0.0, 0.0], (100, 1))])


def test_insertion_check_on_closed_form_paths():
    ok = check_insertion(vertical_insertion(), 0.15)
    assert ok.passed and ok.inserted and ok.penetration == 0.0
    assert ok.final_depth == pytest.approx(INSERTION_DEPTH) and ok.final_offset == 0.0
    beside = check_insertion(vertical_insertion(x_offset=0.01), 0.15)
    assert not beside.passed and not beside.inserted
    assert beside.penetration == pytest.approx(INSERTION_DEPTH)
    within = check_insertion(vertical_insertion(x_offset=0.0025), 0.15)
    assert within.passed  # inside the 3 mm clearance
    short = check_insertion(vertical_insertion(end_height=-0.005), 0.15)
    assert not short.passed and not short.inserted and short.penetration == 0.0
    # contact within the tolerance is not penetration
    touch = vertical_insertion(x_offset=0.01, end_height=-0.0008)
    assert check_insertion(touch, 0.15).penetration == pytest.approx(0.0008)
    assert check_insertion(touch, 0.15, tolerance=0.001).penetration <= 0.001


def test_tilted_peg_tip_is_where_the_geometry_puts_it():
    # 30 deg about x after the goal rotation: the tip moves sideways by
    # L sin(30 deg) and up by L (1 - cos(30 deg)) relative to a vertical peg
    rotation = Rotation.from_euler("x", 30, degrees=True) * GOAL_ROTATION
    quat = rotation.as_quat()[[3, 0, 1, 2]]
    flange = np.array(HOLE_POSITION) + [0.0, 0.0, 0.15]
    pose = np.tile(np.concatenate([flange, quat]), (2, 1))
    result = check_insertion(pose, 0.15)
    assert result.final_offset == pytest.approx(0.15 * np.sin(np.radians(30)))
    assert result.final_depth == pytest.approx(-0.15 * (1 - np.cos(np.radians(30))))


def test_simulated_corrections_pass_the_check():
    db = make_peg_in_hole(n_corrections=2, random_state=0,
                          error_types=["x-10_y+10_rx0_ry0_rz0", "x0_y+10_rx+10_ry0_rz0"])
    assert all(check_insertion(x, db.preset.peg_length).passed for x in db.data)


def test_insertion_check_errors():
    with pytest.raises(ValueError, match="peg_length must be a finite number"):
        check_insertion(vertical_insertion(), 0.0)
    with pytest.raises(ValueError, match="trajectory must have shape"):
        check_insertion(np.zeros((5, 3)), 0.15)


# --------------------------------------------------------- evaluation
class _Replay:
    """A generator that returns a stored path for each start pose (to test
    the evaluation's measures against known answers)."""

    def __init__(self, paths=None):
        self.paths = paths

    def get_params(self, deep=True):
        return {"paths": self.paths}

    def set_params(self, **params):
        self.paths = params["paths"]
        return self

    def fit(self, X, y):
        return self

    def generate(self, start_pose, n_waypoints=150):
        for start, path in self.paths:
            if np.allclose(start, start_pose[:3], atol=1e-12):
                return path, np.linspace(0.0, 1.0, len(path))
        raise AssertionError("unknown start")


@pytest.fixture(scope="module")
def small_db():
    return make_peg_in_hole(n_corrections=3, random_state=0, error_types=[
        "x-10_y+10_rx0_ry0_rz0", "x+10_y0_rx0_ry0_rz0", "x0_y-10_rx0_ry0_rz0"])


def test_evaluation_of_a_real_correction_gives_zero_dtw(small_db):
    target = np.asarray(small_db.target)
    paths = []
    for label in np.unique(target):
        members = [x for x, t in zip(small_db.data, target) if t == label]
        start = np.mean([x[0, :3] for x in members], axis=0)
        paths.append((start, rbf_decode(rbf_encode(members[1], 25), 150)))
    results = evaluate_leave_type_out(small_db, generators={"replay": _Replay(paths)})
    assert len(results) == 3
    np.testing.assert_allclose(results["normalized_dtw"], 0.0, atol=1e-12)
    assert results["geometric_ok"].all()
    assert results["uncertainty_mm"].isna().all()
    # the end error is that correction's end against the mean end of its type
    row = results.iloc[0]
    members = [x for x, t in zip(small_db.data, target) if t == row["held_out"]]
    end = np.mean([x[-1, :3] for x in members], axis=0)
    expected = 1e3 * np.linalg.norm(rbf_decode(rbf_encode(members[1], 25), 150)[-1, :3] - end)
    assert row["end_position_error_mm"] == pytest.approx(expected)


def test_evaluation_and_summary_of_generators(small_db):
    results = evaluate_leave_type_out(small_db, generators={
        "gp": StrategyGenerator(average="mean", random_state=0),
        "prototype": PrototypeGenerator(average="mean"),
    })
    assert list(results["generator"].unique()) == ["gp", "prototype"]
    gp = results[results["generator"] == "gp"]
    assert (gp["normalized_dtw"] > 0).all() and gp["uncertainty_mm"].gt(0).all()
    assert (gp["end_position_error_mm"] < 1.0).all()
    summary = summarize_leave_type_out(results)
    assert summary.shape[0] == 2
    first = summary.iloc[0]
    assert first["median_normalized_dtw"] == pytest.approx(gp["normalized_dtw"].median())
    assert first["max_normalized_dtw"] == pytest.approx(gp["normalized_dtw"].max())
    assert first["n_types"] == 3


def test_evaluation_needs_three_types(small_db):
    mask = np.asarray(small_db.target) != "x0_y-10_rx0_ry0_rz0"
    two = type(small_db)(**{**small_db, "data": [x for x, m in zip(small_db.data, mask) if m],
                            "target": np.asarray(small_db.target)[mask]})
    with pytest.raises(ValueError, match="at least 3"):
        evaluate_leave_type_out(two)


def test_summary_needs_evaluation_columns():
    import pandas as pd

    with pytest.raises(ValueError, match="lacks the columns"):
        summarize_leave_type_out(pd.DataFrame({"preset": ["paper"]}))
