"""Scenario inputs: the initial static pile and the inflow schedule, checked and converted.

Every check names the argument, the offending value and the fix, and every number goes through
the model's arithmetic policy (a float in an exact run raises TypeError).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Iterable

from . import laws
from .numbers import Number, positive
from .piecewise import PiecewiseLinear

if TYPE_CHECKING:
    from .far import ClosedWall, OpenEdge
    from .model import ThickFlow

__all__ = ["pile_points", "inflow_function", "rolling_layers"]


def _pair(item, name, i):
    """Unpack a pair of an input list (ValueError naming ``name[i]`` otherwise)."""
    try:
        a, b = item
    except (TypeError, ValueError):
        raise ValueError(f"{name}[{i}] must be a pair (x, h) of numbers (got {item!r})") from None
    return a, b


def pile_points(model: ThickFlow, pile: Iterable[tuple[Number, Number]]) -> list[tuple[Any, Any, Any]]:
    """Check an initial static pile and return its points.

    Parameters
    ----------
    model : ThickFlow
        The model: its number type converts the values, its ``theta_f`` bounds the slopes.
    pile : list of (x, h)
        ``[(x0, h0), ..., (0, hN)]``: x ascending, the last point at the wall x = 0, every segment's
        slope at most theta_f (nothing above the repose slope can stand). An x given twice is a
        cliff, ``(x, h_left), (x, h_right)``: the ground drops toward the wall there
        (``h_left > h_right``). Left of the first point the floor is flat at h0. With
        ``ThickFlow(..., theta_max=...)`` slopes up to theta_max stand (metastable above theta_f,
        docs/model.md §3.7).

    Returns
    -------
    list of tuple
        ``(x, h_left, h_right)`` for each point, in the model's number type.

    Raises
    ------
    ValueError
        Not ascending, not ending at x = 0, a slope above theta_f (naming the segment), a face rising
        toward the wall, a cliff at either end, an x given more than twice, or an empty pile.
    TypeError
        ``pile`` is not a list of pairs, or a float in an exact run.

    Notes
    -----
    Runtime complexity: O(n) for n points.

    Examples
    --------
    >>> from fractions import Fraction
    >>> from thickflow_events import ThickFlow
    >>> m = ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))
    >>> pile_points(m, [(-2, 0), (0, 1)])
    [(Fraction(-2, 1), Fraction(0, 1), Fraction(0, 1)), (Fraction(0, 1), Fraction(1, 1), Fraction(1, 1))]
    >>> pile_points(m, [(-2, 1), (-1, 1), (-1, 0), (0, 0)])[1]          # a cliff at x = -1
    (Fraction(-1, 1), Fraction(1, 1), Fraction(0, 1))
    >>> pile_points(m, [(-1, 0), (0, 1)])
    Traceback (most recent call last):
    ...
    ValueError: pile segment 0 from (-1, 0) to (0, 1) has slope 1 > theta_f = 1/2; a static pile cannot stand above the repose slope (ThickFlow(..., theta_max=...) lets it stand up to theta_max)
    >>> steep = ThickFlow(Fraction(3, 10), 1, Fraction(1, 2), theta_max=Fraction(4, 5))
    >>> pile_points(steep, [(-1, 0), (0, Fraction(7, 10))])[1][1]         # metastable: it stands
    Fraction(7, 10)
    >>> pile_points(steep, [(-1, 0), (0, 1)])
    Traceback (most recent call last):
    ...
    ValueError: pile segment 0 from (-1, 0) to (0, 1) has slope 1 > theta_max = 4/5 (theta_f = 1/2); a static pile cannot stand above theta_max
    """
    if isinstance(pile, (str, bytes)) or not hasattr(pile, "__iter__"):
        raise TypeError(f"pile must be a list of (x, h) pairs ending at x = 0 (got {pile!r})")
    pts = []
    for i, item in enumerate(pile):
        x, h = _pair(item, "pile", i)
        pts.append((model.number(x, f"pile[{i}] x"), model.number(h, f"pile[{i}] h")))
    if not pts:
        raise ValueError("pile must have at least one point, the last one at x = 0 (got [])")
    merged: list[tuple[Any, Any, Any, int]] = []  # (x, h_left, h_right, index of the first point)
    for i, (x, h) in enumerate(pts):
        if merged and x == merged[-1][0]:
            if merged[-1][3] != i - 1:
                raise ValueError(f"pile x = {x} appears more than twice; a cliff needs exactly two points")
            if not h < merged[-1][1]:
                raise ValueError(f"pile[{i - 1}] and pile[{i}] make a vertical face at x = {x} rising toward the "
                                 f"wall (from {merged[-1][1]} to {h}); a static pile cannot stand above the repose "
                                 f"slope: a cliff must drop toward the wall")
            merged[-1] = (x, merged[-1][1], h, i - 1)
            continue
        if merged and not x > merged[-1][0]:
            raise ValueError(f"pile x values must be ascending: pile[{i}] x = {x} comes after x = {merged[-1][0]}")
        merged.append((x, h, h, i))
    if merged[-1][0] != 0:
        raise ValueError(f"the last pile point must be at the wall x = 0 (got x = {merged[-1][0]}); "
                         f"add a point (0, h)")
    if merged[-1][1] != merged[-1][2]:
        raise ValueError("the pile cannot have a cliff at the wall x = 0; end it with one point (0, h)")
    if merged[0][1] != merged[0][2]:
        raise ValueError(f"the pile cannot start with a cliff at x = {merged[0][0]}; the floor left of it is "
                         f"flat at its first height")
    for i, ((xa, _, ha, _), (xb, hb, _, _)) in enumerate(zip(merged, merged[1:])):
        slope = (hb - ha) / (xb - xa)
        if not model.metastable and model.policy.positive(laws.above_repose(model, slope), "slope", model.theta_f):
            raise ValueError(f"pile segment {i} from ({xa}, {ha}) to ({xb}, {hb}) has slope {slope} > "
                             f"theta_f = {model.theta_f}; a static pile cannot stand above the repose slope "
                             f"(ThickFlow(..., theta_max=...) lets it stand up to theta_max)")
        if model.policy.positive(laws.above_static_limit(model, slope), "slope", model.theta_max):
            raise ValueError(f"pile segment {i} from ({xa}, {ha}) to ({xb}, {hb}) has slope {slope} > "
                             f"theta_max = {model.theta_max} (theta_f = {model.theta_f}); a static pile "
                             f"cannot stand above theta_max")
    return [(x, a, b) for x, a, b, _ in merged]


def inflow_function(model: ThickFlow, r0: Number | None = None,
                    inflow: Iterable[tuple[Number, Number]] | None = None) -> PiecewiseLinear:
    """Check the inflow and return r0(t).

    Parameters
    ----------
    model : ThickFlow
        The model, whose number type converts the values.
    r0 : number, optional
        A constant inflow (> 0); shorthand for ``inflow=[(0, r0)]``.
    inflow : list of (t, q), optional
        A schedule ``[(t0, q0), (t1, q1), ...]`` starting at t0 = 0: linear between points, a jump
        where a time repeats, constant after the last point. Values must be >= 0.

    Returns
    -------
    PiecewiseLinear
        r0 as a function of t.

    Raises
    ------
    ValueError
        Both or neither of ``r0`` and ``inflow``; a negative or non-finite value; a schedule that
        does not start at t = 0, goes back in time, jumps at t = 0 or repeats a time more than twice.
    TypeError
        ``inflow`` is not a list of pairs, or a float in an exact run.

    Notes
    -----
    Runtime complexity: O(n) for n points.

    Examples
    --------
    >>> from fractions import Fraction
    >>> from thickflow_events import ThickFlow
    >>> m = ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))
    >>> f = inflow_function(m, inflow=[(0, 1), (5, 1), (5, 0)])
    >>> f(Fraction(4)), f(Fraction(5)), f(Fraction(9))
    (Fraction(1, 1), Fraction(0, 1), Fraction(0, 1))
    >>> inflow_function(m, r0=2)
    PiecewiseLinear([], constant=Fraction(2, 1))
    >>> inflow_function(m, inflow=[(1, 1)])
    Traceback (most recent call last):
    ...
    ValueError: the inflow schedule must start at t = 0 (got t = 1); ...
    """
    if r0 is not None and inflow is not None:
        raise ValueError("give either r0=... or inflow=[...], not both")
    if r0 is None and inflow is None:
        raise ValueError("give the inflow: r0=<thickness> for a constant inflow, or inflow=[(t, r0), ...]")
    if r0 is not None:
        r0 = model.number(r0, "r0")
        positive(r0, "r0")
        return PiecewiseLinear([], constant=r0)
    if isinstance(inflow, (str, bytes)) or not hasattr(inflow, "__iter__"):
        raise TypeError(f"inflow must be a list of (t, r0) pairs (got {inflow!r})")
    pts = []
    for i, item in enumerate(inflow):           # type: ignore[arg-type]  # not None: r0 is None here
        t, q = _pair(item, "inflow", i)
        t, q = model.number(t, f"inflow[{i}] t"), model.number(q, f"inflow[{i}] r0")
        if not q >= 0 or q != q:
            raise ValueError(f"inflow[{i}] r0 = {q!r} is negative; the inflow must be >= 0 "
                             f"(write (t, 0) to stop pouring)")
        if q in (float("inf"),) or t in (float("inf"),) or t != t:
            raise ValueError(f"inflow[{i}] = ({t!r}, {q!r}) must be finite")
        pts.append((t, q))
    if not pts:
        raise ValueError("inflow must have at least one point (got []); e.g. inflow=[(0, 1)]")
    if pts[0][0] != 0:
        raise ValueError(f"the inflow schedule must start at t = 0 (got t = {pts[0][0]}); "
                         f"write [(0, 0), ({pts[0][0]}, 0), ({pts[0][0]}, q)] to start pouring later")
    merged: list[tuple[Any, Any, Any, bool]] = []
    for i, (t, q) in enumerate(pts):
        if merged and t < merged[-1][0]:
            raise ValueError(f"inflow times must not decrease: inflow[{i}] t = {t} comes after "
                             f"t = {merged[-1][0]}")
        if merged and t == merged[-1][0]:
            if merged[-1][3]:
                raise ValueError(f"inflow time {t} appears more than twice; a jump needs exactly two points")
            merged[-1] = (t, merged[-1][1], q, True)
        else:
            merged.append((t, q, q, False))
    if merged[0][3]:
        raise ValueError("the inflow cannot jump at t = 0; start the schedule with the value after the jump")
    return PiecewiseLinear([(t, a, b) for t, a, b, _ in merged])


def far_boundary(model: ThickFlow, far: OpenEdge | ClosedWall | None, pile_pts: list[tuple[Any, Any, Any]]) -> Any:
    """Check the far boundary and build its owner.

    Parameters
    ----------
    model : ThickFlow
        The model, whose number type converts the values.
    far : OpenEdge, ClosedWall or None
        The far boundary asked for.
    pile_pts : list of tuple
        The pile's points, as ``pile_points`` returns them.

    Returns
    -------
    OpenEdgeBoundary, ClosedWallBoundary or None
        The boundary object at x = ``far.at`` with the pile's height there (``None`` for no far
        boundary).

    Raises
    ------
    ValueError
        ``at`` is not below 0, the pile extends beyond it, or an open edge's ``height`` differs from
        the pile's height there.
    TypeError
        ``far`` is not an OpenEdge, a ClosedWall or None.

    Examples
    --------
    >>> from fractions import Fraction
    >>> from thickflow_events import ThickFlow, OpenEdge
    >>> m = ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))
    >>> b = far_boundary(m, OpenEdge(at=-10), [(Fraction(0), Fraction(0), Fraction(0))])
    >>> type(b).__name__, b.at, b.height
    ('OpenEdgeBoundary', Fraction(-10, 1), Fraction(0, 1))
    """
    from .boundaries import ClosedWallBoundary, OpenEdgeBoundary
    from .far import ClosedWall, OpenEdge
    if far is None:
        return None
    if not isinstance(far, (OpenEdge, ClosedWall)):
        raise TypeError(f"far must be OpenEdge(at=...), ClosedWall(at=...) or None (got {far!r})")
    name = type(far).__name__
    x = model.number(far.at, f"{name} at")
    if not x < 0:
        raise ValueError(f"{name} at must be < 0, left of the inflow wall (got {x}); e.g. {name}(at=-10)")
    if pile_pts[0][0] < x:
        raise ValueError(f"the pile starts at x = {pile_pts[0][0]}, beyond the far boundary at {x}; "
                         f"start it at or right of {x}")
    first_x, first_h = pile_pts[0][0], pile_pts[0][1]
    height = first_h
    for (xa, _, ha), (xb, hb, _) in zip(pile_pts, pile_pts[1:]):
        if xa <= x < xb:
            height = ha + (hb - ha) * (x - xa) / (xb - xa)
            break
    if x < first_x:
        height = first_h
    if isinstance(far, ClosedWall):
        return ClosedWallBoundary(x, height, model.zero)
    if far.height is not None:
        given = model.number(far.height, "OpenEdge height")
        if given != height:
            raise ValueError(f"OpenEdge height = {given} differs from the pile's height {height} at x = {x}; "
                             f"leave height out, or give a pile with that height there")
    return OpenEdgeBoundary(x, height, model.zero)


def rolling_layers(model: ThickFlow, rolling: Iterable[tuple[Number, Number]],
                   pile_pts: list[tuple[Any, Any, Any]], far: Any = None) -> list[list[tuple[Any, Any, Any]]]:
    """Check an initial rolling layer r(x, 0) and return its zones, one per maximal interval with r > 0.

    Parameters
    ----------
    model : ThickFlow
        The model, whose number type converts the values.
    rolling : list of (x, r)
        ``[(x0, r0), ..., (xN, rN)]`` in the convention of ``pile``: x ascending and <= 0, linear
        between points, a jump where an x repeats, and r = 0 outside the points (so a first or
        last value above 0 is a jump from 0). Every r must be >= 0.
    pile_pts : list of tuple
        The pile's points, as ``pile_points`` returns them: the ground under the layer must be
        continuous there (no cliff).
    far : OpenEdgeBoundary, ClosedWallBoundary or None
        The far boundary: the layer must lie right of it.

    Returns
    -------
    list of list of tuple
        For each zone, from the lowest up, its points ``(x, r_left, r_right)``: the first is its
        lower edge (``r_right`` there is the jump of a regime-A front, 0 for regime B), the last
        its upper edge (``r_left`` the jump of a regime-A tail, 0 for regime B); in between, r > 0.

    Raises
    ------
    ValueError
        Not ascending, an x above 0 or beyond the far boundary, an x given more than twice, a
        negative r, a cliff of the pile under the layer, or no point with r > 0.
    TypeError
        ``rolling`` is not a list of pairs, or a float in an exact run.

    Examples
    --------
    >>> from fractions import Fraction
    >>> from thickflow_events import ThickFlow
    >>> m = ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))
    >>> flat = [(Fraction(0), Fraction(0), Fraction(0))]
    >>> [[(int(x), int(a), int(b)) for x, a, b in z] for z in rolling_layers(m, [(-3, 1), (-2, 1)], flat)]
    [[(-3, 0, 1), (-2, 1, 0)]]
    >>> len(rolling_layers(m, [(-4, 0), (-3, 1), (-2, 0), (-1, 2), (0, 0)], flat))    # r = 0 at x = -2 parts them
    2
    >>> rolling_layers(m, [(-2, 1), (-3, 1)], flat)
    Traceback (most recent call last):
    ...
    ValueError: rolling x values must be ascending: rolling[1] x = -3 comes after x = -2
    """
    if isinstance(rolling, (str, bytes)) or not hasattr(rolling, "__iter__"):
        raise TypeError(f"rolling must be a list of (x, r) pairs with x <= 0 (got {rolling!r})")
    zero = model.zero
    merged: list[Any] = []                                   # (x, r_left, r_right, repeated)
    for i, item in enumerate(rolling):
        try:
            x, r = item
        except (TypeError, ValueError):
            raise ValueError(f"rolling[{i}] must be a pair (x, r) of numbers (got {item!r})") from None
        x, r = model.number(x, f"rolling[{i}] x"), model.number(r, f"rolling[{i}] r")
        if x != x or r != r or x in (float("inf"), float("-inf")) or r == float("inf"):
            raise ValueError(f"rolling[{i}] = ({x!r}, {r!r}) must be finite")
        if not r >= 0:
            raise ValueError(f"rolling[{i}] r = {r} is negative; a rolling layer is >= 0 (write (x, 0) where "
                             f"nothing rolls)")
        if x > 0:
            raise ValueError(f"rolling[{i}] x = {x} is above 0; the layer lies on the pile, x <= 0 (the inflow "
                             f"wall is at x = 0)")
        if far is not None and x < far.at:
            raise ValueError(f"rolling[{i}] x = {x} lies beyond the far boundary at {far.at}; start the layer at "
                             f"or right of {far.at}")
        if merged and x == merged[-1][0]:
            if merged[-1][3]:
                raise ValueError(f"rolling x = {x} appears more than twice; a jump needs exactly two points")
            merged[-1] = (x, merged[-1][1], r, True)
            continue
        if merged and not x > merged[-1][0]:
            raise ValueError(f"rolling x values must be ascending: rolling[{i}] x = {x} comes after x = {merged[-1][0]}")
        merged.append((x, r, r, False))
    if not any(a > 0 or b > 0 for _, a, b, _ in merged):
        raise ValueError(f"rolling must have a point with r > 0 (got {rolling!r}); leave it out for a pile at rest")
    pts = [(merged[0][0], zero, merged[0][2])] + [(x, a, b) for x, a, b, _ in merged[1:]]
    x, a, _ = pts[-1]
    pts[-1] = (x, a, zero)
    zones, current = [], None
    for i in range(len(pts) - 1):
        x, a, b = pts[i]
        rolls = b > 0 or pts[i + 1][1] > 0          # r > 0 inside the segment from x to the next point
        if current is not None:
            if rolls and not (a == 0 and b == 0):
                current.append((x, a, b))
                continue
            current.append((x, a, zero))            # r = 0 here: the zone ends
            zones.append(current)
            current = None
        if rolls:
            current = [(x, zero, b)]
    if current is not None:
        x, a, _ = pts[-1]
        current.append((x, a, zero))
        zones.append(current)
    if not zones:
        raise ValueError(f"rolling has no interval with r > 0 (got {rolling!r}); a single point is not a layer: "
                         f"give its extent, e.g. [(x, r), (x + 1, r)]")
    zones = [z for z in zones if len(z) > 1]
    cliffs = {x for x, left, right in pile_pts if left != right}
    for z in zones:
        lo, hi = z[0][0], z[-1][0]
        for x in cliffs:
            if lo <= x <= hi:
                raise ValueError(f"the pile has a cliff at x = {x} under the rolling layer on [{lo}, {hi}]; the "
                                 f"laws cover a layer over continuous ground: move the layer or the cliff")
    return zones
