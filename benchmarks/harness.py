"""Timing, result rows, optional peer imports and machine description.

Nothing here sets thread counts: ``run.py`` pins them before numpy and numba
are imported (see README.md).
"""

import collections
import dataclasses
import functools
import importlib
import os
import platform
import statistics
import sys
import time

import numpy as np

from . import PINNED_THREADS

#: Peers benchmarked by default: display name -> importable module.
DEFAULT_PEERS = ("tslearn", "aeon", "dtaidistance")

#: Environment variables that set the threads of numba, OpenMP and BLAS.
THREAD_VARIABLES = (*PINNED_THREADS, "OPENBLAS_CORETYPE")

#: Columns of every results table, in order.
TABLE_COLUMNS = (
    "implementation",
    "input",
    "median (wall)",
    "median (CPU)",
    "ns/cell",
    "speed-up vs fastest peer",
    "first call",
    "max abs diff vs skpih",
    "note",
)


@dataclasses.dataclass
class Row:
    """One timed implementation of one case.

    ``kind`` is ``"skpih"`` (the code under test), ``"peer"`` (an other
    library; the fastest peer of a group is the reference of the speed-up) or
    ``"reference"`` (an other skpih call shown for comparison).
    ``status`` is ``"ok"``, ``"not installed"`` or an error/unavailability
    message; only ``"ok"`` rows carry times. ``median_s`` is the median on
    the run's clock (``Config.clock``: wall or CPU time), the one ns/cell and
    the speed-ups use; both medians are kept.
    """

    case: str
    impl: str
    kind: str
    size: str
    group: str = ""
    status: str = "ok"
    median_s: float = float("nan")
    median_wall_s: float = float("nan")
    median_cpu_s: float = float("nan")
    first_call_s: float = float("nan")
    repeats: int = 0
    n_cells: float = float("nan")
    diff_vs_skpih: float = float("nan")
    note: str = ""
    extra: dict = dataclasses.field(default_factory=dict)

    @property
    def ok(self):
        return self.status == "ok"

    @property
    def ns_per_cell(self):
        if not self.ok or not self.n_cells == self.n_cells or self.n_cells <= 0:
            return float("nan")
        return self.median_s / self.n_cells * 1e9


Timing = collections.namedtuple(
    "Timing", "first_call_s median_wall_s median_cpu_s n_timed result")


#: Calls shorter than this are timed in batches that take about this long.
MIN_BATCH_S = 2e-3


def time_call(fn, repeats, warmup=None, budget_s=float("inf"),
              min_batch_s=MIN_BATCH_S):
    """Time ``fn()``: first call, then up to ``repeats`` timed calls.

    Wall-clock time (``time.perf_counter``) and the process's CPU time
    (``time.process_time``: all threads of the process, not the time spent
    waiting for a core) are both measured. A call shorter than
    ``min_batch_s`` is timed in batches of ``k`` calls that take about that
    long, and each measurement is the batch's time divided by ``k`` (as
    ``timeit`` does): the clocks' resolution and the cost of reading them do
    not weigh on calls of a few microseconds.

    Parameters
    ----------
    fn : callable
        The call to time (no arguments).
    repeats : int
        Number of timed calls (or batches) after the first one; the median
        is reported.
    warmup : callable or None
        If given, called once instead of ``fn`` as the first (compile) call,
        e.g. the same function on a tiny input when one full call is long.
        ``first_call_s`` is then the time of that warm-up call.
    budget_s : float
        Stop repeating once the timed calls have taken this long (wall clock;
        at least one timed call is always made).
    min_batch_s : float
        Calls shorter than this are timed in batches (0: never).

    Returns
    -------
    Timing
        ``(first_call_s, median_wall_s, median_cpu_s, n_timed, result)``;
        ``result`` is the value of the last call of ``fn``; ``n_timed``
        counts the timed calls or batches.
    """
    t0 = time.perf_counter()
    result = (warmup or fn)()
    first = time.perf_counter() - t0
    batch, wall, cpu = 1, [], []
    if warmup is None:
        # the second call sizes the batches (the first may have compiled);
        # a call long enough is the first measurement
        c0, t0 = time.process_time(), time.perf_counter()
        result = fn()
        single, single_cpu = time.perf_counter() - t0, time.process_time() - c0
        if single >= min_batch_s:
            wall.append(single)
            cpu.append(single_cpu)
        else:
            batch = max(1, int(min_batch_s / max(single, 1e-9)))
    while len(wall) < max(1, int(repeats)) and not (
            wall and sum(wall) * batch >= budget_s):
        c0, t0 = time.process_time(), time.perf_counter()
        for _ in range(batch):
            result = fn()
        wall.append((time.perf_counter() - t0) / batch)
        cpu.append((time.process_time() - c0) / batch)
    return Timing(first, statistics.median(wall), statistics.median(cpu), len(wall),
                  result)


def timed_row(case, impl, kind, size, fn, repeats, *, group="", n_cells=float("nan"),
              note="", warmup=None, budget_s=float("inf"), clock="wall"):
    """Run :func:`time_call` and wrap it in a :class:`Row` (errors become a status).

    ``clock`` ("wall" or "cpu") chooses the row's ``median_s``.
    Returns ``(row, result)``; ``result`` is None when the call failed.
    """
    try:
        t = time_call(fn, repeats, warmup=warmup, budget_s=budget_s)
    except Exception as exc:  # a peer's failure is reported, never a crash
        msg = f"error: {type(exc).__name__}: {exc}".replace("\n", " ")
        return Row(case, impl, kind, size, group=group, status=msg[:200], note=note), None
    row = Row(case, impl, kind, size, group=group,
              median_s=t.median_cpu_s if clock == "cpu" else t.median_wall_s,
              median_wall_s=t.median_wall_s, median_cpu_s=t.median_cpu_s,
              first_call_s=t.first_call_s, repeats=t.n_timed, n_cells=n_cells, note=note)
    return row, t.result


def missing_row(case, impl, kind, size, status, group="", note=""):
    """A row for an implementation that could not run (not installed, no equivalent)."""
    return Row(case, impl, kind, size, group=group, status=status, note=note)


@dataclasses.dataclass
class Impl:
    """An implementation to time: ``make()`` returns ``(fn, post)`` (see peers.py)
    or ``(fn, post, warmup)``, ``warmup`` replacing the first full call (a call
    on a small input that compiles the same kernels, for cases where one full
    call is long).

    ``make`` is None when the implementation cannot run; ``status`` says why.
    ``post`` may be None when the result is not comparable with skpih's.
    ``speedup=False`` keeps the row out of the speed-up column (e.g. a run
    with other settings than the peers').
    """

    impl: str
    kind: str
    make: object
    status: str = "ok"
    note: str = ""
    warmup: object = None
    speedup: bool = True


def peer_impls(peers, factories, *args, note=""):
    """One :class:`Impl` per requested peer, in the order of ``peers``.

    A peer that does not import is ``"not installed"``; a peer without a
    factory for this case has ``"no equivalent function"``.
    """
    impls = []
    for name in peers:
        module, reason = import_peer(name)
        if module is None:
            impls.append(Impl(name, "peer", None, status=reason))
        elif name not in factories:
            impls.append(Impl(name, "peer", None, status="no equivalent function"))
        else:
            impls.append(Impl(name, "peer", functools.partial(factories[name], *args),
                              note=note))
    return impls


def skpih_impl(impl, kind, module, attr, build, note="", speedup=True):
    """An :class:`Impl` of ``module.attr`` (``build(obj) -> (fn, post)``), or
    its unavailability while the module is being written."""
    obj, reason = import_skpih_attr(module, attr)
    if obj is None:
        return Impl(impl, kind, None, status=reason, note=note, speedup=speedup)
    return Impl(impl, kind, lambda: build(obj), note=note, speedup=speedup)


def max_abs_diff(value, reference):
    """Largest absolute difference (upper triangle only for square matrices)."""
    value = np.asarray(value, dtype=float)
    reference = np.asarray(reference, dtype=float)
    if value.shape != reference.shape:
        return float("inf")
    if value.ndim == 2 and value.shape[0] == value.shape[1] and value.shape[0] > 1:
        iu = np.triu_indices(value.shape[0], 1)
        value, reference = value[iu], reference[iu]
    if value.size == 0:
        return 0.0
    return float(np.max(np.abs(value - reference)))


def measure(case, size, impls, cfg, *, group="", n_cells=float("nan"),
            diff=max_abs_diff):
    """Time every implementation on the same inputs; one :class:`Row` each.

    The first ``"skpih"`` implementation that runs gives the reference value
    of the ``max abs diff vs skpih`` column of the others.
    """
    rows, reference = [], None
    for im in impls:
        if im.make is None:
            rows.append(missing_row(case, im.impl, im.kind, size, im.status, group,
                                    im.note))
            continue
        try:
            made = im.make()
            fn, post = made[:2]
            warmup = made[2] if len(made) > 2 else im.warmup
        except Exception as exc:
            status = f"error: {type(exc).__name__}: {exc}".replace("\n", " ")[:200]
            rows.append(missing_row(case, im.impl, im.kind, size, status, group, im.note))
            continue
        row, result = timed_row(case, im.impl, im.kind, size, fn, cfg.repeats,
                                group=group, n_cells=n_cells, note=im.note,
                                warmup=warmup, budget_s=cfg.budget_s, clock=cfg.clock)
        if not im.speedup:
            row.extra["no_speedup"] = True
        if result is not None and post is not None:
            value = post(result)
            row.extra["value"] = value
            if reference is None and im.kind == "skpih":
                reference = value
            elif reference is not None:
                row.diff_vs_skpih = diff(value, reference)
        rows.append(row)
    return rows


def import_peer(name):
    """Import the peer module ``name``; ``(module, None)`` or ``(None, reason)``."""
    try:
        return importlib.import_module(name), None
    except Exception as exc:  # ImportError, or a broken install
        if isinstance(exc, ImportError):
            return None, "not installed"
        return None, f"import failed: {type(exc).__name__}: {exc}"[:200]


def import_skpih_attr(module, attr):
    """``getattr(import module, attr)`` or ``(None, reason)`` while skpih is being written."""
    try:
        mod = importlib.import_module(module)
    except Exception as exc:
        return None, f"not available: {module} ({type(exc).__name__}: {exc})"[:200]
    obj = getattr(mod, attr, None)
    if obj is None:
        return None, f"not available: {module}.{attr}"
    return obj, None


def fill_speedups(rows):
    """Set ``extra["speedup"]`` = fastest peer median / row median, per (case, group).

    Only for skpih and peer rows, and for reference rows that computed the
    same quantity as skpih (a finite ``diff_vs_skpih``).
    """
    best = {}
    for r in rows:
        if r.ok and r.kind == "peer":
            key = (r.case, r.group)
            if key not in best or r.median_s < best[key][0]:
                best[key] = (r.median_s, r.impl)
    for r in rows:
        key = (r.case, r.group)
        comparable = r.kind != "reference" or np.isfinite(r.diff_vs_skpih)
        if (r.ok and key in best and r.median_s > 0 and comparable
                and not r.extra.get("no_speedup")):
            r.extra["speedup"] = best[key][0] / r.median_s
            r.extra["fastest_peer"] = best[key][1]
    return rows


def _cpuinfo():
    """Model name and SIMD extensions from /proc/cpuinfo (first CPU)."""
    model, flags = platform.processor() or "unknown", set()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                key, _, value = line.partition(":")
                key = key.strip()
                if key == "model name":
                    model = value.strip()
                elif key == "flags":
                    flags = set(value.split())
                    break
    except OSError:
        pass
    simd = [f for f in ("sse4_2", "avx", "avx2", "fma", "avx512f") if f in flags]
    return model, ", ".join(simd) or "unknown"


def _version(name):
    mod, reason = import_peer(name)
    if mod is None:
        return reason
    return str(getattr(mod, "__version__", "unknown"))


def machine_info(peers=DEFAULT_PEERS):
    """CPU, cores, load, thread settings and library versions, as a dict."""
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:
        affinity = os.cpu_count()
    try:
        load = os.getloadavg()
    except OSError:
        load = (float("nan"),) * 3
    model, simd = _cpuinfo()
    info = {
        "cpu": model,
        "SIMD extensions": simd,
        "logical cores": os.cpu_count(),
        "usable cores": affinity,
        "load average at the start (1, 5, 15 min)": ", ".join(f"{x:.2f}" for x in load),
        "platform": platform.platform(),
        "python": sys.version.split()[0],
    }
    for var in THREAD_VARIABLES:
        info[var] = os.environ.get(var, "(unset)")
    for name in ("skpih", "numpy", "numba", "scipy", "sklearn", "joblib", *peers):
        info[f"version {name}"] = _version(name)
    return info
