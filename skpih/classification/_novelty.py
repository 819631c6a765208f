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


def loo_normalised(scores, rounding):
    """A class's leave-one-out scores, each divided by the median of the
    class's *other* scores (at least ``rounding``).

    A query's score is divided by the median of all of them, which its own
    score does not enter; dividing each calibration score by a median it
    entered itself would shrink their spread (their median would be 1 by
    construction) and flag new corrections more often than
    ``novelty_alpha``.
    """
    if scores.size == 1:
        return np.ones(1) if scores[0] > 0 else np.zeros(1)
    others = np.array([np.median(np.delete(scores, i))
                       for i in range(scores.size)])
    return scores / np.maximum(others, rounding)


class NoveltyCalibration(NamedTuple):
    """The conformal calibration of ``novelty_threshold="auto"``.

    ``scales``: each class's scale of raw scores (the median of its
    leave-one-out scores; a class with one demonstration takes the median of
    the others'; at least the rounding tolerance); ``scores``: the sorted
    normalised leave-one-out scores of all training demonstrations;
    ``threshold``: the conformal threshold on normalised scores; ``alpha``:
    the false-alarm rate used.
    """

    scales: np.ndarray
    scores: np.ndarray
    threshold: float
    alpha: float

    @classmethod
    def fit(cls, leave_one_out, alpha, rounding):
        """From each class's raw leave-one-out scores (None for a class of
        one demonstration), scores within ``rounding`` of zero clipped to
        zero by the caller."""
        scales = np.array([np.nan if s is None else np.median(s)
                           for s in leave_one_out])
        scales[np.isnan(scales)] = np.median(scales[~np.isnan(scales)])
        scales = np.maximum(scales, rounding)  # identical demonstrations
        scores = np.sort(np.concatenate([loo_normalised(s, rounding)
                                         for s in leave_one_out
                                         if s is not None]))
        threshold, alpha = conformal_threshold(scores, alpha)
        return cls(scales, scores, threshold, alpha)

    def p_values(self, classes, raw):
        """p-values of raw scores measured against the given classes."""
        return p_values(raw / self.scales[classes], self.scores)

    def novel(self, classes, raw):
        """Which raw scores are novel (p-value at most ``alpha``)."""
        return self.p_values(classes, raw) <= self.alpha
