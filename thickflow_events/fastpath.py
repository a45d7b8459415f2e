"""The fast path: one zone, one break in flight, without the queue.

When a simulation has a single zone attached to the wall, a constant inflow from now on, at most
one break in flight, and a lower edge that only reflects what reaches it, the events can only
alternate: the uphill break reaches the wall, which emits a downhill break; that break reaches the
lower edge, which emits an uphill break. Two lower edges do so:

- the paper's configuration: a front advancing in regime B over ground with no break ahead (the
  break carrying no jump);
- a closed cell: the closed wall at the far end (``ClosedWall``), once one zone spans the cell.

The fast path computes those two events directly, with the same laws (``laws.py``) and the same
bookkeeping as the general path, but without the event queue, without the detachment scan and
without rescanning the ground ahead. r is linear along the only break, which crosses nothing. In
the paper's configuration it is r0 > 0 at the wall and 0 at the front (docs/model.md §3.2), so no
interior zero is possible. A closed cell's break may carry a step of h or a jump of r, so after
each reflection the fast path checks r along the new break to its arrival
(``FastPath.keeps_rolling_in_cell``: by the jump of r across it, ``laws.cell_break_keeps_rolling``)
and otherwise hands the run back to the queue. The front's law
is written out here in its deficit form; in the cell, the wall and the closed wall reflect a
break by their own handlers (``InflowWall.fire``, ``ClosedWallBoundary.fire``).

In exact arithmetic it gives exactly the same events and the same state as the general path
(``tests/test_fastpath.py`` checks this); in float mode the two agree to rounding. Whenever its
conditions fail, the simulation goes back to the general path, rebuilding its queue from the state.
"""

from __future__ import annotations

from . import laws
from .errors import UnsupportedRegimeError
from .events import EventKind, Regime

_UP, _DOWN = EventKind.UPHILL_AT_WALL, EventKind.DOWNHILL_AT_FRONT
_B = Regime.B

__all__ = ["FastPath"]


class FastPath:
    """The fast path of one simulation: when it applies, and one step of it.

    It works on the same families as the general path, in the deficit form of the laws (each
    segment carries its offset from the repose slope), so both paths give the same numbers.
    ``arrival`` is the kind of event a downhill break reaching the lower edge is, and ``r0`` the
    constant inflow from then on (both set by ``ready``).
    """

    __slots__ = ("arrival", "due", "r0")

    def __init__(self):
        self.arrival = _DOWN
        self.due = None                    # (time, kind) of the next event, when already computed
        self.r0 = None

    def ready(self, sim) -> bool:
        """True when the state is a configuration of the fast path and nothing else is scheduled.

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
        if len(zones) != 1:
            return False
        z = zones[0]
        f = z.lower
        up, down = z.up, z.down
        if not state.is_wall(z.upper) or len(up.breaks) + len(down.breaks) != 1:
            return False
        if f is state.far:
            if not f.only_reflects:
                return False
            arrival = f.downhill_kind
        elif state.far is not None or f.regime is not _B:
            return False
        else:
            arrival = _DOWN
        t = sim.time
        times = state.inflow.breakpoints
        if times and times[-1] > t:
            return False
        if arrival is _DOWN:
            _, slope, nxt, _ = state.static_ahead(None, f.x(t), t)
            if nxt is not None or slope != f.ahead:
                return False
            fam = up if up.breaks else down
            if state.policy.positive(abs(fam.jump(0)), "r", fam.value(0, fam.breaks[0])):
                return False             # a jump, which a front does more with than reflect it
        live = sim.scheduled()
        if len(live) == 1 and live[0][1] is (_UP if up.breaks else arrival):
            self.arrival, self.due, self.r0 = arrival, None, state.inflow.right(t)
            return True
        return False

    def next_event(self, state):
        """(time, kind) of the next event in the fast configuration."""
        if self.due is not None:
            return self.due
        z = state.zones[0]
        if z.up.breaks:
            return (state.model.zero - z.up.breaks[0]) / z.up.speed, _UP
        f = z.lower
        return (z.down.breaks[0] - f.x0 + f.speed * f.t0) / (f.speed - z.down.speed), self.arrival

    def step(self, state):
        """Process the next event of the fast configuration; return ``(t, x, kind, emitted, stay)``.

        ``stay`` is False when the run must go back to the general path after this event: in a
        closed cell, r along the break just emitted is not certainly above 0 until it arrives.
        Returns None, changing nothing, when the event would leave the configuration (a downhill
        slope that would make the front retreat, or that the closed wall does not reflect).
        """
        m = state.model
        zero = m.zero
        z = state.zones[0]
        f = z.lower
        up, down = z.up, z.down
        t, kind = self.next_event(state)
        self.due = None
        if self.arrival is not _DOWN:
            # a closed cell: the wall and the closed wall handle the arrivals themselves (each
            # reflects a break, a step of h or a jump of r among them, by its own law)
            owner = z.upper if kind is _UP else f
            if owner is f and not f.reflects(m, down.segments[1][2]):
                return None
            try:
                fired = owner.fire(state, kind, t)
            except UnsupportedRegimeError as exc:
                raise exc.at(t, owner.where(t)) from None     # named as the general path names it
            return t, fired.x, fired.kind, fired.emitted, self.keeps_rolling_in_cell(state, z, t)
        if kind is _UP:
            up.segments.pop()
            up.breaks.pop()
            E = laws.wall_emitted_excess(m, up.segments[0][2], zero)     # r0 is constant from now on
            R_x = laws.slope_from_excess(m, E)
            if R_x == down.segments[0][0]:
                return t, zero, kind, None, True
            q = down.q_of(zero, t)                                       # the wall's coordinate now
            slope, b, _ = down.segments[0]
            down.segments.append((R_x, b + (slope - R_x) * q, E))        # continuous at the wall
            down.breaks.append(q)
            return t, zero, kind, R_x, True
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
            return t, x, kind, None, True
        q = up.q_of(x, t)
        up.segments.appendleft((sigma, b + (slope - sigma) * q, D))     # h continuous at the front
        up.breaks.appendleft(q)
        return t, x, kind, sigma, True

    def keeps_rolling_in_cell(self, state, z, t) -> bool:
        """``positive_in_flight`` for the zone of a closed cell, under its constant inflow: the
        jump of r across the one break in flight decides, by the laws the two walls hold
        (``laws.cell_break_keeps_rolling``, docs/model.md §3.5). In float mode it decides alone
        only when the jump lies beyond the rounding of r from both ends of the law's range, the
        rounding ``positive_in_flight`` reads r to (at the break, on its side of higher h, at the
        arrival); otherwise r is read along the break (``positive_in_flight``)."""
        up, down = z.up, z.down
        if len(up.breaks) + len(down.breaks) != 1:
            return False
        m = state.model
        self.due = due = self.next_event(state)
        fam = up if up.breaks else down
        # h is continuous across a downhill break, R across an uphill one
        r_jump = laws.rolling_jump_across_step(m, up.jump(0)) if fam is up else down.jump(0)
        if state.policy.exact:
            return laws.cell_break_keeps_rolling(m, r_jump, self.r0)
        h = z.h_at_break(m, fam, 0, t)
        if laws.cell_break_keeps_rolling(m, r_jump, self.r0, state.r_slack(h, due[0])):
            return True
        return self.positive_in_flight(state, z, t)

    def positive_in_flight(self, state, z, t) -> bool:
        """True when one break is in flight and r on each side of it stays above 0 until it
        arrives (at the wall or the closed wall), where it may fall to 0; in float mode, beyond
        the rounding of r at one end and not below it at the other. r changes linearly along the
        break (it crosses nothing), at one rate on both sides: the lower side and its two ends
        decide. Otherwise the general path takes over. The arrival it reads is kept in ``due``
        for the next step."""
        up, down = z.up, z.down
        if len(up.breaks) + len(down.breaks) != 1:
            return False
        m, pol = state.model, state.policy
        r, rate, h = z.r_along(m, pol, up if up.breaks else down, 0, t)
        self.due = due = self.next_event(state)
        arrival = due[0]
        end = r + rate * (arrival - t)
        slack = state.r_slack(h, arrival)                   # 0 in exact mode
        return min(r, end) >= -slack and max(r, end) > slack
