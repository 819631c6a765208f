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

from skpih._utils.validation import check_trajectories
from skpih.datasets import (
    CORRECTION_MODES,
    DEFAULT_RANDOM_STATE,
    ERROR_TYPES,
    GOAL_QUATERNION,
    HOLE_POSITION,
    INSERTION_DEPTH,
    PRESETS,
    START_HEIGHT,
    SimulatorPreset,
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


PAPER_LENGTH = PRESETS["paper"].peg_length
ADVERSE_TYPES = PRESETS["adverse"].error_types


@pytest.fixture(scope="module", params=["paper", "adverse"])
def db(request):
    """The embedded data of each preset."""
    return load_peg_in_hole(preset=request.param)


@pytest.fixture(scope="module")
def paper():
    return load_peg_in_hole()


@pytest.fixture(scope="module")
def adverse():
    return load_peg_in_hole(preset="adverse")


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


def _table(db):
    """offsets by label of a data set's preset"""
    return dict(zip(db.preset.labels, db.preset.error_types))


# ---------------------------------------------------------------- the tables
@pytest.mark.parametrize("name", ["paper", "adverse"])
def test_tables_have_12_distinct_types_with_offsets_of_10_and_the_papers_two(name):
    table = PRESETS[name].error_types
    assert len(table) == 12 and len(set(table)) == 12
    assert all(v in (-10, 0, 10) for row in table for v in row)
    # the types the paper names: Figure 2 and the RBF method's failure
    assert (-10, 10, 0, 0, 0) in table
    assert (-10, 0, 0, 10, 0) in table
    # a 10 mm offset of the tip, or a rotation, or both; never no error
    assert (0, 0, 0, 0, 0) not in table


def test_error_types_is_the_default_presets_table(paper):
    assert ERROR_TYPES == PRESETS["paper"].error_types
    assert list(paper.error_types.columns) == ["dx_mm", "dy_mm", "rx_deg", "ry_deg", "rz_deg"]
    np.testing.assert_array_equal(paper.error_types.to_numpy(), np.array(ERROR_TYPES, float))


def test_labels_encode_the_offsets(db):
    def fmt(v):
        return "0" if v == 0 else ("+" if v > 0 else "-") + str(abs(v))

    table = db.preset.error_types
    expected = [f"x{fmt(a)}_y{fmt(b)}_rx{fmt(c)}_ry{fmt(d)}_rz{fmt(e)}"
                for a, b, c, d, e in table]
    assert list(db.error_types.index) == expected
    assert [error_type_label(*row) for row in table] == expected
    assert list(db.preset.labels) == expected
    assert FIGURE2 in expected and RBF_FAILURE in expected


def _flange_separations(table, peg_length):
    """Pairwise distances of the flange positions at the error poses."""
    flanges = np.array([_expected_error_pose(o, peg_length)[0] for o in table])
    diff = flanges[:, None] - flanges[None]
    distance = np.linalg.norm(diff, axis=-1)
    return distance[np.triu_indices(len(table), 1)]


def test_paper_preset_types_start_at_least_6_mm_apart():
    separations = _flange_separations(PRESETS["paper"].error_types, PAPER_LENGTH)
    assert separations.min() >= 6e-3


def test_paper_preset_separation_is_measured_on_the_simulated_error_poses(paper):
    ends = np.array([traj[-1, :3] for traj in paper.error_trajectories.values()])
    distance = np.linalg.norm(ends[:, None] - ends[None], axis=-1)
    assert distance[np.triu_indices(len(ends), 1)].min() >= 6e-3


def test_adverse_preset_has_types_at_one_flange_position():
    # a rotation about the vertical peg axis moves no point on it: with the
    # adverse table two types start at the same flange position
    separations = _flange_separations(ADVERSE_TYPES, PRESETS["adverse"].peg_length)
    assert separations.min() < 1e-9
    assert (10, 10, 0, 0, 0) in ADVERSE_TYPES and (10, 10, 0, 0, -10) in ADVERSE_TYPES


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
    assert "SIMULATED" in db.DESCR and repr(db.preset.name) in db.DESCR
    assert isinstance(db.preset, SimulatorPreset)
    X, y = load_peg_in_hole(return_X_y=True, preset=db.preset.name)
    assert len(X) == 120
    np.testing.assert_array_equal(y, db.target)


def test_output_is_already_in_the_converters_internal_form(db):
    converted, layout = check_trajectories(db.data)
    assert layout == "pose"
    for a, b in zip(db.data, converted):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)


# ------------------------------------------------------------------ physics
@pytest.mark.parametrize("preset, peg_length", [("paper", None), ("paper", 0.1),
                                                ("adverse", None), ("adverse", 0.25)])
def test_error_trajectories_go_from_the_start_pose_to_the_error_pose(preset, peg_length):
    data = make_peg_in_hole(n_corrections=1, peg_length=peg_length, random_state=0,
                            preset=preset)
    peg_length = PRESETS[preset].peg_length if peg_length is None else peg_length
    assert data.preset.peg_length == peg_length
    start_rot = _rotation(GOAL_QUATERNION)
    start = (np.array(HOLE_POSITION) + [0.0, 0.0, START_HEIGHT]
             - start_rot.apply([0.0, 0.0, peg_length]))
    for offsets in PRESETS[preset].error_types:
        traj = data.error_trajectories[error_type_label(*offsets)]
        flange, quat = _expected_error_pose(offsets, peg_length)
        # the robot's motion: exact, no tremor
        np.testing.assert_allclose(traj[-1, :3], flange, rtol=0, atol=1e-12)
        assert _angle_deg(traj[-1, 3:], quat) < 1e-6
        np.testing.assert_allclose(traj[0, :3], start, rtol=0, atol=1e-12)
        assert _angle_deg(traj[0, 3:], GOAL_QUATERNION) < 1e-6


@pytest.mark.parametrize("preset, peg_length", [("paper", None), ("paper", 0.1),
                                                ("adverse", None), ("adverse", 0.25)])
def test_corrections_start_at_the_error_pose_and_end_inserted(preset, peg_length):
    data = make_peg_in_hole(n_corrections=3, peg_length=peg_length, random_state=1,
                            preset=preset)
    peg_length = data.preset.peg_length
    goal_pos, goal_q = _expected_goal_pose(peg_length)
    np.testing.assert_allclose(data.goal_pose[:3], goal_pos, rtol=0, atol=1e-12)
    assert _angle_deg(data.goal_pose[3:], goal_q) < 1e-6
    offsets = _table(data)
    for traj, label in zip(data.data, data.target):
        flange, quat = _expected_error_pose(offsets[label], peg_length)
        assert np.linalg.norm(traj[0, :3] - flange) < POS_TOL
        assert _angle_deg(traj[0, 3:], quat) < ANGLE_TOL_DEG
        assert np.linalg.norm(traj[-1, :3] - goal_pos) < POS_TOL
        assert _angle_deg(traj[-1, 3:], goal_q) < ANGLE_TOL_DEG


def test_orientation_errors_move_the_flange_position(db):
    # same tip offset, +10 deg about y: the flange sits peg_length up the
    # tilted axis, L * sin(10 deg) away along x and L * (1 - cos(10 deg)) lower
    length = db.preset.peg_length
    tilted = db.error_trajectories[RBF_FAILURE][-1]
    upright = _expected_error_pose((-10, 0, 0, 0, 0), length)[0]
    shift = length * np.sin(np.radians(10.0))
    assert abs(abs(tilted[0] - upright[0]) - shift) < 1e-9
    assert abs((upright[2] - tilted[2]) - length * (1 - np.cos(np.radians(10.0)))) < 1e-9


def test_tremor_has_the_stated_size_at_the_goal(db):
    goal_pos, goal_q = _expected_goal_pose(db.preset.peg_length)
    ends = np.array([t[-1] for t in db.data])
    pos_rms = np.sqrt(np.mean((ends[:, :3] - goal_pos) ** 2))
    rotvec = (_rotation(goal_q).inv() * _rotation(ends[:, 3:])).as_rotvec()
    rot_rms = np.degrees(np.sqrt(np.mean(rotvec**2)))
    low, high = db.preset.position_tremor
    assert low < pos_rms < high * 1.2
    low, high = db.preset.orientation_tremor
    assert low < rot_rms < high * 1.2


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


def test_paper_preset_raises_most_corrections_and_lowers_a_minority(paper):
    # Figure 2: most corrections raise the arm alike, a minority take lower
    # paths; sliding along the surface is not a mode
    counts = paper.frame["mode"].value_counts()
    assert set(counts.index) == {"lift", "low_lift"}
    assert counts["lift"] > 2 * counts["low_lift"]
    per_type = pd.crosstab(paper.frame["label"], paper.frame["mode"])
    assert (per_type > 0).all().all()  # every type shows both
    # the strategies are drawn independently per correction: lifting is the
    # most frequent strategy of most types, not necessarily of all
    assert (per_type["lift"] > per_type["low_lift"]).sum() >= 10


def test_adverse_preset_lifts_and_slides_upright_types(adverse):
    upright = [error_type_label(*o) for o in ADVERSE_TYPES if not any(o[2:])]
    used = adverse.frame[adverse.frame["label"].isin(upright)]["mode"]
    assert set(used) == {"lift", "slide"}
    assert set(adverse.frame["mode"]) == {"lift", "slide", "rotate_first",
                                          "simultaneous"}


def test_raise_heights_follow_the_mode(db):
    # the flange rises by the raise of its strategy (the over-the-hole via
    # point sits at 0.7-1.2 times it; straightening a 10 deg tilt lifts the
    # flange by L (1 - cos 10 deg) more; tremor adds below 1 mm); strategies
    # on the surface do not rise
    preset = db.preset
    straighten = preset.peg_length * (1 - np.cos(np.radians(10.0)))
    for traj, mode in zip(db.data, db.frame["mode"]):
        rise = traj[:, 2].max() - traj[0, 2]
        if mode in ("lift", "low_lift"):
            low, high = preset.lift_height if mode == "lift" else preset.low_lift_height
            assert 0.9 * low - 1e-3 <= rise <= 1.2 * high + straighten + 1e-3
        else:
            tip_rise = _tip(traj, preset.peg_length)[:, 2].max() - HOLE_POSITION[2]
            assert tip_rise < 1.5e-3  # the tip stays on the surface


def _half_times(traj, offsets, peg_length):
    tip = _tip(traj, peg_length)
    lateral = np.linalg.norm(tip[:, :2] - np.array(HOLE_POSITION[:2]), axis=1)
    lateral0 = np.hypot(offsets[0], offsets[1]) / 1000.0
    angle = _angle_deg(traj[:, 3:], GOAL_QUATERNION)
    angle0 = np.linalg.norm(offsets[2:])
    t_lateral = np.argmax(lateral <= 0.5 * lateral0)
    t_angle = np.argmax(angle <= 0.5 * angle0)
    return t_lateral, t_angle


def test_order_of_rotation_and_translation_follows_the_mode():
    db = load_peg_in_hole(preset="adverse")
    table = _table(db)
    seen = set()
    for traj, label, mode in zip(db.data, db.target, db.frame["mode"]):
        if mode not in ("slide", "rotate_first", "simultaneous"):
            continue
        if not any(table[label][2:]):
            continue
        seen.add(mode)
        t_lateral, t_angle = _half_times(traj, table[label], db.preset.peg_length)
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
                            random_state=3, preset=db.preset.name)
    d = slow.frame["duration_s"].to_numpy()
    assert ((d >= 2.0) & (d <= 8.0)).all()
    np.testing.assert_allclose(d, (slow.frame["n_samples"] - 1) / 25.0)


def _wobble_angles(wobble, seed=4, label=RBF_FAILURE):
    """Angle (rad) of each sample's orientation against the same correction
    without wobble (same seed: every other draw is the same)."""
    kwargs = dict(n_corrections=3, error_types=[label], random_state=seed)
    plain = make_peg_in_hole(orientation_wobble=0.0, **kwargs)
    wobbled = make_peg_in_hole(orientation_wobble=wobble, **kwargs)
    out = []
    for a, b in zip(plain.data, wobbled.data):
        # positions: the hand rotates the flange about itself
        np.testing.assert_array_equal(a[:, :3], b[:, :3])
        relative = _rotation(b[:, 3:]) * _rotation(a[:, 3:]).inv()
        out.append(relative.magnitude())
    return out


def test_orientation_wobble_rotates_the_flange_only_during_the_motion():
    for angles in _wobble_angles(2.0):
        assert angles[:5].max() < 1e-12 and angles[-5:].max() < 1e-12  # dwells
        assert angles.max() > np.radians(0.1)


def test_orientation_wobble_scales_with_its_parameter():
    # the wobble's amplitudes are normal with the parameter as their scale
    for small, large in zip(_wobble_angles(1.0), _wobble_angles(3.0)):
        np.testing.assert_allclose(large, 3.0 * small, rtol=1e-6, atol=1e-12)


def test_orientation_wobble_has_the_stated_size():
    # peak of |a1 sin(pi u) + a2 sin(2 pi u)| with a1, a2 ~ N(0, s^2 I3):
    # its mean over many corrections is between s and 3 s
    data = make_peg_in_hole(n_corrections=40, error_types=[FIGURE2], random_state=5,
                            orientation_wobble=0.0)
    wobbled = make_peg_in_hole(n_corrections=40, error_types=[FIGURE2], random_state=5,
                               orientation_wobble=2.0)
    peaks = [np.degrees((_rotation(b[:, 3:]) * _rotation(a[:, 3:]).inv()).magnitude().max())
             for a, b in zip(data.data, wobbled.data)]
    assert 2.0 < np.mean(peaks) < 6.0


# -------------------------------------------------------------- presets
def test_keywords_default_to_the_preset_and_override_it():
    for name, preset in PRESETS.items():
        assert make_peg_in_hole(n_corrections=1, error_types=[FIGURE2], random_state=0,
                                preset=name).preset == preset
    custom = make_peg_in_hole(
        n_corrections=4, error_types=[FIGURE2], random_state=0, preset="adverse",
        peg_length=0.3, lift_height=(0.02, 0.02), orientation_wobble=1.5,
        strategy_probabilities={"lift": 1.0}, dwell=(0.5, 0.5), duration=(3.0, 4.0),
        position_tremor=(2e-4, 2e-4), orientation_tremor=(0.2, 0.2),
        hand_speeds=(0.05, 20.0), via_scatter=0.001, low_lift_height=(0.01, 0.02))
    p = custom.preset
    assert (p.peg_length, p.lift_height, p.orientation_wobble) == (0.3, (0.02, 0.02), 1.5)
    assert p.strategy_probabilities == {"upright": {"lift": 1.0}, "rotated": {"lift": 1.0}}
    assert (p.dwell, p.duration, p.hand_speeds, p.via_scatter) == (
        (0.5, 0.5), (3.0, 4.0), (0.05, 20.0), 0.001)
    assert p.error_types == ADVERSE_TYPES  # the table stays the preset's
    assert set(custom.frame["mode"]) == {"lift"}
    d = custom.frame["duration_s"].to_numpy()
    assert ((d >= 3.0) & (d <= 4.0)).all()
    for traj in custom.data:  # every raise exactly 2 cm (+ tremor)
        assert abs(traj[:, 2].max() - traj[0, 2] - 0.02) < 0.02 * 0.2 + 1e-3
    # an override changes the data, the preset alone does not
    a = make_peg_in_hole(n_corrections=2, error_types=[FIGURE2], random_state=0)
    b = make_peg_in_hole(n_corrections=2, error_types=[FIGURE2], random_state=0,
                         peg_length=PAPER_LENGTH)
    c = make_peg_in_hole(n_corrections=2, error_types=[FIGURE2], random_state=0,
                         peg_length=PAPER_LENGTH + 0.01)
    assert all(np.array_equal(x, z) for x, z in zip(a.data, b.data))
    assert not any(np.array_equal(x, z) for x, z in zip(a.data, c.data))


def test_flat_strategy_probabilities_drop_rotation_strategies_for_upright_types():
    data = make_peg_in_hole(n_corrections=6, random_state=0, preset="adverse",
                            strategy_probabilities={"slide": 1.0, "rotate_first": 1.0})
    probs = data.preset.strategy_probabilities
    assert probs == {"upright": {"slide": 1.0},
                     "rotated": {"slide": 0.5, "rotate_first": 0.5}}
    table = _table(data)
    upright = [table[label][2:] == (0, 0, 0) for label in data.target]
    assert set(data.frame["mode"][upright]) == {"slide"}


def test_a_simulator_preset_object_can_be_simulated():
    preset = PRESETS["adverse"]
    a = make_peg_in_hole(n_corrections=2, random_state=3, preset=preset)
    b = make_peg_in_hole(n_corrections=2, random_state=3, preset="adverse")
    assert all(np.array_equal(x, z) for x, z in zip(a.data, b.data))


# -------------------------------------------------------------- determinism
@pytest.mark.parametrize("preset", ["paper", "adverse"])
def test_same_seed_same_data_different_seed_different_data(preset):
    a = make_peg_in_hole(n_corrections=3, random_state=5, preset=preset)
    b = make_peg_in_hole(n_corrections=3, random_state=5, preset=preset)
    c = make_peg_in_hole(n_corrections=3, random_state=6, preset=preset)
    assert all(np.array_equal(x, z) for x, z in zip(a.data, b.data))
    pd.testing.assert_frame_equal(a.frame, b.frame)
    assert not all(x.shape == z.shape and np.array_equal(x, z)
                   for x, z in zip(a.data, c.data))
    gen = make_peg_in_hole(n_corrections=2, random_state=np.random.default_rng(1),
                           preset=preset)
    assert len(gen.data) == 24


def test_presets_differ():
    a = load_peg_in_hole()
    b = load_peg_in_hole(preset="adverse")
    assert not any(x.shape == z.shape and np.array_equal(x, z)
                   for x, z in zip(a.data, b.data))


def test_default_is_the_documented_seed_and_the_paper_preset(db):
    again = make_peg_in_hole(random_state=DEFAULT_RANDOM_STATE, preset=db.preset.name)
    assert all(np.array_equal(x, z) for x, z in zip(db.data, again.data))
    for label in db.error_trajectories:
        np.testing.assert_array_equal(db.error_trajectories[label],
                                      again.error_trajectories[label])
    default = load_peg_in_hole()
    assert default.preset.name == "paper"
    assert make_peg_in_hole(n_corrections=1, random_state=0).preset.name == "paper"


def test_a_type_does_not_depend_on_the_other_types_requested(db):
    name = db.preset.name
    one = make_peg_in_hole(error_types=[RBF_FAILURE], random_state=DEFAULT_RANDOM_STATE,
                           preset=name)
    full = [t for t, label in zip(db.data, db.target) if label == RBF_FAILURE]
    assert all(np.array_equal(x, z) for x, z in zip(one.data, full))
    more = make_peg_in_hole(n_corrections=12, error_types=[RBF_FAILURE],
                            random_state=DEFAULT_RANDOM_STATE, preset=name)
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
            f"for t in load_peg_in_hole(preset={db.preset.name!r}).data:\n"
            "    h.update(np.ascontiguousarray(t).tobytes())\n"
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
    preset=st.sampled_from(["paper", "adverse"]),
)
def test_invariants_over_seeds_rates_and_peg_lengths(seed, n_corrections, k,
                                                      sampling_rate, peg_length, preset):
    offsets = PRESETS[preset].error_types[k]
    data = make_peg_in_hole(n_corrections=n_corrections, error_types=[error_type_label(*offsets)],
                            sampling_rate=sampling_rate, peg_length=peg_length,
                            random_state=seed, preset=preset)
    flange, quat = _expected_error_pose(offsets, peg_length)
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
        # the paper table has no (+10, +10, rz -10): it moved to the hole centre
        ({"error_types": ["x+10_y+10_rx0_ry0_rz-10"]}, ValueError, "unknown label"),
        ({"random_state": -1}, ValueError, "random_state must be >= 0"),
        ({"random_state": "seed"}, TypeError, "random_state"),
        ({"preset": "recorded"}, ValueError, "preset must be one of \\['adverse', 'paper'\\]"),
        ({"preset": 1}, TypeError, "preset must be one of"),
        ({"lift_height": 0.03}, TypeError, "lift_height must be a pair"),
        ({"lift_height": (0.04, 0.03)}, ValueError, "lift_height must have low <= high"),
        ({"lift_height": (0.0, 0.03)}, ValueError, "lift_height\\[0\\] must be finite and > 0"),
        ({"low_lift_height": (0.01, float("nan"))}, ValueError, "low_lift_height\\[1\\]"),
        ({"dwell": (-0.1, 0.5)}, ValueError, "dwell\\[0\\] must be finite and >= 0"),
        ({"dwell": "long"}, TypeError, "dwell must be a pair"),
        ({"duration": (0.0, 8.0)}, ValueError, "duration\\[0\\]"),
        ({"orientation_wobble": -1.0}, ValueError, "orientation_wobble must be finite and >= 0"),
        ({"orientation_wobble": "big"}, TypeError, "orientation_wobble must be a real number"),
        ({"position_tremor": (3e-4, 1e-4)}, ValueError, "position_tremor must have low"),
        ({"orientation_tremor": (0.1,)}, TypeError, "orientation_tremor must be a pair"),
        ({"hand_speeds": (0.0, 12.0)}, ValueError, "hand_speeds\\[0\\] must be finite and > 0"),
        ({"via_scatter": -0.001}, ValueError, "via_scatter must be finite and >= 0"),
        ({"strategy_probabilities": {"hover": 1.0}}, ValueError, "unknown strategy 'hover'"),
        ({"strategy_probabilities": {"lift": -1.0}}, ValueError,
         "strategy_probabilities\\['upright'\\]\\['lift'\\] must be finite and >= 0"),
        ({"strategy_probabilities": {"lift": 0.0}}, ValueError, "no strategy a positive"),
        ({"strategy_probabilities": {"rotate_first": 1.0}}, ValueError,
         "'upright'\\] gives no strategy a positive probability"),
        ({"strategy_probabilities": {"upright": {"simultaneous": 1.0},
                                     "rotated": {"lift": 1.0}}},
         ValueError, "'simultaneous' needs an orientation error"),
        ({"strategy_probabilities": [("lift", 1.0)]}, TypeError, "strategy_probabilities must be"),
    ],
)
def test_bad_arguments_are_named(kwargs, error, match):
    with pytest.raises(error, match=match):
        make_peg_in_hole(**kwargs)


def test_load_peg_in_hole_takes_its_arguments_by_keyword_only():
    with pytest.raises(TypeError):
        load_peg_in_hole(True)
    with pytest.raises(ValueError, match="preset must be one of"):
        load_peg_in_hole(preset="recorded")
    with pytest.raises(TypeError, match="takes a preset name"):
        load_peg_in_hole(preset=PRESETS["paper"])
