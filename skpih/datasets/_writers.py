"""Writer of the trajectory directory format of :mod:`._readers`.

A save never writes over, nor deletes, a file that an earlier save did not
write (those the old manifest lists), never follows a symbolic link, and
replaces the old set as a whole: the new files are written into a
temporary folder beside the directory, which is then swapped in by an
atomic rename (:mod:`skpih._utils.files`). At every moment the directory holds
the complete old set or the complete new set.
"""

import csv
import os
from numbers import Real

import numpy as np

from .._utils.files import replace_directory
from .._utils.validation import check_trajectories, to_internal_order
from ._manifest import (
    FORMATS,
    KINDS,
    MANIFEST,
    MANIFEST_COLUMNS,
    POSITION_COLUMNS,
    TRAJECTORY_COLUMNS,
    check_path,
    previous_set,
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
        The directory; created if needed.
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
        Replace the set of an earlier save in ``path``: its manifest and the
        top-level files that manifest lists. Other entries of ``path`` are
        kept (files listed in subdirectories too). Without it, an existing
        manifest or file at any name to be written is an error. In both
        cases a name to be written that holds a symbolic link, or a file the
        old manifest does not list, is an error: nothing is written over
        that an earlier save did not write.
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
        If a name to be written exists and may not be replaced (see
        ``overwrite``), or ``path`` is a file.
    ValueError
        For invalid arguments (named), or an old manifest that cannot be
        read with ``overwrite=True`` (what it lists is then unknown).
    PermissionError
        If ``path`` or its parent folder (which holds the temporary folder)
        is not writable.

    Notes
    -----
    The directory is replaced as a whole by a rename: entries other than
    the old set are carried over (files as hard links), and a process whose
    working directory is ``path`` sees the old folder until it changes
    into ``path`` again. A save killed part-way leaves the old set in place
    and a hidden ``.<name>.skpih-*`` folder beside ``path``, which can be
    deleted.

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
    replaced = writable_names(root, [MANIFEST] + [e[0] for e in entries], overwrite)
    with replace_directory(root, replaced, name="path") as staging:
        for (pose, _, _), (name, _, _), stamp in zip(items, entries, stamps):
            if layout == "pose":
                pose = to_internal_order(pose, quaternion_order)
            write_trajectory(staging / name, stamp, pose, format)
        with open(staging / MANIFEST, "x", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle, lineterminator="\n")
            writer.writerow(MANIFEST_COLUMNS)
            writer.writerows(entries)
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


def writable_names(root, names, overwrite):
    """The old set to replace, after checking every name to be written.

    Returns the names an earlier save wrote (its manifest and the top-level
    files it lists) if ``overwrite``, else nothing; raises if a name to be
    written exists and is not part of that set, or is a symbolic link.
    """
    if not os.path.lexists(root):
        return set()
    if not root.is_dir():
        raise FileExistsError(f"path {str(root)!r} exists and is not a directory.")
    manifest = root / MANIFEST
    old = set()
    if os.path.lexists(manifest) and not manifest.is_symlink():
        if not overwrite:
            raise FileExistsError(
                f"{str(manifest)!r} exists; pass overwrite=True to replace it."
            )
        old = previous_set(root, f"the existing manifest {str(manifest)!r}")
    for name in names:
        target = root / name
        if target.is_symlink():
            raise FileExistsError(
                f"{str(target)!r} is a symbolic link; refused (links at the names "
                "written are never followed nor replaced)."
            )
        if os.path.lexists(target) and name not in old:
            reason = ("pass overwrite=True to replace an earlier save" if not overwrite
                      else "the existing manifest does not list it, so an earlier "
                           "save did not write it")
            raise FileExistsError(
                f"{str(target)!r} exists and would be overwritten ({reason}); "
                "refused."
            )
    return old


def _layout_of(n_channels, name):
    if n_channels not in (3, 7):
        raise ValueError(
            f"{name} has {n_channels} channels: the directory format holds poses "
            "(7 channels: x, y, z, qw, qx, qy, qz) or positions (3: x, y, z)."
        )
    return "pose" if n_channels == 7 else "position"


def write_trajectory(target, t, pose, file_format):
    """Write one trajectory file (a new file: never over an existing one)."""
    values = np.column_stack([t, pose])
    columns = TRAJECTORY_COLUMNS if pose.shape[1] == 7 else POSITION_COLUMNS
    if file_format == "csv":
        with open(target, "x", encoding="utf-8", newline="") as handle:
            handle.write(",".join(columns) + "\n")
            for start in range(0, values.shape[0], _CSV_ROWS_PER_WRITE):
                rows = values[start:start + _CSV_ROWS_PER_WRITE].tolist()
                handle.write("".join(",".join(map(repr, row)) + "\n" for row in rows))
    else:
        with open(target, "xb") as handle:
            if file_format == "npy":
                np.save(handle, values)
            else:
                np.savez(handle, t=t, **{"pose" if pose.shape[1] == 7 else "position": pose})
