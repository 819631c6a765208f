"""Novelty detection, leaving one error type out (private).

Every held-out type gets a real fit without it, for every novelty score;
its ``predict``, ``novelty_pvalues`` and ``score_samples`` give the
detections, the false alarms at several rates and the scores.
"""

import warnings

import numpy as np
import pandas as pd
from sklearn.base import clone
from sklearn.metrics import roc_auc_score

from .._utils.threads import one_blas_thread
from ..exceptions import CalibrationWarning
from ._configurations import (
    DESCRIPTION_COLUMNS,
    check_configurations,
    check_results,
    describe,
)
from ._protocol import draw_seeds, load, seeded
from ._tasks import TaskMemory, run_tasks

#: Nominal false-alarm rates at which the experiment measures the
#: conformal thresholds (the calibration figure), besides the classifiers'
#: own ``novelty_alpha``.
ALPHAS = (0.01, 0.05, 0.1, 0.2)

#: The default configurations of the novelty experiment: one per way of
#: comparing corrections (RBF weights, per-axis DTW, QDTW), with DBA
#: prototypes one and two per type. The neighbours score depends on the
#: comparison only, so the other configurations would repeat its rows
#: (``dba-dtw``'s are those of the neighbours classifier ``nn-dtw``); their
#: prototype scores differ (pass them in ``configurations`` to measure
#: them).
NOVELTY_CONFIGURATIONS = ("dba-rbf", "dba-dtw", "dba-qdtw", "dba-dtw-k2")

#: Novelty scores the experiment compares (where a classifier has them).
NOVELTY_SCORES = ("neighbors", "prototype")

_ROW_COLUMNS = DESCRIPTION_COLUMNS + ["novelty_score"]


def _alpha_column(kind, alpha):
    return f"{kind}_at_{alpha:g}"


def _novelty(estimator, X_train, y_train, X_query, y_query, is_test, held_out):
    """Scores of one configuration fitted without the type ``held_out``.

    The queries are every correction of ``held_out`` (novel) and the test
    corrections of the other types (known).
    """
    kept = y_train != held_out
    with warnings.catch_warnings():
        # too few training corrections for the nominal rate: the fit uses
        # the smallest achievable one, which the results record ("alpha")
        warnings.simplefilter("ignore", CalibrationWarning)
        estimator.set_params(novelty_threshold="auto").fit(
            [t for t, k in zip(X_train, kept) if k], y_train[kept])
    novel = y_query == held_out
    rows = novel | (is_test & ~novel)
    queries = [t for t, r in zip(X_query, rows) if r]
    novel = novel[rows]
    scores = -estimator.score_samples(queries)
    p = None
    if hasattr(estimator, "calibration_scores_"):
        # the documented p-value of a normalised score against the public
        # calibration set, and predict flags a query exactly when it is at
        # most novelty_alpha_ (both tested): one scoring serves all three
        calibration = estimator.calibration_scores_
        p = (1.0 + calibration.size - np.searchsorted(calibration, scores,
                                                      side="left")) / (
            calibration.size + 1.0)
        flagged = p <= estimator.novelty_alpha_
    else:
        flagged = np.asarray(estimator.predict(queries)
                             == estimator.novelty_label_)
    out = {
        "auc": float(roc_auc_score(novel, scores)),
        "alpha": float(getattr(estimator, "novelty_alpha_", np.nan)),
        "detection_rate": float(np.mean(flagged[novel])),
        "false_alarm_rate": float(np.mean(flagged[~novel])),
    }
    if p is not None:
        for alpha in ALPHAS:
            out[_alpha_column("false_alarm", alpha)] = float(
                np.mean(p[~novel] <= alpha))
            out[_alpha_column("detection", alpha)] = float(
                np.mean(p[novel] <= alpha))
    return out


def _n_prototypes(estimator):
    k = estimator.get_params().get("n_prototypes_per_class") or 1
    return 0 if k == "auto" else k


def _variants(estimator):
    """The estimator with each novelty score it has (or itself)."""
    if "novelty_score" not in estimator.get_params():
        return [(None, estimator)]
    return [(score, clone(estimator).set_params(novelty_score=score))
            for score in NOVELTY_SCORES]


@one_blas_thread
def _novelty_task(calls, seed, X_train, y_train, X, y, is_test):
    """The fits of configurations that average alike: each ``(estimator,
    held_out)`` of ``calls`` fitted without its held-out type, all sharing
    one :class:`~._tasks.TaskMemory` (a class's prototypes and leave-one-out
    averages are computed once for every fit that holds it)."""
    memory = TaskMemory()
    return [_novelty(seeded(estimator, seed, memory), X_train, y_train, X, y,
                     is_test, held_out)
            for estimator, held_out in calls]


#: Parameters that change no prototype of a configuration with one
#: prototype per class (with several, the metric clusters the classes).
_NOT_AVERAGING = {"metric", "novelty_threshold", "novelty_alpha",
                  "novelty_score", "temperature", "memory", "n_jobs",
                  "random_state"}


def averaging_group(estimator):
    """A key equal for configurations whose fits on the same data compute
    the same averages (from their public parameters)."""
    params = estimator.get_params(deep=False)
    drop = set(_NOT_AVERAGING)
    if params.get("n_prototypes_per_class", 1) != 1:
        drop.discard("metric")
    return (type(estimator).__module__.split(".")[0],
            repr(sorted((n, v) for n, v in params.items() if n not in drop)))


def novelty_tasks(X, y, configurations, split, seed):
    """Tasks of the novelty experiment and their result rows.

    One fit per configuration, novelty score and held-out type; one task
    per group of configurations that average alike
    (:func:`averaging_group`; :func:`_novelty_task`), those with the most
    prototypes per class first (the longest tasks start first), the
    prototype score first within a configuration.
    """
    train, test = split
    is_test = np.zeros(len(y), dtype=bool)
    is_test[test] = True
    X_train = [X[i] for i in train]
    order = sorted(configurations, key=lambda name: -_n_prototypes(
        configurations[name]))  # stable: the configurations' order kept
    groups = {}
    for name in order:
        groups.setdefault(averaging_group(configurations[name]), []).append(
            name)
    tasks, rows = [], []
    for names in groups.values():
        calls = []
        for name in names:
            variants = _variants(configurations[name])
            for score, variant in sorted(variants,
                                         key=lambda v: v[0] != "prototype"):
                for held_out in np.unique(y).tolist():
                    calls.append((variant, held_out))
                    rows.append({
                        **describe(name, configurations[name]),
                        "novelty_score": score,
                        "held_out": held_out,
                        "n_known": int(np.sum(is_test & (y != held_out))),
                        "n_novel": int(np.sum(y == held_out)),
                    })
        tasks.append((_novelty_task, (calls, seed, X_train, y[train], X, y,
                                      is_test), len(calls)))
    return tasks, rows


def run_novelty(data=None, train_size=7, configurations=None, random_state=0,
                n_jobs=None, progress=False, *, preset=None):
    """Evaluate novelty detection, leaving one error type out at a time.

    For every configuration, every novelty score of :data:`NOVELTY_SCORES`
    (for classifiers with a ``novelty_score`` parameter) and every error
    type: the classifier with ``novelty_threshold="auto"`` fitted on the
    training split of the other types scores all corrections of the
    held-out type (novel) and the test corrections of the other types
    (known). One split is used: the first split that
    :func:`run_classification` draws with the same ``random_state``.

    Every held-out type gets a real fit without it, through the
    classifiers' public API: ``predict`` says which queries are novel (at the
    classifier's ``novelty_alpha``), ``novelty_pvalues`` at which nominal
    false-alarm rates they would be, and ``score_samples`` scores them. The
    fits share one cache, so a class's prototypes and leave-one-out scores
    are computed once for all the fits that hold it.

    Parameters
    ----------
    data : None, str, path, Bunch or tuple (X, y), default=None
        As in :func:`run_classification`.
    train_size : int, default=7
        Training corrections per error type.
    configurations : None, list of str or dict of str to estimator, \
            default=None
        As in :func:`run_classification` (``None``: those of
        :data:`NOVELTY_CONFIGURATIONS`); the classifiers must accept
        ``novelty_threshold="auto"``.
    random_state : int, RandomState instance or None, default=0
        Seed of the split and of the classifiers' own randomness: the split
        and classifier seed of repeat 0 of :func:`run_classification` with
        the same ``random_state``.
    n_jobs : int or None, default=None
        Number of joblib workers (processes by default; see
        ``joblib.parallel_config`` for threads or dask); the fits of
        one configuration form one task (they share their class
        prototypes and barycenters).
    progress : bool, default=False
        Show a tqdm progress bar on stderr.
    preset : {"paper", "adverse"} or None, default=None
        As in :func:`run_classification`.

    Returns
    -------
    results : pandas.DataFrame
        One row per configuration, novelty score (``novelty_score``; None
        for a classifier without that parameter) and held-out type: the
        description columns, ``held_out``, ``n_known``, ``n_novel``, ``auc``
        (ROC AUC of the negated ``score_samples`` with novel as the positive
        class), ``alpha`` (the fit's ``novelty_alpha_``),
        ``detection_rate`` (fraction of novel samples predicted as novel),
        ``false_alarm_rate`` (fraction of known samples predicted as novel)
        and, for each nominal rate ``a`` of :data:`ALPHAS`, the fractions of
        known and novel samples whose conformal p-value is at most ``a``
        (``false_alarm_at_a``, ``detection_at_a``).

    Examples
    --------
    >>> from skpih.datasets import make_peg_in_hole
    >>> data = make_peg_in_hole(n_corrections=4, random_state=0,
    ...     error_types=["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
    ...                  "x+10_y0_rx0_ry0_rz0"])
    >>> from skpih.experiments import default_configurations
    >>> results = run_novelty(data, train_size=3, configurations={
    ...     "dba-dtw": default_configurations(
    ...         n_waypoints=30, n_kernels=8, averaging_params={"max_iter": 3})["dba-dtw"]})
    >>> results[["novelty_score", "held_out", "n_known", "n_novel"]].head(3)
      novelty_score               held_out  n_known  n_novel
    0     neighbors    x+10_y0_rx0_ry0_rz0        2        4
    1     neighbors  x-10_y+10_rx0_ry0_rz0        2        4
    2     neighbors  x-10_y0_rx0_ry+10_rz0        2        4
    >>> len(results)  # and the same for novelty_score="prototype"
    6
    >>> bool(results["auc"].between(0, 1).all())
    True
    """
    X, y, _, _ = load(data, preset)
    configurations = check_configurations(
        list(NOVELTY_CONFIGURATIONS) if configurations is None
        else configurations)
    splits, seeds = draw_seeds(random_state, 1, train_size, y)
    check_novelty(y, train_size)
    tasks, rows = novelty_tasks(X, y, configurations, splits[0], seeds[0])
    return novelty_frame(rows, run_tasks(tasks, n_jobs, progress),
                         list(configurations))


def check_novelty(y, train_size):
    if train_size < 2:
        raise ValueError(
            "novelty detection learns its thresholds from leave-one-out "
            f"distances and needs train_size >= 2, got {train_size}."
        )
    if len(np.unique(y)) < 2:
        raise ValueError(
            "novelty detection leaves one error type out and needs at least "
            f"2 error types, got {len(np.unique(y))}."
        )


def novelty_frame(rows, scores, names):
    """Rows in the order of the configuration ``names``, then novelty score
    and held-out type."""
    frame = pd.DataFrame([{**row, **score} for row, score in zip(rows, scores)])
    configuration = frame["configuration"].map(
        {n: i for i, n in enumerate(names)}).to_numpy()
    score = frame["novelty_score"].map(
        {s: i for i, s in enumerate(NOVELTY_SCORES)}).fillna(-1).to_numpy()
    order = np.lexsort((score, configuration))  # stable: held-out order kept
    return frame.iloc[order].reset_index(drop=True)


def summarize_novelty(results):
    """Summarise :func:`run_novelty` per configuration and novelty score.

    Parameters
    ----------
    results : pandas.DataFrame
        The output of :func:`run_novelty`.

    Returns
    -------
    summary : pandas.DataFrame
        One row per configuration and novelty score: the description
        columns, ``novelty_score``, ``n_held_out``, ``auc_mean``,
        ``auc_std`` (``ddof=1``), ``alpha`` (the nominal false-alarm rate of
        the fits), ``detection_rate`` and ``false_alarm_rate`` (pooled over
        the held-out types: sums of flagged samples over sums of samples),
        and, where the results have them, the pooled rates at the nominal
        rates of :data:`ALPHAS` (``false_alarm_at_0.05``, ...).

    Examples
    --------
    >>> import pandas as pd
    >>> results = pd.DataFrame({
    ...     "configuration": "dba-dtw", "averaging": "dba",
    ...     "similarity": "dtw_per_axis", "n_prototypes_per_class": 1,
    ...     "novelty_score": "neighbors", "alpha": 0.05,
    ...     "held_out": ["a", "b"], "n_known": [6, 6], "n_novel": [3, 1],
    ...     "auc": [1.0, 0.8], "detection_rate": [1.0, 0.0],
    ...     "false_alarm_rate": [0.0, 0.5]})
    >>> summarize_novelty(results).iloc[:, 5:].round(4)
       n_held_out  auc_mean  auc_std  alpha  detection_rate  false_alarm_rate
    0           2       0.9   0.1414   0.05            0.75              0.25
    """
    check_results(results, DESCRIPTION_COLUMNS + [
        "n_known", "n_novel", "auc", "detection_rate", "false_alarm_rate"],
        "run_novelty")
    if "novelty_score" not in results:
        results = results.assign(novelty_score=None)
    if "alpha" not in results:
        results = results.assign(alpha=np.nan)
    rates = [c for c in results.columns
             if c.startswith(("false_alarm_at_", "detection_at_"))]
    weighted = {"detection_rate": "n_novel", "false_alarm_rate": "n_known"}
    weighted.update({c: "n_novel" if c.startswith("detection") else "n_known"
                     for c in rates})
    frame = results.assign(**{f"{c}__sum": results[c] * results[n]
                              for c, n in weighted.items()})
    summary = frame.groupby(_ROW_COLUMNS, sort=False, dropna=False).agg(
        n_held_out=("auc", "count"), auc_mean=("auc", "mean"),
        auc_std=("auc", "std"), alpha=("alpha", "mean"),
        n_novel=("n_novel", "sum"), n_known=("n_known", "sum"),
        **{f"{c}__sum": (f"{c}__sum", "sum") for c in weighted},
    ).reset_index()
    for c, n in weighted.items():
        summary[c] = summary.pop(f"{c}__sum") / summary[n]
    return summary.drop(columns=["n_novel", "n_known"])
