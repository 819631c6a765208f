"""Data sets: the simulated peg-in-hole database and readers for recorded data.

* :func:`make_peg_in_hole` simulates the paper's exception database from a
  preset of modelling choices (:data:`PRESETS`: ``"paper"``, the default,
  and ``"adverse"``); :func:`load_peg_in_hole` is the embedded default
  (fixed seed).
* :func:`load_trajectory_directory` / :func:`save_trajectory_directory` read
  and write a directory of trajectory files with a ``manifest.csv``;
  :func:`from_dataframe` converts long-format pandas data, :func:`from_aeon`
  aeon/sktime collections (channels before time).
* :func:`load_rosbag` reads a pose trajectory from a ROS 1 or ROS 2 bag
  (``PoseStamped``, ``TransformStamped``, ``TFMessage``, ``FrankaState``);
  it needs the optional ``rosbags`` package (``pip install 'skpih[ros]'``).
"""

from ._aeon import from_aeon
from ._frames import from_dataframe
from ._readers import load_trajectory_directory
from ._rosbag import load_rosbag
from ._simulator import (
    CORRECTION_MODES,
    DEFAULT_RANDOM_STATE,
    ERROR_TYPES,
    GOAL_QUATERNION,
    HOLE_POSITION,
    INSERTION_DEPTH,
    PRESETS,
    START_HEIGHT,
    SimulatorPreset,
    error_type_label,
    load_peg_in_hole,
    make_peg_in_hole,
)
from ._writers import save_trajectory_directory

__all__ = [
    "CORRECTION_MODES",
    "DEFAULT_RANDOM_STATE",
    "ERROR_TYPES",
    "GOAL_QUATERNION",
    "HOLE_POSITION",
    "INSERTION_DEPTH",
    "PRESETS",
    "START_HEIGHT",
    "SimulatorPreset",
    "error_type_label",
    "from_aeon",
    "from_dataframe",
    "load_peg_in_hole",
    "load_rosbag",
    "load_trajectory_directory",
    "make_peg_in_hole",
    "save_trajectory_directory",
]
