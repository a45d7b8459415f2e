"""Float and exact runs of the same scenario agree event by event."""

import random
from fractions import Fraction

from hypothesis import example, given, settings, strategies as st

import thickflow_events as tfe

from helpers import agree, floated
from scenarios import random_inflow, random_model_args, random_pile

SCENARIOS = {
    "critical pile": dict(r0=1, pile=[(-4, 0), (0, 2)]),
    "stop": dict(inflow=[(0, 1), (20, 1), (20, 0)]),
    "stop and restart": dict(inflow=[(0, 1), (20, 1), (20, 0), (40, 0), (40, 1)]),
    "ramp down": dict(inflow=[(0, 1), (30, 0)]),
    "jump down": dict(inflow=[(0, 1), (15, 1), (15, Fraction(1, 5))]),
    "ramp up": dict(inflow=[(0, Fraction(1, 2)), (30, 2)]),
    "pile": dict(r0=1, pile=[(-6, 0), (-4, Fraction(1, 2)), (-1, 1), (0, Fraction(3, 2))]),
}


def run_pair(model_args, kw, n=40):
    exact = tfe.Simulation(tfe.ThickFlow(*model_args), **kw)
    approx = tfe.Simulation(tfe.ThickFlow(*map(float, model_args)), **floated(kw))
    return exact.run_events(n), approx.run_events(n), exact, approx


def test_named_scenarios_float_equals_exact():
    """Every named scenario gives the same events in float and exact mode, to 1e-9 relative."""
    for name, kw in SCENARIOS.items():
        e, f, exact, approx = run_pair((Fraction(3, 10), 1, Fraction(1, 2)), kw)
        assert e, name
        agree(e, f)
        assert abs(approx.mass() - float(exact.mass())) <= 1e-9 * (1 + float(exact.mass()))


@settings(max_examples=40, deadline=None)
@given(st.integers(min_value=0, max_value=2**32))
@example(3753)       # a downhill arrival leaving a front's speed unchanged but for rounding
@example(32170)      # r0 ramps to 0 and up again just as the zone freezes against the wall
def test_random_scenarios_float_equals_exact(seed):
    """On random piles and schedules the float run follows the exact one, or both stop the same way."""
    rng = random.Random(seed)
    args = random_model_args(rng)
    kw = dict(inflow=random_inflow(rng))
    if rng.random() < 0.7:
        kw["pile"] = random_pile(rng, args[2])
    try:
        e, f, _, _ = run_pair(args, kw, n=30)
    except tfe.UnsupportedRegimeError:
        return
    agree(e, f)


def test_float_detachment_does_not_split_again_at_a_rounded_break():
    """Seed 2097152: in floats a break a rounding error from the split point ended there, not a new split."""
    rng = random.Random(2097152)
    args = random_model_args(rng)
    kw = dict(inflow=random_inflow(rng))
    if rng.random() < 0.7:
        kw["pile"] = random_pile(rng, args[2])
    e, f, _, _ = run_pair(args, kw, n=30)
    agree(e, f)
