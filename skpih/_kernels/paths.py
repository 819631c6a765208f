"""Optimal DTW alignment paths through direction codes (numba, private).

The alignment (:func:`aligned_path`) is the anti-diagonal sweep of
:mod:`.sweep` (the same local costs, the same ``cost + min(diagonal, up,
left)``, the same band), so every accumulated cost is bit for bit that of the
distance kernels and of tslearn. Instead of storing the ``(n, m)`` matrix of
float costs, the sweep records the direction of each computed cell's best
predecessor in one byte, with tslearn's tie-breaking (diagonal, then up, then
left), the codes of a diagonal right after those of the one before, and the
path is followed back through these codes: tslearn's paths, at an eighth of
the memory traffic (less with pruning: only the cells computed are stored)
and with contiguous writes only. It is the one path
extraction of the package: :func:`skpih.metrics.dtw_path` and DBA's
alignments both use it.

One compiled call (:func:`align_all`) aligns all trajectories of a DBA
step; from the second step on, each trajectory's previous path bounds its
new optimum, and the cells above that bound are pruned (exactly: see
:func:`aligned_path`).
"""

import numpy as np
from numba import njit

from .cost import DEPENDENT, INF, PER_CHANNEL, cell_cost, pose_costs, squared_costs
from .sweep import diagonal_rows, lane_layouts

DIAG, UP, LEFT = 0, 1, 2

#: Relative slack of the pruning bounds: a path's cost summed in another
#: order may round below the dynamic programme's value of it.
BOUND_SLACK = 1e-9


@njit(cache=True, nogil=True)
def relax_diagonal_bounded(c, d0, d1, d2, lo, cnt, up, left, bound):
    """Accumulated costs of one diagonal, rows ``lo .. lo + cnt - 1``.

    ``d2 = c + min(diag, up, left)`` from the previous diagonals ``d0`` and
    ``d1`` (diagonal ``d0[lo + t]``, up ``d1[up + t]``, left ``d1[left +
    t]``: in the sweep's frame "up" is ``d1[i]`` and "left" ``d1[i + 1]``,
    and they trade places in the first series' frame, see
    :func:`aligned_path`), local costs ``c[:cnt]``. A cell whose
    accumulated cost exceeds ``bound`` is set to ``inf`` (pruned). Unsigned
    indices, as in :func:`skpih._kernels.cost.squared_costs`.
    """
    one = np.uint64(1)
    for t in range(cnt):
        x = d0[lo + t]
        y = d1[up + t]
        z = d1[left + t]
        best = y if y < x else x
        best = z if z < best else best
        value = c[t] + best
        d2[lo + one + t] = value if value <= bound else INF


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def path_cost(a, b, path, n_steps, kind, weight):
    """Sum of the local costs of ``a`` against ``b`` along ``path[:n_steps]``
    (:func:`skpih._kernels.cost.cell_cost`: the operations of the sweeps),
    from the end of the path back."""
    total = 0.0
    for s in range(n_steps):
        total += cell_cost(a[path[s, 0]], b[path[s, 1]], kind, weight)
    return total


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def aligned_path(a, b, radius, kind, weight, codes, path, bound):
    """Optimal DTW path between ``a`` (n_a, d) and ``b`` (n_b, d).

    Parameters
    ----------
    a, b : ndarray
        float64 C-contiguous series; "up" is a step back in ``a`` (the
        barycenter, in DBA).
    radius : int
        Sakoe-Chiba radius, ``-1`` for none.
    kind : int
        ``DEPENDENT`` (squared Euclidean) or ``POSE`` (QDTW) local cost.
    weight : float
        Orientation weight of ``POSE``.
    codes : int8 ndarray of at least ``(n_a + n_b - 1) * min(n_a, n_b)``
        Workspace: the direction code of every computed cell, diagonal by
        diagonal (the cells computed, at most that many).
    path : int64 ndarray of at least ``(n_a + n_b - 1, 2)``
        Receives the path, from ``(n_a - 1, n_b - 1)`` back to ``(0, 0)``,
        as ``(index in a, index in b)``.
    bound : float
        An upper bound of the optimal cost (``inf``: none), e.g. the cost of
        any warping path. Cells whose accumulated cost exceeds it cannot be
        on the optimal path nor tie with a cell of it (costs only grow
        along a path), so they are pruned: set to ``inf``, and each
        diagonal is computed only over the rows that a finite cell of the
        two previous diagonals can reach (PrunedDTW, Silva and Batista,
        2016). Cost and path are exactly those without a bound; if the
        bound is below the optimum after all, the sweep runs again without.

    Returns
    -------
    cost : float
        The accumulated cost of the end cell.
    n_steps : int
        The number of rows of ``path`` written.
    n_cells : int
        The number of cells computed (over both sweeps if the bound was
        too low).
    """
    swap = a.shape[0] > b.shape[0]
    # the sweep runs over the shorter series x (rows) and the longer y
    one = np.zeros(1, dtype=np.int64)
    # False (one lane per channel set); computed, not a constant, so that
    # numba compiles lane_layouts once for all its callers
    per_channel = kind == PER_CHANNEL
    if swap:
        n, m = b.shape[0], a.shape[0]
        at, br = lane_layouts(b, one, n, a, one, m, per_channel)
    else:
        n, m = a.shape[0], b.shape[0]
        at, br = lane_layouts(a, one, n, b, one, m, per_channel)
    # the codes of each diagonal's computed rows, one diagonal after the
    # other (only the cells computed, contiguous): the code of row i of
    # diagonal k is codes[base[k] + i]
    base = np.empty(n + m - 1, dtype=np.int64)
    # "up" and "left" of the codes, in d1, relative to a diagonal's first row
    up = np.uint64(1 if swap else 0)
    left = np.uint64(0 if swap else 1)
    unit = np.uint64(1)
    positions = kind == DEPENDENT and at.shape[0] == 3
    c = np.empty(n + 1)
    total = INF
    n_cells = 0
    for attempt in range(2):
        d0 = np.full(n + 2, INF)
        d1 = np.full(n + 2, INF)
        d2 = np.full(n + 2, INF)
        d0[0] = 0.0
        pos = 0
        # rows of the finite cells of the two previous diagonals; the
        # boundary cell before (0, 0) is row -1 of diagonal -1
        lo1, hi1 = -1, -1
        lo0, hi0 = n, -2
        for k in range(n + m - 1):
            if lo1 > hi1 and lo0 > hi0:
                break  # every path is pruned: the bound was too low
            ilo, ihi = diagonal_rows(k, n, m, radius)
            ilo = max(ilo, min(lo1, lo0 + 1))
            ihi = min(ihi, max(hi1 + 1, hi0 + 1))
            lo0, hi0 = lo1, hi1
            if ihi < ilo:
                # no cell here (a narrow band, or all pruned): the next two
                # diagonals read only inf from this one
                d2[:] = INF
                lo1, hi1 = n, -2
                d0, d1, d2 = d1, d2, d0
                continue
            cnt = ihi - ilo + 1
            n_cells += cnt
            base[k] = pos - ilo
            d2[ilo] = INF
            d2[ihi + 2] = INF
            # two loops written out here, with unsigned indices: called as
            # functions (or inlined by numba) they took a third longer on
            # DBA's pruned diagonals (about 30 cells each)
            lo = np.uint64(ilo)
            ucnt = np.uint64(cnt)
            if positions:
                # relax_diagonal_bounded with the local costs of three
                # channels computed in its loop (squared_costs' operations)
                off = np.uint64(m - 1 - k + ilo)
                for t in range(ucnt):
                    e0 = at[0, lo + t] - br[0, off + t]
                    e1 = at[1, lo + t] - br[1, off + t]
                    e2 = at[2, lo + t] - br[2, off + t]
                    cost = e0 * e0
                    cost += e1 * e1
                    cost += e2 * e2
                    x = d0[lo + t]
                    y = d1[lo + up + t]
                    z = d1[lo + left + t]
                    best = y if y < x else x
                    best = z if z < best else best
                    value = cost + best
                    d2[lo + unit + t] = value if value <= bound else INF
            else:
                if kind == DEPENDENT:
                    squared_costs(at, br, lo, np.uint64(m - 1 - k + ilo),
                                  ucnt, c)
                else:
                    pose_costs(at, br, ilo, cnt, m - 1 - k + ilo, weight, c)
                relax_diagonal_bounded(c, d0, d1, d2, lo, ucnt, lo + up,
                                       lo + left, bound)
            # the codes, apart from the recurrence (a loop that vectorises
            # better): the first of (diag, up, left) equal to their minimum,
            # tslearn's tie-breaking
            first = np.uint64(pos)
            for t in range(ucnt):
                x = d0[lo + t]
                y = d1[lo + up + t]
                z = d1[lo + left + t]
                take_up = y < x
                best = y if take_up else x
                code = np.int8(UP) if take_up else np.int8(DIAG)
                codes[first + t] = np.int8(LEFT) if z < best else code
            pos += cnt
            lo1, hi1 = ilo, ihi
            while lo1 <= hi1 and d2[lo1 + 1] == INF:
                lo1 += 1
            while hi1 >= lo1 and d2[hi1 + 1] == INF:
                hi1 -= 1
            if lo1 > hi1:
                lo1, hi1 = n, -2
            d0, d1, d2 = d1, d2, d0
        else:
            total = d1[n]
        if total < INF or bound == INF:
            break
        bound = INF
    # follow the codes back; (i, j) in the sweep's frame
    i, j = n - 1, m - 1
    s = 0
    while True:
        if swap:
            path[s, 0] = j
            path[s, 1] = i
        else:
            path[s, 0] = i
            path[s, 1] = j
        s += 1
        if i == 0 and j == 0:
            break
        if i == 0:
            j -= 1
        elif j == 0:
            i -= 1
        else:
            code = codes[base[i + j] + i]
            if code == DIAG:
                i -= 1
                j -= 1
            elif (code == UP) != swap:
                i -= 1
            else:
                j -= 1
    return total, s, n_cells


@njit(cache=True, nogil=True)
def align_all(barycenter, data, offsets, radii, kind, weight, paths,
              n_steps, bounds, costs):
    """Align every trajectory to ``barycenter``, in place.

    Trajectory ``k`` is ``data[offsets[k]:offsets[k + 1]]``, aligned with
    the Sakoe-Chiba radius ``radii[k]``. ``paths[k, :n_steps[k]]`` is its
    path (see :func:`aligned_path`) and ``costs[k]`` its accumulated cost.
    A path already there (``n_steps[k] > 0``: the alignment to the previous
    barycenter of DBA) bounds the new optimum by its cost under the new
    barycenter, which prunes most cells; without one, ``bounds[k]`` does
    (``inf``: no bound). Returns the number of cells computed. With one
    trajectory, ``n_steps[0] = 0`` and ``bounds[0] = inf``, it is the optimal
    path of one pair (:func:`skpih.metrics.dtw_path`).
    """
    n_b = barycenter.shape[0]
    m_max = 0
    for k in range(offsets.shape[0] - 1):
        m_max = max(m_max, offsets[k + 1] - offsets[k])
    codes = np.empty((n_b + m_max - 1) * min(n_b, m_max), dtype=np.int8)
    n_cells = 0
    for k in range(offsets.shape[0] - 1):
        x = data[offsets[k]:offsets[k + 1]]
        bound = bounds[k] * (1.0 + BOUND_SLACK)
        if n_steps[k] > 0:
            bound = path_cost(barycenter, x, paths[k], n_steps[k], kind,
                              weight) * (1.0 + BOUND_SLACK)
        costs[k], n_steps[k], cells = aligned_path(
            barycenter, x, radii[k], kind, weight, codes, paths[k], bound)
        n_cells += cells
    return n_cells
