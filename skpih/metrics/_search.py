"""Nearest-prototype search under the DTW family, with pruning."""

import numpy as np

from .._core.distances import nearest
from .._utils.params import check_band, check_n_jobs
from ._checks import check_bool, check_metric, check_orientation_weight, validate_set

__all__ = ["nearest_prototypes"]


def nearest_prototypes(X, prototypes, metric="dtw", window=None, prune=True,
                       n_jobs=None, orientation_weight=1.0, layout="auto",
                       quaternion_order="wxyz", return_n_computed=False, *,
                       radius=None):
    """Index of and distance to the nearest prototype of each trajectory.

    With ``prune=True`` the search skips most full DTW computations without
    changing any result:

    1. a lower bound of every candidate's squared distance is computed:
       LB_Kim (cost of the first and of the last samples, which every
       alignment matches) and LB_Keogh (distance of the query to the band
       envelope of the candidate), the larger of the two; for
       ``"dtw_per_axis"`` per axis, the sum over axes of the per-axis
       bounds; for ``"qdtw"`` the positional part;
    2. candidates are visited in order of increasing bound (ties: by index)
       and the search stops at the first bound above the best distance so
       far;
    3. each DTW is abandoned early as soon as the alignment cost reached on
       two consecutive anti-diagonals exceeds the best distance so far.

    Bounds are computed with the same floating-point operations as the
    distances, so they hold exactly and the result is identical to
    ``prune=False`` (exhaustive search).

    Parameters
    ----------
    X : list of array-like or array-like of shape (n_queries, n_samples, \
            n_channels)
        The query trajectories; variable lengths allowed.
    prototypes : same as X
        The candidate prototypes, same channel count as ``X``.
    metric : {"dtw", "dtw_per_axis", "qdtw"}, default="dtw"
        Distance, see :func:`skpih.metrics.cdist_dtw`.
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band as a fraction of the longer length, see
        :func:`skpih.metrics.dtw`.
    prune : bool, default=True
        Use lower bounds and early abandoning (same result, less work).
    n_jobs : int, default=None
        Threads over blocks of queries (``None`` one, ``-1`` all cores).
    orientation_weight : float, default=1.0
        Weight of the squared angle, ``metric="qdtw"`` only.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout for ``"dtw_per_axis"`` and ``"qdtw"``.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Quaternion order of pose data.
    return_n_computed : bool, default=False
        Also return, per query, how many DTW recurrences were run (abandoned
        ones included); without pruning that is ``len(prototypes)``.
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.

    Returns
    -------
    indices : ndarray of shape (n_queries,), dtype int64
        Index of the nearest prototype; ties go to the lowest index.
    distances : ndarray of shape (n_queries,)
        The distance to it.
    n_computed : ndarray of shape (n_queries,), dtype int64
        Only if ``return_n_computed``.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.metrics import nearest_prototypes
    >>> t = np.linspace(0, 1, 20)
    >>> prototypes = [np.sin(2 * np.pi * f * t) for f in (1, 2, 3)]
    >>> queries = [np.sin(2 * np.pi * 3 * t) + 0.01, np.sin(2 * np.pi * t)]
    >>> indices, distances = nearest_prototypes(queries, prototypes)
    >>> indices, distances.round(4)
    (array([2, 0]), array([0.0447, 0.    ]))
    """
    window = check_band(window, radius)
    n_jobs = check_n_jobs(n_jobs)
    metric = check_metric(metric)
    weight = check_orientation_weight(orientation_weight)
    check_bool(prune, "prune")
    check_bool(return_n_computed, "return_n_computed")
    queries, _, q_ch = validate_set(X, metric, layout, quaternion_order, "X")
    protos, _, p_ch = validate_set(prototypes, metric, layout,
                                    quaternion_order, "prototypes")
    if q_ch != p_ch:
        raise ValueError(
            f"X has {q_ch} channels but prototypes has {p_ch}: both need the "
            "same channel count.")
    indices, costs, n_runs = nearest(queries, protos, metric, window, prune,
                                     n_jobs, weight)
    distances = np.sqrt(costs)
    if return_n_computed:
        return indices, distances, n_runs
    return indices, distances
