"""The invariants of a run, asserted after any event: ``check_invariants(sim)``.

They are those of docs/model.md §5 and the engine's own bookkeeping. Each has a name, which the
``InvariantError`` it raises carries (``err.invariant``) together with the time and the place:

- ``"mass balance"``: mass + outflow = initial mass + inflow mass (exact in exact mode);
- ``"r >= 0"``: the rolling layer is nowhere negative;
- ``"h >= initial pile"``: the static height never falls below the pile at t = 0 (unless the pile
  has metastable slopes, which rolling grains erode, docs/model.md §3.7);
- ``"h continuous"``: h jumps only at the pile's own cliffs (and at the steps a closed wall or
  the foot of a cliff reflects);
- ``"static ground"``: where nothing rolled since the previous check, h is unchanged; left of
  every place a zone ever reached, h is the initial pile (see ``check_invariants`` for when this
  can be decided);
- ``"slopes"``: no slope of h above theta_max (theta_f by default; the slopes in between are
  metastable, docs/model.md §3.7);
- ``"zones"``: zones ordered, not inverted, inside the domain [far boundary, 0]; each zone's
  certificate computed up to the next event of its watchers as they stand now (``Zone.horizon``);
- ``"characteristics"``: in each family, segments and breaks in step and ordered, every break
  inside its zone, each segment's offset that of its slope, the family moving at its law's speed,
  and the uphill invariant continuous across its breaks (but for the steps a closed wall or the
  foot of a cliff reflects);
- ``"edge laws"``: each front, tail, wall and far boundary obeys its law on the zone's side (the
  value of r there, and the speed its law gives);
- ``"event times"``: no live event in the past, the kept history in time order, and time never
  going back between two checks of the same run.

In float mode each comparison allows the number policy's rounding, scaled by
``policy.CHECK_ALLOWANCE`` for the rounding that accumulates over a run.

>>> from fractions import Fraction
>>> import thickflow_events as tfe
>>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
>>> _ = sim.run_events(3); check_invariants(sim)           # passes silently
>>> up = sim.state.zones[0].up
>>> slope, b, deficit = up.segments[0]
>>> up.segments[0] = (slope, b + 1, deficit)               # break h at the front
>>> check_invariants(sim)
Traceback (most recent call last):
...
thickflow_events.errors.InvariantError: characteristics broken at t = 143/5, x = -26/5: zone 0, uphill family: the uphill invariant jumps by -1 across a break (h would step there)
"""

from __future__ import annotations

import weakref
from typing import TYPE_CHECKING

from . import laws
from .errors import InvariantError
from .policy import CHECK_ALLOWANCE as ALLOWANCE

if TYPE_CHECKING:
    from .engine import Simulation

__all__ = ["check_invariants", "check_state", "InvariantError", "INVARIANTS"]

#: The names of the invariants, as ``InvariantError.invariant`` gives them.
INVARIANTS = ("mass balance", "r >= 0", "h >= initial pile", "h continuous", "static ground", "slopes",
              "zones", "characteristics", "edge laws", "event times")

#: What the previous check of each run saw (for the invariants that compare two checks).
_SEEN: weakref.WeakKeyDictionary[Simulation, _Seen] = weakref.WeakKeyDictionary()


class _Seen:
    """What one check of a run saw: its time and event count, h, the zones' edges and the
    boundaries' motions.
    """
    __slots__ = ("time", "count", "h", "edges", "moving")

    def __init__(self, time, count, h, edges, moving):
        self.time, self.count, self.h, self.edges, self.moving = time, count, h, edges, moving


def _fail(invariant, detail, t, x=None):
    """Raise ``InvariantError`` for ``invariant`` at time t (and place x)."""
    raise InvariantError(invariant, detail, time=t, x=x)


def _where_min(f):
    """The x where the PiecewiseLinear f takes its least value (None when it is constant)."""
    best, at = None, None
    for x, a, b in f.points:
        for y in (a, b):
            if best is None or y < best:
                best, at = y, x
    return at


def check_invariants(sim: Simulation) -> None:
    """Check every invariant of ``sim`` now; raise ``InvariantError`` naming the first that fails.

    Callable after any event, or at any time between events; it changes nothing in the run's
    events (on the fast path of the paper's configuration, reading the queue hands the run back to
    the general path, which gives exactly the same events). The
    checks that compare with the previous check of the same run (``"event times"`` and
    ``"static ground"``) remember what they saw. ``"static ground"`` is decided exactly when the
    run keeps its history (``history=True``: every boundary's path is known) or when at most one
    event happened since the previous check (as after each ``step()``, or with ``check=True``);
    otherwise it is checked only where it can be, left of the lowest place the zones can have
    reached. The invariants are listed in the module's docstring and in ``INVARIANTS``.

    Parameters
    ----------
    sim : Simulation
        The run to check, at its current time.

    Returns
    -------
    None
        Nothing, when every invariant holds.

    Raises
    ------
    InvariantError
        The first invariant that fails; ``err.invariant`` names it, ``err.time`` and ``err.x``
        say when and where.

    Notes
    -----
    Runtime complexity: O(n log n) in the number of breaks (O(n_paths) more with ``history=True``).

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, history=True)
    >>> for _ in range(4):
    ...     _ = sim.step(); check_invariants(sim)
    >>> sim.event_count, check_invariants(sim) is None
    (4, True)
    """
    m = sim.model
    t = sim.time
    state = sim.state
    pol = sim.policy

    def tol(what, value):
        return ALLOWANCE * pol.slack(what, value)

    far = state.far
    # steps of h arise where grains are stopped: at a closed wall, or at the foot of a cliff
    steps = (far is not None and far.cell_period(m) is not None) or bool(state.initial.jumps)

    # --- event times ---------------------------------------------------------------------------
    seen = _SEEN.get(sim)
    if seen is not None and (t < seen.time - tol("t", seen.time) or sim.event_count < seen.count):
        _fail("event times", f"time went back from {seen.time} (after event {seen.count}) to {t} "
                             f"(after event {sim.event_count})", t)
    if sim.history:
        times = [ev.time for ev in sim.history]
        for i, (a, b) in enumerate(zip(times, times[1:])):
            if b < a - tol("t", a):
                ev = sim.history[i + 1]
                _fail("event times", f"event {ev.index} ({ev.kind.value}) at {b} comes after one at {a}", b, ev.x)
        if times[-1] > t + tol("t", t):
            ev = sim.history[-1]
            _fail("event times", f"event {ev.index} at {ev.time} is after the current time {t}", ev.time, ev.x)
    for when, kind, owner in sim.scheduled():
        if when < t - tol("t", t):
            _fail("event times", f"live event {kind.value} at {when} in the past (now {t})", when, owner.where(t))

    # --- zones and characteristics -------------------------------------------------------------
    prev_hi = None
    for i, z in enumerate(state.zones):
        x_lo, x_hi = z.interval(t)
        if not (x_lo <= x_hi + tol("x", x_hi) and x_hi <= tol("x", 0)):
            _fail("zones", f"zone {i} [{x_lo}, {x_hi}] is inverted or past the wall", t, x_lo)
        if prev_hi is not None and not prev_hi <= x_lo + tol("x", x_lo):
            _fail("zones", f"zone {i} [{x_lo}, {x_hi}] overlaps the zone below, which ends at {prev_hi}", t, x_lo)
        if far is not None and x_lo < far.at - tol("x", far.at):
            _fail("zones", f"zone {i} [{x_lo}, {x_hi}] reaches beyond the far boundary at {far.at}", t, x_lo)
        if z.looked_to != z.horizon(state):
            _fail("zones", f"zone {i}'s certificate looked for a detachment up to {z.looked_to}, but the next "
                           f"event of its edges (or of the inflow at the wall) is at {z.horizon(state)}: the "
                           f"zone was not re-certified when they were", t, x_lo)
        prev_hi = x_hi
        for fam, of_offset, speed in ((z.up, laws.slope_from_deficit, laws.uphill_speed(m)),
                                      (z.down, laws.slope_from_excess, laws.downhill_speed(m))):
            where = f"zone {i}, {fam.name} family"
            if fam.speed != speed:
                _fail("characteristics", f"{where} moves at {fam.speed}; its law gives {speed}", t, x_lo)
            if len(fam.segments) != len(fam.breaks) + 1:
                _fail("characteristics", f"{where}: {len(fam.segments)} segments and {len(fam.breaks)} "
                                         f"breaks are out of step", t, x_lo)
            for slope, _, offset in fam.segments:
                if not pol.same_slope(of_offset(m, offset), slope):
                    _fail("characteristics", f"{where}: a segment of slope {slope} carries the offset {offset} "
                                             f"of another slope", t, x_lo)
            qs = list(fam.breaks)
            for a, b in zip(qs, qs[1:]):
                if not a < b:
                    _fail("characteristics", f"{where}: breaks out of order", t, fam.x_of(b, t))
            for j, q in enumerate(qs):
                x = fam.x_of(q, t)
                if not x_lo - tol("x", x) <= x <= x_hi + tol("x", x):
                    _fail("characteristics", f"{where}: a break at {x} is outside its zone [{x_lo}, {x_hi}]", t, x)
                if fam is z.up and not steps:
                    jump = fam.jump(j)
                    size = abs(fam.value(j, q))
                    if abs(jump) > tol("r", size):
                        _fail("characteristics", f"{where}: the uphill invariant jumps by {jump} across a "
                                                 f"break (h would step there)", t, x)
        for end, edge in ((0, z.lower), (-1, z.upper)):
            x, h, _, _, r = z.edge_state(m, end, t)
            allowed = ALLOWANCE * state.r_slack(h, t)
            if state.is_wall(edge):
                # r = r0 at the wall; at a jump of r0 the events of that instant still to come may
                # not have taken it in yet (a zone frozen just before the pouring stops)
                r0 = state.inflow.right(t)
                before = state.inflow.left(t) if t > m.zero else r0
                if abs(r - r0) > allowed and not (abs(r - before) <= allowed and _pending_at(sim, t, tol)):
                    _fail("edge laws", f"r = {r} at the wall, r0 = {r0}", t, x)
                continue
            try:
                edge.check_edge(state, t, r, h, allowed)
            except AssertionError as exc:
                _fail("edge laws", str(exc), t, x)
            if edge is far:
                continue
            if z.is_spent(state, t) and _pending_at(sim, t, tol):
                continue                # its edges stand together: it freezes at this instant
            law = edge.law_speed(state, t)
            if abs(edge.speed - law) > tol("speed", law):
                what = type(edge).__name__.lower()
                _fail("edge laws", f"a regime-{edge.regime} {what} moves at {edge.speed}; its law gives {law}", t, x)

    # --- the profiles --------------------------------------------------------------------------
    r, h = sim.profiles()
    value_tol = max(tol("r", r.max()), state.r_slack(h.max(), t))      # r = u - c t - k h late in a run
    if r.min() < -value_tol:
        _fail("r >= 0", f"min r = {r.min()}", t, _where_min(r))
    gap = h - state.initial
    if not _metastable_pile(state) and gap.min() < -value_tol:
        _fail("h >= initial pile", f"h is below the initial pile by {-gap.min()}", t, _where_min(gap))
    # the rise of h above the steepest static slope, over every stretch of consecutive pieces
    # without a step (the largest such sum, kept as the pieces are read): none in exact arithmetic,
    # and in floats no more than the heights' own allowance, twice, however narrow the stretch (a
    # slope read off two close heights is known only to that over their distance), or than the
    # rounding of slopes over its width
    pts = h.points
    rise = x0 = y0 = None
    for (xa, ya_left, ya), (xb, yb, _) in zip(pts, pts[1:]):
        excess = laws.above_static_limit(m, (yb - ya) / (xb - xa)) * (xb - xa)
        if rise is None or ya != ya_left or rise <= 0:
            rise, x0, y0 = excess, xa, ya          # a stretch starts here
        else:
            rise += excess
        if rise > max(tol("slope", m.theta_max) * (xb - x0), 2 * value_tol):
            limit = f"theta_max = {m.theta_max}" if m.metastable else f"theta_f = {m.theta_f}"
            _fail("slopes", f"h has slope {(yb - y0) / (xb - x0)} on [{x0}, {xb}], above {limit}", t, x0)
    if not steps and sim.exact:
        cliffs = set(state.initial.jumps)
        for x in h.jumps:
            if x not in cliffs:
                _fail("h continuous", f"h jumps from {h.left(x)} to {h.right(x)}", t, x)
    # --- static ground -------------------------------------------------------------------------
    edges = [(z.lower.x(t), z.upper.x(t)) for z in state.zones]
    moving = [(b.x0, b.t0, b.speed) for z in state.zones for b in (z.lower, z.upper)]
    left = far.at if far is not None else None
    if sim.history is not None:
        paths = sim.boundary_paths()
        everywhere = min([x for p in paths for _, x in p.points], default=None)
        if everywhere is not None:
            _same_ground(h, state.initial, left, everywhere, "the initial pile", t, tol)
    if seen is None and sim.event_count <= 1:
        # the first check of a run: compare with t = 0, where every zone starts at the wall or
        # within the initial rolling layer
        seen = _Seen(m.zero, 0, state.initial, [(state.start_low, m.zero)], [])
    if seen is not None:
        reach = _reach(sim, seen, edges, moving, t)
        if reach is not None:
            reach -= tol("x", reach)        # float mode: a place within rounding of it may be under a zone
            _same_ground(h, seen.h, left, reach, f"what it was at t = {seen.time}", t, tol)
    fed, now = sim.inflow_mass(), sim.mass()
    balance = now + sim.outflow() - sim.initial_mass - fed
    size = abs(fed) + abs(now) + abs(sim.initial_mass)
    if abs(balance) > tol("r", size):
        _fail("mass balance", f"mass {now} + outflow {sim.outflow()} - initial mass {sim.initial_mass} "
                              f"- inflow mass {fed} = {balance}, not 0", t)

    _SEEN[sim] = _Seen(t, sim.event_count, h, edges, moving)


def _metastable_pile(state) -> bool:
    """True when the initial pile has a slope above theta_f: rolling grains erode it there, and h
    may fall below the pile (docs/model.md §3.7)."""
    pts = state.initial.points
    m = state.model
    return m.metastable and any(laws.metastable_ground(m, (yb - ya) / (xb - xa))
                                for (xa, _, ya), (xb, yb, _) in zip(pts, pts[1:]))


def _pending_at(sim, t, tol):
    """True when an event is still scheduled at the instant t."""
    return any(when <= t + tol("t", t) for when, _, _ in sim.scheduled())


def _reach(sim, seen, edges, moving, t):
    """The lowest place a zone can have reached since the previous check, or None when that
    cannot be known (more than one event since, and no history kept)."""
    lows = [0] + [lo for lo, _ in seen.edges] + [lo for lo, _ in edges]
    if sim.history is not None:
        for p in sim.boundary_paths():
            lows += [x for when, x in p.points if when >= seen.time]
        return min(lows)
    if sim.event_count - seen.count > 1:
        return None
    # between two events every boundary moves straight: the previous ones to where their motion
    # would take them by now (or to the event that changed it, on the way), the present ones from
    # where their motion was last set
    lows += [x0 + speed * (t - t0) for x0, t0, speed in seen.moving]
    lows += [x0 for x0, t0, _ in moving if t0 >= seen.time]
    return min(lows)


def _same_ground(h, ref, left, reach, what, t, tol):
    """h equals ``ref`` on [left, reach) (left None: from -infinity)."""
    if left is not None and reach <= left:
        return
    xs = sorted({x for x in list(h.breakpoints) + list(ref.breakpoints)
                 if x < reach and (left is None or x >= left)})
    probes = [(x, side) for x in xs for side in ("left", "right") if not (side == "right" and x >= reach)]
    probes.append((reach, "left"))
    if left is None:
        probes.append((None, "far"))
    for x, side in probes:
        if left is not None and x is not None and x < left:
            continue
        if x is None:
            a, b = h.constant_left, ref.constant_left
        elif side == "left":
            if left is not None and x == left:
                continue
            a, b = h.left(x), ref.left(x)
        else:
            a, b = h.right(x), ref.right(x)
        if abs(a - b) > tol("r", max(abs(a), abs(b))):
            where = "far left" if x is None else f"x = {x}"
            _fail("static ground", f"where no zone has rolled (left of {reach}), h = {a} at {where}, "
                                   f"but {what} was {b}", t, x)


def check_state(sim: Simulation) -> None:
    """``check_invariants(sim)``: the checks ``Simulation(..., check=True)`` runs after every event.

    Parameters
    ----------
    sim : Simulation
        The run to check.

    Returns
    -------
    None

    Raises
    ------
    InvariantError
        As ``check_invariants``.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, check=True)
    >>> len(sim.run_events(5)), check_state(sim) is None
    (5, True)
    """
    check_invariants(sim)
