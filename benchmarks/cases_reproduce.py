"""Case (11): ``skpih reproduce`` with its defaults, in fresh processes.

The first run after installation has an empty numba cache: it compiles
every kernel it uses (``NUMBA_CACHE_DIR`` set to a new folder); the warm
runs load them from that cache. Each run is the command a user types,
``python -m skpih reproduce --out DIR`` (default data, 20 splits, all
cores), timed on the wall clock and as the CPU time of the child process;
the thread variables that ``run.py`` pins to 1 are removed from the child's
environment, as in a user's shell. The tables (``results.md``) of all runs
are compared: the experiment is deterministic, so they must be identical.
"""

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .harness import Row, missing_row

_REPO = str(Path(__file__).resolve().parents[1])
_PINNED = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS",
           "OPENBLAS_NUM_THREADS")


def _child_cpu():
    """CPU seconds spent so far: machine-wide where Linux tells
    (``/proc/stat``), since ``skpih reproduce``'s workers are forked by its
    fork server, not by the command, and so are not among the children whose
    time ``getrusage`` adds up; else this process's waited-for children. On
    an idle machine the difference over a run is the run's CPU time."""
    try:
        with open("/proc/stat") as handle:
            fields = handle.readline().split()
    except OSError:  # pragma: no cover - not Linux
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        return usage.ru_utime + usage.ru_stime
    # user, nice, system, idle, iowait, irq, softirq: all but idle and iowait
    ticks = sum(int(fields[i]) for i in (1, 2, 3, 6, 7))
    return ticks / os.sysconf("SC_CLK_TCK")


def _run(command, out, cache_dir):
    """One run: ``(wall seconds, CPU seconds, results.md text)``."""
    env = {k: v for k, v in os.environ.items() if k not in _PINNED}
    env["NUMBA_CACHE_DIR"] = str(cache_dir)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [_REPO,
                                                      env.get("PYTHONPATH")]))
    cpu0, t0 = _child_cpu(), time.perf_counter()
    proc = subprocess.run([*command, "--out", str(out)], env=env, cwd=_REPO,
                          capture_output=True, text=True, timeout=1800)
    wall, cpu = time.perf_counter() - t0, _child_cpu() - cpu0
    if proc.returncode != 0:
        last = proc.stderr.strip().splitlines()[-1:] or [f"exit {proc.returncode}"]
        raise RuntimeError(last[0])
    return wall, cpu, (Path(out) / "results.md").read_text(encoding="utf-8")


def case_reproduce(cfg, peers):
    """(11) `skpih reproduce` with its defaults in fresh processes: the first
    run after installation (empty numba cache, so it compiles the kernels)
    and warm runs (kernels loaded from the cache); wall and CPU time, and
    whether all runs wrote identical tables. The compile row is the first
    run's wall time minus the warm runs' median."""
    command = list(cfg.reproduce_command or
                   [sys.executable, "-m", "skpih", "reproduce"])
    size = "embedded data, 20 splits, all cores" if cfg.reproduce_command is None \
        else " ".join(command[-2:])
    rows, tables = [], []
    try:
        with tempfile.TemporaryDirectory(prefix="skpih-reproduce-") as tmp:
            cache = Path(tmp) / "numba-cache"
            cold = None
            if cfg.reproduce_cold:
                cold = _run(command, Path(tmp) / "cold", cache)
                tables.append(cold[2])
            warm = []
            for k in range(max(1, cfg.reproduce_warm_runs)):
                warm.append(_run(command, Path(tmp) / f"warm{k}", cache))
                tables.append(warm[-1][2])
    except Exception as exc:
        return [missing_row("reproduce", "skpih", "skpih", size,
                            f"not available: {type(exc).__name__}: {exc}"[:200])]
    identical = all(t == tables[0] for t in tables)
    same = ("tables identical in all runs" if identical
            else "TABLES DIFFER between runs")

    def row(impl, wall, cpu, repeats, note):
        r = Row("reproduce", impl, "skpih", size, median_s=wall, median_wall_s=wall,
                median_cpu_s=cpu, first_call_s=wall, repeats=repeats, note=note)
        r.extra["tables_identical"] = identical
        return r

    warm_wall = statistics.median(w[0] for w in warm)
    warm_cpu = statistics.median(w[1] for w in warm)
    if cold is not None:
        rows.append(row("first run after installation", cold[0], cold[1], 1,
                        "empty numba cache: compiles the kernels; " + same))
    rows.append(row("warm run", warm_wall, warm_cpu, len(warm),
                    f"median of {len(warm)} runs, kernels from the cache; " + same))
    if cold is not None:
        rows.append(row("compile (first minus warm)", cold[0] - warm_wall,
                        cold[1] - warm_cpu, 1,
                        "numba compilation and cache writes of the first run"))
    for r in rows:
        r.extra["reproduce_run"] = r.impl
    return rows
