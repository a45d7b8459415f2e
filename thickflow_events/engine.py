"""The event loop and the public API: ``Simulation``.

There is no grid. Each rolling zone holds its two characteristic families (``family.py``, docs/model.md
§2), in whose coordinates every break is fixed. The boundaries of a zone, and the zone's
interior, are *owners* (``boundaries.py``, ``zone.py``): each computes its own certificate (the
time and kind of its next event) and handles its own events with the laws of ``laws.py``.

The loop is small: pop the earliest live entry ``(time, rank, sequence, kind, owner)``, let its
owner fire, and recompute the certificates of exactly the owners it touched. Simultaneous events
are taken by the rank of their kind (the order of ``EventKind``), then in the order they were
scheduled. Crossings of breaks of the two families change nothing (the families do not
interact), so they are not events; the detachment certificate follows r along every break across
every crossing.
"""

from __future__ import annotations

from collections import Counter
from typing import Iterator

import numpy as np

from . import checks, fastpath, laws, profile
from .errors import UnsupportedRegimeError
from .events import Event, EventKind
from .family import BoundaryPath
from .model import ThickFlow
from .piecewise import PiecewiseLinear
from .queue import EventQueue
from .layer import start_layers
from .scenario import far_boundary, inflow_function, pile_points, rolling_layers
from .state import RunState
from .static import StaticProfile

__all__ = ["Simulation", "Event", "EventKind"]

#: Events at one instant beyond which a run that makes no progress in time is an error: this many,
#: plus a few for each break in flight.
INSTANT_BOUND = 1000


def run_scales(model, inflow, pile_pts, far, rolling=None):
    """The problem's own scales ``(length, time, height)`` for the float number policy.

    Lengths: the layer width of the largest inflow (or initial rolling layer), the pile's extent,
    the far boundary's distance and the initial layer's extent; times: the first event time of the
    largest inflow or layer; heights: the largest inflow, layer and the pile's heights.
    """
    values = [abs(v) for p in inflow.points for v in p[1:]] + [abs(inflow.constant_left)]
    if rolling is not None:                      # (lowest x, largest r) of the initial rolling layer
        values.append(rolling[1])
    r0 = max(values) or 1
    heights = [abs(h) for _, h, _ in pile_pts]
    length = max([laws.layer_width(model, r0), abs(pile_pts[0][0])]
                 + ([abs(far.at)] if far is not None else [])
                 + ([abs(rolling[0])] if rolling is not None else []))
    return {"length": length, "time": laws.first_event_time(model, r0), "height": max([r0, *heights])}


class Simulation:
    """An exact event-driven solution of the thick-flow equations.

    ``Simulation(model, r0=...)`` pours a constant inflow r0 at the wall x = 0 onto an empty flat
    floor from t = 0 (the problem of "How sandpiles spill"). ``inflow=[(t0, q0), (t1, q1), ...]``
    gives a schedule instead (linear between points, a repeated time is a jump, constant after the
    last point), and ``pile=[(x0, h0), ..., (0, hN)]`` an initial static pile (flat at h0 left of
    its first point). ``rolling=[(x0, r0), ...]`` gives a rolling layer at t = 0 in the same
    convention (a repeated x is a jump, r = 0 outside the points): each interval where it is > 0 is
    a zone from the start, and with no ``r0`` or ``inflow`` nothing is poured (an avalanche
    started by a pulse, docs/model.md §3.7). ``ThickFlow(..., theta_max=...)`` lets the pile stand
    above theta_f. ``far=OpenEdge(at=-L)`` or ``far=ClosedWall(at=-L)`` ends the domain. The
    run's number type is the model's: with an exact model every time, place and value is a
    Fraction, and a float passed in raises TypeError.

    ``check=True`` asserts the invariants (``checks.py``) after every event; ``history=True`` keeps
    every processed event in ``sim.history`` and the paths of every break and boundary
    (``break_paths()``, ``boundary_paths()``). ``fast=False`` turns off the fast path for the
    paper's configuration (``fastpath.py``), which gives exactly the same events; it is off anyway
    with ``check`` or ``history``.

    >>> from fractions import Fraction
    >>> sim = Simulation(ThickFlow(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2)), r0=1)
    >>> ev = next(sim.events())
    >>> ev.kind.value, ev.time, ev.x
    ('front_A_to_B', Fraction(26, 3), Fraction(-13, 5))
    """

    def __init__(self, model: ThickFlow, *, r0=None, inflow=None, pile=None, far=None, rolling=None,
                 check: bool = False, history: bool = False, fast: bool = True):
        if not isinstance(model, ThickFlow):
            raise TypeError(f"model must be a ThickFlow (got {model!r}); "
                            f"build one with ThickFlow(v=..., v_u=..., theta_f=...)")
        zero = model.zero
        pts = pile_points(model, pile) if pile is not None else [(zero, zero, zero)]
        far = far_boundary(model, far, pts)
        layers = rolling_layers(model, rolling, pts, far) if rolling is not None else None
        if layers is not None and r0 is None and inflow is None:
            inflow = [(0, 0)]                          # an avalanche started by a pulse: nothing poured
        inflow = inflow_function(model, r0=r0, inflow=inflow)
        self._setup(model, inflow=inflow, initial=PiecewiseLinear(pts), ground=StaticProfile(pts), far=far,
                    time=zero, count=0, mass0=None, check=check, fast=fast and layers is None, history=history,
                    rolling=None if layers is None else (min(z[0][0] for z in layers),
                                                          max(max(a, b) for z in layers for _, a, b in z)))
        state = self._state
        if layers is not None:
            try:
                touched = start_layers(state, layers)
            except UnsupportedRegimeError as exc:
                raise exc.at(zero, None) from None
            self._reschedule(touched)
            self._cache = None
            self._mass0 = self.mass()
        if state.wall_zone is None and (inflow.right(zero) > 0 or inflow.slope(zero) > 0):
            try:
                _, touched = state.schedule.birth(state, zero)
            except UnsupportedRegimeError as exc:
                raise exc.at(zero, zero) from None
            self._reschedule(touched)
        self._reschedule([state.schedule])

    @classmethod
    def blank(cls, model, *, inflow, initial, ground, far, time, count, mass0, check=False, fast=True,
              rolling=None):
        """A simulation at ``time`` with this scenario and ground but no zone yet (for checkpoints:
        ``io.from_json`` fills it with ``restore_zones``). ``rolling`` is ``(lowest x, largest r)`` of
        the run's initial rolling layer, if it had one."""
        sim = cls.__new__(cls)
        sim._setup(model, inflow=inflow, initial=initial, ground=ground, far=far, time=time, count=count,
                   mass0=mass0, check=check, fast=fast, rolling=rolling)
        if rolling is not None:
            sim._state.start_low = rolling[0]
        return sim

    @property
    def initial_layer(self):
        """``(lowest x, largest r)`` of the rolling layer at t = 0, or None when the run started with
        nothing rolling (docs/model.md §3.7)."""
        return self._rolling

    def _setup(self, model, *, inflow, initial, ground, far, time, count, mass0, check, fast, history=False,
               rolling=None):
        """Set every field of a simulation with no zone yet (a new run, or one read from a checkpoint)."""
        self.model = model
        self.exact = model.exact
        scales = run_scales(model, inflow, initial.points or [(model.zero, model.zero, model.zero)], far, rolling)
        self.policy = model.policy.for_run(**scales)
        self._state = RunState(model, self.policy, inflow=inflow, initial=initial, ground=ground, far=far,
                               track=history)
        self._rolling = rolling
        self.time = time
        self._check_each = bool(check)
        self.history = [] if history else None
        self._count = count
        self._queue = EventQueue()
        self._fast_option = bool(fast)
        self._fast = (fastpath.FastPath() if fast and not history and not check and far is None else None)
        self._in_fast = False
        self._cache = None
        self._instant = (None, 0, None)
        self._mass0 = self.mass() if mass0 is None else mass0
        self._cache = None

    # --- checkpoints ---------------------------------------------------------------------------

    def to_json(self) -> str:
        """The independent state as a JSON string, exact values as "p/q" (see ``thickflow_events.io``)."""
        from . import io
        return io.to_json(self)

    @classmethod
    def from_json(cls, text: str) -> "Simulation":
        """Resume from ``to_json`` output into exactly the same event stream; ValueError names a bad field."""
        from . import io
        return io.from_json(cls, text)

    # --- state for inspection, checks and checkpoints ---------------------------------------------

    @property
    def state(self) -> RunState:
        """The engine's state: zones, their families and edges, the ground, the far boundary (read only)."""
        return self._state

    @property
    def initial_mass(self):
        """The mass at t = 0 (what ``mass()`` is balanced against)."""
        return self._mass0

    @property
    def options(self) -> dict:
        """The options the run was made with: ``check``, ``fast`` and ``history``."""
        return {"check": self._check_each, "fast": self._fast_option, "history": self.history is not None}

    def scheduled(self) -> list:
        """The live queue entries ``(time, kind, owner)`` in order. Runtime complexity: O(n)."""
        if self._in_fast:
            self._leave_fast()
        return [(e[0], e[3], e[4]) for e in self._queue.live()]

    def restore_zones(self, zones, queue_entries=None) -> None:
        """Put checkpointed zones in place and schedule what they imply (for ``io.from_json``).

        ``queue_entries``, when given, is ``[(time, kind, owner), ...]`` in the order to keep ties as
        they were saved; each must be what the owner's own certificate gives now (in float mode,
        within the number policy's rounding; the saved times are kept, so the run goes on exactly
        as it would have).
        """
        state = self._state
        state.zones[:] = zones
        owners = [state.schedule]
        for z in zones:
            owners += [z.lower, z.upper, z]
        self._reschedule(owners)
        if queue_entries is None:
            return
        pol = self.policy
        rebuilt = {id(owner): (time, kind) for time, kind, owner in self.scheduled()}
        times = [time for time, _ in rebuilt.values()]
        seen = set()
        for time, kind, owner in queue_entries:
            if id(owner) in seen:
                raise ValueError(f"checkpoint queue holds a second entry ({kind.value} at {time}) for one owner")
            seen.add(id(owner))
            if not owner.can_fire(self._state, kind):
                raise ValueError(f"checkpoint queue holds {kind.value} at {time}, which its owner cannot fire now")
            mine = rebuilt.pop(id(owner), None)
            if mine is not None and mine[1] is kind:
                if not pol.same(mine[0], time, "t"):
                    raise ValueError(f"checkpoint queue holds {kind.value} at {time}; the state gives it at {mine[0]}")
                continue
            # float mode: certificates within rounding of each other, at one instant, may come out
            # with another kind (or none) when recomputed; a saved entry of that instant stands
            if pol.exact or not any(pol.same(time, other, "t") for other in times):
                got = "nothing" if mine is None else f"{mine[1].value} at {mine[0]}"
                raise ValueError(f"checkpoint queue holds {kind.value} at {time}; the state gives {got}")
        saved_times = [time for time, _, _ in queue_entries]
        extra = [(time, kind, owner) for time, kind, owner in self.scheduled() if id(owner) in rebuilt]
        for time, kind, _ in extra:
            if pol.exact or not any(pol.same(time, other, "t") for other in saved_times):
                raise ValueError(f"checkpoint queue lacks {kind.value} at {time}, which the state implies")
        queue_entries = list(queue_entries) + extra
        self._queue = EventQueue()
        for time, kind, owner in queue_entries:
            self._queue.push(time, kind.rank, kind, owner)

    # --- public API ----------------------------------------------------------------------------

    @property
    def front(self):
        """x of the front of the lowest rolling zone now (None when nothing rolls)."""
        zones = self._state.zones
        return zones[0].lower.x(self.time) if zones else None

    @property
    def regime(self):
        """Regime of the lowest front now: 'A', 'B' (advancing) or 'R' (retreating); None if nothing rolls."""
        zones = self._state.zones
        return zones[0].lower.regime if zones else None

    @property
    def event_count(self) -> int:
        """Number of events processed so far."""
        return self._count

    def r0(self, t=None):
        """The inflow thickness r0(t) at the wall (now by default; the value after a jump)."""
        return self._state.inflow(self.time if t is None else self.time_arg(t, "t"))

    @property
    def inflow(self) -> PiecewiseLinear:
        """The inflow schedule r0(t) as a PiecewiseLinear in t."""
        return self._state.inflow

    @property
    def initial_pile(self) -> PiecewiseLinear:
        """The static pile at t = 0."""
        return self._state.initial

    @property
    def far(self):
        """The far boundary's x (None on an endless floor)."""
        far = self._state.far
        return None if far is None else far.at

    @property
    def spills(self) -> bool:
        """True when the far boundary is an open edge (grains can leave the pile)."""
        far = self._state.far
        return far is not None and far.arrival_kind is EventKind.FRONT_AT_EDGE

    def step(self) -> Event | None:
        """Process the next event and return it (None when nothing is scheduled).

        Runtime complexity: O(log n) for the queue plus O(n_u n_d) for the detachment certificate
        of the zone concerned (n_u, n_d its breaks in flight of each family).
        """
        return self._step(None)

    def _step(self, limit):
        """Process the next event with time <= limit (any time when limit is None)."""
        fast = self._fast
        if fast is not None and (self._in_fast or fast.ready(self)):
            if not self._in_fast:
                self._in_fast = True
                self._queue = EventQueue()                 # the fast path keeps no queue
            if limit is not None and fast.next_event(self._state)[0] > limit:
                return None
            out = fast.step(self._state)
            if out is not None:
                t, x, kind, emitted = out
                self.time = t
                self._cache = None
                self._count += 1
                return Event(self._count, t, x, kind, emitted, self._state.zones[0].lower.speed)
            self._leave_fast()
        queue = self._queue
        state = self._state
        while True:
            entry = queue.peek()
            if entry is None or (limit is not None and entry[0] > limit):
                return None
            entry = queue.pop() if self.exact else queue.pop_by_rank(self._tie_window, limit)
            t, _, _, kind, owner, _ = entry
            if t < self.time:                    # float: simultaneous events, taken by rank
                t = self.time
            self.time = t
            self._cache = None
            try:
                fired = owner.fire(state, kind, t)
                for gone in fired.gone:
                    queue.invalidate(gone)
                self._reschedule(o for o in fired.touched if o not in fired.gone)
            except UnsupportedRegimeError as exc:
                raise exc.at(t, owner.where(t)) from None
            if fired.kind is None:
                continue
            self._progress(t, fired.kind, fired.x)
            self._count += 1
            zones = state.zones
            event = Event(self._count, t, fired.x, fired.kind, fired.emitted,
                          zones[0].lower.speed if zones else None)
            if self.history is not None:
                self.history.append(event)
            if self._check_each:
                self._check()
            return event

    def _reschedule(self, owners) -> None:
        """Recompute the certificate of each owner (once each, in order) and queue it."""
        queue, state, t, pol = self._queue, self._state, self.time, self.policy
        for owner in dict.fromkeys(owners):
            queue.invalidate(owner)
            cert = owner.certificate(state, t)
            if cert is not None:
                when, kind = cert
                queue.push(pol.not_before(when, t, owner.doubt), kind.rank, kind, owner)

    def _progress(self, t, kind, x) -> None:
        """Turn a lack of progress in time into an error: too many events at one instant."""
        at, n, kinds = self._instant
        if at is None or not self.policy.same(t, at, "t"):
            self._instant = (t, 1, None)
            return
        n += 1
        if n > INSTANT_BOUND:
            kinds = kinds if kinds is not None else Counter()
            kinds[kind.value] += 1
            bound = INSTANT_BOUND + 4 * sum(len(z.up.breaks) + len(z.down.breaks) + 2 for z in self._state.zones)
            if n > bound:
                names = ", ".join(f"{k} ({c})" for k, c in kinds.most_common())
                raise UnsupportedRegimeError(
                    law="progress in time (docs/model.md §3.6)", time=t, x=x,
                    detail=f"{n} events at one instant without time moving on; the kinds that "
                           f"alternate: {names}")
        self._instant = (at, n, kinds)

    def _tie_window(self, first, other):
        """Float mode: how far after ``first`` an entry is still simultaneous with it: the policy's
        rounding of time, plus each certificate's own ``doubt`` (a time at which a small r decays to
        0 is only as good as r)."""
        return self.policy.slack("t", first[0]) + first[4].doubt + other[4].doubt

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
            return self._fast.next_event(self._state)[0]
        entry = self._queue.peek()
        return None if entry is None else entry[0]

    def _leave_fast(self):
        """Back to the general path: rebuild the queue from the state."""
        self._in_fast = False
        state = self._state
        owners = [state.schedule]
        for z in state.zones:
            owners += [z.lower, z.upper, z]
        self._reschedule(owners)

    def run_until(self, t) -> list:
        """Process every event with time <= t, then set ``sim.time = t``.

        Returns the list of events processed. Raises ValueError if t is before the current time,
        and TypeError for a float t in an exact run.
        """
        t = self.time_arg(t, "t")
        if t < self.time:
            raise ValueError(
                f"t ({t}) is before the current time ({self.time}); time only moves forward: "
                f"pass t >= {self.time}")
        done = []
        while True:
            ev = self._step(t)
            if ev is None:
                break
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

        Runtime complexity: O(n log n) in the number of breaks (cached until the time changes).
        """
        if self._cache is None:
            self._cache = profile.build_profiles(self._state, self.time)
        return self._cache

    def r(self, x):
        """Rolling thickness r(x) now, at a number or a numpy array of x <= 0 (right limit at a jump)."""
        return self.profiles()[0](self._x_arg(x))

    def h(self, x):
        """Static height h(x) now, at a number or a numpy array of x <= 0."""
        return self.profiles()[1](self._x_arg(x))

    def mass(self):
        """Integral of r + h over x <= 0, measured above the far floor (exact in exact mode)."""
        r, h = self.profiles()
        return profile.mass(self._state, r, h)

    def inflow_mass(self, t=None):
        """v times the integral of r0 from 0 to t (now by default): what the wall has fed in."""
        t = self.time if t is None else self.time_arg(t, "t")
        return laws.inflow_mass(self.model, self._state.inflow.integral(self.model.zero, t))

    def outflow(self):
        """Mass that has left over an open edge so far (exact); 0 without one (docs/model.md §3.5)."""
        far = self._state.far
        return self.model.zero if far is None else far.outflow(self._state, self.time)

    def outflow_rate(self):
        """The flux over an open edge now, ``v r(-L, t)``; 0 when nothing spills."""
        far = self._state.far
        return self.model.zero if far is None else far.outflow_rate(self._state, self.time)

    @property
    def cell_period(self):
        """For a closed cell, the period ``L/v + L/v_u`` of the exact solution once one zone spans it (docs/model.md §3.5)."""
        far = self._state.far
        return None if far is None else far.cell_period(self.model)

    def zones(self) -> list:
        """The rolling intervals ``(x_low, x_high)`` now, from the lowest up."""
        return [z.interval(self.time) for z in self._state.zones]

    def breaks(self) -> dict:
        """Positions now of the breaks in flight: ``{"uphill": [...], "downhill": [...]}``, each from the wall down.

        Runtime complexity: O(n) in the number of breaks.
        """
        t = self.time
        up, down = [], []
        for z in reversed(self._state.zones):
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
        state = self._state
        paths = list(state.paths.ended_breaks)
        for z in state.zones:
            paths += z.up.paths_in_flight(self.time) + z.down.paths_in_flight(self.time)
        return paths

    def boundary_paths(self) -> list:
        """Every boundary's path so far, as ``BoundaryPath`` polylines (needs ``history=True``)."""
        self._need_history("boundary_paths")
        state = self._state
        t = self.time
        zero = self.model.zero
        live = [b for z in state.zones for b in (z.lower, z.upper) if not state.is_wall(b)]
        out = [BoundaryPath("wall", ((zero, zero), (t, zero)))] + list(state.paths.ended_boundaries)
        for b in live:
            pts = list(b.path)
            if pts[-1][0] != t:
                pts.append((t, b.x(t)))
            out.append(BoundaryPath(b.path_kind, tuple(pts)))
        return out

    def _need_history(self, name):
        if self.history is None:
            raise ValueError(f"{name}() needs Simulation(..., history=True)")

    def __repr__(self):
        zones = self._state.zones
        front = "none" if not zones else f"{self.front} ({self.regime})"
        return (f"<Simulation t={self.time} zones={len(zones)} front={front} "
                f"events={self._count} {'exact' if self.exact else 'float'}>")

    # --- argument checks ---------------------------------------------------------------------

    def time_arg(self, t, name):
        """Bring a user time into the run's number type (TypeError for a float in an exact run)."""
        t = self.model.number(t, name)
        if not self.exact and (t != t or t in (float("inf"), float("-inf"))):
            raise ValueError(f"{name} must be a finite time (got {t!r})")
        return t

    def _x_arg(self, x):
        far = self.far
        if isinstance(x, np.ndarray):
            if x.size and np.any(x > 0):
                raise ValueError(f"x must be <= 0 (the inflow wall is at x = 0); got max(x) = {x.max()!r}")
            return x
        x = self.model.number(x, "x")
        if x > 0:
            raise ValueError(f"x must be <= 0 (the inflow wall is at x = 0); got x = {x!r}")
        if far is not None and x < far:
            raise ValueError(f"x must be >= {far} (the far boundary); got x = {x!r}")
        return x

    # --- invariants --------------------------------------------------------------------------

    def _check(self) -> None:
        """Assert the invariants (``checks.check_state``) now."""
        checks.check_state(self)
