"""Memory added by ``load_trajectory_directory`` while loading one large CSV.

    python benchmarks/reader_memory.py [--rows 1000000] [--strict]

Writes a directory with one CSV trajectory of ``--rows`` samples (short
decimals, about 65 bytes a line, as exported by a robot logger) into a
temporary folder, then loads it in a fresh process and prints the peak
resident memory the load added (``VmHWM`` after resetting it, Linux) and the
tracemalloc peak, each also as a multiple of the file's size. ``--strict``
measures the line-by-line fallback reader instead of the pandas one.
"""

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

_CHILD = r"""
import os, sys, time, tracemalloc
import numpy as np
import skpih.datasets as datasets
from skpih.datasets import _parsing

path, strict = sys.argv[1], sys.argv[2] == "1"
if strict:
    _parsing._pandas_table = lambda *args: None
size = os.path.getsize(os.path.join(path, "big.csv"))
with open("/proc/self/clear_refs", "w") as handle:
    handle.write("5")  # reset the peak resident size


def status(key):
    with open("/proc/self/status") as handle:
        return next(int(line.split()[1]) * 1024 for line in handle
                    if line.startswith(key))


before = status("VmRSS:")
start = time.perf_counter()
db = datasets.load_trajectory_directory(path)
elapsed = time.perf_counter() - start
peak = status("VmHWM:") - before
result = db.data[0].nbytes + db.times[0].nbytes
del db
tracemalloc.start()
datasets.load_trajectory_directory(path)
traced = tracemalloc.get_traced_memory()[1]
mib = 2.0 ** 20
print(f"file {size / mib:.1f} MiB; returned arrays {result / mib:.1f} MiB; "
      f"peak RSS added {peak / mib:.1f} MiB ({peak / size:.2f}x the file); "
      f"tracemalloc peak {traced / mib:.1f} MiB ({traced / size:.2f}x); "
      f"{elapsed:.2f} s")
"""


def write_directory(root, rows, seed=0):
    """One trajectory of ``rows`` samples, values rounded to 5 decimals."""
    rng = np.random.default_rng(seed)
    q = rng.standard_normal((rows, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    values = np.column_stack([np.arange(rows) / 100.0,
                              np.round(0.4 + 0.01 * rng.standard_normal((rows, 3)), 5),
                              np.round(q, 5)])
    root.mkdir(parents=True, exist_ok=True)
    with open(root / "big.csv", "w") as handle:
        handle.write("t,x,y,z,qw,qx,qy,qz\n")
        np.savetxt(handle, values, fmt="%.6g", delimiter=",")
    (root / "manifest.csv").write_text("file,label,kind\nbig.csv,a,correction\n")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--strict", action="store_true")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        write_directory(Path(tmp) / "db", args.rows)
        env = dict(os.environ, PYTHONPATH=str(ROOT))
        subprocess.run([sys.executable, "-c", _CHILD, str(Path(tmp) / "db"),
                        "1" if args.strict else "0"], check=True, env=env)


if __name__ == "__main__":
    main()
