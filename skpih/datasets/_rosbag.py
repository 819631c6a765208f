"""Reading pose trajectories from ROS bags (ROS 1 ``.bag``, ROS 2 sqlite3/MCAP).

The bags are read with the pure-Python ``rosbags`` library (no ROS
installation), an optional dependency: ``pip install 'skpih[ros]'``. It is
imported inside the functions, so ``import skpih`` never needs it.

Supported message types, and the pose each message gives:

``geometry_msgs/msg/PoseStamped``
    ``pose`` in the frame ``header.frame_id``.
``geometry_msgs/msg/TransformStamped``
    ``transform``: the pose of ``child_frame_id`` in ``header.frame_id``.
``tf2_msgs/msg/TFMessage``
    each of its ``transforms`` as above; one parent/child frame pair is
    selected.
``franka_msgs/msg/FrankaState``
    ``O_T_EE``: the end effector in the robot's base frame, a 4x4
    homogeneous matrix in column-major order (``o_t_ee`` in the layout of
    early franka_ros2 releases is accepted too). The type is registered from
    the ``.msg`` files shipped in ``skpih/datasets/msg`` (franka_ros 0.10)
    for bags that do not embed their message definitions.

Time stamps are the messages' ``header.stamp`` in seconds. :func:`read_bag_entry`
reads one (bag, topic, frames, start, end) entry for other readers (such as a
manifest reader); :func:`load_rosbag` is the public function.
"""

import math
import os
from numbers import Real
from pathlib import Path

import numpy as np
from sklearn.utils import Bunch

from .._utils.params import QUATERNION_ORDERS
from .._utils.validation import check_trajectory, to_user_order
from ._manifest import check_position_unit, in_metres
from ._rosbag_messages import (  # noqa: F401  (re-exported)
    FRANKA_ERRORS,
    FRANKA_STATE,
    MESSAGE_TYPES,
    MSG_FILES,
    NS_PER_S,
    POSE_STAMPED,
    ROS_EXTRA_HINT,
    TF_MESSAGE,
    TF_MESSAGE_MSG,
    TRANSFORM_ATOL,
    TRANSFORM_STAMPED,
    import_rosbags,
    pose_from_column_major,
    shipped_msg_text,
    typestore,
)

__all__ = [
    "MESSAGE_TYPES",
    "ROS_EXTRA_HINT",
    "load_rosbag",
    "read_bag_entry",
    "pose_from_column_major",
    "typestore",
]

def check_frame(value, name):
    if value is not None and not isinstance(value, str):
        raise TypeError(f"{name} must be None or a str, got {type(value).__name__}.")
    return value


def check_time(value, name):
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Real):
        raise TypeError(
            f"{name} must be None or a time in seconds (a real number), got "
            f"{type(value).__name__}."
        )
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}.")
    return value


def check_arguments(path, topic, frame_id, child_frame_id, start, end):
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path must be a str or path-like, got {type(path).__name__}.")
    if not isinstance(topic, str):
        raise TypeError(f"topic must be a str, got {type(topic).__name__}.")
    if not topic:
        raise ValueError("topic must be a non-empty topic name, e.g. '/pose'.")
    check_frame(frame_id, "frame_id")
    check_frame(child_frame_id, "child_frame_id")
    start, end = check_time(start, "start"), check_time(end, "end")
    if start is not None and end is not None and start > end:
        raise ValueError(f"start ({start!r}) must be <= end ({end!r}).")
    return Path(path), start, end


def bag_kind(path, where):
    """1 for a ROS 1 ``.bag`` file, 2 for a ROS 2 bag directory."""
    if not path.exists():
        raise FileNotFoundError(f"{where}: no such file or directory.")
    if path.is_dir():
        if not (path / "metadata.yaml").is_file():
            raise ValueError(
                f"{where}: a directory without metadata.yaml; a ROS 2 bag is the "
                "directory that holds metadata.yaml and the .db3/.mcap files, a "
                "ROS 1 bag a .bag file."
            )
        return 2
    if path.suffix == ".bag":
        return 1
    hint = ""
    if path.suffix in (".db3", ".mcap") and (path.parent / "metadata.yaml").is_file():
        hint = f"; pass the bag directory {str(path.parent)!r} instead"
    raise ValueError(
        f"{where}: not a ROS bag (a ROS 1 bag is a .bag file, a ROS 2 bag the "
        f"directory that holds metadata.yaml){hint}."
    )


def stamp_ns(header):
    return int(header.stamp.sec) * NS_PER_S + int(header.stamp.nanosec)


def vector(v):
    return [v.x, v.y, v.z]


def quaternion(q):
    return [q.w, q.x, q.y, q.z]


def franka_matrix(msg, where, index):
    for field in ("O_T_EE", "o_t_ee"):
        value = getattr(msg, field, None)
        if value is not None:
            break
    values = np.asarray(value, dtype=np.float64) if value is not None else None
    if values is None or values.shape != (16,):
        fields = [f for f in getattr(msg, "__dataclass_fields__", {}) if not f.startswith("__")]
        raise ValueError(
            f"{where}: message {index}: this bag's franka_msgs/msg/FrankaState "
            f"has no 16-element O_T_EE field (its fields: {', '.join(fields)})."
        )
    return values


def decode_samples(raws, msgtype, store, ros_version, shipped, where):
    """Decode the topic's messages into (stamp_ns, frame pair, index, values).

    ``shipped``: the bag embeds no definition of ``msgtype``, ``store`` holds
    the standard types and the shipped ``.msg`` files.
    """
    deserialize = store.deserialize_cdr if ros_version == 2 else store.deserialize_ros1
    samples = []
    for index, raw in enumerate(raws):
        try:
            msg = deserialize(raw, msgtype)
        except Exception as exc:  # rosbags' SerdeError, or struct/index errors
            hint = ""
            if shipped:
                hint = (
                    f"; the bag embeds no definition of {msgtype}, and its messages do "
                    "not have the layout of the definition skpih uses then"
                )
                if msgtype == FRANKA_STATE:
                    hint += " (franka_ros 0.10, skpih/datasets/msg/FrankaState.msg)"
            raise ValueError(
                f"{where}: cannot decode message {index} as {msgtype} "
                f"({type(exc).__name__}: {exc}){hint}."
            ) from exc
        if msgtype == POSE_STAMPED:
            samples.append((stamp_ns(msg.header), (msg.header.frame_id, None), index,
                            vector(msg.pose.position) + quaternion(msg.pose.orientation)))
        elif msgtype == FRANKA_STATE:
            samples.append((stamp_ns(msg.header), (None, None), index,
                            franka_matrix(msg, where, index)))
        else:
            transforms = [msg] if msgtype == TRANSFORM_STAMPED else msg.transforms
            for tf in transforms:
                samples.append((
                    stamp_ns(tf.header), (tf.header.frame_id, tf.child_frame_id), index,
                    vector(tf.transform.translation) + quaternion(tf.transform.rotation),
                ))
    return samples


def select_frames(samples, msgtype, frame_id, child_frame_id, where):
    """The samples of the one frame (pair) that the options select."""
    if msgtype == FRANKA_STATE:
        return samples, (None, None)
    counts = {}
    for _, pair, _, _ in samples:
        counts[pair] = counts.get(pair, 0) + 1
    matching = [
        pair for pair in counts
        if (frame_id is None or pair[0] == frame_id)
        and (child_frame_id is None or pair[1] == child_frame_id)
    ]
    if msgtype == POSE_STAMPED:
        listing = ", ".join(f"{p[0]!r} ({counts[p]} messages)" for p in sorted(counts))
        what, options = "header.frame_id", "frame_id"
    else:
        listing = ", ".join(
            f"{p[0]!r} -> {p[1]!r} ({counts[p]} transforms)" for p in sorted(counts)
        )
        what, options = "parent -> child frame pair", "frame_id and/or child_frame_id"
    asked = ", ".join(
        f"{name}={value!r}"
        for name, value in (("frame_id", frame_id), ("child_frame_id", child_frame_id))
        if value is not None
    )
    if not matching:
        raise ValueError(
            f"{where}: no message matches {asked}; the topic holds the "
            f"{what}(s) {listing}."
        )
    if len(matching) > 1:
        chosen = f"{asked} matches" if asked else "the topic holds"
        raise ValueError(
            f"{where}: ambiguous frames: {chosen} several {what}s: {listing}; "
            f"choose one with {options}."
        )
    pair = matching[0]
    return [s for s in samples if s[1] == pair], pair


def check_increasing(stamps, indices, where):
    steps = np.diff(stamps)
    if steps.size and not (steps > 0).all():
        k = int(np.flatnonzero(steps <= 0)[0])
        before, after = int(stamps[k]) / NS_PER_S, int(stamps[k + 1]) / NS_PER_S
        problem = "duplicate header stamp" if steps[k] == 0 else "header stamp goes backwards"
        hint = " (header stamps left unset by the publisher?)" if stamps[k + 1] == 0 else ""
        raise ValueError(
            f"{where}: {problem} at message {int(indices[k + 1])} (t = {before!r} s, "
            f"then {after!r} s){hint}; the header stamps of the topic's messages (of "
            "the selected frames) must be strictly increasing in the order of the bag."
        )


def open_topic(rb, path, topic, ros_version, bag, where):
    """Raw messages of ``topic``, its type and the typestore to decode them.

    Only the reading is inside the ``try``: any error of ``rosbags`` becomes
    one that names the bag; problems of the topic are raised after it.
    """
    default = typestore(ros_version)
    try:
        with rb.AnyReader([path], default_typestore=default) as reader:
            topics = {
                name: (info.msgtype, info.msgcount, sorted({c.msgtype for c in info.connections}))
                for name, info in reader.topics.items()
            }
            info = reader.topics.get(topic)
            raws, store, shipped = None, None, False
            if info is not None and info.msgtype in MESSAGE_TYPES:
                # a bag that embeds the definition decodes with it; otherwise
                # (ROS 2 bags before Iron) with the standard types and the
                # shipped .msg files (rosbags < 0.11: msgdef is the text itself)
                shipped = not any(getattr(c.msgdef, "data", c.msgdef) for c in info.connections)
                own = not shipped and info.msgtype in reader.typestore.types
                store = reader.typestore if own else default
                raws = [bytes(raw) for _, _, raw in reader.messages(connections=info.connections)]
    except FileNotFoundError as exc:
        raise FileNotFoundError(f"{bag}: cannot read the bag ({exc}).") from exc
    except OSError as exc:
        raise type(exc)(f"{bag}: cannot read the bag ({exc}).") from exc
    except Exception as exc:  # rosbags' reader errors; corrupt files raise many types
        raise ValueError(f"{bag}: cannot read the bag ({type(exc).__name__}: {exc}).") from exc
    if info is None:
        alternative = "/" + topic if not topic.startswith("/") else None
        hint = f" (did you mean {alternative!r}?)" if alternative in topics else ""
        listing = ", ".join(
            f"{name!r} ({msgtype or 'several types: ' + ', '.join(types)}, {count} messages)"
            for name, (msgtype, count, types) in sorted(topics.items())
        ) or "none"
        raise ValueError(
            f"{bag}: no topic {topic!r}{hint}; the bag holds the topics {listing}."
        )
    if info.msgtype not in MESSAGE_TYPES:
        found = (
            "several message types: " + ", ".join(topics[topic][2])
            if info.msgtype is None else f"messages of type {info.msgtype}"
        )
        raise ValueError(
            f"{where}: the topic carries {found}; load_rosbag reads "
            f"{', '.join(MESSAGE_TYPES)}."
        )
    if len(raws) < info.msgcount:
        raise ValueError(
            f"{where}: the bag's index lists {info.msgcount} messages on the topic "
            f"but only {len(raws)} could be read (a damaged bag, or an old rosbags: "
            "pip install -U rosbags)."
        )
    return raws, info.msgtype, store, shipped


def read_poses(path, topic, frame_id=None, child_frame_id=None, start=None, end=None,
               position_unit="m"):
    """Read one pose trajectory from a bag: the work of :func:`load_rosbag`.

    Returns
    -------
    times : ndarray of shape (n,)
    pose : ndarray of shape (n, 7)
        Internal form (unit, sign-continuous quaternions, scalar first).
    info : dict
        ``msgtype``, ``frame_id``, ``child_frame_id``, ``where``.
    """
    path, start, end = check_arguments(path, topic, frame_id, child_frame_id, start, end)
    check_position_unit(position_unit)
    rb = import_rosbags()
    bag = f"bag {str(path)!r}"
    where = f"{bag}, topic {topic!r}"
    ros_version = bag_kind(path, bag)
    raws, msgtype, store, shipped = open_topic(rb, path, topic, ros_version, bag, where)
    if msgtype == FRANKA_STATE and (frame_id is not None or child_frame_id is not None):
        raise ValueError(
            f"{where}: frame_id and child_frame_id select frames of {POSE_STAMPED}, "
            f"{TRANSFORM_STAMPED} and {TF_MESSAGE} messages; the O_T_EE of "
            f"{FRANKA_STATE} is always the end effector in the robot's base frame."
        )
    if msgtype == POSE_STAMPED and child_frame_id is not None:
        raise ValueError(
            f"{where}: child_frame_id selects transforms ({TRANSFORM_STAMPED}, "
            f"{TF_MESSAGE}); {POSE_STAMPED} messages have only a frame_id."
        )
    if not raws:
        raise ValueError(f"{where}: the topic holds no messages.")
    samples = decode_samples(raws, msgtype, store, ros_version, shipped, where)
    if not samples:
        raise ValueError(f"{where}: the topic's messages hold no transforms.")
    samples, (parent, child) = select_frames(samples, msgtype, frame_id, child_frame_id, where)
    stamps = np.array([s[0] for s in samples], dtype=np.int64)
    indices = np.array([s[2] for s in samples])
    check_increasing(stamps, indices, where)
    # int / int is correctly rounded: the float nearest to the exact stamp
    times = np.array([int(ns) / NS_PER_S for ns in stamps])
    keep = np.ones(len(times), dtype=bool)
    if start is not None:
        keep &= times >= start
    if end is not None:
        keep &= times <= end
    if not keep.any():
        raise ValueError(
            f"{where}: no message has a header stamp t with start <= t <= end "
            f"(start={start!r}, end={end!r}); the stamps run from "
            f"{float(times[0])!r} to {float(times[-1])!r} s."
        )
    rows = np.array([s[3] for s, kept in zip(samples, keep) if kept], dtype=np.float64)
    times, indices = times[keep], indices[keep]
    if msgtype == FRANKA_STATE:
        rows = pose_from_column_major(rows, f"{where}, O_T_EE", indices=indices)
    bad = np.flatnonzero(~np.isfinite(rows).all(axis=1))
    if bad.size:
        raise ValueError(f"{where}: message {int(indices[bad[0]])} holds a NaN or inf value.")
    pose, _ = check_trajectory(in_metres(rows, position_unit), layout="pose", name=where)
    return times, pose, {
        "msgtype": msgtype,
        "frame_id": parent,
        "child_frame_id": child,
        "where": where,
    }


def read_bag_entry(path, topic, frame_id=None, child_frame_id=None, start=None, end=None,
                   position_unit="m"):
    """Read one bag entry (bag, topic, frames, time range) for other readers.

    The building block for a manifest that lists bags: same arguments and
    errors as :func:`load_rosbag`.

    Returns
    -------
    times : ndarray of shape (n,)
        Header stamps in seconds, strictly increasing.
    pose : ndarray of shape (n, 7)
        ``x, y, z, qw, qx, qy, qz``, already through the package's converter
        (unit, sign-continuous quaternions).
    """
    times, pose, _ = read_poses(path, topic, frame_id, child_frame_id, start, end,
                                position_unit)
    return times, pose


def load_rosbag(path, topic, *, frame_id=None, child_frame_id=None, start=None,
                end=None, quaternion_order="wxyz", position_unit="m"):
    """Load a pose trajectory from a ROS 1 or ROS 2 bag.

    Reads one topic with the pure-Python ``rosbags`` library (no ROS
    installation; ``pip install 'skpih[ros]'``). ROS 1 ``.bag`` files and
    ROS 2 bags with sqlite3 or MCAP storage are read; a bag's embedded
    message definitions are used when present.

    Parameters
    ----------
    path : str or path-like
        A ROS 1 ``.bag`` file, or a ROS 2 bag: the directory that holds
        ``metadata.yaml``.
    topic : str
        The topic, e.g. ``"/franka_state_controller/franka_states"``. Its
        messages are one of

        * ``geometry_msgs/msg/PoseStamped``: ``pose`` in ``header.frame_id``;
        * ``geometry_msgs/msg/TransformStamped``: ``transform``, the pose of
          ``child_frame_id`` in ``header.frame_id``;
        * ``tf2_msgs/msg/TFMessage``: its ``transforms``, as above (e.g.
          ``/tf``); one frame pair is selected, see ``frame_id``;
        * ``franka_msgs/msg/FrankaState``: ``O_T_EE``, the end effector in the
          robot's base frame (a column-major 4x4 matrix).

        Transforms are taken as recorded: chains of frames are not composed.
    frame_id : str, default=None
        Select the messages or transforms whose ``header.frame_id`` (the
        parent frame) is this. ``None`` accepts any, but the selection must
        then hold one frame (pair) only.
    child_frame_id : str, default=None
        For transforms: select those whose ``child_frame_id`` is this. With
        ``frame_id``, the parent/child pair must be unique on the topic.
    start, end : float, default=None
        Keep the samples with ``start <= t <= end`` (seconds, the clock of the
        header stamps), e.g. to pick one demonstration out of a recording.
    quaternion_order : {"wxyz", "xyzw"}, default="wxyz"
        Order of the quaternion components in the returned ``data``.
    position_unit : {"m", "cm", "mm"}, default="m"
        The unit of the recorded positions (ROS messages hold metres); they
        are returned in metres (divided by 100 or 1,000).

    Returns
    -------
    bag : sklearn.utils.Bunch
        Dictionary-like object with the attributes

        data : ndarray of shape (n_samples, 7)
            One pose trajectory, ready to be put in a list ``X``: ``x, y,
            z`` (metres), then the unit, sign-continuous quaternion in
            ``quaternion_order``.
        times : ndarray of shape (n_samples,)
            The header stamps in seconds, strictly increasing, as in the bag
            (not shifted to 0): the form of the ``times`` entries of
            :func:`load_trajectory_directory`.
        topic, msgtype : str
            The topic read and its message type.
        frame_id : str or None
            The parent frame of the poses (``header.frame_id``); ``None``
            for ``FrankaState``, whose frame is the robot base.
        child_frame_id : str or None
            The child frame of transforms; ``None`` for other messages.
        path : str
            The bag.
        DESCR : str
            A description of what was read.

    Raises
    ------
    ImportError
        If ``rosbags`` is not installed; the message names the extra.
    FileNotFoundError
        If ``path`` does not exist.
    ValueError
        With the bag and topic named (messages are numbered from 0 in the
        order of the bag): a path that is not a bag, a bag that cannot be
        read or yields fewer messages than its index lists, an unknown topic
        (the message lists the bag's topics and their types), an unsupported
        message type, frame options that match nothing or more than one frame
        (pair) (the message lists the topic's frames), header stamps that are
        not strictly increasing, a topic or ``start``/``end`` range without
        messages, an ``O_T_EE`` that is not a homogeneous transform, a NaN or
        zero quaternion.
    TypeError
        For arguments of the wrong type.

    See Also
    --------
    load_trajectory_directory : Read a directory of CSV/NumPy trajectories.

    Notes
    -----
    Stamps are converted from integer nanoseconds with one correctly rounded
    division; as floats of epoch seconds they resolve about 0.2 µs.
    ``franka_msgs`` is not a standard package: bags that embed no message
    definitions (ROS 2 sqlite3 bags before Iron) are decoded with the
    franka_ros 0.10 ``FrankaState.msg`` and ``Errors.msg`` shipped in
    ``skpih/datasets/msg``; messages of another layout fail to decode with
    a clear error.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from rosbags.rosbag1 import Writer
    >>> from rosbags.typesys import Stores, get_typestore
    >>> from skpih.datasets import load_rosbag
    >>> store = get_typestore(Stores.ROS1_NOETIC)
    >>> T = store.types
    >>> def pose_stamped(k):
    ...     stamp = T["builtin_interfaces/msg/Time"](sec=100, nanosec=k * 10_000_000)
    ...     header = T["std_msgs/msg/Header"](seq=k, stamp=stamp, frame_id="world")
    ...     pose = T["geometry_msgs/msg/Pose"](
    ...         position=T["geometry_msgs/msg/Point"](x=0.4, y=0.0, z=0.3 - 0.01 * k),
    ...         orientation=T["geometry_msgs/msg/Quaternion"](x=1.0, y=0.0, z=0.0, w=0.0))
    ...     return T["geometry_msgs/msg/PoseStamped"](header=header, pose=pose)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = Path(tmp) / "demo.bag"
    ...     with Writer(path) as writer:
    ...         conn = writer.add_connection("/tool_pose", "geometry_msgs/msg/PoseStamped",
    ...                                      typestore=store)
    ...         for k in range(5):
    ...             writer.write(conn, 100 * 10**9 + k * 10**7,
    ...                          store.serialize_ros1(pose_stamped(k), conn.msgtype))
    ...     bag = load_rosbag(path, "/tool_pose", start=100.01, end=100.03)
    >>> bag.data.shape, bag.times.tolist(), bag.frame_id
    ((3, 7), [100.01, 100.02, 100.03], 'world')
    >>> bag.data[0].tolist()
    [0.4, 0.0, 0.29, 0.0, 1.0, 0.0, 0.0]
    """
    if quaternion_order not in QUATERNION_ORDERS:
        raise ValueError(
            f"quaternion_order must be one of {QUATERNION_ORDERS}, got {quaternion_order!r}."
        )
    times, pose, info = read_poses(path, topic, frame_id, child_frame_id, start, end,
                                   position_unit)
    frames = ""
    if info["child_frame_id"] is not None:
        frames = f", frame {info['frame_id']!r} -> {info['child_frame_id']!r}"
    elif info["frame_id"] is not None:
        frames = f", frame {info['frame_id']!r}"
    return Bunch(
        data=to_user_order(pose, quaternion_order),
        times=times,
        topic=topic,
        msgtype=info["msgtype"],
        frame_id=info["frame_id"],
        child_frame_id=info["child_frame_id"],
        path=str(path),
        DESCR=(
            f"Pose trajectory read from {info['where']} ({info['msgtype']}{frames}): "
            f"{pose.shape[0]} samples from t = {float(times[0])!r} to "
            f"{float(times[-1])!r} s. "
            f"Poses x, y, z, then the quaternion in {quaternion_order!r} order."
        ),
    )
