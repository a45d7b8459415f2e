"""The event loop: it never hangs, never fires past run_until's time, and takes ties by rank."""

import signal
from contextlib import contextmanager
from fractions import Fraction as F

import pytest

import thickflow_events as tfe
from thickflow_events import boundaries, laws
from thickflow_events.events import Regime

from helpers import PAPER


@contextmanager
def no_hang(seconds=60):
    """Fail (instead of hanging the suite) if the block does not return."""
    def alarm(*_):
        raise AssertionError(f"did not return within {seconds} s")
    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


CLOSED_CELLS = [
    ([(0, 1), (10, 0)], F(20), F(20, 3)),
    ([(0, 1), (5, F(1, 2))], F(20), F(20, 3)),
    ([(0, 1), (20, 1), (30, 0)], F(40), F(98, 3)),
]


@pytest.mark.parametrize("inflow,until,when", CLOSED_CELLS)
def test_a_jump_reaching_a_closed_wall_that_cannot_hold_leaves_it_carrying_the_step(inflow, until, when):
    """A regime-A front that reaches a closed wall while R_x < k theta_f: the zone leaves the wall
    at once, its lower edge carrying the reflected step up at v_u (docs/model.md §3.2, §3.5); the
    run goes on, with the mass balance exact and every invariant kept, and never loops."""
    sim = tfe.Simulation(PAPER, inflow=inflow, far=tfe.ClosedWall(at=-2), check=True)
    with no_hang():
        arrival = sim.step()
        while arrival.time < when:
            arrival = sim.step()
        assert arrival.time == when and arrival.kind.value in ("front_at_closed_wall", "downhill_at_closed_wall")
        assert type(sim.state.zones[0].lower).__name__ == "ClimbingStep"
        assert sim.state.zones[0].lower.speed == PAPER.v_u
        sim.run_until(until)
    assert sim.mass() == sim.initial_mass + sim.inflow_mass()


@pytest.mark.parametrize("kwargs,when", [
    (dict(model=PAPER, inflow=[(0, 1), (10, 1), (11, 0)], far=tfe.ClosedWall(at=-2)), F(3620, 231)),
    (dict(model=tfe.ThickFlow(F(3, 1000), F(1, 1000), 100), inflow=[(0, 1), (F(16, 3), 0)],
          pile=[(F(-1, 250), F(818, 25)), (F(-3, 2500), 33), (0, F(159, 5))], far=tfe.ClosedWall(at=F(-1, 250))),
     F(199, 75)),
])
def test_a_detachment_on_a_reflected_step_while_r_falls_splits_once_and_goes_on(kwargs, when):
    """r reaching 0 below a step of h that a closed wall reflected, while R_x < k theta_f there,
    splits the zone once: the part above carries the step up the pile (docs/model.md §3.2, §3.4),
    not split and frozen forever at one instant."""
    model = kwargs.pop("model")
    sim = tfe.Simulation(model, check=True, **kwargs)
    with no_hang():
        events = list(sim.events())
    split = [e for e in events if e.kind.value == "detachment"]
    assert [e.time for e in split] == [when]
    assert sim.zones() == [] and sim.mass() == sim.initial_mass + sim.inflow_mass()


def test_a_lack_of_progress_is_an_error_naming_the_kinds(monkeypatch):
    """Were a law to send a front back into a closed wall at the same instant, the guard stops it by name."""
    def settle_into_a_front(self, state, t):        # a wrong law: the front never leaves the wall
        z = self.zone
        front = boundaries.Front(Regime.B, self.at, t, state.model.zero)
        z.set_lower(front)
        self.zone = None
        emitted, touched = front.settle(state, t)
        return emitted, touched, (self,)
    monkeypatch.setattr(boundaries.ClosedWallBoundary, "settle", settle_into_a_front)
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (10, 0)], far=tfe.ClosedWall(at=-2))
    with no_hang(), pytest.raises(tfe.UnsupportedRegimeError) as info:
        sim.run_until(F(20))
    assert info.value.time == F(20, 3) and "front_at_closed_wall" in info.value.detail
    assert "at one instant" in info.value.detail


def test_run_until_never_fires_an_event_after_its_time():
    """run_until(t) returns only events at or before t; the next one waits, and time stops at t."""
    sim = tfe.Simulation(tfe.ThickFlow(1, 1, 2), inflow=[(0, 1), (4, 0)], far=tfe.OpenEdge(at=F(-11, 8)))
    events = sim.run_until(F(9, 2))
    assert events and all(e.time <= F(9, 2) for e in events)
    assert sim.time == F(9, 2) and sim.next_event_time() == F(39, 8)
    assert sim.step().kind is tfe.EventKind.ZONE_FROZEN


def test_float_freezing_and_stopping_at_one_instant_take_the_rank_order():
    """A front reaching the wall as the pouring stops: float freezes first, like exact, and h(0) agrees."""
    exact = tfe.Simulation(tfe.ThickFlow(11, 1, 1), inflow=[(0, F(11, 6)), (30, 0)])
    approx = tfe.Simulation(tfe.ThickFlow(11.0, 1.0, 1.0), inflow=[(0.0, 11 / 6), (30.0, 0.0)])
    ke = [e.kind for e in exact.run_until(200)]
    kf = [e.kind for e in approx.run_until(200.0)]
    assert ke == kf and ke[-1] is tfe.EventKind.ZONE_FROZEN
    assert exact.h(0) == F(275, 12)
    assert approx.h(0.0) == pytest.approx(275 / 12, rel=1e-12)


# A detachment and a downhill arrival at one instant. The inflow of the paper's problem steps up by
# a ramp from t1 to 12, then drops to 1/10: r reaches 0 on the drop's downhill break at 206/15 (at
# x = -13/25), whatever t1 is, since nothing from the ramp reaches that break in time. The ramp's
# first break leaves the wall at t1 and reaches the front of the paper's problem at 206/15 exactly
# when t1 = 206/15 + x_front(206/15) / v = 988/345.
TIE_T, TIE_T1 = F(206, 15), F(988, 345)


def _tie_run(t1, until):
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (t1, 1), (12, F(11, 10)), (12, F(1, 10))])
    return sim, sim.run_until(until)


def test_a_detachment_and_a_downhill_arrival_at_one_instant_give_the_limit_of_either_order():
    """At the tie, the state afterwards is the limit of the runs where either event comes first."""
    import fuzzgen
    after = TIE_T + 3
    sim, events = _tie_run(TIE_T1, after)
    at_tie = [(e.kind, e.x) for e in events if e.time == TIE_T]
    assert at_tie == [(tfe.EventKind.DETACHMENT, F(-13, 25)), (tfe.EventKind.DOWNHILL_AT_FRONT, F(-75, 23))]
    r0, h0 = sim.profiles()
    for side in (1, -1):                       # +: the detachment comes first; -: the arrival does
        gaps = []
        for eps in (F(1, 10**3), F(1, 10**4), F(1, 10**5)):
            other, events = _tie_run(TIE_T1 + side * eps, after)
            kinds = [e.kind for e in events if abs(e.time - TIE_T) < 10 * eps]
            first = tfe.EventKind.DETACHMENT if side > 0 else tfe.EventKind.DOWNHILL_AT_FRONT
            assert kinds[0] is first and len(set(kinds)) == 2
            r, h = other.profiles()
            gaps.append(fuzzgen.l1_distance(r, r0, -10) + fuzzgen.l1_distance(h, h0, -10))
        assert all(9 < a / b < 11 for a, b in zip(gaps, gaps[1:])), gaps      # O(eps): continuous at the tie


def test_the_order_of_a_detachment_and_a_downhill_arrival_at_one_instant_changes_nothing(monkeypatch):
    """Taken the other way round, the two events leave exactly the same profiles: the two owners are independent."""
    from thickflow_events import events as ev
    sim, _ = _tie_run(TIE_T1, TIE_T + 3)
    rank = dict(ev._RANK)
    rank[tfe.EventKind.DETACHMENT], rank[tfe.EventKind.DOWNHILL_AT_FRONT] = (
        rank[tfe.EventKind.DOWNHILL_AT_FRONT], rank[tfe.EventKind.DETACHMENT])
    monkeypatch.setattr(ev, "_RANK", rank)
    other, events = _tie_run(TIE_T1, TIE_T + 3)
    assert [e.kind for e in events if e.time == TIE_T] == [tfe.EventKind.DOWNHILL_AT_FRONT, tfe.EventKind.DETACHMENT]
    assert other.profiles() == sim.profiles()


def test_float_check_has_no_false_alarm_on_a_sliver():
    """A downhill break a rounding error from the closed wall leaves no 1-ulp segment for check to trip on."""
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0, far=tfe.ClosedWall(at=-5.2), check=True)
    kinds = [e.kind for e in sim.run_events(3)]
    assert kinds[-1] is tfe.EventKind.FRONT_AT_CLOSED_WALL
    r, h = sim.profiles()
    widths = [b - a for a, b in zip(h.breakpoints, h.breakpoints[1:])]
    assert min(widths) > 1e-9


NEAR_CRITICAL = [(-3000.0, 0.0), (0.0, 3000.0 * 0.5 * (1 - 1e-3))]


def _a_to_b_time():
    """When the regime-A front over a near-critical pile turns to B, and the rounding of that time."""
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0, pile=NEAR_CRITICAL)
    (when, kind, owner), = sim.scheduled()
    assert kind is tfe.EventKind.FRONT_A_TO_B
    return when, owner.doubt


def test_float_run_until_neither_overshoots_nor_turns_time_back():
    """Float ties are taken by rank only among events at or before run_until's time; time never goes back."""
    t_ab, doubt = _a_to_b_time()
    stop = t_ab + doubt / 2                 # within the tie window of the switch, but after it
    assert stop > t_ab
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), inflow=[(0.0, 1.0), (stop, 1.0), (stop, 0.0)],
                         pile=NEAR_CRITICAL)
    events = sim.run_until(t_ab)
    assert [e.kind for e in events] == [tfe.EventKind.FRONT_A_TO_B] and all(e.time <= t_ab for e in events)
    assert sim.time == t_ab
    assert sim.step().kind is tfe.EventKind.POURING_STOPPED and sim.time >= t_ab


def test_float_event_just_after_a_decay_does_not_crash_the_run():
    """An inflow change a hair after a front's A-to-B switch runs on (no event scheduled in the past)."""
    t_ab, doubt = _a_to_b_time()
    later = t_ab + 1e-3
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), inflow=[(0.0, 1.0), (later, 1.0), (later, 1.5)],
                         pile=NEAR_CRITICAL)
    kinds = [e.kind for e in sim.run_events(4)]
    assert kinds[:2] == [tfe.EventKind.FRONT_A_TO_B, tfe.EventKind.INFLOW_CHANGE]


def test_float_open_edge_reaches_its_steady_state_when_exact_does():
    """A downhill break leaving over the edge re-emits the same slope: no spurious break, no late steady state."""
    kw = dict(inflow=[(0, 2), (10, 2), (20, 0), (25, 0), (25, 1), (40, 3)])
    exact = [e for e in tfe.Simulation(PAPER, **kw, far=tfe.OpenEdge(at=-12)).events()]
    approx = [e for e in tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), far=tfe.OpenEdge(at=-12.0),
                                        inflow=[(float(a), float(b)) for a, b in kw["inflow"]]).events()]
    assert [e.kind for e in approx] == [e.kind for e in exact]
    assert approx[-1].kind is tfe.EventKind.STEADY_STATE
    assert approx[-1].time == pytest.approx(float(exact[-1].time), rel=1e-12)


def test_next_event_time_never_reports_an_event_that_changes_nothing():
    """Every time next_event_time() reports is the time of the event step() then returns, to the
    last bit in float too. There, simultaneous events within rounding are taken by rank, and the
    one taken may lie an ulp or two after the first (seeds 135, 150); and the fast path may take
    over at the next step, with its own reading of the time (seeds 13, 144, 146). Both used to be
    reported at the first entry's time: 73 of the first 150 float fuzz scenarios differed."""
    import fuzzgen
    for seed in (2, 4, 44, 57, 13, 135, 144, 146, 150):
        for sc in (fuzzgen.scenario(seed), fuzzgen.floated(fuzzgen.scenario(seed))):
            sim = tfe.Simulation(tfe.ThickFlow(*sc["model"]), **sc["kwargs"])
            for _ in range(200):
                when = sim.next_event_time()
                try:
                    ev = sim.step()
                except tfe.UnsupportedRegimeError:
                    break
                assert (when is None) == (ev is None)
                if ev is None:
                    break
                assert ev.time == when


def test_a_step_reaching_the_wall_as_r0_drops_is_one_instant_not_a_zero_in_the_past():
    """The step a closed wall reflected reaches the inflow wall at t = 26/3, the instant r0 drops
    from 2 to 1/2. Between the two events of that instant r is negative next to the wall; the
    zone's certificate must not put a zero in the past there (it used to fail an assertion). The
    run goes on with every invariant and the exact mass, and the float run ends on the same
    profiles."""
    import fuzzgen
    schedule = [(0, 2), (F(26, 3), 2), (F(26, 3), F(1, 2))]
    sim = tfe.Simulation(PAPER, inflow=schedule, far=tfe.ClosedWall(at=-2), check=True)
    with no_hang():
        sim.run_until(40)
    assert sim.mass() == sim.initial_mass + sim.inflow_mass()
    floats = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), inflow=[(float(t), float(q)) for t, q in schedule],
                            far=tfe.ClosedWall(at=-2.0))
    floats.run_until(40.0)
    rel_r, rel_h = fuzzgen.relative_l1(*floats.profiles(), *sim.profiles(), left=-2, k=PAPER.k)
    assert rel_r < 1e-12 and rel_h < 1e-12


def _ramp_after_a_stop(stop):
    """Seed 6444154328 of the fuzz (its schedule up to its first ramp): r0 jumps to 2 at 333/125,
    drops to 0 at ``stop`` and ramps up at once, to 1/4 at 35469/125, on the floor. The uphill
    break the front emitted on turning to regime B (t = 12333/125, x = -12) reaches x = 0 at
    18333/125 exactly."""
    model = tfe.ThickFlow(F(1, 8), F(1, 4), F(1, 4))
    schedule = [(0, 0), (F(333, 125), 0), (F(333, 125), 2), (stop, 2), (stop, 0), (F(35469, 125), F(1, 4))]
    return model, schedule, F(1, 4) / (F(35469, 125) - stop)


def _events_at(sim, when):
    """Step through ``when``; the kinds of the events at that instant."""
    kinds = []
    with no_hang():
        while sim.next_event_time() <= when:
            ev = sim.step()
            if ev is not None and ev.time == when:
                kinds.append(ev.kind.value)
            assert len(kinds) <= 10, f"a loop at t = {when}: {kinds}"
    return kinds


def test_a_ramp_birth_whose_ground_changes_at_its_instant_is_born_again_not_reflected_forever():
    """The pouring stops at t0 = 18333/125 and ramps up at once, as an uphill break reaches the
    wall: the zone below gets a tail there, which then absorbs the break, so the ground under the
    zone just born changes from the slope 0 (the tail's before the break) to 1/8. The new zone has
    no width yet. Born on g' = 0 (front speed with sqrt(2185)), it must not reflect the change
    between its front and the wall at x = 0 for ever (each reflection only nearer the self-similar
    birth on g' = 1/8, the exact run looped): it is born again on g' = 1/8 (docs/model.md §3.3),
    and that state is the fixed point of both laws, the front's and the wall's. The run goes on
    with every invariant and the exact mass. Control: stopped 8 earlier, when no break arrives,
    the zone is born once, on the slope 0 the tail lays, with no event at the front."""
    t0 = F(18333, 125)
    model, schedule, a = _ramp_after_a_stop(t0)
    sim = tfe.Simulation(model, inflow=schedule, check=True)
    assert _events_at(sim, t0) == ["pouring_stopped", "uphill_at_tail", "front_at_static_break"]
    z = sim.state.zones[-1]
    front, g = z.lower, F(1, 8)
    assert sim.state.is_wall(z.upper) and front.ahead == g and not z.up.breaks and not z.down.breaks
    s = laws.ramp_birth_front_speed(model, a, g)
    assert front.regime is Regime.B and front.speed == s and front.x(sim.time) == s * (sim.time - t0)
    D, E = z.up.offset(0), z.down.offset(0)
    assert D == laws.front_emitted_deficit(model, s, g) and E == laws.wall_emitted_excess(model, D, a)
    assert laws.front_speed(model, Regime.B, D, E, g) == s          # the front would emit D again
    assert s != laws.ramp_birth_front_speed(model, a, F(0))          # not the birth on the old ground
    with no_hang():
        sim.run_until(F(35469, 125) + 50)
    assert sim.mass() == sim.initial_mass + sim.inflow_mass()

    # the float run reaches the same state at that instant (it used to, after ~50 reflections)
    floats = tfe.Simulation(tfe.ThickFlow(0.125, 0.25, 0.25), inflow=[(float(t), float(q)) for t, q in schedule])
    assert len(_events_at(floats, float(t0))) == 3
    assert floats.state.zones[-1].lower.speed == pytest.approx(float(s), rel=1e-12)

    # control: no break reaches the wall as the pouring stops
    stop = t0 - 8
    model, schedule, a = _ramp_after_a_stop(stop)
    sim = tfe.Simulation(model, inflow=schedule, check=True)
    assert _events_at(sim, stop) == ["pouring_stopped"]
    front = sim.state.zones[-1].lower
    assert front.ahead == 0 and front.speed == laws.ramp_birth_front_speed(model, a, F(0))


def test_an_edge_read_again_at_one_time_keeps_its_place_until_it_is_moved():
    """``Boundary.x`` keeps the place it last computed for the same time and anchor objects: the
    same value (not a stale one) after each way an edge moves, re-anchoring, a new speed set in
    place, or a new time; in float mode it computes the place each time."""
    f = boundaries.Front(Regime.B, F(-1), F(2), F(-3, 10))
    t = F(5)
    assert f.x(t) == F(-19, 10) and f.x(t) is f.x(t)              # kept: the same object
    f.anchor(F(-2), F(5), F(-1, 2))
    assert f.x(t) == F(-2) and f.x(F(7)) == F(-3)
    f.speed = F(-1, 4)                                            # set in place, as a loader does
    assert f.x(F(7)) == F(-5, 2)
    f.x0, f.t0 = F(-4), F(6)
    assert f.x(F(7)) == F(-17, 4)
    g = boundaries.Front(Regime.B, -1.0, 2.0, -0.3)
    assert g.x(5.0) == -1.0 - 0.3 * 3.0
    g.speed = -0.5
    assert g.x(5.0) == -2.5
