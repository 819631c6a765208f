"""Docstring pieces shared by the classifiers (private).

Each shared parameter, attribute and note is written once here;
:func:`fill` puts them into a classifier's docstring template.
"""

_PIECES = {
    "averaging": """
    averaging : {"dba", "mean"}, default="dba"
        How the demonstrations of a class are averaged into a prototype:
        DBA (:func:`skpih.barycenters.dba`) or the arithmetic mean after RBF
        resampling (:func:`skpih.barycenters.mean_trajectory`).
    averaging_params : dict, default=None
        Options of the averaging, each with its default: ``"max_iter"``
        (30), the most DBA iterations; ``"tol"`` (1e-5), DBA stops when the
        relative decrease of its cost is below it; ``"orientation"``
        (``"markley"``), how DBA treats orientations, ``"qdtw"`` aligning
        them by QDTW (poses only; see :func:`skpih.barycenters.dba`);
        ``"parametrization"`` (``"time"``), the path parameter of the RBF
        encoding, ``"time"`` or ``"arc_length"``
        (:func:`skpih.rbf.rbf_encode`). Unknown keys are an error.
    n_prototypes_per_class : int or "auto", default=1
        Prototypes per class. With ``k > 1`` each class is clustered by DTW
        k-means with DBA (or mean) centroids and k-means++ initialisation
        (:func:`skpih.clustering.dtw_kmeans`), one prototype per cluster; a
        class with at most ``k`` demonstrations gets one prototype per
        demonstration (that demonstration, resampled). ``"auto"``: each
        class gets its own number, from 1 to ``max_prototypes_per_class``
        and at most its number of demonstrations, chosen by what tells the
        classes apart. From the distances between all training
        demonstrations (as queries are compared), each class's k-medoids
        partitions stand in for its prototypes; starting from one per
        class, the classes in turn take the smallest k with which the
        nearest medoid over all classes labels the fewest training
        demonstrations wrongly, the others held, until no class changes. A
        class whose corrections take ways with another class between them
        gets a prototype for each (a single demonstration nearer another
        class may get one of its own); ways that separate nothing from
        another class share one prototype, and a single known class keeps
        one. The k-means of the chosen k starts from the medoids. The
        numbers chosen are ``n_prototypes_``.
    max_prototypes_per_class : int, default=3
        Largest number of prototypes ``n_prototypes_per_class="auto"``
        gives a class.""",
    "metric_params": """
    metric_params : dict, default=None
        Options of the distances, each with its default: ``"window"``
        (None), the Sakoe-Chiba band of every DTW as a fraction in [0, 1]
        of the longer length of each pair; ``"radius"`` (None), the band as
        a radius in samples instead (give one of the two); and
        ``"orientation_weight"`` (1.0), the weight of the orientation
        angle against the positions (of QDTW, and of Eq. 2 in
        :class:`RBFWeightClassifier`). Unknown keys are an error.""",
    "resampling": """
    n_kernels : int or None, default=25
        Number of RBF kernels of the path encoding (the paper: 25). More
        kernels than a trajectory's samples are allowed (an exact fit, at
        the same cost). ``None``, with ``n_waypoints=None``, turns the RBF
        resampling off: DBA averages at the length of its start (the
        class's medoid, or a k-means centroid), as tslearn's
        ``dtw_barycenter_averaging`` does; ``averaging="mean"`` averages
        sample by sample and needs the demonstrations of a class to have
        one length; queries are compared as given. One of the two ``None``
        and the other an int is an error.
    n_waypoints : int or None, default=150
        Waypoints of each prototype (the paper: 150); queries are resampled
        to as many before they are compared. ``None`` with
        ``n_kernels=None``: no resampling.""",
    "novelty": """
    novelty_threshold : None, "auto" or float > 0, default=None
        Novelty detection. ``None``: off, every query gets a known label.
        ``"auto"``: a conformal threshold at the false-alarm rate
        ``novelty_alpha``. A novelty score (see ``novelty_score``) is
        measured against a class, and divided by that class's scale
        ``novelty_scales_``, the median of the leave-one-out scores of its
        demonstrations (a class without any takes the median of the
        others'). The training demonstrations' leave-one-out scores, each
        divided so (by a scale computed without the score itself), form one
        calibration set ``calibration_scores_``; a query is novel
        when the conformal p-value of its normalised score against that set
        (:meth:`novelty_pvalues`) is at most ``novelty_alpha_``. If new
        corrections of a known type are exchangeable with its training
        corrections, at most a fraction ``novelty_alpha`` of them is
        flagged, in expectation. A float: a
        query whose raw novelty score exceeds it (strictly, beyond a
        rounding tolerance of 1e-9 times the largest norm of a prototype)
        is novel. Novel queries are labelled ``novelty_label_``:
        ``"novel"`` among string classes, ``-1`` among numbers (a class of
        that name is then an error). With novelty on, a single class is
        valid.
    novelty_alpha : float in (0, 1), default=0.05
        The target false-alarm rate of ``novelty_threshold="auto"`` on new
        corrections of known types. With ``n`` calibration scores it must be
        at least ``1 / (n + 1)``; below that, ``1 / (n + 1)`` is used
        (``novelty_alpha_``) and a
        :class:`~skpih.exceptions.CalibrationWarning` says so.""",
    "novelty_score": """
    novelty_score : {"neighbors", "prototype"}, default="neighbors"
        What a query's novelty is measured by, under the classifier's
        distance: ``"neighbors"``, the distance to the nearest training
        demonstration of any class, embedded as queries are, measured
        against that demonstration's class: it follows a class whose
        corrections take several ways, and its false-alarm rate on known
        corrections does not depend on whether the nearest prototype labels
        them right; ``"prototype"``, the distance to the nearest prototype
        (the paper's similarity measure), against that prototype's class.
        Their leave-one-out counterparts are each demonstration's distance
        to its nearest other training demonstration (of any class, measured
        against that one's), and to its class's prototypes averaged without
        it (against its own class).""",
    "temperature": """
    temperature : "auto", "median" or float > 0, default="auto"
        Temperature ``T`` of :meth:`predict_proba`, ``softmax(-d_c / T)``.
        ``"auto"``: temperature scaling, the ``T`` that maximises the
        log-likelihood of the training labels, each demonstration's distance
        to its own class taken ``m / (m - 1)`` times its distance to its
        prototype of ``m`` members (the leave-one-out distance of an
        arithmetic mean; the in-sample distance is biased low). The search
        (Brent's, on ``log T``) spans a factor 100 each side of the median
        positive distance; on large sets it uses at most 1,000
        demonstrations, evenly spread over each class's. When the labels
        say nothing about ``T`` (one class, one demonstration per class,
        identical demonstrations) it falls back to ``"median"``:
        the median distance of the training demonstrations to their own
        class's nearest prototype (1.0 when that is zero or negligible).""",
    "data": """
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout: ``"auto"`` reads 7 channels as a pose (position +
        unit quaternion) when channels 3 to 6 are unit quaternions, 3 as a
        position, anything else as generic channels (see the user guide's
        :ref:`data_model`). A model fitted on poses reads every later input
        as poses.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of poses, in the input and in
        ``prototypes_``.
    sampling_rate : float, default=100.0
        Sampling rate of the demonstrations and queries in Hz (the paper
        records at 100 Hz): sample ``i`` is at ``i / sampling_rate`` seconds
        from the start. It sets the time axes of the prototypes
        (``prototype_times_``) and the sampling at which
        :meth:`predict_prefix` compares unfinished corrections.""",
    "n_jobs": """
    n_jobs : int, default=None
        Threads of the DTW computations (``None`` one, ``-1`` all cores; the
        kernels release the GIL).""",
    "execution": """
    random_state : int, RandomState instance or None, default=None
        Seeds the randomness of k-means (``n_prototypes_per_class > 1``).
        Each class draws from a seed derived from ``random_state`` and its
        label (not its position in ``classes_``), so incremental learning
        gives the same prototypes as a fresh fit.
    memory : None, str or object with the joblib.Memory interface, \
            default=None
        Caches the prototypes' averages (as scikit-learn's ``Pipeline``
        caches its transformers): ``None`` caches nothing, a str is the
        directory of a ``joblib.Memory``. An average is a function of its
        demonstrations (in order) and of the averaging parameters only, so
        classifiers that differ elsewhere (the metric, the novelty and
        temperature parameters, the classifier class itself) share it:
        fitting them on the same data, e.g. in ``GridSearchCV``, computes
        each average once. Results are identical with and without a
        cache.""",
    "attributes": """
    classes_ : ndarray of shape (n_classes,)
        Known class labels, sorted.
    prototypes_ : ndarray of shape (n_prototypes, n_waypoints, n_channels)
        The prototypes, grouped by class in the order of ``classes_``;
        poses in ``quaternion_order``. Without resampling
        (``n_kernels=None``) prototypes may differ in length: the second
        axis is then the longest one's, shorter ones are NaN-padded at the
        end.
    prototype_labels_ : ndarray of shape (n_prototypes,)
        Class of each prototype.
    prototype_times_ : list of ndarray of shape (n_waypoints,)
        Time axis of each prototype in seconds from its start, strictly
        increasing: the mean time at which its member demonstrations reach
        each waypoint (a mean: at the waypoint's path parameter; DBA: the
        mean time of the samples DTW aligns with it). Replay a prototype by
        sending waypoint ``k`` at ``prototype_times_[i][k]``; see
        :func:`skpih.datasets.save_trajectory_directory` (``times=``).
    n_channels_in_ : int
        Number of channels seen in fit.
    n_features_in_ : int
        Only when fit got a 2-D array (a set of univariate series): its
        number of columns. A 2-D array given later must have as many
        columns (pad it with NaN, or pass a list, for other lengths); lists
        and 3-D arrays may hold series of any length.
    layout_ : {"pose", "position", "generic"}
        Resolved channel layout.
    n_prototypes_ : ndarray of shape (n_classes,)
        Number of prototypes of each class (chosen by
        ``n_prototypes_per_class="auto"``, or the fixed number, fewer for a
        class with fewer demonstrations).
    thresholds_ : ndarray of shape (n_classes,)
        Novelty threshold of each class in raw score units; only with
        novelty detection on (with ``"auto"``: ``novelty_threshold_`` times
        the class's ``novelty_scales_``).
    novelty_threshold_ : float
        Conformal threshold on normalised novelty scores (``"auto"`` only):
        the ``ceil((n + 1) (1 - novelty_alpha_))``-th smallest calibration
        score; a query is novel exactly when its normalised score exceeds
        it.
    novelty_alpha_ : float
        The false-alarm rate used by ``"auto"``: ``novelty_alpha``, or the
        smallest achievable ``1 / (n + 1)``.
    novelty_scales_ : ndarray of shape (n_classes,)
        Each class's scale of novelty scores (``"auto"`` only): the median of
        the leave-one-out scores of its demonstrations (with
        ``"neighbors"``, a class of one demonstration has its distance to
        the nearest demonstration of another class), at least the rounding
        tolerance.
    calibration_scores_ : ndarray of shape (n,)
        The sorted normalised leave-one-out novelty scores of all training
        demonstrations (``"auto"`` only).
    novelty_label_ : str, int or None
        Label of novel queries (None when novelty detection is off).
    temperature_ : float
        Temperature used by :meth:`predict_proba` (fitted by
        ``temperature="auto"``).
    n_iter_ : int
        The most DBA iterations that the DBA of any prototype ran (``max``
        of ``prototype_n_iter_``; each DBA stops at
        ``averaging_params["max_iter"]`` or earlier, at its ``"tol"``).
        0 with ``averaging="mean"``, which does not iterate.
    prototype_n_iter_ : ndarray of shape (n_prototypes,)
        DBA iterations (updates computed) of each prototype, in the order
        of ``prototypes_``: 1 to ``max_iter``, 0 for the mean. For k-means
        prototypes (several per class), those of the DBA of the last
        k-means round.""",
    "notes": """
    Notes
    -----
    ``transform`` gives the distance to every prototype, like
    ``KMeans.transform``; ``decision_function`` the negative distance to
    each class's nearest prototype (for two classes, scikit-learn's binary
    form: score of ``classes_[1]`` minus score of ``classes_[0]``);
    ``score_samples`` the negated novelty score, and :meth:`novelty_pvalues`
    its conformal p-value. :meth:`predict_prefix` compares an unfinished
    correction with the beginnings of the training demonstrations, both
    sampled at the mean time step of the prototypes' waypoints (about one
    ``n_waypoints``-th of a correction's duration). The demonstrations are
    kept in the fitted model
    so that :meth:`partial_fit` can refit the classes that receive new
    data; pickles record the skpih version and warn
    (:class:`~skpih.exceptions.InconsistentVersionWarning`) when loaded
    under another one.""",
}


def fill(template):
    """``template`` with each ``%(name)s`` replaced by its piece."""
    for name, piece in _PIECES.items():
        template = template.replace(f"%({name})s", piece)
    return template
