"""Far boundaries at x = -L: the open edge of a finite table, and the closed wall of a cell.

``Simulation(model, r0=..., far=OpenEdge(at=-L))`` puts the pile on a table that ends at -L:
grains roll off the edge and the static height there stays fixed. ``far=ClosedWall(at=-L)`` closes
the domain: nothing passes x = -L (a Hele-Shaw cell). The laws are in ``laws.py`` (docs/model.md §3.5).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["OpenEdge", "ClosedWall"]


@dataclass(frozen=True)
class OpenEdge:
    """An open edge at ``at`` (< 0): grains fall off, the static height there stays ``height``.

    ``height=None`` takes the height of the initial pile at the edge.

    >>> OpenEdge(at=-10)
    OpenEdge(at=-10, height=None)
    """

    at: Any
    height: Any = None


@dataclass(frozen=True)
class ClosedWall:
    """A closed wall at ``at`` (< 0): no flux passes, r = 0 there.

    >>> ClosedWall(at=-5)
    ClosedWall(at=-5)
    """

    at: Any
