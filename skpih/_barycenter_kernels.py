"""Numba kernels of DTW barycenter averaging (private).

An iteration of DBA aligns every trajectory to the same barycenter and
accumulates what the update needs; here one compiled call does it for a group
of trajectories.

Squared Euclidean DBA (:func:`_dba_lanes`): ``LANES`` trajectories are
aligned side by side, the lane index innermost, so the recurrences of
independent alignments interleave instead of waiting on each other (a single
DTW recurrence is latency bound: each cell needs its left neighbour). The
trajectories of a group come as ``lanes`` (``m_max, d, LANES``), padded at
the end; padding never reaches the valid cells, which only look left, up and
diagonally. Each cell stores the direction of its best predecessor, and the
paths are followed back from those codes. The cell operations and the
tie-breaking are those of :func:`skpih.metrics._kernels._acc_cost_sqeuclidean`
and :func:`skpih.metrics._kernels._backtrack` (``diagonal``, then ``up``, then
``left`` on ties; the Sakoe-Chiba band of :func:`~skpih.metrics._kernels._band`),
so costs and paths are identical to theirs.

QDTW DBA (:func:`_qdba_accumulate`) uses the accumulated-cost and backtracking
kernels of :mod:`skpih.metrics._kernels` directly.

Nothing here is compiled at import: no eager signatures.
"""

import numpy as np
from numba import njit

from .metrics._kernels import _acc_cost_pose, _backtrack, _band

#: Number of trajectories aligned side by side by :func:`_dba_lanes`.
LANES = 4

_DIAG, _UP, _LEFT = 0, 1, 2


@njit(cache=True, nogil=True)
def _dba_lanes(barycenter, lanes, lengths, radii, codes, sums, counts, costs):
    """Align ``LANES`` trajectories to ``barycenter``; accumulate in place.

    Parameters
    ----------
    barycenter : ndarray (n_b, d)
    lanes : ndarray (m_max, d, LANES)
        Lane ``k`` holds a trajectory of ``lengths[k]`` samples, then padding.
    lengths, radii : int64 ndarray (LANES,)
        Lengths and Sakoe-Chiba radii (``-1``: no window) of the lanes.
    codes : int8 ndarray (n_b, m_max, LANES)
        Workspace: best-predecessor direction of every cell.
    sums, counts : ndarray (n_b, d) and (n_b,)
        Receive the sums and counts of the samples aligned to each
        barycenter sample (lanes with ``lengths[k] == 0`` are skipped).
    costs : ndarray (LANES,)
        Receives the accumulated (squared) DTW cost of each lane.
    """
    n_b, d = barycenter.shape
    m_max = lanes.shape[0]
    prev = np.empty((m_max + 1, LANES))
    cur = np.empty((m_max + 1, LANES))
    c = np.empty(LANES)
    lo = np.empty(LANES, dtype=np.int64)
    hi = np.empty(LANES, dtype=np.int64)
    banded = False
    for k in range(LANES):
        if radii[k] >= 0:
            banded = True
    for i in range(n_b):
        # the union of the lanes' bands: cells outside it stay stale, so
        # the cells just beside it (read by the next row) are set to inf
        row_lo, row_hi = m_max, 0
        for k in range(LANES):
            lo[k], hi[k] = _band(i, n_b, max(lengths[k], 1), radii[k])
            row_lo = min(row_lo, lo[k])
            row_hi = max(row_hi, hi[k])
        if not banded:
            row_hi = m_max - 1
        if row_lo > 0:
            for k in range(LANES):
                cur[row_lo - 1, k] = np.inf
        for k in range(LANES):
            cur[row_hi + 1, k] = np.inf
        for j in range(row_lo, row_hi + 1):
            for k in range(LANES):
                c[k] = 0.0
            for ch in range(d):
                b_ich = barycenter[i, ch]
                for k in range(LANES):
                    diff = b_ich - lanes[j, ch, k]
                    c[k] += diff * diff
            if i == 0:
                for k in range(LANES):
                    cur[j, k] = c[k] + (cur[j - 1, k] if j > 0 else 0.0)
            elif j == 0:
                for k in range(LANES):
                    cur[0, k] = c[k] + prev[0, k]
            else:
                for k in range(LANES):
                    diag = prev[j - 1, k]
                    up = prev[j, k]
                    left = cur[j - 1, k]
                    take_up = up < diag
                    best = up if take_up else diag
                    code = _UP if take_up else _DIAG
                    take_left = left < best
                    best = left if take_left else best
                    code = _LEFT if take_left else code
                    codes[i, j, k] = code
                    cur[j, k] = c[k] + best
            if banded:
                for k in range(LANES):
                    if j < lo[k] or j > hi[k]:
                        cur[j, k] = np.inf
        prev, cur = cur, prev
    for k in range(LANES):
        if lengths[k] == 0:
            continue
        i = n_b - 1
        j = lengths[k] - 1
        costs[k] = prev[j, k]
        while True:
            counts[i] += 1.0
            for ch in range(d):
                sums[i, ch] += lanes[j, ch, k]
            if i == 0 and j == 0:
                break
            if i == 0:
                j -= 1
            elif j == 0:
                i -= 1
            else:
                code = codes[i, j, k]
                if code != _LEFT:
                    i -= 1
                if code != _UP:
                    j -= 1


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
