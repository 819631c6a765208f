"""What the scripts that write a results page into ``docs/`` share: the
exact command, the machine, Markdown tables and the best of repeated
timings.

Every page opens with the command that wrote it and the machine it ran on
(:func:`header`); the numbers below are the results of that run.
"""

import argparse
import shlex
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def command_line(script, argv=None):
    """``python benchmarks/<script> ARGS`` as typed (``argv``: the script's
    arguments; None: ``sys.argv[1:]``)."""
    args = sys.argv[1:] if argv is None else argv
    return " ".join(["python", f"benchmarks/{script}",
                     *(shlex.quote(str(a)) for a in args)])


def machine_summary():
    """One line: CPU, cores, platform, Python, load average at the start, the
    thread variables that are set and the versions of skpih and the
    libraries it runs on."""
    from .harness import THREAD_VARIABLES, machine_info

    info = machine_info(())
    versions = ", ".join(f"{name} {info[f'version {name}']}" for name in
                         ("skpih", "numpy", "numba", "scipy", "sklearn", "joblib"))
    threads = ", ".join(f"{var}={info[var]}" for var in THREAD_VARIABLES
                        if info[var] != "(unset)") or "none set"
    return (f"{info['cpu']}, {info['usable cores']} usable of "
            f"{info['logical cores']} logical cores, {info['platform']}, "
            f"Python {info['python']}; load average (1, 5, 15 min) at the "
            f"start {info['load average at the start (1, 5, 15 min)']}; thread "
            f"variables: {threads}; {versions}")


def header(title, command, machine=None):
    """The first lines of a page: its title, the command and the machine."""
    return [f"# {title}", "", "Written by:", "", "```", command, "```", "",
            f"Machine: {machine or machine_summary()}.", ""]


def table(frame, formats=None, columns=None):
    """A Markdown pipe table of a DataFrame; ``formats`` maps a column name,
    or the start of one, to a format string (default ``"{}"``)."""
    formats = formats or {}
    columns = list(frame.columns) if columns is None else list(columns)

    def cell(column, value):
        spec = formats.get(column) or next(
            (f for key, f in formats.items() if str(column).startswith(key)), "{}")
        return spec.format(value)

    lines = ["| " + " | ".join(map(str, columns)) + " |",
             "| " + " | ".join("---" for _ in columns) + " |"]
    lines += ["| " + " | ".join(cell(c, r[c]) for c in columns) + " |"
              for _, r in frame.iterrows()]
    return "\n".join(lines)


def best_time(call, repeats):
    """The smallest wall-clock time of ``repeats`` calls of ``call()``
    (at least one)."""
    times = []
    for _ in range(max(1, int(repeats))):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return min(times)


def argument_parser(doc, quick, splits=None, repeats=None, n_jobs=None):
    """The command line of a page script: ``--quick`` (``quick`` says what it
    runs) and ``--out``; ``--splits``, ``--repeats`` and ``--n-jobs`` when
    their full-run default is given (``--splits`` and ``--repeats`` default
    to None: the script picks the full or the quick value)."""
    parser = argparse.ArgumentParser(description=doc.strip().split("\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help=f"{quick}, into a temporary folder: a smoke run")
    if splits is not None:
        parser.add_argument("--splits", type=int, default=None,
                            help=f"splits of the paper's protocol (default {splits})")
    if repeats is not None:
        parser.add_argument("--repeats", type=int, default=None,
                            help=f"timed repeats of each measurement (default {repeats})")
    if n_jobs is not None:
        parser.add_argument("--n-jobs", type=int, default=n_jobs,
                            help=f"joblib workers of the experiment (default {n_jobs})")
    parser.add_argument("--out", type=Path, default=None,
                        help="output folder (default docs/, or a temporary folder "
                             "with --quick)")
    return parser


def output_folder(out, quick, prefix):
    """``out`` if given, else ``docs/`` for a full run and a fresh temporary
    folder for ``--quick`` (a smoke run never overwrites the pages)."""
    if out is not None:
        folder = Path(out)
    elif quick:
        folder = Path(tempfile.mkdtemp(prefix=f"skpih-{prefix}-"))
    else:
        folder = DOCS
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def publish(lines, folder, name):
    """Write the lines of a page to ``folder / name``, print it and where it
    went; return its path."""
    path = Path(folder) / name
    path.write_text("\n".join(lines).rstrip("\n") + "\n", encoding="utf-8")
    print("\n".join(lines))
    print(f"written: {path}", file=sys.stderr)
    return path
