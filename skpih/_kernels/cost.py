"""Local costs of the DTW family (numba, private).

Three kinds of local cost, selected by an integer so that one compiled
kernel serves all of them:

* :data:`DEPENDENT` - the squared Euclidean distance over all channels (one
  recurrence);
* :data:`PER_CHANNEL` - one 1-D recurrence per channel (each channel in its
  own lane of the sweep; per-axis DTW, Eq. 3 of the paper);
* :data:`POSE` - ``||p_a - p_b||**2 + w * theta(q_a, q_b)**2`` of poses with
  scalar-first unit quaternions in channels 3 to 6 (QDTW).

The orientation term is defined once, :func:`pose_angle_sq`, and QDTW's
local cost once, :func:`pose_cost`; the local cost of a cell of any kind is
:func:`cell_cost`, and :func:`squared_costs` and :func:`pose_costs` compute
the same for the cells of a diagonal, as loops that vectorise (the sweeps
also fuse :func:`pose_cost` into their recurrence loop).
"""

import numpy as np
from numba import njit

INF = np.inf

DEPENDENT = 0
PER_CHANNEL = 1
POSE = 2

# theta**2 = z * R(z) with z the squared chord |q_a - s q_b|**2 in [0, 2]:
# R(z) = theta**2 / z = 8 sum_{k>=1} z**(k-1) / (k**2 C(2k, k)) (the series of
# (4 asin(sqrt(z) / 2))**2, radius of convergence 4), approximated by P / Q of
# degree (6, 6) in powers of (z - 1) (relative error 4e-18 on [0, 2], below
# float64's rounding; Lawson-weighted least squares in 50-digit arithmetic)
_ANGLE_P = (4.386490844928604, -4.050888622063629, 1.3897608459482511,
            -0.21679027987975416, 0.014935834425538311,
            -0.00035609385852397276, 9.365616721768817e-07)
_ANGLE_Q = (1.0, -1.0261496583228067, 0.40464027664414,
            -0.07664077036860477, 0.007086942688486823,
            -0.0002847914664879306, 3.4249259670002417e-06)
# the largest angle, a half turn: sqrt(_PI_SQ) is exactly np.pi
_PI_SQ = np.pi * np.pi


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def angle_sq_from_chord(z):
    """Squared geodesic angle ``(4 * asin(sqrt(z) / 2))**2`` for ``0 <= z <= 2``.

    ``z`` is the smaller squared chord ``|q_a -/+ q_b|**2`` of two unit
    quaternions. ``z * P(z - 1) / Q(z - 1)``: one division, no square root
    and no branch, so that diagonal loops stay vectorised. Exact 0 for
    ``z = 0``; relative error a few ulp (rounding of the Horner schemes, the
    approximation's own error being 4e-18), as small for tiny angles as for
    large ones: ``z`` keeps its relative precision and the rational factor
    is near 4 there. At most ``pi**2`` (rounded), whose square root is
    ``np.pi``: no angle exceeds a half turn.
    """
    x = z - 1.0
    p = ((((((_ANGLE_P[6] * x + _ANGLE_P[5]) * x + _ANGLE_P[4]) * x
            + _ANGLE_P[3]) * x + _ANGLE_P[2]) * x + _ANGLE_P[1]) * x
         + _ANGLE_P[0])
    q = ((((((_ANGLE_Q[6] * x + _ANGLE_Q[5]) * x + _ANGLE_Q[4]) * x
            + _ANGLE_Q[3]) * x + _ANGLE_Q[2]) * x + _ANGLE_Q[1]) * x
         + _ANGLE_Q[0])
    theta_sq = z * (p / q)
    return theta_sq if theta_sq < _PI_SQ else _PI_SQ


@njit(cache=True, nogil=True)
def squared_costs(at, br, lo, off, cnt, c):
    """``c[t] = sum_ch (at[ch, lo + t] - br[ch, off + t])**2`` for t < cnt.

    Unsigned indices: with no negative-index wraparound to handle, the loops
    vectorise on the whole arrays, without a slice (and its reference
    counting) per diagonal, which dominates short diagonals. (The sweeps
    compute one and three channels in their recurrence loops instead.)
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

    The one definition of QDTW's orientation term. Of the two chords
    ``|a - b|`` and ``|a + b|`` the shorter one belongs to the hemisphere of
    ``b`` closer to ``a`` (``q`` and ``-q`` are one rotation); its square
    gives the angle (:func:`angle_sq_from_chord`). The chords are
    differences of the components, so a small angle keeps its relative
    precision (``acos`` of a dot product close to 1 would lose half the
    digits); exact 0 for equal or opposite quaternions. Sums run over the
    components in order ``w, x, y, z``; branch-free (a select).

    The inputs are unit quaternions (the validation normalises them to
    ``|q| = 1`` within an ulp); the result then agrees with
    ``(4 * atan(|a - s b| / |a + s b|))**2``, ``s = sign(<a, b>)``, to a few
    ulp.
    """
    u0 = aw - bw
    u1 = ax - bx
    u2 = ay - by
    u3 = az - bz
    v0 = aw + bw
    v1 = ax + bx
    v2 = ay + by
    v3 = az + bz
    minus = u0 * u0 + u1 * u1 + u2 * u2 + u3 * u3
    plus = v0 * v0 + v1 * v1 + v2 * v2 + v3 * v3
    return angle_sq_from_chord(minus if minus <= plus else plus)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def pose_cost(ax, ay, az, aw, ai, aj, ak, bx, by, bz, bw, bi, bj, bk, weight):
    """Local cost of poses ``a`` and ``b`` (QDTW), the one definition.

    ``dx**2 + dy**2 + dz**2`` summed in that order (the operations of
    :func:`squared_costs` on the positional channels), plus ``weight``
    times :func:`pose_angle_sq` of the quaternions ``(w, i, j, k)``.
    """
    dx = ax - bx
    dy = ay - by
    dz = az - bz
    p = dx * dx
    p += dy * dy
    p += dz * dz
    return p + weight * pose_angle_sq(aw, ai, aj, ak, bw, bi, bj, bk)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def cell_cost(x, y, kind, weight):
    """Local cost of samples ``x`` and ``y`` (1-D, ``d`` channels).

    ``POSE``: :func:`pose_cost`; otherwise the squared distance of all
    channels, summed channel by channel: the operations of
    :func:`squared_costs` and :func:`pose_costs`, for one cell.
    """
    if kind == POSE:
        return pose_cost(x[0], x[1], x[2], x[3], x[4], x[5], x[6],
                         y[0], y[1], y[2], y[3], y[4], y[5], y[6], weight)
    c = 0.0
    for ch in range(x.shape[0]):
        diff = x[ch] - y[ch]
        c += diff * diff
    return c


@njit(cache=True, nogil=True, error_model="numpy")
def pose_costs(at, br, lo, cnt, off, weight, c):
    """:func:`pose_cost` of ``cnt`` cells of a diagonal into ``c[:cnt]``.

    The cells are ``at[:, lo:lo + cnt]`` against ``br[:, off:off + cnt]``
    (channel-major layouts, see :func:`skpih._kernels.sweep.lane_layouts`),
    as one loop over the diagonal (slices, so that the loop indexes from 0,
    with no negative-index wraparound to check, and vectorises).
    """
    ax, ay, az = at[0, lo:lo + cnt], at[1, lo:lo + cnt], at[2, lo:lo + cnt]
    aw, ai = at[3, lo:lo + cnt], at[4, lo:lo + cnt]
    aj, ak = at[5, lo:lo + cnt], at[6, lo:lo + cnt]
    bx, by = br[0, off:off + cnt], br[1, off:off + cnt]
    bz, bw = br[2, off:off + cnt], br[3, off:off + cnt]
    bi, bj, bk = br[4, off:off + cnt], br[5, off:off + cnt], br[6, off:off + cnt]
    for t in range(cnt):
        c[t] = pose_cost(ax[t], ay[t], az[t], aw[t], ai[t], aj[t], ak[t],
                         bx[t], by[t], bz[t], bw[t], bi[t], bj[t], bk[t],
                         weight)
