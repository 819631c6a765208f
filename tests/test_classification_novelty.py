"""Novelty detection of the prototype classifiers.

The references are recomputed here from independent building blocks:
tslearn's DTW and DBA on trajectories resampled by
:class:`~skpih.preprocessing.RBFResampler` (the per-axis DTW of Eq. 3 as
one tslearn DTW per axis), and Eq. 1 + 2 written out on RBF weights
(``_oracles``), following the documented rules:

* a query's raw score: ``"neighbors"``, its distance to the nearest
  training demonstration of any class, measured against that
  demonstration's class; ``"prototype"``, its distance to the nearest
  prototype, against that prototype's class;
* leave-one-out scores: each demonstration's distance to its nearest other
  training demonstration of any class, measured against that one's class
  (``"neighbors"``), or to its class's prototype averaged without it, against
  its own class (``"prototype"``);
* normalisation: a class's scale is the median of the leave-one-out scores
  of its demonstrations; a query's score is divided by the scale of the
  class it is measured against, a calibration score by that scale computed
  without the score itself;
* conformal threshold: the ``ceil((n + 1)(1 - alpha))``-th smallest
  calibration score; p-value ``(1 + #{calibration >= s}) / (n + 1)``.
"""

import math
import pickle
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.stats import binom
from sklearn.utils._param_validation import InvalidParameterError

from skpih.classification import DBAPrototypeClassifier
from skpih.exceptions import CalibrationWarning
from skpih.preprocessing import RBFResampler
from skpih.rbf import rbf_decode, rbf_encode

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # tslearn warns about a missing h5py
    from tslearn.barycenters import dtw_barycenter_averaging
    from tslearn.metrics import cdist_dtw as tslearn_cdist_dtw
    from tslearn.metrics import dtw as tslearn_dtw
    from tslearn.utils import to_time_series_dataset

import _oracles as oracle  # tests/ is on sys.path
from _data import CLASSIFIERS, FAST, SHAPES, fast, make_set

pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.CalibrationWarning")

#: FAST with all five DBA updates (no early stop), as the references do.
EXACT = fast(tol=0.0)


@pytest.fixture(scope="module")
def known():
    """Three well separated types: every demonstration's nearest other one
    is of its own type."""
    return make_set(["line", "arc", "lift"], 6, seed=0)


def _twins(n, seed, shapes=("line", "line", "arc")):
    """Types ``"line"`` and ``"twin"`` of one shape (a demonstration's
    nearest other one is of either, and the prototypes label about half of
    them wrongly), and ``"arc"``."""
    X, _ = make_set(list(shapes), n, seed=seed)
    names = {"line": ["line", "twin"], "arc": ["arc"]}
    y = np.concatenate([[names[s][list(shapes[:i]).count(s)]] * n
                        for i, s in enumerate(shapes)])
    return X, y


@pytest.fixture(scope="module")
def twins():
    return _twins(6, seed=0)


@pytest.fixture(params=["known", "twins"])
def data(request):
    return request.getfixturevalue(request.param)


# ----------------------------------------------------------- references
def _as_queries(Classifier, X):
    """Trajectories as the classifier compares them (FAST settings):
    resampled to 30 waypoints by 8 kernels, or their 8 RBF weights."""
    if Classifier is DBAPrototypeClassifier:
        return RBFResampler(n_kernels=8, n_waypoints=30).fit_transform(X)
    return np.stack([rbf_encode(t, 8) for t in X])


def _cdist(Classifier, A, B):
    """Distances between embedded sets: per-axis DTW (Eq. 3) as one tslearn
    DTW per axis, or Eq. 1 + 2 on RBF weights."""
    if Classifier is DBAPrototypeClassifier:
        A, B = np.asarray(A), np.asarray(B)
        return np.sqrt(sum(tslearn_cdist_dtw(A[:, :, [k]], B[:, :, [k]]) ** 2
                           for k in range(A.shape[2])))
    return np.array([[oracle.rbf_weight_sm(a, b) for b in B] for a in A])


def _neighbors_calibration(Classifier, X, y):
    """``(scales, sorted calibration scores, against)`` of
    ``"neighbors"``: each demonstration's distance to its nearest other one
    over all classes, ``against`` that one's class."""
    D = _cdist(Classifier, _as_queries(Classifier, X), _as_queries(Classifier, X))
    np.fill_diagonal(D, np.inf)
    raw, against = D.min(axis=1), y[np.argmin(D, axis=1)]
    scales = np.array([np.median(raw[y == c]) for c in np.unique(y)])
    index = np.arange(len(y))
    calibration = [raw[i] / np.median(raw[(y == against[i]) & (index != i)])
                   for i in range(len(y))]
    return scales, np.sort(calibration), against


def _neighbors_scores(Classifier, X, y, queries):
    """``(normalised scores, against)`` of queries under ``"neighbors"``:
    the distance to the nearest training demonstration over its class's
    scale."""
    D = _cdist(Classifier, _as_queries(Classifier, queries),
               _as_queries(Classifier, X))
    against = y[np.argmin(D, axis=1)]
    scales, _, _ = _neighbors_calibration(Classifier, X, y)
    return D.min(axis=1) / scales[np.searchsorted(np.unique(y), against)], \
        against


def _embed(Classifier, trajectory):
    """A trajectory as the classifier compares it (FAST settings)."""
    if Classifier is DBAPrototypeClassifier:
        return rbf_decode(rbf_encode(trajectory, 8), 30)
    return rbf_encode(trajectory, 8)


def _distance(Classifier, a, b):
    if Classifier is DBAPrototypeClassifier:
        return oracle.dtw_per_axis(a, b)
    return oracle.rbf_weight_sm(a, b)


def _tslearn_dba(demos, init):
    """Five DBA updates by tslearn (``tol=0``, as the classifiers below)."""
    return dtw_barycenter_averaging(to_time_series_dataset(demos),
                                    init_barycenter=init, max_iter=5, tol=0.0)


def _support(demos):
    """The class barycenter before its RBF normalisation: DBA from the
    medoid (the smallest sum of squared DTW distances)."""
    sums = [sum(tslearn_dtw(a, b) ** 2 for b in demos) for a in demos]
    return _tslearn_dba(demos, demos[int(np.argmin(sums))])


def _prototype(Classifier, demos, support=None):
    """The class prototype as compared: the RBF-normalised barycenter of
    ``demos``; warm-started from ``support`` if given."""
    barycenter = _support(demos) if support is None else _tslearn_dba(demos,
                                                                      support)
    return _embed(Classifier, rbf_decode(rbf_encode(barycenter, 8), 30))


def _prototype_leave_one_out(Classifier, members):
    """Each member's distance to the DBA of the others (from the class's
    barycenter)."""
    embedded = [_embed(Classifier, t) for t in members]
    support = _support(members)
    return np.array([
        _distance(Classifier, query, _prototype(
            Classifier, members[:i] + members[i + 1:], support))
        for i, query in enumerate(embedded)])


def _prototype_calibration(Classifier, X, y):
    """``(scales, sorted calibration scores)`` of ``"prototype"``: each
    demonstration against its own class, over the median of the class's
    other scores."""
    scales, calibration = [], []
    for label in np.unique(y):
        loo = _prototype_leave_one_out(
            Classifier, [t for t, lab in zip(X, y) if lab == label])
        scales.append(np.median(loo))
        calibration += [s / np.median(np.delete(loo, i))
                        for i, s in enumerate(loo)]
    return np.array(scales), np.sort(calibration)


def _prototype_scores(Classifier, clf, X, y, queries):
    """Normalised ``"prototype"`` scores of ``queries``: the distance to the
    nearest prototype over its class's scale."""
    nearest = clf.prototype_labels_[clf.transform(queries).argmin(axis=1)]
    out = []
    for query, label in zip(queries, nearest):
        members = [t for t, lab in zip(X, y) if lab == label]
        raw = _distance(Classifier, _embed(Classifier, query),
                        _prototype(Classifier, members))
        out.append(raw / np.median(_prototype_leave_one_out(Classifier,
                                                            members)))
    return np.array(out)


def _p_values(scores, calibration):
    return (1 + (calibration[None, :] >= scores[:, None]).sum(axis=1)) / (
        calibration.size + 1)


def _check_threshold(clf, scales, calibration, alpha):
    n = calibration.size
    k = math.ceil((n + 1) * (1 - alpha))
    assert clf.novelty_alpha_ == alpha
    assert clf.novelty_threshold_ == pytest.approx(calibration[k - 1], rel=1e-9)
    assert_allclose(clf.thresholds_, clf.novelty_threshold_ * scales,
                    rtol=1e-12)


# ------------------------------------------------- calibration and scores
@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_neighbors_calibration_is_each_demonstrations_nearest_other_of_any_class(
        Classifier, data):
    X, y = data
    clf = Classifier(novelty_threshold="auto", novelty_alpha=0.2,
                     **FAST).fit(X, y)
    scales, calibration, against = _neighbors_calibration(Classifier, X, y)
    if "twin" in y:  # both branches of the rule occur
        assert np.any(against != y) and np.any(against == y)
    assert_allclose(clf.novelty_scales_, scales, rtol=1e-9)
    assert_allclose(clf.calibration_scores_, calibration, rtol=1e-9)
    _check_threshold(clf, scales, calibration, 0.2)  # 18 scores: the 16th


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_prototype_calibration_is_the_normalised_leave_one_out_scores(
        Classifier, known):
    X, y = known
    clf = Classifier(novelty_threshold="auto", novelty_score="prototype",
                     novelty_alpha=0.2, **EXACT).fit(X, y)
    scales, calibration = _prototype_calibration(Classifier, X, y)
    assert_allclose(clf.novelty_scales_, scales, rtol=1e-9)
    assert_allclose(clf.calibration_scores_, calibration, rtol=1e-9)
    _check_threshold(clf, scales, calibration, 0.2)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_neighbors_scores_and_pvalues_against_brute_force(Classifier, data):
    X, y = data
    clf = Classifier(novelty_threshold="auto", novelty_alpha=0.2,
                     **FAST).fit(X, y)
    Xt = _twins(4, seed=1)[0] + make_set(["lift", "dive"], 2, seed=1)[0]
    expected, against = _neighbors_scores(Classifier, X, y, Xt)
    if "twin" in y:  # measured against another class than the prototype's
        nearest = clf.prototype_labels_[clf.transform(Xt).argmin(axis=1)]
        assert np.any(against != nearest)
    assert_allclose(-clf.score_samples(Xt), expected, rtol=1e-9)
    _, calibration, _ = _neighbors_calibration(Classifier, X, y)
    assert_allclose(clf.novelty_pvalues(Xt), _p_values(expected, calibration),
                    rtol=1e-12)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_prototype_scores_and_pvalues_against_brute_force(Classifier, known):
    X, y = known
    clf = Classifier(novelty_threshold="auto", novelty_score="prototype",
                     novelty_alpha=0.2, **EXACT).fit(X, y)
    Xt, _ = make_set(["line", "arc", "lift", "dive"], 2, seed=1)
    expected = _prototype_scores(Classifier, clf, X, y, Xt)
    assert_allclose(-clf.score_samples(Xt), expected, rtol=1e-9)
    _, calibration = _prototype_calibration(Classifier, X, y)
    assert_allclose(clf.novelty_pvalues(Xt), _p_values(expected, calibration),
                    rtol=1e-12)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_a_known_query_keeps_its_prototypes_label_whatever_its_neighbour(
        Classifier, twins):
    # predict labels a query with its nearest prototype's class; the
    # neighbours score measures it against its nearest demonstration's
    X, y = twins
    clf = Classifier(novelty_threshold="auto", novelty_alpha=0.2,
                     **FAST).fit(X, y)
    Xt, _ = _twins(6, seed=1)
    expected, against = _neighbors_scores(Classifier, X, y, Xt)
    nearest = clf.prototype_labels_[clf.transform(Xt).argmin(axis=1)]
    _, calibration, _ = _neighbors_calibration(Classifier, X, y)
    kept = _p_values(expected, calibration) > 0.2
    assert np.any(kept & (against != nearest))
    assert_array_equal(clf.predict(Xt)[kept], nearest[kept])
    assert_array_equal(clf.predict(Xt)[~kept], "novel")


@pytest.mark.parametrize("alpha", [0.06, 0.2, 0.5])
@pytest.mark.parametrize("score", ["neighbors", "prototype"])
@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_predict_is_novel_iff_pvalue_at_most_alpha(Classifier, score, alpha,
                                                   data):
    X, y = data
    clf = Classifier(novelty_threshold="auto", novelty_score=score,
                     novelty_alpha=alpha, **FAST).fit(X, y)
    Xt, _ = make_set(["line", "arc", "lift", "dive"], 5, seed=1)
    p = clf.novelty_pvalues(Xt)
    assert p.shape == (len(Xt),)
    assert np.all((p >= 1 / 19) & (p <= 1))
    nearest = clf.prototype_labels_[clf.transform(Xt).argmin(axis=1)]
    assert_array_equal(clf.predict(Xt),
                       np.where(p <= alpha, "novel", nearest))
    # and the threshold form of the same rule
    normalised = -clf.score_samples(Xt)
    assert_array_equal(p <= alpha, normalised > clf.novelty_threshold_)
    assert 0 < np.mean(p <= alpha) < 1  # both outcomes occur


def _false_alarms(Classifier, score, shapes, alpha=0.2, repeats=150):
    """``(flagged, wrong)``: of ``repeats`` fresh fits on two types of 10
    and one fresh correction of a known type each, from one generator, how
    many are flagged novel, and how many the nearest prototype labels
    wrongly."""
    flagged = wrong = 0
    for r in range(repeats):
        X, y = _twins(10, seed=1000 + r, shapes=shapes)
        Xq, yq = _twins(1, seed=5000 + r, shapes=shapes)
        query, label = Xq[r % 2: r % 2 + 1], yq[r % 2]
        clf = Classifier(novelty_threshold="auto", novelty_score=score,
                         novelty_alpha=alpha, **FAST).fit(X, y)
        flagged += int(clf.predict(query)[0] == "novel")
        wrong += int(clf.prototype_labels_[clf.transform(query).argmin()]
                     != label)
    return flagged, wrong


@pytest.mark.parametrize("score", ["neighbors", "prototype"])
@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_false_alarm_rate_is_within_a_binomial_tolerance(Classifier, score):
    # Exchangeable data: every repetition draws a fresh training set and
    # one fresh correction of a known type from the same generator; the
    # flags are then independent Bernoulli draws whose rate conformal
    # calibration puts at alpha.
    flagged, _ = _false_alarms(Classifier, score, ("line", "arc"))
    lo, hi = binom.ppf(0.0005, 150, 0.2), binom.isf(0.0005, 150, 0.2)
    assert lo <= flagged <= hi, (flagged, lo, hi)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_neighbors_false_alarm_rate_does_not_depend_on_the_prototypes_label(
        Classifier):
    # Two types of one shape: the nearest prototype labels about half of
    # the queries wrongly, and the rate of false alarms is still alpha
    flagged, wrong = _false_alarms(Classifier, "neighbors", ("line", "line"))
    assert 0.25 * 150 <= wrong <= 0.75 * 150
    lo, hi = binom.ppf(0.0005, 150, 0.2), binom.isf(0.0005, 150, 0.2)
    assert lo <= flagged <= hi, (flagged, lo, hi)


@pytest.mark.parametrize("score", ["neighbors", "prototype"])
@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("factor", [1024.0, 2.0 ** -10, 3.7e-3])
def test_scores_are_invariant_to_scaling_the_data(Classifier, score, factor,
                                                  known):
    X, y = known
    Xt, _ = make_set(["line", "arc", "lift", "dive"], 3, seed=1)
    params = dict(novelty_threshold="auto", novelty_score=score,
                  novelty_alpha=0.2, **FAST)
    a = Classifier(**params).fit(X, y)
    b = Classifier(**params).fit([factor * t for t in X], y)
    scaled = [factor * t for t in Xt]
    assert_allclose(b.score_samples(scaled), a.score_samples(Xt), rtol=1e-9)
    assert_allclose(b.calibration_scores_, a.calibration_scores_, rtol=1e-9)
    assert_array_equal(b.novelty_pvalues(scaled), a.novelty_pvalues(Xt))
    assert_array_equal(b.predict(scaled), a.predict(Xt))
    assert_allclose(b.novelty_scales_, factor * a.novelty_scales_, rtol=1e-9)


def _two_ways(n, seed):
    """One type whose corrections bulge up or down (half each), and the
    flat path between them: near their average, far from every one."""
    up, _ = make_set(["lift"], n, seed=seed)
    down = [t * [1, 1, -1] for t in make_set(["lift"], n, seed=seed + 1)[0]]
    flat, _ = make_set(["lift"], n, seed=seed + 2)
    return up + down, [t * [1, 1, 0] for t in flat]


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_neighbors_flag_a_type_between_the_modes_of_a_class(Classifier):
    X, between = _two_ways(8, seed=20)
    fresh, _ = _two_ways(4, seed=40)
    y = ["bulge"] * len(X)
    flags = {}
    for score in ("neighbors", "prototype"):
        clf = Classifier(novelty_threshold="auto", novelty_score=score,
                         novelty_alpha=0.1, **FAST).fit(X, y)
        flags[score] = np.mean(clf.predict(between) == "novel")
        assert np.mean(clf.predict(fresh) == "novel") <= 0.25, score
    assert flags["neighbors"] == 1.0
    assert flags["prototype"] == 0.0


# ------------------------------------------------- small sets and edge cases
@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_too_few_demonstrations_for_alpha_warn_and_use_the_smallest(Classifier,
                                                                    known):
    X, y = known  # 18 scores: 1 / 19 is the smallest achievable alpha
    with pytest.warns(CalibrationWarning,
                      match=r"smallest achievable novelty_alpha is "
                            r"1/\(n \+ 1\) = 0\.05263"):
        clf = Classifier(novelty_threshold="auto", novelty_alpha=0.05,
                         **FAST).fit(X, y)
    assert clf.novelty_alpha_ == 1 / 19
    assert clf.novelty_threshold_ == clf.calibration_scores_[-1]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Classifier(novelty_threshold="auto", novelty_alpha=1 / 19,
                   **FAST).fit(X, y)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_single_known_class(Classifier, known):
    X, y = known
    line = [t for t, lab in zip(X, y) if lab == "line"]
    with pytest.raises(ValueError, match="only one class"):
        Classifier(**FAST).fit(line, ["line"] * len(line))
    clf = Classifier(novelty_threshold="auto", **FAST).fit(line, ["line"] * len(line))
    assert clf.decision_function(line).shape == (len(line), 1)
    assert_allclose(clf.predict_proba(line), 1.0)
    assert clf.calibration_scores_.size == len(line)
    assert clf.novelty_alpha_ == 1 / 7  # 6 scores
    others, _ = make_set(["arc", "dive"], 3, seed=6)
    assert np.all(clf.predict(others) == "novel")
    assert np.all(clf.novelty_pvalues(others) == 1 / 7)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_a_class_of_one_demonstration_is_scaled_by_its_nearest_other(
        Classifier, known):
    # "neighbors": the lone demonstration's leave-one-out score is its
    # distance to the nearest demonstration of another class, and so its
    # class's scale; its calibration score is over that class's scale
    X, y = known
    single, _ = make_set(["dive"], 1, seed=8)
    X, y = X + single, np.concatenate([y, ["dive"]])
    clf = Classifier(novelty_threshold="auto", novelty_alpha=0.2,
                     **FAST).fit(X, y)
    scales, calibration, against = _neighbors_calibration(Classifier, X, y)
    queries = _as_queries(Classifier, X)
    lone = _cdist(Classifier, queries[-1:], queries[:-1]).min()
    dive = list(clf.classes_).index("dive")
    assert against[-1] != "dive"
    assert clf.novelty_scales_[dive] == pytest.approx(lone, rel=1e-9)
    assert_allclose(clf.novelty_scales_, scales, rtol=1e-9)
    assert clf.calibration_scores_.size == len(X)
    assert_allclose(clf.calibration_scores_, calibration, rtol=1e-9)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_classes_of_one_demonstration_each(Classifier, known):
    # two demonstrations, each the other's nearest: both scores are their
    # distance, both scales too, and both calibration scores 1
    X, _ = known
    pair, labels = [X[0], X[6]], ["line", "arc"]
    clf = Classifier(novelty_threshold="auto", **FAST).fit(pair, labels)
    queries = _as_queries(Classifier, pair)
    distance = _cdist(Classifier, queries[:1], queries[1:])[0, 0]
    assert_allclose(clf.novelty_scales_, [distance, distance], rtol=1e-9)
    assert_allclose(clf.calibration_scores_, [1.0, 1.0], rtol=1e-12)
    # one demonstration has no other, and "prototype" no average without it
    for params, X_, y_ in (({}, pair[:1], labels[:1]),
                           ({"novelty_score": "prototype"}, pair, labels)):
        with pytest.raises(ValueError, match="needs a class with two or more"):
            Classifier(novelty_threshold="auto", **params, **FAST).fit(X_, y_)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_prototype_score_of_a_class_of_one_demonstration_borrows_the_median(
        Classifier, known):
    X, y = known
    single, _ = make_set(["dive"], 1, seed=8)
    params = dict(novelty_threshold="auto", novelty_score="prototype", **FAST)
    clf = Classifier(**params).fit(X + single, np.concatenate([y, ["dive"]]))
    learned = Classifier(**params).fit(X, y)
    dive = list(clf.classes_).index("dive")
    assert clf.novelty_scales_[dive] == pytest.approx(
        np.median(learned.novelty_scales_), rel=1e-12)
    assert_allclose(np.delete(clf.novelty_scales_, dive),
                    learned.novelty_scales_, rtol=1e-12)
    assert_array_equal(clf.calibration_scores_, learned.calibration_scores_)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_identical_demonstrations_accept_an_identical_query(Classifier):
    s = np.linspace(0, 1, 40)
    a = SHAPES["line"](s)
    b = SHAPES["arc"](s)
    for score in ("neighbors", "prototype"):
        clf = Classifier(novelty_threshold="auto", novelty_score=score,
                         **FAST).fit([a, a, a, b, b, b],
                                     ["a", "a", "a", "b", "b", "b"])
        assert np.all(clf.thresholds_ < 1e-12)  # zero up to rounding
        assert_array_equal(clf.predict([a, b]), ["a", "b"])
        assert_array_equal(clf.predict([a + [0, 0, 0.01]]), ["novel"])


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("pose", [False, True])
def test_held_out_class_is_flagged_held_in_kept(Classifier, pose):
    X, y = make_set(["line", "arc", "lift"], 8, seed=2, pose=pose)
    Xin, _ = make_set(["line", "arc", "lift"], 5, seed=3, pose=pose)
    Xout, _ = make_set(["dive"], 10, seed=4, pose=pose)
    clf = Classifier(novelty_threshold="auto", **FAST).fit(X, y)
    assert np.mean(clf.predict(Xout) == "novel") == 1.0
    assert np.mean(clf.predict(Xin) != "novel") >= 0.8


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_multimodal_class_with_two_prototypes(Classifier):
    Xa, _ = make_set(["line", "dive"], 5, seed=9)
    Xb, _ = make_set(["arc"], 5, seed=10)
    X, y = Xa + Xb, ["a"] * 10 + ["b"] * 5
    Xt, _ = make_set(["line", "dive", "arc"], 3, seed=11)
    far, _ = make_set(["lift"], 4, seed=12)
    for score in ("neighbors", "prototype"):
        clf = Classifier(novelty_threshold="auto", n_prototypes_per_class=2,
                         novelty_score=score, random_state=0, **FAST).fit(X, y)
        assert np.mean(clf.predict(Xt) != "novel") >= 0.8
        assert np.mean(clf.predict(far) == "novel") == 1.0


# ------------------------------------------------- same result every way
@pytest.mark.parametrize("score", ["neighbors", "prototype"])
@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_partial_fit_memory_pickle_and_n_jobs_give_the_fit(Classifier, score,
                                                           known, tmp_path):
    X, y = known
    Xt, _ = make_set(["line", "arc", "lift", "dive"], 3, seed=1)
    params = dict(novelty_threshold="auto", novelty_score=score,
                  novelty_alpha=0.1, **FAST)
    fresh = Classifier(**params).fit(X, y)
    expected = (fresh.novelty_pvalues(Xt), fresh.score_samples(Xt),
                fresh.predict(Xt))
    first = np.isin(y, ["line", "arc"])
    incremental = Classifier(**params).partial_fit(
        [t for t, f in zip(X, first) if f], y[first])
    incremental.partial_fit([t for t, f in zip(X, first) if not f], y[~first])
    others = [
        incremental,
        Classifier(memory=str(tmp_path), **params).fit(X, y),
        Classifier(memory=str(tmp_path), **params).fit(X, y),  # from the cache
        *([Classifier(n_jobs=2, **params).fit(X, y)]
          if Classifier is DBAPrototypeClassifier else []),
        pickle.loads(pickle.dumps(fresh)),
    ]
    for clf in others:
        assert_array_equal(clf.calibration_scores_, fresh.calibration_scores_)
        assert_array_equal(clf.novelty_scales_, fresh.novelty_scales_)
        got = (clf.novelty_pvalues(Xt), clf.score_samples(Xt), clf.predict(Xt))
        for g, e in zip(got, expected):
            assert_array_equal(g, e)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_changing_the_score_or_alpha_refits_only_the_calibration(Classifier,
                                                                 known,
                                                                 tmp_path):
    # the class states are cached through memory; a refit with another
    # novelty_alpha or novelty_score equals a fresh fit with it
    X, y = known
    Xt, _ = make_set(["line", "dive"], 3, seed=1)
    clf = Classifier(novelty_threshold="auto", memory=str(tmp_path), **FAST)
    for score, alpha in (("neighbors", 0.1), ("prototype", 0.1),
                         ("prototype", 0.3), ("neighbors", 0.3)):
        clf.set_params(novelty_score=score, novelty_alpha=alpha).fit(X, y)
        fresh = Classifier(novelty_threshold="auto", novelty_score=score,
                           novelty_alpha=alpha, **FAST).fit(X, y)
        assert_array_equal(clf.novelty_pvalues(Xt), fresh.novelty_pvalues(Xt))
        assert_array_equal(clf.predict(Xt), fresh.predict(Xt))


# ------------------------------------------------- float thresholds and labels
@pytest.mark.parametrize("score", ["neighbors", "prototype"])
@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_float_threshold_is_on_the_raw_score(Classifier, score, known):
    X, y = known
    clf = Classifier(novelty_threshold=0.4, novelty_score=score,
                     **FAST).fit(X, y)
    assert_array_equal(clf.thresholds_, [0.4, 0.4, 0.4])
    Xt, _ = make_set(["line", "dive"], 3, seed=5)
    raw = -clf.score_samples(Xt)
    if score == "prototype":  # the distance to the nearest prototype
        assert_allclose(raw, clf.transform(Xt).min(axis=1), rtol=1e-12)
    else:  # to the nearest training demonstration
        assert_allclose(raw, _cdist(Classifier, _as_queries(Classifier, Xt),
                                    _as_queries(Classifier, X)).min(axis=1),
                        rtol=1e-9)
    assert_array_equal(clf.predict(Xt) == "novel", raw > 0.4)
    assert 0 < np.mean(raw > 0.4) < 1
    clf.set_params(novelty_threshold=np.inf).fit(X, y)
    assert not np.any(clf.predict(Xt) == "novel")
    for name in ("novelty_threshold_", "novelty_scales_", "calibration_scores_"):
        assert not hasattr(clf, name)
    with pytest.raises(ValueError, match="novelty_pvalues needs the conformal"):
        clf.novelty_pvalues(Xt)


@pytest.mark.parametrize("score", ["neighbors", "prototype"])
def test_a_float_threshold_is_strict_beyond_the_rounding_tolerance(score,
                                                                  known):
    # novel when the raw score exceeds the threshold by more than 1e-9
    # times the largest norm of a prototype; equal to it, not novel
    X, y = known
    query, _ = make_set(["dive"], 1, seed=5)
    clf = DBAPrototypeClassifier(novelty_threshold=1.0, novelty_score=score,
                                 **FAST).fit(X, y)
    raw = -clf.score_samples(query)[0]
    candidates = (_as_queries(DBAPrototypeClassifier, X)
                  if score == "neighbors" else clf.prototypes_)
    assert raw == pytest.approx(_cdist(
        DBAPrototypeClassifier, _as_queries(DBAPrototypeClassifier, query),
        candidates).min(), rel=1e-9)
    tolerance = 1e-9 * max(np.linalg.norm(p) for p in clf.prototypes_)
    for threshold, novel in ((raw, False), (raw + tolerance, False),
                             (raw - 0.5 * tolerance, False),
                             (raw - 2.0 * tolerance, True),
                             (np.nextafter(raw, 0.0) - tolerance, True)):
        clf.set_params(novelty_threshold=float(threshold)).fit(X, y)
        assert (clf.predict(query)[0] == "novel") == novel, threshold


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_novelty_labels(Classifier, known):
    # novel queries are labelled "novel" among string classes, -1 among
    # numbers
    X, y = known
    far = [SHAPES["dive"](np.linspace(0, 1, 40))]
    y_int = np.searchsorted(np.unique(y), y)
    clf = Classifier(novelty_threshold="auto", **FAST)
    assert clf.fit(X, y_int).predict(far)[0] == -1
    assert clf.novelty_label_ == -1
    out = clf.fit(X, y_int + 10).predict(far + X[:1])
    assert out.tolist() == [-1, y_int[0] + 10]
    assert out.dtype.kind == "i"  # numbers stay numbers
    out = clf.fit(X, y).predict(far + X[:1])
    assert out.tolist() == ["novel", "line"]  # no truncation
    assert clf.novelty_label_ == "novel"
    assert clf.fit(X, y.astype(object)).predict(far)[0] == "novel"
    # a class with that label is refused while novelty detection is on
    renamed = np.where(y == "arc", "novel", y)
    with pytest.raises(ValueError, match="'novel' is one of the classes"):
        clf.fit(X, renamed)
    with pytest.raises(ValueError, match="-1 is one of the classes"):
        clf.fit(X, y_int - 1)
    # and accepted without it
    plain = Classifier(**FAST).fit(X, renamed)
    assert plain.novelty_label_ is None
    assert "novel" in plain.classes_


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("params, name", [
    ({"novelty_alpha": 0.0}, "novelty_alpha"),
    ({"novelty_alpha": 1.0}, "novelty_alpha"),
    ({"novelty_alpha": "0.1"}, "novelty_alpha"),
    ({"novelty_score": "nearest"}, "novelty_score"),
])
def test_bad_novelty_parameters_are_named(Classifier, params, name, known):
    X, y = known
    with pytest.raises(InvalidParameterError, match=f"'{name}' parameter"):
        Classifier(novelty_threshold="auto", **params, **FAST).fit(X, y)
