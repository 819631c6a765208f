"""The barycenter cache shared by an experiment's fits, one per process,
its entries shared with the worker processes it is sent to (private)."""

import copy
import dataclasses
import hashlib
import os
import pickle
import shutil
import tempfile
import threading
import types
import uuid
import weakref

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: no cross-process locks
    fcntl = None

import joblib
import numpy as np

# argument types keyed by their repr (exact for floats, typed for numpy's)
_PLAIN = (str, bytes, int, float, bool, type(None), np.generic)


def _plain(obj):
    """The key bytes of a plain value: its type and repr."""
    return f"{type(obj).__name__}:{obj!r};".encode()


def _reduced(obj):
    """``(class, arguments)`` of an object whose class defines its own
    ``__reduce__`` as a call of the class (a pickle of those two, such as
    the classifiers' ``Unhashed`` context); else None."""
    cls = type(obj)
    if cls.__reduce__ is object.__reduce__:
        return None
    reduced = obj.__reduce__()
    if (isinstance(reduced, tuple) and len(reduced) == 2
            and reduced[0] is cls and isinstance(reduced[1], tuple)):
        return reduced
    return None


def _array_digest(obj, memo, record):
    """sha1 digest of an array's bytes; from ``memo`` (id to ``(array,
    digest)``) where it holds this very array, stored there with
    ``record``."""
    if memo is not None:
        hit = memo.get(id(obj))
        if hit is not None and hit[0] is obj:
            return hit[1]
    value = hashlib.sha1(np.ascontiguousarray(obj).data).digest()
    if record:
        memo[id(obj)] = (obj, value)
    return value


def _update(digest, obj, memo=None, record=False):
    """Feed ``obj`` to ``digest``: arrays by dtype, shape and bytes' sha1 (see
    :func:`_array_digest` for ``memo`` and ``record``), lists,
    tuples and dicts item by item, plain values by type and repr, classes
    and functions by their qualified name, frozen dataclasses by class and
    fields, objects that pickle as a call of their class by class and
    arguments, anything else by its ``joblib.hash``. Equal keys for equal
    content, as ``joblib.hash`` gives, without pickling in Python."""
    if isinstance(obj, np.ndarray) and obj.dtype.kind in "biufc":
        digest.update(f"A{obj.dtype.str}{obj.shape}".encode())
        digest.update(_array_digest(obj, memo, record))
    elif isinstance(obj, (list, tuple)):
        digest.update(f"{type(obj).__name__}{len(obj)}(".encode())
        for item in obj:
            if isinstance(item, _PLAIN):
                digest.update(_plain(item))
            else:
                _update(digest, item, memo, record)
        digest.update(b")")
    elif isinstance(obj, dict) and all(isinstance(k, str) for k in obj):
        digest.update(f"D{len(obj)}(".encode())
        for key in sorted(obj):
            value = obj[key]
            if isinstance(value, _PLAIN):
                digest.update(_plain(key) + _plain(value))
            else:
                digest.update(_plain(key))
                _update(digest, value, memo, record)
        digest.update(b")")
    elif isinstance(obj, _PLAIN):
        digest.update(_plain(obj))
    elif isinstance(obj, (type, types.FunctionType)):
        # by reference, as pickle (and so joblib.hash) has them
        digest.update(f"T{obj.__module__}:{obj.__qualname__};".encode())
    elif (dataclasses.is_dataclass(obj)
          and type(obj).__dataclass_params__.frozen):
        _update(digest, ("dataclass", type(obj), [
            (field.name, getattr(obj, field.name))
            for field in dataclasses.fields(obj)]), memo, record)
    elif (reduced := _reduced(obj)) is not None:
        _update(digest, ("reduced",) + reduced, memo, record)
    else:
        digest.update(f"O{joblib.hash(obj, hash_name='sha1')};".encode())


def cache_key(*parts, memo=None, record=False):
    """sha1 hex digest of ``parts`` (see :func:`_update`)."""
    digest = hashlib.sha1()
    _update(digest, parts, memo, record)
    return digest.hexdigest()


#: Per thread, while a cached call computes its entry: the digests of the
#: arrays among its arguments (:func:`_array_digest`), so that the cached
#: calls it makes with them hash each of them once.
_CALL = threading.local()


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


def process_cache(token, store=None):
    """This process's :class:`SharedMemory` named ``token``: the one made
    here, or the one received before, or a new one, empty but for the
    entries of the shared ``store`` directory."""
    with _REGISTRY_LOCK:
        memory = _OWN.get(token)
        if memory is not None:
            return memory
        memory = _RECEIVED.pop(token, None)
        if memory is None:
            memory = SharedMemory.__new__(SharedMemory)
            memory._start(token, store)
        _RECEIVED[token] = memory
        while len(_RECEIVED) > _KEEP:
            del _RECEIVED[next(iter(_RECEIVED))]
    return memory


_MISSING = object()


class _FileLock:
    """An exclusive lock on the file ``path`` between processes (``flock``;
    no lock where the platform has none), released when closed or when its
    process ends."""

    def __init__(self, path):
        self._fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o600)
        if fcntl is not None:
            try:
                fcntl.flock(self._fd, fcntl.LOCK_EX)
            except OSError:
                os.close(self._fd)
                raise

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        os.close(self._fd)


def _load_entry(path):
    """The entry stored at ``path``, or ``_MISSING``."""
    try:
        with open(path, "rb") as handle:
            return pickle.load(handle)
    except OSError:
        return _MISSING


def _store_entry(path, value):
    """Store ``value`` at ``path`` as one rename (a reader sees all of it or
    nothing); a store that cannot be written is left alone."""
    partial = f"{path}.{os.getpid()}.{threading.get_ident()}.partial"
    try:
        with open(partial, "wb") as handle:
            pickle.dump(value, handle, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(partial, path)
    except OSError:
        try:
            os.remove(partial)
        except OSError:
            pass


class SharedMemory:
    """A process's cache with the ``joblib.Memory`` interface (``cache``).

    The experiment's fits share their DBA barycenters through it (see the
    classifiers' ``memory`` parameter): configurations that differ only in
    the similarity measure, the leave-one-out fits of the novelty
    thresholds and k-means clusters that recur across splits compute each
    barycenter once. Entries are keyed by a sha1 of the function and its
    arguments (:func:`cache_key`); a thread asking for an entry that another
    thread is computing waits for it instead of computing it again. Every call
    returns a copy, as ``joblib.Memory`` returns a fresh load. A cached
    function must not change the arrays it is given while it runs: the
    cached calls it makes with them reuse the digests of its own key.

    Like a ``joblib.Memory`` it is a handle: copies of an estimator holding
    it (``copy.deepcopy``) share it. Sent to another process (a process or
    dask backend of joblib, the fork server's workers), it arrives as that
    process's cache of the same name (:func:`process_cache`), kept across
    the tasks the process runs (a worker keeps the caches of its last
    ``_KEEP`` experiments). The processes it is sent to share their entries
    through a temporary directory of this process (one file per entry,
    written once; removed with this cache): an entry computed by one worker
    is read by the others, and a worker asking for an entry that another one
    is computing waits for it (a lock file per entry). Two workers of the
    experiment computed 22 % more DBA alignments than one process before.
    """

    def __init__(self):
        self._start(uuid.uuid4().hex)
        with _REGISTRY_LOCK:
            _OWN[self._token] = self

    def _start(self, token, store=None):
        self._token = token
        self._entries = {}
        self._locks = {}
        self._guard = threading.Lock()
        self._store = store
        #: The accumulated DTW costs of pairs of series and the nearest
        #: series searches the fits have computed in this process, by
        #: content (:mod:`skpih._core.remembered`; not shared with other
        #: processes: a worker meets most of them itself).
        self.remembered = {}

    def __deepcopy__(self, memo):
        return self

    def __reduce__(self):
        return process_cache, (self._token, self._shared_store())

    def _shared_store(self):
        """The directory of the entries shared between processes, made by
        the process that made this cache when it is first sent away."""
        with self._guard:
            if self._store is None and _OWN.get(self._token) is self:
                self._store = tempfile.mkdtemp(prefix="skpih-cache-")
                weakref.finalize(self, shutil.rmtree, self._store, True)
            return self._store

    def _computed(self, key, compute):
        """``compute()``, or its entry in the shared store: read if another
        process stored it, else computed here under the entry's lock and
        stored. A store that is gone or not writable is not used."""
        path = os.path.join(self._store, key)
        try:
            lock = _FileLock(path + ".lock")
        except OSError:
            return compute()
        with lock:
            value = _load_entry(path)
            if value is _MISSING:
                value = compute()
                _store_entry(path, value)
            return value

    def cache(self, func):
        def cached(*args, **kwargs):
            # the arrays' bytes straight into sha1 (twice md5's throughput;
            # the keys leave the process only as the file names of the
            # shared store): joblib.hash pickles them in Python first, which
            # cost more than the hashing
            memo = getattr(_CALL, "memo", None)
            outermost = memo is None
            if outermost:
                memo = {}
            key = cache_key(func.__module__, func.__qualname__, args, kwargs,
                            memo=memo, record=outermost)
            with self._guard:
                lock = self._locks.setdefault(key, threading.Lock())

            def compute():
                if outermost:
                    _CALL.memo = memo
                try:
                    return func(*args, **kwargs)
                finally:
                    if outermost:
                        _CALL.memo = None

            with lock:
                if key not in self._entries:
                    self._entries[key] = compute() if self._store is None \
                        else self._computed(key, compute)
                return copy.deepcopy(self._entries[key])

        return cached
