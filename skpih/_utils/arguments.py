"""Validators of the arguments that accompany trajectories.

:func:`check_window` converts a Sakoe-Chiba window to the integer radius the
kernels take; :func:`check_n_jobs` validates a joblib ``n_jobs``. Both are
also importable from :mod:`skpih._utils.validation`.
"""

from numbers import Integral, Real

import numpy as np

__all__ = ["check_window", "validate_window", "check_n_jobs"]


def check_window(window, n, m, name="window"):
    """Convert a Sakoe-Chiba ``window`` to an integer radius.

    Parameters
    ----------
    window : None, int or float
        ``None``: no constraint. An int >= 0: the radius in samples; a radius
        of at least the longer length constrains nothing and is clipped to
        that length (any int is accepted, however large). A float in
        [0, 1]: a fraction of the longer length.
    n, m : int
        Lengths of the two series.
    name : str, default="window"
        Name of the argument, used in error messages.

    Returns
    -------
    radius : int
        The radius ``r``; ``-1`` means no constraint. For ``n <= m`` the band
        lets sample ``i`` of the shorter series meet samples ``i - r`` to
        ``i + (m - n) + r`` of the longer one (tslearn's Sakoe-Chiba mask),
        so an alignment always exists.

    Examples
    --------
    >>> check_window(None, 10, 12), check_window(0, 10, 12), check_window(0.5, 10, 12)
    (-1, 0, 6)
    >>> check_window(2**70, 10, 12)
    12
    """
    if window is None:
        return -1
    if isinstance(window, (bool, np.bool_)):
        raise TypeError(f"{name} must be None, an int or a float, got bool.")
    if isinstance(window, Integral):
        if window < 0:
            raise ValueError(f"{name} must be >= 0, got {window}.")
        # a radius of the longer length already constrains nothing: clip
        # larger ones to it, so that any int fits the kernels' int64
        radius = min(int(window), max(int(n), int(m)))
    elif isinstance(window, Real):
        window = float(window)
        if not 0.0 <= window <= 1.0 or not np.isfinite(window):
            raise ValueError(
                f"{name} as a float is a fraction of the longer length and "
                f"must be in [0, 1], got {window}."
            )
        radius = int(np.ceil(window * max(n, m)))
    else:
        raise TypeError(
            f"{name} must be None, an int or a float, got "
            f"{type(window).__name__}."
        )
    return radius


def validate_window(window, name="window"):
    """Check a Sakoe-Chiba ``window`` argument without converting it.

    The rule of :func:`check_window` (the one validation of a window),
    applied before any length is known.

    Parameters
    ----------
    window : None, int or float
        See :func:`check_window`.
    name : str, default="window"
        Name of the argument, used in error messages.

    Returns
    -------
    window : None, int or float
        ``window``, unchanged.

    Examples
    --------
    >>> validate_window(0.1)
    0.1
    """
    check_window(window, 1, 1, name)
    return window


def check_n_jobs(n_jobs, name="n_jobs"):
    """Validate a joblib ``n_jobs`` argument.

    Parameters
    ----------
    n_jobs : None or int
        ``None`` (one job unless a joblib context says otherwise), a positive
        number of workers, or a negative number (``-1`` = all cores).
    name : str, default="n_jobs"
        Name of the argument, used in error messages.

    Returns
    -------
    n_jobs : None or int

    Examples
    --------
    >>> check_n_jobs(None), check_n_jobs(-1)
    (None, -1)
    """
    if n_jobs is None:
        return None
    if isinstance(n_jobs, (bool, np.bool_)) or not isinstance(n_jobs, Integral):
        raise TypeError(
            f"{name} must be None or an int, got {type(n_jobs).__name__}."
        )
    if n_jobs == 0:
        raise ValueError(
            f"{name}=0 has no meaning: use a positive number of workers, or a "
            "negative one (-1 = all cores)."
        )
    return int(n_jobs)
