"""The exact profiles r(x) and h(x) rebuilt from the state, and the mass they hold.

Inside a zone, h comes from the uphill family and r = R - k h from both (docs/model.md §2); between
zones and below the lowest one the pile is static: the ground, with the trails that tails and
retreating fronts have laid but not yet written.

>>> from fractions import Fraction
>>> import thickflow_events as tfe
>>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
>>> _ = sim.run_until(2)
>>> r, h = build_profiles(sim.state, sim.time)
>>> r(Fraction(-1, 2)), h(Fraction(-1, 2)), mass(sim.state, r, h)       # mass = v r0 t = 3/5
(Fraction(21, 26), Fraction(1, 26), Fraction(3, 5))
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from . import laws
from .piecewise import PiecewiseLinear

if TYPE_CHECKING:
    from .state import RunState
    from .zone import Zone

__all__ = ["build_profiles", "mass"]


def zone_points(state: RunState, z: Zone, t: Any) -> list[tuple[Any, Any, Any, Any, Any]]:
    """Points (x, h_left, h_right, r_left, r_right) across the zone, from its lower to its upper edge.

    Breaks sitting exactly on an edge count on the side they are on, so a jump at the wall just
    emitted shows as a jump there.

    Parameters
    ----------
    state : RunState
        The run's state (``sim.state``).
    z : Zone
        One of its zones.
    t : number
        The time (the run's current time).

    Returns
    -------
    list of (x, h_left, h_right, r_left, r_right)
        The zone's edges and every break in it, in ascending x, with the left and right limits
        of h and r there.

    Notes
    -----
    Runtime complexity: O(n log n) in the zone's breaks.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
    >>> _ = sim.run_until(2)
    >>> [(x, hr, rr) for x, _, hr, _, rr in zone_points(sim.state, sim.state.zones[0], sim.time)]
    [(Fraction(-3, 5), Fraction(0, 1), Fraction(10, 13)), (Fraction(0, 1), Fraction(3, 13), Fraction(1, 1))]
    """
    m = state.model
    up, down = z.up, z.down
    x_lo, x_hi = z.interval(t)
    # in float mode a break can sit a rounding error outside its zone: put it on the edge
    ux = [min(max(up.x_of(q, t), x_lo), x_hi) for q in up.breaks]
    dx = [min(max(down.x_of(q, t), x_lo), x_hi) for q in down.breaks]

    def values(x, i, j):
        h = z.h_at(m, x, t, i)
        return h, laws.rolling_thickness(m, z.R_at(m, x, t, j), h)

    pts = []
    i = j = 0
    for x in sorted({x_lo, x_hi, *ux, *dx}):
        hl, rl = values(x, i, j)
        while i < len(ux) and ux[i] == x:
            i += 1
        while j < len(dx) and dx[j] == x:
            j += 1
        hr, rr = values(x, i, j)
        pts.append((x, hl, hr, rl, rr))
    return pts


def static_between(state: RunState, a: Any, b: Any, below: Any, above: Any) -> list[tuple[Any, Any, Any]]:
    """Static points ``(x, left, right)`` on [a, b] (a None: from far left), honouring pending trails.

    Parameters
    ----------
    state : RunState
        The run's state.
    a, b : number
        The interval; ``a`` None starts it at the far left.
    below : boundary or None
        The upper edge of the zone below (a tail lays its trail above itself), or None.
    above : boundary or None
        The lower edge of the zone above (a retreating front lays its trail below itself), or None.

    Returns
    -------
    list of (x, left, right)
        The ground's breakpoints inside the interval, the trails' ends and the interval's ends,
        ascending, with the static height's left and right limits there.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, pile=[(-4, 0), (-2, 1), (0, 1)])
    >>> [(x, left) for x, left, _ in static_between(sim.state, None, F(0), None, None)]
    [(Fraction(-4, 1), Fraction(0, 1)), (Fraction(-2, 1), Fraction(1, 1)), (Fraction(0, 1), Fraction(1, 1))]
    """
    g = state.ground
    ta = below.trail[0] if below is not None and below.trail is not None else None
    tb = above.trail[0] if above is not None and above.trail is not None else None

    def value(x, left):
        # a trail's start is on it from one side only: the ground beyond may step there (a cliff
        # that a step of h left where it stopped, docs/model.md §3.3)
        if ta is not None and (x < ta or (x == ta and left)):
            return below.trail_height(x)
        if tb is not None and (x > tb or (x == tb and not left)):
            return above.trail_height(x)
        return g.value_left(x) if left else g.value_right(x)

    xs = {b} if a is None else {a, b}
    xs.update(x for x in g.xs if (a is None or a < x) and x < b)
    xs.update(x for x in (ta, tb) if x is not None and (a is None or a < x) and x < b)
    return [(x, value(x, True), value(x, False)) for x in sorted(xs)]


def build_profiles(state: RunState, t: Any) -> tuple[PiecewiseLinear, PiecewiseLinear]:
    """``(r, h)`` at time t as exact PiecewiseLinear functions (what ``sim.profiles()`` returns).

    Parameters
    ----------
    state : RunState
        The run's state.
    t : number
        The time: the run's current time (the state knows its zones only now).

    Returns
    -------
    (PiecewiseLinear, PiecewiseLinear)
        r and h on x <= 0, from the far boundary when there is one.

    Notes
    -----
    Runtime complexity: O(n log n) in the number of breaks.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
    >>> _ = sim.run_until(2)
    >>> r, h = build_profiles(sim.state, sim.time)
    >>> r.breakpoints, h(0)
    ((Fraction(-3, 5), Fraction(0, 1)), Fraction(3, 13))
    """
    zero = state.model.zero
    h_pts, r_pts = [], []

    def add_static(points):
        for x, left, right in points:
            h_pts.append((x, left, right))
            r_pts.append((x, zero, zero))

    a, below = (None if state.far is None else state.far.at), None
    for z in state.zones:
        x_lo = z.lower.x(t)
        if x_lo != a or a is None:
            add_static(static_between(state, a, x_lo, below, z.lower))
        for x, hl, hr, rl, rr in zone_points(state, z, t):
            h_pts.append((x, hl, hr))
            r_pts.append((x, rl, rr))
        a, below = z.upper.x(t), z.upper
    if a is None or a < zero:
        add_static(static_between(state, a, zero, below, None))
    same = state.policy.same
    h_pts = _dedupe(h_pts, same)
    x, hl, _ = h_pts[-1]
    h_pts[-1] = (x, hl, hl)                 # nothing lies beyond the wall
    if state.far is not None:
        x, _, hr = h_pts[0]
        h_pts[0] = (x, hr, hr)              # nor beyond the far boundary
    return PiecewiseLinear(_dedupe(r_pts, same)), PiecewiseLinear(h_pts)


def mass(state: RunState, r: PiecewiseLinear, h: PiecewiseLinear) -> Any:
    """Integral of r + h over the pile, measured above the far floor (exact in exact mode).

    With a far boundary the integral runs from it to the wall; on an endless floor, from the
    leftmost breakpoint, above the initial pile's flat floor there.

    Parameters
    ----------
    state : RunState
        The run's state.
    r, h : PiecewiseLinear
        The profiles (``build_profiles``).

    Returns
    -------
    number
        The mass.

    Notes
    -----
    Runtime complexity: O(n) in the profiles' breakpoints.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, pile=[(-2, 1), (0, 1)])
    >>> _ = sim.run_until(5)
    >>> mass(sim.state, *sim.profiles())                 # v r0 t on the flat floor at h = 1
    Fraction(3, 2)
    """
    zero = state.model.zero
    total = r + h
    if state.far is not None:
        return total.integral(state.far.at, zero)
    a = min(total.breakpoints[0], zero) if total.breakpoints else zero
    return total.integral(a, zero) - state.initial.constant_left * (zero - a)


def _dedupe(points, same):
    """Merge points with the same x, or (in float mode) within rounding of each other: the left value
    of the first, the right value of the last, so that no segment of zero width is built."""
    out = []
    for p in points:
        if out and same(out[-1][0], p[0], "x"):
            out[-1] = (out[-1][0] if p[0] != 0 else p[0], out[-1][1], p[2])
        else:
            out.append(p)
    return out
