"""Tests of the independent finite-volume grid solver (tests/grid_solver.py) itself.

The grid solver validates the exact engine (docs/model.md §6), so it must first be shown to
conserve mass, keep r >= 0 and h >= h0, converge to the paper's solution (docs/model.md §4)
and reproduce the far-boundary behaviour of docs/model.md §3.5. Nothing here imports thickflow_events:
the closed forms are written out inline.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from grid_solver import FAR_BOUNDARIES, GridSolver

# The paper's parameters (its figures use v / v_u = 0.3).
V, V_U, THETA_F, R0 = 0.3, 1.0, 0.5, 1.0


# -- scenarios for the property tests ---------------------------------------------------

def _piecewise_linear(nodes_x, nodes_h):
    return lambda x: np.interp(x, nodes_x, nodes_h)


@st.composite
def scenarios(draw, far):
    """A random problem: parameters, a static h0 with slopes <= theta_f, a stop-start inflow."""
    v = draw(st.floats(0.1, 3.0))
    v_u = draw(st.floats(0.1, 3.0))
    theta_f = draw(st.floats(0.2, 1.0))
    L = draw(st.floats(1.0, 4.0))
    n_cells = draw(st.integers(20, 60))
    # h0: piecewise linear through a few nodes, each slope in [-theta_f, theta_f]
    k = draw(st.integers(1, 4))
    cuts = sorted(draw(st.lists(st.floats(0.05, 0.95), min_size=k - 1, max_size=k - 1)))
    nodes_x = np.array([-L] + [-L + c * L for c in cuts] + [0.0])
    slopes = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=k, max_size=k))) * theta_f
    base = draw(st.floats(0.0, 1.0))
    nodes_h = base + np.concatenate([[0.0], np.cumsum(slopes * np.diff(nodes_x))])
    # inflow: piecewise constant over n_steps steps, with pauses (r0 = 0)
    n_steps = draw(st.integers(100, 500))
    dt = 0.9 * (L / n_cells) / max(v, v_u)
    T = n_steps * dt
    levels = draw(st.lists(st.one_of(st.just(0.0), st.floats(0.1, 2.0)), min_size=1, max_size=5))
    starts = np.linspace(0.0, T, len(levels) + 1)[:-1]

    def inflow(t):
        return levels[int(np.searchsorted(starts, t, side="right")) - 1]

    solver = GridSolver(v, v_u, theta_f, L=L, n_cells=n_cells, h0=_piecewise_linear(nodes_x, nodes_h),
                        inflow=inflow, far=far)
    return solver, inflow, T


def _check_balance(s, rel=1e-9):
    added = s.inflow_mass() - s.outflow()
    assert abs(s.mass() - added) <= rel * max(1.0, s.inflow_mass())


# -- 1. discrete mass balance -----------------------------------------------------------

@pytest.mark.parametrize("far", FAR_BOUNDARIES)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_mass_balance_random(far, data):
    """mass(t) - mass(0) equals inflow minus outflow to 1e-9 relative, for every far boundary."""
    s, _, T = data.draw(scenarios(far))
    assert s.mass() == 0.0
    s.run_until(T / 3)
    _check_balance(s)
    s.run_until(T)
    _check_balance(s)
    assert s.time == T
    if far == "closed_wall":
        assert s.outflow() == 0.0


def test_mass_balance_floor_smooth_inflow():
    """With r0(t) = 1 + sin t / 2 the grid is fed exactly v * sum r0(t + dt/2) dt, and none leaves."""
    r0 = lambda t: 1.0 + 0.5 * np.sin(t)  # noqa: E731
    s = GridSolver(V, V_U, THETA_F, L=10.0, n_cells=200, inflow=r0)
    s.run_until(20.0)
    assert s.outflow() == 0.0
    _check_balance(s)
    exact_inflow = V * (20.0 + 0.5 * (1.0 - np.cos(20.0)))
    assert s.inflow_mass() == pytest.approx(exact_inflow, rel=1e-5)  # midpoint rule, O(dt^2)


# -- 2. positivity, h >= h0, monotone h where below repose ------------------------------

@pytest.mark.parametrize("far", FAR_BOUNDARIES)
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_step_invariants(far, data):
    """Every step keeps r >= 0 and h >= h0, never lowers h where the slope is <= theta_f, and
    leaves h frozen where no grains roll."""
    s, inflow, T = data.draw(scenarios(far))
    h0 = s.h.copy()
    tol = 1e-12 * (1.0 + np.abs(h0).max())
    while s.time < T:
        _, r_old, h_old = s.state()
        r_in = inflow(s.time + 0.5 * min(s.dt, T - s.time))
        s.step(min(s.dt, T - s.time))
        _, r, h = s.state()
        assert (r >= 0).all()
        assert (h >= h0 - tol).all()
        slope = np.diff(h_old) / s.dx  # slope of cells 1..n-1 (cell 0 uses the ghost value)
        below = slope <= s.theta_f
        assert (h[1:][below] >= h_old[1:][below]).all()
        r_right = np.append(r_old[1:], r_in)
        dry = (r_old == 0) & (r_right == 0)  # no grains in the cell or arriving from the right
        assert (h[dry] == h_old[dry]).all()
        assert (r[dry] == 0).all()


@pytest.mark.parametrize("far", FAR_BOUNDARIES)
def test_static_pile_stays_frozen_without_grains(far):
    """Where r = 0 nothing erodes, even a (model-excluded) slope above theta_f: with no inflow
    h stays exactly h0 and r stays exactly 0."""
    h0 = _piecewise_linear([-2.0, -1.2, -0.8, 0.0], [0.0, 0.0, 2.0 * 0.4 * THETA_F, 0.4])
    s = GridSolver(V, V_U, THETA_F, L=2.0, n_cells=50, h0=h0, inflow=0.0, far=far)
    s.run_until(10.0)
    _, r, h = s.state()
    assert (r == 0).all() and (h == s.h0).all()
    assert s.front() is None and s.mass() == 0.0 and s.inflow_mass() == 0.0


# -- 3. convergence to the paper's solution ---------------------------------------------

def _t_odd(m):
    """t_{2m-1} of docs/model.md §4."""
    return (m / 2) * (V + V_U) * ((m - 1) * V + (m + 1) * V_U) * R0 / (V * V_U ** 2 * THETA_F)


def _t_even(m):
    """t_{2m} = (m(m+1)/2) tau; t_0 = 0."""
    return (m * (m + 1) / 2) * (V + V_U) ** 2 * R0 / (V * V_U ** 2 * THETA_F)


def _v_m(m):
    return m * V + (m + 1) * V_U


def _exact_front(t):
    """Eq. (6): x = -(m(m+1)/2)(v+v_u)^2 r0/(v_u V_m theta_f) - (v v_u/V_m) t on t_{2m-1} < t < t_{2m+1}."""
    m = 0
    while t > _t_odd(m + 1):
        m += 1
    return -(m * (m + 1) / 2) * (V + V_U) ** 2 * R0 / (V_U * _v_m(m) * THETA_F) - V * V_U * t / _v_m(m)


def _exact_h(x, t):
    """Eq. (10): h = (m/2)(v+v_u) r0/v_u + V_m theta_f/((m+1)(v+v_u)) (x + v v_u t/V_m) on
    v_u (t - t_{2m+2}) < x < v_u (t - t_{2m}), behind the front; h = 0 ahead of it."""
    x_front = _exact_front(t)
    h = np.zeros_like(x)
    m = 0
    while True:
        lo, hi = V_U * (t - _t_even(m + 1)), V_U * (t - _t_even(m))
        sel = (x > max(lo, x_front)) & (x <= hi)
        h[sel] = (m / 2) * (V + V_U) * R0 / V_U + _v_m(m) * THETA_F / ((m + 1) * (V + V_U)) * (
            x[sel] + V * V_U * t / _v_m(m))
        if lo <= x_front:
            return h
        m += 1


def test_exact_forms_are_consistent():
    """The inline closed forms agree with docs/model.md: h(0, t_4) = 2 (v+v_u) r0/v_u, h = 0 at the
    front, the front at -m lambda at t_{2m-1}, and section 4's early-time profile."""
    lam = (V + V_U) * R0 / (V_U * THETA_F)
    assert _exact_h(np.array([0.0]), _t_even(2))[0] == pytest.approx(2 * (V + V_U) * R0 / V_U)
    for m in (1, 2, 3):
        assert _exact_front(_t_odd(m)) == pytest.approx(-m * lam)
    t = 0.5 * _t_odd(1)
    x = np.linspace(-V * t + 1e-9, 0, 7)
    assert _exact_h(x, t) == pytest.approx(V_U / (V + V_U) * THETA_F * (x + V * t))
    t = _t_even(2)
    assert _exact_h(np.array([_exact_front(t) + 1e-12]), t)[0] == pytest.approx(0.0, abs=1e-9)


def _observed_order(dxs, errors):
    """Least-squares slope of log(error) against log(dx)."""
    return float(np.polyfit(np.log(dxs), np.log(errors), 1)[0])


def test_convergence_to_paper_solution():
    """On the empty floor with constant r0, the L1 error of h (at t_4, and at a time between t_3
    and t_4 with two slopes) and the sup error of the front path all fall as dx falls, at an
    observed order between 1/4 and 1.2, and the finest grid is within a stated tolerance."""
    t3, t4 = _t_odd(2), _t_even(2)
    t_mid = 0.5 * (t3 + t4)
    path_times = np.linspace(0.5, t4, 60)
    L = 8.0  # the front is at -5.63 at t_4, so nothing reaches -L
    dxs, err_mid, err_t4, err_front = [], [], [], []
    for n_cells in (200, 400, 800, 1600, 3200):
        s = GridSolver(V, V_U, THETA_F, L=L, n_cells=n_cells, inflow=R0)
        worst = 0.0
        for t in np.sort(np.append(path_times, t_mid)):
            s.run_until(t)
            worst = max(worst, abs(s.front() - _exact_front(t)))
            if t == t_mid:
                x, _, h = s.state()
                err_mid.append(s.dx * np.abs(h - _exact_h(x, t)).sum())
        x, _, h = s.state()
        assert s.time == t4 and s.outflow() == 0.0
        dxs.append(s.dx)
        err_t4.append(s.dx * np.abs(h - _exact_h(x, t4)).sum())
        err_front.append(worst)
    for errors in (err_mid, err_t4, err_front):
        assert all(b < 0.9 * a for a, b in zip(errors, errors[1:])), errors
        assert 0.25 < _observed_order(dxs, errors) < 1.2, errors
    # measured at dx = 0.0025: 0.055, 0.033 (the integral of h is 7.3) and 0.079 (lambda = 2.6)
    assert err_mid[-1] < 0.07
    assert err_t4[-1] < 0.04
    assert err_front[-1] < 0.1


# -- 4. closed wall ---------------------------------------------------------------------

def _closed_wall_run(n_cells, L=2.0, periods=8, samples=40):
    """Fill a closed cell from empty; return per-period amplitudes of |r - r_steady|_1 and
    the mean rise rates of h over whole periods."""
    P = L / V + L / V_U
    s = GridSolver(V, V_U, THETA_F, L=L, n_cells=n_cells, inflow=R0, far="closed_wall")
    t_full = L / V  # the regime-A front (speed -v) reaches the wall before t_1
    s.run_until(t_full + P)  # let the first reflection run once round the cell
    h_start = s.h.copy()
    amplitudes = []
    for k in range(periods):
        worst = 0.0
        for j in range(1, samples + 1):
            s.run_until(t_full + (k + 1) * P + j * P / samples)
            x, r, _ = s.state()
            worst = max(worst, s.dx * np.abs(r - R0 * (x + L) / L).sum())
        amplitudes.append(worst)
    rates = (s.h - h_start) / (periods * P)
    _check_balance(s)
    assert s.outflow() == 0.0
    return np.array(amplitudes), rates


def test_closed_wall_fills_at_rate_and_grid_damping_vanishes():
    """In a closed cell h rises on average at v r0 / L (docs/model.md §3.5); the oscillation about
    steady filling decays on the grid, and decays less per period as dx shrinks (an artefact)."""
    L = 2.0
    damping = []
    for n_cells in (100, 200, 400):
        amplitudes, rates = _closed_wall_run(n_cells, L=L)
        assert np.allclose(rates, V * R0 / L, rtol=0.01)
        assert 0.15 < amplitudes[0] < 0.3  # a real oscillation, not noise
        assert (np.diff(amplitudes) < 0).all()  # it decays on the grid ...
        damping.append(1.0 - (amplitudes[-1] / amplitudes[0]) ** (1.0 / (len(amplitudes) - 1)))
    # ... but less and less as dx shrinks: measured 0.08, 0.043, 0.025 per period
    assert all(0 < b < 0.8 * a for a, b in zip(damping, damping[1:])), damping


def test_closed_wall_reflects_front_as_step():
    """A regime-A front with jump Delta hitting a closed wall comes back as an uphill step in h
    of height (1 + v/v_u) Delta, higher on the wall side, moving at v_u (docs/model.md §3.5)."""
    L = 2.0
    t_wall = L / V  # < t_1, so the front arrives in regime A
    delta = R0 - V * V_U / (V + V_U) * THETA_F * t_wall  # r- = r0 - v k theta_f t
    s = GridSolver(V, V_U, THETA_F, L=L, n_cells=3200, inflow=R0, far="closed_wall")
    s.run_until(t_wall + 1.0)  # the step is now at x = -L + v_u * 1 = -1
    x, r, h = s.state()
    below, above = (x > -1.9) & (x < -1.5), (x > -0.8) & (x < -0.4)  # clear of the smeared step

    def jump(f):
        return np.polyval(np.polyfit(x[below], f[below], 1), -1.0) - np.polyval(
            np.polyfit(x[above], f[above], 1), -1.0)

    # measured: 0.3095 against 0.3, and -0.2370 against -0.2308
    assert jump(h) == pytest.approx((1 + V / V_U) * delta, rel=0.05)
    assert jump(r) == pytest.approx(-delta, rel=0.05)


# -- 5. open edge -----------------------------------------------------------------------

def test_open_edge_reaches_steady_state():
    """Over an open edge the pile reaches h = theta_f (x + L) + h_edge, r = r0, spilling v r0,
    at about t_edge + L/v_u + L/v (docs/model.md §3.5)."""
    L = 3.0
    h0 = _piecewise_linear([-L, 0.0], [0.2, 0.2 + 0.1 * L])
    s = GridSolver(V, V_U, THETA_F, L=L, n_cells=240, h0=h0, inflow=R0, far="open_edge")
    assert s.h_edge == pytest.approx(0.2)
    while s.outflow() == 0.0:
        s.step()
    t_edge = s.time
    t_steady = t_edge + L / V_U + L / V

    def deviations():
        x, r, h = s.state()
        return np.abs(h - (THETA_F * (x + L) + s.h_edge)).max(), np.abs(r - R0).max()

    s.run_until(t_edge + L / V_U + 0.5 * L / V)
    dh, dr = deviations()
    assert dh < 1e-9 and dr > 0.1  # h is already steady (swept by the uphill wave); r is not
    s.run_until(t_steady)
    assert deviations()[1] < 0.03
    s.run_until(2 * t_steady)
    dh, dr = deviations()
    assert dh < 1e-9 and dr < 1e-9
    out0, t0 = s.outflow(), s.time
    s.run_until(t0 + 5.0)
    assert (s.outflow() - out0) / 5.0 == pytest.approx(V * R0, rel=1e-9)
    _check_balance(s)


# -- argument checking ------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, word", [
    (dict(v=-1.0), "v must be"),
    (dict(theta_f=0.0), "theta_f must be"),
    (dict(far="wall"), "far must be"),
    (dict(cfl=1.5), "cfl must"),
    (dict(inflow=-1.0), "inflow must"),
])
def test_bad_arguments_are_named(kwargs, word):
    """A bad argument raises ValueError naming the argument."""
    args = dict(v=V, v_u=V_U, theta_f=THETA_F)
    args.update(kwargs)
    with pytest.raises(ValueError, match=word):
        GridSolver(args.pop("v"), args.pop("v_u"), args.pop("theta_f"), L=1.0, n_cells=10, **args)
