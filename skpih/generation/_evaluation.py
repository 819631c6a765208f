"""Leave-one-error-type-out evaluation of correction generators."""

import inspect
import time
from numbers import Real

import numpy as np
import pandas as pd
from sklearn.base import BaseEstimator, _fit_context, clone
from sklearn.linear_model import LinearRegression
from sklearn.preprocessing import StandardScaler
from sklearn.utils import Bunch
from sklearn.utils._param_validation import Interval, StrOptions
from sklearn.utils.validation import check_is_fitted

from ..barycenters import dba, mean_trajectory
from ..datasets import HOLE_POSITION, INSERTION_DEPTH, load_peg_in_hole
from ..metrics import cdist_dtw
from ..quaternion import angle, markley_mean
from ..rbf import rbf_decode, rbf_encode
from ._generator import StrategyGenerator
from ._poses import (
    check_pose,
    check_pose_set,
    check_pose_trajectory,
    error_pose_params,
    exp_map,
    log_map,
)

__all__ = [
    "PrototypeGenerator",
    "check_insertion",
    "default_generators",
    "evaluate_leave_type_out",
    "summarize_leave_type_out",
]

#: Radial clearance of the hole (m): the peg tip may be below the surface
#: only within this distance of the hole axis.
CLEARANCE = 0.003
#: Depth (m) the tip may press below the surface (contact, hand tremor)
#: without counting as entering it.
SURFACE_TOLERANCE = 0.001


def peg_tip(trajectory, peg_length):
    """Peg-tip positions ``flange + R(q) @ (0, 0, peg_length)``, ``(n, 3)``."""
    w, x, y, z = np.moveaxis(trajectory[:, 3:], -1, 0)
    axis = np.stack([2.0 * (x * z + w * y), 2.0 * (y * z - w * x),
                     1.0 - 2.0 * (x**2 + y**2)], axis=-1)
    return trajectory[:, :3] + peg_length * axis


def check_insertion(trajectory, peg_length, *, hole_position=HOLE_POSITION,
                    insertion_depth=INSERTION_DEPTH, clearance=CLEARANCE,
                    tolerance=SURFACE_TOLERANCE):
    """Geometric success check of a peg-in-hole path.

    The peg is rigid along the flange z axis: its tip is
    ``flange + R(q) @ (0, 0, peg_length)`` (the geometry of
    :mod:`skpih.datasets`' simulator). The hole's surface is the plane
    ``z = hole_position[2]``, the hole a cylinder about the vertical axis
    through ``hole_position`` whose tip clearance is ``clearance``. The path
    passes if, at every waypoint, the tip is not more than ``tolerance``
    below the surface while more than ``clearance`` from the hole axis (it
    never enters the surface beside the hole), and the last waypoint is
    inserted: within ``clearance`` of the axis and at least
    ``insertion_depth - tolerance`` below the entrance.

    Parameters
    ----------
    trajectory : array-like of shape (n_waypoints, 7)
        Flange poses ``(x, y, z, qw, qx, qy, qz)``, metres.
    peg_length : float
        Flange-to-tip distance (m, > 0).
    hole_position : array-like of shape (3,), default=HOLE_POSITION
        Centre of the hole entrance (m).
    insertion_depth : float, default=INSERTION_DEPTH
        Depth of the tip below the entrance when inserted (m).
    clearance : float, default=0.003
        Largest distance of the tip from the hole axis below the surface (m).
    tolerance : float, default=0.001
        Depth below the surface that counts as contact, not penetration (m).

    Returns
    -------
    result : sklearn.utils.Bunch
        ``passed`` (bool), ``penetration`` (largest depth of the tip below
        the surface outside the clearance, m; 0 if none), ``inserted``
        (bool), ``final_offset`` (distance of the last tip from the axis, m)
        and ``final_depth`` (its depth below the entrance, m).

    Notes
    -----
    The waypoints are checked, not the segments between them; with 150
    waypoints over a correction of about 10 cm they are about a millimetre
    apart.

    Examples
    --------
    >>> from skpih.datasets import load_peg_in_hole
    >>> db = load_peg_in_hole()
    >>> check_insertion(db.data[0], db.preset.peg_length).passed
    True
    """
    trajectory = check_pose_trajectory(trajectory, "trajectory")
    for name, value in (("peg_length", peg_length), ("clearance", clearance),
                        ("tolerance", tolerance),
                        ("insertion_depth", insertion_depth)):
        if (not isinstance(value, Real) or isinstance(value, bool)
                or not np.isfinite(value) or value < 0
                or (name == "peg_length" and value == 0)):
            raise ValueError(f"{name} must be a finite number >= 0 (> 0 for "
                             f"peg_length), got {value!r}.")
    hole = np.asarray(hole_position, dtype=float)
    if hole.shape != (3,) or not np.isfinite(hole).all():
        raise ValueError(f"hole_position must be 3 finite numbers, got {hole_position!r}.")
    tip = peg_tip(trajectory, float(peg_length))
    radial = np.linalg.norm(tip[:, :2] - hole[:2], axis=1)
    depth = hole[2] - tip[:, 2]
    outside = radial > clearance
    penetration = float(max(0.0, depth[outside].max())) if outside.any() else 0.0
    inserted = bool(radial[-1] <= clearance
                    and depth[-1] >= insertion_depth - tolerance)
    return Bunch(passed=bool(penetration <= tolerance and inserted),
                 penetration=penetration, inserted=inserted,
                 final_offset=float(radial[-1]), final_depth=float(depth[-1]))


class PrototypeGenerator(BaseEstimator):
    """Baseline: the nearest known error type's average, moved to the new pose.

    At :meth:`fit` every error type is summarised by its DBA average
    (:func:`skpih.barycenters.dba`) or arithmetic mean
    (:func:`skpih.barycenters.mean_trajectory`), 150 waypoints. A new error
    pose takes the average of the type whose mean error pose (start relative
    to end, standardised) is nearest, moved so that it starts at the new
    pose: ``shift="blend"`` moves it by the start offset fading linearly
    into the end offset (so it also ends at the goal; orientations likewise
    in the tangent space), ``shift="translate"`` translates the whole path
    by the start offset (its end is then off the goal by as much).

    Parameters
    ----------
    average : {"dba", "mean"}, default="dba"
        The average of a type.
    shift : {"blend", "translate"}, default="blend"
        How the average is moved to the new start.
    sampling_rate : float, default=100.0
        Sampling rate of the corrections (Hz); the duration of a generated
        path is the median duration of the type's corrections.

    Attributes
    ----------
    prototypes_ : list of ndarray of shape (150, 7)
        The average of each type, in the order of ``classes_``.
    classes_ : ndarray
        The error types.
    goal_pose_ : ndarray of shape (7,)
        Mean end pose of the corrections (the default goal).

    Examples
    --------
    >>> from skpih.datasets import load_peg_in_hole
    >>> from skpih.generation import PrototypeGenerator
    >>> db = load_peg_in_hole()
    >>> base = PrototypeGenerator().fit(db.data[10:], db.target[10:])
    >>> trajectory, times = base.generate(db.data[0][0])
    >>> trajectory.shape
    (150, 7)
    """

    _parameter_constraints = {
        "average": [StrOptions({"dba", "mean"})],
        "shift": [StrOptions({"blend", "translate"})],
        "sampling_rate": [Interval(Real, 0, None, closed="neither")],
    }

    def __init__(self, *, average="dba", shift="blend", sampling_rate=100.0):
        self.average = average
        self.shift = shift
        self.sampling_rate = sampling_rate

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y):
        """Average the corrections of every error type.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, 7)
            Correction trajectories.
        y : array-like of shape (n_trajectories,)
            Their error types.

        Returns
        -------
        self : PrototypeGenerator
            The fitted baseline.
        """
        trajectories = check_pose_set(X, "X")
        y = np.asarray(y)
        if y.shape != (len(trajectories),):
            raise ValueError(f"y must hold one label per trajectory of X, got shape {y.shape}.")
        self.classes_ = np.unique(y)
        ends = np.array([t[-1] for t in trajectories])
        self.goal_pose_ = np.concatenate([ends[:, :3].mean(axis=0),
                                          markley_mean(ends[:, 3:])])
        params = error_pose_params(np.array([t[0] for t in trajectories]), ends)
        self._scaler = StandardScaler().fit(params)
        scaled = self._scaler.transform(params)
        self.prototypes_, self._features, self._durations = [], [], []
        for label in self.classes_:
            members = [t for t, lab in zip(trajectories, y) if lab == label]
            resampled = [rbf_decode(rbf_encode(t), n_waypoints=150) for t in members]
            if len(members) == 1:
                prototype = resampled[0]
            elif self.average == "dba":
                prototype = dba(resampled)
            else:
                prototype = mean_trajectory(resampled)
            self.prototypes_.append(prototype)
            self._features.append(scaled[y == label].mean(axis=0))
            self._durations.append(float(np.median(
                [(len(t) - 1) / self.sampling_rate for t in members])))
        self._features = np.array(self._features)
        return self

    def generate(self, start_pose, goal_pose=None, *, n_waypoints=150):
        """The nearest type's average, moved to start at ``start_pose``.

        Parameters
        ----------
        start_pose : array-like of shape (7,)
            The new error pose.
        goal_pose : array-like of shape (7,), default=None
            The goal (``shift="blend"`` only); ``None`` is ``goal_pose_``.
        n_waypoints : int, default=150
            Number of waypoints (RBF-resampled from the 150 of the average).

        Returns
        -------
        trajectory : ndarray of shape (n_waypoints, 7)
            The moved average.
        times : ndarray of shape (n_waypoints,)
            Times (s), over the median duration of the type's corrections.
        """
        check_is_fitted(self)
        start = check_pose(start_pose, "start_pose")
        goal = self.goal_pose_ if goal_pose is None else check_pose(goal_pose, "goal_pose")
        feature = self._scaler.transform(error_pose_params(start, goal))[0]
        k = int(np.argmin(np.linalg.norm(self._features - feature, axis=1)))
        prototype = self.prototypes_[k]
        if n_waypoints != len(prototype):
            prototype = rbf_decode(rbf_encode(prototype), n_waypoints=n_waypoints)
        q_ref = self.goal_pose_[3:]
        x = np.hstack([prototype[:, :3], log_map(prototype[:, 3:], q_ref)])
        x0 = np.concatenate([start[:3], log_map(start[3:], q_ref)])
        x1 = np.concatenate([goal[:3], log_map(goal[3:], q_ref)])
        s = np.linspace(0.0, 1.0, n_waypoints)[:, None]
        if self.shift == "blend":
            x = x + (1.0 - s) * (x0 - x[0]) + s * (x1 - x[-1])
        else:
            x = x + (x0 - x[0])
        trajectory = np.hstack([x[:, :3], exp_map(x[:, 3:], q_ref)])
        times = np.linspace(0.0, self._durations[k], n_waypoints)
        return trajectory, times


def default_generators(random_state=0):
    """The generators :func:`evaluate_leave_type_out` compares by default.

    Parameters
    ----------
    random_state : int or None, default=0
        Seed of the two :class:`StrategyGenerator`.

    Returns
    -------
    generators : dict
        ``"prototype"``: :class:`PrototypeGenerator` (the nearest type's DBA
        average, blended to the new start and the goal); ``"linear"``:
        :class:`StrategyGenerator` with
        :class:`~sklearn.linear_model.LinearRegression` (the same
        representation, a linear regression); ``"default"``:
        :class:`StrategyGenerator` with its defaults.

    Examples
    --------
    >>> sorted(default_generators())
    ['default', 'linear', 'prototype']
    """
    return {
        "prototype": PrototypeGenerator(),
        "linear": StrategyGenerator(regressor=LinearRegression(),
                                    random_state=random_state),
        "default": StrategyGenerator(random_state=random_state),
    }


def _accepts(method, name):
    try:
        return name in inspect.signature(method).parameters
    except (TypeError, ValueError):  # pragma: no cover
        return False


def _mean_pose(poses):
    return np.concatenate([poses[:, :3].mean(axis=0), markley_mean(poses[:, 3:])])


def evaluate_leave_type_out(data=None, *, preset="paper", generators=None,
                            n_waypoints=150, n_kernels=25, peg_length=None,
                            clearance=CLEARANCE, tolerance=SURFACE_TOLERANCE):
    """Generate the correction of every error type from the other types.

    For each error type: every generator is fitted (a clone) on the
    corrections of the other types, generates the correction for the
    type's error pose (the mean start pose of its corrections: mean
    position, Markley mean orientation) with ``n_waypoints`` waypoints, and
    is compared with the type's real corrections, RBF-resampled to the same
    number of waypoints (``n_kernels`` kernels):

    * ``normalized_dtw``: the per-axis DTW (:func:`skpih.metrics.dtw_per_axis`)
      to the nearest real correction, divided by the median per-axis DTW
      between two real corrections of the type (below 1: as close as a
      second demonstration typically is); ``demonstration_dtw`` is the same
      for the real corrections themselves (median over them of the
      normalised DTW to the nearest other one), for reference;
    * end-point error: distance of the generated end from the mean end pose
      of the real corrections (mm, degrees);
    * the geometric check :func:`check_insertion` (tip never below the
      surface outside the clearance, path ends inserted).

    Parameters
    ----------
    data : sklearn.utils.Bunch, default=None
        A data set as returned by :func:`skpih.datasets.load_peg_in_hole`
        (``data``, ``target``; ``preset.peg_length`` unless ``peg_length``
        is given). ``None`` loads the embedded data of ``preset``.
    preset : {"paper", "adverse"}, default="paper"
        Preset of the embedded data when ``data`` is None (and the value of
        the ``preset`` column).
    generators : dict, default=None
        Name -> unfitted generator: an object with ``fit(X, y)`` and
        ``generate(start_pose, n_waypoints=...)`` returning ``(trajectory,
        times)`` (cloned for every type). ``None``:
        :func:`default_generators`.
    n_waypoints : int, default=150
        Waypoints of the generated and the resampled real corrections.
    n_kernels : int, default=25
        RBF kernels of the resampling of the real corrections.
    peg_length : float, default=None
        Flange-to-tip distance for the geometric check; ``None`` reads
        ``data.preset.peg_length``.
    clearance, tolerance : float
        Of the geometric check, see :func:`check_insertion` (3 mm, 1 mm).

    Returns
    -------
    results : pandas.DataFrame
        One row per held-out type and generator: ``preset``, ``held_out``,
        ``generator``, ``normalized_dtw``, ``dtw`` (m),
        ``within_type_dtw`` (m), ``demonstration_dtw``,
        ``end_position_error_mm``, ``end_orientation_error_deg``,
        ``penetration_mm``, ``final_offset_mm``, ``inserted``,
        ``geometric_ok``, ``duration_s`` (generated), ``real_duration_s``
        (median of the type), ``uncertainty_mm`` (largest positional
        standard deviation, for generators with ``return_std``, else NaN),
        ``fit_s`` and ``generate_ms``.

    See Also
    --------
    summarize_leave_type_out : one row per generator.

    Examples
    --------
    >>> from skpih.datasets import make_peg_in_hole
    >>> from skpih.generation import StrategyGenerator, evaluate_leave_type_out
    >>> db = make_peg_in_hole(n_corrections=3, random_state=0,
    ...                       error_types=["x-10_y+10_rx0_ry0_rz0", "x+10_y0_rx0_ry0_rz0",
    ...                                    "x0_y-10_rx0_ry0_rz0"])
    >>> results = evaluate_leave_type_out(
    ...     db, generators={"gp": StrategyGenerator(random_state=0)})
    >>> results.shape[0], bool(results["normalized_dtw"].gt(0).all())
    (3, True)
    """
    if data is None:
        data = load_peg_in_hole(preset=preset)
    if generators is None:
        generators = default_generators()
    if not isinstance(generators, dict) or not generators:
        raise ValueError("generators must be a non-empty dict name -> generator.")
    if peg_length is None:
        peg_length = data.preset.peg_length
    trajectories = check_pose_set(data.data, "data.data")
    target = np.asarray(data.target)
    if target.shape != (len(trajectories),):
        raise ValueError("data.target must hold one label per trajectory of data.data.")
    labels = list(dict.fromkeys(target.tolist()))
    if len(labels) < 3:
        raise ValueError(
            f"data holds {len(labels)} error types; leaving one out needs at "
            "least 3 (two to learn from).")
    sampling_rate = float(getattr(data, "sampling_rate", 100.0))
    resampled = [rbf_decode(rbf_encode(t, n_kernels), n_waypoints=n_waypoints)
                 for t in trajectories]
    rows = []
    for label in labels:
        held = target == label
        train = [t for t, h in zip(trajectories, held) if not h]
        real = [r for r, h in zip(resampled, held) if h]
        real_raw = [t for t, h in zip(trajectories, held) if h]
        start = _mean_pose(np.array([t[0] for t in real_raw]))
        end = _mean_pose(np.array([t[-1] for t in real_raw]))
        within = cdist_dtw(real, metric="dtw_per_axis")
        pairs = within[np.triu_indices(len(real), 1)]
        scale = float(np.median(pairs)) if pairs.size else np.nan
        if len(real) > 1:
            np.fill_diagonal(within, np.inf)
            demonstration = float(np.median(within.min(axis=1))) / scale
        else:
            demonstration = np.nan
        real_duration = float(np.median([(len(t) - 1) / sampling_rate for t in real_raw]))
        for name, generator in generators.items():
            model = clone(generator)
            t0 = time.perf_counter()
            model.fit(train, target[~held])
            fit_s = time.perf_counter() - t0
            t0 = time.perf_counter()
            out = model.generate(start, n_waypoints=n_waypoints)
            generate_ms = 1e3 * (time.perf_counter() - t0)
            trajectory, times = out[0], out[1]
            uncertainty = np.nan
            if _accepts(model.generate, "return_std"):
                std = model.generate(start, n_waypoints=n_waypoints, return_std=True)[2]
                uncertainty = 1e3 * float(np.max(std))
            d = cdist_dtw([trajectory], real, metric="dtw_per_axis")[0]
            check = check_insertion(trajectory, peg_length, clearance=clearance,
                                    tolerance=tolerance)
            rows.append(dict(  # noqa: C408
                preset=getattr(getattr(data, "preset", None), "name", preset),
                held_out=label, generator=name,
                normalized_dtw=float(d.min()) / scale, dtw=float(d.min()),
                within_type_dtw=scale, demonstration_dtw=demonstration,
                end_position_error_mm=1e3 * float(np.linalg.norm(trajectory[-1, :3] - end[:3])),
                end_orientation_error_deg=float(np.degrees(angle(trajectory[-1, 3:], end[3:]))),
                penetration_mm=1e3 * check.penetration,
                final_offset_mm=1e3 * check.final_offset,
                inserted=check.inserted, geometric_ok=check.passed,
                duration_s=float(times[-1]), real_duration_s=real_duration,
                uncertainty_mm=uncertainty, fit_s=fit_s, generate_ms=generate_ms,
            ))
    return pd.DataFrame(rows)


def summarize_leave_type_out(results):
    """One row per preset and generator of :func:`evaluate_leave_type_out`.

    Parameters
    ----------
    results : pandas.DataFrame
        Rows of :func:`evaluate_leave_type_out` (of one or several presets).

    Returns
    -------
    summary : pandas.DataFrame
        Per ``preset`` and ``generator`` (in order of appearance):
        ``n_types``, ``median_normalized_dtw``, ``max_normalized_dtw``,
        ``median_end_position_error_mm``, ``median_end_orientation_error_deg``,
        ``geometric_ok_rate`` (share of held-out types whose path passes the
        geometric check), ``median_uncertainty_mm``, ``median_fit_s``,
        ``median_generate_ms``.

    Examples
    --------
    >>> import pandas as pd
    >>> rows = pd.DataFrame(dict(
    ...     preset="paper", generator="g", held_out=["a", "b"],
    ...     normalized_dtw=[0.2, 0.4], end_position_error_mm=[0.1, 0.3],
    ...     end_orientation_error_deg=[0.1, 0.1], geometric_ok=[True, False],
    ...     uncertainty_mm=[1.0, 2.0], fit_s=[0.1, 0.1], generate_ms=[1.0, 1.0]))
    >>> summarize_leave_type_out(rows)[["median_normalized_dtw", "geometric_ok_rate"]]
       median_normalized_dtw  geometric_ok_rate
    0                    0.3                0.5
    """
    required = {"preset", "generator", "held_out", "normalized_dtw",
                "end_position_error_mm", "end_orientation_error_deg",
                "geometric_ok", "uncertainty_mm", "fit_s", "generate_ms"}
    missing = required - set(results.columns)
    if missing:
        raise ValueError(f"results lacks the columns {sorted(missing)}; pass the "
                         "output of evaluate_leave_type_out.")
    grouped = results.groupby(["preset", "generator"], sort=False)
    summary = grouped.agg(
        n_types=("held_out", "nunique"),
        median_normalized_dtw=("normalized_dtw", "median"),
        max_normalized_dtw=("normalized_dtw", "max"),
        median_end_position_error_mm=("end_position_error_mm", "median"),
        median_end_orientation_error_deg=("end_orientation_error_deg", "median"),
        geometric_ok_rate=("geometric_ok", "mean"),
        median_uncertainty_mm=("uncertainty_mm", "median"),
        median_fit_s=("fit_s", "median"),
        median_generate_ms=("generate_ms", "median"),
    )
    return summary.reset_index()
