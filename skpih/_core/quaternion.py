"""Quaternion arithmetic on validated arrays (private, no validation).

Quaternions are scalar first ``(w, x, y, z)`` in the last axis.
"""

import numpy as np

from .._utils.params import QUATERNION_NORM_EPS
from .._utils.quaternions import quaternion_norms


def norms_of(q):
    """Norms ``(..., 1)`` of quaternions of any finite magnitude, without
    overflow (:func:`skpih._utils.validation.quaternion_norms`)."""
    return quaternion_norms(q.reshape(-1, 4)).reshape(q.shape[:-1] + (1,))


def unit(q, name):
    """Return unit quaternions; raise on a zero-norm quaternion. Norms of
    any finite magnitude are computed without overflow."""
    norms = norms_of(q)
    if (norms < QUATERNION_NORM_EPS).any():
        raise ValueError(f"{name} contains a zero-norm quaternion.")
    return q / norms


def angle(p, q):
    """Geodesic angle between unit quaternions.

    With ``q'`` the sign of ``q`` that lies in the hemisphere of ``p``, the
    4-vectors ``p`` and ``q'`` make an angle ``alpha = 2 * atan2(|p - q'|,
    |p + q'|)`` in [0, pi/2] and the rotation angle is ``2 * alpha``. Computed
    from differences, this is accurate for tiny angles (where ``acos`` of a
    dot product close to 1 is not) and exactly 0 for identical inputs.
    """
    sign = np.where(np.einsum("...i,...i->...", p, q)[..., None] < 0, -1.0, 1.0)
    q = q * sign
    return 4.0 * np.arctan2(
        np.linalg.norm(p - q, axis=-1), np.linalg.norm(p + q, axis=-1)
    )


def make_continuous(q, axis=-2):
    """Sign-continuous copy of ``q`` along ``axis``."""
    q = np.moveaxis(q, axis, -2)
    if q.shape[-2] > 1:
        dots = np.einsum("...i,...i->...", q[..., 1:, :], q[..., :-1, :]) < 0
        parity = np.cumsum(dots, axis=-1) % 2
        flips = np.where(parity, -1.0, 1.0)
        flips = np.concatenate([np.ones(flips.shape[:-1] + (1,)), flips], axis=-1)
        q = q * flips[..., None]
    return np.moveaxis(q, -2, axis)


def canonical_sign(q):
    """Flip a sign-continuous quaternion sequence (n, 4) to a canonical sign.

    The first non-zero component of the first quaternion is made positive:
    a rule that depends on the rotations only, not on the input signs.
    """
    first = q[0, np.flatnonzero(q[0])[0]]
    return -q if first < 0 else q


def markley_mean(q, weights=None):
    """Markley mean over axis -2 of unit quaternions.

    ``q`` has shape (..., n, 4); ``weights`` is None or broadcasts to
    (..., n) with a positive entry in each set. Returns (..., 4) in the
    hemisphere of the first input with a positive weight.
    """
    if weights is None:
        weights = np.ones(q.shape[:-1])
    else:
        weights = np.broadcast_to(weights, q.shape[:-1])
    m = np.einsum("...n,...ni,...nj->...ij", weights, q, q)
    _, vectors = np.linalg.eigh(m)
    mean = vectors[..., :, -1]
    first = np.argmax(weights > 0, axis=-1)
    reference = np.take_along_axis(q, first[..., None, None], axis=-2)[..., 0, :]
    return np.where(
        np.einsum("...i,...i->...", mean, reference)[..., None] < 0, -mean, mean
    )


def mean_orientation(quaternions):
    """Markley mean per waypoint of (n_traj, n_waypoints, 4) unit quaternions.

    One vectorised call over the waypoints; the result (n_waypoints, 4) is
    made sign-continuous and given the canonical sign.
    """
    # normalised first, as the public markley_mean does
    mean = markley_mean(unit(np.swapaxes(quaternions, 0, 1), "q"))
    return canonical_sign(make_continuous(mean))
