"""k-means of trajectories under DTW, with DBA or mean-trajectory centroids.

Used for multi-modal classes: a class whose demonstrations solve the error in
several ways gets one prototype per cluster (the paper's multiple-modes
problem).
"""

from numbers import Integral, Real

import numpy as np
from sklearn.utils import check_random_state
from sklearn.utils._param_validation import (
    HasMethods,
    Interval,
    StrOptions,
    validate_params,
)
from sklearn.utils.validation import check_memory

from ._validation import (
    LAYOUTS,
    QUATERNION_ORDERS,
    check_trajectories,
    check_window,
    to_user_order,
)
from .barycenters import ORIENTATIONS, _dba, _mean_trajectory
from .metrics import cdist_dtw
from .rbf import PARAMETRIZATIONS

__all__ = ["dtw_kmeans", "METRICS", "AVERAGINGS"]

#: Accepted values of the ``metric`` argument of :func:`dtw_kmeans`.
METRICS = ("dtw", "dtw_per_axis", "qdtw")
#: Accepted values of the ``averaging`` argument of :func:`dtw_kmeans`.
AVERAGINGS = ("dba", "mean")


def _kmeans_plusplus(distances, n_clusters, rng):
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


def _assign(distances, labels):
    """Nearest centroid of each point; a tie keeps the current cluster."""
    nearest = np.argmin(distances, axis=1)
    rows = np.arange(distances.shape[0])
    keep = distances[rows, labels] <= distances[rows, nearest]
    return np.where(keep, labels, nearest)


def _reseed_empty(labels, own_distance, n_clusters):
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


@validate_params(
    {
        "X": "no_validation",
        "n_clusters": [Interval(Integral, 1, None, closed="left")],
        "metric": [StrOptions(set(METRICS))],
        "averaging": [StrOptions(set(AVERAGINGS))],
        "max_iter": [Interval(Integral, 1, None, closed="left")],
        "window": "no_validation",
        "n_init": [Interval(Integral, 1, None, closed="left")],
        "random_state": ["random_state"],
        "max_iter_barycenter": [Interval(Integral, 1, None, closed="left")],
        "tol": [Interval(Real, 0, None, closed="left")],
        "orientation": [StrOptions(set(ORIENTATIONS))],
        "n_kernels": [Interval(Integral, 1, None, closed="left")],
        "n_waypoints": [Interval(Integral, 1, None, closed="left")],
        "parametrization": [StrOptions(set(PARAMETRIZATIONS))],
        "orientation_weight": [Interval(Real, 0, None, closed="left")],
        "layout": [StrOptions(set(LAYOUTS))],
        "quaternion_order": [StrOptions(set(QUATERNION_ORDERS))],
        "n_jobs": [Integral, None],
        "memory": [None, str, HasMethods(["cache"])],
    },
    prefer_skip_nested_validation=True,
)
def dtw_kmeans(
    X,
    n_clusters,
    metric="dtw_per_axis",
    averaging="dba",
    max_iter=10,
    window=None,
    n_init=1,
    random_state=None,
    *,
    max_iter_barycenter=30,
    tol=1e-5,
    orientation="markley",
    n_kernels=25,
    n_waypoints=150,
    parametrization="time",
    orientation_weight=1.0,
    layout="auto",
    quaternion_order="wxyz",
    n_jobs=None,
    memory=None,
):
    """Cluster trajectories by k-means under a DTW distance.

    Seeds are chosen by k-means++ under ``metric``, each trajectory joins
    its nearest seed; then, until the labels stop changing or ``max_iter``
    rounds are done, each cluster's centroid is the average of its members
    (:func:`skpih.barycenters.dba` or
    :func:`skpih.barycenters.mean_trajectory`, both resampled to
    ``n_waypoints``) and each trajectory moves to its nearest centroid under
    ``metric`` (on a tie it stays). A cluster left empty receives the
    trajectory farthest from its own centroid, taken from a cluster that
    keeps other members. With ``n_init > 1`` the run with the smallest
    inertia (sum of squared distances to the own centroid) is kept.

    Parameters
    ----------
    X : list of array-like of shape (n_samples_i, n_channels), or array-like \
            of shape (n_trajectories, n_samples, n_channels) or \
            (n_trajectories, n_samples)
        The trajectories, of any lengths.
    n_clusters : int
        Number of clusters. A set with fewer trajectories gets one cluster
        per trajectory (``len(X)`` clusters).
    metric : {"dtw_per_axis", "dtw", "qdtw"}, default="dtw_per_axis"
        Distance of the seeding and of the assignments, see
        :func:`skpih.metrics.cdist_dtw` (``"qdtw"`` needs poses).
    averaging : {"dba", "mean"}, default="dba"
        How centroids are computed.
    max_iter : int, default=10
        Maximum number of assignment rounds.
    window : None, int or float, default=None
        Sakoe-Chiba window of the distances and of DBA's alignments.
    n_init : int, default=1
        Number of k-means++ seedings; the best run is returned.
    random_state : int, RandomState instance or None, default=None
        Seed of the k-means++ draws. Equal seeds give equal results.
    max_iter_barycenter : int, default=30
        ``max_iter`` of :func:`~skpih.barycenters.dba`.
    tol : float, default=1e-5
        ``tol`` of :func:`~skpih.barycenters.dba`.
    orientation : {"markley", "qdtw"}, default="markley"
        ``orientation`` of :func:`~skpih.barycenters.dba`.
    n_kernels : int, default=25
        Number of RBF kernels of the centroids' resampling.
    n_waypoints : int, default=150
        Number of waypoints of the centroids.
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the centroids' RBF resampling.
    orientation_weight : float, default=1.0
        Weight of the angle in QDTW (``metric="qdtw"`` and
        ``orientation="qdtw"``).
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 7 channels as a pose.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of poses, in ``X`` and in the
        centroids.
    n_jobs : int or None, default=None
        Threads of the distance computations (see
        :func:`skpih.metrics.cdist_dtw`).
    memory : None, str or object with the joblib.Memory interface, \
            default=None
        Caches the DBA centroids: a centroid depends only on its members
        (in order) and the averaging parameters, so runs on overlapping
        data (other seeds, leave-one-out subsets, other metrics) compute a
        cluster they share once. ``None`` caches nothing; a str is the
        directory of a ``joblib.Memory``. Results are identical.

    Returns
    -------
    labels : ndarray of shape (n_trajectories,)
        The cluster of each trajectory: the members of cluster ``k`` are
        the trajectories ``centroids[k]`` averages (no cluster is empty).
        Once converged, each trajectory's nearest centroid.
    centroids : ndarray of shape (n_found, n_waypoints, n_channels)
        The cluster averages, ``n_found = min(n_clusters, len(X))``.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.RandomState(0)
    >>> t = np.linspace(0.0, 1.0, 60)[:, None]
    >>> X = [np.hstack([t, t, t]) + 0.01 * rng.randn(60, 3) for _ in range(3)]
    >>> X += [np.hstack([t, -t, 1 - t]) + 0.01 * rng.randn(60, 3)
    ...       for _ in range(3)]
    >>> labels, centroids = dtw_kmeans(X, n_clusters=2, n_kernels=10,
    ...                                n_waypoints=20, random_state=0)
    >>> labels.tolist()
    [1, 1, 1, 0, 0, 0]
    >>> centroids.shape
    (2, 20, 3)
    """
    trajectories, layout = check_trajectories(
        X, layout=layout, quaternion_order=quaternion_order
    )
    if metric == "qdtw" and layout != "pose":
        raise ValueError(
            f"metric='qdtw' compares poses (7 channels); the data have layout "
            f"{layout!r}."
        )
    if averaging == "dba" and orientation == "qdtw" and layout != "pose":
        raise ValueError(
            f"orientation='qdtw' averages poses (7 channels); the data have "
            f"layout {layout!r}."
        )
    check_window(window, 1, 1)
    cached_dba = check_memory(memory).cache(_dba)

    def average(members):
        if averaging == "mean":
            return _mean_trajectory(members, layout, n_kernels, n_waypoints,
                                    parametrization)
        return cached_dba(
            members, layout, max_iter=max_iter_barycenter, tol=tol,
            init="medoid", window=window, orientation=orientation,
            n_kernels=n_kernels, n_waypoints=n_waypoints,
            parametrization=parametrization,
            orientation_weight=orientation_weight, random_state=None,
        )[0]

    metric_params = {"metric": metric, "window": window, "n_jobs": n_jobs,
                     "layout": layout}
    if metric == "qdtw":
        metric_params["orientation_weight"] = orientation_weight

    n = len(trajectories)
    if n < n_clusters:
        labels = np.arange(n)
        centroids = np.stack([average([t]) for t in trajectories])
    else:
        rng = check_random_state(random_state)
        pairwise = cdist_dtw(trajectories, **metric_params)
        best = None
        for _ in range(n_init):
            seeds = _kmeans_plusplus(pairwise, n_clusters, rng)
            distances = pairwise[:, seeds]
            labels = np.argmin(distances, axis=1)
            labels[seeds] = np.arange(n_clusters)
            for iteration in range(max_iter):
                labels = _reseed_empty(
                    labels, distances[np.arange(n), labels], n_clusters
                )
                centroids = np.stack([
                    average([t for t, c in zip(trajectories, labels) if c == k])
                    for k in range(n_clusters)
                ])
                distances = cdist_dtw(trajectories, list(centroids),
                                      **metric_params)
                new_labels = _assign(distances, labels)
                if (np.array_equal(new_labels, labels)
                        or iteration == max_iter - 1):
                    break
                labels = new_labels
            inertia = float((distances[np.arange(n), labels] ** 2).sum())
            if best is None or inertia < best[0]:
                best = (inertia, labels, centroids)
        _, labels, centroids = best
    if layout == "pose":
        centroids = to_user_order(centroids, quaternion_order)
    return labels, centroids
