"""Edges of the experiment's protocol: the prefixes of early recognition."""

import numpy as np
import pytest

from skpih.experiments._protocol import PREFIX_FRACTIONS, prefix


@pytest.mark.parametrize("n, fraction, expected", [
    (10, 0.25, 2),   # round(2.5) = 2 (to even)
    (10, 0.1, 2),    # one sample is raised to the two a prefix needs
    (10, 0.149, 2),  # round(1.49) = 1, raised to 2
    (10, 0.35, 4),   # round(3.5) = 4
    (10, 1.0, 10),
    (2, 0.25, 2),
    (1, 0.25, 1),    # never longer than the trajectory
])
def test_a_prefix_holds_the_rounded_fraction_and_at_least_two_samples(
        n, fraction, expected):
    trajectory = np.arange(3.0 * n).reshape(n, 3)
    out = prefix(trajectory, fraction)
    assert out.shape == (expected, 3)
    np.testing.assert_array_equal(out, trajectory[:expected])


def test_the_whole_correction_is_the_last_fraction():
    assert PREFIX_FRACTIONS[-1] == 1.0
    assert list(PREFIX_FRACTIONS) == sorted(PREFIX_FRACTIONS)


@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_reproduce_generates_the_held_out_types_of_simulated_data(tmp_path):
    from skpih.datasets import make_peg_in_hole
    from skpih.experiments import default_configurations, reproduce
    from skpih.generation import StrategyGenerator, evaluate_leave_type_out

    data = make_peg_in_hole(n_corrections=4, random_state=0, error_types=[
        "x-10_y+10_rx0_ry0_rz0", "x+10_y0_rx0_ry0_rz0", "x0_y-10_rx0_ry0_rz0"])
    configurations = {"dba-dtw": default_configurations(
        n_waypoints=30, n_kernels=8,
        averaging_params={"max_iter": 3})["dba-dtw"]}
    results = reproduce(data, n_repeats=1, train_size=3, progress=False,
                        configurations=configurations, out=tmp_path / "out")
    # the report's table is the default generator's
    expected = evaluate_leave_type_out(
        data, generators={"default": StrategyGenerator(random_state=0)})
    np.testing.assert_allclose(
        results["generation"]["normalized_dtw"].to_numpy(),
        expected["normalized_dtw"].to_numpy())
    text = (tmp_path / "out" / "results.md").read_text()
    assert "## Generation (leave one error type out)" in text
    assert (tmp_path / "out" / "generation.png").stat().st_size > 0
    assert (tmp_path / "out" / "generation_runs.csv").exists()


def test_recorded_data_get_no_generation_table():
    from skpih.datasets import make_peg_in_hole
    from skpih.experiments._report import generation_tasks

    data = make_peg_in_hole(n_corrections=3, random_state=0)
    assert generation_tasks((data.data, data.target), 0) == []
    assert len(generation_tasks(data, 0)) == 1
