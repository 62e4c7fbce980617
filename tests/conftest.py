"""Test set-up: one Hypothesis profile for the whole suite (derandomised, so CI cannot flake),
chosen by CGCONFORM_PROFILE (quick | default | thorough)."""
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

PROFILE = os.environ.get("CGCONFORM_PROFILE", "default")

settings.register_profile("default", max_examples=40, derandomize=True, database=None, deadline=None,
                          suppress_health_check=list(HealthCheck))
settings.register_profile("quick", max_examples=15, derandomize=True, database=None, deadline=None,
                          suppress_health_check=list(HealthCheck))
settings.register_profile("thorough", max_examples=1000, derandomize=True, database=None, deadline=None,
                          suppress_health_check=list(HealthCheck))
settings.load_profile(PROFILE)


@pytest.fixture(autouse=True)
def _quiet_numpy():
    with np.errstate(all="ignore"):
        yield
