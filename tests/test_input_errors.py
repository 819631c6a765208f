"""Catalogue of bad inputs and their exact error messages.

One test per (entry point, bad input), for the public entry points and
inputs that the module test files do not cover yet: wrong types, ragged
nesting, wrong shapes, NaN/inf inside, empty sets, mismatched ``X``/``y``,
unknown parameter values, channel mismatch at predict. Messages are matched
in full (``re.escape``); where the message ends with numpy's own reason (the
ragged cases) its skpih-written prefix is matched.

The valid counterparts that look alike are tested too: a list of
variable-length number lists is univariate input.

Already covered elsewhere (not repeated here): ``check_trajectories`` /
``check_trajectory`` / ``check_window`` (test_validation.py), classifier
parameters, ``NotFittedError``, ``X``/``y`` length mismatch and single class
without novelty (test_classification.py), single class *with* novelty
(test_classification_novelty.py), readers (test_datasets_io.py), simulator
arguments (test_datasets_simulator.py), window and channel checks of the
metrics (test_metrics_*.py), DBA and k-means parameters
(test_barycenters.py, test_clustering.py).
"""

import re

import numpy as np
import pandas as pd
import pytest

from skpih import quaternion as Q
from skpih.barycenters import dba, mean_trajectory
from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.clustering import dtw_kmeans
from skpih.datasets import error_type_label
from skpih.experiments import (
    default_configurations,
    format_markdown,
    stratified_splits,
    summarize_classification,
    summarize_novelty,
)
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
from skpih.preprocessing import QuaternionHemisphere, RBFResampler, RBFWeightEncoder
from skpih.rbf import rbf_decode, rbf_encode

FAST = dict(n_kernels=4, n_waypoints=8, averaging_params={"max_iter": 2})
CLASSIFIERS = [DBAPrototypeClassifier, RBFWeightClassifier]

A = np.zeros((5, 3))
POSE = np.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (5, 1))
NAN_INSIDE = [[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0], [1.0, 1.0, 1.0]]
RAGGED = [1.0, [2.0, 3.0]]  # a list mixing numbers and lists
PADDING = " (only whole rows of NaN at the end are accepted, as padding)."
LAYOUT_ERROR = (
    "layout must be one of ('auto', 'pose', 'position', 'generic'), got 'joint'."
)
ORDER_ERROR = "quaternion_order must be one of ('wxyz', 'xyzw'), got 'zyxw'."


def _exact(message):
    return "^" + re.escape(message) + "$"


def _prefix(message):
    return "^" + re.escape(message)


def _walks(n=4, d=3, seed=0):
    rng = np.random.default_rng(seed)
    return [np.cumsum(rng.normal(size=(8 + i, d)), axis=0) for i in range(n)]


X4 = _walks()
Y4 = np.array([0, 0, 1, 1])


# -- metrics -------------------------------------------------------------------

METRIC_CASES = {
    "dtw a string": (lambda: dtw("abc", A), TypeError,
                     _exact("a must be array-like of numbers, got str.")),
    "dtw b dict": (lambda: dtw(A, {"x": 1}), TypeError,
                   _exact("b must be array-like of numbers, got dict.")),
    "dtw a None": (lambda: dtw(None, A), TypeError,
                   _exact("a must be array-like of numbers, got NoneType.")),
    "dtw a ragged": (lambda: dtw(RAGGED, A), ValueError,
                     _prefix("a is ragged or nested inconsistently: ")),
    "dtw b 3-D": (lambda: dtw(A, np.zeros((2, 2, 2))), ValueError, _exact(
        "b must be 1-D or 2-D (n_samples, n_channels), got shape (2, 2, 2).")),
    "dtw a scalar": (lambda: dtw(1.0, A), ValueError,
                     _exact("a must be a trajectory, got a scalar.")),
    "dtw_path channels": (lambda: dtw_path(A, np.zeros((4, 2))), ValueError, _exact(
        "a has 3 channels but b has 2: both need the same channel count.")),
    "dtw_path nan inside": (lambda: dtw_path(A, NAN_INSIDE), ValueError,
                            _exact("b has NaN or inf at sample 1" + PADDING)),
    "dtw_path empty": (lambda: dtw_path(A, np.zeros((0, 3))), ValueError,
                       _exact("b is empty (no samples).")),
    "lb_keogh channels": (lambda: lb_keogh(A, np.zeros((4, 2))), ValueError, _exact(
        "a has 3 channels but b has 2: both need the same channel count.")),
    "lb_keogh inf inside": (lambda: lb_keogh([[np.inf, 0, 0], [1, 1, 1]], A),
                            ValueError,
                            _exact("a has NaN or inf at sample 0" + PADDING)),
    "lb_keogh string": (lambda: lb_keogh(A, "b"), TypeError,
                        _exact("b must be array-like of numbers, got str.")),
    "qdtw quaternion_order": (lambda: qdtw(POSE, POSE, quaternion_order="zyxw"),
                              ValueError, _exact(ORDER_ERROR)),
    "qdtw b positions": (lambda: qdtw(POSE, A), ValueError, _exact(
        "qdtw needs pose trajectories (7 channels: x, y, z and a unit "
        "quaternion), but b has 3 channels.")),
    "qdtw nan inside": (
        lambda: qdtw(POSE, np.vstack([POSE[:2], np.full(7, np.nan), POSE[:2]])),
        ValueError, _exact("b has NaN or inf at sample 2" + PADDING)),
    "dtw_per_axis layout": (lambda: dtw_per_axis(A, A, layout="joint"), ValueError,
                            _exact(LAYOUT_ERROR)),
    "dtw_per_axis quaternion_order": (
        lambda: dtw_per_axis(POSE, POSE, quaternion_order="zyxw"), ValueError,
        _exact(ORDER_ERROR)),
    "dtw_per_axis string": (lambda: dtw_per_axis(A, "b"), TypeError,
                            _exact("b must be array-like of numbers, got str.")),
    "cdist_dtw ragged": (lambda: cdist_dtw([RAGGED]), ValueError,
                         _prefix("X[0] is ragged or nested inconsistently: ")),
    "cdist_dtw string": (lambda: cdist_dtw("abc"), TypeError, _exact(
        "X must be a list of trajectories or an array, got str.")),
    "cdist_dtw Y dict": (lambda: cdist_dtw([A], {"a": 1}), TypeError, _exact(
        "Y must be a list of trajectories or an array, got dict.")),
    "cdist_dtw Y empty": (lambda: cdist_dtw([A], []), ValueError,
                          _exact("Y is empty: it holds no trajectory.")),
    "cdist_dtw layout": (lambda: cdist_dtw([A], layout="joint"), ValueError,
                         _exact(LAYOUT_ERROR)),
    "cdist_dtw quaternion_order": (
        lambda: cdist_dtw([POSE], quaternion_order="zyxw"), ValueError,
        _exact(ORDER_ERROR)),
    "cdist_dtw flat numbers": (lambda: cdist_dtw([1.0, 2.0]), ValueError, _exact(
        "X[0] is a number, not a trajectory: a set must be a list of trajectories "
        "(Reshape your data: wrap a single trajectory in a list).")),
    "nearest_prototypes X empty": (lambda: nearest_prototypes([], [A]), ValueError,
                                   _exact("X is empty: it holds no trajectory.")),
    "nearest_prototypes X string": (
        lambda: nearest_prototypes("abc", [A]), TypeError,
        _exact("X must be a list of trajectories or an array, got str.")),
    "nearest_prototypes nan in prototypes": (
        lambda: nearest_prototypes([A], [A, NAN_INSIDE]), ValueError,
        _exact("prototypes[1] has NaN or inf at sample 1" + PADDING)),
    "nearest_prototypes orientation_weight": (
        lambda: nearest_prototypes([POSE], [POSE], metric="qdtw",
                                   orientation_weight=-1),
        ValueError, _exact("orientation_weight must be finite and >= 0, got -1.0.")),
    "nearest_prototypes return_n_computed": (
        lambda: nearest_prototypes([A], [A], return_n_computed="yes"), TypeError,
        _exact("return_n_computed must be a bool, got str.")),
    "rbf_weight_distance wb string": (
        lambda: rbf_weight_distance(A, "b"), TypeError,
        _exact("wb must be array-like of numbers, got str.")),
    "cdist_rbf_weight string": (lambda: cdist_rbf_weight("abc"), TypeError, _exact(
        "WA must be a list of trajectories or an array, got str.")),
    "cdist_rbf_weight ragged": (lambda: cdist_rbf_weight([RAGGED]), ValueError,
                                _prefix("WA[0] is ragged or nested inconsistently: ")),
    "cdist_rbf_weight orientation_weight": (
        lambda: cdist_rbf_weight([POSE], orientation_weight=-1), ValueError, _exact(
            "The 'orientation_weight' parameter of cdist_rbf_weight must be a "
            "float in the range [0.0, inf). Got -1 instead.")),
}


@pytest.mark.parametrize("case", list(METRIC_CASES))
def test_metrics(case):
    call, error, match = METRIC_CASES[case]
    with pytest.raises(error, match=match):
        call()


def test_variable_length_number_lists_are_valid_univariate_input():
    X = [[1.0, 2.0, 3.0], [1.0, 2.0], [5.0]]
    D = cdist_dtw(X)
    assert D.shape == (3, 3)
    # DTW of 1-D series by hand: (1,2,3) vs (1,2): 3 meets 2 -> 1;
    # (1,2,3) vs 5: 16 + 9 + 4 -> sqrt(29); (1,2) vs 5: 16 + 9 -> 5
    np.testing.assert_allclose(D, [[0, 1, np.sqrt(29)], [1, 0, 5], [np.sqrt(29), 5, 0]])


# -- RBF encoding, quaternions, transformers ---------------------------------

RBF_QUATERNION_CASES = {
    "rbf_encode dict": (lambda: rbf_encode({"a": 1}), TypeError,
                        _exact("trajectory must be array-like of numbers, got dict.")),
    "rbf_encode ragged": (lambda: rbf_encode(RAGGED), ValueError,
                          _prefix("trajectory is ragged or nested inconsistently: ")),
    "rbf_encode 3-D": (lambda: rbf_encode(np.zeros((3, 3, 3))), ValueError, _exact(
        "trajectory must be 1-D or 2-D (n_samples, n_channels), got shape "
        "(3, 3, 3).")),
    "rbf_encode n_kernels string": (lambda: rbf_encode(A, n_kernels="5"), ValueError,
                                    _exact("The 'n_kernels' parameter of rbf_encode "
                                           "must be an int in the range [1, inf). "
                                           "Got '5' instead.")),
    "rbf_decode layout": (lambda: rbf_decode(np.ones((5, 3)), layout="joint"),
                          ValueError, _prefix(
                              "The 'layout' parameter of rbf_decode must be a str "
                              "among {")),
    "rbf_decode quaternion_order": (
        lambda: rbf_decode(np.ones((5, 7)), quaternion_order="zyxw"), ValueError,
        _prefix("The 'quaternion_order' parameter of rbf_decode must be a str among {")),
    "rbf_decode n_waypoints float": (
        lambda: rbf_decode(np.ones((5, 3)), n_waypoints=2.5), ValueError,
        _exact("The 'n_waypoints' parameter of rbf_decode must be an int in the "
               "range [1, inf). Got 2.5 instead.")),
    "rbf_decode 3-D": (lambda: rbf_decode(np.ones((2, 5, 3))), ValueError, _exact(
        "weights must be 1-D or 2-D (n_samples, n_channels), got shape (2, 5, 3).")),
    "rbf_decode empty": (lambda: rbf_decode(np.zeros((0, 3))), ValueError,
                         _exact("weights is empty (no samples).")),
    "multiply string": (lambda: Q.multiply("abc", np.ones(4)), TypeError,
                        _exact("p must be array-like of numbers, got str.")),
    "multiply size 3": (lambda: Q.multiply(np.ones(3), np.ones(4)), ValueError, _exact(
        "p must have quaternions (size 4) in its last axis, got shape (3,).")),
    "angle nan": (lambda: Q.angle([1.0, 0, 0, 0], [np.nan, 0, 0, 0]), ValueError,
                  _exact("q contains NaN or inf.")),
    "align_hemisphere reference size 3": (
        lambda: Q.align_hemisphere(np.ones(4), np.ones(3)), ValueError, _exact(
            "reference must have quaternions (size 4) in its last axis, got "
            "shape (3,).")),
    "make_continuous string": (lambda: Q.make_continuous("abc"), TypeError,
                               _exact("q must be array-like of numbers, got str.")),
    "make_continuous nan": (
        lambda: Q.make_continuous([[1.0, 0, 0, 0], [np.nan, 0, 0, 0]]), ValueError,
        _exact("q contains NaN or inf.")),
    "markley_mean string": (lambda: Q.markley_mean("abc"), TypeError,
                            _exact("q must be array-like of numbers, got str.")),
    "markley_mean size 3": (lambda: Q.markley_mean(np.ones((3, 3))), ValueError, _exact(
        "q must have quaternions (size 4) in its last axis, got shape (3, 3).")),
    "markley_mean weights string": (
        lambda: Q.markley_mean(np.ones((3, 4)), weights="a"), TypeError,
        _exact("weights must be array-like of numbers, got str.")),
    "RBFResampler fit string": (lambda: RBFResampler().fit("abc"), TypeError, _exact(
        "X must be a list of trajectories or an array, got str.")),
    "RBFResampler fit ragged": (lambda: RBFResampler().fit([RAGGED]), ValueError,
                                _prefix("X[0] is ragged or nested inconsistently: ")),
    "RBFResampler transform empty": (lambda: RBFResampler().transform([]), ValueError,
                                     _exact("X is empty: it holds no trajectory.")),
    "RBFResampler n_waypoints": (
        lambda: RBFResampler(n_waypoints=0).fit(X4), ValueError,
        _exact("The 'n_waypoints' parameter of RBFResampler must be None or an int "
               "in the range [1, inf). Got 0 instead.")),
    "RBFWeightEncoder layout": (
        lambda: RBFWeightEncoder(layout="joint").fit(X4), ValueError,
        _prefix("The 'layout' parameter of RBFWeightEncoder must be a str among {")),
    "RBFWeightEncoder quaternion_order": (
        lambda: RBFWeightEncoder(quaternion_order="zyxw").fit([POSE]), ValueError,
        _prefix("The 'quaternion_order' parameter of RBFWeightEncoder must be a "
                "str among {")),
    "QuaternionHemisphere nan inside": (
        lambda: QuaternionHemisphere().fit(
            [np.vstack([POSE, np.r_[np.nan, POSE[0, 1:]]]), POSE]),
        ValueError, _exact("X[0] has NaN or inf at sample 5" + PADDING)),
    "QuaternionHemisphere reference string": (
        lambda: QuaternionHemisphere(reference="abc").fit([POSE]), ValueError,
        _exact("The 'reference' parameter of QuaternionHemisphere must be None or "
               "an array-like. Got 'abc' instead.")),
    "QuaternionHemisphere reference nan": (
        lambda: QuaternionHemisphere(reference=[np.nan, 0, 0, 0]).fit([POSE]),
        ValueError, _exact("reference contains NaN or inf.")),
    "QuaternionHemisphere empty": (lambda: QuaternionHemisphere().fit([]), ValueError,
                                   _exact("X is empty: it holds no trajectory.")),
}


@pytest.mark.parametrize("case", list(RBF_QUATERNION_CASES))
def test_rbf_quaternions_and_transformers(case):
    call, error, match = RBF_QUATERNION_CASES[case]
    with pytest.raises(error, match=match):
        call()


# -- barycenters and clustering ----------------------------------------------

AVERAGING_CASES = {
    "mean_trajectory string": (lambda: mean_trajectory("abc"), TypeError, _exact(
        "X must be a list of trajectories or an array, got str.")),
    "mean_trajectory ragged": (lambda: mean_trajectory([RAGGED]), ValueError,
                               _prefix("X[0] is ragged or nested inconsistently: ")),
    "mean_trajectory channels": (
        lambda: mean_trajectory([A, np.zeros((4, 2))]), ValueError, _exact(
            "X[1] has 2 channels, but X[0] has 3: all trajectories need the same "
            "channel count.")),
    "mean_trajectory nan inside": (
        lambda: mean_trajectory([A, NAN_INSIDE]), ValueError,
        _exact("X[1] has NaN or inf at sample 1" + PADDING)),
    "dba channels": (lambda: dba([A, np.zeros((4, 2))]), ValueError, _exact(
        "X[1] has 2 channels, but X[0] has 3: all trajectories need the same "
        "channel count.")),
    "dba orientation_weight": (
        lambda: dba([POSE, POSE], orientation="qdtw", orientation_weight=-1),
        ValueError, _exact("The 'orientation_weight' parameter of dba must be a "
                           "float in the range [0.0, inf). Got -1 instead.")),
    "dba return_cost": (lambda: dba([A, A], return_cost="yes"), ValueError, _prefix(
        "The 'return_cost' parameter of dba must be an instance of 'bool'")),
    "dba random_state": (
        lambda: dba([A, A], init="random", random_state="seed"), ValueError,
        _prefix("The 'random_state' parameter of dba must be an int in the range")),
    "dtw_kmeans string": (lambda: dtw_kmeans("abc", 2), TypeError, _exact(
        "X must be a list of trajectories or an array, got str.")),
    "dtw_kmeans n_clusters string": (
        lambda: dtw_kmeans(X4, "2"), ValueError,
        _exact("The 'n_clusters' parameter of dtw_kmeans must be an int in the "
               "range [1, inf). Got '2' instead.")),
    "dtw_kmeans n_clusters float": (
        lambda: dtw_kmeans(X4, 2.5), ValueError,
        _exact("The 'n_clusters' parameter of dtw_kmeans must be an int in the "
               "range [1, inf). Got 2.5 instead.")),
    "dtw_kmeans random_state": (
        lambda: dtw_kmeans(X4, 2, random_state="seed"), ValueError,
        _prefix("The 'random_state' parameter of dtw_kmeans must be an int")),
    "dtw_kmeans radius": (lambda: dtw_kmeans(X4, 2, radius=-1), ValueError,
                          _exact("radius must be >= 0, got -1.")),
    "dtw_kmeans window": (lambda: dtw_kmeans(X4, 2, window=-1), ValueError,
                          _exact("window is a fraction of the longer length and "
                                 "must be in [0, 1], got -1.")),
    "dtw_kmeans window in samples": (
        lambda: dtw_kmeans(X4, 2, window=3), ValueError,
        _exact("window is a fraction of the longer length and must be in "
               "[0, 1], got 3 (for a band of 3 samples pass radius=3).")),
    "dtw_kmeans nan inside": (
        lambda: dtw_kmeans(X4[:1] + [NAN_INSIDE], 2), ValueError,
        _exact("X[1] has NaN or inf at sample 1" + PADDING)),
    "dtw_kmeans tol": (lambda: dtw_kmeans(X4, 2, tol=-1), ValueError,
                       _exact("The 'tol' parameter of dtw_kmeans must be a float in "
                              "the range [0.0, inf). Got -1 instead.")),
}


@pytest.mark.parametrize("case", list(AVERAGING_CASES))
def test_barycenters_and_clustering(case):
    call, error, match = AVERAGING_CASES[case]
    with pytest.raises(error, match=match):
        call()


# -- classifiers ---------------------------------------------------------------


@pytest.fixture(scope="module")
def fitted():
    return {cls: cls(**FAST).fit(X4, Y4) for cls in CLASSIFIERS}


def _fit_case(X, y, **params):
    return lambda cls, fitted: cls(**params, **FAST).fit(X, y)


def _query_case(method, X):
    return lambda cls, fitted: getattr(fitted[cls], method)(X)


def _channels(name, n):
    return _exact(f"X has {n} channels, but {name} was fitted on trajectories "
                  "with 3 channels.")


CLASSIFIER_CASES = {
    "fit ragged": (_fit_case([RAGGED, [1.0]], [0, 1]), ValueError,
                   lambda name: _prefix("X[0] is ragged or nested inconsistently: ")),
    "fit dict": (_fit_case({"a": 1}, [0]), TypeError, lambda name: _exact(
        "X must be a list of trajectories or an array, got dict.")),
    "fit y 2-D": (_fit_case(X4, np.zeros((4, 2))), ValueError, lambda name: _exact(
        "y should be a 1d array, got an array of shape (4, 2) instead.")),
    "fit y string": (_fit_case(X4, "abcd"), ValueError, lambda name: _exact(
        "y should be a 1d array, got an array of shape () instead.")),
    "fit y nan": (_fit_case(X4, [0, np.nan, 1, 1]), ValueError,
                  lambda name: _exact("Input y contains NaN.")),
    "fit layout pose on positions": (
        _fit_case(X4, Y4, layout="pose"), ValueError,
        lambda name: _exact("layout='pose' needs 7 channels, X has 3.")),
    "partial_fit ragged": (
        lambda cls, fitted: cls(**FAST).partial_fit([RAGGED], [0]), ValueError,
        lambda name: _prefix("X[0] is ragged or nested inconsistently: ")),
    "predict nan inside": (_query_case("predict", [A, NAN_INSIDE]), ValueError,
                           lambda name: _exact("X[1] has NaN or inf at sample 1"
                                               + PADDING)),
    "predict empty set": (_query_case("predict", []), ValueError,
                          lambda name: _exact("X is empty: it holds no trajectory.")),
    "predict empty trajectory": (_query_case("predict", [np.zeros((0, 3))]),
                                 ValueError,
                                 lambda name: _exact("X[0] is empty (no samples).")),
    "predict string": (_query_case("predict", "abc"), TypeError, lambda name: _exact(
        "X must be a list of trajectories or an array, got str.")),
    "predict ragged": (_query_case("predict", [RAGGED]), ValueError,
                       lambda name: _prefix("X[0] is ragged or nested inconsistently: ")),
    "predict 1-D array": (_query_case("predict", np.zeros(5)), ValueError,
                          lambda name: _prefix("X is a 1-D array: Reshape your data.")),
    "predict poses after positions": (_query_case("predict", [POSE]), ValueError,
                                      lambda name: _channels(name, 7)),
    "decision_function channels": (
        _query_case("decision_function", [np.zeros((4, 2))]), ValueError,
        lambda name: _channels(name, 2)),
    "predict_proba channels": (_query_case("predict_proba", [np.zeros((4, 2))]),
                               ValueError, lambda name: _channels(name, 2)),
    "score_samples channels": (_query_case("score_samples", [np.zeros((4, 2))]),
                               ValueError, lambda name: _channels(name, 2)),
    "predict one bare trajectory": (
        _query_case("predict", A), ValueError,
        lambda name: _exact(_channels_message(name, 1) + BARE.format(n=5, d=3))),
    "predict_proba one bare trajectory as lists": (
        _query_case("predict_proba", A.tolist()), ValueError,
        lambda name: _exact(_channels_message(name, 1) + BARE.format(n=5, d=3))),
    "predict after set_params n_kernels=-1": (
        lambda cls, fitted: cls(**FAST).fit(X4, Y4).set_params(
            n_kernels=-1).predict(X4), ValueError,
        lambda name: _exact(
            f"The 'n_kernels' parameter of {name} must be None or an int in "
            "the range [1, inf). Got -1 instead.")),
    "decision_function after set_params window": (
        lambda cls, fitted: cls(**FAST).fit(X4, Y4).set_params(
            metric_params={"window": "wide"}).decision_function(X4), TypeError,
        lambda name: _exact("window must be None or a fraction in [0, 1], "
                            "got str.")),
    "fit metric_params radius float": (
        _fit_case(X4, Y4, metric_params={"radius": 1.5}), TypeError,
        lambda name: _exact("radius must be None or an int number of samples, "
                            "got float.")),
}

BARE = (" X reads as {n} univariate series of {d} samples: if it is one "
        "trajectory of shape ({n}, {d}) (n_samples, n_channels), wrap it in a "
        "list, [x] (or x[None] for an array).")


def _channels_message(name, n):
    return (f"X has {n} channels, but {name} was fitted on trajectories with "
            "3 channels.")


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("case", list(CLASSIFIER_CASES))
# scikit-learn's check of the label NaN casts it to an integer first
@pytest.mark.filterwarnings(
    "ignore:invalid value encountered in cast:RuntimeWarning")
def test_classifiers(case, Classifier, fitted):
    call, error, match = CLASSIFIER_CASES[case]
    with pytest.raises(error, match=match(Classifier.__name__)):
        call(Classifier, fitted)


def test_dba_classifier_n_jobs_float():
    with pytest.raises(ValueError, match=_exact(
            "The 'n_jobs' parameter of DBAPrototypeClassifier must be None or an "
            "instance of 'int'. Got 1.5 instead.")):
        DBAPrototypeClassifier(n_jobs=1.5, **FAST).fit(X4, Y4)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_predict_of_one_bare_pose_trajectory_suggests_a_list(Classifier):
    rng = np.random.default_rng(9)
    poses = [np.hstack([np.cumsum(rng.normal(size=(n, 3)), axis=0),
                        np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))]) for n in (6, 9)]
    clf = Classifier(**FAST).fit(poses, ["a", "b"])
    with pytest.raises(ValueError, match=_exact(
            f"X has 1 channels, but {Classifier.__name__} was fitted on "
            "trajectories with 7 channels." + BARE.format(n=9, d=7))):
        clf.predict(poses[1])
    assert clf.predict([poses[1]]).tolist() == ["b"]  # as the hint says
    assert clf.predict(poses[1][None]).tolist() == ["b"]


def test_transformers_and_clusterer_suggest_a_list_for_one_bare_trajectory():
    from skpih import DTWKMeans

    resampler = RBFResampler(n_kernels=4, n_waypoints=8).fit(X4)
    with pytest.raises(ValueError, match=_exact(
            "X has 1 channels, but RBFResampler was fitted on trajectories with 3 channels."
            + BARE.format(n=5, d=3))):
        resampler.transform(A)
    kmeans = DTWKMeans(n_clusters=2, n_kernels=4, n_waypoints=8).fit(X4)
    with pytest.raises(ValueError, match=_exact(
            "X has 1 channels, but DTWKMeans was fitted on trajectories with 3 channels."
            + BARE.format(n=5, d=3))):
        kmeans.predict(A)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_classifiers_take_variable_length_number_lists(Classifier):
    X = [[0.0, 0.1, 0.2, 0.1], [0.0, 0.1, 0.1], [1.0, 1.2, 1.1, 1.0, 1.1],
         [1.0, 1.1, 1.2]]
    clf = Classifier(**FAST).fit(X, ["low", "low", "high", "high"])
    assert clf.n_channels_in_ == 1
    assert clf.predict([[0.05, 0.1, 0.15], [1.1, 1.1]]).tolist() == ["low", "high"]


# -- experiments, datasets, plotting -------------------------------------------


def test_default_configurations_unknown_parameter():
    with pytest.raises(ValueError, match=_prefix(
            "Invalid parameter 'nope' for estimator")):
        default_configurations(nope=1)


def test_stratified_splits_bad_random_state():
    with pytest.raises(ValueError, match=_exact(
            "'seed' cannot be used to seed a numpy.random.RandomState instance")):
        stratified_splits([0] * 10 + [1] * 10, random_state="seed")


def test_stratified_splits_train_size_float():
    with pytest.raises(TypeError, match=_exact("train_size must be an int, got float.")):
        stratified_splits([0] * 10 + [1] * 10, train_size=2.5)


def test_plot_trajectories_3d_string():
    from skpih.plotting import plot_trajectories_3d

    with pytest.raises(TypeError, match=_exact(
            "X must be a list of trajectories or an array, got str.")):
        plot_trajectories_3d("abc")


def test_plot_trajectories_3d_averages_channels():
    from skpih.plotting import plot_trajectories_3d

    with pytest.raises(ValueError, match=_exact(
            "averages[0] must hold positions (3 channels) or poses (7 channels) to "
            "be plotted in 3-D, got 2 channels.")):
        plot_trajectories_3d([A], averages=[np.zeros((4, 2))])


# The tests below fail on the current code (new bugs, reported): the inputs
# are rejected only by accident, with errors that do not name the argument
# (AttributeError, KeyError, numpy's messages), or are silently accepted.
# They assert only what any fix must give: the documented exception type and
# the argument's name in the message.


def test_stratified_splits_empty_y():
    with pytest.raises(ValueError, match=r"\by\b.*empty|empty.*\by\b"):
        stratified_splits([])


def test_stratified_splits_2d_y():
    # np.unique flattens y: the splits index samples that do not exist
    with pytest.raises(ValueError, match=r"\by\b"):
        stratified_splits(np.arange(8).reshape(4, 2) % 2, n_repeats=1, train_size=1)


@pytest.mark.parametrize("function", [summarize_classification, summarize_novelty])
def test_summaries_of_a_string(function):
    with pytest.raises(TypeError, match="results"):
        function("abc")


@pytest.mark.parametrize("function", [summarize_classification, summarize_novelty])
def test_summaries_of_a_frame_without_the_columns(function):
    with pytest.raises(ValueError, match="results"):
        function(pd.DataFrame({"a": [1]}))


@pytest.mark.parametrize("results", ["abc", {}])
def test_format_markdown_of_something_else(results):
    with pytest.raises((TypeError, ValueError), match="results"):
        format_markdown(results)


@pytest.mark.parametrize("value", [1.5, "a"])
def test_error_type_label_needs_integer_offsets(value):
    # 1.5 gave 'x+1_y0_rx0_ry0_rz0', the label of another error type
    with pytest.raises((TypeError, ValueError), match="dx_mm"):
        error_type_label(value, 0, 0, 0, 0)
