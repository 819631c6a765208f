"""
DTW alignment of two corrections and the per-axis distance of Eq. 3
===================================================================

Dynamic time warping matches the samples of two trajectories so that the
summed squared distance of matched samples is as small as possible, keeping
their order. Two corrections of one error type that follow the same strategy
at different speeds then line up sample by sample. This example draws the
warping path between two such corrections and computes the paper's per-axis
similarity measure (Eq. 3), which aligns each positional axis on its own.
"""

import matplotlib.pyplot as plt
import numpy as np

from skpih.datasets import DEFAULT_RANDOM_STATE, make_peg_in_hole
from skpih.metrics import dtw, dtw_path, dtw_per_axis

# %%
# Two corrections of one strategy
# -------------------------------
# The first two corrections of the error type of Figure 2 that lift the peg.
data = make_peg_in_hole(error_types=["x-10_y+10_rx0_ry0_rz0"],
                        random_state=DEFAULT_RANDOM_STATE)
lifts = np.flatnonzero(data.frame["mode"] == "lift")[:2]
a, b = (data.data[i][:, :3] for i in lifts)  # positions only
print(f"lengths {len(a)} and {len(b)} samples "
      f"({len(a) / 100:.1f} s and {len(b) / 100:.1f} s at 100 Hz)")

# %%
# The warping path
# ----------------
# :func:`~skpih.metrics.dtw_path` returns the matched index pairs and the DTW
# distance (the square root of the accumulated squared cost, as in tslearn).
# The path runs from the first samples to the last; it is steep where ``b``
# moves more slowly than ``a``, flat where it moves faster.
path, distance = dtw_path(a, b)
path = np.asarray(path)

cost = ((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=-1)
fig, ax = plt.subplots(figsize=(5, 4.5))
image = ax.imshow(np.sqrt(cost).T * 1e3, origin="lower", cmap="viridis",
                  aspect="auto")
ax.plot(path[:, 0], path[:, 1], color="w", linewidth=1.5)
fig.colorbar(image, ax=ax)
ax.set(xlabel="sample of a", ylabel="sample of b",
       title="distance of samples (mm) and the warping path")
fig.tight_layout()

# %%
# Matched samples
# ---------------
# The height ``z`` of both corrections, ``b`` shifted down for clarity, with
# every 15th matched pair joined by a line. DTW removes differences of timing,
# not of shape: ``b`` lifts the peg less high than ``a``, so the whole
# plateau of ``a`` is matched to the top of ``b``, and the height difference
# stays in the distance.
# heights in mm above the corrections' end point (the peg in the hole), as
# in every figure of trajectories
end = np.median([a[-1, 2], b[-1, 2]])
height_a, height_b = 1e3 * (a[:, 2] - end), 1e3 * (b[:, 2] - end)
offset = 30.0  # mm
fig, ax = plt.subplots(figsize=(8, 3.5))
ax.plot(height_a, color="tab:blue", label="a")
ax.plot(height_b - offset, color="tab:orange", label="b (shifted down 30 mm)")
for i, j in path[::15]:
    ax.plot([i, j], [height_a[i], height_b[j] - offset], color="0.6",
            linewidth=0.6)
ax.set(xlabel="sample", ylabel="height above end [mm]",
       title="DTW matches of the height")
ax.legend()
fig.tight_layout()

# %%
# Eq. 3: one DTW per axis
# -----------------------
# The paper's measure compares the ``x``, ``y`` and ``z`` series separately,
# each with its own alignment, and combines the three distances as
# :math:`\sqrt{d_x^2 + d_y^2 + d_z^2}`. A single axis is a univariate series;
# :func:`~skpih.metrics.dtw_per_axis` computes the three in one pass.
per_axis = np.array([dtw(a[:, [k]], b[:, [k]]) for k in range(3)])
eq3 = dtw_per_axis(a, b)

fig, ax = plt.subplots(figsize=(5, 3))
ax.bar(["$d_x$", "$d_y$", "$d_z$"], 1e3 * per_axis, color="tab:green")
ax.axhline(1e3 * eq3, color="k", linestyle="--", label="Eq. 3")
ax.axhline(1e3 * distance, color="tab:red", linestyle=":", label="dependent DTW")
ax.set(ylabel="distance (mm)", title="per-axis DTW distances")
ax.legend()
fig.tight_layout()

print(f"d_x, d_y, d_z = {np.round(1e3 * per_axis, 2)} mm")
print(f"sqrt of their squares {1e3 * np.sqrt(np.sum(per_axis ** 2)):.3f} mm, "
      f"dtw_per_axis {1e3 * eq3:.3f} mm")
print(f"dependent DTW (one alignment for all axes): {1e3 * distance:.3f} mm")

# %%
# ``dtw_per_axis`` is exactly the combination of the three one-dimensional
# distances, and it can never exceed the dependent DTW: each axis chooses its
# own best alignment, while the dependent DTW must use one alignment for all
# three, and that alignment is also a candidate of every axis. Here the
# height dominates, because the two corrections lift the peg to different
# heights. The distances are large numbers of millimetres because a DTW
# distance accumulates the squared differences of all matched pairs (several
# hundred here); the classifiers compare paths resampled to 150 waypoints,
# which puts all trajectories on the same footing.
