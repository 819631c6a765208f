"""Unit quaternions: products, geodesic angle, hemispheres and the Markley mean.

Every function takes quaternions **scalar first** ``(w, x, y, z)`` in the
last axis (size 4) and broadcasts over the leading axes like a NumPy ufunc.
:func:`from_scipy_order` and :func:`to_scipy_order` convert from and to the
scalar-last order of :class:`scipy.spatial.transform.Rotation`.

A unit quaternion and its negative describe the same rotation, so
:func:`angle` and :func:`markley_mean` are invariant to the sign of their
inputs.
"""

import numpy as np

from ._core import quaternion as _q
from ._utils.params import QUATERNION_NORM_EPS
from ._utils.validation import as_float_array, check_quaternions

__all__ = [
    "multiply",
    "conjugate",
    "inverse",
    "angle",
    "align_hemisphere",
    "make_continuous",
    "markley_mean",
    "from_scipy_order",
    "to_scipy_order",
]

def multiply(p, q):
    """Hamilton product ``p * q`` of quaternions.

    Parameters
    ----------
    p, q : array-like of shape (..., 4)
        Quaternions, scalar first; the leading axes broadcast.

    Returns
    -------
    pq : ndarray of shape (..., 4)
        The product; for unit quaternions, the rotation ``q`` followed by
        ``p`` (as ``Rotation(p) * Rotation(q)`` in scipy).

    Examples
    --------
    >>> import numpy as np
    >>> i, j = np.array([0.0, 1, 0, 0]), np.array([0.0, 0, 1, 0])
    >>> multiply(i, j)  # i * j = k
    array([0., 0., 0., 1.])
    """
    p = check_quaternions(p, "p")
    q = check_quaternions(q, "q")
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=-1,
    )


def conjugate(q):
    """Conjugate ``(w, -x, -y, -z)`` of quaternions.

    Parameters
    ----------
    q : array-like of shape (..., 4)
        Quaternions, scalar first.

    Returns
    -------
    q_conj : ndarray of shape (..., 4)

    Examples
    --------
    >>> conjugate([1.0, 2.0, 3.0, 4.0])
    array([ 1., -2., -3., -4.])
    """
    q = check_quaternions(q, "q")
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def inverse(q):
    """Multiplicative inverse ``conj(q) / |q|^2`` of quaternions.

    Parameters
    ----------
    q : array-like of shape (..., 4)
        Non-zero quaternions, scalar first.

    Returns
    -------
    q_inv : ndarray of shape (..., 4)
        For unit quaternions, the inverse rotation.

    Raises
    ------
    ValueError
        If a quaternion has zero norm.

    Examples
    --------
    >>> inverse([1.0, 1.0, 1.0, 1.0])
    array([ 0.25, -0.25, -0.25, -0.25])
    """
    q = check_quaternions(q, "q")
    norms = _q.norms_of(q)
    if (norms < QUATERNION_NORM_EPS).any():
        raise ValueError("q contains a zero-norm quaternion, it has no inverse.")
    # conj(q) / |q|^2 as (conj(q) / |q|) / |q|: no overflow for huge |q|
    return q * np.array([1.0, -1.0, -1.0, -1.0]) / norms / norms


def angle(p, q):
    """Geodesic angle (radians) between the rotations of quaternions.

    The angle of the relative rotation ``conj(p) * q``, that is
    ``2 * acos(min(1, |<p, q>|))`` for unit quaternions, computed in a
    numerically stable form (see Notes). The inputs are normalised first.

    Parameters
    ----------
    p, q : array-like of shape (..., 4)
        Non-zero quaternions, scalar first; the leading axes broadcast.

    Returns
    -------
    theta : ndarray of shape (...) or float
        Angles in [0, pi]; invariant to the sign of ``p`` and ``q``; exactly
        0 for identical inputs.

    Raises
    ------
    ValueError
        If a quaternion has zero norm.

    Notes
    -----
    With ``q'`` the sign of ``q`` in the hemisphere of ``p``, the rotation
    angle is ``4 * atan2(|p - q'|, |p + q'|)``: four times half the angle
    between the 4-vectors. Unlike ``acos`` of a dot product, this keeps full
    precision for tiny angles.

    Examples
    --------
    >>> import numpy as np
    >>> identity = [1.0, 0.0, 0.0, 0.0]
    >>> half_turn_x = [0.0, 1.0, 0.0, 0.0]
    >>> round(float(angle(identity, half_turn_x)), 6), round(float(np.pi), 6)
    (3.141593, 3.141593)
    >>> float(angle(half_turn_x, [-0.0, -1.0, -0.0, -0.0]))
    0.0
    """
    p = _q.unit(check_quaternions(p, "p"), "p")
    q = _q.unit(check_quaternions(q, "q"), "q")
    theta = _q.angle(p, q)
    return float(theta) if theta.ndim == 0 else theta


def align_hemisphere(q, reference):
    """Flip the sign of quaternions so that ``<q, reference> >= 0``.

    Parameters
    ----------
    q : array-like of shape (..., 4)
        Quaternions, scalar first.
    reference : array-like of shape (..., 4)
        Reference quaternions, broadcast against ``q``.

    Returns
    -------
    q_aligned : ndarray of shape of ``q`` broadcast with ``reference``
        ``q`` or ``-q``, whichever has a non-negative dot product with the
        reference (same rotations, same norms).

    Examples
    --------
    >>> align_hemisphere([[-0.5, -0.5, 0.5, 0.5], [0.5, 0.5, -0.5, 0.5]],
    ...                  [1.0, 0.0, 0.0, 0.0])
    array([[ 0.5,  0.5, -0.5, -0.5],
           [ 0.5,  0.5, -0.5,  0.5]])
    """
    q = check_quaternions(q, "q")
    reference = check_quaternions(reference, "reference")
    dots = np.einsum("...i,...i->...", q, reference)[..., None]
    return np.where(dots < 0, -q, q)


def make_continuous(q, axis=-2):
    """Flip quaternion signs so that consecutive quaternions agree in sign.

    The first quaternion of each sequence keeps its sign; each following one
    is flipped when its dot product with its (already processed) predecessor
    is negative.

    Parameters
    ----------
    q : array-like of shape (..., n, ..., 4)
        Sequences of quaternions, scalar first.
    axis : int, default=-2
        The sequence axis (not the last axis, which holds the components).

    Returns
    -------
    q_continuous : ndarray of the shape of ``q``
        Same rotations; the dot product of consecutive quaternions along
        ``axis`` is non-negative.

    Examples
    --------
    >>> make_continuous([[0.5, 0.5, 0.5, 0.5], [-0.5, -0.5, -0.5, 0.5]])
    array([[ 0.5,  0.5,  0.5,  0.5],
           [ 0.5,  0.5,  0.5, -0.5]])
    """
    q = check_quaternions(q, "q")
    if q.ndim < 2:
        raise ValueError(
            f"q must have a sequence axis and a component axis, got shape "
            f"{q.shape}."
        )
    if not isinstance(axis, (int, np.integer)) or isinstance(axis, bool):
        raise TypeError(f"axis must be an int, got {type(axis).__name__}.")
    if not -q.ndim <= axis < q.ndim or axis % q.ndim == q.ndim - 1:
        raise ValueError(
            f"axis must index a sequence axis of q (ndim {q.ndim}, the last "
            f"axis holds the components), got {axis}."
        )
    return _q.make_continuous(q, axis)


def markley_mean(q, weights=None):
    """Weighted average of rotations by Markley's method.

    The mean of unit quaternions ``q_i`` with weights ``w_i`` is the unit
    eigenvector of the largest eigenvalue of ``M = sum_i w_i q_i q_i^T``
    (Markley et al., 2007). It is invariant to the sign of every ``q_i`` and
    equals the chordal L2 mean of :meth:`scipy.spatial.transform.Rotation.mean`.

    Parameters
    ----------
    q : array-like of shape (..., n, 4)
        Sets of ``n`` non-zero quaternions, scalar first, averaged over axis
        -2; the leading axes are independent sets (all solved in one
        :func:`numpy.linalg.eigh` call). Inputs are normalised first.
    weights : array-like of shape (n,) or (..., n), default=None
        Non-negative weights, broadcast against ``q.shape[:-1]``; each set
        needs a positive weight. ``None`` weighs all quaternions equally.

    Returns
    -------
    mean : ndarray of shape (..., 4)
        Unit quaternions. The sign is that of the hemisphere of the first
        quaternion of each set with a positive weight (non-negative dot
        product with it).

    Raises
    ------
    ValueError
        If a quaternion has zero norm or the weights are negative, not
        finite, of the wrong shape or all zero in a set.

    Examples
    --------
    >>> import numpy as np
    >>> c, s = np.cos(np.pi / 8), np.sin(np.pi / 8)
    >>> q = [[1.0, 0.0, 0.0, 0.0], [c, 0.0, 0.0, s]]  # 0 and 45 deg about z
    >>> mean = markley_mean(q)
    >>> round(float(np.degrees(angle(mean, [1.0, 0.0, 0.0, 0.0]))), 6)
    22.5
    >>> np.round(markley_mean([[1.0, 0, 0, 0], [-1.0, 0, 0, 0]]), 6)
    array([1., 0., 0., 0.])
    """
    q = check_quaternions(q, "q")
    if q.ndim < 2:
        raise ValueError(
            f"q must have shape (..., n, 4), got shape {q.shape}."
        )
    if q.shape[-2] == 0:
        raise ValueError("q holds no quaternion to average.")
    q = _q.unit(q, "q")
    if weights is not None:
        weights = as_float_array(weights, "weights")
        try:
            weights = np.broadcast_to(weights, q.shape[:-1])
        except ValueError:
            raise ValueError(
                f"weights of shape {weights.shape} do not broadcast to "
                f"{q.shape[:-1]} (q without its component axis)."
            ) from None
        if not np.isfinite(weights).all() or (weights < 0).any():
            raise ValueError("weights must be finite and non-negative.")
        if not (weights > 0).any(axis=-1).all():
            raise ValueError("weights are all zero for a set of quaternions.")
    return _q.markley_mean(q, weights)


def from_scipy_order(q):
    """Convert quaternions from scalar last ``(x, y, z, w)`` to scalar first.

    Parameters
    ----------
    q : array-like of shape (..., 4)
        Quaternions in scipy's order ``(x, y, z, w)``.

    Returns
    -------
    q_wxyz : ndarray of shape (..., 4)

    Examples
    --------
    >>> from_scipy_order([1.0, 2.0, 3.0, 4.0])
    array([4., 1., 2., 3.])
    """
    return check_quaternions(q, "q")[..., [3, 0, 1, 2]]


def to_scipy_order(q):
    """Convert quaternions from scalar first to scalar last ``(x, y, z, w)``.

    Parameters
    ----------
    q : array-like of shape (..., 4)
        Quaternions ``(w, x, y, z)``.

    Returns
    -------
    q_xyzw : ndarray of shape (..., 4)
        Quaternions in scipy's order, e.g. for
        :meth:`scipy.spatial.transform.Rotation.from_quat`.

    Examples
    --------
    >>> to_scipy_order([4.0, 1.0, 2.0, 3.0])
    array([1., 2., 3., 4.])
    """
    return check_quaternions(q, "q")[..., [1, 2, 3, 0]]
