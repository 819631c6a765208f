"""Lower bounds (LB_Kim, LB_Keogh) and the pruned nearest-prototype search
(numba, private).

Every bound is built from the very floating-point operations of the DP (same
differences, squares and summation order), so ``bound <= cost`` holds
exactly, not only up to rounding: pruning never changes a result. The band
envelopes the LB_Keogh bound needs are computed in numpy
(:func:`skpih._core.distances.band_envelopes`).
"""

import numpy as np
from numba import njit

from .cost import INF, PER_CHANNEL
from .sweep import dtw_lanes


@njit(cache=True, nogil=True, inline="always")
def lb_keogh_sq(a, upper, lower, per_channel, n_ch):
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
def lb_kim_sq(a, b, per_channel, n_ch):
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
def lower_bounds(qflat, qoff, pflat, poff, upper, lower, kind, n_lb):
    """Squared lower bounds ``(n_q, n_proto)``: max(LB_Kim, LB_Keogh).

    Per channel for per-axis DTW (summed over channels), of the first
    ``n_lb`` channels otherwise. The queries are all of one length.
    """
    n_q = qoff.shape[0] - 1
    n_proto = poff.shape[0] - 1
    per_channel = kind == PER_CHANNEL
    lb = np.zeros((n_q, n_proto))
    for s in range(n_q):
        a = qflat[qoff[s]:qoff[s + 1]]
        for c in range(n_proto):
            b = pflat[poff[c]:poff[c + 1]]
            kim = lb_kim_sq(a, b, per_channel, n_lb)
            keogh = lb_keogh_sq(a, upper[c], lower[c], per_channel, n_lb)
            total = 0.0
            for r in range(kim.shape[0]):
                total += max(kim[r], keogh[r])
            lb[s, c] = total
    return lb


@njit(cache=True, nogil=True)
def nearest_block(qflat, qoff, pflat, poff, radii, lb, order, prune, kind,
                  weight, lanes):
    """Nearest prototype of each query (all of one length).

    ``lb`` are the lower bounds of :func:`lower_bounds` and ``order`` each
    query's prototypes by increasing bound (any order without ``prune``).
    The prototypes are visited in that order in batches of consecutive ones
    of one length and radius, each batch one sweep of up to ``lanes`` lanes
    (:func:`~skpih._kernels.sweep.dtw_lanes`, abandoned when every lane is
    above the best cost so far); a query's batches grow from one prototype
    to ``lanes``, so that the first costs lower the bound early.
    Returns ``(index, accumulated cost, number of DP runs)`` per query.
    Ties go to the lowest prototype index, with and without pruning: both
    compare the same accumulated costs, pruning only skips candidates whose
    bound is strictly above the best cost so far (and so is their cost),
    and early abandoning only stops a sweep whose every lane is strictly
    above it.
    """
    n_q = qoff.shape[0] - 1
    n_proto = poff.shape[0] - 1
    best_idx = np.full(n_q, -1, dtype=np.int64)
    best_cost = np.full(n_q, INF)
    n_runs = np.zeros(n_q, dtype=np.int64)
    batch = np.empty(max(lanes, 1), dtype=np.int64)
    starts = np.empty(max(lanes, 1), dtype=np.int64)
    for s in range(n_q):
        a = qflat[qoff[s]:qoff[s + 1]]
        bi = -1
        bc = INF
        t = 0
        limit = 1
        while t < n_proto:
            first = order[s, t]
            if prune and lb[s, first] > bc:
                break
            m = poff[first + 1] - poff[first]
            radius = radii[first]
            size = 0
            while t < n_proto and size < limit:
                c = order[s, t]
                if (size > 0 and prune and lb[s, c] > bc) or \
                        poff[c + 1] - poff[c] != m or radii[c] != radius:
                    break
                batch[size] = c
                starts[size] = poff[c]
                size += 1
                t += 1
            acc = dtw_lanes(a, pflat, starts[:size], m, radius,
                            bc if prune else INF, kind, weight)
            n_runs[s] += size
            for u in range(size):
                cost = 0.0
                for r in range(acc.shape[0]):
                    cost += acc[r, u]
                c = batch[u]
                if bi < 0 or cost < bc or (cost == bc and c < bi):
                    bi = c
                    bc = cost
            limit = min(2 * limit, lanes)
        best_idx[s] = bi
        best_cost[s] = bc
    return best_idx, best_cost, n_runs
