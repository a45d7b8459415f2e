"""The laws over metastable ground (docs/model.md §3.7) against the independent grid solver.

The plain grid cannot check them: the numerical precursor that smears a front ahead of itself
erodes a metastable slope at once, and its front runs at the grid speed dx / dt. With an erosion
threshold (erosion only where r > r_min) it converges toward the engine as dx -> 0 and
r_min -> 0; here r_min = 0.4 sqrt(dx), which falls more slowly than the precursor.
Each comparison runs at four resolutions and has a negative control: a wrong law, monkeypatched
in ``laws``, fails the same comparison.
"""

from fractions import Fraction as F

import numpy as np
import pytest

import thickflow_events as tfe
from thickflow_events import laws

from grid_solver import GridSolver
from helpers import PAPER, assert_converges

V, V_U, THETA = PAPER.v, PAPER.v_u, PAPER.theta_f
L = 8
RESOLUTIONS = (0.01, 0.005, 0.0025, 0.00125)


def threshold(dx):
    return 0.4 * dx ** 0.5


def errors(model, kw, t, grid_kw, resolutions=RESOLUTIONS, length=L):
    """L1 errors of r and h over [-length, 0] and the front's error, at time t, for each resolution."""
    sim = tfe.Simulation(model, **kw)
    sim.run_until(t)
    out = []
    for dx in resolutions:
        r_min = threshold(dx)
        g = GridSolver(float(V), float(V_U), float(THETA), L=length, n_cells=int(round(length / dx)),
                       r_min=r_min, **grid_kw)
        g.run_until(float(t))
        x, r, h = g.state()
        out.append(dict(r=float(np.sum(np.abs(r - np.asarray(sim.r(x), dtype=float))) * dx),
                        h=float(np.sum(np.abs(h - np.asarray(sim.h(x), dtype=float))) * dx),
                        front=abs(g.front(r_min) - float(sim.front)), sim=sim, grid=g))
    return out


def check(errs, tol_r, tol_h, tol_front, fall=0.9):
    assert_converges([e["r"] for e in errs], tol_r, "r", fall)
    assert_converges([e["h"] for e in errs], tol_h, "h", fall)
    assert_converges([e["front"] for e in errs], tol_front, "front", fall)


POUR = (tfe.ThickFlow(V, V_U, THETA, theta_max=F(4, 5)),
        dict(r0=1, pile=[(-L, 0), (0, F(7, 10) * L)]),
        dict(inflow=1.0, h0=lambda x: 0.7 * (x + L)))
TRIANGLE = (tfe.ThickFlow(V, V_U, THETA, theta_max=F(3, 2)),
            dict(pile=[(-20, 0), (0, 14)], rolling=[(-3, 0), (F(-5, 2), 1), (-2, 0)]),
            dict(inflow=0.0, h0=lambda x: 0.7 * (x + 20),
                 r_init=lambda x: np.maximum(0.0, 1.0 - np.abs(x + 2.5) / 0.5)))


def test_pour_on_a_metastable_slope_converges_as_dx_and_r_min_fall():
    """r0 = 1 on a slope of 7/10 (theta_f = 1/2) at t = 10: the regime-A front at -v t = -3 whose jump
    grows at v k (theta0 - theta_f), and the profiles behind it; the grid converges toward them."""
    errs = errors(*POUR[:2], 10, POUR[2])
    check(errs, tol_r=0.17, tol_h=0.12, tol_front=0.3)
    # with the threshold fixed at 1e-2, the front (r > r_min) approaches -3 as dx falls
    fronts = []
    for dx in (0.01, 0.005, 0.0025):
        g = GridSolver(0.3, 1.0, 0.5, L=L, n_cells=int(round(L / dx)), r_min=1e-2, **POUR[2])
        g.run_until(10.0)
        fronts.append(g.front(1e-2))
    assert -4.0 < fronts[0] < fronts[1] < fronts[2] < -3.3
    # without a threshold the precursor erodes the slope: the front runs far ahead
    g = GridSolver(0.3, 1.0, 0.5, L=L, n_cells=800, **POUR[2])
    g.run_until(10.0)
    assert g.front(1e-2) < -6


def test_triangle_pulse_on_a_metastable_slope_converges():
    """A layer thinning to 0 at both ends on a slope of 7/10: both edges are in regime A from t = 0,
    their jumps growing from 0; the grid converges toward the engine at t = 5."""
    errs = errors(*TRIANGLE[:2], 5, TRIANGLE[2])
    assert errs[0]["sim"].zones() == [(F(-9, 2), F(-7, 2))]        # both edges at -v
    check(errs, tol_r=0.06, tol_h=0.05, tol_front=0.15)


#: A layer thinning to 0 at its lower edge on a shelf at height 28/5 over a slope of 7/10 below
#: x = -4, fed at the wall by r0 = 2: its regime-B front reaches the slope at t = 260/81 and turns
#: to regime A there.
SHELF = (tfe.ThickFlow(V, V_U, THETA, theta_max=F(3, 2)),
         dict(pile=[(-12, 0), (-4, F(28, 5)), (0, F(28, 5))], rolling=[(F(-7, 2), 0), (-1, 2), (0, 2)], r0=2),
         dict(inflow=2.0, h0=lambda x: np.where(x < -4, 0.7 * (x + 12), 5.6),
              r_init=lambda x: np.where(x > -3.5, np.minimum(2.0, 2 * (x + 3.5) / 2.5), 0.0)))


def test_a_regime_B_front_turning_to_A_on_metastable_ground_converges():
    """The regime-B front of a layer reaches a metastable slope, turns to regime A at -v and erodes it;
    at t = 12 the grid converges toward the engine (more slowly for h, whose error falls by about
    0.9 a halving)."""
    sim = tfe.Simulation(SHELF[0], **SHELF[1])
    first = sim.step()
    assert first.kind is tfe.EventKind.FRONT_AT_STATIC_BREAK and first.x == -4 and first.time == F(260, 81)
    assert sim.regime == "A"
    errs = errors(*SHELF[:2], 12, SHELF[2], length=12)
    check(errs, tol_r=0.13, tol_h=0.125, tol_front=0.2, fall=0.93)


def test_pulse_on_a_flat_floor_deposit_agrees_with_the_grid():
    """A rectangular pulse with no inflow freezes; its deposit converges on the grid (no threshold:
    nothing is metastable), and both keep the mass of the pulse."""
    sim = tfe.Simulation(PAPER, rolling=[(-3, 1), (-2, 1)])
    sim.run_until(12)
    assert sim.zones() == [] and sim.mass() == 1
    errs = []
    for dx in RESOLUTIONS[:3]:
        g = GridSolver(0.3, 1.0, 0.5, L=L, n_cells=int(round(L / dx)), inflow=0.0,
                       r_init=lambda x: np.where((x > -3) & (x < -2), 1.0, 0.0))
        g.run_until(12.0)
        x, r, h = g.state()
        assert abs(g.mass() - 1) < 1e-9 and r.max() == 0
        errs.append(float(np.sum(np.abs(h - np.asarray(sim.h(x), dtype=float))) * dx))
    assert_converges(errs, 0.06, "deposit h")


def _critical_emission(real):
    """The wrong law: a front emits over metastable ground as if the ground were at repose."""
    def wrong(model, s, g_slope):
        return real(model, s, min(g_slope, model.theta_f))
    return wrong


@pytest.mark.parametrize("case,t,tols,length", [
    (POUR, 10, (0.17, 0.12, 0.3, 0.9), L),
    (TRIANGLE, 5, (0.06, 0.05, 0.15, 0.9), L),
    (SHELF, 12, (0.13, 0.125, 0.2, 0.93), 12),
], ids=["pour", "triangle", "shelf"])
def test_a_wrong_metastable_front_law_fails_the_comparison(monkeypatch, case, t, tols, length):
    """With the front's emission over metastable ground replaced by the one over a critical slope,
    the same comparison fails."""
    monkeypatch.setattr(laws, "front_emitted_deficit", _critical_emission(laws.front_emitted_deficit))
    errs = errors(*case[:2], t, case[2], resolutions=RESOLUTIONS[:3], length=length)
    with pytest.raises(AssertionError):
        check(errs, *tols)
