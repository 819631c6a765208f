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

The table of error types and every modelling parameter (peg length,
correction strategies, raise heights, dwell, hand wobble and tremor, speeds)
come from a preset (:data:`PRESETS`); keywords override them one by one.
"""

import textwrap
from numbers import Integral, Real

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation
from sklearn.utils import Bunch

from .._utils.validation import check_trajectory
from ..quaternion import from_scipy_order, multiply
from ._motion import qexp, segment_cost, timeline, tremor
from ._motion import wobble as hand_wobble
from ._presets import (
    CORRECTION_MODES,
    PRESETS,
    SimulatorPreset,
    error_type_label,
    resolve_preset,
)

__all__ = [
    "ERROR_TYPES",
    "HOLE_POSITION",
    "INSERTION_DEPTH",
    "GOAL_QUATERNION",
    "START_HEIGHT",
    "DEFAULT_RANDOM_STATE",
    "CORRECTION_MODES",
    "PRESETS",
    "SimulatorPreset",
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

#: The 12 error types of the default (``"paper"``) preset: peg-tip offset
#: ``dx, dy`` (mm) and orientation offset ``rx, ry, rz`` (deg, about the hole
#: frame's axes). The first two are the types the paper names (Figure 2 and
#: the type the RBF method misclassifies). The ``"adverse"`` preset's table
#: is ``PRESETS["adverse"].error_types``.
ERROR_TYPES = PRESETS["paper"].error_types

_MAX_DWELL_FRACTION = 0.4        # dwells take at most this share of a demo
_MAX_OVERLAP = 0.35              # overlap of blended free-space submovements
_ERROR_SPEEDS = (0.05, 20.0)     # robot's approach speed: m/s, deg/s
_ERROR_PRE_HEIGHT = 0.02         # approach waypoint above the error pose (m)
_ERROR_DWELL = 0.2               # robot at rest at both ends (s)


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


def _to_pose(tip, quat, peg_length, offset=None, rot_noise=None, wobble=None):
    """Flange poses ``(n, 7)`` from peg-tip positions and flange quaternions
    (scalar first), with optional tremor of the flange (a positional offset
    and a small rotation, base frame, about the flange) and an optional
    wobble of the hand's grip (a rotation about the flange, applied before
    the tremor)."""
    rotation = Rotation.from_quat(quat[:, [1, 2, 3, 0]])
    position = tip - rotation.apply(np.array([0.0, 0.0, peg_length]))
    quat = from_scipy_order(rotation.as_quat())
    if offset is not None:
        position = position + offset
    if wobble is not None:
        quat = multiply(qexp(wobble), quat)
    if rot_noise is not None:
        quat = multiply(qexp(rot_noise), quat)
    quat[quat @ np.asarray(GOAL_QUATERNION) < 0] *= -1.0
    pose, _ = check_trajectory(np.hstack([position, quat]), layout="pose")
    return pose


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
    durations = np.array([segment_cost(a, b, *_ERROR_SPEEDS)
                          for a, b in zip(vias[:-1], vias[1:])])
    starts = _ERROR_DWELL + np.concatenate(([0.0], np.cumsum(durations)[:-1]))
    total = 2 * _ERROR_DWELL + durations.sum()
    n_intervals = max(1, int(np.ceil(total * sampling_rate)))
    t = np.arange(n_intervals + 1) / sampling_rate
    tips, quats = timeline(vias, starts, durations, t)
    return _to_pose(tips, quats, peg_length)


def _correction_vias(mode, offsets, rng, params):
    """Via poses of one correction and, per submovement, whether it may
    overlap the next one (only moves that do not end at the hole entrance
    before the insertion)."""
    err_tip, err_rot = _error_pose_parts(offsets)
    goal_rot = _goal_rotation()
    entrance = np.asarray(HOLE_POSITION, dtype=float)
    rotated = any(offsets[2:])
    vias = [(err_tip, err_rot)]
    if mode in ("lift", "low_lift"):
        heights = params.lift_height if mode == "lift" else params.low_lift_height
        height = rng.uniform(*heights)
        lifted = err_tip + np.array([*rng.normal(0.0, params.via_scatter, 2), height])
        over = entrance + np.array([
            *rng.normal(0.0, params.via_scatter, 2),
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


def _n_intervals(rng, sampling_rate, duration):
    low = int(np.ceil(duration[0] * sampling_rate))
    high = int(np.floor(duration[1] * sampling_rate))
    return int(np.clip(round(rng.uniform(*duration) * sampling_rate), low, high))


def _correction(mode, offsets, rng, sampling_rate, params):
    """One kinesthetic correction from the error pose to the inserted pose."""
    vias, blend = _correction_vias(mode, offsets, rng, params)
    n_intervals = _n_intervals(rng, sampling_rate, params.duration)
    total = n_intervals / sampling_rate
    dwell = rng.uniform(*params.dwell, 2)
    if dwell.sum() > 0:
        dwell *= min(1.0, _MAX_DWELL_FRACTION * total / dwell.sum())
    cost = np.array([segment_cost(a, b, *params.hand_speeds)
                     for a, b in zip(vias[:-1], vias[1:])])
    cost *= rng.uniform(0.7, 1.3, cost.size)
    overlap = np.where(blend, rng.uniform(0.0, _MAX_OVERLAP, cost.size), 0.0)
    span = (cost[:-1] * (1.0 - overlap[:-1])).sum() + cost[-1]
    durations = cost * (total - dwell.sum()) / span
    starts = dwell[0] + np.concatenate(
        ([0.0], np.cumsum(durations[:-1] * (1.0 - overlap[:-1]))))
    t = np.arange(n_intervals + 1) / sampling_rate
    tip, quat = timeline(vias, starts, durations, t)
    pos_noise = tremor(t, rng.uniform(*params.position_tremor), rng, 3,
                        sampling_rate)
    rot_rms = np.radians(rng.uniform(*params.orientation_tremor))
    rot_noise = tremor(t, rot_rms, rng, 3, sampling_rate)
    wobble = None
    if params.orientation_wobble > 0 and starts[-1] > starts[0]:
        wobble = hand_wobble(t, starts[0], starts[-1], params.orientation_wobble,
                             rng)
    return _to_pose(tip, quat, params.peg_length, pos_noise, rot_noise, wobble)


def _modes(offsets, n_corrections, rng, probabilities):
    """Strategies of one type's corrections.

    The first correction takes the type's most probable strategy, the second
    another one drawn in proportion to the probabilities of the others (so
    every type with two corrections or more shows two strategies, when it
    has two), the rest are drawn independently.
    """
    table = probabilities["rotated" if any(offsets[2:]) else "upright"]
    choices = [m for m in CORRECTION_MODES if m in table]
    weights = np.array([table[m] for m in choices])
    first = choices[int(np.argmax(weights))]
    modes = [first]
    others = [m for m in choices if m != first]
    if n_corrections > 1 and others:
        p = np.array([table[m] for m in others])
        modes.append(others[int(rng.choice(len(others), p=p / p.sum()))])
    drawn = rng.choice(len(choices), size=max(0, n_corrections - len(modes)),
                       p=weights)
    return (modes + [choices[i] for i in drawn])[:n_corrections]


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


def _check_params(n_corrections, error_types, sampling_rate, labels):
    if isinstance(n_corrections, (bool, np.bool_)) or not isinstance(n_corrections, Integral):
        raise TypeError(
            f"n_corrections must be an int, got {type(n_corrections).__name__}."
        )
    if n_corrections < 1:
        raise ValueError(f"n_corrections must be >= 1, got {n_corrections}.")
    if isinstance(sampling_rate, (bool, np.bool_)) or not isinstance(sampling_rate, Real):
        raise TypeError(
            f"sampling_rate must be a real number, got {type(sampling_rate).__name__}."
        )
    if not np.isfinite(sampling_rate) or sampling_rate < 1.0:
        raise ValueError(
            f"sampling_rate must be finite and >= 1.0 Hz, got {sampling_rate}."
        )
    if error_types is None:
        return list(range(len(labels)))
    if isinstance(error_types, str):
        raise TypeError(
            "error_types must be None or a list of labels, got a string "
            "(wrap a single label in a list)."
        )
    indices = []
    for label in error_types:
        if label not in labels:
            raise ValueError(
                f"error_types holds the unknown label {label!r}; known labels: "
                f"{', '.join(labels)}."
            )
        if labels.index(label) in indices:
            raise ValueError(f"error_types lists {label!r} twice.")
        indices.append(labels.index(label))
    if not indices:
        raise ValueError("error_types is empty: give at least one label or None.")
    return indices


def _error_types_frame(table, labels, indices):
    return pd.DataFrame(
        [table[k] for k in indices],
        index=pd.Index([labels[k] for k in indices], name="label"),
        columns=["dx_mm", "dy_mm", "rx_deg", "ry_deg", "rz_deg"],
        dtype=float,
    )


def _goal_pose(peg_length):
    return _to_pose(_goal_tip()[None], np.array([GOAL_QUATERNION], dtype=float),
                    peg_length)[0]


def _strategies_text(probabilities):
    def one(table):
        return ", ".join(f"{mode} {p:.2f}" for mode, p in table.items())

    return (f"upright types: {one(probabilities['upright'])}; rotated types: "
            f"{one(probabilities['rotated'])}")


_DESCR = """\
Simulates the set-up of the paper's section 2.1 (Franka arm, 12 error types,
corrections by kinesthetic teaching, 100 Hz). The data are SIMULATED; the real
database is Zenodo doi 10.5281/zenodo.7568592.

Recorded pose: the robot flange (x, y, z in metres; unit quaternion qw, qx,
qy, qz), not the peg tip. The peg ({p.peg_length} m) lies along the flange z
axis. Hole entrance at {hole} m (hole frame axes = base axes, z up). Goal:
peg vertical (flange quaternion {goal_q}), tip {depth} m below the entrance.
Error pose: tip on the surface at the hole centre + (dx, dy); orientation =
extrinsic rotations rx, ry, rz about the hole axes applied to the goal.

Per error type: one error trajectory (the robot's programmed approach from the
tip {start} m above the hole to the error pose; minimum-jerk, no tremor) and
{n} correction trajectories (error pose -> goal). Corrections: blended
minimum-jerk submovements between via poses (position: 10s^3-15s^4+6s^5,
orientation: slerp with the same profile), total duration
{p.duration[0]}-{p.duration[1]} s, holding still {p.dwell[0]}-{p.dwell[1]} s at both ends
(point accumulation), smooth hand tremor ({tremor_mm[0]:.2g}-{tremor_mm[1]:.2g} mm,
{p.orientation_tremor[0]}-{p.orientation_tremor[1]} deg RMS, 0.2-2 Hz), an
orientation wobble of the hand during the motion ({p.orientation_wobble} deg
per axis) and one strategy per correction ({strategies}; raises
of {lift_cm[0]:.3g}-{lift_cm[1]:.3g} cm for lift and {low_cm[0]:.3g}-{low_cm[1]:.3g} cm for
low_lift). Every type with at least two corrections shows at least two
strategies. Sampling rate {rate} Hz.

Fields: data (list of (n_i, 7) arrays), target (labels), error_trajectories
(dict label -> (n, 7) array), error_types (offsets per label), frame (label,
mode, duration_s, n_samples per correction), goal_pose, sampling_rate, preset.
"""


def _describe(title, text):
    """``DESCR``: the title, underlined, then the paragraphs of ``text``
    filled to 78 columns."""
    paragraphs = [" ".join(p.split()) for p in text.strip().split("\n\n")]
    body = "\n\n".join(textwrap.fill(p, 78) for p in paragraphs)
    return f"{title}\n{'-' * len(title)}\n\n{body}\n"


def make_peg_in_hole(
    n_corrections=10,
    error_types=None,
    sampling_rate=100.0,
    peg_length=None,
    random_state=None,
    *,
    preset="paper",
    strategy_probabilities=None,
    lift_height=None,
    low_lift_height=None,
    dwell=None,
    orientation_wobble=None,
    position_tremor=None,
    orientation_tremor=None,
    duration=None,
    hand_speeds=None,
    via_scatter=None,
):
    """Simulate the peg-in-hole exception database.

    A physical model of the paper's set-up (section 2.1), see the module
    documentation and ``DESCR`` of the result: the robot's flange pose while
    an operator corrects a failed insertion by kinesthetic teaching. The
    table of error types and every modelling parameter come from
    ``preset``; each keyword below that defaults to None takes the preset's
    value, and an explicit value overrides it (see :data:`PRESETS` and the
    model card of the user guide for the values and their evidence).

    Parameters
    ----------
    n_corrections : int, default=10
        Correction trajectories per error type (>= 1). With at least two,
        every type shows at least two correction strategies (modes).
    error_types : list of str, default=None
        Labels of the error types to simulate (from the preset's table, see
        :data:`ERROR_TYPES` and :func:`error_type_label`); ``None``
        simulates all 12. The data of a type do not depend on which other
        types are requested.
    sampling_rate : float, default=100.0
        Samples per second (>= 1 Hz).
    peg_length : float, default=None
        Distance from the recorded flange frame to the peg tip (m, > 0).
        Preset: 0.15 (``"paper"``), 0.1 (``"adverse"``).
    random_state : int, numpy.random.Generator or None, default=None
        Seed of the randomness (numpy's PCG64); an int gives identical data
        on every run.
    preset : {"paper", "adverse"} or SimulatorPreset, default="paper"
        The model: ``"paper"`` is consistent with the paper's database and
        calibrated to its reported accuracies; ``"adverse"`` (lifts of 1-6 cm
        or none, slides and rotations, types at nearly one flange position)
        is tuned for no method, and the paper's position-only measure fails
        on it (see :data:`PRESETS`).
    strategy_probabilities : dict, default=None
        Probabilities of the correction strategies (:data:`CORRECTION_MODES`):
        ``{mode: p}`` for all types (strategies that need an orientation error
        are left out for the upright ones), or ``{"upright": {...},
        "rotated": {...}}``. Normalised to sum 1. Preset ``"paper"``: lift
        0.75, low_lift 0.25.
    lift_height : (float, float), default=None
        Range of the raise of the ``lift`` strategy (m). Preset: (0.03, 0.04)
        (``"paper"``), (0.01, 0.06) (``"adverse"``).
    low_lift_height : (float, float), default=None
        Range of the raise of the ``low_lift`` strategy, the lower paths (m).
        Preset: (0.02, 0.03) (``"paper"``; unused by ``"adverse"``).
    dwell : (float, float), default=None
        Range of the holding still at each end (s). Preset: (0.3, 1.0).
    orientation_wobble : float, default=None
        Standard deviation (deg) of the components of the hand's orientation
        wobble during the motion (0 turns it off). Preset: 1.5 (``"paper"``),
        0.0 (``"adverse"``).
    position_tremor : (float, float), default=None
        Range of the RMS positional tremor per axis (m). Preset: (1e-4, 3e-4).
    orientation_tremor : (float, float), default=None
        Range of the RMS orientational tremor per axis (deg). Preset:
        (0.1, 0.3).
    duration : (float, float), default=None
        Range of the total duration of a correction (s). Preset: (2.0, 8.0).
    hand_speeds : (float, float), default=None
        Nominal speeds of the hand's submovements (m/s, deg/s). Preset:
        (0.03, 12.0).
    via_scatter : float, default=None
        Standard deviation of the via points of a raise (m). Preset: 0.002.

    Returns
    -------
    data : sklearn.utils.Bunch
        ``data``: list of ``(n_i, 7)`` correction trajectories (flange
        ``x, y, z, qw, qx, qy, qz``), grouped by type; ``target``: array of
        their labels; ``error_trajectories``: dict label -> ``(n, 7)`` array;
        ``error_types``: DataFrame (index label; columns ``dx_mm, dy_mm,
        rx_deg, ry_deg, rz_deg``); ``frame``: DataFrame with one row per
        correction (``label, mode, duration_s, n_samples``); ``goal_pose``:
        the inserted flange pose ``(7,)``; ``sampling_rate``; ``preset``: the
        :class:`SimulatorPreset` with the values used; ``DESCR``.

    Examples
    --------
    >>> from skpih.datasets import make_peg_in_hole
    >>> db = make_peg_in_hole(n_corrections=3, error_types=["x-10_y+10_rx0_ry0_rz0"],
    ...                       random_state=0)
    >>> len(db.data), db.data[0].shape[1], list(db.frame["mode"][:2])
    (3, 7, ['lift', 'low_lift'])
    >>> bool(2.0 <= db.frame["duration_s"].min() <= db.frame["duration_s"].max() <= 8.0)
    True
    >>> make_peg_in_hole(n_corrections=2, preset="adverse", random_state=0,
    ...                  peg_length=0.15).preset.peg_length
    0.15
    """
    params = resolve_preset(preset, dict(
        peg_length=peg_length, strategy_probabilities=strategy_probabilities,
        lift_height=lift_height, low_lift_height=low_lift_height, dwell=dwell,
        orientation_wobble=orientation_wobble, position_tremor=position_tremor,
        orientation_tremor=orientation_tremor, duration=duration,
        hand_speeds=hand_speeds, via_scatter=via_scatter,
    ))
    labels = params.labels
    indices = _check_params(n_corrections, error_types, sampling_rate, labels)
    entropy = _entropy(random_state)
    sampling_rate = float(sampling_rate)
    data, target, rows, errors = [], [], [], {}
    for k in indices:
        offsets, label = params.error_types[k], labels[k]
        errors[label] = _error_trajectory(offsets, sampling_rate, params.peg_length)
        type_rng = np.random.Generator(
            np.random.PCG64(np.random.SeedSequence(entropy, spawn_key=(k,))))
        modes = _modes(offsets, n_corrections, type_rng,
                       params.strategy_probabilities)
        for j, mode in enumerate(modes):
            rng = np.random.Generator(np.random.PCG64(
                np.random.SeedSequence(entropy, spawn_key=(k, j))))
            traj = _correction(mode, offsets, rng, sampling_rate, params)
            data.append(traj)
            target.append(label)
            rows.append((label, mode, (traj.shape[0] - 1) / sampling_rate,
                         traj.shape[0]))
    frame = pd.DataFrame(rows, columns=["label", "mode", "duration_s", "n_samples"])
    title = f"Simulated peg-in-hole exception database (preset {params.name!r})"
    descr = _describe(title, _DESCR.format(
        preset=params.name, p=params, hole=HOLE_POSITION, goal_q=GOAL_QUATERNION,
        depth=INSERTION_DEPTH, start=START_HEIGHT, n=n_corrections,
        rate=sampling_rate,
        tremor_mm=tuple(1e3 * v for v in params.position_tremor),
        strategies=_strategies_text(params.strategy_probabilities),
        lift_cm=tuple(100 * v for v in params.lift_height),
        low_cm=tuple(100 * v for v in params.low_lift_height),
    ))
    return Bunch(
        data=data,
        target=np.array(target, dtype=str),
        error_trajectories=errors,
        error_types=_error_types_frame(params.error_types, labels, indices),
        frame=frame,
        goal_pose=_goal_pose(params.peg_length),
        sampling_rate=sampling_rate,
        preset=params,
        DESCR=descr,
    )


def load_peg_in_hole(*, return_X_y=False, preset="paper"):
    """Load the embedded default peg-in-hole database (simulated).

    The 12 error types x 10 corrections of :func:`make_peg_in_hole` with the
    fixed seed :data:`DEFAULT_RANDOM_STATE` (numpy PCG64): identical on
    every machine and computed in well under a second; nothing is
    downloaded.

    Parameters
    ----------
    return_X_y : bool, default=False
        If True, return ``(data, target)`` instead of the Bunch.
    preset : {"paper", "adverse"}, default="paper"
        The simulator preset (see :data:`PRESETS`): ``"paper"``, consistent
        with and calibrated to the paper, or ``"adverse"``, tuned for no
        method (lifts of 1-6 cm or none, slides and rotations), on which
        methods are put to the test.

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
    >>> load_peg_in_hole(preset="adverse").preset.name
    'adverse'
    """
    if isinstance(preset, SimulatorPreset):
        raise TypeError(
            "load_peg_in_hole takes a preset name ('paper' or 'adverse'); "
            "simulate a SimulatorPreset with make_peg_in_hole(preset=...)."
        )
    bunch = make_peg_in_hole(random_state=DEFAULT_RANDOM_STATE, preset=preset)
    if return_X_y:
        return bunch.data, bunch.target
    return bunch
