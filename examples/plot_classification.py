"""
Classifying corrections in a scikit-learn pipeline
==================================================

The paper's second step assigns a newly taught correction to the error type
whose average trajectory is most similar. Here that is a scikit-learn
:class:`~sklearn.pipeline.Pipeline`: quaternions into one hemisphere, then
the nearest-prototype classifier with DBA prototypes and the per-axis DTW of
Eq. 3 (the paper's best configuration). As in the paper, the classifier
averages the *recorded* corrections by DBA and normalises the average to 150
waypoints afterwards; the last section shows what an
:class:`~skpih.preprocessing.RBFResampler` placed before it would change. It
is evaluated by stratified cross-validation on the 12 simulated error types,
next to the paper's RBF-weight measure (Eq. 1 + Eq. 2).
"""

# sphinx_gallery_thumbnail_number = 2
import matplotlib.pyplot as plt
import numpy as np
from sklearn.metrics import ConfusionMatrixDisplay
from sklearn.model_selection import StratifiedKFold, cross_val_predict, cross_val_score
from sklearn.pipeline import Pipeline

from skpih.classification import DBAPrototypeClassifier, RBFWeightClassifier
from skpih.datasets import load_peg_in_hole
from skpih.preprocessing import QuaternionHemisphere, RBFResampler

# %%
# Data and pipelines
# ------------------
# 12 error types with 10 corrections each, of 2 to 8 s at 100 Hz, as a list
# of arrays of different lengths. The classifier takes them as they are: it
# averages each class's training corrections into a prototype (DBA on the
# raw positions, then RBF normalisation to ``n_waypoints=150``, the order of
# the paper's section 2.2) and resamples each query to the same 150
# waypoints before comparing, so that both sides have the same point
# distribution.
data = load_peg_in_hole()
X, y = data.data, data.target


def pipeline(classifier):
    return Pipeline([
        ("hemisphere", QuaternionHemisphere()),
        ("classify", classifier),
    ])


dtw_pipeline = pipeline(DBAPrototypeClassifier())
rbf_pipeline = pipeline(RBFWeightClassifier())
print(dtw_pipeline)

# %%
# Cross-validation
# ----------------
# Three stratified folds: each fold trains on 6 or 7 corrections per type and
# tests on the other 3 or 4, close to the paper's 7/3 split.
cv = StratifiedKFold(n_splits=3, shuffle=True, random_state=0)
scores = {
    "DBA + per-axis DTW (Eq. 3)": cross_val_score(dtw_pipeline, X, y, cv=cv),
    "DBA + RBF weights (Eq. 1 + 2)": cross_val_score(rbf_pipeline, X, y, cv=cv),
}

fig, ax = plt.subplots(figsize=(6, 3))
for k, (name, values) in enumerate(scores.items()):
    ax.plot(values, np.full_like(values, k), "o", markersize=8, alpha=0.7)
    ax.plot(values.mean(), k, "k|", markersize=20)
ax.set_yticks(range(len(scores)), list(scores))
ax.set(xlabel="accuracy per fold (| = mean)", xlim=(-0.02, 1.02),
       title="3-fold cross-validation")
fig.tight_layout()

# %%
# Which types are confused?
# -------------------------
# ``cross_val_predict`` gives every correction the prediction of the fold in
# which it was held out.
predicted = cross_val_predict(dtw_pipeline, X, y, cv=cv)
fig, ax = plt.subplots(figsize=(8, 7))
ConfusionMatrixDisplay.from_predictions(y, predicted, ax=ax, colorbar=False,
                                        xticks_rotation=90)
ax.set_title("DBA + per-axis DTW, cross-validated predictions")
fig.tight_layout()

for name, values in scores.items():
    print(f"{name}: accuracy {values.mean():.3f} +- {values.std():.3f}")

# %%
# On the default simulated data the paper's ranking holds: per-axis DTW
# (Eq. 3) classifies almost every correction correctly, the RBF-weight
# measure about three in four. That is by construction: the default preset
# of the simulator was calibrated to the paper's four accuracies (see
# :ref:`model_card`). The confusion matrix shows where Eq. 3 still errs:
# between neighbouring error positions, 10 mm apart, when a correction takes
# one of the lower paths. On the ``adverse`` preset
# (``load_peg_in_hole(preset="adverse")``), where two types start at the
# same flange position and the lifts vary from 1 to 6 cm, the ranking turns
# over; :ref:`reproducing` shows both, and QDTW
# (``DBAPrototypeClassifier(metric="qdtw")``) adds the orientation to the
# DTW alignment.
#
# Resampling before the classifier: what it changes
# -------------------------------------------------
# An :class:`~skpih.preprocessing.RBFResampler` step before the classifier
# turns the recordings into one array ``(n, 150, 7)``, which other
# scikit-learn steps may need. It changes the method: DBA then averages
# 150-waypoint paths whose waypoints are equidistant in time, instead of the
# recorded samples: the normalisation comes first and the averaging second.
# (The classifier's own resampling of the queries
# then changes nothing: a decoded path lies in the span of the kernels, so
# resampling it again with the same 25 kernels reproduces it.) How far apart
# are the prototypes of the two orders?
resampled_pipeline = Pipeline([
    ("hemisphere", QuaternionHemisphere()),
    ("resample", RBFResampler(n_kernels=25, n_waypoints=150)),
    ("classify", DBAPrototypeClassifier()),
])
paper_order = dtw_pipeline.fit(X, y)[-1]
resample_first = resampled_pipeline.fit(X, y)[-1]
gap_mm = 1e3 * np.linalg.norm(paper_order.prototypes_[..., :3]
                              - resample_first.prototypes_[..., :3], axis=2)
for label, gap in zip(paper_order.classes_, gap_mm):
    print(f"{label}: prototypes up to {gap.max():4.1f} mm apart "
          f"(median {np.median(gap):.1f} mm)")
resampled_scores = cross_val_score(resampled_pipeline, X, y, cv=cv)
print(f"resampling first: accuracy {resampled_scores.mean():.3f} "
      f"+- {resampled_scores.std():.3f}")

# %%
# The two orders give different prototypes: for most types their median gap
# is a fraction of a millimetre, but for some the gap reaches one or two
# centimetres at some waypoints, where the corrections split between the regular lift
# and a lower path and the two orders let DBA settle on different mixtures
# of them. The cross-validated accuracies of the two orders are printed
# above. The paper's order is the default
# because it is the paper's method and keeps DBA's alignment on the recorded
# samples; put a resampler first only when a later step needs arrays of one
# length.
