"""The fast path: the paper's configuration, one break in flight, without the queue.

When a simulation has a single zone attached to the wall, its front advancing in regime B over
ground with no break ahead, a constant inflow from now on, and at most one break in flight, the
events can only alternate: the uphill break reaches the wall, which emits a downhill break; that
break reaches the front, which emits an uphill break. The fast path computes those two events
directly, with the same laws (``laws.py``) and the same bookkeeping as the general path, but
without the event queue, without the detachment scan (no interior zero is possible: the only break
carries r linearly down to 0 exactly at the front) and without rescanning the ground ahead.

In exact arithmetic it gives exactly the same events and the same state as the general path
(``tests/test_fastpath.py`` checks this); in float mode the two agree to rounding. Whenever its
conditions fail, the simulation goes back to the general path, rebuilding its queue from the state.
"""

from __future__ import annotations

from . import laws
from .events import EventKind, Regime

_UP, _DOWN = EventKind.UPHILL_AT_WALL, EventKind.DOWNHILL_AT_FRONT

__all__ = ["FastPath"]


class FastPath:
    """The fast path of one simulation: when it applies, and one step of it.

    It works on the same families as the general path, in the deficit form of the laws (each
    segment carries its offset from the repose slope), so both paths give the same numbers.
    """

    __slots__ = ()

    def ready(self, sim) -> bool:
        """True when the state is the paper's configuration and nothing else is scheduled.

        >>> from fractions import Fraction
        >>> from thickflow_events import Simulation, ThickFlow
        >>> sim = Simulation(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
        >>> FastPath().ready(sim)                  # regime A: not yet
        False
        >>> _ = sim.step(); FastPath().ready(sim)
        True

        Runtime complexity: O(1) for the common failures, O(n) queue check on success.
        """
        state = sim.state
        zones = state.zones
        if len(zones) != 1 or state.far is not None:
            return False
        z = zones[0]
        f = z.lower
        if not state.is_wall(z.upper) or f.regime is not Regime.B or len(z.up.breaks) + len(z.down.breaks) != 1:
            return False
        t = sim.time
        times = state.inflow.breakpoints
        if times and times[-1] > t:
            return False
        _, slope, nxt, _ = state.static_ahead(None, f.x(t))
        if nxt is not None or slope != f.ahead:
            return False
        live = sim.scheduled()
        return len(live) == 1 and live[0][1] is (_UP if z.up.breaks else _DOWN)

    @staticmethod
    def next_event(state):
        """(time, kind) of the next event in the fast configuration."""
        z = state.zones[0]
        if z.up.breaks:
            return (state.model.zero - z.up.breaks[0]) / z.up.speed, _UP
        f = z.lower
        return (z.down.breaks[0] - f.x0 + f.speed * f.t0) / (f.speed - z.down.speed), _DOWN

    def step(self, state):
        """Process the next event of the fast configuration; return (t, x, kind, emitted).

        Returns None, changing nothing, when the event would leave the configuration (a downhill
        slope that would make the front retreat).
        """
        m = state.model
        zero = m.zero
        z = state.zones[0]
        f = z.lower
        up, down = z.up, z.down
        t, kind = self.next_event(state)
        if kind is _UP:
            up.segments.pop()
            up.breaks.pop()
            E = laws.wall_emitted_excess(m, up.segments[0][2], zero)     # r0 is constant from now on
            R_x = laws.slope_from_excess(m, E)
            if R_x == down.segments[0][0]:
                return t, zero, kind, None
            q = down.q_of(zero, t)                                       # the wall's coordinate now
            slope, b, _ = down.segments[0]
            down.segments.append((R_x, b + (slope - R_x) * q, E))        # continuous at the wall
            down.breaks.append(q)
            return t, zero, kind, R_x
        E = down.segments[1][2]
        if not laws.front_advances(m, E):
            return None
        x = f.x(t)
        down.segments.popleft()
        down.breaks.popleft()
        s = laws.front_regime_B_speed_from_excess(m, E, f.ahead)
        D = laws.front_emitted_deficit(m, s, f.ahead)
        sigma = laws.slope_from_deficit(m, D)
        f.x0, f.t0, f.speed = x, t, s
        slope, b, _ = up.segments[0]
        if sigma == slope:
            return t, x, kind, None
        q = up.q_of(x, t)
        up.segments.appendleft((sigma, b + (slope - sigma) * q, D))     # h continuous at the front
        up.breaks.appendleft(q)
        return t, x, kind, sigma
