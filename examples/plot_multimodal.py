"""
One error type, two correction strategies
=========================================

Human demonstrations of one error type can differ a lot: one operator lifts
the peg over the hole, another slides it along the surface (the
*multiple-modes problem* of the paper). One average cannot follow two
frequent strategies. With ``n_prototypes_per_class=2`` the classifier clusters
each class's corrections by DTW k-means with DBA centroids and keeps one
prototype per cluster.
"""

import matplotlib.pyplot as plt
import numpy as np

from skpih.classification import DBAPrototypeClassifier
from skpih.datasets import DEFAULT_RANDOM_STATE, make_peg_in_hole

# %%
# A class with two strategies
# ---------------------------
# The error type x = +10 mm, y = -10 mm of the simulator's ``adverse``
# preset, whose ten corrections are split between lifting and sliding,
# and a second type so that the classifier has two classes. Sampled at 25 Hz
# instead of 100 Hz to keep the example fast; the strategies are the same.
data = make_peg_in_hole(error_types=["x+10_y-10_rx0_ry0_rz0", "x-10_y-10_rx0_ry0_rz0"],
                        sampling_rate=25.0, random_state=DEFAULT_RANDOM_STATE,
                        preset="adverse")
X, y = data.data, data.target
modes = data.frame["mode"].to_numpy()
bimodal = y == "x+10_y-10_rx0_ry0_rz0"
print(data.frame["mode"][bimodal].value_counts().to_dict())

# %%
# One prototype versus two
# ------------------------
one = DBAPrototypeClassifier(random_state=0).fit(X, y)
two = DBAPrototypeClassifier(n_prototypes_per_class=2, random_state=0).fit(X, y)
print(one.prototypes_.shape, two.prototypes_.shape, two.prototype_labels_)

fig = plt.figure(figsize=(11, 5))
for k, (clf, title) in enumerate(((one, "one prototype"), (two, "two prototypes"))):
    ax = fig.add_subplot(1, 2, k + 1, projection="3d")
    for traj, mode in zip(np.array(X, dtype=object)[bimodal], modes[bimodal]):
        ax.plot(*traj[:, :3].T, linewidth=0.8,
                color="0.55" if mode == "lift" else "tab:green")
    for proto in clf.prototypes_[clf.prototype_labels_ == "x+10_y-10_rx0_ry0_rz0"]:
        ax.plot(*proto[:, :3].T, color="tab:red", linewidth=2.5)
    ax.set(title=title, xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
    ax.tick_params(labelsize=7)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(plt.MaxNLocator(4))
    ax.view_init(elev=15, azim=-70)
fig.suptitle("x = +10 mm, y = -10 mm: lift (grey) and slide (green) "
             "corrections, prototypes in red")
fig.tight_layout()

# %%
# How close is each correction to its class?
# ------------------------------------------
# ``transform`` gives the distance of every correction to every prototype;
# the distance to the nearest prototype of its own class measures how well
# the prototypes represent the class.
own = lambda clf: clf.prototype_labels_ == "x+10_y-10_rx0_ry0_rz0"  # noqa: E731
queries = [traj for traj, b in zip(X, bimodal) if b]
d_one = one.transform(queries)[:, own(one)].min(axis=1)
d_two = two.transform(queries)[:, own(two)].min(axis=1)
cluster = two.transform(queries)[:, own(two)].argmin(axis=1)

fig, ax = plt.subplots(figsize=(6, 3.2))
order = np.argsort(modes[bimodal])
ax.plot(1e3 * d_one[order], "o-", label="one prototype")
ax.plot(1e3 * d_two[order], "s-", label="two prototypes")
ax.set_xticks(range(len(order)), modes[bimodal][order], rotation=45)
ax.set(ylabel="distance to own class (mm)", title="per-axis DTW (Eq. 3)")
ax.legend()
fig.tight_layout()

agreement = max(np.mean(cluster == (modes[bimodal] == "lift")),
                np.mean(cluster != (modes[bimodal] == "lift")))
print(f"clusters agree with the simulated strategies for {agreement:.0%} "
      "of the corrections")
print(f"mean distance to the own class: one prototype {1e3 * d_one.mean():.1f} mm, "
      f"two prototypes {1e3 * d_two.mean():.1f} mm")

# %%
# With one prototype, the DBA average follows one of the lifts and stays far
# from all the slides. With two, k-means separates the lifts from the slides
# (the agreement printed above) and each strategy gets its own average: the
# slides are then almost on their prototype, and the mean distance of the
# class's corrections to their nearest prototype drops sharply. The lifts
# stay the farthest, because the operator lifts the peg to different heights,
# which no single path matches; a lift that happened to lie close to the one
# prototype can end up a little farther from the lift prototype, which
# averages all of them.
