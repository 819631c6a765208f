"""The experiments' worker processes (private).

A task is a list of calls run in order in one worker (:func:`run`), through
``joblib.Parallel``: its default backend (loky, processes) or the one set
with ``joblib.parallel_config`` (threads, dask). The ``skpih`` command runs
its workers from a fork server instead (:func:`fork_server_workers`):
multiprocessing's ``"forkserver"`` start method, the server having imported
skpih once (:data:`PRELOAD`), so that a worker starts in milliseconds instead
of importing scikit-learn, scipy and skpih itself (about 1.5 s of CPU each),
and the server imports them while the command loads the data. The server
also compiles (or loads from numba's cache) its share of the kernels before
it forks, and the command's process the other share meanwhile
(:data:`skpih._kernels.warmup.SHARES`): on the first run after installation
the kernels are compiled once, in two processes at a time, instead of by
every worker.

It is the command's choice, not the library's, because a forked worker
imports the main module of the program, as multiprocessing's ``"spawn"``
and ``"forkserver"`` do: a script calling the experiments would need the
``if __name__ == "__main__":`` guard that joblib's default backend spares
it. The command's main modules (``python -m skpih``, the ``skpih`` entry
point) have it.
"""

import contextlib
import contextvars
import multiprocessing
import os
import signal
import threading

from joblib import Parallel, delayed, effective_n_jobs
from joblib.parallel import LokyBackend, get_active_backend
from threadpoolctl import threadpool_limits

#: What the fork server imports before it forks a worker: the experiments'
#: modules (and with them skpih, scikit-learn and the modules of the
#: kernels) and its share of the kernels' machine code (:mod:`._preload`).
PRELOAD = ["skpih.experiments._preload"]

#: Set in the environment of the fork servers started within
#: :func:`fork_server_workers`: :mod:`._preload` acts only where it is set.
SERVER_FLAG = "SKPIH_FORK_SERVER"

#: Whether :func:`run` uses the fork server (:func:`fork_server_workers`).
_FORK_SERVER = contextvars.ContextVar("skpih_fork_server_workers",
                                      default=False)


def fork_server():
    """multiprocessing's ``"forkserver"`` context, its server to import
    :data:`PRELOAD`; None where the platform has none.

    The preload list is the interpreter's own (a server started before, by
    other code, keeps its own list: its workers then import skpih on their
    first task, which changes nothing but their start).
    """
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return None
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(PRELOAD)
    return context


@contextlib.contextmanager
def fork_server_workers(n_jobs):
    """Within the block, :func:`run` forks its worker processes from a fork
    server, started here with ``n_jobs`` workers to come
    (:func:`start_workers`). For a program whose main module is safe to
    import (see the module's docstring)."""
    token = _FORK_SERVER.set(True)
    # every server started in the block (again, after run stopped one) gets
    # it from this process's environment
    previous = os.environ.get(SERVER_FLAG)
    os.environ[SERVER_FLAG] = "1"
    try:
        start_workers(n_jobs)
        yield
    finally:
        _FORK_SERVER.reset(token)
        if previous is None:
            os.environ.pop(SERVER_FLAG, None)
        else:
            os.environ[SERVER_FLAG] = previous


def uses_fork_server(n_jobs):
    """Whether :func:`run` runs tasks in forked workers with ``n_jobs``:
    within :func:`fork_server_workers`, more than one worker, joblib's
    process backend active (its default) and a fork server on this
    platform."""
    if not _FORK_SERVER.get():
        return False
    backend, _ = get_active_backend()
    return (effective_n_jobs(n_jobs) > 1 and isinstance(backend, LokyBackend)
            and fork_server() is not None)


def start_workers(n_jobs):
    """Start the fork server of the worker processes now, if :func:`run`
    will use it with ``n_jobs``: it imports skpih while this process goes
    on (loads the data, checks the arguments), so the workers start at once.
    """
    if uses_fork_server(n_jobs):
        from multiprocessing import forkserver

        forkserver.ensure_running()


def _stop_fork_server():
    """Ask the fork server to exit, without waiting for it: it tears its
    interpreter down while this process goes on (writes the results), not
    after this process has exited (a pipe of its output, which the server
    shares, would stay open until then). A next :func:`run` starts a new
    server."""
    from multiprocessing import forkserver

    stop = getattr(forkserver._forkserver, "_stop", None)  # CPython's own
    if stop is None:
        return  # it exits with this process

    def stopped():
        try:
            stop()
        except OSError:  # already gone (reaped elsewhere)
            pass

    threading.Thread(target=stopped, name="skpih-stop-fork-server",
                     daemon=True).start()


def _ignore_interrupts():
    """Worker initializer: an interrupt (Ctrl-C reaches the whole process
    group) is for the parent, which stops the workers."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@contextlib.contextmanager
def _interrupts_deferred():
    """An interrupt arriving in the block is handled at its end: a pool
    interrupted while it starts its workers would leave them starting (and
    failing, with a traceback, once this process is gone). The pool is
    made in the block and terminated by whatever leaves it."""
    if threading.current_thread() is not threading.main_thread():
        yield  # only the main thread handles signals
        return
    received = []
    previous = signal.signal(signal.SIGINT,
                             lambda signum, frame: received.append(frame))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if received and callable(previous):
            previous(signal.SIGINT, received[0])


def _run_task(task):
    """Run the calls of one task in order, BLAS on one thread."""
    with threadpool_limits(limits=1, user_api="blas"):
        return [func(*args) for func, args in task]


def run(tasks, n_jobs, bar):
    """Run tasks (lists of calls); return all results in order.

    The tqdm ``bar`` (or None) advances by a task's calls when it finishes.
    """
    # Processes, one task at a time: the kernels release the GIL, but the
    # fits' Python and numpy work between kernel calls does not, and two
    # threads ran `skpih reproduce` only 1.1-1.25x faster than one on 2
    # cores, two worker processes 1.3-1.5x. A task's fits share their cache
    # (SharedMemory: kept by each worker process across the tasks it runs,
    # its entries read by the other workers), so tasks are cut along what
    # their fits share. (This process running
    # tasks too, one worker fewer, was slower: the dispatch and result
    # threads then compete with it for the GIL.) BLAS gets one thread per
    # task (_run_task): its problems here are tiny (RBF least squares), and
    # its own thread pool only competes with the workers.
    results = []
    if not tasks:
        return results
    # leaving the block terminates the fork server's workers, then stops the
    # server: after the last result they are idle (nothing to wait for while
    # they tear down), and on an error or an interrupt they stop at once
    with contextlib.ExitStack() as stack:
        if uses_fork_server(n_jobs):
            stack.callback(_stop_fork_server)  # after the pool's termination
            # the server has compiled its share of the kernels before it
            # forks (PRELOAD); the other share is compiled here meanwhile,
            # into numba's cache, where the workers find it
            from .._kernels import warmup

            warmup.compile_entry_points(warmup.SHARES[1])
            with _interrupts_deferred():
                pool = stack.enter_context(fork_server().Pool(
                    min(effective_n_jobs(n_jobs), len(tasks)),
                    initializer=_ignore_interrupts))
            outputs = pool.imap(_run_task, tasks)
        else:
            outputs = Parallel(n_jobs=n_jobs, return_as="generator",
                               batch_size=1)(
                delayed(_run_task)(task) for task in tasks)
        for task_results in outputs:
            results += task_results
            if bar is not None:
                bar.update(len(task_results))
    return results
