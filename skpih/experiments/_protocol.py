"""The paper's classification protocol: data, splits, seeded fits (private)."""

import copy
import os
from numbers import Integral
from pathlib import Path

import numpy as np
import pandas as pd
from sklearn.base import clone
from sklearn.utils import check_random_state

from .._utils.threads import one_blas_thread
from .._utils.validation import check_trajectories
from ._configurations import (
    DESCRIPTION_COLUMNS,
    PAPER_ACCURACY,
    check_configurations,
    check_results,
    describe,
)
from ._tasks import TaskMemory, run_tasks


def check_int(value, name, minimum):
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise TypeError(f"{name} must be an int, got {type(value).__name__}.")
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}.")
    return int(value)


def load(data, preset=None):
    """Return ``(X, y, source, error_types)``, X validated, y an array.

    ``preset`` names the simulator preset of the embedded data (``data`` is
    None; default ``"paper"``); with other data it must be None.
    """
    if data is None:
        from ..datasets import load_peg_in_hole

        preset = "paper" if preset is None else preset
        data = load_peg_in_hole(preset=preset)
        source = embedded_description(data.preset.name)
    elif preset is not None:
        raise ValueError(
            f"preset={preset!r} selects a preset of the embedded simulated "
            "data and applies only with data=None; the data given are used "
            "as they are."
        )
    elif isinstance(data, (str, os.PathLike)):
        from ..datasets import load_trajectory_directory

        source = f"recorded trajectories from the directory {Path(data)}"
        data = load_trajectory_directory(data)
    else:
        source = "user-supplied trajectories"
    error_types = getattr(data, "error_types", None)
    if hasattr(data, "data") and hasattr(data, "target"):
        X, y = data.data, data.target
    elif isinstance(data, (tuple, list)) and len(data) == 2:
        X, y = data
    else:
        raise TypeError(
            "data must be None, a directory path, a Bunch with `data` and "
            f"`target`, or a tuple (X, y), got {type(data).__name__}."
        )
    X, _ = check_trajectories(X, name="data.data", min_trajectories=2)
    y = np.asarray(y)
    if y.ndim != 1 or len(y) != len(X):
        raise ValueError(
            f"data.target must be 1-D with one label per trajectory: "
            f"{len(X)} trajectories, target of shape {y.shape}."
        )
    return X, y, source, error_types


def embedded_description(preset):
    """How the reports name the embedded data of ``preset``."""
    text = (f"the embedded default data set skpih.datasets.load_peg_in_hole("
            f"preset={preset!r}): SIMULATED peg-in-hole corrections, not the "
            "paper's recorded database")
    if preset == "paper":
        text += ("; this preset is calibrated to the paper's four reported "
                 "accuracies, so agreement with the paper on it is by "
                 "construction, not evidence for the methods")
    return text


def stratified_splits(y, n_repeats=20, train_size=7, random_state=0):
    """Draw the paper's random per-class splits.

    In every repeat and for every class, ``train_size`` of the class's
    samples are drawn at random (without replacement) for training; the rest
    of the class is the test set.

    Parameters
    ----------
    y : array-like of shape (n_samples,)
        Class labels (error types).
    n_repeats : int, default=20
        Number of independent splits.
    train_size : int, default=7
        Number of training samples per class. Every class needs more than
        ``train_size`` samples.
    random_state : int, RandomState instance or None, default=0
        Seed of the splits.

    Returns
    -------
    splits : list of (ndarray, ndarray)
        ``n_repeats`` pairs ``(train_indices, test_indices)``, each sorted.

    Raises
    ------
    ValueError
        If a class has ``train_size`` samples or fewer.

    Examples
    --------
    >>> y = ["a"] * 4 + ["b"] * 4
    >>> train, test = stratified_splits(y, n_repeats=1, train_size=3)[0]
    >>> len(train), len(test)
    (6, 2)
    >>> sorted(y[i] for i in test)
    ['a', 'b']
    """
    n_repeats = check_int(n_repeats, "n_repeats", 1)
    train_size = check_int(train_size, "train_size", 1)
    y = np.asarray(y)
    if y.ndim != 1:
        raise ValueError(f"y must be 1-D (one label per sample), got shape "
                         f"{y.shape}.")
    if y.size == 0:
        raise ValueError("y is empty: give at least one labelled sample.")
    classes, y_index, counts = np.unique(
        y, return_inverse=True, return_counts=True
    )
    small = [(c, n) for c, n in zip(classes.tolist(), counts.tolist())
             if n <= train_size]
    if small:
        raise ValueError(
            f"train_size={train_size} leaves no test sample for the classes "
            f"(label, n_samples) {small}: every class needs more than "
            f"train_size samples."
        )
    rng = check_random_state(random_state)
    members = [np.flatnonzero(y_index == k) for k in range(len(classes))]
    splits = []
    for _ in range(n_repeats):
        train, test = [], []
        for idx in members:
            permuted = rng.permutation(idx)
            train.append(permuted[:train_size])
            test.append(permuted[train_size:])
        splits.append((np.sort(np.concatenate(train)),
                       np.sort(np.concatenate(test))))
    return splits


def seeded(estimator, seed, memory):
    """Clone ``estimator``, fix its random_state and share ``memory``.

    ``memory`` is set only where the estimator has a ``memory`` parameter
    left at None (a user's own cache is kept).
    """
    estimator = clone(estimator)
    params = estimator.get_params()
    if "random_state" in params:
        estimator.set_params(random_state=seed)
    if "memory" in params and params["memory"] is None:
        estimator.set_params(memory=memory)
    return estimator


#: Fractions of each held-out correction shown to the early-recognition
#: evaluation (the beginning of the correction, by samples).
PREFIX_FRACTIONS = (0.25, 0.5, 0.75, 1.0)
#: Configurations whose fits are also evaluated on unfinished corrections.
EARLY_CONFIGURATIONS = ("dba-dtw", "nn-dtw")
#: Repeats whose fits are evaluated on unfinished corrections (the first
#: ones): each evaluation compares every prefix with every training
#: correction, at each fraction.
EARLY_REPEATS = 3


def prefix(trajectory, fraction):
    """The first ``fraction`` of a trajectory's samples (at least two)."""
    n = trajectory.shape[0]
    return trajectory[:min(n, max(2, int(round(fraction * n))))]


def _early(estimator, X_test, y_test, predicted):
    """``{fraction: (n_correct by predict_prefix, n_correct by predict)}``
    on the beginnings of the test corrections; ``predicted``: ``predict``
    of the whole corrections (the beginnings of fraction 1)."""
    out = {}
    for fraction in PREFIX_FRACTIONS:
        prefixes = [prefix(x, fraction) for x in X_test]
        whole = all(p.shape[0] == x.shape[0] for p, x in zip(prefixes, X_test))
        out[fraction] = (
            int(np.sum(estimator.predict_prefix(prefixes) == y_test)),
            int(np.sum(np.asarray(predicted if whole
                                  else estimator.predict(prefixes))
                       == y_test)))
    return out


def _classify(estimator, X_train, y_train, X_test, y_test, early=False):
    """Fit on the training split: ``(n_correct, {type: n_prototypes},
    early)`` (the second None for an estimator without ``n_prototypes_``;
    the third, with ``early``, :func:`_early`, else None)."""
    predicted = estimator.fit(X_train, y_train).predict(X_test)
    counts = getattr(estimator, "n_prototypes_", None)
    if counts is not None:
        counts = dict(zip(estimator.classes_.tolist(), counts.tolist()))
    return (int(np.sum(np.asarray(predicted) == y_test)), counts,
            _early(estimator, X_test, y_test, predicted) if early else None)


@one_blas_thread
def _classification_task(configurations, seed, early, X_train, y_train,
                         X_test, y_test):
    """One repeat: every configuration fitted on its split, one after the
    other, sharing one :class:`~._tasks.TaskMemory` (configurations that
    average alike compute each barycenter once); a list of the outcomes of
    :func:`_classify`."""
    memory = TaskMemory()
    return [_classify(seeded(estimator, seed, memory), X_train, y_train,
                      X_test, y_test, name in early)
            for name, estimator in configurations.items()]


def classification_tasks(X, y, configurations, splits, seeds, early=False):
    """One task per repeat (:func:`_classification_task`), and the result
    rows of its fits.

    ``early``: the fits of :data:`EARLY_CONFIGURATIONS` in the first
    :data:`EARLY_REPEATS` repeats are also evaluated on the beginnings of
    the test corrections (:func:`early_frame`).
    """
    early_names = {name for name, estimator in configurations.items()
                   if early and name in EARLY_CONFIGURATIONS
                   and hasattr(estimator, "predict_prefix")}
    tasks, rows = [], []
    for repeat, ((train, test), seed) in enumerate(zip(splits, seeds)):
        tasks.append((_classification_task, (
            configurations, seed,
            early_names if repeat < EARLY_REPEATS else set(),
            [X[i] for i in train],
            y[train], [X[i] for i in test], y[test]), len(configurations)))
        rows += [{**describe(name, estimator), "repeat": repeat,
                  "n_train": len(train), "n_test": len(test)}
                 for name, estimator in configurations.items()]
    return tasks, rows


def classification_frame(rows, outcomes):
    frame = pd.DataFrame(rows)
    frame["n_correct"] = [n for n, _, _ in outcomes]
    frame["accuracy"] = frame["n_correct"] / frame["n_test"]
    frame["n_prototypes_mean"] = [np.nan if k is None else float(np.mean(list(k.values())))
                                  for _, k, _ in outcomes]
    return frame


def early_frame(rows, outcomes):
    """Accuracy on unfinished corrections: one row per configuration
    evaluated (:data:`EARLY_CONFIGURATIONS`), repeat, fraction and method
    (``"predict_prefix"``, or ``"predict"`` on the prefix)."""
    records = [
        {"configuration": row["configuration"], "repeat": row["repeat"],
         "fraction": fraction, "method": method,
         "n_correct": n, "n_test": row["n_test"], "accuracy": n / row["n_test"]}
        for row, (_, _, early) in zip(rows, outcomes) if early is not None
        for fraction, pair in early.items()
        for method, n in zip(("predict_prefix", "predict"), pair)
    ]
    return pd.DataFrame(records, columns=["configuration", "repeat", "fraction",
                                          "method", "n_correct", "n_test",
                                          "accuracy"])


def summarize_early(early):
    """Mean and standard deviation of the early accuracies per
    configuration, fraction and method."""
    if not len(early):
        return pd.DataFrame(columns=["configuration", "fraction", "method",
                                     "accuracy_mean", "accuracy_std",
                                     "n_repeats"])
    grouped = early.groupby(["configuration", "fraction", "method"],
                            sort=False)["accuracy"]
    return grouped.agg(accuracy_mean="mean", accuracy_std="std",
                       n_repeats="size").reset_index()


def prototypes_frame(rows, outcomes):
    """The number of prototypes of every error type in every fit of a
    configuration with ``n_prototypes_per_class="auto"``: one row per
    configuration, repeat and error type."""
    records = [
        {"configuration": row["configuration"], "repeat": row["repeat"],
         "error_type": label, "n_prototypes": k}
        for row, (_, counts, _) in zip(rows, outcomes)
        if counts is not None and row["n_prototypes_per_class"] == "auto"
        for label, k in counts.items()
    ]
    return pd.DataFrame(records, columns=["configuration", "repeat",
                                          "error_type", "n_prototypes"])


def repeat_seed(entropy, repeat):
    """The classifier seed of repeat ``repeat``: the first 32-bit word of the
    ``repeat``-th child of ``np.random.SeedSequence(entropy)``."""
    child = np.random.SeedSequence(entropy, spawn_key=(repeat,))
    return int(child.generate_state(1, dtype=np.uint32)[0])


def draw_seeds(random_state, n_repeats, train_size, y):
    """Splits and one classifier seed per repeat.

    The splits are drawn from ``check_random_state(random_state)``, repeat
    after repeat, so the first ``k`` splits of ``n_repeats`` are those of
    ``k`` repeats. Repeat ``r``'s classifier seed does not come from that
    stream: it is :func:`repeat_seed` of an entropy and ``r``, so it depends
    on the seed and ``r`` only, not on ``n_repeats`` or ``train_size``. The
    entropy is ``random_state`` itself when it is an int; for a RandomState
    instance (or None, numpy's global instance) it is one integer drawn from
    a copy of the instance before the splits (the instance itself advances
    by the splits only, as it always did).
    """
    if isinstance(random_state, Integral) and not isinstance(random_state, bool):
        entropy = int(random_state)
    else:
        rng = check_random_state(random_state)
        entropy = int(copy.deepcopy(rng).randint(np.iinfo(np.int32).max))
    splits = stratified_splits(y, n_repeats, train_size, random_state)
    seeds = [repeat_seed(entropy, repeat) for repeat in range(len(splits))]
    return splits, seeds


def run_classification(data=None, n_repeats=20, train_size=7,
                       configurations=None, random_state=0, n_jobs=None,
                       progress=False, return_splits=False, *, preset=None):
    """Run the paper's classification experiment over repeated random splits.

    Parameters
    ----------
    data : None, str, path, Bunch or tuple (X, y), default=None
        ``None``: the embedded (simulated) data set
        :func:`skpih.datasets.load_peg_in_hole`; a path: a directory read by
        :func:`skpih.datasets.load_trajectory_directory`; a Bunch with
        ``data`` and ``target``; or a tuple ``(X, y)`` of trajectories
        (quaternions scalar first) and their error-type labels.
    n_repeats : int, default=20
        Number of random splits.
    train_size : int, default=7
        Training corrections per error type (the paper's 7 of 10).
    configurations : None, list of str or dict of str to estimator, \
            default=None
        ``None``: all of :func:`default_configurations`; a list: a subset of
        their names; a dict: your own named classifiers.
    random_state : int, RandomState instance or None, default=0
        Seed of the splits and of the classifiers' own randomness. The
        splits are drawn one repeat after the other from
        ``check_random_state(random_state)`` (so the first ``k`` splits do
        not depend on ``n_repeats``). Repeat ``r``'s classifiers get the
        ``random_state`` ``np.random.SeedSequence(random_state).spawn(r +
        1)[r].generate_state(1)[0]``, which depends on the seed and ``r``
        only: a configuration's result in repeat ``r`` is the same whatever
        ``n_repeats``. For a RandomState instance (or None, numpy's global
        instance), the entropy of the seed sequence is one integer drawn
        from a copy of the instance before the splits.
    n_jobs : int or None, default=None
        Number of joblib workers (processes by default; see
        ``joblib.parallel_config`` for threads or dask); each repeat
        (all configurations on its split) is one task.
    progress : bool, default=False
        Show a tqdm progress bar on stderr.
    return_splits : bool, default=False
        Also return the splits.
    preset : {"paper", "adverse"} or None, default=None
        Simulator preset of the embedded data (``data=None``; None means
        ``"paper"``, see :data:`skpih.datasets.PRESETS`). Must be None when
        ``data`` is given.

    Returns
    -------
    results : pandas.DataFrame
        One row per configuration and repeat: ``configuration``,
        ``averaging``, ``similarity``, ``n_prototypes_per_class``,
        ``repeat``, ``n_train``, ``n_test``, ``n_correct``, ``accuracy``,
        ``n_prototypes_mean`` (the mean number of prototypes per error type
        of the fit, from the classifier's ``n_prototypes_``; NaN for an
        estimator without it).
    splits : list of (ndarray, ndarray)
        Only if ``return_splits``: the ``(train, test)`` indices of every
        repeat (see :func:`stratified_splits`).

    See Also
    --------
    summarize_classification : mean and standard deviation per configuration.

    Examples
    --------
    >>> from skpih.experiments import default_configurations, run_classification
    >>> from skpih.datasets import make_peg_in_hole
    >>> data = make_peg_in_hole(n_corrections=4, random_state=0,
    ...     error_types=["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0"])
    >>> configurations = {
    ...     name: clf for name, clf in default_configurations(
    ...         n_waypoints=30, n_kernels=8, averaging_params={"max_iter": 3}).items()
    ...     if name in ("mean-dtw", "dba-dtw")}
    >>> results = run_classification(data, n_repeats=2, train_size=3,
    ...                              configurations=configurations)
    >>> results[["configuration", "repeat", "n_test"]].values.tolist()
    [['mean-dtw', 0, 2], ['dba-dtw', 0, 2], ['mean-dtw', 1, 2], ['dba-dtw', 1, 2]]
    >>> bool(results["accuracy"].between(0, 1).all())
    True
    """
    X, y, _, _ = load(data, preset)
    configurations = check_configurations(configurations)
    splits, repeat_seeds = draw_seeds(random_state, n_repeats, train_size, y)
    tasks, rows = classification_tasks(X, y, configurations, splits,
                                       repeat_seeds)
    frame = classification_frame(rows, run_tasks(tasks, n_jobs, progress))
    return (frame, splits) if return_splits else frame


def summarize_classification(results):
    """Summarise :func:`run_classification` per configuration.

    Parameters
    ----------
    results : pandas.DataFrame
        The output of :func:`run_classification`.

    Returns
    -------
    summary : pandas.DataFrame
        One row per configuration (in the order of ``results``):
        the description columns, ``n_repeats``, ``accuracy_mean``,
        ``accuracy_std`` (sample standard deviation, ``ddof=1``; NaN for one
        repeat), ``accuracy_min``, ``accuracy_max`` and ``paper_accuracy``
        (the paper's single-split value, NaN where the paper has none).

    Examples
    --------
    >>> import pandas as pd
    >>> results = pd.DataFrame({
    ...     "configuration": ["dba-dtw", "dba-dtw"], "averaging": "dba",
    ...     "similarity": "dtw", "n_prototypes_per_class": 1,
    ...     "accuracy": [1.0, 0.5]})
    >>> summary = summarize_classification(results)
    >>> summary[["accuracy_mean", "accuracy_std", "paper_accuracy"]].round(4)
       accuracy_mean  accuracy_std  paper_accuracy
    0           0.75        0.3536             1.0
    """
    check_results(results, DESCRIPTION_COLUMNS + ["accuracy"],
                   "run_classification")
    grouped = results.groupby(DESCRIPTION_COLUMNS, sort=False,
                              dropna=False)["accuracy"]
    summary = grouped.agg(
        n_repeats="count", accuracy_mean="mean", accuracy_std="std",
        accuracy_min="min", accuracy_max="max",
    ).reset_index()
    summary["paper_accuracy"] = summary["configuration"].map(
        PAPER_ACCURACY).astype(float)
    return summary
