"""The two DTW kernels of one pair: row by row and anti-diagonal wavefront.

``skpih._kernels.sweep.pair_cost`` takes the row-by-row kernel for narrow
Sakoe-Chiba bands and the wavefront otherwise. Both must give the oracle's
accumulated cost bit for bit (the oracle sums the same squared differences
in the same order) at every radius, on both sides of the switch-over
width, with early abandoning that only ever abandons a pair whose cost is
above the threshold.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import _oracles as oracle  # tests/ is on sys.path
from skpih._kernels.cost import DEPENDENT, PER_CHANNEL, POSE
from skpih._kernels.rows import band_rows, rows_are_faster, widest_row_band
from skpih._kernels.sweep import dtw_lanes, pair_cost


def _oracle_cost(a, b, radius, kind):
    """Accumulated cost: dependent, or per-axis summed in channel order."""
    if kind == DEPENDENT:
        return oracle.acc_cost(a, b, radius)[-1, -1]
    total = 0.0
    for k in range(a.shape[1]):
        total += oracle.acc_cost(a[:, k], b[:, k], radius)[-1, -1]
    return total


def _wavefront_cost(a, b, radius, kind):
    acc = dtw_lanes(a, b, np.zeros(1, dtype=np.int64), b.shape[0], radius,
                    np.inf, kind, 0.0)
    total = 0.0
    for r in range(acc.shape[0]):
        total += acc[r, 0]
    return total


def _walks(rng, n, m, d):
    return (rng.normal(size=(n, d)).cumsum(axis=0),
            rng.normal(size=(m, d)).cumsum(axis=0))


@settings(max_examples=120, deadline=None)
@given(n=st.integers(1, 45), m=st.integers(1, 45),
       d=st.sampled_from([1, 2, 3, 5]),
       kind=st.sampled_from([DEPENDENT, PER_CHANNEL]),
       radius=st.integers(-1, 50), seed=st.integers(0, 2**32 - 1),
       integers=st.booleans())
def test_both_kernels_equal_the_oracle_at_every_radius(n, m, d, kind, radius,
                                                       seed, integers):
    rng = np.random.default_rng(seed)
    a, b = _walks(rng, n, m, d)
    if integers:  # many equal costs: ties between the predecessors
        a, b = np.round(a), np.round(b)
    expected = _oracle_cost(a, b, radius, kind)
    assert band_rows(a, b, radius, np.inf, kind) == expected
    assert _wavefront_cost(a, b, radius, kind) == expected
    assert pair_cost(a, b, radius, np.inf, kind, 0.0) == expected
    assert pair_cost(b, a, radius, np.inf, kind, 0.0) == expected


@pytest.mark.parametrize("kind", [DEPENDENT, PER_CHANNEL])
@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("n, m", [(150, 150), (300, 300), (120, 131)])
def test_switch_over_width(kind, d, n, m):
    # pair_cost changes kernel exactly at the documented band width, and
    # the result is the oracle's on both sides of it
    rng = np.random.default_rng(n + m + kind + d)
    a, b = _walks(rng, n, m, d)
    widest = widest_row_band(d, kind)
    switch = (widest - abs(m - n) - 1) // 2  # widest radius by rows
    for radius in range(max(switch - 1, 0), switch + 3):
        width = abs(m - n) + 2 * radius + 1
        assert rows_are_faster(n, m, d, radius, kind) == (width <= widest)
        expected = _oracle_cost(a, b, radius, kind)
        assert pair_cost(a, b, radius, np.inf, kind, 0.0) == expected
        assert band_rows(a, b, radius, np.inf, kind) == expected
    assert not rows_are_faster(n, m, d, -1, kind)
    assert not rows_are_faster(n, m, 7, 0, POSE)


@pytest.mark.parametrize("kind", [DEPENDENT, PER_CHANNEL])
def test_single_path_band(kind):
    # equal lengths and radius 0: one path, the diagonal
    rng = np.random.default_rng(2 + kind)
    for n in (1, 2, 7, 200):
        a, b = _walks(rng, n, n, 3)
        expected = _oracle_cost(a, b, 0, kind)
        assert band_rows(a, b, 0, np.inf, kind) == expected
        assert pair_cost(a, b, 0, np.inf, kind, 0.0) == expected


@settings(max_examples=80, deadline=None)
@given(n=st.integers(1, 40), m=st.integers(1, 40),
       kind=st.sampled_from([DEPENDENT, PER_CHANNEL]),
       radius=st.integers(0, 6), seed=st.integers(0, 2**32 - 1),
       fraction=st.floats(0.0, 1.5))
def test_rows_abandon_only_above_the_threshold(n, m, kind, radius, seed,
                                               fraction):
    rng = np.random.default_rng(seed)
    a, b = _walks(rng, n, m, 3)
    exact = band_rows(a, b, radius, np.inf, kind)
    for threshold in (fraction * exact, exact, np.nextafter(exact, 0.0)):
        got = band_rows(a, b, radius, threshold, kind)
        if exact <= threshold:
            assert got == exact
        else:
            assert got == exact or got == np.inf


# ---------------------------------------------------------------------------
# the fast path of single pairs (no validation for plain float64 arrays)
# ---------------------------------------------------------------------------


def _validated(func, a, b, **kwargs):
    """``func`` through the validation: the arrays wrapped in lists."""
    return func(a.tolist(), b.tolist(), **kwargs)


@pytest.mark.parametrize("radius", [None, 0, 1, 4, 30, 2**70])
def test_fast_path_equals_the_validated_path(radius):
    from skpih.metrics import dtw, dtw_per_axis

    rng = np.random.default_rng(5)
    for n, m, d in ((12, 12, 3), (9, 15, 2), (20, 6, 1), (8, 8, 7)):
        a, b = _walks(rng, n, m, d)
        assert dtw(a, b, radius=radius) == _validated(dtw, a, b,
                                                      radius=radius)
        assert dtw_per_axis(a, b, radius=radius, layout="generic") == \
            _validated(dtw_per_axis, a, b, radius=radius, layout="generic")


def test_fast_path_hands_padding_and_bad_values_to_the_validation():
    from skpih.metrics import dtw, dtw_per_axis

    rng = np.random.default_rng(6)
    a, b = _walks(rng, 10, 12, 3)
    padded = np.vstack([a, np.full((3, 3), np.nan)])
    for func in (dtw, dtw_per_axis):
        assert func(padded, b, radius=2) == func(a, b, radius=2)
    for bad, match in ((np.inf, "NaN or inf at sample 4"),
                       (np.nan, "NaN or inf at sample 4"),
                       (1e101, "absolute values above 1e\\+100")):
        x = a.copy()
        x[4, 1] = bad
        for func in (dtw, dtw_per_axis):
            with pytest.raises(ValueError, match=match):
                func(x, b)
            with pytest.raises(ValueError, match=match):
                func(b, x, radius=3)
    with pytest.raises(ValueError, match="same channel count"):
        dtw(a, b[:, :2])
    with pytest.raises(ValueError, match="is empty"):
        dtw(a[:0], b)
    with pytest.raises(ValueError, match="must be >= 0"):
        dtw(a, b, radius=-1)


def test_fast_path_compiles_one_signature():
    # read-only, strided, Fortran-ordered, float32 and 1-D inputs go
    # through the validation (copies), never to a new specialisation
    from skpih._kernels.sweep import screened_pair_cost
    from skpih.metrics import dtw

    rng = np.random.default_rng(7)
    a, b = _walks(rng, 10, 12, 2)
    expected = dtw(a, b)
    ro = a.copy()
    ro.flags.writeable = False
    for x in (ro, np.asfortranarray(a), a.astype(np.float32), a[::1, :],
              np.hstack([a, a])[:, :2]):
        assert dtw(x, b) == pytest.approx(expected, rel=1e-6)
    assert dtw(a[:, 0], b[:, 0]) == dtw(a[:, :1].copy(), b[:, :1].copy())
    assert len(screened_pair_cost.signatures) == 1


@pytest.mark.parametrize("radius", [-1, 40])
def test_long_per_axis_pairs_sweep_their_channels_one_at_a_time(radius):
    # above CHANNEL_LANES_MAX cells per diagonal the channels are swept one
    # after the other: the same costs as side by side, bit for bit, and the
    # sum of the channels' own DTWs in channel order
    from skpih._kernels.sweep import CHANNEL_LANES_MAX

    rng = np.random.default_rng(9)
    n = CHANNEL_LANES_MAX // 3 + 20
    a, b = _walks(rng, n, n + 7, 3)
    side_by_side = _wavefront_cost(a, b, radius, PER_CHANNEL)
    total = 0.0
    for k in range(3):
        x, y = a[:, k:k + 1].copy(), b[:, k:k + 1].copy()
        total += _wavefront_cost(x, y, radius, DEPENDENT)
    assert pair_cost(a, b, radius, np.inf, PER_CHANNEL, 0.0) == side_by_side
    assert side_by_side == total
