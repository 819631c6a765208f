"""Docstring pieces shared by the two prototype classifiers (private).

Each shared parameter, attribute and note is written once here;
:func:`fill` puts them into a classifier's docstring template.
"""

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
        each barycenter once. Each class's fitted state (prototypes,
        distances, leave-one-out distances) is cached too, keyed by its
        demonstrations and the parameters that shape it: fits that differ
        only in the other classes, the novelty or the temperature parameters
        reuse it. Results are identical with and without a cache."""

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


def fill(template):
    return (
        template.replace("%(averaging_param)s", _AVERAGING)
        .replace("%(n_kernels)s", _N_KERNELS)
        .replace("%(averaging)s", _AVERAGING_PARAMETERS)
        .replace("%(layout)s", _LAYOUT_PARAMETERS)
        .replace("%(attributes)s", _SHARED_ATTRIBUTES)
        .replace("%(notes)s", _NOTES)
    )
