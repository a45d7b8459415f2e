"""Far boundaries at x = -L (docs/model.md §3.5), confirmed against the independent finite-volume solver.

The engine's open edge (``tfe.OpenEdge``) and closed wall (``tfe.ClosedWall``) are compared with
``GridSolver(..., far="open_edge")`` and ``far="closed_wall"`` (tests/grid_solver.py), which know
none of the boundary laws: the grid only discretises the equations with h(-L) held fixed, or with
no flux through -L. Each comparison runs the grid at three resolutions; the error must fall by a
clear factor with each halving of dx (the scheme converges like dx^(1/2) near jumps and fronts),
and the finest error must lie below a stated tolerance. The exact claims of docs/model.md §3.5 (event
times, the reflected step, the steady state, the period of a closed cell) are checked on the
engine exactly, in rationals.

Scenarios, all with the paper's parameters v = 3/10, v_u = 1, theta_f = 1/2 and r0 = 1:

- an open table, L = 10: the regime-B front reaches the edge at t_edge, the pile becomes steady
  at t_edge + L/v_u + L/v;
- a closed cell, L = 2: the regime-A front hits the wall at L/v and reflects as a step in h;
- a closed cell, L = 5: the front hits the wall in regime B, no step;
- the oscillation of a closed cell: exactly periodic in the engine, damped by the grid, less so
  at finer dx;
- the pouring stops on an open table: the tail runs down to the edge and the pile freezes.
"""

import functools
from dataclasses import dataclass
from fractions import Fraction as F

import numpy as np
import pytest

import thickflow_events as tfe

from grid_solver import GridSolver
from helpers import PAPER, assert_converges, step_through

V, VU, THETA, K = PAPER.v, PAPER.v_u, PAPER.theta_f, PAPER.v_u / (PAPER.v + PAPER.v_u)
R0 = 1
THETA_F = float(THETA)
POUR = ((0, 1),)     # constant inflow r0 = 1

# resolutions: dx = L / n
EDGE_RES = (800, 1600, 3200)      # L = 10: dx = 1/80 .. 1/320
CELL2_RES = (400, 800, 1600)      # L = 2:  dx = 1/200 .. 1/800
CELL5_RES = (500, 1000, 2000)     # L = 5:  dx = 1/100 .. 1/400


# -- running both solvers ---------------------------------------------------------------------

def far_of(kind, L):
    return tfe.OpenEdge(at=-L) if kind == "open_edge" else tfe.ClosedWall(at=-L)


def step_inflow(schedule):
    """r0(t) of a piecewise-constant schedule [(t0, q0), (t1, q1), ...]: the last q with t_i <= t."""
    pts = [(float(t), float(q)) for t, q in schedule]

    def r0(t):
        q = pts[0][1]
        for ti, qi in pts:
            if ti <= t:
                q = qi
        return q
    return r0


@dataclass(frozen=True)
class EngineRun:
    events: tuple        # (kind, time, x, regime just before the event), exact
    snaps: dict          # t -> dict(r, h PiecewiseLinear, outflow, rate, mass, inflow_mass, zones)
    signal: dict         # t -> (h(0, t) - v r0 t / L, integral of r over [-L, 0]), exact
    sim: object


def engine_run(kind, L, schedule, snaps, samples=()):
    """The engine on [-L, 0] through the union of ``snaps`` and ``samples`` (exact Fractions), cached."""
    return _engine_run(kind, L, schedule, snaps, samples)


@functools.lru_cache(maxsize=None)
def _engine_run(kind, L, schedule, snaps, samples):
    sim = tfe.Simulation(PAPER, inflow=list(schedule), far=far_of(kind, L))
    events, out, sig = [], {}, {}
    rate = V * R0 / L
    for t in sorted(set(snaps) | set(samples)):
        step_through(sim, t, lambda ev, before: events.append((ev.kind.value, ev.time, ev.x, before)))
        r, h = sim.profiles()
        if t in snaps:
            out[t] = dict(r=r, h=h, outflow=sim.outflow(), rate=sim.outflow_rate(), mass=sim.mass(),
                          inflow_mass=sim.inflow_mass(), zones=tuple(sim.zones()))
        if t in samples:
            sig[t] = (h(F(0)) - rate * t, r.integral(F(-L), F(0)))
    return EngineRun(tuple(events), out, sig, sim)


@dataclass(frozen=True)
class GridRun:
    dx: float
    x: np.ndarray
    states: dict         # t -> (r, h) arrays at the cell centres
    outflow: dict        # t -> grains that left through -L
    signal: dict         # t -> (h of the wall cell - v r0 t / L, dx sum r, mean h)


def grid_run(kind, L, n, schedule, snaps, samples=()):
    """The grid at n cells through the union of ``snaps`` and ``samples``, cached."""
    return _grid_run(kind, L, n, schedule, snaps, samples)


@functools.lru_cache(maxsize=None)
def _grid_run(kind, L, n, schedule, snaps, samples):
    g = GridSolver(float(V), float(VU), float(THETA), L=float(L), n_cells=n, far=kind,
                   inflow=step_inflow(schedule))
    rate = float(V * R0 / L)
    states, outflow, sig = {}, {}, {}
    for t in sorted(set(snaps) | set(samples)):
        g.run_until(float(t))
        if t in snaps:
            states[t] = (g.r.copy(), g.h.copy())
            outflow[t] = g.outflow()
        if t in samples:
            sig[t] = (float(g.h[-1]) - rate * float(t), float(g.dx * g.r.sum()), float(g.h.mean()))
    return GridRun(g.dx, g.x.copy(), states, outflow, sig)


def l1(values, f, grid):
    """L1 distance over [-L, 0] between grid cell values and the exact function f at the centres."""
    return float(np.sum(np.abs(values - f(grid.x))) * grid.dx)


def profile_errors(kind, L, res, snaps, times, schedule=POUR, samples=()):
    """L1 errors of h and of r, summed over ``times`` (among ``snaps``), at each resolution."""
    run = engine_run(kind, L, schedule, snaps, samples)
    eh, er = [], []
    for n in res:
        g = grid_run(kind, L, n, schedule, snaps, samples)
        eh.append(sum(l1(g.states[t][1], run.snaps[t]["h"], g) for t in times))
        er.append(sum(l1(g.states[t][0], run.snaps[t]["r"], g) for t in times))
    return eh, er


def first_event(run, kind):
    found = [e for e in run.events if e[0] == kind]
    assert found, f"no {kind} event; events: {[e[0] for e in run.events]}"
    return found[0]


def window(t0, period, periods, per_period):
    """Sample times t0 + j period / per_period over ``periods`` periods (exact)."""
    return tuple(t0 + period * j / per_period for j in range(periods * per_period + 1))


def amplitudes(values, periods, per_period):
    """max - min of a sampled signal in each period."""
    return [max(values[k * per_period:(k + 1) * per_period + 1]) - min(values[k * per_period:(k + 1) * per_period + 1])
            for k in range(periods)]


# -- 1. the open edge: L = 10 -----------------------------------------------------------------

L_EDGE = 10
M3 = 3 * V + 4 * VU                                    # V_m of docs/model.md §4, m = 3
# docs/model.md §4: for t_5 < t < t_7 the front is at -6 (v+v_u)^2 r0 / (v_u V_3 theta_f) - v v_u t / V_3
T_EDGE = (L_EDGE - 6 * (V + VU) ** 2 * R0 / (VU * M3 * THETA)) * M3 / (V * VU)
T_STEADY = T_EDGE + L_EDGE / VU + L_EDGE / V           # docs/model.md §3.5
EDGE_SNAPS = tuple(F(t) for t in (50, 90, 98, 104, 120, 140, 150)) + (T_STEADY, T_STEADY + 2)


def test_open_edge_profiles_converge():
    """Before and after the front falls off an open edge, the grid's h and r converge to the engine's."""
    run = engine_run("open_edge", L_EDGE, POUR, EDGE_SNAPS)
    ev = first_event(run, "front_at_edge")
    assert ev[1:3] == (T_EDGE, -L_EDGE), f"front reached the edge at {ev[1:3]}, docs/model.md §4 gives {T_EDGE}"
    # before t_edge the edge is not felt: the profiles are those of the infinite floor, exactly
    free = tfe.Simulation(PAPER, r0=R0)
    for t in (F(50), F(90)):
        free.run_until(t)
        xs = [F(-L_EDGE * j, 40) for j in range(41)]
        assert [run.snaps[t]["h"](x) for x in xs] == [free.h(x) for x in xs], f"t = {t}: h differs from the free pile"
        assert [run.snaps[t]["r"](x) for x in xs] == [free.r(x) for x in xs], f"t = {t}: r differs from the free pile"
    times = tuple(F(t) for t in (50, 90, 98, 104, 120))
    assert times[1] < T_EDGE < times[2]
    eh, er = profile_errors("open_edge", L_EDGE, EDGE_RES, EDGE_SNAPS, times)
    print(f"\nopen edge L1 h {eh}, r {er}")
    assert_converges(eh, 0.065, "open edge: L1 of h summed over t = 50, 90, 98, 104, 120")
    assert_converges(er, 0.17, "open edge: L1 of r summed over t = 50, 90, 98, 104, 120")


def test_open_edge_outflow_converges():
    """The grid's cumulative outflow over the edge converges to the engine's exact sim.outflow()."""
    run = engine_run("open_edge", L_EDGE, POUR, EDGE_SNAPS)
    for t, s in run.snaps.items():
        assert s["mass"] + s["outflow"] == s["inflow_mass"], f"t = {t}: mass + outflow != inflow"
        if t < T_EDGE:
            assert s["outflow"] == 0 and s["rate"] == 0, f"t = {t}: grains spill before the front arrives"
    times = tuple(F(t) for t in (98, 104, 120, 140))
    errs = []
    for n in EDGE_RES:
        g = grid_run("open_edge", L_EDGE, n, POUR, EDGE_SNAPS)
        errs.append(sum(abs(g.outflow[t] - float(run.snaps[t]["outflow"])) for t in times))
    print(f"\nopen edge outflow errors {errs}; engine outflow {[float(run.snaps[t]['outflow']) for t in times]}")
    assert_converges(errs, 0.025, "open edge: |outflow error| summed over t = 98, 104, 120, 140")


def test_open_edge_steady_state():
    """At t_edge + L/v_u + L/v the pile is steady, h = theta_f (x + L), r = r0, spilling v r0; the grid converges to it."""
    run = engine_run("open_edge", L_EDGE, POUR, EDGE_SNAPS)
    ev = first_event(run, "steady_state")
    assert ev[1] == T_STEADY, f"steady state at {ev[1]}, docs/model.md §3.5 gives {T_STEADY}"
    xs = [F(-L_EDGE * j, 50) for j in range(51)]
    for t in (T_STEADY, T_STEADY + 2, F(150)):
        s = run.snaps[t]
        assert [s["h"](x) for x in xs] == [THETA * (x + L_EDGE) for x in xs], f"t = {t}: h is not theta_f (x + L)"
        assert [s["r"](x) for x in xs] == [R0] * len(xs), f"t = {t}: r is not r0"
        assert s["rate"] == V * R0
    assert run.snaps[F(150)]["outflow"] - run.snaps[T_STEADY]["outflow"] == V * R0 * (150 - T_STEADY)
    steady_h, steady_r = (lambda x: THETA_F * (x + L_EDGE)), (lambda x: np.ones_like(x))
    eh, er, late = [], [], []
    for n in EDGE_RES:
        g = grid_run("open_edge", L_EDGE, n, POUR, EDGE_SNAPS)
        eh.append(sum(l1(g.states[t][1], steady_h, g) for t in (T_STEADY, T_STEADY + 2)))
        er.append(sum(l1(g.states[t][0], steady_r, g) for t in (T_STEADY, T_STEADY + 2)))
        r, h = g.states[F(150)]
        late.append(max(np.abs(h - steady_h(g.x)).max(), np.abs(r - 1).max()))
    print(f"\nsteady state: grid L1 h {eh}, r {er} at t_ss, t_ss + 2; max error at t = 150 {late}")
    assert max(eh) <= 1e-9, f"h should be steady from t_edge + L/v_u on in the grid too: {eh}"
    assert_converges(er, 0.001, "open edge: L1 of r - r0 summed over t_ss, t_ss + 2")
    assert max(late) <= 1e-9, f"the grid is not steady at t = 150: {late}"


# -- 2, 3. the closed wall: L = 2 (regime-A arrival) and L = 5 (regime-B arrival) --------------

def cell_period(L):
    return F(L) / V + F(L) / VU


CELL2_SNAPS = tuple(F(t) for t in (5, 7, 8, 10, 15, 20, 30))
CELL5_SNAPS = tuple(F(t) for t in (20, F(55, 2), 30, 33, 40, 50, 70))
# the oscillation is sampled from the front's arrival at the wall (L/v for L = 2; docs/model.md §4 with
# m = 1 for L = 5), over PERIODS[L] periods, PER_PERIOD samples each
T_ARR = {2: F(2) / V, 5: (5 - (V + VU) ** 2 * R0 / (VU * (V + 2 * VU) * THETA)) * (V + 2 * VU) / (V * VU)}
PERIODS = {2: 5, 5: 4}
PER_PERIOD = 120
SAMPLES = {L: window(T_ARR[L], cell_period(L), PERIODS[L], PER_PERIOD) for L in (2, 5)}
CELL = {2: (CELL2_SNAPS, CELL2_RES), 5: (CELL5_SNAPS, CELL5_RES)}


def cell_engine(L):
    return engine_run("closed_wall", L, POUR, CELL[L][0], SAMPLES[L])


def cell_grids(L):
    return [grid_run("closed_wall", L, n, POUR, CELL[L][0], SAMPLES[L]) for n in CELL[L][1]]


def test_closed_wall_regime_A_step():
    """A regime-A front hitting a closed wall at L/v reflects as a step of height (1 + v/v_u) r- moving at v_u; the grid converges to it."""
    L = 2
    run = cell_engine(L)
    ev = first_event(run, "front_at_closed_wall")
    assert ev[1:] == (F(L) / V, -L, "A"), f"arrival {ev}, expected t = L/v in regime A"
    assert run.sim.cell_period == cell_period(L)
    r_minus = R0 - K * THETA * L                     # docs/model.md §4: r = r0 + k theta_f x behind the front
    height = (1 + V / VU) * r_minus
    drops = []
    for t in (F(7), F(8)):
        h, r = run.snaps[t]["h"], run.snaps[t]["r"]
        xs = -L + VU * (t - F(L) / V)
        assert h.jumps == (xs,), f"t = {t}: h jumps at {h.jumps}, expected one step at {xs}"
        assert h.left(xs) - h.right(xs) == height, f"t = {t}: step {h.left(xs) - h.right(xs)}, expected {height}"
        assert r.right(xs) - r.left(xs) == r_minus, f"t = {t}: r jumps by {r.right(xs) - r.left(xs)}, expected {r_minus}"
        assert run.snaps[t]["r"](F(-L)) == 0
        drops.append((t, xs))
    # the grid smears the step: compare the drop of h across [xs - w, xs + w]
    w = 0.25
    step_err = []
    for g in cell_grids(L):
        err = 0.0
        for t, xs in drops:
            h_grid = np.interp([float(xs) - w, float(xs) + w], g.x, g.states[t][1])
            h_eng = run.snaps[t]["h"](np.array([float(xs) - w, float(xs) + w]))
            err += abs((h_grid[0] - h_grid[1]) - (h_eng[0] - h_eng[1]))
        step_err.append(err)
    eh, er = profile_errors("closed_wall", L, CELL2_RES, CELL2_SNAPS, CELL2_SNAPS, samples=SAMPLES[L])
    print(f"\ncell L=2: step drop errors {step_err}; L1 h {eh}, r {er}")
    assert_converges(step_err, 0.1, "closed wall L = 2: error of the step's drop over +-0.25, summed over t = 7, 8")
    assert_converges(eh, 0.25, "closed wall L = 2: L1 of h summed over t = 5 .. 30")
    assert_converges(er, 0.25, "closed wall L = 2: L1 of r summed over t = 5 .. 30")


def test_closed_wall_regime_B_arrival():
    """A regime-B front reaches a closed wall with r -> 0, reflects no step (h stays continuous); the grid converges to it."""
    L = 5
    run = cell_engine(L)
    ev = first_event(run, "front_at_closed_wall")
    assert ev[1:] == (T_ARR[L], -L, "B"), f"arrival {ev}, expected t = {T_ARR[L]} (docs/model.md §4, m = 1) in regime B"
    assert run.sim.cell_period == cell_period(L)
    for t, s in run.snaps.items():
        assert s["h"].jumps == () and s["r"].jumps == (), f"t = {t}: jumps in h {s['h'].jumps} or r {s['r'].jumps}"
        if t > T_ARR[L]:
            assert s["r"](F(-L)) == 0 and s["zones"] == ((-L, 0),), f"t = {t}: zones {s['zones']}"
    eh, er = profile_errors("closed_wall", L, CELL5_RES, CELL5_SNAPS, CELL5_SNAPS, samples=SAMPLES[L])
    print(f"\ncell L=5: L1 h {eh}, r {er}")
    assert_converges(eh, 0.37, "closed wall L = 5: L1 of h summed over t = 20 .. 70")
    assert_converges(er, 0.35, "closed wall L = 5: L1 of r summed over t = 20 .. 70")


@pytest.mark.parametrize("L", [2, 5])
def test_closed_wall_rise_rate(L):
    """In a closed cell h rises on average at v r0 / L: exactly over each period in the engine, in the limit on the grid."""
    run, P, k = cell_engine(L), cell_period(L), PERIODS[L]
    t1, t2 = SAMPLES[L][0], SAMPLES[L][-1]
    assert t2 - t1 == k * P
    h1, h2 = cell_engine_profile(L, t1), cell_engine_profile(L, t2)
    xs = [F(-L * j, 40) for j in range(41)]
    assert {h2(x) - h1(x) for x in xs} == {V * R0 / L * (t2 - t1)}, "h did not rise by v r0 P / L per period"
    errs = []
    for g in cell_grids(L):
        rate = (g.signal[t2][2] - g.signal[t1][2]) / float(t2 - t1)
        errs.append(abs(rate / float(V * R0 / L) - 1))
    print(f"\ncell L={L}: relative error of the grid's mean rise rate {errs}")
    assert_converges(errs, {2: 0.002, 5: 1e-4}[L], f"closed wall L = {L}: relative error of the mean rise rate")


@functools.lru_cache(maxsize=None)
def cell_engine_profile(L, t):
    sim = tfe.Simulation(PAPER, r0=R0, far=tfe.ClosedWall(at=-L))
    sim.run_until(t)
    return sim.profiles()[1]


# -- 4. the oscillation of a closed cell: exact in the engine, damped by the grid ----------------

@pytest.mark.parametrize("L", [2, 5])
def test_closed_cell_oscillation_exact_and_grid_damped(L):
    """Once one zone spans a closed cell the solution is periodic with P = L/v + L/v_u; the grid damps it, less at finer dx."""
    run, P, k = cell_engine(L), cell_period(L), PERIODS[L]
    ts = SAMPLES[L]
    exact = [run.signal[t] for t in ts]
    for j in range(len(ts) - PER_PERIOD):
        assert exact[j] == exact[j + PER_PERIOD], f"t = {ts[j]}: not periodic: {exact[j]} != {exact[j + PER_PERIOD]}"
    for which, name in ((0, "h(0, t) - v r0 t / L"), (1, "rolling mass")):
        a_eng = amplitudes([e[which] for e in exact], k, PER_PERIOD)
        assert len(set(a_eng)) == 1 and a_eng[0] > 0, f"{name}: engine amplitudes {a_eng}"
        decay, worst = [], []
        for g in cell_grids(L):
            a = amplitudes([g.signal[t][which] for t in ts], k, PER_PERIOD)
            assert all(b < a0 for a0, b in zip(a, a[1:])), f"{name}, dx = {g.dx}: grid amplitudes do not decay: {a}"
            decay.append(1 - a[-1] / a[0])
            worst.append(max(abs(ak - float(a_eng[0])) for ak in a))
        print(f"\ncell L={L}, {name}: engine amplitude {float(a_eng[0]):.5g}; grid decay over {k - 1} periods {decay};"
              f" largest amplitude error {worst}")
        assert decay[-1] > 0.02, f"{name}: the finest grid should still damp visibly: {decay}"
        assert_converges(decay, 0.2, f"closed wall L = {L}, {name}: grid damping over {k - 1} periods")
        assert_converges(worst, 0.45 * float(a_eng[0]), f"closed wall L = {L}, {name}: largest error of a period's amplitude")


# -- 5. the pouring stops on an open table: the tail runs off the edge, the pile freezes --------

T_STOP = F(100)                                        # after the front reached the edge (T_EDGE)
STOP = ((0, 1), (T_STOP, 1), (T_STOP, 0))
STOP_SNAPS = tuple(F(t) for t in (105, 115, 125, 140, 170))


def test_open_edge_stop_freezes():
    """After the pouring stops on an open table the regime-A tail runs off the edge at t_s + L/v and the pile freezes; the grid converges to the frozen pile and the outflow."""
    assert T_EDGE < T_STOP < T_EDGE + L_EDGE / VU
    run = engine_run("open_edge", L_EDGE, STOP, STOP_SNAPS)
    assert first_event(run, "pouring_stopped")[1:3] == (T_STOP, 0)
    ev = first_event(run, "zone_frozen")
    assert ev[1:3] == (T_STOP + L_EDGE / V, -L_EDGE), f"froze at {ev[1:3]}, expected t_s + L/v at the edge"
    s140, s170 = run.snaps[F(140)], run.snaps[F(170)]
    for s in (s140, s170):
        assert s["zones"] == () and s["r"].min() == 0 == s["r"].max() and s["rate"] == 0
        assert s["mass"] + s["outflow"] == s["inflow_mass"] == V * R0 * T_STOP
    assert s140["h"] == s170["h"] and s140["outflow"] == s170["outflow"], "the frozen pile moved"
    moving = tuple(F(t) for t in (105, 115, 125))
    eh, er = profile_errors("open_edge", L_EDGE, EDGE_RES, STOP_SNAPS, moving, schedule=STOP)
    frozen, out, r_left = [], [], []
    for n in EDGE_RES:
        g = grid_run("open_edge", L_EDGE, n, STOP, STOP_SNAPS)
        r, h = g.states[F(170)]
        frozen.append(l1(h, s170["h"], g))
        out.append(abs(g.outflow[F(170)] - float(s170["outflow"])))
        r_left.append(float(r.max()))
    print(f"\nstop on an open edge: moving L1 h {eh}, r {er}; frozen h {frozen}; total outflow error {out}"
          f" (engine {float(s170['outflow'])}); grid r max at t = 170 {r_left}")
    assert max(r_left) <= 1e-9, f"the grid still rolls at t = 170: {r_left}"
    assert_converges(eh, 0.03, "stop on an open edge: L1 of h summed over t = 105, 115, 125")
    assert_converges(er, 0.3, "stop on an open edge: L1 of r summed over t = 105, 115, 125")
    assert_converges(frozen, 0.01, "stop on an open edge: L1 of the frozen h at t = 170")
    assert_converges(out, 0.01, "stop on an open edge: error of the total outflow at t = 170")
