"""The registry of benchmark cases and the function that runs them."""

import os
import sys
import time

from .cases_compile import case_compile
from .cases_dtw import (case_n_jobs, case_pairwise, case_per_axis, case_qdtw,
                        case_single, case_window)
from .cases_models import (case_dba, case_end_to_end, case_pruning, case_scaling,
                           case_temperature)
from .cases_reproduce import case_dask, case_reproduce
from .harness import DEFAULT_PEERS, fill_speedups, missing_row

#: name -> (case number, title, function(cfg, peers) -> rows)
CASES = {
    "pairwise": (1, "Pairwise DTW matrix (`cdist_dtw`)", case_pairwise),
    "single": (2, "One pair of long series (`dtw`)", case_single),
    "per_axis": (3, "Per-axis DTW, paper Eq. 3 (`dtw_per_axis`)", case_per_axis),
    "qdtw": (4, "QDTW on poses (`qdtw`)", case_qdtw),
    "dba": (5, "DTW barycenter averaging (`dba`)", case_dba),
    "end_to_end": (6, "End to end: fit + predict of the paper's protocol",
                   case_end_to_end),
    "window": (7, "Sakoe-Chiba window: cost against the radius r", case_window),
    "pruning": (8, "Nearest-prototype search with and without pruning "
                   "(`nearest_prototypes`)", case_pruning),
    "n_jobs": (9, "Threads: `cdist_dtw` with n_jobs=1 and 2", case_n_jobs),
    "compile": (10, "Import and first-call compile time", case_compile),
    "reproduce": (11, "`skpih reproduce` with its defaults: first and warm runs",
                  case_reproduce),
    "scaling": (12, "Scaling: time against the number of demonstrations",
                case_scaling),
    "dask": (13, "`run_classification` in one process and on a dask cluster",
             case_dask),
    "temperature": (14, "The fitted temperature's cost at fit "
                        "(`temperature=\"auto\"` and `1.0`)", case_temperature),
}


def resolve_cases(names):
    """Case names from names or case numbers (``None`` = all, in order)."""
    if not names:
        return list(CASES)
    by_number = {str(num): name for name, (num, _, _) in CASES.items()}
    resolved = []
    for name in names:
        key = by_number.get(str(name), str(name))
        if key not in CASES:
            raise ValueError(f"unknown case {name!r}; choose from "
                             f"{', '.join(CASES)} or 1-{len(CASES)}")
        if key not in resolved:
            resolved.append(key)
    return resolved


def run_cases(cfg, cases=None, peers=DEFAULT_PEERS, log=sys.stderr):
    """Run the selected cases; return ``(rows, seconds per case)``.

    A case that fails as a whole is reported as one error row; the others
    still run. The 1-minute load average at the start of each case is stored
    in the first row's ``extra["load_1min"]``.
    """
    rows, durations = [], {}
    for name in resolve_cases(cases):
        number, title, fn = CASES[name]
        if log is not None:
            print(f"[{number}] {name}: {title} ...", file=log, flush=True)
        load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        t0 = time.perf_counter()
        try:
            case_rows = fn(cfg, tuple(peers))
        except Exception as exc:  # keep the suite going; report the failure
            case_rows = [missing_row(name, "skpih", "skpih", "",
                                     f"error: {type(exc).__name__}: {exc}"[:200])]
        durations[name] = time.perf_counter() - t0
        if case_rows:
            case_rows[0].extra["load_1min"] = load
        if log is not None:
            print(f"    done in {durations[name]:.1f} s", file=log, flush=True)
        rows += case_rows
    return fill_speedups(rows), durations
