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


def pytest_collection_modifyitems(config, items):
    """scikit-learn's array-API checks are for estimators that take array-API
    inputs, which skpih's do not claim: they would be skipped, so they are
    not collected."""
    kept = [item for item in items if "array_api" not in item.name]
    if len(kept) != len(items):
        config.hook.pytest_deselected(items=[i for i in items if i not in kept])
        items[:] = kept
