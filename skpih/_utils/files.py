"""Replace a set of files in a folder in one step.

:func:`replace_directory` yields an empty staging folder created beside the
target folder (same parent, so same file system); the caller writes the new
set of files into it. When the block ends without an error, the staging
folder is swapped in for the target by one atomic ``rename`` (Linux
``renameat2(RENAME_EXCHANGE)``, macOS ``renamex_np(RENAME_SWAP)``). So at
every moment the target holds either the complete old set or the complete
new set; an error or an interrupt while writing leaves the target untouched
and removes the staging folder.

Entries of the target that are not part of the replaced set are carried
over: regular files as hard links (the originals stay where they are until
the swap), symbolic links re-created (never followed), and directories or
files that cannot be hard-linked moved into the staging folder just before
the swap (and moved back if it fails). After the swap only the entries the
caller named as replaced, and the carried duplicates, are deleted from the
old folder; if something else appeared there meanwhile, the old folder is
left beside the target with a warning, so nothing is ever deleted unseen.

Limits: the target's parent must be writable (the staging folder lives
there) and the target must not be a mount point. On systems without an
exchanging rename the swap is two renames, and a crash between them leaves
the target missing with the complete old set in the hidden folder
``.<name>.skpih-*`` beside it. A process killed while writing leaves such a
hidden staging folder, which can be deleted. Nothing is flushed with
``fsync``: the guarantee covers the process failing, not the machine losing
power.
"""

import contextlib
import ctypes
import errno
import os
import shutil
import stat
import sys
import tempfile
import warnings
from pathlib import Path

__all__ = ["check_replaceable", "replace_directory"]

_STAGING_INFIX = ".skpih-"
_UNSUPPORTED = {errno.EINVAL, errno.ENOSYS, errno.ENOTSUP, errno.EOPNOTSUPP}


def _libc():
    try:
        return ctypes.CDLL(None, use_errno=True)
    except OSError:  # pragma: no cover - no C library to load (Windows)
        return None


def _exchange(a, b):
    """Atomically exchange the paths ``a`` and ``b``; False if unsupported."""
    libc = _libc()
    if sys.platform.startswith("linux"):
        func = getattr(libc, "renameat2", None)
        args = (-100, os.fsencode(a), -100, os.fsencode(b), 2)  # AT_FDCWD, EXCHANGE
        types = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    elif sys.platform == "darwin":  # pragma: no cover - tested on Linux only
        func = getattr(libc, "renamex_np", None)
        args = (os.fsencode(a), os.fsencode(b), 2)  # RENAME_SWAP
        types = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_uint]
    else:  # pragma: no cover
        func = None
    if func is None:  # pragma: no cover
        return False
    func.argtypes, func.restype = types, ctypes.c_int
    if func(*args) == 0:
        return True
    code = ctypes.get_errno()
    if code in _UNSUPPORTED:  # pragma: no cover - e.g. a network file system
        return False
    raise OSError(code, f"cannot swap {str(a)!r} and {str(b)!r}: {os.strerror(code)}")


def _swap(staging, target):
    """Put ``staging`` at ``target`` and return where the old target now is."""
    if _exchange(staging, target):
        return staging
    # without an exchanging rename: a short window in which the target is
    # missing (its old set complete at ``old``)
    old = Path(tempfile.mkdtemp(prefix=f".{target.name}{_STAGING_INFIX}old-",
                                dir=target.parent))
    os.rmdir(old)
    os.rename(target, old)
    try:
        os.rename(staging, target)
    except BaseException:
        os.rename(old, target)
        raise
    return old


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_replaceable(target, replaced=(), *, name="path"):
    """Check, before any work, that :func:`replace_directory` can replace ``target``.

    Parameters
    ----------
    target : str or path-like
        The folder; it need not exist yet. A symbolic link to a folder is
        resolved (its target is replaced); a dangling one is refused.
    replaced : iterable of str, default=()
        Names of the entries of the old set, each a plain file name; those
        that exist must be regular files (symbolic links are refused, never
        followed).
    name : str, default="path"
        How error messages name the target (an argument or option name).

    Returns
    -------
    target : pathlib.Path
        The absolute, resolved path of the folder.

    Raises
    ------
    FileExistsError
        If ``target`` exists and is not a folder.
    PermissionError
        If ``target`` or the folder that would hold its staging folder is not
        writable.
    OSError
        If ``target`` is a dangling link or a mount point, or an old entry is
        a link or not a regular file.
    """
    path = Path(target)
    if os.path.islink(path) and not os.path.exists(path):
        raise OSError(f"{name} {str(path)!r} is a dangling symbolic link; refused.")
    resolved = Path(os.path.realpath(os.path.abspath(path)))
    if os.path.lexists(resolved):
        if not resolved.is_dir():
            raise FileExistsError(f"{name} {str(path)!r} exists and is not a folder.")
        if os.path.ismount(resolved):
            raise OSError(
                f"{name} {str(path)!r} is a mount point, which cannot be replaced "
                "by a rename; use a folder inside it."
            )
        if not os.access(resolved, os.W_OK | os.X_OK):
            raise PermissionError(f"{name} {str(path)!r} is not writable.")
        for entry in replaced:
            _check_entry_name(entry)
            item = resolved / entry
            if item.is_symlink():
                raise OSError(
                    f"{name} {str(path)!r}: {entry!r} is a symbolic link; links at "
                    "the names written are refused, never followed."
                )
            if os.path.lexists(item) and not item.is_file():
                raise OSError(
                    f"{name} {str(path)!r}: {entry!r} exists and is not a regular file."
                )
    parent = resolved.parent
    while not os.path.lexists(parent):
        parent = parent.parent
    if not parent.is_dir():
        raise FileExistsError(f"{name} {str(path)!r}: {str(parent)!r} is not a folder.")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise PermissionError(
            f"{name} {str(path)!r}: the folder {str(parent)!r} is not writable (the "
            "new files are written into a temporary folder there, then swapped in)."
        )
    if parent == resolved.parent:
        try:  # the real test: what os.access cannot see (read-only mounts, ...)
            os.rmdir(tempfile.mkdtemp(prefix=f".{resolved.name}{_STAGING_INFIX}",
                                      dir=parent))
        except OSError as exc:
            raise PermissionError(
                f"{name} {str(path)!r}: cannot create a temporary folder in "
                f"{str(parent)!r} ({exc.strerror or exc})."
            ) from None
    return resolved


def _check_entry_name(entry):
    if (not isinstance(entry, str) or not entry or entry in (".", "..")
            or os.sep in entry or (os.altsep and os.altsep in entry)):
        raise ValueError(f"replaced entries must be plain file names, got {entry!r}.")


@contextlib.contextmanager
def replace_directory(target, replaced=(), *, name="path"):
    """Write a new set of files into a staging folder, then swap it in.

    Parameters
    ----------
    target : str or path-like
        The folder to create or replace; checked by :func:`check_replaceable`.
    replaced : iterable of str, default=()
        Plain names of the old set's entries: they disappear with the old
        folder. Every other entry of ``target`` is carried over; none may have
        the name of a file written into the staging folder.
    name : str, default="path"
        How error messages name the target.

    Yields
    ------
    staging : pathlib.Path
        An empty folder beside ``target``; write the new set into it.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     out = Path(tmp) / "out"
    ...     with replace_directory(out) as staging:
    ...         _ = (staging / "a.txt").write_text("old")
    ...     with replace_directory(out, replaced=["a.txt"]) as staging:
    ...         _ = (staging / "b.txt").write_text("new")
    ...     sorted(p.name for p in out.iterdir())
    ['b.txt']
    """
    replaced = set(replaced)
    target = check_replaceable(target, replaced, name=name)
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}{_STAGING_INFIX}",
                                    dir=target.parent))
    try:
        yield staging
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)  # holds only the new set
        raise
    old = _commit(staging, target, replaced, name)
    if old is not None:
        _remove_known(*old, f"{name} {str(target)!r} was replaced, but its old folder")


def _current_directory():
    try:
        return os.getcwd()
    except OSError:  # pragma: no cover - the working directory was deleted
        return None


def _commit(staging, target, replaced, name):
    """Swap ``staging`` in for ``target``.

    Returns ``None`` if ``target`` did not exist, else ``(old_folder,
    names)``: where the old folder now is, and the entries to delete there.
    On an error before the swap the target is untouched and the staging
    folder removed.
    """
    if not os.path.lexists(target):
        try:
            os.chmod(staging, 0o777 & ~_umask())
            os.rename(staging, target)
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
        return None
    written = os.listdir(staging)
    carried, moved = [], []
    try:
        info = os.stat(target)
        to_move = []
        for entry in os.scandir(target):
            if entry.name in replaced:
                continue
            if entry.name in written:
                raise FileExistsError(
                    f"{name} {str(target)!r}: {entry.name!r} exists and is not "
                    "part of the set being replaced; refusing to write over it."
                )
            destination = staging / entry.name
            if entry.is_symlink():
                os.symlink(os.readlink(entry.path), destination)
                carried.append(entry.name)
            elif entry.is_file(follow_symlinks=False):
                try:
                    os.link(entry.path, destination, follow_symlinks=False)
                    carried.append(entry.name)
                except OSError:  # pragma: no cover - no hard links here
                    to_move.append(entry.name)
            else:
                to_move.append(entry.name)
        os.chmod(staging, stat.S_IMODE(info.st_mode))
        with contextlib.suppress(OSError):
            os.chown(staging, info.st_uid, info.st_gid)
        cwd = _current_directory()
        for entry in to_move:  # directories: moved in just before the swap
            os.rename(target / entry, staging / entry)
            moved.append(entry)
        old = _swap(staging, target)
    except BaseException:
        try:
            for entry in reversed(moved):
                os.rename(staging / entry, target / entry)
        finally:
            # the staging folder now holds the new set and carried duplicates;
            # anything else (a directory that could not be moved back) stays
            _remove_known(staging, written + carried,
                          f"{name} {str(target)!r} was not replaced; the staging folder")
        raise
    if cwd == str(target):
        os.chdir(target)  # follow the folder, not the old one
    return old, [e for e in replaced if os.path.lexists(old / e)] + carried


def _remove_known(folder, names, what):
    """Delete ``names`` (files, links or our own trees) from ``folder``, then
    the folder itself unless something else is left in it."""
    for entry in names:
        path = folder / entry
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path, ignore_errors=True)
        else:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(path)
    try:
        os.rmdir(folder)
    except FileNotFoundError:
        pass
    except OSError:
        warnings.warn(
            f"{what}, {str(folder)!r}, still holds "
            f"{', '.join(map(repr, sorted(os.listdir(folder))))}, which "
            "appeared during the replace or could not be moved back; it was "
            "left in place.",
            RuntimeWarning, stacklevel=4,
        )
