"""Readers of a user's recorded trajectory database.

On-disk format (a directory)
----------------------------
``manifest.csv``
    A CSV file with the header ``file,label,kind`` and one row per
    trajectory: ``file`` is the trajectory file's path relative to the
    directory, ``label`` its error type, ``kind`` either ``error`` (the
    robot's error trajectory of that type, at most one per label) or
    ``correction`` (a demonstrated correction). Whitespace around the cells
    is ignored. Other columns (a user's ``split``, ``operator``, ...) are
    returned in ``frame``; the columns ``topic, frame_id, child_frame_id,
    start, end`` select what a ROS bag entry reads (see below).
Trajectory files, by extension:
    ``.csv``: header ``t,x,y,z,qw,qx,qy,qz`` (any order, extra columns
    ignored; other names through ``columns``), one sample per line; a file
    without any of the quaternion columns holds positions ``t,x,y,z``.
    ``.npy``: a numeric array ``(n, 8)`` with the columns
    ``t, x, y, z, qw, qx, qy, qz``, or ``(n, 7)`` without the time column;
    positions ``(n, 4)`` (``t, x, y, z``) or ``(n, 3)``.
    ``.npz``: the arrays ``t`` ``(n,)`` and ``pose`` ``(n, 7)``
    (``x, y, z, qw, qx, qy, qz``) or ``position`` ``(n, 3)``. Arrays are
    read with ``allow_pickle=False``; quaternions on disk are always scalar
    first.
ROS bags:
    ``file`` may name a ROS 1 ``.bag`` file or a ROS 2 bag directory (with
    ``metadata.yaml``); the row's ``topic`` cell (required) and its
    ``frame_id``, ``child_frame_id``, ``start``, ``end`` cells (optional,
    empty for none) are the arguments of :func:`~skpih.datasets.load_rosbag`.
    One bag may be listed on several rows with different selections (e.g.
    time ranges). These cells must be empty on the rows of other files.

All trajectories of a directory have one layout: poses or positions.

Positions are in metres (or in the ``position_unit`` the reader is given);
time stamps in seconds and strictly increasing.
CSV files are UTF-8 (a byte order mark is accepted) and end with a line end
(a file cut short is refused); number cells are parsed strictly (see
:mod:`._parsing`: plain decimal numbers only, no NaN or inf). Every manifest
entry must resolve (following symbolic links) inside the directory, and no
file may be listed twice under any spelling or link; this is checked before
any trajectory file is read. Trajectory-format files the manifest does not
list are an error by default (a lost manifest row), except the leftovers of
:func:`~skpih.datasets.save_trajectory_directory`: files named as it names
its files (``correction_<digits>``/``error_<digits>`` with a trajectory
extension, or ``manifest.csv``) directly in a folder ``save-<digits>`` of the
directory in which the manifest lists no file. A save writes such a folder
before it replaces the manifest and deletes the other ones after, so these
are the files of a killed save or of the set it replaced; a file the
manifest does not list in the folder of the listed files is not a leftover.
Every problem raises an error naming the file; nothing is skipped silently.
"""

import math
import os
import struct
import tokenize
import warnings
import zipfile
import zlib

import numpy as np
import pandas as pd
from sklearn.utils import Bunch

from .._utils.params import QUATERNION_ORDERS
from .._utils.validation import check_trajectory, to_user_order
from ._manifest import (
    FRAME_COLUMNS,
    MANIFEST,
    TRAJECTORY_COLUMNS,
    check_path,
    check_position_unit,
    in_metres,
    read_manifest,
    resolve_entries,
    resolve_inside,
    unlisted_files,
)
from ._parsing import read_header, read_number_table
from ._rosbag import read_bag_entry

__all__ = ["load_trajectory_directory"]

_UNLISTED = ("raise", "warn", "ignore")
_LAYOUTS = ("auto", "pose", "position")
# what numpy and zipfile raise for corrupted files (numpy's header parser
# falls back to tokenize, which raises TokenError on a damaged header)
_ARRAY_ERRORS = (ValueError, OSError, EOFError, zipfile.BadZipFile, zlib.error, KeyError,
                 NotImplementedError, RuntimeError, struct.error, OverflowError,
                 SyntaxError, tokenize.TokenError)
_NPY_MAGIC = b"\x93NUMPY"
_ZIP_MAGIC = b"PK"


def read_csv_trajectory(path, columns, where, layout=None):
    """Time stamps and poses (or positions) of a CSV trajectory file
    (columns by name): without any quaternion column, or with
    ``layout="position"``, positions; ``layout="pose"`` needs quaternions."""
    names = [columns.get(name, name) for name in TRAJECTORY_COLUMNS]
    header = read_header(path, where)
    if layout == "position" or (layout is None and header is not None
                                and not any(name in header for name in names[4:])):
        names = names[:4]  # position only: t, x, y, z
    t, pose = read_number_table(path, names, where, widths=(1, len(names) - 1))
    return t[:, 0], pose, "line", 2


def numeric_array(obj, what, where):
    if not isinstance(obj, np.ndarray) or obj.dtype.kind not in "biuf":
        kind = getattr(obj, "dtype", type(obj).__name__)
        raise ValueError(f"{where}: {what} must be a numeric array, got {kind}.")
    arr = np.asarray(obj, dtype=np.float64)
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"{where}: {what} has a NaN or inf value at index {tuple(bad[0])}.")
    return arr


def _check_declared_size(stream, available, what):
    """Refuse an .npy header that declares more data than the stream holds
    (a corrupted header would otherwise allocate any amount of memory)."""
    version = np.lib.format.read_magic(stream)
    readers = {(1, 0): np.lib.format.read_array_header_1_0,
               (2, 0): np.lib.format.read_array_header_2_0}
    if version not in readers:
        raise ValueError(f"{what}: unsupported .npy format version {version}")
    shape, _, dtype = readers[version](stream)
    needed = math.prod(shape) * dtype.itemsize
    if needed > available - stream.tell():
        raise ValueError(
            f"{what}: its header declares shape {shape} of {dtype} ({needed} "
            f"bytes), but only {available - stream.tell()} bytes follow "
            "(truncated or corrupted)"
        )


def _read_array(open_stream, available, what):
    """The array of an .npy stream, after checking its declared size."""
    with open_stream() as stream:
        _check_declared_size(stream, available, what)
    with open_stream() as stream:
        return np.lib.format.read_array(stream, allow_pickle=False)


def _magic(path):
    with open(path, "rb") as handle:
        return handle.read(len(_NPY_MAGIC))


def read_npy_trajectory(path, where):
    """Time stamps (or None) and poses of an ``.npy`` trajectory file."""
    if _magic(path).startswith(_ZIP_MAGIC):
        raise ValueError(f"{where}: the file is an .npz archive, not an .npy array.")
    try:
        loaded = _read_array(lambda: open(path, "rb"), os.path.getsize(path), "the array")
    except _ARRAY_ERRORS as exc:
        raise ValueError(f"{where}: cannot read the .npy file ({exc}).") from None
    arr = numeric_array(loaded, "the array", where)
    if arr.ndim != 2 or arr.shape[1] not in (3, 4, 7, 8) or arr.shape[0] == 0:
        raise ValueError(
            f"{where}: the array must have shape (n, 8) (t, x, y, z, qw, qx, "
            f"qy, qz), (n, 7) (no time), (n, 4) (t, x, y, z: positions) or "
            f"(n, 3) (x, y, z) with n >= 1, got {arr.shape}."
        )
    if arr.shape[1] in (3, 7):
        return None, arr, "sample", 0
    return arr[:, 0], arr[:, 1:], "sample", 0


def read_npz_trajectory(path, where):
    """Time stamps and poses of an ``.npz`` trajectory file (``t``, ``pose``)."""
    if _magic(path) == _NPY_MAGIC:
        raise ValueError(f"{where}: the file holds a single array, not an .npz archive.")
    arrays = {}
    try:
        with zipfile.ZipFile(path) as archive:
            names = archive.namelist()
            held = [n[:-4] if n.endswith(".npy") else n for n in names]
            if "pose.npy" in names and "position.npy" in names:
                raise ValueError(
                    "it holds both 'pose' and 'position'; an archive holds one "
                    "trajectory, poses or positions"
                )
            data_key = "position" if "position.npy" in names else "pose"
            missing = [key for key in ("t", data_key) if f"{key}.npy" not in names]
            if missing:
                raise ValueError(
                    f"missing array(s) {', '.join(map(repr, missing))}; the "
                    f"archive holds {held}"
                )
            for key in ("t", data_key):
                info = archive.getinfo(f"{key}.npy")
                arrays[key] = _read_array(lambda: archive.open(info), info.file_size,
                                          f"array {key!r}")
    except _ARRAY_ERRORS as exc:
        raise ValueError(f"{where}: cannot read the .npz file ({exc}).") from None
    t = numeric_array(arrays["t"], "array 't'", where)
    width = 7 if data_key == "pose" else 3
    pose = numeric_array(arrays[data_key], f"array {data_key!r}", where)
    if pose.ndim != 2 or pose.shape[1] != width or pose.shape[0] == 0:
        raise ValueError(
            f"{where}: array {data_key!r} must have shape (n, {width}) with n >= 1, "
            f"got {pose.shape}."
        )
    if t.shape != (pose.shape[0],):
        raise ValueError(
            f"{where}: array 't' must have shape ({pose.shape[0]},) to match "
            f"{data_key!r}, got {t.shape}."
        )
    return t, pose, "sample", 0


def check_times(t, unit, first, where):
    steps = np.diff(t)
    if steps.size and not (steps > 0).all():
        k = int(np.flatnonzero(steps <= 0)[0])
        problem = "duplicate time stamp" if steps[k] == 0 else "time goes backwards"
        raise ValueError(
            f"{where}: {problem} at {unit} {k + 1 + first} (t = {float(t[k])!r} "
            f"then {float(t[k + 1])!r}); time stamps must be strictly increasing."
        )


def check_columns(columns):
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


def load_trajectory_directory(path, columns=None, quaternion_order="wxyz",
                              unlisted="raise", layout="auto", *, position_unit="m"):
    """Load a recorded trajectory database from a directory.

    The format is described in the module documentation: a ``manifest.csv``
    (``file, label, kind``, other columns kept in ``frame``) and one
    ``.csv``, ``.npy`` or ``.npz`` file (poses, or positions without
    quaternion columns) or ROS bag entry per trajectory. Every manifest entry is checked to lie inside ``path``, and
    to name a file no other entry names, before any trajectory file is
    opened; every trajectory goes through the package's input converter
    (unit, sign-continuous quaternions).

    CSV cells are parsed strictly: plain decimal numbers (``-1.25``,
    ``3e-2``, spaces around allowed), nothing else - no ``nan``, ``inf``,
    ``1_5`` or ``0x10``. Large CSV files are read by pandas straight into
    float64: the memory added while loading is at most about twice the
    file's size.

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
        other data (e.g. force recordings). The leftovers of a killed or
        replaced save (see the module documentation) are always ignored.
    layout : {"auto", "pose", "position"}, default="auto"
        ``"auto"``: poses, or positions for files without any quaternion
        column (CSV) or array (``.npy`` of 3 or 4 columns, ``.npz`` with
        ``position``); all files of the directory must agree. ``"pose"``:
        every file must hold poses (a file without quaternions is an error).
        ``"position"``: positions only, the quaternions of pose files are
        not read.
    position_unit : {"m", "cm", "mm"}, default="m"
        The unit of the positions ``x, y, z`` in every listed file (bag
        entries included); they are returned in metres (divided by 100 or
        1,000; quaternions and time stamps are not changed).

    Returns
    -------
    data : sklearn.utils.Bunch
        ``data``: list of ``(n_i, 7)`` correction trajectories (or ``(n_i,
        3)`` positions) in manifest order; ``target``: array of their labels
        (str); ``times``: list of their time stamps (``None`` for an ``.npy``
        file without a time column; header stamps for a bag);
        ``error_trajectories``: dict label -> array; ``frame``: DataFrame,
        one row per correction (``file, label, n_samples, duration_s``, then
        the manifest's other columns as text, in its order); ``layout``:
        ``"pose"`` or ``"position"``; ``DESCR``.

    Raises
    ------
    FileNotFoundError
        If the directory, its manifest or a listed file does not exist.
    ValueError
        For any malformed content; the message names the file and the
        problem (missing column, a cell that is not a plain number - with
        its line and column -, non-increasing time, wrong kind, empty file,
        entry outside the directory, two manifest lines naming one file -
        with both lines -, ...).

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
    root = check_path(path)
    columns = check_columns(columns)
    if quaternion_order not in QUATERNION_ORDERS:
        raise ValueError(
            f"quaternion_order must be one of {QUATERNION_ORDERS}, got {quaternion_order!r}."
        )
    if unlisted not in _UNLISTED:
        raise ValueError(f"unlisted must be one of {_UNLISTED}, got {unlisted!r}.")
    if layout not in _LAYOUTS:
        raise ValueError(f"layout must be one of {_LAYOUTS}, got {layout!r}.")
    check_position_unit(position_unit)
    wanted = None if layout == "auto" else layout
    if not root.is_dir():
        raise FileNotFoundError(f"path {str(root)!r} is not an existing directory.")
    manifest_where = f"manifest {str(root / MANIFEST)!r}"
    if not (root / MANIFEST).exists():
        raise FileNotFoundError(
            f"{manifest_where} does not exist: a trajectory directory needs a "
            f"{MANIFEST} with the columns file, label, kind."
        )
    resolve_inside(root.resolve(), MANIFEST, manifest_where)
    entries, extra_columns = read_manifest(root, manifest_where)
    targets = resolve_entries(root, entries, manifest_where)
    if unlisted != "ignore":
        extra = unlisted_files(root, {target for target, _, _ in targets})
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
    first_file = None
    for entry, (target, suffix, selection) in zip(entries, targets):
        file, label, kind = entry.file, entry.label, entry.kind
        where = f"trajectory file {file!r} in {str(root)!r}"
        if suffix == "bag":
            t, pose = read_bag_entry(target, **selection, position_unit=position_unit)
        else:
            if suffix == "csv":
                t, pose, unit, first = read_csv_trajectory(target, columns, where,
                                                           wanted)
            elif suffix == "npy":
                t, pose, unit, first = read_npy_trajectory(target, where)
            else:
                t, pose, unit, first = read_npz_trajectory(target, where)
            if t is not None:
                check_times(t, unit, first, where)
        this = "pose" if pose.shape[1] == 7 else "position"
        if wanted == "position" and this == "pose":
            pose, this = np.ascontiguousarray(pose[:, :3]), "position"
        elif wanted == "pose" and this == "position":
            raise ValueError(
                f"{where}: holds positions (no quaternion columns), but "
                "layout='pose' was asked for."
            )
        if first_file is None:
            layout, first_file = this, file
        elif this != layout:
            raise ValueError(
                f"{manifest_where}: {file!r} (line {entry.line}) holds "
                f"{this}s ({pose.shape[1]} columns), but {first_file!r} holds "
                f"{layout}s: all trajectories of a directory have one layout "
                "(poses x, y, z, qw, qx, qy, qz, or positions x, y, z)."
            )
        if suffix != "bag":
            pose = in_metres(pose, position_unit)
        pose, _ = check_trajectory(pose, layout=layout, name=where)
        if layout == "pose" and quaternion_order != "wxyz":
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
                     float(t[-1] - t[0]) if t is not None else math.nan,
                     *(entry.extra[name] for name in extra_columns)))
    if not data:
        raise ValueError(f"{manifest_where}: the manifest lists no correction trajectory.")
    channels = (f"Poses x, y, z, then the quaternion in {quaternion_order!r} order."
                if layout == "pose" else "Positions x, y, z (no orientation).")
    return Bunch(
        data=data,
        target=np.array(target_labels, dtype=str),
        times=times,
        error_trajectories=errors,
        frame=pd.DataFrame(rows, columns=[*FRAME_COLUMNS, *extra_columns]),
        layout=layout,
        DESCR=(
            f"Recorded trajectory database read from {str(root)!r}: "
            f"{len(data)} corrections of {len(set(target_labels))} error "
            f"types, {len(errors)} error trajectories. {channels}"
        ),
    )
