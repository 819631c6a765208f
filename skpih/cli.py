"""The ``skpih`` command line.

``skpih reproduce [--preset {paper,adverse} | --data DIR [--unlisted
{raise,warn,ignore}]] [--repeats N] [--train-size K] [--seed S] [--out DIR]
[--jobs J | --scheduler ADDRESS]`` runs the paper's experiment
(:func:`skpih.experiments.reproduce`), prints its tables and writes them and
the figures to ``--out``; ``skpih --version`` prints the version.

Every argument is checked before any computation: the data are loaded and
``--train-size`` checked against their smallest error type, ``--out`` must be
writable, ``--jobs`` is clipped to the CPUs available (with a notice) and a
``--scheduler`` must answer. A user error prints one line and exits with
status 2; an interrupt (Ctrl-C) prints one line and exits with status 130.
"""

import argparse
import contextlib
import os
import sys

__all__ = ["main", "build_parser"]

#: numpy's RandomState accepts seeds 0 .. 2**32 - 1.
_SEED_MAX = 2**32 - 1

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
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="skpih",
        description="Learning robot exception strategies from demonstrated "
                    "trajectories.",
    )
    parser.add_argument("--version", action="version",
                        version=f"skpih {__version__}")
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
             "construction) or 'adverse' (lifts of 1-6 cm, slides and "
             "rotations, two types starting at one flange position); not "
             "with --data",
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
    reproduce.add_argument("--overwrite", action="store_true",
                           help="write into --out even if it holds other files "
                                "than the ones skpih writes there (they are kept)")
    workers = reproduce.add_mutually_exclusive_group()
    workers.add_argument("--jobs", metavar="J", type=_jobs, default=-1,
                         help="parallel worker processes (default -1 = all "
                              "cores; 1 = serial; more than the CPUs "
                              "available is clipped to them)")
    workers.add_argument("--scheduler", metavar="ADDRESS", default=None,
                         help="run the tasks on the dask cluster whose "
                              "scheduler is at ADDRESS (e.g. "
                              "tcp://10.0.0.1:8786; needs skpih[dask])")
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


def _kernels_cached():
    """Whether numba has cached the kernels' machine code: an index file
    under ``NUMBA_CACHE_DIR`` if it is set, else beside the kernels'
    modules (numba's own choice of place)."""
    from pathlib import Path

    from . import _kernels

    place = (Path(os.environ["NUMBA_CACHE_DIR"])
             if os.environ.get("NUMBA_CACHE_DIR")
             else Path(_kernels.__file__).parent / "__pycache__")
    return place.is_dir() and next(place.rglob("sweep.*.nbi"), None) is not None


def _scheduler(address):
    """A ``dask.distributed.Client`` of the scheduler at ``address``."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise _UserError(
            f"--scheduler {address}: running on a dask cluster needs "
            "dask.distributed: pip install 'skpih[dask]'.") from None
    try:
        return Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise _UserError(f"--scheduler {address}: {exc}") from None


def _reproduce(args):
    """Check every argument, then run the experiment; the exit status."""
    import matplotlib

    matplotlib.use("Agg")  # files only, never a window
    from ._utils.files import check_output_folder
    from .experiments import OUTPUT_FILES, format_markdown, reproduce
    from .experiments._report import written_files

    try:
        check_output_folder(args.out, OUTPUT_FILES, overwrite=args.overwrite,
                            name="--out", flag="--overwrite")
    except (OSError, ValueError) as exc:
        raise _UserError(exc) from None
    jobs = None if args.scheduler else _bounded_jobs(args.jobs)
    data, description, where = _load_data(args)
    _check_train_size(args.train_size, data.target, where)
    with contextlib.ExitStack() as stack:
        if args.scheduler:
            import joblib

            stack.enter_context(_scheduler(args.scheduler))
            stack.enter_context(joblib.parallel_config(backend="dask"))
            jobs = -1
        if not _kernels_cached():
            print("skpih reproduce: compiling the numba kernels (once after "
                  "installation; they are cached for later runs).",
                  file=sys.stderr)
        try:
            results = reproduce(data=data, n_repeats=args.repeats,
                                train_size=args.train_size,
                                random_state=args.seed, out=args.out,
                                overwrite=args.overwrite,
                                n_jobs=jobs, progress=True,
                                description=description)
        except ValueError as exc:
            # The data were read but do not fit the protocol.
            raise _UserError(f"{where}: {exc}") from None
        except OSError as exc:  # writing the results failed: the old set is kept
            _error(f"--out {args.out}: cannot write the results: {exc}")
            return 1
    print(format_markdown(results))
    written = written_files(results)
    print(f"Wrote {', '.join(written[:-1])} and {written[-1]} to {args.out}")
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
        0 on success (and for ``--help`` and ``--version``); 2 for a user
        error, found before any computation: a bad argument (argparse prints
        the usage error), a ``--data`` directory that cannot be read or does
        not fit the protocol, a ``--train-size`` the data cannot split, an
        ``--out`` that cannot be written or a ``--scheduler`` that does not
        answer (one line on stderr); 1 if writing the results fails (the
        previous results are kept); 130 if interrupted (Ctrl-C).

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
        # on a line of its own: the interrupt may have cut a progress bar
        print("\nskpih: interrupted.", file=sys.stderr)
        return 130
