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
    """An open edge at ``x = at``: the end of a finite table (docs/model.md §3.5).

    Grains that reach the edge fall off, the static height there stays fixed, the edge emits the
    uphill slope theta_f, and a front that reaches it is gone. Pass it as
    ``Simulation(model, ..., far=OpenEdge(at=-L))``; ``sim.outflow()`` is then the exact mass
    spilled and the pile reaches its steady state at an exact time.

    Parameters
    ----------
    at : int, Fraction or float
        The place of the edge, ``-L < 0``; the pile must start at or right of it.
    height : number or None, optional
        The static height kept at the edge: the initial pile's height there. ``None`` (the
        default) takes it; a different value is refused.

    Raises
    ------
    ValueError
        When the simulation is built: ``at`` is not below 0, the pile extends beyond it, or
        ``height`` differs from the pile's height at the edge.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> import thickflow_events as tfe
    >>> OpenEdge(at=-10)
    OpenEdge(at=-10, height=None)
    >>> sim = tfe.Simulation(tfe.ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, far=OpenEdge(at=-10))
    >>> last = list(sim.events())[-1]
    >>> last.kind.value, last.time, sim.outflow_rate()
    ('steady_state', Fraction(2086, 15), Fraction(3, 10))
    """

    at: Any
    height: Any = None


@dataclass(frozen=True)
class ClosedWall:
    """A closed wall at ``x = at``: the far end of a closed cell (docs/model.md §3.5).

    No grains pass it: ``r = 0`` there. The wall reflects the downhill slope linearly, and a
    downhill jump of r comes back as a step in h. Once one zone spans the cell the solution is
    periodic with period ``L/v + L/v_u`` (``sim.cell_period``), h rising by ``v r0 P / L`` per
    period.

    Parameters
    ----------
    at : int, Fraction or float
        The place of the wall, ``-L < 0``; the pile must start at or right of it.

    Raises
    ------
    ValueError
        When the simulation is built: ``at`` is not below 0, or the pile extends beyond it.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> import thickflow_events as tfe
    >>> ClosedWall(at=-5)
    ClosedWall(at=-5)
    >>> tfe.Simulation(tfe.ThickFlow(F(3, 10), 1, F(1, 2)), r0=1, far=ClosedWall(at=-2)).cell_period
    Fraction(26, 3)
    """

    at: Any
