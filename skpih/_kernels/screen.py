"""The input converter's screening and quaternion normalisation of a set of
trajectories packed in one array (numba, private).

Both kernels make the very floating-point operations of the numpy code they
stand in for (:mod:`skpih._utils.quaternions`): the same squares summed in the
same order for a norm, the same division, the same dot products, so the
converted set is, bit for bit, what that code gives. They cover the common
case only; :func:`screen` reports anything else (padding, NaN, values too
large, quaternion norms off one or out of the directly squarable range) and
the caller then takes the numpy path, which names the problem.
"""

import math

from numba import njit

#: :func:`screen` outcomes.
CLEAN, NOT_FINITE, TOO_LARGE, UNSCALED, NOT_UNIT = 0, 1, 2, 3, 4


@njit(cache=True, nogil=True, inline="always")
def _norm(a, b, c, d):
    """``np.linalg.norm`` of ``(a, b, c, d)`` (squares summed one after the
    other, as numpy reduces a row of 4)."""
    return math.sqrt(((a * a + b * b) + c * c) + d * d)


@njit(cache=True, nogil=True)
def screen(rows, quaternion, scalar_last, max_abs, unit_tol, low, high,
           norm_eps):
    """``(outcome, row)`` of the first row that needs the numpy path.

    ``rows`` ``(n, d)`` holds the trajectories one after the other;
    ``quaternion`` is the first of the four quaternion channels, or -1 when
    there is none (the other channels are checked against ``max_abs``).
    A quaternion needs that path if its largest magnitude lies outside
    ``[low, high]`` (numpy scales it first), if ``unit_tol >= 0`` and its
    norm differs from 1 by more than ``unit_tol`` (``layout="auto"``), or if
    its norm is below ``norm_eps``. The unit test takes the components in
    their given order (as the layout resolution does), the zero test scalar
    first (``scalar_last``: the scalar is the fourth), as the normalisation
    does. ``(CLEAN, -1)`` when no row does.
    """
    n, d = rows.shape
    q = quaternion
    for i in range(n):
        for c in range(d):
            x = rows[i, c]
            if not math.isfinite(x):
                return NOT_FINITE, i
            if (q < 0 or c < q or c >= q + 4) and abs(x) > max_abs:
                return TOO_LARGE, i
        if q >= 0:
            w, x, y, z = rows[i, q], rows[i, q + 1], rows[i, q + 2], rows[i, q + 3]
            scale = max(max(abs(w), abs(x)), max(abs(y), abs(z)))
            if scale < low or scale > high:
                return UNSCALED, i
            if unit_tol >= 0.0 and not abs(_norm(w, x, y, z) - 1.0) <= unit_tol:
                return NOT_UNIT, i
            if scalar_last:
                w, x, y, z = z, w, x, y
            if _norm(w, x, y, z) < norm_eps:
                return NOT_UNIT, i
    return CLEAN, -1


@njit(cache=True, nogil=True)
def unit_continuous(rows, offsets, quaternion, unit_tolerance):
    """Normalise the quaternions of screened rows in place and make their
    signs continuous within each trajectory (rows ``offsets[k]`` to
    ``offsets[k + 1]``).

    A norm within ``unit_tolerance`` of 1 counts as 1 (unit quaternions stay
    bit-identical); a quaternion flips when the dot product of the
    normalised, unflipped quaternion with its unflipped predecessor is
    negative an odd number of times since the trajectory's first sample.
    """
    q = quaternion
    for k in range(offsets.shape[0] - 1):
        flip = False
        pw = px = py = pz = 0.0
        for i in range(offsets[k], offsets[k + 1]):
            norm = _norm(rows[i, q], rows[i, q + 1], rows[i, q + 2], rows[i, q + 3])
            if abs(norm - 1.0) <= unit_tolerance:
                norm = 1.0
            w, x = rows[i, q] / norm, rows[i, q + 1] / norm
            y, z = rows[i, q + 2] / norm, rows[i, q + 3] / norm
            if i > offsets[k] and ((w * pw + x * px) + y * py) + z * pz < 0.0:
                flip = not flip
            pw, px, py, pz = w, x, y, z
            if flip:
                w, x, y, z = -w, -x, -y, -z
            rows[i, q], rows[i, q + 1], rows[i, q + 2], rows[i, q + 3] = w, x, y, z
