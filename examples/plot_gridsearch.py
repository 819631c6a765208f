"""
Tuning the classifier with GridSearchCV
=======================================

The classifiers are ordinary scikit-learn estimators, so their
hyper-parameters are tuned with :class:`~sklearn.model_selection.GridSearchCV`.
This example searches the number of RBF kernels (the paper fixes 25) together
with the novelty threshold, and shows the cross-validated accuracy as a heat
map. Accuracy counts a correction rejected as novel as an error, so the grid
also shows what a threshold costs on known error types.
"""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from sklearn.model_selection import GridSearchCV, StratifiedKFold

from skpih.classification import DBAPrototypeClassifier
from skpih.datasets import DEFAULT_RANDOM_STATE, make_peg_in_hole

# %%
# A smaller problem
# -----------------
# To keep the search fast: four error types, the recordings at 25 Hz instead
# of 100 Hz, prototypes of 60 waypoints and at most 10 DBA iterations.
error_types = ["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
               "x+10_y0_rx0_ry0_rz0", "x0_y+10_rx+10_ry0_rz0"]
data = make_peg_in_hole(error_types=error_types, sampling_rate=25.0,
                        random_state=DEFAULT_RANDOM_STATE)
X, y = data.data, data.target
clf = DBAPrototypeClassifier(n_waypoints=60, max_iter=10)

# %%
# Which thresholds?
# -----------------
# A float threshold is in the units of the similarity measure, here the
# per-axis DTW of Eq. 3 between paths of 60 waypoints, in metres. To know the
# scale, fit once with ``"auto"`` and read the learned per-class thresholds
# ``thresholds_``; the grid then tries half and all of their median, next to
# no threshold and ``"auto"`` itself.
probe = clf.set_params(novelty_threshold="auto").fit(X, y)
typical = float(np.median(probe.thresholds_))
print(f"learned thresholds (mm): {np.round(1e3 * probe.thresholds_, 1)}")

grid = {
    "n_kernels": [5, 10, 25],
    "novelty_threshold": [None, "auto", typical / 2, typical],
}
cv = StratifiedKFold(3, shuffle=True, random_state=0)
search = GridSearchCV(clf.set_params(novelty_threshold=None), grid, cv=cv)
search.fit(X, y)

# %%
# The heat map
# ------------
# ``cv_results_`` holds one row per candidate; a pivot gives the grid.
names = {None: "none", "auto": '"auto"', typical / 2: f"{500 * typical:.0f} mm",
         typical: f"{1e3 * typical:.0f} mm"}
results = pd.DataFrame(search.cv_results_)
results["threshold"] = [names[t] for t in results["param_novelty_threshold"]]
table = results.pivot(index="param_n_kernels", columns="threshold",
                      values="mean_test_score")[list(names.values())]

fig, ax = plt.subplots(figsize=(6, 3.6))
image = ax.imshow(table.to_numpy(), cmap="viridis", vmin=0, vmax=1)
for (i, j), value in np.ndenumerate(table.to_numpy()):
    ax.text(j, i, f"{value:.2f}", ha="center", va="center",
            color="k" if value > 0.5 else "w")
ax.set_xticks(range(table.shape[1]), table.columns)
ax.set_yticks(range(table.shape[0]), table.index)
ax.set(xlabel="novelty_threshold", ylabel="n_kernels",
       title="cross-validated accuracy")
fig.colorbar(image, ax=ax)
fig.tight_layout()

print(f"best parameters {search.best_params_}, accuracy {search.best_score_:.3f}")

# %%
# On these four types every number of kernels classifies all held-out
# corrections without a threshold, so the search keeps the first candidate,
# 5 kernels (the paper's 25 do as well here). A threshold only costs
# accuracy: half the typical learned threshold rejects many known
# corrections, while the typical threshold and ``"auto"`` reject a few.
# Accuracy on known types can never reward a threshold, because rejecting a known
# correction is always an error, so the best candidate has none or ties with
# a loose one. Choose thresholds on data that contain error types held out of
# training, as in :ref:`sphx_glr_auto_examples_plot_novelty.py`.
