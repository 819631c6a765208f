"""load_rosbag: ROS 1 / ROS 2 (sqlite3, MCAP) bags in, pose trajectories out.

The bags are written here with rosbags' own writers. A bag read back equals
the same numbers saved and loaded through the CSV directory format
(trajectories and times, bit for bit); every problem gets an error naming the
bag, the topic and what is wrong.
"""

import csv
import dataclasses
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

pytest.importorskip("rosbags")

from rosbags.rosbag1 import Writer as Writer1  # noqa: E402
from rosbags.rosbag2 import StoragePlugin  # noqa: E402
from rosbags.rosbag2 import Writer as Writer2  # noqa: E402
from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # noqa: E402

import skpih.datasets._rosbag as rosbag_module  # noqa: E402
from skpih._utils.validation import check_trajectory, to_user_order  # noqa: E402
from skpih.datasets import (  # noqa: E402
    load_rosbag,
    load_trajectory_directory,
    save_trajectory_directory,
)
from skpih.datasets._rosbag import (  # noqa: E402
    FRANKA_STATE,
    MESSAGE_TYPES,
    pose_from_column_major,
    read_bag_entry,
    typestore,
)

FORMATS = ("ros1", "sqlite3", "mcap")
ROOT = Path(__file__).resolve().parents[1]
EPOCH = 1_700_000_000  # seconds: stamps as a robot's clock gives them


# --------------------------------------------------------------------------
# writing bags


def ros_version(fmt):
    return 1 if fmt == "ros1" else 2


def bag_path(tmp_path, fmt, name="demo"):
    return tmp_path / (f"{name}.bag" if fmt == "ros1" else f"{name}_{fmt}")


def write_bag(path, fmt, topics, store=None):
    """Write ``topics``: a list of (topic, msgtype, [(log_ns, message), ...])."""
    store = store or typestore(ros_version(fmt))
    if fmt == "ros1":
        writer = Writer1(path)
        serialize = store.serialize_ros1
    else:
        plugin = StoragePlugin.SQLITE3 if fmt == "sqlite3" else StoragePlugin.MCAP
        writer = Writer2(path, version=9, storage_plugin=plugin)
        serialize = store.serialize_cdr
    with writer:
        for topic, msgtype, messages in topics:
            conn = writer.add_connection(topic, msgtype, typestore=store)
            for log_ns, msg in messages:
                writer.write(conn, log_ns, serialize(msg, msgtype))
    return path


def header(store, ns, frame_id="world", seq=0):
    T = store.types
    stamp = T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)
    fields = {"stamp": stamp, "frame_id": frame_id}
    if "seq" in store.fielddefs["std_msgs/msg/Header"][1][0]:
        fields["seq"] = seq
    return T["std_msgs/msg/Header"](**fields)


def point(store, xyz, name="geometry_msgs/msg/Point"):
    return store.types[name](x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))


def quat(store, wxyz):
    w, x, y, z = map(float, wxyz)
    return store.types["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w)


def pose_stamped(store, ns, row, frame_id="world", seq=0):
    T = store.types
    pose = T["geometry_msgs/msg/Pose"](position=point(store, row[:3]),
                                       orientation=quat(store, row[3:]))
    return T["geometry_msgs/msg/PoseStamped"](header=header(store, ns, frame_id, seq), pose=pose)


def transform_stamped(store, ns, row, frame_id="world", child="tool", seq=0):
    T = store.types
    transform = T["geometry_msgs/msg/Transform"](
        translation=point(store, row[:3], "geometry_msgs/msg/Vector3"),
        rotation=quat(store, row[3:]),
    )
    return T["geometry_msgs/msg/TransformStamped"](
        header=header(store, ns, frame_id, seq), child_frame_id=child, transform=transform
    )


DTYPES = {"float64": np.float64, "float32": np.float32, "uint8": np.uint8,
          "int8": np.int8, "uint16": np.uint16, "int16": np.int16, "uint32": np.uint32,
          "int32": np.int32, "uint64": np.uint64, "int64": np.int64, "bool": np.bool_}


def blank_value(store, node):
    kind, spec = node
    if kind == 1:  # base type
        name = spec[0]
        return "" if name == "string" else DTYPES[name](0).item()
    if kind == 2:  # message
        return blank_message(store, spec)
    sub, size = spec  # array (3) or sequence (4)
    if sub[0] == 1 and sub[1][0] in DTYPES:
        return np.zeros(size if kind == 3 else 0, dtype=DTYPES[sub[1][0]])
    return [blank_value(store, sub) for _ in range(size if kind == 3 else 0)]


def blank_message(store, msgtype):
    fields = store.fielddefs[msgtype][1]
    return store.types[msgtype](**{name: blank_value(store, node) for name, node in fields})


def franka_state(store, ns, matrix, seq=0, field="O_T_EE", msgtype=FRANKA_STATE):
    """A FrankaState with ``matrix`` (4x4) as O_T_EE, column-major."""
    msg = blank_message(store, msgtype)
    values = {field: np.asarray(matrix, dtype=np.float64).ravel(order="F")}
    return dataclasses.replace(msg, header=header(store, ns, "", seq), **values)


# --------------------------------------------------------------------------
# data and the CSV reference path


def random_poses(rng, n):
    """A smooth pose trajectory with unit quaternions of random sign."""
    positions = 0.4 + np.cumsum(rng.normal(scale=1e-3, size=(n, 3)), axis=0)
    rotvecs = np.cumsum(rng.normal(scale=0.02, size=(n, 3)), axis=0)
    q = Rotation.from_rotvec(rotvecs).as_quat()[:, [3, 0, 1, 2]]
    q *= rng.choice([-1.0, 1.0], (n, 1))
    return np.hstack([positions, q])


def stamps(n, t0_ns=0, step_ns=10_000_000):
    return [t0_ns + k * step_ns for k in range(n)]


def via_csv(tmp_path, poses, quaternion_order="wxyz"):
    """The same trajectories through save_trajectory_directory (100 Hz) and back."""
    root = tmp_path / "csv"
    save_trajectory_directory(root, poses, [f"t{i}" for i in range(len(poses))],
                              overwrite=True)
    return load_trajectory_directory(root, quaternion_order=quaternion_order)


def assert_same_as_csv(bag, reference, i=0):
    np.testing.assert_array_equal(bag.data, reference.data[i])
    np.testing.assert_array_equal(bag.times, reference.times[i])


@pytest.fixture
def rng():
    return np.random.default_rng(20240516)


# --------------------------------------------------------------------------
# the four message types, three storage formats


@pytest.mark.parametrize("fmt", FORMATS)
def test_load_rosbag_pose_stamped_equals_csv_path(tmp_path, rng, fmt):
    poses = random_poses(rng, 60)
    store = typestore(ros_version(fmt))
    msgs = [(ns + 5_000, pose_stamped(store, ns, row, seq=k))
            for k, (ns, row) in enumerate(zip(stamps(60), poses))]
    path = write_bag(bag_path(tmp_path, fmt), fmt,
                     [("/tool_pose", "geometry_msgs/msg/PoseStamped", msgs)])
    bag = load_rosbag(path, "/tool_pose")
    assert_same_as_csv(bag, via_csv(tmp_path, [poses]))
    assert (bag.topic, bag.msgtype, bag.frame_id, bag.child_frame_id, bag.path) == (
        "/tool_pose", "geometry_msgs/msg/PoseStamped", "world", None, str(path))
    assert "60 samples" in bag.DESCR and "'wxyz'" in bag.DESCR
    scalar_last = load_rosbag(path, "/tool_pose", quaternion_order="xyzw")
    assert_same_as_csv(scalar_last, via_csv(tmp_path, [poses], quaternion_order="xyzw"))


@pytest.mark.parametrize("fmt", FORMATS)
def test_load_rosbag_transform_stamped_equals_csv_path(tmp_path, rng, fmt):
    poses = random_poses(rng, 40)
    store = typestore(ros_version(fmt))
    msgs = [(ns, transform_stamped(store, ns, row, "base", "flange", seq=k))
            for k, (ns, row) in enumerate(zip(stamps(40), poses))]
    path = write_bag(bag_path(tmp_path, fmt), fmt,
                     [("/flange", "geometry_msgs/msg/TransformStamped", msgs)])
    bag = load_rosbag(path, "/flange")
    assert_same_as_csv(bag, via_csv(tmp_path, [poses]))
    assert (bag.frame_id, bag.child_frame_id) == ("base", "flange")
    chosen = load_rosbag(path, "/flange", frame_id="base", child_frame_id="flange")
    np.testing.assert_array_equal(chosen.data, bag.data)


def tf_bag(tmp_path, fmt, tool, camera):
    """/tf with two transforms a message: world -> tool and world -> camera."""
    store = typestore(ros_version(fmt))
    T = store.types
    msgs = []
    for k, ns in enumerate(stamps(len(tool))):
        transforms = [transform_stamped(store, ns, tool[k], "world", "tool", k),
                      transform_stamped(store, ns, camera[k], "world", "camera", k)]
        msgs.append((ns, T["tf2_msgs/msg/TFMessage"](transforms=transforms)))
    return write_bag(bag_path(tmp_path, fmt), fmt, [("/tf", "tf2_msgs/msg/TFMessage", msgs)])


@pytest.mark.parametrize("fmt", FORMATS)
def test_load_rosbag_tf_message_selects_the_child_frame(tmp_path, rng, fmt):
    tool, camera = random_poses(rng, 30), random_poses(rng, 30)
    path = tf_bag(tmp_path, fmt, tool, camera)
    reference = via_csv(tmp_path, [tool, camera])
    bag = load_rosbag(path, "/tf", child_frame_id="tool")
    assert_same_as_csv(bag, reference, 0)
    assert (bag.msgtype, bag.frame_id, bag.child_frame_id) == (
        "tf2_msgs/msg/TFMessage", "world", "tool")
    assert_same_as_csv(load_rosbag(path, "/tf", frame_id="world", child_frame_id="camera"),
                       reference, 1)


def test_load_rosbag_tf_message_ambiguous_or_unmatched_frames(tmp_path, rng):
    path = tf_bag(tmp_path, "ros1", random_poses(rng, 5), random_poses(rng, 5))
    pairs = "'world' -> 'camera' (5 transforms), 'world' -> 'tool' (5 transforms)"
    with pytest.raises(ValueError, match="ambiguous frames") as info:
        load_rosbag(path, "/tf")
    assert str(path) in str(info.value) and "'/tf'" in str(info.value)
    assert pairs in str(info.value) and "frame_id and/or child_frame_id" in str(info.value)
    with pytest.raises(ValueError, match="frame_id='world' matches several"):
        load_rosbag(path, "/tf", frame_id="world")
    with pytest.raises(ValueError, match="no message matches child_frame_id='gripper'") as info:
        load_rosbag(path, "/tf", child_frame_id="gripper")
    assert pairs in str(info.value)
    with pytest.raises(ValueError, match="frame_id='base', child_frame_id='tool'"):
        load_rosbag(path, "/tf", frame_id="base", child_frame_id="tool")


def franka_matrices(rng, n):
    poses = random_poses(rng, n)
    matrices = np.tile(np.eye(4), (n, 1, 1))
    matrices[:, :3, :3] = Rotation.from_quat(poses[:, [4, 5, 6, 3]]).as_matrix()
    matrices[:, :3, 3] = poses[:, :3]
    return matrices


def scipy_poses(matrices):
    """The reference conversion: scipy's from_matrix, scalar first."""
    q = Rotation.from_matrix(matrices[:, :3, :3]).as_quat()[:, [3, 0, 1, 2]]
    return np.hstack([matrices[:, :3, 3], q])


@pytest.mark.parametrize("fmt", FORMATS)
def test_load_rosbag_franka_state_equals_csv_path(tmp_path, rng, fmt):
    matrices = franka_matrices(rng, 50)
    store = typestore(ros_version(fmt))
    msgs = [(ns, franka_state(store, ns, m, k))
            for k, (ns, m) in enumerate(zip(stamps(50), matrices))]
    path = write_bag(bag_path(tmp_path, fmt), fmt,
                     [("/franka_state_controller/franka_states", FRANKA_STATE, msgs)])
    bag = load_rosbag(path, "/franka_state_controller/franka_states")
    assert_same_as_csv(bag, via_csv(tmp_path, [scipy_poses(matrices)]))
    assert (bag.msgtype, bag.frame_id, bag.child_frame_id) == (FRANKA_STATE, None, None)


def drop_definitions(path):
    """Make a rosbags-written sqlite3 bag like a ROS 2 Humble one: no definitions."""
    with sqlite3.connect(path / f"{path.name}.db3") as db:
        db.execute("DELETE FROM message_definitions")


def test_load_rosbag_decodes_a_bag_without_definitions_with_the_shipped_msg(tmp_path, rng):
    matrices = franka_matrices(rng, 20)
    poses = random_poses(rng, 20)
    store = typestore(2)
    path = write_bag(bag_path(tmp_path, "sqlite3"), "sqlite3", [
        ("/franka_states", FRANKA_STATE,
         [(ns, franka_state(store, ns, m)) for ns, m in zip(stamps(20), matrices)]),
        ("/pose", "geometry_msgs/msg/PoseStamped",
         [(ns, pose_stamped(store, ns, row)) for ns, row in zip(stamps(20), poses)]),
    ])
    drop_definitions(path)
    from rosbags.highlevel import AnyReader
    with pytest.raises(Exception, match="no type definitions"):  # what rosbags alone does
        with AnyReader([path]):
            pass
    reference = via_csv(tmp_path, [scipy_poses(matrices), poses])
    assert_same_as_csv(load_rosbag(path, "/franka_states"), reference, 0)
    assert_same_as_csv(load_rosbag(path, "/pose"), reference, 1)


OTHER_FRANKA = "std_msgs/Header header\nfloat64 time\nfloat64[16] o_t_ee\n"


def other_franka_store():
    """A store whose franka_msgs/msg/FrankaState has another layout (lowercase
    ``o_t_ee``, as early franka_ros2 releases)."""
    store = get_typestore(Stores.ROS2_HUMBLE)
    store.register(get_types_from_msg(OTHER_FRANKA, FRANKA_STATE))
    return store


def test_load_rosbag_franka_state_uses_the_bags_own_definition(tmp_path, rng):
    matrices = franka_matrices(rng, 10)
    store = other_franka_store()
    msgs = [(ns, franka_state(store, ns, m, field="o_t_ee"))
            for ns, m in zip(stamps(10), matrices)]
    path = write_bag(bag_path(tmp_path, "mcap"), "mcap", [("/state", FRANKA_STATE, msgs)],
                     store=store)
    assert_same_as_csv(load_rosbag(path, "/state"), via_csv(tmp_path, [scipy_poses(matrices)]))
    # without its definition, the shipped franka_ros layout does not decode it
    path = write_bag(bag_path(tmp_path, "sqlite3"), "sqlite3", [("/state", FRANKA_STATE, msgs)],
                     store=store)
    drop_definitions(path)
    with pytest.raises(ValueError, match="cannot decode message 0 as franka_msgs/msg/") as info:
        load_rosbag(path, "/state")
    assert str(path) in str(info.value) and "'/state'" in str(info.value)
    assert "embeds no definition" in str(info.value) and "FrankaState.msg" in str(info.value)


def test_load_rosbag_franka_state_without_o_t_ee_is_refused(tmp_path):
    store = get_typestore(Stores.ROS2_HUMBLE)
    store.register(get_types_from_msg("std_msgs/Header header\nfloat64[7] q\n", FRANKA_STATE))
    msg = dataclasses.replace(blank_message(store, FRANKA_STATE), header=header(store, 0, ""))
    path = write_bag(bag_path(tmp_path, "mcap"), "mcap",
                     [("/state", FRANKA_STATE, [(0, msg)])], store=store)
    with pytest.raises(ValueError, match="no 16-element O_T_EE field .its fields: header, q"):
        load_rosbag(path, "/state")


# --------------------------------------------------------------------------
# start / end


def two_demonstrations(tmp_path, rng, fmt="ros1"):
    """Two corrections in one recording, 2 s apart, epoch time stamps."""
    first, second = random_poses(rng, 30), random_poses(rng, 25)
    t_first = stamps(30, EPOCH * 10**9)
    t_second = stamps(25, (EPOCH + 2) * 10**9 + 500_000_000)
    store = typestore(ros_version(fmt))
    msgs = [(ns, pose_stamped(store, ns, row, seq=k)) for k, (ns, row) in
            enumerate(zip(t_first + t_second, np.vstack([first, second])))]
    path = write_bag(bag_path(tmp_path, fmt), fmt,
                     [("/pose", "geometry_msgs/msg/PoseStamped", msgs)])
    return path, (first, t_first), (second, t_second)


@pytest.mark.parametrize("fmt", FORMATS)
def test_load_rosbag_start_end_select_one_demonstration(tmp_path, rng, fmt):
    path, (first, t_first), (second, t_second) = two_demonstrations(tmp_path, rng, fmt)
    reference = via_csv(tmp_path, [first, second])
    exact = lambda ns_list: np.array([ns / 10**9 for ns in ns_list])  # noqa: E731
    bag = load_rosbag(path, "/pose", end=EPOCH + 1.0)
    np.testing.assert_array_equal(bag.data, reference.data[0])
    np.testing.assert_array_equal(bag.times, exact(t_first))
    bag = load_rosbag(path, "/pose", start=EPOCH + 2.0, end=EPOCH + 10.0)
    np.testing.assert_array_equal(bag.data, reference.data[1])
    np.testing.assert_array_equal(bag.times, exact(t_second))
    everything = load_rosbag(path, "/pose")
    np.testing.assert_array_equal(everything.times, exact(t_first + t_second))


def test_load_rosbag_start_end_are_inclusive(tmp_path, rng):
    path, (_, t_first), _ = two_demonstrations(tmp_path, rng)
    t = [ns / 10**9 for ns in t_first]
    bag = load_rosbag(path, "/pose", start=t[3], end=t[7])
    assert bag.times.tolist() == t[3:8]
    assert load_rosbag(path, "/pose", start=t[5], end=t[5]).times.tolist() == [t[5]]


def test_read_bag_entry_is_load_rosbag_in_internal_form(tmp_path, rng):
    path, _, _ = two_demonstrations(tmp_path, rng)
    times, pose = read_bag_entry(path, "/pose", start=EPOCH + 2.0)
    bag = load_rosbag(path, "/pose", start=EPOCH + 2.0, quaternion_order="xyzw")
    np.testing.assert_array_equal(times, bag.times)
    np.testing.assert_array_equal(to_user_order(pose, "xyzw"), bag.data)
    np.testing.assert_array_equal(check_trajectory(pose, layout="pose")[0], pose)


# --------------------------------------------------------------------------
# O_T_EE: column-major 4x4 -> position + quaternion


unit_quaternions = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
    lambda q: np.linalg.norm(q) > 1e-3)
translations = st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3)


@settings(max_examples=60)
@given(q=unit_quaternions, p=translations)
def test_pose_from_column_major_matches_scipy(q, p):
    R = Rotation.from_quat(np.asarray(q) / np.linalg.norm(q)).as_matrix()
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    pose = pose_from_column_major(T.ravel(order="F")[None, :])
    np.testing.assert_array_equal(pose, scipy_poses(T[None]))
    back = Rotation.from_quat(pose[0, [4, 5, 6, 3]]).as_matrix()
    np.testing.assert_allclose(back, R, atol=1e-12)
    np.testing.assert_array_equal(pose[0, :3], p)
    if np.abs(p).max() > 1e-5:  # a row-major matrix puts the translation in the last row
        with pytest.raises(ValueError, match="not a homogeneous transform in column-major"):
            pose_from_column_major(T.ravel(order="C")[None, :])


def test_pose_from_column_major_refuses_reflections_and_non_finite():
    M = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="message 1 is not a homogeneous .*determinant -1"):
        pose_from_column_major(np.vstack([np.eye(4).ravel(), M.ravel()]))
    bad = np.eye(4).ravel()
    bad[5] = np.nan
    with pytest.raises(ValueError, match="message 7 holds a NaN"):
        pose_from_column_major(bad[None, :], indices=[7])
    with pytest.raises(ValueError, match=r"expected shape \(n, 16\)"):
        pose_from_column_major(np.eye(4))


def test_load_rosbag_refuses_a_row_major_o_t_ee(tmp_path, rng):
    matrices = franka_matrices(rng, 6)
    store = typestore(1)
    msgs = [(ns, franka_state(store, ns, m.T if k == 4 else m, k))
            for k, (ns, m) in enumerate(zip(stamps(6), matrices))]
    path = write_bag(bag_path(tmp_path, "ros1"), "ros1", [("/state", FRANKA_STATE, msgs)])
    with pytest.raises(ValueError, match="'/state', O_T_EE: message 4 is not a homogeneous"):
        load_rosbag(path, "/state")
    # the selection numbers messages of the topic, not of the selection
    with pytest.raises(ValueError, match="message 4 is not"):
        load_rosbag(path, "/state", start=0.02)


@settings(max_examples=25)
@given(n=st.integers(1, 30), seed=st.integers(0, 2**32 - 1))
def test_load_rosbag_round_trip_is_the_package_converter(tmp_path_factory, n, seed):
    rng = np.random.default_rng(seed)
    raw = np.hstack([rng.normal(size=(n, 3)), rng.normal(size=(n, 4))])
    store = typestore(1)
    msgs = [(ns, pose_stamped(store, ns, row)) for ns, row in zip(stamps(n, 10**9), raw)]
    path = write_bag(tmp_path_factory.mktemp("bags") / "p.bag", "ros1",
                     [("/p", "geometry_msgs/msg/PoseStamped", msgs)])
    np.testing.assert_array_equal(load_rosbag(path, "/p").data,
                                  check_trajectory(raw, layout="pose")[0])


# --------------------------------------------------------------------------
# errors: the bag, the topic and the problem are named


@pytest.fixture
def pose_bag(tmp_path, rng):
    store = typestore(1)
    poses = random_poses(rng, 10)
    msgs = [(ns, pose_stamped(store, ns, row, seq=k))
            for k, (ns, row) in enumerate(zip(stamps(10, 10**9), poses))]
    text = store.types["std_msgs/msg/String"](data="hello")
    return write_bag(tmp_path / "errors.bag", "ros1", [
        ("/tool_pose", "geometry_msgs/msg/PoseStamped", msgs),
        ("/chatter", "std_msgs/msg/String", [(10**9, text)]),
    ])


def test_load_rosbag_unknown_topic_lists_the_topics(pose_bag):
    with pytest.raises(ValueError) as info:
        load_rosbag(pose_bag, "/pose")
    message = str(info.value)
    assert message.startswith(f"bag {str(pose_bag)!r}: no topic '/pose'; the bag holds")
    assert "'/chatter' (std_msgs/msg/String, 1 messages)" in message
    assert "'/tool_pose' (geometry_msgs/msg/PoseStamped, 10 messages)" in message
    with pytest.raises(ValueError, match=r"no topic 'tool_pose' \(did you mean '/tool_pose'\?\)"):
        load_rosbag(pose_bag, "tool_pose")


def test_load_rosbag_wrong_message_type(pose_bag):
    with pytest.raises(ValueError) as info:
        load_rosbag(pose_bag, "/chatter")
    message = str(info.value)
    assert f"bag {str(pose_bag)!r}, topic '/chatter'" in message
    assert "messages of type std_msgs/msg/String" in message
    assert all(msgtype in message for msgtype in MESSAGE_TYPES)


def test_load_rosbag_topic_with_several_types(tmp_path, rng):
    store = typestore(1)
    row = random_poses(rng, 1)[0]
    path = tmp_path / "mixed.bag"
    with Writer1(path) as writer:
        for msgtype, msg in [("geometry_msgs/msg/PoseStamped", pose_stamped(store, 0, row)),
                             ("geometry_msgs/msg/TransformStamped",
                              transform_stamped(store, 1, row))]:
            conn = writer.add_connection("/mixed", msgtype, typestore=store)
            writer.write(conn, 1, store.serialize_ros1(msg, msgtype))
    with pytest.raises(ValueError, match="'/mixed': the topic carries several message types: "
                       "geometry_msgs/msg/PoseStamped, geometry_msgs/msg/TransformStamped"):
        load_rosbag(path, "/mixed")


@pytest.mark.parametrize("fmt", FORMATS)
def test_load_rosbag_non_increasing_stamps(tmp_path, rng, fmt):
    store = typestore(ros_version(fmt))
    poses = random_poses(rng, 6)
    backwards = stamps(6, 10**9)
    backwards[4] = backwards[2]  # message 4 is older than message 3
    duplicate = stamps(6, 10**9)
    duplicate[3] = duplicate[2]
    unset = [0] * 6
    path = write_bag(bag_path(tmp_path, fmt), fmt, [
        (name, "geometry_msgs/msg/PoseStamped",
         [(10**9 + k, pose_stamped(store, ns, row)) for k, (ns, row) in enumerate(zip(t, poses))])
        for name, t in [("/backwards", backwards), ("/duplicate", duplicate), ("/unset", unset)]
    ])
    with pytest.raises(ValueError, match=r"'/backwards': header stamp goes backwards at "
                       r"message 4 \(t = 1.03 s, then 1.02 s\)"):
        load_rosbag(path, "/backwards")
    with pytest.raises(ValueError, match=r"'/duplicate': duplicate header stamp at message 3"):
        load_rosbag(path, "/duplicate")
    with pytest.raises(ValueError, match=r"message 1 .* \(header stamps left unset"):
        load_rosbag(path, "/unset")
    with pytest.raises(ValueError, match=str(path)):
        load_rosbag(path, "/unset")


def test_load_rosbag_empty_topic_and_empty_selection(tmp_path, pose_bag):
    path = tmp_path / "empty.bag"
    with Writer1(path) as writer:
        writer.add_connection("/pose", "geometry_msgs/msg/PoseStamped", typestore=typestore(1))
    with pytest.raises(ValueError, match=f"bag {str(path)!r}, topic '/pose': the topic "
                       "holds no messages"):
        load_rosbag(path, "/pose")
    store = typestore(2)
    empty_tf = store.types["tf2_msgs/msg/TFMessage"](transforms=[])
    tf_path = write_bag(bag_path(tmp_path, "mcap"), "mcap",
                        [("/tf", "tf2_msgs/msg/TFMessage", [(0, empty_tf), (1, empty_tf)])])
    with pytest.raises(ValueError, match="'/tf': the topic's messages hold no transforms"):
        load_rosbag(tf_path, "/tf")
    with pytest.raises(ValueError) as info:
        load_rosbag(pose_bag, "/tool_pose", start=5.0, end=6.0)
    message = str(info.value)
    assert f"bag {str(pose_bag)!r}, topic '/tool_pose': no message" in message
    assert "start=5.0, end=6.0" in message and "from 1.0 to 1.09 s" in message


def test_load_rosbag_missing_or_unreadable_bags(tmp_path, pose_bag):
    with pytest.raises(FileNotFoundError, match="bag '.*missing.bag': no such file"):
        load_rosbag(tmp_path / "missing.bag", "/pose")
    garbage = tmp_path / "garbage.bag"
    garbage.write_bytes(b"#ROSBAG V2.0\n" + bytes(range(256)) * 4)
    with pytest.raises(ValueError, match=f"bag {str(garbage)!r}: cannot read the bag"):
        load_rosbag(garbage, "/pose")
    truncated = tmp_path / "truncated.bag"
    truncated.write_bytes(pose_bag.read_bytes()[:300])
    with pytest.raises(ValueError, match=f"bag {str(truncated)!r}: cannot read the bag"):
        load_rosbag(truncated, "/tool_pose")
    text = tmp_path / "notes.txt"
    text.write_text("not a bag\n")
    with pytest.raises(ValueError, match="'.*notes.txt': not a ROS bag"):
        load_rosbag(text, "/pose")
    with pytest.raises(ValueError, match="a directory without metadata.yaml"):
        load_rosbag(tmp_path, "/pose")


def test_load_rosbag_refuses_a_bag_that_lost_messages(tmp_path, rng):
    store = typestore(2)
    msgs = [(ns, pose_stamped(store, ns, row))
            for ns, row in zip(stamps(8), random_poses(rng, 8))]
    path = write_bag(bag_path(tmp_path, "sqlite3"), "sqlite3",
                     [("/pose", "geometry_msgs/msg/PoseStamped", msgs)])
    with sqlite3.connect(path / f"{path.name}.db3") as db:
        db.execute("DELETE FROM messages WHERE id > 5")
    with pytest.raises(ValueError, match=f"bag {str(path)!r}, topic '/pose': the bag's index "
                       "lists 8 messages on the topic but only 5 could be read"):
        load_rosbag(path, "/pose")


def test_load_rosbag_ros2_file_instead_of_directory(tmp_path, rng):
    store = typestore(2)
    row = random_poses(rng, 1)[0]
    path = write_bag(bag_path(tmp_path, "mcap"), "mcap",
                     [("/p", "geometry_msgs/msg/PoseStamped", [(0, pose_stamped(store, 1, row))])])
    with pytest.raises(ValueError, match=f"pass the bag directory {str(path)!r} instead"):
        load_rosbag(path / f"{path.name}.mcap", "/p")
    (path / f"{path.name}.mcap").unlink()
    with pytest.raises(ValueError, match=f"bag {str(path)!r}: cannot read the bag .*missing"):
        load_rosbag(path, "/p")


def test_load_rosbag_frames_on_poses_and_franka_states(tmp_path, rng):
    store = typestore(1)
    poses = random_poses(rng, 6)
    frames = ["world", "world", "camera", "world", "camera", "world"]
    state = franka_state(store, 0, np.eye(4))
    path = write_bag(tmp_path / "frames.bag", "ros1", [
        ("/pose", "geometry_msgs/msg/PoseStamped",
         [(ns, pose_stamped(store, ns, row, frame)) for ns, row, frame in
          zip(stamps(6, 10**9), poses, frames)]),
        ("/state", FRANKA_STATE, [(0, state)]),
    ])
    with pytest.raises(ValueError, match=r"ambiguous frames: the topic holds several "
                       r"header.frame_ids: 'camera' \(2 messages\), 'world' \(4 messages\)"):
        load_rosbag(path, "/pose")
    world = load_rosbag(path, "/pose", frame_id="world")
    keep = [k for k, frame in enumerate(frames) if frame == "world"]
    np.testing.assert_array_equal(world.data, check_trajectory(poses[keep], layout="pose")[0])
    np.testing.assert_array_equal(world.times, [1.0 + k / 100 for k in keep])
    with pytest.raises(ValueError, match="'/pose': child_frame_id selects transforms"):
        load_rosbag(path, "/pose", child_frame_id="tool")
    for option in ("frame_id", "child_frame_id"):
        with pytest.raises(ValueError, match="'/state': frame_id and child_frame_id select"):
            load_rosbag(path, "/state", **{option: "world"})


def test_load_rosbag_bad_values_in_messages(tmp_path, rng):
    store = typestore(1)
    poses = random_poses(rng, 5)
    unset = poses.copy()
    unset[2, 3:] = 0.0  # an orientation left at its default
    nan_tail = poses.copy()
    nan_tail[4] = np.nan  # would be taken for NaN padding if not checked
    path = write_bag(tmp_path / "values.bag", "ros1", [
        (name, "geometry_msgs/msg/PoseStamped",
         [(ns, pose_stamped(store, ns, row)) for ns, row in zip(stamps(5, 10**9), rows)])
        for name, rows in [("/unset", unset), ("/nan", nan_tail)]
    ])
    with pytest.raises(ValueError, match="'/unset' has a zero-norm quaternion at sample 2"):
        load_rosbag(path, "/unset")
    with pytest.raises(ValueError, match="'/nan': message 4 holds a NaN or inf value"):
        load_rosbag(path, "/nan")


@pytest.mark.parametrize("kwargs, error, match", [
    ({"path": 3}, TypeError, "path must be a str or path-like, got int"),
    ({"topic": None}, TypeError, "topic must be a str, got NoneType"),
    ({"topic": ""}, ValueError, "topic must be a non-empty topic name"),
    ({"frame_id": 1}, TypeError, "frame_id must be None or a str, got int"),
    ({"child_frame_id": b"x"}, TypeError, "child_frame_id must be None or a str, got bytes"),
    ({"start": "0"}, TypeError, "start must be None or a time in seconds"),
    ({"end": True}, TypeError, "end must be None or a time in seconds .*got bool"),
    ({"start": float("nan")}, ValueError, "start must be finite, got nan"),
    ({"start": 2.0, "end": 1.0}, ValueError, r"start \(2.0\) must be <= end \(1.0\)"),
    ({"quaternion_order": "wxzy"}, ValueError, "quaternion_order must be one of"),
])
def test_load_rosbag_argument_errors(pose_bag, kwargs, error, match):
    arguments = {"path": pose_bag, "topic": "/tool_pose", **kwargs}
    with pytest.raises(error, match=match):
        load_rosbag(**arguments)


# --------------------------------------------------------------------------
# the optional dependency and the shipped message definitions


def test_load_rosbag_without_rosbags_names_the_extra(monkeypatch, pose_bag):
    for name in [m for m in sys.modules if m == "rosbags" or m.startswith("rosbags.")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "rosbags", None)
    rosbag_module.typestore.cache_clear()
    try:
        with pytest.raises(ImportError, match=r"pip install 'skpih\[ros\]'"):
            load_rosbag(pose_bag, "/tool_pose")
        with pytest.raises(ImportError, match="rosbags"):
            read_bag_entry(pose_bag, "/tool_pose")
    finally:
        rosbag_module.typestore.cache_clear()


def test_import_skpih_does_not_import_rosbags():
    code = ("import sys, skpih, skpih.datasets; from skpih.datasets import load_rosbag; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'rosbags'))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_typestore_registers_the_shipped_franka_definitions():
    for version in (1, 2):
        store = typestore(version)
        fields = dict(store.fielddefs[FRANKA_STATE][1])
        assert fields["O_T_EE"] == (3, ((1, ("float64", 0)), 16))
        assert fields["current_errors"] == (2, "franka_msgs/msg/Errors")
        assert "franka_msgs/msg/Errors" in store.types
        assert "tf2_msgs/msg/TFMessage" in store.types
    # md5 of franka_msgs/FrankaState as franka_ros 0.10's generated code
    # (rosserial header) states it: the shipped files are that definition
    assert typestore(1).generate_msgdef(FRANKA_STATE)[1] == "431567d5df6caf4e4dd7385f25cb71ee"


def test_msg_files_are_declared_package_data():
    tomllib = pytest.importorskip("tomllib")  # Python >= 3.11
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = config["tool"]["setuptools"]["package-data"]["skpih.datasets"]
    package = ROOT / "skpih" / "datasets"
    shipped = {p.relative_to(package).as_posix() for pattern in patterns
               for p in package.glob(pattern)}
    assert shipped == {"msg/FrankaState.msg", "msg/Errors.msg"}
    extras = config["project"]["optional-dependencies"]
    assert any(req.startswith("rosbags") for req in extras["ros"])
    assert any(req.startswith("rosbags") for req in extras["test"])


# --------------------------------------------------------------------------
# a manifest that lists bags


def _bag_manifest(root, rows, extra=()):
    header = ["file", "label", "kind", "topic", "frame_id", "child_frame_id",
              "start", "end", *extra]
    lines = [",".join(header)] + [",".join(map(str, row)) for row in rows]
    (root / "manifest.csv").write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("fmt", FORMATS)
def test_a_manifest_listing_bags_reads_what_the_csv_path_reads(tmp_path, rng, fmt):
    tool, camera = random_poses(rng, 30), random_poses(rng, 30)
    demo = random_poses(rng, 60)
    root = tmp_path / "db"
    root.mkdir()
    tf_bag(root, fmt, tool, camera)
    tf_name = bag_path(root, fmt).name
    store = typestore(ros_version(fmt))
    msgs = [(ns, pose_stamped(store, ns, row, seq=k))
            for k, (ns, row) in enumerate(zip(stamps(60), demo))]
    write_bag(bag_path(root, fmt, "recording"), fmt,
              [("/pose", "geometry_msgs/msg/PoseStamped", msgs)])
    rec_name = bag_path(root, fmt, "recording").name
    save_trajectory_directory(tmp_path / "csv", [camera], ["C"])
    with open(tmp_path / "csv" / "manifest.csv", newline="") as manifest:
        written = next(csv.DictReader(manifest))["file"]  # the file it wrote
    (root / "csv_demo.csv").write_bytes((tmp_path / "csv" / written).read_bytes())
    _bag_manifest(root, [
        (tf_name, "A", "correction", "/tf", "", "tool", "", "", "ana"),
        (tf_name, "B", "correction", "/tf", "world", "camera", "", "", "ben"),
        (rec_name, "D", "correction", "/pose", "", "", "", "0.295", "ana"),
        (rec_name, "D", "correction", "/pose", "", "", "0.3", "", "ana"),
        (rec_name, "D", "error", "/pose", "", "", "0.1", "0.2", ""),
        ("csv_demo.csv", "C", "correction", "", "", "", "", "", "ben"),
    ], extra=("operator",))
    back = load_trajectory_directory(root)
    reference = via_csv(tmp_path, [tool, camera, demo[:30], demo[30:], camera])
    assert back.target.tolist() == ["A", "B", "D", "D", "C"]
    for i in range(5):
        np.testing.assert_array_equal(back.data[i], reference.data[i])
    all_times = np.array(stamps(60)) / 1e9
    np.testing.assert_array_equal(back.times[2], all_times[:30])
    np.testing.assert_array_equal(back.times[3], all_times[30:])
    np.testing.assert_array_equal(back.error_trajectories["D"],
                                  via_csv(tmp_path, [demo[10:21]]).data[0])
    assert back.frame["operator"].tolist() == ["ana", "ben", "ana", "ana", "ben"]
    assert back.frame["topic"].tolist()[:2] == ["/tf", "/tf"]
    assert back.frame["n_samples"].tolist() == [30, 30, 30, 30, 30]


def test_bag_rows_are_checked_before_any_read(tmp_path, rng):
    root = tmp_path / "db"
    root.mkdir()
    tf_bag(root, "ros1", random_poses(rng, 5), random_poses(rng, 5))
    name = bag_path(root, "ros1").name
    (root / "a.csv").write_text("t,x,y,z\n0.0,1.0,2.0,3.0\n")
    (root / "empty").mkdir()
    cases = [
        ([(name, "A", "correction", "", "", "tool", "", "")],
         "is a ROS bag, so the row needs a 'topic'"),
        ([("a.csv", "A", "correction", "/tf", "", "", "", "")],
         "'a.csv' is not a ROS bag, but the row has topic='/tf'"),
        ([(name, "A", "correction", "/tf", "", "tool", "soon", "")],
         "column 'start': cannot parse 'soon' as a time in seconds"),
        ([(name, "A", "correction", "/tf", "", "tool", "", ""),
          (name, "B", "correction", "/tf", "", "tool", "", "")],
         r"is listed twice \(lines 2 and 3\)"),
        ([("empty", "A", "correction", "/tf", "", "", "", "")],
         "is a directory without metadata.yaml"),
    ]
    for rows, match in cases:
        _bag_manifest(root, rows)
        with pytest.raises(ValueError, match=match):
            load_trajectory_directory(root)
    _bag_manifest(root, [(name, "A", "correction", "/tf", "", "gripper", "", "")])
    with pytest.raises(ValueError, match="no message matches child_frame_id='gripper'") as info:
        load_trajectory_directory(root, unlisted="ignore")
    assert name in str(info.value)


def test_bag_poses_and_position_files_do_not_mix(tmp_path, rng):
    root = tmp_path / "db"
    root.mkdir()
    tf_bag(root, "ros1", random_poses(rng, 5), random_poses(rng, 5))
    name = bag_path(root, "ros1").name
    (root / "a.csv").write_text("t,x,y,z\n0.0,1.0,2.0,3.0\n")
    _bag_manifest(root, [(name, "A", "correction", "/tf", "", "tool", "", ""),
                         ("a.csv", "B", "correction", "", "", "", "", "")])
    with pytest.raises(ValueError, match="'a.csv' .* holds positions .* holds poses"):
        load_trajectory_directory(root)
    positions = load_trajectory_directory(root, layout="position")
    assert positions.layout == "position" and positions.data[0].shape == (5, 3)
