"""Numerical edge cases and out-of-bounds checks.

Each test pins one numerical edge case that the module tests do not cover
already: exact 0 and 180 degree orientations, more kernels than samples and
motionless trajectories in the averaging and classifying code, DBA of
identical copies, identical demonstrations with zero novelty thresholds,
float32 / integer / non-contiguous / read-only input everywhere, and the
numba kernels run with bounds checking in a fresh interpreter.
"""

import os
import subprocess
import sys
import tempfile
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from skpih.barycenters import dba, mean_trajectory
from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.metrics import (
    cdist_dtw,
    dtw,
    dtw_path,
    dtw_per_axis,
    lb_keogh,
    nearest_prototypes,
    qdtw,
)
from skpih.metrics.rbf_weight import cdist_rbf_weight, rbf_weight_distance
from skpih.preprocessing import QuaternionHemisphere, RBFResampler, RBFWeightEncoder
from skpih.quaternion import angle
from skpih.rbf import rbf_decode, rbf_encode

from _data import smooth_pose, walk  # tests/ is on sys.path

ROOT = Path(__file__).resolve().parents[1]
FAST = dict(n_kernels=5, n_waypoints=12, max_iter=4)  # of dba
#: the same settings for the classifiers
CLF_FAST = dict(n_kernels=5, n_waypoints=12, averaging_params={"max_iter": 4})
CLASSIFIERS = [DBAPrototypeClassifier, RBFWeightClassifier]

# positions at magnitudes up to 1e6 and walks in metre steps, far beyond a
# robot's workspace: the converter's UnitWarning is incidental here
pytestmark = pytest.mark.filterwarnings(
    "ignore::skpih.exceptions.UnitWarning")

IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def _flipped(t):
    out = np.array(t, copy=True)
    out[:, 3:] *= -1.0
    return out


# --------------------------------------------------------------------------
# orientations at exactly 0 and 180 degrees: no acos of a dot product > 1
# --------------------------------------------------------------------------


def _almost_identical_quaternions():
    """Pairs whose normalised dot product rounds to 1 or slightly above."""
    q = np.array([0.5, 0.5, 0.5, 0.5])
    r = np.array([0.1, 0.7, 0.1, 0.7])
    r /= np.linalg.norm(r)
    return [(q, q), (q, q * (1 + 2e-16)), (q, -q), (r, r * 3.0), (r, -r / 7.0)]


@pytest.mark.parametrize("pair", range(5))
def test_identical_rotations_give_exactly_zero_angle(pair):
    p, q = _almost_identical_quaternions()[pair]
    assert 0.0 <= angle(p, q) < 1e-7
    assert angle(p, p) == 0.0
    a = np.hstack([np.zeros((3, 3)), np.tile(p, (3, 1))])
    b = np.hstack([np.zeros((2, 3)), np.tile(q, (2, 1))])
    for value in (qdtw(a, b), rbf_weight_distance(a[:2], b),
                  cdist_dtw([a, b], metric="qdtw", layout="pose")[0, 1]):
        assert np.isfinite(value) and 0.0 <= value < 1e-7


def test_half_turns_give_exactly_pi():
    half_turns = np.eye(4)[1:]  # 180 degrees about x, y, z
    for q in half_turns:
        for sign in (1.0, -1.0):
            a = np.hstack([np.zeros((1, 3)), IDENTITY[None]])
            b = np.hstack([np.zeros((1, 3)), sign * q[None]])
            assert angle(IDENTITY, sign * q) == np.pi
            assert qdtw(a, b) == pytest.approx(np.pi, rel=1e-15)
            assert rbf_weight_distance(a, b) == pytest.approx(np.pi, rel=1e-15)
            # 2 * acos(|<p, q>|) with the argument clipped to 1
            assert qdtw(a, b) <= np.pi


def test_averaging_antipodal_and_half_turn_quaternions_stays_finite():
    # the same rotation with both signs, and two rotations 180 deg apart
    rng = np.random.default_rng(0)
    base = np.hstack([walk(rng, 20), np.tile(IDENTITY, (20, 1))])
    turned = base.copy()
    turned[:, 3:] = [0.0, 0.0, 0.0, 1.0]
    for X in ([base, _flipped(base)], [base, turned]):
        for orientation in ("markley", "qdtw"):
            result = dba(X, orientation=orientation, **FAST)
            assert np.isfinite(result).all()
            assert_allclose(np.linalg.norm(result[:, 3:], axis=1), 1.0)
        assert np.isfinite(mean_trajectory(X, n_kernels=5, n_waypoints=12)).all()


# --------------------------------------------------------------------------
# more kernels than samples, motionless trajectories, identical copies
# --------------------------------------------------------------------------


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_more_kernels_than_samples_in_averages_and_classifiers(Classifier):
    rng = np.random.default_rng(1)
    X = [walk(rng, n) for n in (1, 2, 3, 4, 2, 3)]
    y = [0, 0, 0, 1, 1, 1]
    params = dict(n_kernels=25, n_waypoints=30, max_iter=3)
    for average in (dba(X[:3], **params), mean_trajectory(X[:3], n_kernels=25,
                                                          n_waypoints=30)):
        assert average.shape == (30, 3) and np.isfinite(average).all()
    clf = Classifier(novelty_threshold="auto", n_kernels=25, n_waypoints=30,
                     averaging_params={"max_iter": 3}).fit(X, y)
    assert np.isfinite(clf.transform(X)).all()
    assert np.isfinite(clf.predict_proba(X)).all()


@pytest.mark.parametrize("pose", [False, True])
def test_motionless_trajectories_under_arc_length(pose):
    # every sample the same pose: no arc length, time is used, with a warning
    point = np.hstack([[0.1, -0.2, 0.3], [0.0, 0.6, 0.0, 0.8]]) if pose else (
        np.array([0.1, -0.2, 0.3]))
    X = [np.tile(point, (n, 1)) for n in (1, 5, 40)]
    expected = np.tile(point, (12, 1))
    with warnings.catch_warnings():
        # the medoid of equal trajectories is the first, a single sample (no
        # warning for positions); the resampled quaternions warn
        warnings.simplefilter("ignore", UserWarning)
        result = dba(X, parametrization="arc_length", **FAST)
    assert_allclose(result, expected, atol=1e-12)
    with pytest.warns(UserWarning, match="zero .*arc length"):
        result = mean_trajectory(X, n_kernels=5, n_waypoints=12,
                                 parametrization="arc_length")
    assert_allclose(result, expected, atol=1e-12)
    for Classifier in CLASSIFIERS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            clf = Classifier(
                n_kernels=5, n_waypoints=12, novelty_threshold=1.0,
                averaging_params={"max_iter": 4,
                                  "parametrization": "arc_length"},
            ).fit(X, [0, 0, 0])
            assert clf.predict(X).tolist() == [0, 0, 0]
        assert_allclose(clf.prototypes_[0], expected, atol=1e-12)


@pytest.mark.parametrize("orientation", ["markley", "qdtw"])
@pytest.mark.parametrize("scale", [1e-9, 1.0, 1e6])
def test_dba_of_identical_copies_is_their_resampling(orientation, scale):
    rng = np.random.default_rng(2)
    traj = smooth_pose(rng, 37, scale)
    expected = rbf_decode(rbf_encode(traj, n_kernels=5), n_waypoints=12)
    # copies given as a list, with other quaternion signs, and NaN padded
    padded = np.full((4, 45, 7), np.nan)
    padded[:] = np.vstack([traj, np.full((8, 7), np.nan)])
    for X in ([traj] * 5, [traj, _flipped(traj), traj], padded):
        result = dba(X, orientation=orientation, **FAST)
        # the canonical sign: first non-zero component of the first quaternion > 0
        sign = np.sign(expected[0, 3])
        assert_allclose(result[:, :3], expected[:, :3], rtol=1e-9,
                        atol=1e-12 * scale)
        assert_allclose(result[:, 3:], sign * expected[:, 3:], atol=1e-9)


_SHARED = [{}, {"averaging": "mean"},
           {"averaging_params": {"max_iter": 4, "orientation": "qdtw"}}]


@pytest.mark.parametrize("Classifier, params", [
    *[(Classifier, params) for Classifier in CLASSIFIERS for params in _SHARED],
    (DBAPrototypeClassifier, {"metric": "qdtw"}),
    (DBAPrototypeClassifier, {"metric": "dtw"}),
])
@pytest.mark.parametrize("scale", [1e-9, 1e6])
@pytest.mark.filterwarnings("ignore::skpih.exceptions.CalibrationWarning")
def test_identical_pose_demonstrations_accept_the_identical_query(
        Classifier, scale, params):
    rng = np.random.default_rng(3)
    a, b = smooth_pose(rng, 30, scale), smooth_pose(rng, 45, scale, turn=-1.0)
    X = [a] * 3 + [b] * 4
    y = ["a"] * 3 + ["b"] * 4
    clf = Classifier(novelty_threshold="auto", **dict(CLF_FAST, **params)).fit(X, y)
    if Classifier is DBAPrototypeClassifier:
        # a copy, resampled, against the average of identical copies: the
        # leave-one-out distances and thresholds are zero up to rounding (RBF
        # weights of a raw copy and of the resampled prototype differ a bit)
        assert (clf.thresholds_ <= 1e-9 * max(scale, 1.0)).all()
    assert clf.predict([a, b, _flipped(a)]).tolist() == ["a", "b", "a"]


# --------------------------------------------------------------------------
# dtypes and memory layouts of the input
# --------------------------------------------------------------------------


def _public_calls(X):
    """Every public function on a set of 3-channel trajectories: name -> output."""
    a, b = X[0], X[1]
    return {
        "dtw": dtw(a, b, radius=2),
        "dtw_path": dtw_path(a, b)[1],
        "dtw_per_axis": dtw_per_axis(a, b),
        "lb_keogh": lb_keogh(a, b, radius=1),
        "cdist_dtw": cdist_dtw(X, metric="dtw_per_axis"),
        "nearest_prototypes": nearest_prototypes(X, X[:2])[1],
        "rbf_encode": rbf_encode(a, n_kernels=4),
        "rbf_weight_distance": rbf_weight_distance(a[:4], b[:4]),
        "cdist_rbf_weight": cdist_rbf_weight([t[:4] for t in X]),
        "mean_trajectory": mean_trajectory(X, n_kernels=4, n_waypoints=6),
        "dba": dba(X, n_kernels=4, n_waypoints=6, max_iter=3),
        "RBFResampler": RBFResampler(n_kernels=4, n_waypoints=6).fit_transform(X),
        "RBFWeightEncoder": RBFWeightEncoder(n_kernels=4).fit_transform(X),
        "QuaternionHemisphere": np.concatenate(
            QuaternionHemisphere().fit_transform(X)),
        "RBFWeightClassifier": RBFWeightClassifier(**CLF_FAST).fit(
            X, [0, 0, 1, 1]).transform(X),
    }


@pytest.fixture(scope="module")
def integer_set():
    rng = np.random.default_rng(4)
    return [rng.integers(-50, 50, size=(n, 3)) for n in (6, 9, 5, 8)]


def test_integer_and_float32_input_equal_the_float64_values(integer_set):
    expected = _public_calls([t.astype(np.float64) for t in integer_set])
    for converted in (integer_set, [t.astype(np.int8) for t in integer_set],
                      [t.astype(np.float32) for t in integer_set]):
        for name, value in _public_calls(converted).items():
            assert_array_equal(value, expected[name], err_msg=name)


def test_float32_values_are_used_at_float32_precision():
    rng = np.random.default_rng(5)
    X = [rng.normal(size=(n, 3)).astype(np.float32) for n in (6, 9, 5, 8)]
    expected = _public_calls([t.astype(np.float64) for t in X])
    for name, value in _public_calls(X).items():
        assert_array_equal(value, expected[name], err_msg=name)


def test_non_contiguous_and_read_only_input_is_read_not_written():
    rng = np.random.default_rng(6)
    X = [rng.normal(size=(n, 3)) for n in (6, 9, 5, 8)]
    expected = _public_calls(X)
    # every other row and column of a bigger array, Fortran order, read-only
    views = []
    for t in X:
        big = np.zeros((2 * len(t), 6))
        big[::2, ::2] = t
        view = big[::2, ::2]
        view.flags.writeable = False
        views.append(view)
    fortran = [np.asfortranarray(t) for t in X]
    for t in fortran:
        t.flags.writeable = False
    for variant in (views, fortran):
        copies = [t.copy() for t in variant]
        for name, value in _public_calls(variant).items():
            assert_array_equal(value, expected[name], err_msg=name)
        for t, c in zip(variant, copies):
            assert_array_equal(t, c)


def test_read_only_pose_input_is_not_normalised_in_place():
    rng = np.random.default_rng(7)
    X = [smooth_pose(rng, n) * [1, 1, 1, -3, -3, -3, -3] for n in (6, 9)]
    for t in X:
        t.flags.writeable = False
    before = [t.copy() for t in X]
    qdtw(X[0], X[1])
    cdist_dtw(X, metric="qdtw", layout="pose")
    dba(X, orientation="qdtw", layout="pose", **FAST)
    QuaternionHemisphere(layout="pose").fit_transform(X)
    DBAPrototypeClassifier(metric="qdtw", novelty_threshold=1.0, layout="pose",
                           **CLF_FAST).fit(X, [0, 0]).predict(X)
    for t, b in zip(X, before):
        assert_array_equal(t, b)


# --------------------------------------------------------------------------
# order of the training samples and quaternion signs (reported bugs)
# --------------------------------------------------------------------------


def test_dba_of_two_trajectories_does_not_depend_on_their_order():
    # with two trajectories both are medoids (equal sums of squared DTW), so
    # the initial barycenter must not be chosen by position in X
    rng = np.random.default_rng(1)
    a, b = walk(rng, 12), walk(rng, 17)
    assert_allclose(dba([b, a], **FAST), dba([a, b], **FAST), rtol=1e-10)


@pytest.mark.parametrize("Classifier", CLASSIFIERS)
def test_two_demonstrations_per_class_predictions_do_not_depend_on_order(
        Classifier):
    rng = np.random.default_rng(0)
    X = [walk(rng, int(rng.integers(5, 20))) for _ in range(4)]
    y = np.array([0, 0, 1, 1])
    Q = [walk(rng, 15) for _ in range(10)]
    a = Classifier(**CLF_FAST).fit(X, y)
    b = Classifier(**CLF_FAST).fit([X[1], X[0], X[3], X[2]], y)
    assert_allclose(b.prototypes_, a.prototypes_, rtol=1e-10, atol=1e-12)
    assert_array_equal(b.predict(Q), a.predict(Q))


def test_dtw_metric_on_poses_is_invariant_to_query_quaternion_signs():
    # metric="dtw" compares quaternion components as numbers: the classifier
    # must give q and -q (one rotation) the same distances
    rng = np.random.default_rng(8)
    X = [smooth_pose(rng, n, turn=t) for n, t in ((20, 1.0), (25, 1.2),
                                                    (22, -1.0), (30, -1.3))]
    clf = DBAPrototypeClassifier(metric="dtw", **CLF_FAST).fit(X, [0, 0, 1, 1])
    queries = [smooth_pose(rng, 18, turn=1.1), smooth_pose(rng, 27, turn=-1.1)]
    assert_allclose(clf.transform([_flipped(q) for q in queries]),
                    clf.transform(queries), rtol=1e-12)
    refit = DBAPrototypeClassifier(metric="dtw", **CLF_FAST).fit(
        [_flipped(t) for t in X], [0, 0, 1, 1])
    assert_allclose(refit.transform(queries), clf.transform(queries), rtol=1e-9)


# --------------------------------------------------------------------------
# numba kernels under NUMBA_BOUNDSCHECK=1, in a fresh interpreter
# --------------------------------------------------------------------------

_BOUNDSCHECK_SCRIPT = textwrap.dedent("""
    import numpy as np
    from numba import njit

    @njit
    def _read(a, i):
        return a[i]

    try:
        _read(np.zeros(3), 3)
    except IndexError:
        pass
    else:
        raise SystemExit("NUMBA_BOUNDSCHECK is not in effect")

    from skpih.barycenters import dba
    from skpih.metrics import (cdist_dtw, dtw, dtw_path, dtw_per_axis,
                               lb_keogh, nearest_prototypes, qdtw)

    rng = np.random.default_rng(0)

    def pose(n):
        q = rng.normal(size=(n, 4))
        return np.hstack([rng.normal(size=(n, 3)),
                          q / np.linalg.norm(q, axis=1, keepdims=True)])

    def band(w):  # an int is a radius in samples, a float a fraction
        return ({} if w is None else
                {"radius": w} if isinstance(w, int) else {"window": w})

    for n, m in [(1, 1), (1, 1000), (1000, 1), (2, 300), (7, 5)]:
        for window in (None, 0, 1, 0.5, 5000):
            a, b = pose(n), pose(m)
            dtw(a, b, **band(window))
            dtw_path(a, b, **band(window))
            dtw_per_axis(a, b, **band(window))
            qdtw(a, b, **band(window))
            lb_keogh(a, b, **band(window))
            lb_keogh(b, a, **band(window))
            X, P = [a, b, pose(3)], [b, a, pose(1)]
            for metric in ("dtw", "dtw_per_axis", "qdtw"):
                cdist_dtw(X, metric=metric, **band(window))
                cdist_dtw(X, P, metric=metric, **band(window))
                for prune in (True, False):
                    nearest_prototypes(X, P, metric=metric, **band(window),
                                       prune=prune)
    for window in (None, 0, 2, 5000):
        for sizes in ([1], [1, 300], [300, 1, 2, 3, 5], [4, 9, 2, 7, 1, 3]):
            X = [pose(n) for n in sizes]
            for orientation in ("markley", "qdtw"):
                for init in ("medoid", 0, "array"):
                    start = pose(2) if init == "array" else init
                    dba(X, max_iter=2, **band(window), orientation=orientation,
                        init=start, n_kernels=3, n_waypoints=5)
    print("ok")
""")


def test_kernels_never_read_out_of_bounds():
    """Run the kernels on extreme lengths and windows with bounds checking.

    Bounds-checked builds go to their own numba cache directory (the normal
    cache holds unchecked builds), kept between runs in the temp directory.
    """
    cache = Path(tempfile.gettempdir()) / f"skpih-numba-boundscheck-{os.getuid()}"
    env = dict(os.environ, NUMBA_BOUNDSCHECK="1", NUMBA_CACHE_DIR=str(cache),
               PYTHONPATH=os.pathsep.join(
                   [str(ROOT), os.environ.get("PYTHONPATH", "")]))
    result = subprocess.run([sys.executable, "-c", _BOUNDSCHECK_SCRIPT],
                            env=env, capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    assert result.stdout.strip() == "ok"
