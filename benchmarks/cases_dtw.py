"""Cases on the DTW kernels: (1) pairwise, (2) single pair, (3) per-axis,
(4) QDTW, (7) window curves, (9) n_jobs speed-up.

Every case function takes ``(cfg, peers)`` and returns a list of
:class:`harness.Row`.
"""

import numpy as np

from . import peers as P
from .config import band_cells, random_poses, random_walks
from .harness import measure, peer_impls, skpih_impl

_METRICS = "skpih.metrics"


def _rng(cfg, offset):
    return np.random.default_rng(cfg.seed + offset)


def _calling(*args, post=float, **kwargs):
    """The ``build`` of :func:`harness.skpih_impl` that times
    ``f(*args, **kwargs)`` and compares ``post`` of its result."""
    return lambda f: ((lambda: f(*args, **kwargs)), post)


def _pair(cfg, length, offset=2):
    walks = random_walks(_rng(cfg, offset), 2, length, 3)
    return np.ascontiguousarray(walks[0]), np.ascontiguousarray(walks[1])


def case_pairwise(cfg, peers):
    """(1) ``cdist_dtw(X)`` of N random walks against the peers' pairwise matrices."""
    N, n, d = cfg.pairwise_shape
    X = random_walks(_rng(cfg, 1), N, n, d)
    size = f"{N} x {n} x {d}, {N * (N - 1) // 2} pairs"
    cells = N * (N - 1) / 2 * n * n
    impls = [skpih_impl("skpih", "skpih", _METRICS, "cdist_dtw",
                        _calling(X, post=np.asarray))]
    impls += peer_impls(peers, P.PAIRWISE, X)
    return measure("pairwise", size, impls, cfg, n_cells=cells)


def _kernel_only(a, b, radius):
    """skpih's DTW kernel without the public function's validation
    (``skpih._kernels.sweep.pair_cost``, the no-validation entry point
    documented in ``skpih._kernels``)."""
    r = -1 if radius is None else radius

    def build(f):
        kind = _kernel_kind()
        return (lambda: f(a, b, r, np.inf, kind, 0.0)), lambda v: float(np.sqrt(v))

    return skpih_impl(
        "skpih kernel only (no validation)", "reference", "skpih._kernels.sweep",
        "pair_cost", build,
        note="the kernel alone: the cost of the public call's input checks")


def _kernel_kind():
    from skpih._kernels.cost import DEPENDENT

    return DEPENDENT


def case_single(cfg, peers):
    """(2) ``dtw(a, b)`` on one pair of long random walks."""
    n = cfg.pair_length
    a, b = _pair(cfg, n)
    impls = [skpih_impl("skpih", "skpih", _METRICS, "dtw",
                        _calling(a, b)),
             _kernel_only(a, b, None)]
    impls += peer_impls(peers, P.PAIR, a, b)
    return measure("single", f"{n} x {n} x 3", impls, cfg, n_cells=n * n)


def case_per_axis(cfg, peers):
    """(3) ``dtw_per_axis`` (Eq. 3, fused) vs three 1-D DTWs with each peer, and
    vs one dependent skpih ``dtw`` of the same pair."""
    n = cfg.pair_length
    a, b = _pair(cfg, n)

    def three_1d(f):
        axes = [(np.ascontiguousarray(a[:, k]), np.ascontiguousarray(b[:, k]))
                for k in range(3)]
        return (lambda: float(np.sqrt(sum(f(x, y) ** 2 for x, y in axes)))), float

    impls = [
        skpih_impl("skpih dtw_per_axis", "skpih", _METRICS, "dtw_per_axis",
                   _calling(a, b)),
        skpih_impl("skpih dtw (dependent, same pair)", "reference", _METRICS, "dtw",
                   _calling(a, b, post=None),
                   note="one multivariate DTW of the same pair"),
        skpih_impl("skpih 3 x 1-D dtw", "reference", _METRICS, "dtw", three_1d,
                   note="three separate passes"),
    ]
    impls += peer_impls(peers, P.PER_AXIS, a, b, note="three 1-D DTWs")
    return measure("per_axis", f"{n} x {n} x 3", impls, cfg, n_cells=n * n)


def case_qdtw(cfg, peers):
    """(4) ``qdtw`` on 7-channel poses; no peer has it. For reference, skpih's
    ``dtw`` on the same pair: its 7 raw channels (the same data, not
    orientation-aware) and its 3 positions."""
    n = cfg.pose_length
    rng = _rng(cfg, 4)
    a, b = random_poses(rng, n), random_poses(rng, n)
    pa, pb = np.ascontiguousarray(a[:, :3]), np.ascontiguousarray(b[:, :3])
    impls = [
        skpih_impl("skpih qdtw", "skpih", _METRICS, "qdtw",
                   _calling(a, b)),
        skpih_impl("skpih dtw (7 raw channels)", "reference", _METRICS, "dtw",
                   _calling(a, b, post=None),
                   note="the same pair, not orientation-aware"),
        skpih_impl("skpih dtw (3 positions)", "reference", _METRICS, "dtw",
                   _calling(pa, pb, post=None),
                   note="the positions of the same pair"),
    ]
    impls += peer_impls(peers, {})
    return measure("qdtw", f"{n} x {n} x 7 (poses)", impls, cfg, n_cells=n * n)


def case_window(cfg, peers):
    """(7) cost of one pair against the Sakoe-Chiba radius r in samples
    (``dtw(a, b, radius=r)``; O(n r)), at each pair length; radii from 0 to
    the full band (no window). The peers get the same band: tslearn's
    ``sakoe_chiba_radius=r``, aeon's ``window=r / n`` (a fraction) and
    dtaidistance's ``window=r + 1``."""
    rows = []
    for n in cfg.window_lengths:
        a, b = _pair(cfg, n, offset=7)
        for radius in cfg.window_radii:
            if radius is not None and radius >= n:
                continue
            label = "none" if radius is None else str(radius)
            impls = [skpih_impl("skpih", "skpih", _METRICS, "dtw",
                                _calling(a, b, radius=radius)),
                     _kernel_only(a, b, radius)]
            impls += peer_impls(peers, P.PAIR, a, b, radius)
            group_rows = measure("window", f"{n} x {n} x 3, r = {label}", impls,
                                 cfg, group=f"n={n}, r={label}",
                                 n_cells=band_cells(n, n, radius))
            for row in group_rows:
                row.extra["radius"] = radius
                row.extra["length"] = n
            rows += group_rows
    return rows


def case_n_jobs(cfg, peers):
    """(9) ``cdist_dtw`` with ``n_jobs=1`` and ``n_jobs=2`` (threads, GIL released).

    Only skpih: the peers' parallel modes (numba/OpenMP threads) are pinned
    to one thread by run.py for the single-thread cases. The speed-up is on
    the wall clock (CPU time adds up the threads).
    """
    N, n, d = cfg.pairwise_shape
    X = random_walks(_rng(cfg, 1), N, n, d)
    size = f"{N} x {n} x {d}, {N * (N - 1) // 2} pairs"
    cells = N * (N - 1) / 2 * n * n
    impls = [
        skpih_impl(f"skpih n_jobs={jobs}", "skpih" if jobs == 1 else "reference",
                   _METRICS, "cdist_dtw",
                   _calling(X, n_jobs=jobs, post=np.asarray))
        for jobs in (1, 2)
    ]
    rows = measure("n_jobs", size, impls, cfg, n_cells=cells)
    if len(rows) == 2 and rows[0].ok and rows[1].ok:
        # wall clock whatever cfg.clock: CPU time adds up the threads
        rows[1].extra["speedup_n_jobs"] = rows[0].median_wall_s / rows[1].median_wall_s
        rows[1].note = f"speed-up over n_jobs=1: {rows[1].extra['speedup_n_jobs']:.2f}x"
    return rows
