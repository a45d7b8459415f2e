"""What the engine reports: ``Event`` records and their kinds, ``EventKind``.

The definition order of ``EventKind`` is the tie rank: at equal times, events are processed in
this order, then in the order they were scheduled (see ``engine.py`` for what each kind means).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

__all__ = ["Event", "EventKind", "Regime", "Fired"]


class EventKind(str, enum.Enum):
    """The kinds of event; their definition order is the tie rank at equal times.

    A ``str`` enum: each kind equals its value (``EventKind.FRONT_A_TO_B == "front_A_to_B"``), and
    ``str(kind)`` is the value. The values are the ``kind`` column of the command line's exports.

    Examples
    --------
    >>> EventKind.UPHILL_AT_WALL.rank < EventKind.DOWNHILL_AT_FRONT.rank < EventKind.FRONT_A_TO_B.rank
    True
    >>> str(EventKind("front_A_to_B"))
    'front_A_to_B'
    """

    ZONE_FROZEN = "zone_frozen"
    POURING_STOPPED = "pouring_stopped"
    POURING_STARTED = "pouring_started"
    INFLOW_CHANGE = "inflow_change"
    UPHILL_AT_WALL = "uphill_at_wall"
    UPHILL_AT_TAIL = "uphill_at_tail"
    DOWNHILL_AT_TAIL = "downhill_at_tail"
    TAIL_A_TO_B = "tail_A_to_B"
    DETACHMENT = "detachment"
    DOWNHILL_AT_FRONT = "downhill_at_front"
    UPHILL_AT_FRONT = "uphill_at_front"
    FRONT_AT_STATIC_BREAK = "front_at_static_break"
    FRONT_A_TO_B = "front_A_to_B"
    FRONT_AT_EDGE = "front_at_edge"
    FRONT_AT_CLOSED_WALL = "front_at_closed_wall"
    DOWNHILL_AT_EDGE = "downhill_at_edge"
    DOWNHILL_AT_CLOSED_WALL = "downhill_at_closed_wall"
    FRONT_AT_CLIFF = "front_at_cliff"
    DOWNHILL_AT_CLIFF = "downhill_at_cliff"
    CLIFF_FILLED = "cliff_filled"
    DOWNHILL_AT_STEP = "downhill_at_step"
    STEP_SPENT = "step_spent"
    STEADY_STATE = "steady_state"

    @property
    def rank(self) -> int:
        """Position in the fixed tie order (lower is processed first at equal times).

        Examples
        --------
        >>> EventKind.ZONE_FROZEN.rank, EventKind.STEADY_STATE.rank == len(EventKind) - 1
        (0, True)
        """
        return _RANK[self]

    def __str__(self) -> str:
        return self.value


_RANK = {kind: i for i, kind in enumerate(EventKind)}


class Regime(str, enum.Enum):
    """The regime of a front or a tail (docs/model.md §3.2, §3.3).

    ``A``: r jumps between r- > 0 and 0 at the boundary; ``B``: r falls continuously to 0 there;
    ``RETREAT``: a regime-B front whose zone dies from its lower end, climbing uphill. The values
    are the one-letter names ``'A'``, ``'B'`` and ``'R'``, and compare equal to them.

    Examples
    --------
    >>> Regime.RETREAT == "R", str(Regime.A)
    (True, 'A')
    """

    A = "A"
    B = "B"
    RETREAT = "R"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True, slots=True)
class Event:
    """One processed event (an immutable record; two events are equal when every field is).

    Parameters
    ----------
    index : int
        The event's number in its run, counted from 1.
    time, x : number
        When and where it happened, in the run's number type.
    kind : EventKind
        What happened.
    emitted : number or None, optional
        The slope a boundary emits from then on because of the event (an uphill h_x for a front,
        a downhill R_x for the wall), or None.
    front_speed : number or None, optional
        The speed of the lowest front afterwards (None when nothing rolls).

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    >>> ev = sim.step()
    >>> ev.index, ev.kind is EventKind.FRONT_A_TO_B, ev.x, ev.front_speed
    (1, True, Fraction(-13, 5), Fraction(-3, 23))
    >>> Event(1, Fraction(2), Fraction(-1), EventKind.DETACHMENT).emitted is None
    True
    """

    index: int
    time: Any
    x: Any
    kind: EventKind
    emitted: Any = None
    front_speed: Any = None


@dataclass(slots=True)
class Fired:
    """What an owner reports when it fires: the event's kind, place and emitted slope, the owners
    whose certificates it may have changed (``touched``), and those that no longer exist (``gone``).

    ``kind`` None means the entry changed nothing (it is not an event). The engine turns a fired
    entry into an ``Event``; users do not meet it.

    Parameters
    ----------
    kind : EventKind or None
        The kind of event, or None.
    x, emitted : number or None, optional
        Where it happened, and the slope emitted (as ``Event``).
    touched, gone : iterable of owners, optional
        The owners to reschedule, and those to drop from the queue.

    Examples
    --------
    >>> f = Fired(EventKind.UPHILL_AT_WALL, x=0, touched=["wall"])
    >>> f.kind.value, f.gone
    ('uphill_at_wall', ())
    """

    kind: Any
    x: Any = None
    emitted: Any = None
    touched: Any = ()
    gone: Any = ()
