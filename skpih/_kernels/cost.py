"""Local costs of the DTW family (numba, private).

Three kinds of local cost, selected by an integer so that one compiled
kernel serves all of them:

* :data:`DEPENDENT` - the squared Euclidean distance over all channels (one
  recurrence);
* :data:`PER_CHANNEL` - one 1-D recurrence per channel (each channel in its
  own lane of the sweep; per-axis DTW, Eq. 3 of the paper);
* :data:`POSE` - ``||p_a - p_b||**2 + w * theta(q_a, q_b)**2`` of poses with
  scalar-first unit quaternions in channels 3 to 6 (QDTW).

The orientation term is defined once, :func:`pose_angle_sq`; the local
cost of a cell is :func:`cell_cost`, and :func:`diagonal_costs` computes the
same for the cells of a diagonal, as loops that vectorise.
"""

import numpy as np
from numba import njit

INF = np.inf

DEPENDENT = 0
PER_CHANNEL = 1
POSE = 2

# arctan on [0, 1] as in Cephes (range reduction at 0.66, rational
# approximation, ~1 ulp): branch-free, so diagonal loops stay vectorised
_ATAN_P = (-8.750608600031904122785e-1, -1.615753718733365076637e1,
           -7.500855792314704667340e1, -1.228866684490136173410e2,
           -6.485021904942025371773e1)
_ATAN_Q = (2.485846490142306297962e1, 1.650270098316988542046e2,
           4.328810604912902668951e2, 4.853903996359136964868e2,
           1.945506571482613964425e2)
_PIO4 = 7.85398163397448309616e-1
_MOREBITS = 6.123233995736765886130e-17


@njit(cache=True, nogil=True, error_model="numpy")
def atan01(x):
    """``arctan(x)`` for ``0 <= x <= 1``."""
    big = x > 0.66
    r = (x - 1.0) / (x + 1.0) if big else x
    z = r * r
    p = ((((_ATAN_P[0] * z + _ATAN_P[1]) * z + _ATAN_P[2]) * z + _ATAN_P[3])
         * z + _ATAN_P[4])
    q = (((((z + _ATAN_Q[0]) * z + _ATAN_Q[1]) * z + _ATAN_Q[2]) * z
          + _ATAN_Q[3]) * z + _ATAN_Q[4])
    y = r * (z * p / q) + r
    return (_PIO4 + (y + 0.5 * _MOREBITS)) if big else y


@njit(cache=True, nogil=True, error_model="numpy")
def angle_sq_from_chords(dm, dp):
    """Squared geodesic angle from ``|q_a - s q_b|**2`` and ``|q_a + s q_b|**2``.

    With ``s = sign(<q_a, q_b>)`` this is ``(2 * acos(|<q_a, q_b>|))**2``
    written as ``(4 * atan(|q_a - s q_b| / |q_a + s q_b|))**2``: exact 0 for
    equal quaternions and accurate for small angles, where ``acos`` of a dot
    product close to 1 loses half the digits (``dp >= 2`` for unit
    quaternions, so the ratio is in [0, 1]).
    """
    theta = 4.0 * atan01(np.sqrt(dm / dp))
    return theta * theta


@njit(cache=True, nogil=True)
def squared_costs(at, br, lo, off, cnt, c):
    """``c[t] = sum_ch (at[ch, lo + t] - br[ch, off + t])**2`` for t < cnt.

    Unsigned indices: with no negative-index wraparound to handle, the loops
    vectorise on the whole arrays, without a slice (and its reference
    counting) per diagonal, which dominates short diagonals.
    """
    for t in range(cnt):
        c[t] = 0.0
    for ch in range(at.shape[0]):
        for t in range(cnt):
            diff = at[ch, lo + t] - br[ch, off + t]
            c[t] += diff * diff


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def pose_angle_sq(aw, ax, ay, az, bw, bx, by, bz):
    """Squared geodesic angle between unit quaternions ``a`` and ``b``.

    The one definition of QDTW's orientation term. The sign ``s`` of
    ``<a, b>`` picks the hemisphere (``q`` and ``-q`` are one rotation); the
    chords ``|a - s b|`` and ``|a + s b|`` give the angle
    (:func:`angle_sq_from_chords`). Sums run over the components in order
    ``w, x, y, z``; branch-free (selects).
    """
    s = 1.0 if aw * bw + ax * bx + ay * by + az * bz >= 0.0 else -1.0
    u0 = aw - s * bw
    u1 = ax - s * bx
    u2 = ay - s * by
    u3 = az - s * bz
    v0 = aw + s * bw
    v1 = ax + s * bx
    v2 = ay + s * by
    v3 = az + s * bz
    return angle_sq_from_chords(u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3,
                                v0 * v0 + v1 * v1 + v2 * v2 + v3 * v3)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def cell_cost(x, y, kind, weight):
    """Local cost of samples ``x`` and ``y`` (1-D, ``d`` channels).

    The squared distance of the positional channels (all of them for
    ``DEPENDENT``, 0 to 2 for ``POSE``), summed channel by channel; ``POSE``
    adds ``weight`` times :func:`pose_angle_sq` of channels 3 to 6: the
    operations of :func:`diagonal_costs`, for one cell.
    """
    n_pos = x.shape[0] if kind == DEPENDENT else 3
    c = 0.0
    for ch in range(n_pos):
        diff = x[ch] - y[ch]
        c += diff * diff
    if kind == POSE:
        c = c + weight * pose_angle_sq(x[3], x[4], x[5], x[6],
                                       y[3], y[4], y[5], y[6])
    return c


@njit(cache=True, nogil=True, error_model="numpy")
def diagonal_costs(kind, at, br, lo, cnt, off, weight, c):
    """Local costs of ``cnt`` cells of a diagonal into ``c[:cnt]``.

    The cells are ``at[:, lo:lo + cnt]`` against ``br[:, off:off + cnt]``
    (channel-major layouts, see :func:`skpih._kernels.sweep.lane_layouts`):
    :func:`cell_cost` of every cell, as loops over the diagonal (slices, so
    that the loops index from 0, with no negative-index wraparound to
    check, and vectorise). ``PER_CHANNEL`` runs as ``DEPENDENT`` on one
    channel per lane.
    """
    n_pos = at.shape[0] if kind == DEPENDENT else 3
    for t in range(cnt):
        c[t] = 0.0
    for ch in range(n_pos):
        x = at[ch, lo:lo + cnt]
        y = br[ch, off:off + cnt]
        for t in range(cnt):
            diff = x[t] - y[t]
            c[t] += diff * diff
    if kind == POSE:
        aw, ax = at[3, lo:lo + cnt], at[4, lo:lo + cnt]
        ay, az = at[5, lo:lo + cnt], at[6, lo:lo + cnt]
        bw, bx = br[3, off:off + cnt], br[4, off:off + cnt]
        by, bz = br[5, off:off + cnt], br[6, off:off + cnt]
        for t in range(cnt):
            c[t] = c[t] + weight * pose_angle_sq(aw[t], ax[t], ay[t], az[t],
                                                 bw[t], bx[t], by[t], bz[t])
