"""The fast path for one break in flight gives exactly the events and the state of the general path."""

from fractions import Fraction as F

import pytest
from hypothesis import given, settings

import thickflow_events as tfe

from conftest import paper_parameters, positive_rationals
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


# --- the closed cell ----------------------------------------------------------------------------

def cell_state(sim):
    z = sim.state.zones[0]
    return (sim.time, list(z.up.segments), list(z.up.breaks), list(z.down.segments),
            list(z.down.breaks), z.lower.x0, z.lower.speed, type(z.lower).__name__)


@settings(max_examples=40)
@given(paper_parameters(), positive_rationals(F(1, 4), F(8)))
def test_closed_cell_fast_and_general_paths_agree_exactly(params, width):
    """In a closed cell the fast path's events and state equal the general path's, rational for
    rational, steps of h and jumps of r reflected by the two walls included; and the fast path is
    the one that ran once a single break circulates."""
    v, v_u, theta_f, r0 = params
    model = tfe.ThickFlow(v, v_u, theta_f)
    far = tfe.ClosedWall(at=-width)
    fast, slow = tfe.Simulation(model, r0=r0, far=far), tfe.Simulation(model, r0=r0, far=far, fast=False)
    for _ in range(16):
        a, b = fast.step(), slow.step()
        assert a == b
        if a is None:
            break                                 # a cell with nothing left in flight
        if fast.state.zones:
            assert cell_state(fast) == cell_state(slow)
    else:
        z = fast.state.zones[0]
        if z.lower is fast.state.far and len(z.up.breaks) + len(z.down.breaks) == 1:
            assert fast._in_fast and not slow._in_fast       # one break circulates: the fast path
        else:
            assert not fast._in_fast                         # two or more cross each other
    t = fast.time + F(1, 7)
    fast.run_until(t)
    slow.run_until(t)
    assert fast.profiles() == slow.profiles() and fast.mass() == slow.mass()


def test_closed_cell_fast_path_in_float_mode_follows_the_general_path(monkeypatch):
    """In float mode the two paths agree kind for kind, to 1e-12 in time, over 20,000 events of
    the cell, and both keep the cell's period (``sim.cell_period``) to 1e-9. Once on the fast
    path, the run never goes back to the queue (r along each break is certainly positive)."""
    model = tfe.ThickFlow(0.3, 1.0, 0.5)
    far = tfe.ClosedWall(at=-2.0)
    fast, slow = tfe.Simulation(model, r0=1.0, far=far), tfe.Simulation(model, r0=1.0, far=far, fast=False)
    b_events = slow.run_events(20000)
    back = []
    leave = tfe.Simulation._leave_fast
    monkeypatch.setattr(tfe.Simulation, "_leave_fast", lambda sim: back.append(sim.time) or leave(sim))
    a_events = fast.run_events(20000)
    for a, b in zip(a_events, b_events):
        assert a.kind is b.kind and abs(a.time - b.time) <= 1e-12 * b.time
    assert fast._in_fast and back == []
    period = fast.cell_period
    walls = [e.time for e in a_events if e.kind is tfe.EventKind.UPHILL_AT_WALL]
    assert abs((walls[-1] - walls[-101]) / 100 - period) <= 1e-9 * period


def test_fast_path_hands_back_when_r_in_flight_is_in_doubt(monkeypatch):
    """When the check of r along the break just emitted fails, the run goes back to the general
    path after that event (and comes back to the fast path once the queue holds only that break):
    the events are still exactly the general path's."""
    from thickflow_events.fastpath import FastPath
    model = PAPER
    far = tfe.ClosedWall(at=-2)
    slow = tfe.Simulation(model, r0=1, far=far, fast=False).run_events(40)
    left = []
    monkeypatch.setattr(FastPath, "keeps_rolling_in_cell", lambda self, state, z, t: left.append(t) or False)
    fast = tfe.Simulation(model, r0=1, far=far)
    assert fast.run_events(40) == slow
    assert len(left) > 10                        # it went back after every fast event


SOUNDNESS_SEEDS = (11, 104, 178, 216, 233, 2, 3, 5)


def test_check_of_r_in_flight_catches_every_detachment_before_arrival():
    """``FastPath.positive_in_flight`` is the fast path's certificate that no detachment comes
    before the one break in flight arrives. On general-path states of fuzz scenarios where the
    wall's zone has one break in flight, every zero of r that the general path's detachment scan
    finds before that arrival makes it False; and it is True on most of the others (it is not
    refusing everything)."""
    from fuzzgen import scenario
    from thickflow_events.fastpath import FastPath
    caught = passed = 0
    for seed in SOUNDNESS_SEEDS:
        scen = scenario(seed, tfe)
        sim = tfe.Simulation(tfe.ThickFlow(*scen["model"]), fast=False, **scen["kwargs"])
        try:
            for _ in range(70):
                state = sim.state
                for z in state.zones:
                    if not state.is_wall(z.upper) or len(z.up.breaks) + len(z.down.breaks) != 1:
                        continue
                    if z.down.breaks and z.lower.speed == z.down.speed:
                        continue
                    fast = FastPath()
                    ok = fast.positive_in_flight(state, z, sim.time)
                    arrival = fast.next_event(state)[0]
                    # the general path's detachment scan, to no horizon: the first zero of r at a
                    # break were nothing else to happen (its kept bounds are then forgotten)
                    zero = z._first_zero(state, sim.time)
                    z.forget()
                    detaches = zero is not None and zero[0] < arrival
                    if detaches:
                        assert not ok, (seed, sim.time)
                        caught += 1
                    elif ok:
                        passed += 1
                if sim.step() is None or sim.time > scen["horizon"]:
                    break
        except tfe.UnsupportedRegimeError:
            pass
    assert caught >= 4 and passed >= 20, (caught, passed)


CELL_SEEDS = (144, 146, 315, 340)               # fuzz scenarios whose closed cell runs on the fast path


@pytest.mark.parametrize("mode", ["exact", "float"])
def test_the_cell_law_of_r_in_flight_agrees_with_r_read_along_the_break(monkeypatch, mode):
    """The fast path decides whether r stays above 0 along a closed cell's break by the jump of r
    across it (``laws.cell_break_keeps_rolling``; in float mode alone only beyond the rounding of
    r from the ends of its range). At every step of the fast path in these cells it gives what
    reading r along the break at its two ends gives (``positive_in_flight``): True, and False
    where r is 0 all along one side (seed 144, whose jump equals r0)."""
    from fuzzgen import floated, scenario
    from thickflow_events.fastpath import FastPath
    law = FastPath.keeps_rolling_in_cell
    seen = []

    def both(self, state, z, t):
        out = law(self, state, z, t)
        seen.append((out, FastPath.positive_in_flight(self, state, z, t)))
        return out

    monkeypatch.setattr(FastPath, "keeps_rolling_in_cell", both)
    if mode == "exact":
        runs = [tfe.Simulation(PAPER, r0=1, far=tfe.ClosedWall(at=-2))]
    else:
        # the second cell: a pile 1e-8 below repose, whose reflected step puts h higher at the
        # closed wall than at the inflow wall; r's rounding is read where r is, at the break
        runs = [tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0, far=tfe.ClosedWall(at=-2.0)),
                tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0, pile=[(-1.0, 0.0), (0.0, 0.5 * (1 - 1e-8))],
                               far=tfe.ClosedWall(at=-1.0))]
    for seed in CELL_SEEDS:
        scen = scenario(seed, tfe) if mode == "exact" else floated(scenario(seed, tfe))
        runs.append(tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"]))
    for sim in runs:
        sim.run_events(120)
    assert seen and all(a == b for a, b in seen), [p for p in seen if p[0] != p[1]]
    assert sum(1 for a, _ in seen if not a) >= 3 and sum(1 for a, _ in seen if a) >= 100, len(seen)


def test_a_refusal_on_the_fast_path_names_its_time_and_place_as_the_general_path_does(monkeypatch):
    """An ``UnsupportedRegimeError`` raised by a wall's handler while the fast path runs the cell
    names the event's time and place, as the same refusal on the general path does."""
    from thickflow_events.boundaries import ClosedWallBoundary
    model, far = PAPER, tfe.ClosedWall(at=-2)
    calls = []

    def refuse(self, state, kind, t):
        calls.append(t)
        if len(calls) > 6:
            raise tfe.UnsupportedRegimeError(law="closed wall (test)", detail="refused here")
        return fire(self, state, kind, t)

    fire = ClosedWallBoundary.fire
    monkeypatch.setattr(ClosedWallBoundary, "fire", refuse)
    messages = []
    for fast in (True, False):
        calls.clear()
        sim = tfe.Simulation(model, r0=1, far=far, fast=fast)
        with pytest.raises(tfe.UnsupportedRegimeError) as info:
            sim.run_events(100)
        messages.append((str(info.value), info.value.time, info.value.x, sim._in_fast))
    assert messages[0][:3] == messages[1][:3] and messages[0][1] == calls[-1]
    assert messages[0][2] == -2 and messages[0][3]          # raised on the fast path, at the wall
