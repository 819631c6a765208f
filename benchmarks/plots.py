"""PNG plots of a benchmark run (matplotlib, Agg backend)."""

from pathlib import Path

COLORS = {"skpih": "#c0392b", "tslearn": "#2980b9", "aeon": "#27ae60",
          "dtaidistance": "#8e44ad"}
#: implementations drawn beside skpih's own row get colours of their own
#: (a line of its own colour, not a second red one)
REFERENCE_COLORS = {"skpih kernel only (no validation)": "#e67e22",
                    "skpih DBA loop": "#e67e22"}

#: the speed-up plot's row labels: what was timed, by public name
SPEEDUP_LABELS = {
    ("pairwise", "skpih"): "(1) pairwise matrix, cdist_dtw",
    ("single", "skpih"): "(2) one long pair, dtw",
    ("per_axis", "skpih dtw_per_axis"): "(3) per-axis DTW, dtw_per_axis",
    ("dba", "skpih dba"): "(5) DBA, dba",
    ("dba", "skpih DBA loop"): "(5) DBA iterations only (no input checks)",
    ("end_to_end", "skpih"): "(6) DBAPrototypeClassifier fit + predict",
}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _color(impl):
    if impl in REFERENCE_COLORS:
        return REFERENCE_COLORS[impl]
    return COLORS.get(impl.split()[0], "#7f8c8d")


def plot_ns_per_cell(rows, path):
    """Grouped bars: ns per cell of every implementation, cases (1) and (2)."""
    cases = [c for c in ("pairwise", "single")
             if any(r.case == c and r.ok for r in rows)]
    if not cases:
        return False
    plt = _pyplot()
    impls = []
    for r in rows:
        if r.case in cases and r.ok and r.kind != "reference" and r.impl not in impls:
            impls.append(r.impl)
    fig, ax = plt.subplots(figsize=(7, 3.8))
    width = 0.8 / max(1, len(impls))
    top = 0.0
    for k, impl in enumerate(impls):
        xs, ys = [], []
        for c, case in enumerate(cases):
            r = next((r for r in rows if r.case == case and r.impl == impl and r.ok), None)
            if r is not None:
                xs.append(c + (k - (len(impls) - 1) / 2) * width)
                ys.append(r.ns_per_cell)
        bars = ax.bar(xs, ys, width, label=impl, color=_color(impl))
        ax.bar_label(bars, fmt="%.2f", fontsize=7)
        top = max([top, *ys])
    ax.set_ylim(0, 1.35 * top)
    labels = {"pairwise": "(1) pairwise matrix", "single": "(2) one long pair"}
    ax.set_xticks(range(len(cases)), [labels[c] for c in cases])
    ax.set_ylabel("ns per DP cell (lower is better)")
    ax.set_title("DTW cost per cell, single thread")
    ax.legend(fontsize=8, ncol=len(impls), loc="upper center")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def plot_speedups(rows, path):
    """Horizontal bars: skpih's speed-up over the fastest peer, per case."""
    items = []
    for r in rows:
        if r.ok and r.kind == "skpih" and "speedup" in r.extra and r.case != "window":
            # (the window curves have their own plot)
            label = SPEEDUP_LABELS.get((r.case, r.impl), f"({r.case}) {r.impl}")
            items.append((label, r.extra["speedup"],
                          r.extra.get("fastest_peer", "")))
    if not items:
        return False
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 0.5 * len(items) + 1.4))
    names = [i[0] for i in items][::-1]
    values = [i[1] for i in items][::-1]
    bars = ax.barh(names, values, color=COLORS["skpih"])
    ax.bar_label(bars, labels=[f"{v:.2f}x vs {p}" for _, v, p in items][::-1], fontsize=8)
    ax.axvline(1.0, color="k", lw=0.8)
    ax.set_xlabel("speed-up over the fastest peer (above 1: skpih faster)")
    ax.set_title("skpih against the fastest of tslearn, aeon, dtaidistance",
                 fontsize=10)
    ax.set_xlim(0, max(values) * 1.35)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def plot_window_curve(rows, path):
    """Against the Sakoe-Chiba radius, per pair length: time per pair and ns
    per band cell."""
    wrows = [r for r in rows if r.case == "window" and r.ok]
    if not wrows:
        return False
    plt = _pyplot()
    lengths = list(dict.fromkeys(r.extra.get("length") for r in wrows))
    fig, axes = plt.subplots(len(lengths), 2, figsize=(10, 4 * len(lengths)),
                             squeeze=False)
    for (ax, ax2), n in zip(axes, lengths):
        at_n = [r for r in wrows if r.extra.get("length") == n]
        radii = [r.extra["radius"] for r in at_n if r.extra["radius"] is not None]
        full_at = 2 * max(radii) if radii else 1
        for impl in dict.fromkeys(r.impl for r in at_n):
            pts = sorted((full_at if r.extra["radius"] is None else r.extra["radius"],
                          r.median_s * 1e3, r.ns_per_cell)
                         for r in at_n if r.impl == impl)
            reference = any(r.kind == "reference" for r in at_n if r.impl == impl)
            style = "o--" if reference else "o-"
            ax.plot([max(p[0], 0.5) for p in pts], [p[1] for p in pts], style,
                    label=impl, color=_color(impl), ms=4)
            ax2.plot([max(p[0], 0.5) for p in pts], [p[2] for p in pts], style,
                     label=impl, color=_color(impl), ms=4)
        size = at_n[0].size.split(",")[0]
        ax.set_title(f"Time per pair ({size})", fontsize=10)
        ax.set_ylabel("ms per pair")
        ax2.set_title(f"Cost per band cell ({size})", fontsize=10)
        ax2.set_ylabel("ns per cell of the band (flat = O(n r))")
        for a in (ax, ax2):
            a.set_xscale("log")
            a.set_yscale("log")
            a.set_xlabel(f"radius r (log; r=0 drawn at 0.5, no window at r={full_at})")
            a.legend(fontsize=7)
            a.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def plot_scaling(rows, path):
    """Log-log: fit and pruned predict time against the number of
    demonstrations, with the fitted lines and their slopes."""
    srows = [r for r in rows if r.case == "scaling" and r.ok and "N" in r.extra]
    if not srows:
        return False
    import numpy as np

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for series, style in (("fit", "o"), ("predict", "s")):
        pts = sorted((r.extra["N"], r.median_s) for r in srows
                     if r.extra.get("series") == series)
        if len(pts) < 2:
            continue
        n, t = np.array(pts, dtype=float).T
        slope, intercept = np.polyfit(np.log(n), np.log(t), 1)
        impl = next(r.impl for r in srows if r.extra.get("series") == series)
        name = impl.replace("skpih ", "")
        line, = ax.plot(n, t, style, label=f"{name}: slope {slope:.2f}")
        ax.plot(n, np.exp(intercept) * n ** slope, "-", color=line.get_color(),
                lw=1, alpha=0.7)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("number of demonstrations N (10 per class)")
    ax.set_ylabel("seconds")
    ax.set_title("DBAPrototypeClassifier: fit, and predict with pruning "
                 "(lines: least-squares fits)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def plot_pruning(rows, path):
    """Predict time against the number of prototypes, with and without pruning."""
    prows = [r for r in rows if r.case == "pruning" and r.ok and "K" in r.extra]
    if not prows:
        return False
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    series = {}
    for r in prows:
        key = (r.extra["window"], r.extra["prune"])
        series.setdefault(key, []).append((r.extra["K"], r.median_s, r.extra["fraction"]))
    for (window, prune), pts in sorted(series.items(), key=str):
        pts.sort()
        wtext = "no window" if window == "none" else f"window {window}"
        line, = ax.plot([p[0] for p in pts], [p[1] for p in pts],
                        "o-" if prune else "s--",
                        label=f"{wtext}, {'pruned' if prune else 'exhaustive'}")
        if prune:
            # at each K the slower pruned series is labelled above its point,
            # the faster one below, so that the labels never overlap
            for k, t, frac in pts:
                others = [p[1] for key, other in series.items()
                          if key[1] and key != (window, prune)
                          for p in other if p[0] == k]
                above = all(t >= o for o in others)
                ax.annotate(f"{100 * frac:.1f} %", (k, t), textcoords="offset points",
                            xytext=(0, 8 if above else -13), ha="center",
                            fontsize=7, color=line.get_color())
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("number of prototypes")
    ax.set_ylabel("seconds for all queries")
    ax.margins(x=0.08, y=0.15)
    n_queries = prows[0].size.split(" queries")[0]
    ax.set_title(f"nearest_prototypes, {n_queries} queries\nlabels: % of the pairs "
                 "whose DTW was started (early-abandoned ones included)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


PLOTS = {"ns_per_cell.png": plot_ns_per_cell, "speedup.png": plot_speedups,
         "window_curve.png": plot_window_curve, "pruning.png": plot_pruning,
         "scaling.png": plot_scaling}


def write_plots(rows, directory):
    """Write every plot that has data; return the file names written."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, fn in PLOTS.items():
        if fn(rows, directory / name):
            written.append(name)
    return written
