"""
Recognising a new error type
============================

A nearest-prototype classifier always answers with a known error type, but
the robot must also notice an error it has never seen (the paper's
discussion: a threshold on the similarity measure). This example holds out
one error type at a time, fits the classifier on the others with
``novelty_threshold="auto"``, and scores the held-out corrections (novel)
against held-in test corrections (known) with ``score_samples``: the negative
distance to the nearest prototype.
"""

import matplotlib.pyplot as plt
import numpy as np
from sklearn.metrics import RocCurveDisplay, roc_auc_score

from skpih.classification import DBAPrototypeClassifier
from skpih.datasets import DEFAULT_RANDOM_STATE, make_peg_in_hole
from skpih.experiments import stratified_splits

# %%
# Data and split
# --------------
# Six of the twelve error types, at 25 Hz to keep it fast, split as in the
# paper: 7 training and 3 test corrections per type.
error_types = ["x-10_y+10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0",
               "x+10_y0_rx0_ry0_rz0", "x0_y-10_rx0_ry0_rz0",
               "x+10_y+10_rx0_ry0_rz0", "x0_y+10_rx+10_ry0_rz0"]
data = make_peg_in_hole(error_types=error_types, sampling_rate=25.0,
                        random_state=DEFAULT_RANDOM_STATE)
X, y = data.data, data.target
train, test = stratified_splits(y, n_repeats=1, train_size=7, random_state=0)[0]

# %%
# Leave one error type out
# ------------------------
# For every type: fit on the training corrections of the other five, then
# score the held-out type's ten corrections and the known types' test
# corrections. ``predict`` returns ``novelty_label`` ("novel" for string
# labels) for samples beyond the learned threshold of their nearest class.
scores, is_novel, flagged = [], [], []
for held_out in error_types:
    fit_idx = train[y[train] != held_out]
    known_idx = test[y[test] != held_out]
    novel_idx = np.flatnonzero(y == held_out)
    clf = DBAPrototypeClassifier(n_waypoints=60, max_iter=10,
                                 novelty_threshold="auto")
    clf.fit([X[i] for i in fit_idx], y[fit_idx])
    for idx, novel in ((known_idx, False), (novel_idx, True)):
        queries = [X[i] for i in idx]
        scores.append(clf.score_samples(queries))
        flagged.append(clf.predict(queries) == "novel")
        is_novel.append(np.full(len(idx), novel))
scores, is_novel, flagged = map(np.concatenate, (scores, is_novel, flagged))

# %%
# Scores and ROC curve
# --------------------
# The novelty score is the distance to the nearest prototype (the negated
# ``score_samples``). Known corrections are close to a prototype of their own
# type; corrections of an unseen type are farther from every prototype.
distance = -scores
fig, axes = plt.subplots(1, 2, figsize=(10, 4))
bins = np.linspace(0, distance.max(), 30)
axes[0].hist(1e3 * distance[~is_novel], bins=1e3 * bins, alpha=0.6, label="known type")
axes[0].hist(1e3 * distance[is_novel], bins=1e3 * bins, alpha=0.6, label="held-out type")
axes[0].set(xlabel="distance to the nearest prototype (mm)", ylabel="corrections")
axes[0].legend()
RocCurveDisplay.from_predictions(is_novel, distance, ax=axes[1], name="distance")
axes[1].plot([0, 1], [0, 1], "k:", linewidth=0.8)
axes[1].set_title("novel = positive class")
fig.tight_layout()

auc = roc_auc_score(is_novel, distance)
print(f"detection rate of the 'auto' thresholds: {flagged[is_novel].mean():.2f}")
print(f"false-alarm rate on known types: {flagged[~is_novel].mean():.2f}")
print(f"ROC AUC: {auc:.3f}")

# %%
# The AUC says how well the distance separates new from known error types
# over all thresholds; the two rates are those of the thresholds learned with
# ``"auto"`` (95 % quantile of leave-one-out distances times 1.5). A held-out
# type whose corrections resemble those of a known type (the same offset with
# and without a tilt, say) is the hard case: its corrections come close to the
# other type's prototype.
