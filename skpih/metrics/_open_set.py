"""Open-set recognition scores: known types recognised, unseen ones rejected."""

import numpy as np
from sklearn.utils.validation import check_array, check_is_fitted, column_or_1d

__all__ = ["open_set_score", "open_set_scorer"]


def open_set_score(y_true, y_pred, *, known_labels, novelty_label):
    """Balanced accuracy over corrections of known and of unseen types.

    A correction whose type is in ``known_labels`` counts as correct when
    predicted as its own type (predicting it novel is an error); one of any
    other type counts as correct when predicted ``novelty_label``. The score
    is the mean of the two groups' accuracies, so a classifier that rejects
    everything, or nothing, scores at most 0.5 when both groups are present;
    with one group only, it is that group's accuracy.

    Parameters
    ----------
    y_true : array-like of shape (n_samples,)
        True error types.
    y_pred : array-like of shape (n_samples,)
        Predicted labels: known types or ``novelty_label``.
    known_labels : array-like
        The types the classifier was trained on (its ``classes_``).
    novelty_label : object
        The label the classifier predicts for novel corrections (its
        ``novelty_label_``).

    Returns
    -------
    score : float
        In [0, 1].

    Examples
    --------
    >>> from skpih.metrics import open_set_score
    >>> y_true = ["a", "a", "b", "c", "c"]  # "c" was not in training
    >>> y_pred = ["a", "novel", "b", "novel", "a"]
    >>> open_set_score(y_true, y_pred, known_labels=["a", "b"],
    ...                novelty_label="novel")  # (2/3 + 1/2) / 2
    0.5833...
    """
    y_true, y_pred = (
        column_or_1d(check_array(y, ensure_2d=False, dtype=None,
                                 ensure_min_samples=0, input_name=name))
        for y, name in ((y_true, "y_true"), (y_pred, "y_pred")))
    if y_true.shape != y_pred.shape:
        raise ValueError(
            f"y_true and y_pred have different lengths: {y_true.size} and "
            f"{y_pred.size}."
        )
    if y_true.size == 0:
        raise ValueError("y_true is empty: there is nothing to score.")
    known = np.isin(y_true, np.asarray(known_labels, dtype=object))
    if any(bool(np.asarray(label == novelty_label).all())
           for label in np.unique(np.asarray(known_labels, dtype=object))):
        raise ValueError(
            f"novelty_label={novelty_label!r} is one of known_labels; it must "
            "differ from every known type."
        )
    correct = np.where(known, y_pred == y_true,
                       np.array([p == novelty_label for p in y_pred], bool))
    groups = [correct[mask].mean() for mask in (known, ~known) if mask.any()]
    return float(np.mean(groups))


def open_set_scorer(estimator, X, y):
    """Scorer of :func:`open_set_score` for ``scoring=`` in scikit-learn.

    Known types are the fitted classifier's ``classes_`` and novel
    corrections those it labels ``novelty_label_``; use it with
    :class:`skpih.model_selection.LeaveTypesOut`, whose test folds hold
    both. The classifier (or a ``Pipeline`` ending in one) must have
    novelty detection on (a ``novelty_threshold``).

    Parameters
    ----------
    estimator : fitted classifier or Pipeline
        A skpih prototype classifier, or a pipeline whose last step is one.
    X : list of array-like
        Test trajectories.
    y : array-like of shape (n_trajectories,)
        Their true types, some possibly unseen in training.

    Returns
    -------
    score : float
        :func:`open_set_score` of ``estimator.predict(X)``.

    Examples
    --------
    >>> from sklearn.model_selection import cross_val_score
    >>> from skpih.classification import RBFWeightClassifier
    >>> from skpih.datasets import make_peg_in_hole
    >>> from skpih.metrics import open_set_scorer
    >>> from skpih.model_selection import LeaveTypesOut
    >>> data = make_peg_in_hole(n_corrections=6, random_state=0, error_types=[
    ...     "x-10_y+10_rx0_ry0_rz0", "x+10_y0_rx0_ry0_rz0",
    ...     "x0_y0_rx0_ry0_rz-10", "x0_y+10_rx+10_ry0_rz0"])
    >>> clf = RBFWeightClassifier(novelty_threshold="auto", novelty_alpha=0.2)
    >>> scores = cross_val_score(clf, data.data, data.target,
    ...                          cv=LeaveTypesOut(n_splits=4, random_state=0),
    ...                          scoring=open_set_scorer)
    >>> scores.shape
    (4,)
    >>> bool(scores.mean() > 0.5)  # better than rejecting all or nothing
    True
    """
    final = estimator[-1] if hasattr(estimator, "steps") else estimator
    check_is_fitted(final)
    label = getattr(final, "novelty_label_", None)
    if label is None:
        raise ValueError(
            "open_set_scorer needs a classifier with novelty detection (a "
            f"fitted novelty_label_); {type(final).__name__} has none. Set "
            "novelty_threshold='auto' or a float."
        )
    return open_set_score(y, estimator.predict(X), known_labels=final.classes_,
                          novelty_label=label)
