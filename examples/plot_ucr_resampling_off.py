"""
A UCR data set without resampling, against 1-NN DTW
====================================================

skpih resamples every trajectory through RBF kernels by default, as the
paper does. ``n_kernels=None`` with ``n_waypoints=None`` turns that off, and
the classifier becomes a plain DBA nearest-centroid classifier: DBA averages
each class at the length of its medoid, as tslearn's
``dtw_barycenter_averaging`` does, and queries are compared as given. Here it
runs on GunPoint, a set of the UCR archive that aeon ships (no download),
next to the usual baseline of time-series classification, the 1-nearest
neighbour under DTW: skpih's own
(:class:`~skpih.classification.DTWNeighborsClassifier`), tslearn's and
aeon's, in the same run.
"""

import warnings

import matplotlib.pyplot as plt
import numpy as np
from aeon.classification.distance_based import (
    KNeighborsTimeSeriesClassifier as AeonKNeighbors,
)
from aeon.datasets import load_gunpoint

from skpih import DBAPrototypeClassifier, DTWNeighborsClassifier
from skpih.datasets import from_aeon

with warnings.catch_warnings():
    warnings.simplefilter("ignore")  # tslearn warns that h5py is missing
    from tslearn.neighbors import (
        KNeighborsTimeSeriesClassifier as TslearnKNeighbors,
    )

# aeon's layout is (n_cases, n_channels, n_timepoints); skpih and tslearn
# read (n_trajectories, n_samples, n_channels): from_aeon transposes.
X_aeon, y_train = load_gunpoint(split="train")
X_test_aeon, y_test = load_gunpoint(split="test")
X_train, X_test = from_aeon(X_aeon), from_aeon(X_test_aeon)
print(f"GunPoint: {len(X_train)} training and {len(X_test)} test series of "
      f"{X_train.shape[1]} samples, classes {sorted(set(y_train.tolist()))}")

# %%
# Five classifiers, one run
# -------------------------
# skpih with one DBA prototype per class and with ``"auto"`` prototypes per
# class (one or more per class), both without resampling and under the
# dependent DTW (``metric="dtw"``, on one channel the same as per-axis); the
# three 1-NN classifiers compare each query with every training series
# (skpih's with lower bounds that skip most of the DTW computations, and
# without resampling, its default).
OFF = dict(n_kernels=None, n_waypoints=None, metric="dtw")
models = {
    "skpih, 1 prototype per class": (DBAPrototypeClassifier(**OFF), X_train,
                                     X_test),
    "skpih, 'auto' prototypes": (
        DBAPrototypeClassifier(n_prototypes_per_class="auto", **OFF),
        X_train, X_test),
    "skpih 1-NN DTW": (DTWNeighborsClassifier(metric="dtw"), X_train, X_test),
    "tslearn 1-NN DTW": (TslearnKNeighbors(metric="dtw", n_neighbors=1),
                         X_train, X_test),
    "aeon 1-NN DTW": (AeonKNeighbors(distance="dtw", n_neighbors=1), X_aeon,
                      X_test_aeon),
}
results = {}
for name, (model, train, test) in models.items():
    with warnings.catch_warnings():
        # aeon's DTW kernel warns about an integer cast while numba compiles it
        warnings.filterwarnings("ignore", message="unsafe cast from uint64")
        predicted = model.fit(train, y_train).predict(test)
    results[name] = (np.mean(predicted == y_test), predicted)
    print(f"{name:30s} accuracy {results[name][0]:.3f}")

same = [np.array_equal(results["skpih 1-NN DTW"][1], results[peer][1])
        for peer in ("tslearn 1-NN DTW", "aeon 1-NN DTW")]
print(f"skpih's 1-NN predicts the labels of tslearn's: {same[0]}, "
      f"of aeon's: {same[1]}")
skpih_one = models["skpih, 1 prototype per class"][0]
skpih_auto = models["skpih, 'auto' prototypes"][0]
print(f"prototypes per class ('auto'): {skpih_auto.n_prototypes_.tolist()}; "
      f"DTW comparisons per query: {len(skpih_one.prototypes_)} and "
      f"{len(skpih_auto.prototypes_)} for skpih, {len(X_train)} for 1-NN")
print(f"prototypes_ without resampling: shape {skpih_one.prototypes_.shape}, "
      "the medoids' length")

# %%
# What the prototypes look like
# -----------------------------
# Without resampling a prototype keeps its medoid's 150 samples and timing.
# The series of a class raise the hand at different times and to different
# heights; the average follows the medoid's timing, with a spike where many
# samples of the others align to one of its samples (typical of DBA). The
# details that tell drawing a gun from pointing are averaged away, while the
# nearest neighbour compares with every training series.
fig, axes = plt.subplots(1, 2, figsize=(9, 3.2), sharey=True)
for ax, label, prototype in zip(axes, skpih_one.classes_, skpih_one.prototypes_):
    for series in X_train[y_train == label]:
        ax.plot(series[:, 0], color="0.8", lw=0.7)
    ax.plot(prototype[:, 0], color="C3", lw=2, label="DBA prototype")
    ax.set_title(f"class {label}")
    ax.set_xlabel("sample")
axes[0].legend(loc="upper left")
fig.tight_layout()

# %%
# The numbers
# -----------
names = list(results)
fig, ax = plt.subplots(figsize=(7, 3.0))
ax.barh(names, [results[n][0] for n in names],
        color=["C3", "C1", "C4", "C0", "C2"])
ax.set_xlim(0.5, 1.0)
ax.set_xlabel("test accuracy")
ax.invert_yaxis()
fig.tight_layout()
for name in names:
    print(f"{name:30s} {results[name][0]:.3f}")

# %%
# The three 1-NN DTW classifiers agree label for label, as three
# implementations of one method should. The nearest-prototype classifier
# scores below them on GunPoint: one average per class loses the details
# that tell drawing a gun from pointing, and more prototypes per class
# (``"auto"``) win part of that back. In exchange it compares each query
# with a few prototypes (counted above) instead of all 50 training series,
# and its
# prototypes are trajectories one can look at. On the robot corrections
# skpih was written for, where the demonstrations of one type share one
# shape, the averages are what the paper's method needs (see
# :ref:`sphx_glr_auto_examples_plot_classification.py`).
