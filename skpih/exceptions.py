"""Warnings and errors that users of skpih may want to catch."""

__all__ = ["InconsistentVersionWarning", "AxisOrderWarning", "CalibrationWarning",
           "LayoutWarning", "UnitWarning"]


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


class AxisOrderWarning(UserWarning):
    """Warning raised when a 3-D array may hold its axes in aeon's order.

    skpih reads a 3-D array as ``(n_trajectories, n_samples, n_channels)``
    (tslearn's layout); aeon and sktime store ``(n_cases, n_channels,
    n_timepoints)``. Given such an array, skpih would read every time step
    as a channel without an error, so a 3-D array (or a list of equally
    shaped 2-D arrays) with fewer time steps than channels raises this
    warning, which shows both readings and the fix: ``X.transpose(0, 2, 1)``
    or :func:`skpih.datasets.from_aeon`. Poses (7 channels whose channels 3
    to 6 are unit quaternions) are not warned about.

    Silence it, for data that really have fewer samples than channels, with
    ``warnings.filterwarnings("ignore", category=AxisOrderWarning)``.

    Examples
    --------
    >>> import warnings
    >>> import numpy as np
    >>> from skpih._utils.validation import check_trajectories
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     _ = check_trajectories(np.zeros((20, 3, 100)))
    >>> caught[0].category.__name__
    'AxisOrderWarning'
    """


class LayoutWarning(UserWarning):
    """Warning raised when ``layout="auto"`` does not read 7 channels as a pose.

    ``layout="auto"`` reads 7 channels as a pose when channels 3 to 6 are
    unit quaternions (``|norm - 1| <= 1e-3``, see :ref:`data_model`) at
    most samples; a pose set whose quaternion is not unit at some sample is
    then a ``ValueError`` naming it. When most samples are not unit
    quaternions, it reads generic channels and raises this warning, naming
    the first trajectory and sample whose quaternion norm is off. Pass
    ``layout="pose"`` to read (and normalise) the data as poses anyway, or
    ``layout="generic"`` to read generic channels without the warning.

    Examples
    --------
    >>> import warnings
    >>> import numpy as np
    >>> from skpih._utils.validation import check_trajectories
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     _, layout = check_trajectories([np.ones((5, 7))])
    >>> layout, caught[0].category.__name__
    ('generic', 'LayoutWarning')
    """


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


class UnitWarning(UserWarning):
    """Warning raised when the positions of poses are likely not in metres.

    skpih reads the positions of a pose in metres. Positions farther than
    10 m from the origin lie beyond any robot's workspace, the likely trace
    of millimetres read as metres; the warning names the first trajectory
    and sample and how to convert (divide by 1000, or read the files with
    ``position_unit="mm"``).

    Examples
    --------
    >>> import warnings
    >>> import numpy as np
    >>> from skpih._utils.validation import check_trajectories
    >>> pose = np.tile([450.0, 0.0, 150.0, 0.0, 1.0, 0.0, 0.0], (5, 1))
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     _ = check_trajectories([pose])
    >>> caught[0].category.__name__
    'UnitWarning'
    """
