"""Option tuples and parameter constraints: the one place (private).

Every accepted value of a string option and every constraint of a public
parameter is defined here once; public functions and estimators build their
``validate_params`` / ``_parameter_constraints`` from these pieces.

This is also the only module that imports scikit-learn's private
``sklearn.utils._param_validation`` (its API has been stable from
scikit-learn 1.2 on; the oldest supported scikit-learn, pinned in
``pyproject.toml``, is tested in CI), so a change there is mended here.
"""

from numbers import Integral, Real

import numpy as np
from sklearn.utils._param_validation import (  # noqa: F401  (re-exported)
    HasMethods,
    Interval,
    StrOptions,
    validate_parameter_constraints,
    validate_params,
)

#: Accepted values of the ``layout`` argument.
LAYOUTS = ("auto", "pose", "position", "generic")
#: Accepted values of the ``quaternion_order`` argument.
QUATERNION_ORDERS = ("wxyz", "xyzw")
#: Accepted values of the ``parametrization`` argument of the RBF encoding.
PARAMETRIZATIONS = ("time", "arc_length")
#: The DTW-family distances.
METRICS = ("dtw", "dtw_per_axis", "qdtw")
#: Accepted values of the ``averaging`` argument.
AVERAGINGS = ("dba", "mean")
#: Accepted values of the ``orientation`` argument of DBA.
ORIENTATIONS = ("markley", "qdtw")

#: Below this norm a quaternion (or a quaternion weight) has no direction.
QUATERNION_NORM_EPS = 1e-12
#: ``layout="auto"`` reads 7 channels as a pose only if channels 3 to 6 have
#: ``abs(norm - 1) <= QUATERNION_UNIT_TOL`` at every sample: unit quaternions
#: stored in float32 (error about 1e-7) or rounded to 4 decimals (about
#: 2e-4) pass; generic channels essentially never do.
QUATERNION_UNIT_TOL = 1e-3


def options(values):
    """Constraint: one of the strings ``values``."""
    return [StrOptions(set(values))]


POSITIVE_INT = [Interval(Integral, 1, None, closed="left")]
NON_NEGATIVE_REAL = [Interval(Real, 0, None, closed="left")]
POSITIVE_REAL = [Interval(Real, 0, None, closed="neither")]
MEMORY = [None, str, HasMethods(["cache"])]
N_JOBS = [None, Integral]
BOOLEAN = ["boolean"]
RANDOM_STATE = ["random_state"]
LAYOUT = options(LAYOUTS)
QUATERNION_ORDER = options(QUATERNION_ORDERS)
PARAMETRIZATION = options(PARAMETRIZATIONS)
METRIC = options(METRICS)
AVERAGING = options(AVERAGINGS)
ORIENTATION = options(ORIENTATIONS)

#: Constraints of the RBF resampling parameters where resampling can be
#: turned off (``n_kernels=None`` and ``n_waypoints=None`` together, see
#: :func:`check_resampling`).
OPTIONAL_RESAMPLING = {
    "n_kernels": [None, *POSITIVE_INT],
    "n_waypoints": [None, *POSITIVE_INT],
    "parametrization": PARAMETRIZATION,
}


def check_resampling(n_kernels, n_waypoints):
    """Whether RBF resampling is on: ``n_kernels`` and ``n_waypoints`` are
    both integers (on) or both None (off); one of each is an error.

    Examples
    --------
    >>> check_resampling(25, 150), check_resampling(None, None)
    (True, False)
    """
    if (n_kernels is None) != (n_waypoints is None):
        raise ValueError(
            "n_kernels and n_waypoints turn RBF resampling off together: pass "
            "both as None (no resampling) or both as integers, got "
            f"n_kernels={n_kernels!r} and n_waypoints={n_waypoints!r}."
        )
    return n_kernels is not None


#: Constraints of the channel layout parameters.
CHANNELS = {"layout": LAYOUT, "quaternion_order": QUATERNION_ORDER}


def needs_poses(what, layout, data="the data", advice=""):
    """The error of a pose-only option given data of another ``layout``.

    Parameters
    ----------
    what : str
        The option, e.g. ``"metric='qdtw'"``.
    layout : str
        The resolved layout of the data.
    data : str, default="the data"
        What holds the data, e.g. ``"X"``.
    advice : str, default=""
        A sentence appended to the message.

    Returns
    -------
    error : ValueError

    Examples
    --------
    >>> print(needs_poses("metric='qdtw'", "position", "X"))
    metric='qdtw' needs poses (7 channels: x, y, z and a unit quaternion), but X has layout 'position'.
    """
    text = (f"{what} needs poses (7 channels: x, y, z and a unit quaternion), "
            f"but {data} has layout {layout!r}.")
    return ValueError(f"{text} {advice}".strip())


def check_band(window=None, radius=None):
    """The Sakoe-Chiba band of a ``window`` fraction or a ``radius``, as the
    one value the internal code takes (:func:`skpih._utils.arguments.
    check_window`): None (no band), a float fraction of the longer length,
    or an int radius in samples.

    Parameters
    ----------
    window : None or float in [0, 1], default=None
        Fraction of the longer length of each pair (aeon's convention).
    radius : None or int >= 0, default=None
        Radius in samples (tslearn's ``sakoe_chiba_radius``).

    Returns
    -------
    band : None, float or int

    Examples
    --------
    >>> check_band(), check_band(window=1), check_band(radius=3)
    (None, 1.0, 3)
    """
    if window is not None and radius is not None:
        raise ValueError(
            "window (a fraction of the longer length) and radius (samples) "
            f"set the same band: give one of them, got window={window!r} and "
            f"radius={radius!r}.")
    if radius is not None:
        if isinstance(radius, bool) or not isinstance(radius, Integral):
            raise TypeError(
                f"radius must be None or an int number of samples, got "
                f"{type(radius).__name__}.")
        if radius < 0:
            raise ValueError(f"radius must be >= 0, got {radius}.")
        return int(radius)
    if window is None:
        return None
    if isinstance(window, bool) or not isinstance(window, Real):
        raise TypeError(
            f"window must be None or a fraction in [0, 1], got "
            f"{type(window).__name__}.")
    if not 0.0 <= float(window) <= 1.0:
        hint = (f" (for a band of {window} samples pass radius={window})"
                if isinstance(window, Integral) and window > 1 else "")
        raise ValueError(
            f"window is a fraction of the longer length and must be in "
            f"[0, 1], got {window!r}{hint}.")
    return float(window)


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
