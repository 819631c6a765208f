"""
One error type, two correction strategies
=========================================

Human demonstrations of one error type can differ a lot: one operator lifts
the peg over the hole, another slides it along the surface (the
*multiple-modes problem* of the paper). One average cannot follow two
frequent strategies. With ``n_prototypes_per_class="auto"`` the classifier
chooses, for every class, how many ways its corrections take, then
clusters them by DTW k-means with DBA centroids and keeps one prototype per
cluster. A fixed ``n_prototypes_per_class=k`` gives every class ``k``.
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
# One prototype versus "auto"
# ---------------------------
# ``n_prototypes_`` holds the number chosen for each class (in the order of
# ``classes_``).
one = DBAPrototypeClassifier(random_state=0).fit(X, y)
two = DBAPrototypeClassifier(n_prototypes_per_class="auto", random_state=0).fit(X, y)
print({str(c): int(k) for c, k in zip(two.classes_, two.n_prototypes_)})

fig = plt.figure(figsize=(10, 7))
members = [traj for traj, b in zip(X, bimodal) if b]
for k, (clf, title) in enumerate(((one, "one prototype"),
                                  (two, 'n_prototypes_per_class="auto"'))):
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
d_two = two.transform(queries)[:, own(two)].min(axis=1)
cluster = two.transform(queries)[:, own(two)].argmin(axis=1)

fig, ax = plt.subplots(figsize=(6, 3.2))
order = np.argsort(modes[bimodal])
ax.plot(1e3 * d_one[order], "o-", label="one prototype")
ax.plot(1e3 * d_two[order], "s-", label='"auto"')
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
      f"'auto' {1e3 * d_two.mean():.1f} mm")

# %%
# With one prototype, the DBA average follows one of the lifts and stays far
# from the slides. ``"auto"`` gives this class one prototype per way its
# corrections take, as printed above: the slides, and lifts of different
# heights (the simulator draws the raise from 1 to 6 cm), each cluster of at
# least two corrections. k-means from that partition gives each way its own
# average, and the mean distance of the class's corrections to their nearest
# prototype drops sharply. A class whose corrections take one way keeps one
# prototype: splitting it would only halve the corrections each average
# rests on. How ``"auto"`` chooses is stated in
# :class:`~skpih.classification.DBAPrototypeClassifier`. When the number of
# ways is known, or several classes share it, a fixed
# ``n_prototypes_per_class`` is the simpler choice.
