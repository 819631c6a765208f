"""
RBF path encoding of a correction
=================================

The paper encodes every correction trajectory with 25 equidistant Gaussian
kernels and decodes the encoding at 150 waypoints, which gives paths of one
common length (its section 2.2). This example shows the three pieces on one
simulated correction: the kernels, the weights the least-squares fit gives
them, and the decoded path, under the time parametrisation (skpih's default
and its reading of the paper's "time-independent path") and
under the arc-length parametrisation.
"""

# sphinx_gallery_thumbnail_number = 2
import matplotlib.pyplot as plt
import numpy as np

from skpih.datasets import DEFAULT_RANDOM_STATE, make_peg_in_hole
from skpih.rbf import rbf_decode, rbf_encode

# %%
# One correction
# --------------
# The error type of the paper's Figure 2 (peg tip at x = -10 mm, y = +10 mm,
# no rotation). The data of one type do not depend on which other types are
# simulated, so these are exactly the corrections of the embedded data set.
data = make_peg_in_hole(error_types=["x-10_y+10_rx0_ry0_rz0"],
                        random_state=DEFAULT_RANDOM_STATE)
correction = data.data[0]
mode = data.frame["mode"][0]
print(f"{len(correction)} samples at 100 Hz, correction strategy {mode!r}")

# %%
# The kernels
# -----------
# Decoding the identity matrix as weights evaluates each kernel on its own:
# column ``k`` of the result is the normalised kernel :math:`\varphi_k(s)`
# at the 150 waypoints. The kernels sum to one at every ``s``.
n_kernels, n_waypoints = 25, 150
s = np.linspace(0.0, 1.0, n_waypoints)
kernels = rbf_decode(np.eye(n_kernels), n_waypoints=n_waypoints, layout="generic")
centres = np.linspace(0.0, 1.0, n_kernels)

fig, ax = plt.subplots(figsize=(7, 2.8))
ax.plot(s, kernels, color="tab:gray", linewidth=0.8)
ax.plot(s, kernels.sum(axis=1), color="k", linestyle="--", label="sum")
ax.set(xlabel="path parameter s", ylabel=r"$\varphi_k(s)$",
       title=f"{n_kernels} normalised Gaussian kernels")
ax.legend(loc="center right")
fig.tight_layout()

# %%
# Weights and decoded path
# ------------------------
# With the time parametrisation sample ``i`` of ``n`` sits at
# ``s = i / (n - 1)``. Because the kernels are normalised, each weight is a
# value of the path's scale, and the weights plotted at their kernels'
# centres scatter around the path: neighbouring kernels overlap, so the least
# squares fit trades one weight against the next. The height ``z`` shows the
# lift of the peg; the flat parts at both ends are the operator holding still.
weights = rbf_encode(correction, n_kernels=n_kernels, parametrization="time")
decoded = rbf_decode(weights, n_waypoints=n_waypoints)
s_samples = np.linspace(0.0, 1.0, len(correction))

# positions in mm from the correction's end point (the peg in the hole), as
# in every figure of trajectories: x from the hole axis, height above the
# inserted pose
end = correction[-1, :3]
fig, axes = plt.subplots(1, 2, figsize=(9, 3.4), sharex=True)
for ax, channel, name in zip(axes, (0, 2), ("x [mm]", "height above end [mm]")):
    ax.plot(s_samples, 1e3 * (correction[:, channel] - end[channel]),
            color="tab:gray", linewidth=5, alpha=0.4, label="samples")
    ax.plot(s, 1e3 * (decoded[:, channel] - end[channel]), color="tab:red",
            label="decoded")
    ax.plot(centres, 1e3 * (weights[:, channel] - end[channel]), "o", color="k",
            markersize=3, label="weights")
    ax.set(xlabel="s (time)", ylabel=name)
axes[0].legend()
fig.suptitle("RBF encoding of one correction (25 kernels, 150 waypoints)")
fig.tight_layout()

# %%
# Time versus arc length
# ----------------------
# Waypoints equidistant in time pile up where the arm moves slowly: at the
# start and end, where the operator dwells. The paper's discussion notes this
# point accumulation. Under the arc-length parametrisation the waypoints are
# equidistant along the positional path instead.
by_length = rbf_decode(
    rbf_encode(correction, n_kernels=n_kernels, parametrization="arc_length"),
    n_waypoints=n_waypoints,
)

fig, ax = plt.subplots(figsize=(7, 3.6))
for path, label, marker in ((decoded, "time", "o"), (by_length, "arc length", "x")):
    ax.plot(1e3 * (path[:, 0] - end[0]), 1e3 * (path[:, 2] - end[2]), marker,
            markersize=3, label=f"{label} waypoints")
ax.set(xlabel="x [mm]", ylabel="height above end [mm]",
       title="150 waypoints in the x-z plane")
ax.legend()
fig.tight_layout()


def near_ends(path, radius=1e-3):
    """Fraction of waypoints within ``radius`` metres of the start or end."""
    position = path[:, :3]
    d_start = np.linalg.norm(position - position[0], axis=1)
    d_end = np.linalg.norm(position - position[-1], axis=1)
    return np.mean(np.minimum(d_start, d_end) < radius)


# %%
# How faithful is the encoding?
# -----------------------------
# Decoding at as many waypoints as there are samples puts the waypoints at the
# samples' parameters, so the two can be compared sample by sample.
reconstruction = rbf_decode(weights, n_waypoints=len(correction))
error_mm = 1e3 * np.linalg.norm(reconstruction[:, :3] - correction[:, :3], axis=1)
print(f"waypoints within 1 mm of the start or end pose: "
      f"time {near_ends(decoded):.0%}, arc length {near_ends(by_length):.0%}")
print(f"largest position error of the 25-kernel encoding: {error_mm.max():.2f} mm")

# %%
# With the time parametrisation a large share of the 150 waypoints sits at
# the two end poses, several times more than under arc length: this is the
# extra weight the paper's similarity measures give to the start (the error
# pose, which identifies the error type) and to the end. The largest position
# error of the 25-kernel encoding is well below the 10 mm offsets that tell
# the error types apart: the encoding smooths the hand tremor and the sharpest
# turns, and keeps the shape of the motion.
