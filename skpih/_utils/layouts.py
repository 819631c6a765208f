"""Channel layouts of the input converter (private; see :mod:`skpih._utils.validation`).

How ``layout`` resolves (``"auto"``: 3 channels a position, 7 a pose only if
channels 3 to 6 are unit quaternions at every sample, within
:data:`~skpih._utils.params.QUATERNION_UNIT_TOL`), the warnings of the converter
(:class:`~skpih.exceptions.LayoutWarning`,
:class:`~skpih.exceptions.AxisOrderWarning`), overflow-safe quaternion norms,
and the width of a table of univariate series (``n_features_in_``).
:mod:`skpih._utils.validation` re-exports the public names.
"""

import sys
import warnings

import numpy as np

from .params import LAYOUTS, QUATERNION_UNIT_TOL
from .quaternions import QUATERNION, ROWS_PER_BLOCK, quaternion_norms
from ..exceptions import AxisOrderWarning, LayoutWarning

__all__ = [
    "LAYOUT_CHANNELS",
    "POSITION",
    "QUATERNION",
    "layout_by_count",
    "resolve_layout",
    "resolve_named_layout",
    "first_non_unit_quaternion",
    "quaternion_norms",
    "table_width",
    "record_table_width",
    "check_table_width",
    "warn_user",
    "check_axis_order",
]

#: Channels of the position in a pose or position trajectory.
POSITION = slice(0, 3)
#: The channel count of each fixed layout.
LAYOUT_CHANNELS = {"pose": 7, "position": 3}


def layout_by_count(n_channels):
    """What ``layout="auto"`` reads ``n_channels`` as before looking at the
    data: 7 a pose, 3 a position, any other count generic."""
    return {7: "pose", 3: "position"}.get(int(n_channels), "generic")


def resolve_layout(n_channels, layout="auto", trajectories=None, name="X"):
    """Return the channel layout of trajectories with ``n_channels`` channels.

    Parameters
    ----------
    n_channels : int
        Number of channels of the trajectories.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        ``"auto"`` reads 3 channels as a position, 7 channels as a pose
        (position + unit quaternion) when their channels 3 to 6 are unit
        quaternions (see ``trajectories``) and anything else as generic
        Euclidean channels. ``"pose"`` forces a pose (the quaternions are
        then normalised), ``"generic"`` generic channels whatever their
        count.
    trajectories : list of ndarray of shape (n_samples_i, n_channels), \
            default=None
        The data (no padding), for ``"auto"`` with 7 channels: they read as
        a pose only if ``abs(norm - 1) <= QUATERNION_UNIT_TOL`` (1e-3) for
        the quaternion (channels 3 to 6) of every sample, otherwise as
        generic channels with a :class:`~skpih.exceptions.LayoutWarning`
        naming the first trajectory and sample whose norm is off. ``None``
        (no data to look at, e.g. RBF weights): 7 channels are a pose.
    name : str, default="X"
        Name of the data in the warning.

    Returns
    -------
    layout : {"pose", "position", "generic"}
        The resolved layout.

    Examples
    --------
    >>> import numpy as np
    >>> resolve_layout(7)
    'pose'
    >>> resolve_layout(7, layout="generic")
    'generic'
    >>> pose = np.array([[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]])
    >>> resolve_layout(7, trajectories=[pose])
    'pose'
    """
    return resolve_named_layout(n_channels, layout, trajectories, name)


def resolve_named_layout(n_channels, layout, trajectories, name, single=False):
    """:func:`resolve_layout`; ``single``: ``trajectories`` is one
    trajectory called ``name`` (not a set whose items are ``name[i]``)."""
    if layout not in LAYOUTS:
        raise ValueError(
            f"layout must be one of {LAYOUTS}, got {layout!r}."
        )
    if layout == "auto":
        resolved = layout_by_count(n_channels)
        if resolved == "pose" and trajectories is not None:
            off = first_non_unit_quaternion(trajectories)
            if off is not None:
                i, j, norm = off
                what = name if single else f"{name}[{i}]"
                warn_user(
                    f"{what} has a quaternion of norm {norm:.6g} at sample {j} "
                    "(channels 3 to 6): layout='auto' reads 7 channels as a "
                    "pose only when channels 3 to 6 are unit quaternions "
                    f"(|norm - 1| <= {QUATERNION_UNIT_TOL:g}) at every sample, "
                    f"so {name} is read as 7 generic channels. Pass "
                    "layout='pose' to read poses (their quaternions are then "
                    "normalised), or layout='generic' to read generic channels "
                    "without this warning.",
                    LayoutWarning,
                )
                resolved = "generic"
        return resolved
    expected = LAYOUT_CHANNELS.get(layout)
    if expected is not None and n_channels != expected:
        raise ValueError(
            f"layout={layout!r} needs {expected} channels, the data have "
            f"{n_channels}."
        )
    return layout


def first_non_unit_quaternion(trajectories, tol=QUATERNION_UNIT_TOL):
    """``(trajectory, sample, norm)`` of the first quaternion (channels 3 to 6)
    whose norm differs from 1 by more than ``tol``, or None if all are unit.

    Parameters
    ----------
    trajectories : list of ndarray of shape (n_samples_i, 7)
        Finite data, padding stripped.
    tol : float, default=QUATERNION_UNIT_TOL
        Tolerance on ``abs(norm - 1)``.

    Returns
    -------
    off : tuple of (int, int, float) or None
    """
    lengths = np.array([t.shape[0] for t in trajectories])
    if lengths.sum() <= ROWS_PER_BLOCK:  # one concatenation, one numpy pass
        starts = np.concatenate(([0], np.cumsum(lengths)[:-1]))
        q = np.concatenate([t[:, QUATERNION] for t in trajectories])
        norms = quaternion_norms(q)
        bad = np.flatnonzero(~(np.abs(norms - 1.0) <= tol))
        if not bad.size:
            return None
        k = int(bad[0])
        i = int(np.searchsorted(starts, k, side="right")) - 1
        return i, k - int(starts[i]), float(norms[k])
    for i, traj in enumerate(trajectories):
        for start in range(0, traj.shape[0], ROWS_PER_BLOCK):
            norms = quaternion_norms(traj[start:start + ROWS_PER_BLOCK, QUATERNION])
            bad = np.flatnonzero(~(np.abs(norms - 1.0) <= tol))
            if bad.size:
                k = int(bad[0])
                return i, start + k, float(norms[k])
    return None


def warn_user(message, category):
    """Warn at the first frame outside skpih and scikit-learn (the user's)."""
    level, frame = 2, sys._getframe(1)
    while frame is not None and frame.f_globals.get("__name__", "").split(".")[0] \
            in ("skpih", "sklearn"):
        frame = frame.f_back
        level += 1
    warnings.warn(message, category, stacklevel=level)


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
    warn_user(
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
