"""RBF-weight distance (paper Eq. 1 + Eq. 2) and its pairwise matrix."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from skpih.metrics.rbf_weight import cdist_rbf_weight, rbf_weight_distance


def random_pose_weights(n_kernels=25, seed=0):
    rng = np.random.default_rng(seed)
    q = Rotation.random(n_kernels, random_state=seed).as_quat(scalar_first=True)
    return np.hstack([rng.normal(size=(n_kernels, 3)), q * rng.uniform(0.5, 2.0)])


def test_closed_form_for_a_known_shift_and_rotation():
    n_kernels = 25
    wa = random_pose_weights(n_kernels, 1)
    shift = np.array([0.03, -0.04, 0.0])  # |shift| = 0.05
    turn = Rotation.from_rotvec([0.0, 0.0, 0.2])  # 0.2 rad about z
    wb = wa.copy()
    wb[:, :3] += shift
    qa = Rotation.from_quat(wa[:, 3:], scalar_first=True)
    wb[:, 3:] = (qa * turn).as_quat(scalar_first=True)
    expected_p = np.sqrt(n_kernels * 0.05**2)
    expected_o = np.sqrt(n_kernels * 0.2**2)
    expected = expected_p + expected_o
    assert rbf_weight_distance(wa, wb) == pytest.approx(expected, rel=1e-12)
    assert rbf_weight_distance(wa, wb, orientation_weight=0.0) == pytest.approx(
        expected_p, rel=1e-12
    )
    assert rbf_weight_distance(wa, wb, orientation_weight=3.0) == pytest.approx(
        expected_p + 3.0 * expected_o, rel=1e-12
    )


def test_orientation_term_matches_scipy_magnitudes():
    wa, wb = random_pose_weights(10, 2), random_pose_weights(10, 3)
    ra = Rotation.from_quat(wa[:, 3:], scalar_first=True)
    rb = Rotation.from_quat(wb[:, 3:], scalar_first=True)
    eq1 = np.sqrt(np.sum((wa[:, :3] - wb[:, :3]) ** 2))
    eq2 = np.sqrt(np.sum((ra.inv() * rb).magnitude() ** 2))
    assert rbf_weight_distance(wa, wb) == pytest.approx(eq1 + eq2, rel=1e-12)


def test_position_and_generic_layouts():
    rng = np.random.default_rng(4)
    a, b = rng.normal(size=(25, 3)), rng.normal(size=(25, 3))
    assert rbf_weight_distance(a, b) == pytest.approx(np.linalg.norm(a - b), rel=1e-12)
    a, b = rng.normal(size=(25, 7)), rng.normal(size=(25, 7))
    assert rbf_weight_distance(a, b, layout="generic") == pytest.approx(
        np.linalg.norm(a - b), rel=1e-12
    )
    a, b = rng.normal(size=(25, 5)), rng.normal(size=(25, 5))
    assert rbf_weight_distance(a, b) == pytest.approx(np.linalg.norm(a - b), rel=1e-12)


def test_scalar_last_order():
    wa, wb = random_pose_weights(8, 5), random_pose_weights(8, 6)
    to_xyzw = [0, 1, 2, 4, 5, 6, 3]
    assert rbf_weight_distance(
        wa[:, to_xyzw], wb[:, to_xyzw], quaternion_order="xyzw"
    ) == pytest.approx(rbf_weight_distance(wa, wb), rel=1e-14)


def test_identical_weights_are_at_distance_zero():
    w = random_pose_weights(25, 7)
    assert rbf_weight_distance(w, w) == 0.0


@settings(max_examples=40, deadline=None)
@given(
    st.integers(0, 10_000),
    st.lists(st.booleans(), min_size=25, max_size=25),
    st.lists(st.booleans(), min_size=25, max_size=25),
)
def test_sign_flip_invariance_and_symmetry(seed, flips_a, flips_b):
    wa, wb = random_pose_weights(25, seed), random_pose_weights(25, seed + 1)
    d = rbf_weight_distance(wa, wb)
    fa, fb = wa.copy(), wb.copy()
    fa[np.array(flips_a), 3:] *= -1
    fb[np.array(flips_b), 3:] *= -1
    assert rbf_weight_distance(fa, fb) == pytest.approx(d, rel=1e-12)
    assert rbf_weight_distance(wb, wa) == pytest.approx(d, rel=1e-14)
    assert d >= 0


def test_cdist_equals_the_pairwise_loop():
    WA = np.array([random_pose_weights(25, s) for s in range(6)])
    WB = np.array([random_pose_weights(25, s) for s in range(10, 14)])
    D = cdist_rbf_weight(WA, WB, orientation_weight=0.7)
    loop = np.array(
        [[rbf_weight_distance(a, b, orientation_weight=0.7) for b in WB] for a in WA]
    )
    assert D.shape == (6, 4)
    np.testing.assert_allclose(D, loop, rtol=1e-12)


def test_cdist_with_itself_is_symmetric_with_zero_diagonal():
    W = [random_pose_weights(25, s) for s in range(7)]
    D = cdist_rbf_weight(W)
    np.testing.assert_array_equal(D, D.T)
    np.testing.assert_array_equal(np.diag(D), 0.0)
    loop = np.array([[rbf_weight_distance(a, b) for b in W] for a in W])
    np.testing.assert_allclose(D, loop, rtol=1e-12)


def test_cdist_in_blocks():
    from skpih._core.rbf import weight_cdist

    W = np.array([random_pose_weights(5, s) for s in range(9)])
    full = cdist_rbf_weight(W)
    # one row of pairs at a time
    np.testing.assert_array_equal(
        weight_cdist(W, W, 1.0, "pose", block_elements=1), full)


def test_cdist_positions_and_univariate():
    rng = np.random.default_rng(8)
    W = rng.normal(size=(5, 25, 3))
    np.testing.assert_allclose(
        cdist_rbf_weight(W),
        np.linalg.norm(W[:, None] - W[None], axis=(-2, -1)),
        rtol=1e-12,
        atol=1e-15,
    )
    series = rng.normal(size=(4, 25))  # 2-D: a set of univariate weights
    np.testing.assert_allclose(
        cdist_rbf_weight(series),
        np.linalg.norm(series[:, None] - series[None], axis=-1),
        rtol=1e-12,
        atol=1e-15,
    )


# -- bad input ---------------------------------------------------------------


def test_distance_bad_input():
    w = random_pose_weights(5, 9)
    with pytest.raises(ValueError, match="same shape"):
        rbf_weight_distance(w, w[:4])
    with pytest.raises(ValueError, match="same shape"):
        rbf_weight_distance(w, np.vstack([w, np.full((1, 7), np.nan)]))
    with pytest.raises(ValueError, match="wb has NaN or inf at sample 1"):
        bad = w.copy()
        bad[1, 0] = np.inf
        rbf_weight_distance(w, bad)
    with pytest.raises(ValueError, match="wa has a zero-norm quaternion at sample 2"):
        zero = w.copy()
        zero[2, 3:] = 0.0
        rbf_weight_distance(zero, w)
    with pytest.raises(ValueError, match="'orientation_weight' parameter"):
        rbf_weight_distance(w, w, orientation_weight=-1.0)
    with pytest.raises(ValueError, match="'layout' parameter"):
        rbf_weight_distance(w, w, layout="quaternion")
    with pytest.raises(TypeError, match="wa must be array-like of numbers"):
        rbf_weight_distance("w", w)


def test_cdist_bad_input():
    W = np.array([random_pose_weights(5, s) for s in range(3)])
    with pytest.raises(ValueError, match="WA and WB must hold weights of the same"):
        cdist_rbf_weight(W, W[:, :4])
    with pytest.raises(ValueError, match="WA must hold finite weights of one shape"):
        cdist_rbf_weight([W[0], W[1][:4]])
    padded = W.copy()
    padded[:, -1] = np.nan
    with pytest.raises(ValueError, match="WB must hold finite weights of one shape"):
        cdist_rbf_weight(W[:, :4], padded)
    with pytest.raises(ValueError, match="WA is empty"):
        cdist_rbf_weight([])
    with pytest.raises(ValueError, match="'quaternion_order' parameter"):
        cdist_rbf_weight(W, quaternion_order="wzyx")
