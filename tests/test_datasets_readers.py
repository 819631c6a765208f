"""``load_trajectory_directory``: strict numbers, one file per entry, memory.

Number cells are plain decimal numbers (``[+-]digits[.digits][e[+-]digits]``,
spaces around allowed); everything else is an error naming the file, the
line and the column. No file loads twice, whatever the spelling of its
entries. A UTF-8 byte order mark is accepted. Loading a large CSV file adds
little more memory than the returned arrays.
"""

import io
import os
import re
import tracemalloc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skpih.datasets import _parsing, load_trajectory_directory

# the readers and writers take values of any magnitude: positions beyond
# any workspace get a UnitWarning (specified in tests/test_strict_input.py)
pytestmark = pytest.mark.filterwarnings("ignore::skpih.exceptions.UnitWarning")

HEADER = "t,x,y,z,qw,qx,qy,qz"
ROWS = [[0.0, 0.4, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0],
        [0.01, 0.41, -1e-3, 0.2, 0.0, 1.0, 0.0, 0.0],
        [0.02, 0.42, 0.0, 2.5e-1, 0.0, 0.0, 1.0, 0.0]]


def _csv_text(rows=ROWS, header=HEADER, end="\n"):
    return end.join([header] + [",".join(map(repr, r)) for r in rows]) + end


def _directory(root, files, manifest=None):
    root.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        data = text if isinstance(text, bytes) else text.encode()
        (root / name).write_bytes(data)
    if manifest is None:
        manifest = "file,label,kind\n" + "".join(f"{n},A,correction\n" for n in files)
    (root / "manifest.csv").write_bytes(manifest if isinstance(manifest, bytes)
                                        else manifest.encode())
    return root


def _with_cell(value, row=1, column=3):
    rows = [[repr(v) for v in r] for r in ROWS]
    rows[row][column] = value
    return "\n".join([HEADER] + [",".join(r) for r in rows]) + "\n"


# ------------------------------------------------------------ duplicates
def test_entries_naming_one_file_are_refused_naming_both_lines(tmp_path):
    root = _directory(tmp_path / "db", {"f.csv": _csv_text()})
    (root / "x").mkdir()
    os.symlink(root / "f.csv", root / "alias.csv")
    os.link(root / "f.csv", root / "hard.csv")
    for spelling in ["./f.csv", "x/../f.csv", "alias.csv", "hard.csv", "x//..//f.csv"]:
        (root / "manifest.csv").write_text(
            f"file,label,kind\nf.csv,A,correction\n{spelling},B,correction\n")
        with pytest.raises(ValueError, match=re.escape(
                f"lines 2 ('f.csv') and 3 ({spelling!r}) name the same file")):
            load_trajectory_directory(root, unlisted="ignore")


def test_twenty_thousand_spellings_of_one_file_are_refused(tmp_path):
    root = _directory(tmp_path / "db", {"f.csv": _csv_text()})
    lines = "".join(f"{'./' * k}f.csv,A,correction\n" for k in range(20_000))
    (root / "manifest.csv").write_text("file,label,kind\n" + lines)
    with pytest.raises(ValueError, match="lines 2 \\('f.csv'\\) and 3 \\('./f.csv'\\)"):
        load_trajectory_directory(root)


# ------------------------------------------------------- strict numbers
@pytest.mark.parametrize("cell", [
    "1_5", "0x10", "0x1p3", " nan", "nan", "NaN", "inf", "-inf", "Infinity", "1e400",
    "-1e309", "１５", "٣", "1.2.3", "--1", "1e", "e5", ".", "+", "", "  ", "1 5", "1d5",
    "1.5f", "0b1", "1j", '"1,5"', "1e5e5", "\u00a01",
])
def test_a_cell_that_is_not_a_plain_number_is_refused_naming_line_and_column(
        tmp_path, cell):
    root = _directory(tmp_path / "db", {"f.csv": _with_cell(cell)})
    with pytest.raises(ValueError) as info:
        load_trajectory_directory(root)
    message = str(info.value)
    assert "'f.csv'" in message
    assert "line 3, column 'z'" in message or "line 3 has" in message, message


@pytest.mark.parametrize("cell", [
    "1.5", " 1.5", "1.5\t", "1.", ".5", "+1", "-0", "1E-3", "2.5e+2", "1e-400",
    "0.1000000000000000055511151231257827", "123456789012345678901234567890",
    "4.9406564584124654e-324", "-1e100",
])
def test_plain_numbers_are_read_exactly(tmp_path, cell):
    root = _directory(tmp_path / "db", {"f.csv": _with_cell(cell)})
    z = load_trajectory_directory(root).data[0][1, 2]
    value = float(cell)  # Python's correctly rounded conversion is the reference
    assert z == value and np.signbit(z) == np.signbit(value)


@pytest.mark.parametrize("end", ["\n", "\r\n", "\r"])
@pytest.mark.parametrize("bom", [b"", b"\xef\xbb\xbf"])
def test_line_ends_and_a_byte_order_mark_are_accepted(tmp_path, end, bom):
    manifest = bom + "file,label,kind\r\nf.csv,A,correction\r\n".encode()
    root = _directory(tmp_path / "db", {"f.csv": bom + _csv_text(end=end).encode()},
                      manifest=manifest)
    back = load_trajectory_directory(root)
    np.testing.assert_array_equal(back.times[0], [r[0] for r in ROWS])
    np.testing.assert_array_equal(back.data[0][:, :3], [r[1:4] for r in ROWS])


def test_a_byte_order_mark_inside_the_header_is_named(tmp_path):
    text = "t,\ufeffx,y,z,qw,qx,qy,qz\n" + _csv_text().split("\n", 1)[1]
    root = _directory(tmp_path / "db", {"f.csv": text})
    with pytest.raises(ValueError, match="missing column\\(s\\) 'x'; the header is 't', "
                                         "'\\\\ufeffx'"):
        load_trajectory_directory(root)


def test_a_text_column_is_ignored_and_numbers_still_strict(tmp_path):
    rows = [",".join(map(repr, r)) + f",note {i}" for i, r in enumerate(ROWS)]
    text = HEADER + ",comment\n" + "\n".join(rows) + "\n"
    root = _directory(tmp_path / "db", {"f.csv": text})
    back = load_trajectory_directory(root)
    np.testing.assert_array_equal(back.data[0][:, :3], [r[1:4] for r in ROWS])
    bad = text.replace("0.41,", "0.4_1,")
    (root / "f.csv").write_text(bad)
    with pytest.raises(ValueError, match="line 3, column 'x': cannot parse '0.4_1'"):
        load_trajectory_directory(root)


@pytest.mark.parametrize("body, match", [
    ("0,1,2,3,1,0,0,0\n0.01,1,2,3,1,0,0,0,9\n", "line 3 has 9 fields but the header has 8"),
    ("0,1,2,3,1,0,0,0,9\n0.01,1,2,3,1,0,0\n", "line 2 has 9 fields"),
    ("0,1,2,3,1,0,0,0\n\n0.01,1,2,3,1,0,0,0\n", "line 3 is empty"),
    ("0,1,2,3,1,0,0,0\n   \n", "line 3 has 1 fields"),
    ("0,1,2,3,1,0,0,0\x00\n", "NUL|line 2, column 'qz'"),
])
def test_structural_problems_are_named(tmp_path, body, match):
    root = _directory(tmp_path / "db", {"f.csv": HEADER + "\n" + body})
    with pytest.raises(ValueError, match=match):
        load_trajectory_directory(root)


def test_trailing_blank_lines_are_accepted(tmp_path):
    root = _directory(tmp_path / "db", {"f.csv": _csv_text() + "\n\n"})
    assert load_trajectory_directory(root).data[0].shape == (3, 7)


# ------------------------------------- the fast reader equals the strict one
_ALPHABET = "0123456789+-.eE \t"


def _both(path, names):
    try:
        fast = ("ok", _parsing.read_number_table(path, names, "f")[0])
    except ValueError as exc:
        fast = ("error", str(exc))
    try:
        strict = ("ok", _parsing.strict_number_table(path, names, "f")[0])
    except ValueError as exc:
        strict = ("error", str(exc))
    return fast, strict


@settings(max_examples=300, deadline=None)
@given(cells=st.lists(st.text(_ALPHABET, min_size=0, max_size=8), min_size=1, max_size=6))
def test_the_fast_reader_accepts_exactly_the_grammar(tmp_path_factory, cells):
    path = tmp_path_factory.mktemp("cells") / "f.csv"
    path.write_text("a,b\n" + "".join(f"{c},1\n" for c in cells))
    fast, strict = _both(path, ["a"])
    grammar = all(_parsing.NUMBER.fullmatch(c) and np.isfinite(float(c)) for c in cells)
    assert (fast[0] == "ok") == (strict[0] == "ok") == grammar, (cells, fast, strict)
    if grammar:
        np.testing.assert_array_equal(fast[1][:, 0], [float(c) for c in cells])
        assert np.array_equal(np.signbit(fast[1][:, 0]), np.signbit(strict[1][:, 0]))
    else:
        assert fast[1] == strict[1]


@settings(max_examples=150, deadline=None)
@given(text=st.text(st.sampled_from(list("0123456789.,-e \n\r\"x") + ["\ufeff", "é"]),
                    min_size=1, max_size=60))
def test_the_fast_reader_equals_the_strict_reader_on_any_text(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("text") / "f.csv"
    path.write_bytes(("a,b\n" + text).encode())
    fast, strict = _both(path, ["b", "a"])
    assert fast[0] == strict[0], (text, fast, strict)
    if fast[0] == "ok":
        np.testing.assert_array_equal(fast[1], strict[1])


# ------------------------------------------------------------------ memory
def test_loading_a_large_csv_adds_at_most_three_times_its_size(tmp_path):
    n = 200_000
    rng = np.random.default_rng(0)
    q = rng.normal(size=(n, 4))
    values = np.column_stack([np.arange(n) / 100.0, np.round(rng.normal(size=(n, 3)), 5),
                              np.round(q / np.linalg.norm(q, axis=1)[:, None], 5)])
    buffer = io.StringIO()
    np.savetxt(buffer, values, fmt="%.6g", delimiter=",", header=HEADER, comments="")
    root = _directory(tmp_path / "db", {"big.csv": buffer.getvalue()})
    del buffer, values
    size = (root / "big.csv").stat().st_size
    tracemalloc.start()
    try:
        back = load_trajectory_directory(root)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert back.data[0].shape == (n, 7)
    assert peak <= 3 * size, (peak / size)


def _npy_bytes(array, shape=None):
    """An .npy file of ``array``, its header declaring ``shape`` if given."""
    buffer = io.BytesIO()
    header = np.lib.format.header_data_from_array_1_0(array)
    if shape is not None:
        header["shape"] = shape
    np.lib.format.write_array_header_1_0(buffer, header)
    buffer.write(np.ascontiguousarray(array).tobytes())
    return buffer.getvalue()


@pytest.mark.parametrize("suffix", [".npy", ".npz"])
def test_an_array_header_declaring_more_data_than_the_file_holds_is_refused(
        tmp_path, suffix):
    values = np.array(ROWS)
    data = _npy_bytes(values, shape=(3_000_000_000_000, 8))
    if suffix == ".npz":
        import zipfile

        with zipfile.ZipFile(tmp_path / "raw.npz", "w") as archive:
            archive.writestr("t.npy", _npy_bytes(values[:, 0]))
            archive.writestr("pose.npy", data)
        data = (tmp_path / "raw.npz").read_bytes()
    root = _directory(tmp_path / "db", {f"f{suffix}": data})
    with pytest.raises(ValueError, match="header declares shape \\(3000000000000, 8\\)"):
        load_trajectory_directory(root)
    np.testing.assert_array_equal(np.load(io.BytesIO(_npy_bytes(values))), values)


def test_a_damaged_array_header_is_a_value_error_naming_the_file(tmp_path):
    """numpy's header parser falls back to tokenize on a header that is not
    a literal; a NUL byte in it made tokenize's own error escape."""
    data = bytearray(_npy_bytes(np.array(ROWS)))
    data[data.index(b"}")] = 0
    root = _directory(tmp_path / "db", {"f.npy": bytes(data)})
    with pytest.raises(ValueError, match="'f.npy' .* cannot read the .npy file"):
        load_trajectory_directory(root)


# ------------------------------------------- positions only, manifest columns
POSITIONS = [[0.0, 0.4, 0.0, 0.2], [0.01, 0.41, -1e-3, 0.2], [0.02, 0.42, 0.0, 0.25]]


def test_files_without_quaternion_columns_are_positions(tmp_path):
    import warnings

    from skpih._utils.validation import check_trajectories

    values = np.array(POSITIONS)
    archive = io.BytesIO()
    np.savez(archive, t=values[:, 0], position=values[:, 1:])
    root = _directory(tmp_path / "db", {
        "a.csv": _csv_text([r + [9.0] for r in POSITIONS], header="t,x,y,z,force"),
        "b.npy": _npy_bytes(values),
        "c.npy": _npy_bytes(np.ascontiguousarray(values[:, 1:])),
        "d.npz": archive.getvalue(),
    })
    back = load_trajectory_directory(root)
    assert back.layout == "position" and "Positions x, y, z" in back.DESCR
    for i, trajectory in enumerate(back.data):
        np.testing.assert_array_equal(trajectory, values[:, 1:])
    assert back.times[2] is None
    np.testing.assert_array_equal(back.times[0], values[:, 0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert check_trajectories(back.data)[1] == "position"
    with pytest.raises(ValueError, match=r"'a.csv' .* missing column\(s\) 'qw'"):
        load_trajectory_directory(root, layout="pose")
    (root / "manifest.csv").write_text("file,label,kind\nb.npy,A,correction\n")
    with pytest.raises(ValueError, match="'b.npy' .* holds positions .* layout='pose'"):
        load_trajectory_directory(root, layout="pose", unlisted="ignore")


def test_poses_and_positions_do_not_mix_unless_positions_are_asked_for(tmp_path):
    root = _directory(tmp_path / "db", {
        "a.csv": _csv_text(),
        "b.csv": _csv_text(POSITIONS, header="t,x,y,z"),
    })
    with pytest.raises(ValueError, match=r"'b.csv' \(line 3\) holds positions .* "
                                         r"but 'a.csv' holds poses"):
        load_trajectory_directory(root)
    back = load_trajectory_directory(root, layout="position")
    np.testing.assert_array_equal(back.data[0], np.array(ROWS)[:, 1:4])
    np.testing.assert_array_equal(back.data[1], np.array(POSITIONS)[:, 1:])


def test_some_quaternion_columns_are_a_missing_column(tmp_path):
    root = _directory(tmp_path / "db", {"a.csv": _csv_text(
        [r + [1.0] for r in POSITIONS], header="t,x,y,z,qw")})
    with pytest.raises(ValueError, match="missing column\\(s\\) 'qx', 'qy', 'qz'"):
        load_trajectory_directory(root)


def test_extra_manifest_columns_are_kept_in_the_frame(tmp_path):
    files = {"a.csv": _csv_text(), "b.csv": _csv_text(ROWS[:2]), "e.csv": _csv_text()}
    manifest = ("file,split,label,operator,kind\n"
                "a.csv,train,A, ana ,correction\n"
                "b.csv,test,B,,correction\n"
                "e.csv,train,A,ana,error\n")
    back = load_trajectory_directory(_directory(tmp_path / "db", files, manifest))
    assert back.frame.columns.tolist() == ["file", "label", "n_samples", "duration_s",
                                           "split", "operator"]
    assert back.frame["split"].tolist() == ["train", "test"]
    assert back.frame["operator"].tolist() == ["ana", ""]
    clash = "file,label,kind,n_samples\na.csv,A,correction,3\n"
    with pytest.raises(ValueError, match=r"column\(s\) \['n_samples'\] clash"):
        load_trajectory_directory(_directory(tmp_path / "db2", {"a.csv": _csv_text()},
                                             clash))


def test_save_and_load_positions_round_trip_exactly(tmp_path):
    from skpih.datasets import save_trajectory_directory

    rng = np.random.default_rng(4)
    X = [rng.normal(size=(n, 3)) * 10.0 ** rng.uniform(-6, 3) for n in (5, 1, 9)]
    for file_format in ("csv", "npy", "npz"):
        root = tmp_path / file_format
        save_trajectory_directory(root, X, ["a", "b", "a"], format=file_format,
                                  error_trajectories={"b": X[0]})
        back = load_trajectory_directory(root)
        assert back.layout == "position"
        for a, b in zip(back.data, X):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(back.error_trajectories["b"], X[0])


def test_from_dataframe_without_quaternion_columns_reads_positions():
    import pandas as pd

    from skpih.datasets import from_dataframe

    df = pd.DataFrame({"id": [1, 1, 2], "label": ["a", "a", "b"], "t": [0.0, 1.0, 0.0],
                       "x": [0.0, 1.0, 2.0], "y": [0.0] * 3, "z": [1.0] * 3})
    X, y = from_dataframe(df)  # the default quaternion columns are absent
    assert [t.shape for t in X] == [(2, 3), (1, 3)] and y.tolist() == ["a", "b"]
    np.testing.assert_array_equal(X[0], df[["x", "y", "z"]].to_numpy()[:2])
    with pytest.raises(ValueError, match=r"df has no column\(s\) \['qx', 'qy', 'qz'\]"):
        from_dataframe(df.assign(qw=1.0))


# --------------------------------------------------- leftovers of a save
def _saved(root, seed=5):
    from skpih.datasets import save_trajectory_directory

    rng = np.random.default_rng(seed)
    X = [np.hstack([rng.normal(size=(4, 3)), np.tile([1.0, 0.0, 0.0, 0.0], (4, 1))])
         for _ in range(2)]
    save_trajectory_directory(root, X, ["a", "b"])
    return load_trajectory_directory(root)


@pytest.mark.parametrize("unlisted", ["raise", "warn"])
def test_the_leftovers_of_a_save_are_not_unlisted_files(tmp_path, unlisted, recwarn):
    root = tmp_path / "db"
    before = _saved(root)
    for name in ("save-9/correction_0000.csv", "save-9/manifest.csv",
                 "save-0/error_0001.npz", "save-12/correction_12345.npy"):
        (root / name).parent.mkdir(exist_ok=True)
        (root / name).write_text("a killed save's file, maybe cut short")
    back = load_trajectory_directory(root, unlisted=unlisted)
    assert back.target.tolist() == before.target.tolist()
    for a, b in zip(back.data, before.data):
        np.testing.assert_array_equal(a, b)
    assert not [w for w in recwarn if issubclass(w.category, UserWarning)]


@pytest.mark.parametrize("name", [
    "save-1/correction_0007.csv",   # in the folder of the listed files
    "save-9/forces.csv",            # not a name a save gives
    "save-9/sub/correction_0000.csv",
    "old/correction_0000.csv",      # not a save folder
    "save-x/correction_0000.csv",
    "correction_0000.csv",
])
def test_other_unlisted_files_are_reported(tmp_path, name):
    root = tmp_path / "db"
    _saved(root)
    (root / name).parent.mkdir(parents=True, exist_ok=True)
    (root / name).write_text(_csv_text())
    with pytest.raises(ValueError, match=f"does not list: '{re.escape(name)}'"):
        load_trajectory_directory(root)
    with pytest.warns(UserWarning, match=re.escape(name)):
        load_trajectory_directory(root, unlisted="warn")


# ------------------------------------------------------------ position unit
UNITS = {"cm": 100, "mm": 1000}


def _in_metres(values, unit):
    """The float nearest to each value divided by the unit's size (exact
    rational arithmetic)."""
    from fractions import Fraction

    return np.vectorize(lambda v: float(Fraction(float(v)) / UNITS[unit]))(values)


@pytest.mark.parametrize("unit", list(UNITS))
@pytest.mark.parametrize("file_format", ["csv", "npy", "npz"])
@pytest.mark.parametrize("n_channels", [7, 3])
def test_positions_are_read_in_metres_from_the_declared_unit(tmp_path, unit, file_format,
                                                              n_channels):
    from skpih.datasets import save_trajectory_directory

    rng = np.random.default_rng(6)
    X = [np.hstack([rng.uniform(-900, 900, (n, 3)),
                    rng.normal(size=(n, 4))])[:, :n_channels] for n in (4, 7)]
    save_trajectory_directory(tmp_path, X, ["a", "b"], format=file_format,
                              error_trajectories={"a": X[1]})
    metres = load_trajectory_directory(tmp_path)
    back = load_trajectory_directory(tmp_path, position_unit=unit)
    for a, b in zip(back.data + [back.error_trajectories["a"]],
                    metres.data + [metres.error_trajectories["a"]]):
        np.testing.assert_array_equal(a[:, :3], _in_metres(b[:, :3], unit))
        np.testing.assert_array_equal(a[:, 3:], b[:, 3:])  # quaternions as they are
    for a, b in zip(back.times, metres.times):
        np.testing.assert_array_equal(a, b)
    if n_channels == 7:
        positions = load_trajectory_directory(tmp_path, position_unit=unit,
                                              layout="position")
        for a, b in zip(positions.data, back.data):
            np.testing.assert_array_equal(a, b[:, :3])


def test_from_dataframe_reads_positions_in_the_declared_unit():
    import pandas as pd

    from skpih.datasets import from_dataframe

    rng = np.random.default_rng(7)
    df = pd.DataFrame(rng.uniform(-500, 500, (6, 3)), columns=["x", "y", "z"])
    df = df.assign(id=[1, 1, 1, 2, 2, 2], label="a", t=[0.0, 1.0, 2.0] * 2,
                   qw=1.0, qx=0.0, qy=0.0, qz=0.0)
    metres, _ = from_dataframe(df)
    for unit in UNITS:
        X, _ = from_dataframe(df, position_unit=unit)
        for a, b in zip(X, metres):
            np.testing.assert_array_equal(a[:, :3], _in_metres(b[:, :3], unit))
            np.testing.assert_array_equal(a[:, 3:], b[:, 3:])
        X, _ = from_dataframe(df, position_cols=("x",), quaternion_cols=None,
                              position_unit=unit)
        np.testing.assert_array_equal(X[0][:, 0], _in_metres(df["x"][:3], unit))


def test_bags_are_read_in_the_declared_unit(tmp_path):
    pytest.importorskip("rosbags")
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    from skpih.datasets import load_rosbag

    store = get_typestore(Stores.ROS1_NOETIC)
    T = store.types
    rng = np.random.default_rng(8)
    positions = rng.uniform(-900, 900, (5, 3))
    root = tmp_path / "db"
    root.mkdir()
    with Writer(root / "demo.bag") as writer:
        conn = writer.add_connection("/pose", "geometry_msgs/msg/PoseStamped",
                                     typestore=store)
        for k, (x, y, z) in enumerate(positions.tolist()):
            stamp = T["builtin_interfaces/msg/Time"](sec=100, nanosec=k * 10_000_000)
            msg = T["geometry_msgs/msg/PoseStamped"](
                header=T["std_msgs/msg/Header"](seq=k, stamp=stamp, frame_id="world"),
                pose=T["geometry_msgs/msg/Pose"](
                    position=T["geometry_msgs/msg/Point"](x=x, y=y, z=z),
                    orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0,
                                                                  w=1.0)))
            writer.write(conn, 100 * 10**9 + k * 10**7,
                         store.serialize_ros1(msg, conn.msgtype))
    (root / "manifest.csv").write_text("file,label,kind,topic\ndemo.bag,a,correction,/pose\n")
    for unit in UNITS:
        bag = load_rosbag(root / "demo.bag", "/pose", position_unit=unit)
        np.testing.assert_array_equal(bag.data[:, :3], _in_metres(positions, unit))
        np.testing.assert_array_equal(bag.data[:, 3:], np.tile([1.0, 0, 0, 0], (5, 1)))
        db = load_trajectory_directory(root, position_unit=unit)
        np.testing.assert_array_equal(db.data[0], bag.data)
    with pytest.raises(ValueError, match="position_unit must be one of"):
        load_rosbag(root / "demo.bag", "/pose", position_unit="M")
