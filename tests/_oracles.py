"""Reference implementations the tests compare skpih with.

Written out plainly in Python and numpy, independently of skpih's kernels:

* :func:`band` - tslearn's Sakoe-Chiba band (``sakoe_chiba_mask``: for
  ``n <= m`` row ``i`` meets columns ``i - r .. i + (m - n) + r``, the mirror
  image for ``n > m``), the one band of every reference here;
* :func:`acc_cost` - the accumulated cost matrix of dependent DTW, with the
  floating-point operations of tslearn's recurrence (squared differences
  summed channel by channel, ``cost + min(diagonal, up, left)``), so equal
  to the kernels bit for bit; :func:`acc_cost_pose` the same for QDTW (the
  angle from numpy's ``arctan2``, so equal to rounding);
* :func:`backtrack` - the optimal path with tslearn's tie-breaking;
* :func:`dtw`, :func:`dtw_per_axis` (the paper's Eq. 3), :func:`qdtw` -
  distances (square roots of the accumulated costs);
* :func:`rbf_weight_sm` - the paper's Eq. 1 + Eq. 2 on RBF weights.
"""

import numpy as np


def band(i, n, m, radius):
    """Inclusive column range of row ``i`` of an ``(n, m)`` alignment."""
    if radius is None or radius < 0:
        return 0, m - 1
    if n <= m:
        lo, hi = i - radius, i + (m - n) + radius
    else:
        lo, hi = i - (n - m) - radius, i + radius
    return max(lo, 0), min(hi, m - 1)


def _sq_cost(x, y):
    c = 0.0
    for k in range(len(x)):
        d = x[k] - y[k]
        c += d * d
    return c


def quaternion_angle(p, q):
    """Geodesic angle between unit quaternions (sign-invariant, stable)."""
    s = 1.0 if np.dot(p, q) >= 0 else -1.0
    return 4.0 * np.arctan2(np.linalg.norm(p - s * q), np.linalg.norm(p + s * q))


def _accumulate(n, m, radius, local):
    acc = np.full((n, m), np.inf)
    for i in range(n):
        lo, hi = band(i, n, m, radius)
        for j in range(lo, hi + 1):
            if i == 0 and j == 0:
                best = 0.0
            else:
                best = min(acc[i - 1, j - 1] if i and j else np.inf,
                           acc[i - 1, j] if i else np.inf,
                           acc[i, j - 1] if j else np.inf)
            acc[i, j] = local(i, j) + best
    return acc


def acc_cost(a, b, radius=None):
    """Accumulated cost matrix of dependent DTW, ``inf`` outside the band."""
    a, b = np.atleast_2d(np.asarray(a, float).T).T, np.atleast_2d(np.asarray(b, float).T).T
    return _accumulate(len(a), len(b), radius, lambda i, j: _sq_cost(a[i], b[j]))


def acc_cost_pose(a, b, radius=None, orientation_weight=1.0):
    """Accumulated cost matrix of QDTW: ``||p_a - p_b||^2 + w theta^2``."""
    a, b = np.asarray(a, float), np.asarray(b, float)

    def local(i, j):
        theta = quaternion_angle(a[i, 3:], b[j, 3:])
        return _sq_cost(a[i, :3], b[j, :3]) + orientation_weight * theta**2

    return _accumulate(len(a), len(b), radius, local)


def backtrack(acc):
    """Optimal path ``[(i, j), ...]`` from ``(0, 0)``; from ``(i, j)`` the
    first minimum of (diagonal, up, left) is taken, as tslearn does."""
    i, j = acc.shape[0] - 1, acc.shape[1] - 1
    path = [(i, j)]
    while i > 0 or j > 0:
        if i == 0:
            j -= 1
        elif j == 0:
            i -= 1
        else:
            diag, up, left = acc[i - 1, j - 1], acc[i - 1, j], acc[i, j - 1]
            if diag <= up and diag <= left:
                i, j = i - 1, j - 1
            elif up <= left:
                i -= 1
            else:
                j -= 1
        path.append((i, j))
    return path[::-1]


def dtw(a, b, radius=None):
    """Dependent DTW distance."""
    return float(np.sqrt(acc_cost(a, b, radius)[-1, -1]))


def dtw_per_axis(a, b, radius=None, axes=3):
    """The paper's Eq. 3: one 1-D DTW per axis, ``sqrt(sum_k d_k^2)``."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.sqrt(sum(acc_cost(a[:, k], b[:, k], radius)[-1, -1]
                             for k in range(axes))))


def qdtw(a, b, radius=None, orientation_weight=1.0):
    """QDTW distance of two pose trajectories (scalar-first quaternions)."""
    return float(np.sqrt(acc_cost_pose(a, b, radius, orientation_weight)[-1, -1]))


def rbf_weight_sm(wa, wb, orientation_weight=1.0):
    """Paper Eq. 1 + Eq. 2 on RBF weights, written out (Eq. 1 alone for
    positions)."""
    eq1 = np.sqrt(np.sum((wa[:, :3] - wb[:, :3]) ** 2))
    if wa.shape[1] == 3:
        return eq1
    qa = wa[:, 3:] / np.linalg.norm(wa[:, 3:], axis=1, keepdims=True)
    qb = wb[:, 3:] / np.linalg.norm(wb[:, 3:], axis=1, keepdims=True)
    theta = 2 * np.arccos(np.minimum(1.0, np.abs(np.sum(qa * qb, axis=1))))
    return eq1 + orientation_weight * np.sqrt(np.sum(theta ** 2))
