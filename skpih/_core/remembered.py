"""DTW results remembered by content within a block (private).

Fits on overlapping data compute the same things again and again: the
experiments' splits draw 7 of an error type's corrections, so its k-means
seeding, the medoids of its DBA starts and the distances between its
demonstrations as queries meet each pair in many splits (5,544 pairs of
k-means seeding in ``skpih reproduce``, 540 of them distinct), and the
novelty experiment's fits, one per held-out type and novelty score, search
the nearest prototype or demonstration of the same queries among the same
series (4,836 of 13,500 searches). Within a :func:`remembering`
block, :func:`within_costs` (the matrix of a set against itself,
:func:`skpih._core.distances.accumulated_cdist`) takes the pairs it has seen
from the store and computes the others, and :func:`nearest_of` (the nearest
series of each query, :func:`skpih._core.distances.nearest`) the queries it
has searched among the same series.

A pair is keyed by the bytes and shapes of its two series, in either order,
and by the kernel's setting (kind, window, orientation weight): the kernels'
cost of a pair is the same bit for bit whatever the other series computed
with it (each recurrence is its own lane) and whichever of the two comes
first (the local costs, ``(a - b)**2`` channel by channel in channel order
or QDTW's, are symmetric, and so is ``min(diagonal, up, left)``), so the
matrix is bit for bit the one computed without a store. A search is keyed
by its query, the series searched (all of them, in order) and the setting:
each query is searched on its own, whatever the other queries. Outside a
block nothing is remembered.
"""

import contextlib
import contextvars
import hashlib

import numpy as np

_STORE = contextvars.ContextVar("skpih_remembered", default=None)

#: A set's pairs are computed in one call of the kernel (instead of row by
#: row against the series they lack) when more than this fraction of them
#: is missing.
FULL_FRACTION = 0.5


@contextlib.contextmanager
def remembering(store):
    """Within the block, :func:`within_costs` and :func:`nearest_of` of this
    thread (and of the code it calls) remember their results in ``store``, a
    dict (None: none)."""
    token = _STORE.set(store)
    try:
        yield store
    finally:
        _STORE.reset(token)


def active_store():
    """The store of the enclosing :func:`remembering`, or None."""
    return _STORE.get()


def series_key(series):
    """The key bytes of one series: its shape and the sha1 of its bytes."""
    array = np.ascontiguousarray(series)
    return (f"{array.dtype.str}{array.shape}".encode()
            + hashlib.sha1(array.data).digest())


def within_costs(series, setting, store, compute, compute_rows):
    """The symmetric ``(n, n)`` matrix of accumulated costs of ``series``,
    its diagonal 0, through ``store``.

    ``setting`` is a hashable key of everything else the cost depends on.
    ``compute()`` returns the whole matrix (as the kernel does without a
    store), ``compute_rows(i, js)`` the costs of ``series[i]`` against
    ``series[j]`` for ``j`` in ``js``. Every cost computed is stored.
    """
    n = len(series)
    keys = [series_key(s) for s in series]

    def pair(i, j):
        a, b = keys[i], keys[j]
        return (setting, a, b) if a <= b else (setting, b, a)

    out = np.zeros((n, n))
    missing = {}
    n_missing = 0
    for i in range(n):
        for j in range(i + 1, n):
            value = store.get(pair(i, j))
            if value is None:
                missing.setdefault(i, []).append(j)
                n_missing += 1
            else:
                out[i, j] = out[j, i] = value
    if not n_missing:
        return out
    if n_missing > FULL_FRACTION * (n * (n - 1) // 2):
        out = compute()
        for i in range(n):
            for j in range(i + 1, n):
                store[pair(i, j)] = float(out[i, j])
        return out
    for i, js in missing.items():
        for j, value in zip(js, compute_rows(i, js)):
            out[i, j] = out[j, i] = value
            store[pair(i, j)] = float(value)
    return out


def nearest_of(queries, series, setting, store, search):
    """``(indices, costs, n_runs)`` of the nearest of ``series`` to each
    query, through ``store``.

    ``search(indices)`` runs the search of the queries at ``indices`` (a
    list) and returns the three arrays for them; the queries already
    searched among these ``series`` with this ``setting`` are taken from
    the store, with the number of DP runs their search made.
    """
    digest = hashlib.sha1()
    for s in series:
        digest.update(series_key(s))
    among = (setting, len(series), digest.digest())
    keys = [(among, series_key(q)) for q in queries]
    missing = [i for i, key in enumerate(keys) if key not in store]
    if missing:
        for i, found in zip(missing, zip(*search(missing))):
            store[keys[i]] = tuple(found)
    indices, costs, n_runs = zip(*(store[key] for key in keys))
    return (np.array(indices, dtype=np.int64), np.array(costs, dtype=np.float64),
            np.array(n_runs, dtype=np.int64))
