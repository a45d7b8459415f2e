"""A zone born at the wall by an inflow that ramps up from 0 (docs: docs/model.md §3.3)."""

import math
from fractions import Fraction as F

import pytest

import thickflow_events as tfe
from thickflow_events import laws

M = tfe.ThickFlow(F(3, 10), 1, F(1, 2))
MF = tfe.ThickFlow(0.3, 1.0, 0.5)


@pytest.mark.parametrize("a,g", [(0.1, 0.0), (1.0, 0.25), (3.0, 0.49), (0.01, 0.5)])
def test_the_birth_speed_solves_the_self_similar_system(a, g):
    """s, with the front's emitted deficit and the wall's r_x, puts r = 0 at the front: r_x s + a = 0."""
    s = laws.ramp_birth_front_speed(MF, a, g)
    assert -MF.v <= s < 0
    D = laws.front_emitted_deficit(MF, s, g)
    E = laws.wall_emitted_excess(MF, D, a)
    r_x = laws.rolling_slope(MF, D, E)
    assert r_x * s + a == pytest.approx(0, abs=1e-12 * a)
    # the engine's own regime-B law, from that excess, gives the same speed back
    assert laws.front_regime_B_speed_from_excess(MF, E, g) == pytest.approx(s, rel=1e-12)


def test_over_a_critical_pile_the_birth_front_runs_at_minus_v_exactly():
    """Exact mode: over ground at theta_f the root is rational, s = -v, and the run stays exact."""
    sim = tfe.Simulation(M, inflow=[(0, 0), (10, 1)], pile=[(-20, 0), (0, 10)], check=True)
    sim.run_until(5)
    assert sim.regime == "B" and sim.front == F(-3, 2)
    assert sim.r(0) == F(1, 2) and sim.r(F(-3, 2)) == 0 and sim.r(F(-3, 4)) == F(1, 4)
    assert sim.mass() - sim.initial_mass == sim.inflow_mass()


def test_an_irrational_birth_speed_stays_exact_in_its_quadratic_field():
    """Exact mode: over the flat floor the root is irrational; the run goes on exactly in Q(sqrt(D))."""
    from thickflow_events.surd import QuadraticSurd
    sim = tfe.Simulation(M, inflow=[(0, 0), (10, 1)], check=True)
    events = sim.run_until(40)
    s = laws.ramp_birth_front_speed(M, F(1, 10), 0)
    assert isinstance(s, QuadraticSurd) and -M.v < s < 0
    A, B, C = F(1, 10) + M.v_u * M.theta_f, F(1, 10) * (M.v_u - M.v), F(1, 10) * M.v * M.v_u
    assert A * s * s - B * s - C == 0                         # the root, exactly
    assert any(isinstance(e.time, QuadraticSurd) for e in events)
    assert sim.mass() - sim.initial_mass == sim.inflow_mass()  # exact, with irrational breakpoints
    approx = tfe.Simulation(MF, inflow=[(0.0, 0.0), (10.0, 1.0)])
    floats = approx.run_until(40.0)
    assert [e.kind for e in floats] == [e.kind for e in events]
    assert all(f.time == pytest.approx(float(e.time), rel=1e-12) for f, e in zip(floats, events))
    for x in (-6, -4, -2, -1, 0):
        assert approx.h(float(x)) == pytest.approx(float(sim.h(x)), rel=1e-12, abs=1e-12)


def test_an_exact_checkpoint_of_an_irrational_run_reloads_exactly():
    """A checkpoint writes a + b*sqrt(d) exactly and the reloaded run gives the same events."""
    sim = tfe.Simulation(M, inflow=[(0, 0), (10, 1)])
    sim.run_until(25)
    again = tfe.Simulation.from_json(sim.to_json())
    assert again.profiles() == sim.profiles()
    assert [(e.kind, e.time, e.x) for e in again.run_events(8)] == [(e.kind, e.time, e.x) for e in sim.run_events(8)]


def test_a_second_independent_square_root_is_refused_naming_float_mode():
    """Exact mode: a second birth by a ramp over ground the first one laid needs a root of a surd: refused."""
    sim = tfe.Simulation(M, inflow=[(0, 0), (2, F(1, 5)), (2, 0), (100, 0), (110, 1)])
    with pytest.raises(tfe.UnsupportedRegimeError) as info:
        sim.run_until(120)
    assert "float mode" in str(info.value) and info.value.time == 100


def test_float_ramp_birth_runs_and_balances_its_mass():
    """Float mode: the front leaves the wall at the root of the quadratic, and the mass balances."""
    sim = tfe.Simulation(MF, inflow=[(0.0, 0.0), (10.0, 1.0)], check=True)
    sim.run_until(6.0)
    a, v, vu, G = 0.1, 0.3, 1.0, 0.5
    root = (a * (vu - v) - math.sqrt((a * (vu - v)) ** 2 + 4 * a * v * vu * (a + vu * G))) / (2 * (a + vu * G))
    assert sim.front == pytest.approx(6 * root, rel=1e-12)
    assert sim.mass() - sim.initial_mass == pytest.approx(sim.inflow_mass(), rel=1e-12)


def test_a_restart_by_a_ramp_after_a_stop_is_born_again():
    """Pouring that stops, then ramps up from 0 again, starts a second zone by the same law."""
    sim = tfe.Simulation(MF, inflow=[(0.0, 1.0), (5.0, 1.0), (5.0, 0.0), (30.0, 0.0), (40.0, 1.0)], check=True)
    kinds = [e.kind for e in sim.run_until(45.0)]
    assert kinds.count(tfe.EventKind.POURING_STARTED) == 1 and tfe.EventKind.ZONE_FROZEN in kinds
    assert sim.mass() - sim.initial_mass == pytest.approx(sim.inflow_mass(), rel=1e-12)


def test_an_inflow_that_touches_0_and_rises_ends_its_zone_and_starts_a_new_one():
    """r0 falling linearly to 0 and rising at once: the zone gets a regime-B tail at the wall as a new zone is born there."""
    sim = tfe.Simulation(M, inflow=[(0, 1), (20, 1), (24, 0), (30, 1)], check=True)
    events = sim.run_until(25)
    assert [e.kind for e in events if e.time == 24] == [tfe.EventKind.POURING_STOPPED]
    assert len(sim.state.zones) == 2 and sim.state.zones[0].upper.regime is tfe.events.Regime.B
    assert sim.state.zones[1].lower.regime is tfe.events.Regime.B and sim.state.wall_zone is sim.state.zones[1]
    assert sim.zones()[0][1] < -M.v * 1                       # the regime-B tail born at t = 24 outruns the grains
    assert sim.mass() - sim.initial_mass == sim.inflow_mass()
