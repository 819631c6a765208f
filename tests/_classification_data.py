"""Shared data and plain reference implementations of the classifier tests.

The references are written out independently of skpih's kernels: a plain
O(n m) DTW dynamic programme, paper Eq. 3 on top of it, and Eq. 1 + Eq. 2 on
RBF weights.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.rbf import rbf_decode, rbf_encode

# small and fast settings used throughout
FAST = dict(n_kernels=8, n_waypoints=30, max_iter=5)
CLASSIFIERS = [DBAPrototypeClassifier, RBFWeightClassifier]

SHAPES = {
    "line": lambda s: np.column_stack([s, 0 * s, 0 * s]),
    "arc": lambda s: np.column_stack(
        [0.5 * np.cos(np.pi * s), 0.5 * np.sin(np.pi * s), -0.5 * s]
    ),
    "lift": lambda s: np.column_stack([0 * s, s, 0.4 * np.sin(np.pi * s)]),
    "dive": lambda s: np.column_stack([-s, -0.5 * s, -0.6 * s ** 2]),
}
AXES = {"line": [0, 0, 1], "arc": [1, 0, 0], "lift": [0, 1, 0], "dive": [1, 1, 0]}


def make_set(shapes, n_per_class, seed=0, pose=False, noise=0.01):
    """Noisy, time-warped, variable-length demonstrations of each shape."""
    rng = np.random.default_rng(seed)
    X, y = [], []
    for label in shapes:
        for _ in range(n_per_class):
            n = int(rng.integers(35, 60))
            s = np.linspace(0.0, 1.0, n) ** rng.uniform(0.8, 1.25)
            traj = SHAPES[label](s) + noise * rng.standard_normal((n, 3))
            if pose:
                axis = np.asarray(AXES[label], float)
                rotvec = np.outer(0.8 * s, axis / np.linalg.norm(axis))
                q = Rotation.from_rotvec(rotvec).as_quat(scalar_first=True)
                q *= rng.choice([-1.0, 1.0])  # quaternion sign is arbitrary
                traj = np.hstack([traj, q])
            X.append(traj)
            y.append(label)
    return X, np.asarray(y)


def resampled(traj, n_kernels, n_waypoints):
    return rbf_decode(rbf_encode(traj, n_kernels), n_waypoints)


def dtw_reference(a, b):
    """Plain dynamic programme of 1-D DTW (sqrt of the squared-cost sum)."""
    n, m = len(a), len(b)
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            acc[i, j] = (a[i - 1] - b[j - 1]) ** 2 + min(
                acc[i - 1, j - 1], acc[i - 1, j], acc[i, j - 1])
    return np.sqrt(acc[n, m])


def dtw_reference_nd(a, b):
    """Plain dynamic programme of dependent DTW over all channels."""
    n, m = len(a), len(b)
    cost = ((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=2)
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            acc[i, j] = cost[i - 1, j - 1] + min(
                acc[i - 1, j - 1], acc[i - 1, j], acc[i, j - 1])
    return np.sqrt(acc[n, m])


def per_axis_dtw(a, b):
    """Paper Eq. 3 with the reference 1-D DTW on each positional axis."""
    return np.sqrt(sum(dtw_reference(a[:, k], b[:, k]) ** 2 for k in range(3)))


def rbf_sm(wa, wb, orientation_weight=1.0):
    """Paper Eq. 1 + Eq. 2 on RBF weights, written out."""
    eq1 = np.sqrt(np.sum((wa[:, :3] - wb[:, :3]) ** 2))
    if wa.shape[1] == 3:
        return eq1
    qa = wa[:, 3:] / np.linalg.norm(wa[:, 3:], axis=1, keepdims=True)
    qb = wb[:, 3:] / np.linalg.norm(wb[:, 3:], axis=1, keepdims=True)
    theta = 2 * np.arccos(np.minimum(1.0, np.abs(np.sum(qa * qb, axis=1))))
    return eq1 + orientation_weight * np.sqrt(np.sum(theta ** 2))
