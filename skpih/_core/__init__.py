"""Functions on validated internal arrays (private).

The public modules validate their input once (:mod:`skpih._utils.validation`) and
then call these functions, which do no validation and use plain names:

* :mod:`.quaternion` - geodesic angle, sign continuity, Markley mean;
* :mod:`.rbf` - the RBF path encoding (encode, decode, resample);
* :mod:`.distances` - packing trajectories for the kernels, pairwise matrices
  and the nearest-prototype search of the DTW family;
* :mod:`.averaging` - :class:`~.averaging.AveragingSpec`, the arithmetic mean
  and DBA;
* :mod:`.kmeans` - DTW k-means.

Internal form: float64 C-contiguous ``(n, d)`` arrays; poses with unit,
sign-continuous, scalar-first quaternions in channels 3 to 6. The numba
kernels they call are in :mod:`skpih._kernels`. Benchmarks time
:func:`skpih._kernels.sweep.pair_cost` and :func:`.averaging.dba_core`, the
no-validation entry points.
"""
