"""What a prototype classifier learns about one class (private).

A class's :class:`ClassState` depends only on its own demonstrations, the
averaging parameters and a seed derived from its label: that is what lets
``partial_fit`` recompute the classes that receive data and keep the others,
with the result of a fresh fit.
"""

import zlib
from dataclasses import dataclass

import numpy as np

from .._core.averaging import leave_one_out_averages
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
    prototypes : ndarray of shape (k, n_waypoints, d)
        Its prototypes (internal order).
    distances : ndarray of shape (n_demos,)
        Each demonstration's distance to its nearest prototype of the class.
    embedded : list or ndarray
        The demonstrations embedded as queries are (resampled paths or RBF
        weights), for the ``"neighbors"`` novelty score.
    times : list of ndarray
        The time axis in seconds of each prototype
        (:func:`~skpih._core.timing.prototype_times`).
    loo : dict of str to ndarray of shape (n_demos,), or None
        Leave-one-out novelty scores by kind: ``"prototype"``, each
        demonstration's distance to the prototypes computed without it;
        ``"neighbors"``, its distance to the nearest other demonstration.
        None without novelty threshold learning or for one demonstration.
    """

    demos: list
    prototypes: np.ndarray
    distances: np.ndarray
    embedded: object = None
    loo: object = None
    times: object = None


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
    """``(prototypes, labels, supports)`` of one class: its internal
    prototypes ``(k, n_waypoints, d)``, the prototype each demonstration
    was averaged into and, where known, each prototype's DBA support
    (:meth:`~skpih._core.averaging.AveragingSpec.average_and_support`; else
    None).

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
        average, support = spec.average_and_support(demos, layout, memory)
        return average[None], np.zeros(len(demos), int), [support]
    if k >= len(demos):
        return (np.stack([spec.average([t], layout, memory) for t in demos]),
                np.arange(len(demos)), [None] * len(demos))
    result = kmeans_run(
        demos, layout, k, estimator._clustering_metric(layout), spec,
        random_state=seed, window=estimator.window,
        orientation_weight=estimator.orientation_weight,
        n_jobs=estimator.n_jobs, memory=memory, init=init,
    )
    return np.stack(result.centroids), result.labels, [None] * k


def prototype_leave_one_out(estimator, demos, layout, prototypes, labels,
                            supports, queries, memory=None):
    """Each demonstration's distance to its class's prototypes with its own
    cluster averaged without it.

    The other clusters keep their prototypes; the own cluster's is averaged
    again from its other members (the mean exactly; DBA warm-started from
    the cluster's prototype, or its support where known), or dropped if the
    demonstration was its only member. The averages are cached through
    ``memory`` (classifiers with the same averaging share them).
    """
    spec = estimator._averaging_spec()
    scores = np.empty(len(demos))
    for c in range(prototypes.shape[0]):
        members = np.flatnonzero(labels == c)
        others = np.delete(prototypes, c, axis=0)
        loo_averages = (leave_one_out_averages if memory is None
                        else memory.cache(leave_one_out_averages))
        averages = (loo_averages(spec, [demos[i] for i in members], layout,
                                 (prototypes[c], supports[c]))
                    if members.size > 1 else [None])
        for i, average in zip(members, averages):
            held_out = others if average is None else np.concatenate(
                [others, average[None]])
            scores[i] = estimator._pairwise(
                queries[i:i + 1], estimator._embed_prototypes(held_out, layout),
                layout,
            ).min()
    return scores


class Unhashed:
    """Arguments carried into a cached function outside its cache key.

    ``memory.cache`` keys an entry by its arguments; a value of this class
    pickles (so hashes) as nothing, so that what it carries - the cache
    itself, the number of threads - shares entries across values that
    change no result.
    """

    def __init__(self, **values):
        self.__dict__.update(values)

    def __reduce__(self):
        return (Unhashed, ())


#: Parameters that do not shape a class's state (``fit_class``).
_NOT_CLASS_PARAMETERS = ("n_jobs", "memory", "random_state", "prune",
                         "novelty_threshold", "novelty_quantile",
                         "novelty_margin", "novelty_label", "novelty_score",
                         "novelty_alpha", "temperature")


def class_parameters(estimator):
    """The parameters of ``estimator`` that shape a class's state."""
    params = estimator.get_params(deep=False)
    for name in _NOT_CLASS_PARAMETERS:
        params.pop(name, None)
    return params


def cached_fit_class(estimator, demos, layout, seed, memory, leave_one_out):
    """:func:`fit_class` through ``memory``.

    The entry is keyed by the estimator's class, its parameters that shape a
    class's state (:func:`class_parameters`), the demonstrations, layout,
    seed and the leave-one-out kinds: fits that differ elsewhere (the
    novelty and temperature parameters, the other classes of the data)
    share it.
    """
    return memory.cache(_fit_class_of)(
        type(estimator), class_parameters(estimator), demos, layout, seed,
        tuple(leave_one_out), Unhashed(memory=memory, n_jobs=estimator.n_jobs),
    )


def _fit_class_of(estimator_class, params, demos, layout, seed, leave_one_out,
                  context):
    estimator = estimator_class(**params, n_jobs=context.n_jobs)
    return fit_class(estimator, demos, layout, seed, context.memory,
                     leave_one_out)


def fit_class(estimator, demos, layout, seed, memory, leave_one_out=()):
    """The :class:`ClassState` of one class's validated demonstrations.

    ``leave_one_out`` lists the kinds of leave-one-out scores to compute
    (``"prototype"``, ``"neighbors"``; with two demonstrations or more):
    each demonstration's distance to the prototypes averaged without it
    (:func:`prototype_leave_one_out`), or to its nearest other
    demonstration.
    """
    queries = estimator._embed_queries(demos, layout)
    within = None
    if estimator.n_prototypes_per_class == "auto" or "neighbors" in leave_one_out:
        within = estimator._pairwise(queries, queries, layout)
        np.fill_diagonal(within, 0.0)
    prototypes, labels, supports = class_prototypes(estimator, demos, layout,
                                                    seed, memory, within)
    distances = estimator._pairwise(
        queries, estimator._embed_prototypes(prototypes, layout), layout
    )
    spec = estimator._averaging_spec()
    times = [prototype_times(spec, prototypes[c],
                             [demos[i] for i in np.flatnonzero(labels == c)]
                             or demos,  # an empty k-means cluster: all
                             layout, float(estimator.sampling_rate))
             for c in range(prototypes.shape[0])]
    state = ClassState(demos=demos, prototypes=prototypes,
                       distances=distances.min(axis=1), embedded=queries,
                       times=times)
    if not leave_one_out or len(demos) < 2:
        return state
    state.loo = {}
    if "prototype" in leave_one_out:
        state.loo["prototype"] = prototype_leave_one_out(
            estimator, demos, layout, prototypes, labels, supports, queries,
            memory)
    if "neighbors" in leave_one_out:
        others = within + np.diag(np.full(len(demos), np.inf))
        state.loo["neighbors"] = others.min(axis=1)
    return state
