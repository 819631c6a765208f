"""
Arithmetic mean versus DBA: the paper's Figure 2
================================================

The paper's Figure 2 shows the ten corrections of the error type with the peg
tip at x = -10 mm, y = +10 mm (no rotation), with two averages: the
arithmetic mean of the RBF-resampled paths (blue, dotted) and the DTW
barycenter average, DBA (red, solid). The operator did not always raise the arm in
the same way: most corrections lift the peg alike, "three lower thin paths"
take a lower route. This example rebuilds the figure on the simulated data
(the default preset, whose corrections follow Figure 2) and measures how well
each average represents the corrections.
"""

import matplotlib.pyplot as plt
import numpy as np

from skpih.barycenters import dba, mean_trajectory
from skpih.datasets import DEFAULT_RANDOM_STATE, make_peg_in_hole
from skpih.metrics import dtw
from skpih.plotting import plot_figure2
from skpih.rbf import rbf_decode, rbf_encode

# %%
# The corrections
# ---------------
# The data of one type do not depend on which other types are simulated, so
# these are the ten corrections of the embedded data set for this type.
data = make_peg_in_hole(error_types=["x-10_y+10_rx0_ry0_rz0"],
                        random_state=DEFAULT_RANDOM_STATE)
X = data.data
modes = data.frame["mode"].to_numpy()
print(data.frame["mode"].value_counts().to_dict())

# %%
# The two averages
# ----------------
# :func:`~skpih.barycenters.mean_trajectory` resamples every correction to 150
# waypoints with 25 RBF kernels and averages waypoint by waypoint (positions
# arithmetically, quaternions by Markley's method).
# :func:`~skpih.barycenters.dba` averages the raw positions by DBA, then
# normalises the result to 150 waypoints; the orientation is the Markley mean
# as in the first approach. ``return_cost=True`` also gives the sum of
# squared DTW distances after every iteration.
# :func:`~skpih.plotting.plot_figure2` computes both and draws them in three
# views: the 3-D view of the paper's figure, the positions from above, and
# the height over the (normalised) time, where the two averages part. Every
# view measures positions in millimetres from the corrections' end point,
# the peg in the hole: the height is the height above the inserted pose.
mean = mean_trajectory(X)
barycenter, costs = dba(X, return_cost=True)

figure = plot_figure2(data)

# %%
# Heights by strategy
# -------------------
# The height over the path parameter, with the corrections coloured by the
# way the simulated operator took: a raise of 3 to 4 cm in most corrections,
# a lower path of 2 to 3 cm in the others (green), at different speeds and
# with different pauses. The height is measured as in the figure above,
# above the corrections' end point. Waypoint ``k`` of one
# correction and waypoint ``k`` of another are at different stages of their
# motions, so the arithmetic mean is a smooth hump between all of them that
# no correction follows. DBA averages samples that DTW has matched: it keeps
# the length of its initial trajectory (the medoid) and moves towards the
# corrections that resemble it.

s = np.linspace(0.0, 1.0, 150)
end = np.median([traj[-1, 2] for traj in X])     # height of the inserted pose
fig, ax = plt.subplots(figsize=(8, 3.8))
for traj, mode in zip(X, modes):
    path = rbf_decode(rbf_encode(traj), n_waypoints=150)
    ax.plot(s, 1e3 * (path[:, 2] - end), linewidth=0.8,
            color="0.55" if mode == "lift" else "tab:green")
ax.plot([], [], color="0.55", label="corrections that lift")
ax.plot([], [], color="tab:green", label="lower paths")
ax.plot(s, 1e3 * (barycenter[:, 2] - end), "r-", linewidth=2.5, label="DBA")
ax.plot(s, 1e3 * (mean[:, 2] - end), "b:", linewidth=2.5,
        label="arithmetic mean")
ax.set(xlabel="path parameter s", ylabel="height above end [mm]")
ax.legend(loc="upper right", fontsize="small")
fig.tight_layout()

# %%
# DBA converges
# -------------
# Every DBA update can only lower the sum of squared DTW distances between
# the average and the corrections; it stops when the relative decrease falls
# below ``tol``.
fig, ax = plt.subplots(figsize=(5, 3))
ax.plot(np.arange(1, len(costs) + 1), costs, "o-")
ax.set(xlabel="iteration", ylabel="sum of squared DTW distances (m²)",
       title="DBA cost")
fig.tight_layout()

# %%
# Which average represents the corrections?
# -----------------------------------------
# For every correction, the DTW distance of its positions to each average.
positions = [traj[:, :3] for traj in X]
d_mean = np.array([dtw(p, mean[:, :3]) for p in positions])
d_dba = np.array([dtw(p, barycenter[:, :3]) for p in positions])
closer = int(np.sum(d_dba < d_mean))
print(f"median DTW distance to the arithmetic mean {1e3 * np.median(d_mean):.1f} mm, "
      f"to DBA {1e3 * np.median(d_dba):.1f} mm")
print(f"corrections closer to the DBA average than to the mean: {closer} of {len(X)}")

# %%
# The two averages represent different corrections. DBA, started from the
# medoid, follows the majority of corrections that lift the peg alike: most
# of them are closer to it than to the arithmetic mean, which is a compromise
# between the raises and the lower paths. The lower paths are far from both,
# so the median distances are close. This is the paper's finding for
# Figure 2: DBA represents the typical correction better. But where the
# demonstrations spread over several strategies, no single average
# represents them all: that is the multiple-modes problem, and
# :ref:`sphx_glr_auto_examples_plot_multimodal.py` gives such a class one
# prototype per strategy.
