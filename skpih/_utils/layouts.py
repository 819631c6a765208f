"""Channel layouts (private): which channels hold what, the converter's
axis-order warning, and the width of a table of univariate series
(``n_features_in_``)."""

import numpy as np

from ..exceptions import AxisOrderWarning
from .warn import warn

#: Channels of the position in a pose or position trajectory.
POSITION = slice(0, 3)
#: Channels of the (internal, scalar-first) quaternion of a pose.
QUATERNION = slice(3, 7)
#: The channel count of each fixed layout.
LAYOUT_CHANNELS = {"pose": 7, "position": 3}


def layout_by_count(n_channels):
    """What ``layout="auto"`` reads ``n_channels`` as before looking at the
    data: 7 a pose, 3 a position, any other count generic."""
    return {7: "pose", 3: "position"}.get(int(n_channels), "generic")


def _count(k, singular, plural=None):
    """``k`` and the noun in the right number: ``1 sample``, ``2 samples``."""
    return f"{k} {singular if k == 1 else plural or singular + 's'}"


def check_axis_order(shape, name, is_array):
    """Warn that a stack of ``shape`` (n, n_steps, n_channels) with fewer
    steps than channels may be in aeon's layout (n_cases, n_channels,
    n_timepoints)."""
    n, steps, channels = shape
    if is_array:
        kind, fix = f"a 3-D array of shape {tuple(shape)}", f"{name}.transpose(0, 2, 1)"
    else:
        kind = f"a list of {_count(n, 'array')} of shape {tuple(shape[1:])}"
        fix = f"[x.T for x in {name}]"
    cases = _count(n, "trajectory", "trajectories")
    warn(
        f"{name}, {kind}, has fewer time steps than channels. skpih reads it "
        f"as (n_trajectories, n_samples, n_channels): {cases} of "
        f"{_count(steps, 'sample')} and {_count(channels, 'channel')}. In "
        "aeon/sktime's layout (n_cases, n_channels, n_timepoints) it would be "
        f"{cases} of {_count(channels, 'sample')} and "
        f"{_count(steps, 'channel')}; if that is meant, pass {fix} (or "
        f"skpih.datasets.from_aeon({name})).",
        AxisOrderWarning,
    )


def table_width(X, trajectories):
    """Columns of ``X`` if it is a table of univariate series, else None.

    A table: a 2-D numeric array, or a sequence of 1-D series of one length
    (what scikit-learn calls ``n_features_in_``).

    Parameters
    ----------
    X : object
        The input as given (after :func:`unwrap_array_like`).
    trajectories : list of ndarray
        ``X`` validated.

    Returns
    -------
    width : int or None
    """
    if isinstance(X, np.ndarray) and X.dtype != object:
        return X.shape[1] if X.ndim == 2 else None
    if trajectories[0].shape[1] != 1:
        return None
    shapes = {np.shape(item) for item in X}
    if len(shapes) == 1 and len(shape := shapes.pop()) == 1:
        return shape[0]
    return None



def single_trajectory_hint(X, trajectories, n_channels_in):
    """A sentence for the error of queries whose channel count differs from
    fit's, or "".

    Given when ``X`` reads as univariate series of exactly ``n_channels_in``
    samples each, as one bare ``(n_samples, n_channels)`` trajectory passed
    without the enclosing list does: it says how to pass one trajectory.

    Parameters
    ----------
    X : object
        The input as given (after ``unwrap_array_like``).
    trajectories : list of ndarray
        ``X`` validated.
    n_channels_in : int
        The channel count seen in fit.

    Returns
    -------
    hint : str
        Empty, or a sentence starting with a space.
    """
    if not (trajectories[0].shape[1] == 1 and n_channels_in > 1
            and {t.shape[0] for t in trajectories} == {n_channels_in}):
        return ""
    n = len(trajectories)
    shape = (n, n_channels_in)
    return (
        f" X reads as {_count(n, 'univariate series', 'univariate series')} "
        f"of {_count(n_channels_in, 'sample')}: if it is one trajectory of "
        f"shape {shape} (n_samples, n_channels), wrap it in a list, [x] (or "
        "x[None] for an array)."
    )


def record_table_width(estimator, X, trajectories):
    """Set ``estimator.n_features_in_`` to :func:`table_width` of a fit's
    input, or remove it when the input is not a table (a refit on a list)."""
    width = table_width(X, trajectories)
    if width is not None:
        estimator.n_features_in_ = width
    elif hasattr(estimator, "n_features_in_"):
        del estimator.n_features_in_


def check_table_width(estimator, X):
    """After a fit on a table, a 2-D array must have its
    ``n_features_in_`` columns; else a ValueError in scikit-learn's words."""
    if (hasattr(estimator, "n_features_in_") and isinstance(X, np.ndarray)
            and X.ndim == 2 and X.shape[1] != estimator.n_features_in_):
        raise ValueError(
            f"X has {X.shape[1]} features, but {type(estimator).__name__} is "
            f"expecting {estimator.n_features_in_} features as input (fit got "
            "a 2-D array of univariate series of that length; for series "
            "of other lengths pass a list of series, or pad the array "
            "with NaN to that width)."
        )
