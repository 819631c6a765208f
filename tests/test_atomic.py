"""Replacing a set of files in a folder in one step (``skpih._utils.files``).

At every moment the folder holds the complete old set or the complete new
set; entries outside the set are kept (never followed, never deleted); an
error or an interrupt while writing leaves the folder untouched.
"""

import os
import signal
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from skpih import _atomic
from skpih._utils.files import check_replaceable, replace_directory

ATOMIC = Path(_atomic.__file__)
OLD = {"manifest.csv": "old manifest\n", "a.csv": "old a\n", "b.csv": "old b\n"}
NEW = {"manifest.csv": "new manifest\n", "a.csv": "new a\n", "c.csv": "new c\n"}


def _write_set(folder, files):
    for name, text in files.items():
        (folder / name).write_text(text)


def _contents(folder, names):
    return {name: (folder / name).read_text() for name in names
            if (folder / name).is_file()}


def _make_old(tmp_path):
    """The old set plus entries that are not part of it."""
    folder = tmp_path / "db"
    folder.mkdir()
    _write_set(folder, OLD)
    (folder / "notes.txt").write_text("mine")
    (folder / "forces").mkdir()
    (folder / "forces" / "f.csv").write_text("force data")
    outside = tmp_path / "outside.txt"
    outside.write_text("outside")
    os.symlink(outside, folder / "link.txt")
    return folder, outside


def _assert_kept(folder, outside):
    assert (folder / "notes.txt").read_text() == "mine"
    assert (folder / "forces" / "f.csv").read_text() == "force data"
    assert os.readlink(folder / "link.txt") == str(outside)
    assert outside.read_text() == "outside"


def test_the_new_set_replaces_the_old_and_other_entries_are_kept(tmp_path):
    folder, outside = _make_old(tmp_path)
    os.chmod(folder, 0o750)
    with replace_directory(folder, replaced=OLD) as staging:
        assert staging.parent == folder.parent and list(staging.iterdir()) == []
        _write_set(staging, NEW)
    assert _contents(folder, set(OLD) | set(NEW)) == NEW
    _assert_kept(folder, outside)
    assert stat.S_IMODE(os.stat(folder).st_mode) == 0o750
    assert sorted(p.name for p in tmp_path.iterdir()) == ["db", "outside.txt"]


def test_a_new_folder_is_created_with_its_parents(tmp_path):
    folder = tmp_path / "a" / "b" / "out"
    with replace_directory(folder) as staging:
        _write_set(staging, NEW)
    assert _contents(folder, NEW) == NEW
    assert sorted(p.name for p in folder.parent.iterdir()) == ["out"]


@pytest.mark.parametrize("error", [OSError("disk full"), KeyboardInterrupt()])
def test_an_error_while_writing_leaves_the_old_set_and_no_staging_folder(tmp_path, error):
    folder, outside = _make_old(tmp_path)
    with pytest.raises(type(error)):
        with replace_directory(folder, replaced=OLD) as staging:
            (staging / "manifest.csv").write_text("half")
            raise error
    assert _contents(folder, set(OLD) | set(NEW)) == OLD
    _assert_kept(folder, outside)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["db", "outside.txt"]


def test_a_new_file_never_replaces_an_entry_outside_the_set(tmp_path):
    folder, outside = _make_old(tmp_path)
    with pytest.raises(FileExistsError, match="'notes.txt' exists and is not part of"):
        with replace_directory(folder, replaced=OLD) as staging:
            _write_set(staging, {"notes.txt": "overwritten?"})
    assert (folder / "notes.txt").read_text() == "mine"
    assert _contents(folder, OLD) == OLD
    assert sorted(p.name for p in tmp_path.iterdir()) == ["db", "outside.txt"]


def test_the_working_directory_follows_the_replaced_folder(tmp_path, monkeypatch):
    folder, _ = _make_old(tmp_path)
    monkeypatch.chdir(folder)
    with replace_directory(".", replaced=OLD) as staging:
        _write_set(staging, NEW)
    assert Path("manifest.csv").read_text() == NEW["manifest.csv"]


def test_an_entry_that_appears_meanwhile_is_never_deleted(tmp_path, monkeypatch):
    folder, _ = _make_old(tmp_path)
    real_swap = _atomic._swap

    def swap_then_race(staging, target):
        old = real_swap(staging, target)
        (old / "late.txt").write_text("written by someone else")
        return old

    monkeypatch.setattr(_atomic, "_swap", swap_then_race)
    with pytest.warns(RuntimeWarning, match="'late.txt'.*left in place"):
        with replace_directory(folder, replaced=OLD) as staging:
            _write_set(staging, NEW)
    leftovers = [p for p in tmp_path.iterdir() if p.name.startswith(".db.skpih-")]
    assert [p.name for p in leftovers[0].iterdir()] == ["late.txt"]


def test_the_swap_failing_moves_everything_back(tmp_path, monkeypatch):
    folder, outside = _make_old(tmp_path)

    def failing_swap(staging, target):
        raise OSError("no swap today")

    monkeypatch.setattr(_atomic, "_swap", failing_swap)
    with pytest.raises(OSError, match="no swap today"):
        with replace_directory(folder, replaced=OLD) as staging:
            _write_set(staging, NEW)
    assert _contents(folder, set(OLD) | set(NEW)) == OLD
    _assert_kept(folder, outside)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["db", "outside.txt"]


# ------------------------------------------------------------ early checks
def test_check_replaceable_refuses_what_cannot_be_replaced(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(FileExistsError, match="--out '.*file' exists and is not a folder"):
        check_replaceable(tmp_path / "file", name="--out")
    os.symlink(tmp_path / "nowhere", tmp_path / "dangling")
    with pytest.raises(OSError, match="dangling symbolic link"):
        check_replaceable(tmp_path / "dangling")
    folder = tmp_path / "db"
    folder.mkdir()
    os.symlink(tmp_path / "file", folder / "a.csv")
    with pytest.raises(OSError, match="'a.csv' is a symbolic link"):
        check_replaceable(folder, ["a.csv"])
    (folder / "b.csv").mkdir()
    with pytest.raises(OSError, match="'b.csv' exists and is not a regular file"):
        check_replaceable(folder, ["b.csv"])
    with pytest.raises(ValueError, match="plain file names"):
        check_replaceable(folder, ["sub/a.csv"])
    assert (tmp_path / "file").read_text() == "x"


def test_check_replaceable_resolves_a_link_to_a_folder(tmp_path):
    (tmp_path / "real").mkdir()
    os.symlink(tmp_path / "real", tmp_path / "alias")
    assert check_replaceable(tmp_path / "alias") == (tmp_path / "real").resolve()
    with replace_directory(tmp_path / "alias") as staging:
        _write_set(staging, NEW)
    assert (tmp_path / "alias").is_symlink()
    assert _contents(tmp_path / "real", NEW) == NEW


def test_check_replaceable_refuses_unwritable_folders(tmp_path, monkeypatch):
    folder = tmp_path / "db"
    folder.mkdir()
    real_access = os.access

    def access(path, mode, **kwargs):
        if Path(path) == folder and mode & os.W_OK:
            return False
        return real_access(path, mode, **kwargs)

    monkeypatch.setattr(os, "access", access)
    with pytest.raises(PermissionError, match="--out '.*db' is not writable"):
        check_replaceable(folder, name="--out")
    with pytest.raises(PermissionError, match="the folder '.*db' is not writable"):
        check_replaceable(folder / "sub" / "out", name="--out")


def test_check_replaceable_refuses_a_mount_point(tmp_path, monkeypatch):
    monkeypatch.setattr(os.path, "ismount", lambda path: Path(path) == tmp_path)
    with pytest.raises(OSError, match="is a mount point"):
        check_replaceable(tmp_path)


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into read-only folders")
def test_check_replaceable_refuses_a_read_only_folder(tmp_path):
    folder = tmp_path / "db"
    folder.mkdir()
    os.chmod(folder, 0o555)
    try:
        with pytest.raises(PermissionError, match="not writable"):
            check_replaceable(folder)
    finally:
        os.chmod(folder, 0o755)


# ------------------------------------------------- killed at every moment
_KILLER = textwrap.dedent("""
    import importlib.util, os, signal, sys
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("_atomic", sys.argv[1])
    atomic = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(atomic)
    folder, kill_at = Path(sys.argv[2]), int(sys.argv[3])
    calls = [0]

    def counted(func):
        def wrapper(*args, **kwargs):
            if calls[0] == kill_at:
                os.kill(os.getpid(), signal.SIGKILL)
            calls[0] += 1
            return func(*args, **kwargs)
        return wrapper

    for name in ("rename", "link", "symlink", "chmod", "chown", "unlink", "rmdir"):
        setattr(atomic.os, name, counted(getattr(os, name)))
    atomic._exchange = counted(atomic._exchange)
    old = {"manifest.csv", "a.csv", "b.csv"}
    new = {"manifest.csv": "new manifest\\n", "a.csv": "new a\\n", "c.csv": "new c\\n"}
    with atomic.replace_directory(folder, replaced=old) as staging:
        for name, text in new.items():
            (staging / name).write_text(text)
    print("finished", calls[0])
""")


def test_a_kill_at_any_step_of_the_swap_leaves_the_old_or_the_new_set(tmp_path):
    """SIGKILL before each file-system call of the swap, one run per call."""
    script = tmp_path / "killer.py"
    script.write_text(_KILLER)
    outcomes = []
    for kill_at in range(100):
        base = tmp_path / f"run{kill_at}"
        base.mkdir()
        folder, outside = _make_old(base)
        completed = subprocess.run(
            [sys.executable, str(script), str(ATOMIC), str(folder), str(kill_at)],
            capture_output=True, text=True, timeout=60,
        )
        contents = _contents(folder, set(OLD) | set(NEW))
        assert contents in (OLD, NEW), (kill_at, contents)
        assert (folder / "notes.txt").read_text() == "mine"
        assert os.readlink(folder / "link.txt") == str(outside)
        # a directory outside the set is moved in just before the swap: a
        # kill in between leaves it in the hidden staging folder, not lost
        homes = [p for p in [folder, *base.glob(".db.skpih-*")]
                 if (p / "forces" / "f.csv").is_file()]
        assert len(homes) == 1, kill_at
        if completed.returncode == 0:
            assert completed.stdout.startswith("finished")
            assert contents == NEW and homes == [folder]
            assert sorted(p.name for p in base.iterdir()) == ["db", "outside.txt"]
            break
        assert completed.returncode == -signal.SIGKILL, completed.stderr
        outcomes.append(contents == NEW)
    else:
        pytest.fail("the replace never finished")
    assert False in outcomes and True in outcomes  # both sides were hit
