"""Novelty detection, leaving one error type out (private).

Every held-out type gets a real fit without it; its ``predict`` and
``score_samples`` give the detections and the scores.
"""

import numpy as np
import pandas as pd
from sklearn.metrics import roc_auc_score

from ._cache import SharedMemory
from ._configurations import (
    DESCRIPTION_COLUMNS,
    check_configurations,
    check_results,
    describe,
)
from ._protocol import draw_seeds, execute, load, seeded


def _novelty(estimator, X_train, y_train, X_query, y_query, is_test, held_out):
    """Scores of one configuration fitted without the type ``held_out``.

    The queries are every correction of ``held_out`` (novel) and the test
    corrections of the other types (known).
    """
    kept = y_train != held_out
    estimator.set_params(novelty_threshold="auto").fit(
        [t for t, k in zip(X_train, kept) if k], y_train[kept])
    novel = y_query == held_out
    rows = novel | (is_test & ~novel)
    queries = [t for t, r in zip(X_query, rows) if r]
    novel = novel[rows]
    flagged = np.asarray(estimator.predict(queries) == estimator.novelty_label_)
    scores = -estimator.score_samples(queries)
    return {
        "auc": float(roc_auc_score(novel, scores)),
        "detection_rate": float(np.mean(flagged[novel])),
        "false_alarm_rate": float(np.mean(flagged[~novel])),
    }


def _n_prototypes(estimator):
    return estimator.get_params().get("n_prototypes_per_class") or 1


def novelty_tasks(X, y, configurations, split, seed, memory):
    """Tasks of the novelty experiment and their result rows.

    One call per configuration and held-out type; one task per number of
    prototypes per class, holding the configurations that share their
    (leave-one-out) barycenters, the largest number first (the longest
    tasks start first).
    """
    train, test = split
    is_test = np.zeros(len(y), dtype=bool)
    is_test[test] = True
    X_train = [X[i] for i in train]
    groups = {}
    for name, estimator in configurations.items():
        groups.setdefault(_n_prototypes(estimator), []).append(name)
    tasks, rows = [], []
    for k in sorted(groups, reverse=True):
        task = []
        for name in groups[k]:
            for held_out in np.unique(y).tolist():
                task.append((_novelty, (
                    seeded(configurations[name], seed, memory), X_train,
                    y[train], X, y, is_test, held_out)))
                rows.append({
                    **describe(name, configurations[name]),
                    "held_out": held_out,
                    "n_known": int(np.sum(is_test & (y != held_out))),
                    "n_novel": int(np.sum(y == held_out)),
                })
        tasks.append(task)
    return tasks, rows


def run_novelty(data=None, train_size=7, configurations=None, random_state=0,
                n_jobs=None, progress=False, *, preset=None):
    """Evaluate novelty detection, leaving one error type out at a time.

    For every configuration and every error type: the classifier with
    ``novelty_threshold="auto"`` fitted on the training split of the other
    types scores all corrections of the held-out type (novel) and the test
    corrections of the other types (known). One split is used: the first
    split that :func:`run_classification` draws with the same
    ``random_state``.

    Every held-out type gets a real fit without it, through the
    classifiers' public API: ``predict`` says which queries are novel and
    ``score_samples`` scores them. The fits share one barycenter cache, so a
    class's prototypes (and leave-one-out averages) are computed once for
    all the fits that hold it.

    Parameters
    ----------
    data : None, str, path, Bunch or tuple (X, y), default=None
        As in :func:`run_classification`.
    train_size : int, default=7
        Training corrections per error type.
    configurations : None, list of str or dict of str to estimator, \
            default=None
        As in :func:`run_classification`; the classifiers must accept
        ``novelty_threshold="auto"``.
    random_state : int, RandomState instance or None, default=0
        Seed of the split and of the classifiers' own randomness.
    n_jobs : int or None, default=None
        Number of joblib workers (threads by default); the fits of
        configurations with the same number of prototypes per class form
        one task (they share their barycenters).
    progress : bool, default=False
        Show a tqdm progress bar on stderr.
    preset : {"paper", "adverse"} or None, default=None
        As in :func:`run_classification`.

    Returns
    -------
    results : pandas.DataFrame
        One row per configuration and held-out type: the description
        columns, ``held_out``, ``n_known``, ``n_novel``, ``auc`` (ROC AUC of
        the negated ``score_samples`` with novel as the positive class),
        ``detection_rate`` (fraction of novel samples predicted as novel)
        and ``false_alarm_rate`` (fraction of known samples predicted as
        novel).

    Examples
    --------
    >>> from skpih.datasets import make_peg_in_hole
    >>> data = make_peg_in_hole(n_corrections=4, random_state=0,
    ...     error_types=["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
    ...                  "x+10_y0_rx0_ry0_rz0"])
    >>> from skpih.experiments import default_configurations
    >>> results = run_novelty(data, train_size=3, configurations={
    ...     "dba-dtw": default_configurations(
    ...         n_waypoints=30, n_kernels=8, max_iter=3)["dba-dtw"]})
    >>> results[["held_out", "n_known", "n_novel"]].values.tolist()
    [['x+10_y0_rx0_ry0_rz0', 2, 4], ['x-10_y+10_rx0_ry0_rz0', 2, 4], \
['x-10_y0_rx0_ry+10_rz0', 2, 4]]
    >>> bool(results["auc"].between(0, 1).all())
    True
    """
    X, y, _, _ = load(data, preset)
    configurations = check_configurations(configurations)
    splits, seeds = draw_seeds(random_state, 1, train_size, y)
    check_novelty(y, train_size)
    tasks, rows = novelty_tasks(X, y, configurations, splits[0], seeds[0],
                                SharedMemory())
    return novelty_frame(rows, execute(tasks, len(rows), n_jobs, progress),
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
    """Rows in the order of the configuration ``names``, then held-out type."""
    frame = pd.DataFrame([{**row, **score} for row, score in zip(rows, scores)])
    order = frame["configuration"].map({n: i for i, n in enumerate(names)})
    return frame.iloc[np.argsort(order.to_numpy(), kind="stable")].reset_index(
        drop=True)


def summarize_novelty(results):
    """Summarise :func:`run_novelty` per configuration.

    Parameters
    ----------
    results : pandas.DataFrame
        The output of :func:`run_novelty`.

    Returns
    -------
    summary : pandas.DataFrame
        One row per configuration: the description columns,
        ``n_held_out``, ``auc_mean``, ``auc_std`` (``ddof=1``),
        ``detection_rate`` and ``false_alarm_rate`` (pooled over the
        held-out types: sums of flagged samples over sums of samples).

    Examples
    --------
    >>> import pandas as pd
    >>> results = pd.DataFrame({
    ...     "configuration": "dba-dtw", "averaging": "dba",
    ...     "similarity": "dtw", "n_prototypes_per_class": 1,
    ...     "held_out": ["a", "b"], "n_known": [6, 6], "n_novel": [3, 1],
    ...     "auc": [1.0, 0.8], "detection_rate": [1.0, 0.0],
    ...     "false_alarm_rate": [0.0, 0.5]})
    >>> summarize_novelty(results).iloc[:, 4:].round(4)
       n_held_out  auc_mean  auc_std  detection_rate  false_alarm_rate
    0           2       0.9   0.1414            0.75              0.25
    """
    check_results(results, DESCRIPTION_COLUMNS + [
        "n_known", "n_novel", "auc", "detection_rate", "false_alarm_rate"],
        "run_novelty")
    frame = results.assign(
        novel_flagged=results["detection_rate"] * results["n_novel"],
        known_flagged=results["false_alarm_rate"] * results["n_known"],
    )
    summary = frame.groupby(DESCRIPTION_COLUMNS, sort=False,
                            dropna=False).agg(
        n_held_out=("auc", "count"), auc_mean=("auc", "mean"),
        auc_std=("auc", "std"), novel_flagged=("novel_flagged", "sum"),
        n_novel=("n_novel", "sum"), known_flagged=("known_flagged", "sum"),
        n_known=("n_known", "sum"),
    ).reset_index()
    summary["detection_rate"] = summary["novel_flagged"] / summary["n_novel"]
    summary["false_alarm_rate"] = (summary["known_flagged"]
                                   / summary["n_known"])
    return summary.drop(columns=["novel_flagged", "n_novel",
                                 "known_flagged", "n_known"])
