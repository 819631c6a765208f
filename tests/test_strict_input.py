"""What bad input gets, at every public estimator and transformer.

The converter's rules (:mod:`skpih._utils.validation`): strings are a
``TypeError``; a model that read poses reads every later input as poses, and
a zero, NaN or non-unit quaternion there is a ``ValueError`` naming the
trajectory and the sample; magnitudes out of range are a ``ValueError``;
pose positions beyond any workspace get a ``UnitWarning``.
"""

import re
import warnings

import numpy as np
import pytest

from skpih import (
    DBAPrototypeClassifier,
    DTWKMeans,
    QuaternionHemisphere,
    RBFResampler,
    RBFWeightClassifier,
    RBFWeightEncoder,
)
from skpih.exceptions import LayoutWarning, UnitWarning
from skpih.metrics import cdist_dtw, dtw, dtw_per_axis, qdtw

from _data import smooth_pose

FAST = dict(n_kernels=6, n_waypoints=20, averaging_params={"max_iter": 3})


def _poses(seed=0, n=6, length=30):
    rng = np.random.default_rng(seed)
    X = [smooth_pose(rng, length + i, scale=0.01, turn=0.5 + 0.2 * (i % 2))
         for i in range(n)]
    for i, x in enumerate(X):
        x[:, :3] += 0.05 * (i % 2)  # two separated classes
    return X, np.array(["a", "b"] * (n // 2))


def _classifiers():
    out = []
    for averaging in ("dba", "mean"):
        for metric in ("dtw_per_axis", "dtw", "qdtw"):
            for k in (1, 2, "auto"):
                out.append(DBAPrototypeClassifier(
                    averaging=averaging, metric=metric,
                    n_prototypes_per_class=k, **FAST))
        for k in (1, 2, "auto"):
            out.append(RBFWeightClassifier(averaging=averaging,
                                           n_prototypes_per_class=k, **FAST))
    return out


CLASSIFIERS = _classifiers()
TRANSFORMERS = [RBFResampler(n_kernels=6, n_waypoints=20),
                RBFWeightEncoder(n_kernels=6), QuaternionHemisphere()]
ESTIMATORS = CLASSIFIERS + TRANSFORMERS + [
    DTWKMeans(2, max_iter=2, n_kernels=6, n_waypoints=20)]


def _id(estimator):
    params = estimator.get_params()
    keys = ("averaging", "metric", "n_prototypes_per_class")
    return type(estimator).__name__ + "-" + "-".join(
        str(params[k]) for k in keys if k in params)


def _fit(estimator, X, y):
    if hasattr(estimator, "classes_") or hasattr(estimator, "predict_proba"):
        return estimator.fit(X, y)
    return estimator.fit(X)


QUERIES = {
    "predict": lambda est, Q: est.predict(Q),
    "transform": lambda est, Q: est.transform(Q),
}


@pytest.mark.parametrize("estimator", ESTIMATORS, ids=_id)
def test_numeric_strings_are_a_type_error(estimator):
    X, y = _poses()
    with pytest.raises(TypeError, match="strings"):
        _fit(estimator, [x.astype(str) for x in X], y)
    with pytest.raises(TypeError, match="strings"):
        _fit(estimator, np.array([x[:30] for x in X]).astype(str), y)


@pytest.mark.parametrize("function", [dtw, dtw_per_axis, qdtw])
def test_distances_refuse_numeric_strings(function):
    X, _ = _poses()
    with pytest.raises(TypeError, match="strings"):
        function(X[0].astype(str), X[1])
    with pytest.raises(TypeError, match="strings"):
        cdist_dtw([x.astype(str) for x in X])


@pytest.mark.parametrize("bad, what", [(0.0, "norm 0"), (np.nan, "NaN"),
                                       (2.0, "norm 2")])
@pytest.mark.parametrize("estimator", ESTIMATORS, ids=_id)
def test_a_pose_model_reads_every_query_as_poses(estimator, bad, what):
    X, y = _poses()
    _fit(estimator, X, y)
    assert estimator.layout_ == "pose"
    query = X[1].copy()
    query[7, 3:] = bad if bad != 2.0 else 2.0 * query[7, 3:]
    method = "transform" if hasattr(estimator, "transform") else "predict"
    methods = [method] + (["predict", "predict_proba", "score_samples",
                           "decision_function", "predict_prefix"]
                          if hasattr(estimator, "predict_proba") else [])
    for name in methods:
        with warnings.catch_warnings():
            warnings.simplefilter("error", LayoutWarning)
            with pytest.raises(ValueError, match=re.escape("X[0]")) as info:
                getattr(estimator, name)([query])
        assert "sample 7" in str(info.value)
        assert what in str(info.value) or what == "norm 0"


def test_fit_refuses_a_pose_set_with_one_zero_quaternion():
    X, y = _poses()
    X[3] = X[3].copy()
    X[3][11, 3:] = 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("error", LayoutWarning)
        with pytest.raises(ValueError, match=r"X\[3\].*sample 11"):
            DBAPrototypeClassifier(**FAST).fit(X, y)


def test_seven_generic_channels_stay_generic_with_a_warning():
    rng = np.random.default_rng(1)
    X = [rng.normal(size=(20, 7)) for _ in range(4)]
    with pytest.warns(LayoutWarning, match="7 generic channels"):
        clf = DBAPrototypeClassifier(**FAST).fit(X, [0, 0, 1, 1])
    assert clf.layout_ == "generic"


@pytest.mark.parametrize("estimator", ESTIMATORS, ids=_id)
def test_magnitudes_below_the_bound_are_refused(estimator):
    X, y = _poses()
    tiny = [np.hstack([1e-300 * x[:, :3], x[:, 3:]]) for x in X]
    with pytest.raises(ValueError, match="1e-100"):
        _fit(estimator, tiny, y)


def test_scaled_data_above_the_bound_classify_alike():
    rng = np.random.default_rng(2)
    X = [np.cumsum(rng.normal(size=(25, 2)), axis=0) + 3 * (i % 2)
         for i in range(8)]
    y = np.arange(8) % 2
    reference = DBAPrototypeClassifier(**FAST).fit(X, y)
    scaled = DBAPrototypeClassifier(**FAST).fit([1e-90 * x for x in X], y)
    queries = [x + 0.1 for x in X]
    assert np.array_equal(reference.predict(queries),
                          scaled.predict([1e-90 * q for q in queries]))
    np.testing.assert_allclose(scaled.transform([1e-90 * q for q in queries]),
                               1e-90 * reference.transform(queries),
                               rtol=1e-9)


def test_magnitudes_above_the_bound_are_refused():
    X, y = _poses()
    with pytest.raises(ValueError, match="1e\\+100"):
        DBAPrototypeClassifier(**FAST).fit(
            [np.hstack([1e101 * x[:, :3], x[:, 3:]]) for x in X], y)


@pytest.mark.parametrize("estimator", ESTIMATORS, ids=_id)
def test_positions_beyond_any_workspace_warn(estimator):
    X, y = _poses()
    millimetres = [np.hstack([1000 * (x[:, :3] + [0.45, 0.0, 0.15]),
                              x[:, 3:]]) for x in X]
    with pytest.warns(UnitWarning, match="position_unit='mm'"):
        _fit(estimator, millimetres, y)


def test_positions_within_the_workspace_do_not_warn():
    X, y = _poses()
    metres = [np.hstack([x[:, :3] + [0.45, 0.0, 0.15], x[:, 3:]]) for x in X]
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnitWarning)
        DBAPrototypeClassifier(**FAST).fit(metres, y)


def _flat(text):
    return " ".join(text.split())


def test_the_readme_and_the_converter_say_what_bad_input_gets():
    from pathlib import Path

    import skpih._utils.validation as converter

    readme = _flat((Path(__file__).parents[1] / "README.md").read_text())
    for sentence in (
            "a string (even a numeric one) gets a `TypeError`",
            "a non-unit quaternion in a pose model gets a `ValueError`",
            "magnitudes out of range (above 1e100, or all below 1e-100) get "
            "a `ValueError`",
            "pose positions beyond 10 m from the origin, the likely trace of "
            "millimetres, get a `UnitWarning`"):
        assert sentence in readme
    doc = _flat(converter.__doc__)
    for sentence in ("a string (numeric or not), a dict, None, or an array "
                     "of strings or objects: a ``TypeError``",
                     "magnitudes out of range: a ``ValueError``",
                     ":class:`~skpih.exceptions.UnitWarning`"):
        assert sentence in doc
    assert converter.MAX_ABS_VALUE == 1e100
    assert converter.MIN_ABS_VALUE == 1e-100
    assert converter.WORKSPACE_RADIUS == 10.0
