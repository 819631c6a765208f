"""
One error type, two correction strategies
=========================================

Human demonstrations of one error type can differ a lot: one operator lifts
the peg over the hole, another slides it along the surface (the
*multiple-modes problem* of the paper). One average cannot follow two
frequent strategies. With ``n_prototypes_per_class=k`` the classifier
clusters the corrections of every class by DTW k-means with DBA centroids
and keeps one prototype per cluster; ``n_prototypes_per_class="auto"``
chooses the number for each class itself.
"""

import matplotlib.pyplot as plt
import numpy as np

from skpih.classification import DBAPrototypeClassifier
from skpih.datasets import DEFAULT_RANDOM_STATE, make_peg_in_hole
from skpih.plotting import plot_trajectories_3d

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
# One prototype versus three
# --------------------------
# ``n_prototypes_`` holds the number of prototypes of each class (in the
# order of ``classes_``); with ``"auto"``, the number chosen.
one = DBAPrototypeClassifier(random_state=0).fit(X, y)
three = DBAPrototypeClassifier(n_prototypes_per_class=3, random_state=0).fit(X, y)
auto = DBAPrototypeClassifier(n_prototypes_per_class="auto", random_state=0).fit(X, y)
print("three per class:", {str(c): int(k) for c, k in zip(three.classes_, three.n_prototypes_)})
print('"auto" chose:   ', {str(c): int(k) for c, k in zip(auto.classes_, auto.n_prototypes_)})

fig = plt.figure(figsize=(10, 7))
members = [traj for traj, b in zip(X, bimodal) if b]
for k, (clf, title) in enumerate(((one, "one prototype"),
                                  (three, "n_prototypes_per_class=3"))):
    ax = fig.add_subplot(1, 2, k + 1, projection="3d")
    protos = clf.prototypes_[clf.prototype_labels_ == "x+10_y-10_rx0_ry0_rz0"]
    # equal scale on the three axes, millimetres from the corrections' end
    plot_trajectories_3d(members, averages=list(protos), ax=ax,
                         labels=[f"prototype {j + 1}" for j in range(len(protos))],
                         average_styles=[{"color": "tab:red", "linewidth": 2.5}]
                         * len(protos))
    for traj, mode in zip(members, modes[bimodal]):
        if mode != "lift":  # drawn over the grey lines, in metres like them
            ax.plot(*traj[:, :3].T, linewidth=0.8, color="tab:green")
    ax.set_title(title)
    ax.get_legend().remove()
    ax.view_init(elev=15, azim=-70)
fig.suptitle("x = +10 mm, y = \N{MINUS SIGN}10 mm: lift (grey) and slide (green) "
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
d_three = three.transform(queries)[:, own(three)].min(axis=1)
cluster = three.transform(queries)[:, own(three)].argmin(axis=1)

fig, ax = plt.subplots(figsize=(6, 3.2))
order = np.argsort(modes[bimodal])
ax.plot(1e3 * d_one[order], "o-", label="one prototype")
ax.plot(1e3 * d_three[order], "s-", label="three prototypes")
ax.set_xticks(range(len(order)), modes[bimodal][order], rotation=45)
ax.set(ylabel="distance to own class (mm)", title="per-axis DTW (Eq. 3)")
ax.legend()
fig.tight_layout()

lift = np.array([t[:, 2].max() - t[0, 2] for t in queries])  # raise (m)
for c in np.unique(cluster):
    members = cluster == c
    print(f"prototype {c}: {', '.join(sorted(set(modes[bimodal][members])))}, "
          f"raised {1e3 * lift[members].min():.0f}-{1e3 * lift[members].max():.0f} mm")
print(f"mean distance to the own class: one prototype {1e3 * d_one.mean():.1f} mm, "
      f"three {1e3 * d_three.mean():.1f} mm")

# %%
# With one prototype, the DBA average follows one of the lifts and stays far
# from the slides. Three prototypes give each way of correcting its own
# average, as printed above: the slides, the low lifts and the high lifts
# (the simulator draws the raise from 1 to 6 cm), and the mean distance of
# the class's corrections to their nearest prototype drops sharply. The
# price is fewer corrections behind each average, and the second type,
# whose corrections take fewer ways, is split as well. ``"auto"`` chooses
# each class's number by what tells the classes apart, adding prototypes
# only where they change which class is nearest (its rule is stated in
# :class:`~skpih.classification.DBAPrototypeClassifier`, what it chose here
# is printed above); when the number of ways is known, or
# several classes share it, a fixed ``n_prototypes_per_class`` is the
# simpler choice. Keeping every correction instead of averages is
# :class:`~skpih.classification.DTWNeighborsClassifier`.
