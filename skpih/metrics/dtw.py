"""Dynamic time warping between trajectories.

Thin, documented wrappers around the package's numba kernels: every
function validates its input with the package's one converter (see
:ref:`data_model`), converts ``window`` to a Sakoe-Chiba radius
(the band of tslearn's ``sakoe_chiba_mask``) and returns the square root of
the accumulated cost, tslearn's convention.

* :func:`dtw` / :func:`dtw_path`: dependent multivariate DTW, squared
  Euclidean local cost, all channels treated alike;
* :func:`dtw_per_axis`: the paper's Eq. 3, one 1-D DTW per positional axis;
* :func:`qdtw`: DTW on poses with a position plus geodesic-angle local cost;
* :func:`cdist_dtw`: pairwise matrices of any of the three, in parallel;
* :func:`lb_keogh`: the LB_Keogh lower bound of :func:`dtw`.

``open_end=True`` (all but :func:`dtw_path` and :func:`lb_keogh`) aligns the
whole first series with the best prefix of the second: the distance of an
unfinished trajectory to a complete one.
"""

import math

import numpy as np

from .._core.distances import (
    KIND,
    accumulated_cdist,
    band_envelopes,
    metric_channels,
    open_end_cdist,
)
from .._kernels import bounds as _bounds
from .._kernels import open_end as _open_end
from .._kernels import paths as _paths
from .._kernels import sweep as _sweep
from .._kernels.cost import DEPENDENT, PER_CHANNEL, POSE
from .._utils.params import (
    QUATERNION_ORDERS,
    check_band,
    check_n_jobs,
    check_window,
)
from .._utils.validation import MAX_ABS_VALUE, check_trajectory
from ._checks import (
    check_bool,
    check_metric,
    check_orientation_weight,
    check_same_channels,
    generic_pair,
    plain_pair,
    plain_window,
    pose_pair,
    validate_set,
)

__all__ = ["dtw", "dtw_path", "dtw_per_axis", "qdtw", "cdist_dtw", "lb_keogh"]


# ---------------------------------------------------------------------------
# single pairs
# ---------------------------------------------------------------------------


def dtw(a, b, window=None, *, radius=None, open_end=False):
    """Dependent multivariate DTW distance.

    The local cost of aligning ``a[i]`` with ``b[j]`` is the squared
    Euclidean distance over all channels; the distance is the square root of
    the minimal accumulated cost, as in ``tslearn.metrics.dtw``. Every channel
    is treated alike: for 7-channel poses the quaternion components are
    compared raw (use :func:`qdtw` for an orientation-aware distance).

    Parameters
    ----------
    a : array-like of shape (n_samples_a, n_channels) or (n_samples_a,)
        First trajectory (1-D: a univariate series). Trailing NaN rows are
        padding and are dropped.
    b : array-like of shape (n_samples_b, n_channels) or (n_samples_b,)
        Second trajectory, same number of channels as ``a``.
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band as a fraction of the longer length (``None``: no
        band). For unequal lengths the band widens as tslearn's
        ``sakoe_chiba_mask`` does, so an alignment always exists.
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.
    open_end : bool, default=False
        Open-end DTW: the whole of ``a`` aligned with the best prefix
        ``b[:j + 1]`` of ``b`` (the minimum over ``j`` of the DTW distance
        to that prefix), for a query that is the beginning of a trajectory
        like ``b``. The band is then ``|i - j| <= r`` (widened by
        ``len(a) - len(b)`` if ``b`` is the shorter, so that an alignment
        exists), the radius ``r`` from ``window`` as above.

    Returns
    -------
    distance : float
        The DTW distance (>= 0).

    Examples
    --------
    >>> from skpih.metrics import dtw
    >>> dtw([1.0, 2.0, 3.0], [1.0, 2.0, 2.0, 4.0])
    1.0
    >>> dtw([0.0, 1.0, 2.0], [1.0, 2.0, 3.0], window=0)  # Euclidean distance
    1.7320508075688772
    >>> dtw([1.0, 2.0], [1.0, 2.0, 3.0, 4.0], open_end=True)  # a prefix
    0.0
    """
    window = check_band(window, radius)
    open_end = check_bool(open_end, "open_end")
    w = plain_window(window)
    if open_end:
        a, b = generic_pair(a, b)
        return _open_end_pair(a, b, window, DEPENDENT, 0.0)
    if w is not None and plain_pair(a, b):
        # the fast path: arrays the validation would pass on unchanged
        cost = _sweep.screened_pair_cost(a, b, w, DEPENDENT, 0.0,
                                         MAX_ABS_VALUE)
        if cost == cost:
            return math.sqrt(cost)
    a, b = generic_pair(a, b)
    radius = check_window(window, a.shape[0], b.shape[0])
    return float(np.sqrt(_sweep.pair_cost(a, b, radius, np.inf, DEPENDENT,
                                          0.0)))


def dtw_path(a, b, window=None, *, radius=None):
    """Optimal DTW alignment path and distance.

    Parameters
    ----------
    a : array-like of shape (n_samples_a, n_channels) or (n_samples_a,)
        First trajectory.
    b : array-like of shape (n_samples_b, n_channels) or (n_samples_b,)
        Second trajectory, same number of channels as ``a``.
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band as a fraction of the longer length, see :func:`dtw`.
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.

    Returns
    -------
    path : list of tuple (int, int)
        Index pairs ``(i, j)`` from ``(0, 0)`` to ``(n_a - 1, n_b - 1)``,
        with tslearn's tie-breaking (diagonal step first, then a step in
        ``a``, then in ``b``): equal to ``tslearn.metrics.dtw_path``.
    distance : float
        The DTW distance, equal to :func:`dtw`.

    Examples
    --------
    >>> from skpih.metrics import dtw_path
    >>> path, distance = dtw_path([1.0, 2.0, 3.0], [1.0, 2.0, 2.0, 3.0])
    >>> path
    [(0, 0), (1, 1), (1, 2), (2, 3)]
    >>> distance
    0.0
    """
    window = check_band(window, radius)
    a, b = generic_pair(a, b)
    radius = check_window(window, a.shape[0], b.shape[0])
    n, m = a.shape[0], b.shape[0]
    steps = np.empty((1, n + m - 1, 2), dtype=np.int64)
    n_steps = np.zeros(1, dtype=np.int64)
    cost = np.empty(1)
    _paths.align_all(a, b, np.array([0, m], dtype=np.int64),
                     np.array([radius], dtype=np.int64), DEPENDENT, 0.0,
                     steps, n_steps, np.full(1, np.inf), cost)
    path = [(int(i), int(j)) for i, j in steps[0, n_steps[0] - 1::-1]]
    return path, float(np.sqrt(cost[0]))


def dtw_per_axis(a, b, window=None, layout="auto", quaternion_order="wxyz", *,
                 radius=None, open_end=False):
    """Per-axis DTW similarity measure (Eq. 3 of the paper).

    One 1-D DTW per positional axis, combined as
    ``sqrt(d_x**2 + d_y**2 + d_z**2)``; each axis gets its own alignment.
    For pose (7 channels) and position (3 channels) layouts the axes are
    channels 0 to 2; for generic layouts there is one 1-D DTW per channel.
    The recurrences of all axes run side by side in one pass over the band.

    Parameters
    ----------
    a : array-like of shape (n_samples_a, n_channels) or (n_samples_a,)
        First trajectory.
    b : array-like of shape (n_samples_b, n_channels) or (n_samples_b,)
        Second trajectory, same number of channels as ``a``.
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band as a fraction of the longer length, see :func:`dtw`.
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout, see :ref:`data_model`.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Quaternion order of pose input (validated; orientations are not
        compared).
    open_end : bool, default=False
        Open-end DTW (see :func:`dtw`): the whole of ``a`` against the best
        prefix of ``b``, one prefix for all axes (each axis keeps its own
        alignment, but all of them end at the same sample of ``b``: the
        time the query has reached); the minimum over ``j`` of
        ``sum_k D_k[n - 1, j]``.

    Returns
    -------
    distance : float
        ``sqrt(sum_k d_k**2)`` with ``d_k`` the 1-D DTW distance of axis k.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.metrics import dtw_per_axis
    >>> a = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 0.0], [2.0, 2.0, 0.0]])
    >>> b = np.array([[0.0, 0.0, 3.0], [2.0, 2.0, 3.0]])
    >>> round(dtw_per_axis(a, b), 6)  # x: 1, y: 0, z: 3 per sample
    5.291503
    """
    window = check_band(window, radius)
    open_end = check_bool(open_end, "open_end")
    w = plain_window(window)
    if (not open_end and w is not None and plain_pair(a, b)
            and quaternion_order in QUATERNION_ORDERS
            and _compares_all_channels(a.shape[1], layout)):
        # the fast path, as in dtw
        cost = _sweep.screened_pair_cost(a, b, w, PER_CHANNEL, 0.0,
                                         MAX_ABS_VALUE)
        if cost == cost:
            return math.sqrt(cost)
    a, la = check_trajectory(a, layout=layout,
                             quaternion_order=quaternion_order, name="a")
    b, lb = check_trajectory(b, layout=layout,
                             quaternion_order=quaternion_order, name="b")
    check_same_channels(a, b, "a", "b")
    a, b = metric_channels([a, b], "dtw_per_axis", la)
    if open_end:
        return _open_end_pair(a, b, window, PER_CHANNEL, 0.0)
    radius = check_window(window, a.shape[0], b.shape[0])
    return float(np.sqrt(_sweep.pair_cost(a, b, radius, np.inf, PER_CHANNEL,
                                          0.0)))


def _compares_all_channels(n_channels, layout):
    """Whether per-axis DTW compares all ``n_channels`` as they are: a
    position or generic layout (no quaternion to validate), and one that
    the validation accepts."""
    return (layout == "generic" or (layout == "auto" and n_channels != 7)
            or (layout == "position" and n_channels == 3))


def qdtw(a, b, window=None, orientation_weight=1.0, quaternion_order="wxyz", *,
         radius=None, open_end=False):
    """Quaternion DTW between two pose trajectories.

    The local cost of aligning pose ``a[i]`` with ``b[j]`` is
    ``||p_a - p_b||**2 + w * theta(q_a, q_b)**2`` with ``theta`` the geodesic
    angle ``2 * acos(min(1, |<q_a, q_b>|))`` in radians (the rotation angle
    between the two orientations, so ``q`` and ``-q`` are the same). The
    angle is evaluated in the equivalent, numerically stable form
    ``4 * atan(|q_a - s q_b| / |q_a + s q_b|)``, ``s = sign(<q_a, q_b>)``:
    exactly 0 for equal orientations and accurate for small angles. The
    distance is the square root of the minimal accumulated cost.

    Parameters
    ----------
    a : array-like of shape (n_samples_a, 7)
        Poses ``x, y, z`` then a quaternion (normalised on input).
    b : array-like of shape (n_samples_b, 7)
        Poses, same convention.
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band as a fraction of the longer length, see :func:`dtw`.
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.
    orientation_weight : float, default=1.0
        Weight ``w >= 0`` of the squared angle (squared metres per squared
        radian).
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components.
    open_end : bool, default=False
        Open-end QDTW: the whole of ``a`` against the best prefix of ``b``,
        see :func:`dtw`.

    Returns
    -------
    distance : float

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.metrics import qdtw
    >>> a = np.array([[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]])
    >>> half_turn_z = np.array([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]])
    >>> round(qdtw(a, half_turn_z) / np.pi, 6)
    1.0
    >>> round(qdtw(a, -half_turn_z, orientation_weight=0.25) / np.pi, 6)
    0.5
    """
    window = check_band(window, radius)
    open_end = check_bool(open_end, "open_end")
    w = check_orientation_weight(orientation_weight)
    a, b = pose_pair(a, b, quaternion_order)
    if open_end:
        return _open_end_pair(a, b, window, POSE, w)
    radius = check_window(window, a.shape[0], b.shape[0])
    return float(np.sqrt(_sweep.pair_cost(a, b, radius, np.inf, POSE, w)))


def _open_end_pair(a, b, window, kind, weight):
    """Open-end distance of one validated pair."""
    radius = check_window(window, a.shape[0], b.shape[0])
    offsets = np.array([0, a.shape[0]], dtype=np.int64)
    cost = _open_end.block(a, offsets, b, np.array([0, b.shape[0]], dtype=np.int64),
                           np.full((1, 1), radius, dtype=np.int64), 0, 1, kind,
                           float(weight))
    return float(np.sqrt(cost[0, 0]))


def lb_keogh(query, candidate, window=None, *, radius=None):
    """LB_Keogh lower bound of :func:`dtw`.

    Every index ``i`` of ``query`` is aligned with at least one sample of
    ``candidate`` inside its band; the bound sums, over ``i``, the squared
    distance of ``query[i]`` to the per-channel envelope (min / max) of
    ``candidate`` over that band, and returns its square root. It is computed
    with the same floating-point operations as :func:`dtw`, so
    ``lb_keogh(q, c, window) <= dtw(q, c, window)`` holds exactly.

    Parameters
    ----------
    query : array-like of shape (n_samples_q, n_channels) or (n_samples_q,)
        The query.
    candidate : array-like of shape (n_samples_c, n_channels) or \
            (n_samples_c,)
        The candidate whose envelope is taken; lengths may differ.
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band as a fraction of the longer length, see :func:`dtw`
        (the band of ``dtw(query, candidate, window)``); no band gives the
        global min / max envelope.
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.

    Returns
    -------
    bound : float

    Examples
    --------
    >>> from skpih.metrics import dtw, lb_keogh
    >>> q, c = [0.0, 3.0, 0.0, 0.0], [0.0, 1.0, 1.0, 0.0]
    >>> lb_keogh(q, c, window=1), round(dtw(q, c, window=1), 4)
    (2.0, 2.2361)
    """
    window = check_band(window, radius)
    q, c = generic_pair(query, candidate)
    radius = check_window(window, q.shape[0], c.shape[0])
    upper, lower = band_envelopes(c, q.shape[0], radius)
    lb = _bounds.lb_keogh_sq(q, upper, lower, False, q.shape[1])
    return float(np.sqrt(lb[0]))


# ---------------------------------------------------------------------------
# pairwise matrices
# ---------------------------------------------------------------------------


def cdist_dtw(X, Y=None, metric="dtw", window=None, n_jobs=None,
              orientation_weight=1.0, layout="auto", quaternion_order="wxyz",
              *, radius=None, open_end=False):
    """Pairwise DTW-family distances between two sets of trajectories.

    Parameters
    ----------
    X : list of array-like or array-like of shape (n_a, n_samples, n_channels)
        First set; variable lengths allowed (a list, or a 3-D array padded at
        the end with NaN).
    Y : same as X, default=None
        Second set, same channel count. ``None``: distances within ``X``;
        only one triangle is computed and the matrix is symmetric with a zero
        diagonal.
    metric : {"dtw", "dtw_per_axis", "qdtw"}, default="dtw"
        :func:`dtw`, :func:`dtw_per_axis` or :func:`qdtw`.
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band as a fraction of the longer series of each pair, see
        :func:`dtw`.
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.
    n_jobs : int, default=None
        Number of threads (``joblib.Parallel(n_jobs, backend="threading")``
        over blocks of rows; the kernels release the GIL): ``None`` means 1,
        ``-1`` all cores. Always threads of this process, whatever
        ``joblib.parallel_config`` sets (parallelise over data sets or
        parameter settings with that instead). Results do not depend on
        ``n_jobs``.
    orientation_weight : float, default=1.0
        Weight of the squared angle, ``metric="qdtw"`` only.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout for ``"dtw_per_axis"`` and ``"qdtw"`` (``"dtw"``
        compares all channels raw and ignores it).
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Quaternion order of pose data.
    open_end : bool, default=False
        Open-end distances (see :func:`dtw`): ``X[i]`` as a whole against
        the best prefix of ``Y[j]``. Not symmetric: with ``Y=None`` the
        whole matrix is computed (its diagonal is zero).

    Returns
    -------
    distances : ndarray of shape (n_a, n_b)
        ``distances[i, j]`` is the distance between ``X[i]`` and ``Y[j]``.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.metrics import cdist_dtw
    >>> X = [np.array([1.0, 2.0, 3.0]), np.array([1.0, 2.0, 2.0, 4.0])]
    >>> cdist_dtw(X)
    array([[0., 1.],
           [1., 0.]])
    >>> cdist_dtw(X, [np.array([1.0, 3.0])], window=0.5).round(4)
    array([[1.    ],
           [1.7321]])
    """
    window = check_band(window, radius)
    open_end = check_bool(open_end, "open_end")
    n_jobs = check_n_jobs(n_jobs)
    metric = check_metric(metric)
    weight = check_orientation_weight(orientation_weight)
    x_tr, _, x_ch = validate_set(X, metric, layout, quaternion_order, "X")
    symmetric = Y is None
    if symmetric:
        y_tr = x_tr
    else:
        y_tr, _, y_ch = validate_set(Y, metric, layout, quaternion_order,
                                      "Y")
        if x_ch != y_ch:
            raise ValueError(
                f"X has {x_ch} channels but Y has {y_ch}: both sets need "
                "the same channel count.")
    if open_end:
        check_window(window, 1, 1)  # the argument's errors, before any work
        return np.sqrt(open_end_cdist(x_tr, y_tr, window, KIND[metric], weight,
                                      n_jobs))
    acc = accumulated_cdist(x_tr, y_tr, symmetric, window, KIND[metric],
                            weight, n_jobs)
    return np.sqrt(acc)
