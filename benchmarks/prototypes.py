"""Prototypes per class, measured: ``n_prototypes_per_class="auto"``
against a fixed number.

``"auto"`` gives each class the smallest number of prototypes (at most
``max_prototypes_per_class=3``) with which the nearest medoid labels the
training demonstrations of all classes best. Three measurements, written to
``docs/prototypes_results.md``:

1. The embedded data, both presets, the experiment's protocol
   (``skpih.experiments.run_classification``, seed 0) with 7 and with 4
   training corrections per type over ``--splits`` splits: the
   experiment's ``dba-dtw`` (DBA prototypes, per-axis DTW) with k = 1, 2,
   3 and ``"auto"``, and its ``nn-dtw`` (the nearest training correction)
   for reference: accuracy and the mean number of prototypes per class.
2. aeon's shipped BasicMotions and JapaneseVowels (train and test splits
   pooled), the same protocol with 4 and with 5 training series per label,
   ``DBAPrototypeClassifier(n_kernels=None, n_waypoints=None,
   metric="dtw")`` with k = 1, 2, 3 and ``"auto"``, and
   ``DTWNeighborsClassifier(metric="dtw")`` for reference: on the sets as
   they are (one mode per class), and with classes merged into labels of
   two modes each (consecutive pairs of the sorted classes; JapaneseVowels'
   ninth class dropped).
3. Fit CPU time of every k over the fit time with one prototype, for the
   DBA and the mean configurations, on the first split of each preset
   (median of ``--repeats`` fits after a first, compiling one).

Usage::

    python benchmarks/prototypes.py            # writes docs/
    python benchmarks/prototypes.py --quick    # 2 splits, paper preset, BasicMotions
    python benchmarks/prototypes.py --splits 5 --out /tmp/prototypes
"""

import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sklearn.base import clone  # noqa: E402

from benchmarks.harness import time_call  # noqa: E402
from benchmarks.neighbors import aeon_pooled, formatted  # noqa: E402
from benchmarks.pages import argument_parser, command_line, header, \
    output_folder, publish, table  # noqa: E402
from skpih.classification import (  # noqa: E402
    DBAPrototypeClassifier,
    DTWNeighborsClassifier,
)
from skpih.datasets import load_peg_in_hole  # noqa: E402
from skpih.experiments import (  # noqa: E402
    default_configurations,
    run_classification,
    stratified_splits,
)

PRESETS = ("paper", "adverse")
AEON_SETS = ("BasicMotions", "JapaneseVowels")
CHOICES = (1, 2, 3, "auto")
REFERENCE = "1-NN"


def _with_choices(base, reference):
    """``{"k=...": base with that number of prototypes}`` and the
    reference."""
    return {**{f"k={k}": clone(base).set_params(n_prototypes_per_class=k)
               for k in CHOICES}, REFERENCE: reference}


def merged_labels(y):
    """Consecutive pairs of the sorted classes merged into one label
    (``"a+b"``); a last class without a pair is dropped (None)."""
    classes = np.unique(y)
    pairs = {c: f"{classes[i - i % 2]}+{classes[i - i % 2 + 1]}"
             for i, c in enumerate(classes) if i - i % 2 + 1 < classes.size}
    return np.array([pairs.get(c) for c in y], dtype=object)


def _summary(frame, **description):
    """Per configuration: accuracy mean and standard deviation over the
    splits, mean number of prototypes per class."""
    rows = []
    for name, group in frame.groupby("configuration", sort=False):
        rows.append({**description, "classifier": name,
                     "accuracy_mean": group["accuracy"].mean(),
                     "accuracy_std": group["accuracy"].std(ddof=1),
                     "mean_k": group["n_prototypes_mean"].mean()})
    return rows


def presets_accuracy(n_splits, n_jobs, presets=PRESETS, train_sizes=(7, 4)):
    configurations = default_configurations()
    choices = _with_choices(configurations["dba-dtw"], configurations["nn-dtw"])
    rows = []
    for preset in presets:
        for train_size in train_sizes:
            rows += _summary(run_classification(
                preset=preset, n_repeats=n_splits, train_size=train_size,
                configurations=choices, random_state=0, n_jobs=n_jobs),
                dataset=preset, labels="error types", train_size=train_size)
            print(f"  accuracy: {preset}, {train_size} per type", flush=True)
    return pd.DataFrame(rows)


def aeon_accuracy(n_splits, n_jobs, names=AEON_SETS, train_sizes=(4, 5)):
    base = DBAPrototypeClassifier(n_kernels=None, n_waypoints=None, metric="dtw",
                                  temperature="median")
    choices = _with_choices(base, DTWNeighborsClassifier(metric="dtw"))
    rows = []
    for name in names:
        X, y = aeon_pooled(name)
        merged = merged_labels(y)
        keep = merged != None  # noqa: E711  (an object array)
        variants = {"classes": (X, y),
                    "merged pairs": ([x for x, k in zip(X, keep) if k],
                                     merged[keep].astype(str))}
        for labels, (Xv, yv) in variants.items():
            for train_size in train_sizes:
                rows += _summary(run_classification(
                    (Xv, yv), n_repeats=n_splits, train_size=train_size,
                    configurations=choices, random_state=0, n_jobs=n_jobs),
                    dataset=name, labels=f"{labels} ({np.unique(yv).size})",
                    train_size=train_size)
            print(f"  accuracy: {name}, {labels}", flush=True)
    return pd.DataFrame(rows)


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
                row[f"fit_k={k}_s"] = time_call(
                    lambda m=model: clone(m).fit(X_train, y_train), repeats,
                    min_batch_s=0).median_cpu_s
            for k in CHOICES[1:]:
                row[f"k={k} / k=1"] = row[f"fit_k={k}_s"] / row["fit_k=1_s"]
            rows.append(row)
        print(f"  cost: {preset}", flush=True)
    return pd.DataFrame(rows)


def _accuracy_table(frame, keys):
    columns = keys + ["classifier", "accuracy_mean", "accuracy_std", "mean_k"]
    frame = frame.assign(mean_k=frame["mean_k"].where(
        frame["classifier"] != REFERENCE))
    return table(formatted(frame[columns], {
        "accuracy_mean": "{:.2%}", "accuracy_std": "{:.2%}", "mean_k": "{:.2f}"})
        .rename(columns={"accuracy_mean": "accuracy", "accuracy_std": "std",
                         "mean_k": "mean k", "train_size": "train per label"}))


def report(presets, aeon, times, command, n_splits):
    splits = f"{n_splits} split{'s' * (n_splits > 1)}"
    return [
        *header("Prototypes per class: measured", command),
        "`k=1`, `k=2`, `k=3`: a fixed number of prototypes per class; "
        "`k=auto`: `n_prototypes_per_class=\"auto\"` (at most 3); `mean k`: "
        "the number of prototypes per class, averaged over the classes and "
        "the splits; `1-NN`: the nearest training demonstration, for "
        "reference. Accuracy: mean and standard deviation over the splits "
        "of the experiment's protocol (`run_classification(..., "
        f"random_state=0)`: {splits}, the given number of training series "
        "per label drawn at random, all others test).", "",
        "## The embedded data", "",
        "The experiment's `dba-dtw` (DBA prototypes, per-axis DTW, RBF "
        "resampling to 150 waypoints) and `nn-dtw` (`1-NN`), 12 error types "
        "of 10 corrections.", "",
        _accuracy_table(presets, ["dataset", "train_size"]), "",
        "## aeon's BasicMotions and JapaneseVowels", "",
        "Train and test splits pooled; `DBAPrototypeClassifier(n_kernels=None, "
        "n_waypoints=None, metric=\"dtw\")` and `DTWNeighborsClassifier("
        "metric=\"dtw\")` (`1-NN`). `classes`: the sets' own classes (one "
        "mode each); `merged pairs`: consecutive pairs of the sorted classes "
        "as one label (BasicMotions: badminton+running, standing+walking; "
        "JapaneseVowels: speakers 1+2, 3+4, 5+6, 7+8, speaker 9 dropped), "
        "each label of two modes; the number of labels in brackets.", "",
        _accuracy_table(aeon, ["dataset", "labels", "train_size"]), "",
        "## Cost", "",
        "Fit on the first split of the embedded data (84 corrections of 12 "
        "types), CPU seconds, median of the repeats after a first fit; `k=n "
        "/ k=1`: over the fit with one prototype.", "",
        table(formatted(times, {
            **{c: "{:.3f}" for c in times.columns if c.endswith("_s")},
            **{c: "{:.2f}x" for c in times.columns if c.endswith("/ k=1")}})), "",
    ]


def main(argv=None):
    args = argument_parser(__doc__, "2 splits, the paper preset, BasicMotions, "
                           "1 repeat", splits=10, repeats=3, n_jobs=2).parse_args(argv)
    n_splits = args.splits or (2 if args.quick else 10)
    repeats = args.repeats or (1 if args.quick else 3)
    presets = PRESETS[:1] if args.quick else PRESETS
    warnings.simplefilter("ignore")
    command = command_line("prototypes.py", argv)
    acc = presets_accuracy(n_splits, args.n_jobs, presets)
    aeon = aeon_accuracy(n_splits, args.n_jobs,
                         AEON_SETS[:1] if args.quick else AEON_SETS)
    times = cost(repeats, presets)
    publish(report(acc, aeon, times, command, n_splits),
            output_folder(args.out, args.quick, "prototypes"), "prototypes_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
