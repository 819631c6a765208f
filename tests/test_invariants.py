"""Invariants of every public function and estimator on random valid data.

Random trajectory sets (tests/_data.py: 1 to 500 samples, lengths
varying within a set, 1/3/7/12 channels, magnitudes 1e-9 to 1e6, constant
and duplicated trajectories, quaternions of random norms and signs) go
through every public function and estimator. The invariants:

* nothing raises but the documented ``ValueError`` / ``TypeError``;
* outputs are finite, distances non-negative, symmetric, zero on the
  diagonal;
* results do not change with NaN end padding (bit for bit: padding is
  stripped before anything is computed) nor with the signs of quaternions
  (``q`` and ``-q`` are one rotation);
* predictions do not depend on the order of the training samples.

Reference values come from other public functions or from the definitions
(band, path cost), never from the function under test itself.
"""


import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal

from _data import band, flip_signs, nan_padded, trajectory_sets, windows
from skpih._utils.params import check_window
from skpih._utils.validation import check_trajectory
from skpih.barycenters import dba, mean_trajectory
from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.metrics import (
    cdist_dtw,
    dtw,
    dtw_path,
    dtw_per_axis,
    lb_keogh,
    nearest_prototypes,
    qdtw,
)
from skpih.metrics.rbf_weight import cdist_rbf_weight, rbf_weight_distance
from skpih.rbf import rbf_decode, rbf_encode

pytestmark = [
    # the documented fallback of arc length on motionless trajectories
    pytest.mark.filterwarnings("ignore:The trajectory has zero:UserWarning"),
    # random sets: positions of poses up to 1e6 m, and short trajectories of
    # 12 channels, which the converter flags
    pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning"),
    pytest.mark.filterwarnings("ignore::skpih.exceptions.AxisOrderWarning"),
]

PAIR_FUNCTIONS = {
    "dtw": lambda a, b, layout, **kw: dtw(a, b, **kw),
    "dtw_per_axis": dtw_per_axis,
    "qdtw": lambda a, b, layout, **kw: qdtw(a, b, **kw),
}


def _layout(X):
    """The quaternions of trajectory_sets have random norms: layout="auto"
    reads them as generic channels, so 7 channels are declared poses."""
    return "pose" if X[0].shape[1] == 7 else "auto"


def _metrics(X):
    return ["dtw", "dtw_per_axis"] + (["qdtw"] if X[0].shape[1] == 7 else [])


def _raw(t):
    """A trajectory as float64 ``(n, d)`` with the padding stripped, unprocessed."""
    return check_trajectory(t, layout="generic")[0]


def _scale(X):
    return max(1.0, max(float(np.abs(t[:, :3]).max()) for t in X))


# --------------------------------------------------------------------------
# the DTW family
# --------------------------------------------------------------------------


def _check_path(path, distance, a, b, window):
    """Path from corner to corner, unit steps, inside the band, right cost."""
    a, b = _raw(a), _raw(b)
    n, m = len(a), len(b)
    path = np.asarray(path)
    assert tuple(path[0]) == (0, 0) and tuple(path[-1]) == (n - 1, m - 1)
    steps = np.diff(path, axis=0)
    assert set(map(tuple, steps)) <= {(1, 0), (0, 1), (1, 1)}
    radius = check_window(window, n, m)
    if radius >= 0:  # tslearn's Sakoe-Chiba band, written out
        offset = path[:, 1] - path[:, 0]
        low, high = (-radius, m - n + radius) if n <= m else (
            -(n - m) - radius, radius)
        assert (offset >= low).all() and (offset <= high).all()
    cost = sum(float(((a[i] - b[j]) ** 2).sum()) for i, j in path)
    assert distance**2 == pytest.approx(cost, rel=1e-9, abs=1e-300)


@settings(max_examples=40, deadline=None)
@given(trajectory_sets(max_size=4), windows(), st.integers(0, 2**32 - 1))
def test_dtw_family_on_random_sets(X, window, seed):
    flipped = flip_signs(X, seed)
    padded = nan_padded(X)
    layout = _layout(X)
    for metric in _metrics(X):
        D = cdist_dtw(X, metric=metric, **band(window), layout=layout)
        assert D.shape == (len(X), len(X))
        assert np.isfinite(D).all() and (D >= 0).all()
        assert_array_equal(D, D.T)
        assert_array_equal(np.diag(D), 0.0)
        assert_array_equal(cdist_dtw(padded, metric=metric, **band(window),
                                     layout=layout), D)
        full = cdist_dtw(X, X, metric=metric, **band(window), layout=layout)
        assert_allclose(full, D, rtol=1e-12, atol=0)
        function = PAIR_FUNCTIONS[metric]
        for i, a in enumerate(X):
            for j, b in enumerate(X):
                assert function(a, b, **band(window), layout=layout) == full[i, j]
        if metric != "dtw":  # raw dtw compares quaternion components as numbers
            assert_allclose(cdist_dtw(flipped, metric=metric, **band(window),
                                      layout=layout), D, rtol=1e-12, atol=0)

        # nearest prototype: pruning changes nothing, ties go to the lowest index
        indices, distances = nearest_prototypes(X, X, metric=metric,
                                                **band(window), layout=layout)
        exhaustive = nearest_prototypes(X, X, metric=metric, **band(window),
                                        prune=False, layout=layout)
        assert_array_equal(indices, exhaustive[0])
        assert_array_equal(distances, exhaustive[1])
        assert_array_equal(indices, np.argmin(full, axis=1))
        assert_array_equal(distances, full.min(axis=1))
        assert_array_equal(distances, 0.0)


@settings(max_examples=40, deadline=None)
@given(trajectory_sets(min_size=2, max_size=2), windows())
def test_dtw_path_and_lb_keogh_on_random_pairs(X, window):
    a, b = X
    for first, second in ((a, b), (b, a), (a, a)):
        path, distance = dtw_path(first, second, **band(window))
        assert np.isfinite(distance) and distance >= 0
        assert distance == pytest.approx(dtw(first, second, **band(window)),
                                         rel=1e-12, abs=0)
        _check_path(path, distance, first, second, window)
        bound = lb_keogh(first, second, **band(window))
        assert 0 <= bound <= dtw(first, second, **band(window))
    assert dtw_path(a, a, **band(window))[1] == 0.0


# --------------------------------------------------------------------------
# RBF encoding and the RBF-weight distance
# --------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(
    trajectory_sets(min_size=2, max_size=2),
    st.sampled_from([1, 2, 3, 7, 25, 60]),
    st.sampled_from([1, 2, 17]),
    st.sampled_from(["time", "arc_length"]),
    st.integers(0, 2**32 - 1),
)
def test_rbf_encoding_on_random_trajectories(X, n_kernels, n_waypoints,
                                             parametrization, seed):
    a, b = X
    pose = a.shape[1] == 7
    layout = _layout(X)
    weights = rbf_encode(a, n_kernels=n_kernels, parametrization=parametrization,
                         layout=layout)
    assert weights.shape == (n_kernels, a.shape[1]) and np.isfinite(weights).all()
    assert_array_equal(
        rbf_encode(nan_padded([a])[0], n_kernels=n_kernels,
                   parametrization=parametrization, layout=layout), weights)
    path = rbf_decode(weights, n_waypoints=n_waypoints)
    assert path.shape == (n_waypoints, a.shape[1]) and np.isfinite(path).all()
    if pose:
        assert_allclose(np.linalg.norm(path[:, 3:], axis=1), 1.0, rtol=1e-12)
        # a flip of signs flips the weights of all kernels at once, or none
        flipped = rbf_encode(flip_signs([a], seed)[0], n_kernels=n_kernels,
                             parametrization=parametrization, layout=layout)
        assert_array_equal(flipped[:, :3], weights[:, :3])
        sign = np.sign(np.sum(flipped[:, 3:] * weights[:, 3:]))
        assert_allclose(flipped[:, 3:], sign * weights[:, 3:], rtol=1e-9,
                        atol=1e-12 * np.abs(weights[:, 3:]).max())

    wb = rbf_encode(b, n_kernels=n_kernels, parametrization=parametrization,
                    layout=layout)
    distance = rbf_weight_distance(weights, wb)
    assert np.isfinite(distance) and distance >= 0
    assert distance == pytest.approx(rbf_weight_distance(wb, weights), rel=1e-12)
    assert rbf_weight_distance(weights, weights) == 0.0
    matrix = cdist_rbf_weight([weights, wb])
    assert_allclose(matrix, [[0.0, distance], [distance, 0.0]], rtol=1e-12)
    if pose:
        wf = rbf_encode(flip_signs([b], seed)[0], n_kernels=n_kernels,
                        parametrization=parametrization, layout=layout)
        assert rbf_weight_distance(weights, wf) == pytest.approx(distance,
                                                                rel=1e-9)


# --------------------------------------------------------------------------
# barycenters
# --------------------------------------------------------------------------


def _check_average(average, X, n_waypoints):
    assert average.shape == (n_waypoints, X[0].shape[1])
    assert np.isfinite(average).all()
    if X[0].shape[1] == 7:
        assert_allclose(np.linalg.norm(average[:, 3:], axis=1), 1.0, rtol=1e-12)


@settings(max_examples=30, deadline=None)
@given(trajectory_sets(max_size=4), windows(), st.integers(0, 2**32 - 1))
def test_barycenters_on_random_sets(X, window, seed):
    pose = X[0].shape[1] == 7
    atol = 1e-9 * _scale(X)
    params = dict(n_kernels=5, n_waypoints=9, layout=_layout(X))
    averages = {"mean": lambda Z: mean_trajectory(Z, **params)}
    for orientation in ("markley", "qdtw") if pose else ("markley",):
        averages[orientation] = lambda Z, o=orientation: dba(
            Z, max_iter=4, **band(window), orientation=o, **params)
    flipped = flip_signs(X, seed)
    padded = nan_padded(X)
    for name, average in averages.items():
        result = average(X)
        _check_average(result, X, 9)
        assert_array_equal(average(padded), result)
        assert_allclose(average(flipped), result, rtol=1e-9, atol=atol)


@settings(max_examples=30, deadline=None)
@given(trajectory_sets(min_size=2, max_size=5, kinds=("walk", "smooth")),
       st.integers(0, 2**32 - 1))
def test_dba_does_not_depend_on_the_order_of_the_trajectories(X, seed):
    order = np.random.default_rng(seed).permutation(len(X))
    params = dict(max_iter=5, n_kernels=5, n_waypoints=9, layout=_layout(X))
    assert_allclose(dba([X[i] for i in order], **params), dba(X, **params),
                    rtol=1e-7, atol=1e-7 * _scale(X))


# --------------------------------------------------------------------------
# classifiers
# --------------------------------------------------------------------------


@st.composite
def labelled_sets(draw):
    """A random set with labels: two or three classes, or one with novelty."""
    X = draw(trajectory_sets(min_size=2, max_size=6))
    n_classes = draw(st.integers(1, min(3, len(X))))
    y = list(range(n_classes)) + draw(
        st.lists(st.integers(0, n_classes - 1), min_size=len(X) - n_classes,
                 max_size=len(X) - n_classes))
    y = np.array(draw(st.permutations(y)))
    return X, y


@st.composite
def classifiers(draw, n_classes, pose):
    Classifier = draw(st.sampled_from([DBAPrototypeClassifier,
                                       RBFWeightClassifier]))
    params = dict(
        averaging=draw(st.sampled_from(["dba", "mean"])),
        n_kernels=draw(st.sampled_from([1, 3, 6])),
        n_waypoints=draw(st.sampled_from([1, 4, 9])),
        metric_params=band(draw(st.sampled_from([None, 0, 2, 0.5]))),
        averaging_params={"max_iter": 3},
    )
    if pose:
        params["averaging_params"]["orientation"] = draw(
            st.sampled_from(["markley", "qdtw"]))
        params["layout"] = "pose"  # quaternions of random norms
    if Classifier is DBAPrototypeClassifier:
        params["metric"] = draw(st.sampled_from(
            ["dtw_per_axis", "dtw", "qdtw"] if pose else ["dtw_per_axis", "dtw"]))
    choices = ["auto", 0.5] + ([None] if n_classes > 1 else [])
    params["novelty_threshold"] = draw(st.sampled_from(choices))
    params["novelty_score"] = draw(st.sampled_from(["neighbors", "prototype"]))
    return Classifier(**params)


def _fit(clf, X, y):
    """Fit, or check the one documented refusal of ``"auto"``: no
    leave-one-out score (``"prototype"``: no class of two demonstrations;
    ``"neighbors"``, whose scores go to the nearest other demonstration of
    any class: a single demonstration)."""
    single = all(np.sum(y == c) == 1 for c in np.unique(y))
    if clf.novelty_threshold == "auto" and (
            len(y) == 1 or single and clf.novelty_score == "prototype"):
        with pytest.raises(ValueError, match="needs a class with two or more"):
            clf.fit(X, y)
        return False
    clf.fit(X, y)
    return True


def _check_outputs(clf, Q):
    n = len(Q)
    distances = clf.transform(Q)
    assert distances.shape == (n, len(clf.prototypes_))
    assert np.isfinite(distances).all() and (distances >= 0).all()
    scores = clf.decision_function(Q)
    assert np.isfinite(scores).all()
    proba = clf.predict_proba(Q)
    assert proba.shape == (n, len(clf.classes_)) and np.isfinite(proba).all()
    assert_allclose(proba.sum(axis=1), 1.0)
    samples = clf.score_samples(Q)
    assert np.isfinite(samples).all() and (samples <= 0).all()
    # the nearest prototypes: those at the smallest distance (the search
    # compares accumulated costs, and two costs one unit in the last place
    # apart can have the same square root: either class is the nearest)
    at_minimum = distances == distances.min(axis=1, keepdims=True)
    nearest = [set(clf.prototype_labels_[row].tolist()) for row in at_minimum]
    if clf.novelty_threshold is None or clf.novelty_score == "prototype":
        raw = distances.min(axis=1)
        raw = np.where(raw <= clf._rounding, 0.0, raw)  # documented rounding
        for i, classes in enumerate(nearest):
            scales = [1.0] if clf.novelty_threshold != "auto" else [
                clf.novelty_scales_[np.searchsorted(clf.classes_, c)]
                for c in classes]
            assert any(np.isclose(samples[i], -raw[i] / scale, rtol=1e-12,
                                  atol=0.0) for scale in scales)
    labels = clf.predict(Q)
    allowed = list(clf.classes_) + ([clf.novelty_label_]
                                    if clf.novelty_threshold is not None else [])
    assert set(labels.tolist()) <= set(allowed)
    known = labels != clf.novelty_label_ if clf.novelty_threshold is not None \
        else np.ones(n, bool)
    for i in np.flatnonzero(known):
        assert labels[i] in nearest[i]
    if clf.novelty_threshold == "auto":
        p = clf.novelty_pvalues(Q)
        assert_array_equal(p <= clf.novelty_alpha_, ~known)
    return distances, labels


def _near_tie(distances, clf):
    """Queries whose two nearest classes are within rounding of each other."""
    per_class = np.stack([distances[:, clf.prototype_labels_ == c].min(axis=1)
                          for c in clf.classes_], axis=1)
    if per_class.shape[1] < 2:
        return np.zeros(len(distances), bool)
    two = np.sort(per_class, axis=1)[:, :2]
    return two[:, 1] - two[:, 0] <= 1e-7 * (1.0 + two[:, 1])


@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
@settings(max_examples=30, deadline=None)
@given(st.data())
def test_classifiers_on_random_sets(data):
    X, y = data.draw(labelled_sets())
    pose = X[0].shape[1] == 7
    clf = data.draw(classifiers(np.unique(y).size, pose))
    if not _fit(clf, X, y):
        return
    Q = data.draw(trajectory_sets(max_size=3, channels=(X[0].shape[1],)))
    distances, labels = _check_outputs(clf, Q)

    # NaN padding, of the queries and of the training set: bit-identical
    assert_array_equal(clf.transform(nan_padded(Q)), distances)
    padded = type(clf)(**clf.get_params()).fit(nan_padded(X), y)
    assert_array_equal(padded.prototypes_, clf.prototypes_)

    # quaternion signs of the queries and of the training set
    seed = data.draw(st.integers(0, 2**32 - 1))
    atol = 1e-9 * _scale(X + Q)
    assert_allclose(clf.transform(flip_signs(Q, seed)), distances, rtol=1e-9,
                    atol=atol)
    refit = type(clf)(**clf.get_params()).fit(flip_signs(X, seed), y)
    assert_allclose(refit.transform(Q), distances, rtol=1e-9, atol=atol)

    # order of the training samples
    order = data.draw(st.permutations(range(len(X))))
    permuted = type(clf)(**clf.get_params()).fit([X[i] for i in order],
                                                 y[list(order)])
    tie = _near_tie(distances, clf)
    assert_array_equal(permuted.predict(Q)[~tie], labels[~tie])
