"""Finite tables and closed cells (docs/model.md §3.5): exact checks."""

from fractions import Fraction as F

import pytest
from hypothesis import given, strategies as st

import thickflow_events as tfe
from thickflow_events.analytic import PouringSolution
from thickflow_events.engine import EventKind

from conftest import paper_parameters, positive_rationals

from helpers import PAPER


@given(paper_parameters(), positive_rationals(F(1, 2), F(20)))
def test_open_edge_reaches_the_steady_state_exactly(params, L):
    """On a table the pile becomes h = theta_f (x + L), r = r0 at exactly t_edge + L/v_u + L/v, spilling v r0."""
    v, v_u, theta_f, r0 = params
    model = tfe.ThickFlow(v, v_u, theta_f)
    sim = tfe.Simulation(model, r0=r0, far=tfe.OpenEdge(at=-L))
    events = list(sim.events())
    edge = next(e for e in events if e.kind is EventKind.FRONT_AT_EDGE)
    sol = PouringSolution(v, v_u, theta_f, r0)
    assert edge.x == -L and sol.front(edge.time) == -L          # the unbounded solution until then
    last = events[-1]
    assert last.kind is EventKind.STEADY_STATE and last.time == edge.time + L / v_u + L / v
    r, h = sim.profiles()
    assert r == tfe.PiecewiseLinear([], constant=r0) and h == tfe.PiecewiseLinear([(-L, 0), (0, theta_f * L)])
    assert sim.outflow_rate() == v * r0
    sim.run_until(last.time + 50)
    assert sim.mass() + sim.outflow() == sim.inflow_mass()
    assert sim.next_event_time() is None


@given(paper_parameters(), positive_rationals(F(1, 2), F(20)), st.fractions(0, 1))
def test_mass_balance_with_outflow_is_exact(params, L, f):
    """mass() + outflow() = PAPER(0) + v * integral of r0, as rationals, at any time."""
    v, v_u, theta_f, r0 = params
    sim = tfe.Simulation(tfe.ThickFlow(v, v_u, theta_f), r0=r0, far=tfe.OpenEdge(at=-L))
    t_end = 3 * (L / v + L / v_u) + 10 * (v + v_u) * r0 / (v * v_u * theta_f)
    sim.run_until(f * t_end)
    assert sim.mass() + sim.outflow() == v * r0 * sim.time


def test_outflow_before_the_edge_is_zero_and_then_grows():
    """Nothing spills until the front reaches the edge; then the outflow grows at v r(-L)."""
    sim = tfe.Simulation(PAPER, r0=1, far=tfe.OpenEdge(at=-10))
    sim.run_until(F(90))
    assert sim.outflow() == 0 and sim.outflow_rate() == 0
    sim.run_until(F(120))
    assert sim.outflow() > 0 and sim.outflow_rate() == PAPER.v * sim.r(F(-10))


@given(paper_parameters(), positive_rationals(F(1, 2), F(8)))
def test_closed_cell_is_periodic_with_a_uniform_rise(params, L):
    """Once one zone spans the cell, r(t + P) = r(t) and h(t + P) = h(t) + v r0 P / L, P = L/v + L/v_u."""
    v, v_u, theta_f, r0 = params
    model = tfe.ThickFlow(v, v_u, theta_f)
    sim = tfe.Simulation(model, r0=r0, far=tfe.ClosedWall(at=-L))
    P = sim.cell_period
    assert P == L / v + L / v_u
    ev = next(e for e in sim.events() if e.kind is EventKind.FRONT_AT_CLOSED_WALL)
    t1 = ev.time + P / 3
    sim.run_until(t1)
    r1, h1 = sim.profiles()
    for k in (1, 2):
        sim.run_until(t1 + k * P)
        r2, h2 = sim.profiles()
        assert r2 == r1
        assert h2 == h1 + k * v * r0 * P / L


def test_regime_A_arrival_reflects_a_step_of_height_one_plus_v_over_vu_times_the_jump():
    """A regime-A front meeting the closed wall reflects its jump as a step in h of height (1 + v/v_u) r-."""
    L = F(2)
    sim = tfe.Simulation(PAPER, r0=1, far=tfe.ClosedWall(at=-L))
    ev = sim.step()
    assert ev.kind is EventKind.FRONT_AT_CLOSED_WALL and ev.time == L / PAPER.v
    r_minus = 1 - PAPER.v * PAPER.k * PAPER.theta_f * ev.time          # the jump decays at v k theta_f on a flat floor
    sim.run_until(ev.time + F(1, 2))
    x_step = -L + PAPER.v_u * F(1, 2)
    h = sim.profiles()[1]
    assert x_step in h.jumps
    assert h.left(x_step) - h.right(x_step) == (1 + PAPER.v / PAPER.v_u) * r_minus
    assert sim.r(-L) == 0


def test_a_stop_on_a_table_freezes_down_to_the_edge():
    """Stopping the pouring on a table: the tail runs down to the edge and the pile freezes."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (120, 1), (120, 0)], far=tfe.OpenEdge(at=-10), check=True)
    events = list(sim.events())
    assert events[-1].kind is EventKind.ZONE_FROZEN and events[-1].x == -10
    assert sim.zones() == [] and sim.outflow_rate() == 0
    assert sim.mass() + sim.outflow() == PAPER.v * 120


def test_closed_cell_stop_freezes_against_the_wall():
    """In a closed cell after a stop the tail reaches the wall and nothing rolls; nothing is lost."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (40, 1), (40, 0)], far=tfe.ClosedWall(at=-5), check=True)
    events = list(sim.events())
    assert events[-1].kind is EventKind.ZONE_FROZEN and sim.zones() == []
    assert sim.mass() == PAPER.v * 40 and sim.outflow() == 0


def test_a_closed_cell_whose_pouring_ramps_down_to_0_freezes_against_its_wall():
    """Pouring ramped down to 0 over [10, 11]: r falls to 0 just below the reflected step while
    R_x < k theta_f, the part above carries the step up (docs/model.md §3.2), both parts freeze,
    and the cell holds every grain poured, exactly."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (10, 1), (11, 0)], far=tfe.ClosedWall(at=-2), check=True)
    events = list(sim.events())
    kinds = [e.kind.value for e in events]
    assert kinds[-3:] == ["detachment", "zone_frozen", "zone_frozen"] and events[-3].time == F(3620, 231)
    assert sim.zones() == [] and sim.next_event_time() is None
    assert sim.mass() == sim.inflow_mass() == PAPER.v * (10 + F(1, 2))


@pytest.mark.parametrize("far,word", [
    (tfe.OpenEdge(at=1), "< 0"), (tfe.ClosedWall(at=0), "< 0"),
    (tfe.OpenEdge(at=-10, height=1), "height"), ("edge", "OpenEdge"),
])
def test_bad_far_boundaries_are_refused(far, word):
    """A far boundary at or right of the wall, a wrong edge height, or another object is refused."""
    with pytest.raises((ValueError, TypeError), match=word):
        tfe.Simulation(PAPER, r0=1, far=far)


def test_pile_beyond_the_far_boundary_is_refused():
    """A pile that starts left of the far boundary raises ValueError saying where."""
    with pytest.raises(ValueError, match="beyond the far boundary"):
        tfe.Simulation(PAPER, r0=1, pile=[(-12, 0), (0, 1)], far=tfe.ClosedWall(at=-10))


def test_places_beyond_the_far_boundary_are_refused():
    """h(x) left of the far boundary raises ValueError."""
    sim = tfe.Simulation(PAPER, r0=1, far=tfe.OpenEdge(at=-10))
    with pytest.raises(ValueError, match="far boundary"):
        sim.h(F(-11))


def test_float_and_exact_agree_on_far_boundaries():
    """Float runs follow exact runs on a table and in a cell, event by event."""
    for far_e, far_f in ((tfe.OpenEdge(at=-10), tfe.OpenEdge(at=-10.0)), (tfe.ClosedWall(at=-2), tfe.ClosedWall(at=-2.0))):
        e = tfe.Simulation(PAPER, r0=1, far=far_e).run_events(30)
        f = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0, far=far_f).run_events(30)
        assert [a.kind for a in e] == [b.kind for b in f]
        assert all(abs(b.time - float(a.time)) <= 1e-9 * (1 + float(a.time)) for a, b in zip(e, f))
