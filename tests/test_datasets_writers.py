"""``save_trajectory_directory``: where it writes, what it replaces, what a
kill leaves.

A save writes its files into a new folder ``save-<n>`` and replaces the one
manifest last (the commit point): killed or failing at any moment, the
directory loads as the complete old set or the complete new set, and what a
killed save left is ignored by the reader and deleted by the next save.
Without ``overwrite`` a save writes only into a directory that is missing,
empty or holds only such leftovers; with it, everything but the earlier
save is kept, never written over, deleted or followed.
"""

import inspect
import os
import signal
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import skpih.datasets._writers as writers
from test_files import kill_before_call, read_only_file_system, umask  # noqa: F401
from skpih._utils.validation import check_trajectories
from skpih.datasets import load_trajectory_directory, save_trajectory_directory

ROOT = Path(__file__).resolve().parents[1]


def _poses(seed, n_traj, n_samples=5):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n_traj):
        q = Rotation.random(n_samples, random_state=rng).as_quat(scalar_first=True)
        out.append(np.hstack([rng.normal(size=(n_samples, 3)), q]))
    return out


def _labels(n, prefix):
    return [f"{prefix}{i % 7}" for i in range(n)]


def _assert_loads_as(folder, X, y, back=None):
    if back is None:
        back = load_trajectory_directory(folder)  # unlisted files would raise
    assert back.target.tolist() == list(y)
    for a, b in zip(back.data, check_trajectories(X)[0]):
        np.testing.assert_array_equal(a, b)


def _tree(folder):
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*"))


def _only_the_save(n, number):
    """What a save of ``n`` corrections numbered ``number`` leaves, alone."""
    return sorted(["manifest.csv", f"save-{number}",
                   *(f"save-{number}/correction_{i:04d}.csv" for i in range(n))])


@pytest.fixture
def saved(tmp_path):
    """A directory holding an earlier save of three trajectories."""
    X = _poses(0, 3)
    save_trajectory_directory(tmp_path / "db", X, ["a", "b", "c"])
    return tmp_path / "db", X


# ------------------------------------------------ where a save may write
def test_a_folder_holding_other_entries_is_refused_unless_overwrite(tmp_path):
    folder = tmp_path / "db"
    (folder / "sub").mkdir(parents=True)
    (folder / "correction_0000.csv").write_text("my own recording")
    (folder / "sub" / "notes.txt").write_text("mine")
    before = _tree(folder)
    with pytest.raises(FileExistsError, match=r"path '.*db' holds 'correction_0000.csv', "
                                              r"'sub', which skpih does not write"):
        save_trajectory_directory(folder, _poses(1, 2), ["a", "b"])
    assert _tree(folder) == before
    save_trajectory_directory(folder, _poses(1, 2), ["a", "b"], overwrite=True)
    assert (folder / "correction_0000.csv").read_text() == "my own recording"
    assert (folder / "sub" / "notes.txt").read_text() == "mine"
    assert _tree(folder) == sorted(before + _only_the_save(2, 1))
    back = load_trajectory_directory(folder, unlisted="ignore")
    assert back.target.tolist() == ["a", "b"]


def test_an_earlier_save_is_replaced_only_with_overwrite(saved):
    folder, X = saved
    with pytest.raises(FileExistsError, match="manifest.csv' exists; pass overwrite=True"):
        save_trajectory_directory(folder, _poses(8, 1), ["z"])
    _assert_loads_as(folder, X, ["a", "b", "c"])
    new = _poses(8, 2)
    save_trajectory_directory(folder, new, ["y", "z"], overwrite=True)
    _assert_loads_as(folder, new, ["y", "z"])
    assert _tree(folder) == _only_the_save(2, 2)


def test_a_manifest_a_save_did_not_write_is_replaced_and_its_files_kept(tmp_path):
    folder = tmp_path / "db"
    folder.mkdir()
    (folder / "a.csv").write_text("t,x,y,z\n0.0,1.0,2.0,3.0\n")
    (folder / "manifest.csv").write_text("file,label,kind\na.csv,A,correction\n")
    new = _poses(2, 1)
    save_trajectory_directory(folder, new, ["z"], overwrite=True)
    assert (folder / "a.csv").read_text() == "t,x,y,z\n0.0,1.0,2.0,3.0\n"
    with pytest.raises(ValueError, match="does not list: 'a.csv'"):
        load_trajectory_directory(folder)  # the user's file is not a leftover
    assert load_trajectory_directory(folder, unlisted="ignore").target.tolist() == ["z"]


@pytest.mark.parametrize("kind", ["link", "dangling link", "directory"])
def test_a_manifest_that_is_not_a_regular_file_is_refused(saved, tmp_path, kind):
    folder, X = saved
    target = tmp_path / "elsewhere.csv"
    (folder / "manifest.csv").unlink()
    if kind == "directory":
        (folder / "manifest.csv").mkdir()
    else:
        if kind == "link":
            target.write_text("file,label,kind\n")
        os.symlink(target, folder / "manifest.csv")
    before = _tree(folder)
    with pytest.raises(FileExistsError, match="manifest.csv' is a symbolic link or not a "
                                              "regular file"):
        save_trajectory_directory(folder, _poses(4, 1), ["a"], overwrite=True)
    assert _tree(folder) == before
    assert kind != "link" or target.read_text() == "file,label,kind\n"


def test_links_are_never_followed_nor_deleted(tmp_path):
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "correction_0000.csv").write_text("not yours")
    folder = tmp_path / "db"
    folder.mkdir()
    os.symlink(outside, folder / "save-1")  # named as a save folder
    os.symlink(outside / "correction_0000.csv", folder / "correction_0000.csv")
    os.symlink(tmp_path / "nowhere", folder / "save-3")
    new = _poses(3, 2)
    save_trajectory_directory(folder, new, ["a", "b"], overwrite=True)
    save_trajectory_directory(folder, new, ["a", "b"], overwrite=True)
    assert sorted(p.name for p in folder.iterdir()) == [
        "correction_0000.csv", "manifest.csv", "save-1", "save-3", "save-5"]
    assert all((folder / name).is_symlink() for name in ("correction_0000.csv",
                                                         "save-1", "save-3"))
    assert _tree(outside) == ["correction_0000.csv"]
    assert (outside / "correction_0000.csv").read_text() == "not yours"
    back = load_trajectory_directory(folder, unlisted="ignore")
    assert back.frame["file"].tolist() == ["save-5/correction_0000.csv",
                                           "save-5/correction_0001.csv"]


def test_other_files_in_a_save_folder_are_kept(saved):
    folder, _ = saved
    (folder / "save-1" / "notes.txt").write_text("mine")
    save_trajectory_directory(folder, _poses(5, 1), ["z"], overwrite=True)
    assert _tree(folder / "save-1") == ["notes.txt"]


def test_leftovers_of_a_killed_save_need_no_overwrite_and_are_deleted(tmp_path):
    folder = tmp_path / "db"
    (folder / "save-3").mkdir(parents=True)
    for name in ("correction_0000.csv", "error_0000.npz", "manifest.csv"):
        (folder / "save-3" / name).write_text("cut short")
    (folder / ".probe.0123456789ab.skpih-tmp").write_text("")
    new = _poses(6, 2)
    save_trajectory_directory(folder, new, ["a", "b"])
    _assert_loads_as(folder, new, ["a", "b"])
    assert _tree(folder) == _only_the_save(2, 4)


def test_a_folder_that_refuses_new_files_is_refused_before_writing(
        tmp_path, read_only_file_system):
    folder = tmp_path / "db"
    folder.mkdir()
    read_only_file_system(folder)
    with pytest.raises(PermissionError, match="path '.*db' is not writable"):
        save_trajectory_directory(folder, _poses(7, 1), ["a"])
    assert _tree(folder) == []


def test_a_path_that_is_a_file_is_refused(tmp_path):
    (tmp_path / "db").write_text("x")
    with pytest.raises(FileExistsError, match="exists and is not a folder"):
        save_trajectory_directory(tmp_path / "db", _poses(13, 1), ["a"])
    assert (tmp_path / "db").read_text() == "x"


# ------------------------------------------------------------------ modes
@pytest.mark.parametrize("mask", [0o022, 0o027, 0o002])
def test_created_folders_and_files_get_the_modes_of_mkdir_and_open(tmp_path, umask, mask):
    umask(mask)
    folder = tmp_path / "shared" / "db"
    save_trajectory_directory(folder, _poses(14, 2), ["a", "b"], format="npz")
    for created in (folder.parent, folder, folder / "save-1"):
        assert stat.S_IMODE(os.stat(created).st_mode) == 0o777 & ~mask, created
    for created in (folder / "manifest.csv", *(folder / "save-1").iterdir()):
        assert stat.S_IMODE(os.stat(created).st_mode) == 0o666 & ~mask, created


def test_an_existing_directory_keeps_its_mode(saved, umask):
    folder, _ = saved
    os.chmod(folder, 0o700)
    umask(0o022)
    save_trajectory_directory(folder, _poses(15, 1), ["a"], overwrite=True)
    assert stat.S_IMODE(os.stat(folder).st_mode) == 0o700


# ---------------------------------------------------------- commit point
def test_an_error_part_way_leaves_the_complete_old_set(saved, monkeypatch):
    folder, X = saved
    written = []
    real = writers.write_trajectory

    def failing(target, t, pose, file_format):
        if len(written) == 2:
            raise OSError(28, "No space left on device")
        written.append(target)
        real(target, t, pose, file_format)

    monkeypatch.setattr(writers, "write_trajectory", failing)
    with pytest.raises(OSError, match="No space left"):
        save_trajectory_directory(folder, _poses(9, 5), _labels(5, "n"), overwrite=True)
    _assert_loads_as(folder, X, ["a", "b", "c"])
    assert _tree(folder) == _only_the_save(3, 1)


def test_a_failing_manifest_replace_leaves_the_complete_old_set(saved, monkeypatch):
    folder, X = saved

    def failing(source, target):
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(os, "replace", failing)
    with pytest.raises(OSError, match="Input/output error"):
        save_trajectory_directory(folder, _poses(10, 4), _labels(4, "n"), overwrite=True)
    monkeypatch.undo()
    _assert_loads_as(folder, X, ["a", "b", "c"])
    assert _tree(folder) == _only_the_save(3, 1)


def test_an_interrupt_after_the_commit_leaves_the_new_set(saved, monkeypatch):
    folder, _ = saved
    new = _poses(11, 2)

    def interrupted(path):
        raise KeyboardInterrupt

    monkeypatch.setattr(writers, "remove_save", interrupted)
    with pytest.raises(KeyboardInterrupt):
        save_trajectory_directory(folder, new, ["y", "z"], overwrite=True)
    monkeypatch.undo()
    _assert_loads_as(folder, new, ["y", "z"])  # the old files are leftovers
    assert "save-1/correction_0002.csv" in _tree(folder)
    save_trajectory_directory(folder, new, ["y", "z"], overwrite=True)
    assert _tree(folder) == _only_the_save(2, 3)


def _old_and_new():
    rng = np.random.default_rng(12)
    unit = np.tile([1.0, 0.0, 0.0, 0.0], (4, 1))
    old = [np.hstack([rng.normal(size=(4, 3)), unit]) for _ in range(3)]
    return old, [np.hstack([rng.normal(size=(4, 3)), unit]) for _ in range(3)]


def _two_sets():
    sets = []
    for seed, n in ((1, 80), (2, 120)):
        rng = np.random.default_rng(seed)
        sets.append(([np.hstack([rng.normal(size=(5, 3)),
                                 Rotation.random(5, random_state=rng).as_quat(
                                     scalar_first=True)]) for _ in range(n)],
                     [f"s{seed}_{i % 7}" for i in range(n)]))
    return sets


_SCRIPT_HEAD = textwrap.dedent("""
    import os, signal, sys
    from pathlib import Path

    import numpy as np
    from scipy.spatial.transform import Rotation
    from skpih.datasets import save_trajectory_directory
""") + "".join(inspect.getsource(f) for f in (_old_and_new, _two_sets, kill_before_call))

_STEPPER = _SCRIPT_HEAD + textwrap.dedent("""
    base, n_runs = Path(sys.argv[1]), int(sys.argv[2])
    old, new = _old_and_new()

    for kill_at in range(n_runs):
        folder = base / f"run{kill_at}"
        save_trajectory_directory(folder, old, ["o1", "o2", "o3"], format="npy")
        pid = os.fork()
        if pid == 0:  # killed just before its kill_at-th file-system call
            kill_before_call(kill_at, ("mkdir", "open", "fsync", "replace", "unlink",
                                       "rmdir"))
            save_trajectory_directory(folder, new[:2], ["n1", "n2"], overwrite=True,
                                      error_trajectories={"n1": new[2]})
            os._exit(0)
        _, status = os.waitpid(pid, 0)
        print(kill_at, os.waitstatus_to_exitcode(status), flush=True)
        if status == 0:
            break
""")


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the runs are forked")
def test_a_kill_at_each_step_of_an_overwrite_leaves_the_old_or_the_new_set(tmp_path):
    """One run per file-system call of the save, killed just before it."""
    script = tmp_path / "stepper.py"
    script.write_text(_STEPPER)
    env = dict(os.environ, PYTHONPATH=str(ROOT), OPENBLAS_NUM_THREADS="1")
    completed = subprocess.run([sys.executable, str(script), str(tmp_path), "200"],
                               capture_output=True, text=True, env=env, timeout=300)
    assert completed.returncode == 0, completed.stderr
    runs = [tuple(map(int, line.split())) for line in completed.stdout.splitlines()]
    assert runs[-1][1] == 0 and all(code == -signal.SIGKILL for _, code in runs[:-1])
    old, new = _old_and_new()
    outcomes = []
    for kill_at, _ in runs:
        folder = tmp_path / f"run{kill_at}"
        back = load_trajectory_directory(folder)
        if back.target.tolist() == ["o1", "o2", "o3"]:
            _assert_loads_as(folder, old, ["o1", "o2", "o3"])
            outcomes.append("old")
        else:
            _assert_loads_as(folder, new[:2], ["n1", "n2"])
            np.testing.assert_array_equal(back.error_trajectories["n1"], new[2])
            outcomes.append("new")
        save_trajectory_directory(folder, new[:1], ["z"], overwrite=True)
        assert [p for p in _tree(folder) if not p.startswith(("manifest", "save-"))] == []
        assert len([p for p in folder.iterdir() if p.is_dir()]) == 1, _tree(folder)
    assert outcomes[0] == "old" and outcomes[-1] == "new"
    switch = outcomes.index("new")
    assert outcomes == ["old"] * switch + ["new"] * (len(outcomes) - switch)
    assert switch > 5 and len(outcomes) - switch > 2  # killed before and after


_LOOPER = _SCRIPT_HEAD + textwrap.dedent("""
    import time

    base, moments = Path(sys.argv[1]), [float(m) for m in sys.argv[2:]]
    sets = _two_sets()
    for trial, moment in enumerate(moments):
        folder = base / f"db{trial}"
        save_trajectory_directory(folder, *sets[0])
        pid = os.fork()
        if pid == 0:
            while True:  # every moment is part of an overwrite
                for X, y in sets[::-1]:
                    save_trajectory_directory(folder, X, y, overwrite=True)
        time.sleep(moment)
        os.kill(pid, signal.SIGKILL)
        _, status = os.waitpid(pid, 0)
        print(trial, os.waitstatus_to_exitcode(status), flush=True)
""")


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the saving loops are forked")
def test_sigkill_at_staggered_moments_of_overwrites_leaves_the_old_or_the_new_set(
        tmp_path):
    """Saves of an 80- and a 120-trajectory set in a loop, killed at moments
    spread over several saves."""
    script = tmp_path / "looper.py"
    script.write_text(_LOOPER)
    moments = np.random.default_rng(2024).uniform(0.0, 1.0, 5).round(3)
    env = dict(os.environ, PYTHONPATH=str(ROOT), OPENBLAS_NUM_THREADS="1")
    completed = subprocess.run([sys.executable, str(script), str(tmp_path),
                                *map(str, moments)],
                               capture_output=True, text=True, env=env, timeout=300)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.split() == [str(x) for trial in range(len(moments))
                                        for x in (trial, -signal.SIGKILL)]
    sets = _two_sets()
    for trial in range(len(moments)):
        folder = tmp_path / f"db{trial}"
        back = load_trajectory_directory(folder)
        _assert_loads_as(folder, *sets[0 if len(back.data) == 80 else 1], back=back)


# ------------------------------------------------------- sampling rate
@pytest.mark.parametrize("rate", [1e-320, 5e-324])
def test_a_sampling_rate_giving_infinite_times_is_refused(tmp_path, rate):
    with pytest.raises(ValueError, match="sampling_rate=.* gives time stamps that are not finite"):
        save_trajectory_directory(tmp_path / "db", _poses(11, 1), ["a"], sampling_rate=rate)
    assert not (tmp_path / "db").exists()


def test_extreme_but_valid_sampling_rates_round_trip(tmp_path):
    for i, rate in enumerate([1e-300, 1e300]):
        save_trajectory_directory(tmp_path / f"db{i}", _poses(12, 2, 20), ["a", "b"],
                                  sampling_rate=rate)
        back = load_trajectory_directory(tmp_path / f"db{i}")
        np.testing.assert_array_equal(back.times[0], np.arange(20) / rate)
