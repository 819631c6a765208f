"""Long-format pandas data (one row per sample) to the package's data model."""

import numpy as np
import pandas as pd

from .._utils.validation import check_trajectory
from ._manifest import check_position_unit, in_metres

__all__ = ["from_dataframe"]


def from_dataframe(
    df,
    id_col="id",
    label_col="label",
    time_col="t",
    position_cols=("x", "y", "z"),
    quaternion_cols=("qw", "qx", "qy", "qz"),
    *,
    position_unit="m",
):
    """Convert long-format trajectory data (one row per sample) to ``(X, y)``.

    Parameters
    ----------
    df : pandas.DataFrame
        One row per sample.
    id_col : str, default="id"
        Column identifying the trajectory of a row. Trajectories come out in
        the order of their first row.
    label_col : str, default="label"
        Column of the label; it must be constant within a trajectory.
    time_col : str or None, default="t"
        Column of the time stamps; samples are sorted by it within each
        trajectory and duplicate stamps are an error. ``None`` keeps the row
        order.
    position_cols : sequence of str, default=("x", "y", "z")
        Position columns (three for poses; any number without quaternions).
    quaternion_cols : sequence of 4 str or None, default=("qw", "qx", "qy", "qz")
        Quaternion columns, scalar first; ``None`` for position-only data.
        A ``df`` that has none of these columns is read as position-only
        data too (layout ``"position"`` for three position columns); one
        that has only some of them is an error.
    position_unit : {"m", "cm", "mm"}, default="m"
        The unit of the position columns; they are returned in metres
        (divided by 100 or 1,000; quaternions are not changed).

    Returns
    -------
    X : list of ndarray of shape (n_samples_i, n_channels)
        7 channels (``x, y, z, qw, qx, qy, qz``; unit, sign-continuous
        quaternions) or the position columns only (3 channels: layout
        ``"position"``).
    y : ndarray of shape (n_trajectories,)
        One label per trajectory.

    Examples
    --------
    >>> import pandas as pd
    >>> from skpih.datasets import from_dataframe
    >>> df = pd.DataFrame({"id": [7, 7, 3], "label": ["a", "a", "b"],
    ...                    "t": [0.1, 0.0, 0.0], "x": [1.0, 0.0, 5.0],
    ...                    "y": [0.0] * 3, "z": [0.0] * 3})
    >>> X, y = from_dataframe(df, quaternion_cols=None)
    >>> [x[:, 0].tolist() for x in X], y.tolist()
    ([[0.0, 1.0], [5.0]], ['a', 'b'])
    """
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"df must be a pandas DataFrame, got {type(df).__name__}.")
    check_position_unit(position_unit)
    position_cols = check_names(position_cols, "position_cols")
    channels = list(position_cols)
    if quaternion_cols is not None:
        quaternion_cols = check_names(quaternion_cols, "quaternion_cols")
        if not any(name in df.columns for name in quaternion_cols):
            quaternion_cols = None  # position-only data
    if quaternion_cols is not None:
        if len(quaternion_cols) != 4 or len(position_cols) != 3:
            raise ValueError(
                "a pose needs 3 position_cols and 4 quaternion_cols, got "
                f"{len(position_cols)} and {len(quaternion_cols)}."
            )
        channels += quaternion_cols
    needed = [id_col, label_col] + ([time_col] if time_col is not None else []) + channels
    missing = [name for name in needed if name not in df.columns]
    if missing:
        raise ValueError(f"df has no column(s) {missing}; it has {list(df.columns)}.")
    if df.empty:
        raise ValueError("df is empty: it holds no sample.")
    for name in channels:
        if not pd.api.types.is_numeric_dtype(df[name]) or pd.api.types.is_bool_dtype(df[name]):
            raise ValueError(f"df column {name!r} must be numeric, it has dtype {df[name].dtype}.")
    for name in [id_col, label_col] + ([time_col] if time_col is not None else []):
        if df[name].isna().any():
            row = df.index[df[name].isna().to_numpy()][0]
            raise ValueError(f"df column {name!r} has a missing value at row {row!r}.")
    layout = ("pose" if quaternion_cols is not None
              else "position" if len(position_cols) == 3 else "generic")
    X, y = [], []
    for key, group in df.groupby(id_col, sort=False):
        what = f"trajectory {id_col}={key!r}"
        labels = pd.unique(group[label_col])
        if len(labels) != 1:
            raise ValueError(f"{what} has several labels: {list(labels)}.")
        if time_col is not None:
            t = pd.to_numeric(group[time_col], errors="coerce").to_numpy(dtype=float)
            if not np.isfinite(t).all():
                raise ValueError(
                    f"{what}: column {time_col!r} holds a non-numeric or non-finite value."
                )
            order = np.argsort(t, kind="stable")
            if (np.diff(t[order]) == 0).any():
                k = int(np.flatnonzero(np.diff(t[order]) == 0)[0])
                raise ValueError(f"{what} has the time stamp {float(t[order][k])!r} twice.")
            group = group.iloc[order]
        values = group[channels].to_numpy(dtype=float)
        bad = np.argwhere(~np.isfinite(values))
        if bad.size:
            r, c = bad[0]
            raise ValueError(
                f"{what}: column {channels[c]!r} has a missing or non-finite "
                f"value at row {group.index[r]!r}."
            )
        traj, _ = check_trajectory(in_metres(values, position_unit, len(position_cols)),
                                   layout=layout, name=what)
        X.append(traj)
        y.append(labels[0])
    return X, np.asarray(y)


def check_names(names, argument):
    if isinstance(names, str) or not all(isinstance(n, str) for n in names):
        raise TypeError(f"{argument} must be a sequence of column names (str).")
    names = list(names)
    if not names:
        raise ValueError(f"{argument} must name at least one column.")
    return names
