"""An edge with r = 0 and r_x = 0 beside it: nothing rolls on that stretch, so it is static at once (docs: docs/model.md §3.3)."""

from fractions import Fraction as F

import pytest

import thickflow_events as tfe

M = tfe.ThickFlow(F(3, 10), 1, F(1, 2))
MF = tfe.ThickFlow(0.3, 1.0, 0.5)
# r0 = 1 - 3 t / 26 keeps r uniform over the zone of the paper's problem, so at t_1 = 26/3 r is 0
# all along it, just as the front turns from regime A to B.
UNIFORM = [(0, 1), (F(26, 3), 0)]


def test_a_zone_empty_all_along_freezes_at_once_as_it_stands():
    """The tail born at the wall finds r = 0 below it down to the front: the zone freezes at t_1, h as it was."""
    sim = tfe.Simulation(M, inflow=UNIFORM, check=True)
    events = sim.run_until(20)
    assert [(e.kind, e.time, e.x) for e in events] == [
        (tfe.EventKind.POURING_STOPPED, F(26, 3), 0), (tfe.EventKind.ZONE_FROZEN, F(26, 3), F(-13, 5))]
    r, h = sim.profiles()
    assert r.max() == 0 and [p[:2] for p in h.points] == [(F(-13, 5), 0), (0, 1)] and h(F(-13, 10)) == F(1, 2)
    assert sim.mass() - sim.initial_mass == sim.inflow_mass() == F(13, 10)


def test_the_tail_path_shows_the_jump():
    """The tail's recorded path stands still in time and jumps from the wall to the front."""
    sim = tfe.Simulation(M, inflow=UNIFORM, history=True)
    sim.run_until(10)
    tail = [p for p in sim.boundary_paths() if p.kind == "tail"]
    assert [p.points for p in tail] == [((F(26, 3), 0), (F(26, 3), F(-13, 5)))]


def test_float_freezes_at_once_too():
    """Float mode finds the same empty zone within rounding and freezes it at the same instant."""
    sim = tfe.Simulation(MF, inflow=[(0.0, 1.0), (26 / 3, 0.0)], check=True)
    events = sim.run_until(20.0)
    assert [e.kind for e in events] == [tfe.EventKind.POURING_STOPPED, tfe.EventKind.ZONE_FROZEN]
    assert events[-1].time == pytest.approx(26 / 3, rel=1e-12) and events[-1].x == pytest.approx(-2.6, rel=1e-12)
    assert sim.h(0.0) == pytest.approx(1.0, rel=1e-12) and sim.h(-1.3) == pytest.approx(0.5, rel=1e-12)


@pytest.mark.parametrize("start", [2, 4, 12])
def test_a_late_uniform_ramp_runs_to_the_end_exactly_and_in_floats(start):
    """The same ramp, begun later, stops on a pile the paper's problem laid: exact and float agree, mass balances."""
    inflow = [(0, 1), (start, 1), (start + F(26, 3), 0)]
    exact = tfe.Simulation(M, inflow=inflow, check=True)
    ke = [e.kind for e in exact.run_until(200)]
    assert ke[-1] is tfe.EventKind.ZONE_FROZEN and not exact.state.zones
    assert exact.mass() - exact.initial_mass == exact.inflow_mass()
    approx = tfe.Simulation(MF, inflow=[(float(t), float(q)) for t, q in inflow], check=True)
    approx.run_until(200.0)
    for x in (-8, -5, -3, -1, 0):
        assert approx.h(float(x)) == pytest.approx(float(exact.h(x)), rel=1e-12, abs=1e-12)
