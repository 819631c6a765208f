"""Running the experiments' tasks on joblib (private).

A task is a function call that shares what it computes inside itself: the
fits of one task share a :class:`TaskMemory`, so that configurations which
average the same demonstrations the same way (``mean-rbf`` and
``mean-dtw``, say) compute each barycenter once. Tasks share nothing with
each other, so they run on any joblib backend: processes (loky, the
default), threads, or a dask cluster under ``joblib.parallel_config(
backend="dask")``.
"""

import dataclasses
import functools
import hashlib
import inspect

import joblib
import numpy as np

from .._utils.progress import progress_bar


def content_key(obj):
    """A hashable key of ``obj`` by content: arrays by dtype, shape and the
    sha1 of their bytes, lists, tuples and dicts item by item, plain values
    and frozen dataclasses of them by type and repr, anything else by its
    ``joblib.hash``. Equal for equal content, as ``joblib.hash``, at a
    fraction of its cost on the lists of arrays that averaging takes."""
    if isinstance(obj, np.ndarray) and obj.dtype.kind in "biuf":
        return ("array", obj.dtype.str, obj.shape,
                hashlib.sha1(np.ascontiguousarray(obj).data).digest())
    if isinstance(obj, (list, tuple)):
        return (type(obj).__name__, tuple(content_key(o) for o in obj))
    if isinstance(obj, dict):
        return ("dict", tuple((content_key(k), content_key(v))
                              for k, v in obj.items()))
    if isinstance(obj, (str, bytes, int, float, bool, type(None), np.generic)):
        return (type(obj).__name__, repr(obj))
    if dataclasses.is_dataclass(obj) and obj.__dataclass_params__.frozen:
        return (type(obj).__qualname__, tuple(
            content_key(getattr(obj, f.name))
            for f in dataclasses.fields(obj)))
    return ("joblib", joblib.hash(obj))


class TaskMemory:
    """An in-process cache with the ``joblib.Memory`` interface.

    ``cache(func, ignore=[...])`` returns ``func`` memoised by the content
    of its arguments (:func:`content_key`; those named in ``ignore`` left
    out), as ``joblib.Memory.cache`` does, but in this process's memory: it
    lives as long as the task that made it. A copy (``copy.deepcopy``, which
    scikit-learn's ``clone`` applies to parameters) is the cache itself, so
    that every clone of a configuration in the task shares it.

    Examples
    --------
    >>> memory = TaskMemory()
    >>> calls = []
    >>> def square(x, log):
    ...     log.append(x)
    ...     return x * x
    >>> cached = memory.cache(square, ignore=["log"])
    >>> cached(3, calls), cached(3, []), calls
    (9, 9, [3])
    """

    def __init__(self):
        self._results = {}

    def cache(self, func=None, ignore=None, **kwargs):
        """``func`` memoised in this cache (``kwargs`` of
        ``joblib.Memory.cache`` other than ``ignore`` are not used)."""
        if func is None:
            return functools.partial(self.cache, ignore=ignore)
        ignored = set(ignore or ())
        signature = inspect.signature(func)
        name = f"{func.__module__}.{func.__qualname__}"

        @functools.wraps(func)
        def cached(*args, **kwargs):
            bound = signature.bind(*args, **kwargs)
            bound.apply_defaults()
            key = (name, content_key([(k, v) for k, v
                                      in bound.arguments.items()
                                      if k not in ignored]))
            if key not in self._results:
                self._results[key] = func(*args, **kwargs)
            return self._results[key]

        return cached

    def __deepcopy__(self, memo):
        return self


def run_tasks(tasks, n_jobs, progress, desc="skpih reproduce"):
    """Results of ``tasks``, in order.

    ``tasks`` is a list of ``(function, args, n_fits)``; each runs as one
    ``joblib.Parallel`` task under the active backend, with ``n_jobs``
    workers. ``progress``: a tqdm bar on stderr over the ``n_fits`` of all
    tasks, advanced as each task completes. Each result is the list of a
    task's outcomes; they are returned concatenated.
    """
    bar = progress_bar(sum(n for _, _, n in tasks), desc, "fit",
                       enabled=progress)
    results = []
    try:
        outputs = joblib.Parallel(n_jobs=n_jobs, return_as="generator",
                                  batch_size=1)(
            joblib.delayed(function)(*args) for function, args, _ in tasks)
        for (_, _, n_fits), outcomes in zip(tasks, outputs):
            results += outcomes
            if bar is not None:
                bar.update(n_fits)
    finally:
        if bar is not None:
            bar.close()
    return results
