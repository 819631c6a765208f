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
    """Check, before any work, that files can be written into a folder.

    Parameters
    ----------
    path : str or path-like
        The folder (a link to one is followed); it need not exist.
    own : collection of str or callable, default=()
        Names of the regular files the caller writes there, or a predicate
        on an ``os.DirEntry``; these and the temporary files are its own.
    overwrite : bool, default=False
        Accept a folder that holds other entries.
    name, flag : str, default="path", "overwrite=True"
        How messages name the folder and the way to allow other entries.

    Returns
    -------
    path : pathlib.Path

    Raises
    ------
    FileExistsError
        If ``path`` is not a folder, or holds others' entries (unless
        ``overwrite``).
    PermissionError
        If no file can be created in ``path`` (or in its nearest existing
        parent).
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
    """Write files into ``folder`` (created if needed), each replacing the
    file of its name whole.

    Every file is written to a temporary name in ``folder`` by
    :func:`write_new`; when all are written, each is moved onto its name by
    ``os.replace``, in the given order. An error while writing leaves the
    old files as they were and no temporary.

    Parameters
    ----------
    folder : str or path-like
    files : iterable of (str, callable, bool)
        A plain file name, the ``write`` of :func:`write_new`, and whether
        the handle is binary.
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
