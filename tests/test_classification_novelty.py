"""Novelty detection of the prototype classifiers.

The reference thresholds are recomputed here from the public building blocks
(dba, rbf_encode/rbf_decode) and a plain DTW dynamic programme or Eq. 1 + 2
written out, following the documented rule: quantile of the leave-one-out
distances times the margin; a query is novel iff its distance exceeds the
threshold of its nearest prototype's class.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from skpih.barycenters import dba
from skpih.classification import DBAPrototypeClassifier
from skpih.rbf import rbf_decode, rbf_encode

import _oracles as oracle  # tests/ is on sys.path
from _data import CLASSIFIERS, FAST, SHAPES, make_set


@pytest.fixture(scope="module")
def known():
    return make_set(["line", "arc", "lift"], 6, seed=0)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_auto_thresholds_are_leave_one_out_quantiles(Classifier, known):
    X, y = known
    clf = Classifier(novelty_threshold="auto", novelty_quantile=0.8,
                     novelty_margin=1.3, **FAST).fit(X, y)
    expected = []
    for label in clf.classes_:
        members = [t for t, lab in zip(X, y) if lab == label]
        loo = []
        for i, query in enumerate(members):
            rest = members[:i] + members[i + 1:]
            prototype = dba(rest, max_iter=5, n_kernels=8, n_waypoints=30)
            if Classifier is DBAPrototypeClassifier:
                q = rbf_decode(rbf_encode(query, 8), 30)
                loo.append(oracle.dtw_per_axis(q, prototype))
            else:
                loo.append(oracle.rbf_weight_sm(rbf_encode(query, 8), rbf_encode(prototype, 8)))
        expected.append(np.quantile(loo, 0.8) * 1.3)
    assert_allclose(clf.thresholds_, expected, rtol=1e-9)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_predict_is_novel_iff_distance_exceeds_threshold(Classifier, known):
    X, y = known
    clf = Classifier(novelty_threshold="auto", **FAST).fit(X, y)
    Xt, _ = make_set(["line", "arc", "lift", "dive"], 4, seed=1)
    D = clf.transform(Xt)
    nearest = D.argmin(axis=1)
    threshold = clf.thresholds_[np.searchsorted(clf.classes_,
                                                clf.prototype_labels_[nearest])]
    novel = D.min(axis=1) > threshold
    expected = np.where(novel, "novel", clf.prototype_labels_[nearest])
    assert_array_equal(clf.predict(Xt), expected)
    assert_allclose(clf.score_samples(Xt), -D.min(axis=1))


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.parametrize("pose", [False, True])
def test_held_out_class_is_flagged_held_in_kept(Classifier, pose):
    X, y = make_set(["line", "arc", "lift"], 8, seed=2, pose=pose)
    Xin, _ = make_set(["line", "arc", "lift"], 5, seed=3, pose=pose)
    Xout, _ = make_set(["dive"], 10, seed=4, pose=pose)
    clf = Classifier(novelty_threshold="auto", **FAST).fit(X, y)
    flagged = np.mean(clf.predict(Xout) == "novel")
    kept = np.mean(clf.predict(Xin) != "novel")
    assert flagged >= 0.8, flagged
    assert kept >= 0.8, kept


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_identical_demonstrations_accept_an_identical_query(Classifier):
    s = np.linspace(0, 1, 40)
    a = SHAPES["line"](s)
    b = SHAPES["arc"](s)
    clf = Classifier(novelty_threshold="auto", **FAST).fit(
        [a, a, a, b, b, b], ["a", "a", "a", "b", "b", "b"])
    assert np.all(clf.thresholds_ < 1e-12)  # zero up to rounding
    assert_array_equal(clf.predict([a, b]), ["a", "b"])
    assert_array_equal(clf.predict([a + [0, 0, 0.01]]), ["novel"])


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_novelty_labels(Classifier, known):
    X, y = known
    far = [SHAPES["dive"](np.linspace(0, 1, 40))]
    y_int = np.searchsorted(np.unique(y), y)
    clf = Classifier(novelty_threshold="auto", **FAST)
    assert clf.fit(X, y_int).predict(far)[0] == -1
    assert clf.novelty_label_ == -1
    assert clf.fit(X, y).predict(far)[0] == "novel"
    assert clf.fit(X, y.astype(object)).predict(far)[0] == "novel"
    out = clf.set_params(novelty_label="unknown-error").fit(X, y).predict(far + X[:1])
    assert out.tolist() == ["unknown-error", "line"]  # no truncation
    out = clf.set_params(novelty_label=None).fit(X, y_int + 10).predict(far + X[:1])
    assert out.tolist() == [-1, y_int[0] + 10]
    mixed = clf.set_params(novelty_label="new").fit(X, y_int).predict(far + X[:1])
    assert mixed.tolist() == ["new", y_int[0]]  # object array, labels not cast
    assert mixed.dtype == object
    with pytest.raises(ValueError, match="novelty_label='arc' is one of the known"):
        clf.set_params(novelty_label="arc").fit(X, y)
    with pytest.raises(ValueError, match="novelty_label=2 is one of the known"):
        clf.set_params(novelty_label=2).fit(X, y_int)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_float_threshold(Classifier, known):
    X, y = known
    clf = Classifier(novelty_threshold=0.4, **FAST).fit(X, y)
    assert_array_equal(clf.thresholds_, [0.4, 0.4, 0.4])
    Xt, _ = make_set(["line", "dive"], 3, seed=5)
    novel = -clf.score_samples(Xt) > 0.4
    assert_array_equal(clf.predict(Xt) == "novel", novel)
    clf.set_params(novelty_threshold=np.inf).fit(X, y)
    assert not np.any(clf.predict(Xt) == "novel")


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_margin_scales_thresholds(Classifier, known):
    X, y = known
    a = Classifier(novelty_threshold="auto", novelty_margin=1.0, **FAST).fit(X, y)
    b = Classifier(novelty_threshold="auto", novelty_margin=2.5, **FAST).fit(X, y)
    assert_allclose(b.thresholds_, 2.5 * a.thresholds_, rtol=1e-12)
    lo = Classifier(novelty_threshold="auto", novelty_quantile=0.0, **FAST).fit(X, y)
    hi = Classifier(novelty_threshold="auto", novelty_quantile=1.0, **FAST).fit(X, y)
    assert np.all(lo.thresholds_ <= a.thresholds_ * 1.5 + 1e-15)
    assert np.all(hi.thresholds_ >= lo.thresholds_)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_single_class_needs_novelty(Classifier, known):
    X, y = known
    line = [t for t, lab in zip(X, y) if lab == "line"]
    with pytest.raises(ValueError, match="only one class"):
        Classifier(**FAST).fit(line, ["line"] * len(line))
    clf = Classifier(novelty_threshold="auto", **FAST).fit(line, ["line"] * len(line))
    assert clf.decision_function(line).shape == (len(line), 1)
    assert_allclose(clf.predict_proba(line), 1.0)
    others, _ = make_set(["arc", "dive"], 3, seed=6)
    assert np.all(clf.predict(others) == "novel")
    fresh, _ = make_set(["line"], 5, seed=7)
    assert np.mean(clf.predict(fresh) == "line") >= 0.8


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_class_with_one_demonstration_borrows_the_median_threshold(Classifier, known):
    X, y = known
    single, _ = make_set(["dive"], 1, seed=8)
    clf = Classifier(novelty_threshold="auto", **FAST).fit(
        X + single, np.concatenate([y, ["dive"]]))
    learned = Classifier(novelty_threshold="auto", **FAST).fit(X, y).thresholds_
    dive = list(clf.classes_).index("dive")
    assert clf.thresholds_[dive] == pytest.approx(np.median(learned), rel=1e-12)
    assert_allclose(np.delete(clf.thresholds_, dive), learned, rtol=1e-12)
    with pytest.raises(ValueError, match="needs a class with two or more"):
        Classifier(novelty_threshold="auto", **FAST).fit(X[:1] + single,
                                                         ["line", "dive"])


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_multimodal_thresholds_use_the_nearest_prototype(Classifier):
    Xa, _ = make_set(["line", "dive"], 5, seed=9)
    Xb, _ = make_set(["arc"], 5, seed=10)
    X, y = Xa + Xb, ["a"] * 10 + ["b"] * 5
    clf = Classifier(novelty_threshold="auto", n_prototypes_per_class=2,
                     random_state=0, **FAST).fit(X, y)
    Xt, _ = make_set(["line", "dive", "arc"], 3, seed=11)
    kept = np.mean(clf.predict(Xt) != "novel")
    assert kept >= 0.8
    far, _ = make_set(["lift"], 4, seed=12)
    assert np.mean(clf.predict(far) == "novel") >= 0.75
