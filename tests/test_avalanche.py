"""Thick avalanches (docs/model.md §3.7): metastable piles above the repose slope, and rolling layers
at t = 0. Every check here is exact: Fractions in, Fractions out, equalities."""

import json
from fractions import Fraction as F

import pytest

import thickflow_events as tfe
from thickflow_events import laws
from thickflow_events.events import EventKind, Regime

from helpers import PAPER

V, V_U, THETA = PAPER.v, PAPER.v_u, PAPER.theta_f
#: The paper's speeds with piles allowed up to 4/5, and up to 3/2 (steep enough for the ground a
#: pulse lays behind it on a slope of 7/10).
META = tfe.ThickFlow(V, V_U, THETA, theta_max=F(4, 5))
STEEP = tfe.ThickFlow(V, V_U, THETA, theta_max=F(3, 2))


def slope_pile(theta0, length, foot=None):
    """A uniform slope theta0 rising from height 0 at x = -length to the wall (flat floor below)."""
    return [(-length, 0), (0, theta0 * length)]


# --- theta_max ----------------------------------------------------------------------------------

def test_theta_max_lets_a_metastable_pile_stand_and_refuses_a_steeper_one():
    """Slopes in (theta_f, theta_max] stand; a steeper one is refused naming both angles."""
    pile = slope_pile(F(7, 10), 10)
    with pytest.raises(ValueError, match=r"slope 7/10 > theta_f = 1/2.*theta_max"):
        tfe.Simulation(PAPER, pile=pile, rolling=[(-1, 1), (0, 1)])
    sim = tfe.Simulation(META, pile=pile, rolling=[(-20, 1), (-19, 1)])
    assert sim.h(F(-5)) == F(7, 2)                                # the pile stands as given
    with pytest.raises(ValueError, match=r"slope 1 > theta_max = 4/5 \(theta_f = 1/2\)"):
        tfe.Simulation(META, r0=1, pile=slope_pile(F(1), 3))
    with pytest.raises(ValueError, match=r"theta_max = 2/5 is below theta_f = 1/2"):
        tfe.ThickFlow(V, V_U, THETA, theta_max=F(2, 5))
    assert PAPER.theta_max == THETA and not PAPER.metastable and META.metastable
    assert META != PAPER and tfe.ThickFlow(V, V_U, THETA, theta_max=THETA) == PAPER


def test_invariants_accept_metastable_slopes_and_refuse_steeper_ones():
    """check=True passes every event of a pour on a metastable slope (h falls below the pile where
    it is eroded); a slope above theta_max in the state is the "slopes" invariant, naming theta_max."""
    sim = tfe.Simulation(META, r0=1, pile=slope_pile(F(7, 10), 10), check=True)
    sim.run_until(10)
    assert sim.h(F(-1)) < 7 - F(7, 10)                            # eroded below the initial pile
    g = sim.state.ground
    g.assign(F(-40), F(-39), F(0), F(1))                          # slope 1 > 4/5 where nothing rolls
    sim._cache = None
    with pytest.raises(tfe.InvariantError) as info:
        tfe.check_invariants(sim)
    assert info.value.invariant == "slopes" and "above theta_max = 4/5" in info.value.detail


def test_checkpoint_carries_theta_max():
    """A checkpoint of a metastable run keeps theta_max, and resumes into the same events."""
    sim = tfe.Simulation(META, r0=1, pile=slope_pile(F(7, 10), 10))
    sim.run_until(5)
    text = sim.to_json()
    assert json.loads(text)["model"]["theta_max"] == "4/5"
    back = tfe.Simulation.from_json(text)
    assert back.model == META
    mine, theirs = sim.run_until(60), back.run_until(60)
    assert [(e.kind, e.time, e.x) for e in mine] == [(e.kind, e.time, e.x) for e in theirs] and mine
    assert "theta_max" not in json.loads(tfe.Simulation(PAPER, r0=1).to_json())["model"]


# --- the pour onto a uniform metastable slope: exact closed forms ---------------------------------------

@pytest.mark.parametrize("model,theta0,r0", [
    (META, F(7, 10), F(1)),
    (tfe.ThickFlow(F(1, 2), F(2), F(1, 3), theta_max=F(1, 2)), F(1, 2), F(3, 7)),
])
def test_pouring_on_a_metastable_slope_has_the_closed_forms(model, theta0, r0):
    """Front at -v t in regime A; r = r0 + (v_u/v)(theta_f - p) x, h = h(0,0) - v_u (p - theta_f) t + p x
    with p = (v_u theta_f + v theta0)/(v + v_u), on -v t < x <= 0, until the foot (docs/model.md §3.7)."""
    v, v_u, tf = model.v, model.v_u, model.theta_f
    length = 40
    h00 = theta0 * length
    sim = tfe.Simulation(model, r0=r0, pile=slope_pile(theta0, length))
    p = (v_u * tf + v * theta0) / (v + v_u)
    assert tf < p < theta0
    for t in (F(1, 3), F(5), F(17, 2), F(length) / v - 1):
        sim.run_until(t)
        assert sim.front == -v * t and sim.regime == "A"
        for x in (F(0), -v * t / 7, -v * t / 2, -v * t * F(99, 100)):
            assert sim.r(x) == r0 + (v_u / v) * (tf - p) * x
            assert sim.h(x) == h00 - v_u * (p - tf) * t + p * x
        # the jump behind the front grows linearly: r0 + v k (theta0 - theta_f) t
        assert sim.r(sim.front) == r0 + v * model.k * (theta0 - tf) * t
    assert sim.event_count == 0                       # nothing happens on the slope: no event at all


# --- regime switches and refusals -------------------------------------------------------------------

def test_regime_B_front_turns_to_A_on_metastable_ground():
    """A regime-B front that reaches a metastable slope turns to regime A at -v, and its jump grows
    from 0 at v k (g' - theta_f) (docs/model.md §3.7)."""
    g = F(7, 10)
    # a flat shelf at height 6 on [-8, 0] over a slope 7/10 below it, reaching the floor at -8 - 60/7
    pile = [(-8 - F(60, 7), 0), (-8, 6), (0, 6)]
    sim = tfe.Simulation(META, r0=1, pile=pile)
    while True:
        before = sim.regime
        ev = sim.step()
        if ev.kind is EventKind.FRONT_AT_STATIC_BREAK:
            break
    assert before == "B" and ev.x == -8 and sim.regime == "A"
    assert sim.state.zones[0].lower.speed == -V
    t_s = ev.time
    rate = V * META.k * (g - THETA)
    assert laws.front_regime_A_rate(META, g) == rate > 0
    t = t_s + 3
    assert sim.next_event_time() is None or sim.next_event_time() > t
    sim.run_until(t)
    assert sim.front == -8 - V * 3
    assert sim.r(sim.front) == rate * 3                          # the jump grew from 0
    # the same front over the flat floor it would have had stays in regime B
    flat = tfe.Simulation(META, r0=1, pile=[(-8 - F(60, 7), 6), (0, 6)])
    flat.run_until(t)
    assert flat.regime == "B" and flat.front > sim.front


def test_tail_over_a_slope_above_repose_stays_in_regime_A():
    """On a metastable slope a regime-A tail keeps its jump as it grows, and a layer thinning to 0 at
    both edges starts with both edges in regime A, moving at -v (docs/model.md §3.7)."""
    g = F(7, 10)
    pile = slope_pile(g, 30)
    sim = tfe.Simulation(STEEP, pile=pile, rolling=[(-3, 1), (-2, 1)])
    z = sim.state.zones[0]
    assert (z.lower.regime, z.upper.regime) == (Regime.A, Regime.A)
    t = F(1, 2)                                       # before the front's emission reaches the tail
    sim.run_until(t)
    assert sim.zones() == [(-3 - V * t, -2 - V * t)]
    assert sim.r(-2 - V * t - F(1, 10**6)) == 1 + V_U * (g - THETA) * t     # grows, at v_u (h_x - theta_f)
    assert sim.r(-3 - V * t) == 1 + V * STEEP.k * (g - THETA) * t           # and at v k (g' - theta_f)
    tri = tfe.Simulation(STEEP, pile=pile, rolling=[(-3, 0), (F(-5, 2), 1), (-2, 0)])
    z = tri.state.zones[0]
    assert (z.lower.regime, z.upper.regime) == (Regime.A, Regime.A)
    assert z.lower.speed == z.upper.speed == -V
    tri.run_until(t)
    assert tri.r(-2 - V * t) == 0 and tri.r(-2 - V * t - F(1, 10**6)) > 0
    # the same triangle over repose ground keeps its regime-B edges
    flat = tfe.Simulation(PAPER, rolling=[(-3, 0), (F(-5, 2), 1), (-2, 0)])
    z = flat.state.zones[0]
    assert z.upper.regime is Regime.B and z.upper.speed < -V


def test_uphill_tail_speed_is_refused_as_an_uphill_avalanche():
    """The regime-B tail law refuses a positive speed, naming the uphill avalanche; a tail with r- = 0
    over a slope above repose is in regime A (docs/model.md §3.7)."""
    with pytest.raises(tfe.UnsupportedRegimeError) as info:
        laws.tail_regime_B_speed(PAPER, F(-1, 5), F(-1, 10))          # s = -3/10 + 2 > 0
    assert "uphill avalanche" in info.value.law and "§3.7" in info.value.law
    with pytest.raises(tfe.UnsupportedRegimeError) as info:
        laws.tail_regime_B_speed(PAPER, F(-1, 100), F(-1, 10))        # s = -1/5: above -v, not positive
    assert "uphill" not in info.value.law
    assert laws.tail_regime(Regime.B, 0, 0, erodes=True) is Regime.A
    assert laws.tail_regime(Regime.A, 0, 0, erodes=True) is Regime.A
    assert laws.tail_regime(Regime.A, 0, 0) is Regime.B
    assert laws.front_regime_on_ground(META, Regime.B, F(7, 10)) is Regime.A
    assert laws.front_regime_on_ground(META, Regime.B, THETA) is Regime.B
    assert laws.front_regime_on_ground(META, Regime.RETREAT, F(7, 10)) is Regime.RETREAT


def test_ground_laid_above_theta_max_is_refused_with_time_and_place():
    """A pulse on a slope of 7/10 lays 7/10 + (v_u/v)(7/10 - theta_f) = 41/30 behind its tail: above a
    theta_max of 4/5 it is refused, at t = 0 at the tail; below a theta_max of 3/2 it is laid."""
    pile = slope_pile(F(7, 10), 30)
    with pytest.raises(tfe.UnsupportedRegimeError) as info:
        tfe.Simulation(META, pile=pile, rolling=[(-3, 1), (-2, 1)])
    err = info.value
    assert "static ground laid above theta_max" in err.law and err.time == 0 and err.x == -2
    assert "41/30" in err.detail
    sim = tfe.Simulation(STEEP, pile=pile, rolling=[(-3, 1), (-2, 1)])
    sim.run_until(F(1, 2))
    top = -2 - V * F(1, 2)
    assert (sim.h(F(-2)) - sim.h(top)) / (F(-2) - top) == F(41, 30)


def layer_mass(rolling):
    """The integral of a layer given as points (linear between them, a repeated x a jump)."""
    return sum((F(xb) - F(xa)) * (F(ra) + F(rb)) / 2 for (xa, ra), (xb, rb) in zip(rolling, rolling[1:]))


# --- pulses -------------------------------------------------------------------------------------------

@pytest.mark.parametrize("rolling", [
    [(-3, 1), (-2, 1)],
    [(-6, 2), (-4, 2), (-4, F(1, 2)), (-1, F(1, 2))],
    [(-3, 0), (F(-5, 2), 1), (-2, 0)],
])
def test_rectangular_pulse_on_a_flat_floor_freezes_with_its_mass(rolling):
    """A pulse with no inflow freezes, every grain deposited: the mass is the pulse's, exactly."""
    sim = tfe.Simulation(PAPER, rolling=rolling, check=True)
    pulse = layer_mass(rolling)
    assert sim.initial_mass == pulse and sim.mass() == pulse
    events = list(sim.events())
    assert events[-1].kind is EventKind.ZONE_FROZEN and sim.zones() == []
    r, h = sim.profiles()
    assert sim.mass() == pulse and r.max() == 0 and h.min() == 0
    assert h.integral(F(-100), F(0)) == pulse
    # the deposit lies below the pulse: the grains only roll toward -x
    assert h(F(rolling[-1][0]) + F(1, 10**6)) == 0


@pytest.mark.parametrize("rolling", [
    [(-3, 1), (-2, 1)],
    [(-3, 0), (F(-5, 2), 1), (-2, 0)],
])
def test_pulse_on_a_metastable_slope_runs_out_and_freezes_with_its_mass(rolling):
    """A pulse on a slope of 7/10 grows down the slope, runs out onto the floor and freezes there with
    the mass it started with, exactly; the slope it crossed is lowered (docs/model.md §3.7)."""
    pile = [(-10, 0), (0, 7)]
    sim = tfe.Simulation(STEEP, pile=pile, rolling=rolling, check=True)
    m0 = sim.initial_mass
    grew = []
    for ev in sim.events():
        if sim.state.zones:
            grew.append(sim.r(sim.front))
    assert sim.zones() == [] and sim.mass() == m0
    r, h = sim.profiles()
    assert r.max() == 0
    assert h(F(-5)) < F(7, 2)                          # eroded: the slope below the pulse is lower
    assert h(F(-11)) > 0                               # the grains ran out onto the floor
    assert max(grew) > 1                               # the avalanche grew beyond the pulse


def test_a_zone_at_the_wall_takes_the_wall_when_it_pours():
    """A layer reaching x = 0 has the wall as its upper edge while the wall pours (r jumps to r0
    there), and a tail at x = 0 when it does not; the mass balance is exact in both."""
    sim = tfe.Simulation(PAPER, r0=1, rolling=[(-1, F(1, 2)), (0, F(1, 2))], check=True)
    z = sim.state.zones
    assert len(z) == 1 and sim.state.is_wall(z[0].upper)
    sim.run_until(F(1))
    r, _ = sim.profiles()
    assert r(F(0)) == 1 and r.right(-V) - r.left(-V) == F(1, 2)   # the jump r0 - r(0-) left the wall at -v
    sim.run_until(F(40))
    assert sim.mass() == sim.initial_mass + sim.inflow_mass()
    still = tfe.Simulation(PAPER, rolling=[(-1, F(1, 2)), (0, F(1, 2))])
    upper = still.state.zones[0].upper
    assert type(upper).__name__ == "Tail" and upper.regime is Regime.A and upper.x(0) == 0
    both = tfe.Simulation(PAPER, r0=1, rolling=[(-3, F(1, 2)), (-2, F(1, 2))], check=True)
    assert len(both.state.zones) == 2                 # the layer and the zone born at the wall
    both.run_until(F(40))
    assert both.mass() == both.initial_mass + both.inflow_mass()


@pytest.mark.parametrize("rolling,error,word", [
    ([(-2, 1), (-3, 1)], ValueError, r"rolling x values must be ascending: rolling\[1\] x = -3"),
    ([(-2, -1), (-1, 1)], ValueError, r"rolling\[0\] r = -1 is negative"),
    ([(-1, 1), (1, 1)], ValueError, r"rolling\[1\] x = 1 is above 0"),
    ([(-1, 0), (0, 0)], ValueError, r"rolling must have a point with r > 0"),
    ([(-1, 1)], ValueError, r"no interval with r > 0"),
    ([(-1, 1), (-1, 2), (-1, 3)], ValueError, r"x = -1 appears more than twice"),
    ([(-1, 1, 2)], ValueError, r"rolling\[0\] must be a pair"),
    ("abc", TypeError, r"rolling must be a list of \(x, r\) pairs"),
    ([(-1, 0.5), (0, 1)], TypeError, r"rolling\[0\] r is a float"),
])
def test_rolling_layer_input_errors_name_the_argument(rolling, error, word):
    """Each bad layer raises naming the argument, the value and the fix."""
    with pytest.raises(error, match=word):
        tfe.Simulation(PAPER, rolling=rolling)


def test_rolling_layer_over_a_cliff_or_beyond_the_far_boundary_is_refused():
    with pytest.raises(ValueError, match=r"cliff at x = -2 under the rolling layer on \[-3, -1\]"):
        tfe.Simulation(PAPER, rolling=[(-3, 1), (-1, 1)], pile=[(-4, 1), (-2, 1), (-2, 0), (0, 0)])
    with pytest.raises(ValueError, match=r"rolling\[0\] x = -12 lies beyond the far boundary at -10"):
        tfe.Simulation(PAPER, rolling=[(-12, 1), (-1, 1)], far=tfe.OpenEdge(at=-10))


# --- the command line ------------------------------------------------------------------------------

def test_cli_runs_a_pulse_on_a_metastable_slope(capsys):
    """`thickflow run --theta-max ... --rolling ...` pours nothing, runs the pulse out to its freezing
    and says the mass balance is exact; a steeper ground laid, or a theta_max below theta_f, is refused."""
    from thickflow_events.cli import main
    code = main(["run", "--theta-max", "3/2", "--pile=-10:0,0:7", "--rolling=-3:1,-2:1", "--format", "json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0
    kinds = [e["kind"] for e in out["events"]]
    assert kinds[-1] == "zone_frozen" and "front_A_to_B" in kinds
    assert "a rolling layer" in out["summary"]["scenario"] and "no inflow" in out["summary"]["scenario"]
    def refused(argv):
        with pytest.raises(SystemExit) as info:
            main(argv)
        return info.value.code, capsys.readouterr().err

    code, err = refused(["run", "--theta-max", "4/5", "--pile=-10:0,0:7", "--rolling=-3:1,-2:1"])
    assert code == 3 and "static ground laid above theta_max" in err and "x = -2" in err
    code, err = refused(["run", "--theta-max", "2/5"])
    assert code == 2 and "--theta-max: theta_max = 2/5 is below theta_f = 1/2" in err
    code, err = refused(["run", "--rolling=-2:1,-3:1"])
    assert code == 2 and "rolling x values must be ascending" in err


def test_the_space_time_diagram_draws_the_rolling_zones_from_t_0():
    """A run that starts with a rolling layer is drawn from t = 0: the first zone patch starts at the
    layer's own edges, and the shaded polygon has those corners."""
    from matplotlib.collections import PolyCollection
    from thickflow_events import plot
    sim = tfe.Simulation(PAPER, rolling=[(-3, 1), (-2, 1)], history=True)
    rec = plot.record_spacetime(sim, F(26, 3))
    first = rec.zones[0]
    assert (first.t0, first.low0, first.high0) == (0, -3, -2)
    assert rec.zones[-1].t1 == F(26, 3)
    fig = plot.spacetime(rec)
    zones = [c for c in fig.axes[0].collections if isinstance(c, PolyCollection) and c.get_gid() == "zones"]
    corners = {tuple(map(float, p)) for p in zones[0].get_paths()[0].vertices}
    assert (-3.0, 0.0) in corners and (-2.0, 0.0) in corners


def test_layer_parts_touching_over_metastable_ground_are_refused():
    """Two parts of a layer meeting at a point where r = 0 part at once on a flat floor, but roll on
    together at -v over a metastable slope, which would need a merging of zones: refused there."""
    layer = [(-4, 0), (-3, 1), (-2, 0), (-1, 1), (0, 0)]
    flat = tfe.Simulation(PAPER, rolling=layer)
    (_, top), (bottom, _) = flat.zones()
    assert top == bottom == -2
    below, above = flat.state.zones
    assert above.lower.speed > -V > below.upper.speed                # the gap opens
    with pytest.raises(tfe.UnsupportedRegimeError) as info:
        tfe.Simulation(STEEP, pile=slope_pile(F(7, 10), 20), rolling=layer)
    assert "initial rolling layer" in info.value.law and info.value.x == -2 and info.value.time == 0


def test_a_ramp_from_zero_onto_metastable_ground_is_born_in_regime_A():
    """r0 = a t poured onto a slope of 7/10: the front is born in regime A at -v, its jump growing from
    0 at v k (g' - theta_f), instead of the self-similar regime-B birth of docs/model.md §3.3."""
    sim = tfe.Simulation(META, inflow=[(0, 0), (10, 1)], pile=slope_pile(F(7, 10), 40), check=True)
    assert sim.regime == "A" and sim.state.zones[0].lower.speed == -V
    sim.run_until(10)
    assert sim.front == -3 and sim.r(sim.front) == V * META.k * (F(7, 10) - THETA) * 10
    assert sim.mass() == sim.initial_mass + sim.inflow_mass()


@pytest.mark.parametrize("model,rolling,pile", [
    # the layer's front retreats from t = 0: the ground it uncovers was under grains at t = 0
    (tfe.ThickFlow(F(1, 10), F(13, 10), THETA), [(-10, 0), (F(-17, 2), F(1, 2)), (-5, 0)], None),
    # two zones freeze at one instant, the second while the first's freezing is handled
    (tfe.ThickFlow(F(7, 10), F(8, 5), THETA), [(-15, 1), (F(-29, 2), 1), (-11, 0), (F(-7, 2), 0), (-3, 0),
                                               (-2, 1)], [(-2, 0), (0, 0)]),
])
def test_checked_layers_run_to_their_end_with_the_mass_exact(model, rolling, pile):
    """Layers found by random runs: with the invariants checked after every event they freeze, every
    zone gone and the mass exactly balanced."""
    sim = tfe.Simulation(model, rolling=rolling, pile=pile, r0=1 if pile else None, check=True)
    sim.run_until(300)
    assert sim.mass() == sim.initial_mass + sim.inflow_mass()
    if pile is None:
        assert sim.zones() == [] and sim.mass() == layer_mass(rolling)
    else:
        assert len(sim.zones()) == 1 and sim.state.wall_zone is not None


def test_only_slopes_up_to_theta_max_are_metastable():
    """Metastable ground is theta_f < g' <= theta_max: never in a model with theta_max = theta_f (so
    its runs are those of the laws of §3 alone), and never a steeper slope (a cliff's sliver in float
    mode); a zone slope above repose erodes only where metastable ground exists."""
    assert laws.metastable_ground(META, F(7, 10)) and laws.metastable_ground(META, F(4, 5))
    assert not laws.metastable_ground(META, F(81, 100)) and not laws.metastable_ground(META, THETA)
    assert not laws.metastable_ground(PAPER, F(7, 10))
    assert laws.erodes(META, F(-1, 10)) and not laws.erodes(PAPER, F(-1, 10))
    assert laws.front_regime_on_ground(PAPER, Regime.B, F(7, 10)) is Regime.B
    floats = tfe.ThickFlow(0.3, 1.0, 0.5, theta_max=0.8)
    assert not laws.metastable_ground(floats, 0.5 * (1 + 1e-14)) and not laws.metastable_ground(floats, 5120.0)
