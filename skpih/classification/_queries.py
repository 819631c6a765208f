"""Answering queries with a fitted prototype classifier (private).

The mixin :class:`_PrototypeQueries` holds the methods that use a fitted
model: distances to the prototypes (``transform``), class scores and
probabilities, predictions with novelty, and ``score_samples``. They need the
hooks ``_embed_queries``, ``_pairwise``, ``_nearest`` and the fitted
attributes set by ``_PrototypeClassifier._assemble``.
"""

import numpy as np
from scipy.special import softmax
from sklearn.utils.validation import check_is_fitted

from .._utils.layouts import check_table_width, single_trajectory_hint
from .._utils.validation import unwrap_array_like


class _PrototypeQueries:
    """Query methods of a fitted prototype classifier (mixin)."""

    def _check_width(self, X):
        """2-D arrays after a 2-D fit must keep ``n_features_in_`` columns."""
        check_table_width(self, X)

    def _check_query(self, X):
        check_is_fitted(self)
        # the parameters the queries use may have changed since fit
        self._validate_params()
        self._check_params()
        X = unwrap_array_like(X)
        self._check_width(X)
        trajectories, _ = self._check_X(X)
        n_channels = trajectories[0].shape[1]
        if n_channels != self.n_channels_in_:
            raise ValueError(
                f"X has {n_channels} channels, but {type(self).__name__} was "
                f"fitted on trajectories with {self.n_channels_in_} channels."
                + single_trajectory_hint(X, trajectories, self.n_channels_in_)
            )
        return trajectories

    # ------------------------------------------------------------ prediction
    def transform(self, X):
        """Compute the distance of each trajectory to every prototype.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories, with the channel count seen in fit.

        Returns
        -------
        distances : ndarray of shape (n_trajectories, n_prototypes)
            Column ``j`` is the distance to ``prototypes_[j]``.
        """
        return self._pairwise(
            self._embed_queries(self._check_query(X), self.layout_),
            self._embedded, self.layout_,
        )

    def _class_scores(self, X):
        distances = self.transform(X)
        return -np.minimum.reduceat(distances, self._class_starts, axis=1)

    def decision_function(self, X):
        """Negative distance to the nearest prototype of each class.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        scores : ndarray of shape (n_trajectories, n_classes) or \
                (n_trajectories,)
            ``-min_j d(x, p_j)`` over the prototypes of each class (higher
            = closer). With two classes, scikit-learn's binary convention:
            the score of ``classes_[1]`` minus that of ``classes_[0]``,
            positive when the query is closer to ``classes_[1]``. With a
            single class (novelty detection on), one column.
        """
        scores = self._class_scores(X)
        if scores.shape[1] == 2:
            return scores[:, 1] - scores[:, 0]
        return scores

    def predict_proba(self, X):
        """Softmax of the class scores divided by ``temperature_``.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        proba : ndarray of shape (n_trajectories, n_classes)
            ``softmax(-d_c / temperature_)`` over the known classes (novelty
            is not a class here: see :meth:`predict` and
            :meth:`score_samples`).
        """
        return softmax(self._class_scores(X) / self.temperature_, axis=1)

    def predict(self, X):
        """Label of the nearest prototype, or ``novelty_label_`` if novel.

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        y_pred : ndarray of shape (n_trajectories,)
            The class of the nearest prototype. With novelty detection on, a
            query is labelled ``novelty_label_`` instead when it is novel:
            with ``novelty_threshold="auto"``, when its conformal p-value
            (:meth:`novelty_pvalues`) is at most ``novelty_alpha_``; with a
            float threshold, when its novelty score exceeds it (strictly,
            beyond a rounding tolerance).
        """
        queries = self._embed_queries(self._check_query(X), self.layout_)
        if self.novelty_threshold is None:
            indices, _ = self._nearest(queries, self._embedded, self.layout_)
            return self._output_labels[self._prototype_class[indices]]
        classes, scores = self._novelty_scores(queries)
        classes = np.where(self._novel(classes, scores), self.classes_.size,
                           classes)
        return self._output_labels[classes]

    def score_samples(self, X):
        """Negated novelty score (higher = more normal).

        Parameters
        ----------
        X : list of array-like of shape (n_samples_i, n_channels), or \
                array-like of shape (n_trajectories, n_samples, n_channels) \
                or (n_trajectories, n_samples)
            Query trajectories.

        Returns
        -------
        scores : ndarray of shape (n_trajectories,)
            Minus the query's novelty score (``novelty_score``: the distance
            to the nearest prototype, or to the nearest training
            demonstration of that prototype's class). With the conformal
            ``novelty_threshold="auto"`` the score is normalised, divided by
            the scale of that class (``novelty_scales_``), so that scores of
            queries near different classes compare; otherwise it is the raw
            distance. Without novelty detection, minus the distance to the
            nearest prototype. Scores within rounding of zero are zero.
        """
        queries = self._embed_queries(self._check_query(X), self.layout_)
        classes, scores = self._novelty_scores(queries)
        if hasattr(self, "novelty_scales_"):
            scores = scores / self.novelty_scales_[classes]
        return -scores
