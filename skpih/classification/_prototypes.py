"""Nearest-prototype classification of trajectories (private).

A prototype classifier summarises the demonstrations of each class by one
or more average trajectories (*prototypes*) and labels a query with the
class of its nearest prototype. The two public classifiers differ only in
how prototypes and queries are embedded and compared (the hooks
``_embed``, ``_embed_prototypes``, ``_pairwise``); what a class learns is
:func:`fit_class`, a function of its own demonstrations, the parameters and
a seed drawn from its label, so that ``partial_fit`` refits only the
classes that receive data and gives the result of a fresh fit.
"""

import zlib
from dataclasses import dataclass

import numpy as np
from scipy.special import softmax
from sklearn.base import TransformerMixin
from sklearn.utils import check_random_state
from sklearn.utils.validation import check_memory

from .._core.averaging import (
    AveragingSpec,
    check_equal_lengths,
    leave_one_out_averages,
)
from .._core.kmeans import kmeans_run
from .._core.modes import choose_modes
from .._core.timing import prototype_times
from .._utils.params import (
    MEMORY,
    NON_NEGATIVE_REAL,
    ORIENTATION,
    PARAMETRIZATION,
    POSITIVE_INT,
    POSITIVE_REAL,
    StrOptions,
)
from .._utils.threads import one_blas_thread
from .._utils.validation import to_nan_padded, to_user_order
from ._base import _TrajectoryClassifier, resolve_params, take
from ._temperature import fit_temperature, sample_indices

#: Keys and defaults of ``averaging_params``.
AVERAGING_PARAMS = {"max_iter": 30, "tol": 1e-5, "orientation": "markley",
                    "parametrization": "time"}

_AVERAGING_PARAMS_CONSTRAINTS = {
    "max_iter": POSITIVE_INT,
    "tol": NON_NEGATIVE_REAL,
    "orientation": ORIENTATION,
    "parametrization": PARAMETRIZATION,
}

#: Accepted values of ``novelty_score``.
NOVELTY_SCORES = ("neighbors", "prototype")


@dataclass
class ClassState:
    """What a prototype classifier learns about one class.

    ``demos``: the validated demonstrations, in order; ``queries``: them
    embedded as queries are; ``prototypes``: the internal prototypes;
    ``members``: the prototype each demonstration was averaged into;
    ``distances``: each demonstration's distance to its nearest prototype
    of the class; ``times``: each prototype's time axis in seconds;
    ``n_iter``: the DBA iterations of each prototype (0 for the mean);
    ``loo``: leave-one-out novelty scores by kind (``"prototype"``, the
    distance to the prototypes averaged without the demonstration;
    ``"neighbors"``, to the nearest other demonstration), None without
    novelty calibration or for a single demonstration; ``modes``: the
    ``k`` it was fitted with (``n_prototypes_per_class``, or the medoids'
    indices that ``"auto"`` chose).
    """

    demos: list
    queries: object
    prototypes: list
    members: np.ndarray
    distances: np.ndarray
    times: list
    n_iter: np.ndarray
    loo: dict = None
    modes: object = None


def class_seed(random_base, label):
    """Seed of a class's randomness: from its label, not its position."""
    kind = ("str" if isinstance(label, (str, bytes, np.str_, np.bytes_))
            else "num")
    key = zlib.crc32(f"{kind}:{label}".encode())
    sequence = np.random.SeedSequence([random_base, key])
    return int(sequence.generate_state(1)[0] & 0x7FFFFFFF)


def class_prototypes(comparison, spec, k, demos, layout, seed, memory,
                     n_jobs):
    """``(prototypes, members, supports, n_iter)`` of one class.

    One average; with ``k > 1``, one per demonstration when there are at
    most ``k``, else DTW k-means clusters seeded by k-means++. ``k`` may be
    the indices of ``k`` demonstrations instead, the medoids of the class's
    modes (see :func:`~skpih._core.modes.choose_modes`): the k-means then
    starts from them. ``supports``: each prototype's DBA barycenter before
    resampling where known (warm start of its leave-one-out averages), else
    None.
    """
    init = "k-means++"
    if not isinstance(k, int):
        init, k = [demos[i] for i in k], len(k)
    if k == 1:
        average, support, n_iter = spec.average_and_support(demos, layout,
                                                            memory)
        return [average], np.zeros(len(demos), int), [support], [n_iter]
    if k >= len(demos):
        runs = [spec.average_run([t], layout, memory) for t in demos]
        return ([run[0] for run in runs], np.arange(len(demos)),
                [None] * len(demos), [run[2] for run in runs])
    result = kmeans_run(
        demos, layout, k, comparison.clustering_metric(layout), spec,
        random_state=seed, window=spec.window,
        orientation_weight=spec.orientation_weight, n_jobs=n_jobs,
        memory=memory, init=init)
    return (list(result.centroids), result.labels, [None] * k,
            list(result.centroid_n_iter))


def prototype_leave_one_out(comparison, spec, demos, layout, prototypes,
                            members, supports, queries, memory, n_jobs):
    """Each demonstration's distance to its class's prototypes with its own
    cluster averaged without it (the others keep theirs; a cluster of one is
    dropped, ``inf`` if it was the class's only prototype). The averages go
    through ``memory``."""
    averages_of = memory.cache(leave_one_out_averages)
    scores = np.empty(len(demos))
    for c in range(len(prototypes)):
        cluster = np.flatnonzero(members == c)
        others = prototypes[:c] + prototypes[c + 1:]
        averages = (averages_of(spec, [demos[i] for i in cluster], layout,
                                (prototypes[c], supports[c]))
                    if cluster.size > 1 else [None])
        for i, average in zip(cluster, averages):
            held_out = others if average is None else others + [average]
            scores[i] = (comparison.pairwise(
                take(queries, [i]),
                comparison.embed_prototypes(held_out, layout), layout,
                n_jobs).min() if held_out else np.inf)
    return scores


def fit_class(comparison, spec, k, rate, demos, layout, seed, loo_kind,
              memory, n_jobs=None):
    """The :class:`ClassState` of one class's validated demonstrations.

    A function of its arguments only (``memory``, which caches the
    averages, and ``n_jobs``, threads, change no result), so that a cache
    of it serves every fit that holds the same class: ``comparison`` and
    ``spec`` say how demonstrations are compared and averaged, ``k`` how
    many prototypes (:func:`class_prototypes`), ``rate`` the
    sampling rate of the time axes, ``seed`` the class's randomness and
    ``loo_kind`` (None, ``"prototype"`` or ``"neighbors"``) the
    leave-one-out scores to compute (with two demonstrations or more).
    """
    queries = comparison.embed(demos, layout)
    prototypes, members, supports, n_iter = class_prototypes(
        comparison, spec, k, demos, layout, seed, memory, n_jobs)
    distances = comparison.pairwise(
        queries, comparison.embed_prototypes(prototypes, layout), layout,
        n_jobs)
    timed = memory.cache(prototype_times)
    times = [timed(spec, prototypes[c],
                   [demos[i] for i in np.flatnonzero(members == c)]
                   or demos,  # an empty k-means cluster: all
                   layout, rate)
             for c in range(len(prototypes))]
    state = ClassState(demos=demos, queries=queries, prototypes=prototypes,
                       members=np.asarray(members), times=times,
                       distances=distances.min(axis=1),
                       n_iter=np.asarray(n_iter, dtype=np.int64))
    if loo_kind == "prototype" and len(demos) > 1:
        state.loo = {"prototype": prototype_leave_one_out(
            comparison, spec, demos, layout, prototypes, members, supports,
            queries, memory, n_jobs)}
    return state


class _PrototypeClassifier(TransformerMixin, _TrajectoryClassifier):
    """Nearest-prototype classifier of trajectories (shared implementation).

    Subclasses define ``__init__`` and ``_comparison()``, the
    :mod:`~skpih.classification._comparisons` value of their parameters.
    """

    _parameter_constraints = {
        **_TrajectoryClassifier.CONSTRAINTS,
        "averaging": [StrOptions({"dba", "mean"})],
        "averaging_params": [None, dict],
        "n_prototypes_per_class": [*POSITIVE_INT, StrOptions({"auto"})],
        "max_prototypes_per_class": POSITIVE_INT,
        "novelty_score": [StrOptions(set(NOVELTY_SCORES))],
        "temperature": [StrOptions({"auto", "median"}), *POSITIVE_REAL],
        "memory": MEMORY,
    }

    # --------------------------------------------------------------- hooks
    def _embed(self, trajectories, layout):
        return self._comparison().embed(trajectories, layout)

    def _embed_prototypes(self, prototypes, layout):
        return self._comparison().embed_prototypes(prototypes, layout)

    def _pairwise(self, Q, P, layout):
        return self._comparison().pairwise(Q, P, layout, self._n_jobs)

    def _nearest(self, Q, P, layout, exclude=None):
        return self._comparison().nearest(Q, P, layout, self._n_jobs, exclude)

    def _sign_ambiguous(self):
        return self._comparison().sign_ambiguous(self.layout_)

    # ---------------------------------------------------------- parameters
    def _averaging_params(self):
        return resolve_params(self.averaging_params, AVERAGING_PARAMS,
                              _AVERAGING_PARAMS_CONSTRAINTS,
                              "averaging_params")

    def _parametrization(self):
        return self._averaging_params()["parametrization"]

    def _check_params(self):
        super()._check_params()
        self._averaging_params()

    def _pose_only(self):
        return [("averaging_params={'orientation': 'qdtw'}",
                 self._averaging_params()["orientation"] == "qdtw")]

    def _spec(self):
        """The :class:`~skpih._core.averaging.AveragingSpec` of the
        prototypes."""
        averaging, metric = self._averaging_params(), self._metric_params()
        return AveragingSpec(
            averaging=self.averaging, max_iter=averaging["max_iter"],
            tol=averaging["tol"], window=metric["band"],
            orientation=averaging["orientation"], n_kernels=self.n_kernels,
            n_waypoints=self.n_waypoints,
            parametrization=averaging["parametrization"],
            orientation_weight=metric["orientation_weight"])

    def _check_X_y(self, X, y):
        X, trajectories, layout, y = super()._check_X_y(X, y)
        if self.averaging == "mean" and self.n_kernels is None:
            for label in np.unique(y):
                members = np.flatnonzero(y == label)
                check_equal_lengths(
                    [trajectories[i] for i in members], name="X",
                    what=f"averaging='mean' (class "
                         f"{np.asarray(label).item()!r})",
                    indices=members)
        return X, trajectories, layout, y

    # -------------------------------------------------------------- fitting
    def _loo_kind(self):
        """The leave-one-out scores a class's fit computes: those of the
        ``"prototype"`` novelty score when the threshold is learned."""
        return ("prototype" if self.novelty_threshold == "auto"
                and self.novelty_score == "prototype" else None)

    def _fit_classes(self, trajectories, layout, y, state, refit):
        labels, all_labels, demos = self._demonstrations(trajectories, y,
                                                         state)
        if not state:  # a fit draws the classes' seeds; partial_fit keeps them
            self._random_base = int(check_random_state(
                self.random_state).randint(np.iinfo(np.int32).max))
        to_fit = all_labels if refit else labels
        if self.averaging == "mean" and self.n_kernels is None and state:
            for label in to_fit:  # the stored demonstrations too
                check_equal_lengths(demos[label], what=(
                    f"averaging='mean' (class {np.asarray(label).item()!r},"
                    " the demonstrations of every call in order)"))
        memory = check_memory(self.memory)
        fit = memory.cache(fit_class, ignore=["memory", "n_jobs"])
        comparison, spec = self._comparison(), self._spec()
        modes = {label: self.n_prototypes_per_class for label in all_labels}
        if self.n_prototypes_per_class == "auto":
            modes = self._modes(comparison, demos, all_labels, layout)
            # a class whose modes changed is refitted too
            to_fit = [label for label in all_labels if label in to_fit
                      or state[label].modes != modes[label]]
        new_state = dict(state)
        for label in to_fit:
            new_state[label] = fit(
                comparison, spec, modes[label], float(self.sampling_rate),
                demos[label], layout, class_seed(self._random_base, label),
                self._loo_kind(), memory, self._n_jobs)
            new_state[label].modes = modes[label]
        self._set_fitted(new_state, layout, trajectories[0].shape[1],
                         all_labels)
        self._assemble()

    def _modes(self, comparison, demos, labels, layout):
        """The medoids of each class's modes, as indices of its
        demonstrations (:func:`~skpih._core.modes.choose_modes`, from the
        distances between all demonstrations as queries)."""
        queries = comparison.embed([d for label in labels for d in demos[label]],
                                   layout)
        classes = np.repeat(np.arange(len(labels)),
                            [len(demos[label]) for label in labels])
        starts = np.concatenate(([0], np.cumsum(np.bincount(classes))[:-1]))
        medoids = choose_modes(comparison.within(queries, layout,
                                                 self._n_jobs),
                               classes, self.max_prototypes_per_class)
        return {label: tuple(int(i - starts[c]) for i in medoids[c])
                for c, label in enumerate(labels)}

    def _assemble(self):
        """Fitted attributes from the per-class state, in classes_ order."""
        states = [self._class_state[label] for label in self.classes_]
        counts = np.array([len(state.prototypes) for state in states])
        self.n_prototypes_ = counts
        prototypes = [p for state in states for p in state.prototypes]
        self.prototype_n_iter_ = np.concatenate(
            [state.n_iter for state in states]).astype(np.int64)
        self.n_iter_ = int(self.prototype_n_iter_.max())
        self._prototype_class = np.repeat(np.arange(self.classes_.size),
                                          counts)
        self._class_starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
        self._embedded = self._embed_prototypes(prototypes, self.layout_)
        # distances of identical data are zero up to rounding, which is
        # relative to the magnitude of the data
        self._rounding = 1e-9 * max(np.linalg.norm(p) for p in self._embedded)
        stacked = (np.stack(prototypes)
                   if len({p.shape[0] for p in prototypes}) == 1
                   else to_nan_padded(prototypes))
        self.prototypes_ = (to_user_order(stacked, self.quaternion_order)
                            if self.layout_ == "pose" else stacked)
        self.prototype_labels_ = self.classes_[self._prototype_class]
        self.prototype_times_ = [t.copy() for state in states
                                 for t in state.times]
        # every training demonstration as queries are, and its class
        self._train_class = np.repeat(np.arange(self.classes_.size),
                                      [len(state.demos) for state in states])
        self._train_queries = (
            np.concatenate([state.queries for state in states])
            if isinstance(states[0].queries, np.ndarray)  # RBF weights
            else [q for state in states for q in state.queries])
        self._fit_novelty(*self._leave_one_out(states), self._rounding)
        if self.temperature == "auto":
            self.temperature_ = self._auto_temperature()
        elif self.temperature == "median":
            self.temperature_ = self._median_temperature()
        else:
            self.temperature_ = float(self.temperature)

    def _leave_one_out(self, states):
        """``(raw, own, against)`` of :meth:`_fit_novelty`: each training
        demonstration's leave-one-out novelty score, its class and the class
        it was measured against (``"prototype"``: its own; ``"neighbors"``:
        its nearest other demonstration's, over all classes)."""
        own = self._train_class
        if self.novelty_threshold != "auto":
            return np.zeros(0), own[:0], own[:0]
        if self.novelty_score == "prototype":
            raw = [state.loo["prototype"] if state.loo else None
                   for state in states]
            keep = np.concatenate([np.full(len(state.demos), r is not None)
                                   for state, r in zip(states, raw)])
            return (np.concatenate([r for r in raw if r is not None] or [[]]),
                    own[keep], own[keep])
        if own.size < 2:
            return np.zeros(0), own[:0], own[:0]
        indices, raw = self._nearest(self._train_queries, self._train_queries,
                                     self.layout_, exclude=np.arange(own.size))
        return raw, own, own[indices]

    # ---------------------------------------------------------- temperature
    def _auto_temperature(self):
        """The temperature of ``temperature="auto"``: the likelihood of the
        training labels maximised (:func:`~._temperature.fit_temperature`)
        over the demonstrations' distances to every class's nearest
        prototype, the own class's taken ``m / (m - 1)`` times farther, for
        a demonstration averaged into a prototype with ``m`` members: the
        leave-one-out distance of an arithmetic mean (the in-sample distance
        is biased low and would make the probabilities over-confident); a
        prototype of one demonstration says nothing (``inf``). At most
        :data:`~._temperature.MAX_SAMPLES` demonstrations, spread evenly
        over each class's. :meth:`_median_temperature` when the labels say
        nothing about it."""
        if self.classes_.size > 1:
            states = [self._class_state[label] for label in self.classes_]
            chosen = sample_indices([len(state.demos) for state in states])
            rows, labels = [], []
            for index, (state, keep) in enumerate(zip(states, chosen)):
                distances = self._pairwise(take(state.queries, keep),
                                           self._embedded, self.layout_)
                per_class = np.minimum.reduceat(distances, self._class_starts,
                                                axis=1)
                sizes = np.bincount(state.members)[state.members[keep]]
                # the where computes both sides: 0 / 0 for an exact prototype
                # of one demonstration, which it discards
                with np.errstate(divide="ignore", invalid="ignore"):
                    per_class[:, index] = np.where(
                        sizes > 1, state.distances[keep] * sizes / (sizes - 1),
                        np.inf)
                rows.append(per_class)
                labels.append(np.full(keep.size, index))
            temperature = fit_temperature(
                self._clip_rounding(np.concatenate(rows)),
                np.concatenate(labels))
            if temperature is not None:
                return temperature
        return self._median_temperature()

    def _median_temperature(self):
        """The median distance of the demonstrations to their own class's
        nearest prototype, or 1.0 when that is within rounding of zero."""
        median = float(np.median(self._clip_rounding(np.concatenate(
            [self._class_state[label].distances for label in self.classes_]))))
        return median if median > 0 else 1.0

    # -------------------------------------------------------------- queries
    @one_blas_thread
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
        return self._pairwise(self._embed(self._check_query(X), self.layout_),
                              self._embedded, self.layout_)

    def _class_scores(self, X):
        return -np.minimum.reduceat(self.transform(X), self._class_starts,
                                    axis=1)

    @one_blas_thread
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
            the score of ``classes_[1]`` minus that of ``classes_[0]``. With
            a single class (novelty detection on), one column.
        """
        scores = self._class_scores(X)
        if scores.shape[1] == 2:
            return scores[:, 1] - scores[:, 0]
        return scores

    @one_blas_thread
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

    @one_blas_thread
    def predict(self, X):
        """Label of the nearest prototype, or ``novelty_label_`` if novel.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        y_pred : ndarray of shape (n_trajectories,)
            The class of the nearest prototype. With novelty detection on, a
            query is labelled ``novelty_label_`` instead when it is novel:
            with ``novelty_threshold="auto"``, when its conformal p-value
            (:meth:`novelty_pvalues`) is at most ``novelty_alpha_``; with a
            float threshold, when its novelty score exceeds it (strictly,
            beyond a rounding tolerance).
        """
        return self._predict_labels(
            self._embed(self._check_query(X), self.layout_),
            lambda queries: self._prototype_class[self._nearest(
                queries, self._embedded, self.layout_)[0]])

    def _novelty_scores(self, queries):
        """``(class index, raw score)`` of embedded queries: the distance to
        the nearest prototype and its class (``"prototype"``, or without
        novelty detection), or to the nearest training demonstration of any
        class and its class (``"neighbors"``)."""
        if self.novelty_score == "prototype" or self.novelty_threshold is None:
            indices, distances = self._nearest(queries, self._embedded,
                                               self.layout_)
            return self._prototype_class[indices], self._clip_rounding(
                distances)
        indices, distances = self._nearest(queries, self._train_queries,
                                           self.layout_)
        return self._train_class[indices], self._clip_rounding(distances)

    def _prefix_candidates(self):
        """The training demonstrations sampled at the mean time step of the
        prototypes' waypoints, their class indices, and that step."""
        steps = [(t[-1] - t[0]) / (t.size - 1)
                 for t in self.prototype_times_ if t.size > 1]
        return self._demonstrations_at(float(np.mean(steps)) if steps
                                       else 1.0 / float(self.sampling_rate))
