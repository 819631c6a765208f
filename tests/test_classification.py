"""Behaviour of the prototype classifiers: prototypes, distances, predictions,
incremental learning, parameters, persistence, random valid data.

Reference values come from the public building blocks (rbf_encode/decode,
dba, mean_trajectory), from a plain DTW dynamic programme or from closed
forms written here (paper Eq. 1 + 2), never from the classifiers themselves.
"""

import pickle
import re
import subprocess
import sys
import warnings
from pathlib import Path

import joblib
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal
from scipy.spatial.transform import Rotation
from scipy.special import softmax
from sklearn.exceptions import NotFittedError

import skpih
import skpih._core.averaging as averaging_module
from skpih.barycenters import dba, mean_trajectory
from skpih.classification import (
    DBAPrototypeClassifier,
    InconsistentVersionWarning,
    RBFWeightClassifier,
)
from skpih.metrics import cdist_dtw
from skpih.rbf import rbf_decode, rbf_encode

import _oracles as oracle  # tests/ is on sys.path
from _data import CLASSIFIERS, FAST, SHAPES, fast, make_set, resampled


@pytest.fixture(scope="module")
def data():
    X, y = make_set(["line", "arc", "lift"], 5, seed=0)
    Xt, yt = make_set(["line", "arc", "lift"], 3, seed=1)
    return X, y, Xt, yt


@pytest.fixture(scope="module")
def pose_data():
    X, y = make_set(["line", "arc", "lift"], 4, seed=2, pose=True)
    Xt, yt = make_set(["line", "arc", "lift"], 3, seed=3, pose=True)
    return X, y, Xt, yt


# --------------------------------------------------------------------------
# accuracy, fitted attributes, wiring to the building blocks
# --------------------------------------------------------------------------


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("averaging", ["dba", "mean"])
def test_separated_classes_are_recognised(Classifier, averaging, data, pose_data):
    for X, y, Xt, yt in (data, pose_data):
        clf = Classifier(averaging=averaging, **FAST).fit(X, y)
        assert clf.score(Xt, yt) == 1.0
        assert clf.score(X, y) == 1.0


@pytest.mark.parametrize("metric", ["dtw", "dtw_per_axis", "qdtw"])
def test_dba_classifier_metrics_on_poses(metric, pose_data):
    X, y, Xt, yt = pose_data
    clf = DBAPrototypeClassifier(metric=metric, **FAST).fit(X, y)
    assert clf.score(Xt, yt) == 1.0


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_fitted_attributes(Classifier, pose_data):
    X, y, _, _ = pose_data
    clf = Classifier(**FAST).fit(X, y)
    assert_array_equal(clf.classes_, np.unique(y))
    assert clf.prototypes_.shape == (3, 30, 7)
    assert_array_equal(clf.prototype_labels_, clf.classes_)
    assert clf.n_channels_in_ == 7
    assert clf.layout_ == "pose"
    assert not hasattr(clf, "n_features_in_")  # no meaning for poses
    assert not hasattr(clf, "thresholds_")
    assert_allclose(np.linalg.norm(clf.prototypes_[..., 3:], axis=-1), 1.0)
    if Classifier is RBFWeightClassifier:
        assert clf.prototype_weights_.shape == (3, 8, 7)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_prototypes_are_the_class_averages(Classifier, pose_data):
    X, y, _, _ = pose_data
    for averaging in ("dba", "mean"):
        clf = Classifier(averaging=averaging, **FAST).fit(X, y)
        for label, prototype in zip(clf.prototype_labels_, clf.prototypes_):
            members = [t for t, lab in zip(X, y) if lab == label]
            if averaging == "dba":
                expected = dba(members, max_iter=5, n_kernels=8, n_waypoints=30)
            else:
                expected = mean_trajectory(members, n_kernels=8, n_waypoints=30)
            assert_allclose(prototype, expected, atol=1e-12)


def test_dba_classifier_distance_is_per_axis_dtw_of_resampled_paths(data):
    X, y, Xt, _ = data
    clf = DBAPrototypeClassifier(**FAST).fit(X, y)
    D = clf.transform(Xt)
    expected = np.array([
        [oracle.dtw_per_axis(resampled(q, 8, 30), p) for p in clf.prototypes_] for q in Xt
    ])
    assert_allclose(D, expected, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("orientation_weight", [1.0, 0.25])
def test_rbf_classifier_distance_is_paper_eq1_plus_eq2(orientation_weight, pose_data):
    X, y, Xt, _ = pose_data
    clf = RBFWeightClassifier(
        metric_params={"orientation_weight": orientation_weight}, **FAST)
    clf.fit(X, y)
    weights = [rbf_encode(p, 8) for p in clf.prototypes_]
    assert_allclose(clf.prototype_weights_, np.stack(weights), atol=1e-12)
    expected = np.array([
        [oracle.rbf_weight_sm(rbf_encode(q, 8), w, orientation_weight) for w in weights]
        for q in Xt
    ])
    assert_allclose(clf.transform(Xt), expected, rtol=1e-10, atol=1e-12)


def test_rbf_classifier_position_only_uses_eq1(data):
    X, y, Xt, _ = data
    clf = RBFWeightClassifier(**FAST).fit(X, y)
    expected = np.array([
        [oracle.rbf_weight_sm(rbf_encode(q, 8), rbf_encode(p, 8)) for p in clf.prototypes_]
        for q in Xt
    ])
    assert_allclose(clf.transform(Xt), expected, rtol=1e-10, atol=1e-12)


# --------------------------------------------------------------------------
# transform / decision_function / predict_proba / score_samples
# --------------------------------------------------------------------------


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_scores_follow_the_distances(Classifier, data):
    X, y, Xt, _ = data
    clf = Classifier(n_prototypes_per_class=2, random_state=0, **FAST).fit(X, y)
    D = clf.transform(Xt)
    assert D.shape == (len(Xt), clf.prototypes_.shape[0])
    assert np.all(D >= 0)
    per_class = np.column_stack(
        [D[:, clf.prototype_labels_ == c].min(axis=1) for c in clf.classes_]
    )
    assert_allclose(clf.decision_function(Xt), -per_class)
    assert_allclose(clf.score_samples(Xt), -D.min(axis=1))
    assert_allclose(
        clf.predict_proba(Xt), softmax(-per_class / clf.temperature_, axis=1)
    )
    assert_array_equal(clf.predict(Xt), clf.classes_[np.argmin(per_class, axis=1)])
    assert_array_equal(clf.predict(Xt), clf.prototype_labels_[D.argmin(axis=1)])


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_binary_decision_function_follows_sklearn(Classifier, data):
    X, y, Xt, _ = data
    keep = y != "lift"
    clf = Classifier(**FAST).fit([t for t, k in zip(X, keep) if k], y[keep])
    D = clf.transform(Xt)
    decision = clf.decision_function(Xt)
    assert decision.shape == (len(Xt),)
    assert_allclose(decision, D[:, 0] - D[:, 1])
    assert_array_equal(clf.predict(Xt), clf.classes_[(decision > 0).astype(int)])
    proba = clf.predict_proba(Xt)
    assert_allclose(proba[:, 1], 1 / (1 + np.exp(-decision / clf.temperature_)))


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_median_temperature_is_median_own_class_distance(Classifier, data):
    X, y, _, _ = data
    clf = Classifier(temperature="median", **FAST).fit(X, y)
    D = clf.transform(X)
    own = D[np.arange(len(X)), np.searchsorted(clf.classes_, y)]
    assert clf.temperature_ == pytest.approx(np.median(own), rel=1e-12)
    fixed = Classifier(temperature=0.5, **FAST).fit(X, y)
    assert fixed.temperature_ == 0.5


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_median_temperature_falls_back_to_one(Classifier):
    a = np.column_stack([np.linspace(0, 1, 20)] * 3)
    X = [a, a, a[::-1], a[::-1]]
    clf = Classifier(temperature="median", **FAST).fit(X, [0, 0, 1, 1])
    assert clf.temperature_ == 1.0


# --------------------------------------------------------------------------
# one demonstration, multi-modal classes
# --------------------------------------------------------------------------


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_class_with_one_demonstration(Classifier, data):
    X, y, Xt, yt = data
    X1 = [X[0]] + [t for t, lab in zip(X, y) if lab != "line"]
    y1 = np.concatenate([["line"], y[y != "line"]])
    clf = Classifier(**FAST).fit(X1, y1)
    line = list(clf.classes_).index("line")
    assert_allclose(clf.prototypes_[line], resampled(X[0], 8, 30), atol=1e-12)
    assert clf.score(Xt, yt) == 1.0


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_multimodal_classes_get_one_prototype_per_mode(Classifier):
    Xa, _ = make_set(["line", "dive"], 4, seed=4)  # one class, two modes
    Xb, _ = make_set(["arc"], 4, seed=5)
    Xc, _ = make_set(["lift"], 1, seed=6)  # fewer demonstrations than k
    X = Xa + Xb + Xc
    y = ["a"] * 8 + ["b"] * 4 + ["c"]
    clf = Classifier(n_prototypes_per_class=2, random_state=0, **FAST).fit(X, y)
    assert_array_equal(clf.prototype_labels_, ["a", "a", "b", "b", "c"])
    assert clf.prototypes_.shape == (5, 30, 3)
    # each mode of class a has its own prototype: the nearest prototype of
    # every "line" demonstration is one of them, that of "dive" the other
    D = clf.transform(Xa)
    nearest = D[:, :2].argmin(axis=1)
    assert len(set(nearest[:4])) == 1 and len(set(nearest[4:])) == 1
    assert nearest[0] != nearest[4]
    # the single demonstration of class c is its prototype
    assert_allclose(clf.prototypes_[4], resampled(Xc[0], 8, 30), atol=1e-12)
    # a class with k demonstrations: one prototype per demonstration
    clf3 = Classifier(n_prototypes_per_class=4, **FAST).fit(X, y)
    assert_array_equal(np.unique(clf3.prototype_labels_, return_counts=True)[1],
                       [4, 4, 1])
    for j, t in zip(np.flatnonzero(clf3.prototype_labels_ == "b"), Xb):
        assert_allclose(clf3.prototypes_[j], resampled(t, 8, 30), atol=1e-12)


# --------------------------------------------------------------------------
# incremental learning
# --------------------------------------------------------------------------


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("novelty_threshold", [None, "auto"])
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_partial_fit_equals_fit_on_all_data(Classifier, novelty_threshold):
    X, y = make_set(["line", "arc", "lift"], 5, seed=7)
    params = dict(n_prototypes_per_class=2, novelty_threshold=novelty_threshold,
                  random_state=3, **FAST)
    full = Classifier(**params).fit(X, y)
    inc = Classifier(**params)
    first = y != "lift"
    idx = np.flatnonzero(first)
    inc.partial_fit([X[i] for i in idx[:6]], y[idx[:6]])
    inc.partial_fit([X[i] for i in idx[6:]], y[idx[6:]])
    inc.partial_fit([X[i] for i in np.flatnonzero(~first)], y[~first])  # new class
    assert_array_equal(inc.classes_, full.classes_)
    assert_array_equal(inc.prototype_labels_, full.prototype_labels_)
    assert_array_equal(inc.prototypes_, full.prototypes_)
    assert inc.temperature_ == full.temperature_
    if novelty_threshold is not None:
        assert_array_equal(inc.thresholds_, full.thresholds_)
    Xt, _ = make_set(["line", "arc", "lift", "dive"], 2, seed=8)
    assert_array_equal(inc.predict(Xt), full.predict(Xt))
    assert_array_equal(inc.decision_function(Xt), full.decision_function(Xt))


def test_partial_fit_recomputes_only_classes_with_new_data(data, monkeypatch):
    X, y, _, _ = data
    clf = DBAPrototypeClassifier(**FAST).fit(X, y)
    before = clf.prototypes_.copy()
    averaged = []

    medoid_dba = averaging_module.medoid_dba

    def counting_dba(demos, layout, spec):
        averaged.append(len(demos))
        return medoid_dba(demos, layout, spec)

    monkeypatch.setattr(averaging_module, "medoid_dba", counting_dba)
    new, _ = make_set(["arc"], 2, seed=9)
    clf.partial_fit(new, ["arc", "arc"])
    assert averaged == [7]  # only class "arc" (5 + 2 demonstrations)
    arc = list(clf.classes_).index("arc")
    others = [c for c in range(3) if c != arc]
    assert_array_equal(clf.prototypes_[others], before[others])
    assert not np.array_equal(clf.prototypes_[arc], before[arc])
    # a changed parameter recomputes every class
    averaged.clear()
    clf.set_params(averaging_params={"max_iter": 4}).partial_fit(new[:1],
                                                                 ["arc"])
    assert sorted(averaged) == [5, 5, 8]


def test_partial_fit_rejects_inconsistent_data(data):
    X, y, _, _ = data
    clf = DBAPrototypeClassifier(**FAST).fit(X, y)
    with pytest.raises(ValueError, match="X has 7 channels .* 3 channels"):
        clf.partial_fit([np.zeros((5, 7)) + [0, 0, 0, 1, 0, 0, 0]], ["line"])
    with pytest.raises(ValueError, match="mixes string and non-string labels"):
        clf.partial_fit(X[:1], [1])
    with pytest.raises(ValueError, match="not in classes"):
        clf.partial_fit(X[:1], ["new"], classes=["line", "arc"])
    # the failed calls left the model as it was
    assert_array_equal(clf.classes_, np.unique(y))


# --------------------------------------------------------------------------
# invariances and determinism
# --------------------------------------------------------------------------


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_invariant_to_quaternion_signs_and_padding(Classifier, pose_data):
    X, y, Xt, _ = pose_data
    clf = Classifier(**fast(orientation="qdtw")).fit(X, y)
    flipped = [np.hstack([t[:, :3], -t[:, 3:]]) for t in Xt]
    assert_allclose(clf.transform(flipped), clf.transform(Xt), atol=1e-12)
    n = max(len(t) for t in Xt)
    padded = np.full((len(Xt), n + 3, 7), np.nan)
    for i, t in enumerate(Xt):
        padded[i, : len(t)] = t
    assert_array_equal(clf.transform(padded), clf.transform(Xt))
    refit = Classifier(**fast(orientation="qdtw")).fit(
        [np.hstack([t[:, :3], -t[:, 3:]]) for t in X], y
    )
    assert_allclose(refit.transform(Xt), clf.transform(Xt), atol=1e-10)


@pytest.mark.parametrize("k", [1, 2])
def test_raw_dtw_on_poses_is_sign_invariant(k, pose_data):
    X, y, Xt, _ = pose_data
    flip = lambda S: [np.hstack([t[:, :3], -t[:, 3:]]) for t in S]  # noqa: E731
    params = dict(metric="dtw", n_prototypes_per_class=k, random_state=0, **FAST)
    clf = DBAPrototypeClassifier(**params).fit(X, y)
    D = clf.transform(Xt)
    assert_array_equal(clf.transform(flip(Xt)), D)
    mixed = [t if i % 2 else flip([t])[0] for i, t in enumerate(X)]
    refit = DBAPrototypeClassifier(**params).fit(mixed, y)
    assert_allclose(refit.transform(Xt), D, rtol=1e-9)
    assert_array_equal(clf.predict(flip(Xt)), clf.predict(Xt))
    # the distance: the smaller of the raw DTW of the query and of its flip
    q = rbf_decode(rbf_encode(Xt[0], 8), 30)
    expected = [min(oracle.dtw(q, p), oracle.dtw(flip([q])[0], p))
                for p in clf.prototypes_]
    assert_allclose(D[0], expected, rtol=1e-10)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_quaternion_order(Classifier, pose_data):
    X, y, Xt, _ = pose_data
    wxyz = Classifier(**FAST).fit(X, y)
    to_xyzw = [np.hstack([t[:, :3], t[:, [4, 5, 6, 3]]]) for t in X]
    xyzw = Classifier(quaternion_order="xyzw", **FAST).fit(to_xyzw, y)
    assert_allclose(xyzw.prototypes_[..., [6, 3, 4, 5]], wxyz.prototypes_[..., 3:])
    assert_allclose(xyzw.prototypes_[..., :3], wxyz.prototypes_[..., :3])
    queries = [np.hstack([t[:, :3], t[:, [4, 5, 6, 3]]]) for t in Xt]
    assert_allclose(xyzw.transform(queries), wxyz.transform(Xt), atol=1e-12)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_predictions_invariant_to_training_order(Classifier, data):
    X, y, Xt, _ = data
    order = np.random.default_rng(0).permutation(len(X))
    a = Classifier(**FAST).fit(X, y)
    b = Classifier(**FAST).fit([X[i] for i in order], y[order])
    assert_array_equal(a.predict(Xt), b.predict(Xt))
    assert_allclose(a.transform(Xt), b.transform(Xt), rtol=1e-8)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_deterministic_with_random_state_and_threads(Classifier, data):
    X, y, Xt, _ = data
    params = dict(n_prototypes_per_class=2, random_state=42, **FAST)
    a = Classifier(**params).fit(X, y)
    b = Classifier(**params).fit(X, y)
    # threads (the RBF-weight classifier compares weights with numpy alone)
    threads = {"n_jobs": 2} if Classifier is DBAPrototypeClassifier else {}
    c = Classifier(**threads, **params).fit(X, y)
    for other in (b, c):
        assert_array_equal(a.prototypes_, other.prototypes_)
        assert_array_equal(a.transform(Xt), other.transform(Xt))
    assert_array_equal(c.predict(Xt), a.predict(Xt))


@pytest.mark.parametrize("metric", ["dtw_per_axis", "dtw"])
@pytest.mark.parametrize("radius", [None, 3])
def test_nearest_prototype_search_equals_exhaustive(metric, radius):
    shapes = list(SHAPES)
    X, y = make_set(shapes, 6, seed=10, noise=0.05)
    Xt, _ = make_set(shapes, 4, seed=11, noise=0.05)
    clf = DBAPrototypeClassifier(metric=metric, metric_params={"radius": radius},
                                 n_prototypes_per_class=5, random_state=0,
                                 **FAST).fit(X, y)
    assert clf.prototypes_.shape[0] == 20
    # every distance, by brute force: the resampled queries to every prototype
    D = cdist_dtw([resampled(q, 8, 30) for q in Xt], clf.prototypes_,
                  metric=metric, radius=radius, layout="position")
    assert_allclose(clf.transform(Xt), D, rtol=1e-12)
    assert_array_equal(clf.predict(Xt), clf.prototype_labels_[D.argmin(axis=1)])
    assert_allclose(-clf.score_samples(Xt), D.min(axis=1), rtol=1e-12)


# --------------------------------------------------------------------------
# bad input catalogue
# --------------------------------------------------------------------------

BAD_PARAMS = [
    ("averaging", "median"),
    ("averaging_params", "fast"),
    ("metric_params", 3),
    ("n_kernels", 0),
    ("n_kernels", 2.5),
    ("n_waypoints", 0),
    ("n_prototypes_per_class", 0),
    ("max_prototypes_per_class", 0),
    ("novelty_threshold", "high"),
    ("novelty_threshold", 0.0),
    ("novelty_threshold", -1.0),
    ("novelty_alpha", 1.0),
    ("novelty_score", "distance"),
    ("temperature", 0.0),
    ("temperature", "hot"),
    ("layout", "joint"),
    ("quaternion_order", "zyxw"),
    ("sampling_rate", 0.0),
    ("random_state", "seed"),
]


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("param, value", BAD_PARAMS)
def test_bad_parameter_names_the_parameter(Classifier, param, value, data):
    X, y, _, _ = data
    clf = Classifier(**{param: value})
    message = f"The '{param}' parameter of {Classifier.__name__}"
    with pytest.raises(ValueError, match=message):
        clf.fit(X, y)
    with pytest.raises(ValueError, match=f"The '{param}' parameter"):
        Classifier(**{param: value}).partial_fit(X, y)


#: Bad entries of the option dicts, and the error each gets.
BAD_OPTIONS = [
    ("averaging_params", {"max_iter": 0}, ValueError,
     "The 'max_iter' parameter of averaging_params"),
    ("averaging_params", {"tol": -1.0}, ValueError,
     "The 'tol' parameter of averaging_params"),
    ("averaging_params", {"orientation": "euler"}, ValueError,
     "The 'orientation' parameter of averaging_params"),
    ("averaging_params", {"parametrization": "space"}, ValueError,
     "The 'parametrization' parameter of averaging_params"),
    ("averaging_params", {"window": 0.1}, ValueError,
     r"averaging_params has unknown keys \['window'\]"),
    ("metric_params", {"orientation_weight": -0.1}, ValueError,
     "The 'orientation_weight' parameter of metric_params"),
    ("metric_params", {"window": -1}, ValueError, r"window .* in \[0, 1\]"),
    ("metric_params", {"window": 1.5}, ValueError, r"window .* in \[0, 1\]"),
    ("metric_params", {"window": 3}, ValueError, "pass radius=3"),
    ("metric_params", {"window": "wide"}, TypeError, "window must be"),
    ("metric_params", {"radius": -1}, ValueError, "radius must be >= 0"),
    ("metric_params", {"radius": 2.5}, TypeError, "radius must be"),
    ("metric_params", {"window": 0.1, "radius": 2}, ValueError,
     "give one of them"),
    ("metric_params", {"max_iter": 3}, ValueError,
     r"metric_params has unknown keys \['max_iter'\]"),
]


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("param, value, error, match", BAD_OPTIONS)
def test_bad_option_names_the_option(Classifier, param, value, error, match,
                                     data):
    X, y, _, _ = data
    with pytest.raises(error, match=match):
        Classifier(**{param: value}).fit(X, y)
    with pytest.raises(error, match=match):
        Classifier(**{param: value}).partial_fit(X, y)


@pytest.mark.parametrize(
    "param, value",
    [("metric", "euclidean"), ("n_jobs", "many")],
)
def test_bad_dba_classifier_parameter(param, value, data):
    X, y, _, _ = data
    with pytest.raises(ValueError, match=f"The '{param}' parameter"):
        DBAPrototypeClassifier(**{param: value}).fit(X, y)


@pytest.mark.parametrize(
    "Classifier, params, match",
    [
        (DBAPrototypeClassifier, {"metric": "qdtw"}, "metric='qdtw' needs poses"),
        (DBAPrototypeClassifier, {"orientation": "qdtw"},
         re.escape("averaging_params={'orientation': 'qdtw'} needs poses")),
        (RBFWeightClassifier, {"orientation": "qdtw"},
         re.escape("averaging_params={'orientation': 'qdtw'} needs poses")),
    ],
)
def test_pose_only_options_on_positions(Classifier, params, match, data):
    X, y, _, _ = data
    if "orientation" in params:
        params = fast(**params)
    else:
        params = dict(FAST, **params)
    with pytest.raises(ValueError, match=match):
        Classifier(**params).fit(X, y)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_bad_data(Classifier, data):
    X, y, Xt, _ = data
    clf = Classifier(**FAST)
    with pytest.raises(NotFittedError):
        clf.predict(Xt)
    for method in ("transform", "decision_function", "predict_proba",
                   "score_samples"):
        with pytest.raises(NotFittedError):
            getattr(clf, method)(Xt)
    with pytest.raises(ValueError, match="X holds 15 trajectories, y holds 14"):
        clf.fit(X, y[:-1])
    with pytest.raises(ValueError, match="requires y to be passed"):
        clf.fit(X, None)
    with pytest.raises(ValueError, match="only one class"):
        clf.fit(X, ["line"] * len(X))
    with pytest.raises(ValueError, match="Unknown label type"):
        clf.fit(X, np.linspace(0, 1, len(X)))
    with pytest.raises(ValueError, match=r"X\[1\] has NaN or inf at sample 2"):
        bad = [t.copy() for t in X]
        bad[1][2, 0] = np.nan
        clf.fit(bad, y)
    with pytest.raises(ValueError, match="X is empty"):
        clf.fit([], [])
    with pytest.raises(TypeError, match="X must be a list of trajectories"):
        clf.fit("trajectories", y)
    with pytest.raises(TypeError, match="sparse input is not supported"):
        from scipy.sparse import csr_matrix
        clf.fit(csr_matrix(np.ones((4, 5))), [0, 0, 1, 1])
    clf.fit(X, y)
    with pytest.raises(ValueError, match="X has 7 channels, but .* 3 channels"):
        clf.predict([np.hstack([t, np.ones((len(t), 4))]) for t in Xt])
    with pytest.raises(ValueError, match="X has 1 channels"):
        clf.transform(np.ones((2, 10)))


def test_integer_float32_readonly_input(data):
    X, y, Xt, yt = data
    clf = DBAPrototypeClassifier(**FAST).fit(X, y)
    X32 = [t.astype(np.float32) for t in Xt]
    assert_allclose(clf.transform(X32), clf.transform(Xt), rtol=1e-4)
    readonly = [np.asfortranarray(t) for t in Xt]
    for t in readonly:
        t.flags.writeable = False
    assert_array_equal(clf.transform(readonly), clf.transform(Xt))
    ints = [np.round(100 * t).astype(np.int64) for t in X]
    DBAPrototypeClassifier(**FAST).fit(ints, y).predict(ints)


def test_generic_layout_with_seven_channels(pose_data):
    X, y, Xt, _ = pose_data
    clf = DBAPrototypeClassifier(layout="generic", metric="dtw", **FAST).fit(X, y)
    assert clf.layout_ == "generic"
    # quaternions are plain channels: no renormalisation, no sign handling
    flipped = [np.hstack([t[:, :3], -t[:, 3:]]) for t in Xt]
    assert not np.allclose(clf.transform(flipped), clf.transform(Xt))


def test_univariate_2d_input_sets_n_features_in():
    rng = np.random.default_rng(0)
    X = np.vstack([np.sin(np.linspace(0, 3, 20)) + 0.01 * rng.standard_normal(20)
                   for _ in range(4)] +
                  [np.linspace(-1, 1, 20) + 0.01 * rng.standard_normal(20)
                   for _ in range(4)])
    y = [0] * 4 + [1] * 4
    clf = DBAPrototypeClassifier(**FAST).fit(X, y)
    assert clf.n_features_in_ == 20 and clf.n_channels_in_ == 1
    assert clf.score(X, y) == 1.0
    with pytest.raises(ValueError, match="X has 15 features, but "
                       "DBAPrototypeClassifier is expecting 20 features"):
        clf.predict(X[:, :15])
    # shorter series are valid as a list or NaN padded to the fitted width
    short = [row[:15] for row in X]
    padded = np.hstack([X[:, :15], np.full((8, 5), np.nan)])
    assert_array_equal(clf.predict(short), clf.predict(padded))
    assert_array_equal(clf.transform(short), clf.transform(padded))
    with pytest.raises(ValueError, match="X has 15 features"):
        clf.partial_fit(X[:, :15], y)
    clf.partial_fit(short, y)  # a list is fine
    assert clf.n_features_in_ == 20
    clf.fit([row.tolist() for row in X], y)  # equal-length lists: a table too
    assert clf.n_features_in_ == 20
    clf.fit([row[: 20 - i % 3] for i, row in enumerate(X)], y)  # ragged
    assert not hasattr(clf, "n_features_in_")
    clf.predict(X[:, :15])


# --------------------------------------------------------------------------
# persistence
# --------------------------------------------------------------------------

_LOAD_SCRIPT = """
import pickle, sys, joblib, numpy as np
folder = sys.argv[1]
Xt = list(np.load(folder + "/queries.npy", allow_pickle=True))
out = {}
for name in sys.argv[2:]:
    with open(f"{folder}/{name}.pkl", "rb") as f:
        models = {"pickle": pickle.load(f),
                  "joblib": joblib.load(f"{folder}/{name}.joblib")}
    for how, model in models.items():
        out[f"{name}_{how}_predict"] = model.predict(Xt)
        out[f"{name}_{how}_decision"] = model.decision_function(Xt)
        out[f"{name}_{how}_proba"] = model.predict_proba(Xt)
np.savez(folder + "/out.npz", **out)
"""


@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_pickle_and_joblib_round_trips_in_a_fresh_process(pose_data, tmp_path):
    from sklearn.pipeline import make_pipeline

    from skpih.preprocessing import QuaternionHemisphere

    X, y, Xt, _ = pose_data
    params = dict(novelty_threshold="auto", n_prototypes_per_class=2,
                  random_state=0, **FAST)
    models = {
        "dba": DBAPrototypeClassifier(**params).fit(X, y),
        "rbf": RBFWeightClassifier(**params).fit(X, y),
        "pipeline": make_pipeline(QuaternionHemisphere(),
                                  DBAPrototypeClassifier(**params)).fit(X, y),
    }
    for name, model in models.items():
        same = pickle.loads(pickle.dumps(model))
        assert_array_equal(same.predict(Xt), model.predict(Xt))
        assert_array_equal(same.decision_function(Xt), model.decision_function(Xt))
        clf = same[-1] if name == "pipeline" else same
        assert_array_equal(clf.prototypes_, (model[-1] if name == "pipeline"
                                             else model).prototypes_)
        joblib.dump(model, tmp_path / f"{name}.joblib")
        with open(tmp_path / f"{name}.pkl", "wb") as f:
            pickle.dump(model, f)
    queries = np.empty(len(Xt), dtype=object)
    queries[:] = Xt
    np.save(tmp_path / "queries.npy", queries, allow_pickle=True)
    script = tmp_path / "load.py"
    script.write_text(_LOAD_SCRIPT)
    root = Path(skpih.__file__).resolve().parent.parent
    subprocess.run(
        [sys.executable, str(script), str(tmp_path), *models],
        check=True, cwd=root, env={"PYTHONPATH": str(root), "PATH": ""},
        capture_output=True,
    )
    out = np.load(tmp_path / "out.npz", allow_pickle=True)
    for name, model in models.items():
        for how in ("pickle", "joblib"):
            assert_array_equal(out[f"{name}_{how}_predict"], model.predict(Xt))
            assert_array_equal(out[f"{name}_{how}_decision"],
                               model.decision_function(Xt))
            assert_array_equal(out[f"{name}_{how}_proba"], model.predict_proba(Xt))


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_pickles_record_the_version_and_warn_on_mismatch(Classifier, data,
                                                         monkeypatch):
    X, y, _, _ = data
    clf = Classifier(**FAST).fit(X, y)
    assert clf.__getstate__()["_skpih_version"] == skpih.__version__
    blob = pickle.dumps(clf)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pickle.loads(blob)  # same version: silent
    original = skpih.__version__
    monkeypatch.setattr(skpih, "__version__", "999.0")
    with pytest.warns(InconsistentVersionWarning,
                      match=f"pickled with skpih {original} and is loaded with "
                            "skpih 999.0") as record:
        pickle.loads(blob)
    warning = record[0].message
    assert warning.original_version != warning.current_version == "999.0"
    assert issubclass(InconsistentVersionWarning, UserWarning)


# --------------------------------------------------------------------------
# property-based: random valid data never breaks the classifiers
# --------------------------------------------------------------------------


@st.composite
def labelled_sets(draw):
    """Random labelled trajectory sets: 1-50 samples, 1/3/7/12 channels,
    constant trajectories, duplicated samples, magnitudes 1e-9 to 1e6, and
    for poses quaternions of random norms and signs."""
    n_channels = draw(st.sampled_from([1, 3, 7, 12]))
    sizes = draw(st.lists(st.integers(1, 3), min_size=2, max_size=3))
    scale = draw(st.sampled_from([1e-9, 1e-3, 1.0, 1e6]))
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
    X, y = [], []
    for label, size in enumerate(sizes):
        for _ in range(size):
            n = int(rng.integers(1, 50))
            traj = scale * np.cumsum(rng.standard_normal((n, n_channels)), axis=0)
            kind = rng.integers(3)
            if kind == 1:
                traj[:] = traj[0]  # motionless
            elif kind == 2:
                traj = np.repeat(traj, 2, axis=0)  # duplicated samples
            if n_channels == 7:
                q = Rotation.random(len(traj), random_state=rng).as_quat()
                q *= rng.uniform(0.5, 2.0, (len(traj), 1))  # any norm
                q *= rng.choice([-1.0, 1.0], (len(traj), 1))  # any sign
                traj[:, 3:] = q
            X.append(traj)
            y.append(label)
    return X, np.asarray(y)


def _flip_quaternions(X):
    return [np.hstack([t[:, :3], -t[:, 3:]]) if t.shape[1] == 7 else t for t in X]


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
@pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning")
@settings(max_examples=30, deadline=None)
@given(data=labelled_sets(), novelty=st.sampled_from([None, "auto"]),
       score=st.sampled_from(["neighbors", "prototype"]),
       k=st.sampled_from([1, 2]))
def test_random_valid_sets(Classifier, data, novelty, score, k):
    X, y = data
    # quaternions of random norms: read as poses only when declared
    layout = "pose" if X[0].shape[1] == 7 else "auto"
    clf = Classifier(n_kernels=5, n_waypoints=20,
                     averaging_params={"max_iter": 3},
                     novelty_threshold=novelty, novelty_score=score,
                     n_prototypes_per_class=k, random_state=0, layout=layout)
    # "prototype" leaves out a demonstration of its class's average, which
    # needs two of them; "neighbors" its nearest other one, of any class
    if (novelty == "auto" and score == "prototype"
            and not np.any(np.bincount(y) > 1)):
        with pytest.raises(ValueError, match="needs a class with two or more"):
            clf.fit(X, y)
        return
    clf.fit(X, y)
    if novelty == "auto":
        assert clf.calibration_scores_.size == (
            len(y) if score == "neighbors"
            else np.sum(np.bincount(y)[y] > 1))
    D = clf.transform(X)
    assert np.all(np.isfinite(D)) and np.all(D >= 0)
    proba = clf.predict_proba(X)
    assert np.all(np.isfinite(proba))
    assert_allclose(proba.sum(axis=1), 1.0)
    predicted = clf.predict(X)
    assert set(predicted) <= set(clf.classes_) | {clf.novelty_label_}
    if novelty == "auto":
        assert np.all(np.isfinite(clf.thresholds_)) and np.all(clf.thresholds_ >= 0)
    # invariant to the sign of quaternions and to NaN end padding
    assert_allclose(clf.transform(_flip_quaternions(X)), D, rtol=1e-9,
                    atol=1e-12 * max(1.0, D.max()))
    padded = np.full((len(X), max(len(t) for t in X) + 2, X[0].shape[1]), np.nan)
    for i, t in enumerate(X):
        padded[i, : len(t)] = t
    assert_array_equal(clf.transform(padded), D)
