"""The simulator's calibration script (benchmarks/calibrate_simulator.py) on a
tiny grid: what it computes, not how long it takes."""

import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import calibrate_simulator as cal  # noqa: E402
from skpih.datasets import HOLE_POSITION, PRESETS  # noqa: E402


def test_distance_to_paper_is_the_rms_of_the_differences():
    accuracy = pd.Series({"mean-rbf": 0.75, "dba-rbf": 27 / 36 - 1 / 36,
                          "mean-dtw": 1.0, "dba-dtw": 0.9})
    # differences to 75.00, 72.22, 97.22, 100 %: 0, 0, 2.78, -10 points
    expected = np.sqrt((0 + 0 + (100 / 36) ** 2 + 10 ** 2) / 4)
    assert cal.distance_to_paper(accuracy) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("peg_length", [0.1, 0.2])
def test_type_separation_is_the_closest_pair_of_flange_error_poses(peg_length):
    goal = Rotation.from_euler("x", 180, degrees=True)
    flanges = []
    for dx, dy, rx, ry, rz in PRESETS["paper"].error_types:
        rotation = Rotation.from_euler("xyz", [rx, ry, rz], degrees=True) * goal
        tip = np.array(HOLE_POSITION) + [dx / 1e3, dy / 1e3, 0.0]
        flanges.append(tip - rotation.apply([0.0, 0.0, peg_length]))
    flanges = np.array(flanges)
    distance = np.linalg.norm(flanges[:, None] - flanges[None], axis=-1)
    expected = distance[np.triu_indices(len(flanges), 1)].min()
    assert cal.type_separation(peg_length) == pytest.approx(expected, abs=1e-12)


def test_simulator_parameters_centre_the_ranges():
    params = cal.simulator_parameters({"peg_length": 0.2, "lift_spread": 0.01,
                                       "low_lift_centre": 0.02,
                                       "orientation_wobble": 1.5})
    assert params["lift_height"] == pytest.approx((cal.LIFT_CENTRE - 0.005,
                                                   cal.LIFT_CENTRE + 0.005))
    assert params["low_lift_height"] == pytest.approx((0.015, 0.025))
    assert (params["peg_length"], params["orientation_wobble"]) == (0.2, 1.5)


def test_quick_run_writes_the_table_best_point_first(tmp_path):
    assert cal.main(["--quick", "--out", str(tmp_path), "--jobs", "1"]) == 0
    frame = pd.read_csv(tmp_path / "calibration.csv")
    assert len(frame) == np.prod([len(v) for v in cal.QUICK_GRID.values()])
    assert frame["distance_pp"].is_monotonic_increasing
    assert frame[list(cal.CONFIGURATIONS)].apply(lambda c: c.between(0, 1)).all().all()
    text = (tmp_path / "calibration_results.md").read_text(encoding="utf-8")
    assert "Chosen (the best admissible point)" in text
    command = f"python benchmarks/calibrate_simulator.py --quick --out {tmp_path} --jobs 1"
    assert f"```\n{command}\n```" in text and "\nMachine: " in text
    assert text.count("\n| ") == 3 + len(frame)  # header, rule, paper row, points
