#!/usr/bin/env python
"""Calibrate the free parameters of the simulator's ``paper`` preset.

The paper gives no number for four of the simulator's modelling choices: the
distance from the recorded flange frame to the peg tip (``peg_length``), the
spread of the operators' raise (``lift_height``, a range of width
``lift_spread`` centred on 3.5 cm), the height of the minority of lower paths
of its Figure 2 (``low_lift_height``, a range 1 cm wide) and the wobble of
the hand's orientation (``orientation_wobble``). This script sweeps them on
a grid, simulates a data set for each grid point (the ``paper`` preset with
the point's values; several seeds, none of them the embedded data set's),
runs the paper's four configurations (mean-rbf, dba-rbf, mean-dtw, dba-dtw)
with the paper's protocol (7/3 split per type, repeated) on the *same* data,
and reports the distance to the paper's four accuracies (75.00, 72.22,
97.22 and 100 %): the root mean square of the differences, in percentage
points. Grid points at which two error types start less than 6 mm apart
(flange positions at the error poses) are reported but never chosen.

The calibration is global: one data set per point serves every
configuration, and the simulator does not know which method will run on it.
The preset takes the values of the best point; ``skpih.datasets.PRESETS``
records them, and the table this script writes is shown on the model card
of the user guide.

Usage::

    python benchmarks/calibrate_simulator.py                # full grid, writes docs/
    python benchmarks/calibrate_simulator.py --quick        # 2 points, 1 seed: a smoke run
    python benchmarks/calibrate_simulator.py --out DIR --jobs 2 --seeds 0 1 --repeats 10

Writes ``calibration.csv`` (every grid point) and ``calibration_results.md``
(the best points and the chosen values) to ``--out`` (default ``docs/``
for the full grid, a temporary folder for ``--quick``).
"""

import itertools
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy.spatial.distance import pdist  # noqa: E402

from benchmarks.pages import argument_parser, command_line, header, \
    output_folder, publish  # noqa: E402

from skpih.datasets import make_peg_in_hole  # noqa: E402
from skpih.experiments import (PAPER_ACCURACY, run_classification,  # noqa: E402
                               summarize_classification)

CONFIGURATIONS = ("mean-rbf", "dba-rbf", "mean-dtw", "dba-dtw")
LIFT_CENTRE = 0.035  # m, an assumption (the middle of the adverse preset's 1-6 cm)
LOW_WIDTH = 0.01     # m, width of the lower paths' range
MIN_SEPARATION = 0.006  # m

# The grid: peg lengths of a Franka Hand holding a peg (its fingertips are
# about 0.1 m below the flange); raise spreads from 0.5 to 2 cm; lower paths
# centred at least 1 cm below the raise's centre (a lower path must stay
# lower); wobbles between QUICK_GRID's 0 and 4 deg, on either side of the
# paper's RBF accuracies.
GRID = {
    "peg_length": (0.15, 0.2, 0.25),
    "lift_spread": (0.005, 0.01, 0.02),
    "low_lift_centre": (0.01, 0.015, 0.02, 0.025),
    "orientation_wobble": (1.0, 1.5, 2.0, 2.5, 3.0),
}
QUICK_GRID = {
    "peg_length": (0.2,),
    "lift_spread": (0.01,),
    "low_lift_centre": (0.02,),
    "orientation_wobble": (0.0, 4.0),
}


def simulator_parameters(point):
    """``make_peg_in_hole`` keywords of a grid point."""
    half = point["lift_spread"] / 2
    low = point["low_lift_centre"]
    return {
        "peg_length": point["peg_length"],
        "lift_height": (LIFT_CENTRE - half, LIFT_CENTRE + half),
        "low_lift_height": (low - LOW_WIDTH / 2, low + LOW_WIDTH / 2),
        "orientation_wobble": point["orientation_wobble"],
    }


def type_separation(peg_length):
    """Smallest distance (m) between the flange positions of two error types
    at their error poses (the end of the error trajectories: no tremor)."""
    data = make_peg_in_hole(n_corrections=1, peg_length=peg_length,
                            random_state=0)
    ends = np.array([traj[-1, :3] for traj in data.error_trajectories.values()])
    return float(pdist(ends).min())


def evaluate(point, seeds, n_repeats, n_jobs):
    """Mean accuracy of the four configurations over seeds and splits."""
    params = simulator_parameters(point)
    accuracies = []
    for seed in seeds:
        data = make_peg_in_hole(random_state=seed, **params)
        runs = run_classification(data, n_repeats=n_repeats,
                                  configurations=list(CONFIGURATIONS),
                                  random_state=0, n_jobs=n_jobs)
        summary = summarize_classification(runs).set_index("configuration")
        accuracies.append(summary["accuracy_mean"])
    return pd.concat(accuracies, axis=1).mean(axis=1)


def distance_to_paper(accuracy):
    """RMS difference (percentage points) to the paper's four figures."""
    diff = [100 * (accuracy[name] - PAPER_ACCURACY[name])
            for name in CONFIGURATIONS]
    return float(np.sqrt(np.mean(np.square(diff))))


def calibrate(grid, seeds, n_repeats, n_jobs, progress=True):
    """Evaluate every grid point; return one row per point, best first."""
    names = list(grid)
    separation = {length: type_separation(length)
                  for length in grid["peg_length"]}
    rows = []
    points = list(itertools.product(*grid.values()))
    start = time.perf_counter()
    for k, values in enumerate(points):
        point = dict(zip(names, values))
        accuracy = evaluate(point, seeds, n_repeats, n_jobs)
        rows.append({
            **point,
            **{name: float(accuracy[name]) for name in CONFIGURATIONS},
            "distance_pp": distance_to_paper(accuracy),
            "separation_mm": 1e3 * separation[point["peg_length"]],
        })
        if progress:
            elapsed = time.perf_counter() - start
            print(f"[{k + 1}/{len(points)}, {elapsed:.0f} s] {point} -> "
                  f"{rows[-1]['distance_pp']:.2f} pp", file=sys.stderr)
    frame = pd.DataFrame(rows)
    frame["admissible"] = frame["separation_mm"] >= 1e3 * MIN_SEPARATION
    return frame.sort_values(["admissible", "distance_pp"],
                             ascending=[False, True]).reset_index(drop=True)


def _percent(x):
    return f"{100 * x:.1f}"


def format_markdown(frame, seeds, n_repeats, command, n_best=12, machine=None):
    """The calibration table and the chosen values, as markdown."""
    best = frame[frame["admissible"]].iloc[0]
    params = simulator_parameters(best)
    lines = [
        *header("Calibration of the simulator's `paper` preset", command, machine),
        f"{len(frame)} grid points, "
        f"{len(seeds)} simulated data sets per point (seeds "
        f"{', '.join(map(str, seeds))}), the paper's protocol repeated over "
        f"{n_repeats} random 7/3 splits on each. Distance: root mean square "
        "of the differences to the paper's four accuracies, in percentage "
        "points. A point is admissible when every pair of error types starts "
        f"at least {1e3 * MIN_SEPARATION:.0f} mm apart.",
        "",
        "Chosen (the best admissible point): "
        f"`peg_length={params['peg_length']}`, "
        f"`lift_height=({params['lift_height'][0]:.4g}, "
        f"{params['lift_height'][1]:.4g})`, "
        f"`low_lift_height=({params['low_lift_height'][0]:.4g}, "
        f"{params['low_lift_height'][1]:.4g})`, "
        f"`orientation_wobble={params['orientation_wobble']}`.",
        "",
        "| peg length (m) | lift spread (cm) | lower paths (cm) | wobble (deg) "
        "| mean-rbf | dba-rbf | mean-dtw | dba-dtw | distance (pp) "
        "| separation (mm) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        "| paper | | | | 75.0 | 72.2 | 97.2 | 100.0 | 0 | |",
    ]
    for _, row in frame.head(n_best).iterrows():
        accuracies = " | ".join(_percent(row[name]) for name in CONFIGURATIONS)
        lines.append(
            f"| {row['peg_length']:g} | {100 * row['lift_spread']:.1f} "
            f"| {100 * row['low_lift_centre']:.1f} "
            f"| {row['orientation_wobble']:g} | {accuracies} "
            f"| {row['distance_pp']:.2f} | {row['separation_mm']:.1f} |"
        )
    return lines


def main(argv=None):
    parser = argument_parser(__doc__, "two grid points, one seed, 2 splits")
    parser.add_argument("--seeds", type=int, nargs="+", default=None,
                        help="seeds of the simulated data sets (default 0 1)")
    parser.add_argument("--repeats", type=int, default=None,
                        help="random splits per data set (default 10)")
    parser.add_argument("--jobs", type=int, default=-1,
                        help="joblib worker processes of the experiment (default "
                             "-1: all cores)")
    args = parser.parse_args(argv)
    grid = QUICK_GRID if args.quick else GRID
    seeds = args.seeds or ([0] if args.quick else [0, 1])
    n_repeats = args.repeats or (2 if args.quick else 10)
    out = output_folder(args.out, args.quick, "calibration")
    command = command_line("calibrate_simulator.py", argv)
    frame = calibrate(grid, seeds, n_repeats, args.jobs)
    frame.to_csv(out / "calibration.csv", index=False)
    print(f"written: {out / 'calibration.csv'}", file=sys.stderr)
    publish(format_markdown(frame, seeds, n_repeats, command), out,
            "calibration_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
