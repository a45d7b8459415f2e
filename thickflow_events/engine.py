"""The event-driven engine: ``Simulation``.

There is no grid. Each rolling zone is described by its two characteristic families (MODEL.md
section 2; see ``zone.py``): the uphill invariant ``w(q)``, ``q = x - v_u t``, with
``h = w + v_u theta_f t``, and the downhill invariant ``u(q)``, ``q = x + v t``, with
``R = r + k h = u - c t``. In those coordinates every break is fixed, so its position is computed
from its coordinate, never accumulated. The boundaries of a zone absorb the characteristics that
arrive and emit the ones the laws give (``laws.py``); a change of what a boundary emits is a new
break. An event is a moment when something changes what a boundary emits or how it moves:

=========================  ====  ==================================================================
kind                       rank  what happens
=========================  ====  ==================================================================
``zone_frozen``            0     the two edges of a zone meet: it vanishes and its ground is static
``pouring_stopped``        1     r0 reaches 0: the zone at the wall gets a tail (MODEL.md 3.3)
``pouring_started``        2     r0 jumps up from 0: a zone is born at the wall, front in regime A
``inflow_change``          3     r0 jumps or changes slope: the wall emits a downhill break or jump
``uphill_at_wall``         4     an uphill break reaches the wall, which emits a downhill break (3.1)
``uphill_at_tail``         5     an uphill break reaches a tail (3.3)
``downhill_at_tail``       6     a regime-B tail overtakes a downhill break (3.3)
``tail_A_to_B``            7     the jump below a regime-A tail reaches 0 (3.3)
``detachment``             8     r reaches 0 inside a zone, which splits in two (3.4)
``downhill_at_front``      9     a downhill break or jump reaches a front (3.2)
``uphill_at_front``        10    a retreating front overtakes an uphill break (3.2)
``front_at_static_break``  11    an advancing front reaches a break of the static ground (3.2)
``front_A_to_B``           12    the jump behind a regime-A front reaches 0 (3.2)
=========================  ====  ==================================================================

Simultaneous events are processed in the order (time, rank, sequence). Crossings of breaks of
the two families change nothing in the state (the families do not interact); the detachment
prediction follows r at every break exactly across every crossing with the breaks in flight, so a
crossing needs no event of its own.
"""

from __future__ import annotations

from bisect import bisect_right
from typing import Iterator

import numpy as np

from . import fastpath, laws
from .errors import UnsupportedRegimeError
from .events import Event, EventKind
from .model import ThickFlow
from .numbers import EXACT
from .piecewise import PiecewiseLinear
from .queue import EventQueue
from .scenario import far_boundary, inflow_function, pile_points
from .static import StaticProfile
from .zone import Boundary, BoundaryPath, Family, Zone

__all__ = ["Simulation", "Event", "EventKind"]


_RAMP_FROM_ZERO = UnsupportedRegimeError(
    law="birth of a zone at the wall (MODEL.md 3.3)",
    detail="the inflow ramps up continuously from 0; the laws give a front born in regime A by a "
           "jump of r0 only: start the pouring with a jump")


class _Owner:
    """A queue owner with no state of its own (the inflow schedule)."""

    __slots__ = ("version",)

    def __init__(self):
        self.version = 0


class Simulation:
    """An exact event-driven solution of the thick-flow equations.

    ``Simulation(model, r0=...)`` pours a constant inflow r0 at the wall x = 0 onto an empty flat
    floor from t = 0 (the problem of "How sandpiles spill"). ``inflow=[(t0, q0), (t1, q1), ...]``
    gives a schedule instead (linear between points, a repeated time is a jump, constant after the
    last point), and ``pile=[(x0, h0), ..., (0, hN)]`` an initial static pile (flat at h0 left of
    its first point). The run's number type is the model's: with an exact model every time, place
    and value is a Fraction, and a float passed in raises TypeError.

    ``check=True`` runs ``_check()`` (the invariants of MODEL.md section 5) after every event;
    ``history=True`` keeps every processed event in ``sim.history`` and the paths of every break
    and boundary (``break_paths()``, ``boundary_paths()``). ``fast=False`` turns off the fast path
    for the paper's configuration (``fastpath.py``), which gives exactly the same events; it is
    off anyway with ``check`` or ``history``.

    >>> from fractions import Fraction
    >>> sim = Simulation(ThickFlow(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2)), r0=1)
    >>> ev = next(sim.events())
    >>> ev.kind.value, ev.time, ev.x
    ('front_A_to_B', Fraction(26, 3), Fraction(-13, 5))
    """

    def __init__(self, model: ThickFlow, *, r0=None, inflow=None, pile=None, far=None,
                 check: bool = False, history: bool = False, fast: bool = True):
        if not isinstance(model, ThickFlow):
            raise TypeError(f"model must be a ThickFlow (got {model!r}); "
                            f"build one with ThickFlow(v=..., v_u=..., theta_f=...)")
        zero = model.zero
        pts = pile_points(model, pile) if pile is not None else [(zero, zero, zero)]
        far = far_boundary(model, far, pts)
        self._restore(model, inflow=inflow_function(model, r0=r0, inflow=inflow),
                      initial=PiecewiseLinear(pts), static=StaticProfile(pts), time=zero, count=0,
                      mass0=None, check=check, fast=fast, history=history, far=far)
        if self._inflow.right(zero) > 0:
            self._birth(zero)
        elif self._inflow.slope(zero) > 0:
            raise _RAMP_FROM_ZERO.at(zero, zero)
        self._schedule_inflow(zero)

    def _restore(self, model, *, inflow, initial, static, time, count, mass0, check, fast, history=False,
                 far=None):
        """Set every field of a simulation with no zone yet (a new run, or one read from a checkpoint)."""
        self.model = model
        self._far = far                      # None, or (kind 'edge' | 'closed', x, edge height)
        self._outflow_done = model.zero      # mass that left over an open edge, up to _outflow_t0
        self._outflow_t0 = None              # since when grains spill (None: nothing spills now)
        self._outflow_r = model.zero         # r at the edge at _outflow_t0
        self._steady = False
        self._steady_owner = _Owner()
        self.exact = model.mode == EXACT
        zero = model.zero
        self._inflow = inflow
        self._static = static
        self._initial = initial
        self.time = time
        self._check_each = bool(check)
        self.history = [] if history else None
        self._track = bool(history)
        self._ended_breaks = [] if history else None
        self._ended_boundaries = []
        self._count = count
        self._zones: list[Zone] = []
        self._wall = Boundary("wall", None, zero, zero, zero, self._track)
        self._wall_zone: Zone | None = None
        self._inflow_owner = _Owner()
        self._queue = EventQueue()
        self._fast_option = bool(fast)
        self._fast_allowed = bool(fast) and not self._track and not self._check_each and far is None
        self._in_fast = False
        self._cache = None
        self._mass0 = self._mass_now() if mass0 is None else mass0
        self._cache = None

    def to_json(self) -> str:
        """The whole state as a JSON string, exact values as "p/q" (see ``thickflow_events.io``)."""
        from . import io
        return io.to_json(self)

    @classmethod
    def from_json(cls, text: str) -> "Simulation":
        """Resume from ``to_json`` output into exactly the same event stream; ValueError names a bad field."""
        from . import io
        return io.from_json(cls, text)

    # --- public API ---------------------------------------------------------------------------

    @property
    def front(self):
        """x of the front of the lowest rolling zone now (None when nothing rolls)."""
        return self._zones[0].lower.x(self.time) if self._zones else None

    @property
    def regime(self):
        """Regime of the lowest front now: 'A', 'B' (advancing) or 'R' (retreating); None if nothing rolls."""
        return self._zones[0].lower.regime if self._zones else None

    @property
    def event_count(self) -> int:
        """Number of events processed so far."""
        return self._count

    def r0(self, t=None):
        """The inflow thickness r0(t) at the wall (now by default; the value after a jump)."""
        return self._inflow(self.time if t is None else self._time_arg(t, "t"))

    def step(self) -> Event | None:
        """Process the next event and return it (None when nothing is scheduled).

        Runtime complexity: O(log n) for the queue plus O(n_u n_d) for the detachment prediction of
        the zone concerned (n_u, n_d its breaks in flight of each family).
        """
        if self._in_fast or (self._fast_allowed and fastpath.ready(self)):
            if not self._in_fast:
                self._in_fast = True
                self._queue = EventQueue()           # the fast path keeps no queue
                fastpath.enter(self)
            out = fastpath.step(self)
            if out is not None:
                t, x, kind, emitted = out
                self.time = t
                self._cache = None
                self._count += 1
                return Event(self._count, t, x, kind, emitted, self._zones[0].lower.speed)
            self._leave_fast()
        while True:
            entry = self._queue.pop()
            if entry is None:
                return None
            if not self.exact:
                entry = self._float_tie(entry)
            t, _, _, kind, owner, _ = entry
            self.time = t
            self._cache = None
            try:
                event = _HANDLERS[kind](self, t, owner)
            except UnsupportedRegimeError as exc:
                raise exc.at(t, self._where(owner, t)) from None
            if event is None:
                continue
            if self.history is not None:
                self.history.append(event)
            if self._check_each:
                self._check()
            return event

    def _float_tie(self, entry):
        """In float mode, events within rounding of each other are simultaneous: take them by rank."""
        q = self._queue
        nxt = q.peek()
        while nxt is not None and nxt[0] <= entry[0] + self._slack(entry[0]) and nxt[1] < entry[1]:
            q.pop()
            q.push(*entry[:2], entry[3], entry[4]) if entry[4].version == entry[5] else None
            entry = (max(nxt[0], entry[0]),) + nxt[1:]
            nxt = q.peek()
        return entry

    def events(self) -> Iterator[Event]:
        """Generator that advances to each next event and yields it, in time order."""
        while True:
            event = self.step()
            if event is None:
                return
            yield event

    def next_event_time(self):
        """Time of the next scheduled event (None if none)."""
        if self._in_fast:
            return fastpath.next_event(self)[0]
        entry = self._queue.peek()
        return None if entry is None else entry[0]

    def _leave_fast(self):
        """Back to the general path: rebuild the queue from the state."""
        self._in_fast = False
        for z in self._zones:
            self._reschedule(z, lower=True, upper=True)
        self._schedule_inflow(self.time)

    def run_until(self, t) -> list:
        """Process every event with time <= t, then set ``sim.time = t``.

        Returns the list of events processed. Raises ValueError if t is before the current time,
        and TypeError for a float t in an exact run.
        """
        t = self._time_arg(t, "t")
        if t < self.time:
            raise ValueError(
                f"t ({t}) is before the current time ({self.time}); time only moves forward: "
                f"pass t >= {self.time}")
        done = []
        while True:
            nxt = self.next_event_time()
            if nxt is None or nxt > t:
                break
            ev = self.step()
            if ev is not None:
                done.append(ev)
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

        Runtime complexity: O(n) in the number of breaks (cached until the time changes).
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

    def outflow(self):
        """Mass that has left over an open edge so far (exact); 0 without one (MODEL.md 3.5)."""
        return self._outflow_done + self._outflow_since(self.time)

    def outflow_rate(self):
        """The flux over an open edge now, ``v r(-L, t)``; 0 when nothing spills."""
        if self._outflow_t0 is None:
            return self.model.zero
        return laws.edge_flux(self.model, self._edge_r(self.time))

    @property
    def cell_period(self):
        """For a closed cell, the period ``L/v + L/v_u`` of the exact solution once one zone spans it (MODEL.md 3.5)."""
        if self._far is None or self._far[0] != "closed":
            return None
        L = -self._far[1]
        return L / self.model.v + L / self.model.v_u

    def zones(self) -> list:
        """The rolling intervals ``(x_low, x_high)`` now, from the lowest up."""
        t = self.time
        return [(z.lower.x(t), z.upper.x(t)) for z in self._zones]

    def breaks(self) -> dict:
        """Positions now of the breaks in flight: ``{"uphill": [...], "downhill": [...]}``, each from the wall down.

        Runtime complexity: O(n) in the number of breaks.
        """
        t = self.time
        up, down = [], []
        for z in reversed(self._zones):
            up += [z.up.x_of(q, t) for q in reversed(z.up.breaks)]
            down += [z.down.x_of(q, t) for q in reversed(z.down.breaks)]
        return {"uphill": up, "downhill": down}

    def stratigraphy(self, times) -> list:
        """Advance through ``times`` and return the isochrones h(., t_k) as exact PiecewiseLinear curves.

        The pile's internal layers: the ground deposited by t_k lies below the k-th curve. See
        ``thickflow_events.stratigraphy``.
        """
        from .stratigraphy import stratigraphy
        return stratigraphy(self, times)

    def break_paths(self) -> list:
        """Every break's straight path so far, as ``BreakPath`` records (needs ``history=True``)."""
        self._need_history("break_paths")
        paths = list(self._ended_breaks)
        for z in self._zones:
            paths += z.up.paths_in_flight(self.time) + z.down.paths_in_flight(self.time)
        return paths

    def boundary_paths(self) -> list:
        """Every boundary's path so far, as ``BoundaryPath`` polylines (needs ``history=True``)."""
        self._need_history("boundary_paths")
        t = self.time
        zero = self.model.zero
        live = [b for z in self._zones for b in (z.lower, z.upper) if b is not self._wall]
        out = [BoundaryPath("wall", ((zero, zero), (t, zero)))] + list(self._ended_boundaries)
        for b in live:
            pts = list(b.path)
            if pts[-1][0] != t:
                pts.append((t, b.x(t)))
            out.append(BoundaryPath(b.kind, tuple(pts)))
        return out

    def _need_history(self, name):
        if not self._track:
            raise ValueError(f"{name}() needs Simulation(..., history=True)")

    # --- argument checks ------------------------------------------------------------------

    def _time_arg(self, t, name):
        t = self.model.number(t, name)
        if not self.exact and (t != t or t in (float("inf"), float("-inf"))):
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
        if self._far is not None and x < self._far[1]:
            raise ValueError(f"x must be >= {self._far[1]} (the far boundary); got x = {x!r}")
        return x

    def _where(self, owner, t):
        if isinstance(owner, Boundary):
            return owner.x(t)
        if isinstance(owner, Zone):
            return owner.lower.x(t)
        return self.model.zero

    # --- reading a zone -------------------------------------------------------------------

    def _h(self, z, x, t, index):
        """h at x from the zone's uphill segment ``index``."""
        up = z.up
        return laws.height_from_invariant(self.model, up.value(index, up.q_of(x, t)), t)

    def _R(self, z, x, t, index):
        """R = r + k h at x from the zone's downhill segment ``index``."""
        down = z.down
        return laws.downhill_value(self.model, down.value(index, down.q_of(x, t)), t)

    def _edge(self, z, end, t):
        """(x, h, h_x, R_x, r) on the zone side of its lower (end=0) or upper (end=-1) edge."""
        b = z.lower if end == 0 else z.upper
        x = b.x(t)
        h = self._h(z, x, t, end)
        R = self._R(z, x, t, end)
        return x, h, z.up.slope(end), z.down.slope(end), laws.rolling_thickness(self.model, R, h)

    def _static_ahead(self, zi, x):
        """Static height, slope and next break ahead of the front of zone ``zi`` at x."""
        if zi > 0:
            below = self._zones[zi - 1].upper
            if below.kind == "tail" and x <= below.trail[0]:
                return below.trail_height(x), below.trail[2], None
        g = self._static
        nxt = g.break_below(x)
        if nxt is not None and self._far is not None and nxt <= self._far[1]:
            nxt = None
        if zi > 0 and nxt is not None:
            below = self._zones[zi - 1].upper
            if below.kind == "tail" and nxt < below.trail[0]:
                nxt = below.trail[0]
        return g.value_left(x), g.slope_left(x), nxt

    def _index(self, z) -> int:
        for i, other in enumerate(self._zones):
            if other is z:
                return i
        raise AssertionError("zone not found")

    # --- births ---------------------------------------------------------------------------------

    def _birth(self, t):
        """A zone is born at the wall: a regime-A front and the wall's first emission (MODEL.md 3.2, 3.1)."""
        m = self.model
        x = m.zero
        zi = len(self._zones)
        g_val, g_slope, _ = self._static_ahead(zi, x)
        s = laws.front_regime_A_speed(m)
        front = Boundary("front", "A", x, t, s, self._track)
        front.ahead = g_slope
        up = Family("uphill", laws.uphill_speed(m), self._ended_breaks)
        down = Family("downhill", laws.downhill_speed(m), self._ended_breaks)
        sigma = laws.front_emitted_slope(m, s, g_slope)
        up.start(sigma, up.q_of(x, t), laws.uphill_invariant(m, g_val, t))
        R_x = laws.wall_emitted_slope(m, sigma, self._inflow.slope(t))
        down.start(R_x, down.q_of(x, t), laws.wall_invariant(m, self._inflow.right(t), g_val, t))
        z = Zone(up, down, front, self._wall)
        self._zones.append(z)
        self._wall_zone = z
        self._reschedule(z, lower=True, upper=True)
        return sigma

    # --- the inflow wall ----------------------------------------------------------------------

    def _wall_emit(self, z, t, jump=False):
        """The wall reads the arriving uphill slope and emits its downhill slope (MODEL.md 3.1).

        Returns the emitted slope when it changed (a new downhill break), else None.
        """
        m = self.model
        down = z.down
        R_x = laws.wall_emitted_slope(m, z.up.slope(-1), self._inflow.slope(t))
        if not jump and abs(R_x - down.slope(-1)) <= self._slope_slack(R_x):
            return None
        h = self._h(z, m.zero, t, -1)
        value = laws.wall_invariant(m, self._inflow.right(t), h, t)
        if down.emit_upper(down.q_of(m.zero, t), R_x, value, t, m.zero) and len(down.breaks) <= 1:
            self._schedule_lower(z, t)
        return R_x

    def _on_uphill_at_wall(self, t, owner):
        z = owner.zone
        step = self._carries_step(z.up, -1)
        z.up.absorb_upper(t, self.model.zero)
        emitted = self._wall_emit(z, t, jump=step)       # a step in h becomes a downhill jump (MODEL.md 3.5)
        self._reschedule(z, upper=True)
        return self._record(t, self.model.zero, EventKind.UPHILL_AT_WALL, emitted)

    def _on_inflow(self, t, owner):
        m = self.model
        f = self._inflow
        before, after = f.left(t), f.right(t)
        z = self._wall_zone
        kind, emitted = None, None
        if after == 0 and f.slope(t) > 0:
            raise _RAMP_FROM_ZERO
        if z is not None:
            if after > 0:
                emitted = self._wall_emit(z, t, jump=before != after)
                self._reschedule(z)
                kind = EventKind.INFLOW_CHANGE
            else:
                self._stop(z, t, jump=before > 0)
                kind = EventKind.POURING_STOPPED
        elif after > 0 and before == 0:
            emitted = self._birth(t)
            kind = EventKind.POURING_STARTED
        self._schedule_inflow(t)
        return None if kind is None else self._record(t, m.zero, kind, emitted)

    def _stop(self, z, t, jump):
        """The pouring stops: the zone at the wall gets a tail at x = 0 (MODEL.md 3.3)."""
        tail = Boundary("tail", "A" if jump else "B", self.model.zero, t, self.model.zero, self._track)
        z.upper = tail
        tail.zone = z
        self._wall.zone = None
        self._wall_zone = None
        self._queue.invalidate(self._wall)
        self._tail_set(z, t)

    def _schedule_inflow(self, t):
        """Schedule the next breakpoint of the inflow schedule after t."""
        self._queue.invalidate(self._inflow_owner)
        times = self._inflow.breakpoints
        i = bisect_right(times, t)
        if i < len(times):
            self._queue.push(times[i], EventKind.INFLOW_CHANGE.rank, EventKind.INFLOW_CHANGE, self._inflow_owner)

    # --- fronts -----------------------------------------------------------------------------------

    def _front_set(self, z, t):
        """Set the front's motion from its regime and what arrives; emit; reschedule (MODEL.md 3.2).

        Returns the uphill slope emitted when it changed, else None.
        """
        m = self.model
        f = z.lower
        zi = self._index(z)
        if not self.exact:
            self._snap_to_break(z, t)
        x, h, h_x, R_x, r_front = self._edge(z, 0, t)
        if zi > 0:
            self._clip_trail(self._zones[zi - 1].upper, min(f.x0, x))
        self._commit_trail(f, x, h)
        if f.regime != "A" and r_front > self._slack_r(h, t):
            f.regime = "A"                       # a downhill jump arrived (MODEL.md 3.2)
        elif f.regime != "A" and r_front < -self._slack_r(h, t):
            raise UnsupportedRegimeError(law="front (MODEL.md 3.2)",
                                         detail=f"r = {r_front} < 0 arrived at the front")
        g_val, g_slope, _ = self._static_ahead(zi, x)
        emitted = None
        if f.regime == "A":
            s = laws.front_regime_A_speed(m)
        elif laws.front_regime_B_advances(m, R_x):
            f.regime = "B"
            s = laws.front_regime_B_speed(m, R_x, g_slope)
        else:
            f.regime = "R"
            s = laws.front_retreat_speed(m, h_x, laws.rolling_thickness(m, R_x, h_x))
        f.anchor(x, t, s)
        f.ahead = None if f.regime == "R" else g_slope
        if f.regime == "R":
            f.trail = (x, h, laws.frozen_slope(m, h_x, s))
        else:
            f.trail = None
            sigma = laws.front_emitted_slope(m, s, g_slope)
            up = z.up
            if abs(sigma - up.slope(0)) > self._slope_slack(sigma) and up.emit_lower(up.q_of(x, t), sigma, laws.uphill_invariant(m, g_val, t), t, x):
                emitted = sigma
                if len(up.breaks) <= 1:
                    self._schedule_upper(z, t)
        self._reschedule(z, lower=True)
        return emitted

    def _on_downhill_at_front(self, t, owner):
        z = owner.zone if isinstance(owner, Boundary) else owner
        x = z.lower.x(t)
        z.down.absorb_lower(t, x)
        return self._record(t, x, EventKind.DOWNHILL_AT_FRONT, self._front_set(z, t))

    def _on_uphill_at_front(self, t, owner):
        z = owner.zone if isinstance(owner, Boundary) else owner
        self._refuse_step(z, 0, "retreating front")
        x = z.lower.x(t)
        z.up.absorb_lower(t, x)
        return self._record(t, x, EventKind.UPHILL_AT_FRONT, self._front_set(z, t))

    def _on_front_at_static_break(self, t, owner):
        z = owner.zone if isinstance(owner, Boundary) else owner
        return self._record(t, z.lower.x(t), EventKind.FRONT_AT_STATIC_BREAK, self._front_set(z, t))

    def _snap_to_break(self, z, t):
        """Float mode: put a front that is within rounding of a static break exactly on it."""
        f = z.lower
        x = f.x(t)
        xs = self._static.xs
        i = bisect_right(xs, x)
        cands = xs[max(i - 1, 0):i + 1]
        zi = self._index(z)
        if zi > 0 and self._zones[zi - 1].upper.kind == "tail":
            cands = cands + [self._zones[zi - 1].upper.trail[0]]
        for xb in cands:
            if abs(xb - x) <= self._slack(x):
                f.x0, f.t0 = xb, t
                return

    def _on_front_at_far(self, t, owner):
        """A front reached the far boundary: the zone now ends there (MODEL.md 3.5)."""
        z = owner.zone
        kind, x, _ = self._far
        self._queue.invalidate(owner)
        self._close_boundary_path(owner, t)
        edge = Boundary(kind, None, x, t, self.model.zero, self._track)
        edge.zone = z
        z.lower = edge
        emitted = self._far_set(z, t)
        ev_kind = EventKind.FRONT_AT_EDGE if kind == "edge" else EventKind.FRONT_AT_CLOSED_WALL
        return self._record(t, x, ev_kind, emitted)

    def _on_downhill_at_far(self, t, owner):
        z = owner.zone
        x = owner.x0
        if owner.kind == "edge":
            self._spill(z, t)
        z.down.absorb_lower(t, x)
        emitted = self._far_set(z, t)
        kind = EventKind.DOWNHILL_AT_EDGE if owner.kind == "edge" else EventKind.DOWNHILL_AT_CLOSED_WALL
        return self._record(t, x, kind, emitted)

    def _far_set(self, z, t):
        """The far boundary emits what the laws give (MODEL.md 3.5); returns the new uphill slope or None."""
        m = self.model
        b = z.lower
        x = b.x0
        up = z.up
        if b.kind == "edge":
            self._outflow_t0, self._outflow_r = t, self._edge_r(t)
            slope = laws.open_edge_emitted_slope(m)
            h = self._far[2]
        else:
            R, R_x = self._R(z, x, t, 0), z.down.slope(0)
            if not R_x >= m.k_theta - laws._slack(m, m.k_theta):
                # the zone detaches from the wall as a retreating front (MODEL.md 3.5, 3.2)
                front = Boundary("front", "B", x, t, m.zero, self._track)
                front.zone = z
                z.lower = front
                self._queue.invalidate(b)
                self._close_boundary_path(b, t)
                return self._front_set(z, t)
            slope = laws.closed_wall_emitted_slope(m, R_x)
            h = laws.closed_wall_height(m, R)
        emitted = None
        if up.emit_lower(up.q_of(x, t), slope, laws.uphill_invariant(m, h, t), t, x):
            emitted = slope
            if len(up.breaks) <= 1:
                self._schedule_upper(z, t)
        self._reschedule(z, lower=True)
        return emitted

    def _edge_r(self, t):
        """r at the open edge now, on the lowest zone's side."""
        z = self._zones[0]
        return laws.rolling_thickness(self.model, self._R(z, self._far[1], t, 0), self._far[2])

    def _outflow_since(self, t):
        """What spilled since the last edge event: v times the integral of r(-L), which is linear in t."""
        if self._outflow_t0 is None:
            return self.model.zero
        return laws.edge_flux(self.model, (self._outflow_r + self._edge_r(t)) * (t - self._outflow_t0) / 2)

    def _spill(self, z, t):
        """Bank the mass spilled up to t (before the edge's downhill segment changes)."""
        self._outflow_done += self._outflow_since(t)
        self._outflow_t0 = None

    def _on_steady_state(self, t, owner):
        self._steady = True
        return self._record(t, self._far[1], EventKind.STEADY_STATE, None)

    def _on_front_A_to_B(self, t, owner):
        z = owner.zone if isinstance(owner, Boundary) else owner
        z.lower.regime = "B"
        return self._record(t, z.lower.x(t), EventKind.FRONT_A_TO_B, self._front_set(z, t))

    # --- tails -------------------------------------------------------------------------------------

    def _tail_set(self, z, t):
        """Set the tail's motion from its regime and what arrives (MODEL.md 3.3)."""
        m = self.model
        tl = z.upper
        x, h, h_x, R_x, r_minus = self._edge(z, -1, t)
        self._commit_trail(tl, x, h)
        if tl.regime == "B" and r_minus > self._slack_r(h, t):
            tl.regime = "A"                      # it overtook a jump
        elif tl.regime == "A" and r_minus <= self._slack_r(h, t):
            tl.regime = "B"
        if tl.regime == "A":
            s = laws.tail_regime_A_speed(m)
        else:
            s = laws.tail_regime_B_speed(m, h_x, laws.rolling_thickness(m, R_x, h_x))
        tl.anchor(x, t, s)
        tl.trail = (x, h, laws.frozen_slope(m, h_x, s))
        self._reschedule(z, upper=True)
        zi = self._index(z)
        if zi + 1 < len(self._zones):
            self._schedule_lower(self._zones[zi + 1], t)

    def _carries_step(self, up, end):
        """True when the uphill break at this end of the family is a step in h (a jump of w)."""
        if not up.breaks:
            return False
        i = 0 if end == 0 else len(up.breaks) - 1
        q = up.breaks[i]
        return abs(up.value(i + 1, q) - up.value(i, q)) > self._slack(up.value(i, q))

    def _refuse_step(self, z, end, where):
        if self._carries_step(z.up, end):
            raise UnsupportedRegimeError(
                law=f"{where} (MODEL.md 3.3, 3.5)",
                detail="a step in h reflected by the closed wall reaches it; the laws cover continuous h there")

    def _on_uphill_at_tail(self, t, owner):
        z = owner.zone if isinstance(owner, Boundary) else owner
        self._refuse_step(z, -1, "tail")
        x = z.upper.x(t)
        z.up.absorb_upper(t, x)
        self._tail_set(z, t)
        return self._record(t, x, EventKind.UPHILL_AT_TAIL, None)

    def _on_downhill_at_tail(self, t, owner):
        z = owner.zone if isinstance(owner, Boundary) else owner
        x = z.upper.x(t)
        z.down.absorb_upper(t, x)
        self._tail_set(z, t)
        return self._record(t, x, EventKind.DOWNHILL_AT_TAIL, None)

    def _on_tail_A_to_B(self, t, owner):
        z = owner.zone if isinstance(owner, Boundary) else owner
        z.upper.regime = "B"
        self._tail_set(z, t)
        return self._record(t, z.upper.x(t), EventKind.TAIL_A_TO_B, None)

    def _clip_trail(self, tail, low):
        """The front above rolled down to ``low`` over the tail's pending trail: the trail now starts there."""
        if tail.kind == "tail" and low < tail.trail[0]:
            tail.trail = (low, tail.trail_height(low), tail.trail[2])

    def _commit_trail(self, b, x, h):
        """Write the static surface a boundary laid since its anchor into the static profile.

        A tail's trail is written only up to the front of the zone above it: that front has
        rolled over the rest of it since.
        """
        if b.trail is None:
            return
        tx, th, slope = b.trail
        if x < tx:
            zi = self._index(b.zone)
            if zi + 1 < len(self._zones):
                top = self._zones[zi + 1].lower.x(self.time)
                if top < tx:
                    tx, th = top, b.trail_height(top)
            if x < tx:
                self._static.assign(x, tx, h, th)
        elif x > tx:
            self._static.assign(tx, x, th, h)

    # --- zones: detachment and freezing ------------------------------------------------------

    def _on_detachment(self, t, owner):
        """r reached 0 inside the zone: split it into a zone with a tail and one with a front (MODEL.md 3.4)."""
        z = owner
        m = self.model
        x = z.split_at
        if isinstance(x, tuple):
            raise UnsupportedRegimeError(
                law="detachment (MODEL.md 3.4, 3.5)", x=x[1],
                detail="a break crosses a step of h reflected by the closed wall and r would drop below "
                       "0 at once; the laws cover a zero of r that is reached continuously")
        qu, qd = z.up.q_of(x, t), z.down.q_of(x, t)
        upper_up = z.up.split(qu, t, self._ended_breaks, self._slack(qu))
        upper_down = z.down.split(qd, t, self._ended_breaks, self._slack(qd))
        old_upper = z.upper
        front = Boundary("front", "B", x, t, m.zero, self._track)
        tail = Boundary("tail", "B", x, t, m.zero, self._track)
        new = Zone(upper_up, upper_down, front, old_upper)
        z.upper = tail
        tail.zone = z
        self._zones.insert(self._index(z) + 1, new)
        if self._wall_zone is z:
            self._wall_zone = new
        _, h, _, _, r_below = self._edge(z, -1, t)
        tail.regime = "A" if r_below > self._slack_r(h, t) else "B"
        self._tail_set(z, t)
        r_above = self._edge(new, 0, t)[4]
        front.regime = "A" if r_above > self._slack_r(h, t) else "B"
        emitted = self._front_set(new, t)
        self._reschedule(new, upper=True)
        return self._record(t, x, EventKind.DETACHMENT, emitted)

    def _on_zone_frozen(self, t, owner):
        z = owner.zone if isinstance(owner, Boundary) else owner
        """The edges of a zone met: it vanishes, and everything it covered is static (MODEL.md 3.3)."""
        x = z.lower.x(t)
        if z.upper is self._wall and self._inflow.right(t) > 0:
            raise UnsupportedRegimeError(law="zone at the inflow wall (MODEL.md 3.1)",
                                         detail=f"a front reached the wall while r0 = {self._inflow.right(t)} > 0")
        h = self._h(z, x, t, 0)
        zi = self._index(z)
        if z.lower.kind == "edge":
            self._spill(z, t)
        if zi > 0:
            self._clip_trail(self._zones[zi - 1].upper, min(z.lower.x0, x))
        for b in (z.lower, z.upper):
            self._commit_trail(b, x, h)
        z.up.close_all(t)
        z.down.close_all(t)
        zi = self._index(z)
        del self._zones[zi]
        for owner in (z, z.lower, z.upper):
            self._queue.invalidate(owner)
        for b in (z.lower, z.upper):
            if b is self._wall:
                b.zone = None
                self._wall_zone = None
            else:
                self._close_boundary_path(b, t)
        if zi < len(self._zones):
            self._schedule_lower(self._zones[zi], t)
        return self._record(t, x, EventKind.ZONE_FROZEN, None)

    def _close_boundary_path(self, b, t):
        if b.path is not None:
            pts = list(b.path)
            if pts[-1][0] != t:
                pts.append((t, b.x(t)))
            self._ended_boundaries.append(BoundaryPath(b.kind, tuple(pts)))

    # --- scheduling -----------------------------------------------------------------------------

    def _slack(self, scale):
        return 0 if self.exact else 1e-9 * (1 + abs(scale))

    def _slope_slack(self, slope):
        """Float mode: two emitted slopes this close are one (a few ulps; consecutive layers of a
        long run differ by ~0.1 theta_f / m^2, far more up to m ~ 10^6)."""
        return 0 if self.exact else 1e-14 * (1 + abs(slope))

    def _slack_r(self, h, t):
        """Rounding allowance for r = u - c t - k h, whose float error grows with h and c t."""
        return 0 if self.exact else 1e-9 * (1 + abs(h) + abs(self.model.c * t))

    def _push(self, when, now, kind, owner):
        if when < now:
            if self.exact:
                raise AssertionError(f"{kind} scheduled at {when}, before the current time {now}")
            when = now
        self._queue.push(when, kind.rank, kind, owner)

    def _reschedule(self, z, lower=False, upper=False):
        """Reschedule what depends on the zone: its interior, and the named edges."""
        t = self.time
        if lower:
            self._schedule_lower(z, t)
        if upper:
            self._schedule_upper(z, t)
        self._schedule_interior(z, t)
        if z.lower.kind == "edge" and not self._steady:
            self._schedule_steady(z, t)

    def _schedule_steady(self, z, t):
        """An open-edge pile is steady once h = theta_f (x + L) + h_edge and r = r0 (MODEL.md 3.5)."""
        self._queue.invalidate(self._steady_owner)
        m = self.model
        times = self._inflow.breakpoints
        if (z.upper is self._wall and not z.up.breaks and not z.down.breaks and (not times or times[-1] <= t)
                and z.up.slope(0) == laws.open_edge_emitted_slope(m)
                and z.down.slope(0) == laws.wall_emitted_slope(m, z.up.slope(0), m.zero)):
            self._push(t, t, EventKind.STEADY_STATE, self._steady_owner)

    def _meet(self, x, s, q, fam, t):
        """Time when a boundary at x moving at s meets the break at coordinate q of ``fam`` (None if never)."""
        xb = fam.x_of(q, t)
        ds = s - fam.speed
        if ds == 0:
            return None
        when = t + (xb - x) / ds
        return when if when >= t - self._slack(t) else None

    def _earlier(self, a, b):
        return _earlier(a, b, self._slack(b[0]))

    def _schedule_lower(self, z, t):
        """(Re)schedule the front's next event from its current state."""
        m = self.model
        f = z.lower
        self._queue.invalidate(f)
        x = f.x(t)
        best = None
        if f.kind != "front":                       # the far boundary: only downhill arrivals
            if z.down.breaks:
                when = self._meet(x, f.speed, z.down.breaks[0], z.down, t)
                if when is not None:
                    kind = EventKind.DOWNHILL_AT_EDGE if f.kind == "edge" else EventKind.DOWNHILL_AT_CLOSED_WALL
                    self._push(when, t, kind, f)
            return
        if self._far is not None and f.speed < 0:
            kind = EventKind.FRONT_AT_EDGE if self._far[0] == "edge" else EventKind.FRONT_AT_CLOSED_WALL
            best = (t + (self._far[1] - x) / f.speed, kind)
        if f.regime == "A":
            g_val, g_slope, nxt = self._static_ahead(self._index(z), x)
            rate = laws.front_regime_A_rate(m, g_slope)
            if rate < 0:
                r_minus = self._edge(z, 0, t)[4]
                best = self._earlier(best, (t + r_minus / -rate, EventKind.FRONT_A_TO_B))
        else:
            nxt = self._static_ahead(self._index(z), x)[2] if f.regime == "B" else None
            if z.down.breaks:
                when = self._meet(x, f.speed, z.down.breaks[0], z.down, t)
                if when is not None:
                    best = self._earlier(best, (when, EventKind.DOWNHILL_AT_FRONT))
            if f.regime == "R" and z.up.breaks and f.speed > z.up.speed:
                when = self._meet(x, f.speed, z.up.breaks[0], z.up, t)
                if when is not None:
                    best = self._earlier(best, (when, EventKind.UPHILL_AT_FRONT))
        ahead = self._static_ahead(self._index(z), x)[1]
        if f.regime != "R" and f.ahead is not None and abs(ahead - f.ahead) > self._slack(ahead):
            best = (t, EventKind.FRONT_AT_STATIC_BREAK)     # it sits on a break it has not yet read
        elif f.regime != "R" and nxt is not None and f.speed < 0:
            best = self._earlier(best, (t + (nxt - x) / f.speed, EventKind.FRONT_AT_STATIC_BREAK))
        if best is not None:
            self._push(best[0], t, best[1], f)

    def _schedule_upper(self, z, t):
        """(Re)schedule the next event of the zone's upper edge (the wall or a tail)."""
        b = z.upper
        self._queue.invalidate(b)
        x = b.x(t)
        best = None
        if z.up.breaks:
            when = self._meet(x, b.speed, z.up.breaks[-1], z.up, t)
            if when is not None:
                kind = EventKind.UPHILL_AT_WALL if b is self._wall else EventKind.UPHILL_AT_TAIL
                best = (when, kind)
        if b.kind == "tail":
            if b.regime == "B" and z.down.breaks:
                when = self._meet(x, b.speed, z.down.breaks[-1], z.down, t)
                if when is not None:
                    best = self._earlier(best, (when, EventKind.DOWNHILL_AT_TAIL))
            if b.regime == "A":
                _, _, h_x, _, r_minus = self._edge(z, -1, t)
                rate = laws.tail_regime_A_rate(self.model, h_x)
                if rate < 0:
                    best = self._earlier(best, (t + r_minus / -rate, EventKind.TAIL_A_TO_B))
        if best is not None:
            self._push(best[0], t, best[1], b)

    def _schedule_interior(self, z, t):
        """(Re)schedule the zone's detachment or freezing (MODEL.md 3.3, 3.4)."""
        self._queue.invalidate(z)
        lo, hi = z.lower, z.upper
        best = None
        x_lo, x_hi = lo.x(t), hi.x(t)
        if lo.speed > hi.speed:
            best = (t + (x_hi - x_lo) / (lo.speed - hi.speed), EventKind.ZONE_FROZEN, None)
        if z.up.breaks or z.down.breaks:
            found = self._first_zero(z, t)
            if found is not None and (best is None or found[0] < best[0]):
                best = (found[0], EventKind.DETACHMENT, found[1])
        if best is not None:
            when, kind, z.split_at = best
            self._push(when, t, kind, z)

    def _first_zero(self, z, t):
        """The first time r reaches 0 at a break inside the zone, following every crossing exactly.

        Between crossings r at a break changes linearly: at a downhill break at
        ``v_u (h_x - theta_f)``, at an uphill break at ``(v + v_u)(R_x - k theta_f)`` (MODEL.md 2).
        A zero reached only when the break meets an edge of the zone does not count.
        Returns ``(time, x)`` or None. Runtime complexity: O(n_u n_d).
        """
        m = self.model
        up, down = z.up, z.down
        lo, hi = z.lower, z.upper
        xl, xh = lo.x(t), hi.x(t)
        uq = list(up.breaks)
        dq = list(down.breaks)
        ux = [up.x_of(q, t) for q in uq]
        dx = [down.x_of(q, t) for q in dq]
        gap = up.speed - down.speed                           # closing speed v_u + v
        # jumps carried by the breaks, constant along them: [h] at uphill, [R] at downhill breaks
        h_jump = [up.value(i + 1, q) - up.value(i, q) for i, q in enumerate(uq)]
        R_jump = [down.value(j + 1, q) - down.value(j, q) for j, q in enumerate(dq)]
        best = None

        def leave(x, speed):
            """When a characteristic at x with this speed meets an edge that comes toward it."""
            out = None
            if lo.speed > speed:
                out = t + (x - xl) / (lo.speed - speed)
            if hi.speed < speed:
                when = t + (xh - x) / (speed - hi.speed)
                out = when if out is None or when < out else out
            return out

        # downhill breaks: r on both sides, the lower counts; h_x from the uphill segment the break
        # is in, changing each time it crosses an uphill break below it (r jumps by k [h] there)
        for j, (q, x) in enumerate(zip(dq, dx)):
            i = up.index_left(up.q_of(x, t))               # segment it is in (entering from above)
            h = self._h(z, x, t, i)
            r = laws.rolling_thickness(m, min(self._R(z, x, t, j), self._R(z, x, t, j + 1)), h)
            pieces = ((laws.rolling_rate_on_downhill(m, up.slope(n)),
                       t + (x - ux[n - 1]) / gap if n > 0 else None,
                       -laws.rolling_thickness(m, 0, h_jump[n - 1]) if n > 0 else None)
                      for n in range(i, -1, -1))
            found = self._zero_along(t, r, pieces, leave(x, down.speed), best and best[0])
            if found is not None:
                best = (found[0], q, down, found[1])
        # uphill breaks: R_x from the downhill segment the break is in, changing each time it
        # crosses a downhill break above it (r jumps by [R] there)
        for i, (q, x) in enumerate(zip(uq, ux)):
            j = down.index_right(down.q_of(x, t))
            r = laws.rolling_thickness(m, self._R(z, x, t, j), self._h(z, x, t, i))
            pieces = ((laws.rolling_rate_on_uphill(m, down.slope(n)),
                       t + (dx[n] - x) / gap if n < len(dx) else None,
                       R_jump[n] if n < len(dx) else None) for n in range(j, len(dx) + 1))
            found = self._zero_along(t, r, pieces, leave(x, up.speed), best and best[0])
            if found is not None:
                best = (found[0], q, up, found[1])
        if best is None:
            return None
        hit, q, fam, how = best
        x = fam.x_of(q, hit)
        return hit, (x if how is None else ("step", x))

    def _zero_along(self, t, r, pieces, end, bound):
        """Follow r along one break from time t; return (time, how) of its first zero, or None.

        ``pieces`` yields, for each stretch between crossings, the rate of r, the time of the next
        crossing (None: none before the break leaves) and the jump of r there. ``end`` is when the
        break meets an edge of its zone (a zero then does not count); ``bound`` is the earliest zero
        already found elsewhere. ``how`` is None, or "step" when a crossing drops r below 0 at once.
        """
        tc = t
        for rate, nxt, jump in pieces:
            crossing = nxt is not None and (end is None or nxt < end)
            stop = nxt if crossing else end
            if rate < 0:
                hit = tc + r / -rate
                if (stop is None or hit <= stop) and (end is None or hit < end - self._slack(end)):
                    return None if bound is not None and hit >= bound else (hit, None)
            if not crossing or (bound is not None and stop >= bound):
                return None
            r += rate * (stop - tc) + jump
            tc = stop
            if r < -self._slack_r(r, tc):          # crossing a step of h: not a law's case
                return None if bound is not None and tc >= bound else (tc, "step")
        return None

    # --- events -----------------------------------------------------------------------------------

    def _record(self, t, x, kind, emitted):
        self._count += 1
        speed = self._zones[0].lower.speed if self._zones else None
        return Event(self._count, t, x, kind, emitted, speed)

    # --- profiles -------------------------------------------------------------------------------

    def _zone_points(self, z, t):
        """Points (x, h_left, h_right, r_left, r_right) across the zone, from its lower to its upper edge.

        Breaks sitting exactly on an edge count on the side they are on, so a jump at the wall just
        emitted shows as a jump there.
        """
        m = self.model
        up, down = z.up, z.down
        x_lo, x_hi = z.lower.x(t), z.upper.x(t)
        # in float mode a break can sit a rounding error outside its zone: put it on the edge
        ux = [min(max(up.x_of(q, t), x_lo), x_hi) for q in up.breaks]
        dx = [min(max(down.x_of(q, t), x_lo), x_hi) for q in down.breaks]

        def values(x, i, j):
            h = self._h(z, x, t, i)
            return h, laws.rolling_thickness(m, self._R(z, x, t, j), h)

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

    def _static_between(self, a, b, below, above):
        """Static points ``(x, left, right)`` on [a, b] (a None: from far left), honouring pending trails.

        ``below`` is the upper edge of the zone below (a tail lays its trail above itself) and
        ``above`` the lower edge of the zone above (a retreating front lays its trail below itself).
        """
        g = self._static
        ta = below.trail[0] if below is not None and below.kind == "tail" else None
        tb = above.trail[0] if above is not None and above.regime == "R" else None

        def value(x, side):
            if ta is not None and x <= ta:
                return below.trail_height(x)
            if tb is not None and x >= tb:
                return above.trail_height(x)
            return g.value_left(x) if side == "left" else g.value_right(x)

        xs = {b} if a is None else {a, b}
        xs.update(x for x in g.xs if (a is None or a < x) and x < b)
        xs.update(x for x in (ta, tb) if x is not None and (a is None or a < x) and x < b)
        return [(x, value(x, "left"), value(x, "right")) for x in sorted(xs)]

    def _build_profiles(self, t):
        zero = self.model.zero
        h_pts, r_pts = [], []

        def add_static(points):
            for x, l, r in points:
                h_pts.append((x, l, r))
                r_pts.append((x, zero, zero))

        a, below = (None if self._far is None else self._far[1]), None
        for z in self._zones:
            if z.lower.x(t) != a or a is None:
                add_static(self._static_between(a, z.lower.x(t), below, z.lower))
            for x, hl, hr, rl, rr in self._zone_points(z, t):
                h_pts.append((x, hl, hr))
                r_pts.append((x, rl, rr))
            a, below = z.upper.x(t), z.upper
        if a is None or a < zero:
            add_static(self._static_between(a, zero, below, None))
        h_pts = _dedupe(h_pts)
        x, hl, _ = h_pts[-1]
        h_pts[-1] = (x, hl, hl)                 # nothing lies beyond the wall
        if self._far is not None:
            x, _, hr = h_pts[0]
            h_pts[0] = (x, hr, hr)              # nor beyond the far boundary
        return PiecewiseLinear(_dedupe(r_pts)), PiecewiseLinear(h_pts)

    def _mass_now(self):
        zero = self.model.zero
        r, h = self.profiles()
        total = r + h
        if self._far is not None:
            return total.integral(self._far[1], zero)
        a = min(total.breakpoints[0], zero) if total.breakpoints else zero
        return total.integral(a, zero) - self._initial.constant_left * (zero - a)

    # --- invariants ---------------------------------------------------------------------------

    def _check(self) -> None:
        """Assert the invariants of MODEL.md section 5 and the engine's own bookkeeping.

        Runtime complexity: O(n) in the number of breaks, plus the detachment scan.
        """
        m = self.model
        t = self.time
        tol = (lambda scale: 0) if self.exact else (lambda scale: 1e-9 * (1 + abs(scale)))
        prev_hi = None
        for z in self._zones:
            x_lo, x_hi = z.lower.x(t), z.upper.x(t)
            assert x_lo <= x_hi + tol(x_hi) and x_hi <= tol(x_hi), f"zone [{x_lo}, {x_hi}] is inverted or past the wall"
            assert prev_hi is None or prev_hi <= x_lo + tol(x_lo), "zones overlap"
            prev_hi = x_hi
            for fam in (z.up, z.down):
                assert len(fam.segments) == len(fam.breaks) + 1, "segments and breaks out of step"
                qs = list(fam.breaks)
                assert all(a < b for a, b in zip(qs, qs[1:])), "breaks out of order"
                for q in qs:
                    x = fam.x_of(q, t)
                    assert x_lo - tol(x) <= x <= x_hi + tol(x), f"break at {x} outside its zone [{x_lo}, {x_hi}]"
            x, h, h_x, R_x, r_lo = self._edge(z, 0, t)
            rtol = 10 * self._slack_r(h, t)
            if z.lower.kind == "edge":
                assert r_lo >= -rtol and abs(h - self._far[2]) <= rtol, f"open edge with r = {r_lo}, h = {h}"
            elif z.lower.kind == "closed":
                assert abs(r_lo) <= rtol, f"r = {r_lo} at the closed wall"
            elif z.lower.regime == "A":
                assert r_lo >= -rtol, f"regime-A front with r- = {r_lo}"
            else:
                assert abs(r_lo) <= rtol, f"r = {r_lo} at a regime-{z.lower.regime} front"
            x, h, h_x, R_x, r_hi = self._edge(z, -1, t)
            rtol = 10 * self._slack_r(h, t)
            if z.upper is self._wall:
                assert abs(r_hi - self._inflow.right(t)) <= rtol, f"r = {r_hi} at the wall, r0 = {self._inflow.right(t)}"
            elif z.upper.regime == "B":
                assert abs(r_hi) <= rtol, f"r = {r_hi} at a regime-B tail"
            else:
                assert r_hi >= -rtol, f"regime-A tail with r- = {r_hi}"
        assert (self._wall_zone is None) == (not self._zones or self._zones[-1].upper is not self._wall)
        r, h = self.profiles()
        assert r.min() >= -tol(r.max()), f"r < 0: min r = {r.min()}"
        gap = h - self._initial
        assert gap.min() >= -tol(h.max()), f"h below the initial pile by {gap.min()}"
        worst = max(h.slopes(), default=m.zero)
        assert worst <= m.theta_f + tol(m.theta_f), f"slope {worst} of h above theta_f"
        closed = self._far is not None and self._far[0] == "closed"
        assert not h.jumps or not self.exact or closed, f"h jumps at {h.jumps}"
        if self._far is not None:
            assert all(x_lo >= self._far[1] for x_lo, _ in self.zones()), "a zone beyond the far boundary"
        balance = self._mass_now() + self.outflow() - self._mass0 - self.inflow_mass()
        assert abs(balance) <= tol(self.inflow_mass()) * 10, f"mass balance off by {balance}"
        for e in self._queue.live():
            assert e[0] >= t - tol(t), f"live event {e[3]} at {e[0]} in the past (now {t})"


def _earlier(a, b, slack=0):
    """The earlier of two (time, kind) candidates; at equal times (within slack) the first one."""
    return b if a is None or b[0] < a[0] - slack else a


def _dedupe(points):
    """Merge points with the same x (the left value of the first, the right value of the last)."""
    out = []
    for p in points:
        if out and out[-1][0] == p[0]:
            out[-1] = (p[0], out[-1][1], p[2])
        else:
            out.append(p)
    return out


_HANDLERS = {
    EventKind.ZONE_FROZEN: Simulation._on_zone_frozen,
    EventKind.POURING_STOPPED: Simulation._on_inflow,
    EventKind.POURING_STARTED: Simulation._on_inflow,
    EventKind.INFLOW_CHANGE: Simulation._on_inflow,
    EventKind.UPHILL_AT_WALL: Simulation._on_uphill_at_wall,
    EventKind.UPHILL_AT_TAIL: Simulation._on_uphill_at_tail,
    EventKind.DOWNHILL_AT_TAIL: Simulation._on_downhill_at_tail,
    EventKind.TAIL_A_TO_B: Simulation._on_tail_A_to_B,
    EventKind.DETACHMENT: Simulation._on_detachment,
    EventKind.DOWNHILL_AT_FRONT: Simulation._on_downhill_at_front,
    EventKind.UPHILL_AT_FRONT: Simulation._on_uphill_at_front,
    EventKind.FRONT_AT_STATIC_BREAK: Simulation._on_front_at_static_break,
    EventKind.FRONT_A_TO_B: Simulation._on_front_A_to_B,
    EventKind.FRONT_AT_EDGE: Simulation._on_front_at_far,
    EventKind.FRONT_AT_CLOSED_WALL: Simulation._on_front_at_far,
    EventKind.DOWNHILL_AT_EDGE: Simulation._on_downhill_at_far,
    EventKind.DOWNHILL_AT_CLOSED_WALL: Simulation._on_downhill_at_far,
    EventKind.STEADY_STATE: Simulation._on_steady_state,
}
