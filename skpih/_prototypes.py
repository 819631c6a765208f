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

import warnings
import zlib
from numbers import Integral, Real

import numpy as np
from scipy.special import softmax
from sklearn.base import (
    BaseEstimator,
    ClassifierMixin,
    TransformerMixin,
    _fit_context,
)
from sklearn.utils import check_random_state
from sklearn.utils._param_validation import HasMethods, Interval, StrOptions
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, check_memory, column_or_1d

from ._validation import (
    LAYOUTS,
    QUATERNION_ORDERS,
    check_trajectories,
    to_user_order,
    unwrap_array_like,
)
from .barycenters import _dba, _mean_trajectory
from .clustering import dtw_kmeans

__all__ = ["InconsistentVersionWarning"]


class InconsistentVersionWarning(UserWarning):
    """Warning raised when a model pickled under another skpih version loads.

    As scikit-learn's own ``InconsistentVersionWarning``: the model may
    behave differently, or not at all, under the running version.

    Parameters
    ----------
    estimator_name : str
        Class name of the unpickled estimator.
    current_version : str
        The running skpih version.
    original_version : str or None
        The skpih version that pickled the estimator (``None`` if the pickle
        does not record one).

    Examples
    --------
    >>> w = InconsistentVersionWarning("DBAPrototypeClassifier", "0.2", "0.1")
    >>> print(w)
    DBAPrototypeClassifier was pickled with skpih 0.1 and is loaded with
    skpih 0.2; the model may not behave as it did. Refit it under the
    running version.
    """

    def __init__(self, estimator_name, current_version, original_version):
        self.estimator_name = estimator_name
        self.current_version = current_version
        self.original_version = original_version
        super().__init__(
            f"{estimator_name} was pickled with skpih {original_version} and "
            f"is loaded with skpih {current_version}; the model may not "
            "behave as it did. Refit it under the running version."
        )

    def __str__(self):
        return self.args[0]


def _label_key(label):
    """Stable 32-bit hash of a class label (independent of its position)."""
    kind = "str" if isinstance(label, (str, bytes, np.str_, np.bytes_)) else "num"
    return zlib.crc32(f"{kind}:{label}".encode())


def _class_seed(random_base, label):
    """Seed of a class's randomness: depends on the label, not its position."""
    sequence = np.random.SeedSequence([random_base, _label_key(label)])
    return int(sequence.generate_state(1)[0] & 0x7FFFFFFF)


def _append_label(classes, label):
    """``classes`` followed by ``label``, in a dtype that holds both."""
    if _is_string_labels(classes) == isinstance(label, str):
        return np.concatenate([classes, [label]])
    return np.concatenate([classes.astype(object), np.array([label], dtype=object)])


def _table_width(X, trajectories):
    """Columns of ``X`` if it is a table of univariate series, else None.

    A table: a 2-D array, or a sequence of 1-D series of one length.
    """
    if isinstance(X, np.ndarray) and X.dtype != object:
        return X.shape[1] if X.ndim == 2 else None
    if trajectories[0].shape[1] != 1:
        return None
    shapes = {np.shape(item) for item in X}
    if len(shapes) == 1 and len(shape := shapes.pop()) == 1:
        return shape[0]
    return None


def _is_string_labels(labels):
    return labels.dtype.kind in "USO" and all(
        isinstance(c, (str, np.str_)) for c in labels
    )


class _PrototypeClassifier(ClassifierMixin, TransformerMixin, BaseEstimator):
    """Nearest-prototype classifier of trajectories (shared implementation).

    Subclasses define ``__init__`` (their parameters) and the three hooks
    ``_embed_queries(trajectories, layout)``,
    ``_embed_prototypes(prototypes, layout)`` and
    ``_pairwise(Q, P, layout) -> (len(Q), len(P))`` on validated internal
    arrays, optionally ``_nearest(Q, P, layout) -> (indices, distances)``
    (the default takes the argmin of ``_pairwise``),
    ``_clustering_metric(layout)`` and ``_pose_only_params()``.
    """

    _parameter_constraints = {
        "averaging": [StrOptions({"dba", "mean"})],
        "n_kernels": [Interval(Integral, 1, None, closed="left")],
        "n_waypoints": [Interval(Integral, 1, None, closed="left")],
        "parametrization": [StrOptions({"time", "arc_length"})],
        "window": [
            None,
            Interval(Integral, 0, None, closed="left"),
            Interval(Real, 0, 1, closed="both"),
        ],
        "max_iter": [Interval(Integral, 1, None, closed="left")],
        "tol": [Interval(Real, 0, None, closed="left")],
        "orientation": [StrOptions({"markley", "qdtw"})],
        "n_prototypes_per_class": [Interval(Integral, 1, None, closed="left")],
        "novelty_threshold": [
            None,
            StrOptions({"auto"}),
            Interval(Real, 0, None, closed="right"),
        ],
        "novelty_quantile": [Interval(Real, 0, 1, closed="both")],
        "novelty_margin": [Interval(Real, 0, None, closed="neither")],
        "novelty_label": "no_validation",
        "temperature": [
            StrOptions({"auto"}),
            Interval(Real, 0, None, closed="neither"),
        ],
        "orientation_weight": [Interval(Real, 0, None, closed="left")],
        "layout": [StrOptions(set(LAYOUTS))],
        "quaternion_order": [StrOptions(set(QUATERNION_ORDERS))],
        "n_jobs": [None, Integral],
        "random_state": ["random_state"],
        "memory": [None, str, HasMethods(["cache"])],
    }

    # ------------------------------------------------------------------ hooks
    def _nearest(self, Q, P, layout):
        distances = self._pairwise(Q, P, layout)
        indices = np.argmin(distances, axis=1)
        return indices, distances[np.arange(distances.shape[0]), indices]

    def _clustering_metric(self, layout):
        return "dtw_per_axis"

    # ------------------------------------------------------------- validation
    def _check_X(self, X):
        return check_trajectories(
            X, layout=self.layout, quaternion_order=self.quaternion_order
        )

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
                    raise ValueError(
                        f"{param}={value!r} needs poses (7 channels, layout "
                        f"'pose'); the data have layout {layout!r}."
                    )
        return trajectories, layout, y

    def _pose_only_params(self):
        """(parameter, value) pairs that only work on poses."""
        return [("orientation", "qdtw")]

    def _check_width(self, X):
        """2-D arrays after a 2-D fit must keep ``n_features_in_`` columns."""
        if (hasattr(self, "n_features_in_") and isinstance(X, np.ndarray)
                and X.ndim == 2 and X.shape[1] != self.n_features_in_):
            raise ValueError(
                f"X has {X.shape[1]} features, but {type(self).__name__} is "
                f"expecting {self.n_features_in_} features as input (fit got "
                "a 2-D array of univariate series of that length; for series "
                "of other lengths pass a list of series, or pad the array "
                "with NaN to that width)."
            )

    def _check_query(self, X):
        check_is_fitted(self)
        X = unwrap_array_like(X)
        self._check_width(X)
        trajectories, _ = self._check_X(X)
        n_channels = trajectories[0].shape[1]
        if n_channels != self.n_channels_in_:
            raise ValueError(
                f"X has {n_channels} channels, but {type(self).__name__} was "
                f"fitted on trajectories with {self.n_channels_in_} channels."
            )
        return trajectories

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
        X = unwrap_array_like(X)
        trajectories, layout, y = self._check_X_y(X, y)
        return self._fit(X, trajectories, layout, y)

    def _fit(self, X, trajectories, layout, y):
        random_base = int(
            check_random_state(self.random_state).randint(np.iinfo(np.int32).max)
        )
        self._update(trajectories, layout, y, {}, random_base, refit_all=True)
        width = _table_width(X, trajectories)
        if width is not None:
            self.n_features_in_ = width
        elif hasattr(self, "n_features_in_"):
            del self.n_features_in_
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
        if _is_string_labels(self.classes_) != _is_string_labels(y):
            raise ValueError(
                "y mixes string and non-string labels with the classes seen "
                f"so far ({self.classes_.tolist()})."
            )
        refit_all = self._params_snapshot() != self._fitted_params
        self._update(trajectories, layout, y, self._class_state,
                     self._random_base, refit_all=refit_all)
        return self

    def _params_snapshot(self):
        params = self.get_params(deep=False)
        params.pop("n_jobs")
        params.pop("memory")
        return repr(sorted(params.items()))

    def _update(self, trajectories, layout, y, state, random_base, refit_all):
        """Add demonstrations to ``state``, refit touched classes, assemble.

        Nothing is stored on ``self`` before every check has passed.
        """
        labels = np.unique(y)
        known = self.classes_ if state else labels[:0]
        all_labels = np.unique(np.concatenate([known, labels]))
        self._check_n_classes(all_labels)
        novelty_label = self._resolve_novelty_label(all_labels)
        demonstrations = {
            label: list(state[label]["demos"]) if label in state else []
            for label in all_labels
        }
        for trajectory, label in zip(trajectories, y):
            demonstrations[label].append(trajectory)
        new_state = dict(state)
        memory = check_memory(self.memory)
        for label in all_labels if refit_all else labels:
            new_state[label] = self._fit_class(
                demonstrations[label], layout,
                _class_seed(random_base, label), memory,
            )
        thresholds = self._thresholds(all_labels, new_state)

        self._class_state = new_state
        self._random_base = random_base
        self._fitted_params = self._params_snapshot()
        self.layout_ = layout
        self.n_channels_in_ = trajectories[0].shape[1]
        self.classes_ = all_labels
        self.novelty_label_ = novelty_label
        self._assemble(thresholds)

    def _check_n_classes(self, labels):
        if labels.size < 2 and self.novelty_threshold is None:
            raise ValueError(
                f"y has only one class ({labels.tolist()}); "
                f"{type(self).__name__} needs at least two classes, or "
                "novelty detection (set novelty_threshold) to tell the one "
                "known class from novel samples."
            )

    def _resolve_novelty_label(self, labels):
        if self.novelty_threshold is None:
            return None
        label = self.novelty_label
        if label is None:
            label = "novel" if _is_string_labels(labels) else -1
        if any(bool(label == c) for c in labels):
            raise ValueError(
                f"novelty_label={label!r} is one of the known classes; choose "
                "a label that no class uses."
            )
        return label

    def _average(self, demos, layout, memory):
        """One internal prototype (n_waypoints, d) of validated demonstrations.

        DBA from the medoid is deterministic (no seed) and goes through
        ``memory``.
        """
        if self.averaging == "mean":
            return _mean_trajectory(demos, layout, self.n_kernels,
                                    self.n_waypoints, self.parametrization)
        return memory.cache(_dba)(
            demos, layout, max_iter=self.max_iter, tol=self.tol,
            init="medoid", window=self.window, orientation=self.orientation,
            n_kernels=self.n_kernels, n_waypoints=self.n_waypoints,
            parametrization=self.parametrization,
            orientation_weight=self.orientation_weight, random_state=None,
        )[0]

    def _class_prototypes(self, demos, layout, seed, memory):
        """Internal prototypes (k, n_waypoints, d) of one class."""
        k = self.n_prototypes_per_class
        if k == 1:
            return self._average(demos, layout, memory)[None]
        if k >= len(demos):
            return np.stack([self._average([t], layout, memory) for t in demos])
        return self._kmeans(demos, k, layout, seed, memory)

    def _kmeans(self, demos, k, layout, seed, memory):
        result = dtw_kmeans(
            demos, n_clusters=k, metric=self._clustering_metric(layout),
            averaging=self.averaging, window=self.window, random_state=seed,
            max_iter_barycenter=self.max_iter, tol=self.tol,
            orientation=self.orientation, n_kernels=self.n_kernels,
            n_waypoints=self.n_waypoints, parametrization=self.parametrization,
            orientation_weight=self.orientation_weight, layout=layout,
            quaternion_order="wxyz", n_jobs=self.n_jobs, memory=memory,
        )
        return result[1]

    def _fit_class(self, demos, layout, seed, memory):
        """Prototypes, training and leave-one-out distances of one class."""
        prototypes = self._class_prototypes(demos, layout, seed, memory)
        queries = self._embed_queries(demos, layout)
        distances = self._pairwise(
            queries, self._embed_prototypes(prototypes, layout), layout
        )
        state = {
            "demos": demos,
            "prototypes": prototypes,
            "distances": distances.min(axis=1),
            "loo": None,
        }
        if self.novelty_threshold == "auto" and len(demos) > 1:
            loo = np.empty(len(demos))
            for i in range(len(demos)):
                held_out = self._class_prototypes(
                    demos[:i] + demos[i + 1:], layout, seed, memory
                )
                loo[i] = self._pairwise(
                    queries[i:i + 1], self._embed_prototypes(held_out, layout),
                    layout,
                ).min()
            state["loo"] = loo
        return state

    def _thresholds(self, labels, state):
        if self.novelty_threshold is None:
            return None
        if self.novelty_threshold != "auto":
            return np.full(labels.size, float(self.novelty_threshold))
        thresholds = np.full(labels.size, np.nan)
        for c, label in enumerate(labels):
            loo = state[label]["loo"]
            if loo is not None:
                thresholds[c] = (
                    np.quantile(loo, self.novelty_quantile) * self.novelty_margin
                )
        learned = thresholds[~np.isnan(thresholds)]
        if learned.size == 0:
            raise ValueError(
                "novelty_threshold='auto' learns thresholds from leave-one-out "
                "distances and needs a class with two or more demonstrations; "
                "every class has one. Pass a float novelty_threshold instead."
            )
        thresholds[np.isnan(thresholds)] = np.median(learned)
        return thresholds

    def _assemble(self, thresholds):
        """Fitted attributes from the per-class state, in classes_ order."""
        parts = [self._class_state[label]["prototypes"] for label in self.classes_]
        counts = np.array([p.shape[0] for p in parts])
        prototypes = np.concatenate(parts)
        self._prototype_class = np.repeat(np.arange(self.classes_.size), counts)
        self._class_starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
        self._embedded = self._embed_prototypes(prototypes, self.layout_)
        # distances of identical data are zero up to rounding, which is
        # relative to the magnitude of the data
        self._rounding = 1e-9 * max(np.linalg.norm(p) for p in self._embedded)
        self.prototypes_ = (
            to_user_order(prototypes, self.quaternion_order)
            if self.layout_ == "pose" else prototypes
        )
        self.prototype_labels_ = self.classes_[self._prototype_class]
        if thresholds is None:
            if hasattr(self, "thresholds_"):
                del self.thresholds_
            self._output_labels = self.classes_
        else:
            self.thresholds_ = thresholds
            self._output_labels = _append_label(self.classes_, self.novelty_label_)
        if self.temperature == "auto":
            distances = np.concatenate(
                [self._class_state[label]["distances"] for label in self.classes_]
            )
            self.temperature_ = self._auto_temperature(np.median(distances))
        else:
            self.temperature_ = float(self.temperature)

    def _auto_temperature(self, median):
        """``median``, or 1.0 when it is zero or negligible.

        Negligible: below ``1e-9`` times the largest distance between two
        prototypes (identical demonstrations leave only rounding noise).
        """
        spread = self._pairwise(self._embedded, self._embedded, self.layout_).max()
        if np.isfinite(median) and median > 1e-9 * spread and median > 0:
            return float(median)
        return 1.0

    # ------------------------------------------------------------ prediction
    def transform(self, X):
        """Compute the distance of each trajectory to every prototype.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories, with the channel count seen in fit.

        Returns
        -------
        distances : ndarray of shape (n_trajectories, n_prototypes)
            Column ``j`` is the distance to ``prototypes_[j]``.
        """
        return self._pairwise(
            self._embed_queries(self._check_query(X), self.layout_),
            self._embedded, self.layout_,
        )

    def _nearest_prototype(self, X):
        return self._nearest(
            self._embed_queries(self._check_query(X), self.layout_),
            self._embedded, self.layout_,
        )

    def _class_scores(self, X):
        distances = self.transform(X)
        return -np.minimum.reduceat(distances, self._class_starts, axis=1)

    def decision_function(self, X):
        """Negative distance to the nearest prototype of each class.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        scores : ndarray of shape (n_trajectories, n_classes) or \
                (n_trajectories,)
            ``-min_j d(x, p_j)`` over the prototypes of each class (higher
            = closer). With two classes, scikit-learn's binary convention:
            the score of ``classes_[1]`` minus that of ``classes_[0]``,
            positive when the query is closer to ``classes_[1]``. With a
            single class (novelty detection on), one column.
        """
        scores = self._class_scores(X)
        if scores.shape[1] == 2:
            return scores[:, 1] - scores[:, 0]
        return scores

    def predict_proba(self, X):
        """Softmax of the class scores divided by ``temperature_``.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        proba : ndarray of shape (n_trajectories, n_classes)
            ``softmax(-d_c / temperature_)`` over the known classes (novelty
            is not a class here: see :meth:`predict` and
            :meth:`score_samples`).
        """
        return softmax(self._class_scores(X) / self.temperature_, axis=1)

    def predict(self, X):
        """Label of the nearest prototype, or ``novelty_label_`` if too far.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        y_pred : ndarray of shape (n_trajectories,)
            With novelty detection on, a query whose distance to its nearest
            prototype exceeds that prototype's class threshold
            (``thresholds_``; strictly greater) is labelled
            ``novelty_label_``.
        """
        indices, distances = self._nearest_prototype(X)
        classes = self._prototype_class[indices]
        if hasattr(self, "thresholds_"):
            novel = distances > self.thresholds_[classes] + self._rounding
            classes = np.where(novel, self.classes_.size, classes)
        return self._output_labels[classes]

    def score_samples(self, X):
        """Negative distance to the nearest prototype (higher = more normal).

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        scores : ndarray of shape (n_trajectories,)
            ``-min_j d(x, p_j)`` over all prototypes.
        """
        _, distances = self._nearest_prototype(X)
        return -distances

    # ----------------------------------------------------------- persistence
    def __getstate__(self):
        from . import __version__

        state = super().__getstate__()
        state["_skpih_version"] = __version__
        return state

    def __setstate__(self, state):
        from . import __version__

        state = dict(state)
        version = state.pop("_skpih_version", None)
        if version != __version__:
            warnings.warn(
                InconsistentVersionWarning(type(self).__name__, __version__, version)
            )
        super().__setstate__(state)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.three_d_array = True
        return tags
