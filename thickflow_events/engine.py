"""The event-driven engine: ``Simulation``.

There is no grid. A rolling zone is described by its two characteristic families (MODEL.md
section 2), each a piecewise-linear function of its own characteristic coordinate:

- the uphill invariant ``w(q)``, ``q = x - v_u t``, with ``h = w + v_u theta_f t``;
- the downhill invariant ``u(q)``, ``q = x + v t``, with ``R = r + k h = u - c t``.

In those coordinates every break is fixed: a break of the uphill family sits at ``x = q + v_u t``,
one of the downhill family at ``x = q - v t``. Positions are computed from the anchor, never
accumulated. The boundaries of the zone absorb the characteristics that arrive and emit the ones
the laws give (``thickflow_events.laws``); a change of what is emitted is a new break. Events are
the moments when something arriving at a boundary changes what it emits:

======================  =====  ============================================================
kind                    rank   what happens
======================  =====  ============================================================
``uphill_at_wall``      0      an uphill break reaches the inflow wall; the wall emits a
                               downhill break (MODEL.md 3.1)
``downhill_at_front``   1      a downhill break reaches a regime-B front; the front changes
                               speed and emits an uphill break (MODEL.md 3.2)
``front_A_to_B``        2      the jump r- behind a regime-A front reaches 0; the front
                               switches to regime B and emits an uphill break (MODEL.md 3.2)
======================  =====  ============================================================

Simultaneous events are processed in the order (time, rank, sequence): by time, then by the rank
above, then in the order they were scheduled. Boundaries that change reschedule themselves; their
old queue entries are invalidated by version (``thickflow_events.queue``).
"""

from __future__ import annotations

import enum
from collections import deque
from dataclasses import dataclass
from typing import Any, Iterator

import numpy as np

from . import laws
from .errors import UnsupportedRegimeError
from .model import ThickFlow
from .numbers import EXACT, positive
from .piecewise import PiecewiseLinear
from .queue import EventQueue

__all__ = ["Simulation", "Event", "EventKind"]


class EventKind(str, enum.Enum):
    """The kinds of event; their definition order is the tie rank at equal times."""

    UPHILL_AT_WALL = "uphill_at_wall"
    DOWNHILL_AT_FRONT = "downhill_at_front"
    FRONT_A_TO_B = "front_A_to_B"

    @property
    def rank(self) -> int:
        """Position in the fixed tie order (lower is processed first at equal times)."""
        return _RANK[self]

    def __str__(self) -> str:
        return self.value


_RANK = {kind: i for i, kind in enumerate(EventKind)}


@dataclass(frozen=True, slots=True)
class Event:
    """One processed event.

    ``index`` counts events from 1; ``time`` and ``x`` say when and where; ``kind`` is an
    ``EventKind``; ``emitted`` is the slope the boundary emits from then on (an uphill h_x for a
    front event, a downhill R_x for a wall event); ``front_speed`` is the front's speed afterwards.
    """

    index: int
    time: Any
    x: Any
    kind: EventKind
    emitted: Any = None
    front_speed: Any = None


class _Family:
    """One family of characteristics in a zone: a piecewise-linear invariant of ``q = x - speed t``.

    ``segments`` holds ``(slope, intercept)`` pairs from the absorbing end (head) to the emitting
    end (tail); ``breaks[i]`` is the coordinate q between ``segments[i]`` and ``segments[i + 1]``.
    """

    __slots__ = ("speed", "segments", "breaks")

    def __init__(self, speed):
        self.speed = speed
        self.segments = deque()
        self.breaks = deque()

    def emit(self, q, slope, value) -> bool:
        """Start a new tail segment at coordinate q with the given slope and value there.

        Returns True when a new break was created (False for the first segment of a zone).
        """
        self.segments.append((slope, value - slope * q))
        if len(self.segments) > 1:
            self.breaks.append(q)
            return True
        return False

    def absorb(self):
        """Drop the head segment; its break has reached the absorbing boundary."""
        self.segments.popleft()
        return self.breaks.popleft()

    @property
    def head_slope(self):
        return self.segments[0][0]

    @property
    def tail_slope(self):
        return self.segments[-1][0]

    def head_value(self, q):
        slope, b = self.segments[0]
        return b + slope * q

    def tail_value(self, q):
        slope, b = self.segments[-1]
        return b + slope * q

    def x_of(self, q, t):
        """Position at time t of the characteristic with coordinate q."""
        return q + self.speed * t

    def q_of(self, x, t):
        """Coordinate of the characteristic through x at time t."""
        return x - self.speed * t


class _Front:
    """The downhill edge of a rolling zone: anchored at (x0, t0), moving at ``speed``."""

    __slots__ = ("regime", "x0", "t0", "speed", "version")

    def __init__(self, regime, x0, t0, speed):
        self.regime = regime
        self.x0, self.t0, self.speed = x0, t0, speed
        self.version = 0

    def x(self, t):
        return self.x0 + self.speed * (t - self.t0)


class _Wall:
    """The inflow wall at x = 0; it owns the uphill-arrival events."""

    __slots__ = ("version",)

    def __init__(self):
        self.version = 0


class Simulation:
    """An exact event-driven solution of the thick-flow equations.

    ``Simulation(model, r0=...)`` pours a constant inflow r0 at the wall x = 0 onto an empty flat
    floor from t = 0 (the problem of "How sandpiles spill"). The run's number type is the model's:
    with an exact model every time, place and value is a Fraction, and a float passed in raises
    TypeError.

    ``check=True`` runs ``_check()`` (the invariants of MODEL.md section 5) after every event;
    ``history=True`` keeps every processed event in ``sim.history``.

    >>> from fractions import Fraction
    >>> sim = Simulation(ThickFlow(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2)), r0=1)
    >>> ev = next(sim.events())
    >>> ev.kind.value, ev.time, ev.x
    ('front_A_to_B', Fraction(26, 3), Fraction(-13, 5))
    """

    def __init__(self, model: ThickFlow, *, r0, check: bool = False, history: bool = False):
        if not isinstance(model, ThickFlow):
            raise TypeError(f"model must be a ThickFlow (got {model!r}); build one with ThickFlow(v=..., v_u=..., theta_f=...)")
        r0 = model.number(r0, "r0")
        positive(r0, "r0")
        self.model = model
        self.exact = model.mode == EXACT
        zero = model.zero
        self.time = zero
        self._check_each = bool(check)
        self.history = [] if history else None
        self._count = 0
        self._inflow = PiecewiseLinear([], constant=r0)
        self._static = PiecewiseLinear([], constant=zero)   # the static profile g ahead of the front
        self._initial = self._static
        self._uphill = _Family(laws.uphill_speed(model))
        self._downhill = _Family(laws.downhill_speed(model))
        self._wall = _Wall()
        self._queue = EventQueue()
        self._front = None
        self._cache = None
        self._mass0 = self._mass_now()
        self._birth(zero)

    # --- public API ---------------------------------------------------------------------------

    @property
    def front(self):
        """x of the front (the downhill edge of the rolling zone) now."""
        return self._front.x(self.time)

    @property
    def regime(self) -> str:
        """The front's regime now: 'A' (r jumps to 0) or 'B' (r falls continuously to 0)."""
        return self._front.regime

    @property
    def event_count(self) -> int:
        """Number of events processed so far."""
        return self._count

    def r0(self, t=None):
        """The inflow thickness r0(t) at the wall (now by default)."""
        return self._inflow(self.time if t is None else self._time_arg(t, "t"))

    def step(self) -> Event | None:
        """Process the next event and return it (None when nothing is scheduled).

        Runtime complexity: O(log n) in the number n of live breaks, plus O(n) when checking.
        """
        entry = self._queue.pop()
        if entry is None:
            return None
        t, _, _, kind = entry[:4]
        self.time = t
        self._cache = None
        try:
            event = _HANDLERS[kind](self, t)
        except UnsupportedRegimeError as exc:
            raise exc.at(t, self._front.x(t)) from None
        if self.history is not None:
            self.history.append(event)
        if self._check_each:
            self._check()
        return event

    def events(self) -> Iterator[Event]:
        """Generator that advances to each next event and yields it, in time order."""
        while True:
            event = self.step()
            if event is None:
                return
            yield event

    def next_event_time(self):
        """Time of the next scheduled event (None if none)."""
        entry = self._queue.peek()
        return None if entry is None else entry[0]

    def run_until(self, t) -> list:
        """Process every event with time <= t, then set ``sim.time = t``.

        Returns the list of events processed (empty unless any happened). Raises ValueError if t is
        before the current time, and TypeError for a float t in an exact run.
        """
        t = self._time_arg(t, "t")
        if t < self.time:
            raise ValueError(
                f"t ({t}) is before the current time ({self.time}); time only moves forward: "
                f"pass t >= {self.time}")
        done = []
        while True:
            nxt = self._queue.peek()
            if nxt is None or nxt[0] > t:
                break
            done.append(self.step())
        self.time = t
        self._cache = None
        return done

    def run_events(self, n: int) -> list:
        """Process the next n events and return them."""
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise ValueError(f"n must be a whole number >= 0 (got {n!r})")
        out = []
        for _ in range(n):
            ev = self.step()
            if ev is None:
                break
            out.append(ev)
        return out

    def profiles(self):
        """The exact profiles ``(r, h)`` now, as ``PiecewiseLinear`` functions on x <= 0.

        Runtime complexity: O(n) in the number of live breaks (cached until the time changes).
        """
        if self._cache is None:
            self._cache = self._build_profiles(self.time)
        return self._cache

    def r(self, x):
        """Rolling thickness r(x) now, at a number or a numpy array of x <= 0 (right limit at a jump)."""
        return self.profiles()[0](self._x_arg(x))

    def h(self, x):
        """Static height h(x) now, at a number or a numpy array of x <= 0."""
        return self.profiles()[1](self._x_arg(x))

    def mass(self):
        """Integral of r + h over x <= 0, measured above the far floor (exact in exact mode)."""
        return self._mass_now()

    def inflow_mass(self, t=None):
        """v times the integral of r0 from 0 to t (now by default): what the wall has fed in."""
        t = self.time if t is None else self._time_arg(t, "t")
        return self.model.v * self._inflow.integral(self.model.zero, t)

    def breaks(self) -> dict:
        """Positions now of the breaks in flight: ``{"uphill": [...], "downhill": [...]}``, each from the wall down.

        Runtime complexity: O(n) in the number of live breaks.
        """
        t = self.time
        up, down = self._uphill, self._downhill
        return {"uphill": [up.x_of(q, t) for q in up.breaks],
                "downhill": [down.x_of(q, t) for q in reversed(down.breaks)]}

    def zones(self) -> list:
        """The rolling intervals ``(x_low, x_high)`` now, from the lowest up."""
        return [(self.front, self.model.zero)]

    # --- argument checks ------------------------------------------------------------------

    def _time_arg(self, t, name):
        t = self.model.number(t, name)
        if not self.exact and t != t or t in (float("inf"), float("-inf")):
            raise ValueError(f"{name} must be a finite time (got {t!r})")
        return t

    def _x_arg(self, x):
        if isinstance(x, np.ndarray):
            if x.size and np.any(x > 0):
                raise ValueError(f"x must be <= 0 (the inflow wall is at x = 0); got max(x) = {x.max()!r}")
            return x
        x = self.model.number(x, "x")
        if x > 0:
            raise ValueError(f"x must be <= 0 (the inflow wall is at x = 0); got x = {x!r}")
        return x

    # --- the boundaries ---------------------------------------------------------------------

    def _static_ahead(self, x):
        """Value and slope of the static profile just downhill of x."""
        g = self._static
        return g.left(x), g.slope(x, side="left")

    def _wall_height(self, t):
        up = self._uphill
        return laws.height_from_invariant(self.model, up.head_value(up.q_of(self.model.zero, t)), t)

    def _birth(self, t):
        """A zone is born at the wall: a regime-A front and the wall's first emission (MODEL.md 3.2, 3.1)."""
        m = self.model
        x = m.zero
        s = laws.front_regime_A_speed(m)
        self._front = _Front("A", x, t, s)
        g_val, g_slope = self._static_ahead(x)
        up = self._uphill
        up.emit(up.q_of(x, t), laws.front_emitted_slope(m, s, g_slope), laws.uphill_invariant(m, g_val, t))
        self._wall_emit(t)
        self._schedule_front(t)

    def _wall_emit(self, t):
        """The wall reads the arriving uphill slope and emits its downhill slope (MODEL.md 3.1).

        Returns the emitted slope when it changed (a new downhill break), else None.
        """
        m = self.model
        down = self._downhill
        R_x = laws.wall_emitted_slope(m, self._uphill.head_slope, self._inflow.slope(t))
        if down.segments and R_x == down.tail_slope:
            return None
        value = laws.wall_invariant(m, self._inflow(t), self._wall_height(t), t)
        if down.emit(down.q_of(m.zero, t), R_x, value) and len(down.breaks) == 1:
            self._schedule_front(t)
        return R_x

    def _front_advance(self, t):
        """The front reads the arriving downhill slope and sets its speed and emission (MODEL.md 3.2)."""
        m = self.model
        f = self._front
        x = f.x(t)
        g_val, g_slope = self._static_ahead(x)
        R_x = self._downhill.head_slope
        if not laws.front_regime_B_advances(m, R_x):
            raise UnsupportedRegimeError(
                law="retreating front, regime B (MODEL.md 3.2)",
                detail=f"arriving downhill slope R_x = {R_x} <= k theta_f = {m.k * m.theta_f}; "
                       f"the retreat of a front is not implemented yet")
        s = laws.front_regime_B_speed(m, R_x, g_slope)
        f.x0, f.t0, f.speed = x, t, s
        emitted = laws.front_emitted_slope(m, s, g_slope)
        up = self._uphill
        if emitted == up.tail_slope:
            emitted = None
        elif up.emit(up.q_of(x, t), emitted, laws.uphill_invariant(m, g_val, t)) and len(up.breaks) == 1:
            self._schedule_wall(t)
        self._schedule_front(t)
        return x, emitted

    # --- scheduling -------------------------------------------------------------------------

    def _push(self, when, now, kind, owner):
        if when < now:
            if self.exact:
                raise AssertionError(f"{kind} scheduled at {when}, before the current time {now}")
            when = now
        self._queue.push(when, kind.rank, kind, owner)

    def _schedule_front(self, t):
        """(Re)schedule the front's next event from its current state."""
        m = self.model
        f = self._front
        self._queue.invalidate(f)
        if f.regime == "A":
            x = f.x(t)
            g_val, g_slope = self._static_ahead(x)
            rate = laws.front_regime_A_rate(m, g_slope)
            if rate < 0:
                down = self._downhill
                r_minus = laws.rolling_from_invariants(m, down.head_value(down.q_of(x, t)), g_val, t)
                self._push(t + r_minus / -rate, t, EventKind.FRONT_A_TO_B, f)
        else:
            down = self._downhill
            if down.breaks:
                # the head break x = q - v t' meets the front x0 + s (t' - t0)
                when = (down.breaks[0] - f.x0 + f.speed * f.t0) / (f.speed - down.speed)
                self._push(when, t, EventKind.DOWNHILL_AT_FRONT, f)

    def _schedule_wall(self, t):
        """(Re)schedule the wall's next uphill arrival."""
        up = self._uphill
        self._queue.invalidate(self._wall)
        if up.breaks:
            when = (self.model.zero - up.breaks[0]) / up.speed
            self._push(when, t, EventKind.UPHILL_AT_WALL, self._wall)

    # --- event handlers -----------------------------------------------------------------------

    def _on_uphill_at_wall(self, t):
        self._uphill.absorb()
        emitted = self._wall_emit(t)
        self._schedule_wall(t)
        return self._record(t, self.model.zero, EventKind.UPHILL_AT_WALL, emitted)

    def _on_downhill_at_front(self, t):
        self._downhill.absorb()
        x, emitted = self._front_advance(t)
        return self._record(t, x, EventKind.DOWNHILL_AT_FRONT, emitted)

    def _on_front_A_to_B(self, t):
        self._front.regime = "B"
        x, emitted = self._front_advance(t)
        return self._record(t, x, EventKind.FRONT_A_TO_B, emitted)

    def _record(self, t, x, kind, emitted):
        self._count += 1
        return Event(self._count, t, x, kind, emitted, self._front.speed)

    # --- profiles -------------------------------------------------------------------------------

    def _zone_points(self, t):
        """Points (x, h_left, h_right, r_left, r_right) of the rolling zone, from the front to the wall."""
        m = self.model
        up, down = self._uphill, self._downhill
        x_front, x_wall = self._front.x(t), m.zero
        v_u_t = up.speed * t
        v_t = down.speed * t
        up_segs = list(up.segments)[::-1]              # front side first
        up_x = [q + v_u_t for q in reversed(up.breaks)]
        down_segs = list(down.segments)                # front side first
        down_x = [q + v_t for q in down.breaks]
        theta_t = m.v_u * m.theta_f * t
        c_t = m.c * t
        k = m.k

        def values(x, i, j):
            sl, b = up_segs[i]
            h = b + sl * (x - v_u_t) + theta_t
            sl, b = down_segs[j]
            return h, b + sl * (x - v_t) - c_t - k * h

        xs = sorted(set(up_x) | set(down_x))
        pts = []
        i = j = 0
        h, r = values(x_front, 0, 0)
        pts.append((x_front, h, r))
        for x in xs:
            hl, rl = values(x, i, j)
            while i < len(up_x) and up_x[i] == x:
                i += 1
            while j < len(down_x) and down_x[j] == x:
                j += 1
            hr, rr = values(x, i, j)
            pts.append((x, hl, hr, rl, rr))
        h, r = values(x_wall, i, j)
        pts.append((x_wall, h, r))
        return pts

    def _build_profiles(self, t):
        zone = self._zone_points(t)
        x_front, h_front, r_front = zone[0]
        x_wall, h_wall, r_wall = zone[-1]
        g = self._static
        h_pts = [(x, hl, hr) for x, hl, hr in g.points if x < x_front]
        r_pts = []
        h_pts.append((x_front, g.left(x_front), h_front))
        r_pts.append((x_front, self.model.zero, r_front))
        for x, hl, hr, rl, rr in zone[1:-1]:
            if x_front < x < x_wall:
                h_pts.append((x, hl, hr))
                r_pts.append((x, rl, rr))
        if x_wall > x_front:
            h_pts.append((x_wall, h_wall))
            r_pts.append((x_wall, r_wall))
        return PiecewiseLinear(r_pts), PiecewiseLinear(h_pts)

    def _mass_now(self):
        zero = self.model.zero
        if self._front is None:
            return zero
        r, h = self.profiles()
        total = r + h
        a = min(total.breakpoints[0], zero) if total.breakpoints else zero
        return total.integral(a, zero) - self._initial.constant_left * (zero - a)

    # --- invariants ---------------------------------------------------------------------------

    def _check(self) -> None:
        """Assert the invariants of MODEL.md section 5 and the engine's own bookkeeping.

        Runtime complexity: O(n) in the number of live breaks.
        """
        m = self.model
        t = self.time
        tol = (lambda scale: 0) if self.exact else (lambda scale: 1e-9 * (1 + abs(scale)))
        f = self._front
        x_front = f.x(t)
        assert x_front <= m.zero, f"front {x_front} right of the wall"
        up, down = self._uphill, self._downhill
        assert len(up.segments) == len(up.breaks) + 1 and len(down.segments) == len(down.breaks) + 1
        for fam, ordered in ((up, lambda a, b: a >= b), (down, lambda a, b: a <= b)):
            qs = list(fam.breaks)
            assert all(ordered(a, b) for a, b in zip(qs, qs[1:])), "breaks out of order"
            for q in qs:
                x = fam.x_of(q, t)
                assert x_front - tol(x) <= x <= tol(x), f"break at {x} outside the zone"
        r, h = self.profiles()
        assert r.min() >= -tol(r.max()), f"r < 0: min r = {r.min()}"
        gap = h - self._initial
        assert gap.min() >= -tol(h.max()), f"h below the initial pile by {gap.min()}"
        worst = max(h.slopes(), default=m.zero)
        assert worst <= m.theta_f + tol(m.theta_f), f"static slope {worst} above theta_f"
        if f.regime == "B":
            assert abs(r.right(x_front)) <= tol(r.max()), f"r = {r.right(x_front)} at a regime-B front"
        assert abs(h.left(x_front) - h.right(x_front)) <= tol(h.max()), "h jumps at the front"
        balance = self._mass_now() - self._mass0 - self.inflow_mass()
        assert abs(balance) <= tol(self.inflow_mass()), f"mass balance off by {balance}"
        for e in self._queue.live():
            assert e[0] >= t, f"live event {e[3]} at {e[0]} in the past (now {t})"


_HANDLERS = {
    EventKind.UPHILL_AT_WALL: Simulation._on_uphill_at_wall,
    EventKind.DOWNHILL_AT_FRONT: Simulation._on_downhill_at_front,
    EventKind.FRONT_A_TO_B: Simulation._on_front_A_to_B,
}
