"""Average trajectories: arithmetic mean after RBF resampling, and DBA.

The paper (section 2.2) represents an error type by the average of its
correction trajectories, computed in one of two ways:

* :func:`mean_trajectory` - every trajectory is RBF-resampled to the same
  number of waypoints, positions are averaged arithmetically per waypoint and
  quaternions by Markley's method;
* :func:`dba` - DTW barycenter averaging (Petitjean et al., 2011) of the raw
  trajectories, normalised afterwards to the same waypoints by RBF.

Both return the average as ``(n_waypoints, n_channels)``, poses with their
quaternions in the user's ``quaternion_order``. The sign of a quaternion
average is canonical (see :func:`mean_trajectory`), so flipping the sign of
an input's quaternions leaves the result unchanged.
"""

from numbers import Integral, Real

import numpy as np
from sklearn.utils import check_random_state
from sklearn.utils._param_validation import Interval, StrOptions, validate_params

from ._barycenter_kernels import (
    _align_all,
    _dba_accumulate,
    _qdba_accumulate,
)
from ._validation import (
    LAYOUTS,
    POSITION,
    QUATERNION,
    QUATERNION_ORDERS,
    check_trajectories,
    check_trajectory,
    check_window,
    to_user_order,
)
from .metrics._kernels import _DEPENDENT, _POSE
from .metrics.dtw import _KIND, _accumulated_cdist
from .quaternion import _make_continuous, markley_mean
from .rbf import PARAMETRIZATIONS, _resample

__all__ = ["mean_trajectory", "dba", "ORIENTATIONS"]

#: Accepted values of the ``orientation`` argument of :func:`dba`.
ORIENTATIONS = ("markley", "qdtw")

_RESAMPLING_CONSTRAINTS = {
    "n_kernels": [Interval(Integral, 1, None, closed="left")],
    "n_waypoints": [Interval(Integral, 1, None, closed="left")],
    "parametrization": [StrOptions(set(PARAMETRIZATIONS))],
    "layout": [StrOptions(set(LAYOUTS))],
    "quaternion_order": [StrOptions(set(QUATERNION_ORDERS))],
}


# ---------------------------------------------------------------------------
# arithmetic mean
# ---------------------------------------------------------------------------


def _canonical_sign(q):
    """Flip a sign-continuous quaternion sequence (n, 4) to a canonical sign.

    The first non-zero component of the first quaternion is made positive:
    a rule that depends on the rotations only, not on the input signs.
    """
    first = q[0, np.flatnonzero(q[0])[0]]
    return -q if first < 0 else q


def _mean_orientation(quaternions):
    """Markley mean per waypoint of (n_traj, n_waypoints, 4) unit quaternions.

    One vectorised call over the waypoints; the result (n_waypoints, 4) is
    made sign-continuous and given the canonical sign.
    """
    mean = markley_mean(np.swapaxes(quaternions, 0, 1))
    return _canonical_sign(_make_continuous(mean))


def _mean_trajectory(trajectories, layout, n_kernels, n_waypoints,
                     parametrization):
    """Mean trajectory of validated internal trajectories (internal order)."""
    resampled = np.stack([
        _resample(t, n_kernels, n_waypoints, parametrization, layout)
        for t in trajectories
    ])
    mean = resampled.mean(axis=0)
    if layout == "pose":
        mean[:, QUATERNION] = _mean_orientation(resampled[:, :, QUATERNION])
    return mean


def _to_user(barycenter, layout, quaternion_order):
    if layout == "pose":
        return to_user_order(barycenter, quaternion_order)
    return barycenter


@validate_params(
    {"X": "no_validation", **_RESAMPLING_CONSTRAINTS},
    prefer_skip_nested_validation=True,
)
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
    n_kernels : int, default=25
        Number of RBF kernels of the resampling (the paper uses 25).
    n_waypoints : int, default=150
        Number of waypoints of the result (the paper uses 150).
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the RBF encoding, see :func:`skpih.rbf.rbf_encode`.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 7 channels as a pose (position and
        unit quaternion) and 3 as a position.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of poses, in ``X`` and in the
        result.

    Returns
    -------
    mean : ndarray of shape (n_waypoints, n_channels)
        The average trajectory. For poses, the quaternions are unit,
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
    trajectories, layout = check_trajectories(
        X, layout=layout, quaternion_order=quaternion_order
    )
    mean = _mean_trajectory(trajectories, layout, n_kernels, n_waypoints,
                            parametrization)
    return _to_user(mean, layout, quaternion_order)


# ---------------------------------------------------------------------------
# DBA
# ---------------------------------------------------------------------------


def _converged(previous, cost, tol):
    """Relative decrease of the cost below ``tol`` (or nothing left to fit)."""
    return previous <= 0.0 or previous - cost < tol * previous


class _Aligner:
    """One DBA step: align every trajectory to a barycenter, then update.

    The trajectories are packed once; calling with a barycenter returns the
    total cost (sum of squared DTW distances) and a function computing the
    updated barycenter: the mean of the samples aligned to each barycenter
    sample. The paths of a call bound (and so prune) the next call's
    alignments; the barycenter keeps its length across calls.
    """

    kind = _DEPENDENT

    def __init__(self, trajectories, radii, n_barycenter,
                 orientation_weight=0.0, bounds=None):
        self.data = np.ascontiguousarray(np.concatenate(trajectories))
        self.offsets = np.concatenate(
            ([0], np.cumsum([t.shape[0] for t in trajectories]))
        ).astype(np.int64)
        self.radii = radii
        self.orientation_weight = float(orientation_weight)
        longest = max(t.shape[0] for t in trajectories)
        self.paths = np.empty(
            (len(trajectories), n_barycenter + longest - 1, 2), dtype=np.int64)
        self.n_steps = np.zeros(len(trajectories), dtype=np.int64)
        # bounds of the first alignments (inf: none)
        self.bounds = np.full(len(trajectories), np.inf) if bounds is None \
            else np.array(bounds, dtype=np.float64)

    def _align(self, barycenter):
        costs = np.empty(len(self.n_steps))
        _align_all(barycenter, self.data, self.offsets, self.radii,
                   self.kind, self.orientation_weight, self.paths,
                   self.n_steps, self.bounds, costs)
        return float(costs.sum())

    def __call__(self, barycenter):
        cost = self._align(barycenter)
        sums, counts = _dba_accumulate(barycenter, self.data, self.offsets,
                                       self.paths, self.n_steps)
        return cost, lambda: sums / counts[:, None]


class _PoseAligner(_Aligner):
    """One QDTW DBA step: aligned positions averaged, quaternions by Markley."""

    kind = _POSE

    def __call__(self, barycenter):
        cost = self._align(barycenter)
        sums, quaternions, weights = _qdba_accumulate(
            barycenter.shape[0], self.data, self.offsets, self.paths,
            self.n_steps,
        )

        def update():
            out = np.empty_like(barycenter)
            out[:, POSITION] = sums / weights.sum(axis=1)[:, None]
            out[:, QUATERNION] = markley_mean(quaternions, weights)
            return out

        return cost, update


def _dba_core(trajectories, init, max_iter, tol, radius,
              orientation_weight=None, bounds=None):
    """DBA on raw internal arrays.

    Parameters
    ----------
    trajectories : list of ndarray of shape (n_i, d)
        float64 arrays; for QDTW alignment, poses with internal quaternions.
    init : ndarray of shape (n_b, d)
        Initial barycenter; its length is the length of the result.
    max_iter : int
        Maximum number of barycenter updates.
    tol : float
        Stop when the relative decrease of the cost is below ``tol``.
    radius : int or sequence of int
        Sakoe-Chiba radius (``-1``: none), one for all or one per trajectory.
    orientation_weight : float or None, default=None
        ``None``: squared Euclidean alignment, arithmetic update of all
        channels. A float: QDTW alignment with that weight, positions
        averaged arithmetically and quaternions by Markley's method.
    bounds : array-like of shape (n_trajectories,) or None, default=None
        Upper bounds of the accumulated costs of the first alignments to
        ``init`` (they prune them; any valid bound gives the same result),
        e.g. the costs to the medoid that ``init="medoid"`` computed.

    Returns
    -------
    barycenter : ndarray of shape (n_b, d)
        The last barycenter (quaternions, if any, not sign-continuous).
    costs : list of float
        Sum of squared DTW (or QDTW) distances of the trajectories to the
        barycenter, for the initial one (``costs[0]``) and after each
        accepted update; ``costs[-1]`` is the cost of the returned
        barycenter. An update that would increase the cost is rejected and
        ends the iterations: exact DBA never increases it (up to rounding),
        but with QDTW the Markley mean of the aligned quaternions is not the
        exact minimiser of their squared angles.
    """
    radii = np.array(np.broadcast_to(np.asarray(radius, dtype=np.int64),
                                     (len(trajectories),)))
    barycenter = candidate = np.array(init, dtype=np.float64, order="C",
                                      copy=True)
    if orientation_weight is None:
        step = _Aligner(trajectories, radii, barycenter.shape[0],
                        bounds=bounds)
    else:
        step = _PoseAligner(trajectories, radii, barycenter.shape[0],
                            orientation_weight, bounds)
    costs = []
    for iteration in range(max_iter + 1):
        cost, update = step(candidate)
        if costs and cost > costs[-1]:
            break  # reject an update that increases the cost
        barycenter = candidate
        costs.append(cost)
        if iteration == max_iter or (
            iteration > 0 and _converged(costs[-2], costs[-1], tol)
        ):
            break
        candidate = update()
    return barycenter, costs


def _initial_barycenter(init, channels, window, metric, orientation_weight,
                        random_state):
    """The initial barycenter from ``init`` (not an array).

    Returns ``(barycenter, bounds)``: for the medoid, ``bounds`` are the
    accumulated (squared) costs of every trajectory to it, which bound (and
    so prune) DBA's first alignments; otherwise None.
    """
    n = len(channels)
    bounds = None
    if isinstance(init, str):
        if init == "random":
            index = int(check_random_state(random_state).randint(n))
        elif n == 1:
            index = 0
        else:
            # the kernels' accumulated costs (squared distances) of the
            # validated channels, without the square root of cdist_dtw
            costs = _accumulated_cdist(channels, channels, True, window,
                                       _KIND[metric], float(orientation_weight),
                                       None)
            index = _medoid_index(channels, costs.sum(axis=1))
            bounds = costs[index]
    else:
        index = int(init)
        if not 0 <= index < n:
            raise ValueError(
                f"init={index} is not a trajectory index: X holds {n} "
                f"trajectories (valid indices 0 to {n - 1})."
            )
    return channels[index], bounds


def _medoid_index(trajectories, sums):
    """Index of the medoid, independent of the order of the trajectories.

    Sums equal to rounding (two trajectories always tie) are broken by the
    content of the trajectories: the longest, then the smallest in byte order.
    """
    best = sums.min()
    tied = np.flatnonzero(sums <= best + 1e-12 * max(best, 1e-300))
    return int(min(tied, key=lambda i: (-trajectories[i].shape[0],
                                        trajectories[i].tobytes())))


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


def _dba(trajectories, layout, *, max_iter, tol, init, window, orientation,
         n_kernels, n_waypoints, parametrization, orientation_weight,
         random_state, init_quaternion_order="wxyz"):
    """DBA of validated internal trajectories; result in internal order."""
    if orientation == "qdtw" and layout != "pose":
        raise ValueError(
            f"orientation='qdtw' aligns poses (7 channels: position and unit "
            f"quaternion); the data have layout {layout!r}. Use "
            "orientation='markley' for them."
        )
    check_window(window, 1, 1)
    qdtw = orientation == "qdtw"
    if layout == "pose" and not qdtw:
        channels = [np.ascontiguousarray(t[:, POSITION]) for t in trajectories]
    else:
        channels = trajectories
    bounds = None
    if isinstance(init, (str, Integral)):
        start, bounds = _initial_barycenter(
            init, channels, window, "qdtw" if qdtw else "dtw",
            orientation_weight, random_state,
        )
    else:
        start = _check_init_array(init, layout, init_quaternion_order,
                                  trajectories[0].shape[1])
        if layout == "pose" and not qdtw:
            start = np.ascontiguousarray(start[:, POSITION])
    radii = [check_window(window, start.shape[0], t.shape[0]) for t in channels]
    barycenter, costs = _dba_core(
        channels, start, max_iter, tol, radii,
        orientation_weight if qdtw else None, bounds,
    )
    if qdtw:
        barycenter[:, QUATERNION] = _make_continuous(barycenter[:, QUATERNION])
        result = _resample(barycenter, n_kernels, n_waypoints, parametrization,
                           "pose")
        result[:, QUATERNION] = _canonical_sign(
            _make_continuous(result[:, QUATERNION])
        )
    elif layout == "pose":
        positions = _resample(barycenter, n_kernels, n_waypoints,
                              parametrization, "position")
        quaternions = np.stack([
            _resample(t, n_kernels, n_waypoints, parametrization, "pose")
            [:, QUATERNION] for t in trajectories
        ])
        result = np.hstack([positions, _mean_orientation(quaternions)])
    else:
        result = _resample(barycenter, n_kernels, n_waypoints, parametrization,
                           layout)
    return result, costs


@validate_params(
    {
        "X": "no_validation",
        "max_iter": [Interval(Integral, 1, None, closed="left")],
        "tol": [Interval(Real, 0, None, closed="left")],
        "init": [StrOptions({"medoid", "random"}),
                 Interval(Integral, None, None, closed="neither"),
                 "array-like"],
        "window": "no_validation",
        "orientation": [StrOptions(set(ORIENTATIONS))],
        "orientation_weight": [Interval(Real, 0, None, closed="left")],
        "return_cost": ["boolean"],
        "random_state": ["random_state"],
        **_RESAMPLING_CONSTRAINTS,
    },
    prefer_skip_nested_validation=True,
)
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
):
    """DTW barycenter averaging (DBA) of trajectories.

    Petitjean et al. (2011): starting from an initial barycenter, every
    trajectory is aligned to it by DTW and each barycenter sample is replaced
    by the mean of the samples aligned to it; this never increases the sum
    of squared DTW distances, and is repeated until that cost stops
    decreasing. The result, as long as the initial barycenter, is then
    normalised to ``n_waypoints`` waypoints by RBF resampling (the paper's
    section 2.2).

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
    window : None, int or float, default=None
        Sakoe-Chiba window of the alignments: ``None`` none, an int a radius
        in samples, a float in [0, 1] a fraction of the longer series.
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
    n_kernels : int, default=25
        Number of RBF kernels of the final normalisation.
    n_waypoints : int, default=150
        Number of waypoints of the result.
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the RBF normalisation, see
        :func:`skpih.rbf.rbf_encode`.
    orientation_weight : float, default=1.0
        Weight of the squared geodesic angle in the QDTW local cost (only
        used with ``orientation="qdtw"``).
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 7 channels as a pose and 3 as a
        position.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of poses, in ``X``, in an
        ``init`` array and in the result.
    return_cost : bool, default=False
        Also return the cost of each iteration.
    random_state : int, RandomState instance or None, default=None
        Seed of ``init="random"``.

    Returns
    -------
    barycenter : ndarray of shape (n_waypoints, n_channels)
        The average trajectory; pose quaternions are unit, sign-continuous
        and canonically signed as in :func:`mean_trajectory`.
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
    trajectories, layout = check_trajectories(
        X, layout=layout, quaternion_order=quaternion_order
    )
    if isinstance(init, (bool, np.bool_)):
        raise TypeError("init must be 'medoid', 'random', an int or an array, "
                        "got a bool.")
    barycenter, costs = _dba(
        trajectories, layout, max_iter=max_iter, tol=tol, init=init,
        window=window, orientation=orientation, n_kernels=n_kernels,
        n_waypoints=n_waypoints, parametrization=parametrization,
        orientation_weight=orientation_weight, random_state=random_state,
        init_quaternion_order=quaternion_order,
    )
    barycenter = _to_user(barycenter, layout, quaternion_order)
    return (barycenter, costs) if return_cost else barycenter
