"""The rolling layer at t = 0: the zones of ``Simulation(..., rolling=[(x, r), ...])``.

Each maximal interval where r(x, 0) > 0 is a zone from t = 0 (docs/model.md §3.7). Its families
start from the profiles themselves: the uphill invariant is the pile's height, ``w = h(x, 0)``,
and the downhill invariant is ``u = r + k h`` (docs/model.md §2), with a break wherever r or h
breaks and a jump wherever r jumps. Its lower edge is a front and its upper edge a tail, in
regime A where r jumps to 0 there and B where it falls to 0 continuously; a zone that reaches the
inflow wall while the wall pours has the wall as its upper edge. The edges then settle by their
own laws (``boundaries.py``), which also decide a regime the layer's slopes imply (a front that
retreats, a regime-B edge over ground above repose that is in regime A).

>>> from fractions import Fraction
>>> import thickflow_events as tfe
>>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), rolling=[(-3, 1), (-2, 1)])
>>> z = sim.state.zones[0]
>>> type(z.lower).__name__, z.lower.regime, type(z.upper).__name__, z.upper.regime
('Front', <Regime.A: 'A'>, 'Tail', <Regime.A: 'A'>)
>>> sim.r(Fraction(-5, 2)), sim.mass()
(Fraction(1, 1), Fraction(1, 1))
"""

from __future__ import annotations

from . import laws
from .boundaries import Front, Tail
from .errors import UnsupportedRegimeError
from .events import Regime

__all__ = ["start_layers"]


def _piece_points(state, lo, hi, r_points):
    """Points ``(x, h, r_left, r_right)`` across [lo, hi]: every break of r and of the ground."""
    g = state.ground
    xs = sorted({x for x, _, _ in r_points} | {x for x in g.xs if lo < x < hi})
    r_at = {x: (a, b) for x, a, b in r_points}
    out = []
    k = 0
    for x in xs:
        if x in r_at:
            a, b = r_at[x]
            while r_points[k][0] != x:
                k += 1
        else:                                     # a break of the ground between two points of r
            (xa, _, ra), (xb, rb, _) = r_points[k], r_points[k + 1]
            a = b = ra + (rb - ra) * (x - xa) / (xb - xa)
        out.append((x, g.value_left(x) if x == hi else g.value_right(x), a, b))
    return out


def _family_from(fam, pts, value_of, offset_of, zero):
    """Give an empty family the segments of a piecewise-linear invariant through ``pts``:
    ``(x, value just right of x)`` and ``(x, value just left of x)`` pairs, in ascending x."""
    started = False
    for (xa, va), (xb, vb) in pts:
        slope = (vb - va) / (xb - xa)
        if not started:
            fam.start(slope, xa, va, offset_of(slope))
            started = True
        else:
            fam.emit_upper(xa, slope, va, zero, xa, offset_of(slope))


def start_layers(state, layers):
    """Put the zones of the initial rolling layer in place at t = 0, from the lowest up.

    ``layers`` is what ``scenario.rolling_layers`` returns. Returns the owners whose certificates
    are to be computed. A zone that reaches the wall takes the wall as its upper edge when the
    wall pours (r0(0) > 0), and a tail there otherwise (docs/model.md §3.7).
    """
    m = state.model
    zero = m.zero
    touched = []
    state.start_low = min(r_points[0][0] for r_points in layers)
    for r_points in layers:
        lo, hi = r_points[0][0], r_points[-1][0]
        pts = _piece_points(state, lo, hi, r_points)
        up, down = state.new_families()
        h_pairs = [((xa, ha), (xb, hb)) for (xa, ha, _, _), (xb, hb, _, _) in zip(pts, pts[1:])]
        _family_from(up, h_pairs, None, lambda slope: laws.slope_deficit(m, slope), zero)
        R_pairs = [((xa, laws.downhill_invariant(m, ra, ha, zero)), (xb, laws.downhill_invariant(m, rb, hb, zero)))
                   for (xa, ha, _, ra), (xb, hb, rb, _) in zip(pts, pts[1:])]
        _family_from(down, R_pairs, None, lambda slope: laws.slope_excess(m, slope), zero)
        front = Front(Regime.A if r_points[0][2] > 0 else Regime.B, lo, zero, zero, state.paths.track)
        pours = hi == zero and state.inflow.right(zero) > 0
        if pours:
            upper = state.wall
        else:
            upper = Tail(Regime.A if r_points[-1][1] > 0 else Regime.B, hi, zero, zero, state.paths.track)
        z = state.new_zone(up, down, front, upper)
        state.append_zone(z)
        touched += [front, upper, z]
    for z in state.zones:
        if state.is_wall(z.upper):
            _, more = state.wall.emit(state, zero, jump=True)
            touched += more
        else:
            touched += z.upper.settle(state, zero)
        _, more = z.lower.settle(state, zero)
        touched += more
    for below, above in zip(state.zones, state.zones[1:]):
        tail, front = below.upper, above.lower
        if (tail.x(zero) == front.x(zero) and not front.speed > tail.speed
                and (front.regime is Regime.A or tail.regime is Regime.A)):
            raise UnsupportedRegimeError(
                law="initial rolling layer (docs/model.md §3.7)", x=front.x(zero),
                detail=f"r = 0 only at this point between two parts of the layer, whose edges there roll on "
                       f"together (the tail below at {tail.speed}, the front above at {front.speed}) with r "
                       f"growing there: they are one avalanche, and the laws do not merge zones; give the "
                       f"layer there as one interval with r > 0")
    return touched
