"""Locally weighted linear regression, a scikit-learn regressor."""

from numbers import Real

import numpy as np
from sklearn.base import BaseEstimator, RegressorMixin, _fit_context
from sklearn.utils._param_validation import Interval
from sklearn.utils.validation import check_is_fitted, validate_data

__all__ = ["LocallyWeightedRegression"]


class LocallyWeightedRegression(RegressorMixin, BaseEstimator):
    """Locally weighted linear regression (LWR) with Gaussian weights.

    For each query ``x``, the training samples get the weights
    ``exp(-||x_i - x||^2 / (2 * bandwidth^2))`` and a ridge-regularised
    affine model ``y = b + A x`` is fitted to them by weighted least
    squares (the intercept is not penalised); the prediction is its value at
    ``x`` (Atkeson, Moore and Schaal, 1997). The weights are taken relative
    to the nearest sample (which keeps weight 1), so a query far from every
    sample gets the affine fit of its nearest samples, extrapolated; a large
    ``alpha`` flattens the slopes towards a weighted (Nadaraya-Watson)
    average.

    The features are used as given: standardise them first (as
    :class:`~skpih.generation.StrategyGenerator` does).

    Parameters
    ----------
    bandwidth : float, default=1.0
        Standard deviation of the Gaussian weights, in feature units (> 0).
    alpha : float, default=1.0
        Ridge penalty of the local slopes (>= 0); ``0`` is plain weighted
        least squares (minimum-norm when underdetermined).

    Attributes
    ----------
    n_features_in_ : int
        Number of features seen during :meth:`fit`.
    X_fit_ : ndarray of shape (n_samples, n_features)
        The training features.
    y_fit_ : ndarray of shape (n_samples, n_targets)
        The training targets (2-D).

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.generation import LocallyWeightedRegression
    >>> X = np.linspace(0.0, 1.0, 11)[:, None]
    >>> lwr = LocallyWeightedRegression(bandwidth=0.2, alpha=0.0).fit(X, 3 * X[:, 0] + 1)
    >>> lwr.predict([[0.55]]).round(6)  # exact on an affine function
    array([2.65])
    """

    _parameter_constraints = {
        "bandwidth": [Interval(Real, 0, None, closed="neither")],
        "alpha": [Interval(Real, 0, None, closed="left")],
    }

    def __init__(self, *, bandwidth=1.0, alpha=1.0):
        self.bandwidth = bandwidth
        self.alpha = alpha

    @_fit_context(prefer_skip_nested_validation=True)
    def fit(self, X, y):
        """Store the training samples.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Training features.
        y : array-like of shape (n_samples,) or (n_samples, n_targets)
            Training targets.

        Returns
        -------
        self : LocallyWeightedRegression
            The fitted regressor.
        """
        X, y = validate_data(self, X, y, multi_output=True, y_numeric=True)
        self._single_output = y.ndim == 1
        self.X_fit_ = X
        self.y_fit_ = y[:, None] if y.ndim == 1 else y
        return self

    def predict(self, X):
        """Predict by a local affine fit around each query.

        Parameters
        ----------
        X : array-like of shape (n_queries, n_features)
            Query features.

        Returns
        -------
        y : ndarray of shape (n_queries,) or (n_queries, n_targets)
            Predictions (1-D if the training targets were).
        """
        check_is_fitted(self)
        X = validate_data(self, X, reset=False)
        Xf, Yf = self.X_fit_, self.y_fit_
        n_features = Xf.shape[1]
        design = np.hstack([np.ones((Xf.shape[0], 1)), Xf])
        penalty = self.alpha * np.eye(n_features + 1)
        penalty[0, 0] = 0.0
        out = np.empty((X.shape[0], Yf.shape[1]))
        for i, x in enumerate(X):
            d2 = ((Xf - x) ** 2).sum(axis=1)
            # relative weights: the nearest sample keeps weight 1, so a
            # query far from all samples still gets a defined local fit
            w = np.exp(-0.5 * (d2 - d2.min()) / self.bandwidth**2)
            A = design.T @ (w[:, None] * design) + penalty
            B = design.T @ (w[:, None] * Yf)
            coef = np.linalg.lstsq(A, B, rcond=None)[0]
            out[i] = np.concatenate([[1.0], x]) @ coef
        return out[:, 0] if self._single_output else out
