"""The RBF path encoding on validated arrays (private, no validation).

A trajectory ``y(s)`` over a path parameter ``s`` in [0, 1] is approximated
by ``N`` normalised Gaussian kernels with equidistant centres
``c_k = k / (N - 1)`` and variance ``sigma^2 = (0.75 * (c_{k+1} - c_k))^2``
(see :mod:`skpih.rbf` for the public functions and the references).
"""

import threading
import warnings
from functools import lru_cache

import numpy as np
from cachetools import LRUCache, cached
from scipy.linalg import cho_factor, cho_solve

from .._utils.layouts import POSITION, QUATERNION
from .._utils.params import QUATERNION_NORM_EPS
from .._utils.quaternions import UNIT_TOLERANCE, quaternion_norms

_WIDTH = 0.75  # kernel standard deviation as a fraction of the centre spacing
# relative cut-off of the singular values of the "arc_length" least squares:
# on an evenly sampled parameter the basis's condition number stays below 35
# (see grid_solver), so 1e-3 cuts only directions some 30 times worse
# determined than the worst of an even sampling
_RCOND = 1e-3

#: Bytes kept of the least-squares operators of the ``"time"`` fit, one per
#: trajectory length (the least recently used go first). Recorded
#: trajectories and their beginnings have many lengths: ``skpih reproduce``
#: asks for 309 (21 MB), which a cache of 128 operators recomputed 3,368
#: times.
SOLVER_CACHE_BYTES = 64 * 2**20


def _operator_cache():
    return cached(LRUCache(SOLVER_CACHE_BYTES, getsizeof=lambda a: a.nbytes),
                  lock=threading.Lock())


def kernel_matrix(s, n_kernels):
    """Normalised Gaussian kernel matrix of shape (len(s), n_kernels).

    Computed as a softmax over the kernels, so no row underflows to zero
    whatever the number of kernels. Rows sum to one.
    """
    s = np.asarray(s, dtype=np.float64)
    if n_kernels == 1:
        return np.ones((s.shape[0], 1))
    centres = np.linspace(0.0, 1.0, n_kernels)
    sigma = _WIDTH / (n_kernels - 1)
    exponent = -0.5 * ((s[:, None] - centres[None, :]) / sigma) ** 2
    exponent -= exponent.max(axis=1, keepdims=True)
    kernels = np.exp(exponent)
    return kernels / kernels.sum(axis=1, keepdims=True)


@lru_cache(maxsize=32)
def grid_basis(n_kernels, n_points):
    """Read-only basis at ``n_points`` equidistant parameters in [0, 1].

    It is both the decoding basis for ``n_points`` waypoints and the
    encoding basis of a ``n_points``-sample trajectory under ``"time"``.
    """
    basis = kernel_matrix(np.linspace(0.0, 1.0, n_points), n_kernels)
    basis.flags.writeable = False
    return basis


@_operator_cache()
def grid_solver(n_kernels, n_samples):
    """Read-only least-squares operator of the ``"time"`` basis.

    The ``(n_kernels, n_samples)`` matrix ``(B^T B)^-1 B^T`` for
    ``n_samples >= n_kernels``, by Cholesky. The grid basis is well
    conditioned (condition number below 35 for every 2 <= N <= 200 and
    n >= N, measured), so the normal equations lose no accuracy that
    matters, and the weights of every trajectory of a given length cost one
    matrix product. Recorded trajectories have many different lengths (103
    among the 120 corrections of the embedded data set, more with their
    beginnings), hence a cache of :data:`SOLVER_CACHE_BYTES` (an operator of
    25 x 500 doubles takes 100 kB); the basis itself is not kept.
    """
    basis = kernel_matrix(np.linspace(0.0, 1.0, n_samples), n_kernels)
    solver = cho_solve(cho_factor(basis.T @ basis), basis.T)
    solver.flags.writeable = False
    return solver


@_operator_cache()
def underdetermined_solver(n_kernels, n_samples):
    """Read-only ``(n_kernels, n_samples)`` operator of the ``"time"`` fit
    with more kernels than samples.

    The weights :func:`encode` computes there, ``prior + pinv(B) (y - B
    prior)`` with ``prior = P y`` the linear interpolation of the samples at
    the kernel centres, are linear in the samples ``y``: ``(P + pinv(B) (I -
    B P)) y``. One pseudo-inverse per length (``numpy.linalg.pinv``, the
    cut-off of ``lstsq(rcond=None)``), then one matrix product per
    trajectory, as fast as the overdetermined case.
    """
    s = np.linspace(0.0, 1.0, n_samples)
    centres = np.linspace(0.0, 1.0, n_kernels)
    basis = grid_basis(n_kernels, n_samples)
    eye = np.eye(n_samples)
    interpolation = np.stack([np.interp(centres, s, eye[:, j])
                              for j in range(n_samples)], axis=1)
    rtol = np.finfo(np.float64).eps * max(basis.shape)  # lstsq(rcond=None)
    solver = interpolation + np.linalg.pinv(basis, rcond=rtol) @ (
        eye - basis @ interpolation)
    solver.flags.writeable = False
    return solver


def path_parameter(traj, parametrization, layout):
    """Path parameter in [0, 1] of each sample of an internal trajectory.

    ``"time"``: ``i / (n - 1)``. ``"arc_length"``: normalised cumulative
    Euclidean length of the position channels (pose, position) or of all
    channels (generic); a motionless trajectory falls back to ``"time"``
    with a ``UserWarning``. A single sample has parameter 0.
    """
    n = traj.shape[0]
    if n == 1:
        return np.zeros(1)
    if parametrization == "arc_length":
        channels = traj[:, POSITION] if layout in ("pose", "position") else traj
        steps = np.linalg.norm(np.diff(channels, axis=0), axis=1)
        length = np.concatenate(([0.0], np.cumsum(steps)))
        total = length[-1]
        if np.isfinite(total) and total > 0:
            s = length / total
            s[-1] = 1.0
            return s
        warnings.warn(
            "The trajectory has zero (or non-finite) arc length: its "
            "arc-length parameter is undefined, the time parameter is used "
            "instead.",
            UserWarning,
            stacklevel=3,
        )
    return np.linspace(0.0, 1.0, n)


def encode(traj, n_kernels, parametrization, layout):
    """RBF weights (n_kernels, d) of an internal trajectory.

    Least squares: a cached operator for ``"time"`` (one for at least as
    many samples as kernels, :func:`underdetermined_solver` for fewer),
    :func:`numpy.linalg.lstsq` for ``"arc_length"``. When the
    samples do not determine all weights (fewer distinct parameters than
    kernels), the minimum-norm correction of the weights interpolating the
    samples linearly at the kernel centres is taken, so unconstrained
    kernels follow the data instead of falling to 0.
    A single sample gives constant weights (a constant path).
    """
    n = traj.shape[0]
    if n == 1:
        return np.repeat(traj, n_kernels, axis=0)
    if parametrization == "time":
        if n >= n_kernels:  # full column rank: the plain least-squares fit
            return grid_solver(n_kernels, n) @ traj
        # more kernels than samples: the same fit, a cached linear operator
        return underdetermined_solver(n_kernels, n) @ traj
    else:
        s = path_parameter(traj, parametrization, layout)
        basis = kernel_matrix(s, n_kernels)
    centres = np.linspace(0.0, 1.0, n_kernels)
    prior = np.stack(
        [np.interp(centres, s, traj[:, j]) for j in range(traj.shape[1])], axis=1
    )
    # directions the samples barely determine (kernels in a gap of the path
    # parameter, such as a fast stretch of a DBA barycenter under
    # "arc_length") keep the prior: a relative cut-off of the singular
    # values, where lstsq's default (eps * n) let condition numbers of 1e11
    # through and weights of 1e7 m out (a DBA barycenter of the adverse
    # preset)
    weights = prior + np.linalg.lstsq(basis, traj - basis @ prior,
                                      rcond=_RCOND)[0]
    return weights


def decode(weights, n_waypoints, layout):
    """Trajectory (n_waypoints, d) of internal RBF weights.

    Quaternion rows of a pose are renormalised to unit length.
    """
    traj = grid_basis(weights.shape[0], n_waypoints) @ weights
    if layout == "pose":
        norms = np.linalg.norm(traj[:, QUATERNION], axis=1)
        bad = np.flatnonzero(norms < QUATERNION_NORM_EPS)
        if bad.size:
            raise ValueError(
                f"The weights decode to a zero-norm quaternion at waypoint "
                f"{int(bad[0])}: they do not encode an orientation there."
            )
        traj[:, QUATERNION] /= norms[:, None]
    return traj


def resample(traj, n_kernels, n_waypoints, parametrization, layout):
    """Encode then decode an internal trajectory: (n_waypoints, d)."""
    return decode(
        encode(traj, n_kernels, parametrization, layout), n_waypoints, layout
    )


def unit_quaternion_weights(W):
    """Stacked pose weights ``(n, n_kernels, 7)`` with every quaternion
    weight divided by its norm (the converter's rule: norms within rounding
    of 1 are left alone, so converted weights pass unchanged); the angle of
    Eq. 2 is that of unit quaternions."""
    q = W[..., QUATERNION].reshape(-1, 4)
    norms = quaternion_norms(q)
    if np.all(np.abs(norms - 1.0) <= UNIT_TOLERANCE):
        return W
    norms[np.abs(norms - 1.0) <= UNIT_TOLERANCE] = 1.0
    out = np.array(W, dtype=np.float64, copy=True)
    out[..., QUATERNION] = (q / norms[:, None]).reshape(W[..., QUATERNION].shape)
    return out


def weight_cdist(A, B, orientation_weight, layout, block_elements=2**22):
    """Distances ``(len(A), len(B))`` between stacked internal RBF weights
    ``(n, n_kernels, d)``: Eq. 1 + ``orientation_weight`` * Eq. 2 for poses
    (the angles of the quaternion weights normalised first,
    :func:`unit_quaternion_weights`), Eq. 1 for positions, the Euclidean
    distance of the weights otherwise (see :mod:`skpih.metrics.rbf_weight`).
    In blocks of rows whose temporaries hold about ``block_elements``
    numbers."""
    from .quaternion import angle

    if layout == "pose":
        A, B = unit_quaternion_weights(A), unit_quaternion_weights(B)
    out = np.empty((A.shape[0], B.shape[0]))
    block = max(1, block_elements // max(1, B[0].size * B.shape[0]))
    for start in range(0, A.shape[0], block):
        a, b = A[start:start + block, None], B[None]
        if layout == "generic":
            out[start:start + block] = np.sqrt(np.sum((a - b) ** 2,
                                                      axis=(-2, -1)))
            continue
        position = np.sqrt(np.sum((a[..., POSITION] - b[..., POSITION]) ** 2,
                                  axis=(-2, -1)))
        if layout == "pose":
            theta = angle(a[..., QUATERNION], b[..., QUATERNION])
            position = position + orientation_weight * np.sqrt(
                np.sum(theta ** 2, axis=-1))
        out[start:start + block] = position
    return out
