"""Numba kernels of DTW barycenter averaging (private).

An iteration of DBA aligns every trajectory to the barycenter and averages
the samples each barycenter sample is aligned to. The alignment
(:func:`_aligned_path`) is the anti-diagonal sweep of
:func:`skpih.metrics._kernels._acc_cost` (the same local costs, the same
``cost + min(diagonal, up, left)``, the same band), so every accumulated
cost is bit for bit that of the metrics kernels and of tslearn. Instead of
storing the ``(n, m)`` matrix of float costs, the sweep records the
direction of each cell's best predecessor in one byte, with the
tie-breaking of :func:`skpih.metrics._kernels._backtrack` (diagonal, then
up, then left), and the path is followed back through these codes: the
paths are :func:`~skpih.metrics._kernels._backtrack`'s, at an eighth of the
memory traffic and with contiguous writes only.

:func:`_dba_accumulate` (squared Euclidean alignment, arithmetic update) and
:func:`_qdba_accumulate` (QDTW alignment; positions averaged, quaternions
collected for Markley's method) run a whole DBA step in one compiled call.

Nothing here is compiled at import: no eager signatures.
"""

import numpy as np
from numba import njit

from .metrics._kernels import (
    _DEPENDENT,
    _INF,
    _POSE,
    _diag_cost,
    _diag_range,
    _lanes_layout,
)

_DIAG, _UP, _LEFT = 0, 1, 2


@njit(cache=True, nogil=True)
def _diag_step_codes(cost, diag, up, left, out, codes):
    """``out = cost + min(diag, up, left)`` and the first minimum's code.

    ``codes[t]`` is ``_DIAG``, ``_UP`` or ``_LEFT``: the first of
    ``(diag, up, left)`` equal to their minimum (vectorised).
    """
    for t in range(cost.shape[0]):
        x = diag[t]
        y = up[t]
        z = left[t]
        take_up = y < x
        best = y if take_up else x
        code = np.int8(_UP) if take_up else np.int8(_DIAG)
        take_left = z < best
        best = z if take_left else best
        codes[t] = np.int8(_LEFT) if take_left else code
        out[t] = cost[t] + best


@njit(cache=True, nogil=True, error_model="numpy")
def _aligned_path(a, b, radius, kind, weight, codes, path):
    """Optimal DTW path between ``a`` (n_a, d) and ``b`` (n_b, d).

    Parameters
    ----------
    a, b : ndarray
        float64 C-contiguous series; ``a`` is the barycenter, so "up" is a
        step back in ``a``.
    radius : int
        Sakoe-Chiba radius, ``-1`` for none (the band of
        :func:`skpih.metrics._kernels._band`).
    kind : int
        ``_DEPENDENT`` (squared Euclidean) or ``_POSE`` (QDTW) local cost.
    weight : float
        Orientation weight of ``_POSE``.
    codes : int8 ndarray of at least ``(n_a + n_b - 1) * min(n_a, n_b)``
        Workspace: the direction code of every cell, diagonal by diagonal.
    path : int64 ndarray of at least ``(n_a + n_b - 1, 2)``
        Receives the path, from ``(n_a - 1, n_b - 1)`` back to ``(0, 0)``,
        as ``(index in a, index in b)``.

    Returns
    -------
    cost : float
        The accumulated cost of the end cell.
    n_steps : int
        The number of rows of ``path`` written.
    """
    swap = a.shape[0] > b.shape[0]
    # the sweep runs over the shorter series x (rows) and the longer y
    if swap:
        n, m = b.shape[0], a.shape[0]
        at = _lanes_layout(b, np.zeros(1, dtype=np.int64), n, False, False)
        br = _lanes_layout(a, np.zeros(1, dtype=np.int64), m, True, False)
    else:
        n, m = a.shape[0], b.shape[0]
        at = _lanes_layout(a, np.zeros(1, dtype=np.int64), n, False, False)
        br = _lanes_layout(b, np.zeros(1, dtype=np.int64), m, True, False)
    cells = codes[:(n + m - 1) * n].reshape((n + m - 1, n))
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
        # in the sweep's frame "up" (row - 1) is d1[i], "left" d1[i + 1];
        # the codes are in a's frame (up = a step back in a)
        if swap:
            _diag_step_codes(cost[0, :cnt], d0[ilo:ilo + cnt],
                             d1[ilo + 1:ilo + 1 + cnt], d1[ilo:ilo + cnt],
                             d2[ilo + 1:ilo + 1 + cnt], cells[k, ilo:ilo + cnt])
        else:
            _diag_step_codes(cost[0, :cnt], d0[ilo:ilo + cnt],
                             d1[ilo:ilo + cnt], d1[ilo + 1:ilo + 1 + cnt],
                             d2[ilo + 1:ilo + 1 + cnt], cells[k, ilo:ilo + cnt])
        d0, d1, d2 = d1, d2, d0
    total = d1[n]
    # follow the codes back; (i, j) in the sweep's frame
    i, j = n - 1, m - 1
    s = 0
    while True:
        if swap:
            path[s, 0] = j
            path[s, 1] = i
        else:
            path[s, 0] = i
            path[s, 1] = j
        s += 1
        if i == 0 and j == 0:
            break
        if i == 0:
            j -= 1
        elif j == 0:
            i -= 1
        else:
            code = cells[i + j, i]
            if code == _DIAG:
                i -= 1
                j -= 1
            elif (code == _UP) != swap:
                i -= 1
            else:
                j -= 1
    return total, s


@njit(cache=True, nogil=True)
def _workspace(n_b, offsets):
    """Code and path buffers for aligning ``n_b`` samples to every series."""
    m_max = 0
    for k in range(offsets.shape[0] - 1):
        m_max = max(m_max, offsets[k + 1] - offsets[k])
    codes = np.empty((n_b + m_max - 1) * min(n_b, m_max), dtype=np.int8)
    path = np.empty((n_b + m_max - 1, 2), dtype=np.int64)
    return codes, path


@njit(cache=True, nogil=True)
def _dba_accumulate(barycenter, data, offsets, radii):
    """One squared Euclidean DBA step.

    Trajectory ``k`` is ``data[offsets[k]:offsets[k + 1]]``, aligned with the
    Sakoe-Chiba radius ``radii[k]``. Returns ``(sums (n_b, d), counts (n_b,),
    costs (n_traj,))``: the sums and counts of the samples aligned to each
    barycenter sample, and the accumulated (squared) DTW cost of each
    trajectory.
    """
    n_b, d = barycenter.shape
    n_traj = offsets.shape[0] - 1
    codes, path = _workspace(n_b, offsets)
    sums = np.zeros((n_b, d))
    counts = np.zeros(n_b)
    costs = np.empty(n_traj)
    for k in range(n_traj):
        x = data[offsets[k]:offsets[k + 1]]
        costs[k], n_steps = _aligned_path(barycenter, x, radii[k], _DEPENDENT,
                                          0.0, codes, path)
        for s in range(n_steps):
            i = path[s, 0]
            j = path[s, 1]
            counts[i] += 1.0
            for ch in range(d):
                sums[i, ch] += x[j, ch]
    return sums, counts, costs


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
    codes, path = _workspace(n_b, offsets)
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
        costs[k], n_path = _aligned_path(barycenter, x, radii[k], _POSE,
                                         orientation_weight, codes, path)
        for p in range(n_path - 1, -1, -1):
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
