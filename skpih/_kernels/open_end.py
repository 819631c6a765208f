"""Open-end DTW: a whole query against the best prefix of a reference
(numba, private).

The recurrence of :mod:`.sweep` row by row over the query (``i``), with
the accumulated costs of the last row kept: ``D[n - 1, j]`` is the cost of
aligning the whole query with the prefix ``reference[:j + 1]``, and the
open-end cost is their minimum over ``j``. The band is ``|i - j| <= r``
(widened below the diagonal by ``max(0, n - m)`` when the reference is the
shorter, so that an alignment always exists); ``radius < 0``: none. Row
``i`` meets columns ``max(0, i - r - max(0, n - m))`` to
``min(m - 1, i + r)``. ``PER_CHANNEL`` runs one 1-D recurrence per channel
and sums their last rows channel by channel before the minimum: every
channel's alignment ends at the same sample of the reference (one prefix,
the time the query has reached). Local costs are those of every kernel
(:func:`~skpih._kernels.cost.cell_cost`).
"""

import numpy as np
from numba import njit

from .cost import INF, PER_CHANNEL, cell_cost


@njit(cache=True, nogil=True)
def _three_axes_row(a, b, radius):
    """:func:`open_end_row` of ``PER_CHANNEL`` on three channels: their
    three recurrences side by side in one loop (independent chains of
    ``min`` and ``+`` that the processor overlaps), each channel's
    operations those of the channel alone."""
    n, m = a.shape[0], b.shape[0]
    below = max(0, n - m)
    prev = np.full((3, m + 1), INF)
    cur = np.full((3, m + 1), INF)
    prev[0, 0] = prev[1, 0] = prev[2, 0] = 0.0
    for i in range(n):
        if radius < 0:
            jlo, jhi = 0, m - 1
        else:
            jlo = max(0, i - radius - below)
            jhi = min(m - 1, i + radius)
        cur[:, max(jlo - 1, 0):min(jhi + 3, m + 1)] = INF
        x0, x1, x2 = a[i, 0], a[i, 1], a[i, 2]
        l0, l1, l2 = cur[0, jlo], cur[1, jlo], cur[2, jlo]
        for j in range(jlo, jhi + 1):
            d0 = x0 - b[j, 0]
            d1 = x1 - b[j, 1]
            d2 = x2 - b[j, 2]
            u = prev[0, j]
            v = prev[0, j + 1]
            u = u if u < v else v
            l0 = d0 * d0 + (u if u < l0 else l0)
            cur[0, j + 1] = l0
            u = prev[1, j]
            v = prev[1, j + 1]
            u = u if u < v else v
            l1 = d1 * d1 + (u if u < l1 else l1)
            cur[1, j + 1] = l1
            u = prev[2, j]
            v = prev[2, j + 1]
            u = u if u < v else v
            l2 = d2 * d2 + (u if u < l2 else l2)
            cur[2, j + 1] = l2
        prev, cur = cur, prev
    total = np.empty(m)
    for j in range(m):
        total[j] = (prev[0, j + 1] + prev[1, j + 1]) + prev[2, j + 1]
    return total


@njit(cache=True, nogil=True, error_model="numpy")
def open_end_row(a, b, radius, kind, weight):
    """``(m,)`` accumulated costs ``D[n - 1, j]`` of ``a`` (n, d) against
    every prefix ``b[:j + 1]`` of ``b`` (m, d); inf outside the band."""
    n, m = a.shape[0], b.shape[0]
    per_channel = kind == PER_CHANNEL
    q = a.shape[1] if per_channel else 1
    below = max(0, n - m)
    total = np.zeros(m)
    prev = np.empty(m + 1)  # row i - 1 at j + 1; entry 0 is column -1
    cur = np.empty(m + 1)
    for r in range(q):
        prev[:] = INF
        prev[0] = 0.0  # the cell before (0, 0)
        for i in range(n):
            cur[:] = INF
            if radius < 0:
                jlo, jhi = 0, m - 1
            else:
                jlo = max(0, i - radius - below)
                jhi = min(m - 1, i + radius)
            for j in range(jlo, jhi + 1):
                if per_channel:
                    diff = a[i, r] - b[j, r]
                    c = diff * diff
                else:
                    c = cell_cost(a[i], b[j], kind, weight)
                best = prev[j]
                best = best if best < prev[j + 1] else prev[j + 1]
                best = best if best < cur[j] else cur[j]
                cur[j + 1] = c + best
            prev, cur = cur, prev
        for j in range(m):
            total[j] += prev[j + 1]
    return total


@njit(cache=True, nogil=True)
def open_end_block(xflat, xoff, yflat, yoff, radii, start, stop, kind, weight):
    """Rows ``start:stop`` of the matrix of open-end accumulated costs
    (series ``i`` of a set is ``flat[off[i]:off[i + 1]]``; ``radii[i, j]``
    the radius of a pair)."""
    ny = yoff.shape[0] - 1
    out = np.empty((stop - start, ny))
    for i in range(start, stop):
        a = xflat[xoff[i]:xoff[i + 1]]
        for j in range(ny):
            row = open_end_row(a, yflat[yoff[j]:yoff[j + 1]], radii[i, j],
                               kind, weight)
            out[i - start, j] = row.min()
    return out


@njit(cache=True, nogil=True)
def three_axes_block(xflat, xoff, yflat, yoff, radii, start, stop):
    """:func:`open_end_block` of ``PER_CHANNEL`` on three channels (the
    paper's per-axis DTW), by :func:`_three_axes_row`: a kernel of its own,
    so that the common case compiles no other local cost."""
    ny = yoff.shape[0] - 1
    out = np.empty((stop - start, ny))
    for i in range(start, stop):
        a = xflat[xoff[i]:xoff[i + 1]]
        for j in range(ny):
            row = _three_axes_row(a, yflat[yoff[j]:yoff[j + 1]], radii[i, j])
            out[i - start, j] = row.min()
    return out


def block(xflat, xoff, yflat, yoff, radii, start, stop, kind, weight):
    """:func:`open_end_block`, or :func:`three_axes_block` where it applies
    (the same results)."""
    if kind == PER_CHANNEL and xflat.shape[1] == 3:
        return three_axes_block(xflat, xoff, yflat, yoff, radii, start, stop)
    return open_end_block(xflat, xoff, yflat, yoff, radii, start, stop, kind,
                          weight)
