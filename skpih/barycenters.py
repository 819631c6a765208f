"""Average trajectories: arithmetic mean after RBF resampling, and DBA.

The paper (section 2.2) represents an error type by the average of its
correction trajectories, computed in one of two ways:

* :func:`mean_trajectory` - every trajectory is RBF-resampled to the same
  number of waypoints, positions are averaged arithmetically per waypoint and
  quaternions by Markley's method;
* :func:`dba` - DTW barycenter averaging (Petitjean et al., 2011) of the raw
  trajectories, normalised afterwards to the same waypoints by RBF.

Both return the average as ``(n_waypoints, n_channels)``, poses with their
quaternions in the user's ``quaternion_order``. ``n_kernels=None`` with
``n_waypoints=None`` turns the RBF resampling off: DBA then returns its
barycenter at the length of the initial barycenter (as tslearn does), the
mean averages trajectories of one length sample by sample. The sign of a quaternion
average is canonical (see :func:`mean_trajectory`), so flipping the sign of
an input's quaternions leaves the result unchanged.
"""

from numbers import Integral

import numpy as np

from ._core.averaging import AveragingSpec, check_equal_lengths
from ._core.averaging import dba as _dba_internal
from ._core.averaging import mean_trajectory as _mean_internal
from ._utils.params import (
    BOOLEAN,
    CHANNELS,
    NON_NEGATIVE_REAL,
    OPTIONAL_RESAMPLING,
    ORIENTATION,
    ORIENTATIONS,
    POSITIVE_INT,
    RANDOM_STATE,
    Interval,
    StrOptions,
    check_band,
    check_resampling,
    validate_params,
)
from ._utils.threads import one_blas_thread
from ._utils.validation import (
    check_trajectories,
    check_trajectory,
    to_user_order,
)

__all__ = ["mean_trajectory", "dba", "ORIENTATIONS"]

_RESAMPLING_CONSTRAINTS = {**OPTIONAL_RESAMPLING, **CHANNELS}


# ---------------------------------------------------------------------------
# arithmetic mean
# ---------------------------------------------------------------------------


def _to_user(barycenter, layout, quaternion_order):
    if layout == "pose":
        return to_user_order(barycenter, quaternion_order)
    return barycenter


@validate_params(
    {"X": "no_validation", **_RESAMPLING_CONSTRAINTS},
    prefer_skip_nested_validation=True,
)
@one_blas_thread
def mean_trajectory(
    X,
    n_kernels=25,
    n_waypoints=150,
    parametrization="time",
    layout="auto",
    quaternion_order="wxyz",
):
    """Average trajectories by the arithmetic mean of their RBF resamplings.

    The paper's first averaging approach: each trajectory is encoded with
    ``n_kernels`` RBF kernels and decoded at ``n_waypoints`` equidistant
    path parameters; positions (and generic channels) are averaged
    arithmetically per waypoint, quaternions by Markley's method per
    waypoint.

    Parameters
    ----------
    X : list of array-like of shape (n_samples_i, n_channels), or array-like \
            of shape (n_trajectories, n_samples, n_channels) or \
            (n_trajectories, n_samples)
        The trajectories, of any lengths (3-D and 2-D arrays may be padded
        at the end with NaN).
    n_kernels : int or None, default=25
        Number of RBF kernels of the resampling (the paper uses 25). ``None``
        (with ``n_waypoints=None``): no resampling, the trajectories must
        have one length and are averaged sample by sample.
    n_waypoints : int or None, default=150
        Number of waypoints of the result (the paper uses 150); ``None``
        with ``n_kernels=None``.
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the RBF encoding, see :func:`skpih.rbf.rbf_encode`.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 3 channels as a position and 7 as a
        pose (position and unit quaternion) if channels 3 to 6 are unit
        quaternions at every sample (see :ref:`data_model`).
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of poses, in ``X`` and in the
        result.

    Returns
    -------
    mean : ndarray of shape (n_waypoints, n_channels)
        The average trajectory (``n_waypoints`` is the trajectories' length
        without resampling). For poses, the quaternions are unit,
        sign-continuous, and the first non-zero component of the first one
        (in scalar-first order) is positive, whatever the signs of the
        input quaternions.

    See Also
    --------
    dba : DTW barycenter averaging, robust to timing differences.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 1.0, 100)[:, None]
    >>> X = [np.hstack([t, t, t]), np.hstack([t, 2 * t, 3 * t])]
    >>> mean = mean_trajectory(X, n_waypoints=5)
    >>> mean.shape
    (5, 3)
    >>> np.round(mean[-1], 2)
    array([1. , 1.5, 2. ])
    """
    check_resampling(n_kernels, n_waypoints)
    trajectories, layout = check_trajectories(
        X, layout=layout, quaternion_order=quaternion_order
    )
    if n_kernels is None:
        check_equal_lengths(trajectories, "mean_trajectory", name="X")
    mean = _mean_internal(trajectories, layout, n_kernels, n_waypoints,
                          parametrization)
    return _to_user(mean, layout, quaternion_order)


# ---------------------------------------------------------------------------
# DBA
# ---------------------------------------------------------------------------


def _check_init_array(init, layout, quaternion_order, n_channels):
    barycenter, _ = check_trajectory(init, layout="generic", name="init")
    if barycenter.shape[1] != n_channels:
        raise ValueError(
            f"init has {barycenter.shape[1]} channels, X has {n_channels}: "
            "an initial barycenter needs the channels of the data."
        )
    return check_trajectory(
        init, layout=layout, quaternion_order=quaternion_order, name="init"
    )[0]


@validate_params(
    {
        "X": "no_validation",
        "max_iter": POSITIVE_INT,
        "tol": NON_NEGATIVE_REAL,
        "init": [StrOptions({"medoid", "random"}),
                 Interval(Integral, None, None, closed="neither"),
                 "array-like"],
        "window": "no_validation",
        "radius": "no_validation",
        "orientation": ORIENTATION,
        "orientation_weight": NON_NEGATIVE_REAL,
        "return_cost": BOOLEAN,
        "random_state": RANDOM_STATE,
        **_RESAMPLING_CONSTRAINTS,
    },
    prefer_skip_nested_validation=True,
)
@one_blas_thread
def dba(
    X,
    max_iter=30,
    tol=1e-5,
    init="medoid",
    window=None,
    orientation="markley",
    n_kernels=25,
    n_waypoints=150,
    parametrization="time",
    orientation_weight=1.0,
    layout="auto",
    quaternion_order="wxyz",
    return_cost=False,
    random_state=None,
    *,
    radius=None,
):
    """DTW barycenter averaging (DBA) of trajectories.

    Petitjean et al. (2011): starting from an initial barycenter, every
    trajectory is aligned to it by DTW and each barycenter sample is replaced
    by the mean of the samples aligned to it; this never increases the sum
    of squared DTW distances, and is repeated until that cost stops
    decreasing. The result, as long as the initial barycenter, is then
    normalised to ``n_waypoints`` waypoints by RBF resampling (the paper's
    section 2.2), or, with ``n_kernels=None`` and ``n_waypoints=None``,
    returned at that length (as tslearn's
    ``dtw_barycenter_averaging``).

    Parameters
    ----------
    X : list of array-like of shape (n_samples_i, n_channels), or array-like \
            of shape (n_trajectories, n_samples, n_channels) or \
            (n_trajectories, n_samples)
        The trajectories, of any lengths (3-D and 2-D arrays may be padded
        at the end with NaN).
    max_iter : int, default=30
        Maximum number of barycenter updates.
    tol : float, default=1e-5
        Stop when the relative decrease of the cost (sum of squared DTW
        distances) over one update is below ``tol``. With ``0``, all
        ``max_iter`` updates are done unless one is rejected (see
        ``costs``) or the cost reaches 0.
    init : {"medoid", "random"}, int or array-like, default="medoid"
        Initial barycenter: ``"medoid"`` is the trajectory with the smallest
        sum of squared DTW distances to the others (under the alignment
        used, see ``orientation``); ``"random"`` a trajectory drawn with
        ``random_state``; an int the trajectory of that index; an array an
        initial barycenter of any length, with the channels of ``X`` (for
        poses with ``orientation="markley"`` only its positions are used).
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band of the alignments as a fraction of the longer
        series (``None``: no band).
    orientation : {"markley", "qdtw"}, default="markley"
        How poses are averaged. ``"markley"`` (the paper): the positions are
        averaged by DBA, the quaternions are the Markley mean of the
        RBF-resampled quaternions (as in :func:`mean_trajectory`), the two
        joined at the end. ``"qdtw"`` (the paper's proposed improvement): DBA
        over the whole pose with QDTW alignments (local cost
        ``||dp||^2 + orientation_weight * theta^2``), aligned positions
        averaged arithmetically and aligned quaternions by Markley's method.
        Generic and position data are averaged by DBA over all channels;
        ``"qdtw"`` needs poses.
    n_kernels : int or None, default=25
        Number of RBF kernels of the final normalisation. ``None`` (with
        ``n_waypoints=None``): no normalisation, the barycenter keeps the
        length of the initial one; poses with ``orientation="markley"``
        then get, at each barycenter sample, the Markley mean of the
        quaternions that the positions' final alignment maps to it.
    n_waypoints : int or None, default=150
        Number of waypoints of the result; ``None`` with ``n_kernels=None``.
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the RBF normalisation, see
        :func:`skpih.rbf.rbf_encode`.
    orientation_weight : float, default=1.0
        Weight of the squared geodesic angle in the QDTW local cost (only
        used with ``orientation="qdtw"``).
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 3 channels as a position and 7 as a
        pose if channels 3 to 6 are unit quaternions at every sample (see
        :ref:`data_model`).
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of poses, in ``X``, in an
        ``init`` array and in the result.
    return_cost : bool, default=False
        Also return the cost of each iteration.
    random_state : int, RandomState instance or None, default=None
        Seed of ``init="random"``.
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.

    Returns
    -------
    barycenter : ndarray of shape (n_waypoints, n_channels)
        The average trajectory (without resampling: as long as the initial
        barycenter); pose quaternions are unit, sign-continuous and
        canonically signed as in :func:`mean_trajectory`.
    costs : list of float
        Only with ``return_cost=True``: the sum of squared DTW (QDTW)
        distances of the trajectories to the barycenter before RBF
        normalisation; ``costs[0]`` for the initial barycenter, then one per
        accepted update, the last one for the returned barycenter. An update
        that would increase the cost is rejected and ends the iterations:
        exact DBA never increases it (up to rounding), but with
        ``orientation="qdtw"`` the Markley mean is not the exact minimiser
        of the squared angles, so it can.

    See Also
    --------
    mean_trajectory : the arithmetic mean after RBF resampling.

    References
    ----------
    F. Petitjean, A. Ketterlin and P. Gancarski, "A global averaging method
    for dynamic time warping, with applications to clustering", Pattern
    Recognition 44(3), 678-693, 2011.

    Examples
    --------
    Two copies of a bump at different times: DBA keeps one full bump, the
    arithmetic mean smears it into two half-height ones.

    >>> import numpy as np
    >>> t = np.linspace(0.0, 1.0, 200)
    >>> X = [np.exp(-((t - c) / 0.05) ** 2) for c in (0.35, 0.65)]
    >>> barycenter, costs = dba(X, n_kernels=50, n_waypoints=100,
    ...                         return_cost=True)
    >>> barycenter.shape
    (100, 1)
    >>> round(float(barycenter.max()), 1), round(float(mean_trajectory(
    ...     X, n_kernels=50, n_waypoints=100).max()), 1)
    (1.0, 0.5)
    >>> bool(costs[-1] < costs[0])
    True
    """
    check_resampling(n_kernels, n_waypoints)
    trajectories, layout = check_trajectories(
        X, layout=layout, quaternion_order=quaternion_order
    )
    if isinstance(init, (bool, np.bool_)):
        raise TypeError("init must be 'medoid', 'random', an int or an array, "
                        "got a bool.")
    window = check_band(window, radius)
    spec = AveragingSpec(
        averaging="dba", max_iter=max_iter, tol=tol, window=window,
        orientation=orientation, n_kernels=n_kernels, n_waypoints=n_waypoints,
        parametrization=parametrization, orientation_weight=orientation_weight,
    )
    if not isinstance(init, (str, Integral)):
        init = _check_init_array(init, layout, quaternion_order,
                                 trajectories[0].shape[1])
    run = _dba_internal(trajectories, layout, spec, init, random_state)
    barycenter, costs = run.result, run.costs
    barycenter = _to_user(barycenter, layout, quaternion_order)
    return (barycenter, costs) if return_cost else barycenter
