"""RBF resampling with at least as many kernels as samples: skpih's cached
least-squares operators against one ``numpy.linalg.lstsq`` per trajectory,
in one process.

GunPoint (aeon's shipped copy, 50 training and 150 test series of 150
samples) through ``RBFResampler`` and ``DBAPrototypeClassifier`` with
``n_kernels`` 150 (as many kernels as samples: both rows take skpih's
overdetermined operator, a control) and 300 (more kernels than samples).
"operator" is skpih's ``"time"`` fit
(:func:`skpih._core.rbf.underdetermined_solver` for fewer samples than
kernels: one pseudo-inverse per length, then one matrix product per
trajectory); "lstsq" computes the same minimum-norm weights with one
``numpy.linalg.lstsq`` per trajectory, patched into
:func:`skpih._core.rbf.encode` for the comparison. Best of ``--repeats``
wall-clock times of the resampler; one fit + score of the classifier.
Written to ``docs/rbf_kernels_results.md``.

Usage::

    python benchmarks/rbf_kernels.py            # writes docs/
    python benchmarks/rbf_kernels.py --quick    # 10 training and 20 test series, 1 repeat
"""

import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.pages import argument_parser, best_time, command_line, header, \
    output_folder, publish  # noqa: E402


def lstsq_encode(traj, n_kernels, parametrization, layout, _operator=None):
    """The underdetermined ``"time"`` fit with one ``lstsq`` per trajectory;
    ``_operator`` (skpih's encode) for everything else."""
    import skpih._core.rbf as rbf

    n = traj.shape[0]
    if parametrization == "time" and 1 < n < n_kernels:
        basis = rbf.grid_basis(n_kernels, n)
        s = np.linspace(0.0, 1.0, n)
        centres = np.linspace(0.0, 1.0, n_kernels)
        prior = np.stack([np.interp(centres, s, traj[:, j])
                          for j in range(traj.shape[1])], axis=1)
        return prior + np.linalg.lstsq(basis, traj - basis @ prior, rcond=None)[0]
    return _operator(traj, n_kernels, parametrization, layout)


def measure(X, y, Xt, yt, repeats):
    """One row per (path, n_kernels): resampler time, classifier fit + score
    time, accuracy."""
    import skpih._core.rbf as rbf
    from skpih import DBAPrototypeClassifier, RBFResampler

    DBAPrototypeClassifier(n_kernels=10, n_waypoints=20,
                           averaging_params={"max_iter": 2}).fit(X[:6], y[:6])
    operator = rbf.encode
    paths = {"lstsq": lambda *a: lstsq_encode(*a, _operator=operator),
             "operator": operator}
    rows = []
    try:
        for name, encode in paths.items():
            rbf.encode = encode  # resample() looks encode up at each call
            for n_kernels in (150, 300):
                resampler = RBFResampler(n_kernels=n_kernels, n_waypoints=150)
                resampler.fit_transform(X)  # skpih's operators computed once
                t_resample = best_time(lambda: resampler.fit_transform(X), repeats)
                rbf.underdetermined_solver.cache_clear()
                start = time.perf_counter()
                accuracy = DBAPrototypeClassifier(
                    n_kernels=n_kernels, n_waypoints=150).fit(X, y).score(Xt, yt)
                rows.append((name, n_kernels, t_resample,
                             time.perf_counter() - start, accuracy))
                print(f"  {name}, {n_kernels} kernels", file=sys.stderr, flush=True)
    finally:
        rbf.encode = operator
    return rows


def main(argv=None):
    args = argument_parser(__doc__, "10 training and 20 test series, 1 repeat",
                           repeats=3).parse_args(argv)
    warnings.simplefilter("ignore")  # tslearn/aeon import chatter
    from aeon.datasets import load_gunpoint

    from skpih.datasets import from_aeon

    command = command_line("rbf_kernels.py", argv)
    X, y = load_gunpoint(split="train")
    Xt, yt = load_gunpoint(split="test")
    X, Xt = from_aeon(X), from_aeon(Xt)
    if args.quick:
        X, y, Xt, yt = X[:10], y[:10], Xt[:20], yt[:20]
    repeats = args.repeats or (1 if args.quick else 3)
    rows = measure(X, y, Xt, yt, repeats)
    lines = [
        *header("RBF resampling with more kernels than samples", command),
        f"GunPoint, {len(X)} training and {len(Xt)} test series of 150 samples. "
        "`lstsq`: one `numpy.linalg.lstsq` per trajectory for fewer samples "
        "than kernels; `operator`: skpih's cached operator of each length. "
        f"Resampler: best of {repeats} after one untimed call; classifier: one "
        "fit + score, the operator cache emptied first.", "",
        f"| path | n_kernels | RBFResampler, {len(X)} x 150 | classifier fit + "
        f"score ({len(Xt)} test series) | accuracy |",
        "| --- | --- | --- | --- | --- |",
    ]
    lines += [f"| {name} | {k} | {1e3 * t:.1f} ms | {fit:.2f} s | {acc:.3f} |"
              for name, k, t, fit, acc in rows]
    publish(lines, output_folder(args.out, args.quick, "rbf-kernels"),
            "rbf_kernels_results.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
