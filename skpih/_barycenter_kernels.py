"""Numba kernels of DTW barycenter averaging (private).

An iteration of DBA aligns every trajectory to the same barycenter and
accumulates what the update needs; here one compiled call does it for a group
of trajectories.

Squared Euclidean DBA (:func:`_dba_lanes`) aligns ``LANES`` trajectories side
by side. They come lane-interleaved: ``lanes[ch, j * LANES + k]`` is channel
``ch`` of sample ``j`` of lane ``k``, the lanes padded at the end to a common
length (padding never reaches the valid cells, which only look left, up and
diagonally). A row of the accumulated cost matrices is computed in passes:

1. local costs of the whole row (one contiguous loop, vectorised);
2. ``cost + min(diagonal, up)`` (vectorised, it only reads the previous row);
3. the left recurrence ``min(that, cost + left)``, the only serial part: the
   lanes' chains interleave, so they do not wait on each other;
4. the direction of each cell's best predecessor (vectorised), from which the
   paths are followed back.

``cost + min(a, b) == min(cost + a, cost + b)`` in floating point (rounding
is monotone), so every accumulated cost is bit for bit that of
:func:`skpih.metrics._kernels._acc_cost_sqeuclidean`, and the directions use
the tie-breaking of :func:`skpih.metrics._kernels._backtrack` (diagonal, then
up, then left): costs and paths are the metrics kernels' ones, in the band of
:func:`skpih.metrics._kernels._band`.

QDTW DBA (:func:`_qdba_accumulate`) uses the accumulated-cost and
backtracking kernels of :mod:`skpih.metrics._kernels` directly.

Nothing here is compiled at import: no eager signatures.
"""

import numpy as np
from numba import njit

from .metrics._kernels import _acc_cost_pose, _backtrack, _band

#: Number of trajectories aligned side by side by :func:`_dba_lanes`.
LANES = 4

_DIAG, _UP, _LEFT = 0, 1, 2


@njit(cache=True, nogil=True)
def _row_costs(b_i, lanes, start, c):
    """``c[t] = sum_ch (b_i[ch] - lanes[ch, start + t])**2``.

    Channel by channel, in the order of the metrics kernels.
    """
    n = c.shape[0]
    for t in range(n):
        c[t] = 0.0
    for ch in range(lanes.shape[0]):
        b = b_i[ch]
        row = lanes[ch, start:start + n]
        for t in range(n):
            diff = b - row[t]
            c[t] += diff * diff


@njit(cache=True, nogil=True)
def _add_min2(c, diag, up, out):
    """``out[t] = c[t] + min(diag[t], up[t])``."""
    for t in range(c.shape[0]):
        x = diag[t]
        y = up[t]
        out[t] = c[t] + (y if y < x else x)


@njit(cache=True, nogil=True)
def _left_recurrence(c, row):
    """``row[t + LANES] = min(row[t + LANES], c[t] + row[t])``, in order.

    ``row[t]`` is the left neighbour of ``row[t + LANES]`` in the same lane:
    ``LANES`` independent chains, interleaved.
    """
    for t in range(c.shape[0]):
        left = c[t] + row[t]
        here = row[t + LANES]
        row[t + LANES] = here if here <= left else left


@njit(cache=True, nogil=True)
def _directions(diag, up, left, codes):
    """Best predecessor of each cell, first minimum of (diag, up, left)."""
    for t in range(codes.shape[0]):
        x = diag[t]
        y = up[t]
        take_up = y < x
        best = y if take_up else x
        code = _UP if take_up else _DIAG
        codes[t] = _LEFT if left[t] < best else code


@njit(cache=True, nogil=True)
def _dba_lanes(barycenter, lanes, lengths, radii, codes, sums, counts, costs):
    """Align ``LANES`` trajectories to ``barycenter``; accumulate in place.

    Parameters
    ----------
    barycenter : ndarray (n_b, d)
    lanes : ndarray (d, m_max * LANES)
        Lane-interleaved trajectories (see the module docstring); lane ``k``
        has ``lengths[k]`` samples, then padding.
    lengths, radii : int64 ndarray (LANES,)
        Lengths and Sakoe-Chiba radii (``-1``: no window) of the lanes; a
        lane of length 0 is unused.
    codes : int8 ndarray (n_b, m_max * LANES)
        Workspace: best-predecessor direction of every cell.
    sums, counts : ndarray (n_b, d) and (n_b,)
        Receive the sums and counts of the samples aligned to each
        barycenter sample.
    costs : ndarray (LANES,)
        Receives the accumulated (squared) DTW cost of each used lane.
    """
    n_b = barycenter.shape[0]
    d = lanes.shape[0]
    m_max = lanes.shape[1] // LANES
    # row buffers: column j of lane k at (j + 1) * LANES + k; column -1 is the
    # boundary (0 above cell (0, 0), inf elsewhere), column m_max a sentinel
    prev = np.full((m_max + 2) * LANES, np.inf)
    cur = np.full((m_max + 2) * LANES, np.inf)
    prev[:LANES] = 0.0
    c = np.empty(m_max * LANES)
    lo = np.empty(LANES, dtype=np.int64)
    hi = np.empty(LANES, dtype=np.int64)
    banded = False
    for k in range(LANES):
        banded = banded or radii[k] >= 0
    for i in range(n_b):
        row_lo, row_hi = 0, m_max - 1
        if banded:
            # the union of the used lanes' bands
            row_lo, row_hi = m_max - 1, 0
            for k in range(LANES):
                if lengths[k] > 0:
                    lo[k], hi[k] = _band(i, n_b, lengths[k], radii[k])
                    row_lo = min(row_lo, lo[k])
                    row_hi = max(row_hi, hi[k])
        t0 = row_lo * LANES
        t1 = (row_hi + 1) * LANES
        # cells beside the computed range: read by this row and the next
        for k in range(LANES):
            cur[t0 + k] = np.inf
            cur[t1 + LANES + k] = np.inf
        cost = c[:t1 - t0]
        _row_costs(barycenter[i], lanes, t0, cost)
        _add_min2(cost, prev[t0:t1], prev[t0 + LANES:t1 + LANES],
                  cur[t0 + LANES:t1 + LANES])
        if banded:
            for k in range(LANES):
                if lengths[k] > 0:
                    for j in range(row_lo, lo[k]):
                        cur[(j + 1) * LANES + k] = np.inf
        _left_recurrence(cost, cur[t0:t1 + LANES])
        if banded:
            for k in range(LANES):
                if lengths[k] > 0:
                    for j in range(hi[k] + 1, row_hi + 1):
                        cur[(j + 1) * LANES + k] = np.inf
        if i > 0:
            _directions(prev[t0:t1], prev[t0 + LANES:t1 + LANES],
                        cur[t0:t1], codes[i, t0:t1])
        else:
            prev[:LANES] = np.inf
        prev, cur = cur, prev
    # follow the paths back, the lanes interleaved (their memory accesses
    # overlap instead of waiting on each other)
    pi = np.full(LANES, n_b - 1, dtype=np.int64)
    pj = lengths - 1
    active = 0
    for k in range(LANES):
        if lengths[k] > 0:
            costs[k] = prev[lengths[k] * LANES + k]
            active += 1
    while active > 0:
        for k in range(LANES):
            i = pi[k]
            j = pj[k]
            if j < 0:
                continue
            counts[i] += 1.0
            for ch in range(d):
                sums[i, ch] += lanes[ch, j * LANES + k]
            if i == 0 and j == 0:
                pj[k] = -1
                active -= 1
            elif i == 0:
                pj[k] = j - 1
            elif j == 0:
                pi[k] = i - 1
            else:
                code = codes[i, j * LANES + k]
                if code != _LEFT:
                    pi[k] = i - 1
                if code != _UP:
                    pj[k] = j - 1


@njit(cache=True, nogil=True)
def _qdba_accumulate(barycenter, data, offsets, radii, orientation_weight):
    """Aligned sets of a pose barycenter under QDTW.

    Returns ``(position_sums (n_b, 3), quaternions (n_b, c_max, 4),
    weights (n_b, c_max), costs (n_traj,))``: row ``i`` of ``quaternions``
    holds the quaternions aligned to barycenter sample ``i``, padded with the
    identity at weight 0 up to the largest aligned set ``c_max``.
    """
    n_b = barycenter.shape[0]
    n_traj = offsets.shape[0] - 1
    costs = np.empty(n_traj)
    n_max_path = 0
    for k in range(n_traj):
        n_max_path += n_b + offsets[k + 1] - offsets[k] - 1
    # (barycenter index, row in data) of every path step of every trajectory
    steps = np.empty((n_max_path, 2), dtype=np.int64)
    counts = np.zeros(n_b, dtype=np.int64)
    n_steps = 0
    for k in range(n_traj):
        x = data[offsets[k]:offsets[k + 1]]
        acc = _acc_cost_pose(barycenter, x, radii[k], orientation_weight)
        costs[k] = acc[n_b - 1, x.shape[0] - 1]
        path = _backtrack(acc)
        for p in range(path.shape[0]):
            steps[n_steps, 0] = path[p, 0]
            steps[n_steps, 1] = offsets[k] + path[p, 1]
            counts[path[p, 0]] += 1
            n_steps += 1
    position_sums = np.zeros((n_b, 3))
    quaternions = np.zeros((n_b, counts.max(), 4))
    quaternions[:, :, 0] = 1.0
    weights = np.zeros((n_b, counts.max()))
    fill = np.zeros(n_b, dtype=np.int64)
    for s in range(n_steps):
        i = steps[s, 0]
        row = steps[s, 1]
        for c in range(3):
            position_sums[i, c] += data[row, c]
        for c in range(4):
            quaternions[i, fill[i], c] = data[row, 3 + c]
        weights[i, fill[i]] = 1.0
        fill[i] += 1
    return position_sums, quaternions, weights, costs
