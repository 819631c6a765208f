"""
Recognising a new error type
============================

A nearest-prototype classifier always answers with a known error type, but
the robot must also notice an error it has never seen (the paper's
discussion: a threshold on the similarity measure). This example holds out
one error type at a time, fits the classifier on the others with
``novelty_threshold="auto"``, and scores the held-out corrections (novel)
against held-in test corrections (known). It compares the two novelty
scores, ``"prototype"`` (the distance to the nearest prototype, the paper's
similarity measure) and ``"neighbors"`` (the distance to the nearest
training correction of any type), and checks that the
conformal threshold's false-alarm rate is the one asked for.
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
# corrections. ``score_samples`` is the negated novelty score, normalised by
# the scale of the class it is measured against (the nearest training
# correction's, or the nearest prototype's); ``novelty_pvalues`` its
# conformal p-value
# against the training corrections' leave-one-out scores; ``predict`` says
# ``"novel"`` exactly when the p-value is at most ``novelty_alpha`` (0.05
# here, the default).


def leave_one_type_out(novelty_score):
    scores, p_values, is_novel = [], [], []
    for held_out in error_types:
        fit_idx = train[y[train] != held_out]
        known_idx = test[y[test] != held_out]
        novel_idx = np.flatnonzero(y == held_out)
        clf = DBAPrototypeClassifier(n_waypoints=60, averaging_params={"max_iter": 5},
                                     novelty_threshold="auto",
                                     novelty_score=novelty_score)
        clf.fit([X[i] for i in fit_idx], y[fit_idx])
        for idx, novel in ((known_idx, False), (novel_idx, True)):
            queries = [X[i] for i in idx]
            scores.append(-clf.score_samples(queries))
            p_values.append(clf.novelty_pvalues(queries))
            is_novel.append(np.full(len(idx), novel))
    return [np.concatenate(part) for part in (scores, p_values, is_novel)]


results = {score: leave_one_type_out(score) for score in ("prototype", "neighbors")}

# %%
# Scores and ROC curves
# ---------------------
# Both scores are distances (per-axis DTW, in metres) divided by a scale
# per class, the median of its training corrections' leave-one-out scores
# (also in metres), so they have no unit: ``1`` is a typical known
# correction whatever the class, ``3`` three times as far. Corrections of a
# type the classifier has not seen should score high.
fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
for ax, (score, (values, _, is_novel)) in zip(axes, results.items()):
    bins = np.linspace(0, np.quantile(values, 0.98), 30)
    ax.hist(values[~is_novel], bins=bins, alpha=0.6, label="known type")
    ax.hist(values[is_novel], bins=bins, alpha=0.6, label="held-out type")
    ax.set(xlabel=f'"{score}" score (no unit: 1 = median known correction)',
           ylabel="number of corrections")
    ax.legend()
    RocCurveDisplay.from_predictions(is_novel, values, ax=axes[2], name=score)
axes[2].plot([0, 1], [0, 1], "k:", linewidth=0.8)
axes[2].set_title("novel = positive class")
fig.tight_layout()

for score, (values, p, is_novel) in results.items():
    flagged = p <= 0.05
    print(f"{score:9s}: ROC AUC {roc_auc_score(is_novel, values):.3f}, at "
          f"novelty_alpha=0.05 detects {flagged[is_novel].mean():.0%} of the "
          f"novel corrections, false alarms {flagged[~is_novel].mean():.0%}")

# %%
# The prototype of a type is the average of its corrections, but operators
# correct one error in several ways: a correction far from the average can
# still be close to another correction of its type, while a correction of a
# new type, near the average of some known type, lies far from every one of
# its corrections. The neighbour score measures exactly that; the ROC AUCs
# printed above compare how well each score separates known from new types
# here, and :ref:`novelty` on the full simulated data.
#
# Calibration: is the false-alarm rate the one asked for?
# -------------------------------------------------------
# ``novelty_alpha`` is the target false-alarm rate on new corrections of
# known types: the threshold is the ``ceil((n + 1)(1 - alpha))``-th smallest
# of the ``n`` training corrections' normalised leave-one-out scores. If new
# corrections of a known type are exchangeable with its training
# corrections, at most a fraction ``alpha`` of them is flagged, on average.
# With the p-values of the known test corrections, the measured rate at any
# ``alpha`` is the fraction of p-values at most ``alpha``; the line should
# follow the diagonal (here 90 known test corrections, so expect noise of a
# few percent).
alphas = np.linspace(0.01, 0.3, 30)
fig, ax = plt.subplots(figsize=(4.6, 4.2))
for score, (_, p, is_novel) in results.items():
    ax.plot(alphas, [np.mean(p[~is_novel] <= a) for a in alphas], label=score)
ax.plot([0, 0.3], [0, 0.3], "k:", linewidth=0.8, label="nominal")
ax.set(xlabel="novelty_alpha (nominal false-alarm rate)",
       ylabel="measured false-alarm rate", title="known test corrections")
ax.legend()
fig.tight_layout()

# %%
# ``skpih reproduce`` measures the same on the full embedded data set, for
# every configuration, and draws it as ``novelty_calibration.png``
# (:func:`skpih.plotting.plot_novelty_calibration`); the benchmarks average
# it over ten splits (:doc:`/user_guide/novelty`). To choose
# ``novelty_alpha`` for a task, tune it with error types left out of
# training: :ref:`sphx_glr_auto_examples_plot_gridsearch.py`.
