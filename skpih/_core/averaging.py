"""Averaging trajectories on validated arrays (private, no validation).

:class:`AveragingSpec` holds every parameter of one average; its
:meth:`~AveragingSpec.average` serves :func:`skpih.barycenters.dba`,
:func:`skpih.clustering.dtw_kmeans` and the classifiers alike. The two ways
of the paper's section 2.2: :func:`mean_trajectory` (arithmetic mean after
RBF resampling, quaternions by Markley's method) and :func:`dba` (DTW
barycenter averaging, Petitjean et al. 2011, normalised afterwards by RBF);
:func:`dba_core` is DBA on raw arrays.
"""

from dataclasses import dataclass
from numbers import Integral
from typing import NamedTuple

import numpy as np
from sklearn.utils import check_random_state

from .._kernels.cost import DEPENDENT, POSE
from .._kernels.dba import accumulate_barycenter, accumulate_pose_barycenter
from .._kernels.paths import align_all
from .._utils.layouts import POSITION, QUATERNION
from .._utils.params import check_window, needs_poses
from .distances import KIND, accumulated_cdist
from .quaternion import (
    canonical_sign,
    make_continuous,
    markley_mean,
    mean_orientation,
    unit,
)
from .rbf import resample


@dataclass(frozen=True)
class AveragingSpec:
    """How a set of validated trajectories is averaged into one trajectory.

    The parameters of :func:`skpih.barycenters.dba` and
    :func:`skpih.barycenters.mean_trajectory` (see there); a frozen value, so
    it hashes (and caches) as the set of its fields. ``n_kernels`` and
    ``n_waypoints`` both ``None`` turn the RBF resampling off: DBA then
    returns the barycenter at the length of its initial barycenter, the mean
    needs trajectories of one length (the public functions check that the two
    are None together).
    """

    averaging: str = "dba"
    max_iter: int = 30
    tol: float = 1e-5
    window: object = None
    orientation: str = "markley"
    n_kernels: int = 25
    n_waypoints: int = 150
    parametrization: str = "time"
    orientation_weight: float = 1.0

    @property
    def resampling(self):
        """Whether the average is RBF-resampled to ``n_waypoints``."""
        return self.n_kernels is not None

    def average(self, trajectories, layout, memory=None, init=None):
        """The average ``(n_waypoints, d)`` of ``trajectories``, internal order.

        The mean, or DBA from the medoid (deterministic: no seed) through
        ``memory`` (an object with the ``joblib.Memory`` interface, or None).
        ``init``: DBA from this validated barycenter instead of the medoid
        (not cached); ignored by the mean. Without resampling the result has
        the length of the medoid (or of ``init``), or for the mean the
        common length of the trajectories.
        """
        return self.average_run(trajectories, layout, memory, init)[0]

    def average_run(self, trajectories, layout, memory=None, init=None):
        """``(average, support, n_iter)``: :meth:`average`, for DBA the
        barycenter before its RBF normalisation (None for the mean) and the
        number of DBA iterations run (0 for the mean)."""
        if self.averaging == "mean":
            return mean_trajectory(trajectories, layout, self.n_kernels,
                                   self.n_waypoints, self.parametrization), None, 0
        if init is not None:
            run = dba(trajectories, layout, self, init)
            return run.result, run.support, run.n_iter
        return self.average_and_support(trajectories, layout, memory)

    def average_and_support(self, trajectories, layout, memory=None):
        """``(average, support, n_iter)`` of :meth:`average_run` from the
        medoid, through ``memory``."""
        if self.averaging == "mean":
            return self.average_run(trajectories, layout)
        if memory is None:
            return medoid_dba(trajectories, layout, self)
        return memory.cache(medoid_dba)(trajectories, layout, self)


def check_equal_lengths(trajectories, what="averaging='mean'", name=None,
                        indices=None):
    """Refuse trajectories of different lengths (no resampling to align them);
    the error names them ``name[i]`` (default: "trajectory i"), ``i`` from
    ``indices`` if given (their positions in ``name``)."""
    n = trajectories[0].shape[0]
    positions = range(len(trajectories)) if indices is None else indices
    for i, t in zip(positions, trajectories):
        if t.shape[0] != n:
            zero = positions[0]
            first, other = ((f"{name}[{zero}]", f"{name}[{i}]")
                            if name is not None
                            else (f"trajectory {zero}", f"trajectory {i}"))
            raise ValueError(
                f"{what} without RBF resampling (n_kernels=None, "
                f"n_waypoints=None) averages sample by sample, so it needs "
                f"trajectories of one length: {first} has {n} samples, "
                f"{other} has {t.shape[0]}. Resample them (integer "
                "n_kernels and n_waypoints) or use averaging='dba'."
            )


def mean_trajectory(trajectories, layout, n_kernels, n_waypoints,
                    parametrization):
    """Mean trajectory of validated internal trajectories (internal order).

    ``n_kernels=None`` (no resampling): the mean sample by sample of
    trajectories of one length.
    """
    return _mean_of(_stacked(trajectories, layout, n_kernels, n_waypoints,
                             parametrization), layout)


def _stacked(trajectories, layout, n_kernels, n_waypoints, parametrization):
    """The trajectories as the mean averages them: resampled (or of one
    length), stacked ``(n, n_waypoints, d)``."""
    if n_kernels is None:
        check_equal_lengths(trajectories)
        return np.stack(trajectories)
    return np.stack([
        resample(t, n_kernels, n_waypoints, parametrization, layout)
        for t in trajectories
    ])


def _mean_of(stacked, layout):
    mean = stacked.mean(axis=0)
    if layout == "pose":
        mean[:, QUATERNION] = mean_orientation(stacked[:, :, QUATERNION])
    return mean


def leave_one_out_averages(spec, trajectories, layout, start):
    """The average of ``trajectories`` without each one in turn.

    The mean of the others, exactly as :meth:`AveragingSpec.average` gives
    it (each trajectory resampled once); or DBA of the others warm-started
    from the average of all, ``start = (average, support)`` as
    :meth:`AveragingSpec.average_and_support` gives them: from the support
    or, if None, the average itself (internal order). That start lies close
    to each leave-one-out barycenter, so DBA needs fewer updates than from
    the medoid.
    """
    if spec.averaging == "mean":
        stacked = _stacked(trajectories, layout, spec.n_kernels,
                           spec.n_waypoints, spec.parametrization)
        return [_mean_of(np.delete(stacked, i, axis=0), layout)
                for i in range(len(trajectories))]
    average, support = start
    return [dba(trajectories[:i] + trajectories[i + 1:], layout, spec,
                average, support=support).result
            for i in range(len(trajectories))]


def converged(previous, cost, tol):
    """Relative decrease of the cost below ``tol`` (or nothing left to fit)."""
    return previous <= 0.0 or previous - cost < tol * previous


class Aligner:
    """One DBA step: align every trajectory to a barycenter, then update.

    The trajectories are packed once; calling with a barycenter returns the
    total cost (sum of squared DTW distances) and a function computing the
    updated barycenter: the mean of the samples aligned to each barycenter
    sample. The paths of a call bound (and so prune) the next call's
    alignments; the barycenter keeps its length across calls.
    """

    kind = DEPENDENT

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
        align_all(barycenter, self.data, self.offsets, self.radii,
                   self.kind, self.orientation_weight, self.paths,
                   self.n_steps, self.bounds, costs)
        return float(costs.sum())

    def __call__(self, barycenter):
        return self._align(barycenter), self.updater(barycenter)[1]

    def updater(self, barycenter):
        """``(None, update)`` from the current alignments (``n_steps``)."""
        sums, counts = accumulate_barycenter(barycenter, self.data, self.offsets,
                                       self.paths, self.n_steps)
        return None, lambda: sums / counts[:, None]


class PoseAligner(Aligner):
    """One QDTW DBA step: aligned positions averaged, quaternions by Markley."""

    kind = POSE

    def __call__(self, barycenter):
        return self._align(barycenter), self.updater(barycenter)[1]

    def updater(self, barycenter):
        sums, quaternions, weights = accumulate_pose_barycenter(
            barycenter.shape[0], self.data, self.offsets, self.paths,
            self.n_steps,
        )

        def update():
            out = np.empty_like(barycenter)
            out[:, POSITION] = sums / weights.sum(axis=1)[:, None]
            # normalised first, as the public markley_mean does
            out[:, QUATERNION] = markley_mean(unit(quaternions, "q"), weights)
            return out

        return None, update


def dba_core(trajectories, init, max_iter, tol, radius,
              orientation_weight=None, bounds=None, return_n_iter=False):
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
    return_n_iter : bool, default=False
        Also return ``n_iter``, the number of updates computed and
        evaluated (accepted or rejected), 1 to ``max_iter``.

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
    n_iter : int
        Only with ``return_n_iter``.
    """
    radii = np.array(np.broadcast_to(np.asarray(radius, dtype=np.int64),
                                     (len(trajectories),)))
    barycenter = candidate = np.array(init, dtype=np.float64, order="C",
                                      copy=True)
    if orientation_weight is None:
        step = Aligner(trajectories, radii, barycenter.shape[0],
                        bounds=bounds)
    else:
        step = PoseAligner(trajectories, radii, barycenter.shape[0],
                            orientation_weight, bounds)
    costs = []
    for iteration in range(max_iter + 1):
        cost, update = step(candidate)
        if costs and cost > costs[-1]:
            break  # reject an update that increases the cost
        barycenter = candidate
        costs.append(cost)
        if iteration == max_iter or (
            iteration > 0 and converged(costs[-2], costs[-1], tol)
        ):
            break
        candidate = update()
    if return_n_iter:
        return barycenter, costs, max(iteration, 1)
    return barycenter, costs


def initial_barycenter(init, channels, window, metric, orientation_weight,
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
            costs = accumulated_cdist(channels, channels, True, window,
                                       KIND[metric], float(orientation_weight),
                                       None)
            index = medoid_index(channels, costs.sum(axis=1))
            bounds = costs[index]
    else:
        index = int(init)
        if not 0 <= index < n:
            raise ValueError(
                f"init={index} is not a trajectory index: X holds {n} "
                f"trajectories (valid indices 0 to {n - 1})."
            )
    return channels[index], bounds


def medoid_index(trajectories, sums):
    """Index of the medoid, independent of the order of the trajectories.

    Sums equal to rounding (two trajectories always tie) are broken by the
    content of the trajectories: the longest, then the smallest in byte order.
    """
    best = sums.min()
    tied = np.flatnonzero(sums <= best + 1e-12 * max(best, 1e-300))
    return int(min(tied, key=lambda i: (-trajectories[i].shape[0],
                                        trajectories[i].tobytes())))


def medoid_dba(trajectories, layout, spec):
    """DBA from the medoid (deterministic): ``(result, support, n_iter)``,
    the result in internal order, the barycenter before its RBF
    normalisation and the iterations run (see :func:`dba`)."""
    run = dba(trajectories, layout, spec, "medoid")
    return run.result, run.support, run.n_iter


class DBARun(NamedTuple):
    """The outcome of :func:`dba`: the result (internal order), the costs
    (see :func:`dba_core`), the support (the barycenter before its RBF
    normalisation, in the channels DBA aligns) and the iterations run."""

    result: np.ndarray
    costs: list
    support: np.ndarray
    n_iter: int


def _dba_channels(trajectories, layout, qdtw):
    """The channels DBA aligns: positions of poses averaged with
    ``"markley"``, else every channel."""
    if layout == "pose" and not qdtw:
        return [np.ascontiguousarray(t[:, POSITION]) for t in trajectories]
    return trajectories


def dba(trajectories, layout, spec, init, random_state=None, *, support=None):
    """DBA of validated internal trajectories: a :class:`DBARun`.

    ``init`` is ``"medoid"``, ``"random"``, an index, or a validated
    initial barycenter (internal order, the channels of the data).
    ``support``, if given, replaces it: a barycenter in the channels DBA
    aligns (positions only for poses averaged with ``"markley"``), such as
    the support of a previous DBA.
    """
    qdtw = spec.orientation == "qdtw"
    if qdtw and layout != "pose":
        raise needs_poses("orientation='qdtw'", layout,
                          advice="Use orientation='markley' for them.")
    window = spec.window
    channels = _dba_channels(trajectories, layout, qdtw)
    bounds = None
    if support is not None:
        start = support
    elif isinstance(init, (str, Integral)):
        start, bounds = initial_barycenter(
            init, channels, window, "qdtw" if qdtw else "dtw",
            spec.orientation_weight, random_state,
        )
    else:
        start = init
        if layout == "pose" and not qdtw:
            start = np.ascontiguousarray(start[:, POSITION])
    radii = [check_window(window, start.shape[0], t.shape[0]) for t in channels]
    barycenter, costs, n_iter = dba_core(
        channels, start, spec.max_iter, spec.tol, radii,
        spec.orientation_weight if qdtw else None, bounds, return_n_iter=True,
    )
    result = _normalised(barycenter, trajectories, channels, radii,
                         layout, qdtw, spec)
    return DBARun(result, costs, barycenter, n_iter)


def _resampled_quaternions(trajectories, spec):
    """The quaternions of pose trajectories RBF-resampled, stacked
    ``(n, n_waypoints, 4)``."""
    return np.stack([
        resample(t, spec.n_kernels, spec.n_waypoints, spec.parametrization,
                 "pose")[:, QUATERNION] for t in trajectories
    ])


def _normalised(barycenter, trajectories, channels, radii, layout, qdtw, spec,
                quaternions=None):
    """DBA's result from its barycenter (modified in place): RBF-resampled
    to ``n_waypoints`` (poses averaged with ``"markley"`` take the mean
    orientation of the resampled trajectories, ``quaternions`` if given, as
    :func:`_resampled_quaternions` gives them), or :func:`unresampled`."""
    n_kernels, n_waypoints = spec.n_kernels, spec.n_waypoints
    parametrization = spec.parametrization
    if not spec.resampling:
        return unresampled(barycenter, trajectories, channels, radii, layout,
                           qdtw)
    if qdtw:
        barycenter[:, QUATERNION] = make_continuous(barycenter[:, QUATERNION])
        result = resample(barycenter, n_kernels, n_waypoints, parametrization,
                          "pose")
        result[:, QUATERNION] = canonical_sign(
            make_continuous(result[:, QUATERNION])
        )
    elif layout == "pose":
        positions = resample(barycenter, n_kernels, n_waypoints,
                             parametrization, "position")
        if quaternions is None:
            quaternions = _resampled_quaternions(trajectories, spec)
        result = np.hstack([positions, mean_orientation(quaternions)])
    else:
        result = resample(barycenter, n_kernels, n_waypoints, parametrization,
                          layout)
    return result


def unresampled(barycenter, trajectories, channels, radii, layout, qdtw):
    """DBA's result without RBF resampling, at the barycenter's length.

    Poses averaged with ``orientation="markley"`` (DBA of the positions) get
    the Markley mean of the quaternions aligned to each barycenter sample by
    the positions' final alignment; quaternions are then made continuous
    and canonically signed, as with resampling.
    """
    if layout != "pose":
        return barycenter
    if qdtw:
        result = barycenter.copy()
    else:
        step = Aligner(channels, np.asarray(radii, dtype=np.int64),
                       barycenter.shape[0])
        step._align(barycenter)
        _, quaternions, weights = accumulate_pose_barycenter(
            barycenter.shape[0], np.ascontiguousarray(np.concatenate(trajectories)),
            step.offsets, step.paths, step.n_steps,
        )
        result = np.empty((barycenter.shape[0], 7))
        result[:, POSITION] = barycenter
        result[:, QUATERNION] = markley_mean(unit(quaternions, "q"), weights)
    result[:, QUATERNION] = canonical_sign(make_continuous(result[:, QUATERNION]))
    return result
