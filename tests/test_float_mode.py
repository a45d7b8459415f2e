"""Float mode: floats in, floats out, agreeing with the exact run to rounding, event by event."""

from fractions import Fraction

from hypothesis import given

import thickflow_events as tfe

from conftest import paper_parameters
from helpers import PAPER_FLOAT, close


@given(paper_parameters())
def test_float_run_agrees_with_exact_event_by_event(params):
    """The float run of the same rational problem matches the exact run to 1e-9 relative at every event."""
    v, v_u, theta_f, r0 = params
    exact = tfe.Simulation(tfe.ThickFlow(v, v_u, theta_f), r0=r0)
    approx = tfe.Simulation(tfe.ThickFlow(float(v), float(v_u), float(theta_f)), r0=float(r0))
    for e, f in zip(exact.run_events(40), approx.run_events(40)):
        assert f.kind is e.kind and f.index == e.index
        assert isinstance(f.time, float) and isinstance(f.x, float)
        assert close(f.time, e.time) and close(f.x, e.x)
        assert close(f.front_speed, e.front_speed)
        if e.emitted is None:
            assert f.emitted is None
        else:
            assert close(f.emitted, e.emitted)


def test_float_long_run_stays_close():
    """After 4000 float events the time and the front still agree with exact to 1e-9 relative."""
    args = (Fraction(3, 10), Fraction(1), Fraction(1, 2))
    exact = tfe.Simulation(tfe.ThickFlow(*args), r0=1)
    approx = tfe.Simulation(tfe.ThickFlow(*map(float, args)), r0=1.0)
    e = exact.run_events(4000)[-1]
    f = approx.run_events(4000)[-1]
    assert close(f.time, e.time) and close(approx.front, exact.front)
    assert close(approx.mass(), exact.mass())


def test_float_mode_values_are_floats():
    """In float mode every time, place and profile value is a Python float."""
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1, 0.5), r0=1)
    ev = sim.run_events(3)[-1]
    assert not sim.model.exact
    assert all(isinstance(x, float) for x in (ev.time, ev.x, sim.front, sim.h(-1.0), sim.r(-1.0), sim.mass()))


def test_exact_false_forces_float_mode_from_rationals():
    """ThickFlow(..., exact=False) runs in floats even when given Fractions."""
    sim = tfe.Simulation(PAPER_FLOAT, r0=1)
    assert isinstance(sim.run_events(1)[0].time, float)
    assert abs(sim.time - 26 / 3) < 1e-12
