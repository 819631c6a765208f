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

from sklearn.utils._param_validation import (  # noqa: F401  (re-exported)
    HasMethods,
    Interval,
    StrOptions,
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
WINDOW = [
    None,
    Interval(Integral, 0, None, closed="left"),
    Interval(Real, 0, 1, closed="both"),
]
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

#: Constraints of the RBF resampling parameters.
RESAMPLING = {
    "n_kernels": POSITIVE_INT,
    "n_waypoints": POSITIVE_INT,
    "parametrization": PARAMETRIZATION,
}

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
