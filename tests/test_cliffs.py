"""Grains stopped by a rise of the static ground (docs/model.md §3.2, §3.3), exact and against the grid.

Four laws, each checked exactly in rationals on the engine and against the independent grid
solver (tests/grid_solver.py, which knows no boundary law: the cliff is only an initial h with a
jump), with convergence over three resolutions and a negative control:

- **the foot of a cliff.** A front that reaches a cliff whose top stands above the grains is
  stopped there as at a closed wall; the deposit rises at the foot until it reaches the top, and
  a front then goes on over the ground beyond;
- **a jump that overtops a cliff.** A regime-A front whose jump r- would, stopped, stand higher
  than the cliff goes on over it at once with r- less k H, and leaves a step of h of the cliff's
  height H behind, climbing at v_u;
- **a step of h that reaches a tail.** The step stops there: the tail's jump r- loses the step's
  jump of r, and the ground it lays keeps the step as a cliff. A closed cell whose pouring stops
  freezes completely against its wall, with that cliff in its deposit;
- **a step of h that climbs with a zone's lower edge.** When r reaches 0 just below a step while
  R_x < k theta_f there, the part above carries the step up at v_u, laying the ground R/k.

All with the paper's parameters v = 3/10, v_u = 1, theta_f = 1/2 and r0 = 1.
"""

import functools
from fractions import Fraction as F

import numpy as np
import pytest

import thickflow_events as tfe
from thickflow_events import boundaries, laws

from grid_solver import GridSolver
from helpers import PAPER, assert_converges

V, VU, THETA = PAPER.v, PAPER.v_u, PAPER.theta_f
K = VU / (V + VU)
RES = (400, 800, 1600)

#: a cliff of height 1/2 at x = -3 that the front reaches in regime B
TALL = [(-10, F(1, 2)), (-3, F(1, 2)), (-3, 0), (0, 0)]
#: a cliff of height 1/5 at x = -1 that the front's jump overtops
LOW = [(-10, F(1, 5)), (-1, F(1, 5)), (-1, 0), (0, 0)]
#: a closed cell of length 2 whose pouring stops at t = 9
CELL_STOP = [(0, 1), (9, 1), (9, 0)]
#: the same cell poured at r0 = 2, ramped down to 0 from t = 2 to 5
CELL_RAMP = [(0, 2), (2, 2), (5, 0)]
#: the same cell, r0 ramped down from 1 to 0 over [0, 10]
CELL_FALL = [(0, 1), (10, 0)]

SCENARIOS = {
    "tall": dict(pile=TALL, r0=1, L=10, far="floor", times=(F(11), F(14), F(16), F(20), F(30))),
    "low": dict(pile=LOW, r0=1, L=10, far="floor", times=(F(3), F(4), F(8), F(16), F(25))),
    "cell": dict(inflow=CELL_STOP, L=2, far="closed_wall", times=(F(12), F(31, 2), F(20))),
    "climb": dict(inflow=CELL_RAMP, L=2, far="closed_wall", times=(F(7), F(37, 5), F(38, 5), F(8), F(12))),
    "wall": dict(inflow=CELL_FALL, L=2, far="closed_wall", times=(F(6), F(15, 2), F(17, 2), F(19, 2), F(12), F(20))),
}


def r0_of(schedule):
    """r0(t) of a piecewise-linear schedule [(t0, q0), (t1, q1), ...] (a repeated t is a jump)."""
    pts = [(float(t), float(q)) for t, q in schedule]

    def r0(t):
        q = pts[0][1]
        for (ta, qa), (tb, qb) in zip(pts, pts[1:]):
            if ta <= t < tb:
                return qa + (qb - qa) * (t - ta) / (tb - ta)
            if t >= tb:
                q = qb
        return q
    return r0


def _kwargs(name):
    s = SCENARIOS[name]
    kw = {key: s[key] for key in ("pile", "r0", "inflow") if key in s}
    if s["far"] == "closed_wall":
        kw["far"] = tfe.ClosedWall(at=-s["L"])
    return kw


def engine(name, check=False):
    """The engine through the scenario's times: the events and the profiles at each time."""
    sim = tfe.Simulation(PAPER, check=check, **_kwargs(name))
    events, snaps = [], {}
    for t in SCENARIOS[name]["times"]:
        while sim.next_event_time() is not None and sim.next_event_time() <= t:
            events.append(sim.step())
        sim.run_until(t)
        snaps[t] = sim.profiles()
    return sim, events, snaps


@functools.lru_cache(maxsize=None)
def grid(name, n):
    s = SCENARIOS[name]
    if "pile" in s:
        pile = tfe.Simulation(PAPER, r0=1, pile=s["pile"]).initial_pile
        h0 = lambda x: np.array([float(pile(F(float(c)))) for c in x])   # noqa: E731  (cell centres)
    else:
        h0 = None
    if "inflow" in s:
        inflow = r0_of(s["inflow"])
    else:
        inflow = float(s["r0"])
    g = GridSolver(float(V), float(VU), float(THETA), L=float(s["L"]), n_cells=n, far=s["far"],
                   h0=h0, inflow=inflow)
    out = {}
    for t in s["times"]:
        g.run_until(float(t))
        out[t] = (g.x.copy(), g.dx, g.r.copy(), g.h.copy())
    return out


def grid_errors(name, snaps):
    """L1 distances of the grid's h and r from the engine's, summed over the times, per resolution."""
    eh, er = [], []
    for n in RES:
        g = grid(name, n)
        eh.append(sum(float(np.sum(np.abs(h - snaps[t][1](x))) * dx) for t, (x, dx, r, h) in g.items()))
        er.append(sum(float(np.sum(np.abs(r - snaps[t][0](x))) * dx) for t, (x, dx, r, h) in g.items()))
    return eh, er


#: the finest L1 errors of h and r (summed over the times) allowed at dx = L/1600
TOL = {"tall": (0.3, 0.3), "low": (0.3, 0.35), "cell": (0.16, 0.04), "climb": (0.5, 0.22), "wall": (0.15, 0.12)}
#: each halving of dx must cut the error to this share or less: the scheme's dx^(1/2) near jumps
#: gives 0.72-0.78 here, while a wrong law's error, which tends to the distance between the two
#: solutions, falls more slowly (0.85 for a foot that holds too long) or not at all
FALL_HERE = 0.82


def assert_agrees_with_the_grid(name, what, when):
    """The grid's L1 errors of h and of r from the engine, summed over the scenario's times, fall
    by FALL_HERE at each halving of dx and end below the scenario's tolerances."""
    _, _, snaps = engine(name)
    eh, er = grid_errors(name, snaps)
    print(f"\n{what}: L1 h {eh}, r {er}")
    assert_converges(eh, TOL[name][0], f"{what}: L1 of h summed over {when}", fall=FALL_HERE)
    assert_converges(er, TOL[name][1], f"{what}: L1 of r summed over {when}", fall=FALL_HERE)


# --- the foot of a cliff -------------------------------------------------------------------------

def test_a_front_stops_at_the_foot_of_a_cliff_until_the_deposit_reaches_its_top():
    """The regime-B front reaches x = -3 at 176/15; r = 0 and h = R/k are held there as at a closed
    wall while h rises at v_u (theta_f - h_x) to the top 1/2, and then a front goes on over the
    upper ground; the mass balance is exact and every invariant holds after every event."""
    sim, events, snaps = engine("tall", check=True)
    kinds = [(e.kind.value, e.time, e.x) for e in events]
    assert ("front_at_cliff", F(176, 15), -3) in kinds
    filled = [e for e in events if e.kind.value == "cliff_filled"]
    assert len(filled) == 1 and filled[0].x == -3
    r, h = snaps[F(14)]
    assert r(F(-3)) == 0 and h.left(F(-3)) == F(1, 2) and 0 < h.right(F(-3)) < F(1, 2)
    assert sim.front is None or sim.front < -3
    r, h = snaps[F(16)]
    assert h.left(F(-3)) == F(1, 2) and h.right(F(-3)) < F(1, 2), "not yet full at t = 16"
    r, h = snaps[F(20)]
    assert h.left(F(-3)) == h.right(F(-3)) > F(1, 2) and r(F(-3)) > 0 and sim.front < -3, (
        "the cliff is buried under the zone that went on over it")
    assert sim.mass() == sim.initial_mass + sim.inflow_mass()


def test_the_foot_of_a_cliff_agrees_with_the_grid():
    """Before, at and after the foot fills, the grid (which only sees an h with a jump) converges to
    the engine."""
    assert_agrees_with_the_grid("tall", "cliff foot", "t = 11 .. 30")


# --- a jump that overtops a cliff ----------------------------------------------------------------

def test_a_jump_that_overtops_a_cliff_goes_on_and_leaves_a_step_of_its_height():
    """The regime-A front reaches x = -1 at 10/3 with r- = 1 - v k theta_f 10/3; it goes on at once
    with r- less k/5, and a step of h of height 1/5 climbs from -1 at v_u, carrying a jump k/5 of r."""
    sim, events, snaps = engine("low", check=True)
    t0 = F(10, 3)
    assert (events[0].kind.value, events[0].time, events[0].x) == ("front_at_cliff", t0, -1)
    r, h = snaps[F(4)]
    xs = -1 + VU * (F(4) - t0)
    assert h.left(xs) - h.right(xs) == F(1, 5), "the step of h, higher on its downhill side"
    assert r.right(xs) - r.left(xs) == K / 5, "the jump of r the step carries"
    front = -1 - V * (F(4) - t0)
    r_minus = 1 - V * K * THETA * t0 - K / 5 - V * K * (THETA - 0) * (F(4) - t0)
    assert r.right(front) == r_minus and r.left(front) == 0 and h(front) == F(1, 5)
    assert sim.mass() == sim.initial_mass + sim.inflow_mass()


def test_an_overtopped_cliff_agrees_with_the_grid():
    assert_agrees_with_the_grid("low", "overtopped cliff", "t = 3 .. 25")


# --- a step of h that reaches a tail ---------------------------------------------------------------

def test_a_closed_cell_whose_pouring_stops_freezes_against_its_wall_keeping_the_step():
    """The step reflected at t = 46/3 meets the regime-A tail (at -v from the wall since t = 9) at
    601/39, x = -25/13; the tail goes on, reaches the wall at 47/3 and the cell freezes. The deposit
    keeps the step, of height (1 + v/v_u) (r0 - k theta_f L) = 3/10, at x = -25/13."""
    sim, events, snaps = engine("cell", check=True)
    seen = [(e.kind.value, e.time, e.x) for e in events]
    assert ("uphill_at_tail", F(601, 39), F(-25, 13)) in seen
    assert seen[-1] == ("zone_frozen", F(47, 3), -2)
    assert sim.zones() == [] and sim.next_event_time() is None
    r, h = snaps[F(20)]
    assert r.max() == 0
    assert h.jumps == (F(-25, 13),)
    assert h.left(F(-25, 13)) - h.right(F(-25, 13)) == (1 + V / VU) * (1 - K * THETA * 2) == F(3, 10)
    assert sim.mass() == sim.initial_mass + sim.inflow_mass() == 9 * V


def test_a_step_reaching_a_tail_agrees_with_the_grid():
    assert_agrees_with_the_grid("cell", "step meets a tail", "t = 12, 15.5, 20")


# --- a step of h that climbs with a zone's lower edge -------------------------------------------

def test_a_step_climbs_with_the_edge_of_the_part_above_a_detachment_and_the_cell_freezes():
    """In the cell poured at r0 = 2 and ramped down to 0 from t = 2 to 5, r reaches 0 just below
    the reflected step at 6328/879 while R_x < k theta_f there. The part above carries the step up
    the pile: its lower edge rides the uphill family at exactly v_u, r jumps from r- > 0 to 0 and h
    up by r-/k across it, and it lays ground no steeper than theta_f; its tail meets it at
    6760/879 and the cell freezes, holding every grain poured."""
    sim, events, snaps = engine("climb", check=True)
    kinds = [(e.kind.value, e.time) for e in events]
    assert kinds[3] == ("detachment", F(6328, 879))
    det = events[3]
    r, h = snaps[F(37, 5)]
    x = det.x + VU * (F(37, 5) - det.time)                 # the climbing edge, at v_u
    r_minus = r.right(x)
    assert r.left(x) == 0 < r_minus and h.left(x) - h.right(x) == r_minus / K
    assert kinds[4] == ("zone_frozen", F(6760, 879)) and events[4].x == det.x + VU * (events[4].time - det.time)
    assert kinds[-1][0] == "zone_frozen" and sim.zones() == [] and sim.next_event_time() is None
    r, h = snaps[F(12)]
    laid = [(xa, ya, xb, yb) for (xa, _, ya), (xb, yb, _) in zip(h.points, h.points[1:])
            if det.x <= xa and xb <= events[4].x]
    assert laid and all((yb - ya) / (xb - xa) <= THETA for xa, ya, xb, yb in laid)
    assert sim.mass() == sim.initial_mass + sim.inflow_mass() == V * (2 * 2 + 3)


def test_a_step_climbing_with_an_edge_agrees_with_the_grid():
    assert_agrees_with_the_grid("climb", "climbing step", "t = 7 .. 12")


def test_a_jump_that_a_closed_wall_cannot_hold_leaves_it_with_a_climbing_step_and_the_pour_restarts():
    """r0 = 1 - t/10 in the cell: the regime-A front reaches the wall at 20/3 while R_x < k theta_f,
    so the wall cannot hold r = 0: the zone leaves it at once carrying the reflected step, its lower
    edge climbing at v_u on the ground R/k; at 26/3 that edge reaches the inflow wall, where the
    pouring (r0 = 2/15) starts a new zone on that ground; it stops at t = 10 and the cell freezes."""
    sim, events, snaps = engine("wall", check=True)
    seen = [(e.kind.value, e.time, e.x) for e in events]
    assert seen[:3] == [("front_at_closed_wall", F(20, 3), -2), ("zone_frozen", F(26, 3), 0),
                        ("pouring_stopped", F(10), 0)]
    r, h = snaps[F(15, 2)]
    x = -2 + VU * (F(15, 2) - F(20, 3))
    assert r.left(x) == 0 < r.right(x) and h.left(x) - h.right(x) == r.right(x) / K
    r, h = snaps[F(17, 2)]
    assert r(F(-1, 100)) > 0 and r(F(-1)) == 0, "only a thin zone is left near the inflow wall"
    r, h = snaps[F(20)]
    assert sim.zones() == [] and r.max() == 0 and seen[-1][0] == "zone_frozen"
    assert sim.mass() == sim.initial_mass + sim.inflow_mass() == V * 5


def test_a_closed_wall_left_with_a_climbing_step_agrees_with_the_grid():
    assert_agrees_with_the_grid("wall", "closed wall left climbing", "t = 6 .. 20")


# --- negative controls: a wrong variant of each law fails its comparison ---------------------------

def _ground_at_repose(model, excess):
    return model.theta_f

def _slow_rise(model, deficit):
    return model.v_u * deficit / 2


def _never_overtops(state, z, x, t, top):
    return False


def _ignore_step(self, state, t, x):
    return None


@pytest.mark.parametrize("name, target, wrong", [
    ("tall", (laws, "height_rate"), _slow_rise),                      # the foot holds too long
    ("low", (boundaries, "_overtops"), _never_overtops),              # a jump stopped in full
    ("cell", (boundaries.Tail, "_meet_step"), _ignore_step),           # the step smoothed away
    ("climb", (laws, "climbing_step_trail_slope"), _ground_at_repose),  # ground laid at theta_f
    ("wall", (laws, "climbing_step_trail_slope"), _ground_at_repose),
])
def test_a_wrong_law_at_a_rise_of_the_ground_fails_the_comparison(monkeypatch, name, target, wrong):
    monkeypatch.setattr(*target, wrong)
    _, _, snaps = engine(name)
    eh, er = grid_errors(name, snaps)
    print(f"\nwrong law, {name}: L1 h {eh}, r {er}")
    tol_h, tol_r = TOL[name]
    with pytest.raises(AssertionError):
        assert_converges(eh, tol_h, "wrong law: L1 of h", fall=FALL_HERE)
        assert_converges(er, tol_r, "wrong law: L1 of r", fall=FALL_HERE)


@pytest.mark.parametrize("kwargs, until", [
    # the inflow changes at t = 5, the instant the regime-A front reaches the cliff at -3/2
    (dict(inflow=[(0, 1), (5, 1), (6, 2)], pile=[(-4, F(3, 10)), (F(-3, 2), F(3, 10)), (F(-3, 2), 0), (0, 0)]), 8),
    # a detachment in a closed cell at the instant a front reaches a cliff
    (dict(inflow=[(0, 2), (3, 1)], pile=[(-4, F(1, 10)), (-F(7, 2), F(1, 10)), (-F(7, 2), 0), (0, 0)],
          far=tfe.ClosedWall(at=-4)), 20),
])
def test_a_front_that_reaches_a_cliff_as_another_event_fires_still_stops_there(kwargs, until):
    """A front re-certified at the instant it stands at a cliff's foot (the same slope on both sides
    of the cliff) still reads the cliff: it stops there; it never rolls into the pile, which would
    lose grains."""
    sim = tfe.Simulation(PAPER, check=True, **kwargs)
    events = []
    while sim.next_event_time() is not None and sim.next_event_time() <= until:
        events.append(sim.step())
    sim.run_until(until)
    assert any(e.kind.value == "front_at_cliff" for e in events)
    assert sim.mass() == sim.initial_mass + sim.inflow_mass()
    r, h = sim.profiles()
    assert (h - sim.initial_pile).min() >= 0


def test_a_cliff_foot_fills_to_its_top_and_no_further():
    """Fuzz seed 900006736 (a cliff of height 14/5 at x = -6/5, v = v_u = 3/2, theta_f = 2, a
    schedule of 27 pieces). The deposit at the foot reaches the top at t = 8/5, the instant an
    uphill break reaches the wall; that event re-certified the foot, which read it as full and
    dropped its ``cliff_filled``. The deposit then rose past the top, and the mass balance broke
    at event 32. Now the foot fills at that instant, and every invariant holds, exactly."""
    import fuzzgen
    scen = fuzzgen.scenario(900006736, tfe)
    sim = tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"])
    kinds = []
    for _ in range(60):
        ev = sim.step()
        kinds.append((ev.kind, ev.time))
        tfe.check_invariants(sim)
    assert (tfe.EventKind.CLIFF_FILLED, F(8, 5)) in kinds
    assert sim.mass() + sim.outflow() == sim.initial_mass + sim.inflow_mass()
