"""The state of a run that the owners share: the zones in order, the ground, the inflow, the far
boundary and the recorded paths, with the neighbour queries the owners need.

``RunState`` holds no law. The owners (``boundaries.py``, ``zone.py``) read and change it through
the methods below; ``Simulation`` (``engine.py``) holds one and drives the queue.

>>> from fractions import Fraction
>>> import thickflow_events as tfe
>>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), inflow=[(0, 1), (5, 1), (5, 0)])
>>> state = sim.state
>>> state.wall_zone is state.zones[0], state.is_wall(state.zones[0].upper)
(True, True)
>>> _ = sim.run_until(6); state.wall_zone is None, type(state.zones[0].upper).__name__
(True, 'Tail')
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from . import laws
from .boundaries import InflowSchedule, InflowWall
from .family import BoundaryPath, Family
from .kinematics import decay_time
from .zone import Zone

if TYPE_CHECKING:
    from .model import ThickFlow
    from .piecewise import PiecewiseLinear
    from .static import StaticProfile

__all__ = ["RunState", "PathRecorder"]


class PathRecorder:
    """The finished paths of breaks and boundaries, kept when the run keeps its history."""

    __slots__ = ("track", "ended_breaks", "ended_boundaries")

    def __init__(self, track: bool):
        self.track = bool(track)
        self.ended_breaks = [] if track else None
        self.ended_boundaries = []

    def close(self, b, t) -> None:
        """The boundary ``b`` ends at t: keep its path."""
        if b.path is not None:
            pts = list(b.path)
            if pts[-1][0] != t:
                pts.append((t, b.x(t)))
            self.ended_boundaries.append(BoundaryPath(b.path_kind, tuple(pts)))


class RunState:
    """What the owners of a run share.

    ``zones`` runs from the lowest zone up; ``wall`` is the inflow wall (the upper edge of the top
    zone while it pours), ``far`` the far boundary (None on an endless floor), ``schedule`` the
    owner of the inflow's breakpoints, ``ground`` the static profile, ``inflow`` r0(t) and
    ``initial`` the pile at t = 0; ``start_low`` the lowest place grains rolled at t = 0 (the
    lower edge of an initial rolling layer, docs/model.md §3.7; 0 otherwise).
    """

    __slots__ = ("model", "policy", "inflow", "initial", "ground", "zones", "wall", "far", "schedule",
                 "paths", "start_low")

    model: ThickFlow
    policy: Any
    inflow: PiecewiseLinear
    initial: PiecewiseLinear
    ground: StaticProfile
    zones: list[Zone]
    wall: InflowWall
    far: Any
    schedule: InflowSchedule
    paths: PathRecorder

    def __init__(self, model, policy, *, inflow, initial, ground, far, track):
        self.model = model
        self.policy = policy
        self.inflow = inflow
        self.initial = initial
        self.ground = ground
        self.far = far
        self.zones = []
        zero = model.zero
        self.wall = InflowWall(zero, zero, zero, track)
        self.schedule = InflowSchedule(zero)
        self.paths = PathRecorder(track)
        self.start_low = zero

    # --- zones ---------------------------------------------------------------------------------

    def new_families(self):
        """An empty uphill family and an empty downhill family (docs/model.md §2)."""
        m, ended = self.model, self.paths.ended_breaks
        return (Family("uphill", laws.uphill_speed(m), ended),
                Family("downhill", laws.downhill_speed(m), ended))

    def new_zone(self, up, down, lower, upper) -> Zone:
        """A zone with these families and edges (not yet in the list)."""
        return Zone(up, down, lower, upper)

    def append_zone(self, z) -> None:
        """Put ``z`` on top of the zones."""
        self.zones.append(z)

    def insert_zone_above(self, z, new) -> None:
        """Put ``new`` just above ``z``."""
        self.zones.insert(self.index(z) + 1, new)

    def remove_zone(self, z) -> None:
        """Take ``z`` out of the zones."""
        del self.zones[self.index(z)]

    def index(self, z) -> int:
        """Position of ``z`` from the lowest zone up. Runtime complexity: O(number of zones)."""
        for i, other in enumerate(self.zones):
            if other is z:
                return i
        raise AssertionError("zone not found")

    def below(self, z):
        """The zone just below ``z``, or None."""
        i = self.index(z)
        return self.zones[i - 1] if i > 0 else None

    def above(self, z):
        """The zone just above ``z``, or None."""
        i = self.index(z)
        return self.zones[i + 1] if i + 1 < len(self.zones) else None

    @property
    def wall_zone(self):
        """The zone bounded by the inflow wall, or None when nothing rolls there."""
        zones = self.zones
        return zones[-1] if zones and zones[-1].upper is self.wall else None

    def is_wall(self, edge) -> bool:
        """True when ``edge`` is the inflow wall."""
        return edge is self.wall

    # --- the ground ----------------------------------------------------------------------------

    def static_ahead(self, below, x, t):
        """Static height, slope and next break ahead of a front at x at time t, whose zone has
        ``below`` under it, and the rounding of that slope (``policy.slope_rounding``: 0 for a
        slope a law gave). Above theta_f the slope is read to the rounding of heights that zones
        computed by time t (``laws.static_slope``, ``laws.height_magnitude``).

        A tail below lays ground that is not yet written to the profile: its trail counts first.
        """
        tail = below.upper if below is not None else None
        if tail is not None and tail.trail is not None and x <= tail.trail[0]:
            return tail.trail_height(x), laws.static_slope(self.model, tail.trail[2]), None, 0
        g = self.ground
        nxt = g.break_below(x)
        if nxt is not None and self.far is not None and nxt <= self.far.at:
            nxt = None
        if tail is not None and tail.trail is not None and nxt is not None and nxt < tail.trail[0]:
            nxt = tail.trail[0]
        h = g.value_left(x)
        slope, width = g.piece_left(x)
        m, pol = self.model, self.policy
        rounding = pol.slope_rounding(h, width)
        above = rounding if pol.exact else pol.slope_rounding(laws.height_magnitude(m, h, t), width)
        return h, laws.static_slope(m, slope, rounding, above), nxt, rounding

    def clip_trail(self, tail, low) -> None:
        """The front above rolled down to ``low`` over the tail's pending trail: the trail starts there now."""
        if tail.trail is not None and low < tail.trail[0]:
            tail.trail = (low, tail.trail_height(low), tail.trail[2])

    def commit_trail(self, b, x, h, t) -> None:
        """Write the static surface a boundary laid since its anchor into the ground.

        A tail's trail is written only up to the front of the zone above it: that front has
        rolled over the rest of it since.

        Float mode writes no piece narrower than the rounding of lengths (a sliver a front would
        meet again and again). Such a piece is not dropped: the ground under it may lie a cliff
        lower than the trail, and leaving it there would dig a pit the laws never lay. Its start
        ``(x, h)`` is returned instead, for the boundary's next trail to start from, so that the
        piece is written with the next one (a zone that freezes has no next trail, and writes it
        as it is); None otherwise.
        """
        if b.trail is None:
            return None
        tx, th, _ = b.trail
        if x < tx:
            above = self.above(b.zone)
            if above is not None:
                top = above.lower.x(t)
                if top < tx:
                    tx, th = top, b.trail_height(top)
            if x < tx:
                if self.policy.same(x, tx, "x"):
                    return tx, th
                self.ground.assign(x, tx, h, th)
        elif x > tx:
            self.ground.assign(tx, x, th, h)
        return None

    def lay_sliver(self, x, h, end) -> None:
        """Float mode: write a sliver of trail from ``(x, h)`` to ``end = (x_end, h_end)``, narrower
        than the rounding of lengths, that ``commit_trail`` left pending, when no next trail will
        start from it (its zone froze). It is written only where the ground under it lies beyond
        the rounding of heights from it: left there, that ground (the foot of a cliff, say) would
        be a pit the laws never lay. Ground within rounding of it is the sliver already, and
        gains no break."""
        pol = self.policy
        g = self.ground
        xe, he = end
        if not (pol.same(g.value_right(x), h, "r") and pol.same(g.value_left(xe), he, "r")):
            g.assign(x, xe, h, he)

    def snap(self, x, marks=None, within=None):
        """Float mode: a place within rounding of one of ``marks`` is put exactly on the nearest,
        so that no sliver of zero width is ever laid; by default the marks are the wall, the far
        boundary and the static breaks around x. The rounding is ``within`` when given (that of a
        moving point's place, ``policy.place_rounding``), else that of lengths. Exact mode: x
        itself."""
        pol = self.policy
        if pol.exact:
            return x
        if marks is None:
            marks = [self.model.zero] + self.ground.breaks_around(x) + (
                [self.far.at] if self.far is not None else [])
        best, gap = x, None
        for mark in marks:
            d = abs(mark - x)
            if (pol.same(mark, x, "x") if within is None else d <= within) and (gap is None or d < gap):
                best, gap = mark, d                 # the nearest mark within rounding
        return best

    def r_zero(self, h, t, r, rate):
        """``(when, doubt)``: when r (near height h, at time t) falling at ``rate`` reaches 0, and the
        rounding of that time; ``(None, 0)`` when it does not fall. In float mode r within its
        rounding of 0 has reached it: ``when`` is t itself, so that a regime does not change a
        rounding later than the event that brought r to 0, leaving a sliver behind."""
        when = decay_time(t, r, rate)
        if when is None:
            return None, 0
        doubt = self.policy.doubt(laws.rolling_magnitude(self.model, h, t), rate, when)
        return (t if t < when <= t + doubt else when), doubt

    def r_rounding(self, h, t):
        """The rounding of r = u - c t - k h itself at height h and time t (``policy.r_rounding``; 0
        in exact mode): the allowance within which ``r_zero`` takes r for 0 now."""
        return self.policy.r_rounding(laws.rolling_magnitude(self.model, h, t))

    def r_slack(self, h, t):
        """The rounding allowance of r = u - c t - k h at height h and time t (0 in exact mode)."""
        pol = self.policy
        if pol.exact:
            return self.model.zero
        return pol.slack("r", laws.rolling_magnitude(self.model, h, t))
