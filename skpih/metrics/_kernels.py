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

Nothing here is compiled at import: no eager signatures.
"""

import numpy as np
from numba import njit

_INF = np.inf


@njit(cache=True, nogil=True, inline="always")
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


@njit(cache=True, nogil=True, inline="always")
def _sqeuclidean(a, i, b, j):
    c = 0.0
    for k in range(a.shape[1]):
        diff = a[i, k] - b[j, k]
        c += diff * diff
    return c


@njit(cache=True, nogil=True, inline="always")
def _quat_angle_sq(a, i, b, j):
    """Squared geodesic angle between the quaternions of a[i] and b[j]."""
    dot = (a[i, 3] * b[j, 3] + a[i, 4] * b[j, 4]
           + a[i, 5] * b[j, 5] + a[i, 6] * b[j, 6])
    dot = abs(dot)
    if dot > 1.0:
        dot = 1.0
    theta = 2.0 * np.arccos(dot)
    return theta * theta


@njit(cache=True, nogil=True, inline="always")
def _pose_cost(a, i, b, j, orientation_weight):
    c = 0.0
    for k in range(3):
        diff = a[i, k] - b[j, k]
        c += diff * diff
    return c + orientation_weight * _quat_angle_sq(a, i, b, j)


# ---------------------------------------------------------------------------
# full accumulated cost matrices (for paths and DBA)
# ---------------------------------------------------------------------------


@njit(cache=True, nogil=True)
def _acc_cost_sqeuclidean(a, b, radius):
    """Accumulated cost matrix ``(n, m)`` of DTW, ``inf`` outside the band."""
    n, m = a.shape[0], b.shape[0]
    acc = np.full((n, m), _INF)
    for i in range(n):
        lo, hi = _band(i, n, m, radius)
        for j in range(lo, hi + 1):
            c = _sqeuclidean(a, i, b, j)
            if i == 0 and j == 0:
                best = 0.0
            else:
                best = _INF
                if i > 0 and j > 0:
                    best = acc[i - 1, j - 1]
                if i > 0 and acc[i - 1, j] < best:
                    best = acc[i - 1, j]
                if j > 0 and acc[i, j - 1] < best:
                    best = acc[i, j - 1]
            acc[i, j] = c + best
    return acc


@njit(cache=True, nogil=True)
def _acc_cost_pose(a, b, radius, orientation_weight):
    """Accumulated cost matrix ``(n, m)`` of QDTW, ``inf`` outside the band.

    ``a`` and ``b`` are poses with scalar-first unit quaternions in channels
    3 to 6; the local cost is ``||p_a - p_b||**2 + w * theta**2``.
    """
    n, m = a.shape[0], b.shape[0]
    acc = np.full((n, m), _INF)
    for i in range(n):
        lo, hi = _band(i, n, m, radius)
        for j in range(lo, hi + 1):
            c = _pose_cost(a, i, b, j, orientation_weight)
            if i == 0 and j == 0:
                best = 0.0
            else:
                best = _INF
                if i > 0 and j > 0:
                    best = acc[i - 1, j - 1]
                if i > 0 and acc[i - 1, j] < best:
                    best = acc[i - 1, j]
                if j > 0 and acc[i, j - 1] < best:
                    best = acc[i, j - 1]
            acc[i, j] = c + best
    return acc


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
