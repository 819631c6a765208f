"""
Tuning the classifier with GridSearchCV
=======================================

The classifiers are ordinary scikit-learn estimators, so their
hyper-parameters are tuned with :class:`~sklearn.model_selection.GridSearchCV`.
This example searches the number of RBF kernels (the paper fixes 25)
together with the novelty detection's target false-alarm rate
``novelty_alpha``. Accuracy on known error types cannot choose a novelty
threshold, since rejecting a known correction is always an error; the search
therefore uses :class:`~skpih.model_selection.LeaveTypesOut`, whose test folds
also hold error types left out of training, scored by
:func:`~skpih.metrics.open_set_scorer`.
"""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from sklearn.model_selection import GridSearchCV

from skpih.classification import DBAPrototypeClassifier
from skpih.datasets import DEFAULT_RANDOM_STATE, make_peg_in_hole
from skpih.metrics import open_set_scorer
from skpih.model_selection import LeaveTypesOut

# %%
# A smaller problem
# -----------------
# To keep the search fast: six error types, the recordings at 25 Hz instead
# of 100 Hz, prototypes of 60 waypoints and at most 10 DBA iterations.
error_types = ["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
               "x+10_y0_rx0_ry0_rz0", "x0_y-10_rx0_ry0_rz0",
               "x+10_y+10_rx0_ry0_rz0", "x0_y+10_rx+10_ry0_rz0"]
data = make_peg_in_hole(error_types=error_types, sampling_rate=25.0,
                        random_state=DEFAULT_RANDOM_STATE)
X, y = data.data, data.target
clf = DBAPrototypeClassifier(n_waypoints=60, averaging_params={"max_iter": 10},
                             novelty_threshold="auto")

# %%
# Splits with unseen error types
# ------------------------------
# Every split of :class:`~skpih.model_selection.LeaveTypesOut` leaves one error
# type out of training (the types take turns) and holds out 30 % of every
# other type's corrections. Its test fold thus holds corrections the
# classifier should label with their type and corrections it should reject
# as novel. :func:`~skpih.metrics.open_set_scorer` averages the two
# accuracies, so rejecting everything, or nothing, scores 0.5.
cv = LeaveTypesOut(n_types=1, n_splits=6, test_size=0.3, random_state=0)
for train, test in list(cv.split(X, y))[:2]:
    left_out = [str(t) for t in np.setdiff1d(y[test], y[train])]
    print(f"train {len(train)}, test {len(test)}, left out: {left_out}")

grid = {"n_kernels": [5, 10, 25], "novelty_alpha": [0.05, 0.1, 0.2, 0.4]}
search = GridSearchCV(clf, grid, cv=cv, scoring=open_set_scorer)
search.fit(X, y)

# %%
# The heat map
# ------------
# ``cv_results_`` holds one row per candidate; a pivot gives the grid.
results = pd.DataFrame(search.cv_results_)
table = results.pivot(index="param_n_kernels", columns="param_novelty_alpha",
                      values="mean_test_score")

fig, ax = plt.subplots(figsize=(6, 3.6))
image = ax.imshow(table.to_numpy(), cmap="viridis", vmin=0.5, vmax=1)
for (i, j), value in np.ndenumerate(table.to_numpy()):
    ax.text(j, i, f"{value:.2f}", ha="center", va="center",
            color="k" if value > 0.75 else "w")
ax.set_xticks(range(table.shape[1]), table.columns)
ax.set_yticks(range(table.shape[0]), table.index)
ax.set(xlabel="novelty_alpha", ylabel="n_kernels",
       title="open-set score (mean over the splits)")
fig.colorbar(image, ax=ax)
fig.tight_layout()

print(f"best parameters {search.best_params_}, "
      f"open-set score {search.best_score_:.3f}")

# %%
# A higher ``novelty_alpha`` rejects more corrections: more of the unseen
# type, but more known corrections too; the open-set score weighs both. The
# refitted ``search.best_estimator_`` is trained on all six types, with the
# chosen parameters. To measure the false-alarm rate a chosen
# ``novelty_alpha`` gives on known types, see
# :ref:`sphx_glr_auto_examples_plot_novelty.py`.
