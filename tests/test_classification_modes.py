"""The number of prototypes per class: k-medoids, the silhouette rule and
``n_prototypes_per_class="auto"`` in both classifiers.

The silhouette reference is written out here from its definition
(Rousseeuw 1987): ``a(i)`` the mean distance to the own cluster's other
points, ``b(i)`` the smallest mean distance to another cluster,
``s(i) = (b - a) / max(a, b)``.
"""

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal
from scipy.spatial.distance import cdist
from sklearn.utils._param_validation import InvalidParameterError

from skpih.barycenters import dba
from skpih.classification import DBAPrototypeClassifier
from skpih._core.modes import SILHOUETTE_THRESHOLD, choose_n_modes, k_medoids

from _data import CLASSIFIERS, FAST, make_set  # tests/ is on sys.path

pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.CalibrationWarning")


def _silhouette(D, labels):
    s = []
    for i in range(len(D)):
        own = (labels == labels[i]) & (np.arange(len(D)) != i)
        a = D[i, own].mean()
        b = min(D[i, labels == c].mean() for c in np.unique(labels)
                if c != labels[i])
        s.append((b - a) / max(a, b))
    return float(np.mean(s))


def _blobs(centres, sizes, seed, spread=0.1):
    rng = np.random.default_rng(seed)
    points = np.concatenate([np.asarray(c) + spread * rng.standard_normal((n, 2))
                             for c, n in zip(centres, sizes)])
    return cdist(points, points)


# ------------------------------------------------------------- k-medoids
@settings(max_examples=60, deadline=None)
@given(n=st.integers(2, 14), k=st.integers(1, 4), seed=st.integers(0, 2**31))
def test_k_medoids_is_a_swap_local_optimum(n, k, seed):
    k = min(k, n)
    points = np.random.default_rng(seed).standard_normal((n, 2))
    D = cdist(points, points)
    medoids, labels = k_medoids(D, k)
    assert len(set(medoids.tolist())) == k
    assert_array_equal(labels, np.argmin(D[:, medoids], axis=1))
    cost = D[:, medoids].min(axis=1).sum()
    for slot in range(k):
        for candidate in set(range(n)) - set(medoids.tolist()):
            trial = medoids.copy()
            trial[slot] = candidate
            assert D[:, trial].min(axis=1).sum() >= cost - 1e-9
    again = k_medoids(D, k)
    assert_array_equal(again[0], medoids)


def test_k_medoids_finds_separated_groups():
    D = _blobs([(0, 0), (5, 0), (0, 5)], [4, 3, 5], seed=0)
    medoids, labels = k_medoids(D, 3)
    assert sorted(np.bincount(labels).tolist()) == [3, 4, 5]
    truth = np.repeat([0, 1, 2], [4, 3, 5])
    for c in range(3):  # every found cluster is one true group
        assert len(set(truth[labels == c])) == 1


# ------------------------------------------------------------- the rule
@pytest.mark.parametrize("centres, sizes, expected", [
    ([(0, 0)], [9], 1),
    ([(0, 0), (4, 0)], [4, 5], 2),
    ([(0, 0), (4, 0), (0, 4)], [3, 3, 3], 3),
    ([(0, 0), (6, 0)], [8, 1], 1),  # a lone outlier is no mode
])
def test_choose_n_modes_on_groups(centres, sizes, expected):
    D = _blobs(centres, sizes, seed=1)
    k, medoids, silhouettes = choose_n_modes(D, max_modes=3)
    assert k == expected
    assert len(medoids) == k
    for j, s in silhouettes.items():
        _, labels = k_medoids(D, j)
        assert s == pytest.approx(_silhouette(D, labels), rel=1e-12)
        assert np.bincount(labels).min() >= 2
    if expected == 1:
        assert all(s < SILHOUETTE_THRESHOLD for s in silhouettes.values())
    else:
        assert silhouettes[k] == max(silhouettes.values()) >= SILHOUETTE_THRESHOLD


def test_choose_n_modes_limits_and_threshold():
    D = _blobs([(0, 0), (4, 0), (0, 4)], [3, 3, 3], seed=2)
    assert choose_n_modes(D, max_modes=1)[0] == 1
    assert choose_n_modes(D, max_modes=2)[0] == 2
    k, _, silhouettes = choose_n_modes(D, max_modes=3)
    assert choose_n_modes(D, 3, threshold=silhouettes[k] + 1e-9)[0] == 1
    # at most n // 2 modes: 5 points, 2 at most
    assert set(choose_n_modes(D[:5, :5], max_modes=3)[2]) <= {2}
    identical = np.zeros((6, 6))
    assert choose_n_modes(identical, 3)[0] == 1


# ------------------------------------------------------------- classifiers
def _two_motion_set(seed=0, n=6):
    """Class "mixed": two clearly different motions, n of each; class
    "single": one motion with noise, 2n corrections."""
    X1, _ = make_set(["line"], n, seed=seed)
    X2, _ = make_set(["arc"], n, seed=seed + 1)
    X3, _ = make_set(["lift"], 2 * n, seed=seed + 2)
    return X1 + X2 + X3, np.array(["mixed"] * (2 * n) + ["single"] * (2 * n))


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_finds_two_motions_and_one(Classifier):
    X, y = _two_motion_set()
    clf = Classifier(n_prototypes_per_class="auto", **FAST).fit(X, y)
    assert_array_equal(clf.classes_, ["mixed", "single"])
    assert_array_equal(clf.n_prototypes_, [2, 1])
    assert len(clf.prototypes_) == 3
    assert_array_equal(clf.prototype_labels_, ["mixed", "mixed", "single"])
    fixed = Classifier(n_prototypes_per_class=1, **FAST).fit(X, y)
    assert_array_equal(fixed.n_prototypes_, [1, 1])
    assert_array_equal(Classifier(n_prototypes_per_class=2, **FAST)
                       .fit(X, y).n_prototypes_, [2, 2])


def test_auto_prototypes_are_the_dba_of_each_motion():
    X, y = _two_motion_set()
    clf = DBAPrototypeClassifier(n_prototypes_per_class="auto", **FAST).fit(X, y)
    expected = [dba(X[:6], max_iter=5, n_kernels=8, n_waypoints=30),
                dba(X[6:12], max_iter=5, n_kernels=8, n_waypoints=30)]
    got = clf.prototypes_[:2]
    order = np.argsort([np.abs(p[:, 1]).sum() for p in got])  # line first
    for g, e in zip(got[order], expected):
        assert_allclose(g, e, rtol=0, atol=1e-12)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_classifies_a_two_motion_class_better_than_one_prototype(Classifier):
    X, y = _two_motion_set(seed=0)
    Xt, yt = _two_motion_set(seed=10, n=4)
    # a third class near the average of the mixed class's two motions
    from _data import SHAPES

    s = np.linspace(0, 1, 40)
    between = [0.5 * (SHAPES["line"](s) + SHAPES["arc"](s))
               + 0.01 * np.random.default_rng(i).standard_normal((40, 3))
               for i in range(8)]
    X, y = X + between[:6], np.concatenate([y, ["between"] * 6])
    Xt, yt = Xt + between[6:], np.concatenate([yt, ["between"] * 2])
    # the mean of the mixed class's two motions is the third class's path
    one = Classifier(averaging="mean", **FAST).fit(X, y)
    auto = Classifier(averaging="mean", n_prototypes_per_class="auto",
                      **FAST).fit(X, y)
    assert auto.n_prototypes_[list(auto.classes_).index("mixed")] == 2
    assert np.mean(auto.predict(Xt) == yt) == 1.0
    assert np.mean(one.predict(Xt) == yt) < 0.9


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_limits(Classifier):
    X, y = _two_motion_set()
    assert_array_equal(Classifier(n_prototypes_per_class="auto",
                                  max_prototypes_per_class=1, **FAST)
                       .fit(X, y).n_prototypes_, [1, 1])
    # three demonstrations: at most 3 // 2 = 1 mode of two members or more
    small = X[:2] + X[6:7] + X[12:15]
    labels = ["mixed"] * 3 + ["single"] * 3
    assert_array_equal(Classifier(n_prototypes_per_class="auto", **FAST)
                       .fit(small, labels).n_prototypes_, [1, 1])
    for bad, name in (({"n_prototypes_per_class": "two"}, "n_prototypes_per_class"),
                      ({"n_prototypes_per_class": 0}, "n_prototypes_per_class"),
                      ({"max_prototypes_per_class": 0}, "max_prototypes_per_class"),
                      ({"max_prototypes_per_class": 2.5}, "max_prototypes_per_class")):
        with pytest.raises(InvalidParameterError, match=f"'{name}' parameter"):
            Classifier(**bad, **FAST).fit(X, y)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_is_deterministic_and_the_same_every_way(Classifier, tmp_path):
    X, y = _two_motion_set()
    Xt, _ = _two_motion_set(seed=10, n=3)
    params = dict(n_prototypes_per_class="auto", **FAST)
    fresh = Classifier(random_state=0, **params).fit(X, y)
    others = [
        Classifier(random_state=123, **params).fit(X, y),
        *([Classifier(n_jobs=2, **params).fit(X, y)]
          if Classifier is DBAPrototypeClassifier else []),
        Classifier(memory=str(tmp_path), **params).fit(X, y),
        Classifier(memory=str(tmp_path), **params).fit(X, y),
        pickle.loads(pickle.dumps(fresh)),
    ]
    for clf in others:
        assert_array_equal(clf.n_prototypes_, fresh.n_prototypes_)
        assert_array_equal(clf.prototypes_, fresh.prototypes_)
        assert_array_equal(clf.transform(Xt), fresh.transform(Xt))


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_partial_fit_chooses_again_only_for_touched_classes(Classifier,
                                                            monkeypatch):
    import skpih.classification._prototypes as state

    X, y = _two_motion_set()
    calls = []
    original = state.choose_n_modes
    monkeypatch.setattr(state, "choose_n_modes",
                        lambda *a, **k: calls.append(1) or original(*a, **k))
    params = dict(n_prototypes_per_class="auto", **FAST)
    first = np.arange(len(y)) < 18  # all of "mixed", half of "single"
    clf = Classifier(**params).partial_fit([x for x, f in zip(X, first) if f],
                                           y[first])
    assert len(calls) == 2
    clf.partial_fit([x for x, f in zip(X, first) if not f], y[~first])
    assert len(calls) == 3  # "single" chose again, "mixed" kept its choice
    fresh = Classifier(**params).fit(X, y)
    assert_array_equal(clf.n_prototypes_, fresh.n_prototypes_)
    assert_array_equal(clf.prototypes_, fresh.prototypes_)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_prototypes_serve_the_prototype_novelty_score(Classifier):
    # one known class whose corrections bulge up or down, and the flat path
    # between them: one prototype (their average) lies on the flat path;
    # the two prototypes "auto" finds do not
    up, _ = make_set(["lift"], 8, seed=20)
    down = [t * [1, 1, -1] for t in make_set(["lift"], 8, seed=21)[0]]
    flat = [t * [1, 1, 0] for t in make_set(["lift"], 8, seed=22)[0]]
    X, y = up + down, ["bulge"] * 16
    params = dict(novelty_threshold="auto", novelty_score="prototype",
                  novelty_alpha=0.1, **FAST)
    one = Classifier(**params).fit(X, y)
    auto = Classifier(n_prototypes_per_class="auto", **params).fit(X, y)
    assert_array_equal(auto.n_prototypes_, [2])
    assert np.mean(one.predict(flat) == "novel") == 0.0
    assert np.mean(auto.predict(flat) == "novel") == 1.0
