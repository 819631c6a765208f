"""The paper's experiment (section 3) as functions.

The protocol of Goerz et al.: for every error type, the correction
trajectories are split at random into ``train_size`` (7 in the paper)
demonstrations and the rest (3 in the paper). One prototype per error type is
averaged from its training demonstrations; every held-out correction
(3 x 12 = 36 in the paper) is classified correctly iff the prototype of its
own type is the most similar one. The experiment runs for every combination
of averaging (arithmetic mean after RBF resampling, DBA) and similarity
measure (RBF weights, Eq. 1 + 2; per-axis DTW, Eq. 3), plus two further
configurations of this package: QDTW as the similarity measure and two
prototypes per error type.

The paper reports one random split; here the split is repeated
``n_repeats`` times (seeded) and the accuracy is reported as mean and
standard deviation next to the paper's single-split values.

Novelty detection (the paper's discussion) is evaluated leave one error type
out: the classifiers are fitted on the training split of all the other types
with ``novelty_threshold="auto"``; the held-out type's corrections (novel)
and the held-in test corrections (known) are scored with ``score_samples``.
The ROC AUC of the negated scores (novel = positive class) and the detection
and false-alarm rates of the learned thresholds are reported. To keep this
affordable one split is used (the first split of the classification
experiment with the same seed), and each configuration is fitted once on all
types: prototypes and thresholds are per class, so the model without type
``h`` is that fit with the prototypes of ``h`` left out (see
:func:`run_novelty`).

All fits of a run share one in-process cache of DBA barycenters (the
classifiers' ``memory`` parameter): configurations that differ only in the
similarity measure, the novelty experiment's fits and k-means clusters that
recur across splits average each set of demonstrations once. The cache
changes no result.

The method itself lives in :mod:`skpih.classification`; this module only
runs it.
"""

import copy
import os
import sys
import threading
from numbers import Integral
from pathlib import Path

import joblib
import numpy as np
import pandas as pd
from joblib import Parallel, delayed
from sklearn.base import clone
from sklearn.utils import check_random_state
from threadpoolctl import threadpool_limits

from ._validation import check_trajectories

__all__ = [
    "PAPER_ACCURACY",
    "default_configurations",
    "stratified_splits",
    "run_classification",
    "summarize_classification",
    "run_novelty",
    "summarize_novelty",
    "reproduce",
    "format_markdown",
]

#: Accuracies of the paper's single split (36 test corrections), by
#: configuration name.
PAPER_ACCURACY = {
    "mean-rbf": 27 / 36,
    "dba-rbf": 26 / 36,
    "mean-dtw": 35 / 36,
    "dba-dtw": 36 / 36,
}

# name, classifier, parameters: the paper's 2 x 2 table, then the extras.
_CONFIGURATIONS = (
    ("mean-rbf", "RBFWeightClassifier", {"averaging": "mean"}),
    ("dba-rbf", "RBFWeightClassifier", {"averaging": "dba"}),
    ("mean-dtw", "DBAPrototypeClassifier",
     {"averaging": "mean", "metric": "dtw_per_axis"}),
    ("dba-dtw", "DBAPrototypeClassifier",
     {"averaging": "dba", "metric": "dtw_per_axis"}),
    ("dba-qdtw", "DBAPrototypeClassifier",
     {"averaging": "dba", "metric": "qdtw"}),
    ("dba-dtw-k2", "DBAPrototypeClassifier",
     {"averaging": "dba", "metric": "dtw_per_axis",
      "n_prototypes_per_class": 2}),
)

_DESCRIPTION_COLUMNS = [
    "configuration", "averaging", "similarity", "n_prototypes_per_class",
]


def default_configurations(**params):
    """Return the experiment's classifier configurations.

    Parameters
    ----------
    **params : dict
        Parameters set on every classifier (for example ``n_waypoints``,
        ``n_kernels`` or ``max_iter``); each must be a parameter of both
        classifiers.

    Returns
    -------
    configurations : dict of str to estimator
        Unfitted classifiers by name: ``"mean-rbf"``, ``"dba-rbf"``
        (:class:`~skpih.classification.RBFWeightClassifier`, Eq. 1 + 2),
        ``"mean-dtw"``, ``"dba-dtw"`` (per-axis DTW, Eq. 3), ``"dba-qdtw"``
        (QDTW) and ``"dba-dtw-k2"`` (two prototypes per error type), all
        :class:`~skpih.classification.DBAPrototypeClassifier` but the first
        two.

    Examples
    --------
    >>> configurations = default_configurations(n_waypoints=50)
    >>> list(configurations)
    ['mean-rbf', 'dba-rbf', 'mean-dtw', 'dba-dtw', 'dba-qdtw', 'dba-dtw-k2']
    >>> configurations["dba-qdtw"].get_params()["metric"]
    'qdtw'
    """
    from . import classification

    out = {}
    for name, class_name, own in _CONFIGURATIONS:
        estimator = getattr(classification, class_name)(**own)
        out[name] = estimator.set_params(**params)
    return out


def _describe(name, estimator):
    """Return the description columns of one configuration."""
    params = estimator.get_params()
    similarity = params.get("metric", "rbf")
    return {
        "configuration": name,
        "averaging": params.get("averaging"),
        "similarity": {"dtw_per_axis": "dtw"}.get(similarity, similarity),
        "n_prototypes_per_class": params.get("n_prototypes_per_class"),
    }


def _check_configurations(configurations, name="configurations"):
    """Return the configurations as a dict of name to unfitted estimator."""
    if configurations is None:
        return default_configurations()
    if isinstance(configurations, dict):
        if not configurations:
            raise ValueError(f"{name} must not be empty.")
        for key, estimator in configurations.items():
            if not hasattr(estimator, "fit") or not hasattr(
                estimator, "get_params"
            ):
                raise TypeError(
                    f"{name}[{key!r}] must be a scikit-learn estimator, got "
                    f"{type(estimator).__name__}."
                )
        return dict(configurations)
    if isinstance(configurations, str):
        configurations = [configurations]
    defaults = default_configurations()
    names = list(configurations)
    if not names:
        raise ValueError(f"{name} must not be empty.")
    unknown = [n for n in names if n not in defaults]
    if unknown:
        raise ValueError(
            f"{name} has unknown names {unknown}; known: {list(defaults)}."
        )
    return {n: defaults[n] for n in names}


def _check_results(results, columns, producer):
    """Check that ``results`` is a DataFrame made by ``producer``."""
    if not isinstance(results, pd.DataFrame):
        raise TypeError(
            f"results must be the pandas DataFrame of {producer}, got "
            f"{type(results).__name__}."
        )
    missing = [c for c in columns if c not in results.columns]
    if missing:
        raise ValueError(
            f"results lacks the columns {missing} of {producer}."
        )


def _check_int(value, name, minimum):
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise TypeError(f"{name} must be an int, got {type(value).__name__}.")
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}.")
    return int(value)


def _load(data, preset=None):
    """Return ``(X, y, source, error_types)``, X validated, y an array.

    ``preset`` names the simulator preset of the embedded data (``data`` is
    None; default ``"paper"``); with other data it must be None.
    """
    if data is None:
        from .datasets import load_peg_in_hole

        preset = "paper" if preset is None else preset
        data = load_peg_in_hole(preset=preset)
        source = _embedded_description(data.preset.name)
    elif preset is not None:
        raise ValueError(
            f"preset={preset!r} selects a preset of the embedded simulated "
            "data and applies only with data=None; the data given are used "
            "as they are."
        )
    elif isinstance(data, (str, os.PathLike)):
        from .datasets import load_trajectory_directory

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


def _embedded_description(preset):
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
    n_repeats = _check_int(n_repeats, "n_repeats", 1)
    train_size = _check_int(train_size, "train_size", 1)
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


class _SharedMemory:
    """In-process cache with the ``joblib.Memory`` interface (``cache``).

    The experiment's fits share their DBA barycenters through it (see the
    classifiers' ``memory`` parameter): configurations that differ only in
    the similarity measure, the leave-one-out fits of the novelty
    thresholds and k-means clusters that recur across splits compute each
    barycenter once. Entries are keyed by a ``joblib.hash`` of the function
    and its arguments; a thread asking for an entry that another thread is
    computing waits for it instead of computing it again. Every call
    returns a copy, as ``joblib.Memory`` returns a fresh load.

    Like a ``joblib.Memory`` it is a handle: copies of an estimator holding
    it (``copy.deepcopy``) share it. Sent to another process (a process or
    dask backend of joblib), it arrives empty and caches there.
    """

    def __init__(self):
        self._entries = {}
        self._locks = {}
        self._guard = threading.Lock()

    def __deepcopy__(self, memo):
        return self

    def __getstate__(self):
        return {}

    def __setstate__(self, state):
        self.__init__()

    def cache(self, func):
        def cached(*args, **kwargs):
            key = joblib.hash((func.__module__, func.__qualname__, args,
                               kwargs))
            with self._guard:
                lock = self._locks.setdefault(key, threading.Lock())
            with lock:
                if key not in self._entries:
                    self._entries[key] = func(*args, **kwargs)
                return copy.deepcopy(self._entries[key])

        return cached


def _seeded(estimator, seed, memory):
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


def _classify(estimator, X_train, y_train, X_test, y_test):
    """Fit on the training split; return the number of correct predictions."""
    predicted = estimator.fit(X_train, y_train).predict(X_test)
    return int(np.sum(np.asarray(predicted) == y_test))


def _novelty(estimator, X_train, y_train, X_query, y_query, is_test):
    """Leave-one-type-out novelty scores of one configuration.

    One fit on all types' training splits stands for the fits on all but one
    type: a class's prototypes and threshold depend only on its own
    demonstrations (per-class seeds, leave-one-out thresholds), so the fit
    without type ``h`` is this fit with the prototypes of ``h`` left out.
    Its ``score_samples`` is minus the distance to the nearest remaining
    prototype (from ``transform``), and it predicts a novelty iff that
    distance exceeds the nearest class's threshold (``thresholds_``).
    """
    from sklearn.metrics import roc_auc_score

    estimator.set_params(novelty_threshold="auto").fit(X_train, y_train)
    distances = estimator.transform(X_query)
    owner = np.searchsorted(estimator.classes_, estimator.prototype_labels_)
    out = []
    for held_out in estimator.classes_:
        kept = np.flatnonzero(estimator.prototype_labels_ != held_out)
        nearest = kept[np.argmin(distances[:, kept], axis=1)]
        distance = distances[np.arange(len(distances)), nearest]
        flagged = distance > estimator.thresholds_[owner[nearest]]
        novel = y_query == held_out
        known = is_test & ~novel
        rows = novel | known
        out.append({
            "auc": float(roc_auc_score(novel[rows], distance[rows])),
            "detection_rate": float(np.mean(flagged[novel])),
            "false_alarm_rate": float(np.mean(flagged[known])),
        })
    return out


def _n_prototypes(estimator):
    return estimator.get_params().get("n_prototypes_per_class") or 1


def _classification_tasks(X, y, configurations, splits, seeds, memory):
    """One task per repeat: its configurations fitted one after the other.

    Configurations of a repeat share barycenters, so one thread computes
    them once and the others never wait for it.
    """
    tasks, rows = [], []
    for repeat, ((train, test), seed) in enumerate(zip(splits, seeds)):
        X_train, X_test = [X[i] for i in train], [X[i] for i in test]
        tasks.append([
            (_classify, (_seeded(estimator, seed, memory), X_train, y[train],
                         X_test, y[test]))
            for estimator in configurations.values()
        ])
        rows += [{**_describe(name, estimator), "repeat": repeat,
                  "n_train": len(train), "n_test": len(test)}
                 for name, estimator in configurations.items()]
    return tasks, rows


def _classification_frame(rows, n_correct):
    frame = pd.DataFrame(rows)
    frame["n_correct"] = n_correct
    frame["accuracy"] = frame["n_correct"] / frame["n_test"]
    return frame


def _novelty_tasks(X, y, configurations, split, seed, memory):
    """Tasks of the novelty experiment and their result rows.

    One task per number of prototypes per class, holding the
    configurations that share their (leave-one-out) barycenters, the
    largest number first: the tasks are each several times a
    classification task, and the longest should start first.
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
        tasks.append([
            (_novelty, (_seeded(configurations[name], seed, memory), X_train,
                        y[train], X, y, is_test))
            for name in groups[k]
        ])
        rows += [[
            {**_describe(name, configurations[name]), "held_out": held_out,
             "n_known": int(np.sum(is_test & (y != held_out))),
             "n_novel": int(np.sum(y == held_out))}
            for held_out in np.unique(y).tolist()
        ] for name in groups[k]]
    return tasks, rows


def _run_task(task):
    """Run the calls of one task in order."""
    return [func(*args) for func, args in task]


def _run(tasks, n_jobs, bar):
    """Run tasks (lists of calls) with joblib; return all results in order.

    The tqdm ``bar`` (or None) advances by a task's calls when it finishes.
    """
    # Threads: the distance and DBA kernels release the GIL, and threads
    # share the compiled kernels (process workers would load or compile
    # them again), the data (no pickling) and the barycenter cache. BLAS
    # gets one thread: its problems here are tiny (RBF least squares), and
    # its own thread pool only competes with the workers (measured: 3 ms
    # instead of 9-17 ms per RBF operator on a loaded 2-core machine).
    parallel = Parallel(n_jobs=n_jobs, prefer="threads", return_as="generator")
    results = []
    with threadpool_limits(limits=1, user_api="blas"):
        for task_results in parallel(delayed(_run_task)(task)
                                     for task in tasks):
            results += task_results
            if bar is not None:
                bar.update(len(task_results))
    return results


def _progress_bar(total, progress):
    if not progress:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, file=sys.stderr, unit="fit",
                desc="skpih reproduce")


def _seeds(random_state, n_repeats, train_size, y):
    """Splits and one classifier seed per repeat, from one random stream."""
    rng = check_random_state(random_state)
    splits = stratified_splits(y, n_repeats, train_size, rng)
    seeds = rng.randint(np.iinfo(np.int32).max, size=n_repeats).tolist()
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
        Seed of the splits and of the classifiers' own randomness.
    n_jobs : int or None, default=None
        Number of joblib workers (threads by default; the kernels release
        the GIL); each repeat (all configurations on its split) is one
        task.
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
        ``repeat``, ``n_train``, ``n_test``, ``n_correct``, ``accuracy``.
    splits : list of (ndarray, ndarray)
        Only if ``return_splits``: the ``(train, test)`` indices of every
        repeat (see :func:`stratified_splits`).

    See Also
    --------
    summarize_classification : mean and standard deviation per configuration.

    Examples
    --------
    >>> from skpih.datasets import make_peg_in_hole
    >>> data = make_peg_in_hole(n_corrections=4, random_state=0,
    ...     error_types=["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0"])
    >>> configurations = {
    ...     name: clf for name, clf in default_configurations(
    ...         n_waypoints=30, n_kernels=8, max_iter=3).items()
    ...     if name in ("mean-dtw", "dba-dtw")}
    >>> results = run_classification(data, n_repeats=2, train_size=3,
    ...                              configurations=configurations)
    >>> results[["configuration", "repeat", "n_test"]].values.tolist()
    [['mean-dtw', 0, 2], ['dba-dtw', 0, 2], ['mean-dtw', 1, 2], ['dba-dtw', 1, 2]]
    >>> bool(results["accuracy"].between(0, 1).all())
    True
    """
    X, y, _, _ = _load(data, preset)
    configurations = _check_configurations(configurations)
    splits, seeds = _seeds(random_state, n_repeats, train_size, y)
    tasks, rows = _classification_tasks(X, y, configurations, splits, seeds,
                                        _SharedMemory())
    bar = _progress_bar(len(rows), progress)
    try:
        frame = _classification_frame(rows, _run(tasks, n_jobs, bar))
    finally:
        if bar is not None:
            bar.close()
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
    _check_results(results, _DESCRIPTION_COLUMNS + ["accuracy"],
                   "run_classification")
    grouped = results.groupby(_DESCRIPTION_COLUMNS, sort=False,
                              dropna=False)["accuracy"]
    summary = grouped.agg(
        n_repeats="count", accuracy_mean="mean", accuracy_std="std",
        accuracy_min="min", accuracy_max="max",
    ).reset_index()
    summary["paper_accuracy"] = summary["configuration"].map(
        PAPER_ACCURACY).astype(float)
    return summary


def run_novelty(data=None, train_size=7, configurations=None, random_state=0,
                n_jobs=None, progress=False, *, preset=None):
    """Evaluate novelty detection, leaving one error type out at a time.

    For every configuration and every error type: the classifier with
    ``novelty_threshold="auto"`` fitted on the training split of the other
    types scores all corrections of the held-out type (novel) and the test
    corrections of the other types (known). One split is used: the first
    split that :func:`run_classification` draws with the same
    ``random_state``.

    The classifiers' prototypes and thresholds are per class (each class's
    depend only on its own demonstrations), so the fit without type ``h`` is
    the fit on all types with the prototypes of ``h`` left out: each
    configuration is fitted once, its ``transform`` distances give
    ``score_samples`` of every held-out model (minus the distance to the
    nearest remaining prototype) and its ``thresholds_`` their novelty
    decisions (novel iff that distance exceeds the nearest class's
    threshold). The tests check this against real fits without ``h``.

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
        Number of joblib workers (threads by default); configurations
        with the same number of prototypes per class form one task (they
        share their barycenters).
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
    >>> results = run_novelty(data, train_size=3, configurations={
    ...     "dba-dtw": default_configurations(
    ...         n_waypoints=30, n_kernels=8, max_iter=3)["dba-dtw"]})
    >>> results[["held_out", "n_known", "n_novel"]].values.tolist()
    [['x+10_y0_rx0_ry0_rz0', 2, 4], ['x-10_y+10_rx0_ry0_rz0', 2, 4], \
['x-10_y0_rx0_ry+10_rz0', 2, 4]]
    >>> bool(results["auc"].between(0, 1).all())
    True
    """
    X, y, _, _ = _load(data, preset)
    configurations = _check_configurations(configurations)
    splits, seeds = _seeds(random_state, 1, train_size, y)
    _check_novelty(y, train_size)
    tasks, rows = _novelty_tasks(X, y, configurations, splits[0], seeds[0],
                                 _SharedMemory())
    bar = _progress_bar(len(rows), progress)
    try:
        frame = _novelty_frame(rows, _run(tasks, n_jobs, bar),
                               list(configurations))
    finally:
        if bar is not None:
            bar.close()
    return frame


def _check_novelty(y, train_size):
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


def _novelty_frame(rows, scores, names):
    """Rows in the order of the configuration ``names``, then held-out type."""
    frame = pd.DataFrame([{**row, **score}
                          for config_rows, config_scores in zip(rows, scores)
                          for row, score in zip(config_rows, config_scores)])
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
    _check_results(results, _DESCRIPTION_COLUMNS + [
        "n_known", "n_novel", "auc", "detection_rate", "false_alarm_rate"],
        "run_novelty")
    frame = results.assign(
        novel_flagged=results["detection_rate"] * results["n_novel"],
        known_flagged=results["false_alarm_rate"] * results["n_known"],
    )
    summary = frame.groupby(_DESCRIPTION_COLUMNS, sort=False,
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


def _percent(mean, std=np.nan):
    if pd.isna(mean):
        return "-"
    if pd.isna(std):
        return f"{100 * mean:.2f} %"
    return f"{100 * mean:.2f} ± {100 * std:.2f} %"


def _markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join(" --- " for _ in header) + "|"]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |"
              for row in rows]
    return "\n".join(lines)


def format_markdown(results):
    """Render the tables of :func:`reproduce` as markdown.

    Parameters
    ----------
    results : dict of pandas.DataFrame
        The output of :func:`reproduce` (keys ``"classification_summary"``
        and ``"novelty_summary"``, and the ``"settings"`` Series).

    Returns
    -------
    text : str
        A markdown document: the data source and settings, the accuracy
        table next to the paper's values and the novelty table.

    Examples
    --------
    >>> from skpih.datasets import make_peg_in_hole
    >>> data = make_peg_in_hole(n_corrections=4, random_state=0,
    ...     error_types=["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0"])
    >>> results = reproduce(data, n_repeats=2, train_size=3, progress=False,
    ...     configurations={"mean-dtw": default_configurations(
    ...         n_waypoints=30, n_kernels=8)["mean-dtw"]})
    >>> text = format_markdown(results)
    >>> [line for line in text.splitlines() if line.startswith("## ")]
    ['## Classification accuracy (mean ± std over 2 splits)', '## Novelty detection (leave one error type out, one split each)']
    """
    keys = ("settings", "classification_summary", "novelty_summary")
    if not isinstance(results, dict):
        raise TypeError(
            f"results must be the dict returned by reproduce, got "
            f"{type(results).__name__}."
        )
    missing = [key for key in keys if key not in results]
    if missing:
        raise ValueError(
            f"results lacks the keys {missing} of the dict returned by "
            f"reproduce."
        )
    settings = results["settings"]
    cls = results["classification_summary"]
    nov = results["novelty_summary"]
    lines = [
        "# skpih reproduce: Goerz et al., section 3",
        "",
        f"Data: {settings['data']}.",
        "",
        f"Protocol: per error type a random split into {settings['train_size']}"
        f" training corrections and the rest as test corrections "
        f"({settings['n_test']} test corrections in total); "
        f"{settings['n_repeats']} random splits, seed "
        f"{settings['random_state']}.",
        "",
        f"## Classification accuracy (mean ± std over "
        f"{settings['n_repeats']} splits)",
        "",
        _markdown_table(
            ["configuration", "averaging", "similarity", "prototypes/type",
             "accuracy", "min", "max", "paper (one split)"],
            [[r.configuration, r.averaging, r.similarity,
              r.n_prototypes_per_class,
              _percent(r.accuracy_mean, r.accuracy_std),
              _percent(r.accuracy_min), _percent(r.accuracy_max),
              _percent(r.paper_accuracy)] for r in cls.itertuples()],
        ),
        "",
        "## Novelty detection (leave one error type out, one split each)",
        "",
        _markdown_table(
            ["configuration", "ROC AUC (mean ± std)", "detection rate",
             "false-alarm rate"],
            [[r.configuration,
              f"{r.auc_mean:.3f} ± {r.auc_std:.3f}",
              _percent(r.detection_rate), _percent(r.false_alarm_rate)]
             for r in nov.itertuples()],
        ),
        "",
    ]
    return "\n".join(lines)


def _summary(classification_summary, novelty_summary):
    """One row per configuration: accuracy and novelty results."""
    novelty = novelty_summary.drop(
        columns=[c for c in _DESCRIPTION_COLUMNS if c != "configuration"]
    ).rename(columns={"auc_mean": "novelty_auc_mean",
                      "auc_std": "novelty_auc_std"})
    return classification_summary.merge(novelty, on="configuration",
                                        how="left")


def reproduce(data=None, n_repeats=20, train_size=7, configurations=None,
              random_state=0, out=None, n_jobs=None, progress=True, *,
              description=None, preset=None):
    """Run the whole experiment: classification, novelty and Figure 2.

    Parameters
    ----------
    data : None, str, path, Bunch or tuple (X, y), default=None
        As in :func:`run_classification`; ``None`` is the embedded
        **simulated** data set.
    n_repeats : int, default=20
        Number of random splits of the classification experiment.
    train_size : int, default=7
        Training corrections per error type.
    configurations : None, list of str or dict of str to estimator, \
            default=None
        As in :func:`run_classification`, used by both experiments.
    random_state : int, RandomState instance or None, default=0
        Seed. The results equal those of :func:`run_classification` and
        :func:`run_novelty` called with the same seed.
    out : None, str or path, default=None
        If given, a directory (created if needed) that receives
        ``results.csv`` (the ``"summary"`` table), ``results.md``
        (:func:`format_markdown`), ``classification_runs.csv``,
        ``novelty_runs.csv`` and ``figure2.png``
        (:func:`skpih.plotting.plot_figure2`). It is checked to be writable
        before any computation; the files are written as one set (into a
        temporary folder beside it, swapped in by a rename), so a failure
        leaves the previous set. Other files in it are kept.
    n_jobs : int or None, default=None
        Number of joblib workers (threads by default; the kernels release
        the GIL); each repeat (all configurations on its split) is one
        task.
    progress : bool, default=True
        Show one tqdm progress bar over all fits on stderr.
    description : str or None, default=None
        How the report names the data; by default derived from ``data``
        (the embedded default is described as simulated).
    preset : {"paper", "adverse"} or None, default=None
        As in :func:`run_classification`.

    Returns
    -------
    results : dict
        ``"classification"`` (:func:`run_classification`),
        ``"classification_summary"`` (:func:`summarize_classification`),
        ``"novelty"`` (:func:`run_novelty`), ``"novelty_summary"``
        (:func:`summarize_novelty`), ``"summary"`` (both summaries, one row
        per configuration) and ``"settings"`` (a pandas Series: data source,
        n_repeats, train_size, n_test, random_state).

    Examples
    --------
    >>> from skpih.datasets import make_peg_in_hole
    >>> data = make_peg_in_hole(n_corrections=4, random_state=0,
    ...     error_types=["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0"])
    >>> results = reproduce(data, n_repeats=2, train_size=3, progress=False,
    ...     configurations={"dba-dtw": default_configurations(
    ...         n_waypoints=30, n_kernels=8, max_iter=3)["dba-dtw"]})
    >>> results["summary"][["configuration", "n_repeats", "n_held_out"]]
      configuration  n_repeats  n_held_out
    0       dba-dtw          2           2
    """
    if out is not None:  # before any computation
        from ._atomic import check_replaceable

        check_replaceable(out, OUTPUT_FILES, name="out")
    X, y, source, error_types = _load(data, preset)
    configurations = _check_configurations(configurations)
    splits, seeds = _seeds(random_state, n_repeats, train_size, y)
    _check_novelty(y, train_size)
    # one cache: the first split's barycenters serve both experiments
    memory = _SharedMemory()
    cls_tasks, cls_rows = _classification_tasks(X, y, configurations,
                                                splits, seeds, memory)
    nov_tasks, nov_rows = _novelty_tasks(X, y, configurations, splits[0],
                                         seeds[0], memory)
    bar = _progress_bar(len(cls_rows) + len(nov_rows), progress)
    try:
        # the novelty tasks are the longest: they start first
        done = _run(nov_tasks + cls_tasks, n_jobs, bar)
    finally:
        if bar is not None:
            bar.close()
    novelty = _novelty_frame(nov_rows, done[:len(nov_rows)],
                             list(configurations))
    classification = _classification_frame(cls_rows, done[len(nov_rows):])
    results = {
        "classification": classification,
        "classification_summary": summarize_classification(classification),
        "novelty": novelty,
        "novelty_summary": summarize_novelty(novelty),
    }
    results["summary"] = _summary(results["classification_summary"],
                                  results["novelty_summary"])
    results["settings"] = pd.Series({
        "data": source if description is None else str(description),
        "n_repeats": len(splits), "train_size": train_size,
        "n_test": len(splits[0][1]),
        "random_state": random_state if isinstance(random_state, Integral)
        else repr(random_state),
    })
    if out is not None:
        _write(results, X, y, error_types, Path(out))
    return results


#: The files :func:`reproduce` writes to ``out`` (replaced as one set).
OUTPUT_FILES = ("results.csv", "results.md", "classification_runs.csv",
                "novelty_runs.csv", "figure2.png")


def _write(results, X, y, error_types, out):
    """Write the result files of :func:`reproduce` to ``out``, as one set:
    into a temporary folder beside it, then swapped in by a rename."""
    from ._atomic import replace_directory
    from .plotting import plot_figure2

    with replace_directory(out, OUTPUT_FILES, name="out") as stage:
        results["summary"].to_csv(stage / "results.csv", index=False)
        results["classification"].to_csv(stage / "classification_runs.csv",
                                         index=False)
        results["novelty"].to_csv(stage / "novelty_runs.csv", index=False)
        (stage / "results.md").write_text(format_markdown(results),
                                          encoding="utf-8")
        figure = plot_figure2((X, y), error_types=error_types)
        try:
            figure.savefig(stage / "figure2.png", dpi=120)
        finally:
            import matplotlib.pyplot as plt

            plt.close(figure)
