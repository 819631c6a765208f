"""Argument checks of the DTW-family distances (private).

Shared by :mod:`skpih.metrics.dtw` and :mod:`skpih.metrics._search`: each
validates its input once here, then calls :mod:`skpih._core.distances`.
"""

from numbers import Real

import numpy as np

from .._core.distances import metric_channels
from .._utils.params import METRICS, QUATERNION_ORDERS, needs_poses
from .._utils.validation import (
    as_float_array,
    check_trajectories,
    check_trajectory,
    resolve_layout,
)

_FLOAT64 = np.dtype(np.float64)
_NDARRAY = np.ndarray
_LARGE = 2**62  # int windows below it fit an int64 (any larger is clipped)


def plain_pair(a, b):
    """Whether ``a`` and ``b`` can go to the kernels as they are.

    2-D float64 arrays, C-contiguous, aligned and writeable
    (``flags.carray``): the one array type the kernels are compiled for.
    The validation passes such arrays on unchanged if they are non-empty,
    have the same channels and hold finite values within bounds, which the
    screening kernel checks (:func:`skpih._kernels.sweep.screened_pair_cost`).
    Anything else takes the validation. Written for speed: on short series
    it is a good part of the fast path's time.
    """
    return (type(a) is _NDARRAY and type(b) is _NDARRAY
            and a.dtype is _FLOAT64 and b.dtype is _FLOAT64
            and a.ndim == 2 and b.ndim == 2 and a.flags.carray
            and b.flags.carray)


def plain_window(window):
    """``window`` as the int the screening kernel takes (``-1``: None), or
    None if it is not None or an int in ``[0, 2**62)``."""
    if window is None:
        return -1
    if type(window) is int and 0 <= window < _LARGE:
        return window
    return None


def check_bool(value, name):
    """``value`` as a bool; a TypeError naming ``name`` for anything else."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be a bool, got {type(value).__name__}.")
    return bool(value)


def check_metric(metric):
    if not isinstance(metric, str) or metric not in METRICS:
        raise ValueError(f"metric must be one of {METRICS}, got {metric!r}.")
    return metric


def check_orientation_weight(orientation_weight):
    if isinstance(orientation_weight, (bool, np.bool_)) or not isinstance(
            orientation_weight, Real):
        raise TypeError(
            "orientation_weight must be a real number, got "
            f"{type(orientation_weight).__name__}.")
    w = float(orientation_weight)
    if not np.isfinite(w) or w < 0:
        raise ValueError(
            f"orientation_weight must be finite and >= 0, got {w}.")
    return w


def check_same_channels(a, b, name_a, name_b):
    if a.shape[1] != b.shape[1]:
        raise ValueError(
            f"{name_a} has {a.shape[1]} channels but {name_b} has "
            f"{b.shape[1]}: both need the same channel count.")


def validate_set(X, metric, layout, quaternion_order, name):
    """Validate a set for ``metric``.

    Returns the arrays the kernels see, the resolved layout and the channel
    count of the input.
    """
    if quaternion_order not in QUATERNION_ORDERS:
        raise ValueError(f"quaternion_order must be one of "
                         f"{QUATERNION_ORDERS}, got {quaternion_order!r}.")
    if metric == "dtw":
        # dependent DTW compares raw channels: no quaternion processing
        trajectories, _ = check_trajectories(X, layout="generic", name=name)
        resolved = resolve_layout(trajectories[0].shape[1], layout,
                                  trajectories, name)
    else:
        trajectories, resolved = check_trajectories(
            X, layout=layout, quaternion_order=quaternion_order, name=name)
    n_channels = trajectories[0].shape[1]
    if metric == "qdtw" and resolved != "pose":
        raise needs_poses("metric='qdtw'", resolved,
                          f"{name} (of {n_channels} channels)")
    return (metric_channels(trajectories, metric, resolved), resolved,
            n_channels)


def _as_pose(x, quaternion_order, name):
    """``x`` validated, as a pose if it has 7 channels: a pose-only distance
    reads them as a pose (quaternions normalised) whatever their norms."""
    arr = as_float_array(x, name)
    layout = "pose" if arr.ndim == 2 and arr.shape[1] == 7 else "auto"
    return check_trajectory(arr, layout=layout, quaternion_order=quaternion_order,
                            name=name)


def pose_pair(a, b, quaternion_order):
    a, la = _as_pose(a, quaternion_order, "a")
    b, lb = _as_pose(b, quaternion_order, "b")
    for arr, lay, name in ((a, la, "a"), (b, lb, "b")):
        if lay != "pose":
            raise ValueError(
                f"qdtw needs pose trajectories (7 channels: x, y, z and a "
                f"unit quaternion), but {name} has {arr.shape[1]} channels.")
    return a, b


def generic_pair(a, b):
    a, _ = check_trajectory(a, layout="generic", name="a")
    b, _ = check_trajectory(b, layout="generic", name="b")
    check_same_channels(a, b, "a", "b")
    return a, b
