"""The laws checked against the equations themselves, not against their own formulas.

Each test writes down what the thick-flow equations say at a boundary or along a characteristic,

    r_t = v r_x + v_u (h_x - theta_f),      h_t = -v_u (h_x - theta_f)      (where r > 0),

and shows that the law's answer satisfies it: a tail or a retreating front keeps r = 0 on itself,
the surface a boundary leaves is continuous with the ground it met, a closed wall keeps r = 0,
and so on. The decision functions (regimes, the closed wall's range, the steady state) are checked
on both sides of each threshold, and the problem's scales against the engine's own events.
"""

from fractions import Fraction as F

import pytest
from hypothesis import assume, given, strategies as st

import thickflow_events as tfe
from thickflow_events import laws
from thickflow_events.events import Regime

from conftest import paper_parameters, positive_rationals
from helpers import PAPER

fractions01 = positive_rationals(F(0), F(1))


def model_of(p):
    return tfe.ThickFlow(*p[:3])


def r_t(m, r_x, h_x):
    """The equation for r: its time derivative at a point with slopes r_x and h_x."""
    return m.v * r_x + m.v_u * (h_x - m.theta_f)


def h_t(m, h_x):
    """The equation for h."""
    return -m.v_u * (h_x - m.theta_f)


@given(paper_parameters(), fractions01, positive_rationals())
def test_a_regime_B_tail_keeps_r_zero_on_itself(p, dfrac, neg_rx):
    """r = 0 at a regime-B tail: d/dt r(x_tail(t), t) = r_t + s r_x = 0, and the tail outruns the grains."""
    m = model_of(p)
    deficit, rx = dfrac * m.theta_f, -neg_rx
    s = laws.tail_regime_B_speed(m, deficit, rx)
    assert r_t(m, rx, laws.slope_from_deficit(m, deficit)) + s * rx == 0
    assert s <= -m.v and (s < -m.v) == (deficit > 0)
    with pytest.raises(tfe.UnsupportedRegimeError, match="docs/model.md §3.3"):
        laws.tail_regime_B_speed(m, deficit, neg_rx)


@given(paper_parameters(), positive_rationals(), positive_rationals(F(0), F(5)))
def test_a_retreating_front_keeps_r_zero_on_itself(p, rx, extra):
    """r = 0 at a retreating front too, which climbs at v_u or faster; below v_u the law refuses."""
    m = model_of(p)
    least = rx * (m.v + m.v_u) / m.v_u                   # the deficit at which s = v_u
    deficit = least + extra
    s = laws.front_retreat_speed(m, deficit, rx)
    assert r_t(m, rx, laws.slope_from_deficit(m, deficit)) + s * rx == 0
    assert s >= m.v_u and (s == m.v_u) == (extra == 0)
    with pytest.raises(tfe.UnsupportedRegimeError, match="docs/model.md §3.2"):
        laws.front_retreat_speed(m, least / 2, rx)
    with pytest.raises(tfe.UnsupportedRegimeError, match=r"r_x = .* <= 0 just uphill of the front"):
        laws.front_retreat_speed(m, deficit, -rx)


@given(paper_parameters(), positive_rationals(), fractions01)
def test_a_regime_B_front_keeps_r_zero_and_h_continuous(p, excess, gfrac):
    """At an advancing regime-B front r = 0 and h meets the ground: both hold at the law's speed,
    with the slope the front emits."""
    m = model_of(p)
    g = gfrac * m.theta_f
    assume(g < m.theta_f)
    s = laws.front_regime_B_speed_from_excess(m, excess, g)
    h_x = laws.slope_from_deficit(m, laws.front_emitted_deficit(m, s, g))
    R_x = laws.slope_from_excess(m, excess)
    assert h_x * s + h_t(m, h_x) == g * s                          # h continuous with the ground
    r_x = R_x - m.k * h_x
    assert r_t(m, r_x, h_x) + s * r_x == 0                         # r stays 0 at the front
    assert -m.v < s < 0
    with pytest.raises(tfe.UnsupportedRegimeError):
        laws.front_regime_B_speed_from_excess(m, -excess, g)


@given(paper_parameters(), fractions01)
def test_the_jump_behind_a_regime_A_front_decays_as_the_equation_says(p, gfrac):
    """Behind a regime-A front (moving with the grains at -v) r- follows the downhill line:
    d r-/dt = r_t - v r_x = v_u (h_x - theta_f), with h_x the slope the front emits."""
    m = model_of(p)
    g = gfrac * m.theta_f
    s = laws.front_regime_A_speed(m)
    h_x = laws.front_emitted_slope(m, s, g)
    assert s == laws.downhill_speed(m)
    assert laws.front_regime_A_rate(m, g) == m.v_u * (h_x - m.theta_f)
    assert laws.front_regime_A_rate(m, g) == laws.rolling_rate_on_downhill(m, laws.slope_deficit(m, h_x))


@given(paper_parameters(), fractions01, positive_rationals(F(-1), F(1)))
def test_the_jump_below_a_regime_A_tail_decays_along_the_downhill_line(p, dfrac, r_x):
    """A regime-A tail moves with the grains; the jump below it changes as r along a downhill line."""
    m = model_of(p)
    deficit = dfrac * m.theta_f
    h_x = laws.slope_from_deficit(m, deficit)
    s = laws.tail_regime_A_speed(m)
    assert s == laws.downhill_speed(m)
    assert laws.tail_regime_A_rate(m, deficit) == r_t(m, r_x, h_x) + s * r_x


@given(paper_parameters(), positive_rationals(F(-2), F(2)), fractions01)
def test_r_along_the_characteristics(p, R_x, hfrac):
    """Along an uphill line (speed v_u) and a downhill line (speed -v), dr/dt is the equation's."""
    m = model_of(p)
    h_x = hfrac * m.theta_f
    r_x = R_x - m.k * h_x
    up, down = laws.uphill_speed(m), laws.downhill_speed(m)
    assert laws.rolling_rate_on_uphill(m, R_x - m.k * m.theta_f) == r_t(m, r_x, h_x) + up * r_x
    assert laws.rolling_rate_on_downhill(m, laws.slope_deficit(m, h_x)) == r_t(m, r_x, h_x) + down * r_x
    assert h_t(m, h_x) + up * h_x == m.v_u * m.theta_f                  # h - v_u theta_f t is carried uphill


@given(paper_parameters(), positive_rationals(F(-1, 2), F(1)), fractions01)
def test_the_surface_a_boundary_leaves_is_the_ground_it_met(p, sfrac, gfrac):
    """A front advancing at s over ground g' emits the slope that, frozen behind a boundary moving
    at s, is g' again: the static surface is continuous through the zone's passage."""
    m = model_of(p)
    g = gfrac * m.theta_f
    s = -sfrac * m.v if sfrac > 0 else -m.v
    h_x = laws.front_emitted_slope(m, s, g)
    assert laws.frozen_slope(m, h_x, s) == g
    assert laws.frozen_slope(m, h_x, s) == h_x + h_t(m, h_x) / s


@given(paper_parameters(), positive_rationals(F(0), F(2)))
def test_a_closed_wall_keeps_r_zero(p, excess):
    """At a closed wall r = 0 always: with the slope the wall emits, r_t = 0 there, and h = R / k."""
    m = model_of(p)
    deficit = laws.closed_wall_emitted_deficit(m, excess)
    h_x, R_x = laws.slope_from_deficit(m, deficit), laws.slope_from_excess(m, excess)
    assert r_t(m, R_x - m.k * h_x, h_x) == 0
    R = excess + 1
    assert laws.rolling_thickness(m, R, laws.closed_wall_height(m, R)) == 0
    assert laws.closed_wall_holds(m, excess) and laws.closed_wall_holds(m, m.zero)
    assert not laws.closed_wall_holds(m, -excess - F(1, 10**6))


@given(paper_parameters(), positive_rationals(F(-3), F(3)), positive_rationals(F(-3), F(3)))
def test_a_step_of_h_at_fixed_R_is_a_step_of_r(p, h, dh):
    m = model_of(p)
    R = F(5)
    jump = laws.rolling_thickness(m, R, h + dh) - laws.rolling_thickness(m, R, h)
    assert laws.rolling_jump_across_step(m, dh) == jump


@given(paper_parameters())
def test_the_regimes_on_either_side_of_their_thresholds(p):
    m = model_of(p)
    tiny = F(1, 10**9)
    for regime in (Regime.B, Regime.RETREAT):
        assert laws.front_regime(m, regime, tiny, -1, 0) is Regime.A          # a jump arrived
        assert laws.front_regime(m, regime, 0, tiny, 0) is Regime.B           # R_x > k theta_f: advances
        assert laws.front_regime(m, regime, 0, 0, 0) is Regime.RETREAT        # R_x = k theta_f: retreats
        with pytest.raises(tfe.UnsupportedRegimeError):
            laws.front_regime(m, regime, -tiny, tiny, 0)
    assert laws.front_regime(m, Regime.A, 0, -1, 0) is Regime.A               # A stays A
    assert laws.front_advances(m, tiny) and not laws.front_advances(m, 0)
    assert laws.tail_regime(Regime.B, tiny, 0) is Regime.A
    assert laws.tail_regime(Regime.B, 0, 0) is Regime.B
    assert laws.tail_regime(Regime.A, 0, 0) is Regime.B
    assert laws.tail_regime(Regime.A, tiny, 0) is Regime.A
    assert laws.tail_regime(Regime.A, tiny, 2 * tiny) is Regime.B             # within the allowance
    assert laws.tail_speed(m, Regime.A, 0, 0) == -m.v
    assert laws.tail_speed(m, Regime.B, tiny, -1) < -m.v


@given(paper_parameters())
def test_the_steady_state_of_an_open_edge_needs_every_slope_at_rest(p):
    m = model_of(p)
    d0 = laws.open_edge_emitted_deficit(m)
    assert laws.slope_from_deficit(m, d0) == m.theta_f
    e0 = laws.wall_emitted_excess(m, d0, 0)
    assert laws.open_edge_is_steady(m, d0, e0, 0)
    assert not laws.open_edge_is_steady(m, d0 + F(1, 100), e0, 0)
    below = d0 + F(1, 100)                                     # h_x below theta_f, with the wall's answer to it
    assert not laws.open_edge_is_steady(m, below, laws.wall_emitted_excess(m, below, 0), 0)
    assert not laws.open_edge_is_steady(m, d0, e0 + F(1, 100), 0)
    assert not laws.open_edge_is_steady(m, d0, e0, F(1, 100))
    for ramp in (F(1, 100), F(-1, 100)):                      # a changing inflow is never steady
        assert not laws.open_edge_is_steady(m, d0, laws.wall_emitted_excess(m, d0, ramp), ramp)


@given(paper_parameters(), fractions01)
def test_static_slopes_are_read_as_given_below_repose(p, gfrac):
    m = model_of(p)
    g = gfrac * m.theta_f
    assert laws.static_slope(m, g) == g and laws.static_slope(m, m.theta_f) == m.theta_f
    assert laws.static_slope(m, -g) == -g
    assert laws.above_repose(m, g) <= 0 and laws.above_repose(m, m.theta_f + 1) == 1


@given(paper_parameters(), st.integers(0, 3))
def test_the_scales_are_the_paper_problems_own(p, m_index):
    """The layer width is the distance between stall positions (the front's odd events), and the
    first event time is t_1, in the engine's own run."""
    m, r0 = model_of(p), p[3]
    sim = tfe.Simulation(m, r0=r0)
    events = sim.run_events(2 * m_index + 1)
    assert events[0].time == laws.first_event_time(m, r0)
    lam = laws.layer_width(m, r0)
    assert [e.x for e in events[::2]] == [-(j + 1) * lam for j in range(m_index + 1)]
    assert laws.speed_ratio(m) * m.v_u == m.v and laws.relative_slope(m, m.theta_f) == 1


def test_a_closed_cell_repeats_after_its_period():
    """Once one zone spans a closed cell (the paper's parameters, L = 2), r repeats after the
    period and h rises by v r0 P / L; half a period later it does not repeat."""
    m, L = PAPER, 2
    sim = tfe.Simulation(m, r0=1, far=tfe.ClosedWall(at=-L))
    P = laws.cell_period(m, L)
    assert sim.cell_period == P
    sim.run_until(F(20))
    r1, h1 = sim.profiles()
    sim.run_until(F(20) + P / 2)
    assert sim.profiles()[0] != r1
    sim.run_until(F(20) + P)
    r2, h2 = sim.profiles()
    assert r2 == r1 and h2 == h1 + laws.inflow_mass(m, P) / L


@given(paper_parameters(), positive_rationals(F(1), F(20)))
def test_the_flux_over_an_open_edge_is_what_leaves(p, L):
    """Over an open edge the outflow grows at the edge's flux, v r there, and balances the mass."""
    m, r0 = model_of(p), p[3]
    sim = tfe.Simulation(m, r0=r0, far=tfe.OpenEdge(at=-L))
    try:
        last = list(sim.events())[-1]
    except tfe.UnsupportedRegimeError:
        assume(False)
    assert last.kind is tfe.EventKind.STEADY_STATE
    t0 = sim.time
    out0 = sim.outflow()
    sim.run_until(t0 + 1)
    assert sim.outflow_rate() == laws.edge_flux(m, sim.r(-L)) == laws.edge_flux(m, r0)
    assert sim.outflow() - out0 == laws.edge_flux(m, r0)
    assert sim.mass() + sim.outflow() == sim.inflow_mass() == laws.inflow_mass(m, r0 * sim.time)


@given(paper_parameters(), fractions01, positive_rationals(F(-1), F(1)))
def test_the_wall_keeps_r_equal_to_the_inflow(p, hfrac, dr0):
    """With the downhill slope the wall emits (in its deficit form), d/dt r(0, t) = r0'(t)."""
    m = model_of(p)
    h_x = hfrac * m.theta_f
    R_x = laws.slope_from_excess(m, laws.wall_emitted_excess(m, laws.slope_deficit(m, h_x), dr0))
    R_t = m.v * R_x - m.c
    assert R_t - m.k * h_t(m, h_x) == dr0


# --- float mode: a speed or a slope within rounding of the end of its law's range is that end -------

FLOAT = tfe.ThickFlow(0.3, 1.0, 0.5)
ULPS = 1e-14


def test_float_speeds_at_the_ends_of_their_laws():
    m = FLOAT
    # an advancing regime-B front over a slope a rounding above theta_f moves at -v exactly
    assert laws.front_regime_B_speed_from_excess(m, 0.01, m.theta_f * (1 + ULPS)) == -m.v
    with pytest.raises(tfe.UnsupportedRegimeError):
        laws.front_regime_B_speed_from_excess(m, 0.01, m.theta_f + 0.01 / (2 * m.k))   # s = -2 v
    # a retreating front a rounding slower than v_u climbs at v_u exactly
    r_x = 0.2
    least = r_x * (m.v + m.v_u) / m.v_u
    assert laws.front_retreat_speed(m, least * (1 - ULPS), r_x) == m.v_u
    with pytest.raises(tfe.UnsupportedRegimeError):
        laws.front_retreat_speed(m, least * 0.9, r_x)
    # a regime-B tail over a slope a rounding above theta_f moves at -v exactly
    assert laws.tail_regime_B_speed(m, -ULPS * m.theta_f, -0.2) == -m.v
    with pytest.raises(tfe.UnsupportedRegimeError, match="above -v = -0.3"):
        laws.tail_regime_B_speed(m, -0.1, -0.2)


def test_float_static_slopes_near_repose_are_repose():
    m = FLOAT
    theta = m.theta_f
    assert laws.static_slope(m, theta * (1 - ULPS)) == theta
    assert laws.static_slope(m, theta * (1 + ULPS)) == theta
    assert laws.static_slope(m, theta * (1 - 1e-6)) == theta * (1 - 1e-6)
    assert laws.static_slope(m, theta * 1.01) == theta * 1.01        # too steep to be rounding: as given
