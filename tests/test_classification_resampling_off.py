"""The classifiers with RBF resampling off (``n_kernels=None``,
``n_waypoints=None``).

References: tslearn's ``dtw_barycenter_averaging`` and ``dtw`` (a DBA
nearest-centroid classifier built from them), numpy's mean, never the
classifiers themselves.
"""

import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # tslearn warns about a missing h5py
    from tslearn.barycenters import dtw_barycenter_averaging
    from tslearn.metrics import dtw as tslearn_dtw
    from tslearn.utils import to_time_series_dataset

from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier

from _data import make_set, walk  # tests/ is on sys.path

OFF = dict(n_kernels=None, n_waypoints=None)


def _drifting_walks(seed, n_per_class=4, d=2):
    """Random walks of random lengths with a class-specific drift."""
    rng = np.random.default_rng(seed)
    X, y = [], []
    for label, drift in enumerate([(1.0, 0.0), (0.0, 1.0), (-1.0, -0.5)]):
        for _ in range(n_per_class):
            n = int(rng.integers(12, 30))
            X.append(0.3 * walk(rng, n, d) + np.outer(np.arange(n), drift[:d]))
            y.append(label)
    return X, np.array(y)


def _tslearn_nearest_centroid(X, y, max_iter):
    """Centroids by tslearn's DBA from tslearn's medoid, one per class."""
    centroids = []
    for label in np.unique(y):
        members = [x for x, c in zip(X, y) if c == label]
        sums = [sum(tslearn_dtw(m, x) ** 2 for x in members) for m in members]
        medoid = members[int(np.argmin(sums))]
        centroids.append(dtw_barycenter_averaging(
            to_time_series_dataset(members), init_barycenter=medoid,
            max_iter=max_iter, tol=0.0))
    return centroids


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_prototypes_and_predictions_are_tslearns_nearest_centroid(seed):
    X, y = _drifting_walks(seed)
    Xq, _ = _drifting_walks(seed + 100, n_per_class=3)
    clf = DBAPrototypeClassifier(metric="dtw",
                                 averaging_params={"max_iter": 8, "tol": 0.0},
                                 **OFF).fit(X, y)
    centroids = _tslearn_nearest_centroid(X, y, max_iter=8)
    # NaN padded at the end to the longest prototype (tslearn's convention)
    longest = max(len(c) for c in centroids)
    assert clf.prototypes_.shape == (3, longest, 2)
    for prototype, centroid in zip(clf.prototypes_, centroids):
        assert_allclose(prototype[:len(centroid)], centroid, rtol=1e-10,
                        atol=1e-10)
        assert np.isnan(prototype[len(centroid):]).all()
    # queries compared as given, not resampled
    expected = np.array([[tslearn_dtw(q, c) for c in centroids] for q in Xq])
    assert_allclose(clf.transform(Xq), expected, rtol=1e-10)
    assert_array_equal(clf.predict(Xq), np.argmin(expected, axis=1))


def test_mean_without_resampling_is_the_samplewise_mean():
    rng = np.random.default_rng(3)
    X = [walk(rng, 20, 3) for _ in range(6)]
    y = np.array([0, 0, 0, 1, 1, 1])
    clf = DBAPrototypeClassifier(averaging="mean", **OFF).fit(X, y)
    assert_allclose(clf.prototypes_[0], np.mean(X[:3], axis=0), rtol=1e-12)
    assert_allclose(clf.prototypes_[1], np.mean(X[3:], axis=0), rtol=1e-12)


def test_mean_without_resampling_names_two_trajectories_of_different_lengths():
    rng = np.random.default_rng(4)
    X = [walk(rng, n, 3) for n in (20, 20, 15, 15, 15, 17)]
    clf = DBAPrototypeClassifier(averaging="mean", **OFF)
    with pytest.raises(ValueError, match=r"\(class 1\).*X\[2\] has 15 "
                                         r"samples, X\[5\] has 17"):
        clf.fit(X, [0, 0, 1, 1, 1, 1])
    # one length within each class is enough
    clf.fit(X[:5], [0, 0, 1, 1, 1])
    assert clf.prototypes_.shape == (2, 20, 3)
    assert np.isnan(clf.prototypes_[1, 15:]).all()


@pytest.mark.parametrize("params", [dict(n_kernels=None),
                                    dict(n_waypoints=None)])
def test_resampling_is_off_for_both_parameters_or_neither(params):
    X, y = _drifting_walks(5)
    with pytest.raises(ValueError, match="turn RBF resampling off together"):
        DBAPrototypeClassifier(**params).fit(X, y)
    fitted = DBAPrototypeClassifier(n_kernels=6, n_waypoints=20).fit(X, y)
    with pytest.raises(ValueError, match="turn RBF resampling off together"):
        fitted.set_params(**params).predict(X)


@pytest.mark.parametrize("params", [OFF, dict(n_kernels=None)])
def test_rbf_weight_classifier_refuses_resampling_off(params):
    X, y = _drifting_walks(6)
    with pytest.raises(ValueError, match=r"RBFWeightClassifier compares the "
                       r"weights of n_kernels RBF kernels.*cannot turn "
                       r"resampling off.*DBAPrototypeClassifier\(n_kernels=None"):
        RBFWeightClassifier(**params).fit(X, y)


def test_poses_without_resampling():
    X, y = make_set(["line", "arc", "lift"], 3, seed=7, pose=True)
    clf = DBAPrototypeClassifier(metric="qdtw", **OFF).fit(X, y)
    lengths = [int(np.sum(~np.isnan(p[:, 0]))) for p in clf.prototypes_]
    assert set(lengths) <= {len(x) for x in X}  # each a medoid's length
    for p, n in zip(clf.prototypes_, lengths):
        assert_allclose(np.linalg.norm(p[:n, 3:], axis=1), 1.0, rtol=1e-12)
    assert_array_equal(clf.predict(X), y)


def test_several_prototypes_of_different_lengths():
    X, y = _drifting_walks(8, n_per_class=6)
    clf = DBAPrototypeClassifier(n_prototypes_per_class=2, random_state=0,
                                 **OFF).fit(X, y)
    assert clf.prototypes_.shape[0] == 6
    lengths = {int(np.sum(~np.isnan(p[:, 0]))) for p in clf.prototypes_}
    assert lengths <= {len(x) for x in X} and len(lengths) > 1
    assert clf.transform(X).shape == (len(X), 6)
    assert clf.score(X, y) == 1.0


@pytest.mark.parametrize("averaging", ["dba", "mean"])
def test_more_kernels_than_samples_interpolate_as_resampling_off(averaging):
    """With at least as many kernels as samples the RBF fit is exact at the
    samples: resampled to as many waypoints, equal-length demonstrations
    and queries come back as they are, and the classifier is the one
    without resampling."""
    rng = np.random.default_rng(9)
    X = [walk(rng, 24, 2) + np.outer(np.arange(24), d)
         for d in [(1, 0)] * 4 + [(0, 1)] * 4]
    y = np.repeat([0, 1], 4)
    Xq = [walk(rng, 24, 2) + np.outer(np.arange(24), d) for d in [(1, 0), (0, 1)]]
    off = DBAPrototypeClassifier(averaging=averaging, metric="dtw", **OFF).fit(X, y)
    for n_kernels in (24, 60, 300):
        many = DBAPrototypeClassifier(averaging=averaging, metric="dtw",
                                      n_kernels=n_kernels, n_waypoints=24).fit(X, y)
        assert_allclose(many.prototypes_, off.prototypes_, rtol=1e-6, atol=1e-6)
        assert_allclose(many.transform(Xq), off.transform(Xq), rtol=1e-6)
        assert_array_equal(many.predict(Xq), off.predict(Xq))


def test_partial_fit_of_the_mean_checks_the_lengths_of_every_call():
    rng = np.random.default_rng(10)
    clf = DBAPrototypeClassifier(averaging="mean", **OFF)
    clf.partial_fit([walk(rng, 20, 2), walk(rng, 20, 2), walk(rng, 15, 2)],
                    [0, 0, 1])
    before = clf.prototypes_.copy()
    with pytest.raises(ValueError, match=r"\(class 0, the demonstrations of "
                       r"every call in order\).*trajectory 0 has 20 samples, "
                       r"trajectory 2 has 15"):
        clf.partial_fit([walk(rng, 15, 2)], [0])
    assert_array_equal(clf.prototypes_, before)  # nothing stored
    clf.partial_fit([walk(rng, 15, 2)], [1])  # a class of one length
    assert clf.prototypes_.shape == (2, 20, 2)


def test_timed_prototypes_and_prefixes_without_resampling():
    X, y = _drifting_walks(11)
    clf = DBAPrototypeClassifier(metric="dtw", sampling_rate=10.0, **OFF).fit(X, y)
    for prototype, times in zip(clf.prototypes_, clf.prototype_times_):
        n = int(np.sum(~np.isnan(prototype[:, 0])))
        assert times.shape == (n,) and np.all(np.diff(times) > 0)
    # complete corrections as prefixes: on these well separated classes,
    # the classes predict gives
    assert_array_equal(clf.predict_prefix(X), clf.predict(X))
