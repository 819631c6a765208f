"""The one input converter: accepted forms, internal form, and its errors."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from skpih._utils.params import check_window
from skpih._utils.validation import (
    check_trajectories,
    check_trajectory,
    resolve_layout,
    to_internal_order,
    to_nan_padded,
    to_user_order,
)

from _data import random_pose  # tests/ is on sys.path
from skpih.exceptions import AxisOrderWarning, LayoutWarning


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
    out, _ = check_trajectories([view], layout="pose")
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
    x = np.arange(70.0).reshape(10, 7)
    out, layout = check_trajectories([x], layout="generic")
    assert layout == "generic"
    np.testing.assert_array_equal(out[0], x)


def test_quaternions_are_unit_scalar_first_and_continuous():
    rng = np.random.default_rng(3)
    p = random_pose(rng, 50)
    signs = rng.choice([-1.0, 1.0], size=50)
    p[:, 3:] *= (signs * rng.uniform(0.5, 2.0, size=50))[:, None]
    out, layout = check_trajectories([p], layout="pose")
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
    layout = "pose" if d == 7 else "auto"  # random quaternions: poses when declared
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AxisOrderWarning)  # short series
        from_list, _ = check_trajectories(X, layout=layout)
        from_padded, _ = check_trajectories(to_nan_padded(X), layout=layout)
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
        ([np.array([["a", "b"]])], TypeError, r"X\[0\] holds strings \(dtype <U1\)"),
        ([np.array([["1.0", "2.5"]])], TypeError, r"X\[0\] holds strings"),
        ([["1.0", "2.5"]], TypeError, r"X\[0\] holds strings"),
        ([np.array([[1.0, {"a": 1}]], dtype=object)], TypeError,
         r"X\[0\] holds values that are not real numbers: .*argument must be a "
         r"string or a real number, not 'dict'"),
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
        check_trajectories([np.hstack([np.zeros((3, 3)), np.tile([1.0, 0, 0, 0], (3, 1))]), p],
                           layout="pose")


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


@pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning")  # walks
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), scale=st.floats(1e-6, 1e6))
def test_conversion_is_idempotent(seed, scale):
    rng = np.random.default_rng(seed)
    p = random_pose(rng, 20)
    p[:, 3:] *= scale
    once, _ = check_trajectories([p], layout="pose")
    twice, _ = check_trajectories(once)  # unit now: auto reads a pose
    np.testing.assert_array_equal(once[0], twice[0])


def test_n_jobs():
    from skpih._utils.params import check_n_jobs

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
        out, _ = check_trajectories([big], layout="pose")
    expected, _ = check_trajectories([p])
    np.testing.assert_allclose(out[0], expected[0], rtol=0, atol=4e-16)
    np.testing.assert_allclose(np.linalg.norm(out[0][:, 3:], axis=1), 1.0,
                               rtol=0, atol=4e-16)


def test_tiny_quaternion_is_still_a_zero_norm_quaternion():
    p = random_pose(np.random.default_rng(4), 3)
    p[1, 3:] = [1e-200, 0.0, -1e-200, 0.0]
    with pytest.raises(ValueError, match="zero-norm quaternion at sample 1"):
        check_trajectories([p], layout="pose")


def test_unit_quaternions_stay_bit_identical():
    p = random_pose(np.random.default_rng(5), 50)
    out, _ = check_trajectories([p])
    np.testing.assert_array_equal(np.abs(out[0][:, 3:]), np.abs(p[:, 3:]))


@pytest.mark.parametrize("layout, channel", [("pose", 2), ("position", 0), ("generic", 4)])
# a pose 1e100 m from the origin: the converter's UnitWarning is incidental
@pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning")
def test_values_whose_squares_could_overflow_are_refused(layout, channel):
    from skpih._utils.validation import MAX_ABS_VALUE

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
    check_trajectory(p, layout="pose")


# --------------------------------------------------------------------------
# layout="auto" on 7 channels: a pose only if channels 3-6 are unit quaternions
# --------------------------------------------------------------------------

from skpih._utils.params import QUATERNION_UNIT_TOL  # noqa: E402


def _unit_poses(seed, lengths=(9, 12, 7)):
    """Pose trajectories with scipy's random unit quaternions (scalar first)."""
    rng = np.random.default_rng(seed)
    return [np.hstack([rng.normal(size=(n, 3)),
                       Rotation.random(n, random_state=rng).as_quat(scalar_first=True)])
            for n in lengths]


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1),
       order=st.sampled_from(["wxyz", "xyzw"]),
       # a norm error inside the tolerance: float32 storage, 4-decimal rounding
       wobble=st.sampled_from([0.0, 1e-7, 2e-4, 0.9 * QUATERNION_UNIT_TOL]))
def test_unit_quaternions_within_the_tolerance_read_as_poses(seed, order, wobble):
    X = _unit_poses(seed)
    rng = np.random.default_rng(seed)
    for t in X:
        t[:, 3:] *= 1.0 + wobble * rng.choice([-1.0, 1.0], (len(t), 1))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no LayoutWarning, no AxisOrderWarning
        out, layout = check_trajectories(X, quaternion_order=order)
    assert layout == "pose"
    for t in out:
        np.testing.assert_allclose(np.linalg.norm(t[:, 3:], axis=1), 1.0, rtol=1e-15)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), which=st.integers(0, 2),
       sample=st.integers(0, 6), excess=st.sampled_from([1.1, 2.0, 1e3]))
def test_a_norm_off_by_more_than_the_tolerance_among_unit_ones_is_named(
        seed, which, sample, excess):
    # the other samples are unit quaternions: the set reads as poses, and the
    # one that is not is an error naming it
    X = _unit_poses(seed)
    scale = 1.0 + excess * QUATERNION_UNIT_TOL * (1 if seed % 2 else -1)
    X[which][sample, 3:] *= scale
    norm = np.linalg.norm(X[which][sample, 3:])  # the reference: numpy's norm
    with pytest.raises(ValueError) as info:
        check_trajectories(X)
    message = str(info.value)
    assert message.startswith(
        f"X[{which}] has a quaternion of norm {norm:.6g} at sample {sample}")
    assert "reads X as poses" in message and "layout='pose'" in message


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), excess=st.sampled_from([1.1, 2.0, 1e3]))
def test_mostly_non_unit_quaternions_read_as_generic_with_a_warning(seed,
                                                                    excess):
    X = _unit_poses(seed)
    rng = np.random.default_rng(seed)
    for t in X:  # every sample off but the first of each trajectory
        t[1:, 3:] *= 1.0 + excess * QUATERNION_UNIT_TOL * rng.choice(
            [-1.0, 1.0], (len(t) - 1, 1))
    norm = np.linalg.norm(X[0][1, 3:])  # the first off: numpy's norm
    with pytest.warns(LayoutWarning) as record:
        out, layout = check_trajectories(X)
    assert layout == "generic"
    message = str(record[0].message)
    assert f"X[0] has a quaternion of norm {norm:.6g} at sample 1" in message
    assert "layout='pose'" in message and "layout='generic'" in message
    for a, b in zip(out, X):  # generic: the numbers as given
        np.testing.assert_array_equal(a, b)


def test_the_first_trajectory_and_sample_off_are_named():
    X = _unit_poses(0)
    X[1][4, 3:] *= 3.0
    X[1][6, 3:] *= 3.0
    X[2][0, 3:] *= 3.0
    with pytest.raises(ValueError, match=r"^X\[1\] has a quaternion of norm 3 at sample 4"):
        check_trajectories(X)
    with pytest.raises(ValueError, match=r"^b has a quaternion of norm 3 at sample 4"):
        check_trajectory(X[1], name="b")


def test_explicit_layouts_are_obeyed_without_warning():
    X = _unit_poses(1)
    X[0][:, 3:] *= 5.0  # not unit
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        poses, layout = check_trajectories(X, layout="pose")
        generic, other = check_trajectories(X, layout="generic")
    assert layout == "pose" and other == "generic"
    np.testing.assert_allclose(np.linalg.norm(poses[0][:, 3:], axis=1), 1.0)
    np.testing.assert_array_equal(generic[0], X[0])
    # read by layout="auto": the other trajectories hold unit quaternions
    with pytest.raises(ValueError, match=r"X\[0\] has a quaternion of norm 5 at sample 0"):
        resolve_layout(7, trajectories=X)
    with pytest.warns(LayoutWarning):
        assert resolve_layout(7, trajectories=X[:1]) == "generic"
    assert resolve_layout(7) == "pose"  # no data to look at: by the count


def test_seven_generic_channels_are_not_normalised_by_any_estimator():
    """The reported misread: seven generic channels read as a pose had their
    quaternion columns normalised; now every public function reads them as
    given (through the one converter), with the warning."""
    from skpih import DTWKMeans, RBFResampler, dba, mean_trajectory
    from skpih.metrics import cdist_dtw, dtw_per_axis

    rng = np.random.default_rng(2)
    X = [rng.normal(size=(30, 7)) for _ in range(4)]
    calls = {
        "mean_trajectory": lambda: mean_trajectory(X, n_kernels=30, n_waypoints=30),
        "dba": lambda: dba(X, n_kernels=None, n_waypoints=None),
        "RBFResampler": lambda: RBFResampler(n_kernels=30, n_waypoints=30).fit_transform(X),
        "dtw_per_axis": lambda: dtw_per_axis(X[0], X[1]),
        "cdist_dtw": lambda: cdist_dtw(X, metric="dtw_per_axis"),
        "DTWKMeans": lambda: DTWKMeans(n_clusters=2, n_kernels=None,
                                       n_waypoints=None).fit(X),
    }
    for name, call in calls.items():
        with pytest.warns(LayoutWarning):
            call()
    # generic: per-axis DTW sums all seven channels (a pose would use x, y, z)
    with pytest.warns(LayoutWarning):
        per_axis = dtw_per_axis(X[0], X[1])
    assert per_axis == pytest.approx(dtw_per_axis(X[0], X[1], layout="generic"))
    # the mean of identical lengths without resampling is numpy's mean
    with pytest.warns(LayoutWarning):
        mean = mean_trajectory(X, n_kernels=None, n_waypoints=None)
    np.testing.assert_allclose(mean, np.mean(X, axis=0), rtol=1e-15)


def test_embedded_and_round_tripped_data_read_as_poses(tmp_path):
    from skpih.datasets import (
        load_peg_in_hole,
        load_trajectory_directory,
        save_trajectory_directory,
    )

    data = load_peg_in_hole()
    save_trajectory_directory(tmp_path / "db", data.data[:12], data.target[:12])
    back = load_trajectory_directory(tmp_path / "db")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert check_trajectories(data.data)[1] == "pose"
        assert check_trajectories(back.data)[1] == "pose"
        assert check_trajectories(
            [to_user_order(t, "xyzw") for t in data.data[:5]], quaternion_order="xyzw"
        )[1] == "pose"


# --------------------------------------------------------------------------
# aeon's (n_cases, n_channels, n_timepoints) layout
# --------------------------------------------------------------------------


def test_a_3d_array_with_fewer_time_steps_than_channels_warns_with_both_readings():
    X = np.random.default_rng(3).normal(size=(20, 3, 100))
    with pytest.warns(AxisOrderWarning) as record:
        out, layout = check_trajectories(X)
    message = str(record[0].message)
    assert "20 trajectories of 3 samples and 100 channels" in message
    assert "20 trajectories of 100 samples and 3 channels" in message
    assert "X.transpose(0, 2, 1)" in message
    assert [t.shape for t in out] == [(3, 100)] * 20  # read as said, not changed
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fixed, _ = check_trajectories(X.transpose(0, 2, 1))
    assert [t.shape for t in fixed] == [(100, 3)] * 20


def test_a_list_of_equally_shaped_arrays_in_aeon_layout_warns():
    X = list(np.random.default_rng(4).normal(size=(5, 2, 40)))
    with pytest.warns(AxisOrderWarning, match=r"\[x\.T for x in X\]"):
        check_trajectories(X)


def test_no_axis_warning_for_poses_long_series_or_lists_of_several_lengths():
    rng = np.random.default_rng(5)
    poses = np.stack(_unit_poses(6, lengths=(4, 4, 4)))  # 4 samples < 7 channels
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert check_trajectories(poses)[1] == "pose"
        check_trajectories(rng.normal(size=(3, 10, 10)))  # as many steps as channels
        check_trajectories([rng.normal(size=(2, 5)), rng.normal(size=(3, 5))])
        check_trajectories(rng.normal(size=(4, 3)))  # 2-D: univariate series


def test_estimators_warn_about_aeon_layout_through_the_converter():
    from skpih import DBAPrototypeClassifier, DTWKMeans

    X = np.random.default_rng(7).normal(size=(12, 3, 100))
    y = np.repeat([0, 1], 6)
    with pytest.warns(AxisOrderWarning):
        DBAPrototypeClassifier(n_kernels=3, n_waypoints=3,
                               averaging_params={"max_iter": 2}).fit(X, y)
    with pytest.warns(AxisOrderWarning):
        DTWKMeans(n_clusters=2, n_kernels=3, n_waypoints=3, max_iter=2).fit(X)


# random walks leave a workspace; sets of short equal lengths look like aeon's
@pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning")
@pytest.mark.filterwarnings("ignore::skpih.exceptions.AxisOrderWarning")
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
    layout = "generic" if generic else "pose"
    got, resolved = check_trajectories(X, layout=layout,
                                       quaternion_order=order)
    for x, t in zip(X, got):
        alone, lay = check_trajectory(x, layout=layout, quaternion_order=order)
        assert lay == resolved
        assert t.flags.c_contiguous and t.dtype == np.float64
        np.testing.assert_array_equal(t.view(np.uint64), alone.view(np.uint64))


def test_quaternion_norms_are_numpys_norms_bit_for_bit():
    from skpih._utils.quaternions import quaternion_norms

    rng = np.random.default_rng(3)
    q = rng.normal(size=(5000, 4)) * 10.0 ** rng.uniform(-140, 140, (5000, 1))
    q[rng.random(5000) < 0.2, 1] = 0.0
    expected = np.linalg.norm(q, axis=1)
    np.testing.assert_array_equal(quaternion_norms(q).view(np.uint64),
                                  expected.view(np.uint64))


# --------------------------------------------------------------------------
# magnitudes and units
# --------------------------------------------------------------------------


def test_a_trajectory_of_only_tiny_values_is_refused():
    from skpih._utils.validation import MIN_ABS_VALUE

    tiny = np.full((4, 3), MIN_ABS_VALUE / 10)
    with pytest.raises(ValueError, match=r"X\[1\] has no value of magnitude "
                                         r"1e-100 or more \(the largest is 1e-101\)"):
        check_trajectories([np.ones((4, 3)), tiny])
    # zeros, and one value at the limit, are fine
    check_trajectories([np.zeros((4, 3))])
    tiny[2, 1] = MIN_ABS_VALUE
    check_trajectories([tiny])
    # of a pose, the positions count (its quaternions are normalised)
    pose = np.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (5, 1))
    pose[:, :3] = MIN_ABS_VALUE / 10
    with pytest.raises(ValueError, match="a has no value of magnitude"):
        check_trajectory(pose)


def test_pose_positions_beyond_the_workspace_warn():
    from skpih._utils.validation import WORKSPACE_RADIUS
    from skpih.exceptions import UnitWarning

    pose = np.tile([0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (5, 1))
    pose[3, :3] = [0.0, WORKSPACE_RADIUS + 1.0, 0.0]
    with pytest.warns(UnitWarning, match=r"X\[0\] has a position 11 m from the "
                                         r"origin at sample 3: .* position_unit='mm'"):
        check_trajectories([pose])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_trajectories([pose[:, :3]])  # positions alone: no unit implied
        pose[3, :3] = [0.0, WORKSPACE_RADIUS - 0.01, 0.0]
        check_trajectories([pose])


def test_a_model_fitted_on_auto_poses_needs_unit_quaternions_in_queries():
    from skpih import DBAPrototypeClassifier

    rng = np.random.default_rng(10)
    X = [np.hstack([np.cumsum(0.01 * rng.normal(size=(20, 3)), axis=0) + [0, i, 0],
                    np.tile([1.0, 0.0, 0.0, 0.0], (20, 1))]) for i in range(4)]
    y = [0, 0, 1, 1]
    query = X[2].copy()
    query[3, 3:] *= 2.0  # a norm of 2 among unit quaternions
    clf = DBAPrototypeClassifier(n_kernels=4, n_waypoints=8).fit(X, y)
    assert clf.layout_ == "pose"
    with pytest.raises(ValueError, match=r"X\[1\] has a quaternion of norm 2 at "
                                         r"sample 3 .* the model reads its input "
                                         r"as poses"):
        clf.predict([X[0], query])
    # declared poses normalise every quaternion
    declared = DBAPrototypeClassifier(n_kernels=4, n_waypoints=8,
                                      layout="pose").fit(X, y)
    assert declared.predict([query]).tolist() == [1]
