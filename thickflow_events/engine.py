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
from typing import Any, Iterable, Iterator, cast

import numpy as np

from . import checks, fastpath, laws, profile
from .errors import UnsupportedRegimeError
from .events import Event, EventKind, Regime
from .family import BoundaryPath, BreakPath
from .far import ClosedWall, OpenEdge
from .model import ThickFlow
from .numbers import Number, Value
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


def run_scales(model: ThickFlow, inflow: PiecewiseLinear, pile_pts: list[tuple[Any, Any, Any]],
               far: Any, rolling: tuple[Any, Any] | None = None) -> dict[str, Any]:
    """The problem's own scales of length, time and height, for the float number policy.

    Parameters
    ----------
    model : ThickFlow
        The model.
    inflow : PiecewiseLinear
        The inflow schedule r0(t).
    pile_pts : list of (x, h_left, h_right)
        The initial pile's points (as ``scenario.pile_points`` gives them).
    far : far boundary owner or None
        The far boundary (anything with an ``at``), or None.
    rolling : (x, r) or None, optional
        The lowest x and the largest r of the rolling layer at t = 0, if the run starts with one.

    Returns
    -------
    dict
        ``{"length": ..., "time": ..., "height": ...}``. The length is the largest of the layer
        width of the largest inflow (or initial rolling layer), the pile's extent, the far
        boundary's distance and the initial layer's extent; the time is the first event time of
        the largest inflow or layer; the height is the largest of the inflow, the layer and the
        pile's heights.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> m = ThickFlow(F(3, 10), 1, F(1, 2))
    >>> zero = (F(0), F(0), F(0))
    >>> run_scales(m, PiecewiseLinear([], constant=F(1)), [zero], None)
    {'length': Fraction(13, 5), 'time': Fraction(26, 3), 'height': Fraction(1, 1)}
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
    Fraction (or a ``QuadraticSurd`` once a law needs a square root), and a float passed in raises
    TypeError.

    Parameters
    ----------
    model : ThickFlow
        The parameters, and the run's number type.
    r0 : int, Fraction or float, optional
        A constant inflow thickness (> 0) from t = 0; shorthand for ``inflow=[(0, r0)]``.
    inflow : list of (t, q), optional
        An inflow schedule starting at t = 0: linear between points, a repeated time is a jump,
        constant after the last point; values >= 0. Give exactly one of ``r0`` and ``inflow``.
    pile : list of (x, h), optional
        An initial static pile ``[(x0, h0), ..., (0, hN)]``, x ascending, ending at the wall, no
        slope above theta_f (an x given twice is a cliff); flat at h0 left of its first point.
        ``None`` (the default) is the empty flat floor h = 0.
    far : OpenEdge, ClosedWall or None, optional
        The far boundary at ``x = far.at < 0``; ``None`` (the default) is an endless floor.
    check : bool, optional
        Assert the invariants (``check_invariants``) after every event (slow; for tests).
    history : bool, optional
        Keep every processed event in ``sim.history`` and the paths of every break and boundary
        (``break_paths()``, ``boundary_paths()``).
    fast : bool, optional
        Use the fast path for one break in flight (``fastpath.py``: the paper's configuration, and
        a closed cell once a single break circulates in it), which gives exactly the same events;
        it is off anyway with ``check`` or ``history``.

    Attributes
    ----------
    model : ThickFlow
        The model.
    exact : bool
        True in an exact run.
    time : number
        The current time (it only moves forward).
    history : list of Event or None
        Every processed event, with ``history=True``; None otherwise.
    policy : ExactPolicy or FloatPolicy
        The run's number policy (the model's, scaled to the problem).

    Raises
    ------
    TypeError
        ``model`` is not a ``ThickFlow``; a float in an exact run; an input that is not a list of
        pairs, or a ``far`` that is neither ``OpenEdge``, ``ClosedWall`` nor None.
    ValueError
        An invalid inflow, pile or far boundary (the message names the argument, the value and
        the fix).
    UnsupportedRegimeError
        The start itself lies outside the laws (docs/model.md §3.6), e.g. an inflow ramping up
        continuously from 0.

    Examples
    --------
    >>> from fractions import Fraction
    >>> sim = Simulation(ThickFlow(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2)), r0=1)
    >>> ev = next(sim.events())
    >>> ev.kind.value, ev.time, ev.x
    ('front_A_to_B', Fraction(26, 3), Fraction(-13, 5))
    >>> pile = Simulation(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, pile=[(-4, 1), (0, 1)])
    >>> pile.h(-5), pile.initial_mass
    (Fraction(1, 1), Fraction(0, 1))
    """

    # set in ``_setup``, for a type checker
    _state: RunState
    _count: int
    _cache: tuple[PiecewiseLinear, PiecewiseLinear] | None

    def __init__(self, model: ThickFlow, *, r0: Number | None = None,
                 inflow: Iterable[tuple[Number, Number]] | None = None,
                 pile: Iterable[tuple[Number, Number]] | None = None,
                 far: OpenEdge | ClosedWall | None = None,
                 rolling: Iterable[tuple[Number, Number]] | None = None,
                 check: bool = False, history: bool = False, fast: bool = True) -> None:
        if not isinstance(model, ThickFlow):
            raise TypeError(f"model must be a ThickFlow (got {model!r}); "
                            f"build one with ThickFlow(v=..., v_u=..., theta_f=...)")
        zero = model.zero
        pts = pile_points(model, pile) if pile is not None else [(zero, zero, zero)]
        far_owner = far_boundary(model, far, pts)
        layers = rolling_layers(model, rolling, pts, far_owner) if rolling is not None else None
        if layers is not None and r0 is None and inflow is None:
            inflow = [(0, 0)]                          # an avalanche started by a pulse: nothing poured
        r0_of_t = inflow_function(model, r0=r0, inflow=inflow)
        self._setup(model, inflow=r0_of_t, initial=PiecewiseLinear(pts), ground=StaticProfile(pts), far=far_owner,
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
        if state.wall_zone is None and (r0_of_t.right(zero) > 0 or r0_of_t.slope(zero) > 0):
            try:
                _, touched = state.schedule.birth(state, zero)
            except UnsupportedRegimeError as exc:
                raise exc.at(zero, zero) from None
            self._reschedule(touched)
        self._reschedule([state.schedule])

    @classmethod
    def blank(cls, model: ThickFlow, *, inflow: PiecewiseLinear, initial: PiecewiseLinear,
              ground: StaticProfile, far: Any, time: Value, count: int, mass0: Value,
              check: bool = False, fast: bool = True, rolling: tuple[Any, Any] | None = None) -> Simulation:
        """A simulation at ``time`` with this scenario and ground but no zone yet.

        This is how a checkpoint is read back: ``io.from_json`` builds the blank simulation, then
        fills it with ``restore_zones``. Nothing is checked here.

        Parameters
        ----------
        model : ThickFlow
            The model.
        inflow, initial : PiecewiseLinear
            The inflow schedule r0(t), and the static pile at t = 0.
        ground : StaticProfile
            The static ground now.
        far : far boundary owner or None
            The far boundary (``scenario.far_boundary`` builds it), or None.
        time : number
            The current time.
        count : int
            The number of events processed so far.
        mass0 : number
            The mass at t = 0.
        check, fast : bool, optional
            As for ``Simulation``.
        rolling : (x, r) or None, optional
            ``(lowest x, largest r)`` of the run's initial rolling layer, if it had one.

        Returns
        -------
        Simulation
            A simulation with no zone and an empty queue.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> s = sim.state
        >>> blank = Simulation.blank(sim.model, inflow=s.inflow, initial=s.initial, ground=s.ground,
        ...                          far=None, time=F(2), count=0, mass0=F(0))
        >>> blank.time, blank.zones(), blank.next_event_time()
        (Fraction(2, 1), [], None)
        """
        sim = cls.__new__(cls)
        sim._setup(model, inflow=inflow, initial=initial, ground=ground, far=far, time=time, count=count,
                   mass0=mass0, check=check, fast=fast, rolling=rolling)
        if rolling is not None:
            sim._state.start_low = rolling[0]
        return sim

    @property
    def initial_layer(self) -> tuple[Value, Value] | None:
        """``(lowest x, largest r)`` of the rolling layer at t = 0, or None when the run started with
        nothing rolling (docs/model.md §3.7).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> m = ThickFlow(F(3, 10), 1, F(1, 2))
        >>> Simulation(m, rolling=[(-2, 0), (-1, 1), (0, 0)]).initial_layer
        (Fraction(-2, 1), Fraction(1, 1))
        >>> Simulation(m, r0=1).initial_layer is None
        True
        """
        layer: tuple[Value, Value] | None = self._rolling
        return layer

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
        self._fast = fastpath.FastPath() if fast and not history and not check else None
        self._in_fast = False
        self._cache = None
        self._instant = (None, 0, None)
        self._mass0 = self.mass() if mass0 is None else mass0
        self._cache = None

    # --- checkpoints ---------------------------------------------------------------------------

    def to_json(self) -> str:
        """The independent state as a JSON string, exact values as ``"p/q"`` (see ``thickflow_events.io``).

        Returns
        -------
        str
            The checkpoint; ``Simulation.from_json`` resumes it into exactly the same event stream.

        Raises
        ------
        ValueError
            The run keeps its history (``history=True``), which a checkpoint does not save.

        Notes
        -----
        Runtime complexity: O(n) in the number of breaks and zones.

        Examples
        --------
        >>> import json
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_events(3)
        >>> data = json.loads(sim.to_json())
        >>> data["time"], data["count"], data["model"]
        ('143/5', 3, {'v': '3/10', 'v_u': '1', 'theta_f': '1/2'})
        """
        from . import io
        return io.to_json(self)

    @classmethod
    def from_json(cls, text: str) -> Simulation:
        """Resume a checkpoint written by ``to_json`` into exactly the same event stream.

        Parameters
        ----------
        text : str
            The JSON text of ``to_json``.

        Returns
        -------
        Simulation
            The run at the saved time, with the saved events count and scheduled events.

        Raises
        ------
        ValueError
            A wrong format or version, a missing field, a value that is not a number of the run's
            type, or a state that breaks an invariant (the message names the field).

        Notes
        -----
        Runtime complexity: O(n log n) in the number of breaks (the invariants are checked).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_events(3)
        >>> again = Simulation.from_json(sim.to_json())
        >>> again.time, again.event_count, again.step() == sim.step()
        (Fraction(143, 5), 3, True)
        """
        from . import io
        return io.from_json(cls, text)

    # --- state for inspection, checks and checkpoints ---------------------------------------------

    @property
    def state(self) -> RunState:
        """The engine's state: zones, their families and edges, the ground, the far boundary (read only).

        Changing it breaks the run; ``check_invariants`` reads it.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> len(sim.state.zones), sim.state.far is None
        (1, True)
        """
        return self._state

    @property
    def initial_mass(self) -> Value:
        """The mass at t = 0 (what ``mass()`` is balanced against), measured as ``mass()`` is.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> m = ThickFlow(F(3, 10), 1, F(1, 2))
        >>> Simulation(m, r0=1, pile=[(-2, 0), (0, 1)], far=ClosedWall(at=-4)).initial_mass
        Fraction(1, 1)
        """
        return self._mass0

    @property
    def options(self) -> dict[str, bool]:
        """The options the run was made with: ``check``, ``fast`` and ``history``.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, check=True).options
        {'check': True, 'fast': True, 'history': False}
        """
        return {"check": self._check_each, "fast": self._fast_option, "history": self.history is not None}

    def scheduled(self) -> list[tuple[Value, EventKind, Any]]:
        """The live queue entries ``(time, kind, owner)``, in the order they will be processed.

        On the fast path of the paper's configuration, reading the queue hands the run back to the
        general path (which gives exactly the same events).

        Returns
        -------
        list of (time, EventKind, owner)
            Each owner's next event: its time, its kind and the owner (a boundary, a zone or the
            inflow schedule) that will fire it.

        Notes
        -----
        Runtime complexity: O(n) in the number of queue entries.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> [(t, kind.value) for t, kind, _ in sim.scheduled()]
        [(Fraction(26, 3), 'front_A_to_B')]
        """
        if self._in_fast:
            self._leave_fast()
        return [(e[0], e[3], e[4]) for e in self._queue.live()]

    def restore_zones(self, zones: list[Any],
                      queue_entries: Iterable[tuple[Value, EventKind, Any]] | None = None) -> None:
        """Put checkpointed zones in place and schedule what they imply (for ``io.from_json``).

        Parameters
        ----------
        zones : list of Zone
            The zones, from the lowest up.
        queue_entries : list of (time, EventKind, owner), optional
            The saved queue, in the order that keeps ties as they were saved. Each entry must be
            what the owner's own certificate gives now (in float mode, within the number policy's
            rounding; the saved times are kept, so the run goes on exactly as it would have).
            ``None`` schedules the certificates as computed.

        Returns
        -------
        None

        Raises
        ------
        ValueError
            A saved entry that its owner cannot fire now, that names an owner twice, or that the
            state gives at another time or of another kind; or an event the state implies that the
            saved queue lacks.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> saved = sim.scheduled()
        >>> sim.restore_zones(list(sim.state.zones), saved)
        >>> sim.next_event_time()
        Fraction(26, 3)
        >>> t, kind, owner = saved[0]
        >>> sim.restore_zones(list(sim.state.zones), [(t + 1, kind, owner)])
        Traceback (most recent call last):
        ...
        ValueError: checkpoint queue holds front_A_to_B at 29/3; the state gives it at 26/3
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
                # float mode: a time the run certified earlier and the state's own agree to the
                # rounding of times, or to the certificate's doubt (``policy.same_time``)
                if not pol.same_time(mine[0], time, owner.doubt):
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
    def front(self) -> Value | None:
        """x of the front of the lowest rolling zone now (None when nothing rolls).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_until(F(26, 3))
        >>> sim.front
        Fraction(-13, 5)
        """
        zones = self._state.zones
        return zones[0].lower.x(self.time) if zones else None

    @property
    def regime(self) -> Regime | None:
        """Regime of the lowest front now: ``'A'``, ``'B'`` (advancing) or ``'R'`` (retreating).

        A ``Regime``, which compares equal to its letter; None when nothing rolls.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> before = sim.regime
        >>> _ = sim.step()                                  # front_A_to_B
        >>> before == "A", sim.regime == "B"
        (True, True)
        """
        zones = self._state.zones
        return zones[0].lower.regime if zones else None

    @property
    def event_count(self) -> int:
        """Number of events processed so far (a checkpoint keeps counting from where it was).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_until(30)
        >>> sim.event_count
        3
        """
        return self._count

    def r0(self, t: Number | None = None) -> Value:
        """The inflow thickness r0(t) at the wall.

        Parameters
        ----------
        t : number, optional
            The time; now by default. At a jump of the schedule, the value after it.

        Returns
        -------
        number
            r0(t), in the run's number type.

        Raises
        ------
        TypeError
            A float ``t`` in an exact run.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), inflow=[(0, 1), (4, 3)])
        >>> sim.r0(), sim.r0(2), sim.r0(10)
        (Fraction(1, 1), Fraction(2, 1), Fraction(3, 1))
        """
        return self._state.inflow(self.time if t is None else self.time_arg(t, "t"))

    @property
    def inflow(self) -> PiecewiseLinear:
        """The inflow schedule r0(t) as a PiecewiseLinear in t.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), inflow=[(0, 1), (5, 1), (5, 0)])
        >>> sim.inflow.integral(0, 10)
        Fraction(5, 1)
        """
        return self._state.inflow

    @property
    def initial_pile(self) -> PiecewiseLinear:
        """The static pile at t = 0, as a PiecewiseLinear in x.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, pile=[(-2, 0), (0, 1)])
        >>> sim.initial_pile(-1), sim.initial_pile(-5)
        (Fraction(1, 2), Fraction(0, 1))
        """
        return self._state.initial

    @property
    def far(self) -> Value | None:
        """The far boundary's x (None on an endless floor).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, far=OpenEdge(at=-3)).far
        Fraction(-3, 1)
        """
        far = self._state.far
        return None if far is None else far.at

    @property
    def spills(self) -> bool:
        """True when the far boundary is an open edge (grains can leave the pile).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> m = ThickFlow(F(3, 10), 1, F(1, 2))
        >>> Simulation(m, r0=1, far=OpenEdge(at=-3)).spills, Simulation(m, r0=1, far=ClosedWall(at=-3)).spills
        (True, False)
        """
        far = self._state.far
        return far is not None and far.arrival_kind is EventKind.FRONT_AT_EDGE

    def step(self) -> Event | None:
        """Process the next event and return it.

        ``sim.time`` moves to the event's time. Events at one instant come out one by one, by the
        rank of their kind (the order of ``EventKind``), then in the order they were scheduled.

        Returns
        -------
        Event or None
            The event processed; None when nothing is scheduled (the time does not move then).

        Raises
        ------
        UnsupportedRegimeError
            The run reaches a state no law covers (docs/model.md §3.6); the message names the
            time, the place and the law.
        InvariantError
            With ``check=True``, an invariant fails after the event.

        Notes
        -----
        Runtime complexity: O(log n) for the queue plus, for the detachment certificate of the
        zone concerned (n_u, n_d its breaks in flight of each family), O((n_u + n_d) log(n_u + n_d))
        for the bounds and O(n_u + n_d) for each break whose r could reach 0 before the zone's next
        edge event (O(n_u n_d) at worst); O(1) on the fast path of the paper's configuration.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> ev = sim.step()
        >>> ev.index, ev.kind.value, ev.time, ev.emitted, sim.time
        (1, 'front_A_to_B', Fraction(26, 3), Fraction(23, 52), Fraction(26, 3))
        >>> Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), inflow=[(0, 0)]).step() is None
        True
        """
        return self._step(None)

    def _step(self, limit: Any) -> Event | None:
        """Process the next event with time <= limit (any time when limit is None)."""
        if self._on_fast_path():
            fast = self._fast
            if limit is not None and fast.next_event(self._state)[0] > limit:
                return None
            out = fast.step(self._state)
            if out is not None:
                t, x, kind, emitted, stay = out
                self.time = t
                self._cache = None
                self._count += 1
                if not stay:
                    self._leave_fast()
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
                self._reschedule(fired.touched, fired.gone, owner)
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

    def _reschedule(self, owners, gone=(), fired=None) -> None:
        """Recompute the certificate of each owner (once each, in order) and queue it.

        A zone's interior certificate looks no further than its watchers' next events (its edges,
        the inflow schedule above it: ``Zone.horizon``). So whenever one of them is re-certified,
        or has just fired (``fired``), the zones that depend on it are re-certified too, after it.
        Nothing in ``gone`` is scheduled.
        """
        queue, state, t, pol = self._queue, self._state, self.time, self.policy
        todo = dict.fromkeys(o for o in owners if o not in gone)
        later: dict[Any, None] = {}
        for owner in (*todo, fired) if fired is not None else todo:
            for z in owner.dependents(state):
                if z not in gone:
                    later[z] = None
        for owner in [o for o in todo if o not in later] + list(later):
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
        0 is only as good as r). The queue cuts it at any ``precedes`` of the entries in it."""
        return self.policy.slack("t", first[0]) + first[4].doubt + other[4].doubt

    def events(self) -> Iterator[Event]:
        """Advance to each next event and yield it, in time order, until nothing is scheduled.

        The paper's problem never ends: stop the loop yourself (or use ``run_events`` or
        ``run_until``).

        Returns
        -------
        iterator of Event
            A generator; each ``next`` calls ``step``.

        Raises
        ------
        UnsupportedRegimeError
            As ``step``.

        Notes
        -----
        Runtime complexity: that of ``step``, per event.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, far=OpenEdge(at=-3))
        >>> [ev.kind.value for ev in sim.events()][-1], sim.outflow_rate()
        ('steady_state', Fraction(3, 10))
        """
        while True:
            event = self.step()
            if event is None:
                return
            yield event

    def next_event_time(self) -> Value | None:
        """Time of the event ``step()`` processes next, without processing it.

        Returns
        -------
        number or None
            The time, as that event reports it (to the last bit in float mode, where simultaneous
            events within rounding are taken by rank); None when nothing is scheduled.

        Notes
        -----
        Runtime complexity: amortised O(log n) in the number of queue entries (stale entries are
        dropped on the way); in float mode O(k log n) for k entries within rounding of the first.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> sim.next_event_time(), sim.event_count
        (Fraction(26, 3), 0)
        """
        if self._on_fast_path():
            return self._fast.next_event(self._state)[0]
        if self.exact:
            entry = self._queue.peek()
            return None if entry is None else entry[0]
        # float: the entry ``step`` takes, by rank among those within rounding of the first
        # one's time, and at no time before now (as ``step`` reports it)
        entry = self._queue.peek_by_rank(self._tie_window)
        return None if entry is None else max(entry[0], self.time)

    def _on_fast_path(self) -> bool:
        """True when the next event is the fast path's: it runs already, or the state is now in
        its configuration, and it takes over (with no queue of its own)."""
        if self._in_fast:
            return True
        if self._fast is None or not self._fast.ready(self):
            return False
        self._in_fast = True
        self._queue = EventQueue()
        return True

    def _leave_fast(self):
        """Back to the general path: rebuild the queue from the state."""
        self._in_fast = False
        state = self._state
        owners = [state.schedule]
        for z in state.zones:
            z.forget()
            owners += [z.lower, z.upper, z]
        self._reschedule(owners)

    def run_until(self, t: Number) -> list[Event]:
        """Process every event with time <= t, then set ``sim.time = t``.

        Parameters
        ----------
        t : number
            The time to run to, >= ``sim.time``.

        Returns
        -------
        list of Event
            The events processed, in order (empty if none falls in the interval).

        Raises
        ------
        ValueError
            ``t`` is before the current time, or (float mode) not finite.
        TypeError
            A float ``t`` in an exact run.
        UnsupportedRegimeError
            As ``step``.

        Notes
        -----
        Runtime complexity: that of ``step`` for each event processed, and O(1) beyond.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> [ev.time for ev in sim.run_until(30)], sim.time
        ([Fraction(26, 3), Fraction(169, 15), Fraction(143, 5)], Fraction(30, 1))
        >>> sim.run_until(2)
        Traceback (most recent call last):
        ...
        ValueError: t (2) is before the current time (30); time only moves forward: pass t >= 30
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

    def run_events(self, n: int) -> list[Event]:
        """Process the next n events and return them.

        Parameters
        ----------
        n : int
            How many events, >= 0.

        Returns
        -------
        list of Event
            The events processed: n of them, or fewer when nothing more is scheduled.

        Raises
        ------
        ValueError
            ``n`` is not a whole number >= 0.
        UnsupportedRegimeError
            As ``step``.

        Notes
        -----
        Runtime complexity: that of ``step``, n times.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> [ev.kind.value for ev in sim.run_events(3)]
        ['front_A_to_B', 'uphill_at_wall', 'downhill_at_front']
        """
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise ValueError(f"n must be a whole number >= 0 (got {n!r})")
        out = []
        for _ in range(n):
            ev = self.step()
            if ev is None:
                break
            out.append(ev)
        return out

    def profiles(self) -> tuple[PiecewiseLinear, PiecewiseLinear]:
        """The exact profiles ``(r, h)`` now, as ``PiecewiseLinear`` functions on x <= 0.

        r is the rolling thickness and h the static height; left of the lowest zone r = 0 and h is
        the static ground. With a far boundary they start at ``x = far``.

        Returns
        -------
        (PiecewiseLinear, PiecewiseLinear)
            r and h.

        Notes
        -----
        Runtime complexity: O(n log n) in the number of breaks; the result is cached until the
        time changes, so further calls at one time are O(1).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_until(F(143, 5))
        >>> r, h = sim.profiles()
        >>> h.points[0][0], h(0), r(0)
        (Fraction(-26, 5), Fraction(23, 10), Fraction(1, 1))
        """
        if self._cache is None:
            self._cache = profile.build_profiles(self._state, self.time)
        return self._cache

    def r(self, x: Number | np.ndarray) -> Any:
        """Rolling thickness r(x) now.

        Parameters
        ----------
        x : number or numpy.ndarray
            Places x <= 0 (and >= the far boundary, for a number).

        Returns
        -------
        number or numpy.ndarray
            r(x) (the right limit at a jump); an array for an array.

        Raises
        ------
        ValueError
            ``x > 0``, or a number left of the far boundary.
        TypeError
            A float ``x`` in an exact run.

        Notes
        -----
        Runtime complexity: that of ``profiles``, then O(log n) per place.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_until(2)
        >>> sim.r(0), sim.r(F(-1, 2)), sim.r(-1)
        (Fraction(1, 1), Fraction(21, 26), Fraction(0, 1))
        """
        return self.profiles()[0](self._x_arg(x))

    def h(self, x: Number | np.ndarray) -> Any:
        """Static height h(x) now.

        Parameters
        ----------
        x : number or numpy.ndarray
            Places x <= 0 (and >= the far boundary, for a number).

        Returns
        -------
        number or numpy.ndarray
            h(x) (the right limit at a jump); an array for an array.

        Raises
        ------
        ValueError
            ``x > 0``, or a number left of the far boundary.
        TypeError
            A float ``x`` in an exact run.

        Notes
        -----
        Runtime complexity: that of ``profiles``, then O(log n) per place.

        Examples
        --------
        >>> import numpy as np
        >>> sim = Simulation(ThickFlow(0.3, 1.0, 0.5), r0=1.0)
        >>> _ = sim.run_until(2.0)
        >>> sim.h(np.array([-1.0, -0.5, 0.0])).round(6).tolist()
        [0.0, 0.038462, 0.230769]
        """
        return self.profiles()[1](self._x_arg(x))

    def mass(self) -> Value:
        """Integral of r + h over the pile: from the far boundary to the wall when there is one,
        and on an endless floor above the height of the initial pile far left.

        Exact in exact mode. It balances: ``mass() + outflow() == initial_mass + inflow_mass()``.

        Returns
        -------
        number
            The mass.

        Notes
        -----
        Runtime complexity: that of ``profiles``, then O(n).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_until(10)
        >>> sim.mass(), sim.inflow_mass()                   # v r0 t
        (Fraction(3, 1), Fraction(3, 1))
        """
        r, h = self.profiles()
        return profile.mass(self._state, r, h)

    def inflow_mass(self, t: Number | None = None) -> Value:
        """What the wall has fed in by time t: v times the integral of r0 from 0 to t.

        Parameters
        ----------
        t : number, optional
            The time; now by default.

        Returns
        -------
        number
            The mass fed in.

        Raises
        ------
        TypeError
            A float ``t`` in an exact run.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), inflow=[(0, 1), (5, 1), (5, 0)])
        >>> sim.inflow_mass(2), sim.inflow_mass(20)
        (Fraction(3, 5), Fraction(3, 2))
        """
        t = self.time if t is None else self.time_arg(t, "t")
        return laws.inflow_mass(self.model, self._state.inflow.integral(self.model.zero, t))

    def outflow(self) -> Value:
        """Mass that has left over an open edge so far (docs/model.md §3.5); 0 without one.

        Returns
        -------
        number
            The mass spilled, exact in exact mode.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, far=OpenEdge(at=-3))
        >>> _ = sim.run_until(20)
        >>> sim.outflow(), sim.mass() + sim.outflow() == sim.initial_mass + sim.inflow_mass()
        (Fraction(3844, 4225), True)
        """
        far = self._state.far
        return self.model.zero if far is None else far.outflow(self._state, self.time)

    def outflow_rate(self) -> Value:
        """The flux over an open edge now, ``v r(-L, t)``; 0 when nothing spills.

        Returns
        -------
        number
            The flux.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, far=OpenEdge(at=-3))
        >>> _ = sim.run_until(20)
        >>> sim.outflow_rate()
        Fraction(186, 845)
        """
        far = self._state.far
        return self.model.zero if far is None else far.outflow_rate(self._state, self.time)

    @property
    def cell_period(self) -> Value | None:
        """For a closed cell, the period ``L/v + L/v_u`` of the solution once one zone spans it.

        (docs/model.md §3.5.) None without a closed wall.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> m = ThickFlow(F(3, 10), 1, F(1, 2))
        >>> Simulation(m, r0=1, far=ClosedWall(at=-3)).cell_period, Simulation(m, r0=1).cell_period
        (Fraction(13, 1), None)
        """
        far = self._state.far
        return None if far is None else far.cell_period(self.model)

    def zones(self) -> list[tuple[Value, Value]]:
        """The rolling intervals now, from the lowest up.

        Returns
        -------
        list of (x_low, x_high)
            One interval per rolling zone (empty when nothing rolls).

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_until(F(26, 3))
        >>> sim.zones()
        [(Fraction(-13, 5), Fraction(0, 1))]
        """
        return [z.interval(self.time) for z in self._state.zones]

    def breaks(self) -> dict[str, list[Value]]:
        """Positions now of the breaks in flight of each family of characteristics.

        Returns
        -------
        dict
            ``{"uphill": [...], "downhill": [...]}``, each list from the wall down.

        Notes
        -----
        Runtime complexity: O(n) in the number of breaks.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_events(3)
        >>> sim.breaks()
        {'uphill': [Fraction(-26, 5)], 'downhill': []}
        """
        t = self.time
        up, down = [], []
        for z in reversed(self._state.zones):
            up += [z.up.x_of(q, t) for q in reversed(z.up.breaks)]
            down += [z.down.x_of(q, t) for q in reversed(z.down.breaks)]
        return {"uphill": up, "downhill": down}

    def stratigraphy(self, times: Iterable[Number]) -> list[PiecewiseLinear]:
        """Advance through ``times`` and return the isochrones h(., t_k) as exact PiecewiseLinear curves.

        The pile's internal layers: the ground deposited by t_k lies below the k-th curve. See
        ``thickflow_events.stratigraphy``.

        Parameters
        ----------
        times : iterable of number
            The times, each >= ``sim.time``, in any order.

        Returns
        -------
        list of PiecewiseLinear
            h at each time, in the order of ``times``; the run is left at the largest one.

        Raises
        ------
        ValueError
            A time before the current time, or not finite; the run is left where it was.
        TypeError
            A float time in an exact run; the run is left where it was.
        UnsupportedRegimeError
            As ``step``.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> layers = sim.stratigraphy([40, 50])
        >>> [h(0) for h in layers], sim.time
        ([Fraction(369, 130), Fraction(419, 130)], Fraction(50, 1))
        """
        from .stratigraphy import stratigraphy
        return stratigraphy(self, times)

    def break_paths(self) -> list[BreakPath]:
        """Every break's straight path so far, as ``BreakPath`` records (needs ``history=True``).

        Returns
        -------
        list of BreakPath
            The ended paths first, then those still in flight (ending now).

        Raises
        ------
        ValueError
            The run was made without ``history=True``.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, history=True)
        >>> _ = sim.run_events(2)
        >>> p = sim.break_paths()[0]
        >>> p.family, (p.t0, p.x0), (p.t1, p.x1), p.absorbed
        ('uphill', (Fraction(26, 3), Fraction(-13, 5)), (Fraction(169, 15), Fraction(0, 1)), True)
        """
        self._need_history("break_paths")
        state = self._state
        paths = list(cast("list[BreakPath]", state.paths.ended_breaks))      # not None with history
        for z in state.zones:
            paths += z.up.paths_in_flight(self.time) + z.down.paths_in_flight(self.time)
        return paths

    def boundary_paths(self) -> list[BoundaryPath]:
        """Every boundary's path so far, as ``BoundaryPath`` polylines (needs ``history=True``).

        Returns
        -------
        list of BoundaryPath
            The wall first, then the boundaries that have ended, then the live ones (to now).

        Raises
        ------
        ValueError
            The run was made without ``history=True``.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, history=True)
        >>> _ = sim.run_until(F(26, 3))
        >>> [(p.kind, p.points[-1]) for p in sim.boundary_paths()]
        [('wall', (Fraction(26, 3), Fraction(0, 1))), ('front', (Fraction(26, 3), Fraction(-13, 5)))]
        """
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
        """Raise ValueError when the run keeps no history (``name`` is the method that needs it)."""
        if self.history is None:
            raise ValueError(f"{name}() needs Simulation(..., history=True)")

    def __repr__(self) -> str:
        """``<Simulation t=... zones=... front=... (regime) events=... exact|float>``.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> _ = sim.run_events(3)
        >>> sim
        <Simulation t=143/5 zones=1 front=-26/5 (B) events=3 exact>
        """
        zones = self._state.zones
        front = "none" if not zones else f"{self.front} ({self.regime})"
        return (f"<Simulation t={self.time} zones={len(zones)} front={front} "
                f"events={self._count} {'exact' if self.exact else 'float'}>")

    # --- argument checks ---------------------------------------------------------------------

    def time_arg(self, t: Number, name: str) -> Value:
        """Bring a user time into the run's number type.

        Parameters
        ----------
        t : number
            The time given.
        name : str
            Its name, for the error message.

        Returns
        -------
        number
            ``t`` as a rational (exact mode) or a float.

        Raises
        ------
        TypeError
            A float in an exact run, or not a number.
        ValueError
            A NaN or infinite time in float mode.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> sim = Simulation(ThickFlow(F(3, 10), 1, F(1, 2)), r0=1)
        >>> sim.time_arg(2, "until")
        Fraction(2, 1)
        >>> sim.time_arg(2.5, "until")
        Traceback (most recent call last):
        ...
        TypeError: until is a float (2.5) in an exact run; pass Fraction('2.5') instead
        """
        t = self.model.number(t, name)
        if not self.exact and (t != t or t in (float("inf"), float("-inf"))):
            raise ValueError(f"{name} must be a finite time (got {t!r})")
        return t

    def _x_arg(self, x):
        """Bring a user place (a number or a numpy array) into the run's number type; ValueError for
        x > 0 or left of the far boundary.
        """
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
