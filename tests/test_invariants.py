"""The invariants of docs/model.md §5 hold exactly, after every event and between events."""

from fractions import Fraction

from hypothesis import given, strategies as st

import thickflow_events as tfe
from thickflow_events.checks import check_state

from conftest import paper_parameters, positive_rationals


def sim_for(params, **kw):
    v, v_u, theta_f, r0 = params
    return tfe.Simulation(tfe.ThickFlow(v, v_u, theta_f), r0=r0, **kw)


@given(paper_parameters())
def test_check_passes_after_every_event(params):
    """_check() (mass balance, r >= 0, h >= pile, slopes <= theta_f, bookkeeping) passes after 30 events."""
    sim = sim_for(params, check=True)
    assert len(sim.run_events(30)) == 30


@given(paper_parameters(), st.lists(st.fractions(0, 1), min_size=2, max_size=6))
def test_mass_balance_is_exact(params, fs):
    """M(t) = M(0) + v * integral of r0, as an equality of rationals, at arbitrary times."""
    sim = sim_for(params)
    v, r0 = params[0], params[3]
    span = 40 * (params[1] + v) ** 2 * r0 / (v * params[1] ** 2 * params[2])
    for f in sorted(fs):
        sim.run_until(f * span)
        assert sim.mass() == v * r0 * sim.time


@given(paper_parameters())
def test_rolling_layer_nonnegative_and_slopes_below_repose(params):
    """r >= 0 everywhere and every slope of h is <= theta_f, at each event and between events."""
    theta_f = params[2]
    times = [ev.time for ev in sim_for(params).run_events(20)]
    sim = sim_for(params)
    for a, b in zip([Fraction(0)] + times, times):
        for t in ((a + b) / 2, b):
            sim.run_until(t)
            r, h = sim.profiles()
            assert r.min() >= 0
            assert max(h.slopes()) <= theta_f
            assert h.min() >= 0


@given(paper_parameters(), st.lists(st.fractions(0, 1), min_size=3, max_size=8))
def test_height_never_decreases(params, fs):
    """h(x, .) never decreases in time at fixed x (slopes stay below repose)."""
    sim = sim_for(params)
    v, v_u, theta_f, r0 = params
    lam = (v + v_u) * r0 / (v_u * theta_f)
    xs = [-lam * Fraction(i, 3) for i in range(0, 13)]
    t_end = 20 * (v + v_u) ** 2 * r0 / (v * v_u ** 2 * theta_f)
    previous = [sim.h(x) for x in xs]
    for f in sorted(fs):
        sim.run_until(f * t_end)
        now = [sim.h(x) for x in xs]
        assert all(b >= a for a, b in zip(previous, now))
        previous = now


@given(paper_parameters(), positive_rationals())
def test_scaling_in_r0(params, a):
    """Multiplying r0 by a multiplies every event time and place, and r and h, by a, exactly."""
    v, v_u, theta_f, r0 = params
    base, scaled = sim_for(params), sim_for((v, v_u, theta_f, a * r0))
    for e1, e2 in zip(base.run_events(16), scaled.run_events(16)):
        assert (e2.time, e2.x, e2.kind) == (a * e1.time, a * e1.x, e1.kind)
    t = base.time * Fraction(21, 20)
    base.run_until(t)
    scaled.run_until(a * t)
    for x in (base.front, base.front / 3, Fraction(0)):
        assert scaled.h(a * x) == a * base.h(x)
        assert scaled.r(a * x) == a * base.r(x)


@given(paper_parameters(), positive_rationals())
def test_scaling_in_speeds(params, b):
    """Multiplying v and v_u by b divides every event time by b and keeps every place, exactly."""
    v, v_u, theta_f, r0 = params
    base, scaled = sim_for(params), sim_for((b * v, b * v_u, theta_f, r0))
    for e1, e2 in zip(base.run_events(16), scaled.run_events(16)):
        assert (e2.time, e2.x, e2.kind) == (e1.time / b, e1.x, e1.kind)
    t = base.time * Fraction(21, 20)
    base.run_until(t)
    scaled.run_until(t / b)
    assert scaled.profiles() == base.profiles()


def test_check_detects_a_broken_state():
    """check_state(), which check=True runs, fails naming the invariant when the state is corrupted
    (each invariant on its own: tests/test_check_invariants.py)."""
    import pytest
    sim = sim_for((Fraction(3, 10), 1, Fraction(1, 2), 1))
    sim.run_events(3)
    check_state(sim)
    up = sim.state.zones[0].up
    slope, b, deficit = up.segments[0]
    up.segments[0] = (slope, b + 1, deficit)      # a made-up jump in h at the front
    with pytest.raises(tfe.InvariantError, match="^characteristics broken at t = 143/5"):
        check_state(sim)
