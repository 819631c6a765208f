"""How many modes a class's demonstrations take (private, no validation).

:func:`choose_n_modes` picks the number of prototypes of one class from the
distances between its demonstrations: the k-medoids partition
(:func:`k_medoids`) of every candidate k, scored by its mean silhouette
(scikit-learn's ``silhouette_score``), and more than one mode only when a
partition with at least :data:`MIN_CLUSTER_SIZE` members per cluster reaches
:data:`SILHOUETTE_THRESHOLD`.
"""

import numpy as np
from sklearn.metrics import silhouette_score

#: Mean silhouette a partition needs to be preferred to one prototype:
#: Kaufman and Rousseeuw's "a reasonable structure has been found"
#: (Finding Groups in Data, 1990, ch. 2), above which clusters are
#: separated by more than they are spread.
SILHOUETTE_THRESHOLD = 0.5

#: Fewest demonstrations a cluster of a chosen partition may hold: a
#: prototype averages at least two demonstrations.
MIN_CLUSTER_SIZE = 2


def k_medoids(distances, n_clusters):
    """PAM: the partition of points into ``n_clusters`` around medoids.

    Deterministic: the BUILD phase adds, one at a time, the point that
    lowers the total distance to the nearest medoid most; the SWAP phase
    then makes the best improving exchange of a medoid with a non-medoid
    until none improves (Kaufman and Rousseeuw 1990). Ties go to the lowest
    index.

    Parameters
    ----------
    distances : ndarray of shape (n, n)
        Symmetric distances, zero on the diagonal.
    n_clusters : int
        At most ``n``.

    Returns
    -------
    medoids : ndarray of shape (n_clusters,)
        Indices of the medoids.
    labels : ndarray of shape (n,)
        The medoid (position in ``medoids``) nearest to each point.
    """
    D = np.asarray(distances, dtype=np.float64)
    medoids = [int(np.argmin(D.sum(axis=1)))]
    nearest = D[medoids[0]].copy()
    for _ in range(1, n_clusters):
        gain = np.maximum(nearest[None, :] - D, 0.0).sum(axis=1)
        gain[medoids] = -np.inf
        medoids.append(int(np.argmax(gain)))
        nearest = np.minimum(nearest, D[medoids[-1]])
    cost = nearest.sum()
    while True:
        best = (cost, None, None)
        for slot in range(n_clusters):
            others = [m for i, m in enumerate(medoids) if i != slot]
            base = D[:, others].min(axis=1) if others else np.full(len(D), np.inf)
            trial = np.minimum(base[:, None], D).sum(axis=0)  # swap in each point
            trial[medoids] = np.inf
            candidate = int(np.argmin(trial))
            if trial[candidate] < best[0] - 1e-12 * max(cost, 1e-300):
                best = (trial[candidate], slot, candidate)
        if best[1] is None:
            break
        cost, medoids[best[1]] = best[0], best[2]
    medoids = np.array(medoids)
    return medoids, np.argmin(D[:, medoids], axis=1)


def choose_n_modes(distances, max_modes, threshold=SILHOUETTE_THRESHOLD,
                   min_size=MIN_CLUSTER_SIZE):
    """The number of modes of one class and the partition behind it.

    Every k from 2 to ``min(max_modes, n // min_size)`` gets its k-medoids
    partition; those whose clusters all hold ``min_size`` points or more are
    scored by their mean silhouette. The best one wins if its silhouette is
    at least ``threshold``; otherwise the class has one mode.

    Parameters
    ----------
    distances : ndarray of shape (n, n)
        Distances between the class's demonstrations (symmetric, zero on
        the diagonal).
    max_modes : int
        Largest number of modes to consider.
    threshold : float, default=SILHOUETTE_THRESHOLD
    min_size : int, default=MIN_CLUSTER_SIZE

    Returns
    -------
    k : int
        The number of modes.
    medoids : ndarray of shape (k,)
        Indices of the demonstrations at the centre of each mode
        (``[medoid]`` for one mode: the demonstration nearest to all).
    silhouettes : dict of int to float
        Mean silhouette of each scored k.
    """
    D = np.asarray(distances, dtype=np.float64)
    n = D.shape[0]
    silhouettes, partitions = {}, {}
    for k in range(2, min(max_modes, n // min_size) + 1):
        medoids, labels = k_medoids(D, k)
        if np.bincount(labels, minlength=k).min() < min_size:
            continue
        if D[np.triu_indices(n, 1)].max() <= 0:
            break  # identical demonstrations: one mode
        silhouettes[k] = float(silhouette_score(D, labels, metric="precomputed"))
        partitions[k] = medoids
    if silhouettes:
        best = max(silhouettes, key=lambda k: (silhouettes[k], -k))
        if silhouettes[best] >= threshold:
            return best, partitions[best], silhouettes
    return 1, np.array([int(np.argmin(D.sum(axis=1)))]), silhouettes
