"""The static profile: the surface of the pile where nothing rolls.

``StaticProfile`` is the one mutable profile of a simulation. It holds the surface that was laid
down: the initial pile, and the trails that tails and retreating fronts leave behind them. Where a
zone rolls, its values are stale until the zone leaves static ground there again; the engine only
reads it ahead of fronts and in the gaps between zones.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from typing import Any, Iterable

from .numbers import Value
from .piecewise import PiecewiseLinear

__all__ = ["StaticProfile"]


class StaticProfile:
    """The static ground of a run: a piecewise-linear surface, jumps allowed, flat left of its first point.

    It is the one mutable profile of a simulation: the initial pile, and the trails that tails and
    retreating fronts lay down (``assign``).

    Parameters
    ----------
    points : iterable of tuple
        ``(x, h_left, h_right)`` in ascending x, in the run's number type (Fractions in an exact run:
        the engine converts every input first).
    floor : number, optional
        The height left of the first point; defaults to that point's left value.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> g = StaticProfile([(F(-2), F(0), F(0)), (F(0), F(1), F(1))])
    >>> g.value_left(F(-1)), g.piece_left(F(-1)), g.break_below(F(-1))
    (Fraction(1, 2), (Fraction(1, 2), Fraction(2, 1)), Fraction(-2, 1))
    >>> g.assign(F(-1), F(0), F(1, 4), F(1)); g.value_left(F(-1, 2))
    Fraction(5, 8)
    """

    __slots__ = ("xs", "left", "right", "floor")

    xs: list[Any]
    left: list[Any]
    right: list[Any]
    floor: Any

    def __init__(self, points: Iterable[tuple[Value, Value, Value]], floor: Value | None = None) -> None:
        pts = list(points)
        self.xs = [p[0] for p in pts]
        self.left = [p[1] for p in pts]
        self.right = [p[2] for p in pts]
        self.floor = floor if floor is not None else self.left[0]

    def value_left(self, x: Value) -> Value:
        """The surface height just left of ``x``.

        Parameters
        ----------
        x : number
            The place.

        Returns
        -------
        number
            The left limit of the surface at x.

        Notes
        -----
        Runtime complexity: O(log n).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> StaticProfile([(F(-1), F(0), F(0)), (F(0), F(2), F(1))]).value_left(F(0))
        Fraction(2, 1)
        """
        return self._on_piece(bisect_left(self.xs, x), x)

    def _on_piece(self, i, x):
        """Height at x on the piece between xs[i-1] and xs[i] (the flat floor or the last value outside)."""
        xs = self.xs
        if i == 0:
            return self.floor
        if i == len(xs):
            return self.right[-1]
        x0, x1 = xs[i - 1], xs[i]
        y0, y1 = self.right[i - 1], self.left[i]
        return y0 + (y1 - y0) * (x - x0) / (x1 - x0)

    def piece_left(self, x: Value) -> tuple[Value, Value | None]:
        """The slope of the piece just left of ``x``, and the width it was read over.

        Parameters
        ----------
        x : number
            The place.

        Returns
        -------
        (number, number or None)
            The slope, and the distance between the piece's two breakpoints; on the flat floor
            and right of the last point the slope is 0 and the width None (the slope is not read
            off two heights there).

        Notes
        -----
        Runtime complexity: O(log n).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> g = StaticProfile([(F(-2), F(0), F(0)), (F(-1, 2), F(3), F(3)), (F(0), F(3), F(3))])
        >>> g.piece_left(F(-1)), g.piece_left(F(-3))
        ((Fraction(2, 1), Fraction(3, 2)), (Fraction(0, 1), None))
        """
        xs = self.xs
        i = bisect_left(xs, x)
        if i == 0 or i == len(xs):
            return self.floor - self.floor, None
        width = xs[i] - xs[i - 1]
        return (self.left[i] - self.right[i - 1]) / width, width

    def breaks_around(self, x: Value) -> list[Value]:
        """The breakpoints on either side of ``x``, for snapping a place to one.

        Parameters
        ----------
        x : number
            The place.

        Returns
        -------
        list
            At most two breakpoints: the last at or left of x and the next one.

        Notes
        -----
        Runtime complexity: O(log n).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> StaticProfile([(F(-2), F(0), F(0)), (F(-1), F(1), F(1)), (F(0), F(1), F(1))]).breaks_around(F(-3, 2))
        [Fraction(-2, 1), Fraction(-1, 1)]
        """
        xs = self.xs
        i = bisect_right(xs, x)
        return xs[max(i - 1, 0):i + 1]

    def break_below(self, x: Value) -> Value | None:
        """The largest breakpoint strictly left of ``x``.

        Parameters
        ----------
        x : number
            The place.

        Returns
        -------
        number or None
            That breakpoint, or None if there is none.

        Notes
        -----
        Runtime complexity: O(log n).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> g = StaticProfile([(F(-2), F(0), F(0)), (F(0), F(1), F(1))])
        >>> g.break_below(F(0)), g.break_below(F(-2))
        (Fraction(-2, 1), None)
        """
        i = bisect_left(self.xs, x)
        return self.xs[i - 1] if i else None

    def assign(self, a: Value, b: Value, ya: Value, yb: Value) -> None:
        """Lay the straight surface from ``(a, ya)`` to ``(b, yb)`` over [a, b], keeping the rest.

        The old values just outside [a, b] stay as the outer one-sided limits at a and b.

        Parameters
        ----------
        a, b : number
            The ends, ``a <= b`` (nothing happens when they are equal).
        ya, yb : number
            The new heights at a (right limit) and at b (left limit).

        Returns
        -------
        None

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> g = StaticProfile([(F(-2), F(0), F(0)), (F(0), F(0), F(0))])
        >>> g.assign(F(-1), F(0), F(1), F(1)); g.points(F(-2), F(0))
        [(Fraction(-2, 1), Fraction(0, 1), Fraction(0, 1)), (Fraction(-1, 1), Fraction(0, 1), Fraction(1, 1)), (Fraction(0, 1), Fraction(1, 1), Fraction(0, 1))]
        """
        if a == b:
            return
        outer_a, outer_b = self.value_left(a), self.value_right(b)
        lo = bisect_left(self.xs, a)
        hi = bisect_right(self.xs, b)
        self.xs[lo:hi] = [a, b]
        self.left[lo:hi] = [outer_a, yb]
        self.right[lo:hi] = [ya, outer_b]

    def value_right(self, x: Value) -> Value:
        """The surface height just right of ``x``.

        Parameters
        ----------
        x : number
            The place.

        Returns
        -------
        number
            The right limit of the surface at x.

        Notes
        -----
        Runtime complexity: O(log n).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> StaticProfile([(F(-1), F(0), F(0)), (F(0), F(2), F(1))]).value_right(F(0))
        Fraction(1, 1)
        """
        return self._on_piece(bisect_right(self.xs, x), x)

    def points(self, a: Value, b: Value) -> list[tuple[Value, Value, Value]]:
        """The surface on [a, b] as points, the ends included.

        Parameters
        ----------
        a, b : number
            The interval, ``a <= b``.

        Returns
        -------
        list of tuple
            ``(x, left, right)`` at a, at every breakpoint strictly inside, and at b.

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> StaticProfile([(F(-2), F(0), F(0)), (F(0), F(1), F(1))]).points(F(-1), F(0))
        [(Fraction(-1, 1), Fraction(1, 2), Fraction(1, 2)), (Fraction(0, 1), Fraction(1, 1), Fraction(1, 1))]
        """
        lo = bisect_right(self.xs, a)
        hi = bisect_left(self.xs, b)
        pts = [(a, self.value_left(a), self.value_right(a))]
        pts += [(self.xs[i], self.left[i], self.right[i]) for i in range(lo, hi)]
        if b != a:
            pts.append((b, self.value_left(b), self.value_right(b)))
        return pts

    def function(self) -> PiecewiseLinear:
        """The whole surface as a PiecewiseLinear, constant right of its last point.

        Returns
        -------
        PiecewiseLinear
            The surface (flat at the floor's height left of the first point).

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> StaticProfile([(F(-2), F(0), F(0)), (F(0), F(1), F(1))]).function()
        PiecewiseLinear([(Fraction(-2, 1), Fraction(0, 1)), (Fraction(0, 1), Fraction(1, 1))])
        """
        return PiecewiseLinear(list(zip(self.xs, self.left, self.right)))
