"""The barycenter cache: the ``memory`` parameter of the classifiers and of
``dtw_kmeans``, and the experiments' in-process cache.

A cache must never change a result: every fit with a cache is compared with
the same fit without one. The sharing itself is checked by counting the
barycenters actually computed.
"""

import threading
import time

import joblib
import numpy as np
import pytest
from numpy.testing import assert_array_equal
from sklearn.utils._param_validation import InvalidParameterError

import skpih._core.averaging as averaging_module
from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.clustering import dtw_kmeans
from skpih.experiments._cache import SharedMemory

from _data import FAST, make_set  # tests/ is on sys.path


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
    lambda **kw: RBFWeightClassifier(orientation="qdtw", **FAST, **kw),
])
def test_a_cache_changes_no_result(data, make, tmp_path):
    X, y = data
    plain = make(novelty_threshold="auto").fit(X, y)
    memory = joblib.Memory(tmp_path, verbose=0)
    cold = make(novelty_threshold="auto", memory=memory).fit(X, y)
    warm = make(novelty_threshold="auto", memory=str(tmp_path)).fit(X, y)
    for clf in (cold, warm):
        _assert_same_fit(clf, plain)
        assert_array_equal(clf.predict(X), plain.predict(X))
        assert_array_equal(clf.transform(X), plain.transform(X))


def test_classifiers_differing_in_the_similarity_share_barycenters(
        data, computed):
    X, y = data
    memory = SharedMemory()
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


def test_averaging_parameters_are_part_of_the_key(data, computed):
    X, y = data
    memory = SharedMemory()
    DBAPrototypeClassifier(**FAST, memory=memory).fit(X, y)
    other = DBAPrototypeClassifier(**{**FAST, "max_iter": 2}, memory=memory)
    other.fit(X, y)
    assert computed == [5] * 6
    _assert_same_fit(other, DBAPrototypeClassifier(**{**FAST, "max_iter": 2})
                     .fit(X, y))


def test_leave_one_out_fits_reuse_the_clusters_they_share(data, computed):
    """Multi-modal novelty thresholds: the k-means runs on leave-one-out
    subsets meet clusters already averaged."""
    X, y = data
    params = dict(n_prototypes_per_class=2, novelty_threshold="auto",
                  random_state=0, **FAST)
    DBAPrototypeClassifier(**params).fit(X, y)
    uncached = len(computed)
    computed.clear()
    DBAPrototypeClassifier(**params, memory=SharedMemory()).fit(X, y)
    assert 0 < len(computed) < uncached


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
    clf.set_params(memory=SharedMemory()).partial_fit(X[10:], y[10:])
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


def test_shared_memory_returns_copies():
    memory = SharedMemory()
    calls = []

    def make(n):
        calls.append(n)
        return np.arange(n, dtype=float), [n]

    first = memory.cache(make)(3)
    first[0][:] = -1.0
    first[1].append(99)
    again = memory.cache(make)(3)
    assert_array_equal(again[0], [0.0, 1.0, 2.0])
    assert again[1] == [3]
    assert calls == [3]
    memory.cache(make)(4)
    assert calls == [3, 4]


def test_shared_memory_computes_a_contended_entry_once():
    memory = SharedMemory()
    calls = []

    def slow(x):
        calls.append(x)
        time.sleep(0.2)
        return x * 2

    cached = memory.cache(slow)
    results = []
    threads = [threading.Thread(target=lambda: results.append(cached(21)))
               for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert results == [42] * 4
    assert calls == [21]


def test_shared_memory_tells_functions_apart():
    memory = SharedMemory()

    def double(x):
        return 2 * x

    def triple(x):
        return 3 * x

    assert memory.cache(double)(5) == 10
    assert memory.cache(triple)(5) == 15


def _cache_in_worker(memory, n):
    """Cache ``np.ones(n)`` through ``memory``: its entry count and the pid."""
    import os

    memory.cache(np.ones)(n)
    return len(memory._entries), os.getpid()


def test_shared_memory_is_a_handle_and_one_cache_per_process():
    import copy
    import pickle

    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    memory = SharedMemory()
    memory.cache(np.ones)(3)
    clf = DBAPrototypeClassifier(memory=memory)
    assert copy.deepcopy(clf).memory is memory
    # pickled, it is a name: in this process the same cache
    assert pickle.loads(pickle.dumps(memory)) is memory
    # in a worker process: empty at first, then kept across the tasks there
    fresh = SharedMemory()
    with ProcessPoolExecutor(
            max_workers=1,
            mp_context=multiprocessing.get_context("spawn")) as executor:
        first = executor.submit(_cache_in_worker, fresh, 3).result()
        second = executor.submit(_cache_in_worker, fresh, 4).result()
        other = executor.submit(_cache_in_worker, memory, 5).result()
    assert first[0] == 1 and second == (2, first[1])
    assert fresh._entries == {}  # the worker's entries stay there
    assert other[0] == 1  # another cache: empty there at first


def test_a_grid_search_over_the_similarity_averages_once_per_fold(
        data, computed, tmp_path):
    """The user guide's example: with a joblib.Memory, GridSearchCV's clones
    share the barycenters of each training fold."""
    from sklearn.model_selection import GridSearchCV, StratifiedKFold

    X, y = data
    search = GridSearchCV(
        DBAPrototypeClassifier(**FAST, memory=joblib.Memory(tmp_path,
                                                            verbose=0)),
        {"metric": ["dtw_per_axis", "qdtw"], "resample_queries": [True, False]},
        cv=StratifiedKFold(2))
    search.fit(X, y)
    n_classes = 3
    assert len(computed) == 2 * n_classes + n_classes  # 2 folds, the refit
    plain = GridSearchCV(
        DBAPrototypeClassifier(**FAST),
        {"metric": ["dtw_per_axis", "qdtw"], "resample_queries": [True, False]},
        cv=StratifiedKFold(2)).fit(X, y)
    np.testing.assert_array_equal(search.cv_results_["mean_test_score"],
                                  plain.cv_results_["mean_test_score"])


def test_shared_memory_made_here_lives_only_as_long_as_its_users():
    import gc
    import pickle
    import weakref

    memory = SharedMemory()
    token = pickle.dumps(memory)
    alive = weakref.ref(memory)
    del memory
    gc.collect()
    assert alive() is None  # the registry does not keep it
    assert pickle.loads(token)._entries == {}  # a new, empty one


def test_cache_entries_leave_the_demonstrations_to_the_fit(data):
    # a class's entry is keyed by its demonstrations: the entry does not
    # keep them (a cache would hold every fit's data), the fit does
    from skpih.classification._state import ClassState

    X, y = data
    memory = SharedMemory()
    clf = DBAPrototypeClassifier(**FAST, memory=memory).fit(X[:8], y[:8])
    states = [v for v in memory._entries.values() if isinstance(v, ClassState)]
    assert len(states) == 2 and all(s.demos is None for s in states)
    # partial_fit goes on from the fit's own demonstrations (a known class)
    assert y[8] == y[9] == y[7]
    clf.partial_fit(X[8:10], y[8:10])
    _assert_same_fit(clf, DBAPrototypeClassifier(**FAST).fit(X[:10], y[:10]))


def _count_and_cache(memory, log, n, barrier=None):
    """In a worker: cache ``np.arange(n)`` through ``memory`` (after the
    other party of ``barrier`` has come too), logging each computation to
    the file ``log``; the value and the pid."""
    import os
    import time

    def compute(n):
        with open(log, "a") as handle:
            handle.write(f"{os.getpid()}\n")
        time.sleep(0.5)  # the other party asks meanwhile
        return np.arange(n)

    compute.__qualname__ = "compute"  # one function for the key
    if barrier is not None:
        barrier.wait(timeout=120)
    return memory.cache(compute)(n).tolist(), os.getpid()


def _pid_after(seconds):
    import os
    import time

    time.sleep(seconds)
    return os.getpid()


def test_shared_memory_workers_share_their_entries(tmp_path):
    """An entry computed in one worker is read by another; two workers
    asking for one entry at once compute it once (the other waits)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    log = tmp_path / "computed.txt"
    memory = SharedMemory()
    context = multiprocessing.get_context("spawn")
    with context.Manager() as manager, ProcessPoolExecutor(
            max_workers=2, mp_context=context) as executor:
        while len({f.result() for f in [executor.submit(_pid_after, 0.3)
                                        for _ in range(2)]}) < 2:
            pass  # both workers started
        first = executor.submit(_count_and_cache, memory, log, 5).result()
        barrier = manager.Barrier(2)
        both = [executor.submit(_count_and_cache, memory, log, 7, barrier)
                for _ in range(2)]
        both = [future.result() for future in both]
        again = [executor.submit(_count_and_cache, memory, log, 5)
                 for _ in range(4)]
        again = [future.result() for future in again]
    assert first[0] == list(range(5))
    assert [value for value, _ in both] == [list(range(7))] * 2
    assert len({pid for _, pid in both}) == 2  # at once, in both workers
    assert [value for value, _ in again] == [list(range(5))] * 4
    computed = log.read_text().split()
    assert len(computed) == 2, computed  # arange(5) once, arange(7) once


def test_shared_memory_store_is_removed_with_its_cache():
    import gc
    import os
    import pickle

    memory = SharedMemory()
    assert memory._store is None  # made only when sent to another process
    pickle.dumps(memory)
    store = memory._store
    assert os.path.isdir(store)
    del memory
    gc.collect()
    assert not os.path.exists(store)


def test_shared_memory_without_its_store_computes_in_the_worker(tmp_path):
    """A store that is gone (its experiment has ended) is not used: the
    worker computes the entry itself."""
    import multiprocessing
    import shutil
    from concurrent.futures import ProcessPoolExecutor

    log = tmp_path / "computed.txt"
    memory = SharedMemory()
    with ProcessPoolExecutor(
            max_workers=1,
            mp_context=multiprocessing.get_context("spawn")) as executor:
        assert executor.submit(_count_and_cache, memory, log, 3).result()[0] \
            == [0, 1, 2]
        shutil.rmtree(memory._store)
        assert executor.submit(_count_and_cache, memory, log, 4).result()[0] \
            == [0, 1, 2, 3]
    assert len(log.read_text().split()) == 2
