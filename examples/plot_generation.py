"""
Generating the correction for an error nobody demonstrated
==========================================================

The classifiers recognise a correction of a known error type and say
"novel" for a new one. To act on the new error, the robot needs a
correction of its own. :class:`~skpih.generation.StrategyGenerator` learns
one from the corrections of the other error types: it regresses their RBF
weights on the error pose and decodes a timed pose trajectory for the new
pose, with its uncertainty.

Here one error type of the simulated database (the peg tilted by 10 degrees
about y, its tip 10 mm beside the hole in x) is hidden from the generator;
the generated correction is drawn against that type's real corrections and
saved for a controller to replay. The last section lets a classifier fitted
without the type flag its corrections as novel first.
"""

# sphinx_gallery_thumbnail_number = 1
import tempfile
from pathlib import Path

import numpy as np

from skpih import DBAPrototypeClassifier
from skpih.datasets import (
    load_peg_in_hole,
    load_trajectory_directory,
    save_trajectory_directory,
)
from skpih.generation import StrategyGenerator, check_insertion
from skpih.metrics import cdist_dtw
from skpih.plotting import plot_generated_correction
from skpih.rbf import rbf_decode, rbf_encode

# %%
# Fit without one error type
# --------------------------
# The generator sees the corrections of the eleven other types and their
# labels (corrections of one type are averaged by DBA before the
# regression). The robot knows where it got stuck: the last pose of the
# error trajectory, the error pose the new correction starts from.
db = load_peg_in_hole()
held_out = "x+10_y0_rx0_ry-10_rz0"
known = db.target != held_out
X_known = [x for x, k in zip(db.data, known) if k]
real = [x for x, k in zip(db.data, known) if not k]

gen = StrategyGenerator(random_state=0).fit(X_known, db.target[known])
error_pose = db.error_trajectories[held_out][-1]
trajectory, times, std = gen.generate(error_pose, return_std=True)
print(f"{len(trajectory)} waypoints over {times[-1]:.2f} s; "
      f"strategies found: {gen.n_modes_}; largest positional std "
      f"{1e3 * std.max():.1f} mm")

# %%
# Against the real corrections
# ----------------------------
# In 3-D and as the height over time (each real correction on its own time
# axis, the generated one on its regressed duration, with two standard
# deviations of its uncertainty), in millimetres from the real corrections'
# median end point as every skpih figure of trajectories. The generated path
# starts at the error pose and ends at the goal exactly; in between it lifts
# the peg over the hole as most operators did.
fig = plot_generated_correction(real, trajectory, times, std,
                                sampling_rate=db.sampling_rate,
                                title=f"{held_out}: generated")

# %%
# How close, in the evaluation's measure: the per-axis DTW to the nearest
# real correction (both at 150 waypoints) over the median per-axis DTW
# between two real corrections of the type; below 1 is "as close as a
# second demonstration". And the geometric check: the peg tip never enters
# the surface beside the hole, and the path ends inserted.
resampled = [rbf_decode(rbf_encode(x), n_waypoints=150) for x in real]
nearest = cdist_dtw([trajectory], resampled, metric="dtw_per_axis").min()
within = cdist_dtw(resampled, metric="dtw_per_axis")
typical = np.median(within[np.triu_indices(len(real), 1)])
check = check_insertion(trajectory, db.preset.peg_length)
print(f"normalised DTW to the nearest real correction: {nearest / typical:.2f}")
print(f"geometric check passed: {check.passed} (deepest tip below the surface "
      f"outside the hole: {1e3 * check.penetration:.2f} mm)")

# %%
# Saved for a controller
# ----------------------
# :func:`~skpih.datasets.save_trajectory_directory` writes the strategy in
# the folder format (a manifest and one file per trajectory), with its time
# axis in seconds; reading it back gives the same poses and times.
with tempfile.TemporaryDirectory() as tmp:
    folder = Path(tmp) / "strategy"
    manifest = save_trajectory_directory(folder, [trajectory], ["generated"],
                                         times=[times])
    print(manifest.read_text().strip())
    back = load_trajectory_directory(folder)
    print("read back:", np.array_equal(back.data[0], trajectory),
          np.array_equal(back.times[0], times))

# %%
# Detected as novel, then proposed
# --------------------------------
# A classifier fitted on the same known types, with the novelty threshold
# calibrated on them, labels the hidden type's corrections as novel; for
# those, the robot proposes the generated correction instead of a known
# type's.
clf = DBAPrototypeClassifier(novelty_threshold="auto").fit(X_known, db.target[known])
predicted = clf.predict(real)
novel = predicted == clf.novelty_label_
print(f"{novel.sum()} of {len(real)} corrections of the hidden type are "
      f"flagged {clf.novelty_label_!r}")
if novel.any():
    first = real[int(np.flatnonzero(novel)[0])]
    proposal, proposal_times = gen.generate(first[0])
    print(f"proposed for its error pose: {len(proposal)} waypoints over "
          f"{proposal_times[-1]:.2f} s, ends {1e3 * np.linalg.norm(proposal[-1, :3] - gen.goal_pose_[:3]):.1f} mm "
          "from the goal")
