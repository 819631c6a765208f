"""How a classifier compares trajectories (private).

A comparison is a frozen value of the parameters that shape it: it embeds
trajectories as they are compared (resampled paths, or RBF weights) and
computes distances between embedded sets. Being a value, it keys the cache
of a class's fit (:func:`~skpih.classification._prototypes.fit_class`).
``n_jobs`` (threads) is passed to each call: it changes no result.
"""

from dataclasses import dataclass

import numpy as np

from .._core.distances import cdist, metric_channels, nearest
from .._core.rbf import encode, resample, weight_cdist

#: Up to this many candidates the nearest is the argmin of all distances:
#: the matrix kernel computes eight pairs at once, the pruned search fewer
#: (its batches grow from one, and the same costs, bit for bit), and few
#: candidates leave little to prune.
FEW = 16


def argmin(distances, exclude=None):
    """``(indices, distances)`` of each row's smallest entry (ties: the
    lowest index), the entry ``exclude[i]`` of row ``i`` left out where it
    is not -1 (unless it is the row's only one)."""
    distances = np.array(distances, dtype=np.float64)
    if exclude is not None and distances.shape[1] > 1:
        rows = np.flatnonzero(np.asarray(exclude) >= 0)
        distances[rows, np.asarray(exclude)[rows]] = np.inf
    indices = np.argmin(distances, axis=1)
    return indices, distances[np.arange(distances.shape[0]), indices]


def flipped(trajectories):
    """Poses with negated quaternions (the other sign of each rotation)."""
    return [np.hstack([t[:, :3], -t[:, 3:]]) for t in trajectories]


@dataclass(frozen=True)
class DTWComparison:
    """Trajectories compared by a DTW-family ``metric`` within ``band``,
    after RBF resampling to ``n_waypoints`` (``n_kernels`` None: as
    given). Raw DTW over the quaternion channels of poses takes the smaller
    distance of both signs of the query (it is sign invariant)."""

    metric: str
    band: object
    orientation_weight: float
    n_kernels: object
    n_waypoints: object
    parametrization: str = "time"

    def sign_ambiguous(self, layout):
        return self.metric == "dtw" and layout == "pose"

    def clustering_metric(self, layout):
        """The metric of k-means: QDTW where raw DTW depends on the sign."""
        return "qdtw" if self.sign_ambiguous(layout) else self.metric

    def embed(self, trajectories, layout):
        if self.n_kernels is None:
            return list(trajectories)
        return [resample(t, self.n_kernels, self.n_waypoints,
                         self.parametrization, layout) for t in trajectories]

    def embed_prototypes(self, prototypes, layout):
        return list(prototypes)

    def _cdist(self, Q, P, layout, n_jobs):
        return cdist(Q, P, self.metric, layout, self.band,
                     self.orientation_weight, n_jobs)

    def pairwise(self, Q, P, layout, n_jobs=None):
        distances = self._cdist(Q, P, layout, n_jobs)
        if self.sign_ambiguous(layout):
            distances = np.minimum(distances,
                                   self._cdist(flipped(Q), P, layout, n_jobs))
        return distances

    def within(self, Q, layout, n_jobs=None):
        """Distances within ``Q``, the diagonal 0 (each pair once)."""
        if not self.sign_ambiguous(layout):
            return self._cdist(Q, None, layout, n_jobs)
        distances = self.pairwise(Q, Q, layout, n_jobs)
        np.fill_diagonal(distances, 0.0)
        return distances

    def nearest(self, Q, P, layout, n_jobs=None, exclude=None):
        """``(indices, distances)`` of the nearest of ``P`` to each of
        ``Q``: a search pruned by lower bounds and early abandoning
        (exact), or among :data:`FEW` candidates or fewer the argmin of
        all distances. ``exclude``: for each query, an index of ``P`` it may
        not take (-1: none)."""
        if self.sign_ambiguous(layout) or len(P) <= FEW:
            return argmin(self.pairwise(Q, P, layout, n_jobs), exclude)
        indices, costs, _ = nearest(
            metric_channels(Q, self.metric, layout),
            metric_channels(P, self.metric, layout), self.metric, self.band,
            True, n_jobs, self.orientation_weight, exclude)
        return indices, np.sqrt(costs)


@dataclass(frozen=True)
class RBFComparison:
    """Trajectories compared through their ``n_kernels`` RBF weights: paper
    Eq. 1 + ``orientation_weight`` * Eq. 2 (poses), Eq. 1 (positions), the
    Euclidean distance of the weights (generic channels)."""

    n_kernels: int
    parametrization: str
    orientation_weight: float

    def sign_ambiguous(self, layout):
        return False

    def clustering_metric(self, layout):
        return "dtw_per_axis"

    def embed(self, trajectories, layout):
        return np.stack([encode(t, self.n_kernels, self.parametrization,
                                layout) for t in trajectories])

    embed_prototypes = embed

    def pairwise(self, Q, P, layout, n_jobs=None):
        return weight_cdist(Q, P, self.orientation_weight, layout)

    def within(self, Q, layout, n_jobs=None):
        distances = self.pairwise(Q, Q, layout)
        np.fill_diagonal(distances, 0.0)
        return distances

    def nearest(self, Q, P, layout, n_jobs=None, exclude=None):
        return argmin(self.pairwise(Q, P, layout), exclude)
