"""Shared base of the prototype classifiers (private).

A prototype classifier summarises the demonstrations of each class by one or
more average trajectories (*prototypes*) and labels a query with the class
of its nearest prototype. The two public classifiers of
:mod:`skpih.classification` differ only in how prototypes and queries are
embedded and compared (the hooks :meth:`_PrototypeClassifier._embed_queries`,
:meth:`_PrototypeClassifier._embed_prototypes` and
:meth:`_PrototypeClassifier._pairwise`); everything else - averaging,
multi-modal classes, novelty thresholds, temperature, incremental learning,
persistence - lives here once.
"""

import sys
from numbers import Integral, Real

import joblib
import numpy as np
from sklearn.base import (
    BaseEstimator,
    ClassifierMixin,
    TransformerMixin,
    _fit_context,
)
from sklearn.utils import check_random_state
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_memory, column_or_1d

from .._core.averaging import AveragingSpec, check_equal_lengths
from .._utils.params import (
    AVERAGING,
    CHANNELS,
    MEMORY,
    NON_NEGATIVE_REAL,
    ORIENTATION,
    POSITIVE_INT,
    OPTIONAL_RESAMPLING,
    POSITIVE_REAL,
    RANDOM_STATE,
    WINDOW,
    Interval,
    StrOptions,
    check_resampling,
    needs_poses,
)
from .._utils.layouts import record_table_width
from .._utils.validation import (
    check_trajectories,
    to_nan_padded,
    to_user_order,
    unwrap_array_like,
)
from ._novelty import (
    NOVELTY_SCORES,
    _NoveltyDetection,
    _take,
    check_novelty_label,
    leave_one_out_kinds,
    resolve_novelty_label,
)
from ._persistence import _VersionedPickle
from ._prefix import _PrefixQueries
from ._queries import _PrototypeQueries
from ._state import (
    append_label,
    cached_fit_class,
    class_parameters,
    class_seed,
    class_steps,
    is_string_labels,
)
from ._temperature import fit_temperature, sample_indices


def _progress_bar(verbose, total, name):
    """A tqdm bar on stderr over ``total`` steps, or None (``verbose`` off)."""
    if not verbose or total == 0:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, file=sys.stderr, unit="step", desc=name)


class _PrototypeClassifier(_PrototypeQueries, _PrefixQueries, _NoveltyDetection,
                           _VersionedPickle,
                           ClassifierMixin, TransformerMixin, BaseEstimator):
    """Nearest-prototype classifier of trajectories (shared implementation).

    Subclasses define ``__init__`` (their parameters) and the three hooks
    ``_embed_queries(trajectories, layout)``,
    ``_embed_prototypes(prototypes, layout)`` and
    ``_pairwise(Q, P, layout) -> (len(Q), len(P))`` on validated internal
    arrays, optionally ``_nearest(Q, P, layout) -> (indices, distances)``
    (the default takes the argmin of ``_pairwise``),
    ``_within(Q, layout)`` (the default is ``_pairwise(Q, Q, layout)``),
    ``_clustering_metric(layout)``, ``_sign_ambiguous(layout)`` and
    ``_pose_only_params()``.
    """

    _parameter_constraints = {
        "averaging": AVERAGING,
        **OPTIONAL_RESAMPLING,
        "window": WINDOW,
        "max_iter": POSITIVE_INT,
        "tol": NON_NEGATIVE_REAL,
        "orientation": ORIENTATION,
        "n_prototypes_per_class": [*POSITIVE_INT, StrOptions({"auto"})],
        "max_prototypes_per_class": POSITIVE_INT,
        "sampling_rate": POSITIVE_REAL,
        "novelty_threshold": [
            None,
            StrOptions({"auto"}),
            Interval(Real, 0, None, closed="right"),
        ],
        "novelty_score": [StrOptions(set(NOVELTY_SCORES))],
        "novelty_alpha": [Interval(Real, 0, 1, closed="neither")],
        "novelty_quantile": [Interval(Real, 0, 1, closed="both"),
                             StrOptions({"deprecated"})],
        "novelty_margin": [*POSITIVE_REAL, StrOptions({"deprecated"})],
        "novelty_label": "no_validation",
        "temperature": [StrOptions({"auto", "median"}), *POSITIVE_REAL],
        "orientation_weight": NON_NEGATIVE_REAL,
        **CHANNELS,
        "n_jobs": [None, Integral],
        "random_state": RANDOM_STATE,
        "memory": MEMORY,
        "verbose": ["verbose"],
    }

    # ------------------------------------------------------------------ hooks
    def _nearest(self, Q, P, layout):
        distances = self._pairwise(Q, P, layout)
        indices = np.argmin(distances, axis=1)
        return indices, distances[np.arange(distances.shape[0]), indices]

    def _within(self, Q, layout):
        """``_pairwise(Q, Q, layout)``, the diagonal 0."""
        distances = self._pairwise(Q, Q, layout)
        np.fill_diagonal(distances, 0.0)
        return distances

    def _clustering_metric(self, layout):
        return "dtw_per_axis"

    def _sign_ambiguous(self, layout):
        """Whether distances depend on the quaternions' global sign (then
        the queries are compared with both signs)."""
        return False

    # ------------------------------------------------------------- validation
    def _check_X(self, X):
        return check_trajectories(
            X, layout=self.layout, quaternion_order=self.quaternion_order
        )

    def _check_params(self):
        """Checks of the parameters beyond their constraints (at fit and
        before every query, after ``_validate_params``): ``n_kernels`` and
        ``n_waypoints`` are None together or integers together,
        ``novelty_label`` is a scalar."""
        check_resampling(self.n_kernels, self.n_waypoints)
        check_novelty_label(self.novelty_label)

    def _check_X_y(self, X, y):
        if y is None:
            raise ValueError(
                f"{type(self).__name__} requires y to be passed, but the "
                "target y is None."
            )
        trajectories, layout = self._check_X(X)
        y = column_or_1d(y, warn=True)
        check_classification_targets(y)
        if len(y) != len(trajectories):
            raise ValueError(
                f"X and y have inconsistent lengths: X holds "
                f"{len(trajectories)} trajectories, y holds {len(y)} labels."
            )
        if layout != "pose":
            for param, value in self._pose_only_params():
                if getattr(self, param) == value:
                    raise needs_poses(f"{param}={value!r}", layout)
        if self.averaging == "mean" and self.n_kernels is None:
            for label in np.unique(y):
                members = np.flatnonzero(y == label)
                check_equal_lengths(
                    [trajectories[i] for i in members], name="X",
                    what=f"averaging='mean' (class {np.asarray(label).item()!r})",
                    indices=members)
        return trajectories, layout, y

    def _pose_only_params(self):
        """(parameter, value) pairs that only work on poses."""
        return [("orientation", "qdtw")]

    # --------------------------------------------------------------- fitting
    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y):
        """Learn the prototypes (and novelty thresholds) of every class.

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
        self._check_params()
        X = unwrap_array_like(X)
        trajectories, layout, y = self._check_X_y(X, y)
        return self._fit(X, trajectories, layout, y)

    def _fit(self, X, trajectories, layout, y):
        random_base = int(
            check_random_state(self.random_state).randint(np.iinfo(np.int32).max)
        )
        self._update(trajectories, layout, y, {}, random_base, refit_all=True)
        record_table_width(self, X, trajectories)
        return self

    @_fit_context(prefer_skip_nested_validation=True)
    def partial_fit(self, X, y, classes=None):
        """Add demonstrations and update the prototypes of their classes.

        Only the classes that receive data get new prototypes (and novelty
        statistics); the result equals a fresh :meth:`fit` on all data seen
        so far (for k-means prototypes, with an int ``random_state``: the
        per-class seeds are drawn at the first call). Unlike scikit-learn's
        usual rule, labels never seen before simply create new classes, so
        ``classes`` need not be given. Changing a parameter between calls
        makes the next call recompute every class from the stored
        demonstrations.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            New demonstrations, with the channel count of earlier calls.
        y : array-like of shape (n_trajectories,)
            Their labels.
        classes : array-like, default=None
            Accepted for scikit-learn compatibility. If given, every label in
            ``y`` must be in it; classes without demonstrations have no
            prototype and do not appear in ``classes_`` until they get data.

        Returns
        -------
        self : object
            The updated classifier.
        """
        self._check_params()
        X = unwrap_array_like(X)
        trajectories, layout, y = self._check_X_y(X, y)
        if classes is not None:
            unknown = np.setdiff1d(np.unique(y), np.asarray(classes))
            if unknown.size:
                raise ValueError(
                    f"y holds labels that are not in classes: {unknown.tolist()}."
                )
        if not hasattr(self, "_class_state"):
            return self._fit(X, trajectories, layout, y)
        self._check_width(X)
        n_channels = trajectories[0].shape[1]
        if n_channels != self.n_channels_in_ or layout != self.layout_:
            raise ValueError(
                f"X has {n_channels} channels (layout {layout!r}), but "
                f"{type(self).__name__} was fitted on trajectories with "
                f"{self.n_channels_in_} channels (layout {self.layout_!r}); "
                "call fit to start over."
            )
        if is_string_labels(self.classes_) != is_string_labels(y):
            raise ValueError(
                "y mixes string and non-string labels with the classes seen "
                f"so far ({self.classes_.tolist()})."
            )
        refit_all = self._params_snapshot() != self._fitted_params
        self._update(trajectories, layout, y, self._class_state,
                     self._random_base, refit_all=refit_all)
        return self

    def _params_snapshot(self):
        """A hash of the parameters that shape the model (not ``n_jobs``,
        ``memory`` and ``verbose``): a change between ``partial_fit`` calls
        refits every class."""
        params = self.get_params(deep=False)
        for name in ("n_jobs", "memory", "verbose"):
            params.pop(name)
        return joblib.hash(sorted(params.items()))

    def _update(self, trajectories, layout, y, state, random_base, refit_all):
        """Add demonstrations to ``state``, refit touched classes, assemble.

        Nothing is stored on ``self`` before every check has passed.
        """
        labels = np.unique(y)
        known = self.classes_ if state else labels[:0]
        all_labels = np.unique(np.concatenate([known, labels]))
        self._check_n_classes(all_labels)
        novelty_label = resolve_novelty_label(
            self.novelty_threshold, self.novelty_label, all_labels)
        demonstrations = {
            label: list(state[label].demos) if label in state else []
            for label in all_labels
        }
        for trajectory, label in zip(trajectories, y):
            demonstrations[label].append(trajectory)
        new_state = dict(state)
        memory = check_memory(self.memory)
        leave_one_out = leave_one_out_kinds(self)
        if self.temperature == "auto" and "prototype" not in leave_one_out:
            # the novelty's exact leave-one-out distances serve if computed
            leave_one_out = (*leave_one_out, "one_step")
        to_fit = all_labels if refit_all else labels
        if self.averaging == "mean" and self.n_kernels is None and state:
            # partial_fit: the stored demonstrations too (fit checked X)
            for label in to_fit:
                check_equal_lengths(
                    demonstrations[label], what=(
                        f"averaging='mean' (class {np.asarray(label).item()!r},"
                        " the demonstrations of every call in order)"))
        total = sum(class_steps(len(demonstrations[label]), leave_one_out)
                    for label in to_fit)
        bar = _progress_bar(self.verbose, total, type(self).__name__)
        params = class_parameters(self)
        try:
            for label in to_fit:
                if bar is not None:
                    bar.set_postfix_str(f"class {label}", refresh=False)
                new_state[label] = cached_fit_class(
                    self, demonstrations[label], layout,
                    class_seed(random_base, label), memory, leave_one_out,
                    progress=None if bar is None else bar.update,
                    params=params,
                )
        finally:
            if bar is not None:
                bar.close()
        if (self.novelty_threshold == "auto"
                and all(new_state[label].loo is None for label in all_labels)):
            raise ValueError(
                "novelty_threshold='auto' learns from leave-one-out scores "
                "and needs a class with two or more demonstrations; every "
                "class has one. Pass a float novelty_threshold instead."
            )

        self._class_state = new_state
        self._random_base = random_base
        self._fitted_params = self._params_snapshot()
        self.layout_ = layout
        self.n_channels_in_ = trajectories[0].shape[1]
        self.classes_ = all_labels
        self.novelty_label_ = novelty_label
        self._assemble()

    def _check_n_classes(self, labels):
        if labels.size < 2 and self.novelty_threshold is None:
            raise ValueError(
                f"y has only one class ({labels.tolist()}); "
                f"{type(self).__name__} needs at least two classes, or "
                "novelty detection (set novelty_threshold) to tell the one "
                "known class from novel samples."
            )

    def _averaging_spec(self):
        """The :class:`~skpih._core.averaging.AveragingSpec` of the
        prototypes."""
        return AveragingSpec(
            averaging=self.averaging, max_iter=self.max_iter, tol=self.tol,
            window=self.window, orientation=self.orientation,
            n_kernels=self.n_kernels, n_waypoints=self.n_waypoints,
            parametrization=self.parametrization,
            orientation_weight=self.orientation_weight,
        )

    def _assemble(self):
        """Fitted attributes from the per-class state, in classes_ order."""
        states = [self._class_state[label] for label in self.classes_]
        counts = np.array([len(state.prototypes) for state in states])
        self.n_prototypes_ = counts
        prototypes = [p for state in states for p in state.prototypes]
        self.prototype_n_iter_ = np.concatenate(
            [state.n_iter for state in states]).astype(np.int64)
        self.n_iter_ = int(self.prototype_n_iter_.max())
        self._prototype_class = np.repeat(np.arange(self.classes_.size), counts)
        self._class_starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
        self._embedded = self._embed_prototypes(prototypes, self.layout_)
        # distances of identical data are zero up to rounding, which is
        # relative to the magnitude of the data
        self._rounding = 1e-9 * max(np.linalg.norm(p) for p in self._embedded)
        stacked = (np.stack(prototypes)
                   if len({p.shape[0] for p in prototypes}) == 1
                   else to_nan_padded(prototypes))
        self.prototypes_ = (
            to_user_order(stacked, self.quaternion_order)
            if self.layout_ == "pose" else stacked
        )
        self.prototype_labels_ = self.classes_[self._prototype_class]
        self.prototype_times_ = [t.copy() for label in self.classes_
                                 for t in self._class_state[label].times]
        self._fit_novelty()
        if self.novelty_threshold is None:
            self._output_labels = self.classes_
        else:
            self._output_labels = append_label(self.classes_, self.novelty_label_)
        if self.temperature == "auto":
            self.temperature_ = self._auto_temperature()
        elif self.temperature == "median":
            self.temperature_ = self._median_temperature()
        else:
            self.temperature_ = float(self.temperature)

    def _training_class_distances(self):
        """``(distances (m, n_classes), labels (m,))`` of training
        demonstrations: each one's distance to every class's nearest
        prototype, its own class's to the prototypes averaged without it
        (leave-one-out: the novelty's exact distances where
        ``novelty_threshold="auto"`` computed them, else their one-step
        approximation; ``inf`` for a class's only demonstration).

        At most :data:`~skpih.classification._temperature.MAX_SAMPLES`
        demonstrations, spread evenly over each class's
        (:func:`~skpih.classification._temperature.sample_indices`), so that
        the cost grows with the number of prototypes, not with its product
        by the number of demonstrations."""
        states = [self._class_state[label] for label in self.classes_]
        chosen = sample_indices([len(state.demos) for state in states])
        rows, labels = [], []
        for index, (state, keep) in enumerate(zip(states, chosen)):
            distances = self._pairwise(_take(state.embedded, keep),
                                       self._embedded, self.layout_)
            per_class = np.minimum.reduceat(distances, self._class_starts,
                                            axis=1)
            if state.loo is None:
                per_class[:, index] = np.inf
            else:
                own = state.loo.get("prototype", state.loo.get("one_step"))
                per_class[:, index] = own[keep]
            rows.append(per_class)
            labels.append(np.full(keep.size, index))
        return np.concatenate(rows), np.concatenate(labels)

    def _auto_temperature(self):
        """The temperature of ``temperature="auto"``: fitted by maximising
        the leave-one-out log-likelihood of the training labels
        (:func:`~skpih.classification._temperature.fit_temperature`), or
        :meth:`_median_temperature` when the labels say nothing about it
        (one class, one demonstration per class, every distance within
        rounding of zero)."""
        if self.classes_.size > 1:
            distances, labels = self._training_class_distances()
            temperature = fit_temperature(self._clip_rounding(distances),
                                          labels)
            if temperature is not None:
                return temperature
        return self._median_temperature()

    def _median_temperature(self):
        """The median distance of the demonstrations to their own class's
        nearest prototype, or 1.0 when that is within rounding of zero (the
        tolerance of the novelty scores: 1e-9 times the largest norm of a
        prototype)."""
        median = float(np.median(self._clip_rounding(np.concatenate(
            [self._class_state[label].distances for label in self.classes_]))))
        return median if median > 0 else 1.0

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.three_d_array = True
        return tags
