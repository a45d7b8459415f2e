"""Stratigraphy: the isochrones h(., t_k) buried in the pile are the engine's exact profiles."""

from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st

import thickflow_events as tfe
from conftest import paper_parameters
from thickflow_events.analytic import PouringSolution
from thickflow_events.stratigraphy import stratigraphy

V, V_U, THETA, R0 = Fraction(3, 10), Fraction(1), Fraction(1, 2), Fraction(1)


def paper_sim(**kw):
    return tfe.Simulation(tfe.ThickFlow(V, V_U, THETA, **kw), r0=R0)


def sample_points(*profiles):
    """Every breakpoint of the profiles, the midpoints between them, and points beyond both ends."""
    xs = sorted({x for f in profiles for x in f.breakpoints} | {Fraction(0)})
    mids = [(a + b) / 2 for a, b in zip(xs, xs[1:])]
    return xs + mids + [xs[0] - 1]


def test_isochrones_are_exact_and_equal_the_closed_form():
    """Each isochrone is an exact PiecewiseLinear equal to PouringSolution.h(x, t_k) everywhere."""
    sol = PouringSolution(V, V_U, THETA, R0)
    times = [sol.event_time(n) for n in range(1, 9)] + [Fraction(7, 3), Fraction(101, 2)]
    isochrones = stratigraphy(paper_sim(), times)
    assert len(isochrones) == len(times)
    for t, h in zip(times, isochrones):
        assert isinstance(h, tfe.PiecewiseLinear) and h.is_exact
        for x in sample_points(h):
            value = h(x)
            assert isinstance(value, Fraction)
            assert value == sol.h(x, t), (x, t)


def test_isochrones_are_ordered_in_time():
    """h(., t_j) >= h(., t_i) everywhere for t_j > t_i: grains at rest are never eroded."""
    times = sorted(Fraction(n * n, 3) for n in range(1, 16))
    isochrones = stratigraphy(paper_sim(), times)
    for early, late in zip(isochrones, isochrones[1:]):
        assert (late - early).min() >= 0
    assert isochrones[-1] != isochrones[0]


def test_results_follow_the_order_of_the_times_given():
    """result[i] is h(., times[i]) even when the times are not sorted; sim ends at the largest time."""
    sim = paper_sim()
    times = [Fraction(30), Fraction(5), Fraction(12), Fraction(5)]
    got = stratigraphy(sim, times)
    expected = stratigraphy(paper_sim(), sorted(set(times)))
    by_time = dict(zip(sorted(set(times)), expected))
    assert got == [by_time[t] for t in times]
    assert sim.time == 30


def test_stall_isochrones_end_at_the_stall_positions():
    """The isochrone of the m-th stall time t_{2m-1} ends on the floor at -m lambda (eq. 8): the layers."""
    sol = PouringSolution(V, V_U, THETA, R0)
    times = [sol.event_time(2 * m - 1) for m in range(1, 7)]
    for m, h in enumerate(stratigraphy(paper_sim(), times), start=1):
        assert h.breakpoints[0] == -m * sol.layer_width
        assert h(-m * sol.layer_width) == 0 and h(-m * sol.layer_width + sol.layer_width / 2) > 0


def test_a_float_time_in_an_exact_run_raises_and_leaves_the_sim_alone():
    """A float among the times raises TypeError naming it, before the simulation moves."""
    sim = paper_sim()
    with pytest.raises(TypeError, match=r"times\[1\] is a float"):
        stratigraphy(sim, [Fraction(3), 2.5])
    assert sim.time == 0 and sim.event_count == 0


def test_a_time_before_now_raises_and_leaves_the_sim_alone():
    """A time before sim.time raises ValueError (the engine's), and the simulation stays where it was."""
    sim = paper_sim()
    sim.run_until(Fraction(10))
    with pytest.raises(ValueError, match="before the current time"):
        stratigraphy(sim, [Fraction(20), Fraction(9)])
    assert sim.time == 10


def test_float_mode_gives_float_isochrones_close_to_the_exact_ones():
    """A float run gives float isochrones within rounding of the exact ones; NaN is refused."""
    times = [Fraction(5), Fraction(40), Fraction(90)]
    exact = stratigraphy(paper_sim(), times)
    floats = stratigraphy(paper_sim(exact=False), [float(t) for t in times])
    for e, f in zip(exact, floats):
        assert not f.is_exact
        for x in sample_points(e):
            assert f(float(x)) == pytest.approx(float(e(x)), rel=1e-9, abs=1e-12)
    with pytest.raises(ValueError, match=r"times\[0\]"):
        stratigraphy(paper_sim(exact=False), [float("nan")])


def test_no_times_gives_no_isochrones():
    """An empty list of times returns an empty list and does not move the simulation."""
    sim = paper_sim()
    assert stratigraphy(sim, []) == [] and sim.time == 0


@settings(max_examples=25)
@given(paper_parameters(), st.lists(st.fractions(min_value=0, max_value=60, max_denominator=7), min_size=1, max_size=5))
def test_isochrones_equal_the_closed_form_for_any_parameters(params, times):
    """For rational parameters and times, every isochrone equals PouringSolution.h at its vertices."""
    v, v_u, theta_f, r0 = params
    sol = PouringSolution(v, v_u, theta_f, r0)
    sim = tfe.Simulation(tfe.ThickFlow(v, v_u, theta_f), r0=r0)
    for t, h in zip(times, stratigraphy(sim, times)):
        for x in sample_points(h):
            assert h(x) == sol.h(x, t)
