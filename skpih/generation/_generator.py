"""StrategyGenerator: a correction for an error pose nobody demonstrated."""

import inspect
import warnings
from functools import lru_cache
from numbers import Integral, Real

import numpy as np
from sklearn.base import BaseEstimator, _fit_context, clone
from sklearn.cluster import KMeans
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
from sklearn.kernel_ridge import KernelRidge
from sklearn.metrics import silhouette_score
from sklearn.preprocessing import StandardScaler
from sklearn.utils import check_random_state
from sklearn.utils._param_validation import HasMethods, Interval, StrOptions
from sklearn.utils.validation import check_is_fitted
from threadpoolctl import threadpool_limits

from ..barycenters import dba
from ..quaternion import markley_mean
from ..rbf import rbf_decode, rbf_encode
from ._lwr import LocallyWeightedRegression
from ._poses import (
    check_pose,
    check_pose_set,
    check_task_params,
    error_pose_params,
    exp_map,
    log_map,
)

__all__ = ["StrategyGenerator"]

#: Silhouette score above which ``n_modes="auto"`` splits the corrections
#: into strategies, and the largest number of strategies it tries.
AUTO_MODE_SILHOUETTE = 0.3
AUTO_MAX_MODES = 4
#: Strategies whose mean paths are everywhere closer than this (m) are one.
MODE_SEPARATION = 0.005
#: Waypoints of the RBF-resampled corrections that DBA averages.
_DBA_WAYPOINTS = 150


def minimum_jerk(s):
    """The blend ``10 s^3 - 15 s^4 + 6 s^5`` from 0 (start) to 1 (goal)."""
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


@lru_cache(maxsize=16)
def _end_fixed_basis(n_kernels, n_waypoints):
    """RBF basis ``B`` at ``n_waypoints`` equidistant parameters, minus its
    linear interpolation between the end rows: ``B~(s) = B(s) - (1 - s) B(0)
    - s B(1)``, so that every path ``B~ @ w`` is 0 at both ends."""
    basis = rbf_decode(np.eye(n_kernels), n_waypoints=n_waypoints,
                       layout="generic")
    s = np.linspace(0.0, 1.0, n_waypoints)[:, None]
    fixed = basis - (1.0 - s) * basis[:1] - s * basis[-1:]
    fixed.flags.writeable = False
    return fixed


def _default_regressor(name, n_features, random_state):
    if name == "gp":
        kernel = (ConstantKernel(1.0, (1e-3, 1e3))
                  * RBF(np.ones(n_features), (1e-2, 1e3))
                  + WhiteKernel(0.1, (1e-6, 1e1)))
        return GaussianProcessRegressor(kernel, normalize_y=False,
                                        random_state=random_state)
    if name == "kernel_ridge":
        return KernelRidge(alpha=0.1, kernel="rbf", gamma=0.5 / n_features)
    return LocallyWeightedRegression()


def _predicts_std(regressor):
    try:
        return "return_std" in inspect.signature(regressor.predict).parameters
    except (TypeError, ValueError):  # pragma: no cover - builtins
        return False


class _ModeModel:
    """What one correction strategy (mode) learned (private container)."""

    def __init__(self, mean, scale, regressor, features, residuals,
                 n_corrections):
        self.mean = mean                  # (n_targets,) mean target
        self.scale = scale                # (n_targets,) target scale
        self.regressor = regressor        # fitted, or None: the mean
        self.features = features          # (n_groups, n_task_params), scaled
        self.residuals = residuals        # (n, n_kernels, 6), about the mean
        self.n_corrections = n_corrections
        if len(features) > 1:
            d = np.linalg.norm(features[:, None] - features[None], axis=2)
            np.fill_diagonal(d, np.inf)
            self.typical_distance = max(float(np.median(d.min(axis=1))), 1e-12)
        else:
            self.typical_distance = 1.0


class StrategyGenerator(BaseEstimator):
    """Generate the correction for an error pose from demonstrated corrections.

    Statistical generalisation of movement primitives over task parameters
    (Ude et al., 2010; Kramberger et al., 2017): every correction is encoded
    as the weights of normalised Gaussian RBF kernels
    (:func:`skpih.rbf.rbf_encode`), the weights are regressed on the error
    pose (or other task parameters), and a new correction is decoded from
    the predicted weights. See :ref:`generation` for the model and when not
    to trust it.

    Representation. A pose trajectory becomes 6 channels over its normalised
    time ``s`` in [0, 1]: the position ``p`` and the rotation vector
    ``v = log(q * conj(q_ref))`` about ``q_ref``, the Markley mean of the
    corrections' end orientations (orientations are never averaged by their
    components). With ``x0``, ``x1`` the start and the end of a correction
    and ``d = x0 - x1``, its path is

        x(s) = x1 + (1 - b(s)) d + P(s) d + r(s),

    ``b`` the minimum-jerk blend, ``P(s) d`` a learned linear part (one
    profile for the position channels and one for the orientation channels,
    shared by all corrections, least squares: how the offset is typically
    taken out over time) and ``r`` the residual. The regression target of a
    correction is the RBF weights of ``r`` (and the log of its duration); a
    generated path is decoded from predicted weights and its residual is
    made zero at both ends, so that it starts exactly at the given error
    pose and ends exactly at the goal. If the corrections depend linearly on
    the error offset through a common profile, the generated path is exact
    up to the RBF encoding.

    Strategies. Operators correct one error in several ways (lift the peg,
    slide it, ...); the average of two ways is close to neither. The
    residual weights are clustered into ``n_modes`` strategies (k-means);
    each strategy gets its own regression, and a new error pose gets the
    strategy most used by the corrections of its ``n_neighbors`` nearest
    error types.

    Parameters
    ----------
    regressor : {"gp", "kernel_ridge", "lwr"} or regressor, default="gp"
        Regression of the (scaled) weights on the standardised task
        parameters, one per strategy. ``"gp"``: scikit-learn's
        :class:`~sklearn.gaussian_process.GaussianProcessRegressor` with the
        kernel ``ConstantKernel * RBF (one length scale per task parameter)
        + WhiteKernel``, hyperparameters fitted by maximum marginal
        likelihood; ``"kernel_ridge"``:
        :class:`~sklearn.kernel_ridge.KernelRidge` with an RBF kernel
        (``alpha=0.1``, ``gamma=0.5 / n_task_params``); ``"lwr"``:
        :class:`~skpih.generation.LocallyWeightedRegression`. Any
        multi-output scikit-learn regressor is accepted (cloned per
        strategy).
    average : {"dba", "mean"}, default="dba"
        How the corrections of one error type (and strategy) are summarised
        before the regression, when ``y`` is given: ``"dba"`` their DTW
        barycenter (:func:`skpih.barycenters.dba` of the corrections
        resampled to 150 waypoints), encoded like a correction; ``"mean"``
        the mean of their weights. Without ``y`` every correction is its own
        sample.
    n_modes : "auto" or int, default="auto"
        Number of strategies. ``"auto"``: k-means with 2 to 4 clusters on
        the positional residual weights; the largest number whose
        silhouette score reaches 0.3 and whose mean paths are at least 5 mm
        apart (each pair, somewhere along the path) is used, else 1 (one
        regression for all corrections).
    n_neighbors : int, default=3
        Number of nearest error types (nearest corrections, without ``y``)
        whose corrections vote for the strategy of a new error pose.
    n_kernels : int, default=25
        Number of RBF kernels per channel (the paper's 25).
    sampling_rate : float, default=100.0
        Sampling rate of the training corrections (Hz), which sets their
        durations.
    random_state : int, RandomState instance or None, default=None
        Seed of the k-means initialisation and of the default Gaussian
        process.

    Attributes
    ----------
    goal_pose_ : ndarray of shape (7,)
        Default goal: the mean end position of the corrections and the
        Markley mean of their end orientations (``q_ref``).
    profiles_ : ndarray of shape (2, n_kernels)
        RBF weights of the learned linear parts ``P(s)`` of the position
        and the orientation channels.
    n_modes_ : int
        Number of strategies found.
    modes_ : ndarray of shape (n_trajectories,)
        Strategy of each training correction.
    n_task_params_ : int
        Number of task parameters.
    task_params_given_ : bool
        Whether :meth:`fit` was given ``task_params`` (then
        :meth:`generate` needs them too); otherwise they are the error pose.
    scaler_ : sklearn.preprocessing.StandardScaler
        Standardisation of the task parameters.
    mode_models_ : list
        What each strategy learned: mean and scale of its targets, its
        fitted regressor (None with a single error type: the mean), the
        task parameters of its error types.

    See Also
    --------
    skpih.generation.evaluate_leave_type_out : how well it generalises.

    Notes
    -----
    The uncertainty returned with ``return_std=True`` is, for a regressor
    with ``predict(..., return_std=True)`` (the Gaussian process), its
    predictive standard deviation of the weights, propagated to the
    positions of the path: per waypoint, the norm of the standard
    deviations of x, y and z (metres). For the other regressors it is a
    distance-to-data measure: the spread of the error types' residual paths
    of the strategy (root mean square distance of their positions from the
    mean, per waypoint) times ``d / d_typ``, with ``d`` the distance of the
    new task parameters to the nearest error type of the strategy and
    ``d_typ`` the median distance between neighbouring error types
    (standardised units): 0 at a demonstrated error pose, growing linearly
    away from the data. Both are 0 at the two fixed ends.

    Examples
    --------
    >>> from skpih.datasets import load_peg_in_hole
    >>> from skpih.generation import StrategyGenerator
    >>> db = load_peg_in_hole()
    >>> known = db.target != "x+10_y0_rx0_ry0_rz0"
    >>> X = [x for x, k in zip(db.data, known) if k]
    >>> gen = StrategyGenerator(random_state=0).fit(X, db.target[known])
    >>> start = [x for x, k in zip(db.data, known) if not k][0][0]  # its error pose
    >>> trajectory, times, std = gen.generate(start, return_std=True)
    >>> trajectory.shape, times.shape, std.shape
    ((150, 7), (150,), (150,))
    >>> bool(abs(trajectory[0] - start).max() < 1e-9)
    True
    >>> bool(abs(trajectory[-1, :3] - gen.goal_pose_[:3]).max() < 1e-9)
    True
    """

    _parameter_constraints = {
        "regressor": [StrOptions({"gp", "kernel_ridge", "lwr"}),
                      HasMethods(["fit", "predict"])],
        "average": [StrOptions({"dba", "mean"})],
        "n_modes": [StrOptions({"auto"}), Interval(Integral, 1, None, closed="left")],
        "n_neighbors": [Interval(Integral, 1, None, closed="left")],
        "n_kernels": [Interval(Integral, 2, None, closed="left")],
        "sampling_rate": [Interval(Real, 0, None, closed="neither")],
        "random_state": ["random_state"],
    }

    def __init__(self, *, regressor="gp", average="dba", n_modes="auto",
                 n_neighbors=3, n_kernels=25, sampling_rate=100.0,
                 random_state=None):
        self.regressor = regressor
        self.average = average
        self.n_modes = n_modes
        self.n_neighbors = n_neighbors
        self.n_kernels = n_kernels
        self.sampling_rate = sampling_rate
        self.random_state = random_state

    # ------------------------------------------------------------------ fit
    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y=None, task_params=None):
        """Learn the strategies from demonstrated corrections.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, 7), or array-like of \
                shape (n_trajectories, n_samples, 7)
            Correction trajectories ``(x, y, z, qw, qx, qy, qz)`` sampled at
            ``sampling_rate``, each from its error pose to the goal; a 3-D
            array may be padded at the end with NaN.
        y : array-like of shape (n_trajectories,), default=None
            Error type of each correction (at least two distinct types).
            Corrections of one type are summarised together (``average``)
            and vote together for the strategy of a new pose.
        task_params : array-like of shape (n_trajectories, n_task_params), \
                default=None
            Task parameters of each correction. ``None``: the error pose,
            the start of the correction relative to its end (position
            difference, 3, and the rotation vector of the start orientation
            relative to the end orientation, 3).

        Returns
        -------
        self : StrategyGenerator
            The fitted generator.

        Raises
        ------
        ValueError
            If a trajectory is not a pose trajectory (shape, NaN, non-unit
            quaternions), ``y`` or ``task_params`` do not match ``X`` or are
            not finite, or there are fewer than two error types (fewer than
            two corrections without ``y``).
        """
        # small matrices: one BLAS thread is fastest (and shares the machine)
        with threadpool_limits(limits=1, user_api="blas"):
            return self._fit(X, y, task_params)

    def _fit(self, X, y, task_params):
        trajectories = check_pose_set(X, "X")
        n = len(trajectories)
        if y is None:
            if n < 2:
                raise ValueError(
                    f"X holds {n} correction; at least two are needed to "
                    "generalise.")
            groups = np.arange(n)
        else:
            y = np.asarray(y)
            if y.ndim != 1 or y.shape[0] != n:
                raise ValueError(
                    f"y must be 1-D with one label per trajectory of X ({n}), "
                    f"got shape {y.shape}.")
            labels, groups = np.unique(y, return_inverse=True)
            if len(labels) < 2:
                raise ValueError(
                    f"y holds {len(labels)} distinct error type; at least two "
                    "are needed to generalise to a new error pose.")
        ends = np.array([t[-1] for t in trajectories])
        if task_params is None:
            params = error_pose_params(np.array([t[0] for t in trajectories]),
                                       ends)
        else:
            params = check_task_params(task_params, n, "task_params")
        rng = check_random_state(self.random_state)

        # inputs valid: learn
        q_ref = markley_mean(ends[:, 3:])
        self.goal_pose_ = np.concatenate([ends[:, :3].mean(axis=0), q_ref])
        self.task_params_given_ = task_params is not None
        self.n_task_params_ = params.shape[1]
        self.scaler_ = StandardScaler().fit(params)
        features = self.scaler_.transform(params)

        weights, deltas = zip(*(self._encode(t, q_ref) for t in trajectories))
        weights, deltas = np.array(weights), np.array(deltas)
        self.profiles_ = self._fit_profiles(weights, deltas)
        residuals = weights - self._profile_weights(deltas)
        log_durations = np.log(np.array(
            [(len(t) - 1) / self.sampling_rate for t in trajectories]))

        self.modes_ = self._find_modes(residuals, features, rng)
        self.n_modes_ = int(self.modes_.max()) + 1
        self._fit_votes(features, groups)

        resampled = None
        if self.average == "dba" and y is not None:
            resampled = [rbf_decode(rbf_encode(t, self.n_kernels),
                                    n_waypoints=_DBA_WAYPOINTS)
                         for t in trajectories]
        self.mode_models_ = []
        for mode in range(self.n_modes_):
            members = np.flatnonzero(self.modes_ == mode)
            self.mode_models_.append(self._fit_mode(
                members, groups, features, residuals, log_durations,
                resampled, q_ref, rng))
        return self

    def _encode(self, trajectory, q_ref):
        """RBF weights ``(n_kernels, 6)`` of the residual of one trajectory
        about its minimum-jerk blend, and its offset ``d = x0 - x1``."""
        x = np.hstack([trajectory[:, :3], log_map(trajectory[:, 3:], q_ref)])
        s = np.linspace(0.0, 1.0, len(x))
        delta = x[0] - x[-1]
        residual = x - x[-1] - (1.0 - minimum_jerk(s))[:, None] * delta
        return rbf_encode(residual, self.n_kernels, layout="generic"), delta

    @staticmethod
    def _fit_profiles(weights, deltas):
        """Least-squares profiles: ``weights[i, k, c] ~ C[k, c] +
        profile[g(c), k] * deltas[i, c]`` with ``g`` the channel group."""
        w = weights - weights.mean(axis=0)
        d = deltas - deltas.mean(axis=0)
        profiles = np.zeros((2, weights.shape[1]))
        for g, channels in enumerate((slice(0, 3), slice(3, 6))):
            dg = d[:, channels]
            denom = float((dg**2).sum())
            if denom > 1e-300:
                profiles[g] = np.einsum("ic,ikc->k", dg, w[:, :, channels]) / denom
        return profiles

    def _profile_weights(self, deltas):
        """Weights ``(n, n_kernels, 6)`` of the linear parts ``P(s) d``."""
        deltas = np.atleast_2d(deltas)
        out = np.empty((len(deltas), self.profiles_.shape[1], 6))
        out[:, :, :3] = self.profiles_[0][None, :, None] * deltas[:, None, :3]
        out[:, :, 3:] = self.profiles_[1][None, :, None] * deltas[:, None, 3:]
        return out

    def _find_modes(self, residuals, features, rng):
        """Strategy of each correction: k-means on the positional residual
        weights less their least-squares affine fit on the task parameters
        (what the task parameters explain linearly is no strategy)."""
        n = len(residuals)
        if self.n_modes == 1 or n < 3:
            return np.zeros(n, dtype=int)
        z = residuals[:, :, :3].reshape(n, -1)
        design = np.hstack([np.ones((n, 1)), features])
        z = z - design @ np.linalg.lstsq(design, z, rcond=None)[0]
        scale = z.std()
        if scale == 0:
            return np.zeros(n, dtype=int)
        z = z / scale
        if self.n_modes != "auto":
            k = min(int(self.n_modes), n)
            return self._kmeans(z, k, rng)
        basis = _end_fixed_basis(self.n_kernels, _DBA_WAYPOINTS)
        chosen = np.zeros(n, dtype=int)
        for k in range(2, min(AUTO_MAX_MODES, n - 1) + 1):
            labels = self._kmeans(z, k, rng)
            if (len(np.unique(labels)) == k
                    and silhouette_score(z, labels) >= AUTO_MODE_SILHOUETTE
                    and self._separation(z * scale, labels, basis) >= MODE_SEPARATION):
                chosen = labels
        return chosen

    @staticmethod
    def _separation(residuals, labels, basis):
        """Smallest, over pairs of strategies, of the largest distance (m)
        between their mean positional residual paths."""
        n_kernels = basis.shape[1]
        means = [basis @ residuals[labels == j].mean(axis=0).reshape(n_kernels, 3)
                 for j in np.unique(labels)]
        return min(np.linalg.norm(a - b, axis=1).max()
                   for i, a in enumerate(means) for b in means[i + 1:])

    @staticmethod
    def _kmeans(z, k, rng):
        labels = KMeans(k, n_init=4, random_state=rng.randint(2**31)).fit_predict(z)
        # strategies numbered by decreasing size, then first occurrence
        sizes = np.bincount(labels, minlength=k)
        first = np.array([np.flatnonzero(labels == j)[0] if sizes[j] else len(z)
                          for j in range(k)])
        order = np.lexsort((first, -sizes))
        rank = np.empty(k, dtype=int)
        rank[order] = np.arange(k)
        return rank[labels]

    def _fit_votes(self, features, groups):
        n_groups = int(groups.max()) + 1
        self._vote_features = np.array(
            [features[groups == g].mean(axis=0) for g in range(n_groups)])
        counts = np.zeros((n_groups, self.n_modes_))
        np.add.at(counts, (groups, self.modes_), 1.0)
        self._vote_counts = counts

    def _fit_mode(self, members, groups, features, residuals, log_durations,
                  resampled, q_ref, rng):
        member_groups = groups[members]
        rows, feats = [], []
        for g in np.unique(member_groups):
            idx = members[member_groups == g]
            feats.append(features[idx].mean(axis=0))
            if resampled is not None and len(idx) > 1:
                prototype = dba([resampled[i] for i in idx])
                w, d = self._encode(prototype, q_ref)
                w = w - self._profile_weights(d)[0]
            else:
                w = residuals[idx].mean(axis=0)
            rows.append(np.concatenate([w.ravel(), [log_durations[idx].mean()]]))
        targets, feats = np.array(rows), np.array(feats)
        mean = targets.mean(axis=0)
        centred = targets - mean
        n_k = self.n_kernels
        channel = np.concatenate([np.tile(np.arange(6), n_k), [6]])
        group_of = np.where(channel < 3, 0, np.where(channel < 6, 1, 2))
        scale = np.ones_like(mean)
        for g in range(3):
            s = float(centred[:, group_of == g].std())
            if s > 0:
                scale[group_of == g] = s
        regressor = None
        if len(targets) >= 2:
            if isinstance(self.regressor, str):
                regressor = _default_regressor(self.regressor, feats.shape[1],
                                               rng.randint(2**31))
            else:
                regressor = clone(self.regressor)
            with warnings.catch_warnings():
                # few error types: hyperparameters at their bounds are expected
                warnings.simplefilter("ignore", ConvergenceWarning)
                regressor.fit(feats, centred / scale)
        if len(targets) >= 2:
            spread = targets[:, :-1].reshape(-1, n_k, 6) - mean[:-1].reshape(n_k, 6)
        else:  # one error type: the scatter of its corrections
            spread = residuals[members] - residuals[members].mean(axis=0)
        return _ModeModel(mean, scale, regressor, feats, spread, len(members))

    # ------------------------------------------------------------- generate
    def _mode_of(self, feature):
        d = np.linalg.norm(self._vote_features - feature, axis=1)
        nearest = np.argsort(d, kind="stable")[:self.n_neighbors]
        votes = self._vote_counts[nearest].sum(axis=0)
        total = self._vote_counts.sum(axis=0)
        # most votes; ties: the larger strategy, then the lower index
        return int(np.lexsort((np.arange(len(votes)), -total, -votes))[0])

    def generate(self, start_pose, goal_pose=None, *, task_params=None,
                 n_waypoints=150, return_std=False):
        """Generate the correction from an error pose to the goal.

        Parameters
        ----------
        start_pose : array-like of shape (7,)
            The error pose ``(x, y, z, qw, qx, qy, qz)`` the correction
            starts at.
        goal_pose : array-like of shape (7,), default=None
            The pose it ends at; ``None`` is ``goal_pose_``, the mean end
            pose of the training corrections.
        task_params : array-like of shape (n_task_params,), default=None
            Task parameters of the new correction; required if and only if
            :meth:`fit` was given task parameters (otherwise they are the
            error pose relative to the goal).
        n_waypoints : int, default=150
            Number of waypoints, equidistant in time.
        return_std : bool, default=False
            Also return the uncertainty of each waypoint (see Notes of the
            class).

        Returns
        -------
        trajectory : ndarray of shape (n_waypoints, 7)
            The poses: positions (metres) and unit quaternions (scalar
            first); the first is ``start_pose``, the last ``goal_pose``
            (exactly, to rounding; quaternions on the hemisphere of
            ``start_pose``'s).
        times : ndarray of shape (n_waypoints,)
            Time of each waypoint (seconds, from 0 to the regressed
            duration).
        std : ndarray of shape (n_waypoints,)
            Only with ``return_std=True``: positional uncertainty per
            waypoint (metres), 0 at both ends. ``std.max()`` summarises it.

        Raises
        ------
        ValueError
            If a pose or the task parameters are not valid (shape, NaN,
            non-unit quaternion), or ``task_params`` is given when the
            generator was fitted without them (or missing when it was
            fitted with them).
        """
        check_is_fitted(self)
        if (not isinstance(n_waypoints, Integral) or isinstance(n_waypoints, bool)
                or n_waypoints < 2):
            raise ValueError(f"n_waypoints must be an int >= 2, got {n_waypoints!r}.")
        start = check_pose(start_pose, "start_pose")
        goal = (self.goal_pose_ if goal_pose is None
                else check_pose(goal_pose, "goal_pose"))
        if self.task_params_given_:
            if task_params is None:
                raise ValueError(
                    "task_params is required: the generator was fitted with "
                    f"{self.n_task_params_} task parameters per correction.")
            params = check_task_params(task_params, 1, "task_params",
                                       self.n_task_params_)
        else:
            if task_params is not None:
                raise ValueError(
                    "task_params must be None: the generator was fitted on the "
                    "error poses (fit without task_params); give start_pose "
                    "(and goal_pose) only.")
            params = error_pose_params(start, goal)
        feature = self.scaler_.transform(params)
        model = self.mode_models_[self._mode_of(feature[0])]

        q_ref = self.goal_pose_[3:]
        x0 = np.concatenate([start[:3], log_map(start[3:], q_ref)])
        x1 = np.concatenate([goal[:3], log_map(goal[3:], q_ref)])
        delta = x0 - x1

        if model.regressor is None:
            predicted, predicted_std = np.zeros_like(model.mean), None
        elif return_std and _predicts_std(model.regressor):
            predicted, predicted_std = model.regressor.predict(feature, return_std=True)
            predicted = np.ravel(predicted)
            predicted_std = np.broadcast_to(np.ravel(predicted_std), predicted.shape)
        else:
            predicted = np.ravel(model.regressor.predict(feature))
            predicted_std = None
        target = model.mean + model.scale * predicted
        n_k = self.n_kernels
        w = target[:-1].reshape(n_k, 6) + self._profile_weights(delta)[0]
        basis = _end_fixed_basis(n_k, n_waypoints)
        s = np.linspace(0.0, 1.0, n_waypoints)
        # the blend is x0 at s = 0 and x1 at s = 1, the residual 0 at both
        x = x1 + (1.0 - minimum_jerk(s))[:, None] * delta + basis @ w
        quats = exp_map(x[:, 3:], q_ref)
        if quats[0] @ start[3:] < 0:
            quats = -quats
        trajectory = np.hstack([x[:, :3], quats])
        times = np.linspace(0.0, float(np.exp(target[-1])), n_waypoints)
        if not return_std:
            return trajectory, times
        return trajectory, times, self._std(model, feature[0], predicted_std, basis)

    def _std(self, model, feature, predicted_std, basis):
        n_k = self.n_kernels
        if model.regressor is not None and predicted_std is not None:
            sigma = (model.scale * predicted_std)[:-1].reshape(n_k, 6)[:, :3]
            return np.sqrt(((basis**2) @ (sigma**2)).sum(axis=1))
        paths = np.einsum("mk,gkc->gmc", basis, model.residuals[:, :, :3])
        spread = np.sqrt((paths**2).sum(axis=2).mean(axis=0))
        d = float(np.linalg.norm(model.features - feature, axis=1).min())
        return spread * d / model.typical_distance
