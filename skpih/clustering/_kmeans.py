"""The DTW k-means estimator and the run it shares with
:func:`skpih.clustering.dtw_kmeans` (private; public from
:mod:`skpih.clustering`)."""

import sys

import numpy as np
from sklearn.base import BaseEstimator, ClusterMixin, TransformerMixin, _fit_context
from sklearn.utils.validation import check_is_fitted, check_memory

from .._core.averaging import AveragingSpec
from .._core.distances import cdist
from .._core.kmeans import kmeans_run
from .._utils.layouts import (
    record_table_width,
)
from .._utils.params import (
    AVERAGING,
    CHANNELS,
    MEMORY,
    METRIC,
    N_JOBS,
    NON_NEGATIVE_REAL,
    OPTIONAL_RESAMPLING,
    ORIENTATION,
    POSITIVE_INT,
    RANDOM_STATE,
    StrOptions,
    check_band,
    check_resampling,
    needs_poses,
    options,
)
from .._utils.threads import one_blas_thread
from .._utils.validation import (
    check_fitted_input,
    check_trajectories,
    to_nan_padded,
    to_user_order,
    unwrap_array_like,
)

__all__ = ["DTWKMeans", "CENTROID_INITS"]

#: Accepted values of ``centroid_init``: where each centroid's DBA starts.
CENTROID_INITS = ("medoid", "previous")

_CONSTRAINTS = {
    "n_clusters": POSITIVE_INT,
    "metric": METRIC,
    "averaging": AVERAGING,
    "max_iter": POSITIVE_INT,
    "window": "no_validation",
    "radius": "no_validation",
    "n_init": POSITIVE_INT,
    "random_state": RANDOM_STATE,
    "max_iter_barycenter": POSITIVE_INT,
    "tol": NON_NEGATIVE_REAL,
    "orientation": ORIENTATION,
    **OPTIONAL_RESAMPLING,
    "orientation_weight": NON_NEGATIVE_REAL,
    **CHANNELS,
    "n_jobs": N_JOBS,
    "memory": MEMORY,
    "init": [StrOptions({"k-means++"}), "array-like"],
    "centroid_init": options(CENTROID_INITS),
    "verbose": ["verbose"],
}


def _check_init(init, n_clusters, layout, quaternion_order, n_channels):
    """``"k-means++"`` or the validated initial centroids (internal order)."""
    if isinstance(init, str):
        return init
    raw, _ = check_trajectories(init, layout="generic", name="init",
                                check_axes=False)
    if len(raw) != n_clusters:
        raise ValueError(
            f"init holds {len(raw)} initial centroids, but n_clusters="
            f"{n_clusters}: give one per cluster."
        )
    if raw[0].shape[1] != n_channels:
        raise ValueError(
            f"init has {raw[0].shape[1]} channels, X has {n_channels}: "
            "initial centroids need the channels of the data."
        )
    return check_trajectories(init, layout=layout, quaternion_order=quaternion_order,
                              name="init", check_axes=False)[0]


def _progress_bar(verbose, total):
    if not verbose:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, file=sys.stderr, unit="round", desc="DTW k-means")


def _cluster(trajectories, layout, n_clusters, params):
    """DTW k-means of validated trajectories (``params``: the keyword
    arguments of :func:`dtw_kmeans`): a ``KMeansResult``, internal order."""
    p = params
    check_resampling(p["n_kernels"], p["n_waypoints"])
    if p["metric"] == "qdtw" and layout != "pose":
        raise needs_poses("metric='qdtw'", layout)
    if p["averaging"] == "dba" and p["orientation"] == "qdtw" and layout != "pose":
        raise needs_poses("orientation='qdtw'", layout)
    band = check_band(p["window"], p["radius"])
    init = _check_init(p["init"], n_clusters, layout, p["quaternion_order"],
                       trajectories[0].shape[1])
    spec = AveragingSpec(
        averaging=p["averaging"], max_iter=p["max_iter_barycenter"], tol=p["tol"],
        window=band, orientation=p["orientation"],
        n_kernels=p["n_kernels"], n_waypoints=p["n_waypoints"],
        parametrization=p["parametrization"],
        orientation_weight=p["orientation_weight"],
    )
    n_runs = p["n_init"] if isinstance(init, str) else 1
    bar = _progress_bar(p["verbose"], p["max_iter"] * n_runs)
    try:
        return kmeans_run(
            trajectories, layout, n_clusters, p["metric"], spec,
            max_iter=p["max_iter"], n_init=p["n_init"],
            random_state=p["random_state"], window=band,
            orientation_weight=p["orientation_weight"], n_jobs=p["n_jobs"],
            memory=check_memory(p["memory"]), init=init,
            centroid_init=p["centroid_init"],
            progress=None if bar is None else bar.update,
        )
    finally:
        if bar is not None:
            bar.close()


def _stacked(centroids, layout, quaternion_order):
    """Centroids as one array in the user's order, NaN padded at the end if
    their lengths differ (resampling off)."""
    if len({c.shape[0] for c in centroids}) == 1:
        out = np.stack(centroids)
    else:
        out = to_nan_padded(centroids)
    if layout == "pose":
        out = to_user_order(out, quaternion_order)
    return out


class DTWKMeans(TransformerMixin, ClusterMixin, BaseEstimator):
    """k-means clustering of trajectories under a DTW distance.

    The estimator of :func:`dtw_kmeans` (see there for the algorithm):
    k-means++ seeds (or given initial centroids), assignments to the
    nearest centroid under ``metric``, centroids averaged by DBA (or the
    mean trajectory), until the labels stop changing or ``max_iter`` rounds
    are done. It accepts every input of the package's data model (lists of
    trajectories of any lengths, NaN-padded 3-D arrays, 2-D arrays of
    univariate series).

    Parameters
    ----------
    n_clusters : int, default=8
        Number of clusters; ``fit`` needs at least as many trajectories.
    metric : {"dtw_per_axis", "dtw", "qdtw"}, default="dtw_per_axis"
        Distance of the seeding, the assignments and :meth:`transform`.
    averaging : {"dba", "mean"}, default="dba"
        How centroids are computed.
    max_iter : int, default=10
        Maximum number of assignment rounds.
    window : None or float in [0, 1], default=None
        Sakoe-Chiba band of the distances and of DBA's alignments, as a
        fraction of the longer length of each pair.
    n_init : int, default=1
        Number of k-means++ seedings; the run with the smallest inertia is
        kept.
    init : "k-means++" or array-like of shape (n_clusters, n_samples, \
            n_channels), default="k-means++"
        Seeding, or initial centroids (``n_init`` is then not used).
    centroid_init : {"medoid", "previous"}, default="medoid"
        Where each centroid's DBA starts: its members' medoid (cacheable
        through ``memory``), or the cluster's previous centroid (tslearn's
        ``TimeSeriesKMeans``).
    random_state : int, RandomState instance or None, default=None
        Seed of the k-means++ draws.
    max_iter_barycenter : int, default=30
        ``max_iter`` of each DBA.
    tol : float, default=1e-5
        ``tol`` of each DBA (relative decrease of its cost).
    orientation : {"markley", "qdtw"}, default="markley"
        ``orientation`` of DBA for poses.
    n_kernels : int or None, default=25
        RBF kernels of the centroids' resampling; ``None`` with
        ``n_waypoints=None`` turns resampling off.
    n_waypoints : int or None, default=150
        Waypoints of the centroids.
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the RBF resampling.
    orientation_weight : float, default=1.0
        Weight of the angle in QDTW.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout, see :ref:`data_model`.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components, in ``X`` and
        ``cluster_centers_``.
    n_jobs : int or None, default=None
        Threads of the distance computations.
    memory : None, str or object with the joblib.Memory interface, \
            default=None
        Caches the DBA centroids (``centroid_init="medoid"``).
    radius : None or int, default=None
        The band as a radius in samples instead (tslearn's
        ``sakoe_chiba_radius``): give ``window`` or ``radius``, not both.
    verbose : bool or int, default=False
        Show a tqdm progress bar over the k-means rounds (on stderr).

    Attributes
    ----------
    cluster_centers_ : ndarray of shape (n_clusters, n_waypoints, n_channels)
        The centroids, in ``quaternion_order``; without resampling, NaN
        padded at the end to the longest.
    labels_ : ndarray of shape (n_trajectories,)
        The nearest centroid of each training trajectory (``predict`` of
        the training data; ties go to the lowest index).
    inertia_ : float
        Sum over the training trajectories of the squared distance to the
        nearest centroid: scikit-learn's convention (``KMeans.inertia_``).
        tslearn's ``TimeSeriesKMeans.inertia_`` is the mean, this value
        divided by the number of trajectories.
    n_iter_ : int
        Assignment rounds run (of the kept run).
    n_channels_in_ : int
        Number of channels seen in ``fit``.
    n_features_in_ : int
        Only when ``fit`` got a 2-D array (a set of univariate series): its
        number of columns, which a 2-D array given later must have too;
        lists and 3-D arrays may hold series of any length.
    layout_ : {"pose", "position", "generic"}
        Resolved channel layout.

    See Also
    --------
    dtw_kmeans : The function.
    skpih.classification.DBAPrototypeClassifier : Prototypes per class
        (``n_prototypes_per_class`` clusters inside each class).

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.clustering import DTWKMeans
    >>> t = np.linspace(0.0, 1.0, 40)
    >>> X = [np.sin(2 * np.pi * (t - shift)) for shift in (0.0, 0.02, 0.04)]
    >>> X += [np.cos(6 * np.pi * t) + shift for shift in (0.0, 0.01, 0.02)]
    >>> km = DTWKMeans(n_clusters=2, n_kernels=None, n_waypoints=None,
    ...                random_state=0).fit(X)
    >>> km.labels_.tolist(), km.cluster_centers_.shape
    ([1, 1, 1, 0, 0, 0], (2, 40, 1))
    >>> km.transform(X).shape
    (6, 2)
    """

    _parameter_constraints = dict(_CONSTRAINTS)

    def __init__(
        self,
        n_clusters=8,
        *,
        metric="dtw_per_axis",
        averaging="dba",
        max_iter=10,
        window=None,
        n_init=1,
        init="k-means++",
        centroid_init="medoid",
        random_state=None,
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
        verbose=False,
        radius=None,
    ):
        self.n_clusters = n_clusters
        self.metric = metric
        self.averaging = averaging
        self.max_iter = max_iter
        self.window = window
        self.n_init = n_init
        self.init = init
        self.centroid_init = centroid_init
        self.random_state = random_state
        self.max_iter_barycenter = max_iter_barycenter
        self.tol = tol
        self.orientation = orientation
        self.n_kernels = n_kernels
        self.n_waypoints = n_waypoints
        self.parametrization = parametrization
        self.orientation_weight = orientation_weight
        self.layout = layout
        self.quaternion_order = quaternion_order
        self.n_jobs = n_jobs
        self.memory = memory
        self.verbose = verbose
        self.radius = radius

    @_fit_context(prefer_skip_nested_validation=True)
    @one_blas_thread
    def fit(self, X, y=None):
        """Cluster the trajectories.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Training trajectories, possibly NaN-padded at the end.
        y : None
            Ignored.

        Returns
        -------
        self : object
            The fitted estimator.
        """
        X = unwrap_array_like(X)
        check_resampling(self.n_kernels, self.n_waypoints)
        self._band = check_band(self.window, self.radius)
        trajectories, layout = check_trajectories(
            X, layout=self.layout, quaternion_order=self.quaternion_order
        )
        if len(trajectories) < self.n_clusters:
            raise ValueError(
                f"n_samples={len(trajectories)} should be >= n_clusters="
                f"{self.n_clusters}: X holds {len(trajectories)} trajectories."
            )
        params = {name: getattr(self, name) for name in _CONSTRAINTS}
        result = _cluster(trajectories, layout, self.n_clusters, params)
        self._centroids = result.centroids
        self.cluster_centers_ = _stacked(result.centroids, layout,
                                         self.quaternion_order)
        self.labels_ = np.argmin(result.distances, axis=1)
        self.inertia_ = float((result.distances.min(axis=1) ** 2).sum())
        self.n_iter_ = int(result.n_iter)
        self.n_channels_in_ = trajectories[0].shape[1]
        self.layout_ = layout
        record_table_width(self, X, trajectories)
        return self

    def _distances(self, X):
        check_is_fitted(self)
        trajectories = check_fitted_input(self, X)
        return cdist(trajectories, self._centroids, self.metric, self.layout_,
                     self._band, self.orientation_weight, self.n_jobs)

    @one_blas_thread
    def transform(self, X):
        """Distances of the trajectories to every centroid (under ``metric``).

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Trajectories with the channel count seen in ``fit``.

        Returns
        -------
        distances : ndarray of shape (n_trajectories, n_clusters)
        """
        return self._distances(X)

    @one_blas_thread
    def predict(self, X):
        """The nearest centroid of each trajectory.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Trajectories with the channel count seen in ``fit``.

        Returns
        -------
        labels : ndarray of shape (n_trajectories,)
            Index of the nearest centroid (ties: the lowest index).
        """
        return np.argmin(self._distances(X), axis=1)

    @one_blas_thread
    def score(self, X, y=None):
        """Opposite of the inertia of ``X``: minus the sum of squared
        distances to the nearest centroid (as ``KMeans.score``).

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Trajectories with the channel count seen in ``fit``.
        y : None
            Ignored.

        Returns
        -------
        score : float
        """
        return -float((self._distances(X).min(axis=1) ** 2).sum())

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.three_d_array = True
        return tags
