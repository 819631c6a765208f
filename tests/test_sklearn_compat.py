"""The estimators inside scikit-learn workflows.

Estimator checks (2-D input = a set of univariate series), Pipeline with the
preprocessing transformers, cross-validation, grid search (also with
n_jobs=2), clone and parameters.
"""

import numpy as np
import pytest
from numpy.testing import assert_array_equal
from sklearn.base import BaseEstimator, clone
from sklearn.model_selection import GridSearchCV, StratifiedKFold, cross_val_score
from sklearn.pipeline import Pipeline
from sklearn.utils.estimator_checks import check_estimator, parametrize_with_checks

import skpih
from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier

FAST = dict(n_kernels=8, n_waypoints=30, averaging_params={"max_iter": 5})

SHAPES = [
    lambda s: np.column_stack([s, 0 * s, 0 * s]),
    lambda s: np.column_stack(
        [0.5 * np.cos(np.pi * s), 0.5 * np.sin(np.pi * s), -0.5 * s]),
    lambda s: np.column_stack([0 * s, s, 0.4 * np.sin(np.pi * s)]),
]


def make_poses(n_per_class, seed=0):
    """Variable-length pose demonstrations of three shapes, random q signs."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    X, y = [], []
    for c, shape in enumerate(SHAPES):
        for _ in range(n_per_class):
            n = int(rng.integers(35, 60))
            s = np.linspace(0.0, 1.0, n) ** rng.uniform(0.8, 1.25)
            q = Rotation.from_rotvec(np.outer(0.8 * s, np.eye(3)[c])).as_quat(
                scalar_first=True)
            X.append(np.hstack([shape(s) + 0.01 * rng.standard_normal((n, 3)),
                                q * rng.choice([-1.0, 1.0])]))
            y.append(f"type-{c}")
    return X, np.asarray(y)


# The full suite, no expected failure (n_iter_ is the most DBA iterations of
# a prototype, see test_n_iter_counts_the_dba_iterations_of_each_prototype).
@parametrize_with_checks(
    [DBAPrototypeClassifier(**FAST), RBFWeightClassifier(**FAST)],
)
# scikit-learn's check of a NaN target casts it to an integer first
@pytest.mark.filterwarnings(
    "ignore:invalid value encountered in cast:RuntimeWarning")
def test_sklearn_compatible(estimator, check):
    check(estimator)


def _public_estimators():
    return [getattr(skpih, name) for name in skpih.__all__
            if isinstance(getattr(skpih, name), type)
            and issubclass(getattr(skpih, name), BaseEstimator)]


def test_every_public_estimator_is_checked():
    assert {e.__name__ for e in _public_estimators()} == {
        "DBAPrototypeClassifier", "RBFWeightClassifier",
        "DTWNeighborsClassifier", "DTWKMeans",
        "RBFResampler", "RBFWeightEncoder", "QuaternionHemisphere"}


@pytest.mark.parametrize("Estimator", _public_estimators(),
                         ids=lambda e: e.__name__)
# scikit-learn skips its array API check without SCIPY_ARRAY_API, and its
# check of a NaN target casts it to an integer first
@pytest.mark.filterwarnings("ignore::sklearn.exceptions.SkipTestWarning")
@pytest.mark.filterwarnings(
    "ignore:invalid value encountered in cast:RuntimeWarning")
def test_check_estimator_passes_with_the_defaults(Estimator):
    # raises on the first failing check; no check is expected to fail
    check_estimator(Estimator())


@pytest.mark.parametrize("Classifier", [DBAPrototypeClassifier, RBFWeightClassifier])
def test_pipeline_on_variable_length_poses(Classifier):
    from skpih.preprocessing import QuaternionHemisphere, RBFResampler

    X, y = make_poses(4, seed=0)
    Xt, yt = make_poses(3, seed=1)
    pipe = Pipeline([
        ("quat", QuaternionHemisphere()),
        ("resample", RBFResampler(n_kernels=8, n_waypoints=40)),
        ("clf", Classifier(**FAST)),
    ])
    pipe.fit(X, y)
    assert pipe.score(Xt, yt) == 1.0
    assert pipe.predict_proba(Xt).shape == (len(Xt), 3)
    assert pipe.transform(Xt).shape == (len(Xt), 3)  # distances to prototypes


@pytest.mark.parametrize("Classifier", [DBAPrototypeClassifier, RBFWeightClassifier])
def test_cross_val_score_stratified(Classifier):
    X, y = make_poses(5, seed=2)
    scores = cross_val_score(
        Classifier(**FAST), X, y,
        cv=StratifiedKFold(n_splits=5, shuffle=True, random_state=0),
    )
    assert scores.shape == (5,)
    assert scores.min() == 1.0


@pytest.mark.parametrize("n_jobs", [None, 2])
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_grid_search(n_jobs):
    X, y = make_poses(4, seed=3)
    grid = GridSearchCV(
        DBAPrototypeClassifier(**FAST),
        {
            "n_kernels": [6, 8],
            "metric_params": [None, {"window": 0.2}],
            "averaging": ["dba", "mean"],
            "novelty_threshold": [None, "auto"],
        },
        cv=StratifiedKFold(n_splits=2, shuffle=True, random_state=0),
        n_jobs=n_jobs,
    ).fit(X, y)
    assert len(grid.cv_results_["params"]) == 16
    assert np.all(np.isfinite(grid.cv_results_["mean_test_score"]))
    assert grid.best_score_ == 1.0
    assert_array_equal(grid.predict(X), y)


@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_grid_search_rbf_classifier_novelty_parameters():
    X, y = make_poses(8, seed=4)
    grid = GridSearchCV(
        RBFWeightClassifier(novelty_threshold="auto", **FAST),
        {"novelty_alpha": [0.1, 0.3, 0.6],
         "novelty_score": ["neighbors", "prototype"]},
        cv=StratifiedKFold(n_splits=2, shuffle=True, random_state=0),
        n_jobs=2,
    ).fit(X, y)
    scores = {
        (p["novelty_score"], p["novelty_alpha"]): s
        for p, s in zip(grid.cv_results_["params"],
                        grid.cv_results_["mean_test_score"])
    }
    assert len(scores) == 6
    # the test folds hold known classes only: a higher alpha flags more of
    # them as novel (the same calibration, a lower threshold), so the
    # accuracy cannot rise with it
    for score in ("neighbors", "prototype"):
        assert scores[score, 0.1] >= scores[score, 0.3] >= scores[score, 0.6]
    assert scores["neighbors", 0.6] < scores["neighbors", 0.1], scores


@pytest.mark.parametrize("Classifier", [DBAPrototypeClassifier, RBFWeightClassifier])
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_clone_and_params(Classifier):
    X, y = make_poses(3, seed=5)
    clf = Classifier(n_kernels=7, novelty_threshold="auto", random_state=1)
    params = clf.get_params()
    assert params["n_kernels"] == 7 and params["novelty_threshold"] == "auto"
    assert list(params) == sorted(Classifier().get_params())
    copy = clone(clf)
    assert copy.get_params() == params and copy is not clf
    clf.set_params(**FAST).fit(X, y)
    fitted_copy = clone(clf)
    assert not hasattr(fitted_copy, "prototypes_")
    assert_array_equal(fitted_copy.fit(X, y).predict(X), clf.predict(X))
    with pytest.raises(ValueError, match="Invalid parameter 'kernels'"):
        clf.set_params(kernels=3)


def test_signatures_keep_the_documented_order():
    import inspect

    dba_names = list(inspect.signature(DBAPrototypeClassifier).parameters)
    assert dba_names == [
        "averaging", "averaging_params", "n_prototypes_per_class",
        "max_prototypes_per_class", "metric", "metric_params", "n_kernels",
        "n_waypoints", "novelty_threshold", "novelty_alpha", "novelty_score",
        "temperature", "layout", "quaternion_order", "sampling_rate",
        "n_jobs", "random_state", "memory",
    ]
    rbf_names = list(inspect.signature(RBFWeightClassifier).parameters)
    assert rbf_names == [
        name for name in dba_names if name not in ("metric", "n_jobs")]
    for Classifier in (DBAPrototypeClassifier, RBFWeightClassifier):
        parameters = inspect.signature(Classifier).parameters.values()
        assert all(p.kind is inspect.Parameter.KEYWORD_ONLY
                   for p in parameters)
        assert Classifier().get_params()["temperature"] == "auto"
        with pytest.raises(TypeError):
            Classifier("dba")  # keyword-only
    defaults = DBAPrototypeClassifier().get_params()
    assert defaults["averaging"] == "dba" and defaults["metric"] == "dtw_per_axis"
    assert defaults["n_kernels"] == 25 and defaults["n_waypoints"] == 150
    assert defaults["averaging_params"] is None
    assert defaults["metric_params"] is None


@pytest.mark.parametrize("Classifier", [DBAPrototypeClassifier, RBFWeightClassifier])
def test_n_iter_counts_the_dba_iterations_of_each_prototype(Classifier):
    X, y = make_poses(4, seed=6)
    clf = Classifier(n_kernels=8, n_waypoints=30,
                     averaging_params={"max_iter": 4, "tol": 0.0}).fit(X, y)
    assert clf.prototype_n_iter_.shape == (clf.prototypes_.shape[0],)
    assert np.all((clf.prototype_n_iter_ >= 1) & (clf.prototype_n_iter_ <= 4))
    assert clf.n_iter_ == clf.prototype_n_iter_.max()
    assert isinstance(clf.n_iter_, int)
    # a tolerance of 1 stops DBA after its first update; max_iter=1 too
    for params in (dict(max_iter=4, tol=1.0), dict(max_iter=1, tol=0.0)):
        one = Classifier(n_kernels=8, n_waypoints=30,
                         averaging_params=params).fit(X, y)
        assert_array_equal(one.prototype_n_iter_, 1)
    # several prototypes per class: one count each (their last DBA)
    multi = Classifier(n_prototypes_per_class=2, random_state=0,
                       averaging_params={"max_iter": 3}, n_kernels=8,
                       n_waypoints=30).fit(X, y)
    assert multi.prototype_n_iter_.shape == (6,)
    assert np.all((multi.prototype_n_iter_ >= 1) & (multi.prototype_n_iter_ <= 3))
    # the mean runs no DBA
    mean = Classifier(averaging="mean", **FAST).fit(X, y)
    assert_array_equal(mean.prototype_n_iter_, 0) and mean.n_iter_ == 0


def test_n_features_in_is_the_table_width_in_every_estimator():
    """A 2-D table of univariate series: n_features_in_ is its column count
    in the transformers, the clusterer and the classifiers alike; lists of
    trajectories set none."""
    from skpih import DTWKMeans
    from skpih.preprocessing import RBFResampler, RBFWeightEncoder

    rng = np.random.default_rng(7)
    table = np.cumsum(rng.normal(size=(8, 17)), axis=1)
    y = np.repeat([0, 1], 4)
    estimators = [RBFResampler(**FAST_RESAMPLING), RBFWeightEncoder(n_kernels=8),
                  DTWKMeans(n_clusters=2, **FAST_RESAMPLING),
                  DBAPrototypeClassifier(**FAST), RBFWeightClassifier(**FAST)]
    for estimator in estimators:
        assert estimator.fit(table, y).n_features_in_ == 17
        X, _ = make_poses(2, seed=8)
        assert not hasattr(estimator.fit(X, np.repeat([0, 1, 2], 2)),
                           "n_features_in_")


FAST_RESAMPLING = dict(n_kernels=8, n_waypoints=30)
