"""Early recognition: classifying unfinished corrections (private).

The mixin :class:`_PrefixQueries` compares the beginning of a correction,
as far as it has been taught, with the beginning of every prototype:
open-end DTW (:func:`skpih.metrics.dtw` with ``open_end=True``) of the
whole prefix against the best prefix of each prototype. The prefix is first
sampled as the prototypes are: at the mean time step of their waypoints
(``prototype_times_``), from time 0 to its own duration, so that a second of
correction meets about a second of prototype whatever the prototype's
number of waypoints.
"""

import numpy as np

from .._core.distances import KIND, metric_channels, open_end_cdist
from .._core.timing import prefix_grid, resample_at


class _PrefixQueries:
    """``predict_prefix`` and ``decision_function_prefix`` (mixin)."""

    def _prefix_metric(self):
        """The DTW-family metric of the prefix comparison."""
        return "dtw_per_axis"

    def _prefix_distances(self, X):
        queries = self._check_query(X)
        layout, rate = self.layout_, float(self.sampling_rate)
        prototypes = [p for label in self.classes_
                      for p in self._class_state[label].prototypes]
        steps = [(t[-1] - t[0]) / (t.size - 1)
                 for t in self.prototype_times_ if t.size > 1]
        step = float(np.mean(steps)) if steps else 1.0 / rate
        prefixes = [resample_at(q, rate, prefix_grid(q, rate, step), layout)
                    for q in queries]
        metric = self._prefix_metric()
        Q = metric_channels(prefixes, metric, layout)
        P = metric_channels(prototypes, metric, layout)
        weight = float(self.orientation_weight)
        cost = open_end_cdist(Q, P, self.window, KIND[metric], weight,
                              self.n_jobs)
        if self._sign_ambiguous(layout):  # raw DTW over quaternion channels
            flipped = [np.hstack([q[:, :3], -q[:, 3:]]) for q in Q]
            cost = np.minimum(cost, open_end_cdist(
                flipped, P, self.window, KIND[metric], weight, self.n_jobs))
        return np.sqrt(cost)

    def decision_function_prefix(self, X):
        """Class scores of unfinished corrections (early recognition).

        Each query is the beginning of a correction, as far as it has been
        taught. It is sampled at the prototypes' time step (the mean step of
        ``prototype_times_``; samples are ``1 / sampling_rate`` apart) and
        compared with the best prefix of every prototype by open-end DTW
        (the classifier's ``metric``; :class:`RBFWeightClassifier`:
        per-axis DTW, the paper's DTW measure), within ``window``.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels)
            The beginnings of corrections, sampled at ``sampling_rate``.

        Returns
        -------
        scores : ndarray of shape (n_trajectories, n_classes)
            Minus the open-end distance to the nearest prototype of each
            class, in the order of ``classes_`` (higher = closer).
        """
        distances = self._prefix_distances(X)
        return -np.minimum.reduceat(distances, self._class_starts, axis=1)

    def predict_prefix(self, X):
        """Classify unfinished corrections (early recognition).

        The class of the highest :meth:`decision_function_prefix` score.
        Novelty detection is not applied: its thresholds are calibrated on
        complete corrections.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels)
            The beginnings of corrections, sampled at ``sampling_rate``.

        Returns
        -------
        y : ndarray of shape (n_trajectories,)
            A known class (an element of ``classes_``) for each query.

        Examples
        --------
        >>> from skpih import DBAPrototypeClassifier
        >>> from skpih.datasets import load_peg_in_hole
        >>> data = load_peg_in_hole()
        >>> clf = DBAPrototypeClassifier().fit(data.data[::2], data.target[::2])
        >>> half = [x[: len(x) // 2] for x in data.data[1::2]]
        >>> accuracy = (clf.predict_prefix(half) == data.target[1::2]).mean()
        """
        scores = self.decision_function_prefix(X)
        return self.classes_[np.argmax(scores, axis=1)]
