#!/usr/bin/env python
"""Benchmark skpih against tslearn, aeon and dtaidistance, side by side.

Usage::

    python benchmarks/run.py [--quick] [--cases NAME_OR_NUMBER ...] [--repeats N]
                             [--clock wall|cpu] [--peers NAME ...] [--out DIR]

Single-threaded by default: NUMBA_NUM_THREADS, OMP_NUM_THREADS, MKL_NUM_THREADS
and OPENBLAS_NUM_THREADS are set to 1 here, before numpy and numba are
imported (case 9 times skpih's ``n_jobs=2``, which uses joblib threads and is
not limited by these variables). See benchmarks/README.md.
"""

import os
import sys

THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
                    "OPENBLAS_NUM_THREADS")


def pin_threads():
    """One thread for numba's parallel regions, OpenMP (dtaidistance) and BLAS."""
    for var in THREAD_VARIABLES:
        os.environ[var] = "1"


if __name__ == "__main__":
    pin_threads()  # must happen before numpy / numba are imported

_REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if _REPO not in sys.path:
    sys.path.insert(0, _REPO)

import argparse  # noqa: E402
import shlex  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from benchmarks.config import Config  # noqa: E402
from benchmarks.harness import DEFAULT_PEERS, machine_info  # noqa: E402
from benchmarks.plots import write_plots  # noqa: E402
from benchmarks.report import markdown_table, write_json, write_markdown  # noqa: E402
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
                        help="small sizes, 1 repeat: a smoke run of < 60 s")
    parser.add_argument("--cases", nargs="+", metavar="CASE",
                        help="cases to run, by name or number: " + ", ".join(
                            f"{num}={name}" for name, (num, _, _) in CASES.items()))
    parser.add_argument("--repeats", type=_positive_int,
                        help="timed calls per measurement (default 5, quick 1)")
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="clock of ns/cell and speed-ups: wall (default) or cpu "
                             "(process CPU time; use it on a loaded, shared machine)")
    parser.add_argument("--peers", nargs="*", default=list(DEFAULT_PEERS), metavar="PEER",
                        help="peer modules (default: %(default)s)")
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
    info["sizes"] = "quick (smoke run)" if cfg.quick_mode else "full (issue 5)"
    info["clock of ns/cell and speed-ups"] = cfg.clock
    images = write_plots(rows, image_dir)
    selected = {name: CASES[name] for name in resolve_cases(cases)}
    md = out / RESULTS_MD
    write_markdown(md, rows, info, selected, command, durations, images=images,
                   image_dir=IMAGE_DIR, clock=cfg.clock)
    write_json(image_dir / "results.json", rows, info, durations)
    return rows, md


def main(argv=None):
    args = build_parser().parse_args(argv)
    cfg = Config.quick() if args.quick else Config()
    if args.repeats is not None:
        cfg.repeats = args.repeats
    cfg.clock = args.clock
    try:
        cases = resolve_cases(args.cases)
    except ValueError as exc:
        build_parser().error(str(exc))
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
