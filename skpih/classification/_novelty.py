"""Novelty detection of the prototype classifiers (private).

A query's *novelty score* is its distance to the nearest prototype
(``novelty_score="prototype"``, the paper's similarity measure) or to the
nearest training demonstration of that prototype's class (``"neighbors"``).
With ``novelty_threshold="auto"`` the scores are made comparable across
classes by dividing them by a robust scale of each class, the median of the
class's leave-one-out scores, and the threshold is conformal: the leave-one-out scores of all training demonstrations, so
normalised, form one calibration set, and a query is novel when its
conformal p-value is at most ``novelty_alpha``
(:class:`_NoveltyDetection`).
"""

import math

import numpy as np

from .._utils.warn import warn
from ..exceptions import CalibrationWarning
from ._state import is_string_labels

#: Accepted values of ``novelty_score``.
NOVELTY_SCORES = ("prototype", "neighbors")


def check_novelty_label(label):
    """Refuse a ``novelty_label`` that is not a scalar (or None)."""
    if label is not None and (np.ndim(label) != 0 or isinstance(
            label, (list, tuple, dict, set, np.ndarray))):
        raise ValueError(
            f"novelty_label must be a scalar label (a str or a number) or "
            f"None, got {label!r} of type {type(label).__name__}."
        )


def resolve_novelty_label(novelty_threshold, novelty_label, labels):
    """The label predicted for novel queries (None: novelty detection off)."""
    check_novelty_label(novelty_label)
    if novelty_threshold is None:
        return None
    label = novelty_label
    if label is None:
        label = "novel" if is_string_labels(labels) else -1
    if any(bool(label == c) for c in labels):
        raise ValueError(
            f"novelty_label={label!r} is one of the known classes; choose "
            "a label that no class uses."
        )
    return label


def uses_legacy_rule(estimator):
    """True if a deprecated parameter of the former ``"auto"`` rule is set."""
    return (estimator.novelty_quantile != "deprecated"
            or estimator.novelty_margin != "deprecated")


def leave_one_out_kinds(estimator):
    """The leave-one-out scores a fit needs: those of ``novelty_score`` when
    the threshold is learned (``"auto"``), none otherwise."""
    if estimator.novelty_threshold == "auto":
        return (estimator.novelty_score,)
    return ()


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


class _NoveltyDetection:
    """Fitting and scoring the novelty of queries (mixin of the classifiers).

    Uses the per-class states (``_class_state``), ``classes_`` and the
    hooks ``_nearest`` / ``_pairwise``; ``_fit_novelty`` runs at the end of
    every fit, after the prototypes are assembled.
    """

    def _clip_rounding(self, scores):
        """Scores within rounding of zero are zero (identical data)."""
        scores = np.asarray(scores, dtype=np.float64)
        return np.where(scores <= self._rounding, 0.0, scores)

    def _fit_novelty(self):
        """``thresholds_`` and, for ``"auto"``, the calibration."""
        for name in ("thresholds_", "novelty_threshold_", "novelty_alpha_",
                     "novelty_scales_", "calibration_scores_"):
            if hasattr(self, name):
                delattr(self, name)
        if uses_legacy_rule(self):
            warn(
                "novelty_quantile and novelty_margin are deprecated and will "
                "be removed in skpih 0.3: novelty_threshold='auto' is a "
                "conformal threshold at the false-alarm rate novelty_alpha. "
                "Until then, with novelty_threshold='auto', setting either "
                "applies the former rule (per class, that quantile of the "
                "leave-one-out novelty scores times that margin); otherwise "
                "they have no effect.", FutureWarning)
        if self.novelty_threshold is None:
            return
        if self.novelty_threshold != "auto":
            self.thresholds_ = np.full(self.classes_.size,
                                       float(self.novelty_threshold))
            return
        loo = [self._class_state[label].loo for label in self.classes_]
        loo = [None if s is None else self._clip_rounding(s[self.novelty_score])
               for s in loo]
        if uses_legacy_rule(self):
            self._fit_legacy_thresholds(loo)
            return
        scales = np.array([np.nan if s is None else np.median(s) for s in loo])
        scales[np.isnan(scales)] = np.median(scales[~np.isnan(scales)])
        scales = np.maximum(scales, self._rounding)  # identical demonstrations
        calibration = np.sort(np.concatenate(
            [_loo_normalised(s, self._rounding) for s in loo if s is not None]))
        threshold, alpha = conformal_threshold(calibration, self.novelty_alpha)
        self.novelty_scales_ = scales
        self.calibration_scores_ = calibration
        self.novelty_threshold_ = threshold
        self.novelty_alpha_ = alpha
        self.thresholds_ = threshold * scales

    def _fit_legacy_thresholds(self, loo):
        """The former rule: a quantile of each class's leave-one-out scores
        times a margin (deprecated)."""
        quantile = (0.95 if self.novelty_quantile == "deprecated"
                    else self.novelty_quantile)
        margin = 1.5 if self.novelty_margin == "deprecated" else self.novelty_margin
        thresholds = np.array([np.nan if s is None else np.quantile(s, quantile)
                               * margin for s in loo])
        thresholds[np.isnan(thresholds)] = np.median(
            thresholds[~np.isnan(thresholds)])
        self.thresholds_ = thresholds

    def _novelty_scores(self, queries):
        """``(class index, raw score)`` of embedded queries.

        The class of the nearest prototype, and the distance to it
        (``"prototype"``, or without novelty detection) or to the nearest
        training demonstration of that class (``"neighbors"``). Distances
        within rounding of zero count as zero.
        """
        indices, distances = self._nearest(queries, self._embedded, self.layout_)
        classes = self._prototype_class[indices]
        if self.novelty_score == "prototype" or self.novelty_threshold is None:
            return classes, self._clip_rounding(distances)
        scores = np.empty(len(queries))
        for c in np.unique(classes):
            members = np.flatnonzero(classes == c)
            demos = self._class_state[self.classes_[c]].embedded
            scores[members] = self._nearest(_take(queries, members), demos,
                                            self.layout_)[1]
        return classes, self._clip_rounding(scores)

    def _novel(self, classes, scores):
        """Which queries are novel, given their class and raw score."""
        if not hasattr(self, "novelty_threshold_"):  # a float, or the former rule
            return scores > self.thresholds_[classes] + self._rounding
        normalised = scores / self.novelty_scales_[classes]
        return p_values(normalised, self.calibration_scores_) <= self.novelty_alpha_

    def novelty_pvalues(self, X):
        """Conformal p-values of the queries' novelty scores.

        ``(1 + #{calibration scores >= s}) / (n + 1)`` for a query's
        normalised novelty score ``s`` (its score divided by the scale of
        its nearest prototype's class) against the ``n`` normalised
        leave-one-out scores of the training demonstrations
        (``calibration_scores_``). A small p-value means few training
        demonstrations were as unusual: :meth:`predict` returns
        ``novelty_label_`` exactly when the p-value is at most
        ``novelty_alpha_``. If new corrections of a known type are
        exchangeable with its training corrections, the probability that a
        new one gets a p-value at most ``alpha`` is at most ``alpha``.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        p_values : ndarray of shape (n_trajectories,)
            In ``[1 / (n + 1), 1]``.

        Raises
        ------
        ValueError
            If the classifier was not fitted with ``novelty_threshold="auto"``
            (or was, with the deprecated former rule).
        """
        queries = self._embed_queries(self._check_query(X), self.layout_)
        if not hasattr(self, "novelty_threshold_"):
            raise ValueError(
                "novelty_pvalues needs the conformal calibration of "
                "novelty_threshold='auto' (without the deprecated "
                "novelty_quantile and novelty_margin); this classifier was "
                f"fitted with novelty_threshold={self.novelty_threshold!r}."
            )
        classes, scores = self._novelty_scores(queries)
        return p_values(scores / self.novelty_scales_[classes],
                        self.calibration_scores_)


def _loo_normalised(scores, rounding):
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
    others = np.array([np.median(np.delete(scores, i)) for i in range(scores.size)])
    return scores / np.maximum(others, rounding)


def _take(items, indices):
    """``items[indices]`` for a list or an array."""
    if isinstance(items, np.ndarray):
        return items[indices]
    return [items[i] for i in indices]
