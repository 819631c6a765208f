"""RBF resampling with more kernels than samples: the cached operator against
the former per-trajectory least squares, in one process.

    python benchmarks/rbf_kernels.py

GunPoint (aeon's shipped copy, 50 training and 150 test series of 150
samples) through ``RBFResampler`` and ``DBAPrototypeClassifier`` with
``n_kernels`` 150 (as many kernels as samples) and 300 (more). "lstsq" is
the former code path of :func:`skpih._core.rbf.encode` for ``n < n_kernels``
(the minimum-norm ``numpy.linalg.lstsq`` of every trajectory), patched back
in for the comparison; "operator" is the current one
(:func:`skpih._core.rbf.underdetermined_solver`, one pseudo-inverse per
length). Best of 3 wall-clock times; single-threaded numpy is not enforced.
"""

import time
import warnings

import numpy as np

warnings.simplefilter("ignore")  # tslearn/aeon import chatter


def lstsq_encode(traj, n_kernels, parametrization, layout, _current=None):
    """The former underdetermined "time" fit, one lstsq per trajectory."""
    import skpih._core.rbf as rbf

    n = traj.shape[0]
    if parametrization == "time" and 1 < n < n_kernels:
        basis = rbf.grid_basis(n_kernels, n)
        s = np.linspace(0.0, 1.0, n)
        centres = np.linspace(0.0, 1.0, n_kernels)
        prior = np.stack([np.interp(centres, s, traj[:, j])
                          for j in range(traj.shape[1])], axis=1)
        return prior + np.linalg.lstsq(basis, traj - basis @ prior, rcond=None)[0]
    return _current(traj, n_kernels, parametrization, layout)


def best(call, repeat=3):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    from aeon.datasets import load_gunpoint

    import skpih._core.rbf as rbf
    from skpih import DBAPrototypeClassifier, RBFResampler
    from skpih.datasets import from_aeon

    X, y = load_gunpoint(split="train")
    Xt, yt = load_gunpoint(split="test")
    X, Xt = from_aeon(X), from_aeon(Xt)
    DBAPrototypeClassifier(n_kernels=10, n_waypoints=20, max_iter=2).fit(X[:6], y[:6])
    current = rbf.encode
    paths = {"lstsq": lambda *a: lstsq_encode(*a, _current=current),
             "operator": current}
    print("| path | n_kernels | RBFResampler, 50 x 150 | classifier fit + score "
          "(150 test series) | accuracy |")
    print("| --- | --- | --- | --- | --- |")
    try:
        for name, encode in paths.items():
            rbf.encode = encode  # resample() looks encode up at each call
            for n_kernels in (150, 300):
                rbf.underdetermined_solver.cache_clear()
                resampler = RBFResampler(n_kernels=n_kernels, n_waypoints=150)
                t_resample = best(lambda: resampler.fit_transform(X))
                start = time.perf_counter()
                accuracy = DBAPrototypeClassifier(
                    n_kernels=n_kernels, n_waypoints=150).fit(X, y).score(Xt, yt)
                t_classify = time.perf_counter() - start
                print(f"| {name} | {n_kernels} | {1e3 * t_resample:.1f} ms | "
                      f"{t_classify:.2f} s | {accuracy:.3f} |")
    finally:
        rbf.encode = current


if __name__ == "__main__":
    main()
