"""QuadraticSurd: exact arithmetic and order in Q(sqrt(d)), checked against 60-digit decimals."""

import math
from decimal import Decimal, getcontext
from fractions import Fraction as F

import pytest
from hypothesis import given, strategies as st

import thickflow_events as tfe
from thickflow_events import surd
from thickflow_events.surd import QuadraticSurd

getcontext().prec = 60

rationals = st.fractions(min_value=-50, max_value=50, max_denominator=40)
D = F(7, 3)


def dec(x):
    """x as a 60-digit decimal."""
    if isinstance(x, QuadraticSurd):
        return dec(x.a) + dec(x.b) * dec(x.d).sqrt()
    return Decimal(x.numerator) / Decimal(x.denominator)


def surds():
    return st.builds(lambda a, b: QuadraticSurd.make(a, b, D), rationals, rationals)


@given(surds(), surds())
def test_arithmetic_agrees_with_decimals(x, y):
    """+, -, * and / give the exact field element whose value the decimals give."""
    tol = Decimal(10) ** -40
    for got, want in ((x + y, dec(x) + dec(y)), (x - y, dec(x) - dec(y)), (x * y, dec(x) * dec(y))):
        assert abs(dec(got) - want) <= tol * (1 + abs(want))
    if y != 0:
        assert abs(dec(x / y) - dec(x) / dec(y)) <= tol * (1 + abs(dec(x) / dec(y)))


@given(surds(), surds())
def test_order_is_exact(x, y):
    """<, == and > agree with the decimals, and a surd part never vanishes into equality."""
    dx, dy = dec(x), dec(y)
    assert (x < y) == (dx < dy) and (x > y) == (dx > dy) and (x == y) == (dx == dy)
    assert (x <= y) == (not x > y)


@given(rationals, rationals)
def test_mixing_with_fractions_is_exact_both_ways(q, p):
    """Fraction op surd and surd op Fraction are exact; a vanishing surd part gives the Fraction back."""
    x = QuadraticSurd(p, F(1), D)
    assert q + x == x + q and (q - x) == -(x - q) and q * x == x * q
    assert (x - QuadraticSurd(F(0), F(1), D)) == p and isinstance(x - QuadraticSurd(F(0), F(1), D), F)
    assert (q < x) == (dec(q) < dec(x)) and (x != q)


def test_an_irrational_number_equals_no_float():
    """No float equals an irrational number, so a float comparison cannot pass for an exact one."""
    x = QuadraticSurd(F(0), F(1), F(2))
    assert x != float(x) and float(x) == pytest.approx(2 ** 0.5)
    assert x + 0.5 == pytest.approx(2 ** 0.5 + 0.5)          # with a float: a float


def test_float_of_a_surd_whose_radicand_is_beyond_floats():
    """float() stays right when d alone would overflow a float: b sqrt(d) is taken as sqrt(b^2 d)."""
    x = QuadraticSurd(F(1, 3), F(1, 10**200), F(10**400 * 2))
    assert float(x) == pytest.approx(1 / 3 + 2 ** 0.5)


def test_two_fields_do_not_mix():
    """A number of Q(sqrt 2) and one of Q(sqrt 3) in one operation: refused, naming float mode."""
    with pytest.raises(tfe.UnsupportedRegimeError, match="float mode"):
        QuadraticSurd(F(0), F(1), F(2)) + QuadraticSurd(F(0), F(1), F(3))


def test_text_round_trip():
    """str() and parse() are inverse, and the text is 'a+b*sqrt(d)'."""
    x = QuadraticSurd(F(-3, 4), F(-5, 7), F(11, 2))
    assert str(x) == "-3/4-5/7*sqrt(11/2)"
    assert QuadraticSurd.parse(str(x), F) == x
    with pytest.raises(ValueError):
        QuadraticSurd.parse("1/2", F)


def test_a_run_takes_back_the_exact_surd_times_and_places_it_gives():
    """An event time a + b sqrt(d) of a run born by a ramp goes back into run_until and an event
    place into r(x) and h(x) exactly: a second run stopped there has processed exactly the events
    up to it and has the same profiles; a float run takes the surd as its float."""
    import thickflow_events as tfe
    m = tfe.ThickFlow(F(3, 10), 1, F(1, 2))
    ref = tfe.Simulation(m, inflow=[(0, 0), (1, 1)])
    events = [ref.step() for _ in range(2)]
    when, where = events[1].time, events[1].x
    assert isinstance(when, QuadraticSurd) and ref.time == when
    again = tfe.Simulation(m, inflow=[(0, 0), (1, 1)])
    again.run_until(when)
    assert again.time == when and again.event_count == 2
    assert again.profiles() == ref.profiles()
    x = where / 2 if where else -when / 10
    assert again.r(x) == ref.r(x) and again.h(x) == ref.h(x) and again.r(x) > 0
    floats = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), inflow=[(0, 0), (1, 1)])
    floats.run_until(when)                           # (its second event may fall a rounding later)
    assert floats.time == float(when) and isinstance(floats.time, float)


@pytest.mark.parametrize("scale", [10**6, 10**10, 10**40])
def test_the_float_of_a_surd_whose_terms_cancel_keeps_its_precision(scale):
    """a + b sqrt(d) with a and b sqrt(d) nearly equal and opposite: its float is the correctly
    rounded value (to 1 ulp, against 80-digit decimals), where adding the floats of the two terms
    loses the digits they share."""
    getcontext().prec = 120
    a = F(int(Decimal(scale) * Decimal(2).sqrt())) + F(1, 3)
    b = F(-scale)
    x = QuadraticSurd(a, b, 2)
    true = Decimal(a.numerator) / Decimal(a.denominator) + Decimal(b.numerator) * Decimal(2).sqrt()
    assert abs(Decimal(float(x)) - true) <= abs(true) * Decimal(2) ** -52
    naive = float(a) - float(-b) * 2 ** 0.5
    assert abs(Decimal(naive) - true) > abs(true) * Decimal(2) ** -40, "the case is not one that cancels"


# --- the sign read off floats first --------------------------------------------------------------

def _exact_sign(a, c, b, e, d):
    """The sign of (a - c) + (b - e) sqrt(d), in rationals alone (squares compared)."""
    p, q = a - c, b - e
    if p >= 0 and q >= 0:
        return (p > 0 or q > 0) - 0
    if p <= 0 and q <= 0:
        return -1 if (p < 0 or q < 0) else 0
    return (1 if p > 0 else -1) if p * p > q * q * d else (1 if q > 0 else -1)


def _convergents(d, n):
    """The first n continued-fraction convergents p/q of sqrt(d) (d a non-square integer):
    rationals as close to sqrt(d) as their size allows, the hardest signs there are."""
    a0 = int(math.isqrt(d))
    m, den, a = 0, 1, a0
    p0, p1, q0, q1 = 1, a0, 0, 1
    out = [F(p1, q1)]
    while len(out) < n:
        m = den * a - m
        den = (d - m * m) // den
        a = (a0 + m) // den
        p0, p1, q0, q1 = p1, a * p1 + p0, q1, a * q1 + q0
        out.append(F(p1, q1))
    return out


big = st.builds(lambda n, k, s: F(n, k) * F(10) ** s, st.integers(-10**40, 10**40),
                st.integers(1, 10**40), st.integers(-320, 320))


@given(big, big, big, big, st.sampled_from([F(2), F(3), F(7, 3), F(10**15 + 37), F(1, 5)]))
def test_the_sign_read_off_floats_is_the_exact_one_or_none(a, c, b, e, d):
    """Over rationals of 40 digits from 1e-360 to 1e360 (beyond floats both ways), the sign read
    off floats is the exact one whenever it gives one."""
    sign = surd._float_sign(a, c, b, e, d)
    assert sign == 0 or sign == _exact_sign(a, c, b, e, d)


@given(big, big, big, big, st.sampled_from([F(2), F(3), F(7, 3), F(10**15 + 37), F(1, 5)]))
def test_the_sign_in_integers_is_the_one_in_rationals(a, c, b, e, d):
    """The fallback compares squares in integers, without reducing: the sign of rational arithmetic."""
    if b != e:
        assert surd._exact_sign(a, c, b, e, d) == _exact_sign(a, c, b, e, d)
    assert surd._exact_sign(a, 0, b, 0, d) == _exact_sign(a, 0, b, 0, d) or b == 0


@pytest.mark.parametrize("d", [2, 3, 5, 7, 11, 13, 1000003])
def test_near_cancellation_is_left_to_rationals_and_the_order_stays_exact(d):
    """Along the convergents p/q of sqrt(d), p/q - sqrt(d) shrinks to far below the rounding of
    floats: there the floats give no sign, the rationals do, and every comparison is exact.
    Control: floats alone tie or give the wrong order for many of them."""
    root = QuadraticSurd.root(F(d))
    wrong = 0
    for x in _convergents(d, 40):
        exact = _exact_sign(x, 0, F(0), root.b, root.d)
        assert exact != 0
        sign = surd._float_sign(x, 0, F(0), root.b, root.d)
        assert sign in (0, exact)
        assert (x > root) == (exact > 0) and (x < root) == (exact < 0)
        assert (root - x > 0) == (exact < 0) and (QuadraticSurd(x, F(1), root.d) > root + x) is False
        fa, fb = float(x), float(root.b) * math.sqrt(float(root.d))
        if (fa > fb) - (fa < fb) != exact:            # floats alone: a tie or the wrong order
            wrong += 1
            assert sign == 0
    assert wrong > 10


def test_the_sign_read_off_floats_leaves_exact_runs_as_they_were():
    """An exact run in Q(sqrt(d)) (a zone born by a ramp from 0) gives the same events to the
    last digit with the float reading of signs as with rationals alone (control: the run is in
    Q(sqrt(d)), so its comparisons went through it)."""
    def run(fast):
        old = surd._float_sign
        if not fast:
            surd._float_sign = lambda *args: 0
        try:
            sim = tfe.Simulation(tfe.ThickFlow(F(1), F(1), F(10)), inflow=[(0, 0), (F(1, 2), 1), (4, F(1, 3)), (6, 0)])
            return [(e.kind, e.time, e.x) for e in (sim.step() for _ in range(60)) if e is not None]
        finally:
            surd._float_sign = old
    fast, slow = run(True), run(False)
    assert any(isinstance(t, QuadraticSurd) for _, t, _ in fast)
    assert fast == slow
