"""The fast path for one break in flight gives exactly the events and the state of the general path."""

from fractions import Fraction as F

from hypothesis import given

import thickflow_events as tfe

from conftest import paper_parameters
from helpers import PAPER


def state(sim):
    z = sim.state.zones[0]
    return (sim.time, list(z.up.segments), list(z.up.breaks), list(z.down.segments),
            list(z.down.breaks), z.lower.x0, z.lower.t0, z.lower.speed, z.lower.regime)


@given(paper_parameters())
def test_fast_and_general_paths_agree_exactly(params):
    """On the paper's problem the fast path's events and state equal the general path's, rational for rational."""
    v, v_u, theta_f, r0 = params
    model = tfe.ThickFlow(v, v_u, theta_f)
    fast, slow = tfe.Simulation(model, r0=r0), tfe.Simulation(model, r0=r0, fast=False)
    for _ in range(30):
        a, b = fast.step(), slow.step()
        assert a == b
        assert state(fast) == state(slow)
    assert fast._in_fast and not slow._in_fast
    t = fast.time + F(1, 3)
    fast.run_until(t)
    slow.run_until(t)
    assert fast.profiles() == slow.profiles() and fast.mass() == slow.mass()


def test_fast_path_starts_when_one_break_is_left():
    """After a drop of the inflow the general path runs until one break is in flight, then the fast one."""
    model = PAPER
    inflow = [(0, 2), (3, 2), (3, 1)]
    fast, slow = tfe.Simulation(model, inflow=inflow), tfe.Simulation(model, inflow=inflow, fast=False)
    entered = None
    for i in range(80):
        assert fast.step() == slow.step()
        assert state(fast) == state(slow)
        if fast._in_fast and entered is None:
            entered = i
    assert entered is not None and entered > 3
    assert fast.profiles() == slow.profiles()


def test_fast_path_stays_off_with_several_breaks_in_flight():
    """Over a pile several breaks stay in flight: the general path runs, with the same events."""
    model = PAPER
    pile = [(-6, 0), (-4, F(1, 2)), (-1, 1), (0, F(3, 2))]
    fast, slow = tfe.Simulation(model, r0=1, pile=pile), tfe.Simulation(model, r0=1, pile=pile, fast=False)
    assert fast.run_events(60) == slow.run_events(60)
    assert not fast._in_fast


def test_fast_path_hands_back_to_the_general_path():
    """A run that stops pouring leaves the fast path and continues exactly like the general path."""
    model = PAPER
    inflow = [(0, 1), (300, 1), (300, 0)]
    fast, slow = tfe.Simulation(model, inflow=inflow), tfe.Simulation(model, inflow=inflow, fast=False)
    a = list(fast.events())
    b = list(slow.events())
    assert a == b and a[-1].kind is tfe.EventKind.ZONE_FROZEN
    assert not fast._in_fast and fast.profiles() == slow.profiles()


def test_fast_path_in_float_mode_follows_the_general_path():
    """In float mode the two paths agree to 1e-9 over 20,000 events, and the fast one to 1e-12 of exact."""
    from thickflow_events.analytic import PouringSolution
    model = tfe.ThickFlow(0.3, 1.0, 0.5)
    fast, slow = tfe.Simulation(model, r0=1.0), tfe.Simulation(model, r0=1.0, fast=False)
    for a, b in zip(fast.run_events(20000), slow.run_events(20000)):
        assert a.kind is b.kind and abs(a.time - b.time) <= 1e-9 * b.time
    assert fast._in_fast
    exact = float(PouringSolution(F(3, 10), 1, F(1, 2), 1).event_time(20000))
    assert abs(fast.time - exact) <= 1e-12 * exact
