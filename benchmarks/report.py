"""Markdown table, summary of the results, PNG plots and JSON of a benchmark run."""

import json
import math
import re
from pathlib import Path

from .harness import TABLE_COLUMNS


def fmt_time(seconds):
    """``1.23 s``, ``45.6 ms``, ``789 us``."""
    if seconds is None or not math.isfinite(seconds):
        return ""
    if seconds >= 1.0:
        return f"{seconds:.2f} s"
    if seconds >= 1e-3:
        return f"{seconds * 1e3:.3g} ms"
    return f"{seconds * 1e6:.3g} us"


def _fmt(x, spec):
    return format(x, spec) if x is not None and math.isfinite(x) else ""


def table_row(row):
    """The cells of one result row, in the order of ``TABLE_COLUMNS``."""
    speedup = row.extra.get("speedup")
    if row.extra.get("diff_is_count"):
        diff = "" if not math.isfinite(row.diff_vs_skpih) else \
            f"{int(row.diff_vs_skpih)} predictions differ"
    else:
        diff = _fmt(row.diff_vs_skpih, ".1e")
    median = fmt_time(row.median_wall_s) if row.ok else row.status
    if row.ok and row.repeats:
        median += f" ({row.repeats}x)"
    return [
        row.impl,
        row.size,
        median,
        fmt_time(row.median_cpu_s) if row.ok else "",
        _fmt(row.ns_per_cell, ".2f"),
        "" if speedup is None else f"{speedup:.2f}x",
        fmt_time(row.first_call_s) if row.ok else "",
        diff,
        row.note.replace("|", "/"),
    ]


def markdown_table(rows):
    """A pipe table of ``rows`` with the columns ``TABLE_COLUMNS``."""
    lines = ["| " + " | ".join(TABLE_COLUMNS) + " |",
             "| " + " | ".join("---" for _ in TABLE_COLUMNS) + " |"]
    for row in rows:
        cells = [c.replace("|", "/") for c in table_row(row)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _first(rows, case, impl=None, kind=None, group=None):
    for r in rows:
        if (r.case == case and r.ok and (impl is None or r.impl == impl)
                and (kind is None or r.kind == kind) and (group is None or r.group == group)):
            return r
    return None


def summary_lines(rows):
    """The main results, read off the rows (only those of cases that ran)."""
    out = []

    def speedup_line(case, impl, label):
        r = _first(rows, case, impl=impl)
        if r is None or "speedup" not in r.extra:
            return
        out.append(f"- {label}: {r.extra['speedup']:.2f}x the speed of the fastest "
                   f"peer ({r.extra['fastest_peer']})"
                   + (f", {r.ns_per_cell:.2f} ns per cell" if math.isfinite(r.ns_per_cell)
                      else ""))

    speedup_line("pairwise", "skpih", "(1) pairwise `cdist_dtw`")
    speedup_line("single", "skpih", "(2) single pair `dtw`")
    speedup_line("per_axis", "skpih dtw_per_axis",
                 "(3) `dtw_per_axis` vs three 1-D DTWs")
    fused = _first(rows, "per_axis", impl="skpih dtw_per_axis")
    dep = _first(rows, "per_axis", impl="skpih dtw (dependent, same pair)")
    if fused and dep:
        out.append(f"- (3) `dtw_per_axis` takes {fused.median_s / dep.median_s:.2f}x "
                   "the time of one dependent `dtw` on the same pair")
    q = _first(rows, "qdtw", impl="skpih qdtw")
    raw = _first(rows, "qdtw", impl="skpih dtw (7 raw channels)")
    positions = _first(rows, "qdtw", impl="skpih dtw (3 positions)")
    if q and raw:
        line = (f"- (4) `qdtw` takes {q.median_s / raw.median_s:.2f}x the time of "
                f"`dtw` on the same pair's 7 raw channels ({q.ns_per_cell:.2f} "
                f"against {raw.ns_per_cell:.2f} ns per cell)")
        if positions:
            line += (f", {q.median_s / positions.median_s:.2f}x `dtw` on its 3 "
                     "positions")
        out.append(line)
    elif q:
        out.append(f"- (4) `qdtw`: {q.ns_per_cell:.2f} ns per cell (no peer)")
    speedup_line("dba", "skpih dba", "(5) public `dba`")
    speedup_line("dba", "skpih DBA loop", "(5) DBA loop (no validation)")
    speedup_line("end_to_end", "skpih", "(6) end to end fit + predict")
    out += _window_lines(rows)
    for r in rows:
        if r.case == "pruning" and r.ok and r.extra.get("prune"):
            line = (f"- (8) {r.group}: with pruning the DTW recurrence is "
                    f"started on {100 * r.extra['fraction']:.1f} % of the pairs "
                    "(early-abandoned ones included; the lower bounds skip "
                    "the rest)")
            if "speedup_pruning" in r.extra:
                line += f", {r.extra['speedup_pruning']:.1f}x faster than unpruned"
            out.append(line)
    nj = _first(rows, "n_jobs", impl="skpih n_jobs=2")
    if nj and "speedup_n_jobs" in nj.extra:
        out.append(f"- (9) `cdist_dtw` n_jobs=2: {nj.extra['speedup_n_jobs']:.2f}x "
                   "the speed of n_jobs=1")
    imp = _first(rows, "compile", impl="import skpih")
    cold = _first(rows, "compile", impl="first dtw call, cold cache (compiles)")
    if imp:
        compiled = imp.extra.get("compiled_after_import", [])
        out.append(f"- (10) `import skpih`: {fmt_time(imp.median_s)}; "
                   + ("the imports compile no kernel" if not compiled else
                      f"the imports COMPILE {len(compiled)} kernels")
                   + (f"; first `dtw` call with an empty cache: {fmt_time(cold.median_s)}"
                      if cold else ""))
    out += _reproduce_lines(rows)
    out += _scaling_lines(rows)
    out += _dask_lines(rows)
    for r in rows:
        if r.case == "temperature" and r.ok and "ratio_auto" in r.extra:
            out.append(f"- (14) `{r.impl}` (`temperature=\"auto\"`): fit "
                       f"{fmt_time(r.median_s)}, {r.extra['ratio_auto']:.2f}x the "
                       "time of the same with `temperature=1.0`")
    return out


def _window_lines(rows):
    """(7): the range of speed-ups of ``dtw`` over the fastest peer, per pair
    length."""
    out = []
    skpih = [r for r in rows if r.case == "window" and r.ok and r.kind == "skpih"
             and "speedup" in r.extra]
    for n in dict.fromkeys(r.extra.get("length") for r in skpih):
        at_n = [r for r in skpih if r.extra.get("length") == n]
        low = min(at_n, key=lambda r: r.extra["speedup"])
        high = max(at_n, key=lambda r: r.extra["speedup"])

        def at(r):
            radius = r.extra["radius"]
            return (f"{r.extra['speedup']:.2f}x at r = "
                    + ("none" if radius is None else str(radius))
                    + f" (vs {r.extra['fastest_peer']})")

        out.append(f"- (7) windowed `dtw`, {n} x {n}, {len(at_n)} radii from 0 to "
                   f"the full band: speed-up over the fastest peer from {at(low)} "
                   f"to {at(high)}")
    return out


def _reproduce_lines(rows):
    """(11): warm and first-run times of ``skpih reproduce``."""
    runs = {r.impl: r for r in rows if r.case == "reproduce" and r.ok}
    warm = runs.get("warm run")
    if warm is None:
        return []
    first = runs.get("first run after installation")
    compile_row = runs.get("compile (first minus warm)")
    line = f"- (11) `skpih reproduce`: warm run {warm.median_wall_s:.1f} s"
    if first is not None:
        line += f", first run after installation {first.median_wall_s:.1f} s"
    if compile_row is not None:
        line += f", of which compilation {compile_row.median_wall_s:.1f} s"
    line += ("; tables identical in every run" if warm.extra.get("tables_identical")
             else "; TABLES DIFFER between runs")
    return [line]


def _dask_lines(rows):
    """(13): the local process against the dask cluster."""
    local = _first(rows, "dask", kind="skpih")
    remote = _first(rows, "dask", kind="reference")
    if local is None or remote is None:
        return []
    same = remote.extra.get("tables_identical")
    return [f"- (13) `run_classification`: one local process "
            f"{local.median_wall_s:.2f} s, {remote.impl} "
            f"{remote.median_wall_s:.2f} s (local / cluster "
            f"{local.median_wall_s / remote.median_wall_s:.2f}x); "
            + ("the same table" if same else "TABLES DIFFER")]


def _scaling_lines(rows):
    """(12): the log-log slopes of fit and pruned predict."""
    out = []
    for series, label in (("fit", "`fit`"), ("predict", "pruned `predict`")):
        pts = [r for r in rows if r.case == "scaling" and r.ok
               and r.extra.get("series") == series and "slope" in r.extra]
        if pts:
            sizes = [r.extra["N"] for r in pts]
            out.append(f"- (12) {label} from {min(sizes):,} to {max(sizes):,} "
                       f"demonstrations: time grows as N^{pts[0].extra['slope']:.2f} "
                       f"(log-log slope; {fmt_time(pts[0].median_s)} to "
                       f"{fmt_time(pts[-1].median_s)})")
    return out


def _doc_paragraphs(fn):
    """The case function's docstring as Markdown paragraphs (roles stripped)."""
    text = re.sub(r":\w+:`~?([^`]+)`", r"`\1`", (fn.__doc__ or "").strip())
    text = re.sub(r"^\(\d+\)\s*", "", text.replace("``", "`"))
    text = text[:1].upper() + text[1:]
    return [" ".join(line.strip() for line in part.splitlines())
            for part in text.split("\n\n") if part.strip()]


def write_markdown(path, rows, info, cases_meta, command, durations, images=(),
                   image_dir="_static/bench", clock="wall", notes=()):
    """Write the results page (Markdown) to ``path``.

    ``images`` are file names in ``image_dir`` (relative to ``path``'s folder);
    ``clock`` is the clock of ns/cell and the speed-ups.
    """
    clock_text = ("wall-clock time" if clock == "wall" else
                  "CPU time of the process")
    lines = ["# skpih benchmark results", "",
             "Written by `python benchmarks/run.py`; do not edit by hand. "
             "Times are medians of repeated calls after a first (warm-up) call, "
             "on the wall clock and as CPU time of the process; "
             f"`ns/cell` and the speed-ups use the {clock_text}. "
             "`first call` is that first call in the process (numba compile or "
             "cache load included); `speed-up vs fastest peer` is the fastest peer's "
             "median divided by the row's (above 1: faster than every peer); "
             "`max abs diff vs skpih` compares the row's result with skpih's.", "",
             "```", command, "```", ""]
    lines += list(notes)
    lines += ["## Machine", ""]
    lines += [f"- {key}: {value}" for key, value in info.items()]
    lines += ["", "## Summary", ""]
    lines += summary_lines(rows) or ["- no case ran"]
    for name, (number, title, fn) in cases_meta.items():
        case_rows = [r for r in rows if r.case == name]
        if not case_rows:
            continue
        lines += ["", f"## ({number}) {title}", ""]
        for paragraph in _doc_paragraphs(fn):
            lines += [paragraph, ""]
        if name in durations:
            load = case_rows[0].extra.get("load_1min")
            load_text = "" if load is None else f" (1-minute load average at its start: {load:.2f})"
            lines += [f"Case run time: {durations[name]:.1f} s{load_text}.", ""]
        lines += [markdown_table(case_rows)]
    if images:
        lines += ["", "## Plots", ""]
        lines += [f"![{name.rsplit('.', 1)[0]}]({image_dir}/{name})" for name in images]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


_ROW_KEYS = ("case", "group", "impl", "kind", "input", "status", "median_s",
             "median_wall_s", "median_cpu_s", "first_call_s", "repeats", "ns_per_cell",
             "diff_vs_skpih", "note")


def write_json(path, rows, info, durations, command="", clock="wall"):
    """Raw results (for scripts): machine info, durations, one dict per row."""
    def clean(value):
        if isinstance(value, float) and not math.isfinite(value):
            return None
        return value

    data = {"command": command, "clock": clock, "machine": info,
            "durations_s": durations, "rows": []}
    for r in rows:
        extra = {k: clean(v) for k, v in r.extra.items() if k != "value"
                 and isinstance(v, (int, float, str, bool, list, type(None)))}
        data["rows"].append({
            "case": r.case, "group": r.group, "impl": r.impl, "kind": r.kind,
            "input": r.size, "status": r.status, "median_s": clean(r.median_s),
            "median_wall_s": clean(r.median_wall_s), "median_cpu_s": clean(r.median_cpu_s),
            "first_call_s": clean(r.first_call_s), "repeats": r.repeats,
            "ns_per_cell": clean(r.ns_per_cell), "diff_vs_skpih": clean(r.diff_vs_skpih),
            "note": r.note, **extra})
    Path(path).write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


def load_json(path):
    """Rows, machine info, durations, command and clock of a ``results.json``."""
    from .harness import Row

    data = json.loads(Path(path).read_text(encoding="utf-8"))
    nan = float("nan")
    rows = []
    for d in data["rows"]:
        row = Row(d["case"], d["impl"], d["kind"], d["input"], group=d["group"],
                  status=d["status"], repeats=d["repeats"], note=d["note"])
        for key in ("median_s", "median_wall_s", "median_cpu_s", "first_call_s",
                    "diff_vs_skpih"):
            setattr(row, key, nan if d.get(key) is None else d[key])
        if d.get("ns_per_cell") is not None and d["ns_per_cell"] > 0:
            row.n_cells = row.median_s / d["ns_per_cell"] * 1e9
        row.extra = {k: v for k, v in d.items() if k not in _ROW_KEYS}
        rows.append(row)
    return (rows, data["machine"], data["durations_s"], data.get("command", ""),
            data.get("clock", "wall"))
