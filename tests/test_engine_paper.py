"""The engine reproduces the paper's pouring problem exactly, from the laws alone."""

from fractions import Fraction

from hypothesis import given, strategies as st

import thickflow_events as tfe
from thickflow_events.analytic import PouringSolution
from thickflow_events.engine import EventKind

from conftest import paper_parameters

PAPER = (Fraction(3, 10), Fraction(1), Fraction(1, 2), Fraction(1))


def build(params, **kw):
    v, v_u, theta_f, r0 = params
    model = tfe.ThickFlow(v=v, v_u=v_u, theta_f=theta_f)
    return tfe.Simulation(model, r0=r0, **kw), PouringSolution(v, v_u, theta_f, r0)


@given(paper_parameters())
def test_first_40_events_equal_the_closed_forms(params):
    """Events 1..40 come one at a time at exactly t_n, odd ones at the front (-m lambda), even at x = 0."""
    sim, sol = build(params)
    events = sim.run_events(40)
    assert [ev.index for ev in events] == list(range(1, 41))
    for n, ev in enumerate(events, start=1):
        assert isinstance(ev.time, Fraction) and isinstance(ev.x, Fraction)
        assert ev.time == sol.event_time(n)
        assert ev.x == sol.event_x(n)
        if n == 1:
            assert ev.kind is EventKind.FRONT_A_TO_B
        elif n % 2:
            assert ev.kind is EventKind.DOWNHILL_AT_FRONT
        else:
            assert ev.kind is EventKind.UPHILL_AT_WALL


@given(paper_parameters(), st.lists(st.fractions(0, 1), min_size=1, max_size=4), st.data())
def test_front_and_profiles_equal_the_closed_forms(params, fractions_of_span, data):
    """At random times, the front, h and r at random points equal eqs. (6), (9), (10) exactly."""
    sim, sol = build(params)
    span = sol.event_time(24)
    for f in sorted(fractions_of_span):
        t = f * span
        sim.run_until(t)
        assert sim.time == t
        assert sim.front == sol.front(t)
        front = sim.front
        xs = [front, 2 * front, Fraction(0)] + [
            data.draw(st.fractions(0, 1)) * front * Fraction(3, 2) for _ in range(6)]
        for x in xs:
            assert sim.h(x) == sol.h(x, t), (x, t)
            assert sim.r(x) == sol.r(x, t), (x, t)


@given(paper_parameters(), st.fractions(0, 1))
def test_mass_equals_the_inflow(params, f):
    """The exact mass of the pile equals v r0 t, the paper's mass, at a random time."""
    sim, sol = build(params)
    t = f * sol.event_time(30)
    sim.run_until(t)
    assert sim.mass() == sol.mass(t) == sim.inflow_mass()


def test_paper_parameters_first_events_by_hand():
    """With v = 3/10, v_u = 1, theta_f = 1/2, r0 = 1: t_1 = 26/3 at -13/5, t_2 = 169/15, t_3 = 143/5 at -26/5."""
    sim, _ = build(PAPER)
    ev = sim.run_events(3)
    assert [(e.time, e.x) for e in ev] == [
        (Fraction(26, 3), Fraction(-13, 5)), (Fraction(169, 15), 0), (Fraction(143, 5), Fraction(-26, 5))]
    assert ev[0].front_speed == Fraction(-3, 23)         # -v v_u / (v + 2 v_u)


def test_profiles_are_piecewise_linear_objects_equal_to_pointwise_values():
    """sim.profiles() gives exact PiecewiseLinear r and h that agree with sim.r and sim.h."""
    sim, sol = build(PAPER)
    sim.run_until(Fraction(40))
    r, h = sim.profiles()
    assert isinstance(r, tfe.PiecewiseLinear) and isinstance(h, tfe.PiecewiseLinear)
    for x in (Fraction(-7), Fraction(-3, 2), sim.front, Fraction(0)):
        assert r(x) == sim.r(x) == sol.r(x, sim.time)
        assert h(x) == sim.h(x) == sol.h(x, sim.time)


def test_profiles_vectorised_on_numpy_arrays():
    """sim.r and sim.h accept numpy float arrays and agree with the exact values to rounding."""
    import numpy as np
    sim, sol = build(PAPER)
    sim.run_until(Fraction(50))
    xs = np.linspace(-12.0, 0.0, 37)
    got_h, got_r = sim.h(xs), sim.r(xs)
    assert got_h.shape == xs.shape
    for x, gh, gr in zip(xs, got_h, got_r):
        fx = Fraction(x)
        assert abs(gh - float(sol.h(fx, sim.time))) < 1e-12
        assert abs(gr - float(sol.r(fx, sim.time))) < 1e-12


def test_history_is_kept_only_on_request():
    """sim.history is None by default and holds every event when history=True."""
    sim, _ = build(PAPER)
    sim.run_events(5)
    assert sim.history is None
    sim, _ = build(PAPER, history=True)
    evs = sim.run_events(5)
    assert sim.history == evs


def test_events_generator_advances_time():
    """sim.events() yields each next event and leaves sim.time at that event's time."""
    sim, sol = build(PAPER)
    gen = sim.events()
    for n in range(1, 6):
        ev = next(gen)
        assert sim.time == ev.time == sol.event_time(n)
        assert sim.event_count == n


def test_run_until_includes_an_event_at_exactly_t():
    """run_until(t) processes an event scheduled at exactly t and then sits at t."""
    sim, sol = build(PAPER)
    t3 = sol.event_time(3)
    done = sim.run_until(t3)
    assert [e.time for e in done] == [sol.event_time(1), sol.event_time(2), t3]
    assert sim.time == t3 and sim.run_until(t3) == []


def test_zones_lists_the_single_rolling_interval():
    """With constant pouring, one zone spans [front, 0]."""
    sim, sol = build(PAPER)
    sim.run_until(Fraction(35))
    assert sim.zones() == [(sol.front(Fraction(35)), 0)]
