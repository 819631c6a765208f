"""Plain, portable file writes: new files flushed to disk, replaced whole.

:func:`write_new` creates a file (never over an existing one) and flushes it
with ``fsync``; :func:`replace_files` writes a set of files to temporary
names in their folder, then moves each onto its name by ``os.replace``
(atomic for one file). Folders and files get the modes ``mkdir`` and
``open`` give (the umask applies). Temporary names,
``.<name>.<hex>.skpih-tmp``, are what a killed process may leave; the next
:func:`replace_files` in that folder deletes them. One writer per folder.
"""

import contextlib
import os
import re
import secrets
from pathlib import Path

__all__ = ["check_output_folder", "fsync_folder", "is_temporary",
           "remove_temporaries", "replace_files", "write_new"]

_TEMPORARY = re.compile(r"\..+\.[0-9a-f]{12}\.skpih-tmp")


def is_temporary(name):
    """Whether ``name`` is a temporary name of this module."""
    return _TEMPORARY.fullmatch(name) is not None


def _temporary(folder, name):
    return Path(folder) / f".{name}.{secrets.token_hex(6)}.skpih-tmp"


def fsync_folder(folder):
    """Flush a folder's entries to disk where the platform allows it."""
    with contextlib.suppress(OSError):  # folders cannot be opened on Windows
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def write_new(path, write, binary=False):
    """Create the file ``path``, fill it by ``write(handle)`` (a binary
    handle, or UTF-8 text without newline translation) and flush it."""
    text = {} if binary else {"encoding": "utf-8", "newline": ""}
    with open(path, "xb" if binary else "x", **text) as handle:
        write(handle)
        handle.flush()
        os.fsync(handle.fileno())


def remove_temporaries(folder):
    """Delete the temporary files of this module left in ``folder``."""
    for entry in os.scandir(folder):
        if is_temporary(entry.name) and entry.is_file(follow_symlinks=False):
            with contextlib.suppress(FileNotFoundError):
                os.unlink(entry.path)


def check_output_folder(path, own=(), *, overwrite=False, name="path",
                        flag="overwrite=True"):
    """Check, before any work, that files can be written into the folder
    ``path`` (a link to one is followed; it need not exist, nothing is
    created) and, unless ``overwrite``, that it holds only the caller's own
    entries: the regular files named in ``own`` (or those entries for which
    ``own(entry)``, an ``os.DirEntry``, is true) and temporary files.
    Messages name the folder ``name`` and the way to allow others ``flag``.

    Raises ``FileExistsError`` if ``path`` is not a folder or holds others'
    entries, ``PermissionError`` if no file can be created in it (or in its
    nearest existing parent); returns ``path`` as a :class:`~pathlib.Path`.
    """
    path = Path(path)
    if os.path.lexists(path) and not os.path.isdir(path):
        kind = "a dangling symbolic link" if os.path.islink(path) else "not a folder"
        raise FileExistsError(f"{name} {str(path)!r} exists and is {kind}.")
    folder = path.absolute()
    while not os.path.lexists(folder):
        folder = folder.parent
    where = f"{name} {str(path)!r}" + (
        "" if folder == path.absolute() else f": the folder {str(folder)!r}")
    if not folder.is_dir():
        raise FileExistsError(f"{where} is not a folder.")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise PermissionError(f"{where} is not writable.")
    probe = _temporary(folder, "probe")
    try:  # what os.access cannot see: a read-only file system, ...
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
    except OSError as exc:
        raise PermissionError(f"{where} is not writable ({exc.strerror or exc}).") from None
    os.unlink(probe)
    if folder == path.absolute() and not overwrite:
        is_own = own if callable(own) else (
            lambda entry: entry.name in own and entry.is_file(follow_symlinks=False))
        others = sorted(entry.name for entry in os.scandir(path)
                        if not (is_own(entry) or is_temporary(entry.name)))
        if others:
            raise FileExistsError(
                f"{name} {str(path)!r} holds {', '.join(map(repr, others[:5]))}"
                f"{' and more' if len(others) > 5 else ''}, which skpih does not "
                f"write there; pass {flag} to write there anyway (they are kept).")
    return path


def replace_files(folder, files):
    """Write ``files``, ``(name, write, binary)`` as in :func:`write_new`,
    into ``folder`` (created if needed): all to temporary names first, then
    each moved onto its name by ``os.replace``, in the given order. An
    error while writing leaves the old files as they were and no temporary.
    """
    os.makedirs(folder, exist_ok=True)
    written = []
    try:
        for file_name, write, binary in files:
            written.append((_temporary(folder, file_name), Path(folder) / file_name))
            write_new(written[-1][0], write, binary)
        for temporary, target in written:
            os.replace(temporary, target)
    finally:
        for temporary, _ in written:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(temporary)
    fsync_folder(folder)
    remove_temporaries(folder)
