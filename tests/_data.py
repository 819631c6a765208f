"""Test data shared by the test modules.

* random series and poses: :func:`walk`, :func:`random_pose` (unit
  quaternions at random), :func:`curved_pose` (a smooth curve and turn),
  :func:`smooth_pose` (a steady turn),
  :func:`raw_pose` (quaternions of random norm and sign, as a converter must
  accept them);
* labelled demonstrations of a few shapes for the classifiers:
  :func:`make_set`, with the fast settings :data:`FAST` (:func:`fast` adds
  averaging options); :func:`band`, the keyword of a Sakoe-Chiba band;
* hypothesis strategies drawing the *shape* of a data set (number of
  trajectories, lengths, channels, magnitude, kind of each trajectory) and
  filling it from a seeded NumPy generator, so examples are cheap to build and
  still shrink towards small sets: :func:`trajectory_sets`, :func:`windows`;
  helpers :func:`nan_padded`, :func:`flip_signs`;
* :func:`read_csv_exact`: a CSV file read back with every decimal exact.

Seeds are fixed numbers; nothing here depends on the code under test.
"""

import numpy as np
import pandas as pd
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.rbf import rbf_decode, rbf_encode


def read_csv_exact(path):
    """``pandas.read_csv`` with exact decimals: the default from pandas 3.1
    on (which deprecates the option), ``float_precision="round_trip"``
    before it."""
    version = tuple(int(p) for p in pd.__version__.split(".")[:2])
    exact = {} if version >= (3, 1) else {"float_precision": "round_trip"}
    return pd.read_csv(path, **exact)


def walk(rng, n, d=3, scale=1.0):
    """A random walk ``(n, d)``."""
    return scale * np.cumsum(rng.normal(size=(n, d)), axis=0)


def random_pose(rng, n):
    """Pose trajectory ``(n, 7)``: a random walk and a random unit quaternion
    (scalar first) at every sample."""
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return np.hstack([rng.normal(size=(n, 3)).cumsum(axis=0), q])


def curved_pose(rng, n, start=None):
    """A random pose trajectory with a slowly turning orientation."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    positions = rng.normal(size=3) + t * rng.normal(size=3) + 0.1 * np.sin(
        6 * t * rng.normal(size=3))
    rotvec = (rng.normal(scale=0.3, size=3) if start is None else start) + t * \
        rng.normal(scale=0.5, size=3)
    q = Rotation.from_rotvec(rotvec).as_quat(scalar_first=True)
    q *= np.sign(q[:, :1])  # qw > 0: these rotations are below 180 degrees
    return np.hstack([positions, q])


def smooth_pose(rng, n, scale=1.0, turn=2.0):
    """Positions on a random walk, a steady turn of ``turn`` rad about a
    random axis (unit quaternions, scalar first)."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    half = 0.5 * turn * np.linspace(0.0, 1.0, n)
    q = np.column_stack([np.cos(half), np.outer(np.sin(half), axis)])
    return np.hstack([walk(rng, n, 3, scale), q])


# small and fast settings used throughout
FAST = dict(n_kernels=8, n_waypoints=30, averaging_params={"max_iter": 5})
CLASSIFIERS = [DBAPrototypeClassifier, RBFWeightClassifier]


def fast(**averaging_params):
    """:data:`FAST` with more ``averaging_params`` (e.g. ``orientation``)."""
    return dict(FAST, averaging_params={**FAST["averaging_params"],
                                        **averaging_params})


def band(value):
    """The keyword of a Sakoe-Chiba band: an int is a ``radius`` in samples,
    a float a ``window`` fraction of the longer length, None no band."""
    if value is None:
        return {}
    if isinstance(value, (int, np.integer)):
        return {"radius": int(value)}
    return {"window": float(value)}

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



CHANNELS = (1, 3, 7, 12)
MAGNITUDES = (1e-9, 1e-3, 1.0, 1e3, 1e6)
KINDS = ("walk", "smooth", "constant", "duplicate")

# mostly short series; now and then long ones (100 or 500 samples)
lengths = st.one_of(
    st.integers(1, 6), st.integers(1, 30), st.sampled_from([1, 2, 100, 500])
)


def windows(max_radius=5):
    """Sakoe-Chiba bands: None, radii 0..max_radius and 10_000 (ints),
    fractions in [0, 1] (floats); public functions take them through
    :func:`band`."""
    return st.one_of(
        st.none(),
        st.integers(0, max_radius),
        st.sampled_from([0.0, 0.1, 0.5, 1.0, 10_000]),
    )


def raw_pose(rng, n, scale=1.0, smooth=False):
    """Pose trajectory (n, 7): positions, quaternions of random norm and sign.

    ``smooth=True`` rotates steadily about a random axis (a realistic path);
    otherwise every quaternion is random. Norms are in [0.1, 10] and each
    sample's sign is drawn independently: the converter must normalise and
    make them continuous.
    """
    positions = scale * np.cumsum(rng.normal(size=(n, 3)), axis=0)
    if smooth:
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        half = 0.5 * rng.uniform(0.0, 3.0) * np.linspace(0.0, 1.0, n)
        q = np.column_stack([np.cos(half), np.outer(np.sin(half), axis)])
    else:
        q = rng.normal(size=(n, 4))
    q = q * rng.uniform(0.1, 10.0, (n, 1)) * rng.choice([-1.0, 1.0], (n, 1))
    return np.hstack([positions, q])


def _trajectory(rng, kind, n, d, scale, previous):
    if kind == "duplicate" and previous is not None:
        return previous.copy()
    if d == 7:
        traj = raw_pose(rng, n, scale, smooth=kind != "walk")
        if kind == "constant":
            traj[:] = traj[0]
        return traj
    if kind == "smooth":
        s = np.linspace(0.0, 1.0, n)[:, None]
        phase = rng.uniform(0, 2 * np.pi, (1, d))
        return scale * np.sin(2 * np.pi * rng.uniform(0.2, 2.0) * s + phase)
    traj = scale * np.cumsum(rng.normal(size=(n, d)), axis=0)
    if kind == "constant":
        traj[:] = traj[0]
    return traj


@st.composite
def trajectory_sets(draw, min_size=1, max_size=4, channels=CHANNELS,
                    lengths=lengths, kinds=KINDS):
    """A list of float64 trajectories ``(n_i, d)`` of one channel count ``d``."""
    d = draw(st.sampled_from(channels))
    sizes = draw(st.lists(lengths, min_size=min_size, max_size=max_size))
    chosen = [draw(st.sampled_from(kinds)) for _ in sizes]
    scale = draw(st.sampled_from(MAGNITUDES))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    X = []
    for n, kind in zip(sizes, chosen):
        X.append(_trajectory(rng, kind, n, d, scale, X[-1] if X else None))
    return X


def nan_padded(X, extra=2):
    """3-D array ``(len(X), max_n + extra, d)`` padded at the end with NaN."""
    n = max(len(t) for t in X) + extra
    out = np.full((len(X), n, X[0].shape[1]), np.nan)
    for i, t in enumerate(X):
        out[i, : len(t)] = t
    return out


def flip_signs(X, seed):
    """Copies of pose trajectories with the quaternion of random samples negated.

    Non-pose data are returned unchanged (copied).
    """
    rng = np.random.default_rng(seed)
    out = []
    for t in X:
        t = np.array(t, dtype=np.float64, copy=True)
        if t.shape[1] == 7:
            t[:, 3:] *= rng.choice([-1.0, 1.0], (len(t), 1))
        out.append(t)
    return out
