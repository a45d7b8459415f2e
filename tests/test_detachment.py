"""The detachment certificate: bounding each break's zero time, keeping the bounds from one
certificate to the next, and looking no further than the zone's horizon (its watchers' next
events), change which breaks are followed, never the events."""

from fractions import Fraction as F

import pytest

import thickflow_events as tfe
from thickflow_events import laws
from thickflow_events.family import Family
from thickflow_events.kinematics import positions
from thickflow_events.zone import Zone

import fuzzgen

#: Seeds of the fuzz corpus whose exact runs detach many times (from 7 to 14 detachments in 400 events).
SEEDS = [3, 5, 39, 82, 121, 129]
EVENTS = 400

BOUND = Zone.__dict__["_bound"].__func__
TAKE_CHANGES = Family.take_changes


def events(seed, floats=False):
    """The exact run of a fuzz scenario (the float run with ``floats``): its events, then the
    refusal that ended it, if any."""
    scen = fuzzgen.scenario(seed, tfe)
    if floats:
        scen = fuzzgen.floated(scen)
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
    monkeypatch.setattr(Zone, "_bound", staticmethod(bound))
    try:
        return {seed: events(seed) for seed in SEEDS}
    finally:
        monkeypatch.setattr(Zone, "_bound", staticmethod(BOUND))


@pytest.fixture(scope="module")
def pruned():
    return {seed: events(seed) for seed in SEEDS}


def follow_every_break(pol, t, floor, fall, magnitude):
    """No bound at all: every break is followed to its first zero."""
    return t


def test_the_seeds_detach(pruned):
    """The corpus exercises the certificate: every seed detaches at least once."""
    assert all(any(e[0] is tfe.EventKind.DETACHMENT for e in pruned[s] if isinstance(e, tuple)) for s in SEEDS)


def test_bounding_breaks_gives_exactly_the_events_of_following_every_break(pruned, monkeypatch):
    """Exact runs: the same kinds, times, places and emissions, event for event, with and without the bounds."""
    assert with_bound(monkeypatch, follow_every_break) == pruned


def test_a_bound_too_late_is_caught(pruned, monkeypatch):
    """Negative control: a bound twice as late as r allows skips breaks that do reach 0 first."""
    def too_late(pol, t, floor, fall, magnitude):
        return BOUND(pol, t, 2 * floor, fall, magnitude)
    wrong = with_bound(monkeypatch, too_late)
    assert [s for s in SEEDS if wrong[s] != pruned[s]]


def test_keeping_the_bounds_gives_exactly_the_events_of_recomputing_them(pruned, monkeypatch):
    """Exact runs: a zone that recomputes every break's bound at every certificate (as if its
    families had been rebuilt each time) gives the same events as one that keeps them."""
    monkeypatch.setattr(Family, "take_changes", lambda self: (TAKE_CHANGES(self)[:2] + (True,)))
    assert {seed: events(seed) for seed in SEEDS} == pruned


def test_a_bound_kept_past_a_change_of_the_other_family_is_caught(pruned, monkeypatch):
    """Negative control: a kept bound that is not cut back when the other family changes ahead of
    its break (a segment emitted or absorbed at an end) skips breaks that do reach 0 first."""
    monkeypatch.setattr(Family, "take_changes", lambda self: (None, None, TAKE_CHANGES(self)[2]))
    wrong = {seed: events(seed) for seed in SEEDS}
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


def test_a_family_reports_where_it_changed_and_then_forgets():
    """``take_changes`` gives the highest coordinate changed at the lower end and the lowest at the
    upper end since the last call; a split, or a zero-width end segment replaced, is a rebuild."""
    from fractions import Fraction as F
    fam = Family("uphill", F(1))
    fam.start(F(1, 2), F(0), F(0), F(0))
    assert fam.take_changes() == (None, None, False)
    fam.emit_lower(F(-3), F(1, 4), fam.value(0, F(-3)), F(0), F(-3), F(1, 4))
    fam.emit_lower(F(-5), F(1, 8), fam.value(0, F(-5)), F(0), F(-5), F(3, 8))
    fam.emit_upper(F(2), F(3, 4), fam.value(0, F(2)), F(0), F(2), F(-1, 4))
    fam.emit_upper(F(4), F(1), fam.value(-1, F(4)), F(0), F(4), F(-1, 2))
    assert fam.take_changes() == (F(-3), F(2), False)         # every change lies below -3 or above 2
    assert fam.take_changes() == (None, None, False)
    fam.absorb_upper(F(1), F(5))
    assert fam.take_changes() == (None, F(4), False)
    fam.emit_lower(F(-5), F(1, 16), fam.value(0, F(-5)), F(0), F(-5), F(7, 16))   # on the lowest break
    assert fam.take_changes() == (F(-5), None, True)
    fam.split(F(0), F(1), [])
    assert fam.take_changes()[2] is True


def _scalar_tables(zone, m, pol, side):
    """The tables of ``Zone._rates_ahead`` built one law at a time: the rate of r along a break
    of one family in each segment of the other, the jump of r at each crossing, the lowest rate
    and the sum of the drops of r ahead (side 0: downhill breaks, ahead is below; 1: uphill, above)."""
    if side == 0:
        fam = zone.up
        rates = [laws.rolling_rate_on_downhill(m, pol.repose_offset(fam.offset(n))) for n in range(len(fam.segments))]
        jumps = [laws.rolling_jump_across_step(m, -fam.jump(n)) for n in range(len(fam.breaks))]
        fall = [min(rates[:n + 1]) for n in range(len(rates))]
        drop = [sum((min(j, m.zero) for j in jumps[:n]), m.zero) for n in range(len(rates))]
    else:
        fam = zone.down
        rates = [laws.rolling_rate_on_uphill(m, pol.repose_offset(fam.offset(n))) for n in range(len(fam.segments))]
        jumps = [fam.jump(n) for n in range(len(fam.breaks))]
        fall = [min(rates[n:]) for n in range(len(rates))]
        drop = [sum((min(j, m.zero) for j in reversed(jumps[n:])), m.zero) for n in range(len(rates))]
    return rates, jumps, fall, drop


@pytest.mark.parametrize("exact", [True, False])
def test_the_tables_of_rates_are_the_laws_one_segment_at_a_time(exact):
    """A zone builds the rates of r ahead of its breaks from whole lists of offsets and jumps
    (``laws.rolling_jumps_down_steps``, ``Family.offsets``, ``Family.jumps``) and reads the
    breaks' places as one list (``kinematics.positions``): the same numbers, to the last bit, as
    the laws applied one segment at a time, at every event of a pile of terraces whose zones
    carry tens of breaks."""
    theta = F(1, 2)
    pile = [(F(0), F(3))]                     # terraces 1 long, risers 1/2 long at slope theta_f / 2
    for _ in range(12):
        x, h = pile[-1]
        pile += [(x - 1, h), (x - F(3, 2), h - theta / 4)]
    pile = pile[::-1]
    if not exact:
        pile = [(float(x), float(h)) for x, h in pile]
    m = tfe.ThickFlow(F(3, 10), 1, theta) if exact else tfe.ThickFlow(0.3, 1.0, 0.5)
    sim = tfe.Simulation(m, r0=1, pile=pile)
    pol, widest = m.policy, 0
    for _ in range(150):
        sim.step()
        for z in sim.state.zones:
            widest = max(widest, len(z.up.breaks), len(z.down.breaks))
            for side in (0, 1):
                assert z._rates_ahead(m, pol, side, [None, None]) == _scalar_tables(z, m, pol, side)
            for fam in (z.up, z.down):
                assert positions(fam.breaks, fam.speed, sim.time) == [fam.x_of(q, sim.time) for q in fam.breaks]
    assert widest >= 8


def test_a_table_of_rates_with_a_wrong_sign_is_caught():
    """Control: the downhill law with the deficit's sign turned differs from the zone's table."""
    m = tfe.ThickFlow(F(3, 10), 1, F(1, 2))
    sim = tfe.Simulation(m, r0=1, fast=False)
    sim.run_events(7)
    z = sim.state.zones[0]
    rates = z._rates_ahead(m, m.policy, 0, [None, None])[0]
    assert rates != [laws.rolling_rate_on_downhill(m, -z.up.offset(n)) for n in range(len(z.up.segments))]


COMPOSE = Zone.__dict__["_compose"].__func__

#: Float fuzz seeds whose runs part from the right events when a bound carried over a change of
#: the other family forgets the drops of r the change brings.
FLOAT_SEEDS = [98, 135, 165, 219]


def with_compose(monkeypatch, compose):
    """The exact runs of SEEDS and the float runs of FLOAT_SEEDS with ``compose`` in place of the
    zone's carrying of a kept bound over a change of the other family."""
    monkeypatch.setattr(Zone, "_compose", classmethod(compose))
    try:
        return {seed: events(seed) for seed in SEEDS}, {seed: events(seed, floats=True) for seed in FLOAT_SEEDS}
    finally:
        monkeypatch.setattr(Zone, "_compose", classmethod(COMPOSE))


@pytest.fixture(scope="module")
def carried(pruned):
    return pruned, {seed: events(seed, floats=True) for seed in FLOAT_SEEDS}


def test_carrying_a_bound_over_a_change_gives_the_events_of_reading_r_again(carried, monkeypatch):
    """Exact and float runs: a zone that reads r again at a break whenever the other family
    changes ahead of it (no bound carried over) gives the same events as one that carries the
    bound over (``Zone._compose``)."""
    def read_again(cls, pol, t, fall, line, worst, dropped):
        return False, fall, None
    assert with_compose(monkeypatch, read_again) == carried


def test_a_change_with_no_faster_fall_and_no_drop_leaves_the_bound_as_it_is(carried, monkeypatch):
    """Exact and float runs: reading r again at every change of the other family ahead of a break,
    whatever the change holds (as if each brought a new drop), gives the same events as leaving
    the bound as it is when the change brings no faster fall of r and no new drop."""
    changed_ahead = Zone._changed_ahead
    monkeypatch.setattr(Zone, "_changed_ahead",
                        lambda self, m, pol, side, changed: (changed_ahead(self, m, pol, side, changed)[0], -1))

    def read_again(cls, pol, t, fall, line, worst, dropped):
        return False, fall, None
    assert with_compose(monkeypatch, read_again) == carried


def test_a_bound_carried_over_without_the_new_fall_is_caught(carried, monkeypatch):
    """Negative control: carrying a bound over at the fall it had, not the faster fall the change
    brings, skips breaks that do reach 0 first (exact runs)."""
    def old_fall(cls, pol, t, fall, line, worst, dropped):
        return COMPOSE(cls, pol, t, fall, line, fall, dropped)
    wrong = with_compose(monkeypatch, old_fall)[0]
    assert [s for s in SEEDS if wrong[s] != carried[0][s]]


def test_a_bound_carried_over_without_the_new_drops_is_caught(carried, monkeypatch):
    """Negative control: carrying a bound over without the drops of r at the crossings the change
    brings skips breaks that do reach 0 first (float runs)."""
    def no_drops(cls, pol, t, fall, line, worst, dropped):
        return COMPOSE(cls, pol, t, fall, line, worst, 0 * dropped)
    wrong = with_compose(monkeypatch, no_drops)[1]
    assert [s for s in FLOAT_SEEDS if wrong[s] != carried[1][s]]


def test_a_bound_kept_past_a_faster_fall_is_caught(pruned, monkeypatch):
    """Negative control: a kept bound that is kept whatever the part that changed holds (as if
    it held no fall and no drop of r at all) skips breaks that do reach 0 first."""
    monkeypatch.setattr(Zone, "_changed_ahead", lambda self, m, pol, side, changed: (float("inf"), 0))
    wrong = {seed: events(seed) for seed in SEEDS}
    assert [s for s in SEEDS if wrong[s] != pruned[s]]
