"""Tests for thickflow_events.piecewise.PiecewiseLinear."""

import math
import pickle
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from thickflow_events.piecewise import PiecewiseLinear

F = Fraction


# ---------------------------------------------------------------------------
# an independent, naive reference implementation used by the property tests
# ---------------------------------------------------------------------------

def _normalise(points):
    return [(p[0], p[1], p[1]) if len(p) == 2 else tuple(p) for p in points]


def ref_right(points, x):
    """Right limit at x of the function defined by raw ``points`` (linear scan)."""
    pts = _normalise(points)
    if x < pts[0][0]:
        return pts[0][1]
    for (x0, _, y0), (x1, y1, _) in zip(pts, pts[1:]):
        if x0 <= x < x1:
            return y0 + (y1 - y0) * F(x - x0) / (x1 - x0)
    return pts[-1][2]


def ref_left(points, x):
    """Left limit at x of the function defined by raw ``points`` (linear scan)."""
    pts = _normalise(points)
    if x <= pts[0][0]:
        return pts[0][1]
    for (x0, _, y0), (x1, y1, _) in zip(pts, pts[1:]):
        if x0 < x <= x1:
            return y0 + (y1 - y0) * F(x - x0) / (x1 - x0)
    return pts[-1][2]


# ---------------------------------------------------------------------------
# strategies
# ---------------------------------------------------------------------------

coords = st.fractions(min_value=-10, max_value=10, max_denominator=12)
small = st.fractions(min_value=-3, max_value=3, max_denominator=2)


@st.composite
def raw_points(draw, min_size=1, max_size=7):
    """A list of (x, y) / (x, yl, yr) tuples with ascending x, often degenerate."""
    xs = sorted(set(draw(st.lists(coords, min_size=min_size, max_size=max_size))))
    assume(len(xs) >= min_size)
    values = st.one_of(small, coords)  # small values make flat/collinear runs likely
    pts = []
    for x in xs:
        if draw(st.integers(0, 3)) == 0:
            pts.append((x, draw(values), draw(values)))
        else:
            pts.append((x, draw(values)))
    return pts


@st.composite
def exact_functions(draw):
    """A random exact PiecewiseLinear (sometimes a constant)."""
    if draw(st.integers(0, 9)) == 0:
        return PiecewiseLinear([], constant=draw(coords))
    return PiecewiseLinear(draw(raw_points()))


# ---------------------------------------------------------------------------
# evaluation
# ---------------------------------------------------------------------------

def test_exact_evaluation_returns_exact_fraction():
    """Fractions in give the exact Fraction value out, never a float."""
    f = PiecewiseLinear([(0, 0), (2, F(1, 2))])
    v = f(F(1, 3))
    assert isinstance(v, Fraction)
    assert v == F(1, 12)


def test_int_points_interpolate_exactly():
    """A function defined by ints interpolates to an exact Fraction (no int division to float)."""
    f = PiecewiseLinear([(0, 0), (3, 1)])
    v = f(1)
    assert isinstance(v, (int, Fraction)) and not isinstance(v, bool)
    assert v == F(1, 3)


def test_extensions_are_constant():
    """Left of the first point the value is its left value; right of the last, its right value."""
    f = PiecewiseLinear([(0, 5, 1), (1, 2, 7)])
    assert f(-100) == 5
    assert f(100) == 7
    assert f(F(1, 2)) == F(3, 2)


def test_call_returns_right_limit_at_jump():
    """At a jump, f(x) is the right-hand limit f(x+)."""
    f = PiecewiseLinear([(0, 0), (1, 1, 3), (3, 0)])
    assert f(1) == 3


def test_left_and_right_limits_at_jump():
    """left() and right() give the two one-sided limits at a jump, including at an end jump."""
    f = PiecewiseLinear([(0, 0), (1, 1, 3), (3, 0, 9)])
    assert (f.left(1), f.right(1)) == (1, 3)
    assert (f.left(3), f.right(3)) == (0, 9)
    assert f.left(2) == f.right(2) == F(3, 2)


def test_float_into_exact_function_raises_typeerror():
    """Evaluating an exact function at a float raises TypeError suggesting Fraction('<value>')."""
    f = PiecewiseLinear([(0, 0), (2, F(1, 2))])
    with pytest.raises(TypeError, match=r"Fraction\('2\.5'\)"):
        f(2.5)
    with pytest.raises(TypeError, match="exact"):
        f(np.float64(0.25))
    with pytest.raises(TypeError, match="Fraction"):
        f.left(1.0)


def test_float_function_accepts_floats():
    """A float-defined function evaluates at floats and returns floats."""
    f = PiecewiseLinear([(0.0, 0.0), (2.0, 1.0)])
    v = f(0.5)
    assert isinstance(v, float) and v == 0.25


def test_numpy_float_array_matches_scalar_evaluation():
    """Vectorised evaluation of a float array is float64, keeps the shape and agrees with scalars (right limits)."""
    f = PiecewiseLinear([(0, 0), (1, 1, 3), (F(5, 2), -1)])
    xs = np.array([[-1.0, 0.0, 0.5], [1.0, 1.75, 4.0]])
    out = f(xs)
    assert isinstance(out, np.ndarray) and out.dtype == np.float64
    assert out.shape == xs.shape
    expected = [[float(f(F(v))) for v in row] for row in xs.tolist()]
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-12)
    assert out[1, 0] == 3.0  # right limit at the jump


def test_numpy_int_array_returns_float64():
    """An int array is sampled in float64 too."""
    f = PiecewiseLinear([(0, 0), (2, 1)])
    out = f(np.arange(4))
    assert out.dtype == np.float64
    np.testing.assert_array_equal(out, [0.0, 0.5, 1.0, 1.0])


def test_object_array_evaluates_exactly():
    """An object array of Fractions gives an object array of exact values."""
    f = PiecewiseLinear([(0, 0), (3, 1)])
    out = f(np.array([F(1, 2), 1, 3], dtype=object))
    assert out.dtype == object
    assert list(out) == [F(1, 6), F(1, 3), 1]
    assert all(isinstance(v, (int, Fraction)) for v in out)


def test_non_number_argument_rejected():
    """Strings and bools are not valid evaluation points."""
    f = PiecewiseLinear([(0, 0), (3, 1)])
    with pytest.raises(TypeError):
        f("1")
    with pytest.raises(TypeError):
        f(True)


# ---------------------------------------------------------------------------
# slopes and integrals
# ---------------------------------------------------------------------------

def test_slope_right_and_left_sides():
    """slope() is the right derivative by default and the left one with side='left'; 0 outside."""
    f = PiecewiseLinear([(0, 0), (2, 1), (3, 0)])
    assert f.slope(2) == -1
    assert f.slope(2, side="left") == F(1, 2)
    assert f.slope(0, side="left") == 0
    assert f.slope(0) == F(1, 2)
    assert f.slope(3) == 0
    assert f.slope(3, side="left") == -1
    assert f.slope(F(5, 2), side="left") == f.slope(F(5, 2)) == -1


def test_slope_rejects_bad_side():
    """An unknown side is a ValueError."""
    with pytest.raises(ValueError):
        PiecewiseLinear([(0, 0), (1, 1)]).slope(0, side="up")


def test_slopes_lists_finite_pieces():
    """slopes() has one exact entry per piece between consecutive breakpoints."""
    f = PiecewiseLinear([(0, 0), (3, 1), (4, 1, 0), (5, 2)])
    assert f.slopes() == (F(1, 3), 0, 2)


def test_integral_exact_ignores_jumps():
    """The integral is exact and a jump contributes nothing."""
    f = PiecewiseLinear([(0, 0), (1, 1, 3), (3, 0)])
    assert f.integral() == F(7, 2)
    assert f.integral(0, 1) == F(1, 2)
    assert f.integral(1, 3) == 3


def test_integral_partial_ranges_and_extensions():
    """Bounds inside pieces and outside the breakpoints use the interpolated and constant values."""
    f = PiecewiseLinear([(0, 0), (2, 2)])
    assert f.integral(F(1, 2), 1) == F(3, 8)
    assert f.integral(-1, 0) == 0
    assert f.integral(2, 5) == 6
    assert f.integral(-1, 3) == 4


def test_integral_reversed_bounds_negate():
    """integral(b, a) == -integral(a, b)."""
    f = PiecewiseLinear([(0, 1), (2, 3, 0), (4, 5)])
    assert f.integral(3, F(1, 3)) == -f.integral(F(1, 3), 3) != 0


def test_integral_of_constant():
    """A constant function integrates to 0 with default bounds and to c*(b-a) otherwise."""
    c = PiecewiseLinear([], constant=F(3, 2))
    assert c.integral() == 0
    assert c.integral(1, 5) == 6
    with pytest.raises(ValueError):
        c.integral(1)


def test_integral_float_bound_into_exact_raises():
    """Integration bounds obey the float-into-exact rule."""
    with pytest.raises(TypeError, match="Fraction"):
        PiecewiseLinear([(0, 0), (2, 2)]).integral(0, 0.5)


# ---------------------------------------------------------------------------
# canonical form and equality
# ---------------------------------------------------------------------------

def test_collinear_point_is_dropped_and_equal():
    """Inserting a collinear interior point gives an equal function with equal hash."""
    f = PiecewiseLinear([(0, 0), (3, 1)])
    g = PiecewiseLinear([(0, 0), (1, F(1, 3)), (3, 1)])
    assert g.breakpoints == (0, 3)
    assert f == g and hash(f) == hash(g)


def test_flat_end_point_is_dropped():
    """An end point whose outer piece is flat and continues the extension is dropped."""
    f = PiecewiseLinear([(0, 1), (1, 1), (2, 3)])
    assert f.points == ((1, 1, 1), (2, 3, 3))
    g = PiecewiseLinear([(0, 1), (1, 3), (2, 3)])
    assert g.breakpoints == (0, 1)


def test_jump_and_kink_points_are_kept():
    """Points with a jump or a slope change survive canonicalisation."""
    f = PiecewiseLinear([(0, 0), (1, 1, 2), (2, 3), (3, 3)])
    assert f.breakpoints == (0, 1, 2)
    assert PiecewiseLinear([(0, 1, 2)]).breakpoints == (0,)


def test_flat_function_becomes_constant():
    """A function without any needed breakpoint is stored as a constant."""
    f = PiecewiseLinear([(0, 2), (1, 2), (5, 2)])
    assert f.points == () and f.breakpoints == ()
    assert f == PiecewiseLinear([], constant=2)
    assert f.constant_left == f.constant_right == 2


def test_different_functions_are_not_equal():
    """Functions that differ anywhere (even only in one jump value) compare unequal."""
    f = PiecewiseLinear([(0, 0), (1, 1, 2)])
    assert f != PiecewiseLinear([(0, 0), (1, 1, 3)])
    assert f != PiecewiseLinear([(0, 0), (1, 1)])
    assert PiecewiseLinear([], constant=1) != PiecewiseLinear([], constant=2)
    assert f != "not a function"


def test_exact_and_float_equal_values_compare_equal():
    """Equal numbers under == make equal functions with equal hashes across int/float."""
    f = PiecewiseLinear([(0, 0), (1, F(1, 2))])
    g = PiecewiseLinear([(0.0, 0.0), (1.0, 0.5)])
    assert f == g and hash(f) == hash(g)
    assert f.is_exact and not g.is_exact


# ---------------------------------------------------------------------------
# properties, repr, immutability, pickling
# ---------------------------------------------------------------------------

def test_accessor_properties():
    """points, breakpoints, jumps and the extension constants report the canonical data."""
    f = PiecewiseLinear([(0, 4), (1, 1, 2), (2, 0, 5)])
    assert f.points == ((0, 4, 4), (1, 1, 2), (2, 0, 5))
    assert f.breakpoints == (0, 1, 2)
    assert f.jumps == (1, 2)
    assert (f.constant_left, f.constant_right) == (4, 5)


def test_repr_round_trips():
    """eval(repr(f)) reconstructs an equal function."""
    for f in (PiecewiseLinear([(0, 0), (1, F(1, 2), 3)]),
              PiecewiseLinear([], constant=F(-2, 3))):
        assert eval(repr(f), {"PiecewiseLinear": PiecewiseLinear, "Fraction": Fraction}) == f


def test_immutable():
    """Assigning or deleting attributes raises AttributeError; there is no __dict__."""
    f = PiecewiseLinear([(0, 0), (1, 1)])
    with pytest.raises(AttributeError):
        f._xs = (5,)
    with pytest.raises(AttributeError):
        f.new_attribute = 1
    with pytest.raises(AttributeError):
        del f._xs
    assert not hasattr(f, "__dict__")
    assert f(1) == 1


def test_pickle_round_trip():
    """Pickling preserves the function."""
    f = PiecewiseLinear([(0, 0), (1, F(1, 3), 2)])
    assert pickle.loads(pickle.dumps(f)) == f


# ---------------------------------------------------------------------------
# validation
# ---------------------------------------------------------------------------

def test_non_ascending_x_names_index_and_values():
    """Non-ascending (or repeated) x raises ValueError naming the index and both x values."""
    with pytest.raises(ValueError, match=r"point 2.*x=1.*point 1.*x=3"):
        PiecewiseLinear([(0, 0), (3, 1), (1, 2)])
    with pytest.raises(ValueError, match="ascending"):
        PiecewiseLinear([(0, 0), (0, 1)])


def test_bad_tuple_length_raises_valueerror():
    """A point with other than 2 or 3 entries raises ValueError naming its index."""
    with pytest.raises(ValueError, match="point 1"):
        PiecewiseLinear([(0, 0), (1, 2, 3, 4)])
    with pytest.raises(ValueError, match="point 0"):
        PiecewiseLinear([(0,)])


def test_bool_coordinate_raises_typeerror():
    """bool is rejected as a coordinate even though it is an int subclass."""
    with pytest.raises(TypeError, match="bool"):
        PiecewiseLinear([(0, True)])
    with pytest.raises(TypeError, match="bool"):
        PiecewiseLinear([(False, 1)])


def test_non_number_coordinate_raises_typeerror():
    """Non-real coordinates (str, complex) raise TypeError."""
    with pytest.raises(TypeError):
        PiecewiseLinear([(0, "1")])
    with pytest.raises(TypeError):
        PiecewiseLinear([(0, 1j)])


def test_constant_argument_rules():
    """No points requires constant=; points plus constant= is rejected."""
    with pytest.raises(ValueError):
        PiecewiseLinear([])
    with pytest.raises(ValueError):
        PiecewiseLinear([(0, 1)], constant=1)
    assert PiecewiseLinear([], constant=F(1, 2))(7) == F(1, 2)


def test_non_finite_values_rejected():
    """inf and nan cannot define a function."""
    with pytest.raises(ValueError):
        PiecewiseLinear([(0.0, math.inf)])
    with pytest.raises(ValueError):
        PiecewiseLinear([(math.nan, 0.0)])


def test_numpy_scalars_are_normalised():
    """numpy integer coordinates are stored as exact Python ints."""
    f = PiecewiseLinear([(np.int64(0), np.int64(0)), (np.int64(3), np.int64(1))])
    assert f.is_exact
    assert type(f.breakpoints[1]) is int
    assert f(1) == F(1, 3)


# ---------------------------------------------------------------------------
# arithmetic
# ---------------------------------------------------------------------------

def test_add_merges_breakpoints():
    """f + g is evaluated on the union of breakpoints, jumps included."""
    f = PiecewiseLinear([(0, 0), (2, 2)])
    g = PiecewiseLinear([(1, 0, 1), (3, 0)])
    h = f + g
    assert h.breakpoints == (0, 1, 2, 3)
    assert (h.left(1), h.right(1)) == (1, 2)
    assert h(F(5, 2)) == 2 + F(1, 4)
    assert h(10) == 2


def test_sub_and_neg():
    """f - g and -f are pointwise; f - f is the zero constant."""
    f = PiecewiseLinear([(0, 0), (1, 1, 3), (3, 0)])
    g = PiecewiseLinear([(0, 1), (2, 0)])
    assert (f - g)(F(1, 2)) == f(F(1, 2)) - g(F(1, 2)) == -F(1, 4)
    assert (-f)(2) == -F(3, 2)
    assert f - f == PiecewiseLinear([], constant=0)


def test_scalar_arithmetic():
    """Adding, subtracting and multiplying by exact scalars works from both sides."""
    f = PiecewiseLinear([(0, 0), (2, 1)])
    assert (f + 1)(1) == (1 + f)(1) == F(3, 2)
    assert (f - 1)(1) == -F(1, 2)
    assert (1 - f)(1) == F(1, 2)
    assert (f * 3)(1) == (3 * f)(1) == F(3, 2)
    assert (F(2, 3) * f)(2) == F(2, 3)
    assert 0 * f == PiecewiseLinear([], constant=0)


def test_float_scalar_with_exact_function_raises():
    """A float scalar combined with an exact function raises TypeError instead of losing exactness."""
    f = PiecewiseLinear([(0, 0), (2, 1)])
    with pytest.raises(TypeError, match="Fraction"):
        f + 0.5
    with pytest.raises(TypeError, match="Fraction"):
        0.5 * f
    with pytest.raises(TypeError):
        np.float64(2) * f


def test_exact_plus_float_function_raises_but_float_arithmetic_works():
    """Exact and float functions do not mix; float functions combine as floats."""
    f = PiecewiseLinear([(0, 0), (2, 1)])
    g = f.to_float()
    with pytest.raises(TypeError):
        f + g
    h = g + 0.5 * g
    assert not h.is_exact and h(1.0) == pytest.approx(0.75)


def test_product_of_functions_unsupported():
    """f * g is not piecewise linear and raises TypeError."""
    f = PiecewiseLinear([(0, 0), (2, 1)])
    with pytest.raises(TypeError):
        f * f


# ---------------------------------------------------------------------------
# extrema
# ---------------------------------------------------------------------------

def test_min_max_use_one_sided_values_and_extensions():
    """min/max consider both sides of every jump and the constant extensions."""
    f = PiecewiseLinear([(0, 1), (1, 2, -5), (2, 4, 0)])
    assert f.min() == -5
    assert f.max() == 4
    g = PiecewiseLinear([(0, 7), (1, 3)])
    assert (g.min(), g.max()) == (3, 7)
    assert PiecewiseLinear([], constant=F(1, 3)).max() == F(1, 3)


# ---------------------------------------------------------------------------
# property-based tests
# ---------------------------------------------------------------------------

FAST = settings(max_examples=40, deadline=None)


@FAST
@given(raw_points(), coords)
def test_prop_canonical_form_preserves_the_function(points, x):
    """Canonicalisation never changes either one-sided value anywhere."""
    f = PiecewiseLinear(points)
    for t in [x] + [p[0] for p in points]:
        assert f.right(t) == ref_right(points, t)
        assert f.left(t) == ref_left(points, t)


@FAST
@given(exact_functions())
def test_prop_canonicalisation_idempotent(f):
    """Rebuilding from the canonical points reproduces exactly the same points."""
    if f.points:
        g = PiecewiseLinear(f.points)
    else:
        g = PiecewiseLinear([], constant=f.constant_left)
    assert g.points == f.points and g == f and hash(g) == hash(f)


@FAST
@given(exact_functions(), coords)
def test_prop_inserting_point_on_function_gives_equal(f, x):
    """Adding a breakpoint (x, f(x-), f(x+)) that lies on the function gives an equal function."""
    assume(x not in f.breakpoints)
    pts = sorted(f.points + ((x, f.left(x), f.right(x)),))
    g = PiecewiseLinear(pts)
    assert g == f and hash(g) == hash(f)


@FAST
@given(exact_functions(), coords, coords, coords)
def test_prop_integral_additive(f, a, b, c):
    """integral(a, b) + integral(b, c) == integral(a, c), exactly."""
    assert f.integral(a, b) + f.integral(b, c) == f.integral(a, c)
    assert f.integral(a, b) == -f.integral(b, a)


@FAST
@given(exact_functions(), exact_functions(), coords, coords)
def test_prop_integral_linear(f, g, a, b):
    """The integral of f + 2g is the integral of f plus twice that of g."""
    assert (f + 2 * g).integral(a, b) == f.integral(a, b) + 2 * g.integral(a, b)


@FAST
@given(raw_points(min_size=2), st.integers(0, 5))
def test_prop_integral_matches_trapezoid_reference(points, _):
    """Default-bound integral equals the trapezoid sum over the raw definition's span."""
    pts = _normalise(points)
    expected = sum((x1 - x0) * (y0 + y1) / 2
                   for (x0, _, y0), (x1, y1, _) in zip(pts, pts[1:]))
    f = PiecewiseLinear(points)
    assert f.integral(pts[0][0], pts[-1][0]) == expected


@FAST
@given(exact_functions(), exact_functions(), coords)
def test_prop_sum_is_pointwise(f, g, x):
    """(f+g) and (f-g) equal the pointwise sum/difference at random x and at all breakpoints, both limits."""
    s, d = f + g, f - g
    for t in (x,) + f.breakpoints + g.breakpoints:
        assert s(t) == f(t) + g(t)
        assert s.left(t) == f.left(t) + g.left(t)
        assert d.right(t) == f.right(t) - g.right(t)
        assert d.left(t) == f.left(t) - g.left(t)


@FAST
@given(exact_functions(), coords, coords)
def test_prop_scalar_multiple_is_pointwise(f, a, x):
    """(a*f)(x) == a*f(x) on both sides."""
    h = a * f
    assert h(x) == a * f(x)
    assert h.left(x) == a * f.left(x)


@FAST
@given(exact_functions(), st.lists(st.floats(-12, 12, allow_nan=False), min_size=1, max_size=10))
def test_prop_float_array_close_to_exact(f, samples):
    """Vectorised float64 sampling agrees with exact evaluation within 1e-9 away from breakpoints."""
    assume(all(abs(F(s) - b) > F(1, 10**6) for s in samples for b in f.breakpoints))
    out = f(np.array(samples))
    for s, v in zip(samples, out):
        exact = f(F(s))
        assert abs(v - float(exact)) <= 1e-9 * (1 + abs(float(exact)))


@FAST
@given(exact_functions())
def test_prop_float_array_right_limit_at_breakpoints(f):
    """At (float-representable) breakpoints vectorised evaluation gives the right limit."""
    bps = [b for b in f.breakpoints if F(float(b)) == b]
    out = f(np.array(bps, dtype=float))
    for b, v in zip(bps, out):
        assert abs(v - float(f.right(b))) <= 1e-9 * (1 + abs(float(f.right(b))))


@FAST
@given(exact_functions(), coords)
def test_prop_min_max_bound_the_function(f, x):
    """min() <= every one-sided value <= max(), and both are attained by some one-sided value."""
    values = [f.left(x), f.right(x)]
    for b in f.breakpoints:
        values += [f.left(b), f.right(b)]
    lo, hi = f.min(), f.max()
    assert all(lo <= v <= hi for v in values)
    attained = {f.constant_left, f.constant_right}
    for _, a, b in f.points:
        attained |= {a, b}
    assert lo in attained and hi in attained


@FAST
@given(exact_functions(), coords)
def test_prop_slope_consistent_with_values(f, x):
    """The right slope at x predicts f just to the right of x within the same piece."""
    nxt = [b for b in f.breakpoints if b > x]
    h = (nxt[0] - x) / 2 if nxt else F(1)
    assert f(x + h) == f(x) + f.slope(x) * h
