"""The one input converter of skpih.

Every public function and estimator passes its trajectory input through
:func:`check_trajectories` (a set) or :func:`check_trajectory` (a single
trajectory). They accept the data model of the package and return its
internal form:

* a list of float64, C-contiguous arrays of shape ``(n_samples_i, n_channels)``
  with the NaN end padding stripped;
* for poses (7 channels), the quaternion stored scalar first
  ``(qw, qx, qy, qz)`` in channels 3 to 6, normalised to unit length and with
  signs made continuous along the trajectory (the dot product of consecutive
  quaternions is non-negative). Quaternions of any finite magnitude are
  normalised without overflow (scaled before squaring).

Values that distances square (positions, generic channels) must not exceed
``MAX_ABS_VALUE`` (1e100) in magnitude: beyond it, sums of squared
differences could overflow float64, so no result could be trusted to be
finite. Such data are refused with a ``ValueError`` naming the trajectory.

Accepted inputs for a set of trajectories:

* a list (or tuple) of array-likes, each ``(n_samples_i, n_channels)`` or, for
  univariate series, ``(n_samples_i,)``;
* a 3-D array ``(n_trajectories, n_samples, n_channels)``, padded at the end
  with NaN (tslearn's convention);
* a 2-D array ``(n_trajectories, n_samples)``: a set of univariate series,
  possibly NaN padded at the end.

Layout resolution (``layout="auto"``): 3 channels are a position; 7 channels
are a pose only when channels 3 to 6 are unit quaternions within
``QUATERNION_UNIT_TOL`` (1e-3) at every sample of every trajectory, otherwise
generic channels, with a :class:`~skpih.exceptions.LayoutWarning` naming the
first trajectory and sample whose norm is off; any other count is generic.
A 3-D array (or a list of equally shaped 2-D arrays) with fewer time steps
than channels, unless it reads as poses, raises an
:class:`~skpih.exceptions.AxisOrderWarning`: it may be in aeon's
``(n_cases, n_channels, n_timepoints)`` layout.
"""

import numpy as np
from scipy.sparse import issparse

from .arguments import check_n_jobs, check_window, validate_window  # noqa: F401
from .layouts import (  # noqa: F401  (re-exported)
    LAYOUT_CHANNELS,
    POSITION,
    QUATERNION,
    resolve_named_layout,
    check_axis_order,
    first_non_unit_quaternion,
    layout_by_count,
    resolve_layout,
    table_width,
)
from .params import (  # noqa: F401  (re-exported)
    LAYOUTS,
    QUATERNION_NORM_EPS,
    QUATERNION_ORDERS,
    QUATERNION_UNIT_TOL,
)
from .._kernels import screen as _screen
from .quaternions import (  # noqa: F401  (re-exported)
    DIRECT_NORM_RANGE,
    ROWS_PER_BLOCK,
    UNIT_TOLERANCE,
    normalise_quaternions,
    quaternion_norms,
    unit_continuous,
)

__all__ = [
    "LAYOUTS",
    "QUATERNION_ORDERS",
    "POSITION",
    "QUATERNION",
    "MAX_ABS_VALUE",
    "check_trajectories",
    "check_trajectory",
    "resolve_layout",
    "table_width",
    "QUATERNION_UNIT_TOL",
    "to_internal_order",
    "to_user_order",
    "to_nan_padded",
    "check_window",
    "validate_window",
    "check_n_jobs",
    "check_quaternions",
    "quaternion_norms",
    "as_float_array",
    "unwrap_array_like",
]


#: Largest absolute value accepted in a position or generic channel: the
#: squared differences that the distances sum along an alignment stay far
#: from float64's overflow (about 1.8e308) for any size of data that fits
#: in memory. Quaternion channels are exempt: they are normalised.
MAX_ABS_VALUE = 1e100



def _check_quaternion_order(quaternion_order):
    if quaternion_order not in QUATERNION_ORDERS:
        raise ValueError(
            f"quaternion_order must be one of {QUATERNION_ORDERS}, got "
            f"{quaternion_order!r}."
        )


def to_internal_order(array, quaternion_order="wxyz"):
    """Return a copy of pose data with quaternions scalar first.

    Parameters
    ----------
    array : ndarray of shape (..., 7)
        Poses with the quaternion in ``quaternion_order`` in channels 3 to 6.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components in ``array``.

    Returns
    -------
    array : ndarray of shape (..., 7)
        Poses with the quaternion as ``(qw, qx, qy, qz)``.
    """
    _check_quaternion_order(quaternion_order)
    out = np.array(array, dtype=np.float64, copy=True)
    if quaternion_order == "xyzw":
        out[..., 3:7] = out[..., [6, 3, 4, 5]]
    return out


def to_user_order(array, quaternion_order="wxyz"):
    """Return a copy of internal (scalar-first) pose data in the user's order.

    The inverse of :func:`to_internal_order`.

    Parameters
    ----------
    array : ndarray of shape (..., 7)
        Poses with the quaternion as ``(qw, qx, qy, qz)``.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order wanted for the returned quaternion components.

    Returns
    -------
    array : ndarray of shape (..., 7)
    """
    _check_quaternion_order(quaternion_order)
    out = np.array(array, dtype=np.float64, copy=True)
    if quaternion_order == "xyzw":
        out[..., 3:7] = out[..., [4, 5, 6, 3]]
    return out


def as_float_array(obj, what):
    """Convert ``obj`` to a new float64 C-contiguous array or raise a clear error.

    Non-numeric values raise a ``ValueError`` (strings) or a ``TypeError``
    (objects that are not numbers at all, such as dicts), with numpy's reason.
    """
    if isinstance(obj, (str, bytes, dict)) or obj is None:
        raise TypeError(
            f"{what} must be array-like of numbers, got {type(obj).__name__}."
        )
    try:
        arr = np.asarray(obj)
    except ValueError as exc:  # ragged nesting
        raise ValueError(
            f"{what} is ragged or nested inconsistently: {exc}"
        ) from None
    if arr.dtype.kind in "biuf":
        return np.array(arr, dtype=np.float64, order="C", copy=True)
    if arr.dtype.kind in "USO":
        try:
            return np.array(arr, dtype=np.float64, order="C")
        except TypeError as exc:
            raise TypeError(f"{what} holds non-numeric values: {exc}") from None
        except ValueError as exc:
            reason = "is ragged or holds non-numeric values"
            raise ValueError(f"{what} {reason}: {exc}") from None
    if arr.dtype.kind == "c":
        raise ValueError(f"Complex data not supported: {what} has dtype {arr.dtype}.")
    raise TypeError(f"{what} must hold real numbers, got dtype {arr.dtype}.")


def check_quaternions(q, name):
    """Return ``q`` as a finite float64 array whose last axis has size 4.

    Parameters
    ----------
    q : array-like of shape (..., 4)
        Quaternions.
    name : str
        Name of the argument, used in error messages.

    Returns
    -------
    q : ndarray of shape (..., 4)
        A new float64 array.
    """
    arr = as_float_array(q, name)
    if arr.ndim == 0 or arr.shape[-1] != 4:
        raise ValueError(
            f"{name} must have quaternions (size 4) in its last axis, got shape "
            f"{arr.shape}."
        )
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} contains NaN or inf.")
    return arr


def unwrap_array_like(X, name="X"):
    """Return arrays wrapped in other containers (pandas, ``__array__``) as ndarrays.

    Lists, tuples and ndarrays are returned unchanged.

    Parameters
    ----------
    X : object
        The input.
    name : str, default="X"
        Name of the argument, used in error messages.

    Returns
    -------
    X : object

    Raises
    ------
    TypeError
        If ``X`` is a sparse matrix.
    """
    if issparse(X):
        raise TypeError(
            f"{name} is a sparse matrix; sparse input is not supported, "
            "trajectories must be dense arrays."
        )
    if not isinstance(X, (np.ndarray, list, tuple)) and hasattr(X, "__array__"):
        return np.asarray(X)
    return X


def _strip_end_padding(arr, what):
    """Remove trailing all-NaN rows and reject any remaining non-finite."""
    finite_rows = np.isfinite(arr).all(axis=1)
    nan_rows = np.isnan(arr).all(axis=1)
    # trailing padding: the longest suffix of all-NaN rows
    n = arr.shape[0]
    end = n
    while end > 0 and nan_rows[end - 1]:
        end -= 1
    if end == 0:
        raise ValueError(f"{what} is empty (no samples, or only NaN padding).")
    if not finite_rows[:end].all():
        bad = int(np.flatnonzero(~finite_rows[:end])[0])
        raise ValueError(
            f"{what} has NaN or inf at sample {bad} (only whole rows of NaN "
            "at the end are accepted, as padding)."
        )
    return np.ascontiguousarray(arr[:end])


def _check_magnitude(traj, layout, what, max_abs):
    """Refuse values above ``max_abs`` in the channels that distances square
    (all but the quaternion of a pose, which is normalised)."""
    values = traj[:, POSITION] if layout == "pose" else traj
    if max_abs is None or max(float(values.max()), -float(values.min())) <= max_abs:
        return
    i, c = np.argwhere(np.abs(values) > max_abs)[0]
    raise ValueError(
        f"{what} has the value {float(values[i, c])!r} at sample {int(i)}, "
        f"channel {int(c)}: absolute values above {max_abs:g} are "
        "refused, because the squared differences that distances sum along "
        "an alignment could overflow float64 (rescale the data, e.g. to "
        "metres)."
    )


def _finish(traj, layout, quaternion_order, what, max_abs=MAX_ABS_VALUE):
    """The internal form of ``traj``, an array the caller owns: modified in
    place (the quaternion reordered scalar first and normalised)."""
    _check_magnitude(traj, layout, what, max_abs)
    if layout == "pose":
        if quaternion_order == "xyzw":
            traj[:, QUATERNION] = traj[:, [6, 3, 4, 5]]
        traj = normalise_quaternions(traj, what)
    return np.ascontiguousarray(traj, dtype=np.float64)


def _all_finite(arrays):
    """Whether every value of every array is finite (no padding, no NaN),
    checked on one concatenation for short trajectories."""
    if max(a.shape[0] for a in arrays) > ROWS_PER_BLOCK:
        return all(np.isfinite(a).all() for a in arrays)
    rows = np.concatenate(arrays) if len(arrays) > 1 else arrays[0]
    return bool(np.isfinite(rows).all())


def _finish_set(arrays, layout, quaternion_order, max_abs):
    """:func:`_finish` of every array of a set at once, or None.

    The arrays (the caller's own copies, modified in place) are checked and
    normalised together, row by row with the same operations as one by one
    (norms and dot products are per row; signs are made continuous within
    each trajectory, never across two), which spares the numpy calls per
    trajectory. None when a trajectory has padding or a value the checks
    refuse, or is longer than one block of the quaternion normalisation:
    then each goes through :func:`_strip_end_padding` and :func:`_finish`,
    which strip the padding or raise the error that names it.
    """
    lengths = np.array([a.shape[0] for a in arrays])
    if lengths.max() > ROWS_PER_BLOCK:
        return None
    rows = np.concatenate(arrays) if len(arrays) > 1 else arrays[0]
    if not np.isfinite(rows).all():
        return None
    values = rows[:, POSITION] if layout == "pose" else rows
    if max_abs is not None and max(float(values.max()),
                                   -float(values.min())) > max_abs:
        return None
    if layout == "pose":
        q = rows[:, QUATERNION]
        if quaternion_order == "xyzw":
            q = q[:, [3, 0, 1, 2]]
        starts = np.concatenate(([0], np.cumsum(lengths)[:-1]))
        q = unit_continuous(q, starts, lengths)
        if q is None:
            return None
        for a, start in zip(arrays, starts):
            a[:, QUATERNION] = q[start:start + a.shape[0]]
    return arrays


def _screened_set(arrays, n_channels, layout, quaternion_order, max_abs,
                  weights):
    """``(trajectories, layout)`` of a set that needs no report, converted
    by the kernels of :mod:`skpih._kernels.screen`, or None.

    The arrays (the caller's own copies) are packed into one array, screened
    in one pass and, for poses, normalised in place in a second one; the
    trajectories returned are consecutive row blocks of that array. The
    result is, bit for bit, that of the numpy path (:func:`_finish_set`),
    which takes over (None) whenever there is something to report or to
    treat apart: padding, NaN or inf, a value above ``max_abs``, a layout
    that does not fit the channel count, a quaternion off unit under
    ``"auto"``, of zero norm or too small or large to square directly.
    """
    if layout == "auto":
        resolved = layout_by_count(n_channels)
    else:
        resolved = layout
        if LAYOUT_CHANNELS.get(layout, n_channels) != n_channels:
            return None
    pose = resolved == "pose"
    lengths = [a.shape[0] for a in arrays]
    if len(arrays) > 1 and max(lengths) > ROWS_PER_BLOCK:
        return None  # long trajectories: one at a time, not a packed copy
    rows = np.concatenate(arrays) if len(arrays) > 1 else arrays[0]
    outcome, _ = _screen.screen(
        rows, QUATERNION.start if pose else -1, quaternion_order == "xyzw",
        np.inf if max_abs is None else float(max_abs),
        QUATERNION_UNIT_TOL if pose and layout == "auto" and not weights
        else -1.0,
        *DIRECT_NORM_RANGE, QUATERNION_NORM_EPS,
    )
    if outcome != _screen.CLEAN:
        return None
    if not pose:
        return arrays, resolved
    if quaternion_order == "xyzw":
        rows[:, QUATERNION] = rows[:, [6, 3, 4, 5]]
    offsets = np.zeros(len(arrays) + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    _screen.unit_continuous(rows, offsets, QUATERNION.start, UNIT_TOLERANCE)
    return [rows[start:stop] for start, stop in zip(offsets[:-1], offsets[1:])], \
        resolved


def check_trajectories(
    X,
    *,
    layout="auto",
    quaternion_order="wxyz",
    name="X",
    min_trajectories=1,
    max_abs=MAX_ABS_VALUE,
    weights=False,
    check_axes=True,
):
    """Validate a set of trajectories and convert it to the internal form.

    Parameters
    ----------
    X : list of array-like of shape (n_samples_i, n_channels) or (n_samples_i,), \
            or array-like of shape (n_trajectories, n_samples, n_channels) or \
            (n_trajectories, n_samples)
        The trajectories. 3-D and 2-D arrays may be padded at the end of the
        time axis with NaN; a 2-D array is a set of univariate series.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout, see :func:`resolve_layout`: ``"auto"`` reads 7
        channels as a pose only if channels 3 to 6 are unit quaternions
        (within ``QUATERNION_UNIT_TOL``) at every sample of every
        trajectory.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of pose data: scalar first
        (default) or scalar last (scipy's order).
    name : str, default="X"
        Name of the argument, used in error messages.
    min_trajectories : int, default=1
        Minimum number of trajectories required.
    max_abs : float or None, default=MAX_ABS_VALUE
        Largest absolute value accepted in the channels distances square
        (positions, generic channels; not pose quaternions). ``None``
        accepts any finite value, for callers that compute no distance
        (such as writers of the data).
    weights : bool, default=False
        The data are RBF weights (one row per kernel), whose quaternion
        weights are not unit by nature: ``"auto"`` then reads 7 channels as
        a pose by their count alone, and no axis-order warning is given.
    check_axes : bool, default=True
        Warn (:class:`~skpih.exceptions.AxisOrderWarning`) about a 3-D
        array with fewer time steps than channels; ``False`` for callers
        that re-read data already checked.

    Returns
    -------
    trajectories : list of ndarray of shape (n_samples_i, n_channels)
        float64, C-contiguous, padding stripped; pose quaternions scalar
        first, unit norm and sign-continuous.
    layout : {"pose", "position", "generic"}
        The resolved channel layout.

    Raises
    ------
    ValueError
        If the set is empty, a trajectory is empty or has NaN/inf inside,
        channel counts differ, data are ragged, a quaternion has zero norm
        or a position (generic) value exceeds ``MAX_ABS_VALUE`` (1e100) in
        magnitude. The message names the trajectory index.
    TypeError
        If the data are not numeric.

    Warns
    -----
    LayoutWarning
        With ``layout="auto"``, 7 channels whose channels 3 to 6 are not unit
        quaternions at some sample (read as generic channels).
    AxisOrderWarning
        A 3-D array (or a list of equally shaped 2-D arrays) with fewer time
        steps than channels, unless read as poses: it may be in aeon's
        ``(n_cases, n_channels, n_timepoints)`` layout.

    Examples
    --------
    >>> import numpy as np
    >>> X = [np.zeros((4, 3)), np.ones((2, 3))]
    >>> trajectories, layout = check_trajectories(X)
    >>> [t.shape for t in trajectories], layout
    ([(4, 3), (2, 3)], 'position')
    >>> padded = np.array([[1.0, 2.0, np.nan], [1.0, 2.0, 3.0]])
    >>> [t.shape for t in check_trajectories(padded)[0]]
    [(2, 1), (3, 1)]
    """
    _check_quaternion_order(quaternion_order)
    if layout not in LAYOUTS:
        raise ValueError(f"layout must be one of {LAYOUTS}, got {layout!r}.")
    X = unwrap_array_like(X, name)
    if isinstance(X, (str, bytes, dict)) or X is None:
        raise TypeError(
            f"{name} must be a list of trajectories or an array, got "
            f"{type(X).__name__}."
        )
    if isinstance(X, np.ndarray) and X.dtype != object:
        if X.ndim == 2 and X.shape[1] == 0:
            raise ValueError(
                f"Found array with 0 feature(s) (shape={X.shape}) while a minimum "
                f"of 1 is required: {name} as a 2-D array is a set of univariate "
                "series, and these have no samples."
            )
        if X.ndim == 1:
            raise ValueError(
                f"{name} is a 1-D array: Reshape your data. A set of trajectories is "
                "a list of arrays, a 3-D array (n_trajectories, n_samples, "
                "n_channels) or a 2-D array (n_trajectories, n_samples); wrap a "
                "single univariate series as X[None, :]."
            )
        if X.ndim == 2:
            items = [row[:, None] for row in X]
        elif X.ndim == 3:
            items = list(X)
        else:
            raise ValueError(
                f"{name} as an array must be 2-D (n_trajectories, n_samples) "
                f"or 3-D (n_trajectories, n_samples, n_channels), got shape "
                f"{X.shape}."
            )
    else:
        try:
            items = list(X)
        except TypeError:
            raise TypeError(
                f"{name} must be a list of trajectories or an array, got "
                f"{type(X).__name__}."
            ) from None
    if len(items) < max(int(min_trajectories), 1):
        if not items:
            raise ValueError(f"{name} is empty: it holds no trajectory.")
        raise ValueError(
            f"{name} holds {len(items)} trajectories, at least "
            f"{min_trajectories} are required."
        )
    arrays = []
    # a list of scalars is one univariate series given flat: reject clearly
    for i, item in enumerate(items):
        what = f"{name}[{i}]"
        if np.isscalar(item) and not isinstance(item, (str, bytes)):
            raise ValueError(
                f"{what} is a number, not a trajectory: {name} must be a list "
                "of trajectories (Reshape your data: wrap a single trajectory in "
                "a list)."
            )
        arr = as_float_array(item, what)
        if arr.ndim == 1:
            arr = arr[:, None]
        elif arr.ndim != 2:
            raise ValueError(
                f"{what} must be 1-D or 2-D (n_samples, n_channels), got "
                f"shape {arr.shape}."
            )
        if arr.shape[1] == 0:
            raise ValueError(f"{what} has no channels (shape {arr.shape}).")
        if arr.shape[0] == 0:
            raise ValueError(f"{what} is empty (no samples).")
        arrays.append(arr)
    n_channels = arrays[0].shape[1]
    for i, arr in enumerate(arrays):
        if arr.shape[1] != n_channels:
            raise ValueError(
                f"{name}[{i}] has {arr.shape[1]} channels, but {name}[0] has "
                f"{n_channels}: all trajectories need the same channel count."
            )
    shapes = {arr.shape for arr in arrays}  # as given (before any stripping)
    screened = _screened_set(arrays, n_channels, layout, quaternion_order,
                             max_abs, weights)
    if screened is not None:
        out, resolved = screened
    else:
        if not _all_finite(arrays):
            arrays = [_strip_end_padding(arr, f"{name}[{i}]")
                      for i, arr in enumerate(arrays)]
        resolved = resolve_layout(n_channels, layout,
                                  None if weights else arrays, name)
        out = _finish_set(arrays, resolved, quaternion_order, max_abs)
        if out is None:
            out = [
                _finish(arr, resolved, quaternion_order, f"{name}[{i}]",
                        max_abs)
                for i, arr in enumerate(arrays)
            ]
    # valid data only (an error comes first): warn about aeon's axis order
    if resolved != "pose" and check_axes and not weights:
        if isinstance(X, np.ndarray) and X.ndim == 3:
            if X.shape[1] < X.shape[2]:
                check_axis_order(X.shape, name, True)
        elif len(shapes) == 1 and (shape := next(iter(shapes)))[0] < n_channels:
            check_axis_order((len(out),) + shape, name, False)
    return out, resolved


def check_trajectory(a, *, layout="auto", quaternion_order="wxyz", name="a",
                     copy=True, max_abs=MAX_ABS_VALUE, weights=False):
    """Validate one trajectory and convert it to the internal form.

    Parameters
    ----------
    a : array-like of shape (n_samples, n_channels) or (n_samples,)
        The trajectory; a 1-D array is a univariate series. Trailing rows of
        NaN are stripped as padding.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout, see :func:`resolve_layout`.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of pose data.
    name : str, default="a"
        Name of the argument, used in error messages.
    copy : bool, default=True
        If False and ``a`` is a C-contiguous float64 array, it is converted
        in place (quaternion reordered and normalised) and returned, saving a
        copy; for arrays the caller owns and does not need again.
    max_abs : float or None, default=MAX_ABS_VALUE
        As in :func:`check_trajectories`.
    weights : bool, default=False
        As in :func:`check_trajectories` (RBF weights: ``"auto"`` by the
        channel count alone).

    Returns
    -------
    trajectory : ndarray of shape (n_samples, n_channels)
    layout : {"pose", "position", "generic"}

    Examples
    --------
    >>> t, layout = check_trajectory([1.0, 2.0, 3.0])
    >>> t.shape, layout
    ((3, 1), 'generic')
    """
    _check_quaternion_order(quaternion_order)
    if (not copy and isinstance(a, np.ndarray) and a.dtype == np.float64
            and a.flags.c_contiguous and a.flags.writeable):
        arr = a
    else:
        arr = as_float_array(a, name)
    if arr.ndim == 0:
        raise ValueError(f"{name} must be a trajectory, got a scalar.")
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2:
        raise ValueError(
            f"{name} must be 1-D or 2-D (n_samples, n_channels), got shape "
            f"{arr.shape}."
        )
    if arr.shape[0] == 0:
        raise ValueError(f"{name} is empty (no samples).")
    if arr.shape[1] == 0:
        raise ValueError(f"{name} has no channels (shape {arr.shape}).")
    traj = _strip_end_padding(arr, name)
    resolved = resolve_named_layout(arr.shape[1], layout, None if weights else [traj],
                               name, single=True)
    return _finish(traj, resolved, quaternion_order, name, max_abs), resolved


def to_nan_padded(trajectories):
    """Stack trajectories into a 3-D array padded at the end with NaN.

    Parameters
    ----------
    trajectories : list of ndarray of shape (n_samples_i, n_channels)

    Returns
    -------
    X : ndarray of shape (n_trajectories, max_n_samples, n_channels)

    Examples
    --------
    >>> import numpy as np
    >>> to_nan_padded([np.zeros((1, 2)), np.ones((2, 2))])[0]
    array([[ 0.,  0.],
           [nan, nan]])
    """
    n_max = max(t.shape[0] for t in trajectories)
    d = trajectories[0].shape[1]
    out = np.full((len(trajectories), n_max, d), np.nan)
    for i, t in enumerate(trajectories):
        out[i, : t.shape[0]] = t
    return out
