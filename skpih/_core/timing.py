"""Time axes of prototypes and prefixes on validated arrays (private).

A demonstration recorded at ``sampling_rate`` Hz has sample ``i`` at
``i / sampling_rate`` seconds from its start. A prototype's waypoint gets
the mean time of what it stands for in its member demonstrations:

* a mean of RBF-resampled demonstrations: waypoint ``w`` lies at path
  parameter ``s_w = w / (n_waypoints - 1)`` of every member, at the time
  where the member reaches ``s_w`` (``"time"``: ``s_w`` times its duration;
  ``"arc_length"``: interpolated along its arc length);
* a DBA barycenter: the members are aligned with the prototype (DTW in the
  channels DBA aligns, with its window) and the waypoint gets the mean time
  of the samples aligned with it.

Both are non-decreasing; where several consecutive waypoints get one time
(DTW aligned them with the same samples of every member), they are spread
evenly towards the next distinct time (:func:`strictly_increasing`), so a
controller can replay the prototype.
"""

from functools import partial

import numpy as np

from .._utils.layouts import POSITION, QUATERNION
from .._utils.params import check_window
from .averaging import Aligner, PoseAligner
from .quaternion import unit
from .rbf import path_parameter


def strictly_increasing(t):
    """``t`` (non-decreasing) with each run of equal values spread evenly
    between its value and the next distinct one (the last run: between the
    previous distinct value and its own)."""
    t = np.array(t, dtype=np.float64)
    n = t.size
    starts = np.flatnonzero(np.concatenate(([True], np.diff(t) > 0)))
    ends = np.concatenate((starts[1:], [n]))
    for a, b in zip(starts, ends):
        if b - a < 2:
            continue
        if b < n:
            t[a:b] = t[a] + (t[b] - t[a]) * np.arange(b - a) / (b - a)
        elif a > 0:
            lo = t[a - 1]
            t[a:b] = lo + (t[a] - lo) * np.arange(1, b - a + 1) / (b - a)
    return t


def _aligned_times(prototype, members, rate, radii, aligner):
    """Mean over members of the mean time of the samples aligned with each
    waypoint; ``aligner`` is DBA's :class:`~skpih._core.averaging.Aligner`
    class of the alignment (its optimal paths, unbounded)."""
    n_b = prototype.shape[0]
    step = aligner(members, radii, n_b)
    step._align(np.ascontiguousarray(prototype))
    total = np.zeros(n_b)
    for k in range(len(members)):
        path = step.paths[k, :step.n_steps[k]]
        sums = np.bincount(path[:, 0], weights=path[:, 1], minlength=n_b)
        counts = np.bincount(path[:, 0], minlength=n_b)
        total += sums / counts / rate
    return total / len(members)


def prototype_times(spec, prototype, members, layout, rate):
    """Times in seconds ``(n_waypoints,)`` of a prototype's waypoints.

    ``spec`` is the prototype's
    :class:`~skpih._core.averaging.AveragingSpec`, ``members`` the
    validated demonstrations it was averaged from, ``rate`` their sampling
    rate in Hz.
    """
    n_w = prototype.shape[0]
    if spec.averaging == "mean":
        if not spec.resampling:  # sample by sample, of one length
            return np.arange(n_w) / rate
        s = np.linspace(0.0, 1.0, n_w)
        times = np.zeros(n_w)
        for demo in members:
            own = path_parameter(demo, spec.parametrization, layout)
            times += np.interp(s, own, np.arange(demo.shape[0]) / rate)
        return strictly_increasing(times / len(members))
    qdtw = spec.orientation == "qdtw"
    if layout == "pose" and not qdtw:
        prototype = prototype[:, POSITION]
        members = [np.ascontiguousarray(m[:, POSITION]) for m in members]
    radii = np.array([check_window(spec.window, prototype.shape[0], m.shape[0])
                      for m in members], dtype=np.int64)
    aligner = (partial(PoseAligner, orientation_weight=spec.orientation_weight)
               if qdtw else Aligner)
    times = _aligned_times(prototype, members, rate, radii, aligner)
    return strictly_increasing(times)


def resample_at(traj, rate, times, layout):
    """``traj`` (sampled at ``rate`` Hz from time 0) at ``times`` (seconds,
    at most its duration): linear interpolation of every channel, pose
    quaternions normalised afterwards (signs are continuous in validated
    data, so this follows the shorter arc)."""
    own = np.arange(traj.shape[0]) / rate
    out = np.column_stack([np.interp(times, own, traj[:, c])
                           for c in range(traj.shape[1])])
    if layout == "pose":
        out[:, QUATERNION] = unit(out[:, QUATERNION], "the resampled prefix")
    return out


def prefix_grid(traj, rate, step):
    """Times ``0, step, 2 step, ...`` within the duration of ``traj``."""
    duration = (traj.shape[0] - 1) / rate
    return np.arange(int(np.floor(duration / step + 1e-9)) + 1) * step
