"""The derived laws of docs/model.md, confirmed against the independent finite-volume solver.

docs/model.md marks three groups of boundary laws as *derived*: the retreating front (3.2, regime B
with R_x <= k theta_f), the tails left when the pouring stops or a zone detaches (3.3, regimes A
and B, and the freezing of a zone when its tail meets its front), and interior detachment (3.4).
docs/model.md §6 asks for them to be confirmed against a grid solver that knows none of them:
``tests/grid_solver.py`` (class GridSolver) only discretises the equations.

For each law there is a named scenario whose event stream contains the law's events. The engine
and the grid are compared at a few times, at three resolutions, by

- the L1 errors of h and of r over the whole domain;
- the positions of the zone edges: every front and tail of the engine against the nearest edge of
  the same kind of the grid's rolling intervals (runs of cells with r > a small threshold).

The grid converges slowly (about dx^(1/2) near fronts and jumps), so each error must fall by a
clear factor with each halving of dx, and the finest error must lie below a stated tolerance.
Negative controls replace one law by a wrong one (monkeypatching ``thickflow_events.laws``, which
the engine calls through the module) and show that the same comparison then fails. Hypothesis
scenarios draw random sub-critical piles and stop/ramp schedules (``tests/scenarios.py``).
"""

import functools
import random
from dataclasses import dataclass
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, example, given, note, settings
from hypothesis import strategies as st

import thickflow_events as tfe
from thickflow_events import laws

import scenarios
from grid_solver import GridSolver
from helpers import FALL, PAPER, assert_converges, step_through

# The paper's parameters: v / v_u = 0.3.
RESOLUTIONS = (800, 1600, 3200)


# -- running both solvers ---------------------------------------------------------------------

@dataclass(frozen=True)
class Snapshot:
    """The engine's state at one time: exact profiles, zones (exact) and the lowest front's regime."""

    t: F
    r: tfe.PiecewiseLinear
    h: tfe.PiecewiseLinear
    zones: tuple
    regime: object


@dataclass(frozen=True)
class EngineRun:
    sim: tfe.Simulation
    snaps: tuple
    kinds: frozenset      # every event kind (value string) seen up to the last time
    fronts: frozenset     # (regime, speed) of every front after every event
    x_min: float          # the lowest x any zone edge reached

    @property
    def regimes(self):
        """Every regime a front had after an event: 'A', 'B' or 'R' (retreating)."""
        return frozenset(reg for reg, _ in self.fronts)


def run_engine(model, kw, times):
    """Run the engine through ``times``, recording the snapshots, event kinds and front motions."""
    sim = tfe.Simulation(model, history=True, **kw)
    snaps, fronts = [], set()
    for t in times:
        t = F(t)
        step_through(sim, t, lambda ev, before: fronts.update((z.lower.regime, z.lower.speed) for z in sim.state.zones))
        r, h = sim.profiles()
        snaps.append(Snapshot(t, r, h, tuple(sim.zones()), sim.regime))
    x_min = min([0.0] + [float(x) for p in sim.boundary_paths() for _, x in p.points])
    kinds = frozenset(e.kind.value for e in sim.history)
    return EngineRun(sim, tuple(snaps), kinds, frozenset(fronts), x_min)


def pile_h0(pile):
    """The grid's initial profile: the pile interpolated linearly, flat left of its first point."""
    pile = pile or [(0, 0)]
    px = np.array([float(x) for x, _ in pile])
    ph = np.array([float(h) for _, h in pile])
    return lambda x: np.interp(x, px, ph)


def grid_intervals(x, r, dx, threshold):
    """Rolling intervals of the grid: maximal runs of cells with r > threshold, as (low, high) edges."""
    on = np.concatenate([[False], r > threshold, [False]]).astype(np.int8)
    d = np.diff(on)
    starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1
    return [(x[i] - dx / 2, x[j] + dx / 2) for i, j in zip(starts, ends)]


def edge_error(zones, intervals):
    """Largest distance from an engine front or tail to the nearest grid edge of the same kind.

    The wall (x = 0) is not an edge to compare. Returns 0 when the engine has no zone and the grid
    none either, and infinity when one of them has an edge the other lacks entirely.
    """
    lows = [a for a, _ in intervals]
    highs = [b for _, b in intervals if b < -1e-9]
    worst = 0.0
    for lo, hi in ((float(a), float(b)) for a, b in zones):
        worst = max(worst, min((abs(lo - g) for g in lows), default=np.inf))
        if hi < 0:
            worst = max(worst, min((abs(hi - g) for g in highs), default=np.inf))
    if not zones and intervals:
        worst = np.inf
    return worst


def grid_states(model, kw, times, L, n):
    """Run the grid at n cells (inflow and pile from ``kw``) and return (dx, [(x, r, h) at each time])."""
    inflow = tfe.Simulation(model, **kw).inflow          # the engine's schedule, r0(t) exact
    g = GridSolver(float(model.v), float(model.v_u), float(model.theta_f), L=L, n_cells=n,
                   h0=pile_h0(kw.get("pile")), inflow=lambda t: float(inflow(F(t))))
    states = []
    for t in times:
        g.run_until(float(t))
        states.append(g.state())
    return g.dx, states


def compare(run, grid, L, threshold):
    """Errors of the engine run against one grid run, at each snapshot time.

    Each entry is a dict: ``h`` and ``r`` the L1 errors over [-L, 0], ``edge`` the zone-edge error
    (see ``edge_error``), ``grid_r_max`` the grid's largest r.
    """
    assert run.x_min > -0.8 * L, f"domain too short: the engine reached x = {run.x_min}, L = {L}"
    dx, states = grid
    out = []
    for s, (x, r, h) in zip(run.snaps, states):
        out.append(dict(
            h=float(np.sum(np.abs(h - s.h(x))) * dx),
            r=float(np.sum(np.abs(r - s.r(x))) * dx),
            edge=edge_error(s.zones, grid_intervals(x, r, dx, threshold)),
            grid_r_max=float(r.max()),
        ))
    return out


def total(errors, key):
    """One metric summed over the snapshot times."""
    return float(sum(e[key] for e in errors))


# -- the named scenarios ----------------------------------------------------------------------

@dataclass(frozen=True)
class Scenario:
    """A problem for one derived law, the times to compare at, and the tolerances.

    ``tol`` holds the tolerances of the errors summed over ``times`` at the finest resolution:
    L1 of h, L1 of r, and zone-edge distance. ``threshold`` is the grid's r > threshold defining
    its rolling intervals. ``kinds`` and ``regimes`` must appear in the engine's run.
    """

    kw: dict
    times: tuple
    L: float
    threshold: float
    tol: tuple
    kinds: frozenset = frozenset()
    regimes: frozenset = frozenset()
    resolutions: tuple = RESOLUTIONS


SCENARIOS = {
    # 3.2 retreat at v_u: a regime-A front rides the critical pile at -v, switches to B after
    # the toe with R_x = k theta_f, retreats at v_u leaving slope theta_f, then advances again.
    "critical_pile": Scenario(
        kw=dict(r0=1, pile=[(-4, 0), (0, 2)]), times=(22, 24, 26, 30), L=12, threshold=0.03,
        tol=(0.8, 0.9, 2.0), kinds=frozenset({"front_A_to_B", "downhill_at_front"}),
        regimes=frozenset({"R"})),
    # 3.2 retreat faster than v_u: the inflow ramps down, the downhill slope R_x < k theta_f
    # reaches the front, which retreats at s > v_u and overtakes an uphill break.
    "fast_retreat": Scenario(
        kw=dict(pile=[(-8, 0), (-3, 0), (0, F(-3, 8))],
                inflow=[(0, F(5, 3)), (F(17, 2), F(5, 3)), (F(31, 2), F(7, 4)), (F(41, 2), F(3, 2))]),
        times=(40, F(428, 10), 46, 50), L=14, threshold=0.01, tol=(0.7, 0.6, 0.3),
        kinds=frozenset({"uphill_at_front"}), regimes=frozenset({"R"})),
    # 3.3 regime-A tail: the pouring stops with a jump; the tail moves at -v and r- falls at
    # v_u (theta_f - h_x) until the tail meets the regime-B front and the zone freezes.
    "stop_tail_A": Scenario(
        kw=dict(inflow=[(0, 1), (20, 1), (20, 0)]), times=(25, 30, 35, 42), L=10, threshold=1e-3,
        tol=(0.3, 0.21, 0.19), kinds=frozenset({"pouring_stopped", "uphill_at_tail", "zone_frozen"})),
    # 3.3 regime A then B: a ramp down ends in a small jump to 0; the jump below the tail dies
    # (tail_A_to_B), the tail then runs ahead of the grains at s < -v until the zone freezes.
    "stop_tail_A_to_B": Scenario(
        kw=dict(inflow=[(0, 1), (20, 1), (24, F(1, 2)), (24, 0)]), times=(28, 32, 36, 42), L=10,
        threshold=1e-3, tol=(0.27, 0.12, 0.17), kinds=frozenset({"tail_A_to_B", "zone_frozen"})),
    # 3.3 regime-B tail: r0 ramps up then continuously down to 0; the tail is born in regime B,
    # outruns the grains (s < -v), overtakes the wall's downhill break, and the zone freezes.
    "ramp_peak_tail_B": Scenario(
        kw=dict(inflow=[(0, 1), (10, 3), (14, 0)]), times=(16, 22, 30, 36, 45), L=14, threshold=0.01,
        tol=(0.37, 0.27, 0.05),
        kinds=frozenset({"pouring_stopped", "downhill_at_tail", "zone_frozen"})),
    # 3.3 a linear ramp to zero: the layer thins, the tail is born in regime B, the pile freezes.
    "ramp_to_zero": Scenario(
        kw=dict(inflow=[(0, 1), (30, 0)]), times=(15, 20, 25, 45), L=10, threshold=1e-3,
        tol=(0.16, 0.17, 0.12), kinds=frozenset({"pouring_stopped", "zone_frozen"})),
    # 3.3 a layer that thins to nothing everywhere at once: before t_1 the zone of the paper's
    # problem carries a uniform r, and r0 = 1 - 3 t / 26 keeps it uniform, so at t_1 = 26/3 r is
    # 0 along the whole zone (r_x = 0 below the tail born at the wall): the pile freezes at once.
    "uniform_ramp_to_zero": Scenario(
        kw=dict(inflow=[(0, 1), (F(26, 3), 0)]), times=(4, 8, 10, 15), L=10, threshold=1e-3,
        tol=(0.09, 0.1, 0.14), kinds=frozenset({"pouring_stopped", "zone_frozen"})),
    # 3.3 freeze then restart: the zone freezes, nothing rolls, then pouring restarts and a new
    # regime-A front rides the frozen pile.
    "stop_and_restart": Scenario(
        kw=dict(inflow=[(0, 1), (20, 1), (20, 0), (45, 0), (45, 1)]), times=(30, 43, 50, 65), L=12,
        threshold=1e-3, tol=(0.48, 0.33, 0.31),
        kinds=frozenset({"zone_frozen", "pouring_started", "front_at_static_break"})),
    # 3.4 interior detachment: r0 jumps down; above the downhill jump r reaches 0 and the zone
    # splits into a lower zone with a regime-A tail and an upper zone with a new front.
    "jump_down_detachment": Scenario(
        kw=dict(inflow=[(0, 1), (15, 1), (15, F(1, 5))]), times=(20, 25, 30, 40), L=10,
        threshold=1e-3, tol=(0.33, 0.21, 0.34), kinds=frozenset({"detachment", "zone_frozen"})),
    # 3.4 with 3.2: r0 jumps down then ramps to 0; the detachment gives a tail below and a front
    # above that retreats at s > v_u to the wall, reaching it as r0 reaches 0.
    "detachment_then_retreat": Scenario(
        kw=dict(inflow=[(0, 1), (15, 1), (15, F(1, 2)), (25, 0)]), times=(22, F(244, 10), 30, 36),
        L=10, threshold=1e-3, tol=(0.2, 0.17, 0.29),
        kinds=frozenset({"detachment", "zone_frozen"}), regimes=frozenset({"R"})),
}


@functools.lru_cache(maxsize=None)
def named_grid(name, n):
    sc = SCENARIOS[name]
    return grid_states(PAPER, sc.kw, sc.times, sc.L, n)


def named_errors(name, run, resolutions=None):
    """Errors of an engine run of the named scenario, at each resolution (grids cached)."""
    sc = SCENARIOS[name]
    return [compare(run, named_grid(name, n), sc.L, sc.threshold) for n in resolutions or sc.resolutions]


def check_scenario(name):
    """Run the named scenario in the engine, check its events, and check convergence of the grid to it."""
    sc = SCENARIOS[name]
    run = run_engine(PAPER, sc.kw, sc.times)
    missing = (sc.kinds - run.kinds) | (sc.regimes - run.regimes)
    assert not missing, f"{name}: the engine run lacks {sorted(missing)} (kinds {sorted(run.kinds)})"
    per = named_errors(name, run)
    dxs = [sc.L / n for n in sc.resolutions]
    for key, tol in zip(("h", "r", "edge"), sc.tol):
        errs = [total(e, key) for e in per]
        # a grid edge is known only to a cell or two: allow 2 dx per time in the fall of the edges
        slack = [2 * dx * len(sc.times) for dx in dxs] if key == "edge" else ()
        assert_converges(errs, tol, f"{name}: {key} error summed over t = {[float(t) for t in sc.times]}",
                         slack=slack)
    return run, per


def frozen_snapshots(run, per, r_small=1e-3):
    """At every snapshot where nothing rolls in the engine, r is exactly 0 and the grid's r is small."""
    count = 0
    for i, s in enumerate(run.snaps):
        if not s.zones:
            count += 1
            assert s.r.max() == 0 and s.r.min() == 0, f"t = {s.t}: no zone, yet r is not 0"
            for res in per:
                assert res[i]["grid_r_max"] <= r_small, f"t = {s.t}: the grid still rolls, r = {res[i]['grid_r_max']}"
    return count


def speeds_after(run, kind):
    """The lowest front's speed right after each event of this kind."""
    return [e.front_speed for e in run.sim.history if e.kind.value == kind]


def tail_x(snap):
    """x of the highest tail (the upper edge of the top zone when it is below the wall), else None."""
    return snap.zones[-1][1] if snap.zones and snap.zones[-1][1] < 0 else None


def retreat_speeds(run):
    """Every speed a retreating front had after an event."""
    return {s for reg, s in run.fronts if reg == "R"}


# -- 1. one named scenario per derived law ----------------------------------------------------

def test_front_retreats_at_v_u_when_R_x_equals_k_theta_f():
    """3.2: past the toe of a critical pile the B front (R_x = k theta_f) retreats at exactly v_u, leaving slope theta_f; the grid agrees."""
    run, per = check_scenario("critical_pile")
    assert speeds_after(run, "front_A_to_B") == [PAPER.v_u]        # regime R at s = v_u
    assert retreat_speeds(run) == {PAPER.v_u}
    at26 = run.snaps[2]                                             # the retreat ran from -6.6 to -2.6
    assert at26.zones[0][0] == F(-13, 5)
    assert all(at26.h.slope(F(x, 10)) == PAPER.theta_f for x in range(-65, -26, 5))
    assert at26.r(F(-3)) == 0


def test_front_retreats_faster_than_v_u_when_R_x_below_k_theta_f():
    """3.2: a downhill slope R_x < k theta_f at a B front makes it retreat at s > v_u, overtaking uphill breaks; the grid agrees."""
    run, per = check_scenario("fast_retreat")
    assert retreat_speeds(run) and min(retreat_speeds(run)) > PAPER.v_u


def test_tail_regime_A_moves_at_minus_v_and_freezes_at_the_front():
    """3.3: a stop by a jump gives a regime-A tail at -v; when it meets the front the zone freezes; the grid agrees."""
    run, per = check_scenario("stop_tail_A")
    for s in run.snaps[:3]:
        assert tail_x(s) == -PAPER.v * (s.t - 20)
    assert frozen_snapshots(run, per) == 1


def test_tail_turns_from_regime_A_to_B_and_outruns_the_grains():
    """3.3: the jump below a regime-A tail dies at rate v_u (theta_f - h_x); the tail then runs at s < -v until it freezes; the grid agrees."""
    run, per = check_scenario("stop_tail_A_to_B")
    switch = next(e for e in run.sim.history if e.kind.value == "tail_A_to_B")
    late = run.snaps[2]
    assert late.t > switch.time and tail_x(late) < switch.x - PAPER.v * (late.t - switch.time)
    assert frozen_snapshots(run, per) == 1


def test_tail_regime_B_outruns_the_grains_and_overtakes_downhill_breaks():
    """3.3: a stop by a continuous ramp gives a regime-B tail with s < -v, which overtakes the wall's downhill break; the grid agrees."""
    run, per = check_scenario("ramp_peak_tail_B")
    for s in run.snaps[:4]:
        assert tail_x(s) < -PAPER.v * (s.t - 14)
    assert frozen_snapshots(run, per) == 1


def test_ramp_to_zero_freezes_the_pile():
    """3.3: r0 ramping linearly to 0 thins the layer, a regime-B tail is born at the wall and the pile freezes; the grid agrees."""
    run, per = check_scenario("ramp_to_zero")
    assert frozen_snapshots(run, per) == 1


def test_a_layer_empty_all_along_freezes_at_once():
    """3.3: where r = 0 along a whole segment below a tail (r_x = 0), nothing rolls: that stretch is static at once, here the whole zone; the grid agrees."""
    run, per = check_scenario("uniform_ramp_to_zero")
    frozen = [(e.time, e.x) for e in run.sim.history if e.kind.value == "zone_frozen"]
    assert frozen == [(F(26, 3), F(-13, 5))]                  # the tail born at the wall, at the front at once
    after = run.snaps[2]
    assert after.h(F(-13, 5)) == 0 and after.h(0) == 1 and after.h.slopes() == (F(5, 13),)
    assert frozen_snapshots(run, per) == 2


def test_frozen_pile_then_restart_on_it():
    """3.3: after the zone freezes nothing rolls (r == 0); a restart is born at the wall in regime A and rides the frozen pile; the grid agrees."""
    run, per = check_scenario("stop_and_restart")
    assert frozen_snapshots(run, per) == 1
    born = next(e for e in run.sim.history if e.kind.value == "pouring_started")
    assert born.time == 45 and born.front_speed == -PAPER.v


def test_interior_detachment_splits_the_zone():
    """3.4: r reaching 0 inside the zone splits it into a zone with a tail below and a zone with a front above; the grid agrees."""
    run, per = check_scenario("jump_down_detachment")
    assert [len(s.zones) for s in run.snaps] == [2, 2, 2, 1]
    # the grid shows the gap too: both of its intervals are matched edge by edge
    assert all(e["edge"] < 0.3 for e in per[-1][:3])


def test_detachment_gives_a_front_that_retreats_to_the_wall():
    """3.4 and 3.2: after a detachment the upper zone's front retreats at s > v_u and reaches the wall as r0 reaches 0; the grid agrees."""
    run, per = check_scenario("detachment_then_retreat")
    assert retreat_speeds(run) and min(retreat_speeds(run)) > PAPER.v_u
    gone = [e for e in run.sim.history if e.kind.value == "zone_frozen"]
    assert gone[0].x == 0 and gone[0].time == 25          # the front reached the wall as r0 reached 0
    assert frozen_snapshots(run, per) == 1


# 3.3 birth by a ramp from 0: r0 = t / 10 on the flat floor. The engine runs in float mode (the
# front's speed is irrational), against the same grid.
PAPER_FLOAT = tfe.ThickFlow(v=0.3, v_u=1.0, theta_f=0.5)
RAMP_BIRTH = dict(inflow=[(0.0, 0.0), (10.0, 1.0)])
RAMP_TIMES = (4, 8, 12, 16)
RAMP_L = 12


def ramp_birth_errors():
    """Errors of the float engine's ramp birth against the grid at three resolutions, summed over the times."""
    run = run_engine(PAPER_FLOAT, RAMP_BIRTH, [float(t) for t in RAMP_TIMES])
    per = [compare(run, grid_states(PAPER_FLOAT, RAMP_BIRTH, RAMP_TIMES, RAMP_L, n), RAMP_L, 1e-3)
           for n in RESOLUTIONS]
    return run, {key: [total(e, key) for e in per] for key in ("h", "r", "edge")}


def test_a_ramp_from_zero_gives_a_self_similar_regime_B_front():
    """3.3: r0 = a t from 0 starts a regime-B front at the root of the birth quadratic, linear profiles behind it; the grid agrees at first order."""
    run, errors = ramp_birth_errors()
    s = laws.ramp_birth_front_speed(PAPER_FLOAT, 0.1, 0.0)
    assert -0.3 < s < 0 and run.regimes == {"B"}
    first = run.snaps[0]                                     # t = 4: nothing has reached the front yet
    assert first.zones[0][0] == pytest.approx(4 * s, rel=1e-12)
    assert first.r(0.0) == pytest.approx(0.4, rel=1e-12) and first.r(4 * s) == pytest.approx(0, abs=1e-12)
    dxs = [RAMP_L / n for n in RESOLUTIONS]
    for key, tol in (("h", 0.01), ("r", 0.01), ("edge", 0.02)):
        slack = [2 * dx * len(RAMP_TIMES) for dx in dxs] if key == "edge" else ()
        assert_converges(errors[key], tol, f"ramp birth: {key}", slack=slack, fall=0.6 if key != "edge" else FALL)


def test_a_wrong_ramp_birth_speed_fails_the_comparison(monkeypatch):
    """Negative control: a birth front 20% slower than the quadratic's root does not converge to the
    grid. (The wrong root sets the emitted deficit and excess; the front then moves at the speed its
    regime-B law gives from that excess, far from the right one: h stays off by about 0.33 at every
    resolution, where the right law's error halves to 0.006.)"""
    right = laws.ramp_birth_front_speed
    monkeypatch.setattr(laws, "ramp_birth_front_speed", lambda model, a, g: 0.8 * right(model, a, g))
    _, errors = ramp_birth_errors()
    assert errors["h"][-1] > 0.2 and errors["h"][-1] > 0.9 * errors["h"][0]


# -- 2. negative controls: a wrong law fails the same comparison --------------------------------

def _scaled(name, factor):
    right = getattr(laws, name)
    return lambda *args: right(*args) * factor


WRONG_LAWS = [
    # (scenario, law in thickflow_events.laws, a wrong version of it, what is wrong)
    ("critical_pile", "front_retreat_speed", lambda: _scaled("front_retreat_speed", 2), "retreat at 2 s"),
    ("stop_tail_A", "tail_regime_A_speed", lambda: _scaled("tail_regime_A_speed", F(6, 5)), "A tail at -1.2 v"),
    ("stop_and_restart", "tail_regime_A_speed", lambda: _scaled("tail_regime_A_speed", F(6, 5)), "A tail at -1.2 v"),
    ("stop_tail_A_to_B", "tail_regime_B_speed", lambda: _scaled("tail_regime_B_speed", F(13, 10)), "B tail at 1.3 s"),
    ("ramp_peak_tail_B", "tail_regime_B_speed", lambda: _scaled("tail_regime_B_speed", F(13, 10)), "B tail at 1.3 s"),
    ("jump_down_detachment", "rolling_rate_on_downhill",
     lambda: _scaled("rolling_rate_on_downhill", F(3, 2)), "detachment predicted with 1.5 x the depletion rate"),
    ("uniform_ramp_to_zero", "empty_stretch_heights", lambda: (lambda model, h_low, h_high: (h_low, h_low)),
     "an empty stretch levelled to its lower end instead of keeping its heights"),
    ("jump_down_detachment", "frozen_slope", lambda: (lambda model, h_x, s: h_x),
     "a tail leaves the zone's slope h_x instead of h_x + h_t / s"),
]


@pytest.mark.parametrize("name, law, wrong, what", WRONG_LAWS, ids=[f"{w[0]}-{w[1]}" for w in WRONG_LAWS])
def test_a_wrong_law_fails_the_comparison(monkeypatch, name, law, wrong, what):
    """Negative control: with one derived law deliberately wrong, the engine no longer converges to the grid."""
    sc = SCENARIOS[name]
    grids = [named_grid(name, n) for n in sc.resolutions]   # the grid knows no law: computed unpatched
    monkeypatch.setattr(laws, law, wrong())
    run = run_engine(PAPER, sc.kw, sc.times)
    per = [compare(run, g, sc.L, sc.threshold) for g in grids]
    finest = {key: total(per[-1], key) / tol for key, tol in zip(("h", "r", "edge"), sc.tol)}
    # clearly beyond the tolerance: at least twice it, for at least one measure
    assert max(finest.values()) >= 2, f"{what}: finest errors / tolerance only {finest}"
    with pytest.raises(AssertionError):
        for key, tol in zip(("h", "r", "edge"), sc.tol):
            assert_converges([total(e, key) for e in per], tol, key)


# -- 3. Hypothesis: random sub-critical piles and schedules with stops ------------------------

C_TOL = 1.0          # fine-grid L1 errors of h and r are below C_TOL * r0_max * sqrt(w T dx)
SLACK = 0.15         # the finer grid must be closer: fine <= 0.8 coarse + SLACK * tolerance
PAIR = (800, 3200)   # dx / 4: a sqrt(dx) error halves


def random_case(seed, random_model):
    """A random problem from tests/scenarios.py: (model, Simulation kwargs, end time)."""
    rng = random.Random(seed)
    model = tfe.ThickFlow(*scenarios.random_model_args(rng)) if random_model else PAPER
    pile = scenarios.random_pile(rng, model.theta_f)
    inflow = scenarios.random_inflow(rng)
    end = min(inflow[-1][0] + rng.randint(5, 20), F(60))    # past the last change of the schedule
    return model, dict(pile=pile, inflow=inflow), max(end, F(10))


def test_most_random_scenarios_are_supported():
    """Most random scenarios (at least 80%) lie inside the laws: the engine raises UnsupportedRegimeError on few."""
    outcomes = []
    for seed in range(150):
        for random_model in (False, True):
            model, kw, end = random_case(seed, random_model)
            sim = tfe.Simulation(model, **kw)
            try:
                sim.run_until(end)
                outcomes.append(True)
            except tfe.UnsupportedRegimeError:
                outcomes.append(False)
    assert sum(outcomes) >= 0.8 * len(outcomes), f"only {sum(outcomes)} of {len(outcomes)} supported"


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@pytest.mark.slow
@given(seed=st.integers(0, 2 ** 32 - 1), random_model=st.booleans())
@example(seed=199, random_model=False)   # detachment, retreat, tails A and B, freezing, restart
@example(seed=75, random_model=True)     # detachment, retreat overtaking uphill breaks, freezing
@example(seed=169, random_model=True)
def test_random_scenarios_converge(seed, random_model):
    """On random piles and stop/ramp schedules the finer grid is closer to the engine, within C sqrt(dx) r0_max sqrt(w T)."""
    model, kw, end = random_case(seed, random_model)
    try:
        run = run_engine(model, kw, [end])
    except tfe.UnsupportedRegimeError:
        event("outside the laws (UnsupportedRegimeError)")
        assume(False)
    event("inside the laws")
    L = max(1.3 * abs(run.x_min) + 2, 5.0)
    r_max = float(max(q for _, q in kw["inflow"]))
    scale = r_max * np.sqrt(float(max(model.v, model.v_u)) * float(end))
    coarse, fine = (compare(run, grid_states(model, kw, [end], L, n), L, 1e-3)[0] for n in PAIR)
    tol = C_TOL * scale * np.sqrt(L / PAIR[1])
    note(f"model {model}, {kw}, T = {end}, L = {L:.2f}, kinds {sorted(run.kinds)}")
    for key in ("h", "r"):
        note(f"{key}: {coarse[key]:.4g} at {PAIR[0]} cells, {fine[key]:.4g} at {PAIR[1]}, tolerance {tol:.4g}")
        assert fine[key] <= tol
        assert fine[key] <= 0.8 * coarse[key] + SLACK * tol
