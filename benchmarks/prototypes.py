"""Prototypes per class, measured: accuracy and cost of ``"auto"``.

Two measurements, written to ``docs/prototypes_results.md``:

1. Accuracy of per-axis DTW with DBA prototypes (``dba-dtw``) with one,
   two and ``"auto"`` prototypes per class, on both presets of the embedded
   data, over ``--splits`` splits of the paper's protocol
   (``skpih.experiments.run_classification``, seed 0), and the numbers of
   prototypes ``"auto"`` chose (all types and splits pooled).
2. Fit time of ``"auto"`` over the fit time with one prototype, for the
   DBA and the mean configurations, on the first split of each preset
   (best of ``--repeats`` fits, compiled).

Usage::

    python benchmarks/prototypes.py
    python benchmarks/prototypes.py --splits 5 --out /tmp/prototypes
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
CHOICES = (1, 2, "auto")


def accuracy(n_splits, n_jobs):
    rows, chosen = [], []
    base = default_configurations()["dba-dtw"]
    configurations = {f"k={k}": clone(base).set_params(n_prototypes_per_class=k)
                      for k in CHOICES}
    for preset in PRESETS:
        summary = summarize_classification(run_classification(
            preset=preset, n_repeats=n_splits, configurations=configurations,
            random_state=0, n_jobs=n_jobs))
        for r in summary.itertuples():
            rows.append({"preset": preset, "n_prototypes_per_class": r.configuration,
                         "accuracy_mean": r.accuracy_mean,
                         "accuracy_std": r.accuracy_std})
        data = load_peg_in_hole(preset=preset)
        X, y = data.data, np.asarray(data.target)
        for seed, (train, _) in enumerate(stratified_splits(y, n_splits, 7, 0)):
            clf = clone(configurations["k=auto"]).fit([X[i] for i in train],
                                                     y[train])
            chosen += [{"preset": preset, "split": seed, "error_type": c, "k": k}
                       for c, k in zip(clf.classes_, clf.n_prototypes_)]
        print(f"  accuracy: {preset}", flush=True)
    return pd.DataFrame(rows), pd.DataFrame(chosen)


def cost(repeats):
    rows = []
    for preset in PRESETS:
        data = load_peg_in_hole(preset=preset)
        X, y = data.data, np.asarray(data.target)
        (train, _), = stratified_splits(y, 1, 7, 0)
        X_train, y_train = [X[i] for i in train], y[train]
        for name in ("dba-dtw", "dba-qdtw", "mean-dtw", "mean-rbf"):
            row = {"preset": preset, "configuration": name}
            for k in CHOICES:
                model = clone(default_configurations()[name]).set_params(
                    n_prototypes_per_class=k, random_state=0)
                model.fit(X_train, y_train)  # compiled, caches warm
                times = []
                for _ in range(repeats):
                    start = time.perf_counter()
                    clone(model).fit(X_train, y_train)
                    times.append(time.perf_counter() - start)
                row[f"fit_k={k}_s"] = min(times)
            row["ratio_auto_to_k=1"] = row["fit_k=auto_s"] / row["fit_k=1_s"]
            rows.append(row)
        print(f"  cost: {preset}", flush=True)
    return pd.DataFrame(rows)


def _table(frame, formats):
    columns = list(frame.columns)
    lines = ["| " + " | ".join(columns) + " |",
             "| " + " | ".join("---" for _ in columns) + " |"]
    lines += ["| " + " | ".join(formats.get(c, "{}").format(r[c]) for c in columns)
              + " |" for _, r in frame.iterrows()]
    return "\n".join(lines)


def report(acc, chosen, times, command, n_splits):
    counts = (chosen.groupby(["preset", "k"]).size().unstack(fill_value=0)
              .rename(columns=lambda k: f"k={k}").reset_index())
    return "\n".join([
        "# Prototypes per class: measured", "",
        f"Command: `{command}`. Machine: {platform.machine()}, "
        f"{platform.python_implementation()} {platform.python_version()}.", "",
        "## Accuracy", "",
        f"`dba-dtw` (DBA prototypes, per-axis DTW) over {n_splits} splits of "
        "the paper's protocol (7 training corrections per type, seed 0).", "",
        _table(acc, {"accuracy_mean": "{:.2%}", "accuracy_std": "{:.2%}"}), "",
        "Numbers of prototypes `\"auto\"` chose, all error types and splits "
        "pooled:", "",
        _table(counts, {}), "",
        "## Cost", "",
        "Fit on the first split (84 corrections of 12 types), best of the "
        "repeats, seconds.", "",
        _table(times, {**{c: "{:.3f}" for c in times.columns if c.endswith("_s")},
                       "ratio_auto_to_k=1": "{:.2f}x"}), "",
    ])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--splits", type=int, default=20)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--n-jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=ROOT / "docs")
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    acc, chosen = accuracy(args.splits, args.n_jobs)
    times = cost(args.repeats)
    command = "python benchmarks/prototypes.py " + " ".join(
        argv if argv is not None else sys.argv[1:])
    text = report(acc, chosen, times, command.strip(), args.splits)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "prototypes_results.md").write_text(text + "\n", encoding="utf-8")
    print(text)


if __name__ == "__main__":
    main()
