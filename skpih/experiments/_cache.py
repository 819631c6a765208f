"""The barycenter cache shared by an experiment's fits, one per process
(private)."""

import copy
import hashlib
import threading
import uuid
import weakref

import joblib
import numpy as np

# argument types keyed by their repr (exact for floats, typed for numpy's)
_PLAIN = (str, bytes, int, float, bool, type(None), np.generic)


def _update(digest, obj):
    """Feed ``obj`` to ``digest``: arrays by dtype, shape and bytes, lists,
    tuples and dicts item by item, plain values by type and repr, anything
    else by its ``joblib.hash``. Equal keys for equal content, as
    ``joblib.hash`` gives, without pickling the arrays in Python."""
    if isinstance(obj, np.ndarray) and obj.dtype.kind in "biufc":
        digest.update(f"A{obj.dtype.str}{obj.shape}".encode())
        digest.update(np.ascontiguousarray(obj).data)
    elif isinstance(obj, (list, tuple)):
        digest.update(f"{type(obj).__name__}{len(obj)}(".encode())
        for item in obj:
            _update(digest, item)
        digest.update(b")")
    elif isinstance(obj, dict) and all(isinstance(k, str) for k in obj):
        digest.update(f"D{len(obj)}(".encode())
        for key in sorted(obj):
            _update(digest, key)
            _update(digest, obj[key])
        digest.update(b")")
    elif isinstance(obj, _PLAIN):
        digest.update(f"{type(obj).__name__}:{obj!r};".encode())
    else:
        digest.update(f"O{joblib.hash(obj, hash_name='sha1')};".encode())


def cache_key(*parts):
    """sha1 hex digest of ``parts`` (see :func:`_update`)."""
    digest = hashlib.sha1()
    _update(digest, parts)
    return digest.hexdigest()


#: The caches made in this process, by name (weakly: a cache lives as long
#: as the estimators holding it).
_OWN = weakref.WeakValueDictionary()
#: The caches received by this worker process, by name, the most recently
#: used last: a task finds there the cache of the tasks before it.
_RECEIVED = {}
#: How many received caches a worker keeps (an experiment uses one; they go
#: with the worker when joblib retires it).
_KEEP = 2
_REGISTRY_LOCK = threading.Lock()


def process_cache(token):
    """This process's :class:`SharedMemory` named ``token``: the one made
    here, or the one received before, or a new, empty one."""
    with _REGISTRY_LOCK:
        memory = _OWN.get(token)
        if memory is not None:
            return memory
        memory = _RECEIVED.pop(token, None)
        if memory is None:
            memory = SharedMemory.__new__(SharedMemory)
            memory._start(token)
        _RECEIVED[token] = memory
        while len(_RECEIVED) > _KEEP:
            del _RECEIVED[next(iter(_RECEIVED))]
    return memory


class SharedMemory:
    """A process's cache with the ``joblib.Memory`` interface (``cache``).

    The experiment's fits share their DBA barycenters through it (see the
    classifiers' ``memory`` parameter): configurations that differ only in
    the similarity measure, the leave-one-out fits of the novelty
    thresholds and k-means clusters that recur across splits compute each
    barycenter once. Entries are keyed by a sha1 of the function and its
    arguments (:func:`cache_key`); a thread asking for an entry that another
    thread is computing waits for it instead of computing it again. Every call
    returns a copy, as ``joblib.Memory`` returns a fresh load.

    Like a ``joblib.Memory`` it is a handle: copies of an estimator holding
    it (``copy.deepcopy``) share it. Sent to another process (a process or
    dask backend of joblib), it arrives as that process's cache of the same
    name (:func:`process_cache`): empty at first, then shared by every task
    the process runs (a worker keeps the caches of its last ``_KEEP``
    experiments; the process that made a cache holds it only through the
    estimators that use it).
    """

    def __init__(self):
        self._start(uuid.uuid4().hex)
        with _REGISTRY_LOCK:
            _OWN[self._token] = self

    def _start(self, token):
        self._token = token
        self._entries = {}
        self._locks = {}
        self._guard = threading.Lock()

    def __deepcopy__(self, memo):
        return self

    def __reduce__(self):
        return process_cache, (self._token,)

    def cache(self, func):
        def cached(*args, **kwargs):
            # the arrays' bytes straight into sha1 (twice md5's throughput;
            # the keys never leave the process): joblib.hash pickles them
            # in Python first, which cost more than the hashing
            key = cache_key(func.__module__, func.__qualname__, args, kwargs)
            with self._guard:
                lock = self._locks.setdefault(key, threading.Lock())
            with lock:
                if key not in self._entries:
                    self._entries[key] = func(*args, **kwargs)
                return copy.deepcopy(self._entries[key])

        return cached
