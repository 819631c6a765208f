"""DTW k-means on validated arrays (private, no validation).

Seeds by k-means++ under the metric, assignments to the nearest centroid,
centroids averaged by an :class:`~skpih._core.averaging.AveragingSpec` (see
:func:`skpih.clustering.dtw_kmeans` for the algorithm and its guarantees).
"""

from typing import NamedTuple

import numpy as np
from sklearn.utils import check_random_state

from .distances import cdist


def kmeans_plusplus(distances, n_clusters, rng):
    """Seed indices by k-means++ on a precomputed distance matrix (n, n).

    The first seed is drawn uniformly, every next one with probability
    proportional to its squared distance to the nearest seed (uniformly
    among the unchosen when all those distances are zero).
    """
    n = distances.shape[0]
    seeds = [int(rng.randint(n))]
    nearest = distances[seeds[0]] ** 2
    for _ in range(1, n_clusters):
        weights = nearest.copy()
        weights[seeds] = 0.0
        total = weights.sum()
        if total > 0:
            seed = int(rng.choice(n, p=weights / total))
        else:
            seed = int(rng.choice(np.setdiff1d(np.arange(n), seeds)))
        seeds.append(seed)
        nearest = np.minimum(nearest, distances[seed] ** 2)
    return np.array(seeds)


def assign(distances, labels):
    """Nearest centroid of each point; a tie keeps the current cluster."""
    nearest = np.argmin(distances, axis=1)
    rows = np.arange(distances.shape[0])
    keep = distances[rows, labels] <= distances[rows, nearest]
    return np.where(keep, labels, nearest)


def reseed_empty(labels, own_distance, n_clusters):
    """Move the farthest points into empty clusters.

    For each empty cluster, the point farthest from its own centroid, among
    clusters that keep at least one other member, becomes its only member.
    """
    labels = labels.copy()
    own_distance = own_distance.copy()
    for cluster in range(n_clusters):
        if np.any(labels == cluster):
            continue
        sizes = np.bincount(labels, minlength=n_clusters)
        movable = sizes[labels] > 1
        candidate = int(np.argmax(np.where(movable, own_distance, -np.inf)))
        labels[candidate] = cluster
        own_distance[candidate] = 0.0
    return labels


class KMeansResult(NamedTuple):
    """The outcome of :func:`kmeans_run`.

    ``labels``: the members of each centroid; ``centroids``: list of internal
    arrays (lengths may differ without resampling); ``distances``: ``(n,
    n_clusters)`` distances of every trajectory to the final centroids;
    ``inertia``: sum of squared distances to the own centroid; ``n_iter``:
    assignment rounds run; ``centroid_n_iter``: the DBA iterations of each
    final centroid (0 for the mean).
    """

    labels: np.ndarray
    centroids: list
    distances: np.ndarray
    inertia: float
    n_iter: int
    centroid_n_iter: tuple = ()


def kmeans_run(trajectories, layout, n_clusters, metric, spec, *, max_iter=10,
               n_init=1, random_state=None, window=None, orientation_weight=1.0,
               n_jobs=None, memory=None, init="k-means++",
               centroid_init="medoid", progress=None):
    """DTW k-means of validated trajectories, with everything it found.

    ``trajectories`` (internal order) are clustered into ``n_clusters``
    under ``metric`` (with ``window`` and ``orientation_weight``), the
    centroids averaged by ``spec`` (an
    :class:`~skpih._core.averaging.AveragingSpec`) through ``memory``; the
    best of ``n_init`` k-means++ seedings (by inertia), each run for at most
    ``max_iter`` assignment rounds, seeded by ``random_state``; and

    init : "k-means++" or list of ndarray
        Seeding by k-means++ under ``metric``, or ``n_clusters`` validated
        initial centroids (internal order): the first assignment is to them
        (every init then gives the same run, ``n_init`` is not used).
    centroid_init : {"medoid", "previous"}
        Where each centroid's DBA starts: from its members' medoid (a
        function of the members only, so ``memory`` caches it), or from the
        cluster's previous centroid (the seed, or the ``init`` centroid, in
        the first round), as tslearn's ``TimeSeriesKMeans``. Not used by the
        mean.
    progress : callable or None
        Called with no argument after every assignment round.

    Returns
    -------
    result : KMeansResult
    """
    def average(members, previous):
        """``(centroid, DBA iterations)``."""
        if centroid_init == "previous" and spec.averaging == "dba":
            run = spec.average_run(members, layout, memory, init=previous)
        else:
            run = spec.average_run(members, layout, memory)
        return run[0], run[2]

    def distances(Y=None):
        return cdist(trajectories, Y, metric, layout, window,
                     orientation_weight, n_jobs)

    n = len(trajectories)
    if isinstance(init, str) and n < n_clusters:
        centroids, n_iters = zip(*[average([t], t) for t in trajectories])
        centroids = list(centroids)
        current = distances(centroids)
        if progress is not None:
            progress()
        return KMeansResult(np.arange(n), centroids, current,
                            float((np.diag(current) ** 2).sum()), 1, n_iters)
    rng = check_random_state(random_state)
    pairwise = distances() if isinstance(init, str) else None
    best = None
    for _ in range(n_init if isinstance(init, str) else 1):
        if isinstance(init, str):
            seeds = kmeans_plusplus(pairwise, n_clusters, rng)
            centroids = [trajectories[i] for i in seeds]
            current = pairwise[:, seeds]
            labels = np.argmin(current, axis=1)
            labels[seeds] = np.arange(n_clusters)
        else:
            centroids = list(init)
            current = distances(centroids)
            labels = np.argmin(current, axis=1)
        for iteration in range(max_iter):
            labels = reseed_empty(
                labels, current[np.arange(n), labels], n_clusters
            )
            centroids, n_iters = zip(*[
                average([t for t, c in zip(trajectories, labels) if c == k],
                        centroids[k])
                for k in range(n_clusters)
            ])
            centroids = list(centroids)
            current = distances(centroids)
            new_labels = assign(current, labels)
            if progress is not None:
                progress()
            if (np.array_equal(new_labels, labels)
                    or iteration == max_iter - 1):
                break
            labels = new_labels
        inertia = float((current[np.arange(n), labels] ** 2).sum())
        if best is None or inertia < best.inertia:
            best = KMeansResult(labels, centroids, current, inertia,
                                iteration + 1, n_iters)
    return best
