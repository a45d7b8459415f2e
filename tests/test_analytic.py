"""Tests of the closed-form pouring solution (thickflow_events.analytic, docs/model.md §4).

The oracle is checked against the equations themselves, not against its own code: event times
against the characteristic lines, profiles against the PDE (exact finite differences of linear
pieces), against continuity and against mass conservation, all in exact Fraction arithmetic.
"""

from __future__ import annotations

import ast
import doctest
import math
from fractions import Fraction as F
from pathlib import Path
from types import SimpleNamespace

import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from thickflow_events import analytic
from thickflow_events.analytic import PouringSolution

SETTINGS = settings(max_examples=40, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

positive = st.fractions(min_value=F(1, 10), max_value=10, max_denominator=20)
params = st.tuples(positive, positive, positive, positive)
unit = st.fractions(min_value=F(1, 10), max_value=F(9, 10), max_denominator=50)
closed_unit = st.fractions(min_value=0, max_value=1, max_denominator=50)
seg = st.integers(min_value=1, max_value=6)


def sol(p):
    return PouringSolution(*p)


def t_in_segment(s, m, u):
    """A time t_{2m-1} + u (t_{2m+1} - t_{2m-1}) on front segment m (m = 0: [0, t_1))."""
    a = s.event_time(2 * m - 1) if m >= 1 else s.event_time(0)
    b = s.event_time(2 * m + 1)
    return a + u * (b - a)


def lines(s, t):
    """Front, wall and every characteristic line through a wall event (x = v_u (t - t_{2j}) and
    x = -v (t - t_{2j})) that lies in [front, 0]: built from the Fig. 2 picture, not from s.r/s.h."""
    xf = s.front(t)
    top = s.segment_index(t) + 2
    cands = {xf, t - t}
    for j in range(top + 1):
        tj = s.event_time(2 * j)
        for x in (s.v_u * (t - tj), -s.v * (t - tj)):
            if xf <= x <= 0:
                cands.add(x)
    return sorted(cands)


def nearby_event_gap(s, t):
    """Distance from t to the nearest event time t_n (n >= 0)."""
    n_hi = 2 * s.segment_index(t) + 3
    return min(abs(t - s.event_time(n)) for n in range(n_hi + 1))


def both_profiles(s, x, t):
    return s.r(x, t) + s.h(x, t)


# ----------------------------------------------------------------------------- construction


@pytest.mark.parametrize("name", ["v", "v_u", "theta_f", "r0"])
@pytest.mark.parametrize("bad", [0, -1, F(-1, 3), -0.5, float("nan"), float("inf"), "1", True, None])
def test_rejects_bad_parameters(name, bad):
    """Every parameter must be a positive finite number; the error names it and its value."""
    kw = dict(v=1, v_u=2, theta_f=3, r0=4)
    kw[name] = bad
    with pytest.raises(ValueError) as err:
        PouringSolution(**kw)
    assert name in str(err.value) and repr(bad) in str(err.value)


def test_from_model_is_duck_typed():
    """from_model reads v, v_u, theta_f off any object and converts like the constructor."""
    s = PouringSolution.from_model(SimpleNamespace(v=F(3, 10), v_u=1, theta_f=F(1, 2)), 2)
    assert s == PouringSolution(F(3, 10), 1, F(1, 2), 2)
    assert (s.v, s.v_u, s.theta_f, s.r0) == (F(3, 10), 1, F(1, 2), 2)
    with pytest.raises(TypeError):
        PouringSolution.from_model(SimpleNamespace(v=1, v_u=1), 1)


def test_scales_and_k():
    """k = v_u/(v+v_u), lambda = (v+v_u) r0/(v_u theta_f), tau = (v+v_u)^2 r0/(v v_u^2 theta_f)."""
    s = PouringSolution(F(3, 10), 1, F(1, 2), 2)
    assert s.k == F(10, 13)
    assert s.layer_width == F(13, 10) * 2 / F(1, 2)
    assert s.time_scale == F(169, 100) * 2 / (F(3, 10) * F(1, 2))
    assert [s.V(m) for m in range(3)] == [1, F(13, 10) + 1, F(6, 10) + 3]


def test_exact_inputs_give_fractions_everywhere():
    """ints in give Fractions out for every exact function, zeros included."""
    s = PouringSolution(1, 3, 2, 5)
    t = s.event_time(4) + 1
    xf = s.front(t)
    values = [s.k, s.layer_width, s.time_scale, s.V(2), s.event_time(0), s.event_time(3),
              s.event_x(0), s.event_x(3), s.front(0), s.front(t), s.front_speed(t), s.v_d(),
              s.stall_position(2), s.r(0, t), s.r(xf, t), s.r(xf - 1, t), s.h(0, t), s.h(xf, t),
              s.h(xf - 1, t), s.slope(3), s.wall_height(0), s.wall_height(2), s.mass(0),
              s.mass(t), s.uphill_break_x(2, t), s.downhill_break_x(2, t), *s.breakpoints(t),
              s.r_wall_region(1, -1), s.r_front_region(2, -1, t), s.h_region(0, -1, t),
              s.front_on_segment(1, t)]
    assert all(type(v) is F for v in values), [type(v) for v in values]
    assert isinstance(s.segment_index(t), int)


def test_asymptotic_functions_return_floats():
    """The long-time functions take square roots and are documented to return floats."""
    s = PouringSolution(1, 2, 1, 1)
    for value in (s.front_asymptotic(8), s.slope_deficit_asymptotic(2), s.front_speed_asymptotic(2)):
        assert type(value) is float
    assert s.front_asymptotic(8) == -4.0


# ----------------------------------------------------------------------------- events and the front


@SETTINGS
@given(params, seg)
def test_event_times_eq7_follow_the_characteristics(p, m):
    """Eq. (7), and t_{2m}-t_{2m-1} = m lambda/v_u (uphill to the wall), t_{2m+1}-t_{2m} = (m+1) lambda/v."""
    s = sol(p)
    v, vu, th, r0 = p
    lam = s.layer_width
    assert s.event_time(0) == 0
    assert s.event_time(1) == (v + vu) * r0 / (v * vu * th)
    assert s.event_time(2 * m - 1) == F(m, 2) * (v + vu) * ((m - 1) * v + (m + 1) * vu) * r0 / (
        v * vu ** 2 * th)
    assert s.event_time(2 * m) == F(m * (m + 1), 2) * s.time_scale
    assert s.event_time(2 * m) - s.event_time(2 * m - 1) == m * lam / vu
    assert s.event_time(2 * m + 1) - s.event_time(2 * m) == (m + 1) * lam / v
    assert s.event_time(2) == s.time_scale
    times = [s.event_time(n) for n in range(2 * m + 2)]
    assert times == sorted(set(times))


@SETTINGS
@given(params, seg)
def test_eq8_follows_from_eq6(p, m):
    """Both front segments m-1 and m of eq. (6) pass through x = -m lambda at t_{2m-1} (eq. 8)."""
    s = sol(p)
    t = s.event_time(2 * m - 1)
    x8 = -m * (p[0] + p[1]) * p[3] / (p[1] * p[2])
    assert s.front_on_segment(m, t) == x8
    assert s.front_on_segment(m - 1, t) == x8
    assert s.front(t) == x8 == s.stall_position(m) == s.event_x(2 * m - 1)
    assert s.event_x(2 * m) == 0


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6), closed_unit)
def test_front_is_eq6_literally(p, m, u):
    """front(t) on t_{2m-1} <= t <= t_{2m+1} is eq. (6) as printed (m = 0: x = -v t)."""
    s = sol(p)
    v, vu, th, r0 = p
    t = t_in_segment(s, m, u)
    Vm = m * v + (m + 1) * vu
    eq6 = -F(m * (m + 1), 2) * (v + vu) ** 2 * r0 / (vu * Vm * th) - v * vu * t / Vm
    assert s.front(t) == eq6
    if m == 0:
        assert s.front(t) == -v * t


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6), unit, unit)
def test_front_speed_is_minus_v_vu_over_Vm(p, m, u1, u2):
    """On segment m the front moves at -v v_u / V_m (exact difference quotient of front(t))."""
    assume(u1 != u2)
    s = sol(p)
    v, vu = p[0], p[1]
    t1, t2 = t_in_segment(s, m, u1), t_in_segment(s, m, u2)
    quotient = (s.front(t2) - s.front(t1)) / (t2 - t1)
    assert quotient == -v * vu / (m * v + (m + 1) * vu) == s.front_speed(t1)
    # right-hand derivative at the event time that opens the segment
    start = s.event_time(2 * m - 1) if m else s.event_time(0)
    assert s.front_speed(start) == quotient


@SETTINGS
@given(params, unit)
def test_first_speed_after_switch_is_v_vu_over_v_plus_2vu(p, u):
    """On t_1 < t < t_3 the front speed is -v_d with v_d = v v_u/(v+2 v_u), NOT the paper's v_u/(v+2 v_u)."""
    s = sol(p)
    v, vu = p[0], p[1]
    t = t_in_segment(s, 1, u)
    assert s.v_d() == v * vu / (v + 2 * vu) == s.first_front_speed_after_switch()
    assert s.front_speed(t) == -s.v_d()
    assert s.v_d() > 0
    if v != 1:
        assert s.v_d() != vu / (v + 2 * vu)


def test_v_d_slip_concrete():
    """With v = 3/10, v_u = 1: v_d = 3/23, while the paper's formula would give 10/23."""
    s = PouringSolution(F(3, 10), 1, 1, 1)
    assert s.v_d() == F(3, 23)
    assert -s.front_speed(s.event_time(2)) == F(3, 23)


@SETTINGS
@given(params, seg)
def test_break_lines_run_between_front_and_wall(p, m):
    """Uphill break x = v_u (t - t_{2m}) leaves the front at t_{2m-1}; downhill x = -v (t - t_{2m}) meets it at t_{2m+1}."""
    s = sol(p)
    v, vu = p[0], p[1]
    t_up, t_wall, t_down = (s.event_time(n) for n in (2 * m - 1, 2 * m, 2 * m + 1))
    assert s.uphill_break_x(m, t_up) == s.front(t_up)
    assert s.uphill_break_x(m, t_wall) == 0 == s.downhill_break_x(m, t_wall)
    assert s.downhill_break_x(m, t_down) == s.front(t_down) == -(m + 1) * s.layer_width
    # the Fig. 2 caption's swapped lines x = v (t - t_{2m}) and -v_u (t - t_{2m}) miss the front
    if v != vu:
        assert v * (t_up - t_wall) != s.front(t_up)
        assert -vu * (t_down - t_wall) != s.front(t_down)


@SETTINGS
@given(params, st.integers(min_value=0, max_value=8))
def test_segment_index_exact_at_event_times(p, m):
    """segment_index(t_{2m-1}) = m, one tick earlier m-1, and t_{2m} is still on segment m."""
    s = sol(p)
    tick = F(1, 10 ** 40)
    t_open = s.event_time(2 * m - 1) if m else s.event_time(0)
    assert s.segment_index(t_open) == m
    assert s.segment_index(s.event_time(2 * m)) == m
    assert s.segment_index(s.event_time(2 * m + 1) - tick) == m
    if m:
        assert s.segment_index(t_open - tick) == m - 1


@pytest.mark.parametrize("m", [10 ** 3, 10 ** 6, 10 ** 9, 10 ** 15])
def test_segment_index_exact_for_huge_m(m):
    """Even where floats cannot tell t_{2m-1} from its neighbours, the exact comparison decides."""
    s = PouringSolution(F(3, 10), 1, F(7, 3), F(5, 11))
    t = s.event_time(2 * m - 1)
    tick = F(1, 10 ** 60)
    assert s.segment_index(t) == m
    assert s.segment_index(t - tick) == m - 1
    assert s.segment_index(s.event_time(2 * m + 1) - tick) == m
    assert s.front(t) == -m * s.layer_width


# ----------------------------------------------------------------------------- profiles


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6), closed_unit)
def test_r_at_the_wall_is_r0(p, m, u):
    """The inflow boundary condition r(0, t) = r0 holds at every t, event times included."""
    s = sol(p)
    for t in (t_in_segment(s, m, u), s.event_time(2 * m), s.event_time(2 * m + 1)):
        assert s.r(0, t) == p[3]


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6), closed_unit)
def test_front_conditions(p, m, u):
    """h(front, t) = 0 always; r(front, t) = 0 for t >= t_1; r = h = 0 left of the front."""
    s = sol(p)
    t = t_in_segment(s, m, u)
    xf = s.front(t)
    assert s.h(xf, t) == 0
    assert s.r(xf - s.layer_width, t) == 0 == s.h(xf - s.layer_width, t)
    if t >= s.event_time(1):
        assert s.r(xf, t) == 0


@SETTINGS
@given(params, unit, closed_unit)
def test_regime_A_before_t1(p, u, w):
    """On 0 < t < t_1 (eq. 3): front -v t, r = r0 + k theta_f x jumping to 0, h = k theta_f (x + v t)."""
    s = sol(p)
    v, vu, th, r0 = p
    k = vu / (v + vu)
    t = u * s.event_time(1)
    xf = s.front(t)
    assert xf == -v * t
    x = w * xf
    assert s.r(x, t) == r0 + k * th * x
    assert s.h(x, t) == k * th * (x + v * t)
    assert s.r(xf, t) == r0 - k * th * v * t > 0
    assert s.r(xf - F(1, 10 ** 30), t) == 0
    # at t_1 the jump closes: r = h = r0 + k theta_f x (eq. 4), zero at the front x = -lambda
    t1 = s.event_time(1)
    assert s.r(w * s.front(t1), t1) == s.h(w * s.front(t1), t1) == r0 + k * th * w * s.front(t1)
    assert s.front(t1) == -s.layer_width


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6))
def test_wall_height_eq11(p, m):
    """h(0, t_{2m}) = m (v+v_u) r0 / v_u (eq. 11), from both h regions that meet there."""
    s = sol(p)
    v, vu, r0 = p[0], p[1], p[3]
    t = s.event_time(2 * m)
    assert s.h(0, t) == s.wall_height(m) == m * (v + vu) * r0 / vu
    if m:
        assert s.h_region(m - 1, 0, t) == s.h_region(m, 0, t) == s.wall_height(m)


@SETTINGS
@given(params, seg, unit)
def test_region_formulas_agree_on_region_boundaries(p, m, u):
    """On every region boundary line the formulas of the two adjacent regions give the same r and h."""
    s = sol(p)
    t_up, t_wall, t_down = (s.event_time(n) for n in (2 * m - 1, 2 * m, 2 * m + 1))
    # t_{2m-1} < t < t_{2m}: uphill line separates wall-r region m / front-r region m, h regions m-1 / m
    t = t_up + u * (t_wall - t_up)
    x = s.uphill_break_x(m, t)
    assert s.front(t) < x < 0
    assert s.r_wall_region(m, x) == s.r_front_region(m, x, t)
    assert s.h_region(m - 1, x, t) == s.h_region(m, x, t)
    # t_{2m} < t < t_{2m+1}: downhill line separates wall-r region m+1 / front-r region m
    t = t_wall + u * (t_down - t_wall)
    x = s.downhill_break_x(m, t)
    assert s.front(t) < x < 0
    assert s.r_wall_region(m + 1, x) == s.r_front_region(m, x, t)
    # the h line v_u (t - t_{2m+2}) starts at the front at t_{2m+1}, where h = 0 in both regions
    xf = s.front(t_down)
    assert s.h_region(m, xf, t_down) == s.h_region(m + 1, xf, t_down) == 0
    # r regions are born/die at the event points
    assert s.r_wall_region(m + 1, xf) == 0 == s.r_front_region(m, xf, t_down)
    assert s.r_front_region(m + 1, xf, t_down) == 0
    assert s.r_front_region(m, 0, t_wall) == p[3] == s.r_wall_region(m + 1, 0)


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6), unit)
def test_profiles_are_continuous_in_x(p, m, u):
    """r and h have no jump at any break line (and h none at the front): |f(b+e) - f(b-e)| <= 2 theta_f e."""
    s = sol(p)
    th = p[2]
    t = t_in_segment(s, m, u)
    pts = lines(s, t)
    for b in pts[1:-1]:
        for e in (F(1, 10 ** 6), F(1, 10 ** 15)):
            assert abs(s.r(b + e, t) - s.r(b - e, t)) <= 2 * th * e
            assert abs(s.h(b + e, t) - s.h(b - e, t)) <= 2 * th * e
    e = F(1, 10 ** 15)
    assert abs(s.h(pts[0] + e, t) - s.h(pts[0] - e, t)) <= 2 * th * e


@SETTINGS
@given(params, st.integers(min_value=1, max_value=12), closed_unit)
def test_profiles_are_continuous_across_event_times(p, n, w):
    """No profile jumps at an event time t_n (front segments, regions and breaks all join up)."""
    s = sol(p)
    v, vu, th = p[0], p[1], p[2]
    tn = s.event_time(n)
    x = w * s.front(tn)
    e = F(1, 10 ** 20)
    rate = 2 * (v + vu) * th  # bounds |r_t| and |h_t| from the PDE, since |r_x|, |h_x| <= theta_f
    for f in (s.r, s.h):
        assert abs(f(x, tn + e) - f(x, tn - e)) <= rate * e
        assert abs(f(x, tn + e) - f(x, tn)) <= rate * e


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6), unit, st.data())
def test_pde_holds_inside_regions(p, m, u, data):
    """Inside every region h_t = -v_u (h_x - theta_f) and r_t - v r_x = v_u (h_x - theta_f), exactly."""
    s = sol(p)
    v, vu, th = p[0], p[1], p[2]
    t = t_in_segment(s, m, u)
    pts = lines(s, t)
    i = data.draw(st.integers(min_value=0, max_value=len(pts) - 2))
    a, b = pts[i], pts[i + 1]
    x = a + data.draw(unit) * (b - a)
    d = min(x - a, b - x, nearby_event_gap(s, t))
    assume(d > 0)
    dl = d / (4 * (1 + v + vu))

    def dt(f):
        return (f(x, t + dl) - f(x, t - dl)) / (2 * dl)

    def dx(f):
        return (f(x + dl, t) - f(x - dl, t)) / (2 * dl)

    hx = dx(s.h)
    assert dt(s.h) == -vu * (hx - th)
    assert dt(s.r) - v * dx(s.r) == vu * (hx - th)
    assert 0 < hx < th  # below repose: grains deposit (docs/model.md §2)
    assert s.r(x, t) > 0 and s.h(x, t) > 0


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6), closed_unit)
def test_mass_is_the_integral_of_r_plus_h(p, m, u):
    """v r0 t equals the exact integral of r + h over [front, 0], split at the characteristic lines."""
    s = sol(p)
    t = t_in_segment(s, m, u)
    pts = lines(s, t)
    total = 0
    for a, b in zip(pts, pts[1:]):
        q1, mid, q3 = (both_profiles(s, a + c * (b - a), t) for c in (F(1, 4), F(1, 2), F(3, 4)))
        assert q1 + q3 == 2 * mid  # linear between lines, so the midpoint rule is exact
        total += (b - a) * mid
    assert total == s.mass(t) == p[0] * p[3] * t


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6), unit)
@example(p=(F(1, 10), F(5, 14), F(1, 10), F(1, 10)), m=5, u=F(7, 37))     # t = t_{2m} exactly
def test_breakpoints_are_the_characteristic_lines(p, m, u):
    """breakpoints(t) lists front, the one live break line, and the wall: those of the Fig. 2 picture;
    at t_{2m} the uphill break is at the wall and the downhill one leaves it, so the line is the wall."""
    s = sol(p)
    t = t_in_segment(s, m, u)
    assert s.breakpoints(t) == lines(s, t)
    at_wall = m >= 1 and t == s.event_time(2 * m)
    assert len(s.breakpoints(t)) == (2 if m == 0 or at_wall else 3)
    if m >= 1:
        assert s.breakpoints(t)[0] == s.front(t) and s.breakpoints(t)[-1] == 0


@SETTINGS
@given(params, seg, unit, unit)
def test_slope_eq12_is_the_slope_of_h(p, m, u, w):
    """On t_{2m-3} < t < t_{2m} the h region m-1 has slope (1 - v/(m(v+v_u))) theta_f (eq. 12)."""
    s = sol(p)
    v, vu, th = p[0], p[1], p[2]
    lo = s.event_time(2 * m - 3) if m >= 2 else s.event_time(0)
    t = lo + u * (s.event_time(2 * m) - lo)
    left = max(s.front(t), s.uphill_break_x(m, t))
    right = min(t - t, s.uphill_break_x(m - 1, t))
    assert left < right
    x = left + w * (right - left)
    e = min(x - left, right - x) / 2
    measured = (s.h(x + e, t) - s.h(x - e, t)) / (2 * e)
    assert measured == s.slope(m) == (1 - v / (m * (v + vu))) * th
    assert s.slope(m) < th


@SETTINGS
@given(params, st.integers(min_value=0, max_value=6), unit)
def test_one_slope_between_t2m_and_t2m1(p, m, u):
    """On t_{2m} < t < t_{2m+1} the whole static profile has the one slope slope(m+1) (text after eq. 12)."""
    s = sol(p)
    t = s.event_time(2 * m) + u * (s.event_time(2 * m + 1) - s.event_time(2 * m))
    xf = s.front(t)
    assert s.h(0, t) - s.h(xf, t) == -xf * s.slope(m + 1)
    assert s.h(xf / 2, t) - s.h(xf, t) == -xf / 2 * s.slope(m + 1)


@SETTINGS
@given(params, st.integers(min_value=0, max_value=5), closed_unit, closed_unit, unit)
def test_invariants_of_model_section5(p, m, u, w, grow):
    """r >= 0, h >= 0, h never decreases in time, static slopes <= theta_f."""
    s = sol(p)
    t = t_in_segment(s, m, u)
    x = w * s.front(t)
    later = t + grow * s.time_scale
    assert s.r(x, t) >= 0 and s.h(x, t) >= 0
    assert s.h(x, later) >= s.h(x, t)
    assert s.r(s.front(t) - s.layer_width, t) == 0
    assert all(0 < s.slope(j) < p[2] for j in range(1, m + 3))


@SETTINGS
@given(params, positive, st.integers(min_value=0, max_value=5), unit, closed_unit)
def test_scaling_laws(p, a, m, u, w):
    """r0 -> a r0 scales x, t, r, h by a; (v, v_u) -> b (v, v_u) divides t by b (docs/model.md §5), exactly."""
    v, vu, th, r0 = p
    s = sol(p)
    sa = PouringSolution(v, vu, th, a * r0)
    sb = PouringSolution(a * v, a * vu, th, r0)
    t = t_in_segment(s, m, u)
    x = w * s.front(t)
    assert sa.event_time(2 * m + 1) == a * s.event_time(2 * m + 1)
    assert sa.front(a * t) == a * s.front(t)
    assert sa.r(a * x, a * t) == a * s.r(x, t) and sa.h(a * x, a * t) == a * s.h(x, t)
    assert sb.event_time(2 * m + 1) == s.event_time(2 * m + 1) / a
    assert sb.front(t / a) == s.front(t)
    assert sb.r(x, t / a) == s.r(x, t) and sb.h(x, t / a) == s.h(x, t)


@SETTINGS
@given(params, st.integers(min_value=1, max_value=5), unit)
def test_agrees_with_boundary_laws_of_model_section3(p, m, u):
    """The oracle obeys docs/model.md §3.1 (wall emits R_x) and 3.2 (regime-B speed and emitted slope)."""
    s = sol(p)
    v, vu, th = p[0], p[1], p[2]
    k = vu / (v + vu)
    t = t_in_segment(s, m, u)
    pts = lines(s, t)
    e = (pts[1] - pts[0]) / 4

    def slopes(x0):
        rx = (s.r(x0 + e, t) - s.r(x0, t)) / e
        hx = (s.h(x0 + e, t) - s.h(x0, t)) / e
        return rx, hx

    rx, hx = slopes(pts[0] + e)  # just behind the front, floor slope g' = 0
    Rx = rx + k * hx
    speed = v * (k * th - Rx) / Rx
    assert speed == s.front_speed(t)
    assert hx == vu * th / (vu - speed)
    e = (pts[-1] - pts[-2]) / 4
    rx, hx = slopes(-2 * e)  # just below the wall
    assert rx + k * hx == k * th + (k * vu / v) * (th - hx)


@SETTINGS
@given(params, st.integers(min_value=0, max_value=4), unit, unit)
def test_float_inputs_give_close_floats(p, m, u, w):
    """Float parameters give floats within 1e-12 (relative to the scale) of the exact values."""
    s = sol(p)
    sf = PouringSolution(*(float(q) for q in p))
    t = t_in_segment(s, m, u)
    x = w * s.front(t)
    tf, xf = float(t), float(x)
    lam, r0, theta_f = s.layer_width, s.r0, s.theta_f
    triples = [  # (float result, exact result, the scale the 1e-12 is relative to)
        (sf.front(tf), s.front(t), (m + 2) * lam),
        (sf.front_speed(tf), s.front_speed(t), s.v),
        (sf.r(xf, tf), s.r(x, t), r0),
        (sf.h(xf, tf), s.h(x, t), s.wall_height(m + 2)),
        (sf.event_time(2 * m + 1), s.event_time(2 * m + 1), s.event_time(2 * m + 1)),
        (sf.wall_height(m), s.wall_height(m), s.wall_height(m + 1)),
        (sf.stall_position(m), s.stall_position(m), (m + 1) * lam),
        (sf.mass(tf), s.mass(t), s.v * r0 * s.event_time(2 * m + 1)),
        (sf.slope(m + 1), s.slope(m + 1), theta_f),
        (sf.layer_width, lam, lam),
        (sf.time_scale, s.time_scale, s.time_scale),
        (sf.k, s.k, 1),
    ]
    assert sf.segment_index(tf) == s.segment_index(t)
    for got, want, scale in triples:
        assert type(got) is float
        assert abs(got - float(want)) <= 1e-12 * float(scale), (got, want)
    assert type(sf.r(float(2 * s.front(t)), tf)) is float  # the zero left of the front too


# ----------------------------------------------------------------------------- long times


@SETTINGS
@given(params)
def test_asymptotics_approach_the_exact_solution(p):
    """At t_{2m} the long-time laws have relative error < 1/m, shrinking once m >= 40.

    (At small m the front's error can pass through zero, so it need not shrink from m = 4 on.)
    """
    s = sol(p)
    th = p[2]
    previous = None
    for m in (4, 40, 400, 4000):
        if m == 40:
            previous = None
        t = s.event_time(2 * m)
        errors = (
            abs(s.front_asymptotic(t) - float(s.front(t))) / abs(float(s.front(t))),
            abs(s.front_speed_asymptotic(t) - float(s.front_speed(t))) / abs(float(s.front_speed(t))),
            abs(s.slope_deficit_asymptotic(t) - float(th - s.slope(m + 1))) / float(th - s.slope(m + 1)),
        )
        assert all(err < 1 / m for err in errors), (m, errors)
        if previous is not None:
            assert all(e1 < e0 for e1, e0 in zip(errors, previous))
        previous = errors


@SETTINGS
@given(params, st.fractions(min_value=F(1, 100), max_value=10 ** 6))
def test_long_time_front_is_negative(p, t):
    """The long-time front is at -sqrt(2 v r0 t/theta_f): negative, like the exact front (not +sqrt)."""
    s = sol(p)
    assert s.front_asymptotic(t) < 0 and s.front(t) < 0
    assert s.front_asymptotic(t) == -math.sqrt(float(2 * p[0] * p[3] * t / p[2]))
    assert s.front_speed_asymptotic(t) < 0 and s.slope_deficit_asymptotic(t) > 0


# ----------------------------------------------------------------------------- documents


def test_slips_in_the_paper_are_listed():
    """The four slips of docs/model.md §4 are listed, each with its correction."""
    slips = analytic.SLIPS_IN_THE_PAPER
    assert len(slips) == 4
    assert "v v_u/(v + 2 v_u)" in slips[0]
    assert "x = v_u (t - t_{2m})" in slips[1] and "x = -v (t - t_{2m})" in slips[1]
    assert "-sqrt(2 v r0 t/theta_f)" in slips[2]
    assert "3-D" in slips[3] and "radial" in slips[3]
    assert "Slips in the paper" in analytic.__doc__
    assert "slip" in PouringSolution.v_d.__doc__


def test_module_imports_nothing_from_the_package():
    """The oracle is independent: it imports only math, fractions, numbers and typing (numpy allowed)."""
    tree = ast.parse(Path(analytic.__file__).read_text())
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, "relative import in analytic.py"
            imported.add(node.module.split(".")[0])
    assert imported <= {"__future__", "math", "fractions", "numbers", "typing", "numpy"}, imported


def test_doctests_pass():
    """The examples in the module's docstrings are correct."""
    result = doctest.testmod(analytic, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 10 and result.failed == 0
