"""Shared hypothesis strategies and helpers for the robustness suite (issue 7).

The strategies draw the *shape* of a data set (number of trajectories,
lengths, channel count, magnitude, kind of each trajectory) with hypothesis
and fill it from a seeded NumPy generator, so examples are cheap to build
and still shrink towards small sets and short trajectories.

* :func:`trajectory_sets` - sets of 1 to ``max_size`` trajectories, lengths
  varying within a set (mostly short, sometimes 100 or 500 samples), 1, 3, 7
  or 12 channels, magnitudes 1e-9 to 1e6, constant and duplicated
  trajectories; for 7 channels the quaternions have random norms and random
  signs at every sample.
* :func:`windows` - Sakoe-Chiba windows: none, 0, small radii, fractions and
  radii far longer than any series.
* :func:`nan_padded`, :func:`flip_signs`, :func:`random_pose` - helpers.
"""

import numpy as np
from hypothesis import strategies as st

CHANNELS = (1, 3, 7, 12)
MAGNITUDES = (1e-9, 1e-3, 1.0, 1e3, 1e6)
KINDS = ("walk", "smooth", "constant", "duplicate")

# mostly short series; now and then the long ones of issue 7
lengths = st.one_of(
    st.integers(1, 6), st.integers(1, 30), st.sampled_from([1, 2, 100, 500])
)


def windows(max_radius=5):
    """Windows: None, 0, 1..max_radius, fractions in [0, 1], 10_000."""
    return st.one_of(
        st.none(),
        st.integers(0, max_radius),
        st.sampled_from([0.0, 0.1, 0.5, 1.0, 10_000]),
    )


def random_pose(rng, n, scale=1.0, smooth=False):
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
        traj = random_pose(rng, n, scale, smooth=kind != "walk")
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
