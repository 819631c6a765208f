"""Writer of the trajectory directory format of :mod:`._readers`.

The commit point of a save is the one manifest. A save writes its
trajectory files, under new names, into a new folder ``save-<n>`` of the
directory (``n`` one more than the largest there), flushed to disk with
``fsync``; it writes the new manifest into that folder too, then moves it
onto ``manifest.csv`` with ``os.replace``, the only step that changes what
the directory holds. The reader trusts only the files the manifest names.
So a process killed at any moment leaves the complete old set (a manifest
naming only old files, all in place) or the complete new set. Only after
the commit are the files of other save folders (the old set, leftovers of
killed saves) deleted; a killed save's leftovers are ignored by the reader
and deleted by the next save.
"""

import contextlib
import csv
import os
from numbers import Real

import numpy as np

from .._utils.files import (
    check_output_folder,
    fsync_folder,
    remove_temporaries,
    write_new,
)
from .._utils.validation import check_trajectories, to_internal_order
from ._manifest import (
    FORMATS,
    KINDS,
    MANIFEST,
    MANIFEST_COLUMNS,
    POSITION_COLUMNS,
    SAVE_FILE,
    SAVE_FOLDER,
    TRAJECTORY_COLUMNS,
    check_path,
)

__all__ = ["save_trajectory_directory"]

_CSV_ROWS_PER_WRITE = 10_000


def check_labels(y, n, name):
    """Labels as non-empty str without surrounding whitespace or control
    characters (the manifest could not hold them faithfully)."""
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
    *,
    times=None,
):
    """Write trajectories in the directory format of :func:`load_trajectory_directory`.

    The files hold the given values exactly (``repr`` of every float in CSV),
    so ``load_trajectory_directory(path)`` returns exactly
    ``check_trajectories(X)`` - the package's one normalisation applied to
    the same numbers - and the labels as strings.

    Parameters
    ----------
    path : str or path-like
        The directory; created if needed (with the mode ``mkdir`` gives).
    X : list of array-like of shape (n_samples_i, 7) or (n_samples_i, 3)
        Pose trajectories (``x, y, z`` and a quaternion in
        ``quaternion_order``) or positions (``x, y, z``, written without
        quaternion columns), or a NaN-padded 3-D array.
    y : array-like of shape (n_trajectories,)
        Their labels (written with ``str``).
    kind : {"correction", "error"} or list of them, default="correction"
        The manifest kind of every trajectory, or one per trajectory.
    sampling_rate : float, default=100.0
        Time stamps are ``arange(n_samples) / sampling_rate`` (> 0; they
        must come out finite and strictly increasing).
    error_trajectories : dict, default=None
        Label -> trajectory (the layout of ``X``) of that type's error
        trajectory, written with kind ``error``.
    format : {"csv", "npy", "npz"}, default="csv"
        File format of the trajectory files.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components in ``X`` and
        ``error_trajectories``.
    overwrite : bool, default=False
        Whether ``path`` may hold anything already. Without it, ``path``
        must be missing, empty, or hold only the leftovers of a killed save
        (``save-<n>`` folders holding only a save's files). With it,
        ``manifest.csv`` is replaced, whoever wrote it, and then the files
        of earlier saves are deleted: the files named as a save names them
        (``correction_<digits>.<ext>``, ``error_<digits>.<ext>``) directly
        in other ``save-<n>`` folders, and these folders if nothing else is
        left in them. Every other entry of ``path`` is kept as it is, never
        written over, deleted or followed.
    times : list of array-like of shape (n_samples_i,), default=None
        The time stamps in seconds of each trajectory of ``X`` (finite,
        strictly increasing, one per sample), instead of
        ``arange(n_samples) / sampling_rate``; for example a classifier's
        ``prototype_times_`` with its ``prototypes_``. Error trajectories
        keep ``sampling_rate``.

    Returns
    -------
    manifest : pathlib.Path
        Path of the written ``manifest.csv``.

    Raises
    ------
    FileExistsError
        If ``path`` is a file, or holds entries and ``overwrite`` is False,
        or its ``manifest.csv`` is a symbolic link or not a regular file.
    ValueError
        For invalid arguments (named).
    PermissionError
        If no file can be created in ``path`` (or its nearest existing
        parent, if it does not exist).

    Notes
    -----
    The trajectory files go into a new folder ``save-<n>`` of ``path``,
    named ``correction_0000.csv``, ... as listed by the manifest; the
    manifest is replaced last, by one ``os.replace``, after every file is
    flushed to disk (``fsync``, and the folders where the platform allows
    it). A save killed at any moment, even by ``kill -9``, leaves the
    complete old set or the complete new set: before the manifest is
    replaced, ``path`` holds the old set and an unlisted ``save-<n>``
    folder; after it, the new set and possibly the old files not yet
    deleted. The reader ignores such leftovers (see ``unlisted`` of
    :func:`load_trajectory_directory`) and the next save deletes them. The
    power-loss guarantee is the file system's for ``fsync`` and
    ``os.replace``. One save at a time per directory; a reader running
    while a save deletes the old set may fail to find an old file.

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
    save-1/correction_0000.csv,a,correction
    """
    root = check_path(path)
    if format not in FORMATS:
        raise ValueError(f"format must be one of {FORMATS}, got {format!r}.")
    if isinstance(sampling_rate, (bool, np.bool_)) or not isinstance(sampling_rate, Real):
        raise TypeError(
            f"sampling_rate must be a real number, got {type(sampling_rate).__name__}."
        )
    if not (np.isfinite(sampling_rate) and sampling_rate > 0):
        raise ValueError(f"sampling_rate must be finite and > 0, got {sampling_rate}.")
    raw, _ = check_trajectories(X, layout="generic", name="X", max_abs=None,
                                check_axes=False)
    layout = _layout_of(raw[0].shape[1], "X")
    check_trajectories(X, layout=layout, quaternion_order=quaternion_order)
    labels = check_labels(y, len(raw), "y")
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
        error_labels = check_labels(names, len(names), "error_trajectories keys")
        if error_labels:
            arrays = [error_trajectories[key] for key in names]
            error_raw, _ = check_trajectories(arrays, layout="generic",
                                              name="error_trajectories", max_abs=None,
                                              check_axes=False)
            if error_raw[0].shape[1] != raw[0].shape[1]:
                raise ValueError(
                    f"error_trajectories have {error_raw[0].shape[1]} channels, X "
                    f"has {raw[0].shape[1]}: a directory holds one layout."
                )
            check_trajectories(arrays, layout=layout, quaternion_order=quaternion_order,
                               name="error_trajectories")
            items += [(a, label, "error") for a, label in zip(error_raw, error_labels)]
    taken = [label for _, label, k in items if k == "error"]
    duplicated = sorted({label for label in taken if taken.count(label) > 1})
    if duplicated:
        raise ValueError(
            f"labels {duplicated} get two error trajectories (at most one per label)."
        )
    t = time_stamps(max(pose.shape[0] for pose, _, _ in items), sampling_rate)
    stamps = [t[:pose.shape[0]] for pose, _, _ in items]
    if times is not None:
        stamps[:len(raw)] = check_times(times, raw)
    width = max(4, len(str(len(items))))
    counters = {name: 0 for name in KINDS}
    entries = []
    for _, label, entry_kind in items:
        entries.append((f"{entry_kind}_{counters[entry_kind]:0{width}d}.{format}", label,
                        entry_kind))
        counters[entry_kind] += 1
    folder = start_save(root, overwrite)
    rows = [(f"{folder.name}/{name}", label, k) for name, label, k in entries]
    try:
        for (pose, _, _), (name, _, _), stamp in zip(items, entries, stamps):
            if layout == "pose":
                pose = to_internal_order(pose, quaternion_order)
            write_trajectory(folder / name, stamp, pose, format)
        write_new(folder / MANIFEST, lambda handle: csv.writer(
            handle, lineterminator="\n").writerows([MANIFEST_COLUMNS, *rows]))
        fsync_folder(folder)
        fsync_folder(root)
        os.replace(folder / MANIFEST, root / MANIFEST)  # the commit point
    except BaseException:
        remove_save(folder)
        raise
    fsync_folder(root)  # the new manifest is on disk before any old file goes
    for entry in os.scandir(root):
        if is_save_folder(entry) and entry.name != folder.name:
            remove_save(entry.path)
    remove_temporaries(root)
    return root / MANIFEST


def check_times(times, trajectories):
    """``times`` as float arrays, one per trajectory with one stamp per
    sample, finite and strictly increasing; else a ValueError naming
    ``times[i]``."""
    if isinstance(times, (str, bytes, dict)) or not hasattr(times, "__len__"):
        raise TypeError(
            "times must be a list of arrays of time stamps, one per trajectory, "
            f"got {type(times).__name__}.")
    if len(times) != len(trajectories):
        raise ValueError(
            f"times has {len(times)} entries but X has {len(trajectories)} "
            "trajectories: one array of time stamps per trajectory.")
    out = []
    for i, (stamp, traj) in enumerate(zip(times, trajectories)):
        try:
            stamp = np.asarray(stamp, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError(f"times[{i}] is not numeric.") from None
        if stamp.ndim != 1 or stamp.shape[0] != traj.shape[0]:
            raise ValueError(
                f"times[{i}] has shape {stamp.shape}, but X[{i}] has "
                f"{traj.shape[0]} samples: one time stamp per sample.")
        if not np.isfinite(stamp).all() or not (np.diff(stamp) > 0).all():
            raise ValueError(
                f"times[{i}] must be finite and strictly increasing (the "
                "loader refuses other time columns).")
        out.append(stamp)
    return out


def time_stamps(n, sampling_rate):
    """``arange(n) / sampling_rate``, refused unless finite and increasing."""
    with np.errstate(over="ignore"):
        t = np.arange(n) / float(sampling_rate)
    if not np.isfinite(t).all() or not (np.diff(t) > 0).all():
        raise ValueError(
            f"sampling_rate={sampling_rate!r} gives time stamps that are not "
            f"finite and strictly increasing over {n} samples (the last is "
            f"{float(t[-1])!r}); the loader would refuse the files."
        )
    return t


def is_save_folder(entry):
    """Whether an ``os.DirEntry`` is a save folder (a directory, not a link)."""
    return SAVE_FOLDER.fullmatch(entry.name) and entry.is_dir(follow_symlinks=False)


def is_leftover(entry):
    """Whether an ``os.DirEntry`` is a save folder holding nothing but files
    named as a save names its files."""
    return is_save_folder(entry) and all(
        SAVE_FILE.fullmatch(item.name) and item.is_file(follow_symlinks=False)
        for item in os.scandir(entry.path))


def remove_save(folder):
    """Delete the files a save writes from ``folder``, then the folder if
    nothing else is left in it."""
    for entry in os.scandir(folder):
        if SAVE_FILE.fullmatch(entry.name) and entry.is_file(follow_symlinks=False):
            with contextlib.suppress(FileNotFoundError):
                os.unlink(entry.path)
    with contextlib.suppress(OSError):
        os.rmdir(folder)


def start_save(root, overwrite):
    """Check ``root`` (see ``overwrite`` of :func:`save_trajectory_directory`),
    create it if needed and a new, empty save folder in it; return that."""
    manifest = root / MANIFEST
    if os.path.lexists(manifest):
        if not overwrite:
            raise FileExistsError(
                f"{str(manifest)!r} exists; pass overwrite=True to replace it.")
        if manifest.is_symlink() or not manifest.is_file():
            raise FileExistsError(
                f"{str(manifest)!r} is a symbolic link or not a regular file; "
                "refused (the manifest is replaced, never written through).")
    check_output_folder(root, is_leftover, overwrite=overwrite)
    os.makedirs(root, exist_ok=True)
    numbers = [int(match.group(1)) for match in map(SAVE_FOLDER.fullmatch, os.listdir(root))
               if match]
    folder = root / f"save-{max(numbers, default=0) + 1}"
    os.mkdir(folder)
    return folder


def _layout_of(n_channels, name):
    if n_channels not in (3, 7):
        raise ValueError(
            f"{name} has {n_channels} channels: the directory format holds poses "
            "(7 channels: x, y, z, qw, qx, qy, qz) or positions (3: x, y, z)."
        )
    return "pose" if n_channels == 7 else "position"


def write_trajectory(target, t, pose, file_format):
    """Write one trajectory file (a new file, flushed to disk)."""
    if file_format == "csv":
        values = np.column_stack([t, pose])
        columns = TRAJECTORY_COLUMNS if pose.shape[1] == 7 else POSITION_COLUMNS

        def write(handle):
            handle.write(",".join(columns) + "\n")
            for start in range(0, values.shape[0], _CSV_ROWS_PER_WRITE):
                rows = values[start:start + _CSV_ROWS_PER_WRITE].tolist()
                handle.write("".join(",".join(map(repr, row)) + "\n" for row in rows))
    elif file_format == "npy":
        def write(handle):
            np.save(handle, np.column_stack([t, pose]))
    else:
        def write(handle):
            np.savez(handle, t=t, **{"pose" if pose.shape[1] == 7 else "position": pose})
    write_new(target, write, binary=file_format != "csv")
