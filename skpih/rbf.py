"""Path encoding with normalised Gaussian radial basis functions (RBF).

A trajectory ``y(s)`` over a path parameter ``s`` in [0, 1] is approximated
by ``N`` Gaussian kernels with equidistant centres ``c_k = k / (N - 1)`` and
variance ``sigma^2 = (0.75 * (c_{k+1} - c_k))^2``, normalised so that the
kernel values at any ``s`` sum to one (Zlajpah & Petric, 2020; the authors'
robotblockset):

    y(s) = sum_k w_k exp(-(s - c_k)^2 / (2 sigma^2)) / sum_k exp(...)

The weights ``w`` (one row per kernel, one column per channel) are the
least-squares fit to the samples; decoding evaluates the sum at ``M``
equidistant parameters. Because the weights of any trajectory live on the
same kernels, they are comparable across trajectories of different lengths.

Poses are encoded as 7 ordinary channels (their quaternions are
sign-continuous after validation) and the quaternion rows of a decoded pose
are renormalised to unit length.
"""

import warnings
from functools import lru_cache
from numbers import Integral

import numpy as np
from scipy.linalg import cho_factor, cho_solve
from sklearn.utils._param_validation import Interval, StrOptions, validate_params

from ._validation import (
    LAYOUTS,
    POSITION,
    QUATERNION,
    QUATERNION_ORDERS,
    check_trajectory,
    resolve_layout,
    to_internal_order,
    to_user_order,
)

__all__ = ["rbf_encode", "rbf_decode", "PARAMETRIZATIONS"]

#: Accepted values of the ``parametrization`` argument.
PARAMETRIZATIONS = ("time", "arc_length")

_WIDTH = 0.75  # kernel standard deviation as a fraction of the centre spacing
_QUAT_NORM_EPS = 1e-12


def _basis(s, n_kernels):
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
def _grid_basis(n_kernels, n_points):
    """Read-only basis at ``n_points`` equidistant parameters in [0, 1].

    It is both the decoding basis for ``n_points`` waypoints and the
    encoding basis of a ``n_points``-sample trajectory under ``"time"``.
    """
    basis = _basis(np.linspace(0.0, 1.0, n_points), n_kernels)
    basis.flags.writeable = False
    return basis


@lru_cache(maxsize=128)
def _grid_solver(n_kernels, n_samples):
    """Read-only least-squares operator of the ``"time"`` basis.

    The ``(n_kernels, n_samples)`` matrix ``(B^T B)^-1 B^T`` for
    ``n_samples >= n_kernels``, by Cholesky. The grid basis is well
    conditioned (condition number below 35 for every 2 <= N <= 200 and
    n >= N, measured), so the normal equations lose no accuracy that
    matters, and the weights of every trajectory of a given length cost one
    matrix product. Recorded trajectories have many different lengths (103
    among the 120 corrections of the embedded data set), hence room for
    128 operators (25 x 500 doubles each: 100 kB); the basis itself is not
    kept.
    """
    basis = _basis(np.linspace(0.0, 1.0, n_samples), n_kernels)
    solver = cho_solve(cho_factor(basis.T @ basis), basis.T)
    solver.flags.writeable = False
    return solver


def _path_parameter(traj, parametrization, layout):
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


def _encode(traj, n_kernels, parametrization, layout):
    """RBF weights (n_kernels, d) of an internal trajectory (no validation).

    Least squares: a cached operator for ``"time"`` with at least as many
    samples as kernels, :func:`numpy.linalg.lstsq` otherwise. When the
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
            return _grid_solver(n_kernels, n) @ traj
        basis = _grid_basis(n_kernels, n)
        s = np.linspace(0.0, 1.0, n)
    else:
        s = _path_parameter(traj, parametrization, layout)
        basis = _basis(s, n_kernels)
    centres = np.linspace(0.0, 1.0, n_kernels)
    prior = np.stack(
        [np.interp(centres, s, traj[:, j]) for j in range(traj.shape[1])], axis=1
    )
    weights = prior + np.linalg.lstsq(basis, traj - basis @ prior, rcond=None)[0]
    return weights


def _decode(weights, n_waypoints, layout):
    """Trajectory (n_waypoints, d) of internal RBF weights (no validation).

    Quaternion rows of a pose are renormalised to unit length.
    """
    traj = _grid_basis(weights.shape[0], n_waypoints) @ weights
    if layout == "pose":
        norms = np.linalg.norm(traj[:, QUATERNION], axis=1)
        bad = np.flatnonzero(norms < _QUAT_NORM_EPS)
        if bad.size:
            raise ValueError(
                f"The weights decode to a zero-norm quaternion at waypoint "
                f"{int(bad[0])}: they do not encode an orientation there."
            )
        traj[:, QUATERNION] /= norms[:, None]
    return traj


def _resample(traj, n_kernels, n_waypoints, parametrization, layout):
    """Encode then decode an internal trajectory: (n_waypoints, d)."""
    return _decode(
        _encode(traj, n_kernels, parametrization, layout), n_waypoints, layout
    )


@validate_params(
    {
        "trajectory": "no_validation",
        "n_kernels": [Interval(Integral, 1, None, closed="left")],
        "parametrization": [StrOptions(set(PARAMETRIZATIONS))],
        "layout": [StrOptions(set(LAYOUTS))],
        "quaternion_order": [StrOptions(set(QUATERNION_ORDERS))],
    },
    prefer_skip_nested_validation=True,
)
def rbf_encode(
    trajectory,
    n_kernels=25,
    parametrization="time",
    layout="auto",
    quaternion_order="wxyz",
):
    """Encode a trajectory as the weights of normalised Gaussian kernels.

    Parameters
    ----------
    trajectory : array-like of shape (n_samples, n_channels) or (n_samples,)
        The trajectory; trailing rows of NaN are stripped as padding.
    n_kernels : int, default=25
        Number of kernels ``N``, centred at ``k / (N - 1)``; the paper uses
        25. More kernels than samples is allowed (see Notes).
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of sample ``i``: ``"time"`` is ``i / (n - 1)`` (the
        paper's choice; dwelling at the start and end then takes up kernels);
        ``"arc_length"`` is the normalised cumulative path length of the
        position channels (pose, position) or of all channels (generic). A
        motionless trajectory has no arc length: ``"time"`` is used and a
        ``UserWarning`` is issued.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 7 channels as a pose and 3 as a
        position.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of a pose, in the input and in
        the returned weights.

    Returns
    -------
    weights : ndarray of shape (n_kernels, n_channels)
        Least-squares weights, one row per kernel. For a pose, columns 3 to
        6 are the (not normalised) quaternion weights in
        ``quaternion_order``.

    Notes
    -----
    With ``N`` equal to the number of samples and ``"time"``, the kernels sit
    on the samples and decoding with ``n_waypoints = n_samples`` reproduces
    them. When the samples do not determine every weight (fewer samples, or
    fewer distinct arc-length parameters, than kernels), the weights are the
    exact fit closest to a linear interpolation of the samples at the kernel
    centres. A single sample encodes a constant path.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 1.0, 200)
    >>> line = np.column_stack([t, 2 * t, np.zeros_like(t)])
    >>> w = rbf_encode(line, n_kernels=10)
    >>> w.shape
    (10, 3)
    >>> back = rbf_decode(w, n_waypoints=200)
    >>> bool(np.abs(back - line).max() < 1e-2)
    True
    """
    traj, layout = check_trajectory(
        trajectory, layout=layout, quaternion_order=quaternion_order,
        name="trajectory",
    )
    weights = _encode(traj, n_kernels, parametrization, layout)
    if layout == "pose":
        weights = to_user_order(weights, quaternion_order)
    return weights


@validate_params(
    {
        "weights": "no_validation",
        "n_waypoints": [Interval(Integral, 1, None, closed="left")],
        "layout": [StrOptions(set(LAYOUTS))],
        "quaternion_order": [StrOptions(set(QUATERNION_ORDERS))],
    },
    prefer_skip_nested_validation=True,
)
def rbf_decode(weights, n_waypoints=150, layout="auto", quaternion_order="wxyz"):
    """Decode RBF weights into a trajectory of equidistant waypoints.

    Parameters
    ----------
    weights : array-like of shape (n_kernels, n_channels)
        Weights from :func:`rbf_encode`; all finite.
    n_waypoints : int, default=150
        Number of waypoints ``M``, at the path parameters ``j / (M - 1)``
        (a single waypoint sits at parameter 0).
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 7 channels as a pose.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion weights of a pose and of the returned
        quaternions.

    Returns
    -------
    trajectory : ndarray of shape (n_waypoints, n_channels)
        The decoded path; for a pose, each quaternion is renormalised to
        unit length.

    Raises
    ------
    ValueError
        If the weights are not finite, or a decoded quaternion has zero norm.

    Examples
    --------
    >>> import numpy as np
    >>> rbf_decode(np.ones((5, 2)), n_waypoints=3)
    array([[1., 1.],
           [1., 1.],
           [1., 1.]])
    """
    w, _ = check_trajectory(weights, layout="generic", name="weights")
    if w.shape[0] != np.shape(weights)[0]:
        raise ValueError("weights contains NaN rows; weights must be finite.")
    layout = resolve_layout(w.shape[1], layout)
    if layout == "pose":
        w = to_internal_order(w, quaternion_order)
    traj = _decode(w, n_waypoints, layout)
    if layout == "pose":
        traj = to_user_order(traj, quaternion_order)
    return traj
