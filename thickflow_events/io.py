"""Checkpoints: a simulation's independent state as JSON, and back, into exactly the same event stream.

``Simulation.to_json()`` writes the model, the scenario, the static ground, every zone (its two
characteristic families, and each edge's anchor, regime and trail) and the order of the scheduled
events, so that ties resolve as they would have. Speeds and scheduled times are not saved: on
load the laws recompute them from the state, and the saved order must name exactly the events
the state implies. So a checkpoint cannot carry an inconsistent state. Exact values are written as ``"p/q"`` strings,
floats as JSON numbers (which round-trip exactly). ``Simulation.from_json(s)`` checks everything it
reads: a wrong format version, a missing field, a value that is not a rational, or a state that
breaks an invariant raises ValueError naming the field. It never resumes a corrupt state.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction
from typing import TYPE_CHECKING

from . import laws
from .checks import check_state
from .boundaries import CliffFoot, ClimbingStep, ClosedWallBoundary, Front, OpenEdgeBoundary, Tail
from .errors import UnsupportedRegimeError
from .events import EventKind, Regime
from .numbers import unlimited_digits
from .surd import QuadraticSurd
from .family import Family
from .model import ThickFlow
from .piecewise import PiecewiseLinear
from .static import StaticProfile

if TYPE_CHECKING:
    from .engine import Simulation

__all__ = ["FORMAT", "VERSION", "to_json", "from_json"]

FORMAT = "thickflow_events.checkpoint"
VERSION = 2


# --- writing ----------------------------------------------------------------------------------

def _num(x):
    """A number as a checkpoint holds it: a float as itself, an exact rational as ``"p/q"``, a
    QuadraticSurd as ``"a+b*sqrt(d)"``.
    """
    if isinstance(x, float):
        return x
    if isinstance(x, QuadraticSurd):
        return f"{_num(x.a)}{'-' if x.b < 0 else '+'}{_num(abs(x.b))}*sqrt({_num(x.d)})"
    x = Fraction(x)
    with unlimited_digits():                 # an exact run's numbers can outgrow Python's default
        return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def _family(fam: Family) -> dict:
    """A family of characteristics as JSON: its segments and its breaks."""
    return {"segments": [[_num(a), _num(b), _num(c)] for a, b, c in fam.segments],
            "breaks": [_num(q) for q in fam.breaks]}


def _edge(b) -> dict:
    """A zone's edge as JSON: its kind, its regime, and for a front or a tail its anchor, what lies
    ahead and its trail.
    """
    out = {"kind": b.path_kind}
    if b.regime is not None:
        out["regime"] = b.regime.value
    if b.path_kind == CliffFoot.path_kind:
        out.update({"at": _num(b.at), "height": _num(b.height)})
    if b.path_kind in ("front", "tail", ClimbingStep.path_kind):
        out.update({"x0": _num(b.x0), "t0": _num(b.t0),
                    "ahead": None if getattr(b, "ahead", None) is None else _num(b.ahead),
                    "trail": None if b.trail is None else [_num(v) for v in b.trail]})
    return out


def to_json(sim: Simulation) -> str:
    """The independent state of ``sim`` as a JSON string (see the module docstring).

    ``sim.to_json()`` calls it.

    Parameters
    ----------
    sim : Simulation
        The run to save, at its current time. It is not changed (on the fast path of the paper's
        configuration, reading the queue hands the run back to the general path, which gives
        exactly the same events).

    Returns
    -------
    str
        The checkpoint, a JSON object with ``format``, ``version``, the model, the scenario, the
        ground, the zones and the scheduled events.

    Raises
    ------
    ValueError
        The run keeps its history (``history=True``), which a checkpoint does not save.

    Notes
    -----
    Runtime complexity: O(n) in the number of breaks and zones.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    >>> _ = sim.run_events(3)
    >>> again = tfe.Simulation.from_json(sim.to_json())
    >>> again.time, again.step() == sim.step()
    (Fraction(143, 5), True)
    """
    if sim.history is not None:
        raise ValueError("to_json() does not save the history of a Simulation(..., history=True); "
                         "checkpoint a run made without history")
    state = sim.state
    m = sim.model
    g = state.ground
    far = state.far
    far_d = None
    if far is not None:
        far_d = {"kind": far.path_kind, "at": _num(far.at), "height": _num(far.height)}
        if sim.spills:
            far_d["outflow"] = {"done": _num(far.done), "r": _num(far.r_since),
                                "since": None if far.since is None else _num(far.since)}
            far_d["steady"] = far.steady
    data = {
        "format": FORMAT,
        "version": VERSION,
        "mode": m.mode,
        "backend": m.backend,
        "model": {"v": _num(m.v), "v_u": _num(m.v_u), "theta_f": _num(m.theta_f),
                  **({"theta_max": _num(m.theta_max)} if m.metastable else {})},
        "inflow": {"points": [[_num(p) for p in pt] for pt in state.inflow.points],
                   "constant": _num(state.inflow.constant_left), "done": _num(state.schedule.done)},
        "initial": {"points": [[_num(p) for p in pt] for pt in state.initial.points],
                    "constant": _num(state.initial.constant_left)},
        "static": {"xs": [_num(x) for x in g.xs], "left": [_num(x) for x in g.left],
                   "right": [_num(x) for x in g.right], "floor": _num(g.floor)},
        "far": far_d,
        "time": _num(sim.time),
        "count": sim.event_count,
        "mass0": _num(sim.initial_mass),
        **({"rolling": [_num(v) for v in sim.initial_layer]} if sim.initial_layer is not None else {}),
        "options": {"check": sim.options["check"], "fast": sim.options["fast"]},
        "zones": [{"up": _family(z.up), "down": _family(z.down), "lower": _edge(z.lower),
                   "upper": "wall" if state.is_wall(z.upper) else _edge(z.upper)} for z in state.zones],
        "queue": [_entry(state, when, kind, owner) for when, kind, owner in sim.scheduled()],
    }
    return json.dumps(data)


def _entry(state, when, kind, owner) -> dict:
    """A queue entry as JSON: the time, the kind and the owner's name (and, for a detachment,
    where).
    """
    out = {"time": _num(when), "kind": kind.value, "owner": _owner_name(state, owner)}
    if kind is EventKind.DETACHMENT and not isinstance(owner.split_at, tuple):
        out["x"] = _num(owner.split_at)          # where, as the run computed it (float: to the bit)
    return out


def _owner_name(state, owner):
    """Where an owner sits in the state, for the order of simultaneous entries."""
    if owner is state.schedule:
        return ["inflow"]
    if state.is_wall(owner):
        return ["wall"]
    for i, z in enumerate(state.zones):
        for role, obj in (("interior", z), ("lower", z.lower), ("upper", z.upper)):
            if obj is owner:
                return ["zone", i, role]
    raise AssertionError(f"queued owner {owner!r} is not in the state")


# --- reading ----------------------------------------------------------------------------------

class _Reader:
    """Reads fields of a parsed checkpoint, naming the field in every error."""

    def __init__(self, mode):
        self.mode = mode
        self.rational = Fraction

    def num(self, value, field):
        """Read a number of the run's type: an exact ``"p/q"`` (or ``"a+b*sqrt(d)"``) string, or a
        finite float; ValueError naming the field.
        """
        if self.mode == "exact":
            if not isinstance(value, str):
                raise ValueError(f"checkpoint field {field} must be a rational written 'p/q' (got {value!r})")
            try:
                with unlimited_digits():
                    if "sqrt" in value:
                        return QuadraticSurd.parse(value, self.rational)
                    return self.rational(value)
            except (ValueError, ZeroDivisionError):
                raise ValueError(f"checkpoint field {field} is not a rational 'p/q' nor an exact "
                                 f"'a+b*sqrt(d)' (got {value!r})") from None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"checkpoint field {field} must be a finite number (got {value!r})")
        return float(value)

    def opt(self, value, field):
        """``num``, or None for null."""
        return None if value is None else self.num(value, field)


def _get(obj, key, field, kind=None):
    """``obj[key]``, checked to be there (and of type ``kind``); ValueError naming the field."""
    if not isinstance(obj, dict) or key not in obj:
        raise ValueError(f"checkpoint field {field} is missing")
    value = obj[key]
    if kind is not None and not isinstance(value, kind):
        raise ValueError(f"checkpoint field {field} has the wrong type ({type(value).__name__})")
    return value


def _function(rd, obj, field):
    """Read a PiecewiseLinear written as its points and its constant."""
    pts = _get(obj, "points", f"{field}.points", list)
    const = rd.num(_get(obj, "constant", f"{field}.constant"), f"{field}.constant")
    out = []
    for i, pt in enumerate(pts):
        if not isinstance(pt, list) or len(pt) != 3:
            raise ValueError(f"checkpoint field {field}.points[{i}] must be [x, left, right]")
        out.append(tuple(rd.num(v, f"{field}.points[{i}]") for v in pt))
    try:
        return PiecewiseLinear(out) if out else PiecewiseLinear([], constant=const)
    except ValueError as exc:
        raise ValueError(f"checkpoint field {field}: {exc}") from None


def _read_family(rd, obj, field, name, speed):
    """Read a family of characteristics, checking its segments and breaks are in step and its breaks
    ascending.
    """
    fam = Family(name, speed)
    segs = _get(obj, "segments", f"{field}.segments", list)
    brks = _get(obj, "breaks", f"{field}.breaks", list)
    for i, seg in enumerate(segs):
        if not isinstance(seg, list) or len(seg) != 3:
            raise ValueError(f"checkpoint field {field}.segments[{i}] must be [slope, intercept, offset]")
        fam.segments.append(tuple(rd.num(v, f"{field}.segments[{i}]") for v in seg))
    for i, q in enumerate(brks):
        fam.breaks.append(rd.num(q, f"{field}.breaks[{i}]"))
    if len(fam.segments) != len(fam.breaks) + 1:
        raise ValueError(f"checkpoint field {field}: {len(fam.segments)} segments need "
                         f"{len(fam.segments) - 1} breaks (got {len(fam.breaks)})")
    if any(a >= b for a, b in zip(fam.breaks, list(fam.breaks)[1:])):
        raise ValueError(f"checkpoint field {field}.breaks must be strictly ascending")
    return fam


_REGIMES = {"front": ("A", "B", "R"), "tail": ("A", "B")}


def _read_edge(rd, obj, field, kinds, far):
    """A front or a tail from its saved anchor, regime and trail; the far boundary by its kind."""
    kind = _get(obj, "kind", f"{field}.kind", str)
    if kind not in kinds:
        raise ValueError(f"checkpoint field {field}.kind must be one of {kinds} (got {kind!r})")
    if kind == CliffFoot.path_kind:
        at = rd.num(_get(obj, "at", f"{field}.at"), f"{field}.at")
        return CliffFoot(at, rd.num(_get(obj, "height", f"{field}.height"), f"{field}.height"), 0 * at)
    if kind not in _REGIMES and kind != ClimbingStep.path_kind:
        return far
    x0 = rd.num(_get(obj, "x0", f"{field}.x0"), f"{field}.x0")
    t0 = rd.num(_get(obj, "t0", f"{field}.t0"), f"{field}.t0")
    if kind == ClimbingStep.path_kind:
        b = ClimbingStep(x0, t0, 0 * x0)
    else:
        regime = _get(obj, "regime", f"{field}.regime")
        if regime not in _REGIMES[kind]:
            raise ValueError(f"checkpoint field {field}.regime must be one of {_REGIMES[kind]} (got {regime!r})")
        b = (Front if kind == "front" else Tail)(Regime(regime), x0, t0, 0 * x0)
    if kind == "front":
        b.ahead = rd.opt(_get(obj, "ahead", f"{field}.ahead"), f"{field}.ahead")
    trail = _get(obj, "trail", f"{field}.trail")
    if trail is not None:
        if not isinstance(trail, list) or len(trail) != 3:
            raise ValueError(f"checkpoint field {field}.trail must be [x, h, slope] or null")
        b.trail = tuple(rd.num(v, f"{field}.trail") for v in trail)
    return b


def _read_far(rd, obj, model):
    """Read the far boundary (None for none), with an open edge's outflow so far."""
    if obj is None:
        return None
    kind = _get(obj, "kind", "far.kind", str)
    if kind not in ("edge", "closed"):
        raise ValueError(f"checkpoint field far.kind must be 'edge' or 'closed' (got {kind!r})")
    at = rd.num(_get(obj, "at", "far.at"), "far.at")
    height = rd.num(_get(obj, "height", "far.height"), "far.height")
    if not at < 0:
        raise ValueError(f"checkpoint field far.at must be < 0 (got {at})")
    if kind == "closed":
        return ClosedWallBoundary(at, height, model.zero)
    far = OpenEdgeBoundary(at, height, model.zero)
    out = _get(obj, "outflow", "far.outflow", dict)
    far.done = rd.num(_get(out, "done", "far.outflow.done"), "far.outflow.done")
    far.r_since = rd.num(_get(out, "r", "far.outflow.r"), "far.outflow.r")
    far.since = rd.opt(_get(out, "since", "far.outflow.since"), "far.outflow.since")
    far.steady = _get(obj, "steady", "far.steady", bool)
    return far


def _derive(sim, zones, field_of):
    """Recompute every edge's speed by the laws, and check the saved anchors and trails against them."""
    state = sim.state
    t = sim.time
    far = state.far
    if sim.spills and far.since is not None:
        if far.zone is None:
            raise ValueError("checkpoint field far.outflow.since is set but no zone reaches the edge")
        r = far.edge_r(state, far.since)
        if not sim.policy.same(far.r_since, r, "r"):
            raise ValueError(f"checkpoint field far.outflow.r = {far.r_since}: r at the edge was {r} then")
    # first the speeds of the regimes: whether a zone has width left is read from its edges'
    # places now, which need their speeds (the saved anchors carry none). An edge anchored now
    # stands at its anchor whatever its speed, and its regime may give none: a tail that
    # collapsed onto its zone's lower edge at this instant, with nothing rolling below it, moves
    # with that edge (``law_speed`` below), though no regime-B speed exists there.
    for z in zones:
        for edge in (z.lower, z.upper):
            if edge is not state.far and not state.is_wall(edge) and edge.t0 != t:
                edge.speed = edge.regime_speed(state)
    for z, f in zip(zones, field_of):
        for end, edge, role in ((0, z.lower, "lower"), (-1, z.upper, "upper")):
            if edge is state.far or state.is_wall(edge):
                continue
            speed = edge.law_speed(state, t)
            edge.speed = speed
            if edge.trail is not None:
                slope, law = edge.trail[2], edge.law_trail_slope(state, t)
                if not sim.policy.same_slope(slope, law):
                    raise ValueError(f"checkpoint field {f}.{role}.trail: slope {slope} is not the one the "
                                     f"laws give ({law})")
            if (role == "lower" and edge.regime is not None
                    and (edge.regime is Regime.RETREAT) != (edge.trail is not None)):
                raise ValueError(f"checkpoint field {f}.{role}.trail: a front lays a trail only while it retreats")
            if edge.path_kind == ClimbingStep.path_kind and edge.trail is None:
                raise ValueError(f"checkpoint field {f}.{role}.trail is missing for an edge carrying a step")


def from_json(cls: type[Simulation], text: str) -> Simulation:
    """Rebuild a Simulation from ``to_json`` output; it continues with exactly the same events.

    ``Simulation.from_json(text)`` calls it. Everything read is checked before the run resumes:
    it never resumes a corrupt state.

    Parameters
    ----------
    cls : type
        ``Simulation`` (or a subclass), the class to build.
    text : str
        The checkpoint.

    Returns
    -------
    Simulation
        The run at the saved time, with the saved event count, options and scheduled events.

    Raises
    ------
    ValueError
        Not JSON, a wrong ``format`` or ``version``, a missing field, a value that is not a number
        of the run's type, a state no law gives, a saved queue that is not what the state implies,
        or a state that breaks an invariant (the message names the field).

    Notes
    -----
    Runtime complexity: O(n log n) in the number of breaks (the invariants are checked).

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    >>> _ = sim.run_events(2)
    >>> from_json(tfe.Simulation, sim.to_json()).event_count
    2
    >>> from_json(tfe.Simulation, '{"format": "other"}')
    Traceback (most recent call last):
    ...
    ValueError: checkpoint field format must be 'thickflow_events.checkpoint' (got 'other')
    """
    try:
        data = json.loads(text)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"checkpoint is not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise ValueError("checkpoint must be a JSON object")
    if data.get("format") != FORMAT:
        raise ValueError(f"checkpoint field format must be {FORMAT!r} (got {data.get('format')!r})")
    if data.get("version") != VERSION:
        raise ValueError(f"checkpoint field version must be {VERSION} (got {data.get('version')!r}); "
                         f"this thickflow_events reads version {VERSION} only")
    mode = _get(data, "mode", "mode", str)
    if mode not in ("exact", "float"):
        raise ValueError(f"checkpoint field mode must be 'exact' or 'float' (got {mode!r})")
    rd = _Reader(mode)
    mdl = _get(data, "model", "model", dict)
    params = {k: rd.num(_get(mdl, k, f"model.{k}"), f"model.{k}") for k in ("v", "v_u", "theta_f")}
    if "theta_max" in mdl:                        # metastable piles (docs/model.md §3.7); theta_f otherwise
        params["theta_max"] = rd.num(mdl["theta_max"], "model.theta_max")
    backend = data.get("backend", "fractions")
    if backend not in ("fractions", "gmpy2"):
        raise ValueError(f"checkpoint field backend must be 'fractions' or 'gmpy2' (got {backend!r})")
    try:
        model = ThickFlow(**params, exact=mode == "exact", backend=backend)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"checkpoint field model: {exc}") from None
    if mode == "exact":
        rd.rational = model.rational
    options = _get(data, "options", "options", dict)
    inflow = _function(rd, _get(data, "inflow", "inflow", dict), "inflow")
    initial = _function(rd, _get(data, "initial", "initial", dict), "initial")
    st = _get(data, "static", "static", dict)
    cols = {k: [rd.num(v, f"static.{k}[{i}]") for i, v in enumerate(_get(st, k, f"static.{k}", list))]
            for k in ("xs", "left", "right")}
    if not cols["xs"] or not len(cols["xs"]) == len(cols["left"]) == len(cols["right"]):
        raise ValueError("checkpoint field static: xs, left and right must be non-empty and of one length")
    if any(a >= b for a, b in zip(cols["xs"], cols["xs"][1:])):
        raise ValueError("checkpoint field static.xs must be strictly ascending")
    static = StaticProfile(zip(cols["xs"], cols["left"], cols["right"]),
                           rd.num(_get(st, "floor", "static.floor"), "static.floor"))
    far = _read_far(rd, _get(data, "far", "far"), model)
    count = _get(data, "count", "count", int)
    if count < 0:
        raise ValueError(f"checkpoint field count must be >= 0 (got {count})")
    rolling = None
    if "rolling" in data:                        # the initial rolling layer's (lowest x, largest r)
        pair = _get(data, "rolling", "rolling", list)
        if len(pair) != 2:
            raise ValueError(f"checkpoint field rolling must be [lowest x, largest r] (got {pair!r})")
        rolling = (rd.num(pair[0], "rolling[0]"), rd.num(pair[1], "rolling[1]"))
    sim = cls.blank(model, inflow=inflow, initial=initial, ground=static, far=far,
                    time=rd.num(_get(data, "time", "time"), "time"), count=count,
                    mass0=rd.num(_get(data, "mass0", "mass0"), "mass0"),
                    check=bool(options.get("check", False)), fast=bool(options.get("fast", True)),
                    rolling=rolling)
    state = sim.state
    done = rd.num(_get(_get(data, "inflow", "inflow", dict), "done", "inflow.done"), "inflow.done")
    if not done <= sim.time:
        raise ValueError(f"checkpoint field inflow.done = {done} is after the checkpoint's time {sim.time}")
    state.schedule.done = done
    zones, fields = [], []
    saved = _get(data, "zones", "zones", list)
    lower_kinds = ("front", CliffFoot.path_kind, ClimbingStep.path_kind) + (() if far is None else (far.path_kind,))
    for i, zd in enumerate(saved):
        f = f"zones[{i}]"
        up = _read_family(rd, _get(zd, "up", f"{f}.up", dict), f"{f}.up", "uphill", laws.uphill_speed(model))
        down = _read_family(rd, _get(zd, "down", f"{f}.down", dict), f"{f}.down", "downhill",
                            laws.downhill_speed(model))
        lower = _read_edge(rd, _get(zd, "lower", f"{f}.lower", dict), f"{f}.lower", lower_kinds, far)
        if lower is far and i != 0:
            raise ValueError(f"checkpoint field {f}.lower: only the lowest zone can reach the far boundary")
        upper_d = _get(zd, "upper", f"{f}.upper")
        if upper_d == "wall":
            if i != len(saved) - 1:
                raise ValueError(f"checkpoint field {f}.upper: only the highest zone can reach the wall")
            upper = state.wall
        else:
            upper = _read_edge(rd, upper_d, f"{f}.upper", ("tail",), far)
            if upper.trail is None:
                raise ValueError(f"checkpoint field {f}.upper.trail is missing for a tail")
        zones.append(state.new_zone(up, down, lower, upper))
        fields.append(f)
    kinds = {k.value: k for k in EventKind}
    entries = []
    for j, e in enumerate(_get(data, "queue", "queue", list)):
        f = f"queue[{j}]"
        when = rd.num(_get(e, "time", f"{f}.time"), f"{f}.time")
        kind = kinds.get(_get(e, "kind", f"{f}.kind"))
        if kind is None:
            raise ValueError(f"checkpoint field {f}.kind is not an event kind (got {e.get('kind')!r})")
        entries.append((when, kind, _get(e, "owner", f"{f}.owner", list), f, rd.opt(e.get("x"), f"{f}.x")))
    try:
        state.zones[:] = zones
        _derive(sim, zones, fields)
        check_state(sim)
        owners = [_owner(state, ref, f"{f}.owner") for _, _, ref, f, _ in entries]
        sim.restore_zones(zones, [(when, kind, owner) for (when, kind, _, _, _), owner in zip(entries, owners)])
        for (_, kind, _, f, x), owner in zip(entries, owners):
            if x is not None and kind is EventKind.DETACHMENT:
                # float mode: the place the run certified earlier and the state's own agree to the
                # rounding of places, or to that of the time r falls to 0 (the certificate's doubt)
                # at the speed of the break (``policy.same_place``; equal in exact mode). No place
                # is saved for a split at a step's crossing, so a state that splits at one
                # (``split_at`` a tuple) disagrees with the saved place
                at = owner.split_at
                if at is not None and (isinstance(at, tuple)
                                       or not sim.policy.same_place(x, at, owner.split_speed, owner.doubt)):
                    raise ValueError(f"checkpoint field {f}.x = {x}: the state detaches at {owner.split_at}")
                owner.split_at = x
    except (AssertionError, UnsupportedRegimeError, ArithmeticError, IndexError, TypeError) as exc:
        raise ValueError(f"checkpoint state breaks an invariant: {exc}") from None
    return sim


def _owner(state, ref, field):
    """The owner a queue entry names (``["inflow"]``, ``["wall"]`` or ``["zone", i, role]``);
    ValueError otherwise.
    """
    if ref == ["inflow"]:
        return state.schedule
    if ref == ["wall"]:
        return state.wall
    if len(ref) == 3 and ref[0] == "zone" and isinstance(ref[1], int) and 0 <= ref[1] < len(state.zones):
        z = state.zones[ref[1]]
        role = {"interior": z, "lower": z.lower, "upper": z.upper}.get(ref[2])
        if role is not None:
            return role
    raise ValueError(f"checkpoint field {field} does not name an owner (got {ref!r})")
