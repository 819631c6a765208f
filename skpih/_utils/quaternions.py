"""Unit, sign-continuous quaternion channels (private; for the converter).

:func:`quaternion_norms` computes norms without overflow or underflow;
:func:`normalise_quaternions` normalises the quaternion channels of one
pose trajectory and makes their signs continuous (raising on a zero-norm
quaternion). Used by :mod:`skpih._utils.validation`, the one input
converter, and by the quaternion arithmetic of :mod:`skpih._core`.
"""

import numpy as np

from .layouts import QUATERNION
from .params import QUATERNION_NORM_EPS

#: Rows per block of the quaternion normalisation (bounds its temporaries).
ROWS_PER_BLOCK = 1 << 16
# magnitudes whose squares neither overflow nor underflow in a 4-norm
_DIRECT_NORM_RANGE = (1e-150, 1e150)
UNIT_TOLERANCE = 4 * np.finfo(np.float64).eps


def _row_norms(q):
    """``np.linalg.norm(q, axis=1)`` of 4 columns, bit for bit.

    The same squares summed in the same order (numpy reduces a row of 4 one
    element after the other), but column by column: numpy's reductions
    along a short axis cost far more per row.
    """
    s = q * q
    return np.sqrt(((s[:, 0] + s[:, 1]) + s[:, 2]) + s[:, 3])


def consecutive_dots(q):
    """Dot products of consecutive rows of ``q`` (4 columns), the products
    summed one after the other (as the converter's kernel sums them)."""
    p = q[1:] * q[:-1]
    return ((p[:, 0] + p[:, 1]) + p[:, 2]) + p[:, 3]


def quaternion_norms(q):
    """Euclidean norms of the rows of ``q``, without overflow or underflow.

    Rows whose largest magnitude lies outside ``[1e-150, 1e150]`` are divided
    by it before squaring (so ``1e300 * q`` has the norm ``1e300 * |q|``);
    the others are computed directly, bit-identical to ``np.linalg.norm``.
    """
    a = np.abs(q)
    scale = np.maximum(np.maximum(a[:, 0], a[:, 1]), np.maximum(a[:, 2], a[:, 3]))
    low, high = _DIRECT_NORM_RANGE
    plain = (scale >= low) & (scale <= high)
    if plain.all():
        return _row_norms(q)
    norms = np.zeros(q.shape[0])
    norms[plain] = _row_norms(q[plain])
    scaled = ~plain & (scale > 0)
    if scaled.any():
        s = scale[scaled]
        norms[scaled] = s * _row_norms(q[scaled] / s[:, None])
    return norms


def normalise_quaternions(traj, what):
    """Normalise the quaternion channels of ``traj`` in place and make their
    signs continuous; ``traj`` must be an array the caller owns.

    Works in blocks of rows, so that its temporaries stay small for long
    trajectories; the result does not depend on the block size.
    """
    parity, last = False, None
    for start in range(0, traj.shape[0], ROWS_PER_BLOCK):
        q = traj[start:start + ROWS_PER_BLOCK, QUATERNION]
        norms = quaternion_norms(q)
        bad = np.flatnonzero(norms < QUATERNION_NORM_EPS)
        if bad.size:
            raise ValueError(
                f"{what} has a zero-norm quaternion at sample {start + int(bad[0])}."
            )
        # leave already-unit quaternions bit-identical: conversion is idempotent
        norms[np.abs(norms - 1.0) <= UNIT_TOLERANCE] = 1.0
        q = q / norms[:, None]
        # sign continuity: flip every quaternion whose dot product with its
        # (unflipped) predecessor is negative an odd number of times so far
        negative = consecutive_dots(q) < 0
        if last is not None:
            parity ^= bool(consecutive_dots(np.vstack((last, q[0])))[0] < 0)
        last = q[-1].copy()
        flips = np.concatenate(([parity], parity ^ (np.cumsum(negative) % 2 == 1)))
        parity = bool(flips[-1])
        q[flips] *= -1.0
        traj[start:start + ROWS_PER_BLOCK, QUATERNION] = q
    return traj
