"""What a prototype classifier learns about one class (private).

A class's :class:`ClassState` depends only on its own demonstrations, the
averaging parameters and a seed derived from its label: that is what lets
``partial_fit`` recompute the classes that receive data and keep the others,
with the result of a fresh fit.
"""

import zlib
from dataclasses import dataclass

import numpy as np

from .._core.averaging import (
    leave_one_out_averages,
    one_step_leave_one_out_averages,
)
from .._core.kmeans import kmeans_run
from .._core.modes import choose_n_modes
from .._core.timing import prototype_times


@dataclass
class ClassState:
    """The fitted state of one class.

    Attributes
    ----------
    demos : list of ndarray
        The class's validated demonstrations, in order.
    prototypes : list of ndarray of shape (n_waypoints_j, d)
        Its ``k`` prototypes (internal order; of one length with resampling
        on, of their DBA start's length without).
    distances : ndarray of shape (n_demos,)
        Each demonstration's distance to its nearest prototype of the class.
    embedded : list or ndarray
        The demonstrations embedded as queries are (resampled paths or RBF
        weights), for the ``"neighbors"`` novelty score.
    times : list of ndarray
        The time axis in seconds of each prototype
        (:func:`~skpih._core.timing.prototype_times`).
    loo : dict of str to ndarray of shape (n_demos,), or None
        Leave-one-out scores by kind: ``"prototype"``, each
        demonstration's distance to the prototypes computed without it;
        ``"neighbors"``, its distance to the nearest other demonstration;
        ``"one_step"``, as ``"prototype"`` with the one-step approximation of
        the averages without it (for ``temperature="auto"``). None when no
        kind is asked for or for one demonstration.
    n_iter : ndarray of shape (k,)
        DBA iterations run for each prototype (0 for the mean).
    """

    demos: list
    prototypes: list
    distances: np.ndarray
    embedded: object = None
    loo: object = None
    times: object = None
    n_iter: object = None


def label_key(label):
    """Stable 32-bit hash of a class label (independent of its position)."""
    kind = "str" if isinstance(label, (str, bytes, np.str_, np.bytes_)) else "num"
    return zlib.crc32(f"{kind}:{label}".encode())


def class_seed(random_base, label):
    """Seed of a class's randomness: depends on the label, not its position."""
    sequence = np.random.SeedSequence([random_base, label_key(label)])
    return int(sequence.generate_state(1)[0] & 0x7FFFFFFF)


def is_string_labels(labels):
    return labels.dtype.kind in "USO" and all(
        isinstance(c, (str, np.str_)) for c in labels
    )


def append_label(classes, label):
    """``classes`` followed by ``label``, in a dtype that holds both."""
    if is_string_labels(classes) == isinstance(label, str):
        return np.concatenate([classes, [label]])
    return np.concatenate([classes.astype(object), np.array([label], dtype=object)])


def class_prototypes(estimator, demos, layout, seed, memory, within=None):
    """``(prototypes, labels, supports, n_iter)`` of one class: its ``k``
    internal prototypes (a list of ``(n_waypoints, d)`` arrays), the
    prototype each demonstration was averaged into, where known each
    prototype's DBA support
    (:meth:`~skpih._core.averaging.AveragingSpec.average_and_support`; else
    None) and the DBA iterations of each prototype.

    One average; or, with ``k = n_prototypes_per_class > 1``, one per
    demonstration when there are at most ``k``, else DTW k-means clusters
    seeded by k-means++. With ``"auto"``, ``k`` is
    :func:`~skpih._core.modes.choose_n_modes` of ``within``, the distances
    between the demonstrations as queries, and the k-means starts from the
    medoids of its partition.
    """
    spec = estimator._averaging_spec()
    k = estimator.n_prototypes_per_class
    init = "k-means++"
    if k == "auto":
        k, medoids, _ = choose_n_modes(within, estimator.max_prototypes_per_class)
        init = [demos[i] for i in medoids]
    if k == 1:
        average, support, n_iter = spec.average_and_support(demos, layout,
                                                            memory)
        return [average], np.zeros(len(demos), int), [support], [n_iter]
    if k >= len(demos):
        runs = [spec.average_run([t], layout, memory) for t in demos]
        return ([run[0] for run in runs], np.arange(len(demos)),
                [None] * len(demos), [run[2] for run in runs])
    result = kmeans_run(
        demos, layout, k, estimator._clustering_metric(layout), spec,
        random_state=seed, window=estimator.window,
        orientation_weight=estimator.orientation_weight,
        n_jobs=estimator.n_jobs, memory=memory, init=init,
    )
    return (list(result.centroids), result.labels, [None] * k,
            list(result.centroid_n_iter))


def prototype_leave_one_out(estimator, demos, layout, prototypes, labels,
                            supports, queries, memory=None, one_step=False,
                            progress=None):
    """Each demonstration's distance to its class's prototypes with its own
    cluster averaged without it.

    The other clusters keep their prototypes; the own cluster's is averaged
    again from its other members (the mean exactly; DBA warm-started from
    the cluster's prototype, or its support where known, or with
    ``one_step`` its one-step approximation,
    :func:`~skpih._core.averaging.one_step_leave_one_out_averages`), or
    dropped if the demonstration was its only member (distance ``inf`` if
    it was the class's only prototype). The averages are cached through
    ``memory`` (classifiers with the same averaging share them).
    ``progress``, if given, is called once per demonstration (after its
    average, or at once for a cached cluster).
    """
    tick = Tick(progress)
    spec = estimator._averaging_spec()
    scores = np.empty(len(demos))
    averaging = (one_step_leave_one_out_averages if one_step
                 else leave_one_out_averages)
    for c in range(len(prototypes)):
        members = np.flatnonzero(labels == c)
        others = prototypes[:c] + prototypes[c + 1:]
        loo_averages = averaging if memory is None else memory.cache(averaging)
        before = tick.count
        averages = (loo_averages(spec, [demos[i] for i in members], layout,
                                 (prototypes[c], supports[c]), tick)
                    if members.size > 1 else [None])
        tick.catch_up(before + members.size)  # a cached or single cluster
        for i, average in zip(members, averages):
            held_out = others if average is None else others + [average]
            if not held_out:
                scores[i] = np.inf
                continue
            scores[i] = estimator._pairwise(
                _take(queries, [i]),
                estimator._embed_prototypes(held_out, layout), layout,
            ).min()
    return scores


def _take(items, indices):
    """``items[indices]`` for a list or an array."""
    if isinstance(items, np.ndarray):
        return items[indices]
    return [items[i] for i in indices]


class Unhashed:
    """Arguments carried into a cached function outside its cache key.

    ``memory.cache`` keys an entry by its arguments; a value of this class
    pickles (so hashes) as nothing, so that what it carries - the cache
    itself, the number of threads, a progress callback - shares entries
    across values that change no result.
    """

    def __init__(self, **values):
        self.__dict__.update(values)

    def __reduce__(self):
        return (Unhashed, ())


class Tick:
    """A progress callback that hashes as nothing (see :class:`Unhashed`)
    and counts its calls, so that steps a cache hit skipped can be made up
    (:meth:`catch_up`). ``callback`` may be None (it then only counts)."""

    def __init__(self, callback=None):
        self.callback = callback
        self.count = 0

    def __call__(self, n=1):
        self.count += n
        if self.callback is not None and n:
            self.callback(n)

    def catch_up(self, count):
        """Advance to ``count`` calls if fewer were made."""
        if count > self.count:
            self(count - self.count)

    def __reduce__(self):
        return (Tick, ())


def class_steps(n_demos, leave_one_out):
    """Progress steps of :func:`fit_class`: one for the prototypes, one per
    demonstration for each kind of prototype leave-one-out scores and one
    for the neighbours' (no leave-one-out for a single demonstration)."""
    if n_demos < 2:
        return 1
    per_demo = sum(kind in leave_one_out for kind in ("prototype", "one_step"))
    return 1 + n_demos * per_demo + ("neighbors" in leave_one_out)


#: Parameters that do not shape a class's state (``fit_class``).
_NOT_CLASS_PARAMETERS = ("n_jobs", "memory", "random_state", "prune",
                         "novelty_threshold", "novelty_quantile",
                         "novelty_margin", "novelty_label", "novelty_score",
                         "novelty_alpha", "temperature", "verbose")


def class_parameters(estimator):
    """The parameters of ``estimator`` that shape a class's state."""
    params = estimator.get_params(deep=False)
    for name in _NOT_CLASS_PARAMETERS:
        params.pop(name, None)
    return params


#: Version of :class:`ClassState` in the cache keys of
#: :func:`cached_fit_class`: entries an older skpih stored in a persistent
#: ``memory`` are not read back.
STATE_VERSION = 3


def cached_fit_class(estimator, demos, layout, seed, memory, leave_one_out,
                     progress=None, params=None):
    """:func:`fit_class` through ``memory``.

    The entry is keyed by the estimator's class, its parameters that shape a
    class's state (:func:`class_parameters`), the demonstrations, layout,
    seed and the leave-one-out kinds: fits that differ elsewhere (the
    novelty and temperature parameters, the other classes of the data)
    share it. ``progress``, if given, is called with a number of steps as
    :func:`fit_class` makes them (:func:`class_steps` in all, made up at
    once for a cached entry). ``params``: :func:`class_parameters` of the
    estimator, if the caller has them (a fit asks once for all classes).
    """
    tick = Tick(progress)
    state = memory.cache(_fit_class_of)(
        type(estimator),
        class_parameters(estimator) if params is None else params,
        demos, layout, seed,
        tuple(leave_one_out), STATE_VERSION,
        Unhashed(memory=memory, n_jobs=estimator.n_jobs, progress=tick),
    )
    tick.catch_up(class_steps(len(demos), leave_one_out))
    state.demos = demos
    return state


def _fit_class_of(estimator_class, params, demos, layout, seed, leave_one_out,
                  version, context):
    """:func:`fit_class` as the cache stores it: without the
    demonstrations, which key the entry and which the caller has (so a
    cache does not keep every fit's data alive)."""
    estimator = estimator_class(**params, n_jobs=context.n_jobs)
    state = fit_class(estimator, demos, layout, seed, context.memory,
                      leave_one_out, context.progress)
    state.demos = None
    return state


def fit_class(estimator, demos, layout, seed, memory, leave_one_out=(),
              progress=None):
    """The :class:`ClassState` of one class's validated demonstrations.

    ``leave_one_out`` lists the kinds of leave-one-out scores to compute
    (``"prototype"``, ``"one_step"``, ``"neighbors"``; with two
    demonstrations or more): each demonstration's distance to the
    prototypes averaged without it (:func:`prototype_leave_one_out`, exact
    or one-step), or to its nearest other demonstration. ``progress``, if
    given, is called with a number of steps (:func:`class_steps`).
    """
    queries = estimator._embed_queries(demos, layout)
    within = None
    if estimator.n_prototypes_per_class == "auto" or "neighbors" in leave_one_out:
        within = estimator._within(queries, layout)
    tick = progress if isinstance(progress, Tick) else Tick(progress)
    prototypes, labels, supports, n_iter = class_prototypes(
        estimator, demos, layout, seed, memory, within)
    tick()
    distances = estimator._pairwise(
        queries, estimator._embed_prototypes(prototypes, layout), layout
    )
    spec = estimator._averaging_spec()
    # configurations that differ only in the similarity measure share them
    timed = prototype_times if memory is None else memory.cache(
        prototype_times)
    times = [timed(spec, prototypes[c],
                   [demos[i] for i in np.flatnonzero(labels == c)]
                   or demos,  # an empty k-means cluster: all
                   layout, float(estimator.sampling_rate))
             for c in range(len(prototypes))]
    state = ClassState(demos=demos, prototypes=prototypes,
                       distances=distances.min(axis=1), embedded=queries,
                       times=times, n_iter=np.asarray(n_iter, dtype=np.int64))
    if not leave_one_out or len(demos) < 2:
        return state
    state.loo = {}
    for kind, one_step in (("prototype", False), ("one_step", True)):
        if kind in leave_one_out:
            state.loo[kind] = prototype_leave_one_out(
                estimator, demos, layout, prototypes, labels, supports,
                queries, memory, one_step=one_step, progress=tick)
    if "neighbors" in leave_one_out:
        others = within + np.diag(np.full(len(demos), np.inf))
        state.loo["neighbors"] = others.min(axis=1)
        tick()
    return state
