"""Presets of the peg-in-hole simulator: every modelling choice in one place.

A preset is a frozen :class:`SimulatorPreset`: the table of error types and
the value of every modelling parameter of
:func:`skpih.datasets.make_peg_in_hole`. Two presets ship:

``"paper"`` (the default)
    Consistent with the paper's section 2.1, Figure 2 and section 3: the
    recorded flange moves with the orientation offset (every pair of types is
    at least 6 mm apart at the error pose), most corrections raise the arm in
    a similar way and a minority take a lower path, and the hand's
    orientation wobbles during the motion. Its free parameters (peg length,
    spread of the raise, orientation wobble; the paper gives no number for
    them) were calibrated once, globally, by
    ``benchmarks/calibrate_simulator.py`` against the paper's four reported
    accuracies, so agreement with the paper on it is by construction.
``"adverse"``
    Tuned for no method: lifts of 1-6 cm or none (sliding, rotating first or
    while sliding), a 0.1 m flange-to-tip distance under which a rotation
    about the peg axis and some tilts leave types at (nearly) the same
    flange position, and no orientation wobble. The paper's position-only
    measure does badly on it; methods are tested there.

The model card of the user guide gives, for every field, the paper's
evidence or the assumption behind it.
"""

import math
import re
from dataclasses import dataclass, fields, replace
from numbers import Real
from types import MappingProxyType

__all__ = ["SimulatorPreset", "PRESETS", "CORRECTION_MODES", "error_type_label"]

#: Correction strategies. ``lift``: lift the peg (height from
#: ``lift_height``), move over the hole straightening it on the way, lower it
#: to the entrance, insert. ``low_lift``: the same motion with a lower raise
#: (``low_lift_height``), the "lower paths" of the paper's Figure 2.
#: ``slide``: slide the tip along the surface to the entrance keeping the
#: orientation, straighten the peg there, insert. ``rotate_first``:
#: straighten the peg about its resting tip, then slide, then insert.
#: ``simultaneous``: slide and straighten at once, then insert. The last two
#: need an orientation error (without one they are the path of ``slide``).
CORRECTION_MODES = ("lift", "low_lift", "slide", "rotate_first", "simultaneous")
_ROTATION_MODES = ("rotate_first", "simultaneous")


def _signed(value, name):
    if isinstance(value, bool) or not isinstance(value, Real):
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


_LABEL = re.compile(r"x([+-]?\d+)_y([+-]?\d+)_rx([+-]?\d+)_ry([+-]?\d+)"
                    r"_rz([+-]?\d+)")
_OFFSET_NAMES = ("dx_mm", "dy_mm", "rx_deg", "ry_deg", "rz_deg")


def parse_error_type_label(label):
    """The offsets of a label written by :func:`error_type_label`, or None.

    Returns a dict ``{"dx_mm": ..., "dy_mm": ..., "rx_deg": ..., "ry_deg":
    ..., "rz_deg": ...}`` of ints when ``label`` is exactly what
    :func:`error_type_label` writes for those offsets (``"x-10_y+10_rx0_ry0_rz0"``),
    and None for any other label (``"x-010_y..."``, ``"x+0_..."``, a label
    of the user's own).
    """
    match = _LABEL.fullmatch(label) if isinstance(label, str) else None
    if match is None:
        return None
    values = [int(v) for v in match.groups()]
    if error_type_label(*values) != label:
        return None
    return dict(zip(_OFFSET_NAMES, values))


# The adverse table: the first two are the types the paper names (Figure 2
# and the type the RBF method misclassifies). Under a 0.1 m peg the last
# type starts at the flange position of (+10, +10, upright): a rotation
# about the peg axis moves no point on it.
_ADVERSE_TYPES = (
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
# The paper table: the adverse one with its rotation about the peg axis
# moved to the one free cell of the 10 mm grid, the hole centre (a peg
# turned about its axis jams at the entrance); every other type keeps its
# cell, so that each pair is told apart by where the flange starts.
_PAPER_TYPES = _ADVERSE_TYPES[:-1] + ((0, 0, 0, 0, -10),)


@dataclass(frozen=True)
class SimulatorPreset:
    """The modelling choices of one preset of :func:`make_peg_in_hole`.

    Every field but ``name``, ``error_types`` and ``description`` is a
    keyword of :func:`~skpih.datasets.make_peg_in_hole` that overrides it.
    Units: metres, seconds, degrees.

    Parameters
    ----------
    name : str
        Name of the preset.
    error_types : tuple of tuple of int
        The error types: peg-tip offset ``dx, dy`` (mm) and orientation
        offset ``rx, ry, rz`` (deg, extrinsic about the hole frame's axes).
    peg_length : float
        Distance from the recorded flange frame to the peg tip (m).
    strategy_probabilities : dict
        ``{"upright": {mode: p}, "rotated": {mode: p}}``: probabilities of
        the correction strategies (:data:`CORRECTION_MODES`) for types
        without and with an orientation offset.
    lift_height : tuple of float
        Range of the raise of the ``lift`` strategy (m), uniform.
    low_lift_height : tuple of float
        Range of the raise of the ``low_lift`` strategy (m), uniform.
    dwell : tuple of float
        Range of the operator's holding still at each end (s), uniform; the
        two dwells take at most 40 % of a correction.
    orientation_wobble : float
        Size of the hand's orientation wobble during the motion (deg): each
        component of the two peak rotation vectors of the wobble is normal
        with this standard deviation. 0 turns it off.
    position_tremor : tuple of float
        Range of the RMS positional tremor per axis (m), uniform.
    orientation_tremor : tuple of float
        Range of the RMS orientational tremor per axis (deg), uniform.
    duration : tuple of float
        Range of the total duration of a correction (s), uniform.
    hand_speeds : tuple of float
        Nominal speeds of the hand's submovements (m/s, deg/s), which set
        their relative durations.
    via_scatter : float
        Standard deviation of the hand's via points of a raise (m).
    description : str
        One line on what the preset is for.

    Examples
    --------
    >>> from skpih.datasets import PRESETS
    >>> PRESETS["paper"].peg_length > PRESETS["adverse"].peg_length
    True
    >>> sorted(PRESETS)
    ['adverse', 'paper']
    """

    name: str
    error_types: tuple
    peg_length: float
    strategy_probabilities: dict
    lift_height: tuple
    low_lift_height: tuple
    dwell: tuple
    orientation_wobble: float
    position_tremor: tuple
    orientation_tremor: tuple
    duration: tuple
    hand_speeds: tuple
    via_scatter: float
    description: str = ""

    @property
    def labels(self):
        """Labels of ``error_types``, in table order."""
        return tuple(error_type_label(*offsets) for offsets in self.error_types)


#: Parameters of :func:`make_peg_in_hole` that a preset sets.
MODEL_PARAMETERS = tuple(
    f.name for f in fields(SimulatorPreset)
    if f.name not in ("name", "error_types", "description")
)

_COMMON = dict(
    dwell=(0.3, 1.0),
    position_tremor=(1e-4, 3e-4),
    orientation_tremor=(0.1, 0.3),
    duration=(2.0, 8.0),
    hand_speeds=(0.03, 12.0),
    via_scatter=0.002,
)

#: The presets of :func:`make_peg_in_hole`, by name (read-only).
PRESETS = MappingProxyType({
    "paper": SimulatorPreset(
        name="paper",
        error_types=_PAPER_TYPES,
        # peg_length, the spread of lift_height, the centre of
        # low_lift_height and orientation_wobble: calibrated by
        # benchmarks/calibrate_simulator.py (see the model card)
        peg_length=0.15,
        strategy_probabilities={
            "upright": {"lift": 0.75, "low_lift": 0.25},
            "rotated": {"lift": 0.75, "low_lift": 0.25},
        },
        lift_height=(0.03, 0.04),
        low_lift_height=(0.02, 0.03),
        orientation_wobble=1.5,
        description="consistent with the paper's database (the default)",
        **_COMMON,
    ),
    "adverse": SimulatorPreset(
        name="adverse",
        error_types=_ADVERSE_TYPES,
        peg_length=0.1,
        strategy_probabilities={
            "upright": {"lift": 0.5, "slide": 0.5},
            "rotated": {"lift": 0.4, "slide": 0.2, "rotate_first": 0.2,
                        "simultaneous": 0.2},
        },
        lift_height=(0.01, 0.06),
        low_lift_height=(0.005, 0.015),
        orientation_wobble=0.0,
        description="tuned for no method: lifts of 1-6 cm or none, types "
                    "at (nearly) one flange position",
        **_COMMON,
    ),
})


def _check_preset(preset):
    if isinstance(preset, SimulatorPreset):
        return preset
    if not isinstance(preset, str):
        raise TypeError(
            f"preset must be one of {sorted(PRESETS)} or a SimulatorPreset, "
            f"got {type(preset).__name__}."
        )
    if preset not in PRESETS:
        raise ValueError(
            f"preset must be one of {sorted(PRESETS)}, got {preset!r}."
        )
    return PRESETS[preset]


def _real(value, name, *, low=0.0, allow_low=True):
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}.")
    value = float(value)
    ok = math.isfinite(value) and (value >= low if allow_low else value > low)
    if not ok:
        bound = f">= {low}" if allow_low else f"> {low}"
        raise ValueError(f"{name} must be finite and {bound}, got {value}.")
    return value


def _range(value, name, *, positive=False):
    """A ``(low, high)`` pair of finite reals with ``0 <= low <= high``."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") \
            or len(value) != 2:
        raise TypeError(
            f"{name} must be a pair (low, high) of numbers, got {value!r}."
        )
    low = _real(value[0], f"{name}[0]", allow_low=not positive)
    high = _real(value[1], f"{name}[1]", allow_low=not positive)
    if low > high:
        raise ValueError(f"{name} must have low <= high, got {tuple(value)}.")
    return (low, high)


def _probabilities(value, name, rotated):
    if not isinstance(value, dict):
        raise TypeError(
            f"{name} must be a dict of strategy -> probability, got "
            f"{value!r}."
        )
    out = {}
    for mode, p in value.items():
        if mode not in CORRECTION_MODES:
            raise ValueError(
                f"{name} names the unknown strategy {mode!r}; known: "
                f"{', '.join(CORRECTION_MODES)}."
            )
        p = _real(p, f"{name}[{mode!r}]")
        if p > 0 and not rotated and mode in _ROTATION_MODES:
            raise ValueError(
                f"{name} gives {mode!r} a probability, but {mode!r} needs an "
                "orientation error; upright types cannot use it."
            )
        if p > 0:
            out[mode] = p
    total = sum(out.values())
    if total <= 0:
        raise ValueError(f"{name} gives no strategy a positive probability.")
    return {mode: p / total for mode, p in out.items()}


def _check_strategy_probabilities(value):
    """``{"upright": {...}, "rotated": {...}}``, normalised.

    A flat ``{mode: p}`` serves both groups, without the strategies that need
    an orientation error for the upright types.
    """
    name = "strategy_probabilities"
    if isinstance(value, dict) and set(value) == {"upright", "rotated"}:
        upright, rotated = value["upright"], value["rotated"]
    elif isinstance(value, dict) and not {"upright", "rotated"} & set(value):
        rotated = dict(value)
        upright = {m: p for m, p in value.items() if m not in _ROTATION_MODES}
    else:
        raise TypeError(
            f"{name} must be a dict of strategy -> probability, or a dict "
            f"with the keys 'upright' and 'rotated' holding such dicts; got "
            f"{value!r}."
        )
    return {
        "upright": _probabilities(upright, f"{name}['upright']", False),
        "rotated": _probabilities(rotated, f"{name}['rotated']", True),
    }


def resolve_preset(preset, overrides):
    """The preset with the given keyword ``overrides`` (None: keep), checked.

    Parameters
    ----------
    preset : str or SimulatorPreset
        Name of a preset or a preset.
    overrides : dict
        Values of :data:`MODEL_PARAMETERS`; ``None`` keeps the preset's.

    Returns
    -------
    preset : SimulatorPreset
        A validated copy with the overrides applied.
    """
    base = _check_preset(preset)
    unknown = set(overrides) - set(MODEL_PARAMETERS)
    if unknown:
        raise TypeError(f"unknown simulator parameters: {sorted(unknown)}.")
    values = {name: getattr(base, name) for name in MODEL_PARAMETERS}
    values.update({k: v for k, v in overrides.items() if v is not None})
    checked = {
        "peg_length": _real(values["peg_length"], "peg_length", allow_low=False),
        "strategy_probabilities": _check_strategy_probabilities(
            values["strategy_probabilities"]),
        "lift_height": _range(values["lift_height"], "lift_height",
                              positive=True),
        "low_lift_height": _range(values["low_lift_height"], "low_lift_height",
                                  positive=True),
        "dwell": _range(values["dwell"], "dwell"),
        "orientation_wobble": _real(values["orientation_wobble"],
                                    "orientation_wobble"),
        "position_tremor": _range(values["position_tremor"], "position_tremor"),
        "orientation_tremor": _range(values["orientation_tremor"],
                                     "orientation_tremor"),
        "duration": _range(values["duration"], "duration", positive=True),
        "hand_speeds": _speeds(values["hand_speeds"]),
        "via_scatter": _real(values["via_scatter"], "via_scatter"),
    }
    return replace(base, **checked)


def _speeds(value):
    name = "hand_speeds"
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") \
            or len(value) != 2:
        raise TypeError(
            f"{name} must be a pair (m/s, deg/s) of numbers, got {value!r}."
        )
    return (_real(value[0], f"{name}[0]", allow_low=False),
            _real(value[1], f"{name}[1]", allow_low=False))
