"""Distances between trajectories: the DTW family and nearest-prototype search.

* :func:`dtw`, :func:`dtw_path`: dependent multivariate DTW (tslearn's
  convention: square root of the accumulated squared Euclidean cost);
* :func:`dtw_per_axis`: one 1-D DTW per positional axis (Eq. 3 of the paper);
* :func:`qdtw`: DTW on poses with a geodesic orientation cost;
* :func:`cdist_dtw`: pairwise matrices of any of them, parallel with joblib;
* :func:`lb_keogh`: the LB_Keogh lower bound of :func:`dtw`;
* :func:`nearest_prototypes`: nearest-prototype search with lower bounds and
  early abandoning.
"""

from ._search import nearest_prototypes
from .dtw import cdist_dtw, dtw, dtw_path, dtw_per_axis, lb_keogh, qdtw

__all__ = [
    "cdist_dtw",
    "dtw",
    "dtw_path",
    "dtw_per_axis",
    "lb_keogh",
    "nearest_prototypes",
    "qdtw",
]
