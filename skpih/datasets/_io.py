"""Readers and writers for a user's recorded trajectory database.

On-disk format (a directory)
----------------------------
``manifest.csv``
    A CSV file with the header ``file,label,kind`` (extra columns are
    ignored) and one row per trajectory: ``file`` is the trajectory file's
    path relative to the directory, ``label`` its error type, ``kind`` either
    ``error`` (the robot's error trajectory of that type, at most one per
    label) or ``correction`` (a demonstrated correction). Whitespace around
    the cells is ignored.
Trajectory files, by extension:
    ``.csv``: header ``t,x,y,z,qw,qx,qy,qz`` (any order, extra columns
    ignored; other names through ``columns``), one sample per line.
    ``.npy``: a numeric array ``(n, 8)`` with the columns
    ``t, x, y, z, qw, qx, qy, qz``, or ``(n, 7)`` without the time column.
    ``.npz``: the arrays ``t`` ``(n,)`` and ``pose`` ``(n, 7)``
    (``x, y, z, qw, qx, qy, qz``). Arrays are read with
    ``allow_pickle=False``; quaternions on disk are always scalar first.

Positions are in metres; time stamps in seconds and strictly increasing.
CSV files are UTF-8 and end with a line end (a file cut short is refused).
Every manifest entry must resolve (following symbolic links) inside the
directory; an entry that does not is refused before any trajectory file is
read. Trajectory-format files the manifest does not list are an error by
default (a lost manifest row). Every problem raises an error naming the
file; nothing is skipped silently.
"""

import csv
import io
import math
import os
import re
import warnings
import zipfile
import zlib
from numbers import Real
from pathlib import Path

import numpy as np
import pandas as pd
from sklearn.utils import Bunch

from .._validation import (
    QUATERNION_ORDERS,
    check_trajectories,
    check_trajectory,
    to_internal_order,
    to_user_order,
)

__all__ = [
    "MANIFEST",
    "TRAJECTORY_COLUMNS",
    "KINDS",
    "FORMATS",
    "load_trajectory_directory",
    "save_trajectory_directory",
    "from_dataframe",
]

#: Name of the manifest file of a trajectory directory.
MANIFEST = "manifest.csv"
#: Canonical columns of a trajectory file (time, position, quaternion wxyz).
TRAJECTORY_COLUMNS = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")
#: Accepted values of the manifest's ``kind`` column.
KINDS = ("error", "correction")
#: File formats of trajectory files (their extensions without the dot).
FORMATS = ("csv", "npy", "npz")
_MANIFEST_COLUMNS = ("file", "label", "kind")
_UNLISTED = ("raise", "warn", "ignore")
_SAVED_NAME = re.compile(r"(error|correction)_[0-9]+\.(csv|npy|npz)")
_ARRAY_ERRORS = (ValueError, OSError, EOFError, zipfile.BadZipFile, zlib.error, KeyError)


def _read_csv_rows(path, where):
    """Header (stripped names) and data rows of a CSV file, with clear errors
    for empty or truncated files, ragged lines and blank lines."""
    try:
        with open(path, newline="", encoding="utf-8") as handle:
            text = handle.read()
    except UnicodeDecodeError:
        raise ValueError(f"{where}: not a UTF-8 text (CSV) file.") from None
    if not text.strip():
        raise ValueError(f"{where}: the file is empty (no header, no data).")
    if not text.endswith(("\n", "\r")):
        raise ValueError(
            f"{where}: the last line has no line end (truncated file?)."
        )
    try:
        lines = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise ValueError(f"{where}: malformed CSV ({exc}).") from None
    while lines and not lines[-1]:
        lines.pop()
    header = [name.strip() for name in lines[0]]
    seen = set()
    for name in header:
        if name in seen:
            raise ValueError(f"{where}: the header names column {name!r} twice.")
        seen.add(name)
    rows = lines[1:]
    for lineno, row in enumerate(rows, start=2):
        if not row:
            raise ValueError(f"{where}: line {lineno} is empty.")
        if len(row) != len(header):
            raise ValueError(
                f"{where}: line {lineno} has {len(row)} fields but the header "
                f"has {len(header)} (truncated or malformed line)."
            )
    return header, rows


def _column_indices(header, wanted, where):
    missing = [name for name in wanted if name not in header]
    if missing:
        raise ValueError(
            f"{where}: missing column(s) {', '.join(map(repr, missing))}; the "
            f"header is {', '.join(map(repr, header))}."
        )
    return [header.index(name) for name in wanted]


def _read_manifest(root, where):
    header, rows = _read_csv_rows(root / MANIFEST, where)
    idx = _column_indices(header, _MANIFEST_COLUMNS, where)
    if not rows:
        raise ValueError(f"{where}: the manifest lists no trajectory.")
    entries, seen = [], {}
    for lineno, row in enumerate(rows, start=2):
        file, label, kind = (row[i].strip() for i in idx)
        if not file:
            raise ValueError(f"{where}: line {lineno} has an empty 'file' cell.")
        if not label:
            raise ValueError(f"{where}: line {lineno} ({file!r}) has an empty 'label'.")
        if kind not in KINDS:
            raise ValueError(
                f"{where}: line {lineno} ({file!r}) has kind {kind!r}; kind "
                f"must be one of {KINDS}."
            )
        if file in seen:
            raise ValueError(
                f"{where}: {file!r} is listed twice (lines {seen[file]} and {lineno})."
            )
        seen[file] = lineno
        entries.append((lineno, file, label, kind))
    return entries


def _resolve_inside(root_resolved, entry, where):
    """The resolved path of a manifest entry, refused if it leaves the root."""
    candidate = Path(entry)
    target = (root_resolved / candidate).resolve()
    if candidate.is_absolute() or not target.is_relative_to(root_resolved):
        raise ValueError(
            f"{where}: the file {entry!r} resolves outside the directory "
            f"{str(root_resolved)!r} (absolute path, '..' or a symbolic link "
            "pointing out); refused, nothing was read."
        )
    return target


def _parse_numbers(rows, indices, names, where):
    values = np.empty((len(rows), len(indices)))
    for r, row in enumerate(rows):
        for c, i in enumerate(indices):
            cell = row[i]
            try:
                values[r, c] = float(cell)
            except ValueError:
                raise ValueError(
                    f"{where}: line {r + 2}, column {names[c]!r}: cannot parse "
                    f"{cell!r} as a number."
                ) from None
    bad = np.argwhere(~np.isfinite(values))
    if bad.size:
        r, c = bad[0]
        raise ValueError(
            f"{where}: line {r + 2}, column {names[c]!r}: value "
            f"{rows[r][indices[c]]!r} is not finite."
        )
    return values


def _read_csv_trajectory(path, columns, where):
    header, rows = _read_csv_rows(path, where)
    names = [columns.get(name, name) for name in TRAJECTORY_COLUMNS]
    indices = _column_indices(header, names, where)
    if not rows:
        raise ValueError(f"{where}: the file has a header but no samples.")
    values = _parse_numbers(rows, indices, names, where)
    return values[:, 0], values[:, 1:], "line", 2


def _numeric_array(obj, what, where):
    if not isinstance(obj, np.ndarray) or obj.dtype.kind not in "biuf":
        kind = getattr(obj, "dtype", type(obj).__name__)
        raise ValueError(f"{where}: {what} must be a numeric array, got {kind}.")
    arr = np.asarray(obj, dtype=np.float64)
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"{where}: {what} has a NaN or inf value at index {tuple(bad[0])}.")
    return arr


def _read_npy_trajectory(path, where):
    try:
        loaded = np.load(path, allow_pickle=False)
    except _ARRAY_ERRORS as exc:
        raise ValueError(f"{where}: cannot read the .npy file ({exc}).") from None
    if not isinstance(loaded, np.ndarray):
        loaded.close()
        raise ValueError(f"{where}: the file is an .npz archive, not an .npy array.")
    arr = _numeric_array(loaded, "the array", where)
    if arr.ndim != 2 or arr.shape[1] not in (7, 8) or arr.shape[0] == 0:
        raise ValueError(
            f"{where}: the array must have shape (n, 8) (t, x, y, z, qw, qx, "
            f"qy, qz) or (n, 7) (no time) with n >= 1, got {arr.shape}."
        )
    if arr.shape[1] == 7:
        return None, arr, "sample", 0
    return arr[:, 0], arr[:, 1:], "sample", 0


def _read_npz_trajectory(path, where):
    try:
        archive = np.load(path, allow_pickle=False)
    except _ARRAY_ERRORS as exc:
        raise ValueError(f"{where}: cannot read the .npz file ({exc}).") from None
    if not isinstance(archive, np.lib.npyio.NpzFile):
        raise ValueError(f"{where}: the file holds a single array, not an .npz archive.")
    try:
        with archive:
            missing = [key for key in ("t", "pose") if key not in archive.files]
            if missing:
                raise ValueError(
                    f"missing array(s) {', '.join(map(repr, missing))}; the "
                    f"archive holds {archive.files}"
                )
            t_raw, pose_raw = archive["t"], archive["pose"]
    except _ARRAY_ERRORS as exc:
        raise ValueError(f"{where}: cannot read the .npz file ({exc}).") from None
    t = _numeric_array(t_raw, "array 't'", where)
    pose = _numeric_array(pose_raw, "array 'pose'", where)
    if pose.ndim != 2 or pose.shape[1] != 7 or pose.shape[0] == 0:
        raise ValueError(
            f"{where}: array 'pose' must have shape (n, 7) with n >= 1, got {pose.shape}."
        )
    if t.shape != (pose.shape[0],):
        raise ValueError(
            f"{where}: array 't' must have shape ({pose.shape[0]},) to match "
            f"'pose', got {t.shape}."
        )
    return t, pose, "sample", 0


def _check_times(t, unit, first, where):
    steps = np.diff(t)
    if steps.size and not (steps > 0).all():
        k = int(np.flatnonzero(steps <= 0)[0])
        problem = "duplicate time stamp" if steps[k] == 0 else "time goes backwards"
        raise ValueError(
            f"{where}: {problem} at {unit} {k + 1 + first} (t = {float(t[k])!r} "
            f"then {float(t[k + 1])!r}); time stamps must be strictly increasing."
        )


def _check_columns(columns):
    if columns is None:
        return {}
    if not isinstance(columns, dict):
        raise TypeError(
            f"columns must be None or a dict {{canonical name: column name}}, "
            f"got {type(columns).__name__}."
        )
    unknown = [key for key in columns if key not in TRAJECTORY_COLUMNS]
    if unknown:
        raise ValueError(
            f"columns has unknown canonical name(s) {unknown}; known: "
            f"{TRAJECTORY_COLUMNS}."
        )
    bad = [key for key, value in columns.items() if not isinstance(value, str)]
    if bad:
        raise TypeError(f"columns must map to column names (str); {bad} do not.")
    return dict(columns)


def _check_path(path, name="path"):
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"{name} must be a str or path-like, got {type(path).__name__}.")
    return Path(path)


def _unlisted_files(root, listed):
    """Relative names of trajectory-format files under ``root`` (symbolic
    links to directories not followed) that are not in ``listed``."""
    found = []
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames.sort()
        for name in sorted(filenames):
            candidate = Path(dirpath) / name
            if candidate.suffix.lower().lstrip(".") not in FORMATS:
                continue
            if candidate == root / MANIFEST or candidate.resolve() in listed:
                continue
            found.append(candidate.relative_to(root).as_posix())
    return found


def load_trajectory_directory(path, columns=None, quaternion_order="wxyz",
                              unlisted="raise"):
    """Load a recorded trajectory database from a directory.

    The format is described in the module documentation: a ``manifest.csv``
    (``file, label, kind``) and one ``.csv``, ``.npy`` or ``.npz`` file per
    trajectory. Every manifest entry is checked to lie inside ``path``
    before any trajectory file is opened; every trajectory goes through the
    package's input converter (unit, sign-continuous quaternions).

    Parameters
    ----------
    path : str or path-like
        The directory.
    columns : dict, default=None
        Column names of the CSV files for some canonical names, e.g.
        ``{"t": "time", "qw": "rot_w"}``; unnamed canonical columns keep
        their names (``t, x, y, z, qw, qx, qy, qz``).
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components in the returned arrays (files
        are read by column name, or scalar first for arrays).
    unlisted : {"raise", "warn", "ignore"}, default="raise"
        What to do with ``.csv``/``.npy``/``.npz`` files in the directory
        (or its subdirectories) that the manifest does not list - a sign of
        a missing manifest row. Use ``"ignore"`` if the directory also holds
        other data (e.g. force recordings).

    Returns
    -------
    data : sklearn.utils.Bunch
        ``data``: list of ``(n_i, 7)`` correction trajectories in manifest
        order; ``target``: array of their labels (str); ``times``: list of
        their time stamps (``None`` for an ``(n, 7)`` ``.npy`` file);
        ``error_trajectories``: dict label -> ``(n, 7)`` array;
        ``frame``: DataFrame, one row per correction (``file, label,
        n_samples, duration_s``); ``DESCR``.

    Raises
    ------
    FileNotFoundError
        If the directory, its manifest or a listed file does not exist.
    ValueError
        For any malformed content; the message names the file and the
        problem (missing column, unparsable number, non-increasing time,
        wrong kind, empty file, entry outside the directory, ...).

    Examples
    --------
    >>> import tempfile
    >>> import numpy as np
    >>> from skpih.datasets import load_trajectory_directory, save_trajectory_directory
    >>> pose = np.tile([0.4, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0], (5, 1))
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     _ = save_trajectory_directory(tmp, [pose, pose[:3]], ["a", "b"])
    ...     db = load_trajectory_directory(tmp)
    >>> [t.shape for t in db.data], db.target.tolist(), float(db.times[0][-1])
    ([(5, 7), (3, 7)], ['a', 'b'], 0.04)
    """
    root = _check_path(path)
    columns = _check_columns(columns)
    if quaternion_order not in QUATERNION_ORDERS:
        raise ValueError(
            f"quaternion_order must be one of {QUATERNION_ORDERS}, got {quaternion_order!r}."
        )
    if unlisted not in _UNLISTED:
        raise ValueError(f"unlisted must be one of {_UNLISTED}, got {unlisted!r}.")
    if not root.is_dir():
        raise FileNotFoundError(f"path {str(root)!r} is not an existing directory.")
    root_resolved = root.resolve()
    manifest_where = f"manifest {str(root / MANIFEST)!r}"
    if not (root / MANIFEST).exists():
        raise FileNotFoundError(
            f"{manifest_where} does not exist: a trajectory directory needs a "
            f"{MANIFEST} with the columns file, label, kind."
        )
    _resolve_inside(root_resolved, MANIFEST, manifest_where)
    entries = _read_manifest(root, manifest_where)
    targets = []
    for lineno, file, label, kind in entries:
        where = f"{manifest_where}, line {lineno}"
        target = _resolve_inside(root_resolved, file, where)
        if not target.is_file():
            raise FileNotFoundError(
                f"{where}: the listed file {file!r} does not exist (or is not a file)."
            )
        suffix = target.suffix.lower().lstrip(".")
        if suffix not in FORMATS:
            raise ValueError(
                f"{where}: the file {file!r} has extension {target.suffix!r}; "
                f"supported: {', '.join('.' + f for f in FORMATS)}."
            )
        targets.append((target, suffix))
    if unlisted != "ignore":
        extra = _unlisted_files(root, {target for target, _ in targets})
        if extra:
            message = (
                f"{manifest_where}: the directory holds trajectory file(s) the "
                f"manifest does not list: {', '.join(map(repr, extra))} (a "
                "missing manifest row? pass unlisted='ignore' to allow them)."
            )
            if unlisted == "raise":
                raise ValueError(message)
            warnings.warn(message, UserWarning, stacklevel=2)
    data, target_labels, times, rows, errors, error_files = [], [], [], [], {}, {}
    for (lineno, file, label, kind), (target, suffix) in zip(entries, targets):
        where = f"trajectory file {file!r} in {str(root)!r}"
        if suffix == "csv":
            t, pose, unit, first = _read_csv_trajectory(target, columns, where)
        elif suffix == "npy":
            t, pose, unit, first = _read_npy_trajectory(target, where)
        else:
            t, pose, unit, first = _read_npz_trajectory(target, where)
        if t is not None:
            _check_times(t, unit, first, where)
        pose, _ = check_trajectory(pose, layout="pose", name=where)
        pose = to_user_order(pose, quaternion_order)
        if kind == "error":
            if label in errors:
                raise ValueError(
                    f"{manifest_where}: label {label!r} has two error "
                    f"trajectories ({error_files[label]!r} and {file!r}); at "
                    "most one per label."
                )
            errors[label], error_files[label] = pose, file
            continue
        data.append(pose)
        target_labels.append(label)
        times.append(t)
        rows.append((file, label, pose.shape[0],
                     float(t[-1] - t[0]) if t is not None else math.nan))
    if not data:
        raise ValueError(f"{manifest_where}: the manifest lists no correction trajectory.")
    return Bunch(
        data=data,
        target=np.array(target_labels, dtype=str),
        times=times,
        error_trajectories=errors,
        frame=pd.DataFrame(rows, columns=["file", "label", "n_samples", "duration_s"]),
        DESCR=(
            f"Recorded trajectory database read from {str(root)!r}: "
            f"{len(data)} corrections of {len(set(target_labels))} error "
            f"types, {len(errors)} error trajectories. Poses x, y, z, then "
            f"the quaternion in {quaternion_order!r} order."
        ),
    )


def _check_labels(y, n, name):
    if isinstance(y, (str, bytes)):
        raise TypeError(f"{name} must be a sequence of labels, got a string.")
    labels = [str(label) for label in np.asarray(y, dtype=object).ravel()]
    if len(labels) != n:
        raise ValueError(f"{name} has {len(labels)} labels but X has {n} trajectories.")
    for i, label in enumerate(labels):
        if not label or label != label.strip() or any(ord(c) < 32 for c in label):
            raise ValueError(
                f"{name}[{i}] = {label!r}: labels must be non-empty, without "
                "surrounding whitespace (the manifest ignores it) and without "
                "control characters such as line breaks."
            )
    return labels


def _write_trajectory(target, t, pose, file_format):
    if file_format == "csv":
        lines = [",".join(TRAJECTORY_COLUMNS)]
        lines += [",".join(map(repr, row)) for row in np.column_stack([t, pose]).tolist()]
        target.write_text("\n".join(lines) + "\n", encoding="utf-8")
    elif file_format == "npy":
        np.save(target, np.column_stack([t, pose]))
    else:
        np.savez(target, t=t, pose=pose)


def save_trajectory_directory(
    path,
    X,
    y,
    kind="correction",
    sampling_rate=100.0,
    error_trajectories=None,
    format="csv",
    quaternion_order="wxyz",
    overwrite=False,
):
    """Write trajectories in the directory format of :func:`load_trajectory_directory`.

    The files hold the given values exactly (``repr`` of every float in CSV),
    so ``load_trajectory_directory(path)`` returns exactly
    ``check_trajectories(X)`` - the package's one normalisation applied to
    the same numbers - and the labels as strings.

    Parameters
    ----------
    path : str or path-like
        The directory; created if needed.
    X : list of array-like of shape (n_samples_i, 7)
        Pose trajectories (``x, y, z`` and a quaternion in
        ``quaternion_order``), or a NaN-padded 3-D array.
    y : array-like of shape (n_trajectories,)
        Their labels (written with ``str``).
    kind : {"correction", "error"} or list of them, default="correction"
        The manifest kind of every trajectory, or one per trajectory.
    sampling_rate : float, default=100.0
        Time stamps are ``arange(n_samples) / sampling_rate`` (> 0).
    error_trajectories : dict, default=None
        Label -> pose trajectory of that type's error trajectory, written
        with kind ``error``.
    format : {"csv", "npy", "npz"}, default="csv"
        File format of the trajectory files.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components in ``X`` and
        ``error_trajectories``.
    overwrite : bool, default=False
        Replace an existing manifest in ``path`` (otherwise an error) and
        remove the files an earlier save wrote there (top-level files named
        ``correction_<number>`` or ``error_<number>`` with a trajectory
        extension); other files are left alone.

    Returns
    -------
    manifest : pathlib.Path
        Path of the written ``manifest.csv``.

    Examples
    --------
    >>> import tempfile
    >>> import numpy as np
    >>> from skpih.datasets import save_trajectory_directory
    >>> pose = np.tile([0.4, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0], (4, 1))
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     manifest = save_trajectory_directory(tmp, [pose], ["a"])
    ...     print(manifest.read_text().strip())
    file,label,kind
    correction_0000.csv,a,correction
    """
    root = _check_path(path)
    if format not in FORMATS:
        raise ValueError(f"format must be one of {FORMATS}, got {format!r}.")
    if isinstance(sampling_rate, (bool, np.bool_)) or not isinstance(sampling_rate, Real):
        raise TypeError(
            f"sampling_rate must be a real number, got {type(sampling_rate).__name__}."
        )
    if not (np.isfinite(sampling_rate) and sampling_rate > 0):
        raise ValueError(f"sampling_rate must be finite and > 0, got {sampling_rate}.")
    check_trajectories(X, layout="pose", quaternion_order=quaternion_order)
    raw, _ = check_trajectories(X, layout="generic", name="X")
    labels = _check_labels(y, len(raw), "y")
    kinds = [kind] * len(raw) if isinstance(kind, str) else list(kind)
    if len(kinds) != len(raw):
        raise ValueError(f"kind has {len(kinds)} entries but X has {len(raw)} trajectories.")
    for i, value in enumerate(kinds):
        if value not in KINDS:
            raise ValueError(f"kind[{i}] = {value!r}; kind must be one of {KINDS}.")
    items = list(zip(raw, labels, kinds))
    if error_trajectories is not None:
        if not isinstance(error_trajectories, dict):
            raise TypeError(
                "error_trajectories must be None or a dict label -> trajectory, "
                f"got {type(error_trajectories).__name__}."
            )
        names = list(error_trajectories)
        error_labels = _check_labels(names, len(names), "error_trajectories keys")
        if error_labels:
            arrays = [error_trajectories[key] for key in names]
            check_trajectories(arrays, layout="pose", quaternion_order=quaternion_order,
                               name="error_trajectories")
            error_raw, _ = check_trajectories(arrays, layout="generic",
                                              name="error_trajectories")
            items += [(a, label, "error") for a, label in zip(error_raw, error_labels)]
    taken = [label for _, label, k in items if k == "error"]
    duplicated = sorted({label for label in taken if taken.count(label) > 1})
    if duplicated:
        raise ValueError(
            f"labels {duplicated} get two error trajectories (at most one per label)."
        )
    root.mkdir(parents=True, exist_ok=True)
    manifest = root / MANIFEST
    if manifest.exists() or manifest.is_symlink():
        if not overwrite:
            raise FileExistsError(
                f"{str(manifest)!r} exists; pass overwrite=True to replace it."
            )
        manifest.unlink()
        for old in root.iterdir():
            if _SAVED_NAME.fullmatch(old.name) and (old.is_file() or old.is_symlink()):
                old.unlink()
    width = max(4, len(str(len(items))))
    counters = {name: 0 for name in KINDS}
    entries = []
    for pose, label, entry_kind in items:
        name = f"{entry_kind}_{counters[entry_kind]:0{width}d}.{format}"
        counters[entry_kind] += 1
        t = np.arange(pose.shape[0]) / float(sampling_rate)
        _write_trajectory(root / name, t, to_internal_order(pose, quaternion_order), format)
        entries.append((name, label, entry_kind))
    with open(manifest, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(_MANIFEST_COLUMNS)
        writer.writerows(entries)
    return manifest


def from_dataframe(
    df,
    id_col="id",
    label_col="label",
    time_col="t",
    position_cols=("x", "y", "z"),
    quaternion_cols=("qw", "qx", "qy", "qz"),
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

    Returns
    -------
    X : list of ndarray of shape (n_samples_i, n_channels)
        7 channels (``x, y, z, qw, qx, qy, qz``; unit, sign-continuous
        quaternions) or the position columns only.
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
    position_cols = _check_names(position_cols, "position_cols")
    channels = list(position_cols)
    if quaternion_cols is not None:
        quaternion_cols = _check_names(quaternion_cols, "quaternion_cols")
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
    layout = "pose" if quaternion_cols is not None else "auto"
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
        traj, _ = check_trajectory(values, layout=layout, name=what)
        X.append(traj)
        y.append(labels[0])
    return X, np.asarray(y)


def _check_names(names, argument):
    if isinstance(names, str) or not all(isinstance(n, str) for n in names):
        raise TypeError(f"{argument} must be a sequence of column names (str).")
    names = list(names)
    if not names:
        raise ValueError(f"{argument} must name at least one column.")
    return names
