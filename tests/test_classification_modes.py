"""The number of prototypes per class: k-medoids, the training-error rule
of :func:`~skpih._core.modes.choose_modes` and
``n_prototypes_per_class="auto"`` in both classifiers.

The rule, as documented: each class's k-medoids partitions for ``k = 1 ..
min(max_modes, n_c)`` stand in for its prototypes; starting from one mode
per class, the classes in turn take the smallest ``k`` that minimises the
number of training demonstrations (of every class) that the nearest medoid
over all classes labels wrongly, the others held, until no class changes.
The error count is written out here by brute force (:func:`_errors`).
"""

import pickle
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal
from scipy.spatial.distance import cdist
from sklearn.utils._param_validation import InvalidParameterError

from skpih._core.modes import choose_modes, k_medoids
from skpih.barycenters import dba
from skpih.classification import DBAPrototypeClassifier
from skpih.preprocessing import RBFResampler
from skpih.rbf import rbf_encode

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # tslearn warns about a missing h5py
    from tslearn.metrics import cdist_dtw as tslearn_cdist_dtw

import _oracles as oracle  # tests/ is on sys.path
from _data import CLASSIFIERS, FAST, SHAPES, make_set

pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.CalibrationWarning")


def _blobs(centres, sizes, seed, spread=0.1):
    rng = np.random.default_rng(seed)
    points = np.concatenate([np.asarray(c) + spread * rng.standard_normal((n, 2))
                             for c, n in zip(centres, sizes)])
    return cdist(points, points)


def _line(*groups):
    """Distances between points on a line, and their labels: ``groups``
    are ``(label, positions)`` pairs."""
    x = np.concatenate([np.asarray(p, float) for _, p in groups])
    labels = np.concatenate([[c] * len(p) for c, p in groups])
    return np.abs(x[:, None] - x[None, :]), labels, x


def _errors(D, labels, medoids):
    """How many points the nearest of ``medoids`` (in order; ties to the
    first) labels wrongly, one point at a time."""
    wrong = 0
    for i in range(len(D)):
        best, label = np.inf, None
        for m in medoids:
            if D[i, m] < best:
                best, label = D[i, m], labels[m]
        wrong += int(label != labels[i])
    return wrong


def _partitions(D, labels, max_modes):
    """Each class's k-medoids medoids for k = 1 .. min(max_modes, n_c), as
    indices into ``D``."""
    out = {}
    for c in np.unique(labels):
        members = np.flatnonzero(labels == c)
        within = D[np.ix_(members, members)]
        out[c] = [members[k_medoids(within, k)[0]]
                  for k in range(1, min(max_modes, members.size) + 1)]
    return out


def _errors_by_k(D, labels, modes, c, max_modes):
    """The error counts of class ``c``'s partitions, the other classes'
    medoids ``modes`` held."""
    counts = []
    for medoids in _partitions(D, labels, max_modes)[c]:
        held = {**modes, c: medoids}
        counts.append(_errors(D, labels, np.concatenate(
            [held[d] for d in np.unique(labels)])))
    return counts


def _reference_choice(D, labels, max_modes):
    """The documented rule written out: ``(medoids by class, passes)``."""
    partitions = _partitions(D, labels, max_modes)
    chosen = {c: partitions[c][0] for c in partitions}
    passes, changed = 0, True
    while changed:
        passes, changed = passes + 1, False
        for c in sorted(partitions):
            counts = _errors_by_k(D, labels, chosen, c, max_modes)
            best = partitions[c][counts.index(min(counts))]  # smallest k
            changed |= len(best) != len(chosen[c])
            chosen[c] = best
    return chosen, passes


def _random_set(rng, n, n_classes):
    """Distances between ``n`` random points of the plane and their labels
    (2 to ``n_classes`` classes)."""
    labels = np.unique(rng.integers(0, n_classes, n), return_inverse=True)[1]
    if labels.max() == 0:
        labels[0] = 1
    points = rng.standard_normal((n, 2))
    return cdist(points, points), labels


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
    _, labels = k_medoids(D, 3)
    assert sorted(np.bincount(labels).tolist()) == [3, 4, 5]
    truth = np.repeat([0, 1, 2], [4, 3, 5])
    for c in range(3):  # every found cluster is one true group
        assert len(set(truth[labels == c])) == 1


def test_one_medoid_is_the_point_of_least_total_distance():
    D = _blobs([(0, 0), (3, 1)], [5, 4], seed=3)
    assert k_medoids(D, 1)[0].tolist() == [int(np.argmin(D.sum(axis=1)))]


# ------------------------------------------------------------- the rule
def test_separated_classes_take_one_mode_each():
    D = _blobs([(0, 0), (5, 0), (0, 5)], [4, 3, 5], seed=1)
    labels = np.repeat([0, 1, 2], [4, 3, 5])
    modes = choose_modes(D, labels, max_modes=3)
    assert sorted(modes) == [0, 1, 2]
    for c in range(3):  # the class's point of least total distance
        members = np.flatnonzero(labels == c)
        within = D[np.ix_(members, members)]
        assert modes[c].tolist() == [members[np.argmin(within.sum(axis=1))]]


def test_a_class_on_either_side_of_another_takes_two_modes():
    # class 0 at 0 and at 10, class 1 at 5 between them: one medoid of
    # class 0 leaves its other group nearer class 1's medoid
    D, labels, x = _line((0, [0.0, 0.1, 0.3]), (0, [10.0, 10.2, 10.3, 10.4]),
                         (1, [5.0, 5.1, 5.3]))
    modes = choose_modes(D, labels, max_modes=3)
    assert sorted(np.round(x[modes[0]]).tolist()) == [0.0, 10.0]
    assert x[modes[1]].tolist() == [5.1]
    assert _errors(D, labels, np.concatenate([modes[0], modes[1]])) == 0
    one = {0: _partitions(D, labels, 3)[0][0], 1: modes[1]}
    assert _errors(D, labels, np.concatenate([one[0], one[1]])) == 3


def test_modes_that_separate_nothing_are_not_taken():
    # the same class 0, class 1 far away: one medoid labels everything right
    D, labels, _ = _line((0, [0.0, 0.1, 0.3]), (0, [10.0, 10.2, 10.3, 10.4]),
                         (1, [100.0, 100.1, 100.3]))
    modes = choose_modes(D, labels, max_modes=3)
    assert [len(modes[c]) for c in (0, 1)] == [1, 1]
    assert _errors(D, labels, np.concatenate([modes[0], modes[1]])) == 0


def test_a_lone_demonstration_near_another_class_gets_its_own_mode():
    # class 0's outlier at 8.5 is nearer class 1's medoid (10) than its
    # own (0): as a medoid of its own it labels itself right and takes no
    # demonstration of class 1
    D, labels, x = _line((0, [0.0, 0.1, 0.2, 0.3, 8.5]),
                         (1, [9.9, 10.0, 10.1]))
    modes = choose_modes(D, labels, max_modes=3)
    assert len(modes[0]) == 2
    assert 8.5 in x[modes[0]] and np.min(x[modes[0]]) < 1
    assert len(modes[1]) == 1
    assert _errors(D, labels, np.concatenate([modes[0], modes[1]])) == 0


def test_a_class_of_one_demonstration_is_its_own_mode():
    D, labels, _ = _line((0, [0.0, 0.1, 0.2]), (1, [1.0]),
                         (2, [5.0, 5.2]))
    modes = choose_modes(D, labels, max_modes=3)
    assert modes[1].tolist() == [3]
    assert [len(modes[c]) for c in (0, 2)] == [1, 1]


def test_identical_demonstrations_take_one_mode():
    # within a class: every k labels alike, so k = 1 (the first member)
    D, labels, _ = _line((0, [1.0] * 4), (1, [2.0] * 3))
    modes = choose_modes(D, labels, max_modes=3)
    assert modes[0].tolist() == [0] and modes[1].tolist() == [4]
    # of two classes too: nothing tells them apart, no mode helps
    same = np.zeros((6, 6))
    modes = choose_modes(same, np.repeat([0, 1], 3), max_modes=3)
    assert modes[0].tolist() == [0] and modes[1].tolist() == [3]


def test_the_number_of_modes_is_at_most_max_modes_and_n_c():
    # class 0's two demonstrations on either side of class 1: two modes,
    # as many as it has, whatever room max_modes leaves
    D, labels, _ = _line((0, [0.0, 20.0]), (1, [10.0, 10.1, 10.2]))
    for max_modes, expected in ((1, 1), (2, 2), (5, 2)):
        modes = choose_modes(D, labels, max_modes)
        assert [len(modes[0]), len(modes[1])] == [expected, 1]


# ------------------------------------------------------------ tie-breaks
def test_equal_error_counts_of_one_and_two_modes_take_one():
    # class 0's outlier at 10.1 sits inside class 1 (medoid 10.0): as a
    # medoid it labels itself right but takes class 1's 10.2; one error
    # either way
    D, labels, x = _line((0, [0.0, 0.1, 0.2, 10.1]), (1, [9.8, 10.0, 10.2]))
    modes = choose_modes(D, labels, max_modes=3)
    counts = _errors_by_k(D, labels, modes, 0, 3)
    assert counts[0] == counts[1] == 1
    assert len(modes[0]) == 1
    assert x[modes[1]].tolist() == [10.0]


def test_equal_error_counts_of_two_and_three_modes_take_two():
    # class 0 on either side of class 1: one mode leaves three errors, two
    # and three modes none
    D, labels, _ = _line((0, [0.0, 0.1, 0.3]), (0, [10.0, 10.2, 10.3, 10.4]),
                         (1, [5.0, 5.1, 5.3]))
    modes = choose_modes(D, labels, max_modes=3)
    counts = _errors_by_k(D, labels, modes, 0, 3)
    assert counts[0] > counts[1] == counts[2] == 0
    assert len(modes[0]) == 2


# ------------------------------------------- the rule against brute force
@settings(max_examples=80, deadline=None)
@given(n=st.integers(4, 24), n_classes=st.integers(2, 5),
       max_modes=st.integers(1, 3), seed=st.integers(0, 2**31))
def test_every_class_takes_the_smallest_k_of_fewest_errors(n, n_classes,
                                                           max_modes, seed):
    D, labels = _random_set(np.random.default_rng(seed), n, n_classes)
    modes = choose_modes(D, labels, max_modes)
    partitions = _partitions(D, labels, max_modes)
    assert sorted(modes) == list(np.unique(labels))
    for c in modes:  # a k-medoids partition of the class
        k = len(modes[c])
        assert 1 <= k <= min(max_modes, np.sum(labels == c))
        assert_array_equal(modes[c], partitions[c][k - 1])
    final = _errors(D, labels, np.concatenate([modes[c] for c in sorted(modes)]))
    for c in modes:  # no class can do better, nor as well with fewer
        counts = _errors_by_k(D, labels, modes, c, max_modes)
        assert len(modes[c]) - 1 == int(np.argmin(counts))
        assert counts[len(modes[c]) - 1] == final
    start = _errors(D, labels, np.concatenate(
        [partitions[c][0] for c in sorted(partitions)]))
    assert final <= start
    reference, _ = _reference_choice(D, labels, max_modes)
    for c in modes:
        assert_array_equal(modes[c], reference[c])


def test_the_passes_go_on_until_no_class_changes():
    # a set whose choice still changes in the third pass (with at most two
    # modes per class): a pass per possible mode is not enough
    rng = np.random.default_rng(50851)
    n, n_classes = int(rng.integers(5, 14)), int(rng.integers(2, 5))
    D, labels = _random_set(rng, n, n_classes)
    reference, passes = _reference_choice(D, labels, max_modes=2)
    assert passes > 2
    modes = choose_modes(D, labels, max_modes=2)
    for c in reference:
        assert_array_equal(modes[c], reference[c])
        counts = _errors_by_k(D, labels, modes, c, 2)
        assert len(modes[c]) - 1 == int(np.argmin(counts))


# ------------------------------------------------------------- classifiers
def _bulges(n, seed, n_down=None):
    """Type "bulge": corrections that bulge up (``n``) or down (``n_down``,
    default ``n``); type "flat": the flat path between them; type "line"
    far from both (``n`` each)."""
    n_down = n if n_down is None else n_down
    up, _ = make_set(["lift"], n, seed=seed)
    down = [t * [1, 1, -1] for t in make_set(["lift"], n_down, seed=seed + 1)[0]]
    flat = [t * [1, 1, 0] for t in make_set(["lift"], n, seed=seed + 2)[0]]
    line, _ = make_set(["line"], n, seed=seed + 3)
    return up + down + flat + line, np.array(
        ["bulge"] * (n + n_down) + ["flat"] * n + ["line"] * n)


def _as_queries(Classifier, X):
    """Trajectories as the classifier compares them (FAST settings)."""
    if Classifier is DBAPrototypeClassifier:
        return RBFResampler(n_kernels=8, n_waypoints=30).fit_transform(X)
    return np.stack([rbf_encode(t, 8) for t in X])


def _reference_distances(Classifier, X):
    """Distances between all demonstrations as queries: per-axis DTW as one
    tslearn DTW per axis, or Eq. 1 + 2 on RBF weights."""
    Q = _as_queries(Classifier, X)
    if Classifier is DBAPrototypeClassifier:
        return np.sqrt(sum(tslearn_cdist_dtw(Q[:, :, [k]]) ** 2
                           for k in range(Q.shape[2])))
    return np.array([[oracle.rbf_weight_sm(a, b) for b in Q] for a in Q])


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_gives_two_prototypes_to_a_type_on_either_side_of_another(
        Classifier):
    X, y = _bulges(6, seed=0)
    clf = Classifier(n_prototypes_per_class="auto", **FAST).fit(X, y)
    assert_array_equal(clf.classes_, ["bulge", "flat", "line"])
    assert_array_equal(clf.n_prototypes_, [2, 1, 1])
    assert_array_equal(clf.prototype_labels_, ["bulge", "bulge", "flat", "line"])
    # without the type between its modes, one prototype labels all right
    apart = y != "flat"
    clf = Classifier(n_prototypes_per_class="auto", **FAST).fit(
        [x for x, keep in zip(X, apart) if keep], y[apart])
    assert_array_equal(clf.n_prototypes_, [1, 1])
    for k in (1, 2):
        assert_array_equal(Classifier(n_prototypes_per_class=k, **FAST)
                           .fit(X, y).n_prototypes_, [k, k, k])


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_modes_are_choose_modes_of_the_demonstrations_as_queries(
        Classifier):
    X, y = _bulges(6, seed=0)
    clf = Classifier(n_prototypes_per_class="auto", **FAST).fit(X, y)
    classes = np.searchsorted(clf.classes_, y)
    expected = choose_modes(_reference_distances(Classifier, X), classes,
                            max_modes=3)
    for c, label in enumerate(clf.classes_):
        start = np.flatnonzero(classes == c)[0]
        assert clf._class_state[label].modes == tuple(
            int(i - start) for i in expected[c])
        assert clf.n_prototypes_[c] == len(expected[c])


def test_auto_prototypes_are_the_dba_of_each_motion():
    X, y = _bulges(6, seed=0)
    clf = DBAPrototypeClassifier(n_prototypes_per_class="auto", **FAST).fit(X, y)
    expected = [dba(X[:6], max_iter=5, n_kernels=8, n_waypoints=30),
                dba(X[6:12], max_iter=5, n_kernels=8, n_waypoints=30)]
    got = clf.prototypes_[:2]
    order = np.argsort([-p[:, 2].sum() for p in got])  # up first
    for g, e in zip(got[order], expected):
        assert_allclose(g, e, rtol=0, atol=1e-12)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_a_lone_correction_near_another_type_gets_its_own_prototype(
        Classifier):
    # five corrections bulge up, one down: nearer the flat type than the
    # up corrections, it is a mode of its own, and its prototype is itself
    X, y = _bulges(5, seed=0, n_down=1)
    clf = Classifier(n_prototypes_per_class="auto", **FAST).fit(X, y)
    assert_array_equal(clf.n_prototypes_, [2, 1, 1])
    resampled = RBFResampler(n_kernels=8, n_waypoints=30).fit_transform(X[5:6])
    assert min(np.abs(p - resampled[0]).max()
               for p in clf.prototypes_[:2]) < 1e-12


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_classifies_a_two_motion_class_better_than_one_prototype(Classifier):
    X, y = _two_motion_set(seed=0)
    Xt, yt = _two_motion_set(seed=10, n=4)
    # a third class near the average of the mixed class's two motions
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


def _two_motion_set(seed=0, n=6):
    """Class "mixed": two clearly different motions, n of each; class
    "single": one motion with noise, 2n corrections."""
    X1, _ = make_set(["line"], n, seed=seed)
    X2, _ = make_set(["arc"], n, seed=seed + 1)
    X3, _ = make_set(["lift"], 2 * n, seed=seed + 2)
    return X1 + X2 + X3, np.array(["mixed"] * (2 * n) + ["single"] * (2 * n))


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_limits(Classifier):
    X, y = _bulges(6, seed=0)
    assert_array_equal(Classifier(n_prototypes_per_class="auto",
                                  max_prototypes_per_class=1, **FAST)
                       .fit(X, y).n_prototypes_, [1, 1, 1])
    # one correction up and one down: the class's two, no more
    small, labels = _bulges(1, seed=0)
    assert_array_equal(Classifier(n_prototypes_per_class="auto", **FAST)
                       .fit(small, labels).n_prototypes_, [2, 1, 1])
    for bad, name in (({"n_prototypes_per_class": "two"}, "n_prototypes_per_class"),
                      ({"n_prototypes_per_class": 0}, "n_prototypes_per_class"),
                      ({"max_prototypes_per_class": 0}, "max_prototypes_per_class"),
                      ({"max_prototypes_per_class": 2.5}, "max_prototypes_per_class")):
        with pytest.raises(InvalidParameterError, match=f"'{name}' parameter"):
            Classifier(**bad, **FAST).fit(X, y)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_is_deterministic_and_the_same_every_way(Classifier, tmp_path):
    X, y = _bulges(6, seed=0)
    Xt, _ = _bulges(2, seed=10)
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
def test_partial_fit_refits_the_touched_classes_and_gives_the_fit(Classifier,
                                                                   monkeypatch):
    # the modes are chosen again over all classes at every call; a class
    # is refitted when it gets demonstrations or its modes change
    import skpih.classification._prototypes as prototypes

    X, y = _bulges(6, seed=0)
    chosen, fitted = [], []
    choose, fit = prototypes.choose_modes, prototypes.fit_class
    monkeypatch.setattr(prototypes, "choose_modes",
                        lambda *a, **k: chosen.append(1) or choose(*a, **k))
    monkeypatch.setattr(prototypes, "fit_class", lambda *a, **k: fitted.append(
        len(a[4])) or fit(*a, **k))
    params = dict(n_prototypes_per_class="auto", **FAST)
    first = np.arange(len(y)) < 21  # all but three of "line"
    clf = Classifier(**params).partial_fit([x for x, f in zip(X, first) if f],
                                           y[first])
    assert (len(chosen), fitted) == (1, [12, 6, 3])
    before = {label: clf._class_state[label].modes for label in clf.classes_}
    clf.partial_fit([x for x, f in zip(X, first) if not f], y[~first])
    changed = [label for label in ("bulge", "flat")
               if clf._class_state[label].modes != before[label]]
    assert changed == []  # the new "line" corrections change no choice
    assert (len(chosen), fitted) == (2, [12, 6, 3, 6])  # "line" alone
    fresh = Classifier(**params).fit(X, y)
    assert_array_equal(clf.n_prototypes_, fresh.n_prototypes_)
    assert_array_equal(clf.prototypes_, fresh.prototypes_)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_one_known_type_takes_one_prototype(Classifier):
    # with novelty detection a single type is valid; no other type's
    # corrections to label wrongly, so "auto" keeps one prototype, even
    # for corrections that take two ways
    X, _ = _bulges(6, seed=20)
    bulge, y = X[:12], ["bulge"] * 12
    params = dict(novelty_threshold="auto", novelty_score="prototype",
                  novelty_alpha=0.1, **FAST)
    auto = Classifier(n_prototypes_per_class="auto", **params).fit(bulge, y)
    one = Classifier(**params).fit(bulge, y)
    assert_array_equal(auto.n_prototypes_, [1])
    assert_array_equal(auto.prototypes_, one.prototypes_)
