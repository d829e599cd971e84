"""Shared test settings: hypothesis profiles sized for a 2-core CI machine."""

from __future__ import annotations

import os
from pathlib import Path

from hypothesis import HealthCheck, settings

REPOSITORY = Path(__file__).resolve().parents[1]

# "ci" (the default) draws the same examples on every run (derandomize), so that a run is
# reproducible and a pass on a clean clone means the same pass in CI; "thorough"
# (HYPOTHESIS_PROFILE=thorough) explores new random examples, and what it finds is kept as
# an @example in the test.
settings.register_profile(
    "ci", max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,
)
settings.register_profile("thorough", max_examples=2000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def pytest_addoption(parser):
    parser.addoption("--run-slow", action="store_true", default=False,
                     help="also run the long studies marked slow (CI runs their small versions)")


def pytest_collection_modifyitems(config, items):
    import pytest

    if config.getoption("--run-slow") or os.environ.get("HYPERASCENT_RUN_SLOW") == "1":
        return
    skip = pytest.mark.skip(reason="slow study: run with --run-slow or HYPERASCENT_RUN_SLOW=1")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)
