"""Nearest-prototype classifiers of demonstrated trajectories.

The two classifiers compared in the paper (section 2.3), as scikit-learn
estimators on one shared base (:mod:`skpih._prototypes`):

* :class:`DBAPrototypeClassifier` - each class is represented by its DBA (or
  arithmetic-mean) average trajectory; a query is compared with it by DTW,
  by default the per-axis DTW of Eq. 3 (the paper's best configuration).
* :class:`RBFWeightClassifier` - prototypes as above, but prototypes and
  queries are compared through their RBF weights, Eq. 1 + Eq. 2.

Both can hold several prototypes per class (DTW k-means inside each class),
reject samples of unknown error types (``novelty_threshold``), learn
incrementally (``partial_fit``) and work inside ``Pipeline``,
``cross_val_score`` and ``GridSearchCV``.
"""

import numpy as np
from sklearn.utils._param_validation import StrOptions

from ._prototypes import InconsistentVersionWarning, _PrototypeClassifier
from ._validation import to_user_order
from .metrics import cdist_dtw, nearest_prototypes
from .metrics.rbf_weight import cdist_rbf_weight
from .rbf import _encode, _resample

__all__ = [
    "DBAPrototypeClassifier",
    "RBFWeightClassifier",
    "InconsistentVersionWarning",
]

_AVERAGING = """
    averaging : {"dba", "mean"}, default="dba"
        How the demonstrations of a class are averaged into a prototype:
        DBA (:func:`skpih.barycenters.dba`) or the arithmetic mean after RBF
        resampling (:func:`skpih.barycenters.mean_trajectory`)."""

_N_KERNELS = """
    n_kernels : int, default=25
        Number of RBF kernels of the path encoding (the paper: 25)."""

_AVERAGING_PARAMETERS = """
    window : None, int or float, default=None
        Sakoe-Chiba window of every DTW: ``None`` (none), an int radius in
        samples or a float fraction of the longer length.
    max_iter : int, default=30
        Maximum number of DBA iterations.
    tol : float, default=1e-5
        DBA stops when the relative decrease of its cost is below ``tol``.
    orientation : {"markley", "qdtw"}, default="markley"
        How DBA treats orientations (poses only):
        see :func:`skpih.barycenters.dba`. ``"qdtw"`` needs poses.
    n_prototypes_per_class : int, default=1
        Prototypes per class. With ``k > 1`` each class is clustered by DTW
        k-means with DBA (or mean) centroids and k-means++ initialisation
        (:func:`skpih.clustering.dtw_kmeans`), one prototype per cluster; a
        class with at most ``k`` demonstrations gets one prototype per
        demonstration (that demonstration, resampled).
    novelty_threshold : None, "auto" or float > 0, default=None
        Novelty detection. ``None``: off, every query gets a known label.
        A float: a query farther than it from its nearest prototype is
        novel. ``"auto"``: one threshold per class, the ``novelty_quantile``
        quantile of the class's leave-one-out distances (each demonstration
        against the prototypes computed without it) times
        ``novelty_margin``; a class with a single demonstration has no
        leave-one-out distance and gets the median threshold of the other
        classes. A query is novel when its distance is strictly greater than
        the threshold of its nearest prototype's class, plus a rounding
        tolerance of 1e-9 times the largest norm of a prototype (as
        compared: resampled path or RBF weights), so that identical
        demonstrations (threshold 0) still accept an identical query.
        With novelty on, a single class is valid.
    novelty_quantile : float in [0, 1], default=0.95
        Quantile of the leave-one-out distances for ``"auto"``.
    novelty_margin : float > 0, default=1.5
        Factor applied to that quantile for ``"auto"``.
    novelty_label : object, default=None
        Label predicted for novel queries; ``None`` means ``"novel"`` when
        the classes are strings and ``-1`` otherwise. It must differ from
        every class (``ValueError`` otherwise).
    temperature : "auto" or float > 0, default="auto"
        Temperature ``T`` of :meth:`predict_proba`,
        ``softmax(-d_c / T)``. ``"auto"``: the median distance of the
        training demonstrations to their own class's nearest prototype, so
        probabilities do not depend on the units of the data; 1.0 when that
        median is zero or negligible (at most 1e-9 times the largest
        distance between two prototypes), e.g. for identical
        demonstrations."""

_LAYOUT_PARAMETERS = """
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout: ``"auto"`` reads 7 channels as a pose (position +
        unit quaternion), 3 as a position, anything else as generic
        channels.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of poses, in the input and in
        ``prototypes_``.
    n_jobs : int, default=None
        Threads for the distance computations (joblib; ``None`` means 1
        unless in a ``joblib.parallel_backend`` context, -1 all cores).
    random_state : int, RandomState instance or None, default=None
        Seeds the randomness of k-means (``n_prototypes_per_class > 1``).
        Each class draws from a seed derived from ``random_state`` and its
        label (not its position in ``classes_``), so incremental learning
        gives the same prototypes as a fresh fit.
    memory : None, str or object with the joblib.Memory interface, \
            default=None
        Caches the DBA barycenters (as scikit-learn's ``Pipeline`` caches
        its transformers): ``None`` caches nothing, a str is the directory
        of a ``joblib.Memory``. A barycenter is a function of its
        demonstrations (in order) and of the averaging parameters only, so
        classifiers that differ elsewhere (``metric``, the novelty and
        temperature parameters, the classifier class itself) share it:
        fitting them on the same data, e.g. in ``GridSearchCV`` or for the
        leave-one-out novelty thresholds of a multi-modal class, computes
        each barycenter once. Results are identical with and without a
        cache."""

_SHARED_ATTRIBUTES = """
    classes_ : ndarray of shape (n_classes,)
        Known class labels, sorted.
    prototypes_ : ndarray of shape (n_prototypes, n_waypoints, n_channels)
        The prototypes, grouped by class in the order of ``classes_``;
        poses in ``quaternion_order``.
    prototype_labels_ : ndarray of shape (n_prototypes,)
        Class of each prototype.
    n_channels_in_ : int
        Number of channels seen in fit.
    n_features_in_ : int
        Only when fit got a 2-D array (a set of univariate series): its
        number of columns. A 2-D array given later must have as many
        columns (pad it with NaN, or pass a list, for other lengths); lists
        and 3-D arrays may hold series of any length.
    layout_ : {"pose", "position", "generic"}
        Resolved channel layout.
    thresholds_ : ndarray of shape (n_classes,)
        Novelty threshold of each class; only with novelty detection on.
    novelty_label_ : object
        Label of novel queries (``None`` when novelty detection is off).
    temperature_ : float
        Temperature used by :meth:`predict_proba`."""

_NOTES = """
    Notes
    -----
    ``transform`` gives the distance to every prototype, like
    ``KMeans.transform``; ``decision_function`` the negative distance to
    each class's nearest prototype (for two classes, scikit-learn's binary
    form: score of ``classes_[1]`` minus score of ``classes_[0]``);
    ``score_samples`` the negative distance to the nearest prototype, for
    novelty scoring. The demonstrations are kept in the fitted model so that
    :meth:`partial_fit` can recompute the classes that receive new data;
    pickles record the skpih version and warn
    (:class:`InconsistentVersionWarning`) when loaded under another one."""


def _doc(template):
    return (
        template.replace("%(averaging_param)s", _AVERAGING)
        .replace("%(n_kernels)s", _N_KERNELS)
        .replace("%(averaging)s", _AVERAGING_PARAMETERS)
        .replace("%(layout)s", _LAYOUT_PARAMETERS)
        .replace("%(attributes)s", _SHARED_ATTRIBUTES)
        .replace("%(notes)s", _NOTES)
    )


class DBAPrototypeClassifier(_PrototypeClassifier):
    __doc__ = _doc("""Nearest-prototype classifier under DTW (the paper's DTW method).

    Each class is averaged into a prototype of ``n_waypoints`` waypoints
    (DBA by default); a query is labelled with the class of its nearest
    prototype under ``metric``, by default the per-axis DTW of Eq. 3, which
    with DBA averaging is the paper's best configuration (100 % accuracy
    on its data).

    Parameters
    ----------%(averaging_param)s
    metric : {"dtw_per_axis", "dtw", "qdtw"}, default="dtw_per_axis"
        Distance between a query and a prototype: per-axis DTW of the
        positions (Eq. 3), dependent DTW over all channels, or QDTW
        (positions and geodesic orientation angle, poses only); see
        :mod:`skpih.metrics`. ``"dtw"`` on poses compares the quaternion
        components as plain channels; since a trajectory's quaternion sign
        is arbitrary, its distance is the smaller of the DTW of the query
        and of the query with negated quaternions (so it is sign invariant;
        the nearest prototype is then found without pruning), and k-means
        (``n_prototypes_per_class > 1``) clusters under ``"qdtw"``.%(n_kernels)s
    n_waypoints : int, default=150
        Waypoints of each prototype (the paper: 150).
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the RBF encoding (:func:`skpih.rbf.rbf_encode`).%(averaging)s
    resample_queries : bool, default=True
        Compare queries after the same RBF resampling to ``n_waypoints`` as
        the prototypes (so both are paths of equal length and sampling);
        ``False`` compares the raw queries.
    orientation_weight : float >= 0, default=1.0
        Weight of the squared orientation angle in QDTW (metric and
        ``orientation="qdtw"``).
    prune : bool, default=True
        :meth:`predict` and :meth:`score_samples` search the nearest
        prototype with lower bounds and early abandoning
        (:func:`skpih.metrics.nearest_prototypes`), which skips most DTW
        computations when there are many prototypes; results are identical
        to the exhaustive search (which ``metric="dtw"`` on poses always
        uses).%(layout)s

    Attributes
    ----------%(attributes)s
%(notes)s

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.classification import DBAPrototypeClassifier
    >>> rng = np.random.default_rng(0)
    >>> t = np.linspace(0.0, 1.0, 40)
    >>> def curve(k): return np.column_stack(
    ...     [np.cos(k * t), np.sin(k * t), t]) + 0.01 * rng.standard_normal((40, 3))
    >>> X = [curve(1) for _ in range(3)] + [curve(3) for _ in range(3)]
    >>> y = ["a"] * 3 + ["b"] * 3
    >>> clf = DBAPrototypeClassifier(n_kernels=10, n_waypoints=30).fit(X, y)
    >>> clf.prototypes_.shape
    (2, 30, 3)
    >>> clf.predict([curve(1), curve(3)]).tolist()
    ['a', 'b']
    >>> clf.transform([curve(1)]).shape
    (1, 2)
    """)

    _parameter_constraints = {
        **_PrototypeClassifier._parameter_constraints,
        "metric": [StrOptions({"dtw_per_axis", "dtw", "qdtw"})],
        "resample_queries": ["boolean"],
        "prune": ["boolean"],
    }

    def __init__(
        self,
        averaging="dba",
        metric="dtw_per_axis",
        n_kernels=25,
        n_waypoints=150,
        parametrization="time",
        window=None,
        max_iter=30,
        tol=1e-5,
        orientation="markley",
        n_prototypes_per_class=1,
        novelty_threshold=None,
        novelty_quantile=0.95,
        novelty_margin=1.5,
        novelty_label=None,
        temperature="auto",
        resample_queries=True,
        orientation_weight=1.0,
        prune=True,
        layout="auto",
        quaternion_order="wxyz",
        n_jobs=None,
        random_state=None,
        memory=None,
    ):
        self.averaging = averaging
        self.metric = metric
        self.n_kernels = n_kernels
        self.n_waypoints = n_waypoints
        self.parametrization = parametrization
        self.window = window
        self.max_iter = max_iter
        self.tol = tol
        self.orientation = orientation
        self.n_prototypes_per_class = n_prototypes_per_class
        self.novelty_threshold = novelty_threshold
        self.novelty_quantile = novelty_quantile
        self.novelty_margin = novelty_margin
        self.novelty_label = novelty_label
        self.temperature = temperature
        self.resample_queries = resample_queries
        self.orientation_weight = orientation_weight
        self.prune = prune
        self.layout = layout
        self.quaternion_order = quaternion_order
        self.n_jobs = n_jobs
        self.random_state = random_state
        self.memory = memory

    def _pose_only_params(self):
        return [("orientation", "qdtw"), ("metric", "qdtw")]

    def _clustering_metric(self, layout):
        return "qdtw" if self._sign_ambiguous(layout) else self.metric

    def _sign_ambiguous(self, layout):
        """Raw DTW over quaternion channels depends on their global sign."""
        return self.metric == "dtw" and layout == "pose"

    def _embed_queries(self, trajectories, layout):
        if not self.resample_queries:
            return list(trajectories)
        return [
            _resample(t, self.n_kernels, self.n_waypoints, self.parametrization, layout)
            for t in trajectories
        ]

    def _embed_prototypes(self, prototypes, layout):
        return list(prototypes)

    def _metric_params(self, layout):
        return dict(
            metric=self.metric, window=self.window, n_jobs=self.n_jobs,
            orientation_weight=self.orientation_weight, layout=layout,
            quaternion_order="wxyz",
        )

    def _pairwise(self, Q, P, layout):
        distances = cdist_dtw(Q, P, **self._metric_params(layout))
        if self._sign_ambiguous(layout):
            flipped = [np.hstack([q[:, :3], -q[:, 3:]]) for q in Q]
            distances = np.minimum(
                distances, cdist_dtw(flipped, P, **self._metric_params(layout))
            )
        return distances

    def _nearest(self, Q, P, layout):
        if self._sign_ambiguous(layout):
            return super()._nearest(Q, P, layout)
        return nearest_prototypes(
            Q, P, prune=self.prune, **self._metric_params(layout)
        )


class RBFWeightClassifier(_PrototypeClassifier):
    __doc__ = _doc("""Nearest-prototype classifier on RBF weights (paper Eq. 1 + 2).

    Prototypes are computed as in :class:`DBAPrototypeClassifier`; each
    prototype and each query is then encoded as ``n_kernels`` RBF weights
    (:func:`skpih.rbf.rbf_encode`) and compared with
    ``SM_RBF,p + orientation_weight * SM_RBF,o`` (paper Eq. 1 + Eq. 2,
    :func:`skpih.metrics.rbf_weight.cdist_rbf_weight`); position-only data
    use Eq. 1 alone, generic channels the Euclidean distance of the weights.

    Parameters
    ----------%(averaging_param)s%(n_kernels)s
    n_waypoints : int, default=150
        Waypoints of each prototype (the paper: 150).
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the RBF encoding (:func:`skpih.rbf.rbf_encode`).
    orientation_weight : float >= 0, default=1.0
        Weight of the orientation term Eq. 2 (and of the orientation in
        QDTW when ``orientation="qdtw"``).%(averaging)s%(layout)s

    Attributes
    ----------%(attributes)s
    prototype_weights_ : ndarray of shape (n_prototypes, n_kernels, n_channels)
        RBF weights of the prototypes (poses in ``quaternion_order``).
%(notes)s
    Multi-modal classes are clustered under per-axis DTW.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.classification import RBFWeightClassifier
    >>> rng = np.random.default_rng(0)
    >>> t = np.linspace(0.0, 1.0, 40)
    >>> def curve(k): return np.column_stack(
    ...     [np.cos(k * t), np.sin(k * t), t]) + 0.01 * rng.standard_normal((40, 3))
    >>> X = [curve(1) for _ in range(3)] + [curve(3) for _ in range(3)]
    >>> y = [0, 0, 0, 1, 1, 1]
    >>> clf = RBFWeightClassifier(n_kernels=10, n_waypoints=30).fit(X, y)
    >>> clf.prototype_weights_.shape
    (2, 10, 3)
    >>> clf.predict([curve(1), curve(3)]).tolist()
    [0, 1]
    """)

    def __init__(
        self,
        averaging="dba",
        n_kernels=25,
        n_waypoints=150,
        parametrization="time",
        orientation_weight=1.0,
        window=None,
        max_iter=30,
        tol=1e-5,
        orientation="markley",
        n_prototypes_per_class=1,
        novelty_threshold=None,
        novelty_quantile=0.95,
        novelty_margin=1.5,
        novelty_label=None,
        temperature="auto",
        layout="auto",
        quaternion_order="wxyz",
        n_jobs=None,
        random_state=None,
        memory=None,
    ):
        self.averaging = averaging
        self.n_kernels = n_kernels
        self.n_waypoints = n_waypoints
        self.parametrization = parametrization
        self.orientation_weight = orientation_weight
        self.window = window
        self.max_iter = max_iter
        self.tol = tol
        self.orientation = orientation
        self.n_prototypes_per_class = n_prototypes_per_class
        self.novelty_threshold = novelty_threshold
        self.novelty_quantile = novelty_quantile
        self.novelty_margin = novelty_margin
        self.novelty_label = novelty_label
        self.temperature = temperature
        self.layout = layout
        self.quaternion_order = quaternion_order
        self.n_jobs = n_jobs
        self.random_state = random_state
        self.memory = memory

    def _embed_queries(self, trajectories, layout):
        return np.stack([
            _encode(t, self.n_kernels, self.parametrization, layout)
            for t in trajectories
        ])

    _embed_prototypes = _embed_queries

    def _pairwise(self, Q, P, layout):
        return cdist_rbf_weight(
            Q, P, orientation_weight=self.orientation_weight, layout=layout,
            quaternion_order="wxyz",
        )

    def _assemble(self, thresholds):
        super()._assemble(thresholds)
        self.prototype_weights_ = (
            to_user_order(self._embedded, self.quaternion_order)
            if self.layout_ == "pose" else self._embedded.copy()
        )
