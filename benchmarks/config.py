"""Sizes of the benchmark cases and the synthetic inputs they use."""

import dataclasses

import numpy as np


@dataclasses.dataclass
class Config:
    """Sizes, repeats and seed of one benchmark run.

    The defaults are the full suite; :meth:`quick` is the
    smoke run. ``budget_s`` caps the time spent on the repeats of one timed
    call: a call that takes longer than ``budget_s / repeats`` is repeated
    fewer times (at least once after the warm-up call).
    """

    repeats: int = 5
    budget_s: float = 20.0
    #: clock of ns/cell and speed-ups: "wall" (perf_counter) or "cpu"
    #: (process_time: the process's own work, whatever else the machine runs)
    clock: str = "wall"
    seed: int = 0
    #: (1) and (9): pairwise matrix of N random walks of n samples, d channels
    pairwise_shape: tuple = (120, 150, 3)
    #: (2), (3): one pair of random walks of this length, 3 channels
    pair_length: int = 1000
    #: (4): one pair of poses (7 channels) of this length
    pose_length: int = 1000
    #: (5): DBA of N trajectories of n samples, d channels, fixed iterations
    dba_shape: tuple = (10, 500, 3)
    dba_iter: int = 10
    #: (6): number of error types of the embedded database (None = all 12)
    #: and DBA iterations of both protocols (tol=0, so both run them all)
    e2e_types: object = None
    e2e_max_iter: int = 30
    #: (7): pair lengths and Sakoe-Chiba radii (None = no window; radii of at
    #: least the length are left out); 14 is the widest radius skpih's
    #: row-by-row kernel takes for 3 channels at equal lengths
    window_lengths: tuple = (1000, 150)
    window_radii: tuple = (0, 1, 2, 5, 10, 14, 15, 25, 50, 100, 200, 400, None)
    #: (8): queries, prototype counts, series length, metric, windows
    pruning_queries: int = 1000
    pruning_prototypes: tuple = (10, 100, 1000)
    pruning_length: int = 100
    pruning_metric: str = "dtw_per_axis"
    pruning_windows: tuple = (None, 0.1)
    #: (10): length of the pair of the first-call timing; with compile_cold, a
    #: first process with an empty numba cache measures the real compile time
    compile_length: int = 100
    compile_cold: bool = True
    #: (11): ``skpih reproduce`` with its defaults: the command (None: this
    #: Python's ``-m skpih reproduce``), a first run with an empty numba
    #: cache (reproduce_cold) and this many warm runs
    reproduce_command: object = None
    #: arguments added to ``skpih reproduce`` (the defaults: none)
    reproduce_args: tuple = ()
    reproduce_cold: bool = True
    reproduce_warm_runs: int = 3
    #: (12): numbers of demonstrations (10 per class), queries, length
    scaling_sizes: tuple = (10, 30, 100, 300, 1000, 3000, 10000)
    scaling_queries: int = 200
    scaling_length: int = 100
    #: (13): splits of ``run_classification``, its configurations (None:
    #: all of ``default_configurations``) and the cluster's worker processes
    dask_repeats: int = 4
    dask_configurations: object = None
    dask_workers: int = 2
    #: (14): error types of the embedded database to fit on (None: all 12)
    temperature_types: object = None
    quick_mode: bool = False

    @classmethod
    def quick(cls, **overrides):
        """The smoke-run sizes (whole suite in well under a minute)."""
        params = dict(
            repeats=1, budget_s=5.0, pairwise_shape=(20, 60, 3), pair_length=200,
            pose_length=200, dba_shape=(4, 80, 3), dba_iter=2, e2e_types=3,
            e2e_max_iter=3, window_lengths=(200, 50), window_radii=(0, 10, 50, None),
            pruning_queries=40, pruning_prototypes=(5, 20), pruning_length=40,
            pruning_windows=(None,), compile_length=50, compile_cold=False,
            reproduce_cold=False, reproduce_warm_runs=1,
            reproduce_args=("--repeats", "2"),
            scaling_sizes=(10, 30, 100), scaling_queries=20, scaling_length=40,
            dask_repeats=2, dask_configurations=("mean-rbf", "dba-dtw"),
            temperature_types=3, quick_mode=True,
        )
        params.update(overrides)
        return cls(**params)


def random_walks(rng, n_series, length, n_channels):
    """Gaussian random walks ``(n_series, length, n_channels)``."""
    return np.cumsum(rng.standard_normal((n_series, length, n_channels)), axis=1)


def random_poses(rng, length):
    """One pose trajectory ``(length, 7)``: random-walk position (metres, mm steps)
    and a unit quaternion (scalar first) integrated from a random angular velocity."""
    from scipy.spatial.transform import Rotation

    position = np.cumsum(1e-3 * rng.standard_normal((length, 3)), axis=0)
    steps = Rotation.from_rotvec(0.02 * rng.standard_normal((length, 3)))
    rotation = Rotation.identity()
    quats = np.empty((length, 4))
    for k in range(length):
        rotation = steps[k] * rotation
        x, y, z, w = rotation.as_quat()
        quats[k] = (w, x, y, z)
    return np.hstack([position, quats])


def warped_copies(rng, prototypes, n_queries, noise=0.1):
    """Queries near the prototypes: a random prototype, time-warped and noisy.

    Each query picks a prototype at random, warps its time axis by a smooth
    monotone map ``t + a sin(pi t) / pi`` (``|a| <= 0.3``) and adds Gaussian
    noise of ``noise`` times the prototypes' per-step standard deviation.
    Returns ``(queries (n_queries, n, d), picked prototype indices)``.
    """
    n_proto, length, n_channels = prototypes.shape
    t = np.linspace(0.0, 1.0, length)
    scale = noise * np.std(np.diff(prototypes, axis=1))
    picked = rng.integers(0, n_proto, size=n_queries)
    queries = np.empty((n_queries, length, n_channels))
    for q, p in enumerate(picked):
        warp = t + rng.uniform(-0.3, 0.3) * np.sin(np.pi * t) / np.pi
        for k in range(n_channels):
            queries[q, :, k] = np.interp(warp, t, prototypes[p, :, k])
        queries[q] += scale * rng.standard_normal((length, n_channels))
    return queries, picked


def band_cells(n, m, radius):
    """Number of cells of tslearn's Sakoe-Chiba band (all cells if radius is None)."""
    if radius is None:
        return n * m
    total = 0
    for i in range(n):
        if n <= m:
            lo, hi = i - radius, i + (m - n) + radius
        else:
            lo, hi = i - (n - m) - radius, i + radius
        total += min(hi, m - 1) - max(lo, 0) + 1
    return total
