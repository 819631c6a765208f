"""Numba kernels of DTW barycenter averaging (private).

One call aligns every trajectory to the current barycenter and accumulates
what the DBA update needs, so an iteration is a single compiled call. The
trajectories come concatenated in ``data`` (float64, C-contiguous) with
``offsets`` (int64, ``offsets[k]:offsets[k + 1]`` are the rows of trajectory
``k``) and ``radii`` (int64 Sakoe-Chiba radius per trajectory, ``-1`` = no
window). The alignments come from the DTW kernels of
:mod:`skpih.metrics._kernels`, with the barycenter as the first series, so
path column 0 indexes the barycenter (tslearn's convention).

Nothing here is compiled at import: no eager signatures.
"""

import numpy as np
from numba import njit

from .metrics._kernels import _acc_cost_pose, _acc_cost_sqeuclidean, _backtrack


@njit(cache=True, nogil=True)
def _dba_accumulate(barycenter, data, offsets, radii):
    """Sums and counts of the samples aligned to each barycenter sample.

    Returns ``(sums (n_b, d), counts (n_b,), costs (n_traj,))``; ``costs``
    are the accumulated (squared) DTW costs of the alignments.
    """
    n_b, d = barycenter.shape
    n_traj = offsets.shape[0] - 1
    sums = np.zeros((n_b, d))
    counts = np.zeros(n_b)
    costs = np.empty(n_traj)
    for k in range(n_traj):
        x = data[offsets[k]:offsets[k + 1]]
        acc = _acc_cost_sqeuclidean(barycenter, x, radii[k])
        costs[k] = acc[n_b - 1, x.shape[0] - 1]
        path = _backtrack(acc)
        for p in range(path.shape[0]):
            i = path[p, 0]
            j = path[p, 1]
            counts[i] += 1.0
            for c in range(d):
                sums[i, c] += x[j, c]
    return sums, counts, costs


@njit(cache=True, nogil=True)
def _qdba_accumulate(barycenter, data, offsets, radii, orientation_weight):
    """Aligned sets of a pose barycenter under QDTW.

    Returns ``(position_sums (n_b, 3), quaternions (n_b, c_max, 4),
    weights (n_b, c_max), costs (n_traj,))``: row ``i`` of ``quaternions``
    holds the quaternions aligned to barycenter sample ``i``, padded with the
    identity at weight 0 up to the largest aligned set ``c_max``.
    """
    n_b = barycenter.shape[0]
    n_traj = offsets.shape[0] - 1
    costs = np.empty(n_traj)
    n_max_path = 0
    for k in range(n_traj):
        n_max_path += n_b + offsets[k + 1] - offsets[k] - 1
    # (barycenter index, row in data) of every path step of every trajectory
    steps = np.empty((n_max_path, 2), dtype=np.int64)
    counts = np.zeros(n_b, dtype=np.int64)
    n_steps = 0
    for k in range(n_traj):
        x = data[offsets[k]:offsets[k + 1]]
        acc = _acc_cost_pose(barycenter, x, radii[k], orientation_weight)
        costs[k] = acc[n_b - 1, x.shape[0] - 1]
        path = _backtrack(acc)
        for p in range(path.shape[0]):
            steps[n_steps, 0] = path[p, 0]
            steps[n_steps, 1] = offsets[k] + path[p, 1]
            counts[path[p, 0]] += 1
            n_steps += 1
    position_sums = np.zeros((n_b, 3))
    quaternions = np.zeros((n_b, counts.max(), 4))
    quaternions[:, :, 0] = 1.0
    weights = np.zeros((n_b, counts.max()))
    fill = np.zeros(n_b, dtype=np.int64)
    for s in range(n_steps):
        i = steps[s, 0]
        row = steps[s, 1]
        for c in range(3):
            position_sums[i, c] += data[row, c]
        for c in range(4):
            quaternions[i, fill[i], c] = data[row, 3 + c]
        weights[i, fill[i]] = 1.0
        fill[i] += 1
    return position_sums, quaternions, weights, costs
