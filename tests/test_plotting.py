"""Tests of skpih.plotting."""

import subprocess
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from skpih.barycenters import dba, mean_trajectory  # noqa: E402
from skpih.datasets import make_peg_in_hole  # noqa: E402
from skpih.plotting import plot_figure2, plot_trajectories_3d  # noqa: E402

FIGURE2 = "x-10_y+10_rx0_ry0_rz0"
OTHER = "x+10_y0_rx0_ry0_rz0"


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def data():
    return make_peg_in_hole(n_corrections=3, error_types=[OTHER, FIGURE2],
                            random_state=0)


def _line_xyz(line):
    x, y, z = line.get_data_3d()
    return np.column_stack([x, y, z])


def test_lines_are_the_positions(data):
    X = data.data[:3]
    average = np.mean([x[:50] for x in X], axis=0)
    ax = plot_trajectories_3d(X, averages=[average], labels=["avg"])
    assert len(ax.lines) == 4
    for line, traj in zip(ax.lines[:3], X):
        np.testing.assert_array_equal(_line_xyz(line), traj[:, :3])
    np.testing.assert_array_equal(_line_xyz(ax.lines[3]), average[:, :3])
    assert ax.get_legend_handles_labels()[1] == ["avg"]
    assert ax.name == "3d"


def test_draws_on_given_axes_and_styles():
    figure = plt.figure()
    ax = figure.add_subplot(projection="3d")
    t = np.linspace(0, 1, 10)[:, None]
    X = [np.hstack([t, t, t]), np.hstack([t, -t, t])]
    out = plot_trajectories_3d(X, averages={"a": X[0], "b": X[1]}, ax=ax,
                               trajectory_kwargs={"color": "green"})
    assert out is ax
    assert ax.lines[0].get_color() == "green"
    # Figure 2's convention: first average dotted blue, second solid red.
    assert ax.lines[2].get_linestyle() == ":"
    assert ax.lines[3].get_linestyle() == "-"
    assert ax.lines[3].get_color() == "tab:red"


def test_figure2_shows_the_papers_type_with_both_averages(data):
    figure = plot_figure2(data, n_waypoints=40, n_kernels=10)
    ax = figure.axes[0]
    members = [x for x, lab in zip(data.data, data.target) if lab == FIGURE2]
    assert ax.get_title() == (
        f"x = \N{MINUS SIGN}10 mm, y = +10 mm, no rotation: {len(members)} corrections")
    assert len(ax.lines) == len(members) + 2
    for line, traj in zip(ax.lines, members):
        np.testing.assert_array_equal(_line_xyz(line), traj[:, :3])
    expected_mean = mean_trajectory(members, n_kernels=10, n_waypoints=40)
    expected_dba = dba(members, n_kernels=10, n_waypoints=40)
    np.testing.assert_allclose(_line_xyz(ax.lines[-2]), expected_mean[:, :3])
    np.testing.assert_allclose(_line_xyz(ax.lines[-1]), expected_dba[:, :3])
    assert ax.get_legend_handles_labels()[1] == ["arithmetic mean", "DBA"]


def test_figure2_label_from_error_types_table(data):
    # Labels that are not the simulator's: found through the offsets table.
    renamed = np.where(data.target == FIGURE2, "paper-type", "other-type")
    table = pd.DataFrame(
        {"dx_mm": [10, -10], "dy_mm": [0, 10], "rx_deg": 0, "ry_deg": 0,
         "rz_deg": 0}, index=["other-type", "paper-type"])
    figure = plot_figure2((data.data, renamed), error_types=table,
                          n_waypoints=30, n_kernels=8)
    # the paper's type, titled by its offsets from the table
    assert figure.axes[0].get_title().startswith(
        "x = \N{MINUS SIGN}10 mm, y = +10 mm, no rotation:")
    figure = plot_figure2((data.data, renamed), n_waypoints=30, n_kernels=8)
    assert figure.axes[0].get_title().startswith("other-type:")  # sorted, as is
    figure = plot_figure2(data, label=OTHER, n_waypoints=30, n_kernels=8)
    assert figure.axes[0].get_title().startswith("x = +10 mm, y = 0 mm, no rotation:")


@pytest.mark.parametrize("offsets, title", [
    ((-10, 10, 0, 0, 0), "x = \N{MINUS SIGN}10 mm, y = +10 mm, no rotation"),
    ((-10, 0, 0, 10, 0), "x = \N{MINUS SIGN}10 mm, y = 0 mm, rotated +10\N{DEGREE SIGN} about y"),
    ((10, 10, 0, 0, -10), "x = +10 mm, y = +10 mm, rotated \N{MINUS SIGN}10\N{DEGREE SIGN} about z"),
])
def test_titles_from_the_offsets_of_simulator_labels(offsets, title):
    from skpih.datasets import error_type_label
    from skpih.plotting import _offsets_title

    assert _offsets_title(error_type_label(*offsets), None) == title


def test_parse_error_type_label_inverts_error_type_label():
    from skpih.datasets import ERROR_TYPES, error_type_label
    from skpih.datasets._presets import parse_error_type_label

    names = ("dx_mm", "dy_mm", "rx_deg", "ry_deg", "rz_deg")
    for offsets in ERROR_TYPES:
        label = error_type_label(*offsets)
        assert parse_error_type_label(label) == dict(zip(names, offsets))
    for other in ("x-010_y+10_rx0_ry0_rz0", "x+0_y0_rx0_ry0_rz0",
                  "x-10_y+10", "paper-type", 3, None):
        assert parse_error_type_label(other) is None


def test_axes_have_one_scale_in_mm_from_the_end_point():
    # 80 mm of z and 14 mm of x: one millimetre as long along every axis
    s = np.linspace(0, 1, 50)[:, None]
    end = np.array([0.4, 0.1, 0.2])
    X = [end + np.hstack([0.014 * (1 - s), 0.03 * (1 - s) ** 2, 0.08 * np.sin(np.pi * s)]),
         end + np.hstack([0.010 * (1 - s), 0.02 * (1 - s), 0.06 * np.sin(np.pi * s)])]
    ax = plot_trajectories_3d(X)
    limits = np.array([ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()])
    ranges = limits[:, 1] - limits[:, 0]
    aspect = np.asarray(ax.get_box_aspect(), dtype=float) if hasattr(
        ax, "get_box_aspect") else np.asarray(ax._box_aspect, dtype=float)
    np.testing.assert_allclose(aspect / aspect.max(), ranges / ranges.max())
    # every drawn point inside the limits; no side flatter than the floor
    assert np.all(ranges >= 0.3 * ranges.max() - 1e-12)
    for axis, (lo, hi) in zip(range(3), limits):
        values = np.concatenate([x[:, axis] for x in X])
        assert lo <= values.min() and values.max() <= hi
    # ticks at round millimetres relative to the (median) end point, at most 5
    ax.figure.canvas.draw()
    for axis, zero in zip((ax.xaxis, ax.yaxis, ax.zaxis), end):
        ticks = [t for t in axis.get_majorticklocs()
                 if axis.get_view_interval()[0] <= t <= axis.get_view_interval()[1]]
        assert 2 <= len(ticks) <= 5
        mm = (np.asarray(ticks) - zero) * 1e3
        np.testing.assert_allclose(mm, np.round(mm), atol=1e-6)
        labels = [label.get_text() for label in axis.get_ticklabels() if label.get_text()]
        assert all("-" not in text for text in labels)  # a real minus sign
    assert ax.get_zlabel() == "z [mm]"


def test_bad_input(data):
    t = np.linspace(0, 1, 10)[:, None]
    with pytest.raises(ValueError, match="3 channels.*7 channels"):
        plot_trajectories_3d([np.hstack([t, t])])
    with pytest.raises(ValueError, match="labels has 2 entries for 1"):
        plot_trajectories_3d([np.hstack([t, t, t])],
                             averages=[np.hstack([t, t, t])],
                             labels=["a", "b"])
    with pytest.raises(ValueError, match="ax must be a 3-D Axes"):
        plot_trajectories_3d([np.hstack([t, t, t])],
                             ax=plt.figure().add_subplot())
    with pytest.raises(ValueError, match="label 'nope' is not in the data"):
        plot_figure2(data, label="nope")
    with pytest.raises(TypeError, match="data must be a Bunch"):
        plot_figure2(data.data)


def test_importing_skpih_does_not_import_pyplot():
    code = ("import sys, skpih, skpih.plotting, skpih.experiments, skpih.cli;"
            "print('matplotlib.pyplot' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "False"


def test_frames_draw_the_rotation_matrix_columns_every_k_waypoints():
    from scipy.spatial.transform import Rotation

    from skpih.plotting import plot_trajectories_3d

    rng = np.random.default_rng(4)
    n = 23
    quats = Rotation.random(n, random_state=5).as_quat()  # scalar last
    pose = np.hstack([rng.normal(size=(n, 3)), quats[:, [3, 0, 1, 2]]])
    ax = plot_trajectories_3d([pose], averages={"p": pose}, frames=5,
                              frame_length=0.5)
    collections = {c.get_label(): c for c in ax.collections
                   if c.get_label().startswith("frames")}
    assert sorted(collections) == ["frames x", "frames y", "frames z"]
    index = [0, 5, 10, 15, 20, 22]  # every 5, and the last
    matrices = Rotation.from_quat(quats[index]).as_matrix()
    for k, name in enumerate("xyz"):
        segments = collections[f"frames {name}"]._segments3d
        assert len(segments) == len(index)
        for seg, i, m in zip(segments, index, matrices):
            np.testing.assert_allclose(seg[0], pose[i, :3], atol=1e-12)
            np.testing.assert_allclose(seg[1] - seg[0], 0.5 * m[:, k], atol=1e-12)
    plt.close("all")


def test_frames_need_poses_and_a_valid_step():
    from skpih.plotting import plot_trajectories_3d

    X = [np.random.default_rng(0).normal(size=(10, 3))]
    with pytest.raises(ValueError, match="must hold poses"):
        plot_trajectories_3d(X, frames=2)
    for bad in (0, 1.5, True):
        with pytest.raises(ValueError, match="frames must be None or an int"):
            plot_trajectories_3d(X, frames=bad)
    plt.close("all")


def test_plot_early_recognition_draws_mean_accuracy_per_method():
    import pandas as pd

    from skpih.plotting import plot_early_recognition

    results = pd.DataFrame({
        "configuration": "dba-dtw", "repeat": [0, 0, 1, 1] * 2,
        "fraction": [0.5, 0.5, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0],
        "method": ["predict_prefix", "predict"] * 4,
        "accuracy": [0.9, 0.4, 0.7, 0.2, 1.0, 1.0, 1.0, 0.8]})
    figure = plot_early_recognition(results)
    lines = {c.get_label(): c.lines[0] for c in figure.axes[0].containers}
    np.testing.assert_allclose(lines["dba-dtw, predict_prefix"].get_ydata(), [80, 100])
    np.testing.assert_allclose(lines["dba-dtw, predict"].get_ydata(), [30, 90])
    with pytest.raises(ValueError, match="lacks the columns"):
        plot_early_recognition(results.drop(columns="method"))
    with pytest.raises(TypeError):
        plot_early_recognition([1, 2])
    plt.close("all")
