"""Path encoding with normalised Gaussian radial basis functions (RBF).

A trajectory ``y(s)`` over a path parameter ``s`` in [0, 1] is approximated
by ``N`` Gaussian kernels with equidistant centres ``c_k = k / (N - 1)`` and
variance ``sigma^2 = (0.75 * (c_{k+1} - c_k))^2``, normalised so that the
kernel values at any ``s`` sum to one (Zlajpah & Petric, 2020, the paper's
[9]; the width and the normalisation, which the paper does not give, are
those of the RBF module of Robot Blockset's public Python version):

    y(s) = sum_k w_k exp(-(s - c_k)^2 / (2 sigma^2)) / sum_k exp(...)

The weights ``w`` (one row per kernel, one column per channel) are the
least-squares fit to the samples; decoding evaluates the sum at ``M``
equidistant parameters. Because the weights of any trajectory live on the
same kernels, they are comparable across trajectories of different lengths.

Poses are encoded as 7 ordinary channels (their quaternions are
sign-continuous after validation) and the quaternion rows of a decoded pose
are renormalised to unit length.
"""

import numpy as np

from ._core.rbf import decode, encode
from ._utils.params import (
    CHANNELS,
    PARAMETRIZATION,
    PARAMETRIZATIONS,
    POSITIVE_INT,
    validate_params,
)
from ._utils.validation import (
    check_trajectory,
    resolve_layout,
    to_internal_order,
    to_user_order,
)

__all__ = ["rbf_encode", "rbf_decode", "PARAMETRIZATIONS"]


@validate_params(
    {
        "trajectory": "no_validation",
        "n_kernels": POSITIVE_INT,
        "parametrization": PARAMETRIZATION,
        **CHANNELS,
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
        Path parameter of sample ``i``: ``"time"`` is ``i / (n - 1)``
        (skpih's reading of the paper's "time-independent path"; dwelling at
        the start and end then takes up kernels);
        ``"arc_length"`` is the normalised cumulative path length of the
        position channels (pose, position) or of all channels (generic). A
        motionless trajectory has no arc length: ``"time"`` is used and a
        ``UserWarning`` is issued.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 3 channels as a position and 7 as a
        pose if channels 3 to 6 are unit quaternions at every sample (see
        :ref:`data_model`).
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
    weights = encode(traj, n_kernels, parametrization, layout)
    if layout == "pose":
        weights = to_user_order(weights, quaternion_order)
    return weights


@validate_params(
    {"weights": "no_validation", "n_waypoints": POSITIVE_INT, **CHANNELS},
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
        Channel layout; ``"auto"`` reads 7 channels as a pose and 3 as a
        position by their count alone (RBF weights of unit quaternions are
        not unit); pass ``"generic"`` for weights of 7 generic channels.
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
    traj = decode(w, n_waypoints, layout)
    if layout == "pose":
        traj = to_user_order(traj, quaternion_order)
    return traj
