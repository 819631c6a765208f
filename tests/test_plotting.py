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


def _mm(points, origin):
    return 1e3 * (np.asarray(points) - origin)


def test_figure2_shows_the_papers_type_with_both_averages_in_three_views(data):
    figure = plot_figure2(data, n_waypoints=40, n_kernels=10)
    members = [x for x, lab in zip(data.data, data.target) if lab == FIGURE2]
    assert figure.get_suptitle() == (
        f"x = \N{MINUS SIGN}10 mm, y = +10 mm, no rotation: {len(members)} "
        "corrections and their averages")
    ax3d, top, side = figure.axes
    assert [ax.get_title() for ax in figure.axes] == [
        "3-D view", "from above", "height over time"]
    assert ax3d.name == "3d"
    expected_mean = mean_trajectory(members, n_kernels=10, n_waypoints=40)[:, :3]
    expected_dba = dba(members, n_kernels=10, n_waypoints=40)[:, :3]
    # the 3-D view: the positions as they are (ticks relative to the end)
    assert len(ax3d.lines) == len(members) + 2
    for line, traj in zip(ax3d.lines, members):
        np.testing.assert_array_equal(_line_xyz(line), traj[:, :3])
    np.testing.assert_allclose(_line_xyz(ax3d.lines[-2]), expected_mean)
    np.testing.assert_allclose(_line_xyz(ax3d.lines[-1]), expected_dba)
    # the projections, in mm from the corrections' median end point
    origin = np.median([traj[-1, :3] for traj in members], axis=0)
    everything = [traj[:, :3] for traj in members] + [expected_mean, expected_dba]
    assert len(top.lines) == len(side.lines) == len(everything)
    for line_top, line_side, points in zip(top.lines, side.lines, everything):
        mm = _mm(points, origin)
        np.testing.assert_allclose(np.column_stack(line_top.get_data()), mm[:, :2])
        np.testing.assert_allclose(line_side.get_ydata(), mm[:, 2])
        np.testing.assert_allclose(line_side.get_xdata(),
                                   np.linspace(0, 1, len(points)))
    # both averages distinct: the paper's blue dotted mean, red solid DBA
    for ax in (top, side):
        mean_line, dba_line = ax.lines[-2:]
        assert (mean_line.get_color(), mean_line.get_linestyle()) == ("tab:blue", ":")
        assert (dba_line.get_color(), dba_line.get_linestyle()) == ("tab:red", "-")
        assert mean_line.get_zorder() > dba_line.get_zorder() > ax.lines[0].get_zorder()
    labels = [text.get_text() for text in figure.legends[0].get_texts()]
    assert labels == [f"the {len(members)} corrections",
                      "arithmetic mean (RBF-resampled)", "DBA average"]


def test_figure2_has_one_height_reference(data):
    # the 3-D view's height axis and the height plot read the same numbers
    figure = plot_figure2(data, n_waypoints=40, n_kernels=10)
    ax3d, top, side = figure.axes
    assert ax3d.get_zlabel() == side.get_ylabel() == "height above end [mm]"
    assert ax3d.get_xlabel() == top.get_xlabel() == "x [mm]"
    figure.canvas.draw()
    members = [x for x, lab in zip(data.data, data.target) if lab == FIGURE2]
    end_height = np.median([traj[-1, 2] for traj in members])
    lo, hi = ax3d.get_zlim3d()
    ticks = [t for t in ax3d.zaxis.get_majorticklocs() if lo <= t <= hi]
    formatter = ax3d.zaxis.get_major_formatter()
    shown = [float(formatter(t, k).replace("\N{MINUS SIGN}", "-"))
             for k, t in enumerate(ticks)]
    np.testing.assert_allclose(shown, 1e3 * (np.asarray(ticks) - end_height),
                               atol=1e-6)
    heights = np.concatenate([line.get_ydata() for line in side.lines])
    assert heights.min() >= 1e3 * (lo - end_height) - 1e-6
    assert heights.max() <= 1e3 * (hi - end_height) + 1e-6
    caption = " ".join(text.get_text() for text in figure.texts)
    assert "median end point" in caption and "height above" in caption


def test_figure2_side_view_over_x_and_bad_arguments(data):
    figure = plot_figure2(data, n_waypoints=30, n_kernels=8, side="x")
    side = figure.axes[2]
    assert side.get_title() == "from the side (height over x)"
    assert side.get_xlabel() == "x [mm]"
    members = [x for x, lab in zip(data.data, data.target) if lab == FIGURE2]
    origin = np.median([traj[-1, :3] for traj in members], axis=0)
    np.testing.assert_allclose(side.lines[0].get_xdata(),
                               _mm(members[0][:, 0], origin[0]))
    with pytest.raises(ValueError, match="side must be one of"):
        plot_figure2(data, side="z")
    busy = plt.figure()
    busy.add_subplot()
    with pytest.raises(ValueError, match="figure must be empty"):
        plot_figure2(data, figure=busy)
    empty = plt.figure()
    assert plot_figure2(data, n_waypoints=30, n_kernels=8, figure=empty) is empty


def test_figure2_label_from_error_types_table(data):
    # Labels that are not the simulator's: found through the offsets table.
    renamed = np.where(data.target == FIGURE2, "paper-type", "other-type")
    table = pd.DataFrame(
        {"dx_mm": [10, -10], "dy_mm": [0, 10], "rx_deg": 0, "ry_deg": 0,
         "rz_deg": 0}, index=["other-type", "paper-type"])
    figure = plot_figure2((data.data, renamed), error_types=table,
                          n_waypoints=30, n_kernels=8)
    # the paper's type, titled by its offsets from the table
    assert figure.get_suptitle().startswith(
        "x = \N{MINUS SIGN}10 mm, y = +10 mm, no rotation:")
    figure = plot_figure2((data.data, renamed), n_waypoints=30, n_kernels=8)
    assert figure.get_suptitle().startswith("other-type:")  # sorted, as is
    figure = plot_figure2(data, label=OTHER, n_waypoints=30, n_kernels=8)
    assert figure.get_suptitle().startswith("x = +10 mm, y = 0 mm, no rotation:")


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
    assert ax.get_zlabel() == "height above end [mm]"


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


def _novelty_rows(configurations, scores=("neighbors", "prototype"), seed=0):
    rng = np.random.default_rng(seed)
    rows = []
    for name in configurations:
        for score in scores:
            for held_out in range(3):
                row = {"configuration": name, "novelty_score": score,
                       "n_known": 10 + held_out}
                for alpha in (0.05, 0.1, 0.2):
                    row[f"false_alarm_at_{alpha}"] = rng.uniform(0, 2 * alpha)
                rows.append(row)
    return pd.DataFrame(rows)


def _data_lines(ax):
    return [line for line in ax.lines if line.get_label() != "nominal"]


def test_novelty_calibration_one_panel_per_score_one_colour_per_configuration():
    from matplotlib.colors import to_hex

    from skpih.plotting import plot_novelty_calibration

    names = [f"configuration-{k}" for k in range(8)]
    results = _novelty_rows(names)
    figure = plot_novelty_calibration(results)
    assert len(figure.axes) == 2
    assert [ax.get_title() for ax in figure.axes] == [
        'novelty_score="neighbors"', 'novelty_score="prototype"']
    colours = []
    for ax, score in zip(figure.axes, ("neighbors", "prototype")):
        lines = _data_lines(ax)
        assert [line.get_label() for line in lines] == names
        colours.append([to_hex(line.get_color()) for line in lines])
        for line, name in zip(lines, names):  # the pooled rates
            rows = results[(results.configuration == name)
                           & (results.novelty_score == score)]
            w = rows["n_known"].to_numpy(float)
            expected = [np.sum(rows[f"false_alarm_at_{a}"] * w) / w.sum()
                        for a in (0.05, 0.1, 0.2)]
            np.testing.assert_allclose(line.get_ydata(), expected)
    assert len(set(colours[0])) == len(names)   # distinct within a panel
    assert colours[0] == colours[1]              # the same across panels
    legend = [t.get_text() for t in figure.axes[-1].get_legend().get_texts()]
    assert legend == [*names, "nominal"]


def test_novelty_calibration_beyond_ten_and_twenty_configurations():
    from matplotlib.colors import to_hex

    from skpih.plotting import plot_novelty_calibration

    fifteen = _novelty_rows([f"c{k}" for k in range(15)], scores=("neighbors",))
    ax = plt.figure().add_subplot()
    figure = plot_novelty_calibration(fifteen, ax=ax)
    assert figure.axes == [ax]
    assert len({to_hex(line.get_color()) for line in _data_lines(ax)}) == 15
    # small multiples: ten configurations per row of panels
    many = _novelty_rows([f"c{k}" for k in range(25)])
    figure = plot_novelty_calibration(many)
    assert len(figure.axes) == 3 * 2
    counts = [len(_data_lines(ax)) for ax in figure.axes]
    assert counts == [10, 10, 10, 10, 5, 5]
    for ax in figure.axes:
        assert len({to_hex(line.get_color()) for line in _data_lines(ax)}) == \
            len(_data_lines(ax))
    with pytest.raises(ValueError, match="leave ax None"):
        plot_novelty_calibration(many, ax=plt.figure().add_subplot())


def test_novelty_calibration_missing_combinations_stay_in_the_legend():
    from skpih.plotting import plot_novelty_calibration

    results = pd.concat([_novelty_rows(["dba-dtw"]),
                         _novelty_rows(["nn-dtw"], scores=("neighbors",))])
    figure = plot_novelty_calibration(results)
    neighbors, prototype = figure.axes
    assert [line.get_label() for line in _data_lines(prototype)] == ["dba-dtw"]
    legend = [t.get_text() for t in prototype.get_legend().get_texts()]
    assert legend == ["dba-dtw", "nn-dtw", "nominal"]


def test_plot_early_recognition_colours_configurations_and_styles_methods():
    from matplotlib.colors import to_hex

    from skpih.plotting import plot_early_recognition

    rows = [{"configuration": name, "repeat": r, "fraction": f, "method": m,
             "accuracy": f * (0.9 if m == "predict_prefix" else 0.5)}
            for name in ("dba-dtw", "nn-dtw") for r in range(2)
            for f in (0.25, 0.5, 1.0) for m in ("predict_prefix", "predict")]
    figure = plot_early_recognition(pd.DataFrame(rows))
    bars = {c.get_label(): c.lines[0] for c in figure.axes[0].containers}
    assert sorted(bars) == sorted(f"{n}, {m}" for n in ("dba-dtw", "nn-dtw")
                                  for m in ("predict_prefix", "predict"))
    colour = {label: to_hex(line.get_color()) for label, line in bars.items()}
    for name in ("dba-dtw", "nn-dtw"):
        assert colour[f"{name}, predict_prefix"] == colour[f"{name}, predict"]
    assert colour["dba-dtw, predict"] != colour["nn-dtw, predict"]
    for label, line in bars.items():
        assert line.get_linestyle() == ("-" if label.endswith("prefix") else "--")
        # shifted sideways by less than two percentage points
        assert np.all(np.abs(line.get_xdata() - [25, 50, 100]) < 2)
    np.testing.assert_allclose(bars["nn-dtw, predict"].get_ydata(), [12.5, 25, 50])
