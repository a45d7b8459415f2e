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

    In float mode it keeps ``theta_f - h_x`` and ``R_x - k theta_f`` of the newest emissions as
    numbers of their own (``deficit`` and ``excess``): late in a run they are tiny differences of
    nearly equal slopes, and the deficit form of the laws keeps their precision.
    """

    __slots__ = ("deficit", "excess")

    def __init__(self):
        self.deficit = self.excess = None

    def ready(self, sim) -> bool:
        """True when the state is the paper's configuration and nothing else is scheduled.

        >>> from fractions import Fraction
        >>> from thickflow_events import Simulation, ThickFlow
        >>> sim = Simulation(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
        >>> sim._fast.ready(sim)                   # regime A: not yet
        False
        >>> _ = sim.step(); sim._fast.ready(sim)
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
        _, slope, nxt = state.static_ahead(None, f.x(t))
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
        slope that would make the front retreat). In float mode the laws are used in their deficit
        form; in exact arithmetic both forms give the same rationals.
        """
        m = state.model
        exact = m.exact
        z = state.zones[0]
        f = z.lower
        up, down = z.up, z.down
        t, kind = self.next_event(state)
        if kind is _UP:
            up.segments.pop()
            up.breaks.pop()
            if exact:                                        # r0 is constant from now on
                R_x = laws.wall_emitted_slope(m, up.segments[0][0], m.zero)
            else:
                E = laws.wall_emitted_excess(m, self.deficit, m.zero)
                R_x = laws.slope_from_excess(m, E)
            if R_x == down.segments[0][0]:
                return t, m.zero, kind, None
            if not exact:
                self.excess = E
            q = down.q_of(m.zero, t)                         # the wall's downhill coordinate now
            slope, b = down.segments[0]
            down.segments.append((R_x, b + (slope - R_x) * q))  # continuous at the wall
            down.breaks.append(q)
            return t, m.zero, kind, R_x
        if exact:
            R_x = down.segments[1][0]
            if not laws.front_regime_B_advances(m, R_x):
                return None
        elif not self.excess > 0:
            return None
        x = f.x(t)
        down.segments.popleft()
        down.breaks.popleft()
        if exact:
            s = laws.front_regime_B_speed(m, R_x, f.ahead)
            sigma = laws.front_emitted_slope(m, s, f.ahead)
        else:
            s = laws.front_regime_B_speed_from_excess(m, self.excess, f.ahead)
            D = laws.front_emitted_deficit(m, s, f.ahead)
            sigma = laws.slope_from_deficit(m, D)
        f.x0, f.t0, f.speed = x, t, s
        slope, b = up.segments[0]
        if sigma == slope:
            return t, x, kind, None
        if not exact:
            self.deficit = D
        q = up.q_of(x, t)
        up.segments.appendleft((sigma, b + (slope - sigma) * q))   # h continuous at the front
        up.breaks.appendleft(q)
        return t, x, kind, sigma

    def enter(self, state):
        """Start the fast path: read the deficit and the excess of the newest emissions."""
        m = state.model
        z = state.zones[0]
        self.deficit = laws.slope_deficit(m, z.up.segments[0][0])
        self.excess = laws.slope_excess(m, z.down.segments[-1][0])
