"""Pose input checks and the tangent-space maps of the generator (private).

Poses are ``(x, y, z, qw, qx, qy, qz)``: a position in metres and a unit
quaternion, scalar first. Orientations are handled in the tangent space of
a reference rotation ``q_ref``: ``v = log(q * conj(q_ref))``, the rotation
vector (radians, base frame) that takes ``q_ref`` to ``q``, and back by
``q = exp(v) * q_ref``. Both maps are sign invariant (``q`` and ``-q`` give
the same ``v``).
"""

import numpy as np

from ..quaternion import conjugate, make_continuous, multiply

#: Largest accepted deviation of a quaternion's norm from 1.
UNIT_TOL = 1e-3


def _as_float(value, name):
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of numbers.") from None
    return array


def _check_unit(quaternions, name, where=""):
    norms = np.linalg.norm(quaternions, axis=-1)
    bad = np.flatnonzero(np.abs(norms - 1.0) > UNIT_TOL)
    if bad.size:
        raise ValueError(
            f"{name}{where} holds a quaternion of norm {norms.flat[bad[0]]:.6g} "
            f"at sample {int(bad[0])}; columns 3 to 6 must be unit quaternions "
            f"(qw, qx, qy, qz), |norm - 1| <= {UNIT_TOL:g}."
        )
    return quaternions / norms[..., None]


def check_pose_set(X, name="X"):
    """The trajectories of ``X`` as a list of ``(n_i, 7)`` float arrays.

    Accepts a list of ``(n_i, 7)`` array-likes or a 3-D array
    ``(n_trajectories, n_samples, 7)`` padded at the end with NaN. Trailing
    all-NaN rows are stripped; every other value must be finite. The
    quaternions are normalised and made sign-continuous along each
    trajectory.
    """
    if isinstance(X, np.ndarray) and X.dtype != object:
        if X.ndim != 3:
            raise ValueError(
                f"{name} must be a list of (n_samples, 7) pose trajectories "
                f"or a 3-D array (n_trajectories, n_samples, 7), got an array "
                f"of shape {X.shape}."
            )
        items = list(X)
    elif isinstance(X, (list, tuple)):
        items = list(X)
    else:
        raise ValueError(
            f"{name} must be a list of (n_samples, 7) pose trajectories or a "
            f"3-D array, got {type(X).__name__}."
        )
    if not items:
        raise ValueError(f"{name} holds no trajectory.")
    out = []
    for i, item in enumerate(items):
        out.append(check_pose_trajectory(item, f"{name}[{i}]"))
    return out


def check_pose_trajectory(trajectory, name):
    """One ``(n, 7)`` pose trajectory, padding stripped, quaternions unit and
    sign-continuous."""
    traj = _as_float(trajectory, name)
    if traj.ndim != 2 or traj.shape[1] != 7:
        raise ValueError(
            f"{name} must have shape (n_samples, 7) (x, y, z, qw, qx, qy, qz), "
            f"got shape {traj.shape}."
        )
    finite_rows = ~np.isnan(traj).all(axis=1)
    n = int(np.flatnonzero(finite_rows)[-1]) + 1 if finite_rows.any() else 0
    traj = traj[:n]
    if n < 2:
        raise ValueError(f"{name} must hold at least 2 samples, got {n}.")
    if not np.isfinite(traj).all():
        row = int(np.flatnonzero(~np.isfinite(traj).all(axis=1))[0])
        raise ValueError(
            f"{name} holds NaN or inf at sample {row} (only trailing rows of "
            "NaN are read as padding)."
        )
    quats = _check_unit(traj[:, 3:], name)
    return np.ascontiguousarray(
        np.hstack([traj[:, :3], make_continuous(quats)]))


def check_pose(pose, name):
    """One pose ``(7,)``: finite, its quaternion unit (then normalised)."""
    pose = _as_float(pose, name)
    if pose.shape != (7,):
        raise ValueError(
            f"{name} must be one pose of shape (7,) (x, y, z, qw, qx, qy, qz), "
            f"got shape {pose.shape}."
        )
    if not np.isfinite(pose).all():
        raise ValueError(f"{name} must be finite, got {pose.tolist()}.")
    quat = _check_unit(pose[None, 3:], name)[0]
    return np.concatenate([pose[:3], quat])


def check_task_params(task_params, n_rows, name="task_params", n_columns=None):
    """A finite 2-D array ``(n_rows, n_columns)`` of task parameters."""
    params = _as_float(task_params, name)
    if params.ndim == 1 and n_rows == 1:
        params = params[None]
    if params.ndim != 2:
        raise ValueError(
            f"{name} must be a 2-D array (n_trajectories, n_task_params), got "
            f"shape {params.shape}."
        )
    if params.shape[0] != n_rows:
        raise ValueError(
            f"{name} has {params.shape[0]} rows for {n_rows} trajectories; give "
            "one row of task parameters per trajectory."
        )
    if n_columns is not None and params.shape[1] != n_columns:
        raise ValueError(
            f"{name} has {params.shape[1]} columns, but the generator was "
            f"fitted with {n_columns} task parameters."
        )
    if params.shape[1] == 0:
        raise ValueError(f"{name} has no column.")
    if not np.isfinite(params).all():
        raise ValueError(f"{name} must be finite (no NaN or inf).")
    return params


def log_map(q, q_ref):
    """Rotation vectors ``log(q * conj(q_ref))`` of shape ``q.shape[:-1] + (3,)``."""
    rel = multiply(q, conjugate(q_ref))
    rel = np.where(rel[..., :1] < 0.0, -rel, rel)
    vec = rel[..., 1:]
    sin_half = np.linalg.norm(vec, axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(sin_half, rel[..., :1])
    # angle / sin(angle / 2) -> 2 as the angle -> 0
    safe = np.where(sin_half > 1e-12, sin_half, 1.0)
    factor = np.where(sin_half > 1e-12, angle / safe, 2.0)
    return vec * factor


def exp_map(v, q_ref):
    """Unit quaternions ``exp(v) * q_ref`` for rotation vectors ``v``."""
    angle = np.linalg.norm(v, axis=-1, keepdims=True)
    safe = np.where(angle > 1e-12, angle, 1.0)
    factor = np.where(angle > 1e-12, np.sin(0.5 * angle) / safe, 0.5)
    q = np.concatenate([np.cos(0.5 * angle), v * factor], axis=-1)
    q = multiply(q, q_ref)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def error_pose_params(start, goal):
    """The default task parameters: ``start - goal`` position (3) and the
    rotation vector of ``q_start * conj(q_goal)`` (3)."""
    start = np.atleast_2d(start)
    goal = np.atleast_2d(goal)
    return np.hstack([start[:, :3] - goal[:, :3],
                      log_map(start[:, 3:], goal[:, 3:])])
