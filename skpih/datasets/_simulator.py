"""Physical simulator of the peg-in-hole exception database.

The paper's database (12 error types x 10 human corrections, Franka arm,
100 Hz; Zenodo doi 10.5281/zenodo.7568592) cannot be downloaded here, so the
package ships a simulator of the same set-up as its default data.

Geometry (all positions in metres, in the robot's base frame):

* The hole frame has its origin at the centre of the hole entrance
  (:data:`HOLE_POSITION`), its axes parallel to the base frame, z up.
* The recorded pose is the robot's tool frame (the flange), not the peg tip.
  The peg is rigid, of length ``peg_length``, along the flange z axis:
  ``tip = flange + R @ (0, 0, peg_length)``.
* Inserted pose (the goal): the peg vertical, its tip
  :data:`INSERTION_DEPTH` below the hole entrance, the flange orientation
  :data:`GOAL_QUATERNION` (180 degrees about x: the flange z axis points
  down, as for a Franka arm holding a tool downwards). The flange sits
  ``peg_length`` above the tip.
* Error pose of a type with offsets ``(dx, dy, rx, ry, rz)``: the peg tip
  rests on the surface beside the hole at ``HOLE_POSITION + (dx, dy, 0)``,
  and the orientation is ``R_off * R_goal`` with ``R_off`` the extrinsic
  rotations about the hole frame's x, then y, then z axes by ``rx, ry, rz``.
  The flange sits ``peg_length`` up the tilted peg axis, so an orientation
  error moves the flange position as well.

Trajectories are sampled at ``sampling_rate``; each sample is
``(x, y, z, qw, qx, qy, qz)`` of the flange, the quaternion scalar first,
unit norm, sign-continuous and on the hemisphere of :data:`GOAL_QUATERNION`.
"""

from numbers import Integral, Real

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation
from sklearn.utils import Bunch

from .._validation import check_trajectory
from ..quaternion import from_scipy_order, multiply

__all__ = [
    "ERROR_TYPES",
    "HOLE_POSITION",
    "INSERTION_DEPTH",
    "GOAL_QUATERNION",
    "START_HEIGHT",
    "DEFAULT_RANDOM_STATE",
    "CORRECTION_MODES",
    "error_type_label",
    "make_peg_in_hole",
    "load_peg_in_hole",
]

#: Centre of the hole entrance in the base frame (m); origin of the hole frame.
HOLE_POSITION = (0.45, 0.0, 0.15)
#: Depth of the peg tip below the hole entrance in the inserted pose (m).
INSERTION_DEPTH = 0.02
#: Flange orientation in the inserted pose, scalar first: 180 deg about x.
GOAL_QUATERNION = (0.0, 1.0, 0.0, 0.0)
#: Height of the peg tip above the hole entrance at the start of an error
#: trajectory (m); the start orientation is the goal orientation.
START_HEIGHT = 0.08
#: Seed of the embedded default data set (the Zenodo record number).
DEFAULT_RANDOM_STATE = 7568592

#: The 12 error types: peg-tip offset ``dx, dy`` (mm) and orientation offset
#: ``rx, ry, rz`` (deg, about the hole frame's axes). The first two are the
#: types the paper names (Figure 2 and the type the RBF method misclassifies).
ERROR_TYPES = (
    (-10, 10, 0, 0, 0),
    (-10, 0, 0, 10, 0),
    (10, 0, 0, 0, 0),
    (0, -10, 0, 0, 0),
    (10, 10, 0, 0, 0),
    (-10, -10, 0, 0, 0),
    (10, -10, 0, 0, 0),
    (0, 10, 10, 0, 0),
    (0, -10, -10, 0, 0),
    (10, 0, 0, -10, 0),
    (-10, 0, 0, 0, 10),
    (10, 10, 0, 0, -10),
)

#: Correction strategies. ``lift``: lift the peg by 1-6 cm, move over the hole
#: (straightening it on the way), lower it to the entrance, insert.
#: ``slide``: slide the tip along the surface to the entrance keeping the
#: orientation, straighten the peg there, insert. ``rotate_first``: straighten
#: the peg about its resting tip, then slide, then insert. ``simultaneous``:
#: slide and straighten at once, then insert. The last two need an
#: orientation error (without one they are the same path as ``slide``).
CORRECTION_MODES = ("lift", "slide", "rotate_first", "simultaneous")

_MODE_WEIGHTS_ROTATED = (0.4, 0.2, 0.2, 0.2)
_MODE_WEIGHTS_UPRIGHT = (0.5, 0.5)
_DURATION_RANGE = (2.0, 8.0)     # total duration of a correction (s)
_DWELL_RANGE = (0.3, 1.0)        # operator holds still at start and end (s)
_MAX_DWELL_FRACTION = 0.4        # dwells take at most this share of a demo
_LIFT_RANGE = (0.01, 0.06)       # lift height of the "lift" mode (m)
_VIA_JITTER = 0.002              # std of the hand's via-point scatter (m)
_MAX_OVERLAP = 0.35              # overlap of blended free-space submovements
_TREMOR_POS_RANGE = (1e-4, 3e-4)  # RMS positional tremor per axis (m)
_TREMOR_ROT_RANGE = (0.1, 0.3)   # RMS orientational tremor per axis (deg)
_TREMOR_BAND = (0.2, 2.0)        # tremor frequency band (Hz)
_TREMOR_COMPONENTS = 8           # sinusoids per tremor channel
_ERROR_SPEEDS = (0.05, 20.0)     # robot's approach speed: m/s, deg/s
_ERROR_PRE_HEIGHT = 0.02         # approach waypoint above the error pose (m)
_ERROR_DWELL = 0.2               # robot at rest at both ends (s)


def _signed(value, name):
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Real):
        raise TypeError(
            f"{name} must be a whole number, got {type(value).__name__}."
        )
    if not float(value).is_integer():
        raise ValueError(
            f"{name} must be a whole number (labels encode whole mm and deg), "
            f"got {value}."
        )
    value = int(value)
    return "0" if value == 0 else f"{value:+d}"


def error_type_label(dx_mm, dy_mm, rx_deg, ry_deg, rz_deg):
    """Return the readable label of an error type.

    Parameters
    ----------
    dx_mm, dy_mm : int
        Offset of the peg tip from the hole centre along x and y (mm).
    rx_deg, ry_deg, rz_deg : int
        Orientation offset about the hole frame's x, y and z axes (deg).

    Returns
    -------
    label : str
        For example ``"x-10_y+10_rx0_ry0_rz0"``.

    Raises
    ------
    TypeError
        If an offset is not a real number.
    ValueError
        If an offset is not a whole number.

    Examples
    --------
    >>> error_type_label(-10, 0, 0, 10, 0)
    'x-10_y0_rx0_ry+10_rz0'
    """
    return (
        f"x{_signed(dx_mm, 'dx_mm')}_y{_signed(dy_mm, 'dy_mm')}"
        f"_rx{_signed(rx_deg, 'rx_deg')}_ry{_signed(ry_deg, 'ry_deg')}"
        f"_rz{_signed(rz_deg, 'rz_deg')}"
    )


_LABELS = tuple(error_type_label(*offsets) for offsets in ERROR_TYPES)


def _min_jerk(s):
    """Minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5 of ``s`` clipped to [0, 1]."""
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def _qexp(rotvec):
    """Scalar-first unit quaternions of rotation vectors ``(..., 3)``."""
    angle = np.linalg.norm(rotvec, axis=-1, keepdims=True)
    scale = np.where(angle > 0, np.sin(0.5 * angle) / np.where(angle > 0, angle, 1.0), 0.5)
    return np.concatenate([np.cos(0.5 * angle), scale * rotvec], axis=-1)


def _error_pose_parts(offsets):
    dx, dy, rx, ry, rz = offsets
    tip = np.asarray(HOLE_POSITION) + np.array([dx, dy, 0.0]) * 1e-3
    rot = Rotation.from_euler("xyz", [rx, ry, rz], degrees=True) * _goal_rotation()
    return tip, rot


def _goal_rotation():
    w, x, y, z = GOAL_QUATERNION
    return Rotation.from_quat([x, y, z, w])


def _goal_tip():
    return np.asarray(HOLE_POSITION) - np.array([0.0, 0.0, INSERTION_DEPTH])


def _to_pose(tip, quat, peg_length, offset=None, rot_noise=None):
    """Flange poses ``(n, 7)`` from peg-tip positions and flange quaternions
    (scalar first), with optional tremor of the flange: a positional offset
    and a small rotation (base frame) about the flange."""
    rotation = Rotation.from_quat(quat[:, [1, 2, 3, 0]])
    position = tip - rotation.apply(np.array([0.0, 0.0, peg_length]))
    quat = from_scipy_order(rotation.as_quat())
    if offset is not None:
        position = position + offset
    if rot_noise is not None:
        quat = multiply(_qexp(rot_noise), quat)
    quat[quat @ np.asarray(GOAL_QUATERNION) < 0] *= -1.0
    pose, _ = check_trajectory(np.hstack([position, quat]), layout="pose")
    return pose


def _timeline(vias, starts, durations, t):
    """Tip positions and flange quaternions of blended minimum-jerk moves.

    Submovement ``i`` moves from via pose ``i`` to via pose ``i + 1`` during
    ``[starts[i], starts[i] + durations[i]]``: the tip by the minimum-jerk
    profile, the orientation by slerp with the same profile (a rotation about
    the fixed axis of the relative rotation). Submovements may overlap; their
    displacements add up (superposition), and at the end of the last one the
    pose is exactly the last via pose.
    """
    tip = np.repeat(vias[0][0][None, :], t.size, axis=0)
    quat = np.repeat(from_scipy_order(vias[0][1].as_quat())[None, :], t.size, axis=0)
    for i, (start, duration) in enumerate(zip(starts, durations)):
        s = _min_jerk((t - start) / duration)[:, None]
        tip = tip + s * (vias[i + 1][0] - vias[i][0])
        step = (vias[i][1].inv() * vias[i + 1][1]).as_rotvec()
        if step.any():
            quat = multiply(quat, _qexp(s * step))
    return tip, quat


def _error_trajectory(offsets, sampling_rate, peg_length):
    """The robot's approach from the start pose to the error pose.

    A programmed motion: two minimum-jerk segments (start -> above the error
    pose -> error pose) at fixed speeds, with short rests at both ends and
    no tremor.
    """
    start = (np.asarray(HOLE_POSITION) + np.array([0.0, 0.0, START_HEIGHT]),
             _goal_rotation())
    tip, rot = _error_pose_parts(offsets)
    pre = (tip + np.array([0.0, 0.0, _ERROR_PRE_HEIGHT]), rot)
    vias = [start, pre, (tip, rot)]
    durations = np.array([_segment_cost(a, b, *_ERROR_SPEEDS)
                          for a, b in zip(vias[:-1], vias[1:])])
    starts = _ERROR_DWELL + np.concatenate(([0.0], np.cumsum(durations)[:-1]))
    total = 2 * _ERROR_DWELL + durations.sum()
    n_intervals = max(1, int(np.ceil(total * sampling_rate)))
    t = np.arange(n_intervals + 1) / sampling_rate
    tips, quats = _timeline(vias, starts, durations, t)
    return _to_pose(tips, quats, peg_length)


def _segment_cost(a, b, speed, angular_speed):
    """Nominal duration (s) of a move between via poses ``a`` and ``b``."""
    distance = np.linalg.norm(b[0] - a[0])
    angle = np.degrees((a[1].inv() * b[1]).magnitude())
    return 0.4 + distance / speed + angle / angular_speed


def _correction_vias(mode, offsets, rng):
    """Via poses of one correction and, per submovement, whether it may
    overlap the next one (only moves that do not end at the hole entrance
    before the insertion)."""
    err_tip, err_rot = _error_pose_parts(offsets)
    goal_rot = _goal_rotation()
    entrance = np.asarray(HOLE_POSITION, dtype=float)
    rotated = any(offsets[2:])
    vias = [(err_tip, err_rot)]
    if mode == "lift":
        height = rng.uniform(*_LIFT_RANGE)
        lifted = err_tip + np.array([*rng.normal(0.0, _VIA_JITTER, 2), height])
        over = entrance + np.array([
            *rng.normal(0.0, _VIA_JITTER, 2),
            height * rng.uniform(0.7, 1.2),
        ])
        vias += [(lifted, err_rot), (over, goal_rot), (entrance, goal_rot)]
        blend = [True, True, False]
    elif mode == "slide":
        vias.append((entrance, err_rot))
        blend = [False]
        if rotated:
            vias.append((entrance, goal_rot))
            blend = [True, False]
    elif mode == "rotate_first":
        vias += [(err_tip, goal_rot), (entrance, goal_rot)]
        blend = [True, False]
    else:  # simultaneous
        vias.append((entrance, goal_rot))
        blend = [False]
    vias.append((_goal_tip(), goal_rot))
    blend.append(False)
    return vias, blend


def _tremor(t, rms, rng, n_channels, sampling_rate):
    """Smooth band-limited noise: sums of random sinusoids in the tremor band
    (below 2 Hz: the arm's inertia filters physiological tremor), each channel
    scaled to the RMS ``rms``."""
    high = min(_TREMOR_BAND[1], 0.45 * sampling_rate)
    low = min(_TREMOR_BAND[0], 0.5 * high)
    shape = (n_channels, _TREMOR_COMPONENTS)
    freq = rng.uniform(low, high, shape)
    phase = rng.uniform(0.0, 2.0 * np.pi, shape)
    amp = rng.uniform(0.5, 1.0, shape)
    amp *= rms / np.sqrt(0.5 * (amp**2).sum(axis=1, keepdims=True))
    waves = amp[None] * np.sin(2.0 * np.pi * freq[None] * t[:, None, None] + phase[None])
    return waves.sum(axis=2)


def _n_intervals(rng, sampling_rate):
    low = int(np.ceil(_DURATION_RANGE[0] * sampling_rate))
    high = int(np.floor(_DURATION_RANGE[1] * sampling_rate))
    return int(np.clip(round(rng.uniform(*_DURATION_RANGE) * sampling_rate), low, high))


def _correction(mode, offsets, rng, sampling_rate, peg_length):
    """One kinesthetic correction from the error pose to the inserted pose."""
    vias, blend = _correction_vias(mode, offsets, rng)
    n_intervals = _n_intervals(rng, sampling_rate)
    total = n_intervals / sampling_rate
    dwell = rng.uniform(*_DWELL_RANGE, 2)
    dwell *= min(1.0, _MAX_DWELL_FRACTION * total / dwell.sum())
    cost = np.array([_segment_cost(a, b, 0.03, 12.0)
                     for a, b in zip(vias[:-1], vias[1:])])
    cost *= rng.uniform(0.7, 1.3, cost.size)
    overlap = np.where(blend, rng.uniform(0.0, _MAX_OVERLAP, cost.size), 0.0)
    span = (cost[:-1] * (1.0 - overlap[:-1])).sum() + cost[-1]
    durations = cost * (total - dwell.sum()) / span
    starts = dwell[0] + np.concatenate(
        ([0.0], np.cumsum(durations[:-1] * (1.0 - overlap[:-1]))))
    t = np.arange(n_intervals + 1) / sampling_rate
    tip, quat = _timeline(vias, starts, durations, t)
    pos_noise = _tremor(t, rng.uniform(*_TREMOR_POS_RANGE), rng, 3, sampling_rate)
    rot_rms = np.radians(rng.uniform(*_TREMOR_ROT_RANGE))
    rot_noise = _tremor(t, rot_rms, rng, 3, sampling_rate)
    return _to_pose(tip, quat, peg_length, pos_noise, rot_noise)


def _modes(offsets, n_corrections, rng):
    """Strategies of one type: the first two fixed and distinct (so every type
    with at least two corrections shows two modes), the rest drawn at random."""
    if any(offsets[2:]):
        choices, weights = CORRECTION_MODES, _MODE_WEIGHTS_ROTATED
        fixed = ["lift", ("slide", "rotate_first", "simultaneous")[rng.integers(3)]]
    else:
        choices, weights = CORRECTION_MODES[:2], _MODE_WEIGHTS_UPRIGHT
        fixed = ["lift", "slide"]
    drawn = rng.choice(len(choices), size=max(0, n_corrections - 2), p=weights)
    return (fixed + [choices[i] for i in drawn])[:n_corrections]


def _entropy(random_state):
    if random_state is None:
        return np.random.SeedSequence().entropy
    if isinstance(random_state, (bool, np.bool_)):
        raise TypeError("random_state must be None, an int or a numpy Generator, got bool.")
    if isinstance(random_state, Integral):
        if random_state < 0:
            raise ValueError(f"random_state must be >= 0, got {random_state}.")
        return int(random_state)
    if isinstance(random_state, np.random.Generator):
        return int(random_state.integers(2**63))
    if isinstance(random_state, np.random.RandomState):
        return int(random_state.randint(2**31))
    raise TypeError(
        "random_state must be None, an int, a numpy Generator or RandomState, "
        f"got {type(random_state).__name__}."
    )


def _check_params(n_corrections, error_types, sampling_rate, peg_length):
    if isinstance(n_corrections, (bool, np.bool_)) or not isinstance(n_corrections, Integral):
        raise TypeError(
            f"n_corrections must be an int, got {type(n_corrections).__name__}."
        )
    if n_corrections < 1:
        raise ValueError(f"n_corrections must be >= 1, got {n_corrections}.")
    for name, value, minimum in (("sampling_rate", sampling_rate, 1.0),
                                 ("peg_length", peg_length, 0.0)):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, Real):
            raise TypeError(f"{name} must be a real number, got {type(value).__name__}.")
        if not np.isfinite(value) or value <= 0 or value < minimum:
            bound = f">= {minimum} Hz" if minimum else "> 0"
            raise ValueError(f"{name} must be finite and {bound}, got {value}.")
    if error_types is None:
        return list(range(len(ERROR_TYPES)))
    if isinstance(error_types, str):
        raise TypeError(
            "error_types must be None or a list of labels, got a string "
            "(wrap a single label in a list)."
        )
    indices = []
    for label in error_types:
        if label not in _LABELS:
            raise ValueError(
                f"error_types holds the unknown label {label!r}; known labels: "
                f"{', '.join(_LABELS)}."
            )
        if _LABELS.index(label) in indices:
            raise ValueError(f"error_types lists {label!r} twice.")
        indices.append(_LABELS.index(label))
    if not indices:
        raise ValueError("error_types is empty: give at least one label or None.")
    return indices


def _error_types_frame(indices):
    frame = pd.DataFrame(
        [ERROR_TYPES[k] for k in indices],
        index=pd.Index([_LABELS[k] for k in indices], name="label"),
        columns=["dx_mm", "dy_mm", "rx_deg", "ry_deg", "rz_deg"],
        dtype=float,
    )
    return frame


def _goal_pose(peg_length):
    return _to_pose(_goal_tip()[None], np.array([GOAL_QUATERNION], dtype=float),
                    peg_length)[0]


_DESCR = """\
Simulated peg-in-hole exception database
----------------------------------------

Simulates the set-up of the paper's section 2.1 (Franka arm, 12 error types,
corrections by kinesthetic teaching, 100 Hz). The data are SIMULATED; the real
database is Zenodo doi 10.5281/zenodo.7568592.

Recorded pose: the robot flange (x, y, z in metres; unit quaternion qw, qx,
qy, qz), not the peg tip. The peg ({peg_length} m) lies along the flange z
axis. Hole entrance at {hole} m (hole frame axes = base axes, z up). Goal:
peg vertical (flange quaternion {goal_q}), tip {depth} m below the entrance.
Error pose: tip on the surface at the hole centre + (dx, dy); orientation =
extrinsic rotations rx, ry, rz about the hole axes applied to the goal.

Per error type: one error trajectory (the robot's programmed approach from the
tip {start} m above the hole to the error pose; minimum-jerk, no tremor) and
{n} correction trajectories (error pose -> goal). Corrections: blended
minimum-jerk submovements between via poses (position: 10s^3-15s^4+6s^5,
orientation: slerp with the same profile), total duration 2-8 s, holding
still 0.3-1.0 s at both ends (point accumulation), smooth hand tremor
(0.1-0.3 mm, 0.1-0.3 deg RMS, 0.2-2 Hz) and one of the strategies lift
(1-6 cm), slide, rotate_first, simultaneous; every type with at least two
corrections shows at least two strategies. Sampling rate {rate} Hz.

Fields: data (list of (n_i, 7) arrays), target (labels), error_trajectories
(dict label -> (n, 7) array), error_types (offsets per label), frame (label,
mode, duration_s, n_samples per correction), goal_pose, sampling_rate.
"""


def make_peg_in_hole(
    n_corrections=10,
    error_types=None,
    sampling_rate=100.0,
    peg_length=0.1,
    random_state=None,
):
    """Simulate the peg-in-hole exception database.

    A physical model of the paper's set-up (section 2.1), see the module
    documentation and ``DESCR`` of the result: the robot's flange pose while
    an operator corrects a failed insertion by kinesthetic teaching.

    Parameters
    ----------
    n_corrections : int, default=10
        Correction trajectories per error type (>= 1). With at least two,
        every type shows at least two correction strategies (modes).
    error_types : list of str, default=None
        Labels of the error types to simulate (see :data:`ERROR_TYPES` and
        :func:`error_type_label`); ``None`` simulates all 12. The data of a
        type do not depend on which other types are requested.
    sampling_rate : float, default=100.0
        Samples per second (>= 1 Hz).
    peg_length : float, default=0.1
        Distance from the flange to the peg tip (m, > 0).
    random_state : int, numpy.random.Generator or None, default=None
        Seed of the randomness (numpy's PCG64); an int gives identical data
        on every run.

    Returns
    -------
    data : sklearn.utils.Bunch
        ``data``: list of ``(n_i, 7)`` correction trajectories (flange
        ``x, y, z, qw, qx, qy, qz``), grouped by type; ``target``: array of
        their labels; ``error_trajectories``: dict label -> ``(n, 7)`` array;
        ``error_types``: DataFrame (index label; columns ``dx_mm, dy_mm,
        rx_deg, ry_deg, rz_deg``); ``frame``: DataFrame with one row per
        correction (``label, mode, duration_s, n_samples``); ``goal_pose``:
        the inserted flange pose ``(7,)``; ``sampling_rate``; ``DESCR``.

    Examples
    --------
    >>> from skpih.datasets import make_peg_in_hole
    >>> db = make_peg_in_hole(n_corrections=3, error_types=["x-10_y+10_rx0_ry0_rz0"],
    ...                       random_state=0)
    >>> len(db.data), db.data[0].shape[1], list(db.frame["mode"][:2])
    (3, 7, ['lift', 'slide'])
    >>> bool(2.0 <= db.frame["duration_s"].min() <= db.frame["duration_s"].max() <= 8.0)
    True
    """
    indices = _check_params(n_corrections, error_types, sampling_rate, peg_length)
    entropy = _entropy(random_state)
    sampling_rate = float(sampling_rate)
    peg_length = float(peg_length)
    data, target, rows, errors = [], [], [], {}
    for k in indices:
        offsets, label = ERROR_TYPES[k], _LABELS[k]
        errors[label] = _error_trajectory(offsets, sampling_rate, peg_length)
        type_rng = np.random.Generator(
            np.random.PCG64(np.random.SeedSequence(entropy, spawn_key=(k,))))
        modes = _modes(offsets, n_corrections, type_rng)
        for j, mode in enumerate(modes):
            rng = np.random.Generator(np.random.PCG64(
                np.random.SeedSequence(entropy, spawn_key=(k, j))))
            traj = _correction(mode, offsets, rng, sampling_rate, peg_length)
            data.append(traj)
            target.append(label)
            rows.append((label, mode, (traj.shape[0] - 1) / sampling_rate,
                         traj.shape[0]))
    frame = pd.DataFrame(rows, columns=["label", "mode", "duration_s", "n_samples"])
    descr = _DESCR.format(
        peg_length=peg_length, hole=HOLE_POSITION, goal_q=GOAL_QUATERNION,
        depth=INSERTION_DEPTH, start=START_HEIGHT, n=n_corrections,
        rate=sampling_rate,
    )
    return Bunch(
        data=data,
        target=np.array(target, dtype=str),
        error_trajectories=errors,
        error_types=_error_types_frame(indices),
        frame=frame,
        goal_pose=_goal_pose(peg_length),
        sampling_rate=sampling_rate,
        DESCR=descr,
    )


def load_peg_in_hole(*, return_X_y=False):
    """Load the embedded default peg-in-hole database (simulated).

    The 12 error types x 10 corrections of :func:`make_peg_in_hole` with the
    fixed seed :data:`DEFAULT_RANDOM_STATE` (numpy PCG64): identical on
    every machine and computed in well under a second; nothing is
    downloaded.

    Parameters
    ----------
    return_X_y : bool, default=False
        If True, return ``(data, target)`` instead of the Bunch.

    Returns
    -------
    data : sklearn.utils.Bunch
        As :func:`make_peg_in_hole`.
    (data, target) : tuple
        If ``return_X_y`` is True: the list of 120 ``(n_i, 7)`` trajectories
        and the array of their labels.

    Examples
    --------
    >>> from skpih.datasets import load_peg_in_hole
    >>> X, y = load_peg_in_hole(return_X_y=True)
    >>> len(X), len(set(y))
    (120, 12)
    """
    bunch = make_peg_in_hole(random_state=DEFAULT_RANDOM_STATE)
    if return_X_y:
        return bunch.data, bunch.target
    return bunch
