"""Cases on the experiments: (11) ``skpih reproduce`` with its defaults in
fresh processes, and (13) ``run_classification`` in one process against a
dask cluster.

(11): the first run after installation has an empty numba cache: it
compiles every kernel it uses (``NUMBA_CACHE_DIR`` set to a new folder);
the warm runs load them from that cache. Each run is the command a user
types, ``python -m skpih reproduce --out DIR`` (default data, 20 splits,
all cores), timed on the wall clock and as the CPU time of the child
process and its workers; the thread variables that ``run.py`` pins to 1
are removed from the child's environment, as in a user's shell. The tables
(``results.md``) of all runs are compared: the experiment is deterministic,
so they must be identical.
"""

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from . import PINNED_THREADS
from .harness import Row, import_peer, missing_row, timed_row

_REPO = str(Path(__file__).resolve().parents[1])


def _children_cpu():
    """CPU seconds of this process's terminated and waited-for children and
    of theirs: the ``skpih reproduce`` command and its loky workers, which
    the command waits for when it exits."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _run(command, out, cache_dir):
    """One run: ``(wall seconds, CPU seconds, results.md text)``."""
    env = {k: v for k, v in os.environ.items() if k not in PINNED_THREADS}
    env["NUMBA_CACHE_DIR"] = str(cache_dir)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [_REPO,
                                                      env.get("PYTHONPATH")]))
    cpu0, t0 = _children_cpu(), time.perf_counter()
    proc = subprocess.run([*command, "--out", str(out)], env=env, cwd=_REPO,
                          capture_output=True, text=True, timeout=1800)
    wall, cpu = time.perf_counter() - t0, _children_cpu() - cpu0
    if proc.returncode != 0:
        last = proc.stderr.strip().splitlines()[-1:] or [f"exit {proc.returncode}"]
        raise RuntimeError(last[0])
    return wall, cpu, (Path(out) / "results.md").read_text(encoding="utf-8")


def case_reproduce(cfg, peers):
    """(11) `skpih reproduce` with its defaults in fresh processes: the first
    run after installation (empty numba cache, so it compiles the kernels)
    and warm runs (kernels loaded from the cache); wall time, and CPU time of
    the command and its worker processes (`getrusage(RUSAGE_CHILDREN)`), and
    whether all runs wrote identical tables. The compile row is the first
    run's wall time minus the warm runs' median."""
    command = list(cfg.reproduce_command or
                   [sys.executable, "-m", "skpih", "reproduce",
                    *cfg.reproduce_args])
    size = (" ".join(command[-2:]) if cfg.reproduce_command is not None else
            "skpih reproduce " + " ".join(cfg.reproduce_args) if cfg.reproduce_args
            else "embedded data, 20 splits, all cores")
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
                    (f"median of {len(warm)} runs" if len(warm) > 1 else "one run")
                    + ", kernels from the cache; " + same))
    if cold is not None:
        rows.append(row("compile (first minus warm)", cold[0] - warm_wall,
                        cold[1] - warm_cpu, 1,
                        "numba compilation and cache writes of the first run"))
    for r in rows:
        r.extra["reproduce_run"] = r.impl
    return rows


def _worker_is_warm():
    """On a dask worker: whether it has run a task of the experiment (and so
    compiled, or loaded from numba's cache, the kernels it uses): the task's
    module is imported when the worker unpickles its first task."""
    import sys as worker_sys

    return "skpih.experiments._protocol" in worker_sys.modules


def case_dask(cfg, peers):
    """(13) `skpih.experiments.run_classification(n_repeats=R)` in one local
    process (`n_jobs=1`) against the same call on a
    `dask.distributed.LocalCluster(processes=True, n_workers=2,
    threads_per_worker=1)` under `joblib.parallel_config(backend="dask")`
    (each repeat one task). Both are warm: the local call after a first call,
    the cluster after warm-up calls on it until every worker has run a task
    (its kernels compiled or loaded from numba's cache). The note says whether
    both gave the same table (`DataFrame.equals`) and the local time over
    the cluster's (wall clock). The cluster's CPU column is left blank: its
    workers are other processes."""
    size = (f"run_classification(n_repeats={cfg.dask_repeats}"
            + ("" if cfg.dask_configurations is None else
               f", configurations={list(cfg.dask_configurations)}") + ")")
    distributed, reason = import_peer("distributed")
    if distributed is None:
        return [missing_row("dask", "dask LocalCluster", "reference", size,
                            f"dask.distributed {reason}")]
    import joblib

    from skpih.experiments import run_classification

    def run(**kwargs):
        return run_classification(
            n_repeats=cfg.dask_repeats, random_state=0, configurations=(
                None if cfg.dask_configurations is None
                else list(cfg.dask_configurations)), **kwargs)

    local, local_table = timed_row("dask", "one local process (n_jobs=1)", "skpih",
                                   size, lambda: run(n_jobs=1), cfg.repeats,
                                   warmup=lambda: run(n_jobs=1),
                                   budget_s=cfg.budget_s, clock=cfg.clock)
    workers = cfg.dask_workers
    start = time.perf_counter()
    with distributed.LocalCluster(processes=True, n_workers=workers,
                                  threads_per_worker=1, dashboard_address=None) \
            as cluster, distributed.Client(cluster) as client, \
            joblib.parallel_config(backend="dask"):
        started = time.perf_counter() - start
        warmups = []  # one entry per warm-up call

        def warm_up():
            table = None
            while len(warmups) < 5 and (table is None or not all(
                    client.run(_worker_is_warm).values())):
                warmups.append(None)
                table = run()
            return table

        remote, remote_table = timed_row(
            "dask", f"dask LocalCluster, {workers} worker processes", "reference",
            size, run, cfg.repeats, warmup=warm_up, budget_s=cfg.budget_s,
            clock=cfg.clock)
        warm = sum(client.run(_worker_is_warm).values())
    remote.median_cpu_s = float("nan")
    remote.note = (f"cluster started in {started:.1f} s (not timed); "
                   f"{len(warmups)} warm-up call(s), {warm} of {workers} workers "
                   "warm")
    if local_table is not None and remote_table is not None:
        same = remote_table.equals(local_table)
        remote.extra["tables_identical"] = same
        remote.note += ("; the same table as the local run" if same
                        else "; TABLES DIFFER from the local run")
    if local.ok and remote.ok:
        ratio = local.median_wall_s / remote.median_wall_s
        remote.extra["speedup_dask"] = ratio
        remote.note += f"; {ratio:.2f}x the speed of the local process (wall clock)"
    return [local, remote]
