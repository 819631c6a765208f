"""DTW-family distances on validated arrays (private, no validation).

Packing of trajectory sets for the kernels, Sakoe-Chiba radii by length,
pairwise matrices of accumulated costs (:func:`accumulated_cdist`), band
envelopes and the nearest-prototype search (:func:`nearest`). The numba
kernels are in :mod:`skpih._kernels`.
"""

import numpy as np
from joblib import Parallel, cpu_count, delayed

from .._kernels import bounds as _bounds
from .._kernels import sweep as _sweep
from .._kernels.cost import DEPENDENT, PER_CHANNEL, POSE
from .._utils.layouts import POSITION
from .._utils.params import check_window

#: Kernel kind of each metric name.
KIND = {"dtw": DEPENDENT, "dtw_per_axis": PER_CHANNEL, "qdtw": POSE}

# pairs computed together by the cdist kernel (see _kernels.sweep.dtw_lanes)
LANES = 8


def metric_channels(trajectories, metric, layout):
    """Channels a metric compares: per-axis DTW uses x, y, z of poses."""
    if metric == "dtw_per_axis" and layout in ("pose", "position"):
        return [np.ascontiguousarray(t[:, POSITION]) for t in trajectories]
    return trajectories


def pack(trajectories):
    """Concatenate trajectories: ``(flat, offsets, lengths)``."""
    lengths = np.array([t.shape[0] for t in trajectories], dtype=np.int64)
    offsets = np.zeros(len(trajectories) + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    return np.ascontiguousarray(np.concatenate(trajectories)), offsets, lengths


def radius_table(window, x_lengths, y_lengths):
    """Radii by unique lengths: ``(table, x_ids, y_ids)``."""
    ux, x_ids = np.unique(x_lengths, return_inverse=True)
    uy, y_ids = np.unique(y_lengths, return_inverse=True)
    if window is None or not isinstance(window, float):
        # one radius for all pairs (check_window validates); clipped to the
        # longest lengths it leaves every pair as unconstrained as unclipped
        table = np.full((ux.size, uy.size),
                        check_window(window, int(ux[-1]), int(uy[-1])),
                        dtype=np.int64)
    else:
        table = np.array([[check_window(window, int(n), int(m)) for m in uy]
                          for n in ux], dtype=np.int64).reshape(ux.size,
                                                                uy.size)
    return table, x_ids.astype(np.int64), y_ids.astype(np.int64)


def row_blocks(work, n_blocks):
    """Split rows into at most ``n_blocks`` contiguous blocks of equal work."""
    n = len(work)
    cum = np.cumsum(work, dtype=np.float64)
    if n_blocks <= 1 or n == 0 or cum[-1] == 0:
        return [(0, n)]
    targets = cum[-1] * np.arange(1, n_blocks) / n_blocks
    cuts = np.searchsorted(cum, targets, side="right")
    bounds = np.unique(np.clip(np.concatenate(([0], cuts, [n])), 0, n))
    return [(int(s), int(e)) for s, e in zip(bounds[:-1], bounds[1:])]


def in_threads(calls, n_jobs):
    """Results of ``calls`` (``joblib.delayed`` triples) on ``n_jobs``
    threads (the kernels release the GIL), whatever joblib backend is
    active around the call: the kernels' loops never become tasks of a
    process pool or a cluster. A single call runs here."""
    if len(calls) == 1:
        func, args, kwargs = calls[0]
        return [func(*args, **kwargs)]
    return Parallel(n_jobs=_threads(n_jobs), backend="threading")(calls)


def _threads(n_jobs):
    """Threads of ``n_jobs``: None one, a negative count ``cpu_count() + 1 +
    n_jobs`` (-1: all cores of this machine, whatever the active backend)."""
    if n_jobs is None:
        return 1
    return n_jobs if n_jobs > 0 else max(1, cpu_count() + 1 + n_jobs)


def rows_in_parallel(block, work, n_columns, n_jobs):
    """A matrix computed by ``block(start, stop)`` (its rows ``start:stop``)
    over contiguous blocks of rows of about equal ``work`` (one per row),
    on ``joblib`` threads (:func:`in_threads`)."""
    n_eff = _threads(n_jobs)
    blocks = row_blocks(work, 1 if n_eff == 1 else 4 * n_eff)
    parts = in_threads([delayed(block)(start, stop) for start, stop in blocks],
                       n_jobs)
    return np.concatenate(parts) if parts else np.zeros((0, n_columns))


def accumulated_cdist(x_tr, y_tr, symmetric, window, kind, weight, n_jobs):
    """Matrix of accumulated costs (squared distances) of two sets.

    ``symmetric``: of ``x_tr`` against itself (``y_tr`` is not read; each
    pair is computed once, the kernels' cost being symmetric bit for bit).
    """
    weight = float(weight)  # one kernel signature
    xflat, xoff, xlen = pack(x_tr)
    yflat, yoff, ylen = (xflat, xoff, xlen) if symmetric else pack(y_tr)
    radii, x_ids, y_ids = radius_table(window, xlen, ylen)
    ny = ylen.size
    by_length = np.argsort(y_ids, kind="stable")  # by length, then index
    bounds = np.searchsorted(y_ids[by_length], np.arange(radii.shape[1] + 1))
    if symmetric:
        suffix = np.cumsum(ylen[::-1])[::-1] - ylen  # sum of later lengths
        work = xlen * suffix
    else:
        work = xlen * ylen.sum()
    out = rows_in_parallel(
        lambda start, stop: _sweep.cdist_block(
            xflat, xoff, x_ids, yflat, yoff, by_length, bounds, radii, start,
            stop, symmetric, kind, weight, LANES),
        work, ny, n_jobs)
    if symmetric:
        out = out + out.T
    return out


def cdist(X, Y, metric, layout, window, weight, n_jobs):
    """Distances (square roots) between validated sets of ``layout``, as
    :func:`skpih.metrics.cdist_dtw`; ``Y=None``: within ``X``."""
    X = metric_channels(X, metric, layout)
    symmetric = Y is None
    Y = X if symmetric else metric_channels(Y, metric, layout)
    acc = accumulated_cdist(X, Y, symmetric, window, KIND[metric], weight,
                            n_jobs)
    return np.sqrt(acc)


def band_envelopes(b, n, radius):
    """Upper and lower envelopes ``(n, d)`` of ``b`` (m, d) over the band.

    Entry ``i`` is the max / min of ``b`` over the columns that row ``i`` of
    an ``(n, m)`` alignment meets: ``i - r - max(0, n - m)`` to
    ``i + r + max(0, m - n)``, clipped to ``[0, m - 1]`` (the band of
    :func:`skpih._utils.validation.check_window`); ``radius < 0``: all of ``b``.
    Sliding maxima and minima of scipy (exact: no arithmetic).
    """
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    m = b.shape[0]
    if radius < 0:
        shape = (n, b.shape[1])
        return (np.broadcast_to(b.max(axis=0), shape).copy(),
                np.broadcast_to(b.min(axis=0), shape).copy())
    width = abs(m - n) + 2 * radius + 1
    first = -radius - max(0, n - m)  # first column of row 0's window
    left = max(0, -first)
    right = max(0, (n - 1) + first + width - 1 - (m - 1))
    padded = np.pad(b, ((left, right), (0, 0)), mode="edge")
    centres = np.arange(n) + first + left + width // 2
    upper = maximum_filter1d(padded, size=width, axis=0, mode="nearest")
    lower = minimum_filter1d(padded, size=width, axis=0, mode="nearest")
    return (np.ascontiguousarray(upper[centres]),
            np.ascontiguousarray(lower[centres]))


def _envelopes(pflat, poff, n, radii):
    """Band envelopes ``(n_proto, n, d)`` of the prototypes, queries of
    length ``n``."""
    n_proto = poff.shape[0] - 1
    if n_proto == 0:
        return (np.empty((0, n, pflat.shape[1])),) * 2
    # without a band, each prototype's extremes at every row, all at once
    upper = np.repeat(np.maximum.reduceat(pflat, poff[:-1], axis=0)[:, None],
                      n, axis=1)
    lower = np.repeat(np.minimum.reduceat(pflat, poff[:-1], axis=0)[:, None],
                      n, axis=1)
    for c in np.flatnonzero(np.asarray(radii) >= 0):
        upper[c], lower[c] = band_envelopes(pflat[poff[c]:poff[c + 1]], n,
                                            int(radii[c]))
    return upper, lower


def _search_lanes(kind, n_channels, n_samples):
    """Prototypes one sweep of the pruned search computes together: as
    many as the cdist kernel's :data:`LANES` lanes hold (per-axis DTW takes
    a lane per channel), fewer for long queries, whose sweep buffers of
    ``n_samples`` per lane would outgrow the L1 cache
    (:data:`~skpih._kernels.sweep.CHANNEL_LANES_MAX` cells per diagonal)."""
    per_lane = n_channels if kind == KIND["dtw_per_axis"] else 1
    return max(1, min(LANES // per_lane,
                      _sweep.CHANNEL_LANES_MAX // max(n_samples * per_lane, 1)))


def _search_block(queries, pflat, poff, radii, upper, lower, prune, kind,
                  weight, n_lb, exclude):
    qflat, qoff, _ = pack(queries)
    n_q, n_proto = len(queries), poff.shape[0] - 1
    if prune:
        lb = _bounds.lower_bounds(qflat, qoff, pflat, poff, upper, lower,
                                  kind, n_lb)
        # an excluded candidate: an infinite bound, so it comes last and the
        # search stops before it (unless it is the only candidate)
        rows = np.flatnonzero(exclude >= 0)
        lb[rows, exclude[rows]] = np.inf
        # sorted in numpy: a sort inside the kernel would compile numba's
        # own quicksort (seconds on a fresh install)
        order = np.argsort(lb, axis=1, kind="stable")
    else:
        lb = np.zeros((n_q, n_proto))
        order = np.broadcast_to(np.arange(n_proto), (n_q, n_proto))
    return _bounds.nearest_block(qflat, qoff, pflat, poff, radii, lb,
                                 np.ascontiguousarray(order), prune, kind,
                                 weight, _search_lanes(kind, qflat.shape[1],
                                                       len(queries[0])))


def nearest(queries, protos, metric, window, prune, n_jobs, weight,
            exclude=None):
    """Nearest prototype of each validated query (the compared channels,
    :func:`metric_channels`).

    Returns ``(indices, accumulated costs, number of DP runs)``; see
    :func:`skpih.metrics.nearest_prototypes`. ``exclude`` (with ``prune``):
    for each query, the index of a prototype it may not take (-1: none),
    such as itself in a leave-one-out search; a query whose only prototype
    is excluded gets it.
    """
    exclude = (np.full(len(queries), -1, dtype=np.int64) if exclude is None
               else np.asarray(exclude, dtype=np.int64))
    weight = float(weight)  # one kernel signature
    kind = KIND[metric]
    n_lb = 3 if metric == "qdtw" else queries[0].shape[1]
    pflat, poff, plen = pack(protos)
    pflat_lb = np.ascontiguousarray(pflat[:, :n_lb])
    q_len = np.array([q.shape[0] for q in queries])
    indices = np.empty(len(queries), dtype=np.int64)
    costs = np.empty(len(queries))
    n_runs = np.empty(len(queries), dtype=np.int64)
    n_eff = _threads(n_jobs)
    no_envelope = np.empty((0, 0, 0))
    for n in np.unique(q_len):
        members = np.flatnonzero(q_len == n)
        table, _, p_ids = radius_table(window, np.array([n]), plen)
        radii = np.ascontiguousarray(table[0, p_ids])
        if prune:
            upper, lower = _envelopes(pflat_lb, poff, int(n), radii)
        else:
            upper = lower = no_envelope
        n_blocks = min(len(members), 1 if n_eff == 1 else 4 * n_eff)
        blocks = np.array_split(members, n_blocks)
        results = in_threads([
            delayed(_search_block)([queries[i] for i in block], pflat, poff,
                                   radii, upper, lower, prune, kind, weight,
                                   n_lb, exclude[block])
            for block in blocks], n_jobs)
        for block, (idx, cost, runs) in zip(blocks, results):
            indices[block] = idx
            costs[block] = cost
            n_runs[block] = runs
    return indices, costs, n_runs


def open_end_radii(window, x_lengths, y_lengths):
    """``(n_x, n_y)`` Sakoe-Chiba radii of open-end pairs
    (:func:`~skpih._utils.validation.check_window` of each pair's lengths)."""
    table, x_ids, y_ids = radius_table(window, x_lengths, y_lengths)
    return np.ascontiguousarray(table[np.ix_(x_ids, y_ids)])


def open_end_cdist(x_tr, y_tr, window, kind, weight, n_jobs):
    """Open-end accumulated costs ``(n_x, n_y)``: every ``x_tr[i]`` as a
    whole against the best prefix of ``y_tr[j]``
    (:mod:`skpih._kernels.open_end`)."""
    from .._kernels.open_end import block

    weight = float(weight)  # one kernel signature
    xflat, xoff, xlen = pack(x_tr)
    yflat, yoff, ylen = pack(y_tr)
    radii = open_end_radii(window, xlen, ylen)
    return rows_in_parallel(
        lambda start, stop: block(xflat, xoff, yflat, yoff, radii, start, stop,
                                  kind, weight),
        xlen * ylen.sum(), ylen.size, n_jobs)
