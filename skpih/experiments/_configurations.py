"""The configurations of the paper's experiment (private)."""

import pandas as pd

from ..classification import (
    DBAPrototypeClassifier,
    DTWNeighborsClassifier,
    RBFWeightClassifier,
)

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
    ("mean-rbf", RBFWeightClassifier, {"averaging": "mean"}),
    ("dba-rbf", RBFWeightClassifier, {"averaging": "dba"}),
    ("mean-dtw", DBAPrototypeClassifier,
     {"averaging": "mean", "metric": "dtw_per_axis"}),
    ("dba-dtw", DBAPrototypeClassifier,
     {"averaging": "dba", "metric": "dtw_per_axis"}),
    ("dba-qdtw", DBAPrototypeClassifier,
     {"averaging": "dba", "metric": "qdtw"}),
    ("dba-dtw-k2", DBAPrototypeClassifier,
     {"averaging": "dba", "metric": "dtw_per_axis",
      "n_prototypes_per_class": 2}),
    ("dba-dtw-auto", DBAPrototypeClassifier,
     {"averaging": "dba", "metric": "dtw_per_axis",
      "n_prototypes_per_class": "auto"}),
    ("nn-dtw", DTWNeighborsClassifier,
     {"metric": "dtw_per_axis", "n_kernels": 25, "n_waypoints": 150}),
)

#: How the reports name each similarity measure (the ``similarity`` column
#: holds the classifier's ``metric``, or ``"rbf"``).
SIMILARITY_NAMES = {
    "rbf": "RBF weights (Eq. 1 + 2)",
    "dtw_per_axis": "per-axis DTW (Eq. 3)",
    "qdtw": "QDTW",
    "dtw": "dependent DTW",
}

#: The experiment's classifiers take the median-distance temperature: the
#: experiment reports predictions and novelty scores, which no temperature
#: changes, and its fits share their averages, so fitting ``"auto"`` (the
#: classifiers' default, about 5 % of a standalone DBA fit) would be a large
#: part of what is left of theirs.
_TEMPERATURE = "median"

DESCRIPTION_COLUMNS = [
    "configuration", "averaging", "similarity", "n_prototypes_per_class",
]


def default_configurations(**params):
    """Return the experiment's classifier configurations.

    Parameters
    ----------
    **params : dict
        Parameters set on every classifier that has them (for example
        ``n_waypoints``, ``n_kernels`` or ``averaging_params``); each must be
        a parameter of one classifier at least.

    Returns
    -------
    configurations : dict of str to estimator
        Unfitted classifiers by name: ``"mean-rbf"``, ``"dba-rbf"``
        (:class:`~skpih.classification.RBFWeightClassifier`, Eq. 1 + 2),
        ``"mean-dtw"``, ``"dba-dtw"`` (per-axis DTW, Eq. 3), ``"dba-qdtw"``
        (QDTW), ``"dba-dtw-k2"`` (two prototypes per error type) and
        ``"dba-dtw-auto"`` (the number of prototypes chosen per error type,
        ``n_prototypes_per_class="auto"``),
        :class:`~skpih.classification.DBAPrototypeClassifier`, and
        ``"nn-dtw"``, the nearest training correction under per-axis DTW
        (:class:`~skpih.classification.DTWNeighborsClassifier`).

    Examples
    --------
    >>> configurations = default_configurations(n_waypoints=50)
    >>> list(configurations)
    ['mean-rbf', 'dba-rbf', 'mean-dtw', 'dba-dtw', 'dba-qdtw', 'dba-dtw-k2',
     'dba-dtw-auto', 'nn-dtw']
    >>> configurations["dba-qdtw"].get_params()["metric"]
    'qdtw'
    """
    out, valid = {}, set()
    for name, cls, own in _CONFIGURATIONS:
        estimator = cls(**own)
        extra = {"temperature": _TEMPERATURE, **params}
        known = estimator.get_params()
        valid |= set(known)
        out[name] = estimator.set_params(**{k: v for k, v in extra.items()
                                            if k in known})
    unknown = [k for k in params if k not in valid]
    if unknown:
        classes = ", ".join(dict.fromkeys(c.__name__
                                          for _, c, _ in _CONFIGURATIONS))
        raise ValueError(
            f"Invalid parameter {unknown[0]!r} for estimator {classes}: it is "
            "a parameter of none of the configurations' classifiers. Valid "
            f"parameters are: {sorted(valid)!r}.")
    return out


def describe(name, estimator):
    """Return the description columns of one configuration (a neighbours
    classifier: averaging ``"none"``, its number of neighbours as
    ``"k=..."``)."""
    params = estimator.get_params()
    neighbours = "n_neighbors" in params
    return {
        "configuration": name,
        "averaging": "none" if neighbours else params.get("averaging"),
        "similarity": params.get("metric", "rbf"),
        "n_prototypes_per_class": (f"{params['n_neighbors']}-NN" if neighbours
                                   else params.get("n_prototypes_per_class")),
    }


def check_configurations(configurations, name="configurations"):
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


def check_results(results, columns, producer):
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
