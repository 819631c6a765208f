"""Finite, accepted input never yields inf, NaN or an overflow error.

Values up to ``MAX_ABS_VALUE`` in the squared channels, quaternions of any
finite magnitude and integer radii of any size are accepted; every public
result computed from them is finite (and equal to the result of the
well-scaled equivalent where one exists).
"""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from skpih import DBAPrototypeClassifier, RBFWeightClassifier
from skpih._utils.validation import MAX_ABS_VALUE, MIN_ABS_VALUE
from skpih.exceptions import UnitWarning
from skpih.barycenters import dba
from skpih.metrics import cdist_dtw, dtw, dtw_per_axis, qdtw


def _pose(n, rng, position_scale=1.0):
    q = Rotation.random(n, random_state=rng).as_quat(scalar_first=True)
    return np.hstack([position_scale * rng.normal(size=(n, 3)), q])


def _data(rng, position_scale=1.0, n_per_class=4):
    X, y = [], []
    for label, offset in (("a", 0.0), ("b", 3.0), ("c", -3.0)):
        for _ in range(n_per_class):
            p = _pose(int(rng.integers(8, 14)), rng)
            p[:, :3] = (p[:, :3] * 0.1 + offset) * position_scale
            X.append(p)
            y.append(label)
    return X, np.array(y)


# poses far beyond any workspace: the converter says so with a UnitWarning
# (asserted once below)
pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.UnitWarning")


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        yield


def test_qdtw_of_quaternions_scaled_by_1e300_equals_the_unit_result():
    rng = np.random.default_rng(0)
    a, b = _pose(10, rng), _pose(12, rng)
    big_a, big_b = a.copy(), b.copy()
    big_a[:, 3:] *= 1e300
    big_b[:, 3:] *= -1e300
    assert qdtw(big_a, big_b) == pytest.approx(qdtw(a, b), rel=1e-14)
    # not unit quaternions: read as poses only when asked
    assert dtw_per_axis(big_a, big_b, layout="pose") == pytest.approx(
        dtw_per_axis(a, b), rel=1e-14)
    # dependent DTW compares the raw channels: there 1e300 is a value too large
    with pytest.raises(ValueError, match="a has the value .* at sample 0, channel 3"):
        dtw(big_a, big_b)


@pytest.mark.parametrize("metric", ["dtw", "dtw_per_axis", "qdtw"])
def test_distances_at_the_largest_accepted_positions_are_finite(metric):
    rng = np.random.default_rng(1)
    a = _pose(30, rng, MAX_ABS_VALUE)
    b = _pose(40, rng, MAX_ABS_VALUE)
    a[:, :3] = np.clip(a[:, :3], -MAX_ABS_VALUE, MAX_ABS_VALUE)
    b[:, :3] = -np.sign(a[0, :3]) * MAX_ABS_VALUE  # the largest differences
    func = {"dtw": dtw, "dtw_per_axis": dtw_per_axis, "qdtw": qdtw}[metric]
    assert np.isfinite(func(a, b))
    assert np.isfinite(cdist_dtw([a, b], metric=metric)).all()


@pytest.mark.parametrize("func", [dtw, qdtw, dtw_per_axis])
def test_distances_refuse_positions_that_could_overflow(func):
    rng = np.random.default_rng(2)
    a, b = _pose(5, rng), _pose(6, rng)
    b[4, 1] = 1e154
    with pytest.raises(ValueError, match="b has the value 1e\\+154 at sample 4, channel 1"):
        func(a, b)


THREE = {"max_iter": 3}


@pytest.mark.parametrize("make", [
    lambda: DBAPrototypeClassifier(novelty_threshold="auto",
                                   averaging_params=THREE),
    lambda: DBAPrototypeClassifier(metric="qdtw", novelty_threshold="auto",
                                   averaging_params=THREE),
    lambda: RBFWeightClassifier(novelty_threshold="auto", n_kernels=6, n_waypoints=20),
])
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_classifiers_on_huge_positions_give_finite_distances_and_thresholds(make):
    rng = np.random.default_rng(3)
    X, y = _data(rng, position_scale=MAX_ABS_VALUE / 4)
    with pytest.warns(UnitWarning, match=r"X\[0\] has a position .* m from the origin"):
        clf = make().fit(X, y)
    distances = clf.transform(X)
    assert np.isfinite(distances).all()
    assert np.isfinite(clf.thresholds_).all()
    assert np.isfinite(clf.score_samples(X)).all()
    assert set(clf.predict(X)) == set(y)  # not one class for everything


def test_classifier_refuses_positions_that_could_overflow():
    rng = np.random.default_rng(4)
    X, y = _data(rng)
    X[5] = X[5].copy()
    X[5][2, 0] = 1e200
    with pytest.raises(ValueError, match="\\[5\\] has the value 1e\\+200 at sample 2"):
        DBAPrototypeClassifier().fit(X, y)


@pytest.mark.parametrize("radius", [2**63, 2**70])
def test_radii_beyond_int64_equal_no_band(radius):
    rng = np.random.default_rng(5)
    a, b = _pose(9, rng), _pose(13, rng)
    assert dtw(a, b, radius=radius) == dtw(a, b)
    assert qdtw(a, b, radius=radius) == qdtw(a, b)
    np.testing.assert_array_equal(cdist_dtw([a, b], radius=radius), cdist_dtw([a, b]))
    np.testing.assert_array_equal(dba([a, b], radius=radius, max_iter=3),
                                  dba([a, b], max_iter=3))
    X, y = _data(rng, n_per_class=3)
    unconstrained = DBAPrototypeClassifier(averaging_params=THREE).fit(X, y)
    huge = DBAPrototypeClassifier(averaging_params=THREE,
                                  metric_params={"radius": radius}).fit(X, y)
    np.testing.assert_array_equal(huge.transform(X), unconstrained.transform(X))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1),
       # from just above the smallest accepted magnitude
       log_scale=st.floats(np.log10(MIN_ABS_VALUE) + 2, np.log10(MAX_ABS_VALUE)),
       log_q_scale=st.floats(-6, 307))
def test_distances_of_accepted_input_are_finite(seed, log_scale, log_q_scale):
    rng = np.random.default_rng(seed)
    a = _pose(int(rng.integers(1, 12)), rng)
    b = _pose(int(rng.integers(1, 12)), rng)
    for p in (a, b):
        p[:, :3] = np.clip(p[:, :3] * 10.0**log_scale, -MAX_ABS_VALUE, MAX_ABS_VALUE)
        p[:, 3:] *= 10.0**log_q_scale
    with np.errstate(under="ignore"):  # subnormal squares are finite
        assert np.isfinite(qdtw(a, b))
        assert np.isfinite(dtw_per_axis(a, b, layout="pose"))
        assert np.isfinite(dtw(a[:, :3], b[:, :3]))


def test_quaternion_functions_accept_quaternions_of_any_finite_magnitude():
    from skpih import quaternion

    q = Rotation.random(6, random_state=np.random.default_rng(6)).as_quat(scalar_first=True)
    big = q * 1e300
    np.testing.assert_allclose(quaternion.angle(big, q[::-1]), quaternion.angle(q, q[::-1]),
                               rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(quaternion.markley_mean(big), quaternion.markley_mean(q),
                               rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(quaternion.inverse(big) * 1e300, quaternion.inverse(q),
                               rtol=1e-13, atol=1e-15)
