"""Determinism under a fixed ``random_state``.

Two fits with the same ``random_state`` - and a fit with ``n_jobs=2`` -
give bit-identical prototypes, thresholds and outputs, for both classifiers,
on poses with several prototypes per class and the orientation options;
``dba(init="random")`` and ``dtw_kmeans`` likewise. The global NumPy random
state neither influences a seeded fit nor is consumed by it, a class's
prototypes do not depend on the other classes, and a fresh interpreter with
another hash seed fits the same prototypes.

Already covered elsewhere (not repeated): positions with
``n_prototypes_per_class=2`` and ``n_jobs=2`` (test_classification.py),
``dba(init="random")`` twice with an int seed (test_barycenters.py),
``dtw_kmeans`` twice with one seed (test_clustering.py), the simulator's
same seed / fresh process (test_datasets_simulator.py), experiments
(test_experiments.py).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_array_equal
from scipy.spatial.transform import Rotation

from skpih.barycenters import dba
from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.clustering import dtw_kmeans

ROOT = Path(__file__).resolve().parents[1]
FAST = dict(n_kernels=6, n_waypoints=16, averaging_params={"max_iter": 3})
CLASSIFIERS = [DBAPrototypeClassifier, RBFWeightClassifier]
AXES = {"a": [0, 0, 1], "b": [1, 0, 0], "c": [0, 1, 1]}


def pose_set(n_per_class=5, seed=0, labels=("a", "b", "c")):
    """Two-mode pose demonstrations per class, random quaternion signs."""
    rng = np.random.default_rng(seed)
    X, y = [], []
    for k, label in enumerate(labels):
        axis = np.asarray(AXES[label], float) / np.linalg.norm(AXES[label])
        for i in range(n_per_class):
            n = int(rng.integers(15, 25))
            s = np.linspace(0.0, 1.0, n)[:, None]
            bend = 0.4 if i % 2 else -0.4  # two modes per class
            pos = np.hstack([s, bend * s ** 2, k * s]) + 0.02 * rng.normal(size=(n, 3))
            q = Rotation.from_rotvec(0.7 * s * axis).as_quat(scalar_first=True)
            X.append(np.hstack([pos, q * rng.choice([-1.0, 1.0])]))
            y.append(label)
    return X, np.asarray(y)


def _fitted_arrays(clf, Xt):
    """Every array a fit determines, and the outputs on the queries ``Xt``."""
    arrays = {
        "prototypes_": clf.prototypes_,
        "prototype_labels_": clf.prototype_labels_,
        "transform": clf.transform(Xt),
        "predict_proba": clf.predict_proba(Xt),
        "predict": clf.predict(Xt),
    }
    if getattr(clf, "thresholds_", None) is not None:
        arrays["thresholds_"] = clf.thresholds_
    return arrays


def _assert_identical(a, b):
    assert a.keys() == b.keys()
    for key in a:
        assert_array_equal(a[key], b[key], err_msg=key, strict=True)


QDTW_AVERAGING = {"averaging_params": {"max_iter": 3, "orientation": "qdtw"}}
CONFIGURATIONS = [
    pytest.param(DBAPrototypeClassifier, {}, id="dba-per-axis"),
    pytest.param(DBAPrototypeClassifier, {"metric": "qdtw", **QDTW_AVERAGING},
                 id="dba-qdtw"),
    pytest.param(DBAPrototypeClassifier,
                 {"metric": "dtw", "metric_params": {"window": 0.3},
                  "novelty_threshold": "auto"},
                 id="dba-dtw-window-novelty"),
    pytest.param(DBAPrototypeClassifier, {"averaging": "mean"}, id="dba-mean"),
    pytest.param(RBFWeightClassifier, {}, id="rbf"),
    pytest.param(RBFWeightClassifier,
                 {"averaging": "dba", **QDTW_AVERAGING,
                  "novelty_threshold": "auto"},
                 id="rbf-dba-qdtw-novelty"),
]


@pytest.fixture(scope="module")
def poses():
    X, y = pose_set(seed=0)
    Xt, _ = pose_set(n_per_class=2, seed=1)
    return X, y, Xt


@pytest.mark.parametrize("Classifier, params", CONFIGURATIONS)
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_two_fits_and_two_threads_are_bit_identical(Classifier, params, poses):
    X, y, Xt = poses
    params = dict(dict(n_prototypes_per_class=2, random_state=11, **FAST),
                  **params)
    first = _fitted_arrays(Classifier(**params).fit(X, y), Xt)
    second = _fitted_arrays(Classifier(**params).fit(X, y), Xt)
    _assert_identical(first, second)
    if Classifier is DBAPrototypeClassifier:  # the one with threads
        threaded = _fitted_arrays(Classifier(n_jobs=2, **params).fit(X, y), Xt)
        _assert_identical(first, threaded)
    assert first["prototypes_"].shape == (6, FAST["n_waypoints"], 7)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_global_numpy_random_state_is_neither_used_nor_consumed(Classifier, poses):
    X, y, Xt = poses
    params = dict(n_prototypes_per_class=2, random_state=3, **FAST)
    np.random.seed(0)
    first = _fitted_arrays(Classifier(**params).fit(X, y), Xt)
    np.random.seed(1)
    state = np.random.get_state()
    second = _fitted_arrays(Classifier(**params).fit(X, y), Xt)
    after = np.random.get_state()
    _assert_identical(first, second)
    assert after[0] == state[0]
    assert_array_equal(after[1], state[1])
    assert after[2:] == state[2:]


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_random_state_instances_seeded_alike_fit_alike(Classifier, poses):
    X, y, Xt = poses
    params = dict(n_prototypes_per_class=2, **FAST)
    first = Classifier(random_state=np.random.RandomState(8), **params).fit(X, y)
    second = Classifier(random_state=np.random.RandomState(8), **params).fit(X, y)
    _assert_identical(_fitted_arrays(first, Xt), _fitted_arrays(second, Xt))


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_a_class_does_not_depend_on_the_other_classes(Classifier, poses):
    # a class's randomness is seeded by its label, not by its position
    X, y, _ = poses
    params = dict(n_prototypes_per_class=2, random_state=5, **FAST)
    full = Classifier(**params).fit(X, y)
    keep = y != "a"  # drop the first class: the others move up one position
    part = Classifier(**params).fit([x for x, k in zip(X, keep) if k], y[keep])
    for label in ("b", "c"):
        assert_array_equal(full.prototypes_[full.prototype_labels_ == label],
                           part.prototypes_[part.prototype_labels_ == label],
                           strict=True)


@pytest.mark.parametrize("orientation", ["markley", "qdtw"])
def test_dba_random_init_with_random_state_instances(orientation, poses):
    X = poses[0][:5]
    params = dict(init="random", orientation=orientation, max_iter=3, n_kernels=6,
                  n_waypoints=16)
    first = dba(X, random_state=np.random.RandomState(2), **params)
    second = dba(X, random_state=np.random.RandomState(2), **params)
    assert_array_equal(first, second, strict=True)
    # the seed is used: other seeds start from other trajectories
    others = [dba(X, random_state=seed, **params) for seed in range(6)]
    assert len({o.tobytes() for o in others}) > 1


def test_dtw_kmeans_threads_equal_serial(poses):
    X = poses[0]
    params = dict(n_init=2, random_state=4, max_iter=3, max_iter_barycenter=3,
                  n_kernels=6, n_waypoints=16)
    serial = dtw_kmeans(X, 3, **params)
    threaded = dtw_kmeans(X, 3, n_jobs=2, **params)
    assert_array_equal(serial[0], threaded[0], strict=True)
    assert_array_equal(serial[1], threaded[1], strict=True)


FRESH_FIT = """
import json, sys
import numpy as np
sys.path.insert(0, {tests!r})
from test_determinism import FAST, pose_set
from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
X, y = pose_set(seed=0)
out = {{}}
for cls in (DBAPrototypeClassifier, RBFWeightClassifier):
    clf = cls(n_prototypes_per_class=2, random_state=13, **FAST).fit(X, y)
    out[cls.__name__] = [clf.prototypes_.tobytes().hex(),
                         clf.prototype_labels_.tolist()]
print(json.dumps(out))
"""


def test_a_fresh_process_with_another_hash_seed_fits_the_same_prototypes(poses):
    X, y, _ = poses
    env = dict(os.environ, PYTHONHASHSEED="12345",
               PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    script = FRESH_FIT.format(tests=str(ROOT / "tests"))
    result = subprocess.run([sys.executable, "-c", script], env=env, cwd=ROOT,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    fresh = json.loads(result.stdout.strip().splitlines()[-1])
    for cls in CLASSIFIERS:
        clf = cls(n_prototypes_per_class=2, random_state=13, **FAST).fit(X, y)
        prototypes, labels = fresh[cls.__name__]
        assert labels == clf.prototype_labels_.tolist()
        assert prototypes == clf.prototypes_.tobytes().hex()
