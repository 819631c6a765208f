"""Warnings and errors that users of skpih may want to catch."""

__all__ = ["InconsistentVersionWarning", "CalibrationWarning"]


class InconsistentVersionWarning(UserWarning):
    """Warning raised when a model pickled under another skpih version loads.

    As scikit-learn's own ``InconsistentVersionWarning``: the model may
    behave differently, or not at all, under the running version.

    Parameters
    ----------
    estimator_name : str
        Class name of the unpickled estimator.
    current_version : str
        The running skpih version.
    original_version : str or None
        The skpih version that pickled the estimator (``None`` if the pickle
        does not record one).

    Examples
    --------
    >>> w = InconsistentVersionWarning("DBAPrototypeClassifier", "0.2", "0.1")
    >>> print(w)
    DBAPrototypeClassifier was pickled with skpih 0.1 and is loaded with
    skpih 0.2; the model may not behave as it did. Refit it under the
    running version.
    """

    def __init__(self, estimator_name, current_version, original_version):
        self.estimator_name = estimator_name
        self.current_version = current_version
        self.original_version = original_version
        super().__init__(
            f"{estimator_name} was pickled with skpih {original_version} and "
            f"is loaded with skpih {current_version}; the model may not "
            "behave as it did. Refit it under the running version."
        )

    def __str__(self):
        return self.args[0]


class CalibrationWarning(UserWarning):
    """Warning raised when a conformal calibration cannot reach ``alpha``.

    A conformal threshold at the false-alarm rate ``alpha`` needs at least
    ``1 / alpha - 1`` calibration scores; with fewer, the largest score is
    the threshold and the smallest achievable rate, ``1 / (n + 1)``, is used
    (the message names it).

    Examples
    --------
    >>> import warnings
    >>> from skpih.exceptions import CalibrationWarning
    >>> issubclass(CalibrationWarning, UserWarning)
    True
    """
