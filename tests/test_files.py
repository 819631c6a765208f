"""Plain file writes (``skpih._utils.files``).

A new file never replaces an existing one; a set of files replaces the old
files one by one with ``os.replace``, so every file is at each moment its
complete old or its complete new version; entries of the folder outside
the set are kept; created folders and files get the modes of ``mkdir`` and
``open``; an output folder is checked before any work.
"""

import errno
import inspect
import os
import signal
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from skpih._utils import files
from skpih._utils.files import (
    check_output_folder,
    is_temporary,
    replace_files,
    write_new,
)

OLD = {"results.csv": "old results\n", "results.md": "old table\n", "a.png": b"old a"}
NEW = {"results.csv": "new results\n", "results.md": "new table\n", "a.png": b"new a"}


def _writer(content):
    return (lambda handle: handle.write(content)), isinstance(content, bytes)


def _set(contents):
    return [(name, *_writer(content)) for name, content in contents.items()]


def _write_old(folder):
    folder.mkdir()
    for name, content in OLD.items():
        path = folder / name
        path.write_bytes(content) if isinstance(content, bytes) else path.write_text(content)
    (folder / "mine.txt").write_text("kept")


def _contents(folder):
    return {name: ((folder / name).read_bytes() if isinstance(OLD[name], bytes)
                   else (folder / name).read_text()) for name in OLD}


def _names(folder):
    return sorted(p.name for p in folder.iterdir())


@pytest.fixture
def umask():
    """Set the process umask for one test (restored after it)."""
    previous = []
    yield lambda mask: previous.append(os.umask(mask))
    if previous:
        os.umask(previous[0])


@pytest.fixture
def read_only_file_system(monkeypatch):
    """A function making ``os.open`` refuse to create files in a folder, as
    on a read-only file system (which ``os.access`` does not see)."""
    folders, real_open = [], os.open

    def fake_open(path, flags, *args, **kwargs):
        if Path(path).parent in folders and flags & os.O_CREAT:
            raise OSError(errno.EROFS, os.strerror(errno.EROFS))
        return real_open(path, flags, *args, **kwargs)

    monkeypatch.setattr(os, "open", fake_open)
    return folders.append


def kill_before_call(kill_at, names, module=os):
    """Wrap the functions ``names`` of ``module`` so that the process kills
    itself (SIGKILL) just before the ``kill_at``-th call of any of them;
    returns the list holding the count of calls."""
    calls = [0]

    def counted(func):
        def wrapper(*args, **kwargs):
            if calls[0] == kill_at:
                os.kill(os.getpid(), signal.SIGKILL)
            calls[0] += 1
            return func(*args, **kwargs)
        return wrapper

    for name in names:
        setattr(module, name, counted(getattr(module, name)))
    return calls


# ------------------------------------------------------------ write_new
def test_write_new_never_writes_over_a_file(tmp_path):
    (tmp_path / "a.csv").write_text("mine")
    with pytest.raises(FileExistsError):
        write_new(tmp_path / "a.csv", lambda handle: handle.write("new"))
    assert (tmp_path / "a.csv").read_text() == "mine"


def test_write_new_writes_text_without_newline_translation(tmp_path):
    write_new(tmp_path / "a.csv", lambda handle: handle.write("é\n"))
    write_new(tmp_path / "b.bin", lambda handle: handle.write(b"\x00\r\n"), binary=True)
    assert (tmp_path / "a.csv").read_bytes() == "é\n".encode()
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\r\n"


# -------------------------------------------------------- replace_files
def test_each_file_is_replaced_and_other_entries_are_kept(tmp_path):
    folder = tmp_path / "out"
    _write_old(folder)
    replace_files(folder, _set(NEW))
    assert _contents(folder) == NEW
    assert (folder / "mine.txt").read_text() == "kept"
    assert _names(folder) == sorted([*NEW, "mine.txt"])


@pytest.mark.parametrize("error", [OSError(28, "No space left"), KeyboardInterrupt()])
def test_an_error_while_writing_leaves_every_old_file_and_no_temporary(tmp_path, error):
    folder = tmp_path / "out"
    _write_old(folder)

    def failing(handle):
        handle.write("half")
        raise error

    with pytest.raises(type(error)):
        replace_files(folder, [_set(NEW)[0], ("results.md", failing, False)])
    assert _contents(folder) == OLD
    assert _names(folder) == sorted([*OLD, "mine.txt"])


def test_a_replace_failing_part_way_leaves_each_file_old_or_new(tmp_path, monkeypatch):
    folder = tmp_path / "out"
    _write_old(folder)
    real, calls = os.replace, []

    def replace(source, target):
        calls.append(target)
        if len(calls) == 2:
            raise OSError(5, "Input/output error")
        real(source, target)

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OSError, match="Input/output"):
        replace_files(folder, _set(NEW))
    assert _contents(folder) == {**OLD, "results.csv": NEW["results.csv"]}
    assert _names(folder) == sorted([*OLD, "mine.txt"])


def test_temporaries_left_by_a_killed_run_are_removed_by_the_next(tmp_path):
    folder = tmp_path / "out"
    _write_old(folder)
    left = folder / ".results.csv.0123456789ab.skpih-tmp"
    left.write_text("half")
    assert is_temporary(left.name) and not is_temporary("results.csv")
    replace_files(folder, _set(NEW))
    assert _names(folder) == sorted([*NEW, "mine.txt"])


@pytest.mark.parametrize("mask", [0o022, 0o027, 0o077])
def test_created_folders_and_files_get_the_modes_of_mkdir_and_open(tmp_path, umask, mask):
    umask(mask)
    folder = tmp_path / "parent" / "out"
    replace_files(folder, _set(NEW))
    for created in (folder, folder.parent):
        assert stat.S_IMODE(os.stat(created).st_mode) == 0o777 & ~mask
    for name in NEW:
        assert stat.S_IMODE(os.stat(folder / name).st_mode) == 0o666 & ~mask


def test_an_existing_folder_keeps_its_mode(tmp_path, umask):
    folder = tmp_path / "out"
    _write_old(folder)
    os.chmod(folder, 0o750)
    umask(0o022)
    replace_files(folder, _set(NEW))
    assert stat.S_IMODE(os.stat(folder).st_mode) == 0o750


# ------------------------------------------------- check_output_folder
def test_what_is_not_a_folder_is_refused(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(FileExistsError, match="--out '.*file' exists and is not a folder"):
        check_output_folder(tmp_path / "file", name="--out")
    with pytest.raises(FileExistsError, match="the folder '.*file' is not a folder"):
        check_output_folder(tmp_path / "file" / "out")
    os.symlink(tmp_path / "nowhere", tmp_path / "dangling")
    with pytest.raises(FileExistsError, match="dangling symbolic link"):
        check_output_folder(tmp_path / "dangling")
    assert (tmp_path / "file").read_text() == "x"


def test_a_missing_folder_is_checked_in_its_nearest_parent_and_not_created(tmp_path):
    assert check_output_folder(tmp_path / "a" / "b") == tmp_path / "a" / "b"
    assert _names(tmp_path) == []  # nothing created, no probe left


def test_a_link_to_a_folder_is_followed(tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "real" / "results.csv").write_text("old")
    os.symlink(tmp_path / "real", tmp_path / "alias")
    check_output_folder(tmp_path / "alias", ["results.csv"])
    replace_files(tmp_path / "alias", _set(NEW))
    assert (tmp_path / "alias").is_symlink()
    assert (tmp_path / "real" / "results.csv").read_text() == NEW["results.csv"]


def test_a_folder_the_process_may_not_write_is_refused(tmp_path, monkeypatch):
    folder = tmp_path / "db"
    folder.mkdir()
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda path, mode, **kwargs: (
        False if Path(path) == folder and mode & os.W_OK
        else real_access(path, mode, **kwargs)))
    with pytest.raises(PermissionError, match="--out '.*db' is not writable"):
        check_output_folder(folder, name="--out")
    with pytest.raises(PermissionError, match="the folder '.*db' is not writable"):
        check_output_folder(folder / "sub" / "out", name="--out")


def test_a_folder_that_refuses_new_files_is_refused(tmp_path, read_only_file_system):
    """What ``os.access`` cannot see (a read-only file system) is found by
    creating a file."""
    folder = tmp_path / "db"
    folder.mkdir()
    read_only_file_system(folder)
    with pytest.raises(PermissionError, match="'.*db' is not writable .Read-only file system"):
        check_output_folder(folder)
    assert _names(folder) == []


def test_entries_that_are_not_the_callers_are_refused_unless_overwrite(tmp_path):
    folder = tmp_path / "out"
    _write_old(folder)
    (folder / ".results.csv.0123456789ab.skpih-tmp").write_text("left by a kill")
    own = ["results.csv", "results.md", "a.png"]
    with pytest.raises(FileExistsError,
                       match=r"--out '.*out' holds 'mine.txt', which skpih does not "
                             r"write there; pass --overwrite to write there anyway"):
        check_output_folder(folder, own, name="--out", flag="--overwrite")
    assert check_output_folder(folder, own, overwrite=True) == folder
    (folder / "mine.txt").unlink()
    assert check_output_folder(folder, own) == folder
    assert check_output_folder(folder, lambda entry: entry.name != "a.png",
                               overwrite=True) == folder
    with pytest.raises(FileExistsError, match="holds 'a.png'"):
        check_output_folder(folder, lambda entry: entry.name != "a.png")


def test_a_link_or_folder_at_an_own_name_is_not_the_callers(tmp_path):
    folder = tmp_path / "out"
    folder.mkdir()
    (folder / "results.md").mkdir()
    os.symlink(tmp_path / "elsewhere", folder / "results.csv")
    with pytest.raises(FileExistsError, match="holds 'results.csv', 'results.md'"):
        check_output_folder(folder, ["results.csv", "results.md"])


def test_many_entries_are_listed_in_part(tmp_path):
    for i in range(7):
        (tmp_path / f"f{i}").write_text("x")
    with pytest.raises(FileExistsError, match="holds 'f0', .* 'f4' and more, which"):
        check_output_folder(tmp_path)


# ------------------------------------------------- killed at every step
_KILLER = textwrap.dedent("""
    import importlib.util, os, signal, sys
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("files", sys.argv[1])
    files = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(files)
    folder, kill_at = Path(sys.argv[2]), int(sys.argv[3])
""") + inspect.getsource(kill_before_call) + textwrap.dedent("""
    calls = kill_before_call(kill_at, ("replace", "fsync", "unlink", "open", "makedirs"))
    new = {"results.csv": "new results\\n", "results.md": "new table\\n",
           "a.png": b"new a"}
    files.replace_files(folder, [(name, (lambda c: lambda h: h.write(c))(content),
                                  isinstance(content, bytes))
                                 for name, content in new.items()])
    print("finished", calls[0])
""")


def test_a_kill_at_any_step_leaves_each_file_complete_old_or_new(tmp_path):
    """SIGKILL before each file-system call, one run per call: every file is
    complete; the next run removes what the killed one left."""
    script = tmp_path / "killer.py"
    script.write_text(_KILLER)
    seen = set()
    for kill_at in range(60):
        folder = tmp_path / f"run{kill_at}" / "out"
        folder.parent.mkdir()
        _write_old(folder)
        completed = subprocess.run(
            [sys.executable, str(script), files.__file__, str(folder), str(kill_at)],
            capture_output=True, text=True, timeout=60)
        contents = _contents(folder)
        assert all(contents[name] in (OLD[name], NEW[name]) for name in OLD), kill_at
        assert (folder / "mine.txt").read_text() == "kept"
        seen.add(tuple(contents[name] == NEW[name] for name in OLD))
        if completed.returncode == 0:
            assert completed.stdout.startswith("finished")
            assert contents == NEW and _names(folder) == sorted([*NEW, "mine.txt"])
            break
        assert completed.returncode == -signal.SIGKILL, completed.stderr
        replace_files(folder, _set(NEW))
        assert _names(folder) == sorted([*NEW, "mine.txt"]), kill_at
    else:
        pytest.fail("the replace never finished")
    assert {(False,) * 3, (True, False, False), (True, True, False),
            (True,) * 3} <= seen  # killed before, between and after the moves

