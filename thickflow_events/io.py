"""Checkpoints: a simulation's whole state as JSON, and back, into exactly the same event stream.

``Simulation.to_json()`` writes the model, the scenario, the static ground, every zone (its two
characteristic families and its edges) and the queue of scheduled events, in the order they are
queued, so that ties resolve as they would have. Exact values are written as ``"p/q"`` strings,
floats as JSON numbers (which round-trip exactly). ``Simulation.from_json(s)`` checks everything it
reads: a wrong format version, a missing field, a value that is not a rational, or a state that
breaks an invariant raises ValueError naming the field. It never resumes a corrupt state.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction

from .errors import UnsupportedRegimeError
from .events import EventKind
from .model import ThickFlow
from .piecewise import PiecewiseLinear
from .queue import EventQueue
from .static import StaticProfile
from .zone import Boundary, Family, Zone

__all__ = ["FORMAT", "VERSION", "to_json", "from_json"]

FORMAT = "thickflow_events.checkpoint"
VERSION = 1


# --- writing ----------------------------------------------------------------------------------

def _num(x):
    if isinstance(x, float):
        return x
    x = Fraction(x)
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def _family(fam: Family) -> dict:
    return {"segments": [[_num(a), _num(b)] for a, b in fam.segments],
            "breaks": [_num(q) for q in fam.breaks]}


def _boundary(b: Boundary) -> dict:
    return {"kind": b.kind, "regime": b.regime, "x0": _num(b.x0), "t0": _num(b.t0),
            "speed": _num(b.speed), "ahead": None if b.ahead is None else _num(b.ahead),
            "trail": None if b.trail is None else [_num(v) for v in b.trail]}


def to_json(sim) -> str:
    """The state of ``sim`` as a JSON string (see the module docstring). Runtime complexity: O(n).

    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    >>> _ = sim.run_events(3)
    >>> again = tfe.Simulation.from_json(sim.to_json())
    >>> again.time, again.step() == sim.step()
    (Fraction(143, 5), True)
    """
    if sim._track:
        raise ValueError("to_json() does not save the history of a Simulation(..., history=True); "
                         "checkpoint a run made without history")
    if sim._in_fast:
        sim._leave_fast()
    zones = sim._zones
    owners = {id(sim._inflow_owner): ["inflow"], id(sim._wall): ["wall"], id(sim._steady_owner): ["steady"]}
    for i, z in enumerate(zones):
        owners[id(z)] = ["zone", i, "interior"]
        owners[id(z.lower)] = ["zone", i, "lower"]
        if z.upper is not sim._wall:
            owners[id(z.upper)] = ["zone", i, "upper"]
    queue = [{"time": _num(e[0]), "kind": e[3].value, "owner": owners[id(e[4])]}
             for e in sim._queue.live()]
    g = sim._static
    data = {
        "format": FORMAT,
        "version": VERSION,
        "mode": sim.model.mode,
        "backend": sim.model.backend,
        "model": {"v": _num(sim.model.v), "v_u": _num(sim.model.v_u), "theta_f": _num(sim.model.theta_f)},
        "inflow": {"points": [[_num(p) for p in pt] for pt in sim._inflow.points],
                   "constant": _num(sim._inflow.constant_left)},
        "initial": {"points": [[_num(p) for p in pt] for pt in sim._initial.points],
                    "constant": _num(sim._initial.constant_left)},
        "static": {"xs": [_num(x) for x in g.xs], "left": [_num(x) for x in g.left],
                   "right": [_num(x) for x in g.right], "floor": _num(g.floor)},
        "far": None if sim._far is None else {"kind": sim._far[0], "at": _num(sim._far[1]),
                                              "height": _num(sim._far[2])},
        "outflow": {"done": _num(sim._outflow_done), "r": _num(sim._outflow_r),
                    "since": None if sim._outflow_t0 is None else _num(sim._outflow_t0)},
        "steady": sim._steady,
        "time": _num(sim.time),
        "count": sim._count,
        "mass0": _num(sim._mass0),
        "options": {"check": sim._check_each, "fast": sim._fast_option},
        "zones": [{"up": _family(z.up), "down": _family(z.down), "lower": _boundary(z.lower),
                   "upper": "wall" if z.upper is sim._wall else _boundary(z.upper)} for z in zones],
        "queue": queue,
    }
    return json.dumps(data)


# --- reading ----------------------------------------------------------------------------------

class _Reader:
    """Reads fields of a parsed checkpoint, naming the field in every error."""

    def __init__(self, mode):
        self.mode = mode
        self.rational = Fraction

    def num(self, value, field):
        if self.mode == "exact":
            if not isinstance(value, str):
                raise ValueError(f"checkpoint field {field} must be a rational written 'p/q' (got {value!r})")
            try:
                return self.rational(value)
            except (ValueError, ZeroDivisionError):
                raise ValueError(f"checkpoint field {field} is not a rational (got {value!r})") from None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"checkpoint field {field} must be a finite number (got {value!r})")
        return float(value)

    def opt(self, value, field):
        return None if value is None else self.num(value, field)


def _get(obj, key, field, kind=None):
    if not isinstance(obj, dict) or key not in obj:
        raise ValueError(f"checkpoint field {field} is missing")
    value = obj[key]
    if kind is not None and not isinstance(value, kind):
        raise ValueError(f"checkpoint field {field} has the wrong type ({type(value).__name__})")
    return value


def _function(rd, obj, field):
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
    fam = Family(name, speed)
    segs = _get(obj, "segments", f"{field}.segments", list)
    brks = _get(obj, "breaks", f"{field}.breaks", list)
    for i, seg in enumerate(segs):
        if not isinstance(seg, list) or len(seg) != 2:
            raise ValueError(f"checkpoint field {field}.segments[{i}] must be [slope, intercept]")
        fam.segments.append((rd.num(seg[0], f"{field}.segments[{i}]"), rd.num(seg[1], f"{field}.segments[{i}]")))
    for i, q in enumerate(brks):
        fam.breaks.append(rd.num(q, f"{field}.breaks[{i}]"))
    if len(fam.segments) != len(fam.breaks) + 1:
        raise ValueError(f"checkpoint field {field}: {len(fam.segments)} segments need "
                         f"{len(fam.segments) - 1} breaks (got {len(fam.breaks)})")
    if any(a >= b for a, b in zip(fam.breaks, list(fam.breaks)[1:])):
        raise ValueError(f"checkpoint field {field}.breaks must be strictly ascending")
    return fam


def _read_boundary(rd, obj, field, kinds):
    kind = _get(obj, "kind", f"{field}.kind", str)
    if kind not in kinds:
        raise ValueError(f"checkpoint field {field}.kind must be one of {kinds} (got {kind!r})")
    regime = _get(obj, "regime", f"{field}.regime")
    allowed = {"front": ("A", "B", "R"), "tail": ("A", "B")}.get(kind, (None,))
    if regime not in allowed:
        raise ValueError(f"checkpoint field {field}.regime must be one of {allowed} (got {regime!r})")
    b = Boundary(kind, regime, rd.num(_get(obj, "x0", f"{field}.x0"), f"{field}.x0"),
                 rd.num(_get(obj, "t0", f"{field}.t0"), f"{field}.t0"),
                 rd.num(_get(obj, "speed", f"{field}.speed"), f"{field}.speed"))
    b.ahead = rd.opt(_get(obj, "ahead", f"{field}.ahead"), f"{field}.ahead")
    trail = _get(obj, "trail", f"{field}.trail")
    if trail is not None:
        if not isinstance(trail, list) or len(trail) != 3:
            raise ValueError(f"checkpoint field {field}.trail must be [x, h, slope] or null")
        b.trail = tuple(rd.num(v, f"{field}.trail") for v in trail)
    return b


def from_json(cls, text: str):
    """Rebuild a Simulation from ``to_json`` output; it continues with exactly the same events."""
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
    sim = cls.__new__(cls)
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
    far = _get(data, "far", "far")
    if far is not None:
        kind = _get(far, "kind", "far.kind", str)
        if kind not in ("edge", "closed"):
            raise ValueError(f"checkpoint field far.kind must be 'edge' or 'closed' (got {kind!r})")
        far = (kind, rd.num(_get(far, "at", "far.at"), "far.at"), rd.num(_get(far, "height", "far.height"), "far.height"))
    outflow = _get(data, "outflow", "outflow", dict)
    count = _get(data, "count", "count", int)
    if count < 0:
        raise ValueError(f"checkpoint field count must be >= 0 (got {count})")
    sim._restore(model, inflow=inflow, initial=initial, static=static,
                 time=rd.num(_get(data, "time", "time"), "time"), count=count,
                 mass0=rd.num(_get(data, "mass0", "mass0"), "mass0"),
                 check=bool(options.get("check", False)), fast=bool(options.get("fast", True)), far=far)
    sim._outflow_done = rd.num(_get(outflow, "done", "outflow.done"), "outflow.done")
    sim._outflow_r = rd.num(_get(outflow, "r", "outflow.r"), "outflow.r")
    sim._outflow_t0 = rd.opt(_get(outflow, "since", "outflow.since"), "outflow.since")
    sim._steady = bool(_get(data, "steady", "steady", bool))
    zones = []
    for i, zd in enumerate(_get(data, "zones", "zones", list)):
        f = f"zones[{i}]"
        up = _read_family(rd, _get(zd, "up", f"{f}.up", dict), f"{f}.up", "uphill", model.v_u)
        down = _read_family(rd, _get(zd, "down", f"{f}.down", dict), f"{f}.down", "downhill", -model.v)
        lower = _read_boundary(rd, _get(zd, "lower", f"{f}.lower", dict), f"{f}.lower",
                               ("front",) if far is None else ("front", far[0]))
        upper_d = _get(zd, "upper", f"{f}.upper")
        if upper_d == "wall":
            if i != len(data["zones"]) - 1:
                raise ValueError(f"checkpoint field {f}.upper: only the highest zone can reach the wall")
            upper = sim._wall
        else:
            upper = _read_boundary(rd, upper_d, f"{f}.upper", ("tail",))
            if upper.trail is None:
                raise ValueError(f"checkpoint field {f}.upper.trail is missing for a tail")
        z = Zone(up, down, lower, upper)
        if upper is sim._wall:
            sim._wall_zone = z
        zones.append(z)
    sim._zones = zones
    try:
        sim._check()
        for z in sim._zones:                       # what the state itself schedules
            sim._reschedule(z, lower=True, upper=True)
        sim._schedule_inflow(sim.time)
    except (AssertionError, UnsupportedRegimeError, ArithmeticError, IndexError, TypeError) as exc:
        raise ValueError(f"checkpoint state breaks an invariant: {exc}") from None
    rebuilt = sorted((e[3].rank, e[0]) for e in sim._queue.live())
    sim._queue = EventQueue()                      # the saved queue, in its order (ties as saved)
    kinds = {k.value: k for k in EventKind}
    for j, e in enumerate(_get(data, "queue", "queue", list)):
        f = f"queue[{j}]"
        when = rd.num(_get(e, "time", f"{f}.time"), f"{f}.time")
        kind = kinds.get(_get(e, "kind", f"{f}.kind"))
        if kind is None:
            raise ValueError(f"checkpoint field {f}.kind is not an event kind (got {e.get('kind')!r})")
        sim._queue.push(when, kind.rank, kind, _owner(sim, _get(e, "owner", f"{f}.owner", list), f"{f}.owner"))
    saved = sorted((e[3].rank, e[0]) for e in sim._queue.live())
    slack = 0 if mode == "exact" else 1e-9 * (1 + abs(float(sim.time)))
    if len(saved) != len(rebuilt) or any(a[0] != b[0] or abs(a[1] - b[1]) > slack
                                         for a, b in zip(saved, rebuilt)):
        raise ValueError("checkpoint field queue does not match the state it was saved with")
    return sim


def _owner(sim, ref, field):
    if ref == ["inflow"]:
        return sim._inflow_owner
    if ref == ["wall"]:
        return sim._wall
    if ref == ["steady"]:
        return sim._steady_owner
    if len(ref) == 3 and ref[0] == "zone" and isinstance(ref[1], int) and 0 <= ref[1] < len(sim._zones):
        z = sim._zones[ref[1]]
        role = {"interior": z, "lower": z.lower, "upper": z.upper}.get(ref[2])
        if role is not None:
            return role
    raise ValueError(f"checkpoint field {field} does not name an owner (got {ref!r})")
