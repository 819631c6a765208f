"""Shared test configuration."""

import os

from hypothesis import HealthCheck, settings

# numba compiles on first call: no per-example deadline; CI is a shared 2-core machine.
settings.register_profile(
    "skpih",
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "skpih"))
