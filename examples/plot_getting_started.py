"""
Getting started: from a folder of recordings to a first prediction
==================================================================

The path a new user takes with their own robot: corrections recorded into a
folder, loaded, a classifier fitted on them, one new correction classified,
the model saved and loaded again, and a correction of an error type the
model has never seen recognised as new. The recordings here come from the
package's simulator (:func:`skpih.datasets.make_peg_in_hole`), written to a
temporary folder exactly as a recorder would write real ones; with your own
robot, start at step 2 with your folder.
"""

# sphinx_gallery_thumbnail_number = 1
import csv
import tempfile
from pathlib import Path

import joblib
import numpy as np

from skpih import DBAPrototypeClassifier
from skpih.datasets import (
    DEFAULT_RANDOM_STATE,
    load_trajectory_directory,
    make_peg_in_hole,
    save_trajectory_directory,
)
from skpih.plotting import plot_trajectories_3d

# %%
# 1. Record corrections into a folder
# -----------------------------------
# A recording is a table of samples: the time in seconds, the position of the
# robot's flange in metres and its orientation as a unit quaternion, scalar
# first (``t, x, y, z, qw, qx, qy, qz``). Here four error types with eight
# corrections each, sampled at 25 Hz to keep the example fast (real
# recordings are at 100 Hz); a fifth type is kept back as the "new" error.
known_types = ["x-10_y+10_rx0_ry0_rz0", "x+10_y0_rx0_ry0_rz0",
               "x0_y-10_rx0_ry0_rz0", "x-10_y0_rx0_ry+10_rz0"]
new_type = "x+10_y+10_rx0_ry0_rz0"
sim = make_peg_in_hole(n_corrections=8, error_types=known_types + [new_type],
                       sampling_rate=25.0, random_state=DEFAULT_RANDOM_STATE)
recorded = [(traj, np.arange(len(traj)) / sim.sampling_rate, label)
            for traj, label in zip(sim.data, sim.target) if label != new_type]
new_type_corrections = [traj for traj, label in zip(sim.data, sim.target)
                        if label == new_type]
# the last correction is kept back as the "newly taught" one
*recorded, (new_correction, _, new_correction_type) = recorded

# %%
# A recorder writes one CSV file per correction and one line per correction
# in ``manifest.csv`` (``file, label, kind``; see :ref:`recorded_data` for
# the format, the ``.npy``/``.npz`` variants and ROS bags). This is all a
# recorder on the robot's side has to do:
folder = Path(tempfile.mkdtemp()) / "my-corrections"
folder.mkdir()
with open(folder / "manifest.csv", "w", newline="") as manifest:
    rows = csv.writer(manifest)
    rows.writerow(["file", "label", "kind"])
    for k, (traj, times, label) in enumerate(recorded):
        name = f"correction_{k:04d}.csv"
        np.savetxt(folder / name, np.column_stack([times, traj]), delimiter=",",
                   header="t,x,y,z,qw,qx,qy,qz", comments="", fmt="%.17g")
        rows.writerow([name, label, "correction"])
print(sorted(p.name for p in folder.iterdir())[:3], "...")
print((folder / "correction_0000.csv").read_text().splitlines()[:2])

# %%
# :func:`~skpih.datasets.save_trajectory_directory` writes the same format
# from Python (trajectories in a list, labels beside them; time stamps from
# ``sampling_rate``), refusing to overwrite files it did not write:
other = folder.parent / "written-by-skpih"
save_trajectory_directory(other, [t for t, _, _ in recorded],
                          [label for _, _, label in recorded], sampling_rate=25.0)
print((other / "manifest.csv").read_text().splitlines()[:2])

# %%
# 2. Load the folder
# ------------------
# :func:`~skpih.datasets.load_trajectory_directory` checks every file and
# returns the corrections as a list of ``(n_samples_i, 7)`` arrays in
# ``data``, their labels in ``target`` and one row per correction in
# ``frame``. Recordings without orientation (``t, x, y, z``) load the same
# way, as ``(n_samples_i, 3)`` positions.
db = load_trajectory_directory(folder)
X, y = db.data, db.target
print(db.layout, len(X), "corrections;", X[0].shape, "samples x channels")
print(db.frame.groupby("label").size().to_string())

fig_ax = plot_trajectories_3d([x for x, label in zip(X, y) if label == known_types[0]])
fig_ax.set_title("x = −10 mm, y = +10 mm: the recorded corrections")

# %%
# 3. Fit a classifier
# -------------------
# :class:`~skpih.classification.DBAPrototypeClassifier` with its defaults is
# the paper's best configuration: one DBA average per error type, compared
# with a new correction by per-axis DTW (Eq. 3). ``novelty_threshold="auto"``
# also learns when a correction is too far from every known type (at most
# ``novelty_alpha`` = 5 % false alarms on corrections of known types). See
# :ref:`choosing` for the other configurations.
clf = DBAPrototypeClassifier(novelty_threshold="auto", sampling_rate=25.0)
clf.fit(X, y)
print(clf.classes_, clf.prototypes_.shape)

# %%
# 4. Classify a new correction
# ----------------------------
# ``predict`` takes a *list* of trajectories, so one new correction is
# ``[new_correction]``. (A single ``(n_samples, 7)`` array would be read as
# ``n_samples`` series of seven values; see :ref:`faq`.) ``predict_proba``
# gives a probability per known type, ``novelty_pvalues`` the conformal
# p-value (small: unlike the training corrections of its nearest type).
print("predicted:", clf.predict([new_correction])[0], "| true:", new_correction_type)
for label, p in zip(clf.classes_, clf.predict_proba([new_correction])[0]):
    print(f"  P({label}) = {p:.3f}")
print("novelty p-value:", clf.novelty_pvalues([new_correction]).round(3))

# %%
# 5. Save the model, load it elsewhere
# ------------------------------------
# A fitted classifier is an ordinary Python object: joblib (or pickle) saves
# it, and the loaded model gives identical predictions. Load only model files
# you trust: unpickling can execute code.
model_file = folder.parent / "exception-strategies.joblib"
joblib.dump(clf, model_file)
loaded = joblib.load(model_file)
assert (loaded.predict(X) == clf.predict(X)).all()
print(model_file.name, f"{model_file.stat().st_size / 1024:.0f} KiB")

# %%
# 6. Recognise a new error type
# -----------------------------
# Corrections of the held-back type x = +10 mm, y = +10 mm: the classifier
# has never seen it, and answers ``"novel"`` (its ``novelty_label_``; ``-1``
# when the labels are numbers) for those it cannot place.
answers = loaded.predict(new_type_corrections)
print(answers)
print(f"{np.mean(answers == loaded.novelty_label_):.0%} of the "
      f"{len(answers)} corrections of the new type recognised as new")

# %%
# Once the operator has labelled the new type, ``partial_fit`` adds it
# without refitting the other types (the result equals a fresh ``fit`` on
# all corrections), and the model is saved again.
loaded.partial_fit(new_type_corrections[:6], [new_type] * 6)
print(loaded.classes_)
print("now predicted:", loaded.predict(new_type_corrections[6:]))
joblib.dump(loaded, model_file)

# %%
# What the numbers say
# --------------------
# The new correction is assigned to its own type, with a p-value well above
# 0.05 (it resembles that type's training corrections), and the corrections
# of the unseen type are answered ``"novel"``; after ``partial_fit`` the two
# left out of it are assigned to the new type. The model file holds the
# stored demonstrations (for ``partial_fit`` and the novelty statistics) as
# well as the prototypes, hence its size. How well new types are detected
# on the full simulated data set is measured in :ref:`novelty`; on your own
# corrections, measure it with ``skpih reproduce --data my-corrections``
# (:ref:`reproducing`), which needs more corrections per type than its
# ``--train-size`` (7 by default).
