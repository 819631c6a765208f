"""Readers and writers of trajectory directories, and from_dataframe.

Round trips are exact (bit for bit); every corrupted input gets an error that
names the file; no path outside the given directory is ever opened.
"""

import builtins
import io
import os
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from skpih._utils.validation import check_trajectories, to_user_order
from skpih.datasets import (
    from_dataframe,
    load_trajectory_directory,
    make_peg_in_hole,
    save_trajectory_directory,
)

# the readers and writers take values of any magnitude: positions beyond
# any workspace get a UnitWarning (specified in tests/test_strict_input.py)
pytestmark = pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning")

HEADER = "t,x,y,z,qw,qx,qy,qz\n"


def _poses(rng, n_traj=3, lengths=(5, 40)):
    out = []
    for _ in range(n_traj):
        n = int(rng.integers(*lengths))
        q = Rotation.random(n, random_state=rng).as_quat()[:, [3, 0, 1, 2]]
        q *= rng.uniform(0.5, 2.0, (n, 1)) * rng.choice([-1.0, 1.0], (n, 1))
        out.append(np.hstack([rng.normal(size=(n, 3)), q]))
    return out


def _write_csv(path, rows, header=HEADER):
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [",".join(map(repr, r)) for r in np.asarray(rows, dtype=float).tolist()]
    path.write_text(header + "".join(line + "\n" for line in lines))


def _traj_rows(n=4, t0=0.0):
    t = t0 + np.arange(n) / 100.0
    pose = np.tile([0.4, 0.0, 0.2, 0.0, 1.0, 0.0, 0.0], (n, 1))
    pose[:, 0] += np.arange(n) * 1e-3
    return np.column_stack([t, pose])


def _write_manifest(root, rows, header="file,label,kind\n"):
    (root / "manifest.csv").write_text(header + "".join(",".join(r) + "\n" for r in rows))


@pytest.fixture
def simple_dir(tmp_path):
    root = tmp_path / "db"
    _write_csv(root / "a.csv", _traj_rows(5))
    _write_csv(root / "b.csv", _traj_rows(3))
    _write_csv(root / "e.csv", _traj_rows(6))
    _write_manifest(root, [("a.csv", "A", "correction"), ("b.csv", "B", "correction"),
                           ("e.csv", "A", "error")])
    return root


# --------------------------------------------------------------- round trips
@pytest.mark.parametrize("file_format", ["csv", "npy", "npz"])
def test_simulator_data_round_trip_exactly(tmp_path, file_format):
    db = make_peg_in_hole(n_corrections=2, error_types=["x-10_y+10_rx0_ry0_rz0",
                                                        "x-10_y0_rx0_ry+10_rz0"],
                          random_state=0)
    save_trajectory_directory(tmp_path, db.data, db.target,
                              error_trajectories=db.error_trajectories, format=file_format)
    back = load_trajectory_directory(tmp_path)
    expected, _ = check_trajectories(db.data)
    assert len(back.data) == len(expected)
    for a, b in zip(back.data, expected):
        np.testing.assert_array_equal(a, b)
    for a, b in zip(back.data, db.data):  # the simulator's data are unit already
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(back.target, db.target)
    assert sorted(back.error_trajectories) == sorted(db.error_trajectories)
    for label, traj in db.error_trajectories.items():
        np.testing.assert_array_equal(back.error_trajectories[label],
                                      check_trajectories([traj])[0][0])
    for t, traj in zip(back.times, db.data):
        np.testing.assert_array_equal(t, np.arange(traj.shape[0]) / 100.0)
    assert back.frame["n_samples"].tolist() == [t.shape[0] for t in db.data]
    np.testing.assert_allclose(back.frame["duration_s"], db.frame["duration_s"])


def test_files_hold_the_given_values_bit_for_bit(tmp_path):
    X = _poses(np.random.default_rng(0), n_traj=2)
    save_trajectory_directory(tmp_path, X, ["a", "b"], sampling_rate=30.0)
    for i, x in enumerate(X):
        # an independent parser: Python's float() on every cell
        text = (tmp_path / "save-1" / f"correction_{i:04d}.csv").read_text().splitlines()
        assert text[0] == HEADER.strip()
        values = np.array([[float(c) for c in line.split(",")] for line in text[1:]])
        np.testing.assert_array_equal(values[:, 1:], x)
        np.testing.assert_array_equal(values[:, 0], np.arange(len(x)) / 30.0)


@settings(max_examples=30, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    file_format=st.sampled_from(["csv", "npy", "npz"]),
    order=st.sampled_from(["wxyz", "xyzw"]),
    scale=st.sampled_from([1e-9, 1.0, 1e6]),
    labels=st.lists(st.text(st.characters(exclude_categories=("Cc", "Cs")), min_size=1,
                            max_size=8).map(str.strip).filter(bool),
                    min_size=1, max_size=4),
)
def test_round_trip_is_exact_for_any_values_labels_and_order(seed, file_format, order,
                                                              scale, labels):
    rng = np.random.default_rng(seed)
    X = _poses(rng, n_traj=len(labels), lengths=(1, 30))
    for x in X:
        x[:, :3] *= scale
    X = [to_user_order(x, order) for x in X]
    with tempfile.TemporaryDirectory() as tmp:
        save_trajectory_directory(tmp, X, labels, format=file_format, quaternion_order=order)
        back = load_trajectory_directory(tmp, quaternion_order=order)
    expected, _ = check_trajectories(X, layout="pose", quaternion_order=order)
    for a, b in zip(back.data, expected):
        np.testing.assert_array_equal(a, to_user_order(b, order))
    assert back.target.tolist() == labels


def test_padded_3d_input_and_kind_list(tmp_path):
    X = _poses(np.random.default_rng(1), n_traj=3)
    padded = np.full((3, max(len(x) for x in X), 7), np.nan)
    for i, x in enumerate(X):
        padded[i, : len(x)] = x
    save_trajectory_directory(tmp_path, padded, ["a", "b", "c"],
                              kind=["correction", "error", "correction"])
    back = load_trajectory_directory(tmp_path)
    assert back.target.tolist() == ["a", "c"]
    assert list(back.error_trajectories) == ["b"]
    np.testing.assert_array_equal(back.error_trajectories["b"], check_trajectories(X, layout="pose")[0][1])


def test_save_refuses_to_overwrite_unless_asked_and_cleans_its_old_files(tmp_path):
    X = _poses(np.random.default_rng(2), n_traj=3)
    save_trajectory_directory(tmp_path, X, ["a", "b", "c"])
    with pytest.raises(FileExistsError, match="overwrite=True"):
        save_trajectory_directory(tmp_path, X[:1], ["a"])
    (tmp_path / "notes.txt").write_text("kept")
    save_trajectory_directory(tmp_path, X[:1], ["z"], overwrite=True, format="npz")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["manifest.csv", "notes.txt",
                                                          "save-2"]
    back = load_trajectory_directory(tmp_path)
    assert back.target.tolist() == ["z"]
    assert back.frame["file"].tolist() == ["save-2/correction_0000.npz"]


# ------------------------------------------------------------ reader options
def test_column_map_extra_columns_order_and_spaces_in_the_header(tmp_path):
    rows = _traj_rows(4)
    perm = [7, 0, 4, 1, 2, 3, 5, 6]
    names = ["rot_z", "time", "rot_w", "px", "py", "pz", "rot_x", "rot_y"]
    header = ", ".join(names + ["force"]) + "\n"
    body = np.column_stack([rows[:, perm], np.arange(4.0)])
    _write_csv(tmp_path / "a.csv", body, header=header)
    _write_manifest(tmp_path, [("a.csv", "A", "correction")])
    columns = {"t": "time", "x": "px", "y": "py", "z": "pz",
               "qw": "rot_w", "qx": "rot_x", "qy": "rot_y", "qz": "rot_z"}
    back = load_trajectory_directory(tmp_path, columns=columns)
    np.testing.assert_array_equal(back.data[0], rows[:, 1:])
    np.testing.assert_array_equal(back.times[0], rows[:, 0])


def test_npy_without_time_and_subdirectories(tmp_path):
    rows = _traj_rows(4)
    (tmp_path / "sub").mkdir()
    np.save(tmp_path / "sub" / "a.npy", rows[:, 1:])
    np.save(tmp_path / "b.npy", rows)
    _write_manifest(tmp_path, [("sub/a.npy", "A", "correction"), ("b.npy", "B", "correction")])
    back = load_trajectory_directory(tmp_path)
    assert back.times[0] is None and np.isnan(back.frame["duration_s"][0])
    np.testing.assert_array_equal(back.times[1], rows[:, 0])
    np.testing.assert_array_equal(back.data[0], back.data[1])


def test_quaternions_are_normalised_by_the_one_converter(tmp_path):
    rows = _traj_rows(3)
    rows[:, 4:] = [[0.0, 2.0, 0.0, 0.0], [0.0, -2.0, 0.0, 0.0], [0.0, 0.0, 3.0, 0.0]]
    _write_csv(tmp_path / "a.csv", rows)
    _write_manifest(tmp_path, [("a.csv", "A", "correction")])
    back = load_trajectory_directory(tmp_path)
    np.testing.assert_array_equal(back.data[0], check_trajectories([rows[:, 1:]], layout="pose")[0][0])
    xyzw = load_trajectory_directory(tmp_path, quaternion_order="xyzw")
    np.testing.assert_array_equal(xyzw.data[0][:, 3:], back.data[0][:, [4, 5, 6, 3]])


def test_symlink_inside_the_directory_is_accepted(simple_dir):
    os.symlink(simple_dir / "a.csv", simple_dir / "link.csv")
    _write_manifest(simple_dir, [("link.csv", "A", "correction"), ("b.csv", "B", "correction")])
    back = load_trajectory_directory(simple_dir, unlisted="ignore")
    assert back.target.tolist() == ["A", "B"]


def test_unlisted_files_raise_warn_or_are_ignored(simple_dir):
    _write_manifest(simple_dir, [("a.csv", "A", "correction"), ("b.csv", "B", "correction")])
    with pytest.raises(ValueError, match="does not list: 'e.csv'"):
        load_trajectory_directory(simple_dir)
    with pytest.warns(UserWarning, match="'e.csv'"):
        load_trajectory_directory(simple_dir, unlisted="warn")
    assert len(load_trajectory_directory(simple_dir, unlisted="ignore").data) == 2


# ---------------------------------------------------------- error catalogue
def _corrupt(root, name, text):
    (root / name).write_text(text)


@pytest.mark.parametrize(
    "setup, error, match",
    [
        (lambda r: (r / "manifest.csv").unlink(), FileNotFoundError, "manifest.csv.*does not exist"),
        (lambda r: _corrupt(r, "manifest.csv", ""), ValueError, "manifest.csv.*empty"),
        (lambda r: _corrupt(r, "manifest.csv", "file,label\na.csv,A\n"), ValueError,
         "manifest.csv.*missing column.*'kind'"),
        (lambda r: _corrupt(r, "manifest.csv", "file,label,kind\n"), ValueError,
         "lists no trajectory"),
        (lambda r: _write_manifest(r, [("a.csv", "A", "fix")]), ValueError,
         "line 2 \\('a.csv'\\) has kind 'fix'"),
        (lambda r: _write_manifest(r, [("a.csv", "A", "correction"), ("a.csv", "B", "correction")]),
         ValueError, "'a.csv' is listed twice"),
        (lambda r: _write_manifest(r, [("a.csv", "", "correction")]), ValueError, "empty 'label'"),
        (lambda r: _write_manifest(r, [("gone.csv", "A", "correction")]), FileNotFoundError,
         "'gone.csv' does not exist"),
        (lambda r: (_write_manifest(r, [("e.csv", "A", "error")]), (r / "a.csv").unlink(),
                    (r / "b.csv").unlink()), ValueError, "no correction trajectory"),
        (lambda r: (_corrupt(r, "a.txt", "x\n"),
                    _write_manifest(r, [("a.txt", "A", "correction")])), ValueError,
         "'a.txt' has extension '.txt'"),
        (lambda r: (_write_csv(r / "e2.csv", _traj_rows(3)),
                    _write_manifest(r, [("a.csv", "A", "correction"), ("e.csv", "A", "error"),
                                        ("e2.csv", "A", "error"), ("b.csv", "B", "correction")])),
         ValueError, "'A' has two error trajectories \\('e.csv' and 'e2.csv'\\)"),
        (lambda r: _corrupt(r, "a.csv", ""), ValueError, "'a.csv'.*empty"),
        (lambda r: _corrupt(r, "a.csv", HEADER), ValueError, "'a.csv'.*header but no samples"),
        (lambda r: _write_csv(r / "a.csv", _traj_rows(3)[:, :7], header="t,x,y,z,qw,qx,qy\n"),
         ValueError, "'a.csv'.*missing column.*'qz'"),
        (lambda r: _corrupt(r, "a.csv", HEADER + "0,1,2,3,1,0,0,0\n0.01,1,2,abc,1,0,0,0\n"),
         ValueError, "'a.csv' in .*: line 3, column 'z': cannot parse 'abc'"),
        (lambda r: _corrupt(r, "a.csv", HEADER + "0,1,2,3,1,0,0,0\n0.01,1,2,nan,1,0,0,0\n"),
         ValueError, "'a.csv' in .*: line 3, column 'z': value 'nan' is not finite"),
        (lambda r: _corrupt(r, "a.csv", HEADER + "0,1,2,3,1,0,0,0\n0.01,1,2,3,1,0\n"),
         ValueError, "'a.csv'.*line 3 has 6 fields but the header has 8"),
        (lambda r: _corrupt(r, "a.csv", HEADER + "0,1,2,3,1,0,0,0\n\n0.01,1,2,3,1,0,0,0\n"),
         ValueError, "'a.csv'.*line 3 is empty"),
        (lambda r: _corrupt(r, "a.csv", HEADER + "0,1,2,3,1,0,0,0\n0.01,1,2,3,1,0,0,0"),
         ValueError, "'a.csv'.*no line end \\(truncated"),
        (lambda r: _corrupt(r, "a.csv", HEADER + "0.02,1,2,3,1,0,0,0\n0.01,1,2,3,1,0,0,0\n"),
         ValueError, "'a.csv'.*time goes backwards at line 3"),
        (lambda r: _corrupt(r, "a.csv", HEADER + "0,1,2,3,1,0,0,0\n0,1,2,3,1,0,0,0\n"),
         ValueError, "'a.csv'.*duplicate time stamp at line 3"),
        (lambda r: _corrupt(r, "a.csv", HEADER + "0,1,2,3,1,0,0,0\n0.01,1,2,3,0,0,0,0\n"),
         ValueError, "'a.csv'.*zero-norm quaternion at sample 1"),
        (lambda r: _corrupt(r, "a.csv", "t,t,x,y,z,qw,qx,qy,qz\n"), ValueError,
         "'a.csv'.*names column 't' twice"),
        (lambda r: (r / "a.csv").write_bytes(b"\xff\xfe\x00garbage\n"), ValueError,
         "'a.csv'.*not a UTF-8"),
    ],
)
def test_each_problem_gets_an_error_naming_the_file(simple_dir, setup, error, match):
    setup(simple_dir)
    with pytest.raises(error, match=match):
        load_trajectory_directory(simple_dir)


def _use_array_file(root, name, writer):
    writer(root / name)
    _write_manifest(root, [(name, "A", "correction")])
    for stale in ("a.csv", "b.csv", "e.csv"):
        (root / stale).unlink()


@pytest.mark.parametrize(
    "name, writer, match",
    [
        ("p.npy", lambda p: np.save(p, np.array([{"a": 1}], dtype=object), allow_pickle=True),
         "'p.npy'.*cannot read"),
        ("p.npy", lambda p: np.save(p, np.zeros((4, 5))), "'p.npy'.*shape \\(n, 8\\)"),
        ("p.npy", lambda p: np.save(p, np.zeros((0, 8))), "'p.npy'.*n >= 1"),
        ("p.npy", lambda p: np.save(p, np.array([["a"] * 8])), "'p.npy'.*numeric array"),
        ("p.npy", lambda p: (np.save(p, _traj_rows(50)),
                             p.write_bytes(p.read_bytes()[:300])), "'p.npy'.*cannot read"),
        ("p.npy", lambda p: np.savez(p.with_suffix(".tmp.npz"), t=np.zeros(1))
         or os.replace(p.with_suffix(".tmp.npz"), p), "'p.npy'.*npz archive"),
        ("p.npz", lambda p: np.savez(p, t=np.arange(3.0)), "'p.npz'.*missing array.*'pose'"),
        ("p.npz", lambda p: np.savez(p, t=np.arange(4.0), pose=_traj_rows(3)[:, 1:]),
         "'p.npz'.*array 't' must have shape \\(3,\\)"),
        ("p.npz", lambda p: np.savez(p, t=np.arange(3.0), pose=np.zeros((3, 6))),
         "'p.npz'.*'pose' must have shape \\(n, 7\\)"),
        ("p.npz", lambda p: (np.savez(p, t=np.arange(30.0), pose=_traj_rows(30)[:, 1:]),
                             p.write_bytes(p.read_bytes()[:-40])), "'p.npz'.*cannot read"),
        ("p.npz", lambda p: np.save(p.with_suffix(".npy"), _traj_rows(3))
         or os.replace(p.with_suffix(".npy"), p), "'p.npz'.*single array"),
        ("p.npz", lambda p: np.savez(p, t=np.array([0.0, 0.0]), pose=_traj_rows(2)[:, 1:]),
         "'p.npz'.*duplicate time stamp at sample 1"),
        ("p.npz", lambda p: np.savez(p, t=np.array([0.0, np.inf]), pose=_traj_rows(2)[:, 1:]),
         "'p.npz'.*NaN or inf"),
    ],
)
def test_array_files_errors_name_the_file(simple_dir, name, writer, match):
    _use_array_file(simple_dir, name, writer)
    with pytest.raises(ValueError, match=match):
        load_trajectory_directory(simple_dir)


def test_pickled_npy_is_never_unpickled(simple_dir, monkeypatch):
    import pickle

    _use_array_file(simple_dir, "p.npy",
                    lambda p: np.save(p, np.array([{"a": 1}], dtype=object), allow_pickle=True))
    calls = []
    monkeypatch.setattr(pickle, "load", lambda *a, **k: calls.append(a))
    with pytest.raises(ValueError, match="'p.npy'"):
        load_trajectory_directory(simple_dir)
    assert calls == []


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"path": 3}, TypeError, "path must be a str or path-like"),
        ({"path": "/nonexistent/dir/x"}, FileNotFoundError, "not an existing directory"),
        ({"columns": ["t"]}, TypeError, "columns must be None or a dict"),
        ({"columns": {"time": "t"}}, ValueError, "unknown canonical name"),
        ({"columns": {"t": 0}}, TypeError, "columns must map to column names"),
        ({"quaternion_order": "zyx"}, ValueError, "quaternion_order must be one of"),
        ({"unlisted": "skip"}, ValueError, "unlisted must be one of"),
        ({"position_unit": "km"}, ValueError, "position_unit must be one of"),
        ({"position_unit": None}, ValueError, "position_unit must be one of"),
        ({"position_unit": 1000}, ValueError, "position_unit must be one of"),
    ],
)
def test_bad_reader_arguments_are_named(simple_dir, kwargs, error, match):
    kwargs = {"path": simple_dir, **kwargs}
    with pytest.raises(error, match=match):
        load_trajectory_directory(**kwargs)


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"X": "abc"}, TypeError, "X must be a list"),
        ({"X": [np.zeros((3, 5))]}, ValueError,
         "X has 5 channels: the directory format holds poses"),
        ({"X": [np.zeros((3, 3))], "error_trajectories": {"a": np.zeros((3, 7))}},
         ValueError, "error_trajectories have 7 channels, X has 3"),
        ({"y": ["a", "b"]}, ValueError, "y has 2 labels but X has 1"),
        ({"y": "a"}, TypeError, "y must be a sequence of labels"),
        ({"y": [" a"]}, ValueError, "surrounding whitespace"),
        ({"y": ["a\rb"]}, ValueError, "control characters"),
        ({"kind": "fix"}, ValueError, "kind\\[0\\] = 'fix'"),
        ({"kind": ["error", "error"]}, ValueError, "kind has 2 entries"),
        ({"format": "xlsx"}, ValueError, "format must be one of"),
        ({"sampling_rate": 0}, ValueError, "sampling_rate must be finite and > 0"),
        ({"sampling_rate": "100"}, TypeError, "sampling_rate must be a real number"),
        ({"error_trajectories": [np.zeros((3, 7))]}, TypeError, "error_trajectories must be"),
        ({"error_trajectories": {"a": np.zeros((3, 7))}}, ValueError, "zero-norm quaternion"),
        ({"kind": "error", "error_trajectories": {"a": np.tile([0, 0, 0, 1.0, 0, 0, 0], (2, 1))}},
         ValueError, "two error trajectories"),
        ({"path": 3.5}, TypeError, "path must be a str or path-like"),
    ],
)
def test_bad_writer_arguments_are_named(tmp_path, kwargs, error, match):
    kwargs = {"path": tmp_path, "X": [np.tile([0, 0, 0, 1.0, 0, 0, 0], (3, 1))], "y": ["a"],
              **kwargs}
    with pytest.raises(error, match=match):
        save_trajectory_directory(**kwargs)


# ------------------------------------------------------------------ security
class _OpenSpy:
    """Records every path opened by open/io.open/numpy.load."""

    def __init__(self, monkeypatch):
        self.paths = []
        for owner, attr in ((builtins, "open"), (io, "open"), (np, "load")):
            original = getattr(owner, attr)
            monkeypatch.setattr(owner, attr, self._wrap(original))

    def _wrap(self, original):
        def spy(file, *args, **kwargs):
            if isinstance(file, (str, os.PathLike)):
                self.paths.append(Path(file).resolve())
            return original(file, *args, **kwargs)

        return spy


@pytest.fixture
def outside(tmp_path):
    """A valid trajectory file outside the data directory (simple_dir is tmp_path/db)."""
    path = tmp_path / "outside.csv"
    _write_csv(path, _traj_rows(4))
    np.save(tmp_path / "outside.npy", _traj_rows(4))
    return path


@pytest.mark.parametrize("entry", ["../outside.csv", "OUTSIDE_ABS", "sub/../../outside.csv",
                                   "../outside.npy", "link.csv", "linkdir/outside.csv"])
def test_entries_outside_the_directory_are_refused_before_any_read(simple_dir, outside,
                                                                  monkeypatch, entry):
    os.symlink(outside, simple_dir / "link.csv")
    os.symlink(outside.parent, simple_dir / "linkdir")
    if entry == "OUTSIDE_ABS":
        entry = str(outside)
    # a valid entry first: it must not be read either
    _write_manifest(simple_dir, [("a.csv", "A", "correction"), (entry, "X", "correction")])
    spy = _OpenSpy(monkeypatch)
    with pytest.raises(ValueError, match="resolves outside the directory") as info:
        load_trajectory_directory(simple_dir, unlisted="ignore")
    assert repr(entry) in str(info.value)
    assert spy.paths == [(simple_dir / "manifest.csv").resolve()]


def test_manifest_symlinked_outside_is_refused(tmp_path, outside):
    root = tmp_path / "db"
    root.mkdir()
    _write_manifest(tmp_path, [("outside.csv", "A", "correction")])
    os.symlink(tmp_path / "manifest.csv", root / "manifest.csv")
    with pytest.raises(ValueError, match="'manifest.csv' resolves outside"):
        load_trajectory_directory(root)


def test_a_normal_load_opens_only_files_inside(simple_dir, outside, monkeypatch):
    spy = _OpenSpy(monkeypatch)
    load_trajectory_directory(simple_dir)
    inside = simple_dir.resolve()
    assert spy.paths and all(p.is_relative_to(inside) for p in spy.paths)
    assert outside.resolve() not in spy.paths


# ---------------------------------------------------------------- fuzz test
def _valid_dir(root):
    rng = np.random.default_rng(0)
    X = _poses(rng, n_traj=3, lengths=(8, 12))
    save_trajectory_directory(root / "c", X[:2], ["a", "b"], format="csv")
    save_trajectory_directory(root / "n", X[2:], ["c"], format="npz")
    rows = [("c/save-1/correction_0000.csv", "a", "correction"),
            ("c/save-1/correction_0001.csv", "b", "correction"),
            ("n/save-1/correction_0000.npz", "c", "correction")]
    (root / "c" / "manifest.csv").unlink()
    (root / "n" / "manifest.csv").unlink()
    _write_manifest(root, rows)
    return [r[0] for r in rows]


def _truncate(path, fraction):
    data = path.read_bytes()
    cut = int(fraction * (len(data) - 1))
    while path.suffix == ".csv" and cut > 0 and data[cut - 1:cut] in (b"\n", b"\r"):
        cut -= 1  # a cut right after a line end leaves a valid, shorter CSV
    path.write_bytes(data[:cut])


def _replace_cell(path, index, garbage):
    lines = path.read_text().splitlines()
    r = 1 + index % (len(lines) - 1)
    cells = lines[r].split(",")
    cells[index % len(cells)] = garbage
    lines[r] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")


def _rename_header(path, index, garbage):
    lines = path.read_text().splitlines()
    cells = lines[0].split(",")
    cells[index % len(cells)] = "col_" + garbage
    lines[0] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")


def _swap_lines(path, index, garbage):
    lines = path.read_text().splitlines()
    r = 1 + index % (len(lines) - 2)
    lines[r], lines[r + 1] = lines[r + 1], lines[r]
    path.write_text("\n".join(lines) + "\n")


def _duplicate_line(path, index, garbage):
    lines = path.read_text().splitlines()
    r = 1 + index % (len(lines) - 1)
    lines.insert(r, lines[r])
    path.write_text("\n".join(lines) + "\n")


def _extra_field(path, index, garbage):
    lines = path.read_text().splitlines()
    r = 1 + index % (len(lines) - 1)
    lines[r] += ",0"
    path.write_text("\n".join(lines) + "\n")


def test_the_fuzz_base_directory_is_valid(tmp_path):
    files = _valid_dir(tmp_path / "db")
    back = load_trajectory_directory(tmp_path / "db")
    assert back.frame["file"].tolist() == files


CSV_CORRUPTIONS = [_replace_cell, _rename_header, _swap_lines, _duplicate_line, _extra_field]
GARBAGE = st.sampled_from(["abc", "", "1..2", "--1", "0x", "inf", "nan", "1e", "é", "\"q\""])


@settings(max_examples=60, deadline=None)
@given(
    target=st.integers(0, 2),
    kind=st.sampled_from(["truncate", "csv", "drop_row", "escape", "kind"]),
    fraction=st.floats(0.0, 0.999),
    index=st.integers(0, 10_000),
    garbage=GARBAGE,
)
def test_fuzz_corrupted_directories_get_errors_naming_the_file(target, kind, fraction,
                                                                index, garbage):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "db"
        files = _valid_dir(root)
        name = files[target]
        path = root / name
        if kind == "csv" and path.suffix != ".csv":
            kind = "truncate"
        if kind == "truncate":
            _truncate(path, fraction)
        elif kind == "csv":
            CSV_CORRUPTIONS[index % len(CSV_CORRUPTIONS)](path, index, garbage)
        elif kind == "drop_row":
            lines = (root / "manifest.csv").read_text().splitlines()
            del lines[1 + target]
            (root / "manifest.csv").write_text("\n".join(lines) + "\n")
        elif kind == "escape":
            _write_csv(Path(tmp) / "x.csv", _traj_rows(3))
            text = (root / "manifest.csv").read_text().replace(name, "../x.csv")
            (root / "manifest.csv").write_text(text)
            name = "../x.csv"
        else:  # a wrong kind in this file's manifest row
            lines = (root / "manifest.csv").read_text().splitlines()
            cells = lines[1 + target].split(",")
            cells[2] = "x" if garbage.strip('" ') in ("", "error", "correction") else garbage
            lines[1 + target] = ",".join(cells)
            (root / "manifest.csv").write_text("\n".join(lines) + "\n")
        with pytest.raises((ValueError, FileNotFoundError)) as info:
            load_trajectory_directory(root)
        assert Path(name).name in str(info.value)


# ------------------------------------------------------------ from_dataframe
def _long_frame(rng):
    X = _poses(rng, n_traj=3, lengths=(3, 9))
    parts = []
    for i, x in enumerate(X):
        part = pd.DataFrame(x, columns=["x", "y", "z", "qw", "qx", "qy", "qz"])
        part.insert(0, "t", np.arange(len(x)) * 0.01)
        part.insert(0, "label", f"L{i % 2}")
        part.insert(0, "id", 10 - i)
        parts.append(part)
    return X, pd.concat(parts, ignore_index=True)


def test_from_dataframe_orders_by_time_and_keeps_first_appearance_order():
    rng = np.random.default_rng(3)
    X, df = _long_frame(rng)
    shuffled = df.sample(frac=1.0, random_state=0)
    first_ids = list(dict.fromkeys(shuffled["id"]))
    Xb, yb = from_dataframe(shuffled)
    expected, _ = check_trajectories(X, layout="pose")
    by_id = {10 - i: (e, f"L{i % 2}") for i, e in enumerate(expected)}
    for traj, label, key in zip(Xb, yb, first_ids):
        np.testing.assert_array_equal(traj, by_id[key][0])
        assert label == by_id[key][1]


def test_from_dataframe_position_only_and_custom_names():
    df = pd.DataFrame({"run": ["r1"] * 3 + ["r2"] * 2, "cls": ["a"] * 3 + ["b"] * 2,
                       "time": [2.0, 0.0, 1.0, 5.0, 4.0],
                       "px": [2.0, 0.0, 1.0, 9.0, 8.0], "py": 0.0, "pz": 1.0})
    X, y = from_dataframe(df, id_col="run", label_col="cls", time_col="time",
                          position_cols=("px", "py", "pz"), quaternion_cols=None)
    assert [x.shape for x in X] == [(3, 3), (2, 3)]
    np.testing.assert_array_equal(X[0][:, 0], [0.0, 1.0, 2.0])
    assert y.tolist() == ["a", "b"]
    X2, _ = from_dataframe(df, id_col="run", label_col="cls", time_col=None,
                           position_cols=("px",), quaternion_cols=None)
    np.testing.assert_array_equal(X2[0][:, 0], [2.0, 0.0, 1.0])


@pytest.mark.parametrize(
    "change, kwargs, error, match",
    [
        (lambda d: d.assign(label=np.where(d.index == 0, "other", d["label"])), {}, ValueError,
         "trajectory id=10 has several labels"),
        (lambda d: d.assign(t=d["t"].where(d.index != 1, 0.0)), {}, ValueError,
         "trajectory id=10 has the time stamp 0.0 twice"),
        (lambda d: d.drop(columns="qz"), {}, ValueError, "df has no column\\(s\\) \\['qz'\\]"),
        (lambda d: d.assign(x=d["x"].astype(str)), {}, ValueError, "df column 'x' must be numeric"),
        (lambda d: d.assign(x=d["x"].where(d.index != 2)), {}, ValueError,
         "trajectory id=10: column 'x' has a missing or non-finite value at row 2"),
        (lambda d: d.assign(label=d["label"].where(d.index != 0)), {}, ValueError,
         "column 'label' has a missing value at row 0"),
        (lambda d: d.iloc[:0], {}, ValueError, "df is empty"),
        (lambda d: d, {"quaternion_cols": ("qw", "qx", "qy")}, ValueError,
         "a pose needs 3 position_cols and 4 quaternion_cols"),
        (lambda d: d, {"position_cols": "x"}, TypeError, "position_cols must be a sequence"),
        (lambda d: d.values, {}, TypeError, "df must be a pandas DataFrame"),
        (lambda d: d.assign(qw=0.0, qx=0.0, qy=0.0, qz=0.0), {}, ValueError,
         "trajectory id=10 has a zero-norm quaternion"),
        (lambda d: d, {"position_unit": "inch"}, ValueError, "position_unit must be one of"),
    ],
)
def test_from_dataframe_errors(change, kwargs, error, match):
    _, df = _long_frame(np.random.default_rng(4))
    with pytest.raises(error, match=match):
        from_dataframe(change(df), **kwargs)
