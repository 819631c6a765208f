"""GridSearchCV over a classifier under joblib's thread and process backends
and on a dask cluster gives the serial results."""

import contextlib

import joblib
import numpy as np
import pytest
from sklearn.model_selection import GridSearchCV, StratifiedKFold

from skpih import DBAPrototypeClassifier, RBFWeightClassifier

# the folds hold 4 demonstrations of a type: few scores to calibrate on
pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.CalibrationWarning")


def _data(seed=0):
    rng = np.random.default_rng(seed)
    X, y = [], []
    for label, shape in enumerate((np.sin, np.cos, np.tanh)):
        for _ in range(6):
            n = int(rng.integers(25, 40))
            s = np.linspace(0.0, 1.0, n)
            base = np.stack([shape(3 * s), s, 0.5 * s], axis=1)
            X.append(base + 0.05 * rng.normal(size=base.shape))
            y.append(label)
    return X, np.array(y)


def _search(estimator):
    return GridSearchCV(
        estimator,
        {"n_kernels": [4, 8], "novelty_threshold": [None, "auto"]},
        cv=StratifiedKFold(3, shuffle=True, random_state=0),
        n_jobs=2,
    )


@contextlib.contextmanager
def _backend(name):
    if name != "dask":
        with joblib.parallel_backend(name):
            yield
        return
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2,
                                  processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster), joblib.parallel_backend("dask"):
        yield


@pytest.mark.parametrize("backend", ["threading", "loky", "dask"])
def test_grid_search_under_a_backend_equals_serial(backend):
    X, y = _data()
    few = {"max_iter": 5}
    estimators = [
        DBAPrototypeClassifier(n_waypoints=20, averaging_params=few,
                               random_state=0),
        RBFWeightClassifier(n_waypoints=20, averaging_params=few,
                            random_state=0),
    ]
    serial = [_search(e).set_params(n_jobs=None).fit(X, y) for e in estimators]
    with _backend(backend):
        parallel = [_search(e).fit(X, y) for e in estimators]
    for s, d in zip(serial, parallel):
        np.testing.assert_array_equal(
            s.cv_results_["mean_test_score"], d.cv_results_["mean_test_score"])
        assert s.best_params_ == d.best_params_
        np.testing.assert_array_equal(
            s.best_estimator_.prototypes_, d.best_estimator_.prototypes_)
        np.testing.assert_array_equal(
            s.best_estimator_.predict(X), d.best_estimator_.predict(X))
