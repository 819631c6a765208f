"""
RBF weights as features of a tabular model
==========================================

The RBF encoding turns a correction of any length into the same 25 x 7
weights. ``RBFWeightEncoder(flatten=True)`` lays them out as one row of 175
numbers, so any tabular scikit-learn estimator can learn from them: here a
``StandardScaler`` and a ``LogisticRegression`` in one ``Pipeline``, next to
the paper's nearest-prototype classifier on the same weights (Eq. 1 + 2),
under the same cross-validation.
"""

import matplotlib.pyplot as plt
import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import StratifiedKFold, cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from skpih import RBFWeightClassifier
from skpih.datasets import load_peg_in_hole
from skpih.preprocessing import QuaternionHemisphere, RBFWeightEncoder

data = load_peg_in_hole()
X, y = data.data, data.target
print(f"{len(X)} corrections of {len(set(y))} error types, "
      f"{min(map(len, X))} to {max(map(len, X))} samples each")

# %%
# One pipeline from trajectories to a linear model
# -------------------------------------------------
# ``QuaternionHemisphere`` puts the quaternions of all corrections in one
# hemisphere first: the logistic regression compares quaternion weights
# component by component, and ``q`` and ``-q`` (one rotation) would otherwise
# look opposite.
linear = make_pipeline(
    QuaternionHemisphere(),
    RBFWeightEncoder(n_kernels=25, flatten=True),
    StandardScaler(),
    LogisticRegression(max_iter=5000),
)
cv = StratifiedKFold(n_splits=5, shuffle=True, random_state=0)
linear_scores = cross_val_score(linear, X, y, cv=cv)
prototype_scores = cross_val_score(RBFWeightClassifier(), X, y, cv=cv)
print(f"logistic regression on flat weights: {linear_scores.mean():.3f} "
      f"(folds {np.round(linear_scores, 2)})")
print(f"nearest prototype, Eq. 1 + 2:         {prototype_scores.mean():.3f} "
      f"(folds {np.round(prototype_scores, 2)})")

# %%
# Which weights the linear model uses
# -----------------------------------
# The names of the flat columns say which kernel and channel each weight is
# (``w0_x`` ... ``w24_qz``). Summing the absolute standardised coefficients
# of all classes per kernel shows where along the correction (kernel 0: its
# start, kernel 24: its end) the linear model finds the error types apart.
linear.fit(X, y)
names = linear.named_steps["rbfweightencoder"].get_feature_names_out()
weight = np.abs(linear.named_steps["logisticregression"].coef_).sum(axis=0)
kernel = np.array([int(name[1:name.index("_")]) for name in names])
channel = np.array([name[name.index("_") + 1:] for name in names])
fig, ax = plt.subplots(figsize=(7, 3))
for group, channels in (("position", ("x", "y", "z")),
                        ("orientation", ("qw", "qx", "qy", "qz"))):
    share = [weight[(kernel == k) & np.isin(channel, channels)].sum() for k in range(25)]
    ax.plot(range(25), share, marker="o", label=group)
ax.set(xlabel="kernel (start of the correction -> end)",
       ylabel="sum of |coefficients|", title="What the logistic regression looks at")
ax.legend()
fig.tight_layout()

# %%
# The number
# ----------
# The difference of the two mean accuracies, and what it is in corrections:
# a test fold holds 24 of them.
gap = linear_scores.mean() - prototype_scores.mean()
per_fold = gap * len(X) / cv.get_n_splits()
print(f"accuracy difference, linear - prototype: {gap:+.3f} "
      f"({per_fold:+.1f} corrections per fold of {len(X) // cv.get_n_splits()})")

# %%
# The difference is about one correction per test fold, less than the
# spread of either model across folds, so five folds of 120 corrections do
# not rank the two. What the flat weights add is not accuracy but access: a
# discriminative model can weigh each kernel and channel, and the plot shows
# where it looks, at the first kernels, where a correction starts from its
# error pose, the very thing that tells the error types apart. The prototype
# classifier weighs every kernel alike, and in exchange needs no more than a
# type's average and gives distances usable for novelty detection.
