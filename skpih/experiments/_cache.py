"""The in-process barycenter cache shared by an experiment's fits (private)."""

import copy
import threading

import joblib


class SharedMemory:
    """In-process cache with the ``joblib.Memory`` interface (``cache``).

    The experiment's fits share their DBA barycenters through it (see the
    classifiers' ``memory`` parameter): configurations that differ only in
    the similarity measure, the leave-one-out fits of the novelty
    thresholds and k-means clusters that recur across splits compute each
    barycenter once. Entries are keyed by a ``joblib.hash`` (sha1) of the
    function and its arguments; a thread asking for an entry that another thread is
    computing waits for it instead of computing it again. Every call
    returns a copy, as ``joblib.Memory`` returns a fresh load.

    Like a ``joblib.Memory`` it is a handle: copies of an estimator holding
    it (``copy.deepcopy``) share it. Sent to another process (a process or
    dask backend of joblib), it arrives empty and caches there.
    """

    def __init__(self):
        self._entries = {}
        self._locks = {}
        self._guard = threading.Lock()

    def __deepcopy__(self, memo):
        return self

    def __getstate__(self):
        return {}

    def __setstate__(self, state):
        self.__init__()

    def cache(self, func):
        def cached(*args, **kwargs):
            # sha1: twice md5's throughput on the arrays' bytes, which are
            # most of a key's cost (the keys never leave the process)
            key = joblib.hash((func.__module__, func.__qualname__, args,
                               kwargs), hash_name="sha1")
            with self._guard:
                lock = self._locks.setdefault(key, threading.Lock())
            with lock:
                if key not in self._entries:
                    self._entries[key] = func(*args, **kwargs)
                return copy.deepcopy(self._entries[key])

        return cached
