"""DTW k-means on validated arrays (private, no validation).

Seeds by k-means++ under the metric, assignments to the nearest centroid,
centroids averaged by an :class:`~skpih._core.averaging.AveragingSpec` (see
:func:`skpih.clustering.dtw_kmeans` for the algorithm and its guarantees).
"""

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


def kmeans(trajectories, layout, n_clusters, metric, spec, *, max_iter=10,
           n_init=1, random_state=None, window=None, orientation_weight=1.0,
           n_jobs=None, memory=None):
    """DTW k-means of validated trajectories: ``(labels, centroids)``.

    Centroids in internal order, ``min(n_clusters, len(trajectories))`` of
    them; ``window`` and ``orientation_weight`` are those of ``metric``.
    """
    def average(members):
        return spec.average(members, layout, memory)

    def distances(Y=None):
        return cdist(trajectories, Y, metric, layout, window,
                     orientation_weight, n_jobs)

    n = len(trajectories)
    if n < n_clusters:
        return np.arange(n), np.stack([average([t]) for t in trajectories])
    rng = check_random_state(random_state)
    pairwise = distances()
    best = None
    for _ in range(n_init):
        seeds = kmeans_plusplus(pairwise, n_clusters, rng)
        current = pairwise[:, seeds]
        labels = np.argmin(current, axis=1)
        labels[seeds] = np.arange(n_clusters)
        for iteration in range(max_iter):
            labels = reseed_empty(
                labels, current[np.arange(n), labels], n_clusters
            )
            centroids = np.stack([
                average([t for t, c in zip(trajectories, labels) if c == k])
                for k in range(n_clusters)
            ])
            current = distances(list(centroids))
            new_labels = assign(current, labels)
            if (np.array_equal(new_labels, labels)
                    or iteration == max_iter - 1):
                break
            labels = new_labels
        inertia = float((current[np.arange(n), labels] ** 2).sum())
        if best is None or inertia < best[0]:
            best = (inertia, labels, centroids)
    _, labels, centroids = best
    return labels, centroids
