"""The detachment certificate: bounding each break's zero time, and looking no further than the
zone's horizon (its watchers' next events), change which breaks are followed, never the events."""

import pytest

import thickflow_events as tfe
from thickflow_events.zone import Zone

import fuzzgen

#: Seeds of the fuzz corpus whose exact runs detach many times (from 7 to 14 detachments in 400 events).
SEEDS = [3, 5, 39, 82, 121, 129]
EVENTS = 400

BOUND = Zone.__dict__["_candidate"].__func__


def events(seed):
    """The exact run of a fuzz scenario: its events, then the refusal that ended it, if any."""
    scen = fuzzgen.scenario(seed, tfe)
    sim = tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"])
    out = []
    try:
        for _ in range(EVENTS):
            t = sim.next_event_time()
            if t is None or t > scen["horizon"]:
                break
            e = sim.step()
            out.append((e.kind, e.time, e.x, e.emitted))
    except tfe.UnsupportedRegimeError as exc:
        out.append(str(exc))
    return out


def with_bound(monkeypatch, bound):
    """Run every seed with ``bound`` in place of the zone's bound on a break's zero time."""
    monkeypatch.setattr(Zone, "_candidate", staticmethod(bound))
    try:
        return {seed: events(seed) for seed in SEEDS}
    finally:
        monkeypatch.setattr(Zone, "_candidate", staticmethod(BOUND))


@pytest.fixture(scope="module")
def pruned():
    return {seed: events(seed) for seed in SEEDS}


def follow_every_break(candidates, pol, t, limit, floor, fall, end, order, follow):
    """No bound at all: every break is followed to its first zero."""
    candidates.append((t, order, end, follow))


def test_the_seeds_detach(pruned):
    """The corpus exercises the certificate: every seed detaches at least once."""
    assert all(any(e[0] is tfe.EventKind.DETACHMENT for e in pruned[s] if isinstance(e, tuple)) for s in SEEDS)


def test_bounding_breaks_gives_exactly_the_events_of_following_every_break(pruned, monkeypatch):
    """Exact runs: the same kinds, times, places and emissions, event for event, with and without the bounds."""
    assert with_bound(monkeypatch, follow_every_break) == pruned


def test_a_bound_too_late_is_caught(pruned, monkeypatch):
    """Negative control: a bound twice as late as r allows skips breaks that do reach 0 first."""
    def too_late(candidates, pol, t, limit, floor, fall, end, order, follow):
        BOUND(candidates, pol, t, limit, 2 * floor, fall, end, order, follow)
    wrong = with_bound(monkeypatch, too_late)
    assert [s for s in SEEDS if wrong[s] != pruned[s]]


def test_the_horizon_gives_exactly_the_events_of_no_horizon(pruned, monkeypatch):
    """Exact runs: a zone that looks for its first zero however far it lies (no horizon) gives the
    same events as one that looks no further than its watchers' next events."""
    monkeypatch.setattr(Zone, "horizon", lambda self, state: None)
    assert {seed: events(seed) for seed in SEEDS} == pruned


def test_every_zone_is_certified_to_its_watchers_next_event():
    """After every event of a run with many detachments, stops and restarts, each zone's
    certificate was computed up to its watchers' next event as they stand (the "zones" check)."""
    for seed in SEEDS:
        scen = fuzzgen.scenario(seed, tfe)
        sim = tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"])
        for _ in range(120):
            if sim.step() is None:
                break
            for z in sim.state.zones:
                assert z.looked_to == z.horizon(sim.state)
            tfe.check_invariants(sim)


def test_a_zone_not_recertified_with_its_watchers_is_caught(monkeypatch):
    """Negative control: without re-certifying a zone when one of its watchers is re-certified or
    fires, the "zones" check finds a certificate computed to a horizon that no longer holds."""
    from thickflow_events.boundaries import Boundary, InflowSchedule
    monkeypatch.setattr(Boundary, "dependents", lambda self, state: ())
    monkeypatch.setattr(InflowSchedule, "dependents", lambda self, state: ())
    caught = []
    for seed in SEEDS:
        scen = fuzzgen.scenario(seed, tfe)
        sim = tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"])
        try:
            for _ in range(120):
                if sim.step() is None:
                    break
                tfe.check_invariants(sim)
        except tfe.InvariantError as exc:
            caught.append(exc.invariant)
    assert caught and set(caught) == {"zones"}
