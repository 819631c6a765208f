"""The one input converter of skpih.

Every public function and estimator passes its trajectory input through
:func:`check_trajectories` (a set) or :func:`check_trajectory` (a single
trajectory). They accept the data model of the package and return its
internal form:

* a list of float64, C-contiguous arrays of shape ``(n_samples_i, n_channels)``
  with the NaN end padding stripped;
* for poses (7 channels), the quaternion stored scalar first
  ``(qw, qx, qy, qz)`` in channels 3 to 6, of unit length and with signs
  made continuous along the trajectory (the dot product of consecutive
  quaternions is non-negative).

What bad input gets:

* a string (numeric or not), a dict, None, or an array of strings or
  objects: a ``TypeError``; complex numbers: a ``ValueError``;
* an empty set or trajectory, NaN or inf inside a trajectory, differing
  channel counts: a ``ValueError`` naming the trajectory (and sample);
* magnitudes out of range: a ``ValueError``. Values that distances square
  (positions, generic channels) must not exceed :data:`MAX_ABS_VALUE`
  (1e100), where sums of squared differences could overflow float64, and a
  trajectory whose non-zero values are all below :data:`MIN_ABS_VALUE`
  (1e-100), whose squared differences would underflow, is refused too;
* poses: a zero or non-finite quaternion is a ``ValueError`` naming the
  trajectory and the sample. ``layout="pose"`` normalises quaternions of any
  other norm; a set read as poses by ``layout="auto"`` (channels 3 to 6 unit
  quaternions, within :data:`~skpih._utils.params.QUATERNION_UNIT_TOL`, at
  most samples) must have unit quaternions at every sample, and so must the
  queries of a model fitted that way (``unit_quaternions=True``);
* implausible positions of poses (beyond :data:`WORKSPACE_RADIUS` metres
  from the origin, the likely trace of millimetres read as metres): a
  :class:`~skpih.exceptions.UnitWarning`.

Layout resolution (``layout="auto"``): 3 channels are a position; 7
channels are a pose when channels 3 to 6 are unit quaternions at most of
their samples, otherwise generic channels, with a
:class:`~skpih.exceptions.LayoutWarning`; any other count is generic. A
3-D array (or a list of equally shaped 2-D arrays) with fewer time steps
than channels, unless it reads as poses, raises an
:class:`~skpih.exceptions.AxisOrderWarning`: it may be in aeon's
``(n_cases, n_channels, n_timepoints)`` layout.
"""

import numpy as np
from scipy.sparse import issparse

from ..exceptions import LayoutWarning, UnitWarning
from .layouts import (
    LAYOUT_CHANNELS,
    POSITION,
    QUATERNION,
    check_axis_order,
    layout_by_count,
)
from .params import LAYOUTS, QUATERNION_ORDERS, QUATERNION_UNIT_TOL
from .quaternions import normalise_quaternions, quaternion_norms
from .warn import warn

__all__ = [
    "MAX_ABS_VALUE",
    "MIN_ABS_VALUE",
    "WORKSPACE_RADIUS",
    "as_float_array",
    "check_fitted_input",
    "check_quaternions",
    "check_trajectories",
    "check_trajectory",
    "resolve_layout",
    "to_internal_order",
    "to_nan_padded",
    "to_user_order",
    "unwrap_array_like",
]

#: Largest absolute value accepted in a position or generic channel: the
#: squared differences that the distances sum along an alignment stay far
#: from float64's overflow (about 1.8e308) for any size of data that fits
#: in memory. Quaternion channels are exempt: they are normalised.
MAX_ABS_VALUE = 1e100
#: A trajectory whose non-zero values (positions, generic channels) are all
#: smaller than this is refused: their squared differences (below 1e-200)
#: would underflow float64 in the distances, which would then be zero.
MIN_ABS_VALUE = 1e-100
#: Positions of a pose farther than this from the origin (metres) are
#: beyond any robot's workspace: a :class:`~skpih.exceptions.UnitWarning`
#: says they are likely not in metres.
WORKSPACE_RADIUS = 10.0


def _check_quaternion_order(quaternion_order):
    if quaternion_order not in QUATERNION_ORDERS:
        raise ValueError(
            f"quaternion_order must be one of {QUATERNION_ORDERS}, got "
            f"{quaternion_order!r}.")


def _reordered(array, quaternion_order, order):
    _check_quaternion_order(quaternion_order)
    out = np.array(array, dtype=np.float64, copy=True)
    if quaternion_order == "xyzw":
        out[..., 3:7] = out[..., order]
    return out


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
    return _reordered(array, quaternion_order, [6, 3, 4, 5])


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
    return _reordered(array, quaternion_order, [4, 5, 6, 3])


def as_float_array(obj, what):
    """Convert ``obj`` to a new float64 C-contiguous array or raise a clear error.

    Numbers (bool, int, float) are converted; strings (numeric or not) and
    objects that are not numbers are refused with a ``TypeError``, complex
    numbers and a ragged nesting with a ``ValueError``, as scikit-learn's
    ``check_array`` refuses them.
    """
    if isinstance(obj, (str, bytes, dict)) or obj is None:
        raise TypeError(
            f"{what} must be array-like of numbers, got {type(obj).__name__}.")
    try:
        arr = np.asarray(obj)
    except ValueError as exc:  # ragged nesting
        raise ValueError(
            f"{what} is ragged or nested inconsistently: {exc}") from None
    if arr.dtype.kind == "O":
        if any(isinstance(v, (str, bytes)) for v in arr.ravel()):
            raise TypeError(
                f"{what} holds strings; skpih takes arrays of numbers: convert "
                "them first, e.g. with numpy.asarray(x, dtype=float).")
        try:
            return np.array(arr, dtype=np.float64, order="C")
        except (TypeError, ValueError) as exc:
            raise TypeError(f"{what} holds values that are not real numbers: "
                            f"{exc}") from None
    if arr.dtype.kind in "US":
        raise TypeError(
            f"{what} holds strings (dtype {arr.dtype}); skpih takes arrays "
            "of numbers: convert them first, e.g. with "
            "numpy.asarray(x, dtype=float).")
    if arr.dtype.kind == "c":  # scikit-learn's check_array: a ValueError
        raise ValueError(f"Complex data not supported: {what} has dtype "
                         f"{arr.dtype}.")
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{what} must hold real numbers, got dtype "
                        f"{arr.dtype}.")
    return np.array(arr, dtype=np.float64, order="C", copy=True)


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
            f"{name} must have quaternions (size 4) in its last axis, got "
            f"shape {arr.shape}.")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} contains NaN or inf.")
    return arr


def unwrap_array_like(X, name="X"):
    """Return arrays wrapped in other containers (pandas, ``__array__``) as
    ndarrays; lists, tuples and ndarrays unchanged. A ``TypeError`` for a
    sparse matrix."""
    if issparse(X):
        raise TypeError(
            f"{name} is a sparse matrix; sparse input is not supported, "
            "trajectories must be dense arrays.")
    if not isinstance(X, (np.ndarray, list, tuple)) and hasattr(X, "__array__"):
        return np.asarray(X)
    return X


def _strip_end_padding(arr, what):
    """Remove trailing all-NaN rows and reject any remaining non-finite."""
    finite = np.isfinite(arr).all(axis=1)
    if finite.all():
        return arr
    padding = np.isnan(arr).all(axis=1)
    end = arr.shape[0]
    while end > 0 and padding[end - 1]:
        end -= 1
    if end == 0:
        raise ValueError(f"{what} is empty (no samples, or only NaN padding).")
    if not finite[:end].all():
        bad = int(np.flatnonzero(~finite[:end])[0])
        raise ValueError(
            f"{what} has NaN or inf at sample {bad} (only whole rows of NaN "
            "at the end are accepted, as padding).")
    return np.ascontiguousarray(arr[:end])


def _check_magnitude(traj, layout, what, max_abs):
    """Refuse values above ``max_abs``, and a trajectory whose non-zero
    values are all below :data:`MIN_ABS_VALUE`, in the channels that
    distances square (all but the quaternion of a pose)."""
    if max_abs is None:
        return
    values = traj[:, POSITION] if layout == "pose" else traj
    largest = float(np.abs(values).max())
    if largest > max_abs:
        i, c = np.argwhere(np.abs(values) > max_abs)[0]
        raise ValueError(
            f"{what} has the value {float(values[i, c])!r} at sample {int(i)}, "
            f"channel {int(c)}: absolute values above {max_abs:g} are "
            "refused, because the squared differences that distances sum "
            "along an alignment could overflow float64 (rescale the data, "
            "e.g. to metres).")
    if 0.0 < largest < MIN_ABS_VALUE:
        raise ValueError(
            f"{what} has no value of magnitude {MIN_ABS_VALUE:g} or more "
            f"(the largest is {largest!r}): below it the squared differences "
            "that distances sum underflow float64, and every distance would "
            "be 0 (rescale the data, e.g. to metres).")


def _label(name, i, single):
    """How messages name trajectory ``i`` of ``name`` (or ``name`` itself,
    a single trajectory)."""
    return name if single else f"{name}[{i}]"


def _check_unit(trajectories, name, what, single=False):
    """A ValueError naming the first sample of ``trajectories`` (poses, in
    either quaternion order: norms do not depend on it) whose quaternion is
    not unit, ``what`` saying why they must be."""
    for i, traj in enumerate(trajectories):
        norms = quaternion_norms(traj[:, QUATERNION])
        bad = np.flatnonzero(~(np.abs(norms - 1.0) <= QUATERNION_UNIT_TOL))
        if bad.size:
            j = int(bad[0])
            raise ValueError(
                f"{_label(name, i, single)} has a quaternion of norm {norms[j]:.6g} at sample "
                f"{j} (channels 3 to 6), where a unit quaternion "
                f"(|norm - 1| <= {QUATERNION_UNIT_TOL:g}) is needed: {what}. "
                "Fix or drop that sample, or pass layout='pose' to normalise "
                "every quaternion.")


def resolve_layout(n_channels, layout="auto", trajectories=None, name="X"):
    """The layout of ``trajectories`` (finite arrays, padding stripped) of
    ``n_channels`` channels: see :func:`check_trajectories`; without
    trajectories (RBF weights, say), 7 channels are a pose by their count.

    Examples
    --------
    >>> resolve_layout(7), resolve_layout(7, layout="generic")
    ('pose', 'generic')
    """
    return _resolve(trajectories, n_channels, layout, name,
                    weights=trajectories is None)


def _resolve(arrays, n_channels, layout, name, weights, single=False):
    """The layout of validated arrays; for ``"auto"`` with 7 channels, a
    pose if channels 3 to 6 are unit quaternions at half the samples or
    more (and then at every sample), else generic with a warning."""
    if layout not in LAYOUTS:
        raise ValueError(f"layout must be one of {LAYOUTS}, got {layout!r}.")
    if layout != "auto":
        expected = LAYOUT_CHANNELS.get(layout)
        if expected is not None and n_channels != expected:
            raise ValueError(
                f"layout={layout!r} needs {expected} channels, {name} has "
                f"{n_channels}.")
        return layout
    resolved = layout_by_count(n_channels)
    if resolved != "pose" or weights:
        return resolved
    norms = quaternion_norms(np.concatenate([a[:, QUATERNION]
                                             for a in arrays]))
    unit = np.abs(norms - 1.0) <= QUATERNION_UNIT_TOL
    if unit.all():
        return "pose"
    if unit.mean() >= 0.5:
        _check_unit(arrays, name, (
            f"the other samples of {name} are unit quaternions there, so "
            f"layout='auto' reads {name} as poses"), single)
    k = int(np.flatnonzero(~unit)[0])
    lengths = np.cumsum([a.shape[0] for a in arrays])
    i = int(np.searchsorted(lengths, k, side="right"))
    j = k - (int(lengths[i - 1]) if i else 0)
    warn(f"{_label(name, i, single)} has a quaternion of norm {norms[k]:.6g} at sample {j} "
         "(channels 3 to 6), and most samples have none of unit norm: "
         "layout='auto' reads 7 channels as a pose only when channels 3 to 6 "
         f"are unit quaternions, so {name} is read as 7 generic channels. "
         "Pass layout='pose' to read poses (their quaternions are then "
         "normalised), or layout='generic' to read generic channels without "
         "this warning.", LayoutWarning)
    return "generic"


def _finish(traj, layout, quaternion_order, what, max_abs):
    """The internal form of ``traj``, an array the caller owns: modified in
    place (the quaternion reordered scalar first and normalised)."""
    _check_magnitude(traj, layout, what, max_abs)
    if layout == "pose":
        if quaternion_order == "xyzw":
            traj[:, QUATERNION] = traj[:, [6, 3, 4, 5]]
        traj = normalise_quaternions(traj, what)
    return np.ascontiguousarray(traj, dtype=np.float64)


def _warn_workspace(trajectories, name, single=False):
    """A UnitWarning for the first pose trajectory with positions beyond
    :data:`WORKSPACE_RADIUS` of the origin."""
    for i, traj in enumerate(trajectories):
        reach = np.linalg.norm(traj[:, POSITION], axis=1)
        if reach.max() > WORKSPACE_RADIUS:
            j = int(np.argmax(reach))
            warn(f"{_label(name, i, single)} has a position {reach[j]:.4g} m from the origin "
                 f"at sample {j}: pose positions are in metres, and no "
                 f"robot's workspace reaches beyond {WORKSPACE_RADIUS:g} m. If "
                 "they are millimetres, divide them by 1000 (the readers of "
                 "skpih.datasets take position_unit='mm').", UnitWarning)
            return


def _items(X, name):
    """The trajectories of a set, as given (before conversion)."""
    X = unwrap_array_like(X, name)
    if isinstance(X, (str, bytes, dict)) or X is None:
        raise TypeError(
            f"{name} must be a list of trajectories or an array, got "
            f"{type(X).__name__}.")
    if isinstance(X, np.ndarray) and X.dtype != object:
        if X.dtype.kind in "US":
            raise TypeError(
                f"{name} holds strings (dtype {X.dtype}); skpih takes arrays "
                "of numbers: convert them first, e.g. with "
                "numpy.asarray(X, dtype=float).")
        if X.ndim == 2 and X.shape[1] == 0:
            raise ValueError(
                f"Found array with 0 feature(s) (shape={X.shape}) while a "
                f"minimum of 1 is required: {name} as a 2-D array is a set of "
                "univariate series, and these have no samples.")
        if X.ndim == 1:
            raise ValueError(
                f"{name} is a 1-D array: Reshape your data. A set of "
                "trajectories is a list of arrays, a 3-D array "
                "(n_trajectories, n_samples, n_channels) or a 2-D array "
                "(n_trajectories, n_samples); wrap a single univariate series "
                "as X[None, :].")
        if X.ndim == 2:
            return X, [row[:, None] for row in X]
        if X.ndim == 3:
            return X, list(X)
        raise ValueError(
            f"{name} as an array must be 2-D (n_trajectories, n_samples) or "
            f"3-D (n_trajectories, n_samples, n_channels), got shape "
            f"{X.shape}.")
    try:
        return X, list(X)
    except TypeError:
        raise TypeError(
            f"{name} must be a list of trajectories or an array, got "
            f"{type(X).__name__}.") from None


def _as_trajectory(item, what):
    """One trajectory as a new 2-D float64 array (1-D: one channel)."""
    if np.isscalar(item) and not isinstance(item, (str, bytes)):
        raise ValueError(
            f"{what} is a number, not a trajectory: a set must be a list of "
            "trajectories (Reshape your data: wrap a single trajectory in a "
            "list).")
    arr = as_float_array(item, what)
    if arr.ndim == 1:
        arr = arr[:, None]
    elif arr.ndim != 2:
        raise ValueError(f"{what} must be 1-D or 2-D (n_samples, n_channels), "
                         f"got shape {arr.shape}.")
    if arr.shape[1] == 0:
        raise ValueError(f"{what} has no channels (shape {arr.shape}).")
    if arr.shape[0] == 0:
        raise ValueError(f"{what} is empty (no samples).")
    return arr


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
    unit_quaternions=False,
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
        Channel layout: ``"auto"`` reads 7 channels as a pose when channels
        3 to 6 are unit quaternions (within ``QUATERNION_UNIT_TOL``) at most
        samples, and then needs them unit at every sample; ``"pose"``
        normalises quaternions of any non-zero norm.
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
        accepts any finite value (and any small one), for callers that
        compute no distance (such as writers of the data).
    weights : bool, default=False
        The data are RBF weights (one row per kernel), whose quaternion
        weights are not unit by nature: ``"auto"`` then reads 7 channels as
        a pose by their count alone; no axis-order or workspace warning.
    check_axes : bool, default=True
        Warn (:class:`~skpih.exceptions.AxisOrderWarning`) about a 3-D
        array with fewer time steps than channels; ``False`` for callers
        that re-read data already checked.
    unit_quaternions : bool, default=False
        With ``layout="pose"``: the quaternions must be unit at every sample
        (a ``ValueError`` names the first that is not) instead of being
        normalised. For the queries of a model that ``layout="auto"`` read
        as poses.

    Returns
    -------
    trajectories : list of ndarray of shape (n_samples_i, n_channels)
        float64, C-contiguous, padding stripped; pose quaternions scalar
        first, unit norm and sign-continuous.
    layout : {"pose", "position", "generic"}
        The resolved channel layout.

    Raises
    ------
    TypeError
        If the data are not numbers (strings, objects).
    ValueError
        If the set is empty, a trajectory is empty or has NaN/inf inside,
        channel counts differ, data are ragged or complex, a quaternion has
        zero norm
        (or is not unit where it must be), or magnitudes are out of range.
        The message names the trajectory index.

    Warns
    -----
    LayoutWarning
        With ``layout="auto"``, 7 channels whose channels 3 to 6 are not unit
        quaternions at most samples (read as generic channels).
    AxisOrderWarning
        A 3-D array (or a list of equally shaped 2-D arrays) with fewer time
        steps than channels, unless read as poses: it may be in aeon's
        ``(n_cases, n_channels, n_timepoints)`` layout.
    UnitWarning
        Poses with positions beyond :data:`WORKSPACE_RADIUS` (10 m) of the
        origin: likely not in metres.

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
    X, items = _items(X, name)
    if len(items) < max(int(min_trajectories), 1):
        if not items:
            raise ValueError(f"{name} is empty: it holds no trajectory.")
        raise ValueError(
            f"{name} holds {len(items)} trajectories, at least "
            f"{min_trajectories} are required.")
    arrays = [_as_trajectory(item, f"{name}[{i}]")
              for i, item in enumerate(items)]
    n_channels = arrays[0].shape[1]
    for i, arr in enumerate(arrays):
        if arr.shape[1] != n_channels:
            raise ValueError(
                f"{name}[{i}] has {arr.shape[1]} channels, but {name}[0] has "
                f"{n_channels}: all trajectories need the same channel count.")
    shapes = {arr.shape for arr in arrays}  # as given (before any stripping)
    arrays = [_strip_end_padding(arr, f"{name}[{i}]")
              for i, arr in enumerate(arrays)]
    resolved = _resolve(arrays, n_channels, layout, name, weights)
    if resolved == "pose" and unit_quaternions:
        _check_unit(arrays, name, "the model reads its input as poses")
    out = [_finish(arr, resolved, quaternion_order, f"{name}[{i}]", max_abs)
           for i, arr in enumerate(arrays)]
    if resolved == "pose" and not weights and max_abs is not None:
        _warn_workspace(out, name)
    # valid data only (an error comes first): warn about aeon's axis order
    if resolved != "pose" and check_axes and not weights:
        if isinstance(X, np.ndarray) and X.ndim == 3:
            if X.shape[1] < X.shape[2]:
                check_axis_order(X.shape, name, True)
        elif len(shapes) == 1 and (shape := next(iter(shapes)))[0] < n_channels:
            check_axis_order((len(out),) + shape, name, False)
    return out, resolved


def check_fitted_input(estimator, X):
    """The queries ``X`` of a fitted ``estimator`` (its ``layout``,
    ``quaternion_order``, ``layout_``, ``n_channels_in_`` and, after a fit on
    a table, ``n_features_in_``), read in the layout of fit.

    A channel count other than fit's is a ValueError that says what the
    estimator was fitted on (and, through
    :func:`~skpih._utils.layouts.single_trajectory_hint`, how to pass one
    bare trajectory), also where the fitted layout itself refuses the count
    (``X`` then read as generic channels): "layout='position' needs 3
    channels" would not say it.

    Returns
    -------
    trajectories : list of ndarray
        As :func:`check_trajectories`.
    """
    from .layouts import check_table_width, single_trajectory_hint

    X = unwrap_array_like(X)
    check_table_width(estimator, X)
    layout, n = estimator.layout_, estimator.n_channels_in_

    def mismatch(trajectories):
        return ValueError(
            f"X has {trajectories[0].shape[1]} channels, but "
            f"{type(estimator).__name__} was fitted on trajectories with {n} "
            "channels." + single_trajectory_hint(X, trajectories, n))

    try:
        trajectories, _ = check_trajectories(
            X, layout=layout, quaternion_order=estimator.quaternion_order,
            unit_quaternions=estimator.layout == "auto")
    except ValueError as error:
        if LAYOUT_CHANNELS.get(layout) is None:
            raise
        try:  # the channel count, on this error path only
            generic, _ = check_trajectories(X, layout="generic", max_abs=None,
                                            check_axes=False)
        except (TypeError, ValueError):
            raise error from None
        if generic[0].shape[1] != n:
            raise mismatch(generic) from None
        raise
    if trajectories[0].shape[1] != n:
        raise mismatch(trajectories)
    return trajectories


def check_trajectory(a, *, layout="auto", quaternion_order="wxyz", name="a",
                     max_abs=MAX_ABS_VALUE, weights=False):
    """Validate one trajectory and convert it to the internal form.

    Parameters
    ----------
    a : array-like of shape (n_samples, n_channels) or (n_samples,)
        The trajectory; a 1-D array is a univariate series. Trailing rows of
        NaN are stripped as padding.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout, as in :func:`check_trajectories`.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components of pose data.
    name : str, default="a"
        Name of the argument, used in error messages.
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
    if isinstance(a, (str, bytes, dict)) or a is None:
        raise TypeError(f"{name} must be array-like of numbers, got "
                        f"{type(a).__name__}.")
    arr = as_float_array(a, name)
    if arr.ndim == 0:
        raise ValueError(f"{name} must be a trajectory, got a scalar.")
    arr = _as_trajectory(arr, name)
    traj = _strip_end_padding(arr, name)
    resolved = _resolve([traj], traj.shape[1], layout, name, weights,
                        single=True)
    out = _finish(traj, resolved, quaternion_order, name, max_abs)
    if resolved == "pose" and not weights and max_abs is not None:
        _warn_workspace([out], name, single=True)
    return out, resolved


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
