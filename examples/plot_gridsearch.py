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
# To keep the search fast: six error types, the recordings at 25 Hz instead of
# 100 Hz, prototypes of 60 waypoints and at most 10 DBA iterations. The grid
# is 4 kernel counts by 3 thresholds, 3 folds each.
error_types = ["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
               "x+10_y0_rx0_ry0_rz0", "x0_y-10_rx0_ry0_rz0",
               "x+10_y+10_rx0_ry0_rz0", "x0_y+10_rx+10_ry0_rz0"]
data = make_peg_in_hole(error_types=error_types, sampling_rate=25.0,
                        random_state=DEFAULT_RANDOM_STATE)
X, y = data.data, data.target

clf = DBAPrototypeClassifier(n_waypoints=60, max_iter=10)
grid = {
    "n_kernels": [5, 10, 25, 40],
    "novelty_threshold": [None, "auto", 0.005],
}
search = GridSearchCV(clf, grid, cv=StratifiedKFold(3, shuffle=True, random_state=0))
search.fit(X, y)

# %%
# The heat map
# ------------
# ``cv_results_`` holds one row per candidate; a pivot gives the grid.
results = pd.DataFrame(search.cv_results_)
results["threshold"] = results["param_novelty_threshold"].map(
    lambda t: "none" if t is None else str(t))
table = results.pivot(index="param_n_kernels", columns="threshold",
                      values="mean_test_score")[["none", "auto", "0.005"]]

fig, ax = plt.subplots(figsize=(5.5, 4))
image = ax.imshow(table.to_numpy(), cmap="viridis", vmin=0, vmax=1)
for (i, j), value in np.ndenumerate(table.to_numpy()):
    ax.text(j, i, f"{value:.2f}", ha="center", va="center",
            color="k" if value > 0.5 else "w")
ax.set_xticks(range(table.shape[1]), ["none", '"auto"', "5 mm"])
ax.set_yticks(range(table.shape[0]), table.index)
ax.set(xlabel="novelty_threshold", ylabel="n_kernels",
       title="cross-validated accuracy")
fig.colorbar(image, ax=ax)
fig.tight_layout()

print(f"best parameters {search.best_params_}, accuracy {search.best_score_:.3f}")

# %%
# A fixed threshold of 5 mm (the per-axis DTW is in metres) is tighter than
# the distances of many held-out corrections to their own prototype, so it
# rejects known corrections and costs accuracy. The learned ``"auto"``
# thresholds (a quantile of leave-one-out distances, with a margin) reject
# few known corrections. The number of kernels matters little for this
# measure once the prototypes keep the shape of the motion.
