"""Shared test helpers: Hypothesis strategies for exact parameters, and a registered profile."""

import os
from fractions import Fraction

from hypothesis import HealthCheck, settings, strategies as st

settings.register_profile(
    "default", deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile(
    "thorough", deadline=None, max_examples=1000, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


def positive_rationals(lo=Fraction(1, 10), hi=Fraction(10), denominator=20):
    """Positive rationals in [lo, hi] with small denominators (exact, never floats)."""
    return st.fractions(min_value=lo, max_value=hi, max_denominator=denominator)


@st.composite
def paper_parameters(draw):
    """(v, v_u, theta_f, r0) as positive rationals."""
    return tuple(draw(positive_rationals()) for _ in range(4))


def pytest_addoption(parser):
    """Seed and size of the seeded stress run: ``pytest --stress-seed 7 --stress-count 5000``."""
    parser.addoption("--stress-seed", type=int, default=int(os.environ.get("THICKFLOW_STRESS_SEED", 20261215)))
    parser.addoption("--stress-count", type=int, default=int(os.environ.get("THICKFLOW_STRESS_COUNT", 1000)))
