"""One family of characteristics of a rolling zone, and the recorded paths of breaks and boundaries.

This is bookkeeping only; the physics that moves a family is in ``laws.py`` and the owners that
drive it are in ``boundaries.py`` and ``zone.py``.

A family of characteristics (docs/model.md §2) is stored as a piecewise-linear invariant of its
own characteristic coordinate ``q = x - speed * t``: ``w(q)`` for the uphill family (speed +v_u),
``u(q)`` for the downhill family (speed -v). Segments and breaks are kept in ascending q, which is
ascending x, so index 0 is the zone's lower end (the front) and index -1 its upper end (the wall or
a tail). A break's position is ``x = q + speed * t``: computed, never accumulated.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from collections import deque
from dataclasses import dataclass
from itertools import islice
from operator import itemgetter
from typing import Any

from .kinematics import coordinate, position

__all__ = ["Family", "BreakPath", "BoundaryPath"]

_UNCHANGED = (None, None, False)
_OFFSET = itemgetter(2)           # a segment's offset


@dataclass(frozen=True, slots=True)
class BreakPath:
    """The straight path of one break: from (t0, x0) to (t1, x1).

    ``family`` is ``'uphill'`` or ``'downhill'``; ``absorbed`` is False for a break still in flight
    (its path ends at the current time).
    """

    family: str
    t0: Any
    x0: Any
    t1: Any
    x1: Any
    absorbed: bool


@dataclass(frozen=True, slots=True)
class BoundaryPath:
    """The path of one boundary as a polyline of exact ``(t, x)`` vertices.

    ``kind`` is ``'front'``, ``'tail'`` or ``'wall'``. The boundary moves straight between vertices;
    the last vertex is the current time, or the time the boundary vanished.
    """

    kind: str
    points: tuple


class Family:
    """One family of characteristics in a zone: segments ``(slope, intercept, offset)`` of the invariant in q.

    ``offset`` is how far the segment's slope lies from the family's reference slope, computed by
    the laws in their deficit form: ``theta_f - h_x`` for the uphill family, ``R_x - k theta_f``
    for the downhill one. Late in a run these are tiny differences of nearly equal slopes; kept as
    numbers of their own, they keep their precision in float mode (in exact mode they are simply
    exact). ``breaks[i]`` is the coordinate q between ``segments[i]`` and ``segments[i + 1]``. When
    ``ended`` is a list, ``born[i]`` holds the (t, x) where break i was emitted and ``ended``
    collects finished ``BreakPath`` records.

    >>> from fractions import Fraction as F
    >>> up = Family("uphill", F(1))               # speed v_u = 1
    >>> up.start(F(1, 2), F(0), F(0), F(0))       # w(q) = q / 2, at theta_f = 1/2
    >>> up.emit_lower(F(-3), F(1, 4), up.value(0, F(-3)), F(0), F(-3), F(1, 4))
    True
    >>> list(up.breaks), up.x_of(up.breaks[0], F(2)), up.value(0, F(-4))
    ([Fraction(-3, 1)], Fraction(-1, 1), Fraction(-7, 4))
    """

    __slots__ = ("name", "speed", "segments", "breaks", "born", "ended", "_changes")

    def __init__(self, name: str, speed, ended: list | None = None):
        self.name = name
        self.speed = speed
        self.segments = deque()
        self.breaks = deque()
        self.ended = ended
        self.born = deque() if ended is not None else None
        self._changes = None           # [lower, upper, rebuilt] since ``take_changes`` (None: nothing)

    # --- what changed --------------------------------------------------------------------------

    def take_changes(self):
        """``(lower, upper, rebuilt)`` since the last call, and forget them.

        ``lower`` is the highest coordinate below which the invariant changed at the lower end (a
        segment emitted there, replaced or absorbed), ``upper`` the lowest above which it changed
        at the upper end; None when that end did not change. Everything between the two is as it
        was. ``rebuilt`` is True when the family changed in any other way (it was split, or the
        segment beside an end break was replaced): then nothing known of it before holds.
        """
        changes = self._changes
        if changes is None:
            return _UNCHANGED
        self._changes = None
        return tuple(changes)

    def _changed(self, end, q) -> None:
        """Record that the invariant changed beyond coordinate q at one end (0: below, -1: above)."""
        changes = self._changes
        if changes is None:
            self._changes = changes = [None, None, False]
        side = 0 if end == 0 else 1
        old = changes[side]
        if old is None or (q > old if end == 0 else q < old):
            changes[side] = q

    def _rebuild(self) -> None:
        """Record that the family changed otherwise than at one end."""
        changes = self._changes
        if changes is None:
            self._changes = changes = [None, None, False]
        changes[2] = True

    # --- positions -----------------------------------------------------------------------------

    def x_of(self, q, t):
        """Position at time t of the characteristic with coordinate q."""
        return position(q, self.speed, t)

    def q_of(self, x, t):
        """Coordinate of the characteristic through x at time t."""
        return coordinate(x, self.speed, t)

    def jump(self, i):
        """The jump of the invariant across break i (right value minus left value)."""
        q = self.breaks[i]
        return self.value(i + 1, q) - self.value(i, q)

    def jumps(self) -> list:
        """The jump of the invariant across each break, in order (``jump(i)`` for every i)."""
        segs = self.segments
        if len(segs) == 1:
            return []
        return [(b1 + s1 * q) - (b0 + s0 * q)
                for q, (s0, b0, _), (s1, b1, _) in zip(self.breaks, segs, islice(segs, 1, None))]

    def offsets(self) -> list:
        """The offset of each segment, in order (``offset(i)`` for every i)."""
        return list(map(_OFFSET, self.segments))

    @property
    def lowest(self):
        """Coordinate of the lowest break (None when there is none)."""
        return self.breaks[0] if self.breaks else None

    @property
    def highest(self):
        """Coordinate of the highest break (None when there is none)."""
        return self.breaks[-1] if self.breaks else None

    # --- values --------------------------------------------------------------------------------

    def value(self, index: int, q):
        """The invariant on segment ``index`` at coordinate q."""
        slope, b, _ = self.segments[index]
        return b + slope * q

    def slope(self, index: int):
        """The slope of segment ``index`` (h_x for the uphill family, R_x for the downhill one)."""
        return self.segments[index][0]

    def offset(self, index: int):
        """The offset of segment ``index`` from the reference slope (theta_f - h_x, or R_x - k theta_f)."""
        return self.segments[index][2]

    def index_left(self, q) -> int:
        """Index of the segment just below coordinate q (the left one at a break). O(log n)."""
        return bisect_left(self.breaks, q)

    def index_right(self, q) -> int:
        """Index of the segment just above coordinate q (the right one at a break). O(log n)."""
        return bisect_right(self.breaks, q)

    # --- emission and absorption ---------------------------------------------------------------

    def start(self, slope, q, value, offset) -> None:
        """Give an empty family its first segment, through ``value`` at q."""
        self.segments.append((slope, value - slope * q, offset))

    def emit_lower(self, q, slope, value, t, x, offset) -> bool:
        """A boundary at the lower end emits a segment starting at q.

        Returns True when the breaks changed: a new one, or one replaced or merged away because it
        was emitted at this same coordinate (a zero-width segment).
        """
        return self._emit(0, q, slope, value, t, x, offset)

    def emit_upper(self, q, slope, value, t, x, offset) -> bool:
        """A boundary at the upper end emits a segment starting at q (see ``emit_lower``)."""
        return self._emit(-1, q, slope, value, t, x, offset)

    def _emit(self, end, q, slope, value, t, x, offset) -> bool:
        """Add the segment of this slope through ``value`` at q at one end (a new break there, born
        at (t, x)); False when it is the end segment already. A zero-width end segment is
        replaced instead.
        """
        seg = (slope, value - slope * q, offset)
        segs, brks = self.segments, self.breaks
        if segs[end][:2] == seg[:2]:
            return False
        self._changed(end, q)
        if brks and brks[end] == q:
            # the end segment has zero width: replace it, and merge if it now equals its neighbour
            self._rebuild()
            neighbour = segs[1] if end == 0 else segs[-2]
            self._pop(end)
            if neighbour[:2] == seg[:2]:
                self._close(end, t, x, absorbed=False)
                return True
            self._push(end, seg)
            return True
        if end == 0:
            segs.appendleft(seg)
            brks.appendleft(q)
            if self.born is not None:
                self.born.appendleft((t, x))
        else:
            segs.append(seg)
            brks.append(q)
            if self.born is not None:
                self.born.append((t, x))
        return True

    def _pop(self, end):
        """Drop the segment at one end (0: the lower end, -1: the upper end)."""
        self.segments.popleft() if end == 0 else self.segments.pop()

    def _push(self, end, seg):
        """Add a segment at one end (0: the lower end, -1: the upper end)."""
        self.segments.appendleft(seg) if end == 0 else self.segments.append(seg)

    def _close(self, end, t, x, absorbed=True):
        """Remove the break at the given end and record its path."""
        q = self.breaks.popleft() if end == 0 else self.breaks.pop()
        self._changed(end, q)
        if self.born is not None:
            t0, x0 = self.born.popleft() if end == 0 else self.born.pop()
            if t0 != t:
                self.ended.append(BreakPath(self.name, t0, x0, t, x, absorbed))
        return q

    def absorb_lower(self, t, x):
        """The lowest break reached the lower boundary: drop the lowest segment."""
        self.segments.popleft()
        return self._close(0, t, x)

    def absorb_upper(self, t, x):
        """The highest break reached the upper boundary: drop the highest segment."""
        self.segments.pop()
        return self._close(-1, t, x)

    def close_all(self, t) -> None:
        """The zone is gone: every break in flight ends now."""
        while self.breaks:
            q = self.breaks[-1]
            self.segments.pop()
            self._close(-1, t, self.x_of(q, t))

    def empty(self, t) -> None:
        """Leave the family with no segment, for ``start`` to give it its first again: its zone has
        no width yet (it is born again where it stands), so every break in it ends now, at its one
        place."""
        self.close_all(t)
        self.segments.clear()
        self._rebuild()

    def split(self, q, t, ended, tol=0) -> "Family":
        """Cut the family at coordinate q; keep the part below and return the part above.

        A break at q (within ``tol``, for rounding in float mode) ends there. The segment that
        contains q goes to both parts.
        """
        upper = Family(self.name, self.speed, ended)
        self._rebuild()
        lo = bisect_left(self.breaks, q - tol)
        hi = bisect_right(self.breaks, q + tol)
        brks, segs = list(self.breaks), list(self.segments)
        born = list(self.born) if self.born is not None else None
        if born is not None:
            for k in range(lo, hi):
                t0, x0 = born[k]
                if t0 != t:
                    ended.append(BreakPath(self.name, t0, x0, t, self.x_of(q, t), True))
        self.breaks, self.segments = deque(brks[:lo]), deque(segs[:lo + 1])
        upper.breaks, upper.segments = deque(brks[hi:]), deque(segs[hi:])
        if born is not None:
            self.born, upper.born = deque(born[:lo]), deque(born[hi:])
        return upper

    def paths_in_flight(self, t) -> list:
        """BreakPath records for the breaks still in flight, ending at t."""
        if self.born is None:
            return []
        return [BreakPath(self.name, t0, x0, t, self.x_of(q, t), False)
                for (t0, x0), q in zip(self.born, self.breaks)]
