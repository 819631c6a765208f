"""The one input converter: accepted forms, internal form, and its errors."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from skpih._validation import (
    check_trajectories,
    check_trajectory,
    check_window,
    resolve_layout,
    to_internal_order,
    to_nan_padded,
    to_user_order,
)

from _data import random_pose  # tests/ is on sys.path


def test_list_of_variable_lengths_is_returned_as_float64_c_contiguous():
    rng = np.random.default_rng(0)
    X = [rng.normal(size=(5, 3)).astype(np.float32), rng.integers(0, 5, size=(2, 3))]
    out, layout = check_trajectories(X)
    assert layout == "position"
    assert [t.shape for t in out] == [(5, 3), (2, 3)]
    for t, x in zip(out, X):
        assert t.dtype == np.float64 and t.flags.c_contiguous
        np.testing.assert_array_equal(t, np.asarray(x, dtype=np.float64))


def test_nan_padded_3d_array_is_stripped():
    rng = np.random.default_rng(1)
    X = [rng.normal(size=(4, 3)), rng.normal(size=(7, 3))]
    out, _ = check_trajectories(to_nan_padded(X))
    for t, x in zip(out, X):
        np.testing.assert_array_equal(t, x)


def test_2d_array_is_a_set_of_univariate_series():
    X = np.arange(12.0).reshape(3, 4)
    X[1, 3] = np.nan
    out, layout = check_trajectories(X)
    assert layout == "generic"
    assert [t.shape for t in out] == [(4, 1), (3, 1), (4, 1)]
    np.testing.assert_array_equal(out[2][:, 0], X[2])


def test_object_array_of_numbers_is_accepted():
    X = np.arange(6.0).reshape(2, 3).astype(object)
    out, _ = check_trajectories(X)
    np.testing.assert_array_equal(out[1][:, 0], [3.0, 4.0, 5.0])


def test_list_of_number_lists_is_univariate():
    out, _ = check_trajectories([[1, 2, 3], [4, 5]])
    assert [t.shape for t in out] == [(3, 1), (2, 1)]


def test_non_contiguous_and_read_only_input_is_not_modified():
    rng = np.random.default_rng(2)
    base = random_pose(rng, 10)
    base[:, 3:] *= 3.0  # not unit: the converter normalises a copy
    view = base[::2]
    view.flags.writeable = False
    before = view.copy()
    out, _ = check_trajectories([view])
    np.testing.assert_array_equal(view, before)
    np.testing.assert_allclose(np.linalg.norm(out[0][:, 3:], axis=1), 1.0)


def test_layouts():
    assert resolve_layout(7) == "pose"
    assert resolve_layout(3) == "position"
    assert resolve_layout(12) == "generic"
    assert resolve_layout(7, "generic") == "generic"
    with pytest.raises(ValueError, match="layout='pose' needs 7 channels"):
        resolve_layout(3, "pose")
    with pytest.raises(ValueError, match="layout must be one of"):
        resolve_layout(3, "cartesian")


def test_generic_override_leaves_seven_channels_untouched():
    x = np.arange(21.0).reshape(3, 7)
    out, layout = check_trajectories([x], layout="generic")
    assert layout == "generic"
    np.testing.assert_array_equal(out[0], x)


def test_quaternions_are_unit_scalar_first_and_continuous():
    rng = np.random.default_rng(3)
    p = random_pose(rng, 50)
    signs = rng.choice([-1.0, 1.0], size=50)
    p[:, 3:] *= (signs * rng.uniform(0.5, 2.0, size=50))[:, None]
    out, layout = check_trajectories([p])
    q = out[0][:, 3:]
    assert layout == "pose"
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0)
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) >= 0)
    # same rotations as the input (scipy reads the scalar-first input)
    r_in = Rotation.from_quat(p[:, 3:], scalar_first=True)
    r_out = Rotation.from_quat(q, scalar_first=True)
    np.testing.assert_allclose((r_in.inv() * r_out).magnitude(), 0.0, atol=1e-7)


def test_scalar_last_order_is_converted_and_back():
    rng = np.random.default_rng(4)
    p = random_pose(rng, 6)
    xyzw = p.copy()
    xyzw[:, 3:] = Rotation.from_quat(p[:, 3:], scalar_first=True).as_quat()  # scipy order
    out, _ = check_trajectories([xyzw], quaternion_order="xyzw")
    ref, _ = check_trajectories([p])
    np.testing.assert_allclose(out[0], ref[0])
    np.testing.assert_allclose(to_user_order(ref[0], "xyzw")[:, 3:] * np.sign(
        to_user_order(ref[0], "xyzw")[:, 6:7]), xyzw[:, 3:] * np.sign(xyzw[:, 6:7]))
    np.testing.assert_array_equal(to_internal_order(to_user_order(p, "xyzw"), "xyzw"), p)


@settings(max_examples=40, deadline=None)
@given(
    lengths=st.lists(st.integers(1, 20), min_size=1, max_size=5),
    d=st.sampled_from([1, 3, 7, 12]),
    seed=st.integers(0, 2**31 - 1),
)
def test_padding_round_trip(lengths, d, seed):
    rng = np.random.default_rng(seed)
    X = [rng.normal(size=(n, d)) for n in lengths]
    from_list, _ = check_trajectories(X)
    from_padded, _ = check_trajectories(to_nan_padded(X))
    assert len(from_list) == len(from_padded) == len(X)
    for a, b in zip(from_list, from_padded):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize(
    "X, exc, message",
    [
        ([], ValueError, "X is empty: it holds no trajectory"),
        ([np.zeros((0, 3))], ValueError, r"X\[0\] is empty"),
        ([np.zeros((3, 3)), np.zeros((0, 3))], ValueError, r"X\[1\] is empty"),
        ([np.full((3, 3), np.nan)], ValueError, r"X\[0\] is empty \(no samples, or only NaN"),
        ([np.array([[0.0, 0, 0], [np.nan, 0, 0], [1, 1, 1]])], ValueError,
         r"X\[0\] has NaN or inf at sample 1"),
        ([np.zeros((2, 3)), np.array([[0.0, 0, 0], [np.inf, 0, 0]])], ValueError,
         r"X\[1\] has NaN or inf at sample 1"),
        ([np.zeros((2, 3)), np.zeros((2, 4))], ValueError,
         r"X\[1\] has 4 channels, but X\[0\] has 3"),
        ([[1.0, [2.0, 3.0]]], ValueError, r"X\[0\] is ragged"),
        ([np.array([["a", "b"]])], ValueError, r"X\[0\] is ragged or holds non-numeric values"),
        ([np.array([[1.0, {"a": 1}]], dtype=object)], TypeError,
         r"X\[0\] holds non-numeric values: .*argument must be a string.* number"),
        ([np.array([[1j, 2j]])], ValueError, r"Complex data not supported: X\[0\]"),
        ([np.zeros((2, 2), dtype="M8[s]")],
         TypeError, r"X\[0\] must hold real numbers, got dtype datetime64"),
        (np.zeros(5), ValueError, "X is a 1-D array: Reshape your data"),
        (np.zeros((12, 0)), ValueError, r"Found array with 0 feature\(s\) \(shape=\(12, 0\)\)"),
        ([np.zeros((2, 3, 1))], ValueError, r"X\[0\] must be 1-D or 2-D"),
        ([1.0, 2.0], ValueError, r"X\[0\] is a number, not a trajectory"),
        ("abc", TypeError, "X must be a list of trajectories or an array, got str"),
        ({"a": 1}, TypeError, "X must be a list of trajectories or an array, got dict"),
        (None, TypeError, "got NoneType"),
        (np.zeros((2, 2, 2, 2)), ValueError, "X as an array must be 2-D"),
        ([np.zeros((2, 0))], ValueError, r"X\[0\] has no channels"),
    ],
)
def test_bad_sets_raise_clear_errors(X, exc, message):
    with pytest.raises(exc, match=message):
        check_trajectories(X)


def test_zero_norm_quaternion_names_trajectory_and_sample():
    p = np.zeros((4, 7))
    p[:, 3] = 1.0
    p[2, 3:] = 0.0
    with pytest.raises(ValueError, match=r"X\[1\] has a zero-norm quaternion at sample 2"):
        check_trajectories([np.hstack([np.zeros((3, 3)), np.tile([1.0, 0, 0, 0], (3, 1))]), p])


def test_bad_quaternion_order_and_minimum_count():
    with pytest.raises(ValueError, match="quaternion_order must be one of"):
        check_trajectories([np.zeros((2, 7))], quaternion_order="zyxw")
    with pytest.raises(ValueError, match="at least 2 are required"):
        check_trajectories([np.zeros((2, 3))], min_trajectories=2)


def test_single_trajectory():
    t, layout = check_trajectory(np.arange(6.0).reshape(3, 2))
    assert t.shape == (3, 2) and layout == "generic"
    with pytest.raises(ValueError, match="a is empty"):
        check_trajectory(np.zeros((0, 3)))
    with pytest.raises(ValueError, match="b must be a trajectory, got a scalar"):
        check_trajectory(1.0, name="b")
    with pytest.raises(ValueError, match="a has NaN or inf at sample 0"):
        check_trajectory([[np.nan, 1.0], [1.0, 1.0]])


def test_window():
    assert check_window(None, 5, 9) == -1
    assert check_window(3, 5, 9) == 3
    assert check_window(0.25, 5, 9) == int(np.ceil(0.25 * 9))
    assert check_window(np.float32(0.25), 5, 9) == int(np.ceil(0.25 * 9))
    assert check_window(np.int64(2), 5, 9) == 2
    with pytest.raises(ValueError, match="window must be >= 0"):
        check_window(-1, 5, 5)
    with pytest.raises(ValueError, match=r"must be in \[0, 1\]"):
        check_window(1.5, 5, 5)
    with pytest.raises(TypeError, match="window must be None, an int or a float"):
        check_window("3", 5, 5)
    with pytest.raises(TypeError, match="got bool"):
        check_window(True, 5, 5)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), scale=st.floats(1e-6, 1e6))
def test_conversion_is_idempotent(seed, scale):
    rng = np.random.default_rng(seed)
    p = random_pose(rng, 20)
    p[:, 3:] *= scale
    once, _ = check_trajectories([p])
    twice, _ = check_trajectories(once)
    np.testing.assert_array_equal(once[0], twice[0])


def test_n_jobs():
    from skpih._validation import check_n_jobs

    assert check_n_jobs(None) is None
    assert check_n_jobs(2) == 2
    assert check_n_jobs(np.int64(-1)) == -1
    with pytest.raises(TypeError, match="n_jobs must be None or an int, got str"):
        check_n_jobs("a")
    with pytest.raises(TypeError, match="n_jobs must be None or an int, got float"):
        check_n_jobs(1.5)
    with pytest.raises(TypeError, match="got bool"):
        check_n_jobs(True)
    with pytest.raises(ValueError, match="n_jobs=0 has no meaning"):
        check_n_jobs(0)


@pytest.mark.parametrize("n_jobs, exc", [("a", TypeError), (1.5, TypeError), (0, ValueError)])
def test_metrics_validate_n_jobs(n_jobs, exc):
    from skpih.metrics import cdist_dtw, nearest_prototypes

    X = [np.zeros((3, 2)), np.ones((4, 2))]
    with pytest.raises(exc, match="n_jobs"):
        cdist_dtw(X, n_jobs=n_jobs)
    with pytest.raises(exc, match="n_jobs"):
        nearest_prototypes(X, X, n_jobs=n_jobs)


def test_window_larger_than_any_length_is_clipped_to_the_longer_length():
    for window in (12, 13, 2**63, 2**70, np.uint64(2**64 - 1)):
        assert check_window(window, 10, 12) == 12
        assert check_window(window, 12, 10) == 12
    assert check_window(11, 10, 12) == 11


@pytest.mark.parametrize("scale", [1e-6, 1e160, 1e300, 1.7e308])
def test_quaternions_of_any_finite_magnitude_are_normalised(scale):
    rng = np.random.default_rng(3)
    p = random_pose(rng, 6)
    big = p.copy()
    big[:, 3:] *= scale
    with np.errstate(all="raise"):  # no overflow, underflow or 0/0 on the way
        out, _ = check_trajectories([big])
    expected, _ = check_trajectories([p])
    np.testing.assert_allclose(out[0], expected[0], rtol=0, atol=4e-16)
    np.testing.assert_allclose(np.linalg.norm(out[0][:, 3:], axis=1), 1.0,
                               rtol=0, atol=4e-16)


def test_tiny_quaternion_is_still_a_zero_norm_quaternion():
    p = random_pose(np.random.default_rng(4), 3)
    p[1, 3:] = [1e-200, 0.0, -1e-200, 0.0]
    with pytest.raises(ValueError, match="zero-norm quaternion at sample 1"):
        check_trajectories([p])


def test_unit_quaternions_stay_bit_identical():
    p = random_pose(np.random.default_rng(5), 50)
    out, _ = check_trajectories([p])
    np.testing.assert_array_equal(np.abs(out[0][:, 3:]), np.abs(p[:, 3:]))


@pytest.mark.parametrize("layout, channel", [("pose", 2), ("position", 0), ("generic", 4)])
def test_values_whose_squares_could_overflow_are_refused(layout, channel):
    from skpih._validation import MAX_ABS_VALUE

    rng = np.random.default_rng(6)
    width = {"pose": 7, "position": 3, "generic": 5}[layout]
    x = random_pose(rng, 5)[:, :width] if layout != "generic" else rng.normal(size=(5, 5))
    accepted = x.copy()
    accepted[3, channel] = -MAX_ABS_VALUE
    check_trajectories([x, accepted], layout=layout)
    refused = x.copy()
    refused[3, channel] = np.nextafter(-MAX_ABS_VALUE, -np.inf)
    with pytest.raises(ValueError, match=f"X\\[1\\] has the value .* at sample 3, "
                                         f"channel {channel}: absolute values above"):
        check_trajectories([x, refused], layout=layout)
    with pytest.raises(ValueError, match="a has the value"):
        check_trajectory(refused, layout=layout)


def test_huge_quaternion_components_are_not_refused_as_large_values():
    p = random_pose(np.random.default_rng(7), 4)
    p[:, 3:] *= 1e300
    check_trajectory(p)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(["wxyz", "xyzw"]),
       st.sampled_from([1.0, 3.0, 1e-6, 1e200]), st.booleans())
def test_a_set_is_converted_as_each_trajectory_alone(seed, order, scale,
                                                     generic):
    # sets are checked and normalised all at once; the result must be,
    # bit for bit, that of each trajectory converted on its own
    rng = np.random.default_rng(seed)
    scale = 1.0 if generic else scale  # generic channels: no huge values
    X = []
    for n in rng.integers(1, 40, size=rng.integers(1, 8)):
        x = random_pose(rng, n)
        x[:, 3:] *= scale * rng.choice([-1.0, 1.0], size=(n, 1))
        X.append(x)
    layout = "generic" if generic else "auto"
    got, resolved = check_trajectories(X, layout=layout,
                                       quaternion_order=order)
    for x, t in zip(X, got):
        alone, lay = check_trajectory(x, layout=layout, quaternion_order=order)
        assert lay == resolved
        assert t.flags.c_contiguous and t.dtype == np.float64
        np.testing.assert_array_equal(t.view(np.uint64), alone.view(np.uint64))


def test_quaternion_norms_are_numpys_norms_bit_for_bit():
    from skpih._validation import quaternion_norms

    rng = np.random.default_rng(3)
    q = rng.normal(size=(5000, 4)) * 10.0 ** rng.uniform(-140, 140, (5000, 1))
    q[rng.random(5000) < 0.2, 1] = 0.0
    expected = np.linalg.norm(q, axis=1)
    np.testing.assert_array_equal(quaternion_norms(q).view(np.uint64),
                                  expected.view(np.uint64))
