"""Motion primitives of the simulated operator (private).

Minimum-jerk submovements blended by superposition, slerp of orientations
with the same profile, band-limited tremor and the orientation wobble of
the hand.
"""

import numpy as np

from ..quaternion import from_scipy_order, multiply

TREMOR_BAND = (0.2, 2.0)        # tremor frequency band (Hz)
TREMOR_COMPONENTS = 8           # sinusoids per tremor channel


def min_jerk(s):
    """Minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5 of ``s`` clipped to [0, 1]."""
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def qexp(rotvec):
    """Scalar-first unit quaternions of rotation vectors ``(..., 3)``."""
    angle = np.linalg.norm(rotvec, axis=-1, keepdims=True)
    scale = np.where(angle > 0, np.sin(0.5 * angle) / np.where(angle > 0, angle, 1.0), 0.5)
    return np.concatenate([np.cos(0.5 * angle), scale * rotvec], axis=-1)


def timeline(vias, starts, durations, t):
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
        s = min_jerk((t - start) / duration)[:, None]
        tip = tip + s * (vias[i + 1][0] - vias[i][0])
        step = (vias[i][1].inv() * vias[i + 1][1]).as_rotvec()
        if step.any():
            quat = multiply(quat, qexp(s * step))
    return tip, quat


def segment_cost(a, b, speed, angular_speed):
    """Nominal duration (s) of a move between via poses ``a`` and ``b``."""
    distance = np.linalg.norm(b[0] - a[0])
    angle = np.degrees((a[1].inv() * b[1]).magnitude())
    return 0.4 + distance / speed + angle / angular_speed


def tremor(t, rms, rng, n_channels, sampling_rate):
    """Smooth band-limited noise: sums of random sinusoids in the tremor band
    (below 2 Hz: the arm's inertia filters physiological tremor), each channel
    scaled to the RMS ``rms``."""
    high = min(TREMOR_BAND[1], 0.45 * sampling_rate)
    low = min(TREMOR_BAND[0], 0.5 * high)
    shape = (n_channels, TREMOR_COMPONENTS)
    freq = rng.uniform(low, high, shape)
    phase = rng.uniform(0.0, 2.0 * np.pi, shape)
    amp = rng.uniform(0.5, 1.0, shape)
    amp *= rms / np.sqrt(0.5 * (amp**2).sum(axis=1, keepdims=True))
    waves = amp[None] * np.sin(2.0 * np.pi * freq[None] * t[:, None, None] + phase[None])
    return waves.sum(axis=2)


def wobble(t, start, stop, std_deg, rng):
    """The hand's orientation wobble: rotation vectors ``(len(t), 3)``.

    ``a1 sin(pi u) + a2 sin(2 pi u)`` over the phase ``u`` in [0, 1] of the
    free-space motion ``[start, stop]`` (zero while the operator holds still
    and once the peg is in the entrance), each component of ``a1`` and
    ``a2`` normal with standard deviation ``std_deg``.
    """
    amplitude = np.radians(std_deg) * rng.standard_normal((2, 3))
    u = ((t - start) / (stop - start))[:, None]
    wobble = (amplitude[0] * np.sin(np.pi * u)
              + amplitude[1] * np.sin(2.0 * np.pi * u))
    # exactly zero outside the motion (sin(pi) is not 0 in floating point)
    return np.where((u > 0.0) & (u < 1.0), wobble, 0.0)
