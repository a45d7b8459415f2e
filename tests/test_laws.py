"""The boundary laws (docs/model.md §3) as pure functions: ranges and identities."""

from fractions import Fraction

import pytest
from hypothesis import assume, given

from thickflow_events import laws, ThickFlow, UnsupportedRegimeError

from conftest import paper_parameters, positive_rationals


def model_of(p):
    return ThickFlow(*p[:3])


@given(paper_parameters(), positive_rationals(), positive_rationals(Fraction(0), Fraction(1)))
def test_regime_B_speed_lies_between_minus_v_and_zero(p, excess, frac):
    """For R_x > k theta_f and g' < theta_f the regime-B front advances with -v < s < 0."""
    m = model_of(p)
    g = frac * m.theta_f
    assume(g < m.theta_f)
    s = laws.front_regime_B_speed(m, m.k * m.theta_f + excess, g)
    assert -m.v < s < 0


@given(paper_parameters())
def test_regime_B_refuses_a_retreating_slope(p):
    """R_x <= k theta_f is outside the advancing law: it raises UnsupportedRegimeError naming the law."""
    m = model_of(p)
    with pytest.raises(UnsupportedRegimeError, match="docs/model.md §3.2"):
        laws.front_regime_B_speed(m, m.k * m.theta_f, 0)


@given(paper_parameters(), positive_rationals(Fraction(0), Fraction(1)), positive_rationals(Fraction(0), Fraction(1)))
def test_front_emission_keeps_h_continuous(p, sfrac, gfrac):
    """The emitted slope solves d/dt h(front) = g' s with h_t = -v_u (h_x - theta_f) (docs/model.md §3.2)."""
    m = model_of(p)
    s, g = -sfrac * m.v, gfrac * m.theta_f
    hx = laws.front_emitted_slope(m, s, g)
    assert hx * s - m.v_u * (hx - m.theta_f) == g * s
    assert hx <= m.theta_f


@given(paper_parameters())
def test_regime_A_on_flat_floor_emits_k_theta_f(p):
    """Regime A on a flat floor emits k theta_f; over a critical pile it emits theta_f."""
    m = model_of(p)
    s = laws.front_regime_A_speed(m)
    assert laws.front_emitted_slope(m, s, 0) == m.k * m.theta_f
    assert laws.front_emitted_slope(m, s, m.theta_f) == m.theta_f
    assert laws.front_regime_A_rate(m, m.theta_f) == 0


@given(paper_parameters(), positive_rationals(Fraction(0), Fraction(1)), positive_rationals(Fraction(-1), Fraction(1)))
def test_wall_law_keeps_r_at_the_wall_constant(p, hfrac, dr0):
    """With the emitted R_x, d/dt r(0, t) = r0'(t): R_t - k h_t = v R_x - c + k v_u (h_x - theta_f)."""
    m = model_of(p)
    hx = hfrac * m.theta_f
    R_x = laws.wall_emitted_slope(m, hx, dr0)
    R_t = m.v * R_x - m.c
    h_t = -m.v_u * (hx - m.theta_f)
    assert R_t - m.k * h_t == dr0


@given(paper_parameters(), positive_rationals(), positive_rationals(), positive_rationals())
def test_invariants_round_trip(p, r, h, t):
    """h and r are recovered exactly from the uphill and downhill invariants."""
    m = model_of(p)
    w = laws.uphill_invariant(m, h, t)
    u = laws.downhill_invariant(m, r, h, t)
    assert laws.height_from_invariant(m, w, t) == h
    assert laws.rolling_from_invariants(m, u, h, t) == r
