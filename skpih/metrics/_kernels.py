"""Numba kernels of the DTW family (private).

Conventions shared by every kernel:

* series are float64 C-contiguous arrays ``(n, d)``;
* ``radius`` is the Sakoe-Chiba radius from :func:`skpih._validation.check_window`,
  ``-1`` meaning no constraint; the band is tslearn's ``sakoe_chiba_mask``
  (for ``n <= m`` row ``i`` meets columns ``i - r .. i + (m - n) + r``, the
  mirror image for ``n > m``), see :func:`_band`;
* the local cost of a cell is accumulated channel by channel,
  ``c = sum_k (a_ik - b_jk)**2``, and a cell's accumulated cost is
  ``c + min(diagonal, up, left)``: the very operations of tslearn, so results
  agree bit for bit, and every lower bound below is computed with the same
  operations in the same order, which makes it a lower bound in floating
  point too (rounding is monotone);
* distances return the *accumulated* (squared) cost; the public wrappers take
  the square root.

Nothing here is compiled at import: no eager signatures. Kernels that
divide use ``error_model="numpy"`` (IEEE division, no Python zero-division
check), which keeps their loops vectorisable; their divisors are never 0.
"""

import numpy as np
from numba import njit

_INF = np.inf


@njit(cache=True, nogil=True)
def _band(i, n, m, radius):
    """Inclusive column range ``(lo, hi)`` of row ``i`` in the band."""
    if radius < 0:
        return 0, m - 1
    if n <= m:
        lo = i - radius
        hi = i + (m - n) + radius
    else:
        lo = i - (n - m) - radius
        hi = i + radius
    if lo < 0:
        lo = 0
    if hi > m - 1:
        hi = m - 1
    return lo, hi


# arctan on [0, 1] as in Cephes (range reduction at 0.66, rational
# approximation, ~1 ulp): branch-free, so diagonal loops stay vectorised
_ATAN_P = (-8.750608600031904122785e-1, -1.615753718733365076637e1,
           -7.500855792314704667340e1, -1.228866684490136173410e2,
           -6.485021904942025371773e1)
_ATAN_Q = (2.485846490142306297962e1, 1.650270098316988542046e2,
           4.328810604912902668951e2, 4.853903996359136964868e2,
           1.945506571482613964425e2)
_PIO4 = 7.85398163397448309616e-1
_MOREBITS = 6.123233995736765886130e-17


@njit(cache=True, nogil=True, error_model="numpy")
def _atan01(x):
    """``arctan(x)`` for ``0 <= x <= 1``."""
    big = x > 0.66
    r = (x - 1.0) / (x + 1.0) if big else x
    z = r * r
    p = ((((_ATAN_P[0] * z + _ATAN_P[1]) * z + _ATAN_P[2]) * z + _ATAN_P[3])
         * z + _ATAN_P[4])
    q = (((((z + _ATAN_Q[0]) * z + _ATAN_Q[1]) * z + _ATAN_Q[2]) * z
          + _ATAN_Q[3]) * z + _ATAN_Q[4])
    y = r * (z * p / q) + r
    return (_PIO4 + (y + 0.5 * _MOREBITS)) if big else y


@njit(cache=True, nogil=True, error_model="numpy")
def _angle_sq_from_chords(dm, dp):
    """Squared geodesic angle from ``|q_a - s q_b|**2`` and ``|q_a + s q_b|**2``.

    With ``s = sign(<q_a, q_b>)`` this is ``(2 * acos(|<q_a, q_b>|))**2``
    written as ``(4 * atan(|q_a - s q_b| / |q_a + s q_b|))**2``: exact 0 for
    equal quaternions and accurate for small angles, where ``acos`` of a dot
    product close to 1 loses half the digits (``dp >= 2`` for unit
    quaternions, so the ratio is in [0, 1]).
    """
    theta = 4.0 * _atan01(np.sqrt(dm / dp))
    return theta * theta


# ---------------------------------------------------------------------------
# distances: anti-diagonal wavefront, O(min(n, m)) memory
# ---------------------------------------------------------------------------
#
# The cells of anti-diagonal k = i + j depend only on diagonals k - 1 and
# k - 2, so a whole diagonal is one vectorisable loop (no min/add chain from
# cell to cell). With ``a`` the shorter series (n <= m), diagonal buffers are
# indexed by ``p = i + 1``; ``p = 0`` is the boundary (0 before the first
# cell, inf after). Before diagonal k is written, the cell just below its
# range is set to inf and the cell just above it after: the next two
# diagonals read nothing stale (both range limits grow by at most one per
# diagonal). Local costs are computed first for the whole diagonal from
# channel-major copies, ``b`` reversed so that both reads are contiguous.
# Independent recurrences with the same lengths and band share one sweep as
# interleaved *lanes* (cell ``p`` of lane ``l`` at ``p * lanes + l``): up to
# 8 pairs of a distance matrix, or the channels of per-axis DTW.
#
# kinds of local cost
_DEPENDENT = 0  # sum over channels of squared differences (one recurrence)
_PER_CHANNEL = 1  # one 1-D recurrence per channel (each in its own lane)
_POSE = 2  # ||p_a - p_b||**2 + w * theta(q_a, q_b)**2 (one recurrence)


@njit(cache=True, nogil=True)
def _diag_range(k, n, m, radius):
    """Rows ``(ilo, ihi)`` of anti-diagonal ``k`` inside the band (n <= m)."""
    ilo = max(0, k - m + 1)
    ihi = min(n - 1, k)
    if radius >= 0:
        # band: -r <= j - i <= (m - n) + r with j = k - i
        ilo = max(ilo, (k - (m - n) - radius + 1) // 2)
        ihi = min(ihi, (k + radius) // 2)
    return ilo, ihi


@njit(cache=True, nogil=True, error_model="numpy")
def _diag_cost(kind, at, br, lo, cnt, off, weight, cost):
    """Local costs of ``cnt`` flat cells of a diagonal into ``cost[0, :cnt]``.

    The cells are ``at[:, lo:lo + cnt]`` against ``br[:, off:off + cnt]``.
    ``_DEPENDENT`` or ``_POSE`` (``_PER_CHANNEL`` runs as ``_DEPENDENT`` on
    one channel per lane, see :func:`_dtw_lanes`); ``cost[1:4]`` is scratch.
    """
    c = cost[0]
    n_pos = at.shape[0] if kind == _DEPENDENT else 3
    for t in range(cnt):
        c[t] = 0.0
    for ch in range(n_pos):
        x = at[ch, lo:lo + cnt]
        y = br[ch, off:off + cnt]
        for t in range(cnt):
            diff = x[t] - y[t]
            c[t] += diff * diff
    if kind == _POSE:
        # chords |q_a - s q_b|, |q_a + s q_b| with s = sign(<q_a, q_b>)
        sgn, dm, dp = cost[1], cost[2], cost[3]
        for t in range(cnt):
            sgn[t] = 0.0
            dm[t] = 0.0
            dp[t] = 0.0
        for ch in range(3, 7):
            x = at[ch, lo:lo + cnt]
            y = br[ch, off:off + cnt]
            for t in range(cnt):
                sgn[t] += x[t] * y[t]
        for t in range(cnt):
            sgn[t] = 1.0 if sgn[t] >= 0.0 else -1.0
        for ch in range(3, 7):
            x = at[ch, lo:lo + cnt]
            y = br[ch, off:off + cnt]
            for t in range(cnt):
                u = x[t] - sgn[t] * y[t]
                v = x[t] + sgn[t] * y[t]
                dm[t] += u * u
                dp[t] += v * v
        for t in range(cnt):
            c[t] = c[t] + weight * _angle_sq_from_chords(dm[t], dp[t])


@njit(cache=True, nogil=True)
def _sq_costs(at, br, lo, off, cnt, c):
    """``c[t] = sum_ch (at[ch, lo + t] - br[ch, off + t])**2`` for t < cnt.

    :func:`_diag_cost` of ``_DEPENDENT`` (the same operations in the same
    order) on unsigned indices: with no negative-index wraparound to
    handle, the loops vectorise on the whole arrays, without a slice (and
    its reference counting) per diagonal, which dominates short diagonals.
    """
    for t in range(cnt):
        c[t] = 0.0
    for ch in range(at.shape[0]):
        for t in range(cnt):
            diff = at[ch, lo + t] - br[ch, off + t]
            c[t] += diff * diff


@njit(cache=True, nogil=True)
def _step_u(c, d0, d1, d2, lo, lanes, cnt):
    """One diagonal of the recurrence, on unsigned indices (vectorised).

    ``d2[lo + lanes + t] = c[t] + min(d0[lo + t], d1[lo + t],
    d1[lo + lanes + t])``: diagonal, up and left predecessors.
    """
    for t in range(cnt):
        x = d0[lo + t]
        y = d1[lo + t]
        z = d1[lo + lanes + t]
        x = x if x < y else y
        x = x if x < z else z
        d2[lo + lanes + t] = c[t] + x


@njit(cache=True, nogil=True)
def _step_1d_u(at, br, d0, d1, d2, lo, off, lanes, cnt):
    """:func:`_sq_costs` of one channel and :func:`_step_u` in one loop.

    The same operations (``0.0 + diff**2`` is ``diff**2``).
    """
    for t in range(cnt):
        u = d0[lo + t]
        v = d1[lo + t]
        w = d1[lo + lanes + t]
        u = u if u < v else v
        u = u if u < w else w
        diff = at[0, lo + t] - br[0, off + t]
        d2[lo + lanes + t] = diff * diff + u


@njit(cache=True, nogil=True)
def _lane_mins(x, lanes, mins):
    """``mins[l] = min(mins[l], x[t])`` over the cells ``t`` of lane ``l``."""
    for p in range(x.shape[0] // lanes):
        for t in range(lanes):
            v = x[p * lanes + t]
            mins[t] = v if v < mins[t] else mins[t]


@njit(cache=True, nogil=True)
def _diag_core(at, br, n, m, lanes, radius, threshold, kind, weight, group):
    """Anti-diagonal DTW of ``lanes`` independent recurrences, n <= m.

    ``at`` is ``(d, n * lanes)``: sample ``i`` of the shorter series of lane
    ``l`` at column ``i * lanes + l``; ``br`` is ``(d, m * lanes)`` with the
    longer series reversed: sample ``j`` at ``(m - 1 - j) * lanes + l``. All
    lanes share lengths and band and are computed together, so every
    diagonal is one long contiguous loop. ``kind`` is ``_DEPENDENT`` or
    ``_POSE``.

    Returns the ``(lanes,)`` accumulated costs. Early abandoning: consecutive
    runs of ``group`` lanes form one distance (their costs are summed by the
    caller, in lane order); as soon as, for every group, the sum of its
    lanes' smallest cost on two consecutive diagonals exceeds ``threshold``
    (every path crosses one of them and costs only grow along a path) every
    entry is inf. ``np.inf`` never abandons.
    """
    L = lanes
    cost = np.empty((4, (n + 1) * L))
    c = cost[0]
    d0 = np.full((n + 2) * L, _INF)
    d1 = np.full((n + 2) * L, _INF)
    d2 = np.full((n + 2) * L, _INF)
    for t in range(L):
        d0[t] = 0.0
    univariate = kind == _DEPENDENT and at.shape[0] == 1
    abandon = threshold < _INF
    abandoned = False
    mins = np.empty(L)
    for k in range(n + m - 1):
        ilo, ihi = _diag_range(k, n, m, radius)
        cnt = max(ihi - ilo + 1, 0) * L
        lo = ilo * L
        hi = (ihi + 2) * L
        for t in range(L):
            d2[lo + t] = _INF
            d2[hi + t] = _INF
        off = (m - 1 - k + ilo) * L
        if univariate:
            _step_1d_u(at, br, d0, d1, d2, np.uint64(lo), np.uint64(off),
                       np.uint64(L), np.uint64(cnt))
        else:
            if kind == _DEPENDENT:
                _sq_costs(at, br, np.uint64(lo), np.uint64(off),
                          np.uint64(cnt), c)
            else:
                _diag_cost(kind, at, br, lo, cnt, off, weight, cost)
            _step_u(c, d0, d1, d2, np.uint64(lo), np.uint64(L),
                    np.uint64(cnt))
        if abandon and (k & 3) == 3:
            lo1, hi1 = _diag_range(k - 1, n, m, radius)
            mins[:] = _INF
            _lane_mins(d2[lo + L:lo + L + cnt], L, mins)
            _lane_mins(d1[(lo1 + 1) * L:(hi1 + 2) * L], L, mins)
            abandoned = True
            for g in range(0, L, group):
                total = 0.0
                for t in range(g, g + group):
                    total += mins[t]
                if total <= threshold:
                    abandoned = False
            if abandoned:
                break
        d0, d1, d2 = d1, d2, d0
    out = np.empty(L)
    for t in range(L):
        out[t] = _INF if abandoned else d1[n * L + t]
    return out


@njit(cache=True, nogil=True)
def _pair_layouts(x, x_starts, n, y, y_starts, m, channel_lanes):
    """Channel-major lane layouts ``(at, br)`` of a sweep.

    Lane ``l`` of ``at`` is ``x[x_starts[l]:x_starts[l] + n]``, of ``br``
    ``y[y_starts[l]:y_starts[l] + m]`` reversed in time. Sample ``i`` of lane
    ``l`` is column ``i * L + l`` of a ``(d, n * L)`` array or, with
    ``channel_lanes``, channel ``ch`` of it is column
    ``(i * L + l) * d + ch`` of a ``(1, n * L * d)`` array: every channel
    its own lane (one 1-D recurrence per channel). One function for both
    layouts and a runtime ``channel_lanes``: numba compiles it once
    (constant flags would compile a version per value).
    """
    L = x_starts.shape[0]
    d = x.shape[1]
    rows = 1 if channel_lanes else d
    at = np.empty((rows, n * L * (d if channel_lanes else 1)))
    br = np.empty((rows, m * L * (d if channel_lanes else 1)))
    for l in range(L):
        for i in range(n):
            for ch in range(d):
                v = x[x_starts[l] + i, ch]
                if channel_lanes:
                    at[0, (i * L + l) * d + ch] = v
                else:
                    at[ch, i * L + l] = v
        for i in range(m):
            for ch in range(d):
                v = y[y_starts[l] + m - 1 - i, ch]
                if channel_lanes:
                    br[0, (i * L + l) * d + ch] = v
                else:
                    br[ch, i * L + l] = v
    return at, br


@njit(cache=True, nogil=True, inline="always")
def _dtw_lanes(a, flat, starts, m, radius, threshold, kind, weight):
    """Accumulated costs ``(q, L)`` of ``a`` against ``L`` series.

    The series are ``flat[starts[l]:starts[l] + m]``, all of length ``m``.
    ``q = d`` for ``_PER_CHANNEL`` (one 1-D DTW per channel, each channel
    in its own lane of :func:`_diag_core`) and 1 otherwise.
    """
    n = a.shape[0]
    L = starts.shape[0]
    per_channel = kind == _PER_CHANNEL
    q = a.shape[1] if per_channel else 1
    core_kind = _DEPENDENT if per_channel else kind
    copies = np.zeros(L, dtype=np.int64)
    if n <= m:
        at, br = _pair_layouts(a, copies, n, flat, starts, m, per_channel)
        res = _diag_core(at, br, n, m, L * q, radius, threshold, core_kind,
                         weight, q)
    else:
        at, br = _pair_layouts(flat, starts, m, a, copies, n, per_channel)
        res = _diag_core(at, br, m, n, L * q, radius, threshold, core_kind,
                         weight, q)
    out = np.empty((q, L))
    for l in range(L):
        for r in range(q):
            out[r, l] = res[l * q + r]
    return out


@njit(cache=True, nogil=True, inline="always")
def _pair_cost(a, b, radius, threshold, kind, weight):
    """Accumulated cost of one pair (per-channel costs summed), see
    :func:`_diag_core`."""
    c = _dtw_lanes(a, b, np.zeros(1, dtype=np.int64), b.shape[0], radius,
                   threshold, kind, weight)
    total = 0.0
    for r in range(c.shape[0]):
        total += c[r, 0]
    return total


@njit(cache=True, nogil=True)
def _cdist_block(xflat, xoff, xlen_id, yflat, yoff, by_length, bounds, radii,
                 start, stop, symmetric, kind, weight, lanes):
    """Rows ``start:stop`` of the matrix of accumulated costs.

    Series ``i`` of a set is ``flat[off[i]:off[i + 1]]``. The columns of
    length group ``g`` are ``by_length[bounds[g]:bounds[g + 1]]``, in
    increasing order; ``radii[xlen_id[i], g]`` is the radius of a pair. With
    ``symmetric`` only the entries right of the diagonal are computed (the
    rest stays 0). Each row runs against up to ``lanes`` columns of one
    length at a time (:func:`_dtw_lanes`).
    """
    ny = yoff.shape[0] - 1
    out = np.zeros((stop - start, ny))
    starts = np.empty(lanes, dtype=np.int64)
    for i in range(start, stop):
        a = xflat[xoff[i]:xoff[i + 1]]
        for g in range(bounds.shape[0] - 1):
            c0 = bounds[g]
            while symmetric and c0 < bounds[g + 1] and by_length[c0] <= i:
                c0 += 1
            if c0 == bounds[g + 1]:
                continue
            m = yoff[by_length[c0] + 1] - yoff[by_length[c0]]
            radius = radii[xlen_id[i], g]
            while c0 < bounds[g + 1]:
                c1 = min(c0 + lanes, bounds[g + 1])
                for t in range(c1 - c0):
                    starts[t] = yoff[by_length[c0 + t]]
                acc = _dtw_lanes(a, yflat, starts[:c1 - c0], m, radius, _INF,
                                 kind, weight)
                for t in range(c1 - c0):
                    total = 0.0
                    for r in range(acc.shape[0]):
                        total += acc[r, t]
                    out[i - start, by_length[c0 + t]] = total
                c0 = c1
    return out


# ---------------------------------------------------------------------------
# full accumulated cost matrices (for paths and DBA)
# ---------------------------------------------------------------------------


@njit(cache=True, nogil=True, error_model="numpy")
def _acc_cost(a, b, radius, kind, weight):
    """Accumulated cost matrix ``(n, m)``, ``inf`` outside the band.

    The same anti-diagonal sweep as :func:`_diag_core` (one lane), each
    diagonal stored into the matrix as it is computed.
    """
    n0, m0 = a.shape[0], b.shape[0]
    acc = np.empty((n0, m0))
    for i in range(n0):
        lo, hi = _band(i, n0, m0, radius)
        for j in range(lo):
            acc[i, j] = _INF
        for j in range(hi + 1, m0):
            acc[i, j] = _INF
    swap = n0 > m0
    if swap:
        a, b = b, a
    n, m = a.shape[0], b.shape[0]
    one = np.zeros(1, dtype=np.int64)
    # False here; computed, not a constant (see _pair_layouts)
    at, br = _pair_layouts(a, one, n, b, one, m, kind == _PER_CHANNEL)
    cost = np.empty((4, n + 1))
    d0 = np.full(n + 2, _INF)
    d1 = np.full(n + 2, _INF)
    d2 = np.full(n + 2, _INF)
    d0[0] = 0.0
    for k in range(n + m - 1):
        ilo, ihi = _diag_range(k, n, m, radius)
        cnt = max(ihi - ilo + 1, 0)
        d2[ilo] = _INF
        d2[ihi + 2] = _INF
        _diag_cost(kind, at, br, ilo, cnt, m - 1 - k + ilo, weight, cost)
        _step_u(cost[0], d0, d1, d2, np.uint64(ilo), np.uint64(1),
                np.uint64(cnt))
        if swap:
            for t in range(cnt):
                acc[k - ilo - t, ilo + t] = d2[ilo + 1 + t]
        else:
            for t in range(cnt):
                acc[ilo + t, k - ilo - t] = d2[ilo + 1 + t]
        d0, d1, d2 = d1, d2, d0
    return acc


@njit(cache=True, nogil=True)
def _acc_cost_sqeuclidean(a, b, radius):
    """Accumulated cost matrix ``(n, m)`` of DTW, ``inf`` outside the band."""
    return _acc_cost(a, b, radius, _DEPENDENT, 0.0)


@njit(cache=True, nogil=True)
def _acc_cost_pose(a, b, radius, orientation_weight):
    """Accumulated cost matrix ``(n, m)`` of QDTW, ``inf`` outside the band.

    ``a`` and ``b`` are poses with scalar-first unit quaternions in channels
    3 to 6; the local cost is ``||p_a - p_b||**2 + w * theta**2``, see
    :func:`_angle_sq_from_chords`.
    """
    return _acc_cost(a, b, radius, _POSE, orientation_weight)


@njit(cache=True, nogil=True)
def _backtrack(acc):
    """Optimal path ``(k, 2)`` through an accumulated cost matrix.

    Same tie-breaking as tslearn: from ``(i, j)`` step to the first minimum
    of ``(acc[i-1, j-1], acc[i-1, j], acc[i, j-1])``.
    """
    n, m = acc.shape
    path = np.empty((n + m - 1, 2), dtype=np.int64)
    i, j = n - 1, m - 1
    k = 0
    path[0, 0] = i
    path[0, 1] = j
    while i > 0 or j > 0:
        if i == 0:
            j -= 1
        elif j == 0:
            i -= 1
        else:
            diag = acc[i - 1, j - 1]
            up = acc[i - 1, j]
            left = acc[i, j - 1]
            if diag <= up and diag <= left:
                i -= 1
                j -= 1
            elif up <= left:
                i -= 1
            else:
                j -= 1
        k += 1
        path[k, 0] = i
        path[k, 1] = j
    return path[k::-1].copy()


# ---------------------------------------------------------------------------
# lower bounds (LB_Kim, LB_Keogh) and pruned nearest-prototype search
# ---------------------------------------------------------------------------
#
# Every bound is built from the very floating-point operations of the DP
# (same differences, squares and summation order), so ``bound <= cost``
# holds exactly, not only up to rounding: pruning never changes a result.


@njit(cache=True, nogil=True, inline="always")
def _envelope(b, n, radius, upper, lower):
    """Upper and lower envelopes ``(n, d)`` of ``b`` over the band, in place.

    Entry ``i`` is the max / min of ``b[lo:hi + 1]`` with ``(lo, hi)`` the
    band of row ``i`` of an ``(n, len(b))`` alignment (monotone deques).
    """
    m, d = b.shape
    if radius < 0:
        for ch in range(d):
            hi_v = b[0, ch]
            lo_v = b[0, ch]
            for j in range(1, m):
                hi_v = max(hi_v, b[j, ch])
                lo_v = min(lo_v, b[j, ch])
            for i in range(n):
                upper[i, ch] = hi_v
                lower[i, ch] = lo_v
        return
    qmax = np.empty(m, dtype=np.int64)
    qmin = np.empty(m, dtype=np.int64)
    for ch in range(d):
        h_max = t_max = h_min = t_min = 0  # deque heads / tails
        nxt = 0
        for i in range(n):
            lo, hi = _band(i, n, m, radius)
            while nxt <= hi:
                v = b[nxt, ch]
                while t_max > h_max and b[qmax[t_max - 1], ch] <= v:
                    t_max -= 1
                qmax[t_max] = nxt
                t_max += 1
                while t_min > h_min and b[qmin[t_min - 1], ch] >= v:
                    t_min -= 1
                qmin[t_min] = nxt
                t_min += 1
                nxt += 1
            while qmax[h_max] < lo:
                h_max += 1
            while qmin[h_min] < lo:
                h_min += 1
            upper[i, ch] = b[qmax[h_max], ch]
            lower[i, ch] = b[qmin[h_min], ch]


@njit(cache=True, nogil=True, inline="always")
def _lb_keogh_sq(a, upper, lower, per_channel, n_ch):
    """LB_Keogh of ``a`` against an envelope, squared.

    ``per_channel``: one bound per channel ``(n_ch,)`` (per-axis DTW);
    otherwise ``(1,)``, the per-sample sums over the first ``n_ch`` channels
    (dependent DTW: all channels; QDTW: the 3 positional ones).
    """
    out = np.zeros(n_ch if per_channel else 1)
    for i in range(a.shape[0]):
        row = 0.0
        for ch in range(n_ch):
            x = a[i, ch]
            if x > upper[i, ch]:
                e = x - upper[i, ch]
            elif x < lower[i, ch]:
                e = lower[i, ch] - x
            else:
                e = 0.0
            if per_channel:
                out[ch] += e * e
            else:
                row += e * e
        if not per_channel:
            out[0] += row
    return out


@njit(cache=True, nogil=True, inline="always")
def _lb_kim_sq(a, b, per_channel, n_ch):
    """Cost of the first plus the last cell (both on every path), squared."""
    n, m = a.shape[0], b.shape[0]
    out = np.zeros(n_ch if per_channel else 1)
    for ch in range(n_ch):
        diff = a[0, ch] - b[0, ch]
        if per_channel:
            out[ch] = diff * diff
        else:
            out[0] += diff * diff
    if n > 1 or m > 1:
        last = 0.0
        for ch in range(n_ch):
            diff = a[n - 1, ch] - b[m - 1, ch]
            if per_channel:
                out[ch] = out[ch] + diff * diff
            else:
                last += diff * diff
        if not per_channel:
            out[0] = out[0] + last
    return out


@njit(cache=True, nogil=True)
def _envelopes(pflat, poff, n, radii):
    """Envelopes ``(n_proto, n, d)`` of every prototype, queries of length n."""
    n_proto = poff.shape[0] - 1
    d = pflat.shape[1]
    upper = np.empty((n_proto, n, d))
    lower = np.empty((n_proto, n, d))
    for c in range(n_proto):
        _envelope(pflat[poff[c]:poff[c + 1]], n, radii[c], upper[c], lower[c])
    return upper, lower


@njit(cache=True, nogil=True)
def _lower_bounds(qflat, qoff, pflat, poff, upper, lower, kind, n_lb):
    """Squared lower bounds ``(n_q, n_proto)``: max(LB_Kim, LB_Keogh).

    Per channel for per-axis DTW (summed over channels), of the first
    ``n_lb`` channels otherwise. The queries are all of one length.
    """
    n_q = qoff.shape[0] - 1
    n_proto = poff.shape[0] - 1
    per_channel = kind == _PER_CHANNEL
    lb = np.zeros((n_q, n_proto))
    for s in range(n_q):
        a = qflat[qoff[s]:qoff[s + 1]]
        for c in range(n_proto):
            b = pflat[poff[c]:poff[c + 1]]
            kim = _lb_kim_sq(a, b, per_channel, n_lb)
            keogh = _lb_keogh_sq(a, upper[c], lower[c], per_channel, n_lb)
            total = 0.0
            for r in range(kim.shape[0]):
                total += max(kim[r], keogh[r])
            lb[s, c] = total
    return lb


@njit(cache=True, nogil=True)
def _nearest_block(qflat, qoff, pflat, poff, radii, lb, order, prune, kind,
                   weight):
    """Nearest prototype of each query (all of one length).

    ``lb`` are the lower bounds of :func:`_lower_bounds` and ``order`` each
    query's prototypes by increasing bound (any order without ``prune``).
    Returns ``(index, accumulated cost, number of DP runs)`` per query.
    Ties go to the lowest prototype index, with and without pruning: both
    compare the same accumulated costs, pruning only skips candidates whose
    bound is strictly above the best cost so far, and early abandoning only
    stops a DP that is strictly above it.
    """
    n_q = qoff.shape[0] - 1
    n_proto = poff.shape[0] - 1
    best_idx = np.full(n_q, -1, dtype=np.int64)
    best_cost = np.full(n_q, _INF)
    n_runs = np.zeros(n_q, dtype=np.int64)
    for s in range(n_q):
        a = qflat[qoff[s]:qoff[s + 1]]
        bi = -1
        bc = _INF
        for t in range(n_proto):
            c = order[s, t]
            if prune and lb[s, c] > bc:
                break
            b = pflat[poff[c]:poff[c + 1]]
            cost = _pair_cost(a, b, radii[c], bc if prune else _INF, kind,
                              weight)
            n_runs[s] += 1
            if bi < 0 or cost < bc or (cost == bc and c < bi):
                bi = c
                bc = cost
        best_idx[s] = bi
        best_cost[s] = bc
    return best_idx, best_cost, n_runs
