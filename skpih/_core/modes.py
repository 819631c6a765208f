"""How many modes each class's demonstrations take (private, no validation).

:func:`choose_modes` picks the number of prototypes of every class by what
separates the classes: each class's k-medoids partitions (:func:`k_medoids`)
stand in for its prototypes, and a class gets the smallest number of them
with which the nearest medoid labels the training demonstrations of all
classes best.
"""

import numpy as np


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


def training_errors(distances, labels, medoids, medoid_labels):
    """How many demonstrations the nearest of ``medoids`` (indices into
    ``distances``' columns, of classes ``medoid_labels``) labels wrongly;
    ties go to the first medoid."""
    nearest = np.argmin(distances[:, medoids], axis=1)
    return int(np.sum(medoid_labels[nearest] != labels))


def choose_modes(distances, labels, max_modes):
    """The number of modes of every class and the medoids behind them.

    Each class ``c`` has a k-medoids partition for every ``k`` from 1 to
    ``min(max_modes, n_c)``. Starting from one mode per class, the classes
    in turn take the smallest ``k`` that minimises the number of training
    demonstrations (of every class) that the nearest medoid of all classes
    labels wrongly, the other classes' partitions held; the pass is
    repeated until no class changes. A
    medoid labels itself right, so a mode of a single demonstration can get
    its own prototype when that demonstration is nearer to another class
    than to its class's other medoids, unless the new medoid would take
    demonstrations of other classes.

    Parameters
    ----------
    distances : ndarray of shape (n, n)
        Distances between all training demonstrations (symmetric, zero on
        the diagonal).
    labels : ndarray of shape (n,)
        Class index of each demonstration.
    max_modes : int
        Largest number of modes of a class.

    Returns
    -------
    modes : dict of int to ndarray
        For each class, the indices (into ``distances``) of its medoids,
        one per mode.
    """
    D = np.asarray(distances, dtype=np.float64)
    labels = np.asarray(labels)
    classes = np.unique(labels)
    partitions = {}
    for c in classes:
        members = np.flatnonzero(labels == c)
        within = D[np.ix_(members, members)]
        partitions[c] = [members[k_medoids(within, k)[0]]
                         for k in range(1, min(max_modes, members.size) + 1)]
    chosen = {c: 0 for c in classes}

    def errors():
        medoids = np.concatenate([partitions[c][chosen[c]] for c in classes])
        return training_errors(D, labels, medoids, labels[medoids])

    # Every change lowers the error count, or keeps it and lowers that
    # class's k: (errors, sum of k) decreases, so the passes end.
    changed = True
    while changed:
        changed = False
        for c in classes:
            before, scores = chosen[c], []
            for k in range(len(partitions[c])):
                chosen[c] = k
                scores.append(errors())
            chosen[c] = int(np.argmin(scores))  # the smallest k of the fewest
            changed |= chosen[c] != before
    return {c: partitions[c][chosen[c]] for c in classes}
