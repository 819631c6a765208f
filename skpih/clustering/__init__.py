"""k-means of trajectories under DTW, with DBA or mean-trajectory centroids.

Used for multi-modal classes: a class whose demonstrations solve the error in
several ways gets one prototype per cluster (the paper's multiple-modes
problem). :func:`dtw_kmeans` is the function, :class:`DTWKMeans` the
scikit-learn estimator around the same run (``fit``/``predict``/``transform``,
``cluster_centers_``, ``labels_``, ``inertia_``, ``n_iter_``).
"""

from .._utils.params import AVERAGINGS, BOOLEAN, METRICS, validate_params
from .._utils.threads import one_blas_thread
from .._utils.validation import check_trajectories
from ._kmeans import _CONSTRAINTS, CENTROID_INITS, DTWKMeans, _cluster, _stacked

__all__ = ["DTWKMeans", "dtw_kmeans", "METRICS", "AVERAGINGS", "CENTROID_INITS"]


@validate_params(
    {
        "X": "no_validation",
        **_CONSTRAINTS,
        "return_inertia": BOOLEAN,
        "return_n_iter": BOOLEAN,
    },
    prefer_skip_nested_validation=True,
)
@one_blas_thread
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
    init="k-means++",
    centroid_init="medoid",
    verbose=False,
    return_inertia=False,
    return_n_iter=False,
    radius=None,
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
    :class:`DTWKMeans` is the same algorithm as a scikit-learn estimator.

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
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band of the distances and of DBA's alignments, as a
        fraction of the longer length of each pair.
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
    n_kernels : int or None, default=25
        Number of RBF kernels of the centroids' resampling. ``None`` (with
        ``n_waypoints=None``): no resampling; a DBA centroid keeps the
        length of the trajectory its DBA starts from (see
        ``centroid_init``), ``averaging="mean"`` needs clusters of
        trajectories of one length.
    n_waypoints : int or None, default=150
        Number of waypoints of the centroids; ``None`` with
        ``n_kernels=None``.
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the centroids' RBF resampling.
    orientation_weight : float, default=1.0
        Weight of the angle in QDTW (``metric="qdtw"`` and
        ``orientation="qdtw"``).
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 3 channels as a position and 7 as a
        pose if channels 3 to 6 are unit quaternions (see
        :ref:`data_model`).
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
        directory of a ``joblib.Memory``. Results are identical. Only
        ``centroid_init="medoid"`` centroids are cached.
    init : "k-means++" or array-like of shape (n_clusters, n_samples, \
            n_channels), default="k-means++"
        Seeding by k-means++, or initial centroids (a NaN-padded 3-D array
        or a list of ``n_clusters`` trajectories, in ``quaternion_order``):
        the first assignment is then to them, and ``n_init`` is not used.
    centroid_init : {"medoid", "previous"}, default="medoid"
        Where each DBA centroid starts: ``"medoid"``, from the medoid of its
        members (a function of the members alone, so ``memory`` can cache
        it); ``"previous"``, from the cluster's previous centroid (the seed
        trajectory, or the ``init`` centroid, in the first round), as
        tslearn's ``TimeSeriesKMeans`` does. Not used by
        ``averaging="mean"``.
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.
    verbose : bool or int, default=False
        Show a tqdm progress bar over the assignment rounds on stderr.
    return_inertia : bool, default=False
        Also return the inertia.
    return_n_iter : bool, default=False
        Also return the number of assignment rounds run.

    Returns
    -------
    labels : ndarray of shape (n_trajectories,)
        The cluster of each trajectory: the members of cluster ``k`` are
        the trajectories ``centroids[k]`` averages (no cluster is empty).
        Once converged, each trajectory's nearest centroid.
    centroids : ndarray of shape (n_found, n_waypoints, n_channels)
        The cluster averages, ``n_found = min(n_clusters, len(X))``; without
        resampling, centroids of different lengths are NaN padded at the
        end (the data model's 3-D arrays).
    inertia : float
        Only with ``return_inertia=True``: the sum over the trajectories of
        the squared distance to the centroid of their cluster (scikit-learn's
        convention; tslearn's ``inertia_`` is the mean).
    n_iter : int
        Only with ``return_n_iter=True``: assignment rounds run (of the kept
        run).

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
    params = {name: value for name, value in locals().items()
              if name in _CONSTRAINTS}
    result = _cluster(trajectories, layout, n_clusters, params)
    out = (result.labels, _stacked(result.centroids, layout, quaternion_order))
    if return_inertia:
        out += (result.inertia,)
    if return_n_iter:
        out += (result.n_iter,)
    return out
