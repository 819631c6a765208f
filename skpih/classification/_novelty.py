"""Conformal novelty detection of the classifiers (private).

A query's raw *novelty score* is a distance (to the nearest prototype, or
to the nearest training demonstration). With ``novelty_threshold="auto"``
the scores are made comparable across classes by dividing them by a robust
scale of each class, the median of the class's leave-one-out scores; the
leave-one-out scores of all training demonstrations, so normalised, form
one calibration set, and a query is novel when its conformal p-value is at
most ``novelty_alpha`` (:class:`NoveltyCalibration`).
"""

import math
from typing import NamedTuple

import numpy as np

from .._utils.warn import warn
from ..exceptions import CalibrationWarning


def conformal_threshold(calibration, alpha):
    """``(threshold, effective alpha)`` of sorted calibration scores.

    The ``ceil((n + 1) (1 - alpha))``-th smallest score; when ``n`` is too
    small for ``alpha`` the largest one, with the smallest achievable alpha
    ``1 / (n + 1)`` and a :class:`~skpih.exceptions.CalibrationWarning`.
    """
    n = calibration.size
    k = math.ceil((n + 1) * (1.0 - alpha) - 1e-12)
    if k > n:
        smallest = 1.0 / (n + 1)
        warn(CalibrationWarning(
            f"novelty_alpha={alpha} needs more calibration scores than the "
            f"{n} leave-one-out scores of the training demonstrations; the "
            f"smallest achievable novelty_alpha is 1/(n + 1) = {smallest:.4g}, "
            "which is used instead (add demonstrations, or raise "
            "novelty_alpha)."), CalibrationWarning)
        return float(calibration[-1]), smallest
    return float(calibration[k - 1]), float(alpha)


def p_values(scores, calibration):
    """Conformal p-values ``(1 + #{calibration >= s}) / (n + 1)``."""
    n = calibration.size
    at_least = n - np.searchsorted(calibration, scores, side="left")
    return (1.0 + at_least) / (n + 1.0)


class NoveltyCalibration(NamedTuple):
    """The conformal calibration of ``novelty_threshold="auto"``.

    ``scales``: each class's scale of raw scores, the median of the
    leave-one-out scores of its demonstrations (a class without any takes
    the median of the others'; at least the rounding tolerance);
    ``scores``: the sorted normalised leave-one-out scores of all training
    demonstrations; ``threshold``: the conformal threshold on normalised
    scores; ``alpha``: the false-alarm rate used.
    """

    scales: np.ndarray
    scores: np.ndarray
    threshold: float
    alpha: float

    @classmethod
    def fit(cls, raw, own, against, n_classes, alpha, rounding):
        """From the raw leave-one-out scores of the training demonstrations
        (within ``rounding`` of zero already zero), their classes ``own``
        and the classes ``against`` which each was measured (the class of
        its nearest prototype or neighbour).

        A score is normalised by the scale of the class it was measured
        against, computed without the score itself: a query's scale never
        holds its own score, and a median that held it would shrink the
        calibration scores' spread and flag new corrections more often than
        ``alpha``. (A class's only score is normalised to 1, or 0 if it is
        0.)
        """
        raw, own, against = (np.asarray(a) for a in (raw, own, against))
        scales = np.full(n_classes, np.nan)
        for c in np.unique(own):
            scales[c] = np.median(raw[own == c])
        scales[np.isnan(scales)] = np.median(scales[~np.isnan(scales)])
        scales = np.maximum(scales, rounding)  # identical demonstrations
        normalised = np.empty(raw.size)
        for i in range(raw.size):
            c = against[i]
            if c != own[i]:
                normalised[i] = raw[i] / scales[c]
                continue
            others = np.delete(raw[own == c], np.flatnonzero(
                np.flatnonzero(own == c) == i))
            if others.size == 0:
                normalised[i] = 1.0 if raw[i] > 0 else 0.0
            else:
                normalised[i] = raw[i] / max(np.median(others), rounding)
        scores = np.sort(normalised)
        threshold, alpha = conformal_threshold(scores, alpha)
        return cls(scales, scores, threshold, alpha)

    def p_values(self, classes, raw):
        """p-values of raw scores measured against the given classes."""
        return p_values(raw / self.scales[classes], self.scores)

    def novel(self, classes, raw):
        """Which raw scores are novel (p-value at most ``alpha``)."""
        return self.p_values(classes, raw) <= self.alpha
