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
# Six of the twelve error types, split as in the paper: 7 training and 3 test
# corrections per type. To keep it fast: recordings at 25 Hz, prototypes of 60
# waypoints after at most 5 DBA iterations.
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
# Two similarity measures are compared: the per-axis DTW of Eq. 3 (positions
# only) and QDTW (positions and orientations).


def leave_one_type_out(metric):
    scores, is_novel, flagged = [], [], []
    for held_out in error_types:
        fit_idx = train[y[train] != held_out]
        known_idx = test[y[test] != held_out]
        novel_idx = np.flatnonzero(y == held_out)
        clf = DBAPrototypeClassifier(metric=metric, n_waypoints=60, max_iter=5,
                                     novelty_threshold="auto")
        clf.fit([X[i] for i in fit_idx], y[fit_idx])
        for idx, novel in ((known_idx, False), (novel_idx, True)):
            queries = [X[i] for i in idx]
            scores.append(clf.score_samples(queries))
            flagged.append(clf.predict(queries) == "novel")
            is_novel.append(np.full(len(idx), novel))
    return map(np.concatenate, (scores, is_novel, flagged))


results = {metric: tuple(leave_one_type_out(metric))
           for metric in ("dtw_per_axis", "qdtw")}

# %%
# Scores and ROC curves
# ---------------------
# The novelty score is the distance to the nearest prototype (the negated
# ``score_samples``). Known corrections should be close to a prototype of
# their own type, corrections of an unseen type far from every prototype.
fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
for ax, (metric, (scores, is_novel, _)) in zip(axes, results.items()):
    distance = -scores
    bins = np.linspace(0, distance.max(), 30)
    ax.hist(distance[~is_novel], bins=bins, alpha=0.6, label="known type")
    ax.hist(distance[is_novel], bins=bins, alpha=0.6, label="held-out type")
    ax.set(xlabel=f"{metric} distance to the nearest prototype",
           ylabel="corrections")
    ax.legend()
    RocCurveDisplay.from_predictions(is_novel, distance, ax=axes[2], name=metric)
axes[2].plot([0, 1], [0, 1], "k:", linewidth=0.8)
axes[2].set_title("novel = positive class")
fig.tight_layout()

for metric, (scores, is_novel, flagged) in results.items():
    print(f"{metric}: ROC AUC {roc_auc_score(is_novel, -scores):.3f}, "
          f"'auto' thresholds detect {flagged[is_novel].mean():.0%} of the "
          f"novel corrections, false alarms {flagged[~is_novel].mean():.0%}")

# %%
# The AUC says how well the distance separates new from known error types
# over all thresholds; the two rates are those of the thresholds learned with
# ``"auto"`` (the 95 % quantile of each class's leave-one-out distances, times
# 1.5). On the default simulated data Eq. 3 separates better than QDTW: the
# error types start at distinct positions, while QDTW, which weighs a radian
# of orientation like a metre, is dominated by the hand's orientation wobble
# (on the ``adverse`` preset it is the other way round). The learned
# thresholds are cautious: they raise no or few false alarms, but detect only
# part of the novel corrections. Operators correct
# one error in several ways, so the leave-one-out distances within a class
# are wide, and so is a threshold built on them. Lower ``novelty_quantile``
# or ``novelty_margin`` trade false alarms for detections; choose them on data
# with held-out types, as here, since accuracy on known types alone always
# favours the loosest threshold.
