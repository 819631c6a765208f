"""DBA's accumulation of the samples aligned to each barycenter sample
(numba, private).

The paths are those of :func:`skpih._kernels.paths.align_all`.
:func:`accumulate_barycenter` serves the arithmetic update,
:func:`accumulate_pose_barycenter` QDTW's (positions averaged, quaternions
collected for Markley's method).
"""

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def accumulate_barycenter(barycenter, data, offsets, paths, n_steps):
    """Sums ``(n_b, d)`` and counts ``(n_b,)`` of the aligned samples."""
    n_b, d = barycenter.shape
    sums = np.zeros((n_b, d))
    counts = np.zeros(n_b)
    for k in range(offsets.shape[0] - 1):
        x = data[offsets[k]:offsets[k + 1]]
        for s in range(n_steps[k]):
            i = paths[k, s, 0]
            j = paths[k, s, 1]
            counts[i] += 1.0
            for ch in range(d):
                sums[i, ch] += x[j, ch]
    return sums, counts


@njit(cache=True, nogil=True)
def accumulate_pose_barycenter(n_b, data, offsets, paths, n_steps):
    """Aligned sets of a pose barycenter of ``n_b`` samples.

    Returns ``(position_sums (n_b, 3), quaternions (n_b, c_max, 4),
    weights (n_b, c_max))``: row ``i`` of ``quaternions`` holds the
    quaternions aligned to barycenter sample ``i`` (trajectory by
    trajectory, each along its path from the start), padded with the
    identity at weight 0 up to the largest aligned set ``c_max``.
    """
    counts = np.zeros(n_b, dtype=np.int64)
    for k in range(offsets.shape[0] - 1):
        for s in range(n_steps[k]):
            counts[paths[k, s, 0]] += 1
    position_sums = np.zeros((n_b, 3))
    quaternions = np.zeros((n_b, counts.max(), 4))
    quaternions[:, :, 0] = 1.0
    weights = np.zeros((n_b, counts.max()))
    fill = np.zeros(n_b, dtype=np.int64)
    for k in range(offsets.shape[0] - 1):
        for s in range(n_steps[k] - 1, -1, -1):
            i = paths[k, s, 0]
            row = offsets[k] + paths[k, s, 1]
            for c in range(3):
                position_sums[i, c] += data[row, c]
            for c in range(4):
                quaternions[i, fill[i], c] = data[row, 3 + c]
            weights[i, fill[i]] = 1.0
            fill[i] += 1
    return position_sums, quaternions, weights
