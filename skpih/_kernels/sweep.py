"""The anti-diagonal wavefront of DTW over interleaved lanes (numba, private).

The cells of anti-diagonal ``k = i + j`` depend only on diagonals ``k - 1``
and ``k - 2``, so a whole diagonal is one vectorisable loop (no min/add chain
from cell to cell), in O(min(n, m)) memory; with a window only the band is
visited. With ``a`` the shorter series (n <= m), diagonal buffers are indexed
by ``p = i + 1``; ``p = 0`` is the boundary (0 before the first cell, inf
after). Before diagonal k is written, the cell just below its range is set to
inf and the cell just above it after: the next two diagonals read nothing
stale (both range limits grow by at most one per diagonal). Local costs are
computed first for the whole diagonal from channel-major copies, ``b``
reversed so that both reads are contiguous. Independent recurrences with the
same lengths and band share one sweep as interleaved *lanes* (cell ``p`` of
lane ``l`` at ``p * lanes + l``): up to 8 pairs of a distance matrix, or the
channels of per-axis DTW.
"""

import numpy as np
from numba import njit

from .cost import DEPENDENT, INF, PER_CHANNEL, pose_cost, squared_costs
from .rows import band_rows, rows_are_faster


@njit(cache=True, nogil=True)
def diagonal_rows(k, n, m, radius):
    """Rows ``(ilo, ihi)`` of anti-diagonal ``k`` inside the band (n <= m)."""
    ilo = max(0, k - m + 1)
    ihi = min(n - 1, k)
    if radius >= 0:
        # band: -r <= j - i <= (m - n) + r with j = k - i
        ilo = max(ilo, (k - (m - n) - radius + 1) // 2)
        ihi = min(ihi, (k + radius) // 2)
    return ilo, ihi


@njit(cache=True, nogil=True)
def relax_diagonal(c, d0, d1, d2, lo, lanes, cnt):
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
def relax_diagonal_univariate(at, br, d0, d1, d2, lo, off, lanes, cnt):
    """:func:`~skpih._kernels.cost.squared_costs` of one channel and
    :func:`relax_diagonal` in one loop.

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


@njit(cache=True, nogil=True, error_model="numpy")
def relax_diagonal_pose(at, br, d0, d1, d2, lo, off, lanes, cnt, weight):
    """:func:`~skpih._kernels.cost.pose_cost` and :func:`relax_diagonal` in
    one loop (QDTW): the local costs are not stored.

    The same operations as the two apart; slices, as in
    :func:`~skpih._kernels.cost.pose_costs`, so that the loop vectorises.
    """
    ax, ay, az = at[0, lo:lo + cnt], at[1, lo:lo + cnt], at[2, lo:lo + cnt]
    aw, ai = at[3, lo:lo + cnt], at[4, lo:lo + cnt]
    aj, ak = at[5, lo:lo + cnt], at[6, lo:lo + cnt]
    bx, by = br[0, off:off + cnt], br[1, off:off + cnt]
    bz, bw = br[2, off:off + cnt], br[3, off:off + cnt]
    bi, bj, bk = br[4, off:off + cnt], br[5, off:off + cnt], br[6, off:off + cnt]
    diag = d0[lo:lo + cnt]
    up = d1[lo:lo + cnt]
    left = d1[lo + lanes:lo + lanes + cnt]
    out = d2[lo + lanes:lo + lanes + cnt]
    for t in range(cnt):
        x = diag[t]
        y = up[t]
        z = left[t]
        x = x if x < y else y
        x = x if x < z else z
        out[t] = pose_cost(ax[t], ay[t], az[t], aw[t], ai[t], aj[t], ak[t],
                           bx[t], by[t], bz[t], bw[t], bi[t], bj[t], bk[t],
                           weight) + x


@njit(cache=True, nogil=True)
def relax_diagonal_positions(at, br, d0, d1, d2, lo, off, lanes, cnt):
    """:func:`~skpih._kernels.cost.squared_costs` of three channels and
    :func:`relax_diagonal` in one loop (the local costs are not stored).

    The same operations, in the same order (``0.0 + x`` is ``x``); three
    channels, the positions, are the common multivariate case.
    """
    for t in range(cnt):
        u = d0[lo + t]
        v = d1[lo + t]
        w = d1[lo + lanes + t]
        u = u if u < v else v
        u = u if u < w else w
        e0 = at[0, lo + t] - br[0, off + t]
        e1 = at[1, lo + t] - br[1, off + t]
        e2 = at[2, lo + t] - br[2, off + t]
        c = e0 * e0
        c += e1 * e1
        c += e2 * e2
        d2[lo + lanes + t] = c + u


@njit(cache=True, nogil=True)
def lane_minima(x, lanes, mins):
    """``mins[l] = min(mins[l], x[t])`` over the cells ``t`` of lane ``l``."""
    for p in range(x.shape[0] // lanes):
        for t in range(lanes):
            v = x[p * lanes + t]
            mins[t] = v if v < mins[t] else mins[t]


@njit(cache=True, nogil=True)
def wavefront(at, br, n, m, lanes, radius, threshold, kind, weight, group):
    """Anti-diagonal DTW of ``lanes`` independent recurrences, n <= m.

    ``at`` is ``(d, n * lanes)``: sample ``i`` of the shorter series of lane
    ``l`` at column ``i * lanes + l``; ``br`` is ``(d, m * lanes)`` with the
    longer series reversed: sample ``j`` at ``(m - 1 - j) * lanes + l``. All
    lanes share lengths and band and are computed together, so every
    diagonal is one long contiguous loop. ``kind`` is ``DEPENDENT`` or
    ``POSE``.

    Returns the ``(lanes,)`` accumulated costs. Early abandoning: consecutive
    runs of ``group`` lanes form one distance (their costs are summed by the
    caller, in lane order); as soon as, for every group, the sum of its
    lanes' smallest cost on two consecutive diagonals exceeds ``threshold``
    (every path crosses one of them and costs only grow along a path) every
    entry is inf. ``np.inf`` never abandons.
    """
    L = lanes
    c = np.empty((n + 1) * L)
    d0 = np.full((n + 2) * L, INF)
    d1 = np.full((n + 2) * L, INF)
    d2 = np.full((n + 2) * L, INF)
    for t in range(L):
        d0[t] = 0.0
    univariate = kind == DEPENDENT and at.shape[0] == 1
    positions = kind == DEPENDENT and at.shape[0] == 3
    abandon = threshold < INF
    abandoned = False
    mins = np.empty(L)
    for k in range(n + m - 1):
        ilo, ihi = diagonal_rows(k, n, m, radius)
        cnt = max(ihi - ilo + 1, 0) * L
        lo = ilo * L
        hi = (ihi + 2) * L
        for t in range(L):
            d2[lo + t] = INF
            d2[hi + t] = INF
        off = (m - 1 - k + ilo) * L
        if univariate:
            relax_diagonal_univariate(at, br, d0, d1, d2, np.uint64(lo),
                                      np.uint64(off), np.uint64(L),
                                      np.uint64(cnt))
        elif positions:
            relax_diagonal_positions(at, br, d0, d1, d2, np.uint64(lo),
                                     np.uint64(off), np.uint64(L),
                                     np.uint64(cnt))
        else:
            if kind == DEPENDENT:
                squared_costs(at, br, np.uint64(lo), np.uint64(off),
                              np.uint64(cnt), c)
                relax_diagonal(c, d0, d1, d2, np.uint64(lo), np.uint64(L),
                               np.uint64(cnt))
            else:
                relax_diagonal_pose(at, br, d0, d1, d2, lo, off, L, cnt,
                                    weight)
        if abandon and (k & 3) == 3:
            lo1, hi1 = diagonal_rows(k - 1, n, m, radius)
            mins[:] = INF
            lane_minima(d2[lo + L:lo + L + cnt], L, mins)
            lane_minima(d1[(lo1 + 1) * L:(hi1 + 2) * L], L, mins)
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
        out[t] = INF if abandoned else d1[n * L + t]
    return out


@njit(cache=True, nogil=True)
def lane_layouts(x, x_starts, n, y, y_starts, m, channel_lanes):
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
def dtw_lanes(a, flat, starts, m, radius, threshold, kind, weight):
    """Accumulated costs ``(q, L)`` of ``a`` against ``L`` series.

    The series are ``flat[starts[l]:starts[l] + m]``, all of length ``m``.
    ``q = d`` for ``PER_CHANNEL`` (one 1-D DTW per channel, each channel
    in its own lane of :func:`wavefront`) and 1 otherwise.
    """
    n = a.shape[0]
    L = starts.shape[0]
    per_channel = kind == PER_CHANNEL
    q = a.shape[1] if per_channel else 1
    core_kind = DEPENDENT if per_channel else kind
    copies = np.zeros(L, dtype=np.int64)
    if n <= m:
        at, br = lane_layouts(a, copies, n, flat, starts, m, per_channel)
        res = wavefront(at, br, n, m, L * q, radius, threshold, core_kind,
                        weight, q)
    else:
        at, br = lane_layouts(flat, starts, m, a, copies, n, per_channel)
        res = wavefront(at, br, m, n, L * q, radius, threshold, core_kind,
                        weight, q)
    out = np.empty((q, L))
    for l in range(L):
        for r in range(q):
            out[r, l] = res[l * q + r]
    return out


#: Per-axis DTW of a pair sweeps its channels one at a time above this many
#: cells per diagonal (shorter length x channels): side by side, its buffers
#: would outgrow the L1 cache.
CHANNEL_LANES_MAX = 1024


@njit(cache=True, nogil=True, inline="always")
def wavefront_pair_cost(a, b, radius, threshold, kind, weight):
    """Accumulated cost of one pair by :func:`wavefront` (per-channel costs
    summed in channel order); ``threshold``: early abandoning (``np.inf``:
    none). The nearest-prototype search takes it at every band width: the
    row kernel would add its compilation to every first prediction, for
    narrow windows only.

    Per-axis DTW of long series without a threshold sweeps one channel
    after the other (each channel's recurrence is the same either way, and
    the costs are summed in the same order): the channels side by side
    would not fit the L1 cache (:data:`CHANNEL_LANES_MAX`).
    """
    d = a.shape[1]
    if (kind == PER_CHANNEL and threshold == INF and d > 1
            and min(a.shape[0], b.shape[0]) * d > CHANNEL_LANES_MAX):
        total = 0.0
        for ch in range(d):
            x = np.ascontiguousarray(a[:, ch:ch + 1])
            y = np.ascontiguousarray(b[:, ch:ch + 1])
            # an int64 kind, not the literal: with the literal numba
            # prunes the branches of the inlined dtw_lanes and compiles a
            # second signature of the wavefront
            c = dtw_lanes(x, y, np.zeros(1, dtype=np.int64), y.shape[0],
                          radius, INF, np.int64(DEPENDENT), weight)
            total += c[0, 0]
        return total
    c = dtw_lanes(a, b, np.zeros(1, dtype=np.int64), b.shape[0], radius,
                  threshold, kind, weight)
    total = 0.0
    for r in range(c.shape[0]):
        total += c[r, 0]
    return total


@njit(cache=True, nogil=True, inline="always")
def pair_cost(a, b, radius, threshold, kind, weight):
    """Accumulated cost of one pair (per-channel costs summed).

    :func:`wavefront_pair_cost`, or row by row
    (:func:`skpih._kernels.rows.band_rows`) where the band is narrow enough
    for that to be faster (:func:`skpih._kernels.rows.rows_are_faster`):
    the same result bit for bit. ``threshold``: early abandoning, see
    either kernel (``np.inf``: none).
    """
    if rows_are_faster(a.shape[0], b.shape[0], a.shape[1], radius, kind):
        return band_rows(a, b, radius, threshold, kind)
    return wavefront_pair_cost(a, b, radius, threshold, kind, weight)


@njit(cache=True, nogil=True)
def screened_pair_cost(a, b, window, kind, weight, max_abs):
    """:func:`pair_cost` of arrays that need no conversion, else NaN.

    The public functions' fast path: ``a`` and ``b`` are 2-D float64
    C-contiguous arrays straight from the user, ``window`` an int radius
    (``-1``: none; clipped to the longer length as
    :func:`skpih._utils.validation.check_window` does). If both are non-empty
    with the same channels and every value is finite and at most
    ``max_abs`` in magnitude (what the validation checks before it passes
    such arrays on unchanged), the accumulated cost; otherwise NaN, and the
    caller validates (strips the padding, or raises the error that names
    the problem). The screen compares the bits of ``|x|`` as integers: for
    IEEE doubles their order is the order of the magnitudes, with inf and
    NaN above every finite value, so one integer maximum per array (a loop
    that vectorises) decides.
    """
    if a.size == 0 or b.size == 0 or a.shape[1] != b.shape[1]:
        return np.nan
    limit = np.array([max_abs]).view(np.uint64)[0]
    magnitude = np.uint64(0x7FFFFFFFFFFFFFFF)
    for x in (a, b):
        bits = x.reshape(x.size).view(np.uint64)
        worst = np.uint64(0)
        for t in range(bits.shape[0]):
            v = bits[t] & magnitude
            worst = v if v > worst else worst
        if worst > limit:
            return np.nan
    radius = min(window, max(a.shape[0], b.shape[0])) if window >= 0 else -1
    return pair_cost(a, b, radius, INF, kind, weight)


@njit(cache=True, nogil=True)
def cdist_block(xflat, xoff, xlen_id, yflat, yoff, by_length, bounds, radii,
                start, stop, symmetric, kind, weight, lanes):
    """Rows ``start:stop`` of the matrix of accumulated costs.

    Series ``i`` of a set is ``flat[off[i]:off[i + 1]]``. The columns of
    length group ``g`` are ``by_length[bounds[g]:bounds[g + 1]]``, in
    increasing order; ``radii[xlen_id[i], g]`` is the radius of a pair. With
    ``symmetric`` only the entries right of the diagonal are computed (the
    rest stays 0). Each row runs against up to ``lanes`` columns of one
    length at a time (:func:`dtw_lanes`).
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
                acc = dtw_lanes(a, yflat, starts[:c1 - c0], m, radius, INF,
                                kind, weight)
                for t in range(c1 - c0):
                    total = 0.0
                    for r in range(acc.shape[0]):
                        total += acc[r, t]
                    out[i - start, by_length[c0 + t]] = total
                c0 = c1
    return out
