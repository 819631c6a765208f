"""The experiments' worker processes: joblib's backends, and the fork server
of the ``skpih`` command (``skpih.experiments._workers``)."""

import importlib
import os
import signal
import sys
import time

import joblib
import pytest

from skpih._kernels import warmup
from skpih.experiments import _workers
from skpih.experiments._workers import fork_server_workers, run, uses_fork_server

needs_fork_server = pytest.mark.skipif(
    sys.platform == "win32", reason="no fork server on Windows")


def _compiled(name):
    """Whether the entry point ``name`` of the warm-up has machine code for
    its argument types in this process."""
    module, kernel = name.split(".")
    dispatcher = getattr(importlib.import_module(f"skpih._kernels.{module}"),
                         kernel)
    return warmup.ENTRY_POINTS[name] in dispatcher.overloads


def _where(value):
    """What a task saw: its value, process, parent, interrupt handler, and
    whether skpih and the server's share of the kernels were there."""
    return (value, os.getpid(), os.getppid(),
            signal.getsignal(signal.SIGINT) == signal.SIG_IGN,
            "skpih.experiments._report" in sys.modules,
            all(map(_compiled, warmup.SHARES[0])))


def _fails(value):
    raise ValueError(f"task {value} failed")


def _tasks(n):
    return [[(_where, (2 * i,)), (_where, (2 * i + 1,))] for i in range(n)]


class _Bar:
    def __init__(self):
        self.n = 0

    def update(self, n):
        self.n += n


@needs_fork_server
def test_fork_server_workers_run_tasks_in_order_in_forked_processes(
        monkeypatch):
    compiled = []
    monkeypatch.setattr(warmup, "compile_entry_points", compiled.append)
    bar = _Bar()
    with fork_server_workers(2):
        assert uses_fork_server(2)
        results = run(_tasks(5), 2, bar)
    assert [r[0] for r in results] == list(range(10))
    assert bar.n == 10
    pids = {r[1] for r in results}
    parents = {r[2] for r in results}
    # forked by the fork server, not by this process; at most two workers,
    # each running its tasks' calls in order
    assert os.getpid() not in pids and len(pids) <= 2
    assert parents.isdisjoint({os.getpid()}) and len(parents) == 1
    assert all(r[3] for r in results)  # interrupts are for the parent
    assert all(r[4] for r in results)  # the server had imported skpih
    # and compiled its share of the kernels before it forked the workers,
    # while this process compiled the other share for them
    assert all(r[5] for r in results)
    assert compiled == [warmup.SHARES[1]]


def test_outside_the_command_tasks_use_joblibs_backend(monkeypatch):
    compiled = []
    monkeypatch.setattr(warmup, "compile_entry_points", compiled.append)
    assert not uses_fork_server(2)
    with joblib.parallel_config(backend="threading"):
        with fork_server_workers(2):
            assert not uses_fork_server(2)  # the configured backend wins
            results = run(_tasks(2), 2, None)
    assert {r[1] for r in results} == {os.getpid()}  # threads
    with fork_server_workers(1):
        assert not uses_fork_server(1)  # one worker: no process
        assert not uses_fork_server(None)
    assert not uses_fork_server(2)  # the block's choice ends with it
    assert run([], 2, None) == []
    assert compiled == []  # the workers compile what they call


@needs_fork_server
def test_a_failing_task_raises_its_error_from_a_forked_worker():
    tasks = _tasks(3) + [[(_fails, (7,))]] + _tasks(3)
    with fork_server_workers(2):
        with pytest.raises(ValueError, match="task 7 failed"):
            run(tasks, 2, None)
        # the pool and its server are gone: a next run starts them again
        assert [r[0] for r in run(_tasks(1), 2, None)] == [0, 1]


def _gone(pid, timeout=60.0):
    """Whether the process ``pid`` is gone (exited and reaped) in time."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


@needs_fork_server
def test_the_fork_server_exits_once_its_workers_are_done():
    with fork_server_workers(2):
        results = run(_tasks(2), 2, None)
        server = results[0][2]  # the workers' parent
        # stopped by run, while this process goes on (writes the results)
        assert _gone(server)


def test_the_command_runs_the_experiment_with_the_fork_server(monkeypatch,
                                                              tmp_path):
    import skpih.experiments
    from skpih.cli import main

    seen = {}

    def record(**kwargs):
        seen["fork server"] = uses_fork_server(kwargs["n_jobs"])
        raise KeyboardInterrupt  # stop before any computation

    monkeypatch.setattr(skpih.experiments, "reproduce", record)
    assert main(["reproduce", "--jobs", "2", "--out",
                 str(tmp_path / "out")]) == 130
    from skpih.cli import _available_cpus

    expected = sys.platform != "win32" and _available_cpus() > 1
    assert seen == {"fork server": expected}
    assert not uses_fork_server(2)


def test_an_interrupt_while_the_pool_starts_is_raised_after_it():
    from skpih.experiments._workers import _interrupts_deferred

    handler = signal.getsignal(signal.SIGINT)
    steps = []
    with pytest.raises(KeyboardInterrupt):
        with _interrupts_deferred():
            signal.raise_signal(signal.SIGINT)
            steps.append("went on")  # not interrupted inside
    assert steps == ["went on"]
    assert signal.getsignal(signal.SIGINT) is handler
    with _interrupts_deferred():  # nothing received: nothing raised
        steps.append("quiet")
    assert steps == ["went on", "quiet"]


def test_the_preload_module_does_nothing_outside_the_fork_server():
    import json
    import subprocess

    code = ("import json, signal, sys\n"
            "import skpih.experiments._preload\n"
            "print(json.dumps([signal.getsignal(signal.SIGINT) is "
            "signal.default_int_handler, 'sklearn' in sys.modules]))")
    env = {k: v for k, v in os.environ.items()
           if k != _workers.SERVER_FLAG}
    completed = subprocess.run([sys.executable, "-c", code], env=env,
                               capture_output=True, text=True, check=True)
    # the interrupt handler is Python's, nothing imported or compiled
    assert json.loads(completed.stdout) == [True, False]
    assert _workers.SERVER_FLAG not in os.environ
    with fork_server_workers(2):
        assert os.environ[_workers.SERVER_FLAG] == "1"
    assert _workers.SERVER_FLAG not in os.environ
