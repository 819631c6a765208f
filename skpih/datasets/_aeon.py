"""Collections in aeon's (and sktime's) layout to the package's data model."""

import numpy as np

from .._utils.validation import as_float_array, unwrap_array_like

__all__ = ["from_aeon"]


def from_aeon(X):
    """Convert a collection in aeon's layout to skpih's data model.

    aeon and sktime put the channels before the time axis: a collection is a
    3-D array ``(n_cases, n_channels, n_timepoints)``, or, for series of
    unequal lengths, a list of 2-D arrays ``(n_channels, n_timepoints_i)``.
    skpih (like tslearn) puts the time axis first: ``(n_trajectories,
    n_samples, n_channels)``. This function swaps the two axes and changes
    nothing else (values, NaN, order of the cases are kept; quaternions are
    not normalised here, the estimators' converter does that).

    Parameters
    ----------
    X : ndarray of shape (n_cases, n_channels, n_timepoints) or \
            (n_cases, n_timepoints), or list of array-like of shape \
            (n_channels, n_timepoints_i)
        An aeon collection: a 3-D array (aeon's ``"numpy3D"``), a 2-D array
        of univariate series (``"numpy2D"``, already skpih's layout: returned
        as a copy), or a list of 2-D arrays with one channel count
        (``"np-list"``, e.g. ``load_japanese_vowels()``).

    Returns
    -------
    X : ndarray of shape (n_cases, n_timepoints, n_channels) or \
            (n_cases, n_timepoints), or list of ndarray of shape \
            (n_timepoints_i, n_channels)
        A new float64 array for an array input (C-contiguous), a list of new
        float64 arrays for a list input.

    Raises
    ------
    ValueError
        If an array is not 2-D or 3-D, a list item is not 2-D, the items of
        a list differ in channel count, or the collection is empty.
    TypeError
        If ``X`` is not an array or a list of arrays of numbers.

    See Also
    --------
    skpih.exceptions.AxisOrderWarning : What skpih says about a 3-D array
        that looks like aeon's layout.

    Examples
    --------
    >>> import numpy as np
    >>> from skpih.datasets import from_aeon
    >>> X = np.zeros((20, 3, 100))       # 20 cases, 3 channels, 100 time points
    >>> from_aeon(X).shape
    (20, 100, 3)
    >>> [x.shape for x in from_aeon([np.zeros((2, 5)), np.zeros((2, 8))])]
    [(5, 2), (8, 2)]
    """
    X = unwrap_array_like(X)
    if isinstance(X, np.ndarray) and X.dtype != object:
        arr = as_float_array(X, "X")
        if arr.ndim == 3:
            if arr.shape[0] == 0:
                raise ValueError("X is empty: it holds no case.")
            return np.ascontiguousarray(arr.transpose(0, 2, 1))
        if arr.ndim == 2:
            if arr.shape[0] == 0:
                raise ValueError("X is empty: it holds no case.")
            return arr
        raise ValueError(
            f"X as an array must be 3-D (n_cases, n_channels, n_timepoints) or "
            f"2-D (n_cases, n_timepoints), got shape {arr.shape}."
        )
    if isinstance(X, (str, bytes, dict)) or X is None or not isinstance(
            X, (list, tuple, np.ndarray)):
        raise TypeError(
            "X must be an aeon collection: a 3-D array (n_cases, n_channels, "
            "n_timepoints) or a list of 2-D arrays (n_channels, n_timepoints), "
            f"got {type(X).__name__}."
        )
    if len(X) == 0:
        raise ValueError("X is empty: it holds no case.")
    out = []
    for i, item in enumerate(X):
        arr = as_float_array(item, f"X[{i}]")
        if arr.ndim != 2:
            raise ValueError(
                f"X[{i}] must be a 2-D array (n_channels, n_timepoints) as in "
                f"aeon's list collections, got shape {arr.shape}."
            )
        if out and arr.shape[0] != out[0].shape[1]:
            raise ValueError(
                f"X[{i}] has {arr.shape[0]} channels (rows), but X[0] has "
                f"{out[0].shape[1]}: an aeon collection has one channel count."
            )
        out.append(np.ascontiguousarray(arr.T))
    return out
