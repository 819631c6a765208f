"""Compiling the kernels ahead of their first call
(``skpih._kernels.warmup``): the entry points and their argument types are
those of skpih's own calls, so that a run after the warm-up compiles
nothing."""

import inspect
import json
import subprocess
import sys
import textwrap

import numba
import pytest

from skpih._kernels import warmup


def _dispatcher(name):
    module, kernel = name.split(".")
    return getattr(getattr(__import__("skpih._kernels", fromlist=[module]),
                           module), kernel)


def test_the_shares_split_the_entry_points_once_each():
    names = [name for share in warmup.SHARES for name in share]
    assert sorted(names) == sorted(warmup.ENTRY_POINTS)


@pytest.mark.parametrize("name", sorted(warmup.ENTRY_POINTS))
def test_an_entry_point_is_a_kernel_given_all_its_arguments(name):
    dispatcher = _dispatcher(name)
    assert isinstance(dispatcher, numba.core.registry.CPUDispatcher)
    parameters = inspect.signature(dispatcher.py_func).parameters
    assert len(warmup.ENTRY_POINTS[name]) == len(parameters)


# A fresh interpreter: kernels compiled by other tests of this process would
# hide a signature missing from ENTRY_POINTS.
_RUN_AFTER_WARMUP = textwrap.dedent("""
    import json
    import numba
    from skpih._kernels import (bounds, cost, dba, open_end, paths, rows,
                                screen, sweep, warmup)
    from skpih.experiments import reproduce

    def overloads():
        found = set()
        for module in (bounds, cost, dba, open_end, paths, rows, screen,
                       sweep):
            for name, obj in vars(module).items():
                if isinstance(obj, numba.core.registry.CPUDispatcher):
                    found |= {(f"{module.__name__}.{name}", str(sig))
                              for sig in obj.signatures}
        return found

    start = overloads()
    warmup.compile_entry_points(warmup.ENTRY_POINTS)
    warm = overloads()
    reproduce(n_repeats=1, n_jobs=1, progress=False)
    print(json.dumps({"warmed": sorted({n for n, _ in warm - start}),
                      "added by the run": sorted(overloads() - warm)}))
""")


def test_a_run_after_the_warmup_compiles_no_kernel():
    completed = subprocess.run([sys.executable, "-c", _RUN_AFTER_WARMUP],
                               capture_output=True, text=True, check=True)
    seen = json.loads(completed.stdout.splitlines()[-1])
    # the warm-up compiled every entry point (and the kernels they call) ...
    assert {f"skpih._kernels.{name}" for name in warmup.ENTRY_POINTS} <= set(
        seen["warmed"])
    # ... and the experiment, all its configurations and the novelty
    # experiment included, called no kernel with other argument types
    assert seen["added by the run"] == []
