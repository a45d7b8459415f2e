"""Bad input is refused with an error that names the argument, the value and the fix."""

import math
from fractions import Fraction

import pytest

import thickflow_events as tfe
from thickflow_events.engine import EventKind

from helpers import PAPER


@pytest.mark.parametrize("name", ["v", "v_u", "theta_f"])
@pytest.mark.parametrize("bad", [-1, 0, Fraction(-1, 2), -0.5, 0.0, math.nan, math.inf, -math.inf])
def test_bad_model_parameter_is_a_value_error_naming_it(name, bad):
    """A negative, zero, NaN or infinite parameter raises ValueError naming the parameter and its value."""
    args = {"v": Fraction(3, 10), "v_u": 1, "theta_f": Fraction(1, 2)}
    if isinstance(bad, float):
        args = {k: float(v) for k, v in args.items()}
    args[name] = bad
    with pytest.raises(ValueError) as info:
        tfe.ThickFlow(**args)
    assert name in str(info.value) and repr(bad) in str(info.value)


@pytest.mark.parametrize("bad", [-1, 0, math.nan, math.inf])
def test_bad_r0_is_a_value_error_naming_it(bad):
    """A non-positive or non-finite r0 raises ValueError naming r0 and its value."""
    model = PAPER if isinstance(bad, int) else tfe.ThickFlow(0.3, 1.0, 0.5)
    with pytest.raises(ValueError) as info:
        tfe.Simulation(model, r0=bad)
    assert "r0" in str(info.value) and repr(bad) in str(info.value)


def test_float_time_in_exact_run_is_a_type_error_with_the_fix():
    """run_until(2.5) in an exact run raises TypeError naming the argument and suggesting Fraction('2.5')."""
    sim = tfe.Simulation(PAPER, r0=1)
    with pytest.raises(TypeError) as info:
        sim.run_until(2.5)
    assert "Fraction('2.5')" in str(info.value) and "t " in str(info.value)
    assert sim.time == 0


def test_float_r0_in_exact_model_is_a_type_error():
    """A float r0 with an exact model raises TypeError suggesting a Fraction."""
    with pytest.raises(TypeError, match=r"r0 .*Fraction\('0.5'\)"):
        tfe.Simulation(PAPER, r0=0.5)


def test_float_place_in_exact_run_is_a_type_error():
    """sim.h(-1.5) in an exact run raises TypeError suggesting Fraction('-1.5')."""
    sim = tfe.Simulation(PAPER, r0=1)
    with pytest.raises(TypeError, match=r"Fraction\('-1.5'\)"):
        sim.h(-1.5)


def test_mixing_fraction_and_float_parameters_is_refused():
    """An exact Fraction next to a float in the parameters raises TypeError naming both."""
    with pytest.raises(TypeError) as info:
        tfe.ThickFlow(Fraction(3, 10), 1.0, 1)
    assert "v_u" in str(info.value) and "v " in str(info.value)


def test_exact_true_refuses_floats():
    """ThickFlow(..., exact=True) with a float raises TypeError with the Fraction fix."""
    with pytest.raises(TypeError, match=r"Fraction\('0.3'\)"):
        tfe.ThickFlow(0.3, 1, 1, exact=True)


@pytest.mark.parametrize("bad", ["3/10", True, None, [1]])
def test_non_numbers_are_type_errors(bad):
    """Strings, bools, None and lists are not parameters; the message names the parameter."""
    with pytest.raises(TypeError, match="v"):
        tfe.ThickFlow(bad, 1, 1)


def test_time_only_moves_forward():
    """run_until(t) with t before the current time raises ValueError showing both times."""
    sim = tfe.Simulation(PAPER, r0=1)
    sim.run_until(Fraction(10))
    with pytest.raises(ValueError) as info:
        sim.run_until(Fraction(9))
    assert "9" in str(info.value) and "10" in str(info.value)
    assert sim.time == 10


def test_place_right_of_the_wall_is_refused():
    """h(x) for x > 0 raises ValueError: the domain ends at the inflow wall."""
    sim = tfe.Simulation(PAPER, r0=1)
    with pytest.raises(ValueError, match="x must be <= 0"):
        sim.h(Fraction(1))


def test_model_must_be_a_thickflow():
    """Simulation(model=...) needs a ThickFlow; the message says how to build one."""
    with pytest.raises(TypeError, match="ThickFlow"):
        tfe.Simulation({"v": 1}, r0=1)


def test_run_events_needs_a_whole_number():
    """run_events(-1) raises ValueError naming n."""
    with pytest.raises(ValueError, match="n must be"):
        tfe.Simulation(PAPER, r0=1).run_events(-1)


def test_unsupported_state_names_time_place_and_law():
    """A state the laws do not cover raises UnsupportedRegimeError with the time, the place and the law."""
    sim = tfe.Simulation(PAPER, r0=1)
    # corrupt the arriving downhill slope so the switch to regime B would retreat (R_x <= k theta_f)
    down = sim.state.zones[0].down
    slope, b, _ = down.segments[0]
    down.segments[0] = (Fraction(-1), b, Fraction(-1) - PAPER.k * PAPER.theta_f)
    with pytest.raises(tfe.UnsupportedRegimeError) as info:
        sim.step()
    err = info.value
    assert err.time == Fraction(26, 3) and err.x == Fraction(-13, 5)
    assert "docs/model.md §3.2" in err.law and "t = 26/3" in str(err) and "x = -13/5" in str(err)
    assert "retreating front" in err.law


def test_model_is_immutable():
    """ThickFlow parameters cannot be changed after construction."""
    with pytest.raises(AttributeError):
        PAPER.v = 1


def test_event_kinds_have_a_fixed_tie_order():
    """Ties resolve in the documented order: freezing, the inflow, the wall, tails, detachment, fronts, the far end, cliffs."""
    order = [EventKind.ZONE_FROZEN, EventKind.POURING_STOPPED, EventKind.POURING_STARTED,
             EventKind.INFLOW_CHANGE, EventKind.UPHILL_AT_WALL, EventKind.UPHILL_AT_TAIL,
             EventKind.DOWNHILL_AT_TAIL, EventKind.TAIL_A_TO_B, EventKind.DETACHMENT,
             EventKind.DOWNHILL_AT_FRONT, EventKind.UPHILL_AT_FRONT, EventKind.FRONT_AT_STATIC_BREAK,
             EventKind.FRONT_A_TO_B, EventKind.FRONT_AT_EDGE, EventKind.FRONT_AT_CLOSED_WALL,
             EventKind.DOWNHILL_AT_EDGE, EventKind.DOWNHILL_AT_CLOSED_WALL, EventKind.FRONT_AT_CLIFF,
             EventKind.DOWNHILL_AT_CLIFF, EventKind.CLIFF_FILLED, EventKind.DOWNHILL_AT_STEP,
             EventKind.STEP_SPENT, EventKind.STEADY_STATE]
    assert [k.rank for k in order] == list(range(len(order))) and len(EventKind) == len(order)
