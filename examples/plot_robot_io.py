"""
From a ROS bag to an early prediction
=====================================

A Franka arm taught kinesthetically is recorded with ROS into bags. This
example writes such bags itself (simulated corrections of four error types,
``geometry_msgs/msg/PoseStamped`` at 100 Hz, as ``franka_ros`` publishes the
end-effector pose), lists them in a manifest, loads them with
:func:`skpih.datasets.load_trajectory_directory`, fits a classifier, and then
recognises the error type of a new correction while it is still being
taught (:meth:`~skpih.classification.DBAPrototypeClassifier.predict_prefix`).
Last, it saves the prototypes with their time axes for a controller to
replay, and draws one with its orientation frames.

It needs the optional ``rosbags`` library: ``pip install 'skpih[ros]'``.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from rosbags.rosbag2 import Writer
from rosbags.typesys import Stores, get_typestore

from skpih.classification import DBAPrototypeClassifier
from skpih.datasets import (
    load_peg_in_hole,
    load_trajectory_directory,
    save_trajectory_directory,
)
from skpih.plotting import plot_trajectories_3d

# %%
# Recordings as a robot gives them
# --------------------------------
# Four error types of the embedded (simulated) data, 10 corrections each.
# Each correction goes into its own ROS 2 bag (MCAP storage would work the
# same way; ROS 1 ``.bag`` files too), stamped with the robot's clock.
data = load_peg_in_hole()
types = np.unique(data.target)[[0, 3, 6, 9]]
keep = np.flatnonzero(np.isin(data.target, types))
X, y = [data.data[i] for i in keep], data.target[keep]

store = get_typestore(Stores.ROS2_HUMBLE)
T = store.types
PoseStamped = T["geometry_msgs/msg/PoseStamped"]


def write_bag(path, trajectory, t0):
    """One correction as PoseStamped messages on /franka/ee_pose."""
    with Writer(path, version=9) as writer:
        topic = writer.add_connection("/franka/ee_pose", PoseStamped.__msgtype__,
                                      typestore=store)
        for k, (x, yy, z, qw, qx, qy, qz) in enumerate(trajectory):
            ns = int(round((t0 + k / 100.0) * 1e9))
            stamp = T["builtin_interfaces/msg/Time"](sec=ns // 10**9,
                                                    nanosec=ns % 10**9)
            message = PoseStamped(
                header=T["std_msgs/msg/Header"](stamp=stamp, frame_id="panda_link0"),
                pose=T["geometry_msgs/msg/Pose"](
                    position=T["geometry_msgs/msg/Point"](x=x, y=yy, z=z),
                    orientation=T["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz,
                                                                  w=qw)))
            writer.write(topic, ns, store.serialize_cdr(message, message.__msgtype__))


folder = Path(tempfile.mkdtemp())
rows = ["file,label,kind,topic"]
for i, (trajectory, label) in enumerate(zip(X, y)):
    write_bag(folder / f"correction_{i:02d}", trajectory, t0=1.7e9 + 60 * i)
    rows.append(f"correction_{i:02d},{label},correction,/franka/ee_pose")
(folder / "manifest.csv").write_text("\n".join(rows) + "\n")

# %%
# Loading and fitting
# -------------------
# The manifest lists bags (a bag's ``topic`` is a manifest column), so the
# folder loads like a folder of CSV files. The first seven corrections of
# each type train the classifier; the other three are the new corrections.
bags = load_trajectory_directory(folder)
labels = np.asarray(bags.target)
train = np.concatenate([np.flatnonzero(labels == t)[:7] for t in types])
test = np.setdiff1d(np.arange(labels.size), train)
clf = DBAPrototypeClassifier(sampling_rate=100.0, random_state=0)
clf.fit([bags.data[i] for i in train], labels[train])
print(f"{len(bags.data)} bags read; {clf.prototypes_.shape[0]} prototypes of "
      f"{clf.prototypes_.shape[1]} waypoints")

# %%
# Recognising the error type during the correction
# ------------------------------------------------
# While the operator is still moving the arm, only the beginning of the
# correction exists. ``predict_prefix`` compares it with the beginnings of
# the training demonstrations (open-end DTW: the whole unfinished correction
# against the best-matching beginning of each), whereas ``predict`` would
# stretch the unfinished correction over a whole prototype.
for fraction in (0.25, 0.5, 1.0):
    prefixes = [bags.data[i][: int(fraction * len(bags.data[i]))] for i in test]
    early = np.mean(clf.predict_prefix(prefixes) == labels[test])
    plain = np.mean(clf.predict(prefixes) == labels[test])
    print(f"{fraction:4.0%} seen: predict_prefix {early:.0%}, predict {plain:.0%}")

# %%
# Timed prototypes for the robot
# ------------------------------
# ``prototype_times_`` gives each waypoint the mean time at which the
# demonstrations reach it, so a prototype can be replayed: send waypoint
# ``k`` (a ``geometry_msgs/msg/PoseStamped`` in ``panda_link0``, the frame
# the corrections were recorded in) at ``prototype_times_[i][k]`` seconds
# after the start. Saved with the times, the folder loads back as data.
out = Path(tempfile.mkdtemp()) / "prototypes"
save_trajectory_directory(out, clf.prototypes_, clf.prototype_labels_,
                          times=clf.prototype_times_)
print(f"prototype 0 lasts {clf.prototype_times_[0][-1]:.2f} s; saved to "
      f"{sorted(p.name for p in out.iterdir())[:2]}")

# %%
# A prototype and its orientation
# -------------------------------
# The triads show the hand's orientation every 15 waypoints (x red, y
# green, z blue) along the prototype of a type whose error pose is tilted
# (10 degrees about y): the tilt is undone during the correction.
tilted = types[2]
first = clf.prototype_labels_ == tilted
ax = plot_trajectories_3d([bags.data[i] for i in train if labels[i] == tilted],
                          averages={"prototype": clf.prototypes_[first][0]},
                          frames=15)
ax.set_title(f"{tilted}: demonstrations and prototype")
plt.show()

# %%
# On these four types, a quarter of the correction is already enough for
# ``predict_prefix`` to name most new corrections, while ``predict`` on the
# same beginnings is right far less often (the numbers are printed above).
# The start of a correction is the error pose itself, which differs from
# type to type by at least 6 mm on this simulated data: the open-end
# comparison matches it with the start of the right demonstrations, while
# ``predict`` stretches the beginning over the whole of every prototype. On
# recorded data, where corrections of two types may begin alike, expect
# the early accuracy to rise with the fraction seen (``skpih reproduce``
# reports it, on the ``adverse`` preset too).
