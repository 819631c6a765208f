"""The ``skpih`` command line.

``skpih reproduce [--preset {paper,adverse} | --data DIR [--unlisted
{raise,warn,ignore}]] [--repeats N] [--train-size K] [--seed S] [--out DIR]
[--jobs J]`` runs the paper's experiment
(:func:`skpih.experiments.reproduce`), prints its tables and writes them and
Figure 2 to ``--out``.
"""

import argparse
import sys

__all__ = ["main", "build_parser"]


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
    reproduce.add_argument("--seed", metavar="S", type=_int, default=0,
                           help="random seed (default 0)")
    reproduce.add_argument("--out", metavar="DIR", default="skpih-results",
                           help="output directory (default ./skpih-results)")
    reproduce.add_argument("--jobs", metavar="J", type=_jobs, default=-1,
                           help="parallel worker threads (default -1 = all "
                                "cores; 1 = serial)")
    return parser


def _reproduce(args):
    import matplotlib

    matplotlib.use("Agg")  # files only, never a window
    from .experiments import format_markdown, reproduce

    if args.data is None:
        data, description = None, None
        preset = args.preset or "paper"
        print(f"Data: the embedded default data set is SIMULATED "
              f"(skpih.datasets.load_peg_in_hole(preset={preset!r})), not the "
              "paper's recorded database.", file=sys.stderr)
    else:
        preset = None
        from .datasets import load_trajectory_directory

        try:
            data = load_trajectory_directory(args.data,
                                             unlisted=args.unlisted)
        except (OSError, ValueError, TypeError) as exc:
            print(f"skpih reproduce: error: --data {args.data}: {exc}",
                  file=sys.stderr)
            return 1
        description = f"recorded trajectories from the directory {args.data}"
    try:
        results = reproduce(data=data, n_repeats=args.repeats,
                            train_size=args.train_size,
                            random_state=args.seed, out=args.out,
                            n_jobs=args.jobs, progress=True,
                            description=description, preset=preset)
    except ValueError as exc:
        if args.data is None:
            raise
        # The data were read but do not fit the protocol (e.g. too few
        # corrections per error type for the 7/3 split).
        print(f"skpih reproduce: error: --data {args.data}: {exc}",
              file=sys.stderr)
        return 1
    print(format_markdown(results))
    print(f"Wrote results.csv, results.md, classification_runs.csv, "
          f"novelty_runs.csv and figure2.png to {args.out}")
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
        0 on success (and for ``--help``), 1 if the ``--data`` directory
        cannot be read or does not fit the protocol, 2 for bad arguments
        (argparse prints the usage error to stderr).

    Examples
    --------
    >>> import contextlib, io
    >>> with contextlib.redirect_stderr(io.StringIO()) as err:
    ...     code = main(["reproduce", "--repeats", "0"])
    >>> code, "--repeats" in err.getvalue()
    (2, True)
    """
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return 0 if exc.code is None else int(exc.code)
    return _reproduce(args)
