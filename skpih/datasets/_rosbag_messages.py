"""ROS message types read by :mod:`skpih.datasets._rosbag` (private).

The ``rosbags`` import (an optional dependency), the typestores with Franka's
state message registered from the shipped ``.msg`` files, and the pose of a
column-major homogeneous transform (``O_T_EE``).
"""

import functools
from importlib import resources

import numpy as np
from scipy.spatial.transform import Rotation
from sklearn.utils import Bunch

POSE_STAMPED = "geometry_msgs/msg/PoseStamped"
TRANSFORM_STAMPED = "geometry_msgs/msg/TransformStamped"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
FRANKA_STATE = "franka_msgs/msg/FrankaState"
FRANKA_ERRORS = "franka_msgs/msg/Errors"
#: Message types :func:`load_rosbag` reads.
MESSAGE_TYPES = (POSE_STAMPED, TRANSFORM_STAMPED, TF_MESSAGE, FRANKA_STATE)
#: How to install the optional dependency, named by the ImportError.
ROS_EXTRA_HINT = "pip install 'skpih[ros]'"
#: ``.msg`` files shipped with the package: type name -> file name.
MSG_FILES = {FRANKA_ERRORS: "Errors.msg", FRANKA_STATE: "FrankaState.msg"}
#: O_T_EE must be a homogeneous transform with a rotation to this accuracy.
TRANSFORM_ATOL = 1e-6
NS_PER_S = 1_000_000_000
#: Definition of tf2_msgs/msg/TFMessage (identical in ROS 1 and ROS 2).
TF_MESSAGE_MSG = "geometry_msgs/TransformStamped[] transforms\n"


def import_rosbags():
    """The ``rosbags`` names this module uses, or an ImportError naming the extra."""
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    except ImportError as exc:
        raise ImportError(
            "load_rosbag needs the optional dependency 'rosbags' (a pure-Python "
            f"reader of ROS 1 and ROS 2 bags): {ROS_EXTRA_HINT} (or pip install "
            "rosbags)."
        ) from exc
    return Bunch(
        AnyReader=AnyReader,
        Stores=Stores,
        get_types_from_msg=get_types_from_msg,
        get_typestore=get_typestore,
    )


def shipped_msg_text(msgtype):
    """Text of a ``.msg`` file shipped in ``skpih/datasets/msg``."""
    return (resources.files("skpih.datasets") / "msg" / MSG_FILES[msgtype]).read_text(
        encoding="utf-8"
    )


@functools.lru_cache(maxsize=None)
def typestore(ros_version):
    """A rosbags typestore with the standard types and Franka's state message.

    Parameters
    ----------
    ros_version : {1, 2}
        ROS 1 (Noetic's types: a ``Header`` with ``seq``) or ROS 2 (Humble's).

    Returns
    -------
    typestore : rosbags.typesys.store.Typestore
        The distribution's standard types (plus ``tf2_msgs/msg/TFMessage``,
        missing from rosbags' Noetic store) and ``franka_msgs/msg/FrankaState``
        and ``franka_msgs/msg/Errors`` from the shipped ``.msg`` files. Used
        to decode bags that embed no message definitions and to write bags
        (tests, examples). Cached; do not register further types in it.
    """
    rb = import_rosbags()
    if ros_version not in (1, 2):
        raise ValueError(f"ros_version must be 1 or 2, got {ros_version!r}.")
    store = rb.get_typestore(rb.Stores.ROS1_NOETIC if ros_version == 1 else rb.Stores.ROS2_HUMBLE)
    types = {}
    for msgtype in MSG_FILES:
        types.update(rb.get_types_from_msg(shipped_msg_text(msgtype), msgtype))
    if TF_MESSAGE not in store.types:  # rosbags' Noetic store lacks tf2_msgs
        types.update(rb.get_types_from_msg(TF_MESSAGE_MSG, TF_MESSAGE))
    store.register(types)
    return store


def pose_from_column_major(matrices, where="O_T_EE", indices=None):
    """Poses from 4x4 homogeneous transforms stored column-major (libfranka).

    Parameters
    ----------
    matrices : array-like of shape (n, 16)
        Each row a transform ``T`` with ``T[r, c] = row[4 * c + r]``
        (column-major, as libfranka's ``O_T_EE``).
    where : str, default="O_T_EE"
        Prefix of error messages.
    indices : array-like of int, default=None
        Message numbers of the rows, for error messages (default: the rows'
        positions).

    Returns
    -------
    pose : ndarray of shape (n, 7)
        ``x, y, z`` (the translation column) and the rotation as a unit
        quaternion, scalar first (``qw, qx, qy, qz``), from scipy's
        :meth:`~scipy.spatial.transform.Rotation.from_matrix`; signs are
        scipy's (the package's converter makes them continuous).

    Raises
    ------
    ValueError
        If a row is not finite, or not a homogeneous transform (last row
        ``0, 0, 0, 1``, an orthonormal rotation with determinant +1, each
        within 1e-6): a row-major matrix has its translation in the last row
        and is refused.

    Examples
    --------
    >>> import numpy as np
    >>> T = np.eye(4)
    >>> T[:3, 3] = [0.3, 0.0, 0.5]
    >>> pose_from_column_major(T.ravel(order="F")[None, :]).round(3).tolist()
    [[0.3, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0]]
    """
    values = np.asarray(matrices, dtype=np.float64)
    if values.ndim != 2 or values.shape[1] != 16:
        raise ValueError(f"{where}: expected shape (n, 16), got {values.shape}.")
    number = (lambda k: int(k)) if indices is None else (lambda k: int(indices[k]))
    bad = np.flatnonzero(~np.isfinite(values).all(axis=1))
    if bad.size:
        raise ValueError(f"{where}: message {number(bad[0])} holds a NaN or inf value.")
    T = values.reshape(-1, 4, 4).transpose(0, 2, 1)
    R = T[:, :3, :3]
    last = np.abs(T[:, 3, :] - [0.0, 0.0, 0.0, 1.0]).max(axis=1)
    ortho = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
    det = np.linalg.det(R) if len(R) else np.empty(0)
    wrong = np.flatnonzero((last > TRANSFORM_ATOL) | (ortho > TRANSFORM_ATOL) | (det <= 0))
    if wrong.size:
        k = int(wrong[0])
        raise ValueError(
            f"{where}: message {number(k)} is not a homogeneous transform in column-major "
            f"order (last row {T[k, 3].tolist()}, rotation off orthonormal by "
            f"{float(ortho[k]):.3g}, determinant {float(det[k]):.6g}); expected a "
            "rotation and the translation in elements 12-14 (column-major, as "
            "libfranka's O_T_EE)."
        )
    if not len(T):
        return np.empty((0, 7))
    q = Rotation.from_matrix(R).as_quat()  # x, y, z, w
    return np.column_stack([T[:, :3, 3], q[:, [3, 0, 1, 2]]])
