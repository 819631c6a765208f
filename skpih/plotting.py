"""Matplotlib figures: trajectories in 3-D, the paper's Figure 2 and the
experiment's plots.

Every figure of trajectories uses one reference: positions in millimetres
from the median end point of the plotted corrections. Corrections end with
the peg in the hole, so ``x`` and ``y`` are then the offsets from the hole's
axis and the height is the height above the inserted pose.

matplotlib is imported inside the functions, so importing skpih stays light;
no function calls ``plt.show()``.
"""

import numpy as np

from ._utils.layouts import POSITION
from ._utils.validation import check_trajectories, check_trajectory

__all__ = ["FIGURE2_OFFSETS", "plot_trajectories_3d", "plot_figure2",
           "plot_generated_correction", "plot_novelty_calibration",
           "plot_early_recognition"]

#: Offsets of the error type of the paper's Figure 2: peg tip at
#: x = -10 mm, y = +10 mm, no rotation.
FIGURE2_OFFSETS = {"dx_mm": -10, "dy_mm": 10, "rx_deg": 0, "ry_deg": 0,
                   "rz_deg": 0}

# Figure 2 of the paper: arithmetic mean blue and dotted, DBA red and solid.
_AVERAGE_STYLES = (
    {"color": "tab:blue", "linestyle": ":", "linewidth": 2.5},
    {"color": "tab:red", "linestyle": "-", "linewidth": 2.5},
)


def _positions(trajectories, layout, name):
    if layout == "generic":
        raise ValueError(
            f"{name} must hold positions (3 channels) or poses (7 channels) "
            f"to be plotted in 3-D, got {trajectories[0].shape[1]} channels."
        )
    return [traj[:, POSITION] for traj in trajectories]


def _check_averages(averages, labels):
    """Return the averages as a list of (label, trajectory) pairs."""
    if averages is None:
        if labels is not None:
            raise ValueError("labels were given without averages.")
        return []
    if isinstance(averages, dict):
        if labels is not None:
            raise ValueError(
                "labels must be None when averages is a dict (its keys are "
                "the labels)."
            )
        return list(averages.items())
    if isinstance(averages, np.ndarray) and averages.ndim == 2:
        averages = [averages]
    averages = list(averages)
    if labels is None:
        labels = [f"average {k}" for k in range(len(averages))]
    labels = list(labels)
    if len(labels) != len(averages):
        raise ValueError(
            f"labels has {len(labels)} entries for {len(averages)} averages."
        )
    return list(zip(labels, averages))


def _check_frames(frames, frame_length):
    from numbers import Integral, Real

    if isinstance(frames, (bool, np.bool_)) or not isinstance(frames, Integral) \
            or frames < 1:
        raise ValueError(f"frames must be None or an int >= 1, got {frames!r}.")
    if frame_length is not None and (
            isinstance(frame_length, (bool, np.bool_))
            or not isinstance(frame_length, Real)
            or not np.isfinite(frame_length) or frame_length <= 0):
        raise ValueError(
            f"frame_length must be None or a positive number, got {frame_length!r}.")
    return int(frames)


def _draw_frames(ax, poses, every, length):
    """Coordinate triads of internal poses every ``every`` waypoints."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection
    from scipy.spatial.transform import Rotation

    segments = [[], [], []]
    for pose in poses:
        index = np.unique(np.r_[np.arange(0, pose.shape[0], every),
                                pose.shape[0] - 1])
        origin = pose[index, :3]
        # internal quaternions are scalar first, scipy's scalar last
        axes = Rotation.from_quat(pose[index][:, [4, 5, 6, 3]]).as_matrix()
        for k in range(3):
            tips = origin + length * axes[:, :, k]
            segments[k] += [np.stack([o, t]) for o, t in zip(origin, tips)]
    for k, (name, color) in enumerate(zip("xyz", ("tab:red", "tab:green",
                                                  "tab:blue"))):
        collection = Line3DCollection(segments[k], colors=color,
                                      linewidths=1.2, label=f"frames {name}")
        ax.add_collection3d(collection)


#: Axis labels of the one reference of every trajectory figure (the median
#: end point of the corrections; see the module docstring).
_AXIS_LABELS = {"x": "x [mm]", "y": "y [mm]", "z": "height above end [mm]"}
_REFERENCE_NOTE = ("millimetres from the corrections' median end point (the peg "
                   "in the hole): x, y from the hole axis, height above the "
                   "inserted pose")

#: A box side is never drawn shorter than this fraction of the longest one:
#: the limits of a flat axis are widened (equal scale kept) instead.
_MIN_BOX_FRACTION = 0.3
_MM = 1e3


def _mm_text(value):
    """A tick label in millimetres: no ``-0``, no rounding noise."""
    value = round(float(value), 6)
    return f"{value + 0.0:g}".replace("-", "\N{MINUS SIGN}")


def _equal_mm_axes(ax, points, origin):
    """Equal scale on all three axes, ticks in mm relative to ``origin``.

    The limits enclose ``points`` (metres) with a margin; an axis whose data
    range is below ``_MIN_BOX_FRACTION`` of the longest is widened around its
    centre; the box aspect is the ratio of the limits' ranges, so one
    millimetre is as long along x, y and z. At most five ticks per axis, at
    round millimetre values relative to ``origin``.
    """
    from matplotlib.ticker import FuncFormatter, Locator, MaxNLocator

    class MillimetreLocator(Locator):
        def __init__(self, centre):
            self.centre = centre
            self.mm = MaxNLocator(nbins=4, steps=[1, 2, 2.5, 5, 10])

        def __call__(self):
            return self.tick_values(*self.axis.get_view_interval())

        def tick_values(self, vmin, vmax):
            ticks = self.mm.tick_values((vmin - self.centre) * _MM,
                                        (vmax - self.centre) * _MM)
            return self.centre + np.asarray(ticks) / _MM

    lo, hi = points.min(axis=0), points.max(axis=0)
    span = max(float(np.max(hi - lo)), 1e-3)
    ranges = np.maximum(hi - lo, _MIN_BOX_FRACTION * span) * 1.08
    centre = (lo + hi) / 2
    limits = np.column_stack([centre - ranges / 2, centre + ranges / 2])
    ax.set_xlim3d(*limits[0])
    ax.set_ylim3d(*limits[1])
    ax.set_zlim3d(*limits[2])
    ax.set_box_aspect(tuple(ranges))
    for axis, name, zero in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz", origin):
        axis.set_major_locator(MillimetreLocator(zero))
        axis.set_major_formatter(FuncFormatter(
            lambda value, _, zero=zero: _mm_text((value - zero) * _MM)))
    ax.set_xlabel(_AXIS_LABELS["x"])
    ax.set_ylabel(_AXIS_LABELS["y"])
    ax.set_zlabel(_AXIS_LABELS["z"])


def plot_trajectories_3d(X, averages=None, labels=None, ax=None, *,
                         average_styles=None, trajectory_kwargs=None,
                         frames=None, frame_length=None):
    """Plot the positions of trajectories and their averages in 3-D.

    The axes have one scale (a millimetre is as long along x, y and z, from
    the data's ranges, with :meth:`~mpl_toolkits.mplot3d.axes3d.Axes3D.set_box_aspect`)
    and are labelled in millimetres relative to the median end point of
    ``X``, the reference of every skpih figure of trajectories: for
    corrections, which all end with the peg in the hole, x and y are then
    the offsets from the hole's axis and the height (``z``) is the height
    above the inserted pose. The lines themselves are drawn in the units of
    the data (metres), so more lines can be added to the axes as they are.

    Parameters
    ----------
    X : list of array-like of shape (n_samples_i, 3 or 7) or array-like
        The trajectories (positions or poses, see :ref:`data_model`); drawn
        as thin grey lines.
    averages : None, array-like of shape (n_waypoints, 3 or 7), list of \
            such arrays, or dict of str to array-like, default=None
        Average trajectories drawn as thick lines; a dict maps legend labels
        to averages.
    labels : list of str or None, default=None
        Legend labels of the averages when ``averages`` is not a dict
        (default ``"average 0"``, ...).
    ax : matplotlib 3-D Axes or None, default=None
        Axes to draw on (``projection="3d"``); a new figure if None.
    average_styles : list of dict or None, default=None
        Line keyword arguments per average; the default draws the first
        average blue and dotted and the second red and solid, as the paper's
        Figure 2.
    trajectory_kwargs : dict or None, default=None
        Line keyword arguments of the trajectories, updating
        ``{"color": "0.5", "linewidth": 0.8, "alpha": 0.8}``.
    frames : int or None, default=None
        Draw the orientation as a small coordinate triad (x red, y green,
        z blue: the columns of the rotation matrix of the quaternion) every
        ``frames`` waypoints, first and last included: on the averages if
        any are given, else on the trajectories. Poses only (7 channels).
    frame_length : float or None, default=None
        Length of the triads' axes in the data's units; None: 6 % of the
        largest extent of the plotted positions.

    Returns
    -------
    ax : matplotlib 3-D Axes
        With ``frames``, three ``Line3DCollection`` per triad set (its
        ``x``, ``y`` and ``z`` axes), labelled ``"frames x"`` etc.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 1, 20)[:, None]
    >>> X = [np.hstack([t, t ** 2, k * t]) for k in range(3)]
    >>> ax = plot_trajectories_3d(X, averages={"mean": np.mean(X, axis=0)})
    >>> len(ax.lines), ax.get_legend_handles_labels()[1]
    (4, ['mean'])
    """
    import matplotlib.pyplot as plt

    trajectories, layout = check_trajectories(X)
    positions = _positions(trajectories, layout, "X")
    pairs = _check_averages(averages, labels)
    checked, posed = [], []
    for k, (label, average) in enumerate(pairs):
        average, avg_layout = check_trajectory(average, name=f"averages[{k}]")
        checked.append((str(label),
                        _positions([average], avg_layout,
                                   f"averages[{k}]")[0]))
        posed.append((average, avg_layout, f"averages[{k}]"))
    if frames is not None:
        frames = _check_frames(frames, frame_length)
        if not posed:
            posed = [(t, layout, "X") for t in trajectories]
        for pose, pose_layout, name in posed:
            if pose_layout != "pose":
                raise ValueError(
                    f"frames draws orientations, so {name} must hold poses "
                    f"(7 channels), got layout {pose_layout!r}.")
    if average_styles is None:
        average_styles = [
            _AVERAGE_STYLES[k] if k < len(_AVERAGE_STYLES) else {}
            for k in range(len(checked))
        ]
    average_styles = list(average_styles)
    if len(average_styles) != len(checked):
        raise ValueError(
            f"average_styles has {len(average_styles)} entries for "
            f"{len(checked)} averages."
        )
    if ax is None:
        ax = plt.figure(figsize=(7, 6)).add_subplot(projection="3d")
    elif getattr(ax, "name", None) != "3d":
        raise ValueError(
            "ax must be a 3-D Axes (created with projection='3d')."
        )
    style = {"color": "0.5", "linewidth": 0.8, "alpha": 0.8}
    style.update(trajectory_kwargs or {})
    for traj in positions:
        ax.plot(traj[:, 0], traj[:, 1], traj[:, 2], **style)
    for (label, average), kwargs in zip(checked, average_styles):
        ax.plot(average[:, 0], average[:, 1], average[:, 2], label=label,
                **kwargs)
    if frames is not None:
        if frame_length is None:
            points = np.concatenate(positions + [a for _, a in checked])
            frame_length = 0.06 * float(np.ptp(points, axis=0).max() or 1.0)
        _draw_frames(ax, [p for p, _, _ in posed], frames, frame_length)
    drawn = np.vstack(positions + [average for _, average in checked])
    origin = np.median([traj[-1] for traj in positions], axis=0)
    _equal_mm_axes(ax, drawn, origin)
    if checked:
        ax.legend(loc="upper left")
    return ax


def _signed_mm(value, unit):
    value = int(value) if float(value).is_integer() else float(value)
    text = "0" if value == 0 else f"{value:+g}"
    return text.replace("-", "\N{MINUS SIGN}") + unit


def _offsets_title(label, error_types):
    """``"x = −10 mm, y = +10 mm, no rotation"`` for an error type, from the
    ``error_types`` table or the simulator's label; None if neither says."""
    from .datasets._presets import parse_error_type_label

    offsets = None
    columns = ("dx_mm", "dy_mm", "rx_deg", "ry_deg", "rz_deg")
    if (error_types is not None and set(columns) <= set(error_types.columns)
            and label in error_types.index):
        row = error_types.loc[label]
        offsets = {column: float(row[column]) for column in columns}
    if offsets is None:
        offsets = parse_error_type_label(label)
    if offsets is None:
        return None
    title = (f"x = {_signed_mm(offsets['dx_mm'], ' mm')}, "
             f"y = {_signed_mm(offsets['dy_mm'], ' mm')}")
    rotations = [f"{_signed_mm(offsets[f'r{axis}_deg'], chr(176))} about {axis}"
                 for axis in "xyz" if offsets[f"r{axis}_deg"] != 0]
    return title + (", rotated " + ", ".join(rotations) if rotations
                    else ", no rotation")


def _figure2_label(y, error_types):
    """The label of Figure 2's error type in ``y``, or the first label."""
    from .datasets import error_type_label

    if error_types is not None and set(FIGURE2_OFFSETS) <= set(
        error_types.columns
    ):
        match = np.ones(len(error_types), dtype=bool)
        for column, value in FIGURE2_OFFSETS.items():
            match &= np.isclose(error_types[column].to_numpy(float), value)
        candidates = [label for label in error_types.index[match]
                      if label in set(y.tolist())]
        if candidates:
            return candidates[0]
    label = error_type_label(**FIGURE2_OFFSETS)
    if label in set(y.tolist()):
        return label
    return np.unique(y)[0]


#: Figure 2's projections: the horizontal axis of the side view.
_SIDES = ("x", "y", "time")


def _project_mm(ax, lines, columns, origin):
    """Draw ``(label, points, style)`` lines of ``columns`` in mm from ``origin``."""
    for label, points, style in lines:
        coords = [_MM * (points[:, c] - origin[c]) if c is not None
                  else np.linspace(0.0, 1.0, len(points)) for c in columns]
        ax.plot(*coords, label=label, **style)


def plot_figure2(data, label=None, *, error_types=None, n_kernels=25,
                 n_waypoints=150, side="time", figure=None):
    """Plot the paper's Figure 2: one error type's corrections and both averages.

    The corrections of one error type as thin grey lines, with their
    arithmetic mean after RBF resampling
    (:func:`skpih.barycenters.mean_trajectory`, blue, dotted) and their DBA
    average (:func:`skpih.barycenters.dba`, red, solid), in three views side
    by side so that both averages are visible where they overlap in one: the
    3-D view of the paper's figure and, stacked beside it, the positions
    from above (``x`` against ``y``) and the height over the normalised time (or over ``x`` or ``y``,
    ``side``), where the mean, a waypoint-by-waypoint compromise, and DBA,
    which follows the corrections' shared shape, part most visibly. All views use the reference of every skpih
    figure of trajectories: millimetres from the corrections' median end
    point (the peg in the hole), so ``x``, ``y`` are the offsets from the
    hole's axis and the height is the height above the inserted pose (see
    :func:`plot_trajectories_3d`); a caption under the views says so. The
    title gives the error type's offsets ("x = −10 mm, y = +10 mm, no
    rotation"), read from ``error_types`` or from a label of
    :func:`skpih.datasets.error_type_label`; other labels are shown as they
    are.

    Parameters
    ----------
    data : Bunch or tuple (X, y)
        Trajectories and error-type labels, e.g. the output of
        :func:`skpih.datasets.load_peg_in_hole`.
    label : object or None, default=None
        Error type to plot. None: the type of the paper's figure (peg tip at
        x = -10 mm, y = +10 mm, no rotation, :data:`FIGURE2_OFFSETS`), found
        through ``error_types`` or the simulator's label; if the data hold no
        such type, the first label in sorted order (the title names the type
        shown).
    error_types : pandas.DataFrame or None, default=None
        Offsets per label (columns ``dx_mm, dy_mm, rx_deg, ry_deg,
        rz_deg``); defaults to ``data.error_types`` if present.
    n_kernels : int, default=25
        RBF kernels of the averages.
    n_waypoints : int, default=150
        Waypoints of the averages.
    side : {"time", "x", "y"}, default="time"
        Horizontal axis of the third view: the time normalised to [0, 1] (a
        correction's samples, an average's waypoints, evenly spaced), or the
        ``x`` or ``y`` position (a side view).
    figure : matplotlib Figure or None, default=None
        An empty figure to draw on; a new one (11 x 7.5 inches) if None.

    Returns
    -------
    figure : matplotlib Figure
        Its axes are the 3-D view, the view from above and the side view,
        in that order; each draws the corrections, then the mean, then DBA.

    Examples
    --------
    >>> from skpih.datasets import make_peg_in_hole
    >>> data = make_peg_in_hole(n_corrections=3, random_state=0,
    ...                         error_types=["x-10_y+10_rx0_ry0_rz0"])
    >>> figure = plot_figure2(data, n_waypoints=40, n_kernels=10)
    >>> print(figure.get_suptitle())
    x = −10 mm, y = +10 mm, no rotation: 3 corrections and their averages
    >>> [ax.get_title() for ax in figure.axes]
    ['3-D view', 'from above', 'height over time']
    """
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from .barycenters import dba, mean_trajectory

    if hasattr(data, "data") and hasattr(data, "target"):
        X, y = data.data, data.target
        if error_types is None:
            error_types = getattr(data, "error_types", None)
    elif isinstance(data, (tuple, list)) and len(data) == 2:
        X, y = data
    else:
        raise TypeError(
            "data must be a Bunch with `data` and `target` or a tuple "
            f"(X, y), got {type(data).__name__}."
        )
    if side not in _SIDES:
        raise ValueError(f"side must be one of {_SIDES}, got {side!r}.")
    if figure is not None and figure.axes:
        raise ValueError("figure must be empty (it has axes already).")
    trajectories, layout = check_trajectories(X, name="data")
    _positions(trajectories, layout, "data")
    y = np.asarray(y)
    if y.shape != (len(trajectories),):
        raise ValueError(
            f"data has {len(trajectories)} trajectories but labels of shape "
            f"{y.shape}."
        )
    if label is None:
        label = _figure2_label(y, error_types)
    members = [traj for traj, lab in zip(trajectories, y) if lab == label]
    if not members:
        raise ValueError(
            f"label {label!r} is not in the data; labels: "
            f"{np.unique(y).tolist()}."
        )
    params = {"n_kernels": n_kernels, "n_waypoints": n_waypoints}
    averages = {
        "arithmetic mean": mean_trajectory(members, **params),
        "DBA": dba(members, **params),
    }
    if figure is None:
        figure = plt.figure(figsize=(11, 7.5))
    # the tall 3-D view on the left, the two projections stacked beside it
    grid = figure.add_gridspec(2, 2, width_ratios=(1, 1.45), hspace=0.42,
                               wspace=0.12, left=0.0, right=0.98, top=0.9,
                               bottom=0.17)
    ax3d = figure.add_subplot(grid[:, 0], projection="3d")
    plot_trajectories_3d(members, averages=averages, ax=ax3d)
    ax3d.get_legend().remove()
    ax3d.set_title("3-D view")
    ax3d.view_init(elev=22, azim=-60)
    ax3d.zaxis.labelpad = 8

    corrections = [traj[:, POSITION] for traj in members]
    origin = np.median([traj[-1] for traj in corrections], axis=0)
    style = {"color": "0.5", "linewidth": 0.8, "alpha": 0.8}
    # the dotted mean over the solid DBA line, so that both show where
    # they coincide
    lines = [(None, traj, style) for traj in corrections] + [
        (name, average[:, POSITION], dict(kwargs, zorder=zorder))
        for (name, average), kwargs, zorder in zip(
            averages.items(), _AVERAGE_STYLES, (4, 3))]
    top = figure.add_subplot(grid[0, 1])
    _project_mm(top, lines, (0, 1), origin)
    top.set(xlabel=_AXIS_LABELS["x"], ylabel=_AXIS_LABELS["y"],
            title="from above", aspect="equal", adjustable="box")
    side_ax = figure.add_subplot(grid[1, 1])
    column = {"x": 0, "y": 1, "time": None}[side]
    _project_mm(side_ax, lines, (column, 2), origin)
    side_ax.set(xlabel=_AXIS_LABELS[side] if side != "time"
                else "time (normalised: start 0, end 1)",
                ylabel=_AXIS_LABELS["z"],
                title="height over time" if side == "time"
                else f"from the side (height over {side})")
    for ax in (top, side_ax):
        ax.grid(True, linewidth=0.4, alpha=0.5)
    handles = [Line2D([], [], **style)] + [
        Line2D([], [], **kwargs) for kwargs in _AVERAGE_STYLES]
    names = [f"the {len(members)} corrections",
             "arithmetic mean (RBF-resampled)", "DBA average"]
    figure.legend(handles, names, loc="lower center", ncol=3,
                  bbox_to_anchor=(0.5, 0.045), frameon=False)
    figure.text(0.5, 0.015, "Positions in " + _REFERENCE_NOTE + ".",
                ha="center", fontsize="small", color="0.3")
    title = _offsets_title(label, error_types) or str(label)
    figure.suptitle(f"{title}: {len(members)} corrections and their averages")
    return figure


def plot_generated_correction(real, generated, times, std=None, *,
                              sampling_rate=100.0, title=None):
    """Plot a generated correction against the real corrections of its type.

    The real corrections as thin grey lines and the generated one in red, in
    the 3-D view and as the height over time (each real correction on its
    own time axis, the generated one on ``times``, with two standard
    deviations of its positional uncertainty ``std`` when given). Positions
    in the reference of every skpih figure of trajectories: millimetres from
    the real corrections' median end point.

    Parameters
    ----------
    real : list of array-like of shape (n_samples_i, 7) or (n_samples_i, 3)
        The real corrections (poses or positions).
    generated : array-like of shape (n_waypoints, 7) or (n_waypoints, 3)
        The generated correction, e.g. from
        :meth:`skpih.generation.StrategyGenerator.generate`.
    times : array-like of shape (n_waypoints,)
        Its time axis in seconds.
    std : array-like of shape (n_waypoints,) or None, default=None
        Its positional standard deviation in metres (``return_std=True``).
    sampling_rate : float, default=100.0
        Sampling rate of the real corrections in Hz.
    title : str or None, default=None
        Title of the figure.

    Returns
    -------
    figure : matplotlib Figure
        Its axes are the 3-D view and the height over time.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 1.0, 50)[:, None]
    >>> real = [t * [0.01, 0.0, 0.0] + np.sin(np.pi * t) * [0.0, 0.0, 0.02]
    ...         for _ in range(3)]
    >>> figure = plot_generated_correction(real, real[0], np.linspace(0, 0.49, 50))
    >>> [ax.get_title() for ax in figure.axes]
    ['3-D view', 'height over time']
    """
    import matplotlib.pyplot as plt

    real, layout = check_trajectories(real, name="real")
    _positions(real, layout, "real")
    generated, _ = check_trajectory(generated, layout=layout, name="generated")
    times = np.asarray(times, dtype=np.float64)
    if times.shape != (generated.shape[0],):
        raise ValueError(f"times must have one entry per waypoint of generated "
                         f"({generated.shape[0]}), got shape {times.shape}.")
    figure = plt.figure(figsize=(11, 4.5))
    ax3d = figure.add_subplot(1, 2, 1, projection="3d")
    plot_trajectories_3d(real, averages={"generated": generated}, ax=ax3d,
                         average_styles=[{"color": "tab:red",
                                          "linewidth": 2.5}])
    ax3d.set_title("3-D view")
    origin = np.median([t[-1, POSITION] for t in real], axis=0)
    ax = figure.add_subplot(1, 2, 2)
    for traj in real:
        ax.plot(np.arange(len(traj)) / float(sampling_rate),
                _MM * (traj[:, 2] - origin[2]), color="0.5", linewidth=0.8)
    height = _MM * (generated[:, 2] - origin[2])
    if std is not None:
        band = 2 * _MM * np.asarray(std, dtype=np.float64)
        ax.fill_between(times, height - band, height + band, color="tab:red",
                        alpha=0.2, label="± 2 standard deviations")
    ax.plot(times, height, color="tab:red", linewidth=2.5, label="generated")
    ax.plot([], [], color="0.5", linewidth=0.8,
            label=f"the {len(real)} real corrections")
    ax.set(xlabel="time (s)", ylabel=_AXIS_LABELS["z"],
           title="height over time")
    ax.grid(True, linewidth=0.4, alpha=0.5)
    ax.legend(fontsize="small")
    if title is not None:
        figure.suptitle(title)
    figure.tight_layout()
    return figure


#: The qualitative colour maps of the experiment's plots, the larger for
#: more series; beyond the largest, the plots become small multiples.
_QUALITATIVE = (("tab10", 10), ("tab20", 20))
_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "<", ">", "*")


def _colours(names):
    """A distinct colour per name (at most 20), in order."""
    import matplotlib

    for cmap, size in _QUALITATIVE:
        if len(names) <= size:
            colours = matplotlib.colormaps[cmap].colors
            return {name: colours[k] for k, name in enumerate(names)}
    raise ValueError(f"at most {_QUALITATIVE[-1][1]} colours, got {len(names)} names.")


def _chunks(names, size):
    return [names[k:k + size] for k in range(0, len(names), size)] or [[]]


def plot_novelty_calibration(results, ax=None):
    """Plot measured against nominal false-alarm rates of conformal novelty.

    One line per configuration and novelty score of
    :func:`skpih.experiments.run_novelty`: at each nominal rate ``a`` (the
    ``false_alarm_at_a`` columns), the fraction of known test corrections
    whose conformal p-value is at most ``a``, pooled over the held-out types.
    A line close to the diagonal is the evidence that ``novelty_alpha``
    means what it says.

    The novelty scores are small multiples, one panel each, side by side;
    each configuration has its own colour and marker (a qualitative colour
    map of up to 20 colours: ``tab10``, or ``tab20`` beyond ten), the same in
    every panel. With more than 20 configurations, each row of panels shows
    ten of them.

    Parameters
    ----------
    results : pandas.DataFrame
        The output of :func:`skpih.experiments.run_novelty` (one row per
        configuration, novelty score and held-out type).
    ax : matplotlib Axes or None, default=None
        Axes to draw on when the plot is one panel (one novelty score, at
        most 20 configurations); None: a new figure.

    Returns
    -------
    figure : matplotlib Figure

    Examples
    --------
    >>> import pandas as pd
    >>> results = pd.DataFrame({
    ...     "configuration": "dba-dtw", "novelty_score": "neighbors",
    ...     "n_known": [10, 10], "false_alarm_at_0.05": [0.0, 0.1],
    ...     "false_alarm_at_0.2": [0.1, 0.3]})
    >>> figure = plot_novelty_calibration(results)
    >>> figure.axes[0].lines[0].get_ydata().round(3).tolist()  # pooled
    [0.05, 0.2]
    """
    import matplotlib.pyplot as plt
    import pandas as pd
    from matplotlib.lines import Line2D

    if not isinstance(results, pd.DataFrame):
        raise TypeError(
            "results must be the DataFrame of skpih.experiments.run_novelty, "
            f"got {type(results).__name__}."
        )
    columns = [c for c in results.columns if c.startswith("false_alarm_at_")]
    missing = [c for c in ("configuration", "n_known") if c not in results]
    if missing or not columns:
        raise ValueError(
            "results lacks the columns of run_novelty: "
            f"{missing or ['false_alarm_at_<rate>']}."
        )
    nominal = np.array([float(c.rsplit("_", 1)[1]) for c in columns])
    order = np.argsort(nominal)
    if "novelty_score" not in results:
        results = results.assign(novelty_score=None)
    configurations = list(dict.fromkeys(results["configuration"]))
    scores = list(dict.fromkeys(results["novelty_score"]))
    rows = (_chunks(configurations, 20) if len(configurations) <= 20
            else _chunks(configurations, 10))
    n_panels = len(rows) * len(scores)
    if ax is not None and n_panels > 1:
        raise ValueError(
            f"the plot has {n_panels} panels ({len(scores)} novelty scores, "
            f"{len(configurations)} configurations): leave ax None.")
    if ax is None:
        figure, axes = plt.subplots(
            len(rows), len(scores), squeeze=False, sharex=True, sharey=True,
            figsize=(1.0 + 4.2 * len(scores), 0.6 + 3.8 * len(rows)))
    else:
        figure, axes = ax.figure, np.array([[ax]])
    top = float(nominal.max())
    for r, names in enumerate(rows):
        colours = _colours(names)
        for c, score in enumerate(scores):
            panel = axes[r, c]
            for k, name in enumerate(names):
                picked = results[(results["configuration"] == name)
                                 & (results["novelty_score"].isna() if pd.isna(score)
                                    else results["novelty_score"] == score)]
                if not len(picked):
                    continue
                weights = picked["n_known"].to_numpy(float)
                measured = np.array([np.sum(picked[col].to_numpy(float) * weights)
                                     / weights.sum() for col in columns])
                panel.plot(nominal[order], measured[order], label=name,
                           color=colours[name], marker=_MARKERS[k % len(_MARKERS)],
                           markersize=4, linewidth=1.2)
            panel.plot([0, top], [0, top], color="0.3", linewidth=1,
                       linestyle=":", label="nominal")
            panel.set(xlim=(0, 1.05 * top), ylim=(0, None))
            panel.grid(True, linewidth=0.4, alpha=0.5)
            if not pd.isna(score):
                panel.set_title(f'novelty_score="{score}"', fontsize="medium")
            if r == len(rows) - 1:
                panel.set_xlabel("nominal false-alarm rate (novelty_alpha)")
            if c == 0:
                panel.set_ylabel("measured false-alarm rate\n(known test corrections)")
        # one legend per row, of every configuration of the row (a panel
        # may lack some: a score a configuration does not have)
        handles = [Line2D([], [], color=colours[name], linewidth=1.2,
                          marker=_MARKERS[k % len(_MARKERS)], markersize=4)
                   for k, name in enumerate(names)]
        handles.append(Line2D([], [], color="0.3", linewidth=1, linestyle=":"))
        axes[r, -1].legend(handles, [*names, "nominal"], fontsize="x-small",
                           loc="upper left", bbox_to_anchor=(1.02, 1.0),
                           borderaxespad=0.0)
    figure.suptitle("Conformal novelty thresholds: measured against nominal "
                    "false-alarm rate")
    if ax is None:
        figure.tight_layout()
    return figure


def plot_early_recognition(results, ax=None):
    """Plot accuracy against the fraction of each correction seen.

    One line per configuration and method of the ``"early"`` results of
    :func:`skpih.experiments.reproduce`: ``predict_prefix`` (open-end DTW
    against the beginnings of the training demonstrations) and ``predict``
    on the same prefix; the mean over the splits with the standard
    deviation as error bars. Each configuration has its own colour (a
    qualitative colour map, ``tab10`` or ``tab20``), each method its line
    style and marker (``predict_prefix`` solid with circles, ``predict``
    dashed with squares); the series are shifted sideways by a fraction of
    a percent so that their error bars do not hide each other. More than 20
    configurations are an error.

    Parameters
    ----------
    results : pandas.DataFrame
        Columns ``configuration``, ``fraction``, ``method`` and
        ``accuracy``, one row per split (``reproduce(...)["early"]``).
    ax : matplotlib Axes or None, default=None
        Axes to draw on; a new figure if None.

    Returns
    -------
    figure : matplotlib Figure

    Examples
    --------
    >>> import pandas as pd
    >>> results = pd.DataFrame({
    ...     "configuration": "dba-dtw", "fraction": [0.5, 0.5, 1.0, 1.0],
    ...     "method": ["predict_prefix", "predict"] * 2,
    ...     "accuracy": [0.9, 0.4, 1.0, 1.0]})
    >>> figure = plot_early_recognition(results)
    >>> [bars.get_label() for bars in figure.axes[0].containers]
    ['dba-dtw, predict_prefix', 'dba-dtw, predict']
    """
    import matplotlib.pyplot as plt
    import pandas as pd

    if not isinstance(results, pd.DataFrame):
        raise TypeError(
            "results must be the 'early' DataFrame of skpih.experiments."
            f"reproduce, got {type(results).__name__}."
        )
    missing = [c for c in ("configuration", "fraction", "method", "accuracy")
               if c not in results]
    if missing:
        raise ValueError(f"results lacks the columns {missing}.")
    configurations = list(dict.fromkeys(results["configuration"]))
    colours = _colours(configurations)
    if ax is None:
        ax = plt.figure(figsize=(6.4, 4.2)).add_subplot()
    styles = {"predict_prefix": {"marker": "o", "linestyle": "-"},
              "predict": {"marker": "s", "linestyle": "--"}}
    groups = list(results.groupby(["configuration", "method"], sort=False))
    shift = np.linspace(-1.0, 1.0, len(groups)) * min(1.5, 0.4 * len(groups))
    for k, ((name, method), rows) in enumerate(groups):
        stats = rows.groupby("fraction")["accuracy"].agg(["mean", "std"])
        ax.errorbar(100 * stats.index.to_numpy(float) + shift[k],
                    100 * stats["mean"].to_numpy(float),
                    yerr=100 * stats["std"].fillna(0.0).to_numpy(float), capsize=3,
                    color=colours[name], markersize=5,
                    label=f"{name}, {method}", **styles.get(method, {}))
    ax.set(xlabel="part of the correction seen (%)",
           ylabel="accuracy (%)", ylim=(0, 102),
           title="Recognising the error type during the correction")
    ax.grid(True, linewidth=0.4, alpha=0.5)
    ax.legend(fontsize="small", loc="lower right")
    return ax.figure
