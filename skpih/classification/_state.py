"""What a prototype classifier learns about one class (private).

A class's :class:`ClassState` depends only on its own demonstrations, the
averaging parameters and a seed derived from its label: that is what lets
``partial_fit`` recompute the classes that receive data and keep the others,
with the result of a fresh fit.
"""

import zlib
from dataclasses import dataclass

import numpy as np

from .._core.kmeans import kmeans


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
    loo : ndarray of shape (n_demos,) or None
        Each demonstration's distance to the prototypes computed without it
        (novelty thresholds ``"auto"``; None otherwise or for one demo).
    """

    demos: list
    prototypes: np.ndarray
    distances: np.ndarray
    loo: object = None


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


def class_prototypes(estimator, demos, layout, seed, memory):
    """Internal prototypes ``(k, n_waypoints, d)`` of one class.

    One average; or, with ``k = n_prototypes_per_class > 1``, one per
    demonstration when there are at most ``k``, else DTW k-means clusters.
    """
    spec = estimator._averaging_spec()
    k = estimator.n_prototypes_per_class
    if k == 1:
        return spec.average(demos, layout, memory)[None]
    if k >= len(demos):
        return np.stack([spec.average([t], layout, memory) for t in demos])
    metric = estimator._clustering_metric(layout)
    return kmeans(
        demos, layout, k, metric, spec, random_state=seed,
        window=estimator.window, orientation_weight=estimator.orientation_weight,
        n_jobs=estimator.n_jobs, memory=memory,
    )[1]


def fit_class(estimator, demos, layout, seed, memory, leave_one_out):
    """The :class:`ClassState` of one class's validated demonstrations.

    With ``leave_one_out`` (and two demonstrations or more), also each
    demonstration's distance to the prototypes averaged without it.
    """
    prototypes = class_prototypes(estimator, demos, layout, seed, memory)
    queries = estimator._embed_queries(demos, layout)
    distances = estimator._pairwise(
        queries, estimator._embed_prototypes(prototypes, layout), layout
    )
    state = ClassState(demos=demos, prototypes=prototypes,
                       distances=distances.min(axis=1))
    if leave_one_out and len(demos) > 1:
        loo = np.empty(len(demos))
        for i in range(len(demos)):
            held_out = class_prototypes(estimator, demos[:i] + demos[i + 1:],
                                        layout, seed, memory)
            loo[i] = estimator._pairwise(
                queries[i:i + 1], estimator._embed_prototypes(held_out, layout),
                layout,
            ).min()
        state.loo = loo
    return state
