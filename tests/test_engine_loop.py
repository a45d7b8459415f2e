"""The event loop: it never hangs, never fires past run_until's time, and takes ties by rank."""

import signal
from contextlib import contextmanager
from fractions import Fraction as F

import pytest

import thickflow_events as tfe
from thickflow_events import boundaries
from thickflow_events.events import Regime

M = tfe.ThickFlow(F(3, 10), 1, F(1, 2))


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
def test_a_jump_reaching_a_closed_wall_that_cannot_hold_is_refused_not_looped(inflow, until, when):
    """A regime-A front that reaches a closed wall while R_x < k theta_f is refused at that instant, by name."""
    sim = tfe.Simulation(M, inflow=inflow, far=tfe.ClosedWall(at=-2))
    with no_hang(), pytest.raises(tfe.UnsupportedRegimeError) as info:
        sim.run_until(until)
    assert info.value.time == when and info.value.x == -2 and "closed wall" in info.value.law


@pytest.mark.parametrize("kwargs,when", [
    (dict(model=M, inflow=[(0, 1), (10, 1), (11, 0)], far=tfe.ClosedWall(at=-2)), F(3620, 231)),
    (dict(model=tfe.ThickFlow(F(3, 1000), F(1, 1000), 100), inflow=[(0, 1), (F(16, 3), 0)],
          pile=[(F(-1, 250), F(818, 25)), (F(-3, 2500), 33), (0, F(159, 5))], far=tfe.ClosedWall(at=F(-1, 250))),
     F(199, 75)),
])
def test_a_detachment_on_a_reflected_step_is_refused_not_looped(kwargs, when):
    """r reaching 0 on a step of h that a closed wall reflected is refused once, not split and frozen forever."""
    model = kwargs.pop("model")
    sim = tfe.Simulation(model, **kwargs)
    with no_hang(), pytest.raises(tfe.UnsupportedRegimeError) as info:
        sim.run_until(when + 1)
    assert info.value.time == when and "detachment" in info.value.law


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
    sim = tfe.Simulation(M, inflow=[(0, 1), (10, 0)], far=tfe.ClosedWall(at=-2))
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


def test_float_check_has_no_false_alarm_on_a_sliver():
    """A downhill break a rounding error from the closed wall leaves no 1-ulp segment for check to trip on."""
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0, far=tfe.ClosedWall(at=-5.2), check=True)
    kinds = [e.kind for e in sim.run_events(3)]
    assert kinds[-1] is tfe.EventKind.FRONT_AT_CLOSED_WALL
    r, h = sim.profiles()
    widths = [b - a for a, b in zip(h.breakpoints, h.breakpoints[1:])]
    assert min(widths) > 1e-9
