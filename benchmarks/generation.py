"""Generating the correction of an undemonstrated error type, measured.

Two measurements, written to ``docs/generation_results.md``:

1. Leave one error type out on the embedded data of both presets
   (``skpih.generation.evaluate_leave_type_out``): every generator is
   fitted on the corrections of the other eleven types, generates the
   correction for the held-out type's error pose, and is compared with that
   type's real corrections (normalised per-axis DTW to the nearest one,
   end-point error, the geometric insertion check). Generators: the three
   of ``default_generators()`` (the nearest type's DBA prototype moved to
   the new pose, a linear regression on the generator's representation,
   the default ``StrategyGenerator``); ``--extras`` adds variants
   (per-type means instead of DBA prototypes, one strategy, kernel ridge,
   locally weighted regression, the prototype translated without blending).
2. Timings on the full embedded data (120 corrections): ``fit`` (best of
   ``--repeats``) and ``generate`` of one correction (median of 200 calls),
   compiled and warm.

Usage::

    python benchmarks/generation.py              # both parts, about 40 s
    python benchmarks/generation.py --extras     # with the variants, about 90 s
    python benchmarks/generation.py --quick      # paper preset, into a temp folder
"""

import inspect
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sklearn.linear_model import LinearRegression  # noqa: E402

from benchmarks.pages import (  # noqa: E402
    argument_parser,
    best_time,
    command_line,
    header,
    output_folder,
    publish,
    table,
)
from skpih.datasets import load_peg_in_hole  # noqa: E402
from skpih.generation import (  # noqa: E402
    PrototypeGenerator,
    StrategyGenerator,
    check_insertion,
    default_generators,
    evaluate_leave_type_out,
    summarize_leave_type_out,
)

_CHECK = inspect.signature(check_insertion).parameters
CLEARANCE = _CHECK["clearance"].default
SURFACE_TOLERANCE = _CHECK["tolerance"].default

PRESETS = ("paper", "adverse")


def generators(extras):
    chosen = dict(default_generators(random_state=0))
    if extras:
        chosen.update({
            "prototype, translated": PrototypeGenerator(shift="translate"),
            "linear, per-type means": StrategyGenerator(
                regressor=LinearRegression(), average="mean", random_state=0),
            "gp, per-type means": StrategyGenerator(average="mean", random_state=0),
            "gp, one strategy": StrategyGenerator(n_modes=1, random_state=0),
            "kernel_ridge": StrategyGenerator(regressor="kernel_ridge", random_state=0),
            "lwr": StrategyGenerator(regressor="lwr", random_state=0),
        })
    return chosen


def leave_type_out(presets, extras):
    frames = []
    for preset in presets:
        start = time.perf_counter()
        frames.append(evaluate_leave_type_out(preset=preset,
                                              generators=generators(extras)))
        print(f"  {preset}: {time.perf_counter() - start:.1f} s", flush=True)
    return pd.concat(frames, ignore_index=True)


def timings(presets, repeats):
    rows = []
    for preset in presets:
        db = load_peg_in_hole(preset=preset)
        for name, make in (("gp (default)", lambda: StrategyGenerator(random_state=0)),
                           ("kernel_ridge", lambda: StrategyGenerator(
                               regressor="kernel_ridge", random_state=0)),
                           ("lwr", lambda: StrategyGenerator(regressor="lwr",
                                                             random_state=0))):
            model = make().fit(db.data, db.target)  # compiles, warms the caches
            fit_s = best_time(lambda make=make, db=db: make().fit(db.data, db.target),
                              repeats)
            start_pose = db.data[0][0]
            calls = []
            for return_std in (False, True):
                model.generate(start_pose, return_std=return_std)
                times = []
                for _ in range(200):
                    t0 = time.perf_counter()
                    model.generate(start_pose, return_std=return_std)
                    times.append(time.perf_counter() - t0)
                calls.append(1e3 * float(np.median(times)))
            rows.append(dict(preset=preset, regressor=name,
                             n_corrections=len(db.data), n_modes=model.n_modes_,
                             fit_s=fit_s, generate_ms=calls[0],
                             generate_with_std_ms=calls[1]))
    return pd.DataFrame(rows)


def per_type_table(results, preset, column, fmt):
    part = results[results["preset"] == preset]
    wide = part.pivot(index="held_out", columns="generator", values=column)
    wide = wide.reindex(index=list(dict.fromkeys(part["held_out"])),
                        columns=list(dict.fromkeys(part["generator"])))
    if column == "normalized_dtw":
        first = part.drop_duplicates("held_out").set_index("held_out")
        wide.insert(0, "a real correction", first["demonstration_dtw"])
    wide = wide.reset_index().rename(columns={"held_out": "held-out type"})
    return table(wide, {c: fmt for c in wide.columns if c != "held-out type"})


def report(results, summary, timing, command, extras):
    lines = header("Generating corrections: measured", command)
    lines += [
        "Leave one error type out on the embedded data "
        "(`skpih.generation.evaluate_leave_type_out`): each generator is fitted "
        "on the corrections of the other eleven types and generates the "
        "correction for the held-out type's error pose (the mean start pose of "
        "its real corrections), 150 waypoints; the real corrections are "
        "RBF-resampled to 150 waypoints (25 kernels).",
        "",
        "- `normalised DTW`: per-axis DTW (Eq. 3) to the nearest real correction "
        "of the type, divided by the median per-axis DTW between two of its real "
        "corrections. Column `a real correction`: the same measure for the real "
        "corrections themselves (median over them, nearest other one).",
        "- end-point error: the generated end against the mean end pose of the "
        "real corrections (mm, degrees).",
        f"- geometric check (`check_insertion`): the peg tip (flange + R (0, 0, "
        f"peg_length)) is never more than {SURFACE_TOLERANCE * 1e3:g} mm below "
        f"the surface while more than {CLEARANCE * 1e3:g} mm from the hole "
        "axis, and the path ends within that clearance at the insertion depth "
        f"(less {SURFACE_TOLERANCE * 1e3:g} mm).",
        "- uncertainty: the largest per-waypoint positional standard deviation "
        "of `generate(..., return_std=True)` (mm).",
        "",
        "Generators: `prototype`, the nearest type's DBA average moved to the new "
        "start (offset blended linearly into the goal's); `linear`, "
        "`StrategyGenerator(regressor=LinearRegression())`, the same "
        "representation as the default with a linear regression; `default`, "
        "`StrategyGenerator()`."
        + (" The others are variants of the default (`--extras`)." if extras else ""),
        "",
        "## Summary",
        "",
        table(summary.drop(columns=["median_fit_s", "median_generate_ms"]),
              {"median_": "{:.3f}", "max_": "{:.3f}", "geometric_ok_rate": "{:.0%}"}),
        "",
    ]
    for preset in PRESETS:
        if preset not in set(results["preset"]):
            continue
        lines += [f"## Per held-out type: {preset}", "",
                  "Normalised DTW:", "",
                  per_type_table(results, preset, "normalized_dtw", "{:.3f}"), "",
                  "Geometric check passed:", "",
                  per_type_table(results, preset, "geometric_ok", "{}"), "",
                  "Uncertainty (mm):", "",
                  per_type_table(results[results["uncertainty_mm"].notna()], preset,
                                 "uncertainty_mm", "{:.2f}"), ""]
    lines += [
        "## Timings",
        "",
        "The full embedded data set (120 corrections, labels given): `fit` is the "
        "best of the repeats, `generate` the median of 200 calls (150 waypoints), "
        "after a first fit that compiles the DTW kernels.",
        "",
        table(timing, {"fit_s": "{:.3f}", "generate_ms": "{:.2f}",
                       "generate_with_std_ms": "{:.2f}"}),
    ]
    return lines


def main(argv=None):
    parser = argument_parser(__doc__, "the paper preset only, 1 timing repeat",
                             repeats=5)
    parser.add_argument("--extras", action="store_true",
                        help="also evaluate variants of the default generator")
    args = parser.parse_args(argv)
    presets = ("paper",) if args.quick else PRESETS
    repeats = args.repeats or (1 if args.quick else 5)
    command = command_line("generation.py", argv)
    results = leave_type_out(presets, args.extras)
    summary = summarize_leave_type_out(results)
    timing = timings(presets, repeats)
    out = output_folder(args.out, args.quick, "generation")
    publish(report(results, summary, timing, command, args.extras), out,
            "generation_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
