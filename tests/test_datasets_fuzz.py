"""Fuzzing the trajectory directory reader with valid and corrupted data.

* Every valid save loads back exactly (``check_trajectories`` of the saved
  values), in every format and quaternion order, including manifests
  rewritten with a byte order mark, CRLF line ends or extra columns.
* Whatever corruption is applied to the manifest or a trajectory file, the
  reader raises only its documented exceptions (``ValueError``,
  ``FileNotFoundError``) with a message naming a file of the directory - or,
  when the corrupted directory is still valid, returns exactly what an
  independent reading of the documented format gives.
"""

import csv
import io
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from skpih._utils.validation import (
    MAX_ABS_VALUE,
    MIN_ABS_VALUE,
    check_trajectories,
    check_trajectory,
    to_user_order,
)
from skpih.datasets import load_trajectory_directory, save_trajectory_directory

# the documented grammar of a number cell, written independently of the reader
PLAIN = re.compile(r"[ \t]*[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?[ \t]*")
FUZZ = settings(max_examples=120, deadline=None,
                suppress_health_check=[HealthCheck.too_slow])

labels_st = st.text(st.characters(exclude_categories=("Cc", "Cs", "Zl", "Zp")),
                    min_size=1, max_size=6).map(str.strip).filter(bool)


@st.composite
def databases(draw):
    """Arguments of a valid save: poses, labels, kinds, format, order."""
    n = draw(st.integers(1, 4))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    scale = draw(st.sampled_from([10 * MIN_ABS_VALUE, 1e-9, 1.0, 1e6,
                                  MAX_ABS_VALUE / 10]))
    q_scale = draw(st.sampled_from([1e-6, 1.0, 1e300]))
    X = []
    for _ in range(n):
        m = int(rng.integers(1, 12))
        q = Rotation.random(m, random_state=rng).as_quat(scalar_first=True)
        q *= rng.choice([-q_scale, q_scale], (m, 1))
        X.append(np.hstack([rng.normal(size=(m, 3)) * scale, q]))
    labels = draw(st.lists(labels_st, min_size=n, max_size=n))
    kinds = ["correction"] + [draw(st.sampled_from(["correction", "error"]))
                              for _ in range(n - 1)]
    errors = [label for label, kind in zip(labels, kinds) if kind == "error"]
    if len(set(errors)) < len(errors) or labels[0] in errors:
        kinds = ["correction"] * n
    order = draw(st.sampled_from(["wxyz", "xyzw"]))
    X = [to_user_order(x, order) for x in X]
    return X, labels, kinds, draw(st.sampled_from(["csv", "npy", "npz"])), order


def _rewrite_manifest(root, bom, crlf, extra):
    rows = list(csv.reader(io.StringIO((root / "manifest.csv").read_text(encoding="utf-8"))))
    if extra:
        rows = [r + (["note"] if i == 0 else [f"n{i}"]) for i, r in enumerate(rows)]
    out = io.StringIO()
    csv.writer(out, lineterminator="\r\n" if crlf else "\n").writerows(rows)
    (root / "manifest.csv").write_bytes((b"\xef\xbb\xbf" if bom else b"")
                                        + out.getvalue().encode())


@FUZZ
@pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning")
@given(db=databases(), bom=st.booleans(), crlf=st.booleans(), extra=st.booleans())
def test_every_valid_save_loads_back_exactly(db, bom, crlf, extra):
    X, labels, kinds, file_format, order = db
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "db"
        save_trajectory_directory(root, X, labels, kind=kinds, format=file_format,
                                  quaternion_order=order)
        _rewrite_manifest(root, bom, crlf, extra)
        back = load_trajectory_directory(root, quaternion_order=order)
    expected, _ = check_trajectories(X, layout="pose", quaternion_order=order)
    corrections = [i for i, k in enumerate(kinds) if k == "correction"]
    assert back.target.tolist() == [labels[i] for i in corrections]
    for a, i in zip(back.data, corrections):
        np.testing.assert_array_equal(a, to_user_order(expected[i], order))
    for i, kind in enumerate(kinds):
        if kind == "error":
            np.testing.assert_array_equal(back.error_trajectories[labels[i]],
                                          to_user_order(expected[i], order))


# ---------------------------------------------------------------- oracle
def _oracle_csv(path):
    text = path.read_bytes().decode("utf-8")
    text = text[1:] if text.startswith("\ufeff") else text
    assert text.endswith(("\n", "\r"))
    rows = list(csv.reader(io.StringIO(text, newline="")))
    while rows and not rows[-1]:
        rows.pop()
    header = [h.strip() for h in rows[0]]
    assert len(set(header)) == len(header)
    idx = [header.index(c) for c in ("t", "x", "y", "z", "qw", "qx", "qy", "qz")]
    values = []
    for row in rows[1:]:
        assert len(row) == len(header)
        cells = [row[i] for i in idx]
        assert all(PLAIN.fullmatch(c) for c in cells)
        values.append([float(c) for c in cells])
    values = np.array(values)
    assert values.size and np.isfinite(values).all()
    return values[:, 1:]


def _oracle(root):
    """Corrections and labels by an independent reading of the format."""
    text = (root / "manifest.csv").read_bytes().decode("utf-8")
    text = text[1:] if text.startswith("\ufeff") else text
    rows = list(csv.reader(io.StringIO(text, newline="")))
    header = [h.strip() for h in rows[0]]
    data, labels = [], []
    for row in rows[1:]:
        if not row:
            continue
        entry = dict(zip(header, (c.strip() for c in row)))
        if entry["kind"] != "correction":
            continue
        path = root / entry["file"]
        if path.suffix == ".csv":
            pose = _oracle_csv(path)
        elif path.suffix == ".npy":
            pose = np.load(path, allow_pickle=False)[:, 1:]
        else:
            pose = np.load(path, allow_pickle=False)["pose"]
        data.append(check_trajectory(pose, layout="pose")[0])
        labels.append(entry["label"])
    return data, labels


# ----------------------------------------------------------- corruptions
def _byte_edit(data, rng, kind):
    if not data:
        return b"\x00"
    k = int(rng.integers(0, len(data)))
    if kind == "flip":
        return data[:k] + bytes([int(rng.integers(0, 256))]) + data[k + 1:]
    if kind == "insert":
        junk = rng.choice([b"_", b"x", b",", b"\n", b"\r", b'"', b"\xef\xbb\xbf", b"\x00",
                           b"nan", b"inf", b" ", b"\xff", b"..", b"e", b"-"])
        return data[:k] + junk + data[k:]
    if kind == "delete":
        return data[:k] + data[k + int(rng.integers(1, 8)):]
    if kind == "truncate":
        return data[:k]
    lines = data.split(b"\n")
    j = int(rng.integers(0, len(lines)))
    if kind == "duplicate_line":
        return b"\n".join(lines[:j + 1] + lines[j:])
    return b"\n".join(lines[:j] + lines[j + 1:])  # drop a line


EDITS = ["flip", "insert", "delete", "truncate", "duplicate_line", "drop_line"]


def _alias_entry(root, rng):
    """A second manifest row for an existing entry, spelled differently."""
    text = (root / "manifest.csv").read_text(encoding="utf-8")
    first = text.splitlines()[1].split(",")
    spelling = rng.choice([f"./{first[0]}", f"x/../{first[0]}", f".//{first[0]}"])
    (root / "x").mkdir(exist_ok=True)
    (root / "manifest.csv").write_text(text + f"{spelling},other,correction\n")


@FUZZ
@pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning")
@given(db=databases(), target=st.integers(0, 10), edit=st.sampled_from(EDITS + ["alias"]),
       seed=st.integers(0, 2**32 - 1), repeats=st.integers(1, 3))
def test_corrupted_directories_raise_documented_errors_or_load_exactly(db, target, edit,
                                                                       seed, repeats):
    X, labels, kinds, file_format, order = db
    rng = np.random.default_rng(seed)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "db"
        save_trajectory_directory(root, X, labels, kind=kinds, format=file_format)
        files = sorted(p.relative_to(root).as_posix() for p in root.rglob("*")
                       if p.is_file())
        name = files[target % len(files)]
        if edit == "alias":
            _alias_entry(root, rng)
            name = "manifest.csv"
        else:
            for _ in range(repeats):
                (root / name).write_bytes(_byte_edit((root / name).read_bytes(), rng, edit))
        try:
            back = load_trajectory_directory(root)
        except (ValueError, FileNotFoundError) as exc:
            message = str(exc)
            assert "manifest.csv" in message or any(f in message for f in files), message
            return
        data, oracle_labels = _oracle(root)  # still valid: compare
    assert edit != "alias"
    assert back.target.tolist() == oracle_labels
    assert len(back.data) == len(data)
    for a, b in zip(back.data, data):
        np.testing.assert_array_equal(a, b)
