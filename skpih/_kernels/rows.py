"""DTW of one pair row by row over a narrow Sakoe-Chiba band (numba, private).

The anti-diagonal wavefront of :mod:`.sweep` pays a fixed cost per diagonal;
in a band of radius ``r`` a diagonal holds about ``r`` cells, so for narrow
bands that cost dominates. Here the band is visited row by row (``i`` over
the shorter series, ``j`` over the band of row ``i``), each row left to
right from the previous one, with per row only its two limits to compute.
The cells of a row depend on each other through ``left``: a row is a chain
of ``min`` and ``+`` (not vectorised), which pays off while the band is
narrow; :func:`skpih._kernels.sweep.pair_cost` takes this kernel below a
band width (:func:`rows_are_faster`). QDTW keeps the wavefront at every
width: its local cost, vectorised there, outweighs the per-diagonal cost
(and a row kernel for it would add seconds of compilation).

The results are those of the wavefront bit for bit: the same local costs
(:func:`skpih._kernels.cost.cell_cost`: channel by channel, in the same
order), the same ``cost + min(diagonal, up, left)`` of the same values (the
minimum of three numbers does not depend on the order it is taken in), the
same band, and per-axis DTW's channels summed in the same order.
"""

import numpy as np
from numba import njit

from .cost import DEPENDENT, INF, PER_CHANNEL

#: Widest band (``|m - n| + 2 r + 1`` cells per row) that :func:`band_rows`
#: computes faster than the wavefront, per local cost kind (DEPENDENT,
#: PER_CHANNEL; none for POSE): where the two take about the same time on
#: 1000 x 1000 and 150 x 150 pairs (radius 7 for 2 and 7 channels; radius 1
#: for per-axis DTW, whose channels run one after the other here but side
#: by side in the wavefront). Three channels have their own width,
#: :data:`POSITIONS_ROW_WIDTH`. The results do not depend on either.
ROW_WIDTH = (15, 3, 0)
#: The same for dependent DTW of three channels (radius 14): both kernels
#: have the positions' local cost written out.
POSITIONS_ROW_WIDTH = 29

# local costs of the row loops
ALL_CHANNELS, ONE_CHANNEL, POSITIONS = 0, 1, 3


@njit(cache=True, nogil=True)
def widest_row_band(n_channels, kind):
    """The widest band :func:`band_rows` takes for ``kind`` and channels."""
    if kind == DEPENDENT and n_channels == 3:
        return POSITIONS_ROW_WIDTH
    return ROW_WIDTH[kind]


@njit(cache=True, nogil=True)
def rows_are_faster(n, m, n_channels, radius, kind):
    """Whether :func:`band_rows` beats the wavefront on this band."""
    if radius < 0:
        return False
    width = abs(m - n) + 2 * radius + 1
    return width < min(n, m) and width <= widest_row_band(n_channels, kind)


@njit(cache=True, nogil=True, inline="always")
def local_cost(a, b, i, j, ch, cost):
    """Local cost of ``a[i]`` and ``b[j]``, the operations of
    :func:`~skpih._kernels.cost.cell_cost` on the rows in place.

    ``cost`` is :data:`POSITIONS` (3 channels, written out: a loop of
    unknown length inside the recurrence's loop would double its time;
    ``0.0 + x`` is ``x``), :data:`ALL_CHANNELS` or :data:`ONE_CHANNEL`
    (channel ``ch`` alone, an unsigned index).
    """
    if cost == ONE_CHANNEL:
        diff = a[i, ch] - b[j, ch]
        return diff * diff
    if cost == POSITIONS:
        d0 = a[i, 0] - b[j, 0]
        d1 = a[i, 1] - b[j, 1]
        d2 = a[i, 2] - b[j, 2]
        c = d0 * d0
        c += d1 * d1
        c += d2 * d2
        return c
    c = 0.0
    for k in range(a.shape[1]):
        diff = a[i, k] - b[j, k]
        c += diff * diff
    return c


@njit(cache=True, nogil=True)
def relax_row(a, b, i, jlo, jhi, diag, prev, cur, ch, cost):
    """Row ``i`` over the columns ``jlo .. jhi``, left to right.

    ``prev`` and ``cur`` hold rows ``i - 1`` and ``i`` at ``j + 1``;
    ``diag`` is the diagonal predecessor of the first cell. Returns the
    first cell's accumulated cost and the smallest one of the row. Not
    inlined by numba: compiled once, then inlined by LLVM into each call of
    :func:`band_rows`, where ``cost`` is a constant, so that every row loop
    has its local cost alone.
    """
    up = prev[jlo + 1]
    left = local_cost(a, b, i, jlo, ch, cost) + (up if up < diag else diag)
    cur[jlo + 1] = left
    first = left
    lowest = left
    diag = up
    for j in range(jlo + 1, jhi + 1):
        up = prev[j + 1]
        best = diag if diag < up else up
        best = best if best < left else left
        left = local_cost(a, b, i, j, ch, cost) + best
        cur[j + 1] = left
        diag = up
        lowest = lowest if lowest < left else left
    return first, lowest


@njit(cache=True, nogil=True)
def band_rows(a, b, radius, threshold, kind):
    """Accumulated cost of ``a`` (n, d) against ``b`` (m, d) over the band.

    ``kind`` is ``DEPENDENT`` or ``PER_CHANNEL`` (one 1-D recurrence per
    channel, one after the other, their costs summed in channel order); see
    :func:`skpih._kernels.sweep.pair_cost` for ``radius`` and
    ``threshold``. Row ``i`` of the shorter series meets the columns
    ``i - r .. i + |m - n| + r`` of the longer one (the band of
    :mod:`skpih._kernels`). Early abandoning: every path crosses every row
    and costs only grow along a path, so once the channels done plus the
    smallest cost of the current row exceed ``threshold`` (sums in channel
    order: a lower bound in floating point too) the result is ``inf``.

    The entry just right of a row's range is set to inf before the row is
    written, so the next row reads nothing stale (the range limits move by
    at most one per row). The diagonal predecessor of a row's first cell is
    the previous row's first cell (the band moved right) or the boundary
    (it did not): it is carried in a register, so that the recurrence does
    not wait for a store and a load from one row to the next. A band of
    width 1 (equal lengths, radius 0) leaves one path, the diagonal: its
    cost is the running sum ``c + D``, the recurrence without the minimum
    of ``D`` and two infinities.
    """
    if a.shape[0] > b.shape[0]:
        a, b = b, a
    n, m = a.shape[0], b.shape[0]
    if kind == PER_CHANNEL:
        cost, q = ONE_CHANNEL, a.shape[1]
    else:
        cost, q = (POSITIONS if a.shape[1] == 3 else ALL_CHANNELS), 1
    abandon = threshold < INF
    prev = np.empty(m + 2)
    cur = np.empty(m + 2)
    total = 0.0  # the costs of the channels done, summed in channel order
    for r in range(q):
        ch = np.uint64(r)
        if n == m and radius == 0:
            acc = 0.0
            for i in range(n):
                acc = local_cost(a, b, i, i, ch, cost) + acc
                if abandon and total + acc > threshold:
                    return INF
            total += acc
            continue
        prev[:] = INF
        first = 0.0  # cell (-1, -1)
        jlo_prev = -1
        for i in range(n):
            if radius < 0:
                jlo, jhi = 0, m - 1
            else:
                jlo = max(0, i - radius)
                jhi = min(m - 1, i + (m - n) + radius)
            cur[min(jhi + 2, m + 1)] = INF
            diag = first if jlo > jlo_prev else INF
            jlo_prev = jlo
            # one call per local cost, each with a constant (np.int64, not
            # a literal: numba compiles relax_row once, LLVM specialises it)
            if cost == POSITIONS:
                first, lowest = relax_row(a, b, i, jlo, jhi, diag, prev, cur,
                                          ch, np.int64(POSITIONS))
            elif cost == ONE_CHANNEL:
                first, lowest = relax_row(a, b, i, jlo, jhi, diag, prev, cur,
                                          ch, np.int64(ONE_CHANNEL))
            else:
                first, lowest = relax_row(a, b, i, jlo, jhi, diag, prev, cur,
                                          ch, np.int64(ALL_CHANNELS))
            prev, cur = cur, prev
            if abandon and total + lowest > threshold:
                return INF
        total += prev[m]
    return total
