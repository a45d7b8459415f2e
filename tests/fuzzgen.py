"""Seeded scenarios for the fuzz run, and the runner that plays one exact and as floats.

Generator
---------
``scenario(seed)`` returns one valid problem as a dict::

    {"model": (v, v_u, theta_f), "kwargs": {...}, "horizon": T, "label": "..."}

to be run as ``Simulation(ThickFlow(*model), **kwargs)`` up to the time ``T``. Every number is an
exact ``Fraction`` with a small denominator, so ``floated(scenario)`` gives the same problem with
every number passed through ``float()``. Every building block is a pure function of a
``random.Random``; ``scenario(seed)`` seeds one and calls them in a fixed order, so a seed is a
reproducer.

The draws are much wider than those of ``scenarios.py``:

- parameters: v/v_u from 1e-3 to 1e3, theta_f from 1e-3 to 100; lengths, heights and times are
  drawn in units of the layer width lambda = (v + v_u) / (v_u theta_f) and of its crossing time
  lambda/v + lambda/v_u, so every draw has something happen before the horizon;
- piles: flat floors, terraces of up to 100 flat steps joined by slopes at or below theta_f,
  critical piles (slope exactly theta_f) and near-critical ones (theta_f (1 - eps), eps down to
  1e-6), zigzags with counter-slopes, cliffs (a vertical drop toward the wall, given as a repeated
  x: ``(x, h_left), (x, h_right)`` with h_left > h_right, so the slope there is -infinity, below
  theta_f), and general random piles;
- inflow: constant, short schedules, and schedules of 10-40 pieces with ramps, jumps, stops and
  restarts close together; a share of them ramps up continuously from 0 (at t = 0 or after a
  stop), which the laws of docs/model.md §3.1 leave open (docs/model.md §7);
- far boundaries: ``OpenEdge(at=-L)`` and ``ClosedWall(at=-L)``, at the pile's foot, a hair left
  of it, further out, or close to the inflow wall (the pile then shrunk to fit).

Only valid inputs come out: pile x ascending (repeated only at a drop), the last point at x = 0,
every slope <= theta_f, inflow values >= 0 and times non-decreasing from t = 0 with no jump at
t = 0 and no time used more than twice, the far boundary at or left of the pile's first point.

Runner
------
``run_pair(tfe, seed)`` plays ``scenario(seed)`` through the public API of the module ``tfe``
(``ThickFlow``, ``Simulation``, ``step``, ``next_event_time``, ``run_until``, ``time``,
``profiles``, ``mass``, ``inflow_mass``, ``outflow``, ``UnsupportedRegimeError``): exact up to the
horizon or the event cap, then as floats up to the time the exact run reached, and returns a dict
with each mode's outcome (``ok``, ``unsupported``, ``hang``, ``slow``, ``internal``), the exact mass
balance, and the relative L1 distances of the float profiles from the exact ones. ``tally``
counts a list of such dicts. The module passed in decides which checkout is measured; this file
imports ``thickflow_events`` only when ``scenario`` is called without one.

The L1 distances are exact: ``l1_distance`` integrates |f - g| in rationals over the union of the
breakpoints of the two ``PiecewiseLinear`` profiles (a float profile's values taken as the binary
rationals they are), on [-L, 0] with a far boundary at -L, else from the leftmost breakpoint to
x = 0 (left of it both profiles are constants, which must agree).
"""

from __future__ import annotations

import math
import random
import signal
import time as _time
import traceback
from fractions import Fraction

__all__ = [
    "scenario", "floated", "model_parameters", "pile", "inflow", "far_boundary",
    "run_mode", "run_pair", "l1_distance", "relative_l1", "tally", "CATEGORIES",
    "EVENT_CAP", "SAME_TIME_CAP", "TOLERANCE",
]

F = Fraction
EVENT_CAP = 400          # events per exact run
SAME_TIME_CAP = 200      # more events than this at one time is a hang
TOLERANCE = 1e-9         # relative L1 distance allowed between float and exact profiles

RATIOS = [F(1, 1000), F(1, 300), F(1, 100), F(1, 30), F(1, 10), F(3, 10), F(1, 2), F(1),
          F(2), F(3), F(10), F(30), F(100), F(300), F(1000)]
THETAS = [F(1, 1000), F(1, 300), F(1, 100), F(1, 30), F(1, 10), F(1, 4), F(1, 2), F(1),
          F(2), F(5), F(10), F(30), F(100)]
LEN_DEN = 240            # pile lengths are multiples of ell / LEN_DEN
TIME_DEN = 1000          # schedule steps are multiples of tau / TIME_DEN
EPSILONS = [F(1, 10), F(1, 100), F(1, 1000), F(1, 10**6)]


# --- numbers -------------------------------------------------------------------------------------

def rational(rng, lo, hi, den=8):
    """A rational in [lo, hi] with denominator at most ``den`` (lo, hi rationals, lo <= hi)."""
    d = rng.randint(1, den)
    a, b = math.ceil(F(lo) * d), math.floor(F(hi) * d)
    if b < a:
        return F(lo)
    return F(rng.randint(a, b), d)


def grid(rng, lo, hi, den):
    """A multiple of 1/den in [lo, hi]: sums of such draws keep the denominator den."""
    a, b = math.ceil(F(lo) * den), math.floor(F(hi) * den)
    return F(rng.randint(a, max(a, b)), den)


def nice(x):
    """x rounded to two significant digits, as a Fraction (a small denominator); x > 0."""
    return F(f"{float(x):.1e}")


def scales(v, v_u, theta_f):
    """(ell, tau): the layer width lambda for r0 = 1 and its crossing time, both rounded nicely."""
    ell = nice((v + v_u) / (v_u * theta_f))
    return ell, nice(ell / v + ell / v_u)


# --- parameters ----------------------------------------------------------------------------------

def model_parameters(rng):
    """(v, v_u, theta_f): v/v_u on a log grid from 1e-3 to 1e3, theta_f from 1e-3 to 100."""
    v_u = rng.choice([F(1, 4), F(1, 2), F(3, 4), F(1), F(3, 2), F(2), F(5, 2), F(4)])
    if rng.random() < 0.3:                             # near the paper's parameters
        ratio = rng.choice([F(1, 10), F(3, 10), F(1, 2), F(1)])
    else:
        ratio = rng.choice(RATIOS)
    if rng.random() < 0.25:
        theta_f = rational(rng, F(1, 10), 2, 10)
    else:
        theta_f = rng.choice(THETAS)
    return ratio * v_u, v_u, theta_f


# --- piles ---------------------------------------------------------------------------------------

def _riser(rng, theta_f):
    """A slope in (0, theta_f]: exactly critical, near-critical, or well below."""
    u = rng.random()
    if u < 0.35:
        return theta_f
    if u < 0.6:
        return theta_f * (1 - rng.choice(EPSILONS))
    return theta_f * rational(rng, F(1, 10), 1, 10)


def _build(segments, h_wall):
    """Pile points from the wall leftwards: ``segments`` are ('seg', dx, slope) or ('drop', dh).

    A 'drop' is a cliff: going left the height rises by dh at the same x. Returns the points
    ascending in x, shifted so that the lowest height is h_wall's offset above 0.
    """
    x, h = F(0), F(0)
    pts = [(x, h)]
    for item in segments:
        if item[0] == "seg":
            _, dx, slope = item
            x, h = x - dx, h - slope * dx
            pts.append((x, h))
        else:
            if len(pts) < 2 or pts[-1][0] == pts[-2][0]:
                continue                                # no drop at the wall, none doubled
            h = h + item[1]
            pts.append((x, h))
    pts.reverse()
    while len(pts) > 1 and pts[0][0] == pts[1][0]:      # no drop at the foot
        pts.pop(0)
    low = min(p[1] for p in pts)
    return [(px, ph - low + h_wall) for px, ph in pts]


def _terrace(rng, theta_f, ell, n, cliffs=0):
    """n flat (or gently sloping) steps joined by risers at or below theta_f, maybe with cliffs."""
    segs = []
    for _ in range(n):
        tread = ell * grid(rng, F(1, 20), 2, LEN_DEN)
        slope = 0 if rng.random() < 0.7 else theta_f * rational(rng, F(-1, 2), F(1, 2), 6)
        segs.append(("seg", tread, slope))
        segs.append(("seg", ell * grid(rng, F(1, 50), 1, LEN_DEN), _riser(rng, theta_f)))
    for _ in range(cliffs):
        at = rng.randrange(1, len(segs))
        segs.insert(at, ("drop", theta_f * ell * rational(rng, F(1, 20), 3, 8)))
    return segs


def _zigzag(rng, theta_f, ell, n, cliffs=0):
    """Alternating slopes: up at or below theta_f, down (a counter-slope) of any steepness."""
    segs = []
    for i in range(n):
        dx = ell * grid(rng, F(1, 20), 1, LEN_DEN)
        if i % 2 == 0:
            segs.append(("seg", dx, _riser(rng, theta_f)))
        else:
            segs.append(("seg", dx, -theta_f * rational(rng, F(1, 10), 5, 10)))
    for _ in range(cliffs):
        segs.insert(rng.randrange(1, len(segs) + 1),
                    ("drop", theta_f * ell * rational(rng, F(1, 20), 2, 8)))
    return segs


def pile(rng, theta_f, ell):
    """(points or None, label): one of the pile families above, in units of ell."""
    kind = rng.choices(
        ["floor", "raised", "critical", "near-critical", "critical-steps", "terrace",
         "zigzag", "cliff", "random"],
        weights=[12, 4, 8, 7, 5, 30, 12, 9, 13])[0]
    h_wall = 0 if rng.random() < 0.6 else theta_f * ell * rational(rng, 0, 3, 4)
    if kind == "floor":
        return None, "floor"
    if kind == "raised":
        h = theta_f * ell * rational(rng, F(1, 4), 4, 4)
        return [(-ell * grid(rng, F(1, 4), 4, 4), h), (F(0), h)], "raised"
    if kind in ("critical", "near-critical"):
        L0 = ell * grid(rng, F(1, 10), 10, LEN_DEN)
        slope = theta_f if kind == "critical" else theta_f * (1 - rng.choice(EPSILONS))
        segs = [("seg", L0, slope)]
        if rng.random() < 0.3:                      # a critical pile on a raised plateau
            segs.append(("seg", ell * grid(rng, F(1, 4), 4, 4), 0))
        return _build(segs, h_wall), kind
    if kind == "critical-steps":                    # many segments at or a hair below theta_f
        n = rng.randint(2, 40)
        segs = [("seg", ell * grid(rng, F(1, 20), 1, LEN_DEN),
                 theta_f if rng.random() < 0.5 else theta_f * (1 - rng.choice(EPSILONS)))
                for _ in range(n)]
        return _build(segs, h_wall), f"critical-steps({n})"
    if kind == "terrace":
        n = rng.choice([1, 2, 3, 5, 8, 12, 20, 30, 50, 100])
        return _build(_terrace(rng, theta_f, ell / max(1, n // 10), n), h_wall), f"terrace({n})"
    if kind == "zigzag":
        n = rng.randint(2, 60)
        return _build(_zigzag(rng, theta_f, ell, n), h_wall), f"zigzag({n})"
    if kind == "cliff":
        c = rng.randint(1, 5)
        if rng.random() < 0.5:
            n = rng.choice([1, 2, 3, 5, 10, 30])
            segs = _terrace(rng, theta_f, ell, n, cliffs=c)
        else:
            n = rng.randint(2, 20)
            segs = _zigzag(rng, theta_f, ell, n, cliffs=c)
        pts = _build(segs, h_wall)
        drops = sum(1 for a, b in zip(pts, pts[1:]) if a[0] == b[0])
        return pts, f"cliff({drops})"
    n = rng.randint(1, 30)                          # random: slopes in [-2 theta_f, theta_f]
    segs = [("seg", ell * grid(rng, F(1, 10), 2, LEN_DEN), theta_f * rational(rng, -2, 1, 6))
            for _ in range(n)]
    return _build(segs, h_wall), f"random({n})"


def _scaled(points, factor):
    """The pile with x and h multiplied by factor: slopes unchanged."""
    return [(x * factor, h * factor) for x, h in points]


# --- inflow --------------------------------------------------------------------------------------

def _gap(rng, tau):
    """A time step, a multiple of tau/1000: often tiny (events close together), or a few tau."""
    u = rng.random()
    if u < 0.3:
        return tau * grid(rng, F(1, 1000), F(1, 100), TIME_DEN)
    if u < 0.55:
        return tau * grid(rng, F(1, 50), F(1, 5), TIME_DEN)
    return tau * grid(rng, F(1, 4), 3, TIME_DEN)


def _level(rng):
    """An inflow thickness > 0 with a small denominator."""
    return rational(rng, F(1, 4), 3, 4)


def inflow(rng, tau):
    """(kwargs, label, last_time): ``{'r0': q}`` or ``{'inflow': [(t, q), ...]}``."""
    kind = rng.choices(["constant", "short", "long", "ramp0"], weights=[25, 20, 45, 10])[0]
    if kind == "constant":
        return {"r0": _level(rng)}, "constant", F(0)
    ramp0 = False
    if kind == "ramp0":                                   # pouring ramps up from 0 at t = 0
        pts = [(F(0), F(0))]
        pieces = rng.randint(1, 12)
    elif rng.random() < 0.08:                             # starts dry, then a jump
        pts = [(F(0), F(0))]
        t = _gap(rng, tau)
        pts += [(t, F(0)), (t, _level(rng))]
        pieces = rng.randint(1, 6) if kind == "short" else rng.randint(10, 40)
    else:
        pts = [(F(0), _level(rng))]
        pieces = rng.randint(1, 6) if kind == "short" else rng.randint(10, 40)
    t = pts[-1][0]
    first = kind == "ramp0"
    for _ in range(pieces):
        q = pts[-1][1]
        t = t + _gap(rng, tau)
        if q == 0:
            # a stop: restart by a jump, or (less often) by a ramp from 0, or stay dry a while
            u = rng.random()
            if first or u < 0.04:
                pts.append((t, _level(rng)))
                ramp0 = True
            elif u < 0.8:
                pts += [(t, F(0)), (t, _level(rng))]
            else:
                pts.append((t, F(0)))
            first = False
            continue
        move = rng.choices(["ramp", "jump", "stop", "rampstop", "hold"], weights=[30, 25, 20, 8, 17])[0]
        if move == "ramp":
            pts.append((t, _level(rng)))
        elif move == "jump":
            pts += [(t, q), (t, _level(rng))]
        elif move == "stop":
            pts += [(t, q), (t, F(0))]
        elif move == "rampstop":
            pts.append((t, F(0)))
        else:
            pts.append((t, q))
    label = f"{kind}({len(pts)}{', ramp from 0' if ramp0 else ''})"
    return {"inflow": pts}, label, pts[-1][0]


# --- far boundary --------------------------------------------------------------------------------

def far_boundary(rng, points, ell):
    """(kind or None, at, points, label): maybe a far boundary near the foot or near the wall.

    ``kind`` is 'edge' or 'closed'. Near the wall, a pile longer than the cell is shrunk (x and h
    together, so slopes are kept) to fit.
    """
    if rng.random() >= 0.35:
        return None, None, points, ""
    kind = "edge" if rng.random() < 0.5 else "closed"
    foot = points[0][0] if points else F(0)
    if rng.random() < 0.6:                               # near the pile's foot
        u = rng.random()
        if u < 0.3 and foot < 0:
            at, where = foot, "foot"
        elif u < 0.55:
            at, where = foot - ell * rational(rng, F(1, 1000), F(1, 100), 1000), "foot-hair"
        else:
            at, where = foot - ell * rational(rng, F(1, 10), 3, 10), "foot-out"
    else:                                                # near the inflow wall
        at, where = -ell * rational(rng, F(1, 100), F(1, 2), 100), "wall"
        if foot < at:
            points = _scaled(points, nice(at / foot * rational(rng, F(1, 2), F(9, 10), 10)))
            if points[0][0] < at:
                points = _scaled(points, at / points[0][0])
    return kind, at, points, f"{kind}@{where}"


# --- the scenario --------------------------------------------------------------------------------

def scenario(seed, tfe=None):
    """The scenario of this seed (an int, or a ``random.Random`` to draw from).

    Returns ``dict(model=(v, v_u, theta_f), kwargs={...}, horizon=T, label=str)``, to be run as
    ``Simulation(ThickFlow(*model), **kwargs)``; ``kwargs`` has ``r0`` or ``inflow``, maybe
    ``pile``, and maybe ``far`` (``tfe.OpenEdge(at=...)`` or ``tfe.ClosedWall(at=...)``, from the
    module ``tfe``; by default the ``thickflow_events`` that ``import`` finds at the call).

    >>> s = scenario(3)
    >>> sorted(s) == ['horizon', 'kwargs', 'label', 'model']
    True
    >>> all(isinstance(x, Fraction) for x in s['model']) and isinstance(s['horizon'], Fraction)
    True
    """
    rng = seed if isinstance(seed, random.Random) else random.Random(seed)
    v, v_u, theta_f = model_parameters(rng)
    ell, tau = scales(v, v_u, theta_f)
    pts, pile_label = pile(rng, theta_f, ell)
    kind, at, pts, far_label = far_boundary(rng, pts, ell)
    kwargs, inflow_label, t_last = inflow(rng, tau)
    if pts is not None:
        kwargs["pile"] = pts
    if kind is not None:
        if tfe is None:
            import thickflow_events as tfe
        kwargs["far"] = tfe.OpenEdge(at=at) if kind == "edge" else tfe.ClosedWall(at=at)
    extent = max([ell] + ([-pts[0][0]] if pts else []) + ([-at] if at is not None else []))
    horizon = t_last + nice(extent * (1 / v + 1 / v_u)) * rational(rng, F(1, 2), 6, 4)
    label = " | ".join(x for x in (
        pile_label, inflow_label, far_label,
        f"v/v_u={v / v_u} theta_f={theta_f}") if x)
    return {"model": (v, v_u, theta_f), "kwargs": kwargs, "horizon": horizon, "label": label}


def floated(scen):
    """The same scenario with every number passed through ``float()``."""
    kw = {}
    for key, val in scen["kwargs"].items():
        if key == "r0":
            kw[key] = float(val)
        elif key in ("inflow", "pile"):
            kw[key] = [(float(a), float(b)) for a, b in val]
        elif key == "far":
            kw[key] = type(val)(at=float(val.at))
        else:
            kw[key] = val
    return {"model": tuple(float(x) for x in scen["model"]), "kwargs": kw,
            "horizon": float(scen["horizon"]), "label": scen["label"]}


# --- L1 distances --------------------------------------------------------------------------------

def _exact(v):
    """v as an exact number: a float or a rational as a Fraction; an exact number of a quadratic
    field (``thickflow_events.surd.QuadraticSurd``, which mixes exactly with Fractions) as itself."""
    try:
        return F(v)
    except TypeError:
        return v


def _points(f):
    """The breakpoints of a PiecewiseLinear as exact numbers (floats converted exactly)."""
    return [(_exact(x), _exact(a), _exact(b)) for x, a, b in f.points]


def _at(pts, const_left, const_right, x, side):
    """Value of the piecewise-linear function with these points at x ('left' or 'right' limit)."""
    if not pts:
        return const_left
    if x < pts[0][0] or (x == pts[0][0] and side == "left"):
        return pts[0][1] if x == pts[0][0] else const_left
    if x > pts[-1][0] or (x == pts[-1][0] and side == "right"):
        return pts[-1][2] if x == pts[-1][0] else const_right
    lo, hi = 0, len(pts) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if pts[mid][0] <= x:
            lo = mid
        else:
            hi = mid
    if pts[lo][0] == x:
        return pts[lo][1] if side == "left" else pts[lo][2]
    if pts[hi][0] == x:
        return pts[hi][1] if side == "left" else pts[hi][2]
    (x0, _, y0), (x1, y1, _) = pts[lo], pts[hi]
    return y0 + (y1 - y0) * (x - x0) / (x1 - x0)


def _abs_linear_integral(dx, d0, d1):
    """Integral of |d| over a piece of width dx where d runs linearly from d0 to d1 (exact)."""
    if (d0 >= 0) == (d1 >= 0) or d0 == 0 or d1 == 0:
        return abs(d0 + d1) * dx / 2
    return (d0 * d0 + d1 * d1) * dx / (2 * (abs(d0) + abs(d1)))


def _span(profiles, extra=()):
    """The left end of the comparison interval: the leftmost breakpoint, far boundary or pile foot."""
    xs = [_exact(f.points[0][0]) for f in profiles if f.points] + [_exact(x) for x in extra]
    return min(xs + [F(0)])


def l1_distance(f, g, a, b=0):
    """Exact integral of |f - g| over [a, b] for two PiecewiseLinear functions (exact or float)."""
    a, b = _exact(a), _exact(b)
    if not a < b:
        return F(0)
    pf, pg = _points(f), _points(g)
    cf = (_exact(f.constant_left), _exact(f.constant_right))
    cg = (_exact(g.constant_left), _exact(g.constant_right))
    xs = sorted({x for x, _, _ in pf + pg if a < x < b} | {a, b})
    total = F(0)
    for x0, x1 in zip(xs, xs[1:]):
        d0 = _at(pf, *cf, x0, "right") - _at(pg, *cg, x0, "right")
        d1 = _at(pf, *cf, x1, "left") - _at(pg, *cg, x1, "left")
        total += _abs_linear_integral(x1 - x0, d0, d1)
    return total


def relative_l1(r_f, h_f, r_e, h_e, left=None, extra=(), k=0):
    """(rel_r, rel_h): L1 distances of the float profiles from the exact ones, each divided by
    the exact profile's L1 norm on the same interval (r's by h's norm when nothing rolls).

    A float r is computed as ``R - k h`` (docs/model.md §2), so its rounding is that of its terms:
    its distance is divided by the L1 norm of r plus k times that of h (``k = v_u / (v + v_u)``).

    With a far boundary, ``left`` is its x and the interval is [left, 0]: the problem ends there.
    Otherwise the interval runs from the leftmost breakpoint of the four profiles (or of the
    ``extra`` points, the pile's foot) to x = 0; left of it every profile is constant, out to
    -infinity, so constants that differ by more than the tolerance (relative to the profile's
    largest value) count as an infinite distance.
    """
    zero = F(0)
    a = _exact(left) if left is not None else _span((r_f, h_f, r_e, h_e), extra)
    size_r = l1_distance(r_e, _const(zero), a)
    size_h = l1_distance(h_e, _const(zero), a)
    out = []
    terms_r = size_r + _exact(k) * size_h
    for f, e, size in ((r_f, r_e, terms_r or size_h), (h_f, h_e, size_h or size_r)):
        size = size or F(1)
        if left is None:
            cl_f, cl_e = _exact(f.constant_left), _exact(e.constant_left)
            scale = max([abs(_exact(y)) for p in e.points for y in p[1:]] + [abs(cl_e), size / max(-a, F(1, 10**12))])
            if abs(cl_f - cl_e) > TOLERANCE * scale:
                out.append(math.inf)
                continue
        out.append(float(l1_distance(f, e, a) / size))
    return tuple(out)


class _const:
    """A constant function with the PiecewiseLinear attributes l1_distance reads."""

    points = ()

    def __init__(self, c):
        self.constant_left = self.constant_right = c


# --- running one mode ----------------------------------------------------------------------------

class _OutOfTime(BaseException):
    """The wall-clock budget of one run ran out (a BaseException, so no handler swallows it)."""


class _Budget:
    """A wall-clock budget through SIGALRM (setitimer); a no-op where signals are unavailable."""

    def __init__(self, seconds):
        self.seconds = seconds
        self.armed = False

    def __enter__(self):
        if self.seconds and hasattr(signal, "setitimer"):
            try:
                self.old = signal.signal(signal.SIGALRM, self._fire)
                signal.setitimer(signal.ITIMER_REAL, self.seconds)
                self.armed = True
            except ValueError:                        # not the main thread
                self.armed = False
        return self

    def _fire(self, signum, frame):
        raise _OutOfTime()

    def __exit__(self, *exc):
        if self.armed:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self.old)
        return False


def _where(exc):
    """file:line of the innermost frame inside the package that raised, or the innermost frame."""
    frames = traceback.extract_tb(exc.__traceback__)
    inside = [fr for fr in frames if "thickflow_events" in fr.filename]
    fr = (inside or frames or [None])[-1]
    if fr is None:
        return "?"
    return f"{fr.filename.rsplit('/', 1)[-1]}:{fr.lineno}"


def _brief(value):
    """An exact number as text, or its float value when it is too long to read (or to print)."""
    try:
        text = str(value)
    except ValueError:                                     # more digits than Python prints
        return f"{float(value):.17g} (about)"
    return text if len(text) <= 60 else f"{float(value):.17g} (about)"


def _short(text, n=220):
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[: n - 3] + "..."


def _build_sim(tfe, scen):
    """The Simulation of a scenario dict (exact or floated)."""
    return tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"])


def run_mode(tfe, scen, *, until=None, event_cap=EVENT_CAP, same_time_cap=SAME_TIME_CAP,
             budget=20.0, check_mass=None):
    """Run one scenario (exact or floated) and return its outcome as a dict.

    The run goes to ``until`` (default: the scenario's horizon) or stops after ``event_cap``
    events, whichever comes first. Keys: ``status`` ('ok', 'unsupported', 'hang': no progress at
    one time, 'slow': the wall-clock budget ran out while the run still made progress, 'internal'),
    ``message``, ``time`` (reached), ``events``, ``capped`` (the cap stopped it), ``profiles``
    (``(r, h)`` at the end when ok), and for exact runs ``mass_error`` (the first failure of
    ``mass() + outflow() - mass(t=0) == inflow_mass()`` as a message, None when it holds; it is
    checked after each of the first 16 events, after every 16th, and at the end).
    """
    exact = isinstance(scen["horizon"], Fraction)
    if check_mass is None:
        check_mass = exact
    target = scen["horizon"] if until is None else until
    out = {"status": "ok", "message": "", "time": None, "events": 0, "capped": False,
           "profiles": None, "mass_error": None}
    sim = None
    phase = "construction"
    try:
        with _Budget(budget):
            started = _time.perf_counter()
            sim = _build_sim(tfe, scen)
            mass0 = sim.mass()
            phase = "run"

            def balance(when):
                if out["mass_error"] is None:
                    lhs = sim.mass() + sim.outflow() - mass0
                    rhs = sim.inflow_mass()
                    if lhs != rhs:
                        out["mass_error"] = (f"{when}, t = {_brief(sim.time)}: mass + outflow - mass(0) = "
                                             f"{_brief(lhs)} but inflow_mass = {_brief(rhs)} "
                                             f"(off by {_brief(lhs - rhs)})")

            run_t, run_n = None, 0
            scale = abs(float(target)) if not exact else 0.0
            while True:
                if out["events"] >= event_cap:
                    out["capped"] = True
                    nxt = sim.next_event_time()       # stop between two events, not at one: the
                    if nxt is not None and nxt > sim.time:   # float run stops at the same time then
                        sim.run_until((sim.time + nxt) / 2)
                    break
                nxt = sim.next_event_time()
                if nxt is None or nxt > target:
                    if sim.time < target:
                        sim.run_until(target)
                    break
                ev = sim.step()
                if ev is None:
                    continue
                out["events"] += 1
                t = ev.time
                same = (t == run_t) if exact else (
                    run_t is not None and abs(t - run_t) <= 1e-12 * max(abs(t), scale, 1e-300))
                if same:
                    run_n += 1
                    if run_n > same_time_cap:
                        out.update(status="hang", message=(
                            f"more than {same_time_cap} events at t = {_brief(t)} (last: {ev.kind.value} "
                            f"at x = {_brief(ev.x)}) after {out['events']} events"))
                        break
                else:
                    run_t, run_n = t, 1
                if check_mass and (out["events"] <= 16 or out["events"] % 16 == 0):
                    balance(f"after event {out['events']} ({ev.kind.value})")
            if out["status"] == "ok":
                out["profiles"] = sim.profiles()
                if check_mass:
                    balance("at the end")
            out["seconds"] = _time.perf_counter() - started
    except _OutOfTime:
        out.update(status="slow", message=(
            f"wall-clock budget of {budget:g} s ran out during {phase} after {out['events']} "
            f"events, at t = {_brief(getattr(sim, 'time', None))}"))
    except tfe.UnsupportedRegimeError as exc:
        out.update(status="unsupported", message=_short(f"{phase}: {exc}"))
    except Exception as exc:                               # any other exception is a bug
        out.update(status="internal", error=type(exc).__name__, message=_short(
            f"{type(exc).__name__} during {phase} ({_where(exc)}) after {out['events']} events: {exc}"))
    if sim is not None:
        try:
            out["time"] = sim.time
        except Exception:                                  # pragma: no cover - a broken sim
            pass
    return out


CATEGORIES = {
    "float_refuses": "float refuses what exact runs",
    "float_mismatch": "float profile mismatch",
    "mass_broken": "mass balance broken",
}


def run_pair(tfe, seed, *, event_cap=EVENT_CAP, budget=20.0, scen=None):
    """Play ``scenario(seed)`` exact, then as floats, and compare; returns a plain dict.

    Keys: ``seed``, ``label``, ``exact`` and ``float`` (outcomes of ``run_mode`` without the
    profiles), ``rel_r`` and ``rel_h`` (relative L1 distances at the exact run's final time, when
    both ran), and ``failures``: a dict from the keys of ``CATEGORIES`` to a one-line message.

    When the exact run is ok, the float run goes to the time the exact run reached, with an
    allowance of 4 times its events plus 100; needing more counts as a hang. Otherwise the float
    run goes to the horizon or the event cap on its own.
    """
    scen = scenario(seed, tfe) if scen is None else scen
    ex = run_mode(tfe, scen, event_cap=event_cap, budget=budget)
    fl_scen = floated(scen)
    res = {"seed": seed, "label": scen["label"], "failures": {}, "rel_r": None, "rel_h": None}
    if ex["status"] == "ok":
        t_end = ex["time"]
        fl = run_mode(tfe, fl_scen, until=float(t_end), event_cap=4 * ex["events"] + 100,
                      budget=budget)
        if fl["status"] == "ok" and fl["capped"]:
            fl.update(status="hang", message=(
                f"float run needed more than {fl['events']} events to reach t = {float(t_end):.17g} "
                f"(exact: {ex['events']})"))
        if fl["status"] != "ok":
            res["failures"]["float_refuses"] = f"float {fl['status']}: {fl['message']}"
        else:
            far = scen["kwargs"].get("far")
            extra = [scen["kwargs"]["pile"][0][0]] if "pile" in scen["kwargs"] else []
            try:
                v, v_u, _ = scen["model"]
                rel_r, rel_h = relative_l1(*fl["profiles"], *ex["profiles"],
                                           left=None if far is None else far.at, extra=extra,
                                           k=v_u / (v + v_u))
            except Exception as exc:
                rel_r = rel_h = math.inf
                res["failures"]["float_mismatch"] = _short(
                    f"profiles not comparable: {type(exc).__name__}: {exc}")
            res["rel_r"], res["rel_h"] = rel_r, rel_h
            if max(rel_r, rel_h) > TOLERANCE and "float_mismatch" not in res["failures"]:
                res["failures"]["float_mismatch"] = (
                    f"at t = {float(t_end):.6g} after {ex['events']} events: relative L1 "
                    f"r {rel_r:.3g}, h {rel_h:.3g}")
    else:
        fl = run_mode(tfe, fl_scen, event_cap=event_cap, budget=budget)
    if ex["mass_error"]:
        res["failures"]["mass_broken"] = _short(ex["mass_error"], 300)
    for key, o in (("exact", ex), ("float", fl)):
        o = dict(o)
        o.pop("profiles", None)
        if o.get("time") is not None:
            o["time"] = _brief(o["time"])
        res[key] = o
    return res


def tally(results):
    """Counts per mode and status, and per failure category, over results of ``run_pair``."""
    counts = {"exact": {}, "float": {}, "pair": {k: 0 for k in CATEGORIES}}
    for res in results:
        for mode in ("exact", "float"):
            st = res[mode]["status"]
            counts[mode][st] = counts[mode].get(st, 0) + 1
        for k in res["failures"]:
            counts["pair"][k] += 1
    return counts
