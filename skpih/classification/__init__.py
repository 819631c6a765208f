"""Classifiers of demonstrated trajectories.

The two classifiers compared in the paper (section 2.3), and a k-nearest-
neighbours classifier, as scikit-learn estimators on one shared base:

* :class:`DBAPrototypeClassifier` - each class is represented by its DBA (or
  arithmetic-mean) average trajectory; a query is compared with it by DTW,
  by default the per-axis DTW of Eq. 3 (the paper's best configuration).
* :class:`RBFWeightClassifier` - prototypes as above, but prototypes and
  queries are compared through their RBF weights, Eq. 1 + Eq. 2;
* :class:`DTWNeighborsClassifier` - a vote of the nearest training
  demonstrations under DTW, with an exact pruned search.

All can hold several prototypes per class (DTW k-means inside each class),
reject samples of unknown error types (``novelty_threshold``), recognise
unfinished corrections (``predict_prefix``), learn incrementally
(``partial_fit``) and work inside ``Pipeline``, ``cross_val_score`` and
``GridSearchCV``.
"""

from ..exceptions import InconsistentVersionWarning
from ._dtw import DBAPrototypeClassifier
from ._neighbors import DTWNeighborsClassifier
from ._rbf import RBFWeightClassifier

__all__ = [
    "DBAPrototypeClassifier",
    "DTWNeighborsClassifier",
    "RBFWeightClassifier",
    "InconsistentVersionWarning",
]
