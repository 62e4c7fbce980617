"""Test set-up: one Hypothesis profile for the whole suite (derandomised, so CI cannot flake),
chosen by CGCONFORM_PROFILE (quick | default | thorough)."""
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

from cgconform.properties.target import set_suite_xla_flags

# before any test computes on jax, in every worker: otherwise whether impl on jax is compiled, and
# the bits jax's adapters give, would depend on which test a worker happens to run first
set_suite_xla_flags()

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
