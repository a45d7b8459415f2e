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
    STEADY_STATE = "steady_state"

    @property
    def rank(self) -> int:
        """Position in the fixed tie order (lower is processed first at equal times)."""
        return _RANK[self]

    def __str__(self) -> str:
        return self.value


_RANK = {kind: i for i, kind in enumerate(EventKind)}


class Regime(str, enum.Enum):
    """The regime of a front or a tail (docs/model.md §3.2, §3.3).

    ``A``: r jumps between r- > 0 and 0 at the boundary; ``B``: r falls continuously to 0 there;
    ``RETREAT``: a regime-B front whose zone dies from its lower end, climbing uphill. The values
    are the one-letter names ``'A'``, ``'B'`` and ``'R'``, and compare equal to them.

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
    """One processed event.

    ``index`` counts events from 1; ``time`` and ``x`` say when and where; ``kind`` is an
    ``EventKind``; ``emitted`` is the slope a boundary emits from then on because of the event (an
    uphill h_x for a front, a downhill R_x for the wall), or None; ``front_speed`` is the speed of
    the lowest front afterwards (None when nothing rolls).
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

    ``kind`` None means the entry changed nothing (it is not an event).
    """

    kind: Any
    x: Any = None
    emitted: Any = None
    touched: Any = ()
    gone: Any = ()
