"""Distances between trajectories: the DTW family and nearest-prototype search.

* :func:`dtw`, :func:`dtw_path`: dependent multivariate DTW (tslearn's
  convention: square root of the accumulated squared Euclidean cost);
* :func:`dtw_per_axis`: one 1-D DTW per positional axis (Eq. 3 of the paper);
* :func:`qdtw`: DTW on poses with a geodesic orientation cost;
* :func:`cdist_dtw`: pairwise matrices of any of them, parallel with joblib;
* :func:`lb_keogh`: the LB_Keogh lower bound of :func:`dtw`;
* :func:`nearest_prototypes`: nearest-prototype search with lower bounds and
  early abandoning;
* :func:`rbf_weight_distance`, :func:`cdist_rbf_weight`: the distance between
  RBF weights of Eq. 1 + Eq. 2 of the paper;
* :func:`open_set_score`, :func:`open_set_scorer`: how well a classifier with
  novelty detection recognises known error types and rejects unseen ones
  (with :class:`skpih.model_selection.LeaveTypesOut`).

Fast paths (numba, ``cache=True``, GIL released):

* every distance runs an anti-diagonal wavefront (the cells of one
  anti-diagonal are independent, so the loop over them vectorises) in
  O(min(n, m)) memory; with a window only the band is visited, O(n * r);
* :func:`cdist_dtw` runs each row against up to 8 columns *of the same
  length* in one sweep, so sets of equal-length series are fastest; call it
  once on a set rather than :func:`dtw` in a loop (each public call pays
  ~20-50 us of input validation); ``n_jobs`` splits rows over threads;
* :func:`nearest_prototypes` with ``return_n_computed=True`` reports the DTW
  recurrences actually run per query, ``prune=False`` is the exhaustive
  baseline.
"""

from ._open_set import open_set_score, open_set_scorer
from ._search import nearest_prototypes
from .dtw import cdist_dtw, dtw, dtw_path, dtw_per_axis, lb_keogh, qdtw
from .rbf_weight import cdist_rbf_weight, rbf_weight_distance

__all__ = [
    "cdist_dtw",
    "cdist_rbf_weight",
    "dtw",
    "dtw_path",
    "dtw_per_axis",
    "lb_keogh",
    "nearest_prototypes",
    "open_set_score",
    "open_set_scorer",
    "qdtw",
    "rbf_weight_distance",
]
