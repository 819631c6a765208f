"""Novelty detection, measured: detection, false alarms, calibration, cost.

Two novelty scores: ``"neighbors"`` (the prototype classifiers' default and
the only score of ``DTWNeighborsClassifier``), a query's distance to the
nearest training demonstration of any class divided by the scale of that
demonstration's class; ``"prototype"``, its distance to the nearest
prototype divided by that prototype's class scale. Three measurements,
written to ``docs/novelty_results.md`` (and the raw rows to
``docs/novelty_results.csv``):

1. Leave one error type out on the embedded data, each preset, over
   ``--splits`` splits (``skpih.experiments.run_novelty`` with
   ``random_state`` 0, 1, ...; every configuration of
   ``default_configurations``, ``nn-dtw`` the neighbours classifier): per
   configuration and novelty score the ROC AUC, the detection rate at
   ``novelty_alpha=0.05`` and the measured false-alarm rate at every
   nominal rate of ``skpih.experiments.ALPHAS`` (pooled over the held-out
   types of a split, then averaged over splits).
2. Hold one class out on aeon's shipped JapaneseVowels and BasicMotions
   (their train split for fitting; the test split of the other classes
   known, the held-out class novel; ``benchmarks/neighbors.py``'s
   measurement): ROC AUC, detection and false alarms per classifier and
   score, the false alarms also on the known series labelled right and
   wrong.
3. Cost of novelty detection: the fit time of every configuration with
   ``novelty_threshold="auto"`` (each score) over the fit time without, on
   the embedded data's first split (best of ``--repeats`` fits, compiled).

Usage::

    python benchmarks/novelty.py                  # all three, 10 splits, writes docs/
    python benchmarks/novelty.py --quick          # 1 split, paper preset, BasicMotions
    python benchmarks/novelty.py --splits 3 --out /tmp/novelty
    python benchmarks/novelty.py --parts cost aeon
"""

import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sklearn.base import clone  # noqa: E402

from benchmarks.neighbors import (  # noqa: E402
    AEON_RESAMPLING,
    NOVELTY_LEGEND,
    NOVELTY_SETS,
    formatted,
    hold_one_class_out,
    novelty_table,
    summarise_novelty,
)
from benchmarks.pages import argument_parser, best_time, command_line, header, \
    output_folder, publish, table  # noqa: E402
from skpih.classification import (  # noqa: E402
    DBAPrototypeClassifier,
    DTWNeighborsClassifier,
    RBFWeightClassifier,
)
from skpih.datasets import load_peg_in_hole  # noqa: E402
from skpih.exceptions import CalibrationWarning  # noqa: E402
from skpih.experiments import (  # noqa: E402
    ALPHAS,
    NOVELTY_CONFIGURATIONS,
    default_configurations,
    run_novelty,
    stratified_splits,
)

SCORES = ("neighbors", "prototype")


# ----------------------------------------------------------------- part 1
def leave_one_type_out(preset, n_splits, n_jobs):
    """Rows of run_novelty over ``n_splits`` splits, with a ``split`` column
    (the neighbours classifier's one score named ``"neighbors"``)."""
    frames = []
    for seed in range(n_splits):
        frame = run_novelty(preset=preset, random_state=seed, n_jobs=n_jobs,
                            configurations=[*NOVELTY_CONFIGURATIONS, "nn-dtw"])
        frame["novelty_score"] = frame["novelty_score"].fillna("neighbors")
        frames.append(frame.assign(preset=preset, split=seed))
        print(f"  {preset}: split {seed + 1}/{n_splits}", flush=True)
    return pd.concat(frames, ignore_index=True)


def summarise_splits(rows):
    """Per preset, configuration and score: AUC (mean of the held-out
    types, averaged over splits), detection at 0.05 and the false-alarm
    rate at each nominal rate (pooled per split, averaged over splits)."""
    pooled = []
    keys = ["preset", "configuration", "novelty_score", "split"]
    for key, group in rows.groupby(keys, sort=False):
        out = dict(zip(keys, key), auc=group["auc"].mean())
        for alpha in ALPHAS:
            for kind, n in (("false_alarm", "n_known"), ("detection", "n_novel")):
                column = f"{kind}_at_{alpha:g}"
                out[column] = np.sum(group[column] * group[n]) / group[n].sum()
        pooled.append(out)
    pooled = pd.DataFrame(pooled)
    summary = pooled.groupby(keys[:-1], sort=False).agg(
        n_splits=("split", "count"), auc_mean=("auc", "mean"),
        auc_std=("auc", "std"),
        **{c: (c, "mean") for c in pooled.columns
           if c.startswith(("false_alarm_at_", "detection_at_"))},
    ).reset_index()
    return summary


# ----------------------------------------------------------------- part 2
def aeon_classifiers(name):
    """Every classifier and score on one of aeon's sets: the prototype
    classifiers resampled by ``AEON_RESAMPLING``, the neighbours classifier
    as given."""
    out = {}
    for label, (Classifier, params) in {
            "DBA, dtw": (DBAPrototypeClassifier, {"metric": "dtw"}),
            "DBA, dtw_per_axis": (DBAPrototypeClassifier,
                                  {"metric": "dtw_per_axis"}),
            "RBF weights": (RBFWeightClassifier, {})}.items():
        for score in SCORES:
            out[f"{label}, {score}"] = Classifier(
                novelty_score=score, random_state=0, **AEON_RESAMPLING[name],
                **params)
    for metric in ("dtw", "dtw_per_axis"):
        out[f"1-NN, {metric}"] = DTWNeighborsClassifier(metric=metric)
    return out


# ----------------------------------------------------------------- part 3
def fit_cost(repeats):
    data = load_peg_in_hole()
    X, y = data.data, np.asarray(data.target)
    (train, _), = stratified_splits(y, 1, 7, 0)
    X_train, y_train = [X[i] for i in train], y[train]
    rows = []
    for name, estimator in default_configurations().items():
        row = {"configuration": name, "n_train": len(y_train),
               "n_types": int(np.unique(y_train).size)}
        own = estimator.get_params()
        variants = {"none": {"novelty_threshold": None}}
        variants.update({score: {"novelty_threshold": "auto",
                                 **({"novelty_score": score}
                                    if "novelty_score" in own else {})}
                         for score in SCORES
                         if "novelty_score" in own or score == "neighbors"})
        for variant, params in variants.items():
            if "random_state" in own:
                params = {"random_state": 0, **params}
            model = clone(estimator).set_params(**params)
            model.fit(X_train, y_train)  # compiled, caches warm
            row[f"fit_{variant}_s"] = best_time(
                lambda m=model: clone(m).fit(X_train, y_train), repeats)
        for score in SCORES:
            row[f"ratio_{score}"] = row.get(f"fit_{score}_s", np.nan) / row[
                "fit_none_s"]
        rows.append(row)
        print(f"  cost: {name}", flush=True)
    return pd.DataFrame(rows)


# ----------------------------------------------------------------- report
def report(splits, aeon, cost, command):
    lines = header("Novelty detection: measured", command)
    lines += [
        "Two novelty scores, each divided by a class scale and thresholded "
        "by a conformal p-value at `novelty_alpha` against the training "
        "demonstrations' leave-one-out scores: `neighbors` (the default, "
        "and the only score of `DTWNeighborsClassifier`), the distance to "
        "the nearest training demonstration of any class, divided by the "
        "scale of that demonstration's class; `prototype`, the distance to "
        "the nearest prototype, divided by the scale of its class.", ""]
    pct = "{:.1%}"
    if splits is not None:
        n = int(splits["n_splits"].max())
        lines += [
            "## Leave one error type out, embedded data", "",
            f"Mean over {n} split{'s' * (n > 1)} "
            f"(`run_novelty(random_state=0..{n - 1})`); "
            "false-alarm and detection rates pooled over the held-out types "
            "of a split. The configurations of `NOVELTY_CONFIGURATIONS`, one "
            "per way of comparing corrections, DBA prototypes one and two "
            "per type (the neighbours score depends on the comparison "
            "only), and `nn-dtw`; "
            "`nn-dtw`, the neighbours classifier (per-axis DTW, resampled "
            "as `dba-dtw`), has the neighbours score only. `FAR@a`: "
            "measured false-alarm rate on known test "
            "corrections at nominal rate `a`; `det@0.05`: detected novel "
            "corrections at `novelty_alpha=0.05`.", ""]
        columns = ["preset", "configuration", "novelty_score", "auc_mean",
                   "detection_at_0.05"] + [f"false_alarm_at_{a:g}" for a in ALPHAS]
        formats = {"auc_mean": "{:.3f}", **{c: pct for c in columns[4:]}}
        lines += [table(splits, formats, columns).replace(
            "false_alarm_at_", "FAR@").replace("detection_at_0.05", "det@0.05"), ""]
    if aeon is not None:
        lines += [
            "## Hold one class out, aeon's shipped data", "",
            "Fitted on the train split without one class; known queries: "
            "the test split of the other classes; novel: the held-out "
            "class's series of both splits. The prototype classifiers "
            "resampled as " + ", ".join(
                f"{n} `n_kernels={s['n_kernels']}, n_waypoints="
                f"{s['n_waypoints']}`" for n, s in AEON_RESAMPLING.items())
            + "; `1-NN`: `DTWNeighborsClassifier(metric=...)`, resampling "
            "off.", "", NOVELTY_LEGEND, "",
            novelty_table(summarise_novelty(aeon)), ""]
    if cost is not None:
        lines += [
            "## Cost of novelty detection", "",
            f"Fit on the embedded data's first split ({cost['n_train'][0]} "
            f"corrections of {cost['n_types'][0]} types), best of the "
            "repeats, seconds; ratio = fit with `novelty_threshold=\"auto\"` "
            "over fit without (`nn-dtw`: the neighbours score only).", "",
            table(formatted(cost.drop(columns=["n_train", "n_types"]),
                            {c: "{:.3f}" for c in cost.columns if c.endswith("_s")}
                            | {c: "{:.2f}x" for c in cost.columns
                               if c.startswith("ratio")})),
            ""]
    return lines


def main(argv=None):
    parser = argument_parser(__doc__, "1 split, the paper preset, BasicMotions "
                             "only, 1 repeat", splits=10, repeats=3, n_jobs=2)
    parser.add_argument("--presets", nargs="+", default=None,
                        help="presets of the embedded data (default paper adverse)")
    parser.add_argument("--parts", nargs="+", default=["splits", "aeon", "cost"],
                        choices=["splits", "aeon", "cost"])
    args = parser.parse_args(argv)
    n_splits = args.splits or (1 if args.quick else 10)
    presets = args.presets or (["paper"] if args.quick else ["paper", "adverse"])
    repeats = args.repeats or (1 if args.quick else 3)
    warnings.simplefilter("ignore", CalibrationWarning)
    command = command_line("novelty.py", argv)
    splits = aeon = cost = None
    raw = []
    if "splits" in args.parts:
        rows = pd.concat([leave_one_type_out(p, n_splits, args.n_jobs)
                          for p in presets], ignore_index=True)
        raw.append(rows.assign(part="splits"))
        splits = summarise_splits(rows)
    if "aeon" in args.parts:
        aeon = hold_one_class_out(NOVELTY_SETS[:1] if args.quick
                                  else NOVELTY_SETS, aeon_classifiers)
        raw.append(aeon.assign(part="aeon"))
    if "cost" in args.parts:
        cost = fit_cost(repeats)
        raw.append(cost.assign(part="cost"))
    out = output_folder(args.out, args.quick, "novelty")
    pd.concat(raw, ignore_index=True).to_csv(out / "novelty_results.csv",
                                             index=False)
    publish(report(splits, aeon, cost, command), out, "novelty_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
