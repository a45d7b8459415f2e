"""Shared test fixtures: Hypothesis strategies for exact parameters, and the Hypothesis profiles.

Profiles: ``default``; ``thorough`` (1000 examples); ``ci`` (derandomized, loaded when ``CI`` is
set) and ``ci-random`` (fresh examples): ``HYPOTHESIS_PROFILE=ci-random pytest``. The shared
pieces of the tests themselves are in ``helpers.py``."""

import os
from fractions import Fraction

from hypothesis import HealthCheck, settings, strategies as st

settings.register_profile(
    "default", deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile(
    "thorough", deadline=None, max_examples=1000, suppress_health_check=[HealthCheck.too_slow])
# CI runs the suite twice: "ci" is derandomized (the same examples on every run, so a failure
# reproduces), "ci-random" draws new ones (CI seeds it from the commit, --hypothesis-seed, so a
# re-run of one commit draws the same); both print the blob that replays a failure
# (@reproduce_failure), so a bug found by chance is not lost.
settings.register_profile(
    "ci", parent=settings.get_profile("default"), derandomize=True, database=None, print_blob=True)
settings.register_profile(
    "ci-random", parent=settings.get_profile("default"), print_blob=True)
# the mutation run (benchmarks/mutation.py): derandomized, and few examples, as it runs once a mutant
settings.register_profile(
    "mutation", parent=settings.get_profile("ci"), max_examples=8)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "default"))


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
    parser.addoption("--stress-count", type=int, default=int(os.environ.get("THICKFLOW_STRESS_COUNT", 600)))
