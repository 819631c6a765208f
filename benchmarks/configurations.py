"""Settings that the configuration guide discusses, measured.

Accuracy of the paper's protocol (``skpih.experiments.run_classification``:
7 training corrections per type, 36 test corrections, ``--splits`` seeded
splits, seed 0) on both presets of the embedded simulated data, for
variations of the default ``dba-dtw`` configuration (a Sakoe-Chiba
``window``, the arc-length ``parametrization``, raw queries, the dependent
``metric="dtw"``) and for ``orientation_weight`` of QDTW and of the RBF-weight
measure; with the fit + predict time of each setting on the first split
(compiled, best of ``--repeats``). Written to
``docs/configurations_results.md`` and rendered on the "Choosing a
configuration" page of the user guide.

Usage::

    python benchmarks/configurations.py
    python benchmarks/configurations.py --splits 5 --out /tmp/configurations
"""

import argparse
import platform
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sklearn.base import clone  # noqa: E402

from skpih.datasets import load_peg_in_hole  # noqa: E402
from skpih.experiments import (  # noqa: E402
    default_configurations,
    run_classification,
    stratified_splits,
    summarize_classification,
)

PRESETS = ("paper", "adverse")


def settings():
    """``{name: (what changes, estimator)}``, the defaults first."""
    base = default_configurations()
    dtw, qdtw, rbf = base["dba-dtw"], base["dba-qdtw"], base["dba-rbf"]
    out = {
        "dba-dtw": ("defaults: per-axis DTW (Eq. 3), DBA, no window", dtw),
        "dba-dtw window=0.1": ("Sakoe-Chiba radius 10 % of the longer length",
                               clone(dtw).set_params(window=0.1)),
        "dba-dtw window=0.02": ("Sakoe-Chiba radius 2 % of the longer length",
                                clone(dtw).set_params(window=0.02)),
        "dba-dtw arc_length": ('parametrization="arc_length"',
                               clone(dtw).set_params(parametrization="arc_length")),
        "dba-dtw raw queries": ("resample_queries=False",
                                clone(dtw).set_params(resample_queries=False)),
        "dba-dtw metric=dtw": ('metric="dtw" (one alignment, 7 raw channels)',
                               clone(dtw).set_params(metric="dtw")),
    }
    for w in (1.0, 0.1, 0.01, 0.001):
        out[f"dba-qdtw w={w:g}"] = (f"QDTW, orientation_weight={w:g}",
                                    clone(qdtw).set_params(orientation_weight=w))
    for w in (1.0, 0.1, 0.01):
        out[f"dba-rbf w={w:g}"] = (f"RBF weights (Eq. 1 + 2), orientation_weight={w:g}",
                                   clone(rbf).set_params(orientation_weight=w))
    return out


def accuracy(n_splits, n_jobs):
    configurations = {name: est for name, (_, est) in settings().items()}
    rows = []
    for preset in PRESETS:
        summary = summarize_classification(run_classification(
            preset=preset, n_repeats=n_splits, configurations=configurations,
            random_state=0, n_jobs=n_jobs))
        for r in summary.itertuples():
            rows.append({"preset": preset, "setting": r.configuration,
                         "accuracy_mean": r.accuracy_mean,
                         "accuracy_std": r.accuracy_std})
        print(f"  accuracy: {preset}", flush=True)
    return pd.DataFrame(rows)


def cost(repeats):
    data = load_peg_in_hole(preset="paper")
    X, y = data.data, np.asarray(data.target)
    (train, test), = stratified_splits(y, 1, 7, 0)
    X_train, y_train = [X[i] for i in train], y[train]
    X_test = [X[i] for i in test]
    rows = []
    for name, (_, est) in settings().items():
        clone(est).fit(X_train, y_train).predict(X_test)  # compiled
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            clone(est).fit(X_train, y_train).predict(X_test)
            times.append(time.perf_counter() - start)
        rows.append({"setting": name, "fit_predict_s": min(times)})
    print("  cost", flush=True)
    return pd.DataFrame(rows)


def report(acc, times, command, n_splits):
    described = settings()
    names = list(described)
    lines = [
        "# Accuracy and time of each setting", "",
        f"Command: `{command}`. Machine: {platform.machine()}, "
        f"{platform.python_implementation()} {platform.python_version()}.", "",
        f"Accuracy: mean ± standard deviation over {n_splits} splits of the "
        "paper's protocol (7 training and 3 test corrections per error type, "
        "36 test corrections, seed 0) on the embedded **simulated** data. "
        "Time: fit on the 84 training corrections and predict the 36 test "
        "corrections of the first split, `paper` preset, compiled, best of "
        "the repeats, one process with the default `n_jobs`.", "",
        "| setting | what changes | `paper` preset | `adverse` preset | fit + predict |",
        "| --- | --- | --- | --- | --- |",
    ]
    for name in names:
        cells = []
        for preset in PRESETS:
            r = acc[(acc.setting == name) & (acc.preset == preset)].iloc[0]
            cells.append(f"{r.accuracy_mean:.2%} ± {r.accuracy_std:.2%}")
        seconds = float(times.loc[times.setting == name, "fit_predict_s"].iloc[0])
        lines.append(f"| {name} | {described[name][0]} | {cells[0]} | {cells[1]} "
                     f"| {seconds:.2f} s |")
    return "\n".join(lines + [""])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--splits", type=int, default=20)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--n-jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=ROOT / "docs")
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    acc = accuracy(args.splits, args.n_jobs)
    times = cost(args.repeats)
    command = "python benchmarks/configurations.py " + " ".join(
        argv if argv is not None else sys.argv[1:])
    text = report(acc, times, command.strip(), args.splits)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "configurations_results.md").write_text(text, encoding="utf-8")
    print(text)


if __name__ == "__main__":
    main()
