"""Quaternion helpers, checked against scipy.spatial.transform.Rotation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

from skpih import quaternion as Q


def random_quaternions(shape, seed):
    """Unit quaternions, scalar first, with random signs."""
    q = np.random.default_rng(seed).normal(size=tuple(shape) + (4,))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def rot(q):
    return Rotation.from_quat(np.reshape(q, (-1, 4)), scalar_first=True)


def same_rotation(p, q, atol=1e-12):
    """|<p, q>| == 1 row-wise for unit quaternions."""
    return np.allclose(np.abs(np.sum(p * q, axis=-1)), 1.0, atol=atol)


finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
quat = arrays(np.float64, 4, elements=finite).filter(
    lambda q: np.linalg.norm(q) > 1e-3
)


# -- scalar order ----------------------------------------------------------


def test_scalar_order_conversion_matches_scipy():
    r = Rotation.random(20, random_state=0)
    wxyz = r.as_quat(scalar_first=True)
    xyzw = r.as_quat()
    np.testing.assert_array_equal(Q.from_scipy_order(xyzw), wxyz)
    np.testing.assert_array_equal(Q.to_scipy_order(wxyz), xyzw)
    np.testing.assert_array_equal(Q.to_scipy_order(Q.from_scipy_order(xyzw)), xyzw)


# -- products, conjugate, inverse -------------------------------------------


def test_multiply_matches_scipy_composition():
    p, q = random_quaternions((50,), 1), random_quaternions((50,), 2)
    expected = (rot(p) * rot(q)).as_quat(scalar_first=True)
    assert same_rotation(Q.multiply(p, q), expected)


def test_multiply_broadcasts():
    p, q = random_quaternions((5, 1), 3), random_quaternions((1, 6), 4)
    out = Q.multiply(p, q)
    assert out.shape == (5, 6, 4)
    for i in range(5):
        for j in range(6):
            expected = (rot(p[i, 0]) * rot(q[0, j])).as_quat(scalar_first=True)
            assert same_rotation(out[i, j], expected[0])


def test_unit_basis_products():
    one, i, j, k = np.eye(4)
    np.testing.assert_array_equal(Q.multiply(i, j), k)
    np.testing.assert_array_equal(Q.multiply(j, i), -k)
    np.testing.assert_array_equal(Q.multiply(i, i), -one)


def test_conjugate_and_inverse_match_scipy_inv():
    q = random_quaternions((30,), 5)
    expected = rot(q).inv().as_quat(scalar_first=True)
    assert same_rotation(Q.conjugate(q), expected)
    assert same_rotation(Q.inverse(q), expected)


def test_inverse_of_non_unit_quaternion():
    q = 3.0 * random_quaternions((10,), 6)
    np.testing.assert_allclose(
        Q.multiply(q, Q.inverse(q)), np.tile([1.0, 0, 0, 0], (10, 1)), atol=1e-14
    )


# -- angle -----------------------------------------------------------------


def test_angle_matches_scipy_magnitude():
    p, q = random_quaternions((200,), 7), random_quaternions((200,), 8)
    expected = (rot(p).inv() * rot(q)).magnitude()
    np.testing.assert_allclose(Q.angle(p, q), expected, atol=1e-12)


def test_angle_is_exact_at_zero_and_half_turn():
    q = random_quaternions((20,), 9)
    np.testing.assert_array_equal(Q.angle(q, q), 0.0)
    np.testing.assert_array_equal(Q.angle(q, -q), 0.0)
    assert Q.angle([1.0, 0, 0, 0], [0.0, 1, 0, 0]) == np.pi
    axes = random_quaternions((20,), 10)[:, 1:]
    half_turns = Q.multiply(q, np.column_stack([np.zeros(20), axes]))
    np.testing.assert_allclose(Q.angle(q, half_turns), np.pi, rtol=1e-14)


def test_angle_is_accurate_for_tiny_angles():
    theta = 1e-9
    q = [np.cos(theta / 2), np.sin(theta / 2), 0.0, 0.0]
    np.testing.assert_allclose(Q.angle([1.0, 0, 0, 0], q), theta, rtol=1e-9)


def test_angle_normalises_its_inputs():
    p, q = random_quaternions((10,), 11), random_quaternions((10,), 12)
    np.testing.assert_allclose(Q.angle(2.5 * p, 0.1 * q), Q.angle(p, q), atol=1e-14)


@settings(max_examples=50, deadline=None)
@given(quat, quat, st.booleans(), st.booleans())
def test_angle_is_sign_invariant_and_bounded(p, q, flip_p, flip_q):
    theta = Q.angle(p, q)
    assert 0.0 <= theta <= np.pi
    flipped = Q.angle(-p if flip_p else p, -q if flip_q else q)
    assert flipped == pytest.approx(theta, abs=1e-12)
    assert Q.angle(q, p) == pytest.approx(theta, abs=1e-12)


# -- hemisphere and continuity ----------------------------------------------


def test_align_hemisphere():
    q = random_quaternions((40,), 13)
    ref = random_quaternions((1,), 14)[0]
    out = Q.align_hemisphere(q, ref)
    assert (out @ ref >= 0).all()
    assert same_rotation(out, q)
    np.testing.assert_array_equal(np.abs(out), np.abs(q))


def test_make_continuous_along_default_and_other_axes():
    q = random_quaternions((30,), 15)
    out = Q.make_continuous(q)
    assert (np.sum(out[1:] * out[:-1], axis=1) >= 0).all()
    np.testing.assert_array_equal(out[0], q[0])
    np.testing.assert_array_equal(np.abs(out), np.abs(q))
    batch = random_quaternions((12, 3), 16)  # sequences along axis 0
    out = Q.make_continuous(batch, axis=0)
    assert (np.sum(out[1:] * out[:-1], axis=-1) >= 0).all()
    for j in range(3):
        np.testing.assert_array_equal(out[:, j], Q.make_continuous(batch[:, j]))


def test_make_continuous_rejects_bad_axis():
    q = random_quaternions((5,), 17)
    with pytest.raises(ValueError, match="axis must index a sequence axis"):
        Q.make_continuous(q, axis=-1)
    with pytest.raises(ValueError, match="axis must index a sequence axis"):
        Q.make_continuous(q, axis=2)
    with pytest.raises(TypeError, match="axis must be an int"):
        Q.make_continuous(q, axis=1.0)
    with pytest.raises(ValueError, match="sequence axis and a component axis"):
        Q.make_continuous(q[0])


# -- Markley mean ------------------------------------------------------------


def test_markley_mean_matches_scipy_mean():
    q = random_quaternions((10,), 18)
    expected = rot(q).mean().as_quat(scalar_first=True)
    mean = Q.markley_mean(q)
    assert same_rotation(mean, expected, atol=1e-10)
    assert mean @ q[0] >= 0


def test_weighted_markley_mean_matches_scipy_mean():
    q = random_quaternions((10,), 19)
    w = np.random.default_rng(20).uniform(0.0, 3.0, size=10)
    w[0] = 0.0  # the sign then follows the first positively weighted input
    expected = rot(q).mean(weights=w).as_quat(scalar_first=True)
    mean = Q.markley_mean(q, weights=w)
    assert same_rotation(mean, expected, atol=1e-10)
    assert mean @ q[1] >= 0


def test_markley_mean_is_vectorised_over_waypoints():
    # 150 waypoints, 10 trajectories each: (150, 10, 4) -> (150, 4)
    q = random_quaternions((150, 10), 21)
    w = np.random.default_rng(22).uniform(0.1, 1.0, size=10)
    mean = Q.markley_mean(q, weights=w)
    assert mean.shape == (150, 4)
    for k in range(150):
        expected = rot(q[k]).mean(weights=w).as_quat(scalar_first=True)
        assert same_rotation(mean[k], expected, atol=1e-10)
    # per-set weights of shape (..., n)
    w2 = np.random.default_rng(23).uniform(0.1, 1.0, size=(150, 10))
    mean2 = Q.markley_mean(q, weights=w2)
    expected = rot(q[7]).mean(weights=w2[7]).as_quat(scalar_first=True)
    assert same_rotation(mean2[7], expected, atol=1e-10)


def test_markley_mean_of_identical_rotations_with_mixed_signs():
    q = random_quaternions((1,), 24)[0]
    stack = np.array([q, -q, q, -q])
    np.testing.assert_allclose(Q.markley_mean(stack), q, atol=1e-14)
    np.testing.assert_allclose(Q.markley_mean(-stack), -q, atol=1e-14)


@settings(max_examples=40, deadline=None)
@given(
    st.integers(1, 8),
    st.integers(0, 10_000),
    st.lists(st.booleans(), min_size=8, max_size=8),
    st.floats(0.1, 10.0),
)
def test_markley_mean_sign_and_scale_invariance(n, seed, flips, scale):
    q = random_quaternions((n,), seed)
    signs = np.where(np.array(flips[:n]), -1.0, 1.0)[:, None]
    mean = Q.markley_mean(q)
    other = Q.markley_mean(scale * signs * q)
    assert np.linalg.norm(mean) == pytest.approx(1.0, abs=1e-12)
    assert np.linalg.norm(other) == pytest.approx(1.0, abs=1e-12)
    assert Q.angle(mean, other) == pytest.approx(0.0, abs=1e-6)


# -- bad input ---------------------------------------------------------------


@pytest.mark.parametrize(
    "func", [Q.conjugate, Q.inverse, Q.from_scipy_order, Q.to_scipy_order]
)
def test_bad_shapes_and_values(func):
    with pytest.raises(ValueError, match=r"must have quaternions \(size 4\)"):
        func(np.ones((2, 3)))
    with pytest.raises(ValueError, match="contains NaN or inf"):
        func([1.0, np.nan, 0.0, 0.0])
    with pytest.raises(TypeError, match="array-like of numbers"):
        func("wxyz")


def test_zero_norm_errors():
    zero = np.zeros(4)
    with pytest.raises(ValueError, match="q contains a zero-norm quaternion"):
        Q.inverse(zero)
    with pytest.raises(ValueError, match="p contains a zero-norm quaternion"):
        Q.angle(zero, [1.0, 0, 0, 0])
    with pytest.raises(ValueError, match="q contains a zero-norm quaternion"):
        Q.markley_mean([[1.0, 0, 0, 0], [0.0, 0, 0, 0]])


def test_markley_mean_bad_weights():
    q = random_quaternions((3,), 25)
    with pytest.raises(ValueError, match="do not broadcast"):
        Q.markley_mean(q, weights=[1.0, 2.0])
    with pytest.raises(ValueError, match="finite and non-negative"):
        Q.markley_mean(q, weights=[1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="finite and non-negative"):
        Q.markley_mean(q, weights=[1.0, np.inf, 1.0])
    with pytest.raises(ValueError, match="all zero"):
        Q.markley_mean(q, weights=[0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., n, 4\)"):
        Q.markley_mean(q[0])
    with pytest.raises(ValueError, match="no quaternion"):
        Q.markley_mean(np.zeros((0, 4)))
