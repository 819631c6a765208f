"""BLAS on one thread while skpih computes (private).

skpih's matrix products are small (RBF least squares and decodings of a few
hundred samples by a few dozen kernels), where BLAS's own threads cost more
than they save and, on a machine shared with other work, spin. As
scikit-learn's ``KMeans`` does, the estimators run their work with BLAS
limited to one thread (:func:`one_blas_thread`); parallelism comes from
``n_jobs`` (the DTW kernels' threads) and joblib's workers.
"""

import functools

from threadpoolctl import ThreadpoolController

_CONTROLLER = []


def _controller():
    if not _CONTROLLER:  # inspecting the loaded libraries takes a while: once
        _CONTROLLER.append(ThreadpoolController())
    return _CONTROLLER[0]


def one_blas_thread(function):
    """``function`` run with BLAS limited to one thread (threadpoolctl)."""
    @functools.wraps(function)
    def limited(*args, **kwargs):
        with _controller().limit(limits=1, user_api="blas"):
            return function(*args, **kwargs)

    return limited
