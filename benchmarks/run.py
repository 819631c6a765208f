#!/usr/bin/env python
"""Benchmark skpih against tslearn, aeon and dtaidistance, side by side.

Usage::

    python benchmarks/run.py [--quick] [--cases NAME_OR_NUMBER ...] [--repeats N]
                             [--clock wall|cpu] [--peers NAME ...] [--out DIR]

Single-threaded by default: NUMBA_NUM_THREADS, OMP_NUM_THREADS, MKL_NUM_THREADS
and OPENBLAS_NUM_THREADS are set to 1 here, before numpy and numba are
imported (case 9 times skpih's ``n_jobs=2``, which uses joblib threads and is
not limited by these variables; case 13's dask workers inherit them). See
benchmarks/README.md.
"""

import os
import sys

_REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if _REPO not in sys.path:
    sys.path.insert(0, _REPO)

from benchmarks import PINNED_THREADS  # noqa: E402  (imports no numpy)


def pin_threads():
    """One thread for numba's parallel regions, OpenMP (dtaidistance) and BLAS."""
    for var in PINNED_THREADS:
        os.environ[var] = "1"


if __name__ == "__main__":
    pin_threads()  # must happen before numpy / numba are imported

import argparse  # noqa: E402
import shlex  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from benchmarks.config import Config  # noqa: E402
from benchmarks.harness import DEFAULT_PEERS, machine_info  # noqa: E402
from benchmarks.plots import write_plots  # noqa: E402
from benchmarks.report import (load_json, markdown_table, write_json,  # noqa: E402
                               write_markdown)
from benchmarks.suite import CASES, resolve_cases, run_cases  # noqa: E402

RESULTS_MD = "benchmarks_results.md"
IMAGE_DIR = "_static/bench"


def _positive_int(text):
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


def build_parser():
    parser = argparse.ArgumentParser(
        prog="python benchmarks/run.py",
        description="Time skpih and its peers on the same inputs (single thread).")
    parser.add_argument("--quick", action="store_true",
                        help="small sizes, 1 repeat: a smoke run")
    parser.add_argument("--cases", nargs="+", metavar="CASE",
                        help="cases to run, by name or number: " + ", ".join(
                            f"{num}={name}" for name, (num, _, _) in CASES.items()))
    parser.add_argument("--repeats", type=_positive_int,
                        help="timed calls per measurement (default 5, quick 1)")
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="clock of ns/cell and speed-ups: wall (default) or cpu "
                             "(the process's CPU time, without the time spent "
                             "waiting for a core)")
    parser.add_argument("--peers", nargs="*", default=list(DEFAULT_PEERS), metavar="PEER",
                        help="peer modules (default: %(default)s)")
    parser.add_argument("--from-json", type=Path, metavar="RESULTS_JSON",
                        help="run nothing: rewrite the Markdown page and the plots "
                             "from a results.json (into --out, default: the folder "
                             "that holds _static/bench/)")
    parser.add_argument("--merge-into", type=Path, metavar="RESULTS_JSON",
                        help="run --cases and replace their rows in this results.json, "
                             "then rewrite its page and plots")
    parser.add_argument("--out", type=Path,
                        help="folder for benchmarks_results.md and _static/bench/ "
                             "(default: docs/ for the full suite; a temporary folder "
                             "for --quick or a subset of --cases)")
    return parser


def run(cfg, cases=None, peers=DEFAULT_PEERS, out=None, command="", log=sys.stderr):
    """Run the cases and write the Markdown table, plots and JSON into ``out``.

    Returns ``(rows, path of the Markdown file)``.
    """
    out = Path(out)
    image_dir = out / IMAGE_DIR
    image_dir.mkdir(parents=True, exist_ok=True)
    info = machine_info(peers)
    t0 = time.perf_counter()
    rows, durations = run_cases(cfg, cases=cases, peers=peers, log=log)
    info["load average at the end"] = machine_info(())[
        "load average at the start (1, 5, 15 min)"]
    info["total run time"] = f"{time.perf_counter() - t0:.1f} s"
    info["sizes"] = "quick (smoke run)" if cfg.quick_mode else "full"
    info["clock of ns/cell and speed-ups"] = cfg.clock
    write_json(image_dir / "results.json", rows, info, durations, command=command,
               clock=cfg.clock)
    return rows, write_pages(rows, info, durations, command, cfg.clock, out)


def write_pages(rows, info, durations, command, clock, out):
    """The Markdown page and the plots of ``rows``; returns the page's path."""
    out = Path(out)
    image_dir = out / IMAGE_DIR
    image_dir.mkdir(parents=True, exist_ok=True)
    images = write_plots(rows, image_dir)
    present = {r.case for r in rows}
    selected = {name: meta for name, meta in CASES.items() if name in present}
    md = out / RESULTS_MD
    write_markdown(md, rows, info, selected, command, durations, images=images,
                   image_dir=IMAGE_DIR, clock=clock)
    return md


def merge(cfg, cases, peers, results_json, out=None):
    """Rerun ``cases`` and replace their rows in ``results_json``; rewrite the pages.

    The machine section gets one line per rerun case with its date and load.
    """
    rows, info, durations, command, clock = load_json(results_json)
    new_rows, new_durations = run_cases(cfg, cases=cases, peers=peers)
    load = machine_info(())["load average at the start (1, 5, 15 min)"]
    for name in cases:
        info[f"case {name} rerun"] = (f"{time.strftime('%Y-%m-%d %H:%M')}, load average "
                                      f"at the end {load}, clock {cfg.clock}")
    order = list(CASES)
    rows = sorted([r for r in rows if r.case not in cases] + new_rows,
                  key=lambda r: order.index(r.case))
    durations.update(new_durations)
    results_json = Path(results_json)
    write_json(results_json, rows, info, durations, command=command, clock=clock)
    md = write_pages(rows, info, durations, command, clock,
                     out or results_json.resolve().parent.parent.parent)
    print(markdown_table(new_rows))
    print(f"\nwritten: {md} and {results_json}", file=sys.stderr)
    return 0


def main(argv=None):
    args = build_parser().parse_args(argv)
    if args.from_json is not None:
        rows, info, durations, command, clock = load_json(args.from_json)
        out = args.out or args.from_json.resolve().parent.parent.parent
        md = write_pages(rows, info, durations, command, clock, out)
        print(f"written: {md} and {Path(out) / IMAGE_DIR}/", file=sys.stderr)
        return 0
    cfg = Config.quick() if args.quick else Config()
    if args.repeats is not None:
        cfg.repeats = args.repeats
    cfg.clock = args.clock
    try:
        cases = resolve_cases(args.cases)
    except ValueError as exc:
        build_parser().error(str(exc))
    if args.merge_into is not None:
        return merge(cfg, cases, args.peers, args.merge_into, args.out)
    full_suite = not args.quick and cases == list(CASES)
    out = args.out
    if out is None:
        out = (Path(_REPO) / "docs" if full_suite
               else Path(tempfile.mkdtemp(prefix="skpih-bench-")))
    command = "python benchmarks/run.py " + " ".join(
        shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv))
    rows, md = run(cfg, cases=cases, peers=args.peers, out=out, command=command.strip())
    print(markdown_table(rows))
    print(f"\nwritten: {md} and {out / IMAGE_DIR}/", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
