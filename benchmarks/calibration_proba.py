"""Calibration of ``predict_proba``, measured: ``temperature="auto"``
against ``temperature="median"``.

``predict_proba`` is ``softmax(-d_c / T)`` over a query's distances to the
classes' nearest prototypes. Two temperatures are compared on held-out
queries:

* ``"median"``: the median distance of the training demonstrations to their
  own class's prototype;
* ``"auto"`` (the default): temperature scaling, the ``T`` maximising the
  log-likelihood of the training labels, each demonstration's distance to
  its own class taken ``m / (m - 1)`` times its distance to its prototype
  of ``m`` members.

Data, written to ``docs/calibration_proba_results.md``:

1. JapaneseVowels from aeon's shipped files (no download), its own
   train/test split (270 / 370 series of 12 channels, 7 to 29 samples):
   both classifiers with their defaults, and ``DBAPrototypeClassifier``
   with resampling off.
2. The embedded data (``skpih.datasets.load_peg_in_hole``, presets
   ``paper`` and ``adverse``): the configurations of
   ``skpih.experiments.default_configurations`` with a temperature
   (the prototype classifiers; ``random_state=0``) over
   ``--splits`` splits of the paper's protocol (7 training corrections per
   type, seed 0), the test queries of all splits pooled.

Measures: accuracy, mean confidence (the largest probability), expected
calibration error (ECE: 10 equal-width confidence bins, the mean over the
queries of ``|accuracy - confidence|`` within each query's bin, Guo et al.
2017), mean negative log-likelihood of the true label (NLL), and the cost
of ``"auto"``: the median fit time over the splits (JapaneseVowels: the
best of ``--repeats`` fits), both temperatures.

Usage::

    python benchmarks/calibration_proba.py            # writes docs/
    python benchmarks/calibration_proba.py --quick    # 1 split, 1 repeat, paper preset
    python benchmarks/calibration_proba.py --splits 3 --out /tmp/calibration
"""

import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sklearn.base import clone  # noqa: E402

from benchmarks.pages import argument_parser, command_line, header, \
    output_folder, publish, table  # noqa: E402
from skpih.classification import (  # noqa: E402
    DBAPrototypeClassifier,
    RBFWeightClassifier,
)
from skpih.datasets import from_aeon, load_peg_in_hole  # noqa: E402
from skpih.experiments import (  # noqa: E402
    default_configurations,
    stratified_splits,
)

TEMPERATURES = ("median", "auto")
PRESETS = ("paper", "adverse")


def expected_calibration_error(proba, y, classes, n_bins=10):
    """ECE of probabilities ``proba`` (n, n_classes) for labels ``y``.

    The queries are binned by their confidence ``max_c p_c`` into
    ``n_bins`` equal-width bins ``(k / n_bins, (k + 1) / n_bins]``; the ECE
    is the sum over the bins of the fraction of queries in the bin times
    ``|accuracy - mean confidence|`` there.

    >>> p = np.array([[0.9, 0.1], [0.8, 0.2], [0.3, 0.7]])
    >>> round(expected_calibration_error(p, np.array([0, 1, 1]),
    ...                                  np.array([0, 1])), 4)
    0.3667
    """
    confidence = proba.max(axis=1)
    correct = classes[proba.argmax(axis=1)] == y
    bins = np.clip(np.ceil(confidence * n_bins).astype(int) - 1, 0, n_bins - 1)
    ece = 0.0
    for b in np.unique(bins):
        members = bins == b
        ece += members.mean() * abs(correct[members].mean()
                                    - confidence[members].mean())
    return float(ece)


def measures(proba, y, classes):
    own = proba[np.arange(len(y)), np.searchsorted(classes, y)]
    return {
        "accuracy": float(np.mean(classes[proba.argmax(axis=1)] == y)),
        "confidence": float(proba.max(axis=1).mean()),
        "ECE": expected_calibration_error(proba, y, classes),
        "NLL": float(-np.mean(np.log(np.maximum(own, 1e-300)))),
    }


def _timed_fit(model, X, y):
    start = time.perf_counter()
    model.fit(X, y)
    return model, time.perf_counter() - start


def _rows(name, data, models, X_train, y_train, X_test, y_test, repeats=1):
    """``(rows, probabilities, classes)``: one row per temperature, the
    measures on the test queries and the fit time, and the test
    probabilities by temperature."""
    rows, probas = [], {}
    for temperature in TEMPERATURES:
        # random_state=0: the k-means of several prototypes per class
        # repeats from run to run
        model = clone(models).set_params(temperature=temperature,
                                         random_state=0)
        # the best of the repeats (JapaneseVowels) or the median over the
        # splits (embedded data) leaves the first call's compilation out
        fitted, seconds = min((_timed_fit(clone(model), X_train, y_train)
                               for _ in range(repeats)), key=lambda r: r[1])
        probas[temperature] = fitted.predict_proba(X_test)
        rows.append({"data": data, "classifier": name,
                     "temperature": temperature,
                     **measures(probas[temperature], np.asarray(y_test),
                                fitted.classes_),
                     "T": fitted.temperature_, "fit_s": seconds})
    return rows, probas, fitted.classes_


def japanese_vowels(repeats):
    from aeon.datasets import load_japanese_vowels

    X_train, y_train = load_japanese_vowels(split="train")
    X_test, y_test = load_japanese_vowels(split="test")
    X_train, X_test = from_aeon(X_train), from_aeon(X_test)
    models = {
        "DBAPrototypeClassifier()": DBAPrototypeClassifier(),
        "DBAPrototypeClassifier(n_kernels=None, n_waypoints=None)":
            DBAPrototypeClassifier(n_kernels=None, n_waypoints=None),
        "RBFWeightClassifier()": RBFWeightClassifier(),
    }
    rows = []
    for name, model in models.items():
        rows += _rows(name, "JapaneseVowels", model, X_train, y_train, X_test,
                      y_test, repeats)[0]
        print(f"  JapaneseVowels: {name}", flush=True)
    return pd.DataFrame(rows)


def embedded(n_splits, presets=PRESETS):
    rows = []
    for preset in presets:
        data = load_peg_in_hole(preset=preset)
        X, y = data.data, np.asarray(data.target)
        for name, base in default_configurations().items():
            if "temperature" not in base.get_params():
                continue  # the neighbours' probabilities are vote shares
            probas = {t: [] for t in TEMPERATURES}
            temperatures = {t: [] for t in TEMPERATURES}
            seconds = {t: [] for t in TEMPERATURES}
            truths = []
            splits = stratified_splits(y, n_splits, 7, 0)
            # one untimed fit first: the kernels compiled or loaded
            clone(base).fit([X[i] for i in splits[0][0]], y[splits[0][0]])
            for train, test in splits:
                rows_, probas_, classes = _rows(
                    name, preset, base, [X[i] for i in train], y[train],
                    [X[i] for i in test], y[test])
                truths.append(y[test])
                for row in rows_:
                    t = row["temperature"]
                    temperatures[t].append(row["T"])
                    seconds[t].append(row["fit_s"])
                    probas[t].append(probas_[t])
            truth = np.concatenate(truths)
            for t in TEMPERATURES:
                rows.append({"data": f"embedded, {preset}", "classifier": name,
                             "temperature": t,
                             **measures(np.concatenate(probas[t]), truth,
                                        classes),
                             "T": np.array(temperatures[t]),
                             "fit_s": float(np.median(seconds[t]))})
            print(f"  embedded {preset}: {name}", flush=True)
    return pd.DataFrame(rows)


def _wide(frame):
    """One row per (data, classifier): accuracy, then each measure for
    both temperatures, and the fit-time ratio of "auto"."""
    out = []
    for (data, name), group in frame.groupby(["data", "classifier"], sort=False):
        by = group.set_index("temperature")
        row = {"data": data, "classifier": name,
               "accuracy": by.loc["auto", "accuracy"]}
        for t in TEMPERATURES:
            row[f"confidence ({t})"] = by.loc[t, "confidence"]
        for t in TEMPERATURES:
            row[f"ECE ({t})"] = by.loc[t, "ECE"]
        for t in TEMPERATURES:
            row[f"NLL ({t})"] = by.loc[t, "NLL"]
        row["T auto / T median"] = float(np.median(
            np.asarray(by.loc["auto", "T"]) / np.asarray(by.loc["median", "T"])))
        row["fit auto / fit median"] = (by.loc["auto", "fit_s"]
                                        / by.loc["median", "fit_s"])
        out.append(row)
    return pd.DataFrame(out)


FORMATS = {"accuracy": "{:.3f}", "confidence": "{:.3f}", "ECE": "{:.3f}",
           "NLL": "{:.3f}", "T auto": "{:.3f}", "fit auto": "{:.2f}x"}


def _summary(wide):
    """Per data set: the ECE of the defaults (``DBAPrototypeClassifier()``,
    ``dba-dtw`` on the embedded data) and the largest ECE of each
    temperature, with the classifier of the largest under ``"auto"``."""
    rows = []
    for data, group in wide.groupby("data", sort=False):
        default = group[group["classifier"].isin(
            ["DBAPrototypeClassifier()", "dba-dtw"])]
        worst = group.loc[group["ECE (auto)"].idxmax()]
        rows.append({
            "data": data,
            "ECE of the defaults (median)": float(default["ECE (median)"].iloc[0]),
            "ECE of the defaults (auto)": float(default["ECE (auto)"].iloc[0]),
            "largest ECE (median)": float(group["ECE (median)"].max()),
            "largest ECE (auto)": float(worst["ECE (auto)"]),
            "its classifier": worst["classifier"],
        })
    return pd.DataFrame(rows)


def report(frame, command, n_splits, machine=None):
    wide = _wide(frame)
    return [
        *header("Calibration of predict_proba: measured", command, machine),
        "`median`: `temperature=\"median\"`, the median distance of the "
        "training demonstrations to their own class's prototype; `auto`: the "
        "default, temperature scaling on the training demonstrations' "
        "distances, each one's own-class distance scaled by m / (m - 1) for "
        "a prototype of m members. ECE: expected calibration error over 10 "
        "equal-width confidence bins; NLL: mean negative log-likelihood of "
        "the true label; both on held-out queries (lower is better). "
        "JapaneseVowels: aeon's shipped train/test split, fit times the best "
        f"of the repeats; embedded data: {n_splits} splits of the paper's "
        "protocol (7 training corrections per type, seed 0), the test "
        "queries pooled, the median temperature ratio and fit time ratio "
        "over the splits.", "",
        table(_summary(wide), {"ECE": "{:.3f}", "largest": "{:.3f}"}), "",
        table(wide, FORMATS), "",
    ]


def main(argv=None):
    args = argument_parser(__doc__, "1 split, 1 repeat, the paper preset only",
                           splits=10, repeats=3).parse_args(argv)
    n_splits = args.splits or (1 if args.quick else 10)
    repeats = args.repeats or (1 if args.quick else 3)
    warnings.simplefilter("ignore")
    command = command_line("calibration_proba.py", argv)
    frame = pd.concat([japanese_vowels(repeats),
                       embedded(n_splits, PRESETS[:1] if args.quick else PRESETS)],
                      ignore_index=True)
    publish(report(frame, command, n_splits),
            output_folder(args.out, args.quick, "calibration-proba"),
            "calibration_proba_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
