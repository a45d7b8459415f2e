"""Piles and schedules: exact checks of the laws on scenarios the paper did not solve."""

from fractions import Fraction as F

import pytest
from hypothesis import given

import thickflow_events as tfe
from thickflow_events.engine import EventKind

from conftest import positive_rationals

from helpers import PAPER


def kinds(events):
    return [e.kind for e in events]


@given(positive_rationals(F(1, 2), F(8)), positive_rationals(F(1, 4), F(3)))
def test_critical_pile_rides_at_minus_v_with_r_minus_r0(L0, r0):
    """On the critical pile the front is in regime A at -v with r- = r0 until it reaches the toe at L0/v."""
    sim = tfe.Simulation(PAPER, r0=r0, pile=[(-L0, 0), (0, PAPER.theta_f * L0)])
    toe = L0 / PAPER.v
    for f in (F(1, 5), F(1, 2), F(9, 10)):
        sim.run_until(f * toe)
        assert sim.front == -PAPER.v * sim.time and sim.regime == "A"
        assert sim.r(sim.front) == r0                       # the jump behind the front does not decay
        assert sim.h(sim.front / 2) == PAPER.theta_f * (L0 + sim.front / 2)   # the critical slope is untouched
    first = sim.step()
    assert (first.kind, first.time, first.x) == (EventKind.FRONT_AT_STATIC_BREAK, toe, -L0)
    assert sim.r(-L0) == r0


def test_critical_pile_front_retreats_at_v_u_after_the_toe():
    """Beyond the toe of the critical pile the jump decays and the front then retreats at exactly v_u."""
    sim = tfe.Simulation(PAPER, r0=1, pile=[(-4, 0), (0, 2)], check=True)
    seen = []
    for ev in sim.events():
        seen.append((ev.kind, sim.regime, sim.state.zones[0].lower.speed, ev.x))
        if ev.kind is EventKind.DOWNHILL_AT_FRONT:
            break
    switch = [s for s in seen if s[0] is EventKind.FRONT_A_TO_B]
    assert switch and switch[0][1:3] == ("R", PAPER.v_u)
    start, end = switch[0][3], seen[-1][3]
    assert start < -4 < end                                  # it retreated back over the toe
    # the ground a front retreating at v_u leaves behind has the repose slope
    h = sim.profiles()[1]
    for x in (start + (end - start) / 7, (start + end) / 2):
        assert h.slope(x) == PAPER.theta_f


def test_mass_balance_on_a_schedule_with_stops_is_exact():
    """PAPER(t) = PAPER(0) + v * integral of r0, as rationals, through stops, restarts, ramps and jumps."""
    pile = [(-6, 0), (-4, F(1, 2)), (-1, 1), (0, F(3, 2))]
    inflow = [(0, 1), (10, 2), (15, 2), (15, 0), (25, 0), (25, F(3, 2)), (40, F(1, 2))]
    sim = tfe.Simulation(PAPER, pile=pile, inflow=inflow)
    m0 = sim.mass()
    for t in (F(5), F(15), F(20), F(31), F(60), F(200)):
        sim.run_until(t)
        assert sim.mass() == m0 + sim.inflow_mass()
    assert sim.inflow_mass(F(200)) == PAPER.v * (F(15) + 10 + 0 + F(15) + F(1, 2) * 160)


def test_growing_inflow_breaks_the_periodicity():
    """With a linearly growing inflow the stall positions are no longer equally spaced."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (10**4, 101)])
    stalls = [e.x for e in sim.run_events(24) if e.kind in (EventKind.DOWNHILL_AT_FRONT, EventKind.FRONT_A_TO_B)]
    widths = [a - b for a, b in zip(stalls, stalls[1:])]
    assert len(widths) >= 8 and len(set(widths)) == len(widths)
    assert widths[-1] > widths[0]                           # wider layers as r0 grows
    const = tfe.Simulation(PAPER, r0=1)
    c_stalls = [e.x for e in const.run_events(24) if e.kind is not EventKind.UPHILL_AT_WALL]
    assert len({a - b for a, b in zip(c_stalls, c_stalls[1:])}) == 1


def test_after_a_stop_the_zone_freezes_and_the_pile_is_static():
    """Stopping the pouring gives a tail; once it meets the front, r = 0 everywhere and h stays fixed."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (20, 1), (20, 0)], check=True)
    evs = list(sim.events())
    ks = kinds(evs)
    assert EventKind.POURING_STOPPED in ks and ks[-1] is EventKind.ZONE_FROZEN
    assert sim.front is None and sim.zones() == [] and sim.regime is None
    r, h = sim.profiles()
    assert r.min() == 0 == r.max()
    t_freeze = sim.time
    sim.run_until(t_freeze + 1000)
    assert sim.profiles()[1] == h and sim.mass() == PAPER.v * 20
    assert sim.next_event_time() is None


def test_stop_tail_is_regime_A_then_B():
    """An abrupt stop gives a regime-A tail at -v, whose jump decays until it becomes regime B."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (20, 1), (20, 0)], history=True)
    sim.run_until(F(20))
    z = sim.state.zones[0]
    assert z.upper.path_kind == "tail" and z.upper.regime == "A" and z.upper.speed == -PAPER.v
    sim.run_until(F(21))
    assert sim.zones()[0][1] == -PAPER.v * 1                    # the tail left the wall at -v
    assert sim.r(F(-3, 10) - F(1, 10**6)) > 0 and sim.r(F(-3, 10) + F(1, 10**6)) == 0
    rest = list(sim.events())
    assert EventKind.TAIL_A_TO_B in kinds(rest) or EventKind.ZONE_FROZEN in kinds(rest)
    assert any(p.kind == "tail" for p in sim.boundary_paths())


def test_restart_gives_a_new_front_at_the_wall():
    """Pouring again onto a frozen pile gives a new zone at the wall with its front in regime A."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (10, 1), (10, 0), (80, 0), (80, 2)])
    sim.run_until(F(79))
    assert sim.zones() == []
    frozen = sim.profiles()[1]
    ev = sim.step()
    assert (ev.kind, ev.time, ev.x) == (EventKind.POURING_STARTED, 80, 0)
    assert sim.regime == "A" and sim.zones() == [(0, 0)]
    sim.run_until(F(81))
    assert sim.front == -PAPER.v * 1 and sim.r(F(-1, 10)) > 0
    assert sim.h(F(-1)) == frozen(F(-1))                     # not yet reached by the new front


def test_detachment_splits_a_zone_in_two():
    """A drop of the inflow makes r reach 0 inside the zone: two zones, a tail below and a front above."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (15, 1), (15, F(1, 5))], check=True)
    ev = next(e for e in sim.events() if e.kind is EventKind.DETACHMENT)
    zones = sim.zones()
    assert len(zones) == 2 and zones[0][1] == zones[1][0] == ev.x
    assert sim.r(ev.x) == 0 and sim.front == zones[0][0]
    lower, upper = sim.state.zones
    assert lower.upper.path_kind == "tail" and upper.lower.path_kind == "front"


def test_ramp_from_zero_after_a_stop_starts_a_new_zone():
    """An inflow that ramps up continuously from 0 after a stop starts a zone at the wall, with a regime-B front (docs/model.md §3.3)."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (5, 1), (5, 0), (10, 0), (20, 1)])
    events = sim.run_until(F(12))
    born = [e for e in events if e.kind is tfe.EventKind.POURING_STARTED]
    assert [(e.time, e.x) for e in born] == [(10, 0)]
    assert sim.state.wall_zone.lower.regime == "B" and sim.state.wall_zone.lower.speed < 0
    assert sim.mass() - sim.initial_mass == sim.inflow_mass()


@pytest.mark.parametrize("pile,word", [
    ([(-1, 0), (0, 1)], "segment 0"),
    ([(-2, 0), (-1, 0), (0, 1)], "segment 1"),
    ([(0, 0), (-1, 0)], "ascending"),
    ([(-1, 0), (-2, 0)], "ascending"),
    ([(-1, 0)], "x = 0"),
    ([], "at least one point"),
    ([(-1, 0, 3)], "pair"),
])
def test_bad_piles_are_value_errors_naming_the_problem(pile, word):
    """A pile steeper than theta_f, unordered, or not ending at the wall raises ValueError saying which."""
    with pytest.raises(ValueError, match=word):
        tfe.Simulation(PAPER, r0=1, pile=pile)


def test_float_in_an_exact_pile_is_a_type_error():
    """A float in the pile of an exact run raises TypeError naming the point."""
    with pytest.raises(TypeError, match=r"pile\[1\] h .*Fraction\('0.5'\)"):
        tfe.Simulation(PAPER, r0=1, pile=[(-1, 0), (0, 0.5)])


@pytest.mark.parametrize("inflow,word", [
    ([(0, 1), (5, -1)], "negative"),
    ([(0, 1), (5, 1), (3, 1)], "must not decrease"),
    ([(0, 1), (5, 1), (5, 0), (5, 2)], "more than twice"),
    ([(2, 1)], "start at t = 0"),
    ([], "at least one point"),
])
def test_bad_schedules_are_value_errors(inflow, word):
    """Negative values, decreasing or tripled times, or a late start raise ValueError saying which."""
    with pytest.raises(ValueError, match=word):
        tfe.Simulation(PAPER, inflow=inflow)


def test_r0_and_inflow_are_exclusive_and_one_is_needed():
    """Giving both r0 and inflow, or neither, is refused with the fix."""
    with pytest.raises(ValueError, match="not both"):
        tfe.Simulation(PAPER, r0=1, inflow=[(0, 1)])
    with pytest.raises(ValueError, match="r0=<thickness>"):
        tfe.Simulation(PAPER)


def test_r0_shorthand_equals_a_one_point_schedule():
    """r0=c runs exactly like inflow=[(0, c)]."""
    a = tfe.Simulation(PAPER, r0=F(3, 2)).run_events(12)
    b = tfe.Simulation(PAPER, inflow=[(0, F(3, 2))]).run_events(12)
    assert [(e.time, e.x, e.kind) for e in a] == [(e.time, e.x, e.kind) for e in b]


def test_zones_front_and_regime_through_a_stop():
    """sim.front is the lowest zone's front and None once nothing rolls."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (5, 1), (5, 0)])
    sim.run_until(F(6))
    (lo, hi), = sim.zones()
    assert sim.front == lo < hi < 0
    list(sim.events())
    assert sim.front is None


def test_ramp_from_zero_at_the_start_is_born_at_once():
    """A schedule that ramps up from 0 at t = 0 starts its zone at once, its front leaving the wall at the birth speed."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 0), (10, 1)])
    assert sim.regime == "B" and sim.front == 0
    sim.run_until(1)
    assert sim.front == tfe.laws.ramp_birth_front_speed(PAPER, F(1, 10), 0) and sim.r(0) == F(1, 10)