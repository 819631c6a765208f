"""The kernels' entry points and the argument types skpih calls them with
(private): compiling them ahead of the first call.

numba compiles a kernel on its first call with given argument types, and the
kernels it calls with it; ``cache=True`` keeps the machine code on disk for
the next process. :data:`ENTRY_POINTS` lists the kernels that skpih's Python
code calls during ``skpih reproduce``, with exactly the types of those calls,
so that :func:`compile_entry_points` compiles (or loads from the cache) all
the machine code the run needs, and the run itself compiles nothing (a test
checks it). ``skpih reproduce`` shares them out (:data:`SHARES`) between its
fork server and its own process before the workers start
(:mod:`skpih.experiments._workers`).
"""

import importlib

from numba import types

_F8 = types.float64
_I8 = types.int64
_BOOL = types.boolean
_F8_1D = types.float64[::1]
_F8_2D = types.float64[:, ::1]
_F8_3D = types.float64[:, :, ::1]
_I8_1D = types.int64[::1]
_I8_2D = types.int64[:, ::1]
_I8_3D = types.int64[:, :, ::1]

#: ``"module.kernel"`` of :mod:`skpih._kernels` -> the argument types of
#: skpih's calls (float64 and int64 C-contiguous arrays, Python ints, floats
#: and bools).
ENTRY_POINTS = {
    "sweep.cdist_block": (_F8_2D, _I8_1D, _I8_1D, _F8_2D, _I8_1D, _I8_1D,
                          _I8_1D, _I8_2D, _I8, _I8, _BOOL, _I8, _F8, _I8),
    "bounds.nearest_block": (_F8_2D, _I8_1D, _F8_2D, _I8_1D, _I8_1D, _F8_2D,
                             _I8_2D, _BOOL, _I8, _F8),
    "bounds.lower_bounds": (_F8_2D, _I8_1D, _F8_2D, _I8_1D, _F8_3D, _F8_3D,
                            _I8, _I8),
    "paths.align_all": (_F8_2D, _F8_2D, _I8_1D, _I8_1D, _I8, _F8, _I8_3D,
                        _I8_1D, _F8_1D, _F8_1D),
    "dba.accumulate_barycenter": (_F8_2D, _F8_2D, _I8_1D, _I8_3D, _I8_1D),
    "open_end.three_axes_block": (_F8_2D, _I8_1D, _F8_2D, _I8_1D, _I8_2D,
                                  _I8, _I8),
    "screen.screen": (_F8_2D, _I8, _BOOL, _F8, _F8, _F8, _F8, _F8),
    "screen.unit_continuous": (_F8_2D, _I8_1D, _I8, _F8),
}


#: :data:`ENTRY_POINTS` in two shares of about equal compile time (about
#: 9 s each on a 2-core machine, 15 s in one process): the fork server of
#: ``skpih reproduce`` compiles the first before it forks any worker, the
#: command's process the second meanwhile. ``wavefront``, the costliest
#: kernel called by others, is compiled once: ``cdist_block`` and
#: ``nearest_block`` both call it.
SHARES = (
    ("sweep.cdist_block", "bounds.nearest_block", "bounds.lower_bounds"),
    ("paths.align_all", "open_end.three_axes_block",
     "dba.accumulate_barycenter", "screen.screen", "screen.unit_continuous"),
)


def compile_entry_points(names):
    """Compile the entry points ``names`` (keys of :data:`ENTRY_POINTS`) for
    their argument types, or load them from numba's cache."""
    for name in names:
        module, kernel = name.split(".")
        dispatcher = getattr(
            importlib.import_module(f"{__package__}.{module}"), kernel)
        dispatcher.compile(ENTRY_POINTS[name])
