"""``save_trajectory_directory``: what it may write over, delete and follow.

A save writes over, or deletes, only files an earlier save wrote (those its
manifest lists), never follows a symbolic link, and replaces the old set as
a whole: killed or failing at any moment, the directory holds the complete
old set or the complete new set.
"""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import skpih.datasets._writers as writers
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


def _assert_loads_as(folder, X, y):
    back = load_trajectory_directory(folder)
    assert back.target.tolist() == list(y)
    for a, b in zip(back.data, check_trajectories(X)[0]):
        np.testing.assert_array_equal(a, b)


@pytest.fixture
def saved(tmp_path):
    """A directory holding an earlier save of three trajectories."""
    X = _poses(0, 3)
    save_trajectory_directory(tmp_path / "db", X, ["a", "b", "c"])
    return tmp_path / "db", X


# ---------------------------------------------------- writing over files
def test_a_users_file_at_a_target_name_is_never_overwritten(tmp_path):
    folder = tmp_path / "db"
    folder.mkdir()
    (folder / "correction_0000.csv").write_text("my own recording")
    for overwrite in (False, True):
        with pytest.raises(FileExistsError, match="correction_0000.csv' exists"):
            save_trajectory_directory(folder, _poses(1, 2), ["a", "b"], overwrite=overwrite)
    assert (folder / "correction_0000.csv").read_text() == "my own recording"
    assert sorted(p.name for p in folder.iterdir()) == ["correction_0000.csv"]


def test_a_file_the_old_manifest_does_not_list_is_not_overwritten(saved):
    folder, X = saved
    (folder / "manifest.csv").write_text("file,label,kind\ncorrection_0000.csv,a,correction\n")
    with pytest.raises(FileExistsError, match="correction_0001.csv' exists.*does not list it"):
        save_trajectory_directory(folder, _poses(2, 3), ["x", "y", "z"], overwrite=True)
    assert (folder / "correction_0001.csv").exists()


@pytest.mark.parametrize("overwrite", [False, True])
@pytest.mark.parametrize("dangling", [False, True])
def test_a_symlink_at_a_target_name_is_refused_never_followed(tmp_path, overwrite, dangling):
    folder = tmp_path / "db"
    folder.mkdir()
    outside = tmp_path / "outside.csv"
    if not dangling:
        outside.write_text("not yours")
    os.symlink(outside, folder / "correction_0001.csv")
    with pytest.raises(FileExistsError, match="correction_0001.csv' is a symbolic link"):
        save_trajectory_directory(folder, _poses(3, 2), ["a", "b"], overwrite=overwrite)
    if dangling:
        assert not outside.exists()
    else:
        assert outside.read_text() == "not yours"
    assert sorted(p.name for p in folder.iterdir()) == ["correction_0001.csv"]


def test_a_symlinked_manifest_is_refused(saved, tmp_path):
    folder, _ = saved
    target = tmp_path / "elsewhere.csv"
    target.write_text("file,label,kind\n")
    (folder / "manifest.csv").unlink()
    os.symlink(target, folder / "manifest.csv")
    with pytest.raises(FileExistsError, match="manifest.csv' is a symbolic link"):
        save_trajectory_directory(folder, _poses(4, 1), ["a"], overwrite=True)
    assert target.read_text() == "file,label,kind\n"


def test_a_directory_at_a_target_name_fails_before_anything_changes(saved):
    folder, X = saved
    (folder / "correction_0003.csv").mkdir()
    with pytest.raises(FileExistsError, match="correction_0003.csv' exists"):
        save_trajectory_directory(folder, _poses(5, 4), _labels(4, "n"), overwrite=True)
    _assert_loads_as(folder, X, ["a", "b", "c"])


# ------------------------------------------------------------- deleting
def test_only_files_the_old_manifest_lists_are_deleted(saved):
    folder, _ = saved
    (folder / "correction_0099.csv").write_text("t,x\n0,1\n")  # the pattern, unlisted
    (folder / "error_0007.npy").write_bytes(b"mine")
    (folder / "notes.txt").write_text("kept")
    (folder / "sub").mkdir()
    (folder / "sub" / "correction_0000.csv").write_text("kept too")
    new = _poses(6, 1)
    save_trajectory_directory(folder, new, ["z"], overwrite=True, format="npz")
    names = sorted(p.name for p in folder.iterdir())
    assert names == ["correction_0000.npz", "correction_0099.csv", "error_0007.npy",
                     "manifest.csv", "notes.txt", "sub"]
    assert (folder / "correction_0099.csv").read_text() == "t,x\n0,1\n"
    assert (folder / "sub" / "correction_0000.csv").read_text() == "kept too"
    back = load_trajectory_directory(folder, unlisted="ignore")
    assert back.target.tolist() == ["z"]


def test_an_unreadable_old_manifest_is_an_error_and_nothing_changes(saved):
    folder, _ = saved
    (folder / "manifest.csv").write_text("files,labels\nx,y\n")
    with pytest.raises(ValueError, match="existing manifest.*missing column.*'file'"):
        save_trajectory_directory(folder, _poses(7, 1), ["a"], overwrite=True)
    assert (folder / "manifest.csv").read_text() == "files,labels\nx,y\n"
    assert (folder / "correction_0002.csv").exists()


def test_overwrite_false_refuses_an_existing_manifest(saved):
    folder, X = saved
    with pytest.raises(FileExistsError, match="manifest.csv' exists; pass overwrite=True"):
        save_trajectory_directory(folder, _poses(8, 1), ["a"])
    _assert_loads_as(folder, X, ["a", "b", "c"])


# --------------------------------------------------------------- atomic
def test_an_error_part_way_leaves_the_complete_old_set(saved, monkeypatch):
    folder, X = saved
    written = []
    real = writers.write_trajectory

    def failing(target, t, pose, file_format):
        if len(written) == 2:
            raise OSError("disk full")
        written.append(target)
        real(target, t, pose, file_format)

    monkeypatch.setattr(writers, "write_trajectory", failing)
    with pytest.raises(OSError, match="disk full"):
        save_trajectory_directory(folder, _poses(9, 5), _labels(5, "n"), overwrite=True)
    _assert_loads_as(folder, X, ["a", "b", "c"])
    assert sorted(p.name for p in folder.parent.iterdir()) == ["db"]  # no staging left


_SAVER = textwrap.dedent("""
    import sys, time
    import numpy as np
    from scipy.spatial.transform import Rotation
    from skpih.datasets import save_trajectory_directory

    folder, seed, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    rng = np.random.default_rng(seed)
    X = [np.hstack([rng.normal(size=(5, 3)),
                    Rotation.random(5, random_state=rng).as_quat(scalar_first=True)])
         for _ in range(n)]
    y = [f"new{i % 7}" for i in range(n)]
    print("start", flush=True)
    start = time.perf_counter()
    save_trajectory_directory(folder, X, y, overwrite=True)
    print("done", time.perf_counter() - start, flush=True)
""")


def _run_saver(script, folder, seed, n, kill_after=None):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    child = subprocess.Popen([sys.executable, str(script), str(folder), str(seed), str(n)],
                             stdout=subprocess.PIPE, text=True, env=env)
    assert child.stdout.readline() == "start\n"
    if kill_after is None:
        line = child.stdout.readline()
        child.wait(timeout=300)
        return float(line.split()[1])
    time.sleep(kill_after)
    child.send_signal(signal.SIGKILL)
    child.communicate(timeout=60)
    return child.returncode


def test_sigkill_at_a_random_moment_leaves_the_old_or_the_new_set(tmp_path):
    """The issue's scenario: a 200-trajectory set replaced by a 1,500 one."""
    script = tmp_path / "saver.py"
    script.write_text(_SAVER)
    old_X, old_y = _poses(10, 200), _labels(200, "old")
    rng = np.random.default_rng(2024)  # the kill moments
    # one uninterrupted run gives the span of the moments to draw from
    calibration = tmp_path / "calibration"
    save_trajectory_directory(calibration, old_X, old_y)
    duration = _run_saver(script, calibration, 1, 1500)
    new_rng = np.random.default_rng(1)
    new_X = [np.hstack([new_rng.normal(size=(5, 3)),
                        Rotation.random(5, random_state=new_rng).as_quat(scalar_first=True)])
             for _ in range(1500)]
    new_y = [f"new{i % 7}" for i in range(1500)]
    _assert_loads_as(calibration, new_X, new_y)
    for trial in range(4):
        folder = tmp_path / f"db{trial}"
        save_trajectory_directory(folder, old_X, old_y)
        _run_saver(script, folder, 1, 1500, kill_after=rng.uniform(0, 1.2 * duration))
        back = load_trajectory_directory(folder)  # unlisted files would raise
        if len(back.data) == 200:
            _assert_loads_as(folder, old_X, old_y)
        else:
            _assert_loads_as(folder, new_X, new_y)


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


def test_a_path_that_is_a_file_is_refused(tmp_path):
    (tmp_path / "db").write_text("x")
    with pytest.raises(FileExistsError, match="exists and is not a directory"):
        save_trajectory_directory(tmp_path / "db", _poses(13, 1), ["a"])
