"""The barycenter cache: the ``memory`` parameter of the classifiers and of
``dtw_kmeans``, and the experiments' in-process cache (``TaskMemory``).

A cache must never change a result: every fit with a cache is compared with
the same fit without one. The sharing itself is checked by counting the
barycenters actually computed.
"""

import joblib
import numpy as np
import pytest
from numpy.testing import assert_array_equal
from sklearn.utils._param_validation import InvalidParameterError

import skpih._core.averaging as averaging_module
from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.clustering import dtw_kmeans
from skpih.experiments._tasks import TaskMemory

from _data import FAST, fast, make_set  # tests/ is on sys.path


@pytest.fixture(scope="module")
def data():
    return make_set(["line", "arc", "lift"], 5, seed=3, pose=True)


@pytest.fixture
def computed(monkeypatch):
    """Lengths of the demonstration sets whose DBA is actually computed."""
    sizes = []

    medoid_dba = averaging_module.medoid_dba

    def counting_dba(trajectories, layout, spec):
        sizes.append(len(trajectories))
        return medoid_dba(trajectories, layout, spec)

    monkeypatch.setattr(averaging_module, "medoid_dba", counting_dba)
    return sizes


def _fitted_state(clf):
    state = {"prototypes": clf.prototypes_, "labels": clf.prototype_labels_,
             "temperature": clf.temperature_}
    if hasattr(clf, "thresholds_"):
        state["thresholds"] = clf.thresholds_
    return state


def _assert_same_fit(a, b):
    sa, sb = _fitted_state(a), _fitted_state(b)
    assert sa.keys() == sb.keys()
    for key in sa:
        assert_array_equal(sa[key], sb[key], err_msg=key)


@pytest.mark.parametrize("make", [
    lambda **kw: DBAPrototypeClassifier(**FAST, **kw),
    lambda **kw: DBAPrototypeClassifier(metric="qdtw", **FAST, **kw),
    lambda **kw: RBFWeightClassifier(**FAST, **kw),
    lambda **kw: DBAPrototypeClassifier(n_prototypes_per_class=2,
                                        random_state=0, **FAST, **kw),
    lambda **kw: RBFWeightClassifier(**fast(orientation="qdtw"), **kw),
])
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_a_cache_changes_no_result(data, make, tmp_path):
    X, y = data
    plain = make(novelty_threshold="auto").fit(X, y)
    memory = joblib.Memory(tmp_path, verbose=0)
    cold = make(novelty_threshold="auto", memory=memory).fit(X, y)
    warm = make(novelty_threshold="auto", memory=str(tmp_path)).fit(X, y)
    task = make(novelty_threshold="auto", memory=TaskMemory()).fit(X, y)
    for clf in (cold, warm, task):
        _assert_same_fit(clf, plain)
        assert_array_equal(clf.predict(X), plain.predict(X))
        assert_array_equal(clf.transform(X), plain.transform(X))


def test_classifiers_differing_in_the_similarity_share_barycenters(
        data, computed):
    X, y = data
    memory = TaskMemory()
    for clf in (DBAPrototypeClassifier(**FAST, memory=memory),
                DBAPrototypeClassifier(metric="qdtw", **FAST, memory=memory),
                RBFWeightClassifier(**FAST, memory=memory)):
        clf.fit(X, y)
    assert computed == [5, 5, 5]  # one DBA per class, for all three
    computed.clear()
    for clf in (DBAPrototypeClassifier(**FAST),
                RBFWeightClassifier(**FAST)):
        clf.fit(X, y)
    assert computed == [5] * 6  # without a cache: every fit averages


def test_a_class_fit_is_cached_whole(data, monkeypatch):
    import functools

    import skpih.classification._prototypes as prototypes

    X, y = data
    calls = []
    fit_class = prototypes.fit_class

    @functools.wraps(fit_class)
    def counting_fit(*args, **kwargs):
        calls.append(1)
        return fit_class(*args, **kwargs)

    monkeypatch.setattr(prototypes, "fit_class", counting_fit)
    memory = TaskMemory()
    # a class's seed is part of its fit: a fixed random_state
    first = DBAPrototypeClassifier(**FAST, random_state=0,
                                   memory=memory).fit(X, y)
    assert len(calls) == 3  # one per class
    again = DBAPrototypeClassifier(**FAST, random_state=0,
                                   memory=memory).fit(X, y)
    assert len(calls) == 3  # every class from the cache
    _assert_same_fit(again, first)
    # another comparison is another fit of each class
    RBFWeightClassifier(**FAST, random_state=0, memory=memory).fit(X, y)
    assert len(calls) == 6


def test_a_warm_disk_cache_averages_nothing(data, computed, tmp_path):
    X, y = data
    memory = joblib.Memory(tmp_path, verbose=0)
    cold = DBAPrototypeClassifier(**FAST, memory=memory).fit(X, y)
    assert computed == [5, 5, 5]
    computed.clear()
    warm = DBAPrototypeClassifier(**FAST, memory=memory).fit(X, y)
    assert computed == []
    _assert_same_fit(warm, cold)


def test_averaging_parameters_are_part_of_the_key(data, computed):
    X, y = data
    memory = TaskMemory()
    DBAPrototypeClassifier(**FAST, memory=memory).fit(X, y)
    other = DBAPrototypeClassifier(**fast(max_iter=2), memory=memory)
    other.fit(X, y)
    assert computed == [5] * 6
    _assert_same_fit(other, DBAPrototypeClassifier(**fast(max_iter=2))
                     .fit(X, y))


def test_dtw_kmeans_with_a_cache(data, tmp_path, computed):
    X, _ = data
    params = dict(random_state=1, n_kernels=8, n_waypoints=20,
                  max_iter_barycenter=4)
    expected = dtw_kmeans(X[:5], 2, **params)
    n_uncached = len(computed)
    assert n_uncached >= 2  # one DBA per cluster and k-means round
    memory = joblib.Memory(tmp_path, verbose=0)
    for n_computed in (2 * n_uncached, 2 * n_uncached):
        labels, centroids = dtw_kmeans(X[:5], 2, memory=memory, **params)
        assert_array_equal(labels, expected[0])
        assert_array_equal(centroids, expected[1])
        assert len(computed) == n_computed  # cold: computed; warm: loaded


def test_changing_only_the_cache_does_not_refit_every_class(data, computed):
    X, y = data
    clf = DBAPrototypeClassifier(**FAST).fit(X[:10], y[:10])
    computed.clear()
    clf.set_params(memory=TaskMemory()).partial_fit(X[10:], y[10:])
    assert computed == [5]  # only the new class


@pytest.mark.parametrize("memory", [3, 1.5, object()])
def test_bad_memory_is_rejected_by_name(data, memory):
    X, y = data
    for clf in (DBAPrototypeClassifier(**FAST, memory=memory),
                RBFWeightClassifier(**FAST, memory=memory)):
        with pytest.raises(InvalidParameterError, match="'memory' parameter"):
            clf.fit(X, y)
    with pytest.raises(InvalidParameterError, match="'memory' parameter"):
        dtw_kmeans(X[:4], 2, memory=memory)


def test_task_memory_tells_functions_apart():
    memory = TaskMemory()

    def double(x):
        return 2 * x

    def triple(x):
        return 3 * x

    assert memory.cache(double)(5) == 10
    assert memory.cache(triple)(5) == 15


def test_task_memory_is_shared_by_copies_and_clones():
    import copy

    from sklearn.base import clone

    memory = TaskMemory()
    clf = DBAPrototypeClassifier(memory=memory)
    assert copy.deepcopy(clf).memory is memory
    assert clone(clf).memory is memory


def test_a_grid_search_over_the_similarity_averages_once_per_fold(
        data, computed, tmp_path):
    """The user guide's example: with a joblib.Memory, GridSearchCV's clones
    share the barycenters of each training fold."""
    from sklearn.model_selection import GridSearchCV, StratifiedKFold

    X, y = data
    search = GridSearchCV(
        DBAPrototypeClassifier(**FAST, memory=joblib.Memory(tmp_path,
                                                            verbose=0)),
        {"metric": ["dtw_per_axis", "qdtw", "dtw"]},
        cv=StratifiedKFold(2))
    search.fit(X, y)
    n_classes = 3
    assert len(computed) == 2 * n_classes + n_classes  # 2 folds, the refit
    plain = GridSearchCV(
        DBAPrototypeClassifier(**FAST),
        {"metric": ["dtw_per_axis", "qdtw", "dtw"]},
        cv=StratifiedKFold(2)).fit(X, y)
    np.testing.assert_array_equal(search.cv_results_["mean_test_score"],
                                  plain.cv_results_["mean_test_score"])


def test_partial_fit_through_a_cache_equals_a_fresh_fit(data):
    X, y = data
    clf = DBAPrototypeClassifier(**FAST, memory=TaskMemory()).fit(X[:8], y[:8])
    # partial_fit goes on from the fit's own demonstrations (a known class)
    assert y[8] == y[9] == y[7]
    clf.partial_fit(X[8:10], y[8:10])
    _assert_same_fit(clf, DBAPrototypeClassifier(**FAST).fit(X[:10], y[:10]))
