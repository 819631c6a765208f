"""Running the experiments' tasks on joblib (private).

A task is a function call that shares what it computes inside itself: the
fits of one task share a :class:`TaskMemory`, so that configurations which
average the same demonstrations the same way (``mean-rbf`` and
``mean-dtw``, say) compute each barycenter once. Tasks share nothing with
each other, so they run on any joblib backend: processes (loky, the
default), threads, or a dask cluster under ``joblib.parallel_config(
backend="dask")``.
"""

import functools
import inspect

import joblib

from .._utils.progress import progress_bar


class TaskMemory:
    """An in-process cache with the ``joblib.Memory`` interface.

    ``cache(func, ignore=[...])`` returns ``func`` memoised by the
    ``joblib.hash`` of its arguments (those named in ``ignore`` left out),
    as ``joblib.Memory.cache`` does, but in this process's memory: it lives
    as long as the task that made it. A copy (``copy.deepcopy``, which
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
            key = joblib.hash((name, [(k, v) for k, v in bound.arguments.items()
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
