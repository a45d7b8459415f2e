"""Figure 6: the exact engine against the finite-volume grid solver of ``tests/grid_solver.py``.

Both solve the paper's problem to t_10 (the 10th event, at the wall: 5 periods). The grid is
compared with the closed form of h at t_10 in two norms, on the pile x in [x_f, 0]
(x_f = front(t_10), |x_f| = 13.52) and its surroundings (the grid's whole domain):

- max norm: max over cell centres of |h_grid - h_exact|;
- L1 per unit length: dx * sum |h_grid - h_exact| / |x_f| (the mean error over the pile).

The tolerance is absolute (h(0, t_10) = 6.5). The grid's n_cells is doubled from ``n0`` until
each norm is within tolerance, or until the cap on cells or on the time of the search.
"""

from __future__ import annotations

import os
import sys
import time
from fractions import Fraction

import numpy as np

from workloads import REPO, paper_problem

sys.path.insert(0, os.path.join(REPO, "tests"))
from grid_solver import GridSolver  # noqa: E402

TOL = 1e-2
N_EVENTS = 10


def exact_reference():
    """(t_10, x_f, h_exact) with h_exact a vectorised float function built from the closed forms."""
    _, sol = paper_problem("exact")
    t = sol.event_time(N_EVENTS)
    xf = sol.front(t)
    xs = sol.breakpoints(t)               # h is linear between these (and 0 left of x_f)
    hs = [sol.h(x, t) for x in xs]
    for a, b, ha, hb in zip(xs, xs[1:], hs, hs[1:]):     # check the linearity claim at midpoints
        assert sol.h((a + b) / 2, t) == (ha + hb) / 2
    fx, fh = np.array(xs, dtype=float), np.array(hs, dtype=float)
    return t, xf, (lambda x: np.interp(x, fx, fh, left=0.0))


def grid_errors(g, h_exact, pile_length):
    err = np.abs(g.h - h_exact(g.x))
    return float(err.max()), float(err.sum() * g.dx / pile_length)


def grid_search(n0=16, cap=16000, budget_s=120.0, tol=TOL):
    """Double n_cells from n0; return the rows (n, seconds, max err, L1/L err) and the first n passing each norm."""
    t, xf, h_exact = exact_reference()
    L = 1.25 * float(-xf)                 # the domain [-L, 0] holds the pile with room to spare
    rows, first = [], {"max": None, "L1/L": None}
    spent, n, last = 0.0, n0, None
    while n <= cap:
        if last is not None and spent + 4.5 * last > budget_s:   # cost ~ n^2: the next run is ~4x
            break
        g = GridSolver(0.3, 1.0, 0.5, L=L, n_cells=n, inflow=1.0)
        t0 = time.perf_counter()
        g.run_until(float(t))
        last = time.perf_counter() - t0
        spent += last
        e_max, e_l1 = grid_errors(g, h_exact, float(-xf))
        rows.append({"n_cells": n, "dx": g.dx, "seconds": last, "max": e_max, "L1/L": e_l1})
        for norm, e in (("max", e_max), ("L1/L", e_l1)):
            if first[norm] is None and e <= tol:
                first[norm] = rows[-1]
        if all(first.values()):
            break
        n *= 2
    return {"t": str(t), "front": str(xf), "L": L, "rows": rows, "first": first,
            "search_seconds": spent, "cap": cap, "budget_s": budget_s}


def engine_to_t10(repeats=5):
    """Best time to build the run, go to t_10 and evaluate the exact h at every break; and its error.

    The error is checked exactly: the engine's h equals the closed form at every break of both
    and at every midpoint between them, so (both being linear in between) everywhere.
    """
    best = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        sim, sol = paper_problem("exact")
        t = sol.event_time(N_EVENTS)
        sim.run_until(t)
        h = sim.profiles()[1]
        values = [sim.h(x) for x in h.breakpoints]
        dt = time.perf_counter() - t0
        best = dt if best is None else min(best, dt)
    xs = sorted({*h.breakpoints, *sol.breakpoints(t)} | {Fraction(0)})
    xs = [x for x in xs if x <= 0]
    probe = xs + [(a + b) / 2 for a, b in zip(xs, xs[1:])] + [xs[0] - 1]
    worst = max(abs(sim.h(x) - sol.h(x, t)) for x in probe)
    return {"seconds": best, "n_values": len(values), "max_err": worst, "n_probe": len(probe),
            "n_breaks": len(h.breakpoints)}


def engine_on_cells(n_cells, L):
    """Time to run to t_10 and evaluate the exact h (Fractions) at the centres of n_cells grid cells on [-L, 0]."""
    dx = Fraction(L).limit_denominator(10**6) / n_cells
    t0 = time.perf_counter()
    sim, sol = paper_problem("exact")
    sim.run_until(sol.event_time(N_EVENTS))
    xs = np.array([-(i + Fraction(1, 2)) * dx for i in range(n_cells)], dtype=object)
    values = sim.h(xs)
    dt = time.perf_counter() - t0
    assert all(isinstance(v, Fraction) for v in values[:10])
    return {"seconds": dt, "n_cells": n_cells}
