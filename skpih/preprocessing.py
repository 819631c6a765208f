"""Transformers for sets of trajectories: RBF resampling, RBF weights, hemispheres.

All three follow scikit-learn's transformer API and accept every input of the
package's data model (a list of ``(n_samples_i, n_channels)`` arrays, a
NaN-end-padded 3-D array, or a 2-D array of univariate series). A *table*
of univariate series - a 2-D input ``(n_trajectories, n_samples)``, or a list
of 1-D series of one length, what scikit-learn calls 2-D data - gives a 2-D
output and sets ``n_features_in_`` (its number of columns, as the
classifiers do), so they also fit ordinary scikit-learn pipelines on tabular
univariate series. ``RBFWeightEncoder(flatten=True)`` gives 2-D output for
any input, for tabular estimators.
"""

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin, _fit_context
from sklearn.utils.validation import check_is_fitted

from ._core.quaternion import markley_mean, unit
from ._core.rbf import encode, resample
from ._utils.layouts import (
    QUATERNION,
    check_table_width,
    record_table_width,
    table_width,
)
from ._utils.params import (
    BOOLEAN,
    CHANNELS,
    OPTIONAL_RESAMPLING,
    PARAMETRIZATION,
    POSITIVE_INT,
    check_resampling,
)
from ._utils.threads import one_blas_thread
from ._utils.validation import (
    check_fitted_input,
    check_quaternions,
    check_trajectories,
    to_nan_padded,
    to_user_order,
    unwrap_array_like,
)
from .quaternion import from_scipy_order, to_scipy_order

__all__ = ["RBFResampler", "RBFWeightEncoder", "QuaternionHemisphere"]


class _TrajectoryTransformer(TransformerMixin, BaseEstimator):
    """Shared input handling: validation, channel count, fitted state."""

    _parameter_constraints = {
        **CHANNELS,
    }

    def _check_X(self, X, reset):
        """Validated internal trajectories and their layout.

        ``reset=True`` (fit) records ``n_channels_in_``, ``layout_`` and,
        for a 2-D array of univariate series only, ``n_features_in_`` (its
        number of columns, as the classifiers); otherwise, when fitted, ``X``
        is read in ``layout_`` (poses that ``layout="auto"`` found need unit
        quaternions at every sample) and its channel count and the width of
        a 2-D array are checked against fit's.
        """
        if not reset and hasattr(self, "layout_"):
            # a fitted transformer reads its input in the layout of fit
            return check_fitted_input(self, X), self.layout_
        if not reset:
            check_table_width(self, X)
        trajectories, layout = check_trajectories(
            X, layout=self.layout, quaternion_order=self.quaternion_order)
        if reset:
            self.n_channels_in_ = trajectories[0].shape[1]
            self.layout_ = layout
            record_table_width(self, X, trajectories)
        return trajectories, layout

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.three_d_array = True
        return tags


class _StatelessTransformer(_TrajectoryTransformer):
    """``fit`` only validates and records the channel count."""

    @_fit_context(prefer_skip_nested_validation=True)
    @one_blas_thread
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
        self._check_params()
        self._check_X(unwrap_array_like(X), reset=True)
        return self

    def _check_params(self):
        """Checks of parameter combinations (after ``_validate_params``)."""

    @one_blas_thread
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
                (n_trajectories, n_out) for a table of univariate series, \
                or (n_trajectories, n_kernels * n_channels) when flattened
            One row per trajectory; ``n_out`` is ``n_waypoints``
            (:class:`RBFResampler`; without resampling the longest length,
            shorter trajectories NaN padded at the end) or ``n_kernels``
            (:class:`RBFWeightEncoder`). Poses are returned with their
            quaternions in ``quaternion_order``.
        """
        # parameters are validated at every use (set_params after fit too)
        self._validate_params()
        self._check_params()
        X = unwrap_array_like(X)
        trajectories, layout = self._check_X(X, reset=False)
        results = [self._transform_one(t, layout) for t in trajectories]
        if len({r.shape[0] for r in results}) == 1:
            out = np.stack(results)
        else:
            out = to_nan_padded(results)
        if layout == "pose":
            out = to_user_order(out, self.quaternion_order)
        if getattr(self, "flatten", False):
            return out.reshape(out.shape[0], -1)
        return out[..., 0] if table_width(X, trajectories) is not None else out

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
    n_kernels : int or None, default=25
        Number of kernels. ``None`` with ``n_waypoints=None``: no
        resampling, ``transform`` returns the validated trajectories
        (quaternions normalised, in ``quaternion_order``) as a NaN-padded
        array, so a pipeline can switch resampling off (e.g. in a grid
        search).
    n_waypoints : int or None, default=150
        Number of waypoints of every output trajectory; ``None`` with
        ``n_kernels=None``.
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
        Only when ``fit`` got a 2-D array (a set of univariate series): its
        number of columns, as in the classifiers. A 2-D array given to
        ``transform`` afterwards must have as many columns (pad it with NaN,
        or pass a list, for other lengths); lists and 3-D arrays may hold
        series of any length.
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
        **OPTIONAL_RESAMPLING,
    }

    def __init__(
        self,
        *,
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

    def _check_params(self):
        check_resampling(self.n_kernels, self.n_waypoints)

    def _transform_one(self, traj, layout):
        if self.n_kernels is None:
            return traj
        return resample(
            traj, self.n_kernels, self.n_waypoints, self.parametrization, layout
        )


class RBFWeightEncoder(_StatelessTransformer):
    """Encode trajectories as the weights of normalised Gaussian kernels.

    Each trajectory becomes the ``(n_kernels, n_channels)`` least-squares
    weights of :func:`skpih.rbf.rbf_encode`; trajectories of any lengths
    give comparable weights (compare them with
    :func:`skpih.metrics.cdist_rbf_weight`).

    With ``flatten=True`` the weights of a trajectory become one row of
    ``n_kernels * n_channels`` numbers (kernel by kernel, the channels of a
    kernel together), an ordinary 2-D feature matrix for tabular estimators
    (``StandardScaler``, ``LogisticRegression``, ...) in a ``Pipeline``.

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
    flatten : bool, default=False
        Return ``(n_trajectories, n_kernels * n_channels)``: column
        ``k * n_channels + c`` is the weight of kernel ``k`` for channel
        ``c`` (see :meth:`get_feature_names_out`).

    Attributes
    ----------
    n_channels_in_ : int
        Number of channels seen in ``fit``.
    n_features_in_ : int
        Only when ``fit`` got a 2-D array (a set of univariate series): its
        number of columns, as in the classifiers. A 2-D array given to
        ``transform`` afterwards must have as many columns (pad it with NaN,
        or pass a list, for other lengths); lists and 3-D arrays may hold
        series of any length.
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
    >>> encoder = RBFWeightEncoder(n_kernels=2, flatten=True).fit(poses)
    >>> encoder.transform(poses).shape
    (2, 14)
    >>> encoder.get_feature_names_out()[:4].tolist()
    ['w0_x', 'w0_y', 'w0_z', 'w0_qw']
    """

    _parameter_constraints = {
        **_TrajectoryTransformer._parameter_constraints,
        "n_kernels": POSITIVE_INT,
        "parametrization": PARAMETRIZATION,
        "flatten": BOOLEAN,
    }

    def __init__(
        self,
        *,
        n_kernels=25,
        parametrization="time",
        layout="auto",
        quaternion_order="wxyz",
        flatten=False,
    ):
        self.n_kernels = n_kernels
        self.parametrization = parametrization
        self.layout = layout
        self.quaternion_order = quaternion_order
        self.flatten = flatten

    def _transform_one(self, traj, layout):
        return encode(traj, self.n_kernels, self.parametrization, layout)

    def get_feature_names_out(self, input_features=None):
        """Names of the output columns of a 2-D output.

        ``w{k}_{channel}``: the weight of kernel ``k`` for ``channel``
        (``x, y, z`` and the quaternion components in ``quaternion_order``
        for poses, ``x, y, z`` for positions, ``c0, c1, ...`` otherwise).
        Defined when the output is 2-D: with ``flatten=True``, or after
        ``fit`` on a table of univariate series.

        Parameters
        ----------
        input_features : array-like of str or None, default=None
            Only checked: after ``fit`` on a table, ``n_features_in_`` names
            (the time steps of the series, which do not name the outputs).

        Returns
        -------
        feature_names_out : ndarray of str
        """
        check_is_fitted(self)
        if input_features is not None:
            n_in = getattr(self, "n_features_in_", None)
            if n_in is None or len(input_features) != n_in:
                raise ValueError(
                    f"input_features has {len(input_features)} names, but "
                    f"{type(self).__name__} was fitted on "
                    + (f"{n_in} features." if n_in is not None
                       else "trajectories, not a table of features.")
                )
        if not self.flatten and self.n_channels_in_ != 1:
            raise ValueError(
                f"{type(self).__name__}(flatten=False) gives a 3-D output "
                f"(n_trajectories, {self.n_kernels}, {self.n_channels_in_}), "
                "whose columns have no names; use flatten=True."
            )
        if self.layout_ == "pose":
            quaternion = (["qw", "qx", "qy", "qz"] if self.quaternion_order == "wxyz"
                          else ["qx", "qy", "qz", "qw"])
            channels = ["x", "y", "z"] + quaternion
        elif self.layout_ == "position":
            channels = ["x", "y", "z"]
        else:
            channels = [f"c{c}" for c in range(self.n_channels_in_)]
        return np.array([f"w{k}_{c}" for k in range(self.n_kernels)
                         for c in channels], dtype=object)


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
        Only when ``fit`` got a 2-D array (a set of univariate series): its
        number of columns, as in the classifiers. A 2-D array given to
        ``transform`` afterwards must have as many columns (pad it with NaN,
        or pass a list, for other lengths); lists and 3-D arrays may hold
        series of any length.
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

    def __init__(self, *, reference=None, quaternion_order="wxyz",
                 layout="auto"):
        self.reference = reference
        self.quaternion_order = quaternion_order
        self.layout = layout

    @_fit_context(prefer_skip_nested_validation=True)
    @one_blas_thread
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

    @one_blas_thread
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
            an array of the shape of ``X`` (NaN padding kept) for an array,
            and a 2-D array for a list of 1-D series of one length (a table,
            as scikit-learn reads it).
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
        width = table_width(X, trajectories)
        if isinstance(X, np.ndarray) and X.ndim == 3:
            shape = X.shape
        elif width is not None:  # a table of univariate series
            shape = (len(trajectories), width, 1)
        else:
            return trajectories
        out = np.full(shape, np.nan)
        for i, traj in enumerate(trajectories):
            out[i, : traj.shape[0]] = traj
        return out if len(shape) == 3 and width is None else out[..., 0]
