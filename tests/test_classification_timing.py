"""Specification of the prototypes' time axes (``prototype_times_``) and of
early recognition (``predict_prefix``, ``decision_function_prefix``).

References: closed forms (the mean of resampled demonstrations), tslearn's
``dtw_path`` (the samples DBA's prototypes are aligned with), tslearn's DTW
of each prefix (open-end distances), and measured accuracies on the
embedded data with fixed splits.
"""

import tempfile

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sklearn.model_selection import train_test_split
from tslearn.metrics import dtw as ts_dtw
from tslearn.metrics import dtw_path as ts_dtw_path

from _data import make_set
from skpih import DBAPrototypeClassifier, RBFWeightClassifier
from skpih._core.timing import strictly_increasing
from skpih.datasets import (
    load_peg_in_hole,
    load_trajectory_directory,
    save_trajectory_directory,
)

FAST = dict(n_kernels=8, n_waypoints=20, averaging_params={"max_iter": 5})


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 4), min_size=1, max_size=12))
def test_strictly_increasing_spreads_runs_and_keeps_distinct_values(steps):
    t = np.cumsum(np.asarray(steps, float))  # non-decreasing, with runs
    out = strictly_increasing(t)
    distinct = np.unique(t)
    if distinct.size > 1 or t.size == 1:
        assert (np.diff(out) > 0).all()
    # the first sample of each run keeps its value, except a last run,
    # which ends at its value
    firsts = np.flatnonzero(np.concatenate(([True], np.diff(t) > 0)))
    for k, a in enumerate(firsts):
        last_run = k == firsts.size - 1
        b = t.size if last_run else firsts[k + 1]
        if last_run and b - a > 1 and a > 0:
            assert out[b - 1] == t[a]
        else:
            assert out[a] == t[a]
    assert out.min() >= t.min() and out.max() <= t.max()


def test_mean_prototype_times_are_the_mean_durations_at_each_phase():
    X, y = make_set(["line", "arc"], 5, seed=3)
    rate = 50.0
    clf = DBAPrototypeClassifier(averaging="mean", sampling_rate=rate, **FAST)
    clf.fit(X, y)
    s = np.linspace(0.0, 1.0, FAST["n_waypoints"])
    for label, times in zip(clf.prototype_labels_, clf.prototype_times_):
        durations = [(len(x) - 1) / rate for x, c in zip(X, y) if c == label]
        np.testing.assert_allclose(times, s * np.mean(durations), rtol=1e-12)


@pytest.mark.parametrize("orientation", ["markley", "qdtw"])
def test_dba_prototype_times_are_the_mean_times_of_the_aligned_samples(orientation):
    X, y = make_set(["line", "lift"], 4, seed=5, pose=orientation == "qdtw")
    rate = 100.0
    clf = DBAPrototypeClassifier(
        **dict(FAST, averaging_params={"max_iter": 5,
                                       "orientation": orientation})).fit(X, y)
    channels = slice(0, 3)
    for proto, label, times in zip(clf.prototypes_, clf.prototype_labels_,
                                   clf.prototype_times_):
        members = [x for x, c in zip(X, y) if c == label]
        expected = np.zeros(proto.shape[0])
        for x in members:
            if orientation == "qdtw":
                break  # QDTW paths: checked by monotonicity below
            path, _ = ts_dtw_path(proto[:, channels], x[:, channels])
            path = np.array(path)
            for k in range(proto.shape[0]):
                expected[k] += path[path[:, 0] == k, 1].mean() / rate
        if orientation == "markley":
            np.testing.assert_allclose(
                times, strictly_increasing(expected / len(members)), rtol=1e-12)
        assert (np.diff(times) > 0).all()
        assert 0.0 <= times[0] and times[-1] <= max(len(x) for x in members) / rate


def test_prototype_times_follow_the_sampling_rate():
    X, y = make_set(["line", "arc"], 4, seed=1)
    slow = DBAPrototypeClassifier(sampling_rate=10.0, **FAST).fit(X, y)
    fast = DBAPrototypeClassifier(sampling_rate=100.0, **FAST).fit(X, y)
    for a, b in zip(slow.prototype_times_, fast.prototype_times_):
        np.testing.assert_allclose(a, 10.0 * b, rtol=1e-12)


@pytest.mark.parametrize("bad", [0, -1.0, "fast"])
def test_sampling_rate_is_validated_in_fit(bad):
    X, y = make_set(["line", "arc"], 3)
    with pytest.raises(ValueError, match="sampling_rate"):
        DBAPrototypeClassifier(sampling_rate=bad, **FAST).fit(X, y)


def test_timed_prototypes_round_trip_through_the_directory_format():
    X, y = make_set(["line", "arc"], 4, seed=2, pose=True)
    clf = RBFWeightClassifier(**FAST).fit(X, y)
    with tempfile.TemporaryDirectory() as tmp:
        save_trajectory_directory(tmp, clf.prototypes_, clf.prototype_labels_,
                                  times=clf.prototype_times_)
        back = load_trajectory_directory(tmp)
    for got, expected in zip(back.times, clf.prototype_times_):
        np.testing.assert_array_equal(got, expected)
    np.testing.assert_allclose(np.stack(back.data), clf.prototypes_, atol=1e-15)


@pytest.mark.parametrize("times, message", [
    ([np.arange(3.0)], "times has 1 entries but X has 2"),
    ([np.arange(3.0), np.arange(5.0)], r"times\[0\] has shape \(3,\)"),
    ([np.arange(4.0), np.zeros(4)], r"times\[1\] must be finite and strictly"),
])
def test_save_refuses_bad_times(times, message):
    X = [np.zeros((4, 3)), np.ones((4, 3))]
    with tempfile.TemporaryDirectory() as tmp:
        with pytest.raises(ValueError, match=message):
            save_trajectory_directory(tmp, X, ["a", "b"], times=times)


# ---------------------------------------------------------------------------
# early recognition
# ---------------------------------------------------------------------------


def _sampled(trajectory, rate, step):
    """``trajectory`` (``rate`` Hz) at the times 0, step, 2 step, ... within
    its duration, every channel interpolated linearly."""
    own = np.arange(len(trajectory)) / rate
    grid = np.arange(int(np.floor(own[-1] / step + 1e-9)) + 1) * step
    return np.column_stack([np.interp(grid, own, trajectory[:, c])
                            for c in range(trajectory.shape[1])])


def test_decision_function_prefix_is_the_open_end_distance_to_each_class():
    # the beginning of a correction against the best beginning of every
    # training demonstration of a class, both sampled at the mean time step
    # of the prototypes' waypoints
    X, y = make_set(["line", "arc", "lift"], 4, seed=7)
    clf = DBAPrototypeClassifier(metric="dtw", **FAST).fit(X, y)
    rate = clf.sampling_rate
    step = np.mean([(t[-1] - t[0]) / (t.size - 1) for t in clf.prototype_times_])
    demos = [_sampled(x, rate, step) for x in X]
    queries = [x[: len(x) // 3] for x in X[::3]]
    scores = clf.decision_function_prefix(queries)
    for q, row in zip(queries, scores):
        sampled = _sampled(q, rate, step)
        for c, label in enumerate(clf.classes_):
            distance = min(
                min(ts_dtw(sampled, d[:L]) for L in range(1, len(d) + 1))
                for d, dl in zip(demos, y) if dl == label)
            np.testing.assert_allclose(-row[c], distance, rtol=1e-9)
    np.testing.assert_array_equal(
        clf.predict_prefix(queries), clf.classes_[np.argmax(scores, axis=1)])


def _prefix_accuracies(preset, fractions=(0.25, 0.5, 0.75, 1.0)):
    data = load_peg_in_hole(preset=preset)
    Xtr, Xte, ytr, yte = train_test_split(data.data, data.target, train_size=0.7,
                                          stratify=data.target, random_state=0)
    clf = DBAPrototypeClassifier(random_state=0).fit(Xtr, ytr)
    out = {}
    for f in fractions:
        prefixes = [x[: max(2, int(round(f * len(x))))] for x in Xte]
        out[f] = ((clf.predict_prefix(prefixes) == yte).mean(),
                  (clf.predict(prefixes) == yte).mean())
    return out


def test_predict_prefix_beats_predict_on_unfinished_corrections():
    # measured on the paper preset, split 0 (see skpih reproduce's early
    # table for all splits): the open-end comparison is far ahead of
    # comparing the prefix stretched to a whole prototype
    acc = _prefix_accuracies("paper")
    for f in (0.25, 0.5, 0.75):
        early, plain = acc[f]
        assert early >= plain + 0.05, (f, early, plain)
    early, plain = acc[1.0]
    assert abs(early - plain) <= 0.05


def test_predict_prefix_returns_known_classes_only_and_checks_its_input():
    X, y = make_set(["line", "arc"], 4, seed=9)
    clf = DBAPrototypeClassifier(novelty_threshold=0.5, **FAST).fit(X, y)
    assert set(clf.predict_prefix([x[:10] for x in X])) <= set(clf.classes_)
    with pytest.raises(ValueError, match="channels"):
        clf.predict_prefix([np.zeros((10, 2))])
    from sklearn.exceptions import NotFittedError
    with pytest.raises(NotFittedError):
        DBAPrototypeClassifier().predict_prefix(X)


def test_prefix_scores_do_not_depend_on_the_quaternion_sign_under_raw_dtw():
    # metric="dtw" compares raw quaternion components: the prefix is
    # compared with both signs, as predict compares whole queries
    X, y = make_set(["line", "lift"], 4, seed=8, pose=True)
    clf = DBAPrototypeClassifier(metric="dtw", **FAST).fit(X, y)
    prefixes = [x[: len(x) // 2] for x in X[::2]]
    flipped = [np.hstack([p[:, :3], -p[:, 3:]]) for p in prefixes]
    np.testing.assert_allclose(clf.decision_function_prefix(flipped),
                               clf.decision_function_prefix(prefixes), rtol=1e-12)
