"""The k-nearest-neighbours classifier under DTW."""

from typing import NamedTuple

import numpy as np
from sklearn.utils.validation import check_is_fitted

from .._utils.params import METRIC, POSITIVE_INT, StrOptions
from .._utils.threads import one_blas_thread
from ._base import _TrajectoryClassifier
from ._comparisons import DTWComparison
from ._docs import fill


class ClassDemos(NamedTuple):
    """The validated demonstrations of one class, in order."""

    demos: list


class DTWNeighborsClassifier(_TrajectoryClassifier):
    __doc__ = fill("""k-nearest-neighbours classifier of trajectories under DTW.

    A query is labelled by a vote of its ``n_neighbors`` nearest training
    demonstrations under ``metric``. With ``n_neighbors=1``, ``metric="dtw"``
    and no resampling it is the classic 1-NN DTW classifier, with the
    predictions of tslearn's and aeon's ``KNeighborsTimeSeriesClassifier``;
    its search is exact and pruned by lower bounds (LB_Kim, LB_Keogh) and
    early abandoning (:func:`skpih.metrics.nearest_prototypes`), so it
    computes few of the distances. It keeps every demonstration: more
    accurate than a nearest prototype (:class:`DBAPrototypeClassifier`) when
    the corrections of a type take several ways, but it has no average
    trajectory to replay, and its cost grows with the number of
    demonstrations.

    Parameters
    ----------
    n_neighbors : int, default=1
        Number of neighbours that vote (at most the number of training
        demonstrations).
    weights : {"uniform", "distance"}, default="uniform"
        ``"uniform"``: one vote per neighbour; ``"distance"``: a neighbour
        votes with the inverse of its distance (neighbours at distance 0,
        if any, alone), as scikit-learn's ``KNeighborsClassifier``. Ties go
        to the first class in ``classes_``.
    metric : {"dtw_per_axis", "dtw", "qdtw"}, default="dtw_per_axis"
        Distance between a query and a demonstration: per-axis DTW of the
        positions (the paper's Eq. 3), dependent DTW over all channels, or
        QDTW (poses only); see :mod:`skpih.metrics`. ``"dtw"`` on poses is
        made sign invariant by taking the smaller distance of the query and
        of the query with negated quaternions.%(metric_params)s
    n_kernels : int or None, default=None
        RBF resampling of demonstrations and queries before they are
        compared (see :class:`DBAPrototypeClassifier`); ``None`` with
        ``n_waypoints=None``: compared as given.
    n_waypoints : int or None, default=None
        Waypoints of the resampling; ``None`` with ``n_kernels=None``.
    novelty_threshold : None, "auto" or float > 0, default=None
        Novelty detection on the distance to the nearest training
        demonstration. ``None``: off. ``"auto"``: a conformal threshold at
        the false-alarm rate ``novelty_alpha``: each training
        demonstration's distance to its nearest other demonstration,
        divided by the scale of that neighbour's class (the median of the
        class's such distances, without the demonstration's own), forms the
        calibration set ``calibration_scores_``; a query's distance to its
        nearest demonstration, divided by the scale of that demonstration's
        class, is novel when its conformal p-value (:meth:`novelty_pvalues`)
        is at most ``novelty_alpha_``. If new corrections of a known type
        are exchangeable with the training corrections, at most a fraction
        ``novelty_alpha`` of them is flagged, in expectation, whether or not
        they are classified right. A float: a query farther than it from
        every demonstration (strictly, beyond a rounding tolerance) is novel.
        Novel queries are labelled ``novelty_label_``: ``"novel"`` among
        string classes, ``-1`` among numbers.
    novelty_alpha : float in (0, 1), default=0.05
        The target false-alarm rate of ``novelty_threshold="auto"``; see
        :class:`DBAPrototypeClassifier`.%(data)s%(n_jobs)s

    Attributes
    ----------
    classes_ : ndarray of shape (n_classes,)
        Known class labels, sorted.
    n_samples_fit_ : int
        Number of training demonstrations.
    n_channels_in_ : int
        Number of channels seen in fit.
    n_features_in_ : int
        Only when fit got a 2-D array (a set of univariate series): its
        number of columns.
    layout_ : {"pose", "position", "generic"}
        Resolved channel layout.
    thresholds_ : ndarray of shape (n_classes,)
        Novelty threshold of each class in raw distance units (novelty
        detection on).
    novelty_threshold_, novelty_alpha_, novelty_scales_, \
calibration_scores_ : float, float, ndarray, ndarray
        The conformal calibration (``novelty_threshold="auto"`` only), as in
        :class:`DBAPrototypeClassifier`.
    novelty_label_ : str, int or None
        Label of novel queries (None when novelty detection is off).

    See Also
    --------
    DBAPrototypeClassifier : one average trajectory (or a few) per class.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.classification import DTWNeighborsClassifier
    >>> rng = np.random.default_rng(0)
    >>> t = np.linspace(0.0, 1.0, 40)
    >>> def curve(k): return np.column_stack(
    ...     [np.cos(k * t), np.sin(k * t), t]) + 0.01 * rng.standard_normal((40, 3))
    >>> X = [curve(1) for _ in range(3)] + [curve(3) for _ in range(3)]
    >>> y = ["a"] * 3 + ["b"] * 3
    >>> clf = DTWNeighborsClassifier().fit(X, y)
    >>> clf.predict([curve(1), curve(3)]).tolist()
    ['a', 'b']
    >>> distances, indices = clf.kneighbors([curve(3)], n_neighbors=2)
    >>> indices.tolist()
    [[4, 5]]
    """)

    _parameter_constraints = {
        **{k: v for k, v in _TrajectoryClassifier.CONSTRAINTS.items()
           if k != "random_state"},
        "n_neighbors": POSITIVE_INT,
        "weights": [StrOptions({"uniform", "distance"})],
        "metric": METRIC,
    }

    def __init__(
        self,
        *,
        n_neighbors=1,
        weights="uniform",
        metric="dtw_per_axis",
        metric_params=None,
        n_kernels=None,
        n_waypoints=None,
        novelty_threshold=None,
        novelty_alpha=0.05,
        layout="auto",
        quaternion_order="wxyz",
        sampling_rate=100.0,
        n_jobs=None,
    ):
        self.n_neighbors = n_neighbors
        self.weights = weights
        self.metric = metric
        self.metric_params = metric_params
        self.n_kernels = n_kernels
        self.n_waypoints = n_waypoints
        self.novelty_threshold = novelty_threshold
        self.novelty_alpha = novelty_alpha
        self.layout = layout
        self.quaternion_order = quaternion_order
        self.sampling_rate = sampling_rate
        self.n_jobs = n_jobs

    @property
    def _prefix_metric(self):
        return self.metric

    def _pose_only(self):
        return [("metric='qdtw'", self.metric == "qdtw")]

    def _comparison(self):
        params = self._metric_params()
        return DTWComparison(
            metric=self.metric, band=params["band"],
            orientation_weight=float(params["orientation_weight"]),
            n_kernels=self.n_kernels, n_waypoints=self.n_waypoints)

    def _embed(self, trajectories, layout):
        return self._comparison().embed(trajectories, layout)

    def _sign_ambiguous(self):
        return self._comparison().sign_ambiguous(self.layout_)

    # -------------------------------------------------------------- fitting
    def _fit_classes(self, trajectories, layout, y, state, refit):
        _, classes, demos = self._demonstrations(trajectories, y, state)
        # the demonstrations in the order of the calls that gave them
        labels = (np.concatenate([self._demo_labels, y]) if state
                  else np.asarray(y))
        self._demos = (self._demos if state else []) + list(trajectories)
        self._set_fitted({label: ClassDemos(demos[label]) for label in classes},
                         layout, trajectories[0].shape[1], classes)
        self._demo_labels = labels
        self._demo_class = np.searchsorted(classes, labels).astype(np.int64)
        comparison = self._comparison()
        self._queries = comparison.embed(self._demos, layout)
        self.n_samples_fit_ = len(self._demos)
        # distances of identical data are zero up to rounding, which is
        # relative to the magnitude of the data
        self._rounding = 1e-9 * max(np.linalg.norm(q) for q in self._queries)
        raw = own = np.zeros(0)
        if self.novelty_threshold == "auto" and self.n_samples_fit_ > 1:
            neighbours, raw = comparison.nearest(
                self._queries, self._queries, layout, self.n_jobs,
                exclude=np.arange(self.n_samples_fit_))
            own = self._demo_class
        self._fit_novelty(raw, own, self._demo_class[neighbours]
                          if raw.size else own, self._rounding)

    # -------------------------------------------------------------- queries
    def _neighbours(self, queries, n_neighbors, exclude=None):
        """``(distances, indices)`` of the nearest training demonstrations
        of embedded queries, nearest first (ties: the lowest index)."""
        comparison = self._comparison()
        if n_neighbors == 1:
            indices, distances = comparison.nearest(
                queries, self._queries, self.layout_, self.n_jobs, exclude)
            return distances[:, None], indices[:, None]
        distances = comparison.pairwise(queries, self._queries, self.layout_,
                                        self.n_jobs)
        if exclude is not None:
            distances[np.arange(len(queries)), exclude] = np.inf
        indices = np.argsort(distances, axis=1, kind="stable")[:, :n_neighbors]
        return np.take_along_axis(distances, indices, axis=1), indices

    @one_blas_thread
    def kneighbors(self, X=None, n_neighbors=None, return_distance=True):
        """The nearest training demonstrations of each query.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples), default=None
            Query trajectories; ``None``: the training demonstrations, each
            without itself.
        n_neighbors : int, default=None
            Number of neighbours (None: ``n_neighbors``).
        return_distance : bool, default=True
            Also return the distances.

        Returns
        -------
        distances : ndarray of shape (n_queries, n_neighbors)
            Only with ``return_distance``: the distances, nearest first.
        indices : ndarray of shape (n_queries, n_neighbors)
            Indices of the neighbours among the training demonstrations, in
            the order ``fit`` (and ``partial_fit``, call after call) got
            them.
        """
        k = self.n_neighbors if n_neighbors is None else n_neighbors
        if X is None:
            check_is_fitted(self)
            queries, exclude = self._queries, np.arange(self.n_samples_fit_)
            available = self.n_samples_fit_ - 1
        else:
            queries = self._embed(self._check_query(X), self.layout_)
            exclude, available = None, self.n_samples_fit_
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
            raise ValueError(f"n_neighbors must be a positive int, got {k!r}.")
        if k > available:
            raise ValueError(
                f"Expected n_neighbors <= n_samples_fit, but n_neighbors = {k}, "
                f"n_samples_fit = {available}, n_samples = {len(queries)}.")
        distances, indices = self._neighbours(queries, k, exclude)
        return (distances, indices) if return_distance else indices

    def _vote(self, queries):
        """``(n_queries, n_classes)`` vote shares of the neighbours."""
        k = min(self.n_neighbors, self.n_samples_fit_)
        distances, indices = self._neighbours(queries, k)
        if self.weights == "uniform":
            weight = np.ones_like(distances)
        else:
            with np.errstate(divide="ignore"):
                weight = 1.0 / distances
            zero = distances <= self._rounding
            weight = np.where(zero.any(axis=1, keepdims=True),
                              zero.astype(float), weight)
        votes = np.zeros((len(queries), self.classes_.size))
        np.add.at(votes, (np.arange(len(queries))[:, None],
                          self._demo_class[indices]), weight)
        return votes / votes.sum(axis=1, keepdims=True)

    @one_blas_thread
    def predict_proba(self, X):
        """Vote shares of the classes among the neighbours.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        proba : ndarray of shape (n_trajectories, n_classes)
            The (weighted) share of each class's votes.
        """
        return self._vote(self._embed(self._check_query(X), self.layout_))

    @one_blas_thread
    def predict(self, X):
        """The class of the neighbours' vote, or ``novelty_label_``.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        y_pred : ndarray of shape (n_trajectories,)
            The class with the most (weighted) votes; with novelty detection
            on, ``novelty_label_`` for a novel query (see
            ``novelty_threshold``).
        """
        return self._predict_labels(
            self._embed(self._check_query(X), self.layout_),
            lambda queries: np.argmax(self._vote(queries), axis=1))

    def _novelty_scores(self, queries):
        """``(class index, raw score)``: the class of the nearest training
        demonstration and the distance to it."""
        distances, indices = self._neighbours(queries, 1)
        return self._demo_class[indices[:, 0]], self._clip_rounding(
            distances[:, 0])

    def _prefix_candidates(self):
        """The training demonstrations, their class indices and their time
        step: as recorded, or with resampling on at the mean time step of
        their resampled waypoints."""
        rate = float(self.sampling_rate)
        if self.n_kernels is None:
            return self._demonstrations_at(1.0 / rate)
        durations = [(d.shape[0] - 1) / rate for d in self._demos]
        return self._demonstrations_at(
            max(float(np.mean(durations)) / (self.n_waypoints - 1), 1.0 / rate))
