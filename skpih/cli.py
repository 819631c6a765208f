"""The ``skpih`` command line.

``skpih reproduce [--preset {paper,adverse} | --data DIR [--unlisted
{raise,warn,ignore}]] [--repeats N] [--train-size K] [--seed S] [--out DIR]
[--jobs J]`` runs the paper's experiment
(:func:`skpih.experiments.reproduce`), prints its tables and writes them and
Figure 2 to ``--out``.

Every argument is checked before any computation: the data are loaded and
``--train-size`` checked against their smallest error type, ``--out`` must be
writable, ``--repeats`` must fit in memory, and ``--jobs`` is clipped to the
CPUs available (with a notice). A user error prints one line and exits with
status 2; an interrupt (Ctrl-C) prints one line and exits with status 130.
"""

import argparse
import os
import sys

__all__ = ["main", "build_parser"]

#: numpy's RandomState accepts seeds 0 .. 2**32 - 1.
_SEED_MAX = 2**32 - 1
# Bookkeeping memory of one repeat before any result (splits, task lists,
# classifier clones, result rows), per configuration: measured 12.5 KiB with
# the 120 default trajectories (75 KiB for the 6 configurations), plus an
# index per trajectory; doubled as a margin.
_REPEAT_BYTES_PER_CONFIGURATION = 2 * 12_800
_REPEAT_BYTES_PER_TRAJECTORY = 2 * 16


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}")
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def _int(text):
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}")


def _seed(text):
    value = _int(text)
    if not 0 <= value <= _SEED_MAX:
        raise argparse.ArgumentTypeError(
            f"must be an integer from 0 to 2**32 - 1 = {_SEED_MAX}, got {value}"
        )
    return value


def _jobs(text):
    value = _int(text)
    if value == 0:
        raise argparse.ArgumentTypeError(
            "must be a positive number of workers or negative (-1 = all "
            "cores), got 0"
        )
    return value


def build_parser():
    """Return the argument parser of the ``skpih`` command.

    Returns
    -------
    parser : argparse.ArgumentParser

    Examples
    --------
    >>> args = build_parser().parse_args(["reproduce", "--repeats", "3"])
    >>> args.command, args.repeats, args.seed, args.jobs
    ('reproduce', 3, 0, -1)
    """
    parser = argparse.ArgumentParser(
        prog="skpih",
        description="Learning robot exception strategies from demonstrated "
                    "trajectories.",
    )
    commands = parser.add_subparsers(dest="command", required=True,
                                     metavar="command")
    reproduce = commands.add_parser(
        "reproduce",
        help="run the paper's experiment (section 3)",
        description="Run the experiment of Goerz et al. (section 3): "
                    "classification accuracy of mean/DBA averaging x RBF/DTW "
                    "similarity (plus QDTW and two prototypes per type) over "
                    "repeated random 7/3 splits, novelty detection leaving "
                    "one error type out, and Figure 2. Without --data it "
                    "runs on the embedded SIMULATED peg-in-hole data set.",
    )
    source = reproduce.add_mutually_exclusive_group()
    source.add_argument(
        "--preset", choices=("paper", "adverse"), default=None,
        help="preset of the embedded simulated data: 'paper' (default; "
             "consistent with the paper's database and calibrated to its "
             "reported accuracies, so agreement with the paper is by "
             "construction) or 'adverse' (the earlier model, on which the "
             "paper's position-only measure fails); not with --data",
    )
    source.add_argument(
        "--data", metavar="DIR", default=None,
        help="directory of recorded trajectories with a manifest.csv (see "
             "skpih.datasets.load_trajectory_directory); default: the "
             "embedded simulated data set",
    )
    reproduce.add_argument(
        "--unlisted", choices=("raise", "warn", "ignore"), default="raise",
        help="trajectory-format files (.csv, .npy, .npz) in --data that the "
             "manifest does not list: an error (default), a warning, or "
             "ignored (for directories that also hold other recordings, "
             "e.g. forces)",
    )
    reproduce.add_argument("--repeats", metavar="N", type=_positive_int,
                           default=20,
                           help="number of random splits (default 20)")
    reproduce.add_argument("--train-size", metavar="K", type=_positive_int,
                           default=7,
                           help="training corrections per error type, the "
                                "rest are test corrections (default 7, as "
                                "the paper's 7/3 split)")
    reproduce.add_argument("--seed", metavar="S", type=_seed, default=0,
                           help="random seed, 0 to 2**32 - 1 (default 0)")
    reproduce.add_argument("--out", metavar="DIR", default="skpih-results",
                           help="output directory (default ./skpih-results)")
    reproduce.add_argument("--jobs", metavar="J", type=_jobs, default=-1,
                           help="parallel worker processes (default -1 = all "
                                "cores; 1 = serial; more than the CPUs "
                                "available is clipped to them)")
    return parser


class _UserError(Exception):
    """A problem with the command's arguments: one line, exit status 2."""


def _error(message):
    print(f"skpih reproduce: error: {str(message).replace(chr(10), ' ')}",
          file=sys.stderr)


def _available_cpus():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _bounded_jobs(jobs, notice=True):
    """``--jobs``, clipped to the CPUs available (more workers only compete);
    ``notice``: say so on stderr when it clips."""
    cpus = _available_cpus()
    if jobs <= cpus:
        return jobs
    if notice:
        print(f"skpih reproduce: --jobs {jobs} is more than the {cpus} CPUs "
              f"available; using {cpus}.", file=sys.stderr)
    return cpus


def _available_memory():
    """Bytes of memory available to a new allocation, or None if unknown."""
    try:
        with open("/proc/meminfo") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:  # pragma: no cover - not Linux
        pass
    try:  # pragma: no cover - not Linux
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # pragma: no cover
        return None


def _format_bytes(n):
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{n} B"
        n /= 1024


def _check_repeats(repeats, n_trajectories, n_configurations):
    """Refuse a ``--repeats`` whose bookkeeping alone would not fit in memory."""
    needed = repeats * n_configurations * (
        _REPEAT_BYTES_PER_CONFIGURATION
        + _REPEAT_BYTES_PER_TRAJECTORY * n_trajectories)
    available = _available_memory()
    if available is not None and needed > available:
        raise _UserError(
            f"--repeats {repeats} needs about {_format_bytes(needed)} of memory "
            f"for its splits and tasks alone, but {_format_bytes(available)} "
            "are available; use fewer repeats."
        )


def _check_train_size(train_size, y, where):
    """The protocol's bounds on ``--train-size`` for labels ``y``."""
    import numpy as np

    labels, counts = np.unique(np.asarray(y), return_counts=True)
    smallest = int(counts.min())
    if train_size < 2 or train_size >= smallest:
        raise _UserError(
            f"--train-size {train_size}: {where} has {smallest} corrections in "
            f"its smallest error type ({str(labels[np.argmin(counts)])!r}); the "
            f"training split needs at least 2 per type (novelty detection) and "
            f"must leave one for testing, so --train-size must be from 2 to "
            f"{smallest - 1}."
        )


def _load_data(args):
    """``(data, description, where)``: what reproduce gets (the data loaded
    once, here), and how errors name them."""
    if args.data is None:
        from .datasets import load_peg_in_hole
        from .experiments._protocol import embedded_description

        preset = args.preset or "paper"
        print(f"Data: the embedded default data set is SIMULATED "
              f"(skpih.datasets.load_peg_in_hole(preset={preset!r})), not the "
              "paper's recorded database.", file=sys.stderr)
        return (load_peg_in_hole(preset=preset), embedded_description(preset),
                "the default data")
    from .datasets import load_trajectory_directory

    try:
        data = load_trajectory_directory(args.data, unlisted=args.unlisted)
    except (OSError, ValueError, TypeError) as exc:
        raise _UserError(f"--data {args.data}: {exc}") from None
    description = f"recorded trajectories from the directory {args.data}"
    return data, description, f"--data {args.data}"


def _close_progress_bars():
    """End a progress bar an interrupt left open (mid-line), if any; True if
    there was one.

    The interrupt can also cut the bar's own write short (a signal ends the
    system call), leaving a partial line that closing the bar does not end,
    so the caller starts its message on a new line then.
    """
    tqdm = sys.modules.get("tqdm.std")
    bars = list(getattr(getattr(tqdm, "tqdm", None), "_instances", ()))
    for bar in bars:
        try:
            bar.close()
        except AttributeError:  # pragma: no cover - a bar half made
            pass
    return bool(bars)


def _reproduce(args):
    """Check every argument, then run the experiment; the exit status."""
    from .experiments._workers import fork_server_workers

    # the workers fork from a server that imports skpih while the arguments
    # are checked and the data load (the notice of a clipped --jobs comes
    # with those checks)
    with fork_server_workers(_bounded_jobs(args.jobs, notice=False)):
        return _checked_reproduce(args)


def _checked_reproduce(args):
    import matplotlib

    matplotlib.use("Agg")  # files only, never a window
    from ._atomic import check_replaceable
    from .experiments import (
        OUTPUT_FILES,
        default_configurations,
        format_markdown,
        reproduce,
    )

    try:
        check_replaceable(args.out, OUTPUT_FILES, name="--out")
    except (OSError, ValueError) as exc:
        raise _UserError(exc) from None
    jobs = _bounded_jobs(args.jobs)
    data, description, where = _load_data(args)
    _check_train_size(args.train_size, data.target, where)
    _check_repeats(args.repeats, len(data.data), len(default_configurations()))
    try:
        results = reproduce(data=data, n_repeats=args.repeats,
                            train_size=args.train_size,
                            random_state=args.seed, out=args.out,
                            n_jobs=jobs, progress=True,
                            description=description)
    except ValueError as exc:
        # The data were read but do not fit the protocol.
        raise _UserError(f"{where}: {exc}") from None
    except OSError as exc:  # writing the results failed: the old set is kept
        _error(f"--out {args.out}: cannot write the results: {exc}")
        return 1
    print(format_markdown(results))
    print(f"Wrote {', '.join(OUTPUT_FILES[:-1])} and {OUTPUT_FILES[-1]} to "
          f"{args.out}")
    return 0


def main(argv=None):
    """Run the ``skpih`` command.

    Parameters
    ----------
    argv : list of str or None, default=None
        Arguments without the program name; None reads ``sys.argv[1:]``.

    Returns
    -------
    exit_code : int
        0 on success (and for ``--help``); 2 for a user error, found before
        any computation: a bad argument (argparse prints the usage error), a
        ``--data`` directory that cannot be read or does not fit the
        protocol, a ``--train-size`` the data cannot split, an ``--out``
        that cannot be written, or ``--repeats`` too large for the memory
        (one line on stderr); 1 if writing the results fails (the previous
        results are kept); 130 if interrupted (Ctrl-C).

    Examples
    --------
    >>> import contextlib, io
    >>> with contextlib.redirect_stderr(io.StringIO()) as err:
    ...     code = main(["reproduce", "--repeats", "0"])
    >>> code, "--repeats" in err.getvalue()
    (2, True)
    """
    try:
        try:
            args = build_parser().parse_args(argv)
        except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
            return 0 if exc.code is None else int(exc.code)
        return _reproduce(args)
    except _UserError as exc:
        _error(exc)
        return 2
    except KeyboardInterrupt:
        print("\nskpih: interrupted." if _close_progress_bars()
              else "skpih: interrupted.", file=sys.stderr)
        return 130
