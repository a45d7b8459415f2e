"""Straight motion: where a characteristic or a boundary is, and when two of them meet.

Nothing here is physics: it is the kinematics of points moving at constant speed, ``x = q + s t``
for a characteristic of coordinate q, and ``x = x0 + s (t - t0)`` for a boundary anchored at
(x0, t0). The speeds themselves come from ``laws.py``.

>>> from fractions import Fraction as F
>>> meeting_time(F(0), F(-1), F(-3), F(1, 2), F(2))       # x = 0 moving at -1 meets x = -3 at +1/2
Fraction(4, 1)
>>> decay_time(F(2), F(3), F(-1, 2))                      # 3 - t/2 reaches 0 at t = 2 + 6
Fraction(8, 1)
"""

from __future__ import annotations

from itertools import repeat
from operator import add

__all__ = ["position", "positions", "coordinate", "anchored", "meeting_time", "decay_time"]


def position(q, speed, t):
    """Position at time t of the characteristic with coordinate q: ``x = q + speed t``."""
    return q + speed * t


def positions(qs, speed, t) -> list:
    """``position`` of each coordinate in ``qs``, as a list."""
    return list(map(add, qs, repeat(speed * t)))


def coordinate(x, speed, t):
    """Coordinate of the characteristic through x at time t: ``q = x - speed t``."""
    return x - speed * t


def anchored(x0, t0, speed, t):
    """Position at time t of a point anchored at (x0, t0) moving at ``speed``."""
    return x0 + speed * (t - t0)


def meeting_time(xa, sa, xb, sb, t, slack=0):
    """When a point at xa moving at sa meets one at xb moving at sb (both seen at time t).

    None when they never meet (equal speeds, or the meeting lies in the past by more than
    ``slack``, the rounding allowance of the number policy).
    """
    ds = sa - sb
    if ds == 0:
        return None
    when = t + (xb - xa) / ds
    return when if when >= t - slack else None


def decay_time(t, value, rate):
    """When a value that changes at ``rate`` from ``value`` at t reaches 0 (None unless it falls)."""
    if not rate < 0:
        return None
    return t + value / -rate
