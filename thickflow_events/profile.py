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

from . import laws
from .piecewise import PiecewiseLinear

__all__ = ["build_profiles", "mass"]


def zone_points(state, z, t):
    """Points (x, h_left, h_right, r_left, r_right) across the zone, from its lower to its upper edge.

    Breaks sitting exactly on an edge count on the side they are on, so a jump at the wall just
    emitted shows as a jump there. Runtime complexity: O(n log n) in the zone's breaks.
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


def static_between(state, a, b, below, above):
    """Static points ``(x, left, right)`` on [a, b] (a None: from far left), honouring pending trails.

    ``below`` is the upper edge of the zone below (a tail lays its trail above itself) and
    ``above`` the lower edge of the zone above (a retreating front lays its trail below itself).
    """
    g = state.ground
    ta = below.trail[0] if below is not None and below.trail is not None else None
    tb = above.trail[0] if above is not None and above.trail is not None else None

    def value(x, side):
        # a trail's start is on it from one side only: the ground beyond may step there (a cliff
        # that a step of h left where it stopped, docs/model.md §3.3)
        if ta is not None and (x < ta or (x == ta and side == "left")):
            return below.trail_height(x)
        if tb is not None and (x > tb or (x == tb and side == "right")):
            return above.trail_height(x)
        return g.value_left(x) if side == "left" else g.value_right(x)

    xs = {b} if a is None else {a, b}
    xs.update(x for x in g.xs if (a is None or a < x) and x < b)
    xs.update(x for x in (ta, tb) if x is not None and (a is None or a < x) and x < b)
    return [(x, value(x, "left"), value(x, "right")) for x in sorted(xs)]


def build_profiles(state, t):
    """``(r, h)`` at time t as exact PiecewiseLinear functions. Runtime complexity: O(n log n)."""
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


def mass(state, r, h):
    """Integral of r + h over the pile, measured above the far floor (exact in exact mode)."""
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
