"""Settings that the configuration guide discusses, measured.

Accuracy of the paper's protocol (``skpih.experiments.run_classification``:
7 training corrections per type, 36 test corrections, ``--splits`` seeded
splits, seed 0) on both presets of the embedded simulated data, for
variations of the default ``dba-dtw`` configuration (a Sakoe-Chiba band
``metric_params={"window": ...}``, the arc-length ``parametrization``, RBF
resampling off, the dependent ``metric="dtw"``) and for the
``orientation_weight`` of QDTW and of the RBF-weight measure; with the fit
+ predict time of each setting on the first split (compiled, best of
``--repeats``). Written to ``docs/configurations_results.md`` and rendered
on the "Choosing a configuration" page of the user guide.

Usage::

    python benchmarks/configurations.py            # writes docs/
    python benchmarks/configurations.py --quick    # 2 splits, 1 repeat: a smoke run
    python benchmarks/configurations.py --splits 5 --out /tmp/configurations
"""

import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sklearn.base import clone  # noqa: E402

from benchmarks.pages import argument_parser, best_time, command_line, header, \
    output_folder, publish  # noqa: E402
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
        "dba-dtw window=0.1": (
            'metric_params={"window": 0.1}: a Sakoe-Chiba radius of 10 % of '
            "the longer length",
            clone(dtw).set_params(metric_params={"window": 0.1})),
        "dba-dtw window=0.02": (
            'metric_params={"window": 0.02}: a Sakoe-Chiba radius of 2 % of '
            "the longer length",
            clone(dtw).set_params(metric_params={"window": 0.02})),
        "dba-dtw arc_length": (
            'averaging_params={"parametrization": "arc_length"}',
            clone(dtw).set_params(averaging_params={"parametrization": "arc_length"})),
        "dba-dtw no resampling": (
            "n_kernels=None, n_waypoints=None: DBA at the medoid's length, "
            "queries compared as recorded",
            clone(dtw).set_params(n_kernels=None, n_waypoints=None)),
        "dba-dtw metric=dtw": ('metric="dtw" (one alignment, 7 raw channels)',
                               clone(dtw).set_params(metric="dtw")),
    }
    for w in (1.0, 0.1, 0.01, 0.001):
        out[f"dba-qdtw w={w:g}"] = (
            f"QDTW, orientation_weight={w:g}",
            clone(qdtw).set_params(metric_params={"orientation_weight": w}))
    for w in (1.0, 0.1, 0.01):
        out[f"dba-rbf w={w:g}"] = (
            f"RBF weights (Eq. 1 + 2), orientation_weight={w:g}",
            clone(rbf).set_params(metric_params={"orientation_weight": w}))
    return out


def accuracy(n_splits, n_jobs):
    """``{(preset, setting): (mean, std)}`` of the accuracy over the splits."""
    configurations = {name: est for name, (_, est) in settings().items()}
    out = {}
    for preset in PRESETS:
        summary = summarize_classification(run_classification(
            preset=preset, n_repeats=n_splits, configurations=configurations,
            random_state=0, n_jobs=n_jobs))
        for r in summary.itertuples():
            out[preset, r.configuration] = (r.accuracy_mean, r.accuracy_std)
        print(f"  accuracy: {preset}", flush=True)
    return out


def cost(repeats):
    """``{setting: seconds}``: fit + predict on the first split, best of the
    repeats after one untimed call."""
    data = load_peg_in_hole(preset="paper")
    X, y = data.data, np.asarray(data.target)
    (train, test), = stratified_splits(y, 1, 7, 0)
    X_train, y_train = [X[i] for i in train], y[train]
    X_test = [X[i] for i in test]
    out = {}
    for name, (_, est) in settings().items():
        def call(est=est):
            clone(est).fit(X_train, y_train).predict(X_test)

        call()  # compiled
        out[name] = best_time(call, repeats)
    print("  cost", flush=True)
    return out


def report(acc, times, command, n_splits, n_jobs):
    lines = [
        *header("Accuracy and time of each setting", command),
        f"Accuracy: mean ± standard deviation over {n_splits} splits of the "
        "paper's protocol (7 training and 3 test corrections per error type, "
        "36 test corrections, seed 0) on the embedded **simulated** data, "
        f"`run_classification(n_jobs={n_jobs})`. Time: fit on the 84 training "
        "corrections and predict the 36 test corrections of the first split, "
        "`paper` preset, compiled, best of the repeats, in one process.", "",
        "| setting | what changes | `paper` preset | `adverse` preset | fit + predict |",
        "| --- | --- | --- | --- | --- |",
    ]
    for name, (what, _) in settings().items():
        cells = [f"{acc[preset, name][0]:.2%} ± {acc[preset, name][1]:.2%}"
                 for preset in PRESETS]
        lines.append(f"| {name} | {what} | {cells[0]} | {cells[1]} "
                     f"| {times[name]:.2f} s |")
    return lines + [""]


def main(argv=None):
    args = argument_parser(__doc__, "2 splits, 1 repeat", splits=20, repeats=3,
                           n_jobs=2).parse_args(argv)
    n_splits = args.splits or (2 if args.quick else 20)
    repeats = args.repeats or (1 if args.quick else 3)
    warnings.simplefilter("ignore")
    command = command_line("configurations.py", argv)
    acc = accuracy(n_splits, args.n_jobs)
    times = cost(repeats)
    publish(report(acc, times, command, n_splits, args.n_jobs),
            output_folder(args.out, args.quick, "configurations"),
            "configurations_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
