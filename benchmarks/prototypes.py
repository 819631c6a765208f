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

    python benchmarks/prototypes.py            # writes docs/
    python benchmarks/prototypes.py --quick    # 2 splits, paper preset, 1 repeat
    python benchmarks/prototypes.py --splits 5 --out /tmp/prototypes
"""

import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sklearn.base import clone  # noqa: E402

from benchmarks.pages import argument_parser, best_time, command_line, header, \
    output_folder, publish, table  # noqa: E402

from skpih.datasets import load_peg_in_hole  # noqa: E402
from skpih.experiments import (  # noqa: E402
    default_configurations,
    run_classification,
    stratified_splits,
    summarize_classification,
)

PRESETS = ("paper", "adverse")
CHOICES = (1, 2, "auto")


def accuracy(n_splits, n_jobs, presets=PRESETS):
    rows, chosen = [], []
    base = default_configurations()["dba-dtw"]
    configurations = {f"k={k}": clone(base).set_params(n_prototypes_per_class=k)
                      for k in CHOICES}
    for preset in presets:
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


def cost(repeats, presets=PRESETS):
    rows = []
    for preset in presets:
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
                row[f"fit_k={k}_s"] = best_time(
                    lambda m=model: clone(m).fit(X_train, y_train), repeats)
            row["ratio_auto_to_k=1"] = row["fit_k=auto_s"] / row["fit_k=1_s"]
            rows.append(row)
        print(f"  cost: {preset}", flush=True)
    return pd.DataFrame(rows)


def report(acc, chosen, times, command, n_splits):
    counts = (chosen.groupby(["preset", "k"]).size().unstack(fill_value=0)
              .rename(columns=lambda k: f"k={k}").reset_index())
    return [
        *header("Prototypes per class: measured", command),
        "## Accuracy", "",
        f"`dba-dtw` (DBA prototypes, per-axis DTW) over {n_splits} splits of "
        "the paper's protocol (7 training corrections per type, seed 0).", "",
        table(acc, {"accuracy_mean": "{:.2%}", "accuracy_std": "{:.2%}"}), "",
        "Numbers of prototypes `\"auto\"` chose, all error types and splits "
        "pooled:", "",
        table(counts), "",
        "## Cost", "",
        "Fit on the first split (84 corrections of 12 types), best of the "
        "repeats, seconds.", "",
        table(times, {**{c: "{:.3f}" for c in times.columns if c.endswith("_s")},
                      "ratio_auto_to_k=1": "{:.2f}x"}), "",
    ]


def main(argv=None):
    args = argument_parser(__doc__, "2 splits, the paper preset, 1 repeat",
                           splits=20, repeats=3, n_jobs=2).parse_args(argv)
    n_splits = args.splits or (2 if args.quick else 20)
    repeats = args.repeats or (1 if args.quick else 3)
    presets = PRESETS[:1] if args.quick else PRESETS
    warnings.simplefilter("ignore")
    command = command_line("prototypes.py", argv)
    acc, chosen = accuracy(n_splits, args.n_jobs, presets)
    times = cost(repeats, presets)
    publish(report(acc, chosen, times, command, n_splits),
            output_folder(args.out, args.quick, "prototypes"), "prototypes_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
