"""The paper's protocol (DBA prototypes + Eq. 3) written with tslearn.

This is the comparison point of benchmark case (6): what a user would write
with tslearn instead of ``skpih.DBAPrototypeClassifier(averaging="dba",
metric="dtw_per_axis")``. It follows the same steps with the same settings:

1. per error type, the positions (channels 0:3) of its training corrections;
2. initial barycenter: the medoid, the trajectory with the smallest sum of
   squared DTW distances to the others (``tslearn.metrics.cdist_dtw``);
3. DBA on the raw positions: ``tslearn.barycenters.dtw_barycenter_averaging``
   with that init (its length is the barycenter's length);
4. the barycenter and every query are normalised to ``n_waypoints`` by the
   RBF encoding (25 kernels). tslearn has no such step, so skpih's private
   ``skpih._core.rbf.resample`` is used for it; it is not a DTW computation and
   costs a few milliseconds;
5. Eq. 3: one 1-D DTW per axis between each query and each prototype
   (``cdist_dtw`` on each channel), ``sqrt(dx^2 + dy^2 + dz^2)``; the
   prediction is the nearest prototype's type.

The quaternions are not used by Eq. 3, so the orientation part of the
prototypes (Markley mean) is not computed here.
"""

import numpy as np


def _positions(trajectory):
    return np.ascontiguousarray(np.asarray(trajectory, dtype=float)[:, :3])


def fit_predict(X_train, y_train, X_test, *, max_iter=30, tol=1e-5, n_kernels=25,
                n_waypoints=150):
    """Fit DBA prototypes per class with tslearn and predict ``X_test`` by Eq. 3.

    Parameters
    ----------
    X_train, X_test : list of ndarray of shape (n_i, 7) or (n_i, 3)
        Poses (or positions); only channels 0:3 are used.
    y_train : array-like of shape (n_train,)
        Error types of ``X_train``.
    max_iter, tol : int, float
        Passed to ``dtw_barycenter_averaging`` (tslearn's ``tol`` is absolute).
    n_kernels, n_waypoints : int
        RBF normalisation of prototypes and queries.

    Returns
    -------
    y_pred : ndarray of shape (n_test,)
    """
    from tslearn.barycenters import dtw_barycenter_averaging
    from tslearn.metrics import cdist_dtw
    from tslearn.utils import to_time_series_dataset

    from skpih._core.rbf import resample

    y_train = np.asarray(y_train)
    classes = np.unique(y_train)
    prototypes = []
    for label in classes:
        demos = [_positions(x) for x, y in zip(X_train, y_train) if y == label]
        dataset = to_time_series_dataset(demos)
        if len(demos) > 1:
            init = demos[int(np.argmin((cdist_dtw(dataset) ** 2).sum(axis=1)))]
            barycenter = dtw_barycenter_averaging(
                dataset, barycenter_size=init.shape[0], init_barycenter=init,
                max_iter=max_iter, tol=tol)
        else:
            barycenter = demos[0]
        prototypes.append(resample(np.ascontiguousarray(barycenter), n_kernels,
                                    n_waypoints, "time", "position"))
    P = np.stack(prototypes)
    Q = np.stack([resample(_positions(x), n_kernels, n_waypoints, "time", "position")
                  for x in X_test])
    squared = sum(cdist_dtw(Q[:, :, k:k + 1], P[:, :, k:k + 1]) ** 2 for k in range(3))
    return classes[np.argmin(squared, axis=1)]
