"""``from_aeon``: aeon's (n_cases, n_channels, n_timepoints) collections in.

The reference reading is aeon's own: its ``pd-multiindex`` conversion, a
DataFrame indexed by (case, time point) with one column per channel, is
time-major like skpih's data model.
"""

import warnings

import numpy as np
import pytest

aeon_datasets = pytest.importorskip("aeon.datasets")
from aeon.utils.conversion import convert_collection  # noqa: E402

from skpih.datasets import from_aeon  # noqa: E402
from skpih.exceptions import AxisOrderWarning  # noqa: E402


def _time_major(collection):
    """Each case as (n_timepoints, n_channels), by aeon's multi-index frame."""
    frame = convert_collection(collection, "pd-multiindex")
    return [frame.loc[case].to_numpy() for case in frame.index.unique(level=0)]


def test_a_3d_collection_is_transposed_as_aeon_reads_it():
    X, _ = aeon_datasets.load_basic_motions()  # (80, 6, 100), shipped with aeon
    out = from_aeon(X)
    assert out.shape == (X.shape[0], X.shape[2], X.shape[1])
    assert out.flags.c_contiguous and out.dtype == np.float64
    for ours, theirs in zip(out, _time_major(X)):
        np.testing.assert_array_equal(ours, theirs)
    with warnings.catch_warnings():
        warnings.simplefilter("error", AxisOrderWarning)
        from skpih._utils.validation import check_trajectories

        check_trajectories(out)  # the converted set is read without a warning
    with pytest.warns(AxisOrderWarning, match=r"from_aeon\(X\)"):
        check_trajectories(X)  # the raw one is not


def test_a_list_of_unequal_lengths_is_converted_case_by_case():
    X, _ = aeon_datasets.load_japanese_vowels()  # list of (12, n_i)
    out = from_aeon(X)
    assert len(out) == len(X)
    assert {t.shape[1] for t in out} == {12}
    for ours, theirs in zip(out, _time_major(X)):
        np.testing.assert_array_equal(ours, theirs)


def test_univariate_2d_collections_are_already_in_skpih_layout():
    X, _ = aeon_datasets.load_gunpoint(split="train")  # (50, 1, 150)
    np.testing.assert_array_equal(from_aeon(X)[..., 0], X[:, 0, :])
    flat = X[:, 0, :]
    out = from_aeon(flat)
    np.testing.assert_array_equal(out, flat)
    assert out is not flat


def test_values_and_nan_are_kept():
    X = np.arange(24.0).reshape(2, 3, 4)
    X[1, :, 3] = np.nan  # aeon pads unequal lengths this way in 3-D arrays too
    out = from_aeon(X)
    np.testing.assert_array_equal(out, np.swapaxes(X, 1, 2))


@pytest.mark.parametrize("X, error, match", [
    (np.zeros(5), ValueError, "must be 3-D .* or 2-D"),
    (np.zeros((2, 3, 4, 5)), ValueError, "must be 3-D .* or 2-D"),
    (np.zeros((0, 3, 4)), ValueError, "X is empty"),
    ([], ValueError, "X is empty"),
    ([np.zeros((2, 5)), np.zeros((3, 5))], ValueError, r"X\[1\] has 3 channels .* X\[0\] has 2"),
    ([np.zeros(5)], ValueError, r"X\[0\] must be a 2-D array \(n_channels, n_timepoints\)"),
    ("data.ts", TypeError, "must be an aeon collection"),
    ({"a": 1}, TypeError, "must be an aeon collection"),
    ([np.array([["a", "b"]])], TypeError, r"X\[0\] holds strings"),
])
def test_bad_collections_are_named(X, error, match):
    with pytest.raises(error, match=match):
        from_aeon(X)
