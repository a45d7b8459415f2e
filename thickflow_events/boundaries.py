"""The boundary owners: the inflow wall, fronts, tails, the open edge and the closed wall.

Each boundary of a rolling zone is an object that holds its own state (its anchor (x0, t0), its
speed, its regime, the trail of static ground it lays), computes its own *certificate* (the time
and kind of its next event) and handles its own events (``fire``). Every formula it uses comes
from ``laws.py``; motion (x = x0 + s (t - t0), meeting times) from ``kinematics.py``.

=========================  ====================  ================================================
kind                       owner                 what happens
=========================  ====================  ================================================
``zone_frozen``            ``Zone``              the two edges of a zone meet (docs/model.md §3.3)
``pouring_stopped``        ``InflowSchedule``    r0 reaches 0: the wall's zone gets a tail (3.3)
``pouring_started``        ``InflowSchedule``    r0 jumps up from 0: a zone is born at the wall
``inflow_change``          ``InflowSchedule``    r0 jumps or changes slope: the wall emits (3.1)
``uphill_at_wall``         ``InflowWall``        an uphill break reaches the wall (3.1)
``uphill_at_tail``         ``Tail``              an uphill break reaches a tail (3.3)
``downhill_at_tail``       ``Tail``              a regime-B tail overtakes a downhill break (3.3)
``tail_A_to_B``            ``Tail``              the jump below a regime-A tail reaches 0 (3.3)
``detachment``             ``Zone``              r reaches 0 inside a zone, which splits (3.4)
``downhill_at_front``      ``Front``             a downhill break or jump reaches a front (3.2)
``uphill_at_front``        ``Front``             a retreating front overtakes an uphill break (3.2)
``front_at_static_break``  ``Front``             a front reaches a break of the static ground (3.2)
``front_A_to_B``           ``Front``             the jump behind a regime-A front reaches 0 (3.2)
``front_at_edge``          ``Front``             a front reaches the open edge (3.5)
``front_at_closed_wall``   ``Front``             a front reaches the closed wall (3.5)
``downhill_at_edge``       ``OpenEdgeBoundary``  a downhill break leaves over the edge (3.5)
``downhill_at_closed_wall`` ``ClosedWallBoundary`` a downhill break is reflected (3.5)
``steady_state``           ``OpenEdgeBoundary``  the pile on a table reaches its steady state (3.5)
``front_at_cliff``         ``Front``             a front reaches the foot of a cliff (3.2)
``downhill_at_cliff``      ``CliffFoot``         a downhill break reaches a cliff's foot (3.2)
``cliff_filled``           ``CliffFoot``         the deposit reaches the cliff's top (3.2)
``downhill_at_step``       ``ClimbingStep``      a downhill break reaches an edge carrying a step (3.2)
``step_spent``             ``ClimbingStep``      the step such an edge carries is spent, r- = 0 (3.2)
=========================  ====================  ================================================

``fire(state, kind, t)`` returns a ``Fired`` record naming the owners whose certificates may have
changed; the loop recomputes exactly those.

One event, followed through its owner:

>>> from fractions import Fraction
>>> import thickflow_events as tfe
>>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, fast=False)
>>> front = sim.state.zones[0].lower
>>> type(front).__name__, front.regime, front.speed
('Front', <Regime.A: 'A'>, Fraction(-3, 10))
>>> front.certificate(sim.state, sim.time)           # its jump r- reaches 0 at t_1
(Fraction(26, 3), <EventKind.FRONT_A_TO_B: 'front_A_to_B'>)
>>> sim.step().kind, front.regime, front.speed
(<EventKind.FRONT_A_TO_B: 'front_A_to_B'>, <Regime.B: 'B'>, Fraction(-3, 23))
"""

from __future__ import annotations

from bisect import bisect_right

from . import laws
from .errors import UnsupportedRegimeError
from .events import EventKind, Fired, Regime
from .kinematics import anchored, decay_time, meeting_time

__all__ = ["Boundary", "InflowWall", "Front", "Tail", "OpenEdgeBoundary", "ClosedWallBoundary",
           "CliffFoot", "ClimbingStep", "InflowSchedule", "land_on_ground"]

K = EventKind

def _earlier(a, b, policy):
    """The earlier of two (time, kind) candidates; at equal times (within rounding) the first one."""
    return b if a is None or b[0] < a[0] - policy.slack("t", b[0]) else a


def _meet(boundary, t, q, family, policy):
    """When the boundary meets the characteristic of coordinate q of ``family`` (None if never)."""
    x = boundary.x(t)
    return meeting_time(x, boundary.speed, family.x_of(q, t), family.speed, t, policy.slack("t", t))


def _arrival(boundary, state, t, family, q, kind):
    """The certificate of the break at coordinate q of ``family`` reaching ``boundary``: ``(time, kind)`` or None."""
    if q is None:
        return None
    when = _meet(boundary, t, q, family, state.policy)
    return None if when is None else (when, kind)


def _emit_uphill(state, z, t, x, h, deficit, continuous, rounding=0):
    """A lower edge at x emits into its zone the uphill segment through height h with this deficit.

    ``continuous``: h is continuous at this edge (a front), so a slope within rounding of the one
    already emitted is the same segment; a far boundary may emit a step of h at an unchanged slope.
    ``rounding``: the deficit's own rounding (a law's of a slope read off two heights, 0 in exact
    mode), within which it is the one already emitted.
    Returns ``(emitted, touched)``: the slope when it is a new one (a new uphill break), else None,
    and the upper edge when that break is the only one (its certificate then changes).
    """
    m = state.model
    pol = state.policy
    up = z.up
    slope = laws.slope_from_deficit(m, deficit)
    q = up.q_of(x, t)
    if not pol.exact and up.breaks and pol.same(up.x_of(up.lowest, t), x, "x"):
        q = up.lowest                     # the lowest break stands on the edge, within rounding: the
        #                                   segment below it has no width, and the new one replaces it
    value = laws.uphill_invariant(m, h, t)
    if pol.same_offset(deficit, up.offset(0), rounding) and (continuous or pol.same(up.value(0, q), value, "r")):
        return None, []                   # the same segment, within rounding in float mode
    if not up.emit_lower(q, slope, value, t, x, deficit):
        return None, []
    return slope, ([z.upper] if len(up.breaks) <= 1 else [])


def _stretch_end(state, z, end, t):
    """The far end of a zone's end segment, seen from its lower (end=0) or upper (end=-1) edge: the
    nearest break of either family, or the zone's other edge."""
    up, down = z.up, z.down
    if end == 0:
        marks = [z.upper.x(t)] + [f.x_of(f.lowest, t) for f in (up, down) if f.breaks]
        return state.snap(min(marks), marks)
    marks = [z.lower.x(t)] + [f.x_of(f.highest, t) for f in (up, down) if f.breaks]
    return state.snap(max(marks), marks)


def _empty_at(state, z, end, t, x, h, D, E) -> bool:
    """True when nothing rolls on the end segment beside an edge with r = 0 (a regime-B front or
    tail), so that r = 0 all along it (docs/model.md §3.3): r_x, with these offsets, is 0. Grains roll
    there only when r rises away from the edge (r_x > 0 above a front, r_x < 0 below a tail).

    In float mode an offset within its rounding of 0 is 0 (``repose_offset``), and r_x is 0 when it
    is so but for the rounding of its terms; and a computed r_x counts as 0 when r along the
    segment stays within the rounding of r at height h, where it does not rise (beyond that, the
    edge's law refuses the state), and below a tail also where it rises (the regime-B tail's law
    divides by r_x, which is then a rounding)."""
    m = state.model
    pol = state.policy
    D, E = pol.repose_offset(D), pol.repose_offset(E)
    r_x = laws.rolling_slope(m, D, E)
    if pol.exact:
        return r_x == 0
    if pol.cancelled(r_x, laws.rolling_slope_magnitude(m, D, E)):
        return True
    if end == 0 and r_x > 0:
        return False                       # r rises above a front: grains roll there
    return abs(r_x * (_stretch_end(state, z, end, t) - x)) <= state.r_slack(h, t)


def _collapse(state, edge, end, t, x, h):
    """The end segment beside ``edge`` (the lower edge for end=0, the upper for end=-1) is empty
    (``_empty_at``): it is static ground now, with the heights it has, and the edge stands at the
    segment's far end, the nearest break (absorbed there) or the zone's other edge. Returns that
    place (docs/model.md §3.3)."""
    z = edge.zone
    m = state.model
    # float: the stretch starts on a static break within rounding of x, beyond x from the stretch
    # only (a tail's below it: one above; a front's above it: one below). One on the stretch's
    # side would leave a sliver of the ground as it was between it and x, unwritten, under the
    # edge standing at x beside this one (a detachment leaves its tail and its front at one
    # place); the front would read that old ground, a cliff below its zone's surface, say
    on = state.snap(x)
    if (on > x) if end == -1 else (on < x):
        x = on
    # float: a far end within the rounding of lengths of x is x itself: the stretch has no width
    # (commit_trail would write no sliver of it, and the next trail, starting at the far end,
    # would leave the ground under the zone bare between the two)
    x_b = state.snap(_stretch_end(state, z, end, t), [x])
    h_b = z.h_at(m, x_b, t, end)
    if end == 0:
        h_x, h_b = laws.empty_stretch_heights(m, h, h_b)
    else:
        h_b, h_x = laws.empty_stretch_heights(m, h_b, h)
    edge.trail = (x, h_x, z.up.slope(end))
    state.commit_trail(edge, x_b, h_b, t)
    edge.trail = None
    for fam in (z.up, z.down):
        if fam.breaks and state.policy.same(fam.x_of(fam.breaks[end], t), x_b, "x"):
            fam.absorb_lower(t, x_b) if end == 0 else fam.absorb_upper(t, x_b)
    edge.anchor(x_b, t, edge.speed)
    return x_b


def _is_cliff(state, t, ground, h):
    """True when static ground at height ``ground`` stands above a zone's surface ``h`` beside it,
    beyond rounding: a cliff, which no grain passes (docs/model.md §3.2)."""
    return ground - h > state.r_slack(h, t)


def _overtops(state, z, x, t, top):
    """True when the grains at the zone's lower end x, stopped there, would stand at least as high
    as ``top``: h = R / k with r = 0 (docs/model.md §3.2, §3.5)."""
    m = state.model
    h_full = laws.closed_wall_height(m, z.R_at(m, x, t, 0))
    return top - h_full <= state.r_slack(h_full, t)


def land_on_ground(state, z, x, t, top, old=None):
    """The zone's lower end at x faces static ground standing at ``top``, above the zone's surface
    there (a cliff, docs/model.md §3.2): give the zone the lower edge the laws give, replacing
    ``old``, and settle it. The grains stopped there would stand at R/k: below the top, the zone
    stops at the cliff's foot (``CliffFoot``); at it exactly while R_x <= k theta_f, the edge carries
    a step of h up the pile (``ClimbingStep``); else a front goes on over the top, leaving a step.
    Returns ``(emitted, touched, gone)``."""
    m = state.model
    gone = () if old is None else (old,)
    if old is not None:
        state.paths.close(old, t)
    if not _overtops(state, z, x, t, top):
        fired = CliffFoot(x, top, m.zero).receive(state, z, t, gone=gone)
        return fired.emitted, list(fired.touched), fired.gone
    r_over = laws.rolling_thickness(m, z.R_at(m, x, t, 0), top)
    E = z.down.offset(0)
    if not state.policy.positive(r_over, "r", top) and not laws.front_advances(m, E):
        step = ClimbingStep(x, t, laws.uphill_speed(m), state.paths.track)
        step.trail = (x, top, laws.climbing_step_trail_slope(m, E))
        z.set_lower(step)
        return None, [step, z], gone
    front = Front(Regime.B, x, t, m.zero, state.paths.track)
    z.set_lower(front)
    emitted, touched = front.settle(state, t)
    return emitted, touched, gone


def _carries_step(state, up, end):
    """True when the uphill break at this end of the family is a step in h (a jump of w)."""
    if not up.breaks:
        return False
    i = 0 if end == 0 else len(up.breaks) - 1
    jump = up.jump(i)
    pol = state.policy
    if pol.exact:
        return jump != 0
    return pol.positive(abs(jump), "r", up.value(i, up.breaks[i]))


class Boundary:
    """An edge of a rolling zone, anchored at (x0, t0) and moving at ``speed``.

    ``zone`` is the zone it bounds; ``trail`` is ``(x, h, slope)`` for a boundary that lays static
    ground behind it (a tail or a retreating front): the surface since the anchor is the line
    through (x, h) with that slope. ``version`` invalidates its queued entries; ``path`` collects
    (t, x) vertices when the run keeps its history. ``doubt`` is the rounding of its current
    certificate's time (0 in exact mode): a decay time ``r / rate`` is only as good as r.
    ``due`` is the time of its queued certificate (None when it has none), which the queue keeps.
    """

    __slots__ = ("zone", "x0", "t0", "speed", "version", "path", "trail", "doubt", "due", "_seen")

    #: the kind of path it leaves in ``boundary_paths()``
    path_kind = ""
    #: its regime (fronts and tails only)
    regime = None
    #: (float mode) a time its queued event comes before, whatever the rounding of time: a zone's
    #: detachment only (``Zone.precedes``)
    precedes = None
    #: whether its zone can reach a steady state against it (the open edge)
    has_steady_state = False
    #: whether, as a lower edge, it can reach the inflow wall while the wall pours: it lays static
    #: ground as it goes, on which the pouring then starts a new zone (docs/model.md §3.2)
    lays_ground_to_the_wall = False
    #: whether, as a far boundary that is a zone's lower edge, it stands still, holds r = 0 and has
    #: no event but the downhill breaks it reflects (the closed wall): ``fastpath.py`` may run it
    only_reflects = False

    def __init__(self, x0, t0, speed, track: bool = False):
        self.zone = None
        self.x0, self.t0, self.speed = x0, t0, speed
        self.version = 0
        self.path = [(t0, x0)] if track else None
        self.trail = None
        self.doubt = 0
        self.due = None
        self._seen = None                 # (t, x0, t0, speed, x): the place last computed

    def dependents(self, state):
        """The zones whose certificates look no further than this owner's next event: the zone it
        is an edge of (none once it has been replaced as one)."""
        z = self.zone
        return (z,) if z is not None and (z.lower is self or z.upper is self) else ()

    def x(self, t):
        """Position at time t. With exact numbers the place last computed is kept, and given again
        for the same objects t, x0, t0 and speed (identical objects have equal values; any new
        anchor, or a new time, is computed afresh): an event reads its edges' places many times at
        one t, and a Fraction costs more to compute than to look up (a float does not)."""
        x0, t0, speed = self.x0, self.t0, self.speed
        if type(t) is float:
            return anchored(x0, t0, speed, t)
        seen = self._seen
        if seen is not None and seen[0] is t and seen[1] is x0 and seen[2] is t0 and seen[3] is speed:
            return seen[4]
        x = anchored(x0, t0, speed, t)
        self._seen = (t, x0, t0, speed, x)
        return x

    def where(self, t):
        """Where this owner's events happen at time t."""
        return self.x(t)

    def anchor(self, x, t, speed) -> None:
        """Re-anchor at (x, t) with a new speed, recording a vertex of the path."""
        if self.path is not None and self.path[-1] != (t, x):
            self.path.append((t, x))
        self.x0, self.t0, self.speed = x, t, speed

    def trail_height(self, x):
        """Height of the static surface this boundary has laid at x (on its pending trail)."""
        tx, th, slope = self.trail
        return th + slope * (x - tx)

    # --- hooks the zone calls; the defaults do nothing ------------------------------------------

    def refuse_freezing(self, state, t) -> None:
        """Raise if the zone may not freeze against this edge now."""

    def before_freezing(self, state, t) -> None:
        """Settle what depends on the zone just before it freezes."""

    def detach_from_zone(self, state, t) -> None:
        """The zone is gone: close this edge's path."""
        state.paths.close(self, t)

    def law_speed(self, state, t):
        """The speed the laws give this boundary now (a wall or an edge stands still)."""
        return state.model.zero

    def regime_speed(self, state):
        """The speed its law gives from its regime and its zone's slopes alone, whether or not its
        zone has any width left (``law_speed`` without that rule)."""
        return self.law_speed(state, None)

    def rests_on_other_edge(self, state, t) -> bool:
        """True when this edge of a zone settled at t onto the zone's other edge (the zone has no
        width left, nothing rolls, and it freezes now): it then moves with that edge, and the
        ground it leaves is the zone's surface as it stands. An edge anchored earlier that meets
        the other now moved there at its regime's speed."""
        return self.t0 == t and self.zone.is_spent(state, t)

    def steady_certificate(self, state, t):
        """A certificate this lower edge adds to its zone's interior ones (None by default)."""
        return None

    def can_fire(self, state, kind) -> bool:
        """True when an event of ``kind`` is one this owner could fire in its present state."""
        return False

    def check_edge(self, state, t, r, h, tol) -> None:
        """Assert this edge's law on the zone's side: ``r`` and ``h`` there, ``tol`` the allowance of r."""


class InflowWall(Boundary):
    """The inflow wall at x = 0, where r(0, t) = r0(t) (docs/model.md §3.1). It emits downhill slopes."""

    __slots__ = ()
    path_kind = "wall"

    def emit(self, state, t, jump=False):
        """Read the arriving uphill slope and emit the downhill slope of the wall law (docs/model.md §3.1).

        Returns ``(emitted, touched)``: the emitted slope when it changed (a new downhill break),
        else None, and the owners whose certificates that changed.
        """
        m = state.model
        z = self.zone
        down = z.down
        E = laws.wall_emitted_excess(m, z.up.offset(-1), state.inflow.slope(t))
        R_x = laws.slope_from_excess(m, E)
        if not jump and state.policy.same_offset(E, down.offset(-1)):
            return None, []
        zero = m.zero
        value = laws.wall_invariant(m, state.inflow.right(t), z.h_at(m, zero, t, -1), t)
        touched = []
        if down.emit_upper(down.q_of(zero, t), R_x, value, t, zero, E) and len(down.breaks) <= 1:
            touched.append(z.lower)
        return R_x, touched

    def certificate(self, state, t):
        """The next uphill break to reach the wall."""
        z = self.zone
        return None if z is None else _arrival(self, state, t, z.up, z.up.highest, K.UPHILL_AT_WALL)

    def fire(self, state, kind, t):
        """An uphill break reached the wall, which emits a downhill break (a jump for a step of h)."""
        z = self.zone
        zero = state.model.zero
        step = _carries_step(state, z.up, -1)
        z.up.absorb_upper(t, zero)
        emitted, touched = self.emit(state, t, jump=step)
        return Fired(K.UPHILL_AT_WALL, zero, emitted, touched + [self, z, z.lower])

    def can_fire(self, state, kind) -> bool:
        return kind is K.UPHILL_AT_WALL and self.zone is not None and bool(self.zone.up.breaks)

    def refuse_freezing(self, state, t) -> None:
        r0 = state.inflow.right(t)
        if state.policy.positive(r0, "r") and not self.zone.lower.lays_ground_to_the_wall:
            raise UnsupportedRegimeError(law="zone at the inflow wall (docs/model.md §3.1)",
                                         detail=f"a front reached the wall while r0 = {r0} > 0")

    def detach_from_zone(self, state, t) -> None:
        self.zone = None

    def check_edge(self, state, t, r, h, tol) -> None:
        r0 = state.inflow.right(t)
        assert abs(r - r0) <= tol, f"r = {r} at the wall, r0 = {r0}"


class Front(Boundary):
    """The downhill edge of a zone, in regime A, B or retreating (docs/model.md §3.2).

    ``ahead`` is the static slope its motion was set with (None while it retreats).
    """

    __slots__ = ("regime", "ahead")
    path_kind = "front"

    def __init__(self, regime, x0, t0, speed, track=False):
        super().__init__(x0, t0, speed, track)
        self.regime = regime
        self.ahead = None

    def settle(self, state, t):
        """Set the motion from the regime and what arrives; emit what the law gives (docs/model.md §3.2).

        Returns ``(emitted, touched)``: the uphill slope emitted when it changed, else None, and
        the owners whose certificates may have changed.
        """
        m = state.model
        pol = state.policy
        z = self.zone
        if not pol.exact:
            self._snap_to_break(state, t)
        x, h, D, E, r_front = z.edge_state(m, 0, t)
        below = state.below(z)
        if below is not None:
            state.clip_trail(below.upper, min(self.x0, x))
        state.commit_trail(self, x, h, t)
        self.regime = laws.front_regime(m, self.regime, r_front, E, state.r_slack(h, t))
        touched = [self, z]
        while self.regime is not Regime.A and _empty_at(state, z, 0, t, x, h, D, E):
            x = _collapse(state, self, 0, t, x, h)
            touched.append(z.upper)
            x, h, D, E, r_front = z.edge_state(m, 0, t)
            self.regime = laws.front_regime(m, self.regime, r_front, E, state.r_slack(h, t))
            if state.policy.same(x, z.upper.x(t), "x"):
                if state.is_wall(z.upper):
                    raise UnsupportedRegimeError(
                        law="front (docs/model.md §3.2, §3.3)",
                        detail="r = 0 all along the zone while the inflow wall still pours; the laws "
                               "cover a zone that empties from a tail")
                self.anchor(x, t, z.upper.speed)        # nothing rolls: the zone freezes now
                self.trail = (x, h, z.up.slope(0))
                return None, touched
        g_val, g_slope, _, g_rounding = state.static_ahead(below, x, t)
        self.regime = laws.front_regime_on_ground(m, self.regime, g_slope)
        s = laws.front_speed(m, self.regime, D, E, g_slope)
        self.anchor(x, t, s)
        emitted = None
        if self.regime is Regime.RETREAT:
            self.ahead = None
            self.trail = (x, h, laws.standing_slope(m, laws.frozen_slope(m, z.up.slope(0), s), "retreating front", x))
            return emitted, touched
        continuous = True
        if _is_cliff(state, t, g_val, h):
            # A cliff stands ahead. Only a jump of r that fills it to the top can go on over it at
            # once, leaving a step of h behind (docs/model.md §3.2); a front that reaches a cliff
            # without one is stopped at its foot (``CliffFoot``, by ``fire``).
            if self.regime is not Regime.A or not _overtops(state, z, x, t, g_val):
                raise UnsupportedRegimeError(
                    law="front (docs/model.md §3.2)",
                    detail=f"the front meets a cliff other than by reaching its foot: the static ground "
                           f"ahead stands {g_val - h} above the zone")
            r_over = laws.rolling_thickness(m, z.R_at(m, x, t, 0), g_val)
            if not state.policy.positive(r_over, "r", g_val) and not laws.front_advances(m, E):
                raise UnsupportedRegimeError(
                    law="front (docs/model.md §3.2)",
                    detail=f"the grains fill a cliff of height {g_val - h} exactly to its top while "
                           f"R_x <= k theta_f (E = {E}): the step of h would climb with the zone's lower "
                           f"edge, which the laws do not cover")
            continuous = False
        self.ahead = g_slope
        self.trail = None
        emitted, more = _emit_uphill(state, z, t, x, g_val, laws.front_emitted_deficit(m, s, g_slope),
                                     continuous, laws.front_deficit_rounding(m, s, g_rounding))
        return emitted, touched + more

    def cliff_top(self, state, t, x):
        """The top of the cliff whose foot the front stands at (at x), or None: the static ground
        ahead, when it stands above the zone's surface."""
        g_val, _, _, _ = state.static_ahead(state.below(self.zone), x, t)
        return g_val if _is_cliff(state, t, g_val, self.zone.h_at(state.model, x, t, 0)) else None

    def law_trail_slope(self, state, t):
        """The slope of the ground it lays while it retreats, by its law (docs/model.md §3.2)."""
        return laws.frozen_slope(state.model, self.zone.up.slope(0), self.speed)

    def law_speed(self, state, t):
        """The speed the laws give this front now, from its regime, its zone's slopes and ``ahead``;
        settled onto its zone's upper edge (``rests_on_other_edge``), that edge's speed."""
        if self.rests_on_other_edge(state, t):
            return self.zone.upper.speed
        return self.regime_speed(state)

    def regime_speed(self, state):
        z = self.zone
        ahead = self.ahead if self.ahead is not None else state.model.zero
        return laws.front_speed(state.model, self.regime, z.up.offset(0), z.down.offset(0), ahead)

    def _snap_to_break(self, state, t):
        """Float mode: put a front that is within the rounding of its place (``place_rounding``:
        a slow front is known to far less than a length's rounding, and a front where r is steep
        no better than r itself) of a static break exactly on it."""
        x = self.x(t)
        marks = state.ground.breaks_around(x)
        below = state.below(self.zone)
        if below is not None and below.upper.trail is not None:
            marks.append(below.upper.trail[0])
        pol = state.policy
        cap = pol.slack("x", x)                   # place_rounding is never more than this
        marks = [mark for mark in marks if abs(mark - x) <= cap]
        if not marks:
            return                                # the usual case: no break near, nothing to read
        snapped = state.snap(x, marks, self._place_rounding(state, t, x))
        if snapped != x:
            self.x0, self.t0 = snapped, t

    def _place_rounding(self, state, t, x):
        """The rounding of the front's place x (``policy.place_rounding``), r's slope beside it
        from its zone's lowest segment."""
        z, m = self.zone, state.model
        r_x = laws.rolling_slope(m, z.up.offset(0), z.down.offset(0))
        return state.policy.place_rounding(x, self.speed, t, r_x, state.r_slack(z.h_at(m, x, t, 0), t))

    def _onto_break_ahead(self, state, t):
        """Float mode, a front that meets the next static break ahead: when it stands on ground it
        has read (on a break it reached before), within the rounding of its place of that next
        break, it is put on it. The two are one place in exact arithmetic; the front cannot move
        across the sliver between them (``snap`` keeps it on the nearest mark, the one it stands
        on), and would meet the break ahead again and again at one instant."""
        x = self.x(t)
        g_val, g_slope, nxt, g_rounding = state.static_ahead(state.below(self.zone), x, t)
        if nxt is None or not self.speed < 0 or self._unread(state, t, x, g_val, g_slope, g_rounding):
            return
        if x - nxt <= self._place_rounding(state, t, x):
            self.x0, self.t0 = nxt, t

    def _unread(self, state, t, x, g_val, g_slope, g_rounding) -> bool:
        """True when the front at x sits on a break it has not yet read: a new slope ahead, beyond
        the rounding of its reading, or a cliff (the same slope on both sides, but the ground ahead
        stands above the zone)."""
        pol = state.policy
        return ((self.ahead is not None and not pol.same(g_slope, self.ahead, "slope")
                 and not abs(g_slope - self.ahead) <= g_rounding)
                or _is_cliff(state, t, g_val, self.zone.h_at(state.model, x, t, 0)))

    def certificate(self, state, t):
        """The front's next event: an arrival, the end of its jump, a static break, the far boundary."""
        m = state.model
        pol = state.policy
        z = self.zone
        x = self.x(t)
        below = state.below(z)
        best = None
        far = state.far
        if far is not None and self.speed < 0:
            when = meeting_time(x, self.speed, far.at, m.zero, t, pol.slack("t", t))
            best = None if when is None else (when, far.arrival_kind)
        g_val, g_slope, nxt, g_rounding = state.static_ahead(below, x, t)
        doubt = 0
        if self.regime is Regime.A:
            rate = laws.front_regime_A_rate(m, g_slope)
            _, h, _, _, r_minus = z.edge_state(m, 0, t)
            when, doubt = state.r_zero(h, t, r_minus, rate)
            if when is not None:
                best = _earlier(best, (when, K.FRONT_A_TO_B), pol)
        else:
            if self.regime is not Regime.B:
                nxt = None
            if z.down.breaks:
                when = _meet(self, t, z.down.lowest, z.down, pol)
                if when is not None:
                    if (best is not None and abs(self.x(when) - far.at) <= pol.place_rounding(
                            far.at, self.speed, when)
                            and abs(when - best[0]) <= pol.meeting_doubt(far.at, self.speed, when)):
                        # the break reaches the front where it stands within the rounding of its
                        # own place (``place_rounding``) of the far boundary, and within the rounding
                        # of the front's arrival time (``meeting_doubt``, never more than
                        # ``DOUBT_LIMIT`` of the time): one event, the front's arrival, at the
                        # break's time. A slow front's own arrival time is known only to that
                        # rounding of its place over its speed; had it come later, the boundary
                        # would reflect the break that much late, and a reflected uphill break
                        # moves v_u / v times as far as the downhill one in that time
                        best = (when, far.arrival_kind)
                    else:
                        best = _earlier(best, (when, K.DOWNHILL_AT_FRONT), pol)
            if self.regime is Regime.RETREAT and z.up.breaks and self.speed > z.up.speed:
                when = _meet(self, t, z.up.lowest, z.up, pol)
                if when is not None:
                    best = _earlier(best, (when, K.UPHILL_AT_FRONT), pol)
        # a front that reaches the far boundary now arrives there: the ground beyond is not read
        arrives = (far is not None and best is not None and best[1] is far.arrival_kind
                   and not best[0] > t + pol.slack("t", t))
        if self.regime is not Regime.RETREAT and not arrives:
            if self._unread(state, t, x, g_val, g_slope, g_rounding):
                best = (t, K.FRONT_AT_STATIC_BREAK)
            elif nxt is not None and self.speed < 0:
                when = meeting_time(x, self.speed, nxt, m.zero, t, pol.slack("t", t))
                if when is not None:
                    if best is not None and best[1] is K.FRONT_A_TO_B:
                        # r- reaches 0 (in float a time known only to its doubt) as the front
                        # reaches the break (a time known to rounding): one event, at the break,
                        # where the front reads r- and the ground at the same place. Otherwise the
                        # earlier of the two, by their times alone: r- changes fast enough between
                        # them to tell them apart
                        if abs(when - best[0]) <= doubt:
                            best = (when, K.FRONT_A_TO_B)
                        elif when < best[0]:
                            best = (when, K.FRONT_AT_STATIC_BREAK)
                    else:
                        best = _earlier(best, (when, K.FRONT_AT_STATIC_BREAK), pol)
        if best is not None and best[1] is K.FRONT_AT_STATIC_BREAK:
            # the time a front reaches a static break is known to the rounding of their gap over
            # its speed: a slow front's, late in a run, to far more than the rounding of times
            self.doubt = pol.meeting_doubt(x, self.speed, best[0])
        else:
            self.doubt = doubt if best is not None and best[1] is K.FRONT_A_TO_B else 0
        return best

    def fire(self, state, kind, t):
        """Handle the front's event of ``kind`` (docs/model.md §3.2, §3.5)."""
        z = self.zone
        x = self.x(t)
        if kind is K.DOWNHILL_AT_FRONT:
            z.down.absorb_lower(t, x)
        elif kind is K.UPHILL_AT_FRONT:
            if _carries_step(state, z.up, 0):
                # it overtakes a step of h: the ground it laid stands above the zone beyond the step
                top = self.trail_height(x)
                state.commit_trail(self, x, top, t)
                self.trail = None
                z.up.absorb_lower(t, x)
                emitted, touched, gone = land_on_ground(state, z, x, t, top, self)
                return Fired(kind, x, emitted, touched + [z.upper], gone=gone)
            z.up.absorb_lower(t, x)
        elif kind is K.FRONT_A_TO_B:
            self.regime = Regime.B
        elif kind is K.FRONT_AT_STATIC_BREAK and (ramp := self._ramp_birth_now(state, x, t)) is not None:
            # the ground it was born on changed at its birth instant (a tail below read a break at
            # the wall): with no width yet, the zone is the self-similar birth on the new ground,
            # born again, not a front and a wall reflecting breaks to each other at one place
            # (which only converges to that birth, never reaching it in exact mode)
            emitted, touched = state.schedule.birth(state, t, ramp, zone=z)
            return Fired(kind, x, emitted, touched)
        elif kind is not K.FRONT_AT_STATIC_BREAK:                 # it reached the far boundary
            state.paths.close(self, t)
            return state.far.receive(state, z, t, gone=(self,))
        if self.regime is not Regime.RETREAT:
            if not state.policy.exact:
                self._snap_to_break(state, t)
                if kind is K.FRONT_AT_STATIC_BREAK:
                    self._onto_break_ahead(state, t)
                x = self.x(t)
            top = self.cliff_top(state, t, x)
            if top is not None:                                    # it reaches a cliff
                emitted, touched, gone = land_on_ground(state, z, x, t, top, self)
                return Fired(K.FRONT_AT_CLIFF, x, emitted, touched, gone=gone)
        emitted, touched = self.settle(state, t)
        if kind is K.DOWNHILL_AT_FRONT or kind is K.UPHILL_AT_FRONT:
            touched.append(z.upper)               # it may have read the break just absorbed
        return Fired(kind, x, emitted, touched)

    def _ramp_birth_now(self, state, x, t):
        """The breakpoint of r0 whose ramp from 0 bore its zone at this instant, when the zone has
        no width yet (the front stands at the inflow wall, its upper edge); None otherwise
        (docs/model.md §3.3)."""
        z = self.zone
        if state.is_wall(z.upper) and state.policy.same(x, z.upper.x(t), "x"):
            return state.schedule.ramp_birth_at(state, t)
        return None

    def can_fire(self, state, kind) -> bool:
        z, regime = self.zone, self.regime
        if kind is K.DOWNHILL_AT_FRONT:
            return regime is not Regime.A and bool(z.down.breaks)
        if kind is K.UPHILL_AT_FRONT:
            return regime is Regime.RETREAT and bool(z.up.breaks)
        if kind is K.FRONT_A_TO_B:
            return regime is Regime.A
        if kind is K.FRONT_AT_STATIC_BREAK:
            return regime is not Regime.RETREAT
        return state.far is not None and kind is state.far.arrival_kind

    def check_edge(self, state, t, r, h, tol) -> None:
        if self.regime is Regime.A:
            assert r >= -tol, f"regime-A front with r- = {r}"
        else:
            assert abs(r) <= tol, f"r = {r} at a regime-{self.regime} front"


class Tail(Boundary):
    """The uphill edge of a zone once the pouring has stopped, in regime A or B (docs/model.md §3.3)."""

    __slots__ = ("regime",)
    path_kind = "tail"

    def __init__(self, regime, x0, t0, speed, track=False):
        super().__init__(x0, t0, speed, track)
        self.regime = regime

    def settle(self, state, t):
        """Set the tail's motion from its regime and what arrives (docs/model.md §3.3); return the touched owners.

        The front of the zone above reads this tail's trail as its ground, so it is touched too.
        """
        m = state.model
        z = self.zone
        touched = [self, z]
        x, h, D, E, r_minus = z.edge_state(m, -1, t)
        pending = state.commit_trail(self, x, h, t)
        # a regime-A tail over a slope above repose keeps its jump as it grows from 0; a regime-B one
        # turns to A there once no empty stretch lies below it (docs/model.md §3.7)
        self.regime = laws.tail_regime(self.regime, r_minus, self._r_allowance(state, h, t),
                                       self.regime is Regime.A and laws.erodes(m, D))
        collapsed = False
        while self.regime is Regime.B and not self._on_lower_edge(state, x, t) and _empty_at(state, z, -1, t, x, h, D, E):
            x = _collapse(state, self, -1, t, x, h)
            collapsed = True
            touched.append(z.lower)
            x, h, D, E, r_minus = z.edge_state(m, -1, t)
            self.regime = laws.tail_regime(self.regime, r_minus, self._r_allowance(state, h, t))
        # a sliver of trail not written starts the next one (unless a stretch collapsed below it)
        start = pending if pending is not None and not collapsed else (x, h)
        if self._on_lower_edge(state, x, t):
            s = z.lower.speed                      # nothing rolls: the zone freezes now
            self.anchor(x, t, s)
            self.trail = (*start, z.up.slope(-1))
        else:
            self.regime = laws.tail_regime(self.regime, r_minus, self._r_allowance(state, h, t), laws.erodes(m, D))
            s = laws.tail_speed(m, self.regime, D, E)
            self.anchor(x, t, s)
            self.trail = (*start, laws.standing_slope(m, laws.frozen_slope(m, z.up.slope(-1), s), "tail", x))
        above = state.above(z)
        if above is not None:
            touched.append(above.lower)
        return touched

    def _r_allowance(self, state, h, t):
        """Within what r- counts as 0 for this tail's regime (0 in exact mode). A regime-A tail keeps
        its jump while r- is above r's own rounding (``RunState.r_rounding``), as its certificate
        does (``r_zero`` turns it to B now only within that rounding): the height scale's floor of
        ``r_slack`` would drop a genuine jump on a small zone low on a tall pile. A regime-B tail
        turns to A only past ``r_slack``."""
        return state.r_rounding(h, t) if self.regime is Regime.A else state.r_slack(h, t)

    def _meet_step(self, state, t, x):
        """A step of h, higher on its downhill side, reaches the tail from below (docs/model.md §3.3).

        Above the tail nothing rolls, so the step stops there: the ground laid so far ends at x at
        the zone's height above the step, and the tail lays the ground that follows from the
        height below it, leaving a cliff at x. The tail's jump r- loses the step's jump of r, as
        ``settle`` reads it on the segment below the step; a regime-B tail (r- = 0) cannot lose it.
        """
        m = state.model
        z = self.zone
        _, h, _, _, r_minus = z.edge_state(m, -1, t)
        jump = laws.rolling_jump_across_step(m, h - z.h_at(m, x, t, -2))      # r above less r below
        if r_minus - jump < -state.r_slack(h, t):
            raise UnsupportedRegimeError(
                law="tail (docs/model.md §3.3)",
                detail=f"a step of h reaches the tail with a jump of r of {jump} across it, more than "
                       f"the tail's r- = {r_minus}: r would be negative below the step")
        state.commit_trail(self, x, h, t)
        self.trail = None

    def _on_lower_edge(self, state, x, t) -> bool:
        """True when the tail at x stands on its zone's lower edge (the zone has no width left)."""
        return state.policy.same(x, self.zone.lower.x(t), "x")

    def law_trail_slope(self, state, t):
        """The slope of the ground it lays, by its law (docs/model.md §3.3); settled onto its
        zone's lower edge (``rests_on_other_edge``), the zone's surface as it stands."""
        if self.rests_on_other_edge(state, t):
            return self.zone.up.slope(-1)
        return laws.frozen_slope(state.model, self.zone.up.slope(-1), self.speed)

    def law_speed(self, state, t):
        """The speed the laws give this tail now, from its regime and its zone's slopes;
        settled onto its zone's lower edge (``rests_on_other_edge``), that edge's speed."""
        if self.rests_on_other_edge(state, t):
            return self.zone.lower.speed
        return self.regime_speed(state)

    def regime_speed(self, state):
        z = self.zone
        return laws.tail_speed(state.model, self.regime, z.up.offset(-1), z.down.offset(-1))

    def certificate(self, state, t):
        """The tail's next event: an arrival from either family, or the end of its jump."""
        m = state.model
        pol = state.policy
        z = self.zone
        best = None
        if z.up.breaks:
            when = _meet(self, t, z.up.highest, z.up, pol)
            if when is not None:
                best = (when, K.UPHILL_AT_TAIL)
        self.doubt = 0
        if self.regime is Regime.B and z.down.breaks:
            when = _meet(self, t, z.down.highest, z.down, pol)
            if when is not None:
                best = _earlier(best, (when, K.DOWNHILL_AT_TAIL), pol)
                if best[1] is K.DOWNHILL_AT_TAIL:
                    # a regime-B tail runs a little ahead of the downhill grains (-v): the time a
                    # downhill break meets it is known only to the rounding of their gap over the
                    # difference of their speeds
                    self.doubt = pol.meeting_doubt(self.x(t), self.speed - z.down.speed, when)
        if self.regime is Regime.A:
            _, h, D, _, r_minus = z.edge_state(m, -1, t)
            rate = laws.tail_regime_A_rate(m, D)
            when, doubt = state.r_zero(h, t, r_minus, rate)
            if when is not None:
                best = _earlier(best, (when, K.TAIL_A_TO_B), pol)
                if best[1] is K.TAIL_A_TO_B:
                    self.doubt = doubt
        return best

    def fire(self, state, kind, t):
        """Handle the tail's event of ``kind`` (docs/model.md §3.3)."""
        z = self.zone
        x = self.x(t)
        if kind is K.UPHILL_AT_TAIL:
            if _carries_step(state, z.up, -1):
                self._meet_step(state, t, x)
            z.up.absorb_upper(t, x)
        elif kind is K.DOWNHILL_AT_TAIL:
            z.down.absorb_upper(t, x)
        else:
            self.regime = Regime.B
        return Fired(kind, x, None, self.settle(state, t) + [z.lower])

    def can_fire(self, state, kind) -> bool:
        z = self.zone
        if kind is K.UPHILL_AT_TAIL:
            return bool(z.up.breaks)
        if kind is K.DOWNHILL_AT_TAIL:
            return self.regime is Regime.B and bool(z.down.breaks)
        return kind is K.TAIL_A_TO_B and self.regime is Regime.A

    def check_edge(self, state, t, r, h, tol) -> None:
        if self.regime is Regime.B:
            assert abs(r) <= tol, f"r = {r} at a regime-B tail"
        else:
            assert r >= -tol, f"regime-A tail with r- = {r}"


class _FarBoundary(Boundary):
    """A far boundary at x = ``at`` (docs/model.md §3.5): one object for the run, the lower edge of the
    lowest zone whenever a zone reaches it."""

    __slots__ = ("at", "height")
    arrival_kind = None
    downhill_kind = None

    def __init__(self, at, height, zero):
        super().__init__(at, zero, zero)
        self.at, self.height = at, height

    def receive(self, state, z, t, gone=()):
        """A front reached this boundary: the zone ends here now."""
        self.x0, self.t0, self.speed = self.at, t, state.model.zero
        self.path = [(t, self.at)] if state.paths.track else None
        z.set_lower(self)
        emitted, touched, more_gone = self.settle(state, t)
        return Fired(self.arrival_kind, self.at, emitted, touched, gone=tuple(gone) + more_gone)

    def _emit(self, state, t, deficit, h):
        """Emit into the zone the uphill segment through height h with this deficit; returns
        ``(emitted, touched)`` as ``_emit_uphill``.
        """
        emitted, more = _emit_uphill(state, self.zone, t, self.at, h, deficit, False)
        return emitted, [self, self.zone] + more

    def certificate(self, state, t):
        """The next downhill break to reach this boundary."""
        z = self.zone
        return None if z is None else _arrival(self, state, t, z.down, z.down.lowest, self.downhill_kind)

    def can_fire(self, state, kind) -> bool:
        return kind is self.downhill_kind and self.zone is not None and bool(self.zone.down.breaks)

    def cell_period(self, model):
        """The period of the exact solution once one zone spans the cell (None: not a cell)."""
        return None

    def outflow(self, state, t):
        """Mass that has left over this boundary by t."""
        return state.model.zero

    def outflow_rate(self, state, t):
        """The flux over this boundary now."""
        return state.model.zero

    def bank(self, state, t) -> None:
        """Bank what passed this boundary up to t (nothing passes by default)."""

    def detach_from_zone(self, state, t) -> None:
        state.paths.close(self, t)
        self.zone = None

    def fire(self, state, kind, t):
        """A downhill break reached this boundary: absorb it and emit afresh."""
        z = self.zone
        self.bank(state, t)
        z.down.absorb_lower(t, self.at)
        emitted, touched, gone = self.settle(state, t)
        return Fired(kind, self.at, emitted, touched + [z.upper], gone=gone)


class OpenEdgeBoundary(_FarBoundary):
    """The open edge of a table: grains fall off, the static height stays fixed (docs/model.md §3.5).

    It banks the mass spilled: ``done`` up to ``since``, and r at the edge at ``since``.
    """

    __slots__ = ("done", "since", "r_since", "steady")
    path_kind = "edge"
    has_steady_state = True
    arrival_kind = K.FRONT_AT_EDGE
    downhill_kind = K.DOWNHILL_AT_EDGE

    def __init__(self, at, height, zero):
        super().__init__(at, height, zero)
        self.done, self.since, self.r_since, self.steady = zero, None, zero, False

    def edge_r(self, state, t):
        """r at the edge now, on the zone's side."""
        m = state.model
        return laws.rolling_thickness(m, self.zone.R_at(m, self.at, t, 0), self.height)

    def settle(self, state, t):
        """Emit the uphill slope theta_f (the height stays fixed) and start banking the spill."""
        self.since, self.r_since = t, self.edge_r(state, t)
        emitted, touched = self._emit(state, t, laws.open_edge_emitted_deficit(state.model), self.height)
        return emitted, touched, ()

    def _since(self, state, t):
        """What spilled since the last edge event: v times the integral of r(-L), linear in t."""
        if self.since is None:
            return state.model.zero
        return laws.edge_flux(state.model, (self.r_since + self.edge_r(state, t)) * (t - self.since) / 2)

    def bank(self, state, t) -> None:
        """Bank the mass spilled up to t (before the edge's downhill segment changes)."""
        self.done += self._since(state, t)
        self.since = None

    def before_freezing(self, state, t) -> None:
        self.bank(state, t)

    def outflow(self, state, t):
        return self.done + self._since(state, t)

    def outflow_rate(self, state, t):
        if self.since is None:
            return state.model.zero
        return laws.edge_flux(state.model, self.edge_r(state, t))

    def steady_certificate(self, state, t):
        """The steady state, once the zone spans the table with the steady slopes and no breaks (docs/model.md §3.5)."""
        z = self.zone
        times = state.inflow.breakpoints
        if (self.steady or z.up.breaks or z.down.breaks or not state.is_wall(z.upper)
                or (times and times[-1] > t)):
            return None
        if laws.open_edge_is_steady(state.model, z.up.offset(0), z.down.offset(0), state.inflow.slope(t)):
            return (t, K.STEADY_STATE)
        return None

    def fire(self, state, kind, t):
        if kind is K.STEADY_STATE:
            self.steady = True
            return Fired(K.STEADY_STATE, self.at, None, [self.zone])
        return super().fire(state, kind, t)

    def check_edge(self, state, t, r, h, tol) -> None:
        assert r >= -tol and abs(h - self.height) <= tol, f"open edge with r = {r}, h = {h}"


class ClosedWallBoundary(_FarBoundary):
    """The closed wall of a cell: no flux passes, r = 0 there (docs/model.md §3.5)."""

    __slots__ = ()
    path_kind = "closed"
    arrival_kind = K.FRONT_AT_CLOSED_WALL
    downhill_kind = K.DOWNHILL_AT_CLOSED_WALL
    #: the law it follows, as an ``UnsupportedRegimeError`` names it
    law = "closed wall (docs/model.md §3.5)"
    only_reflects = True

    @staticmethod
    def reflects(model, E):
        """True when the wall reflects a downhill segment of excess E (``R_x - k theta_f``) that
        reaches it, keeping r = 0 there; otherwise the zone detaches from it (docs/model.md §3.5)."""
        return laws.closed_wall_holds(model, E)

    def settle(self, state, t):
        """Emit what keeps r = 0 at the wall; or, when that law fails, let the zone detach from the
        wall as a retreating front (docs/model.md §3.5, §3.2). Returns ``(emitted, touched, gone)``."""
        m = state.model
        z = self.zone
        R, R_x, E = z.R_at(m, self.at, t, 0), z.down.slope(0), z.down.offset(0)
        if not self.reflects(m, E):
            _, h, _, _, r = z.edge_state(m, 0, t)
            state.paths.close(self, t)
            self.zone = None
            if state.policy.positive(r, "r", h):
                # a jump arrives: the step it reflects leaves the wall with the zone's edge, which
                # lays the ground R/k as it climbs (docs/model.md §3.2)
                step = ClimbingStep(self.at, t, laws.uphill_speed(m), state.paths.track)
                step.trail = (self.at, laws.closed_wall_height(m, R), laws.climbing_step_trail_slope(m, E))
                z.set_lower(step)
                return None, [step, z], (self,)
            front = Front(Regime.B, self.at, t, m.zero, state.paths.track)
            z.set_lower(front)
            emitted, touched = front.settle(state, t)
            return emitted, touched, (self,)
        emitted, touched = self._emit(state, t, laws.closed_wall_emitted_deficit(m, E),
                                      laws.closed_wall_height(m, R))
        return emitted, touched, ()

    def cell_period(self, model):
        return laws.cell_period(model, -self.at)

    def check_edge(self, state, t, r, h, tol) -> None:
        assert abs(r) <= tol, f"r = {r} at the closed wall"


class CliffFoot(ClosedWallBoundary):
    """The foot of a cliff of static ground that a zone's front has reached (docs/model.md §3.2).

    No grains pass the face, so the foot holds r = 0 as a closed wall does (§3.5): it reflects
    what arrives and the deposit rises there, until it reaches the cliff's top ``height``; a front
    then goes on over the ground beyond. One object for each time a zone reaches a cliff.
    """

    __slots__ = ()
    path_kind = "cliff"
    arrival_kind = K.FRONT_AT_CLIFF
    downhill_kind = K.DOWNHILL_AT_CLIFF
    law = "foot of a cliff (docs/model.md §3.2, §3.5)"
    only_reflects = False              # its deposit also rises to the top (``cliff_filled``)

    def settle(self, state, t):
        """As a closed wall; but once the grains stopped here stand as high as the top (a jump of r
        arrived, or the deposit has risen to it), a front goes on over the ground beyond."""
        z = self.zone
        if not _overtops(state, z, self.at, t, self.height):
            return super().settle(state, t)
        self.zone = None
        return land_on_ground(state, z, self.at, t, self.height, self)

    def certificate(self, state, t):
        """The next downhill break to arrive, or the deposit reaching the top, whichever is first."""
        z = self.zone
        if z is None:
            return None
        if _overtops(state, z, self.at, t, self.height):
            # full now: re-certified at the instant it filled (by another event of that instant),
            # it fills now; settling lets a front go on over the top
            return (t, K.CLIFF_FILLED)
        m = state.model
        best = super().certificate(state, t)
        gap = self.height - laws.closed_wall_height(m, z.R_at(m, self.at, t, 0))
        if gap > 0:
            when = decay_time(t, gap, -laws.height_rate(m, z.up.offset(0)))
            if when is not None:
                best = _earlier(best, (when, K.CLIFF_FILLED), state.policy)
        return best

    def fire(self, state, kind, t):
        if kind is K.CLIFF_FILLED:
            z = self.zone
            emitted, touched, gone = self.settle(state, t)
            return Fired(kind, self.at, emitted, touched + [z.upper], gone=gone)
        return super().fire(state, kind, t)

    def can_fire(self, state, kind) -> bool:
        return (kind is K.CLIFF_FILLED and self.zone is not None) or super().can_fire(state, kind)

    def cell_period(self, model):
        return None

    def check_edge(self, state, t, r, h, tol) -> None:
        assert abs(r) <= tol and h <= self.height + tol, (
            f"r = {r}, h = {h} at the foot of a cliff of top {self.height}")


class ClimbingStep(Boundary):
    """The lower edge of a zone that carries a step of h up the pile (docs/model.md §3.2).

    Below it the ground is static and stands higher than the zone's surface by H = r-/k: R is the
    same on both sides, so the ground there is R/k, and the edge rides the uphill family at v_u
    with the step, laying ground of slope ``laws.climbing_step_trail_slope``. It holds while the
    arriving R_x <= k theta_f (that ground is then no steeper than theta_f) and r- > 0; then a front
    takes over: a retreating one when the step is spent, one that goes on downhill when R_x rises
    above k theta_f or a jump of r arrives.
    """

    __slots__ = ()
    path_kind = "step"
    lays_ground_to_the_wall = True

    def _r_minus(self, state, t):
        """r just above the edge, on the zone's side."""
        m = state.model
        z = self.zone
        x = self.x(t)
        return laws.rolling_thickness(m, z.R_at(m, x, t, 0), z.h_at(m, x, t, 0))

    def settle(self, state, t):
        """Go on laying ground R/k; or hand over to the front the laws give. Returns
        ``(emitted, touched, gone)``."""
        m = state.model
        pol = state.policy
        z = self.zone
        x = state.snap(self.x(t))
        top = self.trail_height(x)
        state.commit_trail(self, x, top, t)
        self.trail = None
        E = z.down.offset(0)
        h_full = laws.closed_wall_height(m, z.R_at(m, x, t, 0))
        r_minus = self._r_minus(state, t)
        if pol.negative(r_minus, "r", top):
            raise UnsupportedRegimeError(
                law="front (docs/model.md §3.2)",
                detail=f"r = {r_minus} < 0 arrives at a zone's edge that carries a step of h")
        if not pol.positive(r_minus, "r", top):                # the step is spent: r is continuous
            front = Front(Regime.B, x, t, m.zero, state.paths.track)
            z.set_lower(front)
            state.paths.close(self, t)
            emitted, touched = front.settle(state, t)
            return emitted, touched, (self,)
        if h_full - top > state.r_slack(top, t) or laws.front_advances(m, E):
            return land_on_ground(state, z, x, t, top, self)            # the grains go on over the ground
        self.anchor(x, t, laws.uphill_speed(m))
        self.trail = (x, h_full, laws.climbing_step_trail_slope(m, E))
        return None, [self, z], ()

    def law_speed(self, state, t):
        return laws.uphill_speed(state.model)

    def law_trail_slope(self, state, t):
        """The slope of the ground it lays, by its law."""
        return laws.climbing_step_trail_slope(state.model, self.zone.down.offset(0))

    def certificate(self, state, t):
        """The next downhill break to arrive, or the step spent (r- falling to 0 at (v + v_u) E)."""
        z = self.zone
        m = state.model
        best = _arrival(self, state, t, z.down, z.down.lowest, K.DOWNHILL_AT_STEP)
        when = decay_time(t, self._r_minus(state, t), laws.rolling_rate_on_uphill(m, z.down.offset(0)))
        if when is not None:
            best = _earlier(best, (when, K.STEP_SPENT), state.policy)
        return best

    def fire(self, state, kind, t):
        """Absorb the downhill break that arrived, if any, and settle (docs/model.md §3.2)."""
        z = self.zone
        x = self.x(t)
        if kind is K.DOWNHILL_AT_STEP:
            z.down.absorb_lower(t, x)
        emitted, touched, gone = self.settle(state, t)
        return Fired(kind, x, emitted, touched + [z.upper], gone=gone)

    def can_fire(self, state, kind) -> bool:
        if kind is K.DOWNHILL_AT_STEP:
            return bool(self.zone.down.breaks)
        return kind is K.STEP_SPENT

    def before_freezing(self, state, t) -> None:
        """Lay the ground below the step up to where the zone vanishes (in float mode, put exactly
        on the wall or a break within rounding, as the zone's freezing place is)."""
        x = state.snap(self.x(t))
        state.commit_trail(self, x, self.trail_height(x), t)
        self.trail = None

    def check_edge(self, state, t, r, h, tol) -> None:
        assert r >= -tol and h <= self.trail_height(self.x(t)) + tol, (
            f"r- = {r}, h = {h} at an edge carrying a step below ground {self.trail_height(self.x(t))}")


def _ramps_up(f, b):
    """True when the inflow schedule f ramps up from 0 at its breakpoint b."""
    return f.right(b) == 0 and f.slope(b) > 0


class InflowSchedule:
    """The pouring schedule r0(t): it owns the events at its breakpoints (docs/model.md §3.1, §3.3)."""

    __slots__ = ("version", "doubt", "done", "at", "due")

    precedes = None                          # see ``Boundary.precedes``

    def __init__(self, done):
        self.version = 0
        self.doubt = 0
        self.done = done
        self.at = None                       # the breakpoint of the current certificate
        self.due = None                      # the time of its queued certificate (the queue keeps it)

    def dependents(self, state):
        """The zones whose certificates look no further than this owner's next event: the zone at
        the wall, into which its breakpoints emit."""
        z = state.wall_zone
        return (z,) if z is not None else ()

    def where(self, t):
        """The place of the schedule's events: the wall, x = 0 (in the number type of t)."""
        return 0 * t

    def certificate(self, state, t):
        """The first breakpoint after ``done`` (the last one handled) at which something happens.

        With nothing rolling at the wall, a breakpoint where r0 stays 0 and does not ramp up
        changes nothing, and is passed over.
        """
        f = state.inflow
        times = f.breakpoints
        quiet = state.wall_zone is None
        self.at = None
        for i in range(bisect_right(times, self.done), len(times)):
            b = times[i]
            if not (quiet and f.right(b) == 0 and not f.slope(b) > 0):
                self.at = b
                return (b, K.INFLOW_CHANGE)
        return None

    def can_fire(self, state, kind) -> bool:
        """True for ``INFLOW_CHANGE``, the one kind the schedule fires."""
        return kind is K.INFLOW_CHANGE

    def fire(self, state, kind, t):
        """r0 jumps or changes slope at t: the wall emits, the pouring stops, or a zone is born.

        r0 is read at the breakpoint itself: in float mode a tie taken by rank may fire it a
        rounding later, when r0 has already left 0 by a rounding."""
        b = self.at if self.at is not None and state.policy.same(self.at, t, "t") else t
        self.done = t
        f = state.inflow
        before, after = f.left(b), f.right(b)
        z = state.wall_zone
        touched = [self]
        emitted = None
        ramps_up = _ramps_up(f, b)
        if z is not None:
            if after > 0:
                emitted, more = state.wall.emit(state, t, jump=before != after)
                return Fired(K.INFLOW_CHANGE, state.model.zero, emitted, touched + more + [z])
            stopped = self._stop(state, z, t, jump=before > 0, touched=touched)
            if not ramps_up:
                return stopped
            # r0 reaches 0 (by a jump or a ramp) and ramps up at once: the grains that leave the
            # wall at this instant carry r = 0, so the zone ends there with a tail, and a new zone
            # is born by the ramp (docs/model.md §3.3)
            emitted, more = self.birth(state, t, b)
            return Fired(K.POURING_STOPPED, state.model.zero, emitted, stopped.touched + more)
        if (after > 0 and before == 0) or ramps_up:
            emitted, more = self.birth(state, t, b)
            return Fired(K.POURING_STARTED, state.model.zero, emitted, touched + more)
        return Fired(None, touched=touched)

    def _stop(self, state, z, t, jump, touched):
        """The pouring stops: the zone at the wall gets a tail at x = 0 (docs/model.md §3.3)."""
        zero = state.model.zero
        wall = state.wall
        tail = Tail(Regime.A if jump else Regime.B, zero, t, zero, state.paths.track)
        z.set_upper(tail)
        wall.zone = None
        return Fired(K.POURING_STOPPED, zero, None, touched + tail.settle(state, t), gone=(wall,))

    def ramp_birth_at(self, state, t):
        """The breakpoint of r0 at t (within rounding) where r0 ramps up from 0, if the schedule has
        just handled it; else None. A zone at the wall is born by that ramp at that instant."""
        f = state.inflow
        times = f.breakpoints
        i = bisect_right(times, self.done)
        for b in (times[i - 1] if i > 0 else None, times[i] if i < len(times) else None):
            if b is not None and state.policy.same(b, t, "t") and _ramps_up(f, b):
                return b
        return None

    def birth(self, state, t, at=None, zone=None):
        """A zone is born at the wall, and the wall emits for the first time (docs/model.md §3.1, §3.2, §3.3).

        A jump of r0 gives a regime-A front at -v. An inflow that ramps up from 0 gives a regime-B
        front at the speed of the self-similar birth (``laws.ramp_birth_front_speed``). Returns
        ``(emitted, touched)``. The inflow is read at ``at`` (its breakpoint; t by default).

        ``zone``: a zone born at this same instant by a ramp, which has no width yet, and whose
        ground has changed under it since (the ground a tail below lays, once a break reaching that
        tail at this instant is absorbed): it is born again, on the ground it now stands on. Its
        front and its families start over; nothing it held has any extent.
        """
        m = state.model
        x = m.zero
        f = state.inflow
        at = t if at is None else at
        if zone is None:
            below = state.zones[-1] if state.zones else None
        else:
            below = state.below(zone)
        g_val, g_slope, _, _ = state.static_ahead(below, x, t)
        if f.right(at) > 0:
            regime, s = Regime.A, laws.front_regime_A_speed(m)
        else:
            # over metastable ground the front of a ramp is in regime A from its birth (docs/model.md §3.7)
            regime = laws.front_regime_on_ground(m, Regime.B, g_slope)
            s = (laws.front_regime_A_speed(m) if regime is Regime.A
                 else laws.ramp_birth_front_speed(m, f.slope(at), g_slope))
        if zone is None:
            front = Front(regime, x, t, s, state.paths.track)
            up, down = state.new_families()
        else:
            front, up, down = zone.lower, zone.up, zone.down
            front.regime = regime
            front.anchor(x, t, s)
            front.trail = None
            up.empty(t)
            down.empty(t)
        front.ahead = g_slope
        D = laws.front_emitted_deficit(m, s, g_slope)
        sigma = laws.slope_from_deficit(m, D)
        up.start(sigma, up.q_of(x, t), laws.uphill_invariant(m, g_val, t), D)
        E = laws.wall_emitted_excess(m, D, f.slope(at))
        R_x = laws.slope_from_excess(m, E)
        down.start(R_x, down.q_of(x, t), laws.wall_invariant(m, state.inflow.right(t), g_val, t), E)
        # the front moves at the speed its law gives from the state just built, as a checkpoint
        # recomputes it (in float, the ramp's root less the rounding of its round trip through E)
        front.anchor(x, t, laws.front_speed(m, regime, D, E, g_slope))
        z = zone
        if z is None:
            z = state.new_zone(up, down, front, state.wall)
            state.append_zone(z)
        return sigma, [front, state.wall, z]
