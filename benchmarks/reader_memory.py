"""Memory added by ``load_trajectory_directory`` while loading one large CSV.

Writes a directory with one CSV trajectory of ``--rows`` samples (short
decimals, about 65 bytes a line, as exported by a robot logger) into a
temporary folder, then loads it in a fresh process with the pandas reader
and with the line-by-line strict reader, and reports the peak resident
memory the load added (``VmHWM`` after resetting it, Linux) and the
tracemalloc peak, each also as a multiple of the file's size. Written to
``docs/reader_memory_results.md``.

Usage::

    python benchmarks/reader_memory.py                  # 1,000,000 rows, writes docs/
    python benchmarks/reader_memory.py --quick          # 100,000 rows
    python benchmarks/reader_memory.py --rows 300000 --out /tmp/reader
"""

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.pages import argument_parser, command_line, header, \
    output_folder, publish  # noqa: E402

_CHILD = r"""
import json, os, sys, time, tracemalloc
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
print(json.dumps({"file": size, "returned": result, "peak_rss": peak,
                  "traced": traced, "seconds": elapsed}))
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


def load_in_child(directory, strict):
    """The child's measurements of one load (a dict of bytes and seconds)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-c", _CHILD, str(directory),
                           "1" if strict else "0"], check=True, env=env,
                          capture_output=True, text=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argument_parser(__doc__, "100,000 rows")
    parser.add_argument("--rows", type=int, default=None,
                        help="samples of the trajectory (default 1,000,000)")
    args = parser.parse_args(argv)
    rows = args.rows or (100_000 if args.quick else 1_000_000)
    command = command_line("reader_memory.py", argv)
    mib = 2.0 ** 20
    lines = [
        *header("Memory of load_trajectory_directory on one large CSV", command),
        f"One CSV trajectory of {rows:,} samples (8 columns, 5 decimals), loaded "
        "in a fresh process. Peak RSS added: `VmHWM` after resetting it, minus "
        "the resident size before the load; tracemalloc peak: a second load "
        "under `tracemalloc`.", "",
        "| reader | file | returned arrays | peak RSS added | tracemalloc peak "
        "| load time |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        write_directory(Path(tmp) / "db", rows)
        for name, strict in (("pandas", False), ("strict (line by line)", True)):
            m = load_in_child(Path(tmp) / "db", strict)
            size = m["file"]
            lines.append(
                f"| {name} | {size / mib:.1f} MiB | {m['returned'] / mib:.1f} MiB "
                f"| {m['peak_rss'] / mib:.1f} MiB ({m['peak_rss'] / size:.2f}x the "
                f"file) | {m['traced'] / mib:.1f} MiB ({m['traced'] / size:.2f}x) "
                f"| {m['seconds']:.2f} s |")
    publish(lines, output_folder(args.out, args.quick, "reader-memory"),
            "reader_memory_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
