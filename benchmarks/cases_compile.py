"""Case (10): import time and first-call compile time, in fresh subprocesses.

With ``cfg.compile_cold`` (the default) it runs twice with an empty private
numba cache directory (``NUMBA_CACHE_DIR``): the first process compiles the
kernels (cold cache), the second loads them from that cache (warm cache,
what users see after the first run). Otherwise one process with the normal
cache. Each process imports ``skpih``, then every skpih module, and counts
the numba dispatchers that hold a compiled signature right after the
imports: it must be zero (importing skpih compiles nothing).
"""

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from .harness import Row, missing_row

_SCRIPT = r"""
import json, pkgutil, sys, time, importlib
t0 = time.perf_counter()
import numpy, numba
t1 = time.perf_counter()
import skpih
t2 = time.perf_counter()
for info in pkgutil.walk_packages(skpih.__path__, "skpih."):
    if not info.name.endswith("__main__"):
        importlib.import_module(info.name)
t_all = time.perf_counter()
from numba.core.dispatcher import Dispatcher
dispatchers, compiled = 0, []
for name, module in list(sys.modules.items()):
    if name != "skpih" and not name.startswith("skpih."):
        continue
    for attr, obj in vars(module).items():
        if isinstance(obj, Dispatcher):
            dispatchers += 1
            if obj.signatures:
                compiled.append(f"{name}.{attr}")
from skpih.metrics import dtw
rng = numpy.random.default_rng(0)
n = int(sys.argv[1])
a, b = rng.standard_normal((n, 3)), rng.standard_normal((n, 3))
t3 = time.perf_counter()
dtw(a, b)
t4 = time.perf_counter()
dtw(a, b)
t5 = time.perf_counter()
print(json.dumps({"import_numba": t1 - t0, "import_skpih": t2 - t1,
                  "import_all": t_all - t2,
                  "dispatchers": dispatchers, "compiled_after_import": compiled,
                  "first_dtw": t4 - t3, "second_dtw": t5 - t4}))
"""


def _run(n, cache_dir=None):
    env = dict(os.environ)
    if cache_dir is not None:
        env["NUMBA_CACHE_DIR"] = str(cache_dir)
    repo = str(Path(__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [repo, env.get("PYTHONPATH")]))
    proc = subprocess.run([sys.executable, "-c", _SCRIPT, str(n)], env=env,
                          capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr.strip().splitlines()[-1] if proc.stderr else
                           f"exit code {proc.returncode}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def case_compile(cfg, peers):
    """(10) ``import skpih`` time, compiled dispatchers after import, first dtw call."""
    n = cfg.compile_length
    size = f"fresh process, dtw on {n} x 3"
    try:
        if cfg.compile_cold:
            with tempfile.TemporaryDirectory(prefix="skpih-numba-cache-") as cache:
                cold = _run(n, cache)
                warm = _run(n, cache)
        else:
            cold, warm = None, _run(n)
    except Exception as exc:
        return [missing_row("compile", "skpih", "skpih", size,
                            f"not available: {type(exc).__name__}: {exc}"[:200])]
    first = cold or warm
    compiled = first["compiled_after_import"]
    check = (f"{first['dispatchers']} numba dispatchers, "
             + ("none compiled by the imports" if not compiled else
                f"COMPILED AT IMPORT: {', '.join(compiled)}"))

    def row(impl, seconds, note=""):
        return Row("compile", impl, "skpih", size, median_s=seconds, median_wall_s=seconds,
                   first_call_s=seconds, repeats=1, note=note)

    rows = [
        row("import numpy + numba", first["import_numba"], "baseline of the process"),
        row("import skpih", first["import_skpih"], check),
        row("import every skpih module", first["import_all"],
            "scikit-learn, scipy, pandas, ... included"),
    ]
    rows[1].extra["compiled_after_import"] = compiled
    if cold is not None:
        rows.append(row("first dtw call, cold cache (compiles)", cold["first_dtw"],
                        "numba compile time of the dtw kernels"))
    rows += [
        row("first dtw call, warm cache (loads)", warm["first_dtw"],
            "what users see after the first run"),
        row("second dtw call", warm["second_dtw"], "compiled"),
    ]
    return rows
