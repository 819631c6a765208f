"""The nearest-neighbours classifier under DTW, measured: accuracy, speed,
novelty.

Three measurements, written to ``docs/neighbors_results.md`` (the raw rows
to ``docs/neighbors_results.csv``):

1. Accuracy on aeon's shipped UCR sets (GunPoint, ItalyPowerDemand,
   ArrowHead, PickupGestureWiimoteZ; their own train/test splits):
   ``DBAPrototypeClassifier()`` with its defaults, the same with resampling
   off and ``metric="dtw"``, ``DTWNeighborsClassifier(metric="dtw")``,
   tslearn's and aeon's 1-NN DTW and aeon's MiniRocket (``random_state=0``;
   unequal lengths padded at the end with zeros to the longest series of
   both splits, aeon's ``Padder``); how many of skpih's 1-NN predictions
   differ from tslearn's and from aeon's.
2. CPU time of the 1-NN DTW ``predict`` (and of ``fit`` + ``predict``) on
   the same sets: skpih, tslearn and aeon, each on its own layout made
   before timing, the first (compiling) call excluded, the median of
   ``--repeats``; the ratios tslearn / skpih and aeon / skpih; skpih's
   exhaustive search (``nearest_prototypes(prune=False)``) for reference
   and the fraction of DTW recurrences the pruned search runs
   (``nearest_prototypes(return_n_computed=True)``).
3. Novelty by neighbours (the distance to the nearest training
   demonstration of any class, divided by the scale of that
   demonstration's class; conformal threshold at ``novelty_alpha=0.05``),
   one class held out at a time:

   * aeon's BasicMotions and JapaneseVowels: fitted on the train split
     without the class; the kept classes' test split as known queries, the
     held-out class (both splits) as novel;
   * both presets of the embedded data, the experiment's protocol
     (``skpih.experiments.stratified_splits``: 7 training corrections per
     type, ``--splits`` splits, seed 0): the other types' test corrections
     known, every correction of the held-out type novel;

   for ``DTWNeighborsClassifier`` and ``DBAPrototypeClassifier`` (both
   ``novelty_score`` values): ROC AUC of the negated ``score_samples``
   (novel positive), detection and false-alarm rates of ``predict``, the
   false-alarm rate at 0.05, 0.1 and 0.2 from ``novelty_pvalues``, and the
   false-alarm rate on the known queries the classifier labels right and
   on those it labels wrong (its class: the largest ``predict_proba``).

Single-threaded: run as a script, it sets the thread variables of
``benchmarks.PINNED_THREADS`` to 1 before numpy is imported, as
``benchmarks/run.py`` does; ratios use CPU time (``time.process_time``).

Usage::

    python benchmarks/neighbors.py                 # writes docs/
    python benchmarks/neighbors.py --quick         # GunPoint, BasicMotions, 1 split
    python benchmarks/neighbors.py --parts speed --repeats 9 --out /tmp/nn
"""

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks import PINNED_THREADS  # noqa: E402  (imports no numpy)

if __name__ == "__main__":
    for _var in PINNED_THREADS:  # before numpy and numba are imported
        os.environ[_var] = "1"

import warnings  # noqa: E402

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from sklearn.base import clone  # noqa: E402
from sklearn.metrics import roc_auc_score  # noqa: E402

from benchmarks.harness import import_peer, time_call  # noqa: E402
from benchmarks.pages import argument_parser, command_line, header, \
    output_folder, publish, table  # noqa: E402
from skpih.classification import (  # noqa: E402
    DBAPrototypeClassifier,
    DTWNeighborsClassifier,
)
from skpih.datasets import from_aeon, load_peg_in_hole  # noqa: E402
from skpih.experiments import default_configurations, stratified_splits  # noqa: E402
from skpih.metrics import nearest_prototypes  # noqa: E402

UCR_SETS = ("GunPoint", "ItalyPowerDemand", "ArrowHead", "PickupGestureWiimoteZ")
NOVELTY_SETS = ("BasicMotions", "JapaneseVowels")
PRESETS = ("paper", "adverse")
#: Nominal false-alarm rates read from ``novelty_pvalues``.
NOVELTY_ALPHAS = (0.05, 0.1, 0.2)
#: RBF resampling of the prototype classifiers on aeon's multivariate sets
#: (JapaneseVowels: 7 to 29 samples).
AEON_RESAMPLING = {"JapaneseVowels": {"n_kernels": 10, "n_waypoints": 30},
                   "BasicMotions": {"n_kernels": 25, "n_waypoints": 100}}
SKPIH_1NN = "1-NN DTW, skpih"


# ------------------------------------------------------------------ data
def aeon_set(name, split):
    """``(X, y)`` of one of aeon's shipped sets in aeon's layout (a 3-D
    array channels first, or a list of ``(n_channels, n)`` arrays)."""
    from aeon.datasets import load_classification

    X, y = load_classification(name, split=split)
    return X, np.asarray(y)


def aeon_pooled(name):
    """skpih trajectories and labels of a set's train and test splits, in
    that order."""
    (X, y), (Xt, yt) = aeon_set(name, "train"), aeon_set(name, "test")
    return list(from_aeon(X)) + list(from_aeon(Xt)), np.concatenate([y, yt])


def _lengths(X):
    """Lengths of the series of an aeon collection."""
    return [x.shape[-1] for x in X]


def _length_range(splits):
    """``"n"``, or ``"min-max"`` for series of unequal lengths (skpih's
    layout)."""
    lengths = {len(x) for split in splits for x in split}
    return "-".join(str(n) for n in sorted({min(lengths), max(lengths)}))


def layouts(name):
    """The train and test splits of a set in every layout the classifiers
    take: ``{"skpih" | "tslearn" | "aeon" | "aeon-equal": (X_train,
    X_test)}``, and the labels ``(y_train, y_test)``."""
    from tslearn.utils import to_time_series_dataset

    (X, y), (Xt, yt) = aeon_set(name, "train"), aeon_set(name, "test")
    skpih = (from_aeon(X), from_aeon(Xt))
    out = {"skpih": skpih, "aeon": (X, Xt),
           "tslearn": tuple(to_time_series_dataset(list(s)) for s in skpih)}
    if len(set(_lengths(X) + _lengths(Xt))) > 1:
        from aeon.transformations.collection.unequal_length import Padder

        padder = Padder(padded_length=max(_lengths(X) + _lengths(Xt)))
        out["aeon-equal"] = (padder.fit_transform(X), padder.transform(Xt))
    else:
        out["aeon-equal"] = (X, Xt)
    return out, (y, yt)


# ------------------------------------------------------------- part 1
def classifiers():
    """``{name: (layout, factory)}`` of part 1; a missing peer's factory
    raises ImportError when called."""
    def tslearn_knn():
        from tslearn.neighbors import KNeighborsTimeSeriesClassifier

        return KNeighborsTimeSeriesClassifier(n_neighbors=1, metric="dtw")

    def aeon_knn():
        from aeon.classification.distance_based import \
            KNeighborsTimeSeriesClassifier

        return KNeighborsTimeSeriesClassifier(n_neighbors=1, distance="dtw")

    def minirocket():
        from aeon.classification.convolution_based import MiniRocketClassifier

        return MiniRocketClassifier(random_state=0)

    return {
        "DBA, defaults": ("skpih", lambda: DBAPrototypeClassifier(random_state=0)),
        "DBA, dtw, resampling off": ("skpih", lambda: DBAPrototypeClassifier(
            n_kernels=None, n_waypoints=None, metric="dtw", random_state=0)),
        SKPIH_1NN: ("skpih", lambda: DTWNeighborsClassifier(metric="dtw")),
        "1-NN DTW, tslearn": ("tslearn", tslearn_knn),
        "1-NN DTW, aeon": ("aeon", aeon_knn),
        "MiniRocket, aeon": ("aeon-equal", minirocket),
    }


def accuracy(names):
    """One row per set and classifier: accuracy, and for the 1-NN peers the
    number of test predictions that differ from skpih's 1-NN."""
    rows = []
    for name in names:
        data, (y, yt) = layouts(name)
        predictions = {}
        for label, (layout, factory) in classifiers().items():
            X, Xt = data[layout]
            row = {"dataset": name, "n_train": len(y), "n_test": len(yt),
                   "length": _length_range(data["skpih"]),
                   "classifier": label}
            try:
                predicted = np.asarray(factory().fit(X, y).predict(Xt))
            except Exception as error:  # noqa: BLE001  a peer's failure is a row
                row["status"] = f"error: {type(error).__name__}: {error}"[:120]
                rows.append(row)
                continue
            predictions[label] = predicted
            row["accuracy"] = float(np.mean(predicted == yt))
            if label.startswith("1-NN") and SKPIH_1NN in predictions \
                    and label != SKPIH_1NN:
                row["n_differ_from_skpih_1nn"] = int(
                    np.sum(predicted != predictions[SKPIH_1NN]))
            rows.append(row)
        print(f"  accuracy: {name}", flush=True)
    return pd.DataFrame(rows)


# ------------------------------------------------------------- part 2
def speed(names, repeats, budget_s):
    """One row per set and implementation: median CPU seconds of ``fit`` +
    ``predict`` and of ``predict`` alone (compiled), with the ratios to
    skpih's; skpih's pruned and exhaustive nearest search, and the fraction
    of DTW recurrences the pruned one runs."""
    rows = []
    table_of = classifiers()
    for name in names:
        data, (y, yt) = layouts(name)
        X, Xt = data["skpih"]
        _, _, computed = nearest_prototypes(Xt, X, metric="dtw",
                                            return_n_computed=True)
        fraction = float(computed.sum()) / (len(Xt) * len(X))
        skpih = {}
        for label in (SKPIH_1NN, "1-NN DTW, tslearn", "1-NN DTW, aeon"):
            layout, factory = table_of[label]
            Xl, Xlt = data[layout]
            row = {"dataset": name, "n_train": len(y), "n_test": len(yt),
                   "length": _length_range(data["skpih"]), "implementation": label}
            try:
                fitted = factory().fit(Xl, y)
                both = time_call(lambda f=factory, a=Xl, b=y, c=Xlt:
                                 f().fit(a, b).predict(c), repeats,
                                 budget_s=budget_s)
                alone = time_call(lambda m=fitted, c=Xlt: m.predict(c), repeats,
                                  budget_s=budget_s)
            except Exception as error:  # noqa: BLE001  a peer's failure is a row
                row["status"] = f"error: {type(error).__name__}: {error}"[:120]
                rows.append(row)
                continue
            row.update(fit_predict_cpu_s=both.median_cpu_s,
                       predict_cpu_s=alone.median_cpu_s, n_timed=alone.n_timed)
            if label == SKPIH_1NN:
                skpih = row
                row["fraction_of_dtw_run"] = fraction
            elif skpih:
                row["fit_predict_ratio"] = both.median_cpu_s / skpih["fit_predict_cpu_s"]
                row["predict_ratio"] = alone.median_cpu_s / skpih["predict_cpu_s"]
            rows.append(row)
        for prune in (True, False):
            search = time_call(lambda p=prune, q=Xt, c=X: nearest_prototypes(
                q, c, metric="dtw", prune=p), repeats, budget_s=budget_s)
            rows.append({"dataset": name, "n_train": len(y), "n_test": len(yt),
                         "length": _length_range(data["skpih"]),
                         "implementation": "skpih nearest_prototypes("
                                           f"prune={prune})",
                         "predict_cpu_s": search.median_cpu_s,
                         "n_timed": search.n_timed,
                         "fraction_of_dtw_run": fraction if prune else 1.0})
        print(f"  speed: {name}", flush=True)
    return pd.DataFrame(rows)


# ------------------------------------------------------------- part 3
def novelty_scores(estimator, X_fit, y_fit, X_known, y_known, X_novel):
    """Novelty detection of one fit with ``novelty_threshold="auto"``: the
    known queries and the novel ones scored by ``score_samples``,
    ``novelty_pvalues`` and ``predict``; the known ones also labelled by
    the classifier's largest ``predict_proba`` (right or wrong)."""
    model = clone(estimator).set_params(novelty_threshold="auto").fit(
        X_fit, y_fit)
    queries = list(X_known) + list(X_novel)
    novel = np.r_[np.zeros(len(X_known), bool), np.ones(len(X_novel), bool)]
    flagged = np.asarray(model.predict(queries)) == model.novelty_label_
    p = model.novelty_pvalues(queries)
    label = model.classes_[np.argmax(model.predict_proba(X_known), axis=1)]
    right = label == np.asarray(y_known)
    known_flagged = flagged[~novel]
    # the p-value rule flags what predict flags; predict labels a query it
    # does not flag with the largest predict_proba
    checks = bool(np.array_equal(flagged, p <= model.novelty_alpha_)
                  and np.array_equal(np.asarray(model.predict(X_known))[
                      ~known_flagged], label[~known_flagged]))
    out = {"n_known": int(np.sum(~novel)), "n_novel": int(np.sum(novel)),
           "auc": float(roc_auc_score(novel, -model.score_samples(queries))),
           "detection": float(np.mean(flagged[novel])),
           "false_alarm": float(np.mean(known_flagged)),
           "n_right": int(np.sum(right)), "n_wrong": int(np.sum(~right)),
           "n_flagged_right": int(np.sum(known_flagged & right)),
           "n_flagged_wrong": int(np.sum(known_flagged & ~right)),
           "checks_agree": checks}
    for alpha in NOVELTY_ALPHAS:
        out[f"false_alarm_at_{alpha:g}"] = float(np.mean(p[~novel] <= alpha))
    return out


def aeon_novelty_classifiers(name):
    """The classifiers of part 3 on one of aeon's sets: the neighbours
    classifier as given, the prototype classifiers resampled by
    :data:`AEON_RESAMPLING`."""
    resampling = AEON_RESAMPLING[name]
    return {
        "1-NN, dtw": DTWNeighborsClassifier(metric="dtw"),
        "1-NN, dtw_per_axis": DTWNeighborsClassifier(metric="dtw_per_axis"),
        **{f"DBA, dtw_per_axis, {score}": DBAPrototypeClassifier(
            novelty_score=score, random_state=0, **resampling)
           for score in ("neighbors", "prototype")},
    }


def hold_one_class_out(names, classifiers_of=aeon_novelty_classifiers):
    """One row per set, classifier and held-out class of aeon's sets: fit
    on the train split without the class, its test split of the other
    classes known, the class's series of both splits novel
    (:func:`novelty_scores`). ``classifiers_of(name)``: ``{label:
    estimator}``."""
    rows = []
    for name in names:
        (X, y), (Xt, yt) = aeon_set(name, "train"), aeon_set(name, "test")
        X, Xt = list(from_aeon(X)), list(from_aeon(Xt))
        for label, estimator in classifiers_of(name).items():
            for held_out in np.unique(y):
                kept, known = y != held_out, yt != held_out
                rows.append({"dataset": name, "classifier": label,
                             "held_out": held_out, **novelty_scores(
                                 estimator, _take(X, kept), y[kept],
                                 _take(Xt, known), yt[known],
                                 _take(X, ~kept) + _take(Xt, ~known))})
            print(f"  novelty: {name}, {label}", flush=True)
    return pd.DataFrame(rows)


def _take(X, mask):
    return [x for x, m in zip(X, mask) if m]


def preset_novelty_classifiers():
    """The experiment's ``dba-dtw`` with both novelty scores and its
    ``nn-dtw``."""
    configurations = default_configurations()
    dba = configurations["dba-dtw"]
    return {"dba-dtw, neighbors": clone(dba).set_params(novelty_score="neighbors"),
            "dba-dtw, prototype": clone(dba).set_params(novelty_score="prototype"),
            "nn-dtw": configurations["nn-dtw"]}


def leave_one_type_out(presets, n_splits):
    """One row per preset, split, classifier and held-out type: the
    experiment's splits (7 training corrections per type, seed 0), fit on
    the training corrections of the other types, their test corrections
    known, every correction of the held-out type novel."""
    rows = []
    for preset in presets:
        data = load_peg_in_hole(preset=preset)
        X, y = data.data, np.asarray(data.target)
        for split, (train, test) in enumerate(stratified_splits(y, n_splits, 7, 0)):
            for label, estimator in preset_novelty_classifiers().items():
                if "random_state" in estimator.get_params():
                    estimator = clone(estimator).set_params(random_state=split)
                for held_out in np.unique(y):
                    fit = train[y[train] != held_out]
                    known = test[y[test] != held_out]
                    rows.append({"dataset": preset, "split": split,
                                 "classifier": label, "held_out": held_out,
                                 **novelty_scores(
                                     estimator, [X[i] for i in fit], y[fit],
                                     [X[i] for i in known], y[known],
                                     [X[i] for i in np.flatnonzero(y == held_out)])})
            print(f"  novelty: {preset}, split {split + 1}/{n_splits}", flush=True)
    return pd.DataFrame(rows)


def summarise_novelty(rows, keys=("dataset", "classifier")):
    """Per ``keys``: the mean and the smallest AUC of the held-out classes
    (and splits), the rates pooled over them (flagged over queries), the
    accuracy on the known queries and the false-alarm rates on those
    labelled right and wrong."""
    keys = list(keys)
    pooled = {"n_known": "sum", "n_novel": "sum", "n_right": "sum",
              "n_wrong": "sum", "n_flagged_right": "sum", "n_flagged_wrong": "sum"}
    frame = rows.assign(
        flagged_novel=rows["detection"] * rows["n_novel"],
        **{f"flagged_{c}": rows[c] * rows["n_known"] for c in rows.columns
           if c.startswith("false_alarm")})
    summary = frame.groupby(keys, sort=False).agg(
        auc_mean=("auc", "mean"), auc_min=("auc", "min"),
        flagged_novel=("flagged_novel", "sum"),
        **{c: (c, "sum") for c in frame.columns if c.startswith("flagged_false")},
        checks_agree=("checks_agree", "all"),
        **{c: (c, f) for c, f in pooled.items()}).reset_index()
    summary["detection"] = summary.pop("flagged_novel") / summary["n_novel"]
    for c in [c for c in summary.columns if c.startswith("flagged_false")]:
        summary[c[len("flagged_"):]] = summary.pop(c) / summary["n_known"]
    summary["known_accuracy"] = summary["n_right"] / summary["n_known"]
    with np.errstate(invalid="ignore", divide="ignore"):
        summary["false_alarm_right"] = (summary.pop("n_flagged_right")
                                        / summary["n_right"])
        summary["false_alarm_wrong"] = (summary.pop("n_flagged_wrong")
                                        / summary["n_wrong"])
    return summary


NOVELTY_COLUMNS = (["auc_mean", "auc_min", "detection", "false_alarm"]
                   + [f"false_alarm_at_{a:g}" for a in NOVELTY_ALPHAS[1:]]
                   + ["known_accuracy", "false_alarm_right", "n_wrong",
                      "false_alarm_wrong"])
NOVELTY_NAMES = {"auc_mean": "AUC mean", "auc_min": "AUC min", "detection": "det",
                 "false_alarm": "FAR",
                 **{f"false_alarm_at_{a:g}": f"FAR@{a:g}" for a in NOVELTY_ALPHAS},
                 "known_accuracy": "acc", "false_alarm_right": "FAR right",
                 "n_wrong": "wrong", "false_alarm_wrong": "FAR wrong"}
NOVELTY_LEGEND = (
    "`det`: detection rate and `FAR`: false-alarm rate of `predict` at "
    "`novelty_alpha=0.05` (the queries with a conformal p-value, "
    "`novelty_pvalues`, at most 0.05: checked on every fit); `FAR@a`: the "
    "fraction of known queries with a p-value at most `a`; `acc`: accuracy "
    "on the known queries (the largest `predict_proba`); `FAR right` and "
    "`FAR wrong`: the false-alarm rate at 0.05 on the known queries "
    "labelled right and on those labelled wrong (`wrong`: how many; `-` "
    "when none). AUC: of the held-out classes, mean and smallest; rates "
    "pooled over the held-out classes.")


def formatted(frame, formats):
    """``frame`` with the columns of ``formats`` (name: format string) as
    text, NaN as ``-``."""
    frame = frame.copy()
    for column, spec in formats.items():
        frame[column] = frame[column].map(
            lambda v, f=spec: "-" if pd.isna(v) else f.format(v))
    return frame


def novelty_table(summary, keys=("dataset", "classifier")):
    """The Markdown table of :func:`summarise_novelty`."""
    formats = {c: "{:.3f}" if c.startswith("auc") else "{:d}"
               if c.startswith("n_") else "{:.1%}" for c in NOVELTY_COLUMNS}
    lines = [table(formatted(summary[list(keys) + NOVELTY_COLUMNS], formats)
                   .rename(columns=NOVELTY_NAMES))]
    lines += [f"- {', '.join(str(r[k]) for k in keys)}: `predict` flags other "
              "queries than `novelty_pvalues` at `novelty_alpha_`, or labels "
              "one it does not flag otherwise than the largest `predict_proba`."
              for _, r in summary[~summary["checks_agree"]].iterrows()]
    return "\n\n".join(lines)


# ------------------------------------------------------------- report
def _peer_versions():
    versions = []
    for name in ("tslearn", "aeon"):
        module, reason = import_peer(name)
        versions.append(f"{name} {getattr(module, '__version__', reason)}")
    return ", ".join(versions)


def report(acc, times, aeon_rows, preset_rows, command, n_splits):
    lines = header("Nearest neighbours under DTW: measured", command)
    lines += [f"Peers: {_peer_versions()}.", ""]
    pct = "{:.1%}"
    if acc is not None:
        wide = acc.pivot(index="dataset", columns="classifier",
                         values="accuracy").reindex(
            index=list(dict.fromkeys(acc["dataset"])),
            columns=list(classifiers())).reset_index()
        sizes = acc.drop_duplicates("dataset").set_index("dataset")
        wide.insert(1, "train / test", [
            f"{sizes.loc[d, 'n_train']} / {sizes.loc[d, 'n_test']}"
            for d in wide["dataset"]])
        wide.insert(2, "length", [sizes.loc[d, "length"] for d in wide["dataset"]])
        differ = acc.dropna(subset=["n_differ_from_skpih_1nn"]) if (
            "n_differ_from_skpih_1nn" in acc) else acc.iloc[:0]
        for peer in ("tslearn", "aeon"):
            counts = differ[differ["classifier"] == f"1-NN DTW, {peer}"].set_index(
                "dataset")["n_differ_from_skpih_1nn"]
            wide[f"skpih 1-NN = {peer}"] = [
                "yes" if counts.get(d) == 0 else (
                    f"no ({int(counts[d])} differ)" if d in counts else "n/a")
                for d in wide["dataset"]]
        lines += [
            "## Accuracy on aeon's UCR sets", "",
            "Test accuracy on each set's own train/test split. `DBA, "
            "defaults`: `DBAPrototypeClassifier()` (per-axis DTW, RBF "
            "resampling to 150 waypoints, one DBA prototype per class); "
            "`DBA, dtw, resampling off`: `DBAPrototypeClassifier(n_kernels="
            "None, n_waypoints=None, metric=\"dtw\")`; `1-NN DTW`: "
            "`DTWNeighborsClassifier(metric=\"dtw\")`, tslearn's "
            "`KNeighborsTimeSeriesClassifier(n_neighbors=1, metric=\"dtw\")` "
            "and aeon's `KNeighborsTimeSeriesClassifier(n_neighbors=1, "
            "distance=\"dtw\")`; `MiniRocket, aeon`: `MiniRocketClassifier("
            "random_state=0)` (PickupGestureWiimoteZ padded at the end with "
            "zeros to its longest series, aeon's `Padder`). `skpih 1-NN = "
            "peer`: whether skpih's 1-NN predictions equal the peer's on "
            "every test series.", "",
            table(wide, {c: pct for c in classifiers()}), ""]
        errors = acc[acc["status"].notna()] if "status" in acc else acc.iloc[:0]
        for r in errors.itertuples():
            lines += [f"- {r.dataset}, {r.classifier}: {r.status}"]
        if len(errors):
            lines += [""]
    if times is not None:
        frame = times.copy()
        frame["search"] = frame.get("fraction_of_dtw_run", np.nan)
        for c in ("fit_predict_cpu_s", "predict_cpu_s", "fit_predict_ratio",
                  "predict_ratio", "status"):
            if c not in frame:
                frame[c] = np.nan
        frame["status"] = frame["status"].fillna("")
        columns = ["dataset", "train / test", "length", "implementation",
                   "fit_predict_cpu_s", "predict_cpu_s", "fit_predict_ratio",
                   "predict_ratio", "search", "n_timed"]
        frame["train / test"] = [f"{a} / {b}" for a, b in
                                 zip(frame["n_train"], frame["n_test"])]
        frame["n_timed"] = frame["n_timed"].map(
            lambda n: "-" if pd.isna(n) else f"{int(n)}")
        shown = frame[columns].rename(columns={
            "fit_predict_cpu_s": "fit + predict (s)", "predict_cpu_s": "predict (s)",
            "fit_predict_ratio": "fit + predict: peer / skpih",
            "predict_ratio": "predict: peer / skpih",
            "search": "DTW recurrences run", "n_timed": "timed calls"})

        shown = formatted(shown, {
            "fit + predict (s)": "{:.4f}", "predict (s)": "{:.4f}",
            "fit + predict: peer / skpih": "{:.1f}x",
            "predict: peer / skpih": "{:.1f}x", "DTW recurrences run": "{:.1%}"})
        lines += [
            "## Speed of the 1-NN DTW predict", "",
            "CPU time (`time.process_time`) of one thread, median of the "
            "timed calls after a first (compiling) call; each library on its "
            "own layout of the same series, made before timing (tslearn: "
            "`to_time_series_dataset`, series of unequal lengths padded at "
            "the end with NaN; aeon: channels first, a list of series of "
            "unequal lengths). `fit + "
            "predict`: a new classifier fitted on the train split and "
            "predicting the test split; `predict`: the fitted classifier's "
            "`predict` of the test split. `peer / skpih`: the peer's time "
            "over `DTWNeighborsClassifier(metric=\"dtw\")`'s (above 1: skpih "
            "is faster). `DTW recurrences run`: the DTW computations the "
            "pruned nearest search starts (LB_Kim and LB_Keogh first, "
            "abandoned ones included) over test x train pairs "
            "(`nearest_prototypes(..., return_n_computed=True)`); the "
            "`nearest_prototypes` rows time that search alone, pruned and "
            "exhaustive, without the classifier's input validation.", "",
            table(shown), ""]
        errors = frame[frame["status"] != ""]
        for r in errors.itertuples():
            lines += [f"- {r.dataset}, {r.implementation}: {r.status}"]
        if len(errors):
            lines += [""]
    if aeon_rows is not None or preset_rows is not None:
        lines += [
            "## Novelty by neighbours", "",
            "A query's novelty score is its distance to the nearest "
            "training demonstration of any class, divided by the scale of "
            "that demonstration's class (the median of the class's "
            "distances from each of its demonstrations to the nearest other "
            "demonstration); `novelty_threshold=\"auto\"` flags the queries "
            "whose conformal p-value against the training demonstrations' "
            "own such scores is at most `novelty_alpha=0.05`. It is the "
            "score of `DTWNeighborsClassifier` and the default "
            "`novelty_score=\"neighbors\"` of `DBAPrototypeClassifier` (so "
            "the two differ only by the distance and the resampling); "
            "`novelty_score=\"prototype\"` scores the distance to the "
            "nearest prototype instead. One class is held out at a time.",
            "", NOVELTY_LEGEND, ""]
    if aeon_rows is not None:
        lines += [
            "### aeon's BasicMotions and JapaneseVowels", "",
            "Fitted on the train split without the held-out class; known "
            "queries: the test split of the other classes; novel: the "
            "held-out class's series of both splits. `1-NN`: "
            "`DTWNeighborsClassifier(metric=...)`, resampling off; `DBA`: "
            "`DBAPrototypeClassifier(novelty_score=...)` resampled as "
            + ", ".join(f"{n} `n_kernels={s['n_kernels']}, n_waypoints="
                        f"{s['n_waypoints']}`" for n, s in AEON_RESAMPLING.items())
            + ".", "", novelty_table(summarise_novelty(aeon_rows)), ""]
    if preset_rows is not None:
        lines += [
            "### The embedded data, the experiment's protocol", "",
            f"{n_splits} split{'s' * (n_splits > 1)} of "
            f"`stratified_splits(y, {n_splits}, 7, 0)` "
            "(7 training corrections per type, 3 test corrections); for each "
            "split and held-out type, a fit on the training corrections of "
            "the other 11 types; known queries: their test corrections; "
            "novel: the 10 corrections of the held-out type. `dba-dtw` and "
            "`nn-dtw`: the experiment's configurations "
            "(`default_configurations()`: per-axis DTW, RBF resampling to "
            "150 waypoints; DBA seeded by the split).", "",
            novelty_table(summarise_novelty(preset_rows)), ""]
    return lines


def main(argv=None):
    parser = argument_parser(__doc__, "GunPoint, BasicMotions, the paper preset "
                             "with 1 split, 1 repeat", splits=5, repeats=5)
    parser.add_argument("--parts", nargs="+", default=["accuracy", "speed", "novelty"],
                        choices=["accuracy", "speed", "novelty"])
    args = parser.parse_args(argv)
    n_splits = args.splits or (1 if args.quick else 5)
    repeats = args.repeats or (1 if args.quick else 5)
    sets = UCR_SETS[:1] if args.quick else UCR_SETS
    warnings.simplefilter("ignore")
    command = command_line("neighbors.py", argv)
    acc = times = aeon_rows = preset_rows = None
    raw = []
    if "accuracy" in args.parts:
        acc = accuracy(sets)
        raw.append(acc.assign(part="accuracy"))
    if "speed" in args.parts:
        times = speed(sets, repeats, 5.0 if args.quick else 20.0)
        raw.append(times.assign(part="speed"))
    if "novelty" in args.parts:
        aeon_rows = hold_one_class_out(NOVELTY_SETS[:1] if args.quick
                                       else NOVELTY_SETS)
        preset_rows = leave_one_type_out(PRESETS[:1] if args.quick else PRESETS,
                                         n_splits)
        raw += [aeon_rows.assign(part="novelty"), preset_rows.assign(part="novelty")]
    out = output_folder(args.out, args.quick, "neighbors")
    pd.concat(raw, ignore_index=True).to_csv(out / "neighbors_results.csv",
                                             index=False)
    publish(report(acc, times, aeon_rows, preset_rows, command, n_splits), out,
            "neighbors_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
