"""What every trajectory classifier of skpih shares (private).

:class:`_TrajectoryClassifier` holds the parameters common to the prototype
and the neighbours classifiers (resampling, the distance's
``metric_params``, novelty detection, channel layout, sampling rate), checks
the data at ``fit`` and every later call (a fitted model reads its queries
in the layout it was fitted on), answers the novelty queries and the early
recognition of unfinished corrections, and records the skpih version in its
pickles. Subclasses define how a class is learnt and how queries are
scored (:meth:`_novelty_scores`, :meth:`_prefix_candidates`).
"""

import warnings
from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, column_or_1d

from .._core.distances import KIND, metric_channels, open_end_cdist
from .._core.timing import prefix_grid, resample_at
from .._utils.layouts import (
    check_table_width,
    record_table_width,
)
from .._utils.params import (
    NON_NEGATIVE_REAL,
    Interval,
    StrOptions,
    check_band,
    needs_poses,
    validate_parameter_constraints,
)
from .._utils.threads import one_blas_thread
from .._utils.validation import (
    check_fitted_input,
    check_trajectories,
    unwrap_array_like,
)
from ..exceptions import InconsistentVersionWarning
from ._novelty import NoveltyCalibration

#: Keys and defaults of ``metric_params``.
METRIC_PARAMS = {"window": None, "radius": None, "orientation_weight": 1.0}

_METRIC_PARAMS_CONSTRAINTS = {
    "window": "no_validation",  # check_band
    "radius": "no_validation",
    "orientation_weight": NON_NEGATIVE_REAL,
}


def resolve_params(value, defaults, constraints, name):
    """``defaults`` updated by the dict ``value`` (None: the defaults), each
    key known and each value within its constraint."""
    if value is None:
        return dict(defaults)
    if not isinstance(value, dict):
        raise TypeError(f"{name} must be None or a dict, got "
                        f"{type(value).__name__}.")
    unknown = sorted(set(value) - set(defaults), key=str)
    if unknown:
        raise ValueError(f"{name} has unknown keys {unknown}; the keys are "
                         f"{list(defaults)}.")
    params = {**defaults, **value}
    validate_parameter_constraints(constraints, params, caller_name=name)
    return params


def is_string_labels(labels):
    return labels.dtype.kind in "USO" and all(
        isinstance(c, (str, np.str_)) for c in labels)


def novelty_label_of(classes):
    """The label of novel queries: ``"novel"`` among string classes, ``-1``
    among numbers; a ValueError if a class already has it."""
    label = "novel" if is_string_labels(classes) else -1
    if any(bool(label == c) for c in classes):
        raise ValueError(
            f"{label!r} is one of the classes, and it is the label that "
            "predict gives novel queries when novelty detection is on "
            "(novelty_threshold): relabel that class.")
    return label


def append_label(classes, label):
    """``classes`` followed by ``label``, in a dtype that holds both."""
    if is_string_labels(classes) == isinstance(label, str):
        return np.concatenate([classes, [label]])
    return np.concatenate([classes.astype(object),
                           np.array([label], dtype=object)])


def take(items, indices):
    """``items[indices]`` for a list or an array."""
    if isinstance(items, np.ndarray):
        return items[indices]
    return [items[i] for i in indices]


class _TrajectoryClassifier(ClassifierMixin, BaseEstimator):
    """Shared implementation of skpih's trajectory classifiers.

    Subclasses set ``_parameter_constraints`` (from :data:`CONSTRAINTS`),
    define ``__init__`` and ``_fit_classes(trajectories, layout, y, state,
    refit)``, which fits the classes and calls :meth:`_set_fitted`, and the
    query hooks ``_embed(trajectories, layout)`` (queries as compared),
    ``_novelty_scores(queries) -> (class index, raw score)`` and
    ``_prefix_candidates() -> (series, class index)``.
    """

    #: Constraints of the shared parameters.
    CONSTRAINTS = {
        "n_kernels": [None, Interval(Integral, 1, None, closed="left")],
        "n_waypoints": [None, Interval(Integral, 1, None, closed="left")],
        "metric_params": [None, dict],
        "novelty_threshold": [None, StrOptions({"auto"}),
                              Interval(Real, 0, None, closed="right")],
        "novelty_alpha": [Interval(Real, 0, 1, closed="neither")],
        "layout": [StrOptions({"auto", "pose", "position", "generic"})],
        "quaternion_order": [StrOptions({"wxyz", "xyzw"})],
        "sampling_rate": [Interval(Real, 0, None, closed="neither")],
        "n_jobs": [None, Integral],
        "random_state": ["random_state"],
    }

    #: The DTW-family metric of early recognition.
    _prefix_metric = "dtw_per_axis"

    # ---------------------------------------------------------- parameters
    def _metric_params(self):
        """``metric_params`` with its defaults, and the band of every DTW
        (``"band"``: :func:`~skpih._utils.params.check_band`)."""
        params = resolve_params(self.metric_params, METRIC_PARAMS,
                                _METRIC_PARAMS_CONSTRAINTS, "metric_params")
        params["band"] = check_band(params["window"], params["radius"])
        return params

    def _check_params(self):
        """Checks beyond ``_parameter_constraints``, at fit and before
        every query: resampling on or off with both of its parameters, the
        dicts of options."""
        if (self.n_kernels is None) != (self.n_waypoints is None):
            raise ValueError(
                "n_kernels and n_waypoints turn RBF resampling off together: "
                "pass both as None (no resampling) or both as integers, got "
                f"n_kernels={self.n_kernels!r} and "
                f"n_waypoints={self.n_waypoints!r}.")
        self._metric_params()

    def _pose_only(self):
        """``(parameter text, needed)`` pairs of options that need poses."""
        return []

    @property
    def _n_jobs(self):
        return getattr(self, "n_jobs", None)

    # ---------------------------------------------------------- validation
    def _check_X_y(self, X, y):
        if y is None:
            raise ValueError(f"{type(self).__name__} requires y to be "
                             "passed, but the target y is None.")
        X = unwrap_array_like(X)
        trajectories, layout = check_trajectories(
            X, layout=self.layout, quaternion_order=self.quaternion_order)
        y = column_or_1d(y, warn=True)
        check_classification_targets(y)
        if len(y) != len(trajectories):
            raise ValueError(
                f"X and y have inconsistent lengths: X holds "
                f"{len(trajectories)} trajectories, y holds {len(y)} labels.")
        if layout != "pose":
            for what, needed in self._pose_only():
                if needed:
                    raise needs_poses(what, layout, "X")
        return X, trajectories, layout, y

    def _check_query(self, X):
        """Queries as validated trajectories, read in the layout of fit:
        poses fitted with ``layout="auto"`` must hold unit quaternions at
        every sample (a ValueError names the first that does not)."""
        check_is_fitted(self)
        # the parameters the queries use may have changed since fit
        self._validate_params()
        self._check_params()
        return check_fitted_input(self, X)

    # ------------------------------------------------------------- fitting
    @one_blas_thread
    def fit(self, X, y):
        """Fit the classifier on training trajectories.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Training trajectories (variable lengths allowed; 3-D and 2-D
            arrays may be NaN padded at the end; a 2-D array is a set of
            univariate series).
        y : array-like of shape (n_trajectories,)
            Class labels (e.g. error types), of any type.

        Returns
        -------
        self : object
            The fitted classifier.
        """
        self._validate_params()
        self._check_params()
        X, trajectories, layout, y = self._check_X_y(X, y)
        self._fit_classes(trajectories, layout, y, {}, refit=True)
        record_table_width(self, X, trajectories)
        return self

    @one_blas_thread
    def partial_fit(self, X, y, classes=None):
        """Add demonstrations and update the classes that receive them.

        The result equals a fresh :meth:`fit` on all data seen so far.
        Unlike scikit-learn's usual rule, labels never seen before simply
        create new classes, so ``classes`` need not be given. Changing a
        parameter between calls makes the next call refit every class from
        the stored demonstrations.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            New demonstrations, with the channels of earlier calls.
        y : array-like of shape (n_trajectories,)
            Their labels.
        classes : array-like, default=None
            Accepted for scikit-learn compatibility. If given, every label
            in ``y`` must be in it; classes without demonstrations do not
            appear in ``classes_`` until they get data.

        Returns
        -------
        self : object
            The updated classifier.
        """
        self._validate_params()
        self._check_params()
        X, trajectories, layout, y = self._check_X_y(X, y)
        if classes is not None:
            unknown = np.setdiff1d(np.unique(y), np.asarray(classes))
            if unknown.size:
                raise ValueError(f"y holds labels that are not in classes: "
                                 f"{unknown.tolist()}.")
        if not hasattr(self, "_class_state"):
            self._fit_classes(trajectories, layout, y, {}, refit=True)
            record_table_width(self, X, trajectories)
            return self
        check_table_width(self, X)
        n_channels = trajectories[0].shape[1]
        if n_channels != self.n_channels_in_ or layout != self.layout_:
            raise ValueError(
                f"X has {n_channels} channels (layout {layout!r}), but "
                f"{type(self).__name__} was fitted on trajectories with "
                f"{self.n_channels_in_} channels (layout {self.layout_!r}); "
                "call fit to start over.")
        if is_string_labels(self.classes_) != is_string_labels(y):
            raise ValueError(
                "y mixes string and non-string labels with the classes seen "
                f"so far ({self.classes_.tolist()}).")
        refit = self._shaping_params() != self._fitted_params
        self._fit_classes(trajectories, layout, y, self._class_state,
                          refit=refit)
        return self

    def _shaping_params(self):
        """The parameters that shape a class (a change between
        ``partial_fit`` calls refits every class)."""
        params = self.get_params(deep=False)
        for name in ("n_jobs", "memory", "novelty_threshold",
                     "novelty_alpha", "novelty_score", "temperature"):
            params.pop(name, None)
        return repr(sorted(params.items()))

    def _demonstrations(self, trajectories, y, state):
        """``(labels, demonstrations by label)``: the classes after this
        call, each with its stored and new demonstrations in order."""
        labels = np.unique(y)
        known = self.classes_ if state else labels[:0]
        all_labels = np.unique(np.concatenate([known, labels]))
        if all_labels.size < 2 and self.novelty_threshold is None:
            raise ValueError(
                f"y has only one class ({all_labels.tolist()}); "
                f"{type(self).__name__} needs at least two classes, or "
                "novelty detection (set novelty_threshold) to tell the one "
                "known class from novel samples.")
        demos = {label: list(state[label].demos) if label in state else []
                 for label in all_labels}
        for trajectory, label in zip(trajectories, y):
            demos[label].append(trajectory)
        return labels, all_labels, demos

    def _set_fitted(self, state, layout, n_channels, classes):
        """Store the fitted state (nothing is stored before every check of
        the fit has passed)."""
        novelty_label = (None if self.novelty_threshold is None
                         else novelty_label_of(classes))
        self._class_state = state
        self._fitted_params = self._shaping_params()
        self.layout_ = layout
        self.n_channels_in_ = n_channels
        self.classes_ = classes
        self.novelty_label_ = novelty_label
        self._output_labels = (classes if novelty_label is None
                               else append_label(classes, novelty_label))

    def _fit_novelty(self, raw, own, against, rounding):
        """Novelty thresholds from the raw leave-one-out scores of the
        training demonstrations, their class indices and those of the
        classes they were measured against (see
        :meth:`~._novelty.NoveltyCalibration.fit`)."""
        for name in ("thresholds_", "novelty_threshold_", "novelty_alpha_",
                     "novelty_scales_", "calibration_scores_"):
            self.__dict__.pop(name, None)
        self._calibration = None
        if self.novelty_threshold is None:
            return
        if self.novelty_threshold != "auto":
            self.thresholds_ = np.full(self.classes_.size,
                                       float(self.novelty_threshold))
            return
        if len(raw) == 0:
            raise ValueError(
                "novelty_threshold='auto' learns from leave-one-out scores "
                "and needs a class with two or more demonstrations; every "
                "class has one. Pass a float novelty_threshold instead.")
        calibration = NoveltyCalibration.fit(
            self._clip_rounding(raw), own, against, self.classes_.size,
            self.novelty_alpha, rounding)
        self._calibration = calibration
        self.novelty_scales_ = calibration.scales
        self.calibration_scores_ = calibration.scores
        self.novelty_threshold_ = calibration.threshold
        self.novelty_alpha_ = calibration.alpha
        self.thresholds_ = calibration.threshold * calibration.scales

    # ------------------------------------------------------------- novelty
    def _clip_rounding(self, scores):
        """Scores within rounding of zero are zero (identical data)."""
        scores = np.asarray(scores, dtype=np.float64)
        return np.where(scores <= self._rounding, 0.0, scores)

    def _novel(self, classes, scores):
        """Which queries are novel, given their class and raw score."""
        if self._calibration is None:  # a float threshold
            return scores > self.thresholds_[classes] + self._rounding
        return self._calibration.novel(classes, scores)

    def _predict_labels(self, queries, nearest_class):
        """Labels of embedded queries: ``nearest_class(queries)``'s class
        index, or novel with novelty detection on."""
        classes = nearest_class(queries)
        if self.novelty_threshold is not None:
            against, scores = self._novelty_scores(queries)
            classes = np.where(self._novel(against, scores),
                               self.classes_.size, classes)
        return self._output_labels[classes]

    @one_blas_thread
    def score_samples(self, X):
        """Negated novelty score (higher = more normal).

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        scores : ndarray of shape (n_trajectories,)
            Minus the query's novelty score (see ``novelty_score``). With the
            conformal ``novelty_threshold="auto"`` the score is normalised,
            divided by the scale of the class it is measured against
            (``novelty_scales_``), so that scores near different classes
            compare; otherwise it is the raw distance. Scores within rounding
            of zero are zero.
        """
        classes, scores = self._novelty_scores(
            self._embed(self._check_query(X), self.layout_))
        if self._calibration is not None:
            scores = scores / self.novelty_scales_[classes]
        return -scores

    @one_blas_thread
    def novelty_pvalues(self, X):
        """Conformal p-values of the queries' novelty scores.

        ``(1 + #{calibration scores >= s}) / (n + 1)`` for a query's
        normalised novelty score ``s`` against the ``n`` normalised
        leave-one-out scores of the training demonstrations
        (``calibration_scores_``). A small p-value means few training
        demonstrations were as unusual: :meth:`predict` returns
        ``novelty_label_`` exactly when the p-value is at most
        ``novelty_alpha_``. If new corrections of a known type are
        exchangeable with its training corrections, the probability that a
        new one gets a p-value at most ``alpha`` is at most ``alpha``.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        p_values : ndarray of shape (n_trajectories,)
            In ``[1 / (n + 1), 1]``.

        Raises
        ------
        ValueError
            If the classifier was not fitted with
            ``novelty_threshold="auto"``.
        """
        queries = self._embed(self._check_query(X), self.layout_)
        if self._calibration is None:
            raise ValueError(
                "novelty_pvalues needs the conformal calibration of "
                "novelty_threshold='auto'; this classifier was fitted with "
                f"novelty_threshold={self.novelty_threshold!r}.")
        classes, scores = self._novelty_scores(queries)
        return self._calibration.p_values(classes, scores)

    # -------------------------------------------------- early recognition
    def _prefix_distances(self, X):
        """Open-end distances ``(n_queries, n_candidates)`` of unfinished
        corrections, and the class index of each candidate."""
        queries = self._check_query(X)
        layout, rate = self.layout_, float(self.sampling_rate)
        candidates, classes, step = self._prefix_candidates()
        prefixes = [resample_at(q, rate, prefix_grid(q, rate, step), layout)
                    for q in queries]
        metric = self._prefix_metric
        params = self._metric_params()
        Q = metric_channels(prefixes, metric, layout)
        P = metric_channels(candidates, metric, layout)
        weight = float(params["orientation_weight"])
        cost = open_end_cdist(Q, P, params["band"], KIND[metric], weight,
                              self._n_jobs)
        if self._sign_ambiguous():  # raw DTW over quaternion channels
            flipped = [np.hstack([q[:, :3], -q[:, 3:]]) for q in Q]
            cost = np.minimum(cost, open_end_cdist(
                flipped, P, params["band"], KIND[metric], weight,
                self._n_jobs))
        return np.sqrt(cost), classes

    def _sign_ambiguous(self):
        """Whether the distances depend on the quaternions' global sign."""
        return False

    def _demonstrations_at(self, step):
        """``(demonstrations, class indices, step)``: every training
        demonstration sampled every ``step`` seconds (as recorded for the
        sampling step itself)."""
        rate = float(self.sampling_rate)
        demos, classes = [], []
        for c, label in enumerate(self.classes_):
            for demo in self._class_state[label].demos:
                demos.append(demo if abs(step * rate - 1.0) < 1e-12 else
                             resample_at(demo, rate, prefix_grid(demo, rate,
                                                                 step),
                                         self.layout_))
                classes.append(c)
        return demos, np.array(classes, dtype=np.int64), step

    @one_blas_thread
    def decision_function_prefix(self, X):
        """Class scores of unfinished corrections (early recognition).

        Each query is the beginning of a correction, as far as it has been
        taught. It is compared with the best beginning of every training
        demonstration by open-end DTW (:func:`skpih.metrics.dtw` with
        ``open_end=True``) under the classifier's metric (per-axis DTW for
        :class:`RBFWeightClassifier`), within the band of
        ``metric_params``; both are sampled at one time step first (see the
        classifier's notes). The beginnings of the demonstrations, not of
        prototypes: a prototype's beginning averages corrections that part
        later, and on complete corrections the demonstrations classify at
        least as well as the prototypes do.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels)
            The beginnings of corrections, sampled at ``sampling_rate``.

        Returns
        -------
        scores : ndarray of shape (n_trajectories, n_classes)
            Minus the open-end distance to the nearest demonstration of each
            class, in the order of ``classes_`` (higher = closer).
        """
        distances, classes = self._prefix_distances(X)
        scores = np.full((distances.shape[0], self.classes_.size), -np.inf)
        for c in range(self.classes_.size):
            members = classes == c
            if members.any():
                scores[:, c] = -distances[:, members].min(axis=1)
        return scores

    @one_blas_thread
    def predict_prefix(self, X):
        """Classify unfinished corrections (early recognition).

        The class of the highest :meth:`decision_function_prefix` score.
        Novelty detection is not applied: its thresholds are calibrated on
        complete corrections.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels)
            The beginnings of corrections, sampled at ``sampling_rate``.

        Returns
        -------
        y : ndarray of shape (n_trajectories,)
            A known class (an element of ``classes_``) for each query.

        Examples
        --------
        >>> from skpih import DBAPrototypeClassifier
        >>> from skpih.datasets import load_peg_in_hole
        >>> data = load_peg_in_hole()
        >>> clf = DBAPrototypeClassifier().fit(data.data[::2], data.target[::2])
        >>> half = [x[: len(x) // 2] for x in data.data[1::2]]
        >>> accuracy = (clf.predict_prefix(half) == data.target[1::2]).mean()
        """
        scores = self.decision_function_prefix(X)
        return self.classes_[np.argmax(scores, axis=1)]

    # ------------------------------------------------------------- pickles
    def __getstate__(self):
        from .. import __version__

        state = super().__getstate__()
        state["_skpih_version"] = __version__
        return state

    def __setstate__(self, state):
        from .. import __version__

        state = dict(state)
        version = state.pop("_skpih_version", None)
        if version != __version__:
            warnings.warn(InconsistentVersionWarning(
                type(self).__name__, __version__, version))
        super().__setstate__(state)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.three_d_array = True
        return tags
