"""The experiment and a grid search on a dask cluster of worker processes
give the tables of a local run."""

import joblib
import numpy as np
import pandas as pd
import pytest
from dask import distributed
from sklearn.model_selection import GridSearchCV

from skpih import DBAPrototypeClassifier
from skpih.datasets import make_peg_in_hole
from skpih.experiments import default_configurations, reproduce

# a few training corrections per type: the conformal thresholds cannot reach
# the default novelty_alpha, and say so
pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.CalibrationWarning")

TYPES = ["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
         "x+10_y0_rx0_ry0_rz0"]


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(processes=True, n_workers=2,
                                  threads_per_worker=1,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        yield client


def _small():
    data = make_peg_in_hole(n_corrections=5, error_types=TYPES,
                            random_state=3)
    configurations = {
        name: estimator for name, estimator in default_configurations(
            n_kernels=8, n_waypoints=30,
            averaging_params={"max_iter": 3}).items()
        if name in ("mean-rbf", "dba-dtw", "dba-dtw-k2")}
    return data, configurations


@pytest.mark.timeout(600)
def test_reproduce_on_a_cluster_equals_the_local_run(client):
    data, configurations = _small()
    kwargs = dict(n_repeats=3, train_size=3, configurations=configurations,
                  progress=False)
    local = reproduce(data, n_jobs=1, **kwargs)
    with joblib.parallel_config(backend="dask"):
        remote = reproduce(data, **kwargs)
    for key in ("classification", "novelty", "early", "summary"):
        pd.testing.assert_frame_equal(remote[key], local[key])


@pytest.mark.timeout(600)
def test_grid_search_on_a_cluster_equals_the_local_search(client):
    data, _ = _small()
    grid = {"averaging": ["mean", "dba"],
            "metric_params": [None, {"window": 0.2}]}
    search = GridSearchCV(DBAPrototypeClassifier(
        n_kernels=8, n_waypoints=30, averaging_params={"max_iter": 3}),
        grid, cv=3)
    local = search.fit(data.data, data.target).cv_results_
    with joblib.parallel_config(backend="dask"):
        remote = GridSearchCV(search.estimator, grid, cv=3, n_jobs=-1).fit(
            data.data, data.target).cv_results_
    for key in local:
        if key.endswith("_time"):
            continue
        np.testing.assert_array_equal(np.asarray(remote[key]),
                                      np.asarray(local[key]))
