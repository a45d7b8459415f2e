"""Checkpoints: to_json / from_json resume into exactly the same event stream, and refuse corrupt input."""

import json
from fractions import Fraction as F

import pytest

import thickflow_events as tfe

from helpers import PAPER

SCENARIOS = {
    "paper": dict(r0=1),
    "critical pile (retreat)": dict(r0=1, pile=[(-4, 0), (0, 2)]),
    "pile": dict(r0=1, pile=[(-6, 0), (-4, F(1, 2)), (-1, 1), (0, F(3, 2))]),
    "ramp": dict(inflow=[(0, F(1, 2)), (30, 2)]),
    "jump down (detachment)": dict(inflow=[(0, 1), (15, 1), (15, F(1, 5))]),
    "stop and restart": dict(inflow=[(0, 1), (20, 1), (20, 0), (40, 0), (40, 1)]),
}


@pytest.mark.parametrize("name", SCENARIOS)
@pytest.mark.parametrize("cut", [1, 4, 9, 17])
def test_resume_gives_the_same_event_stream(name, cut):
    """Resuming mid-run from JSON gives exactly the events and profiles of the uninterrupted run."""
    a = tfe.Simulation(PAPER, **SCENARIOS[name])
    a.run_events(cut)
    b = tfe.Simulation.from_json(a.to_json())
    assert b.time == a.time and b.event_count == a.event_count and b.mass() == a.mass()
    assert b.profiles() == a.profiles()
    assert b.run_events(25) == a.run_events(25)
    t = a.time + F(7, 3)
    a.run_until(t)
    b.run_until(t)
    assert b.profiles() == a.profiles() and b.zones() == a.zones()


def test_resume_in_float_mode_is_bit_identical():
    """A float checkpoint round-trips every float exactly, so the resumed events are identical."""
    m = tfe.ThickFlow(0.3, 1.0, 0.5)
    a = tfe.Simulation(m, inflow=[(0.0, 1.0), (15.0, 1.0), (15.0, 0.2)])
    a.run_events(6)
    b = tfe.Simulation.from_json(a.to_json())
    assert b.run_events(20) == a.run_events(20)


def test_resume_from_the_fast_path():
    """A run on the fast path checkpoints and resumes (back onto the fast path) with the same events."""
    a = tfe.Simulation(PAPER, r0=1)
    a.run_events(50)
    assert a._in_fast
    b = tfe.Simulation.from_json(a.to_json())
    assert b.run_events(40) == a.run_events(40) and b._in_fast


def test_the_json_is_versioned_and_exact():
    """The checkpoint names its format and version, and writes exact values as 'p/q' strings."""
    sim = tfe.Simulation(PAPER, r0=1)
    sim.run_events(3)
    data = json.loads(sim.to_json())
    assert data["format"] == "thickflow_events.checkpoint" and data["version"] == 2
    assert data["time"] == "143/5" and data["model"] == {"v": "3/10", "v_u": "1", "theta_f": "1/2"}


def good():
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (15, 1), (15, F(1, 5))])
    sim.run_events(5)
    return json.loads(sim.to_json())


def corrupt(mutate):
    data = good()
    mutate(data)
    return json.dumps(data)


@pytest.mark.parametrize("mutate,field", [
    (lambda d: d.update(version=1), "version"),
    (lambda d: d.update(format="other"), "format"),
    (lambda d: d.pop("static"), "static"),
    (lambda d: d.pop("queue"), "queue"),
    (lambda d: d["model"].pop("theta_f"), "model.theta_f"),
    (lambda d: d.update(time="1/0"), "time"),
    (lambda d: d.update(time=2.5), "time"),
    (lambda d: d["model"].update(v="-3/10"), "model"),
    (lambda d: d["zones"][0]["up"]["segments"].append(["1", "2"]), "zones[0].up"),
    (lambda d: d["zones"][0]["lower"].update(regime="C"), "zones[0].lower.regime"),
    (lambda d: d["queue"][0].update(kind="teleport"), "queue[0].kind"),
    (lambda d: d["queue"][0].update(owner=["zone", 9, "lower"]), "queue[0].owner"),
    (lambda d: d.update(mode="decimal"), "mode"),
])
def test_bad_checkpoints_are_value_errors_naming_the_field(mutate, field):
    """A wrong version, a missing field, a non-rational value or a bad reference raises ValueError naming it."""
    with pytest.raises(ValueError) as info:
        tfe.Simulation.from_json(corrupt(mutate))
    assert field in str(info.value)


def test_a_state_that_breaks_an_invariant_is_refused():
    """A consistent-looking checkpoint whose state breaks an invariant is never resumed."""
    def lift(d):
        slope, b, deficit = d["zones"][0]["up"]["segments"][0]
        d["zones"][0]["up"]["segments"][0] = [slope, str(F(b) + 1), deficit]   # h jumps at the front
    with pytest.raises(ValueError, match="invariant"):
        tfe.Simulation.from_json(corrupt(lift))


def test_an_offset_that_disagrees_with_its_slope_is_refused():
    """A segment's offset from the repose slope must be its own: an edited one is an invariant broken."""
    def edit(d):
        slope, b, deficit = d["zones"][0]["up"]["segments"][0]
        d["zones"][0]["up"]["segments"][0] = [slope, b, str(F(deficit) + F(1, 100))]
    with pytest.raises(ValueError, match="offset"):
        tfe.Simulation.from_json(corrupt(edit))


def test_a_queue_that_does_not_match_the_state_is_refused():
    """A scheduled time that the state would not give is refused."""
    def shift(d):
        d["queue"][0]["time"] = str(F(d["queue"][0]["time"]) + 1)
    with pytest.raises(ValueError, match="queue"):
        tfe.Simulation.from_json(corrupt(shift))


def test_speeds_are_not_saved_but_recomputed_by_the_laws():
    """A checkpoint holds anchors and regimes, never speeds: the laws give them again on load."""
    sim = tfe.Simulation(PAPER, inflow=[(0, 1), (15, 1), (15, F(1, 5))])
    sim.run_events(5)
    data = json.loads(sim.to_json())
    assert all("speed" not in z["lower"] for z in data["zones"])
    again = tfe.Simulation.from_json(sim.to_json())
    assert [e.front_speed for e in again.run_events(6)] == [e.front_speed for e in sim.run_events(6)]


def test_an_edited_front_anchor_is_refused():
    """Moving a front's saved anchor makes r nonzero at a regime-B front: the load says which invariant."""
    def move(d):
        lower = d["zones"][0]["lower"]
        lower["x0"] = str(F(lower["x0"]) - F(1, 7))
    with pytest.raises(ValueError, match="invariant"):
        tfe.Simulation.from_json(corrupt(move))


def test_not_json_is_refused():
    """Garbage is a ValueError, not a crash."""
    with pytest.raises(ValueError, match="JSON"):
        tfe.Simulation.from_json("{not json")


def test_history_runs_are_not_checkpointed_silently():
    """to_json on a run with history=True refuses rather than dropping the history."""
    with pytest.raises(ValueError, match="history"):
        tfe.Simulation(PAPER, r0=1, history=True).to_json()


@pytest.mark.slow
def test_every_float_checkpoint_of_a_long_run_loads():
    """Checkpoints taken along 10^6 float events of the paper's run all load, and resume identically."""
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0)
    for _ in range(20):
        sim.run_events(50_000)
        again = tfe.Simulation.from_json(sim.to_json())
        assert again.step() == sim.step()


def test_float_checkpoints_of_fuzz_scenarios_load():
    """Float checkpoints of wide random scenarios load and go on with the same next event."""
    import fuzzgen
    taken = 0
    for seed in range(1, 40):
        sc = fuzzgen.floated(fuzzgen.scenario(seed))
        sim = tfe.Simulation(tfe.ThickFlow(*sc["model"]), **sc["kwargs"])
        for _ in range(4):
            try:
                sim.run_events(25)
            except tfe.UnsupportedRegimeError:
                break
            again = tfe.Simulation.from_json(sim.to_json())
            assert again.next_event_time() == sim.next_event_time()
            taken += 1
    assert taken >= 100


@pytest.mark.parametrize("kwargs, stop_after", [
    (dict(inflow=[(0, 1), (2, 1), (2, 0)]), "pouring_stopped"),       # front and tail both anchored at x = 0
    (dict(inflow=[(0, 1), (10, 0)], far=tfe.ClosedWall(at=-2)), "pouring_stopped"),   # after a climbing step
    (dict(inflow=[(0, 1), (10, 0)], far=tfe.ClosedWall(at=-2)), "front_at_closed_wall"),
])
def test_a_checkpoint_taken_where_two_edges_share_an_anchor_resumes_the_same_events(kwargs, stop_after):
    """Edges whose saved anchors coincide (a front anchored at the wall since it was born and a
    tail just left there) reload with the speeds of their laws, not as a zone of no width."""
    sim = tfe.Simulation(PAPER, **kwargs)
    while sim.step().kind.value != stop_after:
        pass
    again = tfe.Simulation.from_json(sim.to_json())
    assert [(e.kind, e.time, e.x) for e in again.run_events(12)] == [(e.kind, e.time, e.x) for e in sim.run_events(12)]


def test_a_front_at_the_far_boundary_on_the_piles_end_loads_from_its_checkpoint():
    """A front that reaches the closed wall where the pile ends (a static break at the wall) arrives
    there: recomputed at that instant, its certificate is the arrival, not a break of the ground
    beyond the wall. So the checkpoint taken at that instant loads (before, it was refused: "the
    state gives front_at_static_break"), and resumes with the uninterrupted run's events."""
    def build():
        return tfe.Simulation(tfe.ThickFlow(F(1), F(3, 2), F(1, 2)),
                              inflow=[(0, F(7, 12)), (F(1, 12), 0), (F(55, 12), F(31, 12))],
                              pile=[(F(-1, 12), 2), (0, F(49, 24))], far=tfe.ClosedWall(at=F(-1, 12)), fast=False)
    ref = build().run_events(21)
    sim = build()
    sim.step()
    front = sim.state.zones[0].lower
    assert front.x(sim.time) == F(-1, 12)
    assert front.certificate(sim.state, sim.time) == (F(1, 12), tfe.EventKind.FRONT_AT_CLOSED_WALL)
    resumed = tfe.Simulation.from_json(sim.to_json())
    assert [(e.kind, e.time, e.x) for e in resumed.run_events(20)] == [(e.kind, e.time, e.x) for e in ref[1:]]


def test_a_checkpoint_after_a_detachment_that_empties_the_part_below_loads():
    """A detachment onto a static break whose part below holds no r: its tail collapses at once
    onto the closed wall, and the part freezes at this same instant. A checkpoint taken between
    the two events loads (before, it was refused: no regime-B speed exists for a tail over r_x = 0,
    and the law of its trail divided by its zero speed) and resumes with the run's own events."""
    def build():
        return tfe.Simulation(tfe.ThickFlow(F(3, 10), F(3, 2), F(2)), r0=1, far=tfe.ClosedWall(at=F(-1, 4)),
                              fast=False, pile=[(F(-1, 4), F(5, 3)), (F(-1, 6), F(11, 6)), (F(-1, 12), F(11, 6)),
                                                (F(-1, 24), F(11, 6)), (0, F(23, 12))])
    sim = build()
    events = sim.run_events(11)
    assert events[-1].kind is tfe.EventKind.DETACHMENT
    assert sim.scheduled()[0][:2] == (sim.time, tfe.EventKind.ZONE_FROZEN)
    ref = build().run_events(41)[11:]
    resumed = tfe.Simulation.from_json(sim.to_json())
    assert [(e.kind, e.time, e.x) for e in resumed.run_events(30)] == [(e.kind, e.time, e.x) for e in ref]


@pytest.mark.parametrize("mode", ["exact", "float"])
def test_every_edge_moves_at_the_speed_its_law_gives_from_the_saved_state(mode):
    """After every event of wide random scenarios, each front and tail moves at exactly the speed
    its law gives from the state a checkpoint saves (``law_speed``): a checkpoint recomputes speeds,
    so a speed the run set otherwise would resume on other events. In float, a front born by a ramp
    moved at the ramp's root, which its regime-B law, from the excess the wall emitted, gives
    an ulp apart (fuzz seed 70); reloaded an ulp higher, it read the ground above a break it stood on."""
    import fuzzgen
    checked = 0
    for seed in range(1, 41):
        sc = fuzzgen.scenario(seed)
        if mode == "float":
            sc = fuzzgen.floated(sc)
        sim = tfe.Simulation(tfe.ThickFlow(*sc["model"]), **{**sc["kwargs"], "fast": False})
        for _ in range(40):
            try:
                if sim.step() is None:
                    break
            except tfe.UnsupportedRegimeError:
                break
            state = sim.state
            for z in state.zones:
                for edge in (z.lower, z.upper):
                    if edge is state.far or state.is_wall(edge):
                        continue
                    assert edge.speed == edge.law_speed(state, sim.time), (seed, sim.events, edge)
                    checked += 1
    assert checked > 1000


def test_a_front_born_by_a_ramp_in_float_moves_at_its_regime_law_not_at_the_ramps_root():
    """The case the test above caught (fuzz seed 70, float): the front born at t = 102.464 by a
    ramp moves at the regime-B law's speed from the excess the wall emitted, which is an ulp away
    from the ramp's root itself (the speed it had before)."""
    import fuzzgen
    from thickflow_events import laws
    sc = fuzzgen.floated(fuzzgen.scenario(70))
    model = tfe.ThickFlow(*sc["model"])
    sim = tfe.Simulation(model, **sc["kwargs"])
    while sim.step().kind is not tfe.EventKind.POURING_STOPPED:
        pass
    front = sim.state.zones[-1].lower
    assert (front.x0, front.t0) == (0.0, 102.464)
    slope = sim.state.inflow.slope(sim.time)
    root = laws.ramp_birth_front_speed(model, slope, front.ahead)
    assert front.speed == front.law_speed(sim.state, sim.time) != root
    assert abs(front.speed - root) <= 4 * abs(root) * 2.0 ** -52


@pytest.mark.parametrize("seed, upto", [(70, 30), (125, 75), (150, 25), (604, 16), (719, 35), (3665, 100)])
def test_float_checkpoints_at_every_event_of_these_scenarios_load_and_resume_the_same_events(seed, upto):
    """Fuzz scenarios, in float, whose checkpoints at one event were refused: seed 70 (a front born
    by a ramp, reloaded an ulp away from the break it stood on) and 150, and 125 (a tail's time to
    regime B, certified earlier, differing from the state's own by more than the rounding of
    times but within the certificate's doubt), and 604 (a front that met a tail, then a tail
    settled onto it: reloaded, the front took the tail's speed, and its zone came out inverted),
    and 719 (a detachment's place, certified earlier, within the doubt of its time times the
    speed of its break of the state's own, but not within the rounding of places), and 3665 (a
    front moving at -1.5e-8 toward a static break 4.3e-8 away: the time it reaches it is known to
    the rounding of that gap over its speed, and the state's own reading lay 8.8e-9 from the run's).
    Every checkpoint loads, and the next events are the uninterrupted run's, to the last bit."""
    import fuzzgen
    sc = fuzzgen.floated(fuzzgen.scenario(seed))
    sim = tfe.Simulation(tfe.ThickFlow(*sc["model"]), **sc["kwargs"])
    texts = []
    for _ in range(upto):
        sim.step()
        texts.append(sim.to_json())
    ref = [(e.kind, e.time, e.x) for e in tfe.Simulation(tfe.ThickFlow(*sc["model"]), **sc["kwargs"]).run_events(upto + 4)]
    for i, text in enumerate(texts):
        resumed = tfe.Simulation.from_json(text)
        assert [(e.kind, e.time, e.x) for e in resumed.run_events(4)] == ref[i + 1:i + 5], i
