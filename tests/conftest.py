"""Shared test configuration."""

import os

from hypothesis import HealthCheck, settings

# numba compiles on first call: no per-example deadline; CI is a shared 2-core machine.
# The default profile draws the same examples in every run (a fixed seed per
# test), so that a run's outcome does not depend on its luck;
# HYPOTHESIS_PROFILE=explore draws new ones in every run, to look further.
settings.register_profile(
    "skpih",
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,
)
settings.register_profile(
    "explore",
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "skpih"))
