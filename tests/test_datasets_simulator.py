"""The peg-in-hole simulator: its physics, its table of error types, its
determinism and its argument checks (not any classification result).

Expected poses are computed here from the documented geometry with scipy's
Rotation, independently of the simulator's own quaternion arithmetic.
"""

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from sklearn.utils import Bunch

from skpih._validation import check_trajectories
from skpih.datasets import (
    CORRECTION_MODES,
    DEFAULT_RANDOM_STATE,
    ERROR_TYPES,
    GOAL_QUATERNION,
    HOLE_POSITION,
    INSERTION_DEPTH,
    START_HEIGHT,
    error_type_label,
    load_peg_in_hole,
    make_peg_in_hole,
)

FIGURE2 = "x-10_y+10_rx0_ry0_rz0"
RBF_FAILURE = "x-10_y0_rx0_ry+10_rz0"
# tremor is 0.1-0.3 mm / 0.1-0.3 deg RMS per axis, a sum of sinusoids whose
# peak stays below ~3.5 RMS: generous bounds that offsets of 10 mm / 10 deg
# would violate by far
POS_TOL = 2e-3
ANGLE_TOL_DEG = 2.0


@pytest.fixture(scope="module")
def db():
    return load_peg_in_hole()


def _rotation(quat_wxyz):
    return Rotation.from_quat(np.asarray(quat_wxyz)[..., [1, 2, 3, 0]])


def _angle_deg(q, p):
    dot = np.abs(np.sum(np.asarray(q) * np.asarray(p), axis=-1))
    return np.degrees(2.0 * np.arccos(np.minimum(1.0, dot)))


def _expected_error_pose(offsets, peg_length):
    dx, dy, rx, ry, rz = offsets
    rotation = Rotation.from_euler("xyz", [rx, ry, rz], degrees=True) * _rotation(GOAL_QUATERNION)
    tip = np.array(HOLE_POSITION) + np.array([dx, dy, 0.0]) / 1000.0
    flange = tip - rotation.apply([0.0, 0.0, peg_length])
    return flange, rotation.as_quat()[[3, 0, 1, 2]]


def _expected_goal_pose(peg_length):
    rotation = _rotation(GOAL_QUATERNION)
    tip = np.array(HOLE_POSITION) - np.array([0.0, 0.0, INSERTION_DEPTH])
    return tip - rotation.apply([0.0, 0.0, peg_length]), np.array(GOAL_QUATERNION, float)


def _tip(traj, peg_length):
    return traj[:, :3] + _rotation(traj[:, 3:]).apply([0.0, 0.0, peg_length])


# ---------------------------------------------------------------- the table
def test_table_has_12_distinct_types_with_offsets_of_10_and_the_papers_two(db):
    assert len(ERROR_TYPES) == 12
    assert len(set(ERROR_TYPES)) == 12
    assert all(v in (-10, 0, 10) for row in ERROR_TYPES for v in row)
    assert (-10, 10, 0, 0, 0) in ERROR_TYPES
    assert (-10, 0, 0, 10, 0) in ERROR_TYPES
    assert list(db.error_types.columns) == ["dx_mm", "dy_mm", "rx_deg", "ry_deg", "rz_deg"]
    np.testing.assert_array_equal(db.error_types.to_numpy(), np.array(ERROR_TYPES, float))


def test_labels_encode_the_offsets(db):
    def fmt(v):
        return "0" if v == 0 else ("+" if v > 0 else "-") + str(abs(v))

    expected = [f"x{fmt(a)}_y{fmt(b)}_rx{fmt(c)}_ry{fmt(d)}_rz{fmt(e)}"
                for a, b, c, d, e in ERROR_TYPES]
    assert list(db.error_types.index) == expected
    assert [error_type_label(*row) for row in ERROR_TYPES] == expected
    assert FIGURE2 in expected and RBF_FAILURE in expected


# ------------------------------------------------------------ the container
def test_bunch_fields_are_consistent(db):
    assert isinstance(db, Bunch)
    assert len(db.data) == 120 and db.target.shape == (120,)
    assert db.target.dtype.kind == "U"
    assert all(t.ndim == 2 and t.shape[1] == 7 and t.dtype == np.float64 for t in db.data)
    assert sorted(db.error_trajectories) == sorted(db.error_types.index)
    assert isinstance(db.frame, pd.DataFrame)
    assert list(db.frame.columns) == ["label", "mode", "duration_s", "n_samples"]
    np.testing.assert_array_equal(db.frame["label"].to_numpy(), db.target)
    assert db.frame["n_samples"].tolist() == [t.shape[0] for t in db.data]
    assert set(db.frame["mode"]) <= set(CORRECTION_MODES)
    assert (pd.Series(db.target).value_counts() == 10).all()
    assert "SIMULATED" in db.DESCR
    X, y = load_peg_in_hole(return_X_y=True)
    assert len(X) == 120
    np.testing.assert_array_equal(y, db.target)


def test_output_is_already_in_the_converters_internal_form(db):
    converted, layout = check_trajectories(db.data)
    assert layout == "pose"
    for a, b in zip(db.data, converted):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)


# ------------------------------------------------------------------ physics
@pytest.mark.parametrize("peg_length", [0.1, 0.25])
def test_error_trajectories_go_from_the_start_pose_to_the_error_pose(peg_length):
    data = make_peg_in_hole(n_corrections=1, peg_length=peg_length, random_state=0)
    start_rot = _rotation(GOAL_QUATERNION)
    start = (np.array(HOLE_POSITION) + [0.0, 0.0, START_HEIGHT]
             - start_rot.apply([0.0, 0.0, peg_length]))
    for offsets in ERROR_TYPES:
        traj = data.error_trajectories[error_type_label(*offsets)]
        flange, quat = _expected_error_pose(offsets, peg_length)
        # the robot's motion: exact, no tremor
        np.testing.assert_allclose(traj[-1, :3], flange, rtol=0, atol=1e-12)
        assert _angle_deg(traj[-1, 3:], quat) < 1e-6
        np.testing.assert_allclose(traj[0, :3], start, rtol=0, atol=1e-12)
        assert _angle_deg(traj[0, 3:], GOAL_QUATERNION) < 1e-6


@pytest.mark.parametrize("peg_length", [0.1, 0.25])
def test_corrections_start_at_the_error_pose_and_end_inserted(peg_length):
    data = make_peg_in_hole(n_corrections=3, peg_length=peg_length, random_state=1)
    goal_pos, goal_q = _expected_goal_pose(peg_length)
    np.testing.assert_allclose(data.goal_pose[:3], goal_pos, rtol=0, atol=1e-12)
    assert _angle_deg(data.goal_pose[3:], goal_q) < 1e-6
    offsets = dict(zip(data.error_types.index, ERROR_TYPES))
    for traj, label in zip(data.data, data.target):
        flange, quat = _expected_error_pose(offsets[label], peg_length)
        assert np.linalg.norm(traj[0, :3] - flange) < POS_TOL
        assert _angle_deg(traj[0, 3:], quat) < ANGLE_TOL_DEG
        assert np.linalg.norm(traj[-1, :3] - goal_pos) < POS_TOL
        assert _angle_deg(traj[-1, 3:], goal_q) < ANGLE_TOL_DEG


def test_orientation_errors_move_the_flange_position(db):
    # same tip offset, +10 deg about y: the flange sits peg_length up the
    # tilted axis, L * sin(10 deg) = 17 mm away along x
    tilted = db.error_trajectories[RBF_FAILURE][-1]
    upright = db.error_trajectories["x-10_y0_rx0_ry0_rz+10"][-1]
    shift = 0.1 * np.sin(np.radians(10.0))
    assert abs(abs(tilted[0] - upright[0]) - shift) < 1e-9
    assert abs((upright[2] - tilted[2]) - 0.1 * (1 - np.cos(np.radians(10.0)))) < 1e-9


def test_tremor_has_the_stated_size_at_the_goal(db):
    goal_pos, goal_q = _expected_goal_pose(0.1)
    ends = np.array([t[-1] for t in db.data])
    pos_rms = np.sqrt(np.mean((ends[:, :3] - goal_pos) ** 2))
    rotvec = (_rotation(goal_q).inv() * _rotation(ends[:, 3:])).as_rotvec()
    rot_rms = np.degrees(np.sqrt(np.mean(rotvec**2)))
    assert 0.1e-3 < pos_rms < 0.35e-3
    assert 0.1 < rot_rms < 0.35


def test_tremor_is_smooth_not_white(db):
    # band-limited tremor (< 2 Hz, peak < ~1.2 mm) at 100 Hz: second
    # differences of the resting flange stay below (2 pi 2 Hz)^2 1.2 mm dt^2
    # ~ 2e-5 m; white noise of 0.1 mm RMS would give ~2.4e-4 m
    bound = (2 * np.pi * 2.0) ** 2 * 1.2e-3 * 0.01**2
    for traj in db.data:
        accel = np.abs(np.diff(traj[-10:, :3], n=2, axis=0)).max()
        assert accel < bound


def test_quaternions_are_unit_scalar_first_and_sign_continuous(db):
    for traj in list(db.data) + list(db.error_trajectories.values()):
        q = traj[:, 3:]
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
        assert (np.sum(q[1:] * q[:-1], axis=1) > 0).all()
        # on the hemisphere of the goal (scalar first: qx is the big one)
        assert (q @ np.array(GOAL_QUATERNION) > 0).all()


def test_every_type_shows_at_least_two_modes(db):
    modes = db.frame.groupby("label")["mode"].nunique()
    assert len(modes) == 12 and (modes >= 2).all()
    upright = [error_type_label(*o) for o in ERROR_TYPES if not any(o[2:])]
    used = db.frame[db.frame["label"].isin(upright)]["mode"]
    assert set(used) == {"lift", "slide"}


def test_modes_are_physically_distinct(db):
    surface = HOLE_POSITION[2]
    for traj, mode in zip(db.data, db.frame["mode"]):
        height = _tip(traj, 0.1)[:, 2].max() - surface
        if mode == "lift":
            assert height > 5e-3  # lifted by 1-6 cm (blended, with tremor)
        else:
            assert height < 1.5e-3  # the tip stays on the surface


def _half_times(traj, label):
    offsets = dict(zip(map(lambda o: error_type_label(*o), ERROR_TYPES), ERROR_TYPES))[label]
    tip = _tip(traj, 0.1)
    lateral = np.linalg.norm(tip[:, :2] - np.array(HOLE_POSITION[:2]), axis=1)
    lateral0 = np.hypot(offsets[0], offsets[1]) / 1000.0
    angle = _angle_deg(traj[:, 3:], GOAL_QUATERNION)
    angle0 = np.linalg.norm(offsets[2:])
    t_lateral = np.argmax(lateral <= 0.5 * lateral0)
    t_angle = np.argmax(angle <= 0.5 * angle0)
    return t_lateral, t_angle


def test_order_of_rotation_and_translation_follows_the_mode(db):
    seen = set()
    for traj, label, mode in zip(db.data, db.target, db.frame["mode"]):
        if mode not in ("slide", "rotate_first", "simultaneous"):
            continue
        if not any(db.error_types.loc[label].to_numpy()[2:]):
            continue
        seen.add(mode)
        t_lateral, t_angle = _half_times(traj, label)
        if mode == "slide":
            assert t_lateral < t_angle
        elif mode == "rotate_first":
            assert t_angle < t_lateral
        else:
            assert abs(t_angle - t_lateral) < 0.1 * traj.shape[0]
    assert seen == {"slide", "rotate_first", "simultaneous"}


def test_dwell_makes_the_ends_denser_than_the_middle(db):
    for traj in db.data:
        steps = np.linalg.norm(np.diff(traj[:, :3], axis=0), axis=1)
        arc = np.concatenate([[0.0], np.cumsum(steps)]) / steps.sum()

        def density(lo, hi):  # samples per unit of (relative) path length
            return np.count_nonzero((arc >= lo) & (arc <= hi)) / (hi - lo)

        middle = density(0.1, 0.9)
        assert density(0.0, 0.1) > middle
        assert density(0.9, 1.0) > middle


def test_durations_and_sampling_interval(db):
    assert db.sampling_rate == 100.0
    durations = db.frame["duration_s"].to_numpy()
    assert ((durations >= 2.0) & (durations <= 8.0)).all()
    np.testing.assert_allclose(durations, (db.frame["n_samples"] - 1) / 100.0)
    # durations are drawn at random, not one value
    assert durations.std() > 0.5
    slow = make_peg_in_hole(n_corrections=4, error_types=[FIGURE2], sampling_rate=25.0,
                            random_state=3)
    d = slow.frame["duration_s"].to_numpy()
    assert ((d >= 2.0) & (d <= 8.0)).all()
    np.testing.assert_allclose(d, (slow.frame["n_samples"] - 1) / 25.0)


# -------------------------------------------------------------- determinism
def test_same_seed_same_data_different_seed_different_data():
    a = make_peg_in_hole(n_corrections=3, random_state=5)
    b = make_peg_in_hole(n_corrections=3, random_state=5)
    c = make_peg_in_hole(n_corrections=3, random_state=6)
    assert all(np.array_equal(x, z) for x, z in zip(a.data, b.data))
    pd.testing.assert_frame_equal(a.frame, b.frame)
    assert not all(x.shape == z.shape and np.array_equal(x, z)
                   for x, z in zip(a.data, c.data))
    gen = make_peg_in_hole(n_corrections=2, random_state=np.random.default_rng(1))
    assert len(gen.data) == 24


def test_default_is_the_documented_seed(db):
    again = make_peg_in_hole(random_state=DEFAULT_RANDOM_STATE)
    assert all(np.array_equal(x, z) for x, z in zip(db.data, again.data))
    for label in db.error_trajectories:
        np.testing.assert_array_equal(db.error_trajectories[label],
                                      again.error_trajectories[label])


def test_a_type_does_not_depend_on_the_other_types_requested(db):
    one = make_peg_in_hole(error_types=[RBF_FAILURE], random_state=DEFAULT_RANDOM_STATE)
    full = [t for t, label in zip(db.data, db.target) if label == RBF_FAILURE]
    assert all(np.array_equal(x, z) for x, z in zip(one.data, full))
    more = make_peg_in_hole(n_corrections=12, error_types=[RBF_FAILURE],
                            random_state=DEFAULT_RANDOM_STATE)
    assert all(np.array_equal(x, z) for x, z in zip(more.data[:10], full))


def _digest(data):
    h = hashlib.sha256()
    for t in data:
        h.update(np.ascontiguousarray(t).tobytes())
    return h.hexdigest()


def test_a_fresh_process_with_another_hash_seed_gives_identical_data(db):
    code = ("import hashlib, numpy as np\n"
            "from skpih.datasets import load_peg_in_hole\n"
            "h = hashlib.sha256()\n"
            "for t in load_peg_in_hole().data: h.update(np.ascontiguousarray(t).tobytes())\n"
            "print(h.hexdigest())\n")
    root = Path(__file__).resolve().parents[1]
    env = dict(os.environ, PYTHONHASHSEED="12345",
               PYTHONPATH=os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")]))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, cwd=root, check=True, timeout=120)
    assert out.stdout.strip() == _digest(db.data)


# ---------------------------------------------------------------- invariants
@settings(max_examples=30, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n_corrections=st.integers(1, 3),
    k=st.integers(0, 11),
    sampling_rate=st.sampled_from([10.0, 50.0, 100.0, 200.0]),
    peg_length=st.floats(0.02, 0.3),
)
def test_invariants_over_seeds_rates_and_peg_lengths(seed, n_corrections, k,
                                                      sampling_rate, peg_length):
    label = error_type_label(*ERROR_TYPES[k])
    data = make_peg_in_hole(n_corrections=n_corrections, error_types=[label],
                            sampling_rate=sampling_rate, peg_length=peg_length,
                            random_state=seed)
    flange, quat = _expected_error_pose(ERROR_TYPES[k], peg_length)
    goal_pos, goal_q = _expected_goal_pose(peg_length)
    assert len(data.data) == n_corrections
    assert data.frame["mode"].nunique() >= min(2, n_corrections)
    for traj, duration in zip(data.data, data.frame["duration_s"]):
        assert 2.0 <= duration <= 8.0
        assert traj.shape[0] == round(duration * sampling_rate) + 1
        assert np.isfinite(traj).all()
        np.testing.assert_allclose(np.linalg.norm(traj[:, 3:], axis=1), 1.0, atol=1e-12)
        assert np.linalg.norm(traj[0, :3] - flange) < POS_TOL
        assert _angle_deg(traj[0, 3:], quat) < ANGLE_TOL_DEG
        assert np.linalg.norm(traj[-1, :3] - goal_pos) < POS_TOL
        assert _angle_deg(traj[-1, 3:], goal_q) < ANGLE_TOL_DEG


# ----------------------------------------------------------- argument checks
@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"n_corrections": 0}, ValueError, "n_corrections must be >= 1"),
        ({"n_corrections": 2.5}, TypeError, "n_corrections must be an int"),
        ({"n_corrections": True}, TypeError, "n_corrections must be an int"),
        ({"sampling_rate": 0}, ValueError, "sampling_rate must be finite and >= 1"),
        ({"sampling_rate": 0.5}, ValueError, "sampling_rate must be finite and >= 1"),
        ({"sampling_rate": float("nan")}, ValueError, "sampling_rate"),
        ({"sampling_rate": "100"}, TypeError, "sampling_rate must be a real number"),
        ({"peg_length": 0.0}, ValueError, "peg_length must be finite and > 0"),
        ({"peg_length": -0.1}, ValueError, "peg_length"),
        ({"peg_length": float("inf")}, ValueError, "peg_length"),
        ({"error_types": ["x-10_y+10"]}, ValueError, "unknown label 'x-10_y\\+10'"),
        ({"error_types": FIGURE2}, TypeError, "wrap a single label in a list"),
        ({"error_types": []}, ValueError, "error_types is empty"),
        ({"error_types": [FIGURE2, FIGURE2]}, ValueError, "twice"),
        ({"random_state": -1}, ValueError, "random_state must be >= 0"),
        ({"random_state": "seed"}, TypeError, "random_state"),
    ],
)
def test_bad_arguments_are_named(kwargs, error, match):
    with pytest.raises(error, match=match):
        make_peg_in_hole(**kwargs)


def test_load_peg_in_hole_takes_return_x_y_by_keyword_only():
    with pytest.raises(TypeError):
        load_peg_in_hole(True)
