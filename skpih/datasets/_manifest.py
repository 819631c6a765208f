"""The manifest of a trajectory directory: constants, reading, resolving entries."""

import os
from pathlib import Path

from ._parsing import column_indices, read_text_table

__all__ = [
    "MANIFEST",
    "TRAJECTORY_COLUMNS",
    "KINDS",
    "FORMATS",
    "MANIFEST_COLUMNS",
    "check_path",
    "read_manifest",
    "resolve_inside",
    "resolve_entries",
    "unlisted_files",
    "previous_set",
]

#: Name of the manifest file of a trajectory directory.
MANIFEST = "manifest.csv"
#: Canonical columns of a trajectory file (time, position, quaternion wxyz).
TRAJECTORY_COLUMNS = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")
#: Accepted values of the manifest's ``kind`` column.
KINDS = ("error", "correction")
#: File formats of trajectory files (their extensions without the dot).
FORMATS = ("csv", "npy", "npz")
#: Columns every manifest has.
MANIFEST_COLUMNS = ("file", "label", "kind")


def check_path(path, name="path"):
    """``path`` as a :class:`~pathlib.Path`; a ``TypeError`` naming ``name``
    for anything that is not a str or path-like."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"{name} must be a str or path-like, got {type(path).__name__}.")
    return Path(path)


def read_manifest(root, where):
    """Entries ``(line, file, label, kind)`` of ``root/manifest.csv``, checked."""
    header, rows = read_text_table(root / MANIFEST, where)
    idx = column_indices(header, MANIFEST_COLUMNS, where)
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


def resolve_entries(root, entries, where):
    """Resolved paths and formats of the manifest entries, before any read.

    Every entry must resolve inside ``root`` to an existing file with a
    trajectory extension, and no two entries may name the same file (by
    any spelling: ``./f.csv``, ``x/../f.csv``, a symbolic or hard link);
    the error names both manifest lines.
    """
    root_resolved = root.resolve()
    targets, identities = [], {}
    for lineno, file, _label, _kind in entries:
        at = f"{where}, line {lineno}"
        target = resolve_inside(root_resolved, file, at)
        if not target.is_file():
            raise FileNotFoundError(
                f"{at}: the listed file {file!r} does not exist (or is not a file)."
            )
        suffix = target.suffix.lower().lstrip(".")
        if suffix not in FORMATS:
            raise ValueError(
                f"{at}: the file {file!r} has extension {target.suffix!r}; "
                f"supported: {', '.join('.' + f for f in FORMATS)}."
            )
        info = os.stat(target)
        identity = (info.st_dev, info.st_ino)
        if identity in identities:
            first_line, first_file = identities[identity]
            raise ValueError(
                f"{where}: lines {first_line} ({first_file!r}) and {lineno} "
                f"({file!r}) name the same file {str(target)!r}; a file may be "
                "listed once (it would load as two trajectories)."
            )
        identities[identity] = (lineno, file)
        targets.append((target, suffix))
    return targets


def unlisted_files(root, listed):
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


def previous_set(root, where):
    """The names an earlier save left in ``root``: the manifest and the
    top-level regular files its ``file`` column lists.

    Entries in subdirectories, outside ``root`` or of other types are not
    part of the set (they are left alone). An unreadable manifest is an
    error: what it lists cannot be known.
    """
    header, rows = read_text_table(root / MANIFEST, where)
    (idx,) = column_indices(header, ("file",), where)
    names = {MANIFEST}
    for row in rows:
        entry = os.path.normpath(row[idx].strip())
        if entry and os.sep not in entry and entry not in (os.curdir, os.pardir) and (
                not (os.altsep and os.altsep in entry)):
            path = root / entry
            if path.is_file() and not path.is_symlink():
                names.add(entry)
    return names
