"""Transformers for sets of trajectories: RBF resampling, RBF weights, hemispheres.

All three follow scikit-learn's transformer API and accept every input of the
package's data model (a list of ``(n_samples_i, n_channels)`` arrays, a
NaN-end-padded 3-D array, or a 2-D array of univariate series). A 2-D input
``(n_trajectories, n_samples)`` gives a 2-D output, so they also fit
ordinary scikit-learn pipelines on tabular univariate series.
"""

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin, _fit_context
from sklearn.utils.validation import check_is_fitted

from ._core.quaternion import markley_mean, unit
from ._core.rbf import encode, resample
from ._params import CHANNELS, PARAMETRIZATION, POSITIVE_INT
from ._validation import (
    QUATERNION,
    check_quaternions,
    check_trajectories,
    to_user_order,
    unwrap_array_like,
)
from .quaternion import from_scipy_order, to_scipy_order

__all__ = ["RBFResampler", "RBFWeightEncoder", "QuaternionHemisphere"]


def _is_univariate_table(X):
    return isinstance(X, np.ndarray) and X.ndim == 2


class _TrajectoryTransformer(TransformerMixin, BaseEstimator):
    """Shared input handling: validation, channel count, fitted state."""

    _parameter_constraints = {
        **CHANNELS,
    }

    def _check_X(self, X, reset):
        """Validated internal trajectories and their layout.

        ``reset=True`` (fit) records ``n_channels_in_``, ``n_features_in_``
        and ``layout_``; otherwise the channel count is checked against them
        when the transformer is fitted.
        """
        trajectories, layout = check_trajectories(
            X, layout=self.layout, quaternion_order=self.quaternion_order
        )
        n_channels = trajectories[0].shape[1]
        if reset:
            self.n_channels_in_ = n_channels
            self.n_features_in_ = n_channels
            self.layout_ = layout
        elif hasattr(self, "n_channels_in_") and n_channels != self.n_channels_in_:
            raise ValueError(
                f"X has {n_channels} channels, but {type(self).__name__} was "
                f"fitted on {self.n_channels_in_} channels."
            )
        return trajectories, layout

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.three_d_array = True
        return tags


class _StatelessTransformer(_TrajectoryTransformer):
    """``fit`` only validates and records the channel count."""

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y=None):
        """Validate the parameters and ``X``; learn nothing else.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Trajectories, possibly NaN-padded at the end.
        y : None
            Ignored.

        Returns
        -------
        self : object
            The transformer.
        """
        self._check_X(unwrap_array_like(X), reset=True)
        return self

    def transform(self, X):
        """Transform each trajectory.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Trajectories of any lengths, possibly NaN-padded at the end. If
            the transformer is fitted, the channel count must match.

        Returns
        -------
        Xt : ndarray of shape (n_trajectories, n_out, n_channels), or \
                (n_trajectories, n_out) for a 2-D input
            One row per trajectory; ``n_out`` is ``n_waypoints``
            (:class:`RBFResampler`) or ``n_kernels``
            (:class:`RBFWeightEncoder`). Poses are returned with their
            quaternions in ``quaternion_order``.
        """
        if not hasattr(self, "n_channels_in_"):
            self._validate_params()
        X = unwrap_array_like(X)
        trajectories, layout = self._check_X(X, reset=False)
        out = np.stack([self._transform_one(t, layout) for t in trajectories])
        if layout == "pose":
            out = to_user_order(out, self.quaternion_order)
        return out[..., 0] if _is_univariate_table(X) else out

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.requires_fit = False
        return tags


class RBFResampler(_StatelessTransformer):
    """Resample trajectories to a fixed number of waypoints through RBFs.

    Each trajectory is encoded with ``n_kernels`` normalised Gaussian kernels
    (:func:`skpih.rbf.rbf_encode`) and decoded at ``n_waypoints`` equidistant
    path parameters (:func:`skpih.rbf.rbf_decode`): the paper's
    time-independent path of 150 waypoints from 25 kernels. Quaternions of
    poses are renormalised after decoding.

    The transformer is stateless: ``transform`` works without ``fit``;
    ``fit`` validates and records the channel count, then checked by
    ``transform``.

    Parameters
    ----------
    n_kernels : int, default=25
        Number of kernels.
    n_waypoints : int, default=150
        Number of waypoints of every output trajectory.
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the samples, see :func:`skpih.rbf.rbf_encode`.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 3 channels as a position and 7 as a
        pose if channels 3 to 6 are unit quaternions at every sample (see
        :ref:`data_model`).
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components, in the input and the output.

    Attributes
    ----------
    n_channels_in_ : int
        Number of channels seen in ``fit``.
    n_features_in_ : int
        Same as ``n_channels_in_``: the channels are the features (the time
        axis of a 2-D input is not).
    layout_ : {"pose", "position", "generic"}
        Resolved layout of the data seen in ``fit``.

    See Also
    --------
    RBFWeightEncoder : The RBF weights themselves.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.preprocessing import RBFResampler
    >>> X = [np.random.default_rng(0).normal(size=(n, 3)) for n in (80, 120)]
    >>> RBFResampler(n_waypoints=50).fit_transform(X).shape
    (2, 50, 3)
    """

    _parameter_constraints = {
        **_TrajectoryTransformer._parameter_constraints,
        "n_kernels": POSITIVE_INT,
        "n_waypoints": POSITIVE_INT,
        "parametrization": PARAMETRIZATION,
    }

    def __init__(
        self,
        n_kernels=25,
        n_waypoints=150,
        parametrization="time",
        layout="auto",
        quaternion_order="wxyz",
    ):
        self.n_kernels = n_kernels
        self.n_waypoints = n_waypoints
        self.parametrization = parametrization
        self.layout = layout
        self.quaternion_order = quaternion_order

    def _transform_one(self, traj, layout):
        return resample(
            traj, self.n_kernels, self.n_waypoints, self.parametrization, layout
        )


class RBFWeightEncoder(_StatelessTransformer):
    """Encode trajectories as the weights of normalised Gaussian kernels.

    Each trajectory becomes the ``(n_kernels, n_channels)`` least-squares
    weights of :func:`skpih.rbf.rbf_encode`; trajectories of any lengths
    give comparable weights (compare them with
    :func:`skpih.metrics.rbf_weight.cdist_rbf_weight`).

    The transformer is stateless: ``transform`` works without ``fit``;
    ``fit`` validates and records the channel count, then checked by
    ``transform``.

    Parameters
    ----------
    n_kernels : int, default=25
        Number of kernels (weights per trajectory).
    parametrization : {"time", "arc_length"}, default="time"
        Path parameter of the samples, see :func:`skpih.rbf.rbf_encode`.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 3 channels as a position and 7 as a
        pose if channels 3 to 6 are unit quaternions at every sample (see
        :ref:`data_model`).
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components, in the input and the weights.

    Attributes
    ----------
    n_channels_in_ : int
        Number of channels seen in ``fit``.
    n_features_in_ : int
        Same as ``n_channels_in_``.
    layout_ : {"pose", "position", "generic"}
        Resolved layout of the data seen in ``fit``.

    See Also
    --------
    RBFResampler : Decode the weights at equidistant waypoints.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.preprocessing import RBFWeightEncoder
    >>> X = np.sin(np.linspace(0.0, 3.0, 40))[None, :].repeat(3, axis=0)
    >>> RBFWeightEncoder(n_kernels=5).fit_transform(X).shape  # 3 univariate series
    (3, 5)
    >>> poses = [np.tile([0.0, 0, 0, 1, 0, 0, 0], (n, 1)) for n in (30, 60)]
    >>> RBFWeightEncoder().fit_transform(poses).shape
    (2, 25, 7)
    """

    _parameter_constraints = {
        **_TrajectoryTransformer._parameter_constraints,
        "n_kernels": POSITIVE_INT,
        "parametrization": PARAMETRIZATION,
    }

    def __init__(
        self,
        n_kernels=25,
        parametrization="time",
        layout="auto",
        quaternion_order="wxyz",
    ):
        self.n_kernels = n_kernels
        self.parametrization = parametrization
        self.layout = layout
        self.quaternion_order = quaternion_order

    def _transform_one(self, traj, layout):
        return encode(traj, self.n_kernels, self.parametrization, layout)


class QuaternionHemisphere(_TrajectoryTransformer):
    """Put the quaternions of all pose trajectories in one hemisphere.

    Every trajectory is validated (unit quaternions, signs continuous along
    the trajectory) and then flipped as a whole (``q -> -q`` at every
    sample, the same rotations) when its own Markley mean has a negative dot
    product with ``reference_``. Continuity is kept, and the trajectories of
    a set become comparable component by component (for averaging, or for
    estimators that treat quaternion components as ordinary numbers).

    For data that are not poses (3 channels, generic channels, or
    ``layout="generic"``) the transformer is the identity, so it can sit in
    any pipeline.

    Parameters
    ----------
    reference : array-like of shape (4,), default=None
        Reference quaternion, in ``quaternion_order``. ``None``: ``fit``
        learns the Markley mean of all training quaternions (all samples of
        all trajectories).
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components, in the input, ``reference`` and
        the output.
    layout : {"auto", "pose", "position", "generic"}, default="auto"
        Channel layout; ``"auto"`` reads 3 channels as a position and 7 as a
        pose if channels 3 to 6 are unit quaternions at every sample (see
        :ref:`data_model`).

    Attributes
    ----------
    reference_ : ndarray of shape (4,) or None
        Unit reference quaternion in ``quaternion_order``; ``None`` if the
        data are not poses.
    n_channels_in_ : int
        Number of channels seen in ``fit``.
    n_features_in_ : int
        Same as ``n_channels_in_``.
    layout_ : {"pose", "position", "generic"}
        Resolved layout of the data seen in ``fit``.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.preprocessing import QuaternionHemisphere
    >>> pose = np.array([[0.0, 0.0, 0.0, 0.8, 0.6, 0.0, 0.0]] * 3)
    >>> X = [pose, pose * [1, 1, 1, -1, -1, -1, -1]]  # same rotation, two signs
    >>> Xt = QuaternionHemisphere(reference=[1.0, 0.0, 0.0, 0.0]).fit_transform(X)
    >>> Xt[1][0]
    array([0. , 0. , 0. , 0.8, 0.6, 0. , 0. ])
    """

    _parameter_constraints = {
        **_TrajectoryTransformer._parameter_constraints,
        "reference": [None, "array-like"],
    }

    def __init__(self, reference=None, quaternion_order="wxyz", layout="auto"):
        self.reference = reference
        self.quaternion_order = quaternion_order
        self.layout = layout

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y=None):
        """Learn the reference quaternion (or check the given one).

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Trajectories, possibly NaN-padded at the end.
        y : None
            Ignored.

        Returns
        -------
        self : object
            The fitted transformer.
        """
        trajectories, layout = self._check_X(unwrap_array_like(X), reset=True)
        if layout != "pose":
            self.reference_ = None
            return self
        if self.reference is None:
            q = np.concatenate([t[:, QUATERNION] for t in trajectories])
            reference = markley_mean(q)
        else:
            reference = check_quaternions(self.reference, "reference")
            if reference.shape != (4,):
                raise ValueError(
                    f"reference must be one quaternion of shape (4,), got "
                    f"shape {reference.shape}."
                )
            reference = unit(self._internal(reference), "reference")
        if self.quaternion_order == "xyzw":
            reference = to_scipy_order(reference)
        self.reference_ = reference
        return self

    def _internal(self, q):
        """A quaternion in ``quaternion_order`` as scalar first."""
        return from_scipy_order(q) if self.quaternion_order == "xyzw" else q

    def transform(self, X):
        """Flip whole trajectories into the hemisphere of ``reference_``.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Trajectories with the channel count seen in ``fit``.

        Returns
        -------
        Xt : list of ndarray of shape (n_samples_i, n_channels), or ndarray \
                of the shape of ``X``
            The same container kind as ``X``: a list for a list (or tuple),
            an array of the shape of ``X`` (NaN padding kept) for an array.
            Quaternions unit, continuous and in ``quaternion_order``.
        """
        check_is_fitted(self)
        X = unwrap_array_like(X)
        trajectories, layout = self._check_X(X, reset=False)
        if layout == "pose":
            reference = self._internal(self.reference_)
            for traj in trajectories:
                if markley_mean(traj[:, QUATERNION]) @ reference < 0:
                    traj[:, QUATERNION] *= -1.0
            trajectories = [
                to_user_order(t, self.quaternion_order) for t in trajectories
            ]
        if not isinstance(X, np.ndarray) or X.ndim not in (2, 3):
            return trajectories
        out = np.full(X.shape if X.ndim == 3 else X.shape + (1,), np.nan)
        for i, traj in enumerate(trajectories):
            out[i, : traj.shape[0]] = traj
        return out[..., 0] if X.ndim == 2 else out
