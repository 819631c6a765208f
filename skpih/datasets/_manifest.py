"""The manifest of a trajectory directory: constants, reading, resolving entries."""

import os
import re
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ._parsing import NUMBER, column_indices, read_text_table

__all__ = [
    "MANIFEST",
    "TRAJECTORY_COLUMNS",
    "POSITION_COLUMNS",
    "QUATERNION_COLUMNS",
    "KINDS",
    "FORMATS",
    "MANIFEST_COLUMNS",
    "BAG_COLUMNS",
    "FRAME_COLUMNS",
    "ManifestEntry",
    "check_path",
    "read_manifest",
    "resolve_inside",
    "resolve_entries",
    "unlisted_files",
    "SAVE_FOLDER",
    "SAVE_FILE",
    "POSITION_UNITS",
    "check_position_unit",
    "in_metres",
]

#: Name of the manifest file of a trajectory directory.
MANIFEST = "manifest.csv"
#: Canonical columns of a trajectory file (time, position, quaternion wxyz).
TRAJECTORY_COLUMNS = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")
#: Columns of a position-only trajectory file (no quaternion columns).
POSITION_COLUMNS = TRAJECTORY_COLUMNS[:4]
#: The quaternion columns of a trajectory file.
QUATERNION_COLUMNS = TRAJECTORY_COLUMNS[4:]
#: Accepted values of the manifest's ``kind`` column.
KINDS = ("error", "correction")
#: File formats of trajectory files (their extensions without the dot).
FORMATS = ("csv", "npy", "npz")
#: Columns every manifest has.
MANIFEST_COLUMNS = ("file", "label", "kind")
#: Optional manifest columns that select what is read from a ROS bag entry
#: (the arguments of :func:`skpih.datasets.load_rosbag`); empty cells are
#: ``None``, and they must be empty for the rows of other files.
BAG_COLUMNS = ("topic", "frame_id", "child_frame_id", "start", "end")
#: Columns of the returned ``frame`` computed by the reader (a manifest
#: column may not have one of these names).
FRAME_COLUMNS = ("file", "label", "n_samples", "duration_s")
#: The folders a save writes its files into (``save-1``, ``save-2``, ...).
SAVE_FOLDER = re.compile(r"save-([0-9]+)")
#: The names of the files a save writes into its folder.
SAVE_FILE = re.compile(r"(?:error|correction)_[0-9]+\.(?:csv|npy|npz)|manifest\.csv")
#: Units of positions the readers accept: how many make a metre.
POSITION_UNITS = {"m": 1, "cm": 100, "mm": 1000}


def check_position_unit(unit):
    """``unit`` if it is a key of :data:`POSITION_UNITS`, else a ValueError."""
    if not isinstance(unit, str) or unit not in POSITION_UNITS:
        raise ValueError(
            f"position_unit must be one of {tuple(POSITION_UNITS)}, got {unit!r}.")
    return unit


def in_metres(values, unit, n_positions=3):
    """``values`` with its first ``n_positions`` columns converted from
    ``unit`` to metres (a correctly rounded division; a new array unless the
    unit is metres)."""
    if unit == "m":
        return values
    return np.column_stack([values[:, :n_positions] / POSITION_UNITS[unit],
                            values[:, n_positions:]])


class ManifestEntry(NamedTuple):
    """One manifest row: its line, ``file``, ``label``, ``kind`` and the
    cells of the other columns (``extra``: column name -> stripped text)."""

    line: int
    file: str
    label: str
    kind: str
    extra: dict

    def bag_cells(self):
        """The (stripped) cells of :data:`BAG_COLUMNS`, ``""`` if absent."""
        return tuple(self.extra.get(name, "") for name in BAG_COLUMNS)


def check_path(path, name="path"):
    """``path`` as a :class:`~pathlib.Path`; a ``TypeError`` naming ``name``
    for anything that is not a str or path-like."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"{name} must be a str or path-like, got {type(path).__name__}.")
    return Path(path)


def read_manifest(root, where):
    """Entries of ``root/manifest.csv`` (:class:`ManifestEntry`), checked,
    and the names of its extra columns (beyond ``file, label, kind``).

    A ``file`` may be listed twice only as a ROS bag with different
    selections (:data:`BAG_COLUMNS`): several demonstrations cut from one
    recording.
    """
    header, rows = read_text_table(root / MANIFEST, where)
    idx = column_indices(header, MANIFEST_COLUMNS, where)
    extra_names = [name for name in header if name not in MANIFEST_COLUMNS]
    clashing = [name for name in extra_names if name in FRAME_COLUMNS]
    if clashing:
        raise ValueError(
            f"{where}: the column(s) {clashing} clash with the columns the "
            f"reader computes for the returned frame ({', '.join(FRAME_COLUMNS)}); "
            "rename them."
        )
    extra_idx = [header.index(name) for name in extra_names]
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
        entry = ManifestEntry(lineno, file, label, kind,
                              {name: row[i].strip() for name, i in zip(extra_names, extra_idx)})
        key = (file, entry.bag_cells())
        if key in seen:
            raise ValueError(
                f"{where}: {file!r} is listed twice (lines {seen[key]} and {lineno})."
            )
        seen[key] = lineno
        entries.append(entry)
    return entries, extra_names


def _bag_selection(entry, at):
    """The ``read_bag_entry`` arguments of a bag entry's manifest cells."""
    topic, frame_id, child_frame_id, start, end = entry.bag_cells()
    if not topic:
        raise ValueError(
            f"{at}: {entry.file!r} is a ROS bag, so the row needs a 'topic' "
            "(a manifest column) naming the topic to read, e.g. /pose."
        )
    times = {}
    for name, cell in (("start", start), ("end", end)):
        if cell and NUMBER.fullmatch(cell) is None:
            raise ValueError(
                f"{at}, column {name!r}: cannot parse {cell!r} as a time in "
                "seconds (a plain decimal number such as 1718000012.5; leave "
                "the cell empty for no bound)."
            )
        times[name] = float(cell) if cell else None
    return {"topic": topic, "frame_id": frame_id or None,
            "child_frame_id": child_frame_id or None, **times}


def resolve_inside(root_resolved, entry, where):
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


def is_bag(target):
    """A ROS 1 bag file (``.bag``) or a directory (a ROS 2 bag)."""
    return target.is_dir() or (target.is_file() and target.suffix.lower() == ".bag")


def resolve_entries(root, entries, where):
    """Resolved paths, formats and bag selections of the manifest entries,
    before any read.

    Every entry must resolve inside ``root`` to an existing file with a
    trajectory extension, or to a ROS bag (a ``.bag`` file, or a ROS 2 bag
    directory: it must hold ``metadata.yaml``); no two entries may name the
    same file (by any spelling: ``./f.csv``, ``x/../f.csv``, a symbolic or
    hard link), except a bag with different selections; the error names both
    manifest lines. Returns ``(target, format, selection)`` per entry:
    ``format`` is an extension of :data:`FORMATS` or ``"bag"``,
    ``selection`` the ``read_bag_entry`` arguments of a bag (else None).
    """
    root_resolved = root.resolve()
    targets, identities = [], {}
    for entry in entries:
        lineno, file = entry.line, entry.file
        at = f"{where}, line {lineno}"
        target = resolve_inside(root_resolved, file, at)
        if not target.exists():
            raise FileNotFoundError(
                f"{at}: the listed file {file!r} does not exist."
            )
        if is_bag(target):
            if target.is_dir() and not (target / "metadata.yaml").is_file():
                raise ValueError(
                    f"{at}: {file!r} is a directory without metadata.yaml; a "
                    "listed directory must be a ROS 2 bag (trajectory files "
                    f"are {', '.join('.' + f for f in FORMATS)}, ROS 1 bags .bag)."
                )
            suffix, selection = "bag", _bag_selection(entry, at)
        elif target.is_file():
            suffix = target.suffix.lower().lstrip(".")
            if suffix not in FORMATS:
                raise ValueError(
                    f"{at}: the file {file!r} has extension {target.suffix!r}; "
                    f"supported: {', '.join('.' + f for f in FORMATS)}, and ROS "
                    "bags (.bag files, ROS 2 bag directories)."
                )
            given = [(name, cell) for name, cell in zip(BAG_COLUMNS, entry.bag_cells())
                     if cell]
            if given:
                name, cell = given[0]
                raise ValueError(
                    f"{at}: {file!r} is not a ROS bag, but the row has "
                    f"{name}={cell!r}; the columns {', '.join(BAG_COLUMNS)} "
                    "select what is read from a bag and must be empty for "
                    "other files."
                )
            selection = None
        else:
            raise FileNotFoundError(
                f"{at}: the listed file {file!r} is not a file."
            )
        info = os.stat(target)
        identity = (info.st_dev, info.st_ino,
                    None if selection is None else tuple(selection.values()))
        if identity in identities:
            first_line, first_file = identities[identity]
            raise ValueError(
                f"{where}: lines {first_line} ({first_file!r}) and {lineno} "
                f"({file!r}) name the same file {str(target)!r}; a file may be "
                "listed once (it would load as two trajectories)."
            )
        identities[identity] = (lineno, file)
        targets.append((target, suffix, selection))
    return targets


def unlisted_files(root, listed):
    """Relative names of trajectory-format files under ``root`` (symbolic
    links to directories not followed) that are not in ``listed`` (resolved
    paths), except a save's leftovers: files named as a save names its files
    (:data:`SAVE_FILE`) directly in a save folder of ``root``
    (:data:`SAVE_FOLDER`) in which no listed file lies."""
    resolved = root.resolve()
    live = {target.relative_to(resolved).parts[0] for target in listed
            if target.is_relative_to(resolved)}
    found = []
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames.sort()
        for name in sorted(filenames):
            candidate = Path(dirpath) / name
            if candidate.suffix.lower().lstrip(".") not in FORMATS:
                continue
            if candidate == root / MANIFEST or candidate.resolve() in listed:
                continue
            relative = candidate.relative_to(root)
            if (len(relative.parts) == 2 and relative.parts[0] not in live
                    and SAVE_FOLDER.fullmatch(relative.parts[0])
                    and SAVE_FILE.fullmatch(name)):
                continue
            found.append(relative.as_posix())
    return found
