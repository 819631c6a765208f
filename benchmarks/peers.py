"""Adapters that run the peers (tslearn, aeon, dtaidistance) on skpih's inputs.

Each factory takes the inputs in skpih's layout (trajectories ``(n, d)``,
sets ``(N, n, d)``), converts them to the peer's layout ONCE, outside the
timed call, and returns ``(fn, post)``: ``fn()`` is the timed call and
``post(result)`` converts its result to skpih's convention (DTW distance =
square root of the accumulated squared cost) for the agreement check.

A factory raises when the peer lacks the function; the harness reports that
as the row's status. Which peer function is used is documented per factory.
"""

import numpy as np


def _identity(x):
    return x


def _channels_first(X):
    """aeon's layout: ``(N, d, n)`` (collections) or ``(d, n)`` (one series)."""
    return np.ascontiguousarray(np.swapaxes(X, -1, -2))


# --------------------------------------------------------------------------
# pairwise matrix of a set with itself (upper triangle)
# --------------------------------------------------------------------------


def pairwise_tslearn(X):
    """``tslearn.metrics.cdist_dtw(X)`` (one triangle, symmetric)."""
    from tslearn.metrics import cdist_dtw

    return (lambda: cdist_dtw(X)), _identity


def pairwise_aeon(X):
    """``aeon.distances.dtw_pairwise_distance(X)``; aeon returns the squared cost."""
    from aeon.distances import dtw_pairwise_distance

    Xa = _channels_first(X)
    return (lambda: dtw_pairwise_distance(Xa)), np.sqrt


def pairwise_dtaidistance(X):
    """``dtw_ndim.distance_matrix_fast(X, parallel=False)`` (C library).

    Falls back to ``distance_matrix(X, use_c=True, parallel=False)`` on versions
    without ``distance_matrix_fast``. dtaidistance fills the upper triangle and
    mirrors it.
    """
    from dtaidistance import dtw_ndim

    Xd = np.ascontiguousarray(X, dtype=np.float64)
    fast = getattr(dtw_ndim, "distance_matrix_fast", None)
    if fast is not None:
        return (lambda: fast(Xd, parallel=False)), _identity
    return (lambda: dtw_ndim.distance_matrix(Xd, use_c=True, parallel=False)), _identity


PAIRWISE = {"tslearn": pairwise_tslearn, "aeon": pairwise_aeon,
            "dtaidistance": pairwise_dtaidistance}


# --------------------------------------------------------------------------
# one pair of multivariate series, optional Sakoe-Chiba radius r
# --------------------------------------------------------------------------


def pair_tslearn(a, b, radius=None):
    """``tslearn.metrics.dtw(a, b, sakoe_chiba_radius=r)``."""
    from tslearn.metrics import dtw

    if radius is None:
        return (lambda: dtw(a, b)), _identity
    return (lambda: dtw(a, b, global_constraint="sakoe_chiba",
                        sakoe_chiba_radius=radius)), _identity


def pair_aeon(a, b, radius=None):
    """``aeon.distances.dtw_distance(a.T, b.T, window=r / n)`` (equal lengths).

    aeon's window is a fraction of the series length; for equal lengths
    ``window = r / n`` is the band ``|i - j| <= r`` (checked by the agreement
    column).
    """
    from aeon.distances import dtw_distance

    aa, bb = _channels_first(a), _channels_first(b)
    window = None if radius is None else radius / max(a.shape[0], b.shape[0])
    return (lambda: dtw_distance(aa, bb, window=window)), np.sqrt


def pair_dtaidistance(a, b, radius=None):
    """``dtw_ndim.distance_fast(a, b, window=r + 1)`` (C library, no pruning).

    dtaidistance's ``window`` allows shifts strictly smaller than it, so
    radius ``r`` is ``window=r + 1``.
    """
    from dtaidistance import dtw_ndim

    aa, bb = np.ascontiguousarray(a), np.ascontiguousarray(b)
    window = None if radius is None else radius + 1
    return (lambda: dtw_ndim.distance_fast(aa, bb, window=window)), _identity


PAIR = {"tslearn": pair_tslearn, "aeon": pair_aeon, "dtaidistance": pair_dtaidistance}


# --------------------------------------------------------------------------
# three 1-D DTWs, one per axis (paper Eq. 3), combined as sqrt(sum d_k^2)
# --------------------------------------------------------------------------


def _per_axis(dist_1d, a, b):
    axes = [(np.ascontiguousarray(a[:, k]), np.ascontiguousarray(b[:, k]))
            for k in range(a.shape[1])]

    def fn():
        return float(np.sqrt(sum(dist_1d(x, y) ** 2 for x, y in axes)))

    return fn, _identity


def per_axis_tslearn(a, b):
    """``tslearn.metrics.dtw`` on each 1-D axis."""
    from tslearn.metrics import dtw

    return _per_axis(dtw, a, b)


def per_axis_aeon(a, b):
    """``aeon.distances.dtw_distance`` on each 1-D axis (squared cost, so sqrt)."""
    from aeon.distances import dtw_distance

    return _per_axis(lambda x, y: np.sqrt(dtw_distance(x, y)), a, b)


def per_axis_dtaidistance(a, b):
    """``dtaidistance.dtw.distance_fast(x, y, use_pruning=False)`` on each 1-D axis."""
    from dtaidistance import dtw

    return _per_axis(lambda x, y: dtw.distance_fast(x, y, use_pruning=False), a, b)


PER_AXIS = {"tslearn": per_axis_tslearn, "aeon": per_axis_aeon,
            "dtaidistance": per_axis_dtaidistance}


# --------------------------------------------------------------------------
# DBA with a given initial barycenter and a fixed number of iterations
# --------------------------------------------------------------------------


def dba_tslearn(X, init, max_iter):
    """``tslearn.barycenters.dtw_barycenter_averaging(X, init_barycenter=init,
    max_iter=max_iter, tol=0)``.

    ``tol=0`` switches off tslearn's absolute stopping rule, so it runs
    ``max_iter`` iterations (it still stops if the cost increases).
    Each iteration: one DTW path per series, then the update.
    """
    from tslearn.barycenters import dtw_barycenter_averaging

    def fn():
        return dtw_barycenter_averaging(X, barycenter_size=init.shape[0],
                                        init_barycenter=init, max_iter=max_iter, tol=0.0)

    return fn, _identity


def dba_aeon(X, init, max_iter):
    """``aeon.clustering.averaging.elastic_barycenter_average(X, distance="dtw",
    init_barycenter=init.T, max_iters=max_iter, tol=0, method="petitjean")``.

    aeon computes, per iteration, one alignment path per series and then the
    distances of all series to the new barycenter (its cost). ``tol=0``
    switches off its absolute stopping rule. aeon wants equal lengths.
    """
    from aeon.clustering.averaging import elastic_barycenter_average

    Xa = _channels_first(X)
    ia = _channels_first(init)

    def fn():
        return elastic_barycenter_average(Xa, distance="dtw", max_iters=max_iter, tol=0.0,
                                          init_barycenter=ia, method="petitjean")

    return fn, lambda bary: np.ascontiguousarray(np.asarray(bary).T)


DBA = {"tslearn": dba_tslearn, "aeon": dba_aeon}


def _count_lines(fn, pattern):
    import contextlib
    import io
    import re

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        fn()
    return len(re.findall(pattern, buf.getvalue()))


def dba_iterations(peer, X, init, max_iter):
    """Number of barycenter updates the peer makes (from its verbose output, untimed)."""
    if peer == "tslearn":
        from tslearn.barycenters import dtw_barycenter_averaging

        return _count_lines(
            lambda: dtw_barycenter_averaging(X, barycenter_size=init.shape[0],
                                             init_barycenter=init, max_iter=max_iter,
                                             tol=0.0, verbose=True),
            r"\[DBA\] epoch")
    if peer == "aeon":
        from aeon.clustering.averaging import elastic_barycenter_average

        return _count_lines(
            lambda: elastic_barycenter_average(_channels_first(X), distance="dtw",
                                               max_iters=max_iter, tol=0.0,
                                               init_barycenter=_channels_first(init),
                                               method="petitjean", verbose=True),
            r"\] epoch \d+, cost")
    raise ValueError(peer)
