"""Figures drawn from the engine's exact data: the paper's Figs. 1-3, space-time diagrams, layers.

Needs matplotlib (``pip install 'thickflow_events[plot]'``). The core package never imports it:
this module imports it only inside the drawing functions. Each drawing function returns its
Figure; save it with ``fig.savefig(path)`` or ``save``. Where the figure comes from:

- if the program has imported ``matplotlib.pyplot`` (``import matplotlib.pyplot as plt``), the
  figure is made by ``plt.figure``, so ``plt.show()`` shows it like any pyplot figure (and
  ``plt.close(fig)`` frees it);
- otherwise it is a bare ``matplotlib.figure.Figure``: no pyplot, no global state, no display
  needed (PNG goes through Agg), which suits scripts that only save files and servers.

In a notebook, run ``%matplotlib inline`` once so that a returned Figure shows. Legends stand
outside the axes, right of them, so that they never cover the data (``ax.legend(...)`` moves one);
given an ``ax`` of your own, the legend is placed inside it where it covers the least.

What is drawn is the engine's data, exactly, converted to float only at the last step:

- profiles are the exact ``PiecewiseLinear`` functions of ``sim.profiles()``, drawn through their
  own vertices (``polyline``), never sampled on a grid;
- characteristics are straight segments between their exact end points (``break_paths``), and the
  front, tail and wall are polylines through their exact vertices (``boundary_paths``);
- rolling zones are trapezoids between consecutive events (``record_spacetime``): between events
  every boundary moves straight, so two samples of ``sim.zones()`` per interval fix them exactly.

The paper's closed forms (``thickflow_events.analytic``) are used only for overlays that say so in
their labels.

Examples
--------
>>> from fractions import Fraction
>>> import thickflow_events as tfe
>>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, history=True)
>>> rec = record_spacetime(sim, events=3)          # up to t_3, the second stall
>>> [(p.family, p.t0, p.x0, p.t1, p.x1) for p in rec.breaks if p.absorbed]
[('uphill', Fraction(26, 3), Fraction(-13, 5), Fraction(169, 15), Fraction(0, 1)), ('downhill', Fraction(169, 15), Fraction(0, 1), Fraction(143, 5), Fraction(-26, 5))]
>>> fig = spacetime(rec)
>>> sorted(line.get_gid() for line in fig.axes[0].lines)
['downhill', 'front', 'uphill', 'wall']
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Iterable, Sequence

from . import laws
from .engine import EventKind, Simulation
from .model import ThickFlow
from .numbers import Number, Value
from .piecewise import PiecewiseLinear
from .stratigraphy import stratigraphy

if TYPE_CHECKING:
    import os

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .family import BoundaryPath, BreakPath

__all__ = [
    "figure1", "figure2", "figure3", "spacetime", "profiles_at", "layers_figure", "save",
    "record_spacetime", "SpaceTime", "ZonePatch", "break_paths", "boundary_paths", "polyline",
    "slope_runs", "stage_times", "require_matplotlib", "INSTALL_HINT",
]

INSTALL_HINT = "pip install 'thickflow_events[plot]'"
"""What to run when matplotlib is missing."""

_STALL_KINDS = (EventKind.FRONT_A_TO_B, EventKind.DOWNHILL_AT_FRONT)
_STYLE: dict[str, dict[str, Any]] = {
    "uphill": {"color": "tab:red", "linestyle": "-", "linewidth": 1.0},
    "downhill": {"color": "tab:blue", "linestyle": "--", "linewidth": 1.0},
    "front": {"color": "black", "linestyle": "-", "linewidth": 2.0},
    "tail": {"color": "black", "linestyle": "-.", "linewidth": 2.0},
    "wall": {"color": "0.4", "linestyle": "-", "linewidth": 3.0},
    "edge": {"color": "tab:brown", "linestyle": ":", "linewidth": 3.0},
    "closed": {"color": "0.2", "linestyle": "-", "linewidth": 3.0},
    "cliff": {"color": "tab:brown", "linestyle": "-", "linewidth": 3.0},
    "step": {"color": "black", "linestyle": "--", "linewidth": 2.0},
}
_LABEL = {
    "uphill": "uphill break, speed +v_u\n(breaks of r and h)",
    "downhill": "downhill break, speed -v\n(break of r only)",
    "front": "front",
    "tail": "tail",
    "wall": "inflow wall",
    "edge": "open edge (grains spill)",
    "closed": "closed wall",
    "cliff": "foot of a cliff (grains stopped)",
    "step": "edge carrying a step of h",
}


def require_matplotlib() -> type[Figure]:
    """Import matplotlib and return its ``Figure`` class.

    Returns
    -------
    type
        ``matplotlib.figure.Figure``.

    Raises
    ------
    ImportError
        matplotlib is not installed; the message says how to install it.

    Examples
    --------
    >>> require_matplotlib().__name__
    'Figure'
    """
    try:
        import matplotlib  # noqa: F401
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - exercised through the CLI test
        raise ImportError(f"plotting needs matplotlib; install it with: {INSTALL_HINT}") from exc
    return Figure


# --- exact data ---------------------------------------------------------------------------------

def polyline(f: PiecewiseLinear, a: Value, b: Value) -> tuple[list[Any], list[Any]]:
    """The exact vertices of a piecewise-linear function on [a, b], for drawing.

    Both one-sided values appear at a jump (two vertices with the same x). No sampling: straight
    lines between these vertices are exactly ``f``.

    Parameters
    ----------
    f : PiecewiseLinear
        The function.
    a, b : number
        The interval, ``a < b``.

    Returns
    -------
    tuple of list
        ``(xs, ys)``, exact for an exact function.

    Raises
    ------
    ValueError
        ``a >= b``.

    Notes
    -----
    Runtime complexity: O(n).

    Examples
    --------
    >>> from thickflow_events import PiecewiseLinear
    >>> f = PiecewiseLinear([(-2, 0), (-1, 1, 3), (0, 4)])
    >>> polyline(f, -3, 0)
    ([-3, -2, -1, -1, 0], [0, 0, 1, 3, 4])
    """
    if not a < b:
        raise ValueError(f"the interval [a, b] must have a < b (got a = {a!r}, b = {b!r})")
    xs, ys = [a], [f.right(a)]
    for x, yl, yr in f.points:
        if a < x < b:
            xs.append(x)
            ys.append(yl)
            if yr != yl:
                xs.append(x)
                ys.append(yr)
    xs.append(b)
    ys.append(f.left(b))
    return xs, ys


def _need_history(sim, what):
    """Raise ValueError when the run keeps no history (``what`` names what needs it)."""
    if getattr(sim, "history", None) is None:
        raise ValueError(f"{what} need the run's history: build the simulation with "
                         f"Simulation(model, r0=..., history=True)")


def break_paths(sim: Simulation) -> list[BreakPath]:
    """The paths of every break so far, as ``sim.break_paths()`` gives them.

    Parameters
    ----------
    sim : Simulation
        A run built with ``history=True``.

    Returns
    -------
    list
        Records with ``family`` ('uphill' or 'downhill'), ``t0, x0, t1, x1`` (the exact end points)
        and ``absorbed``; a break still in flight ends at ``sim.time`` with ``absorbed=False``.
        Sorted by (t0, x0, family).

    Raises
    ------
    ValueError
        The simulation does not keep its history.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, history=True)
    >>> _ = sim.run_until(10)
    >>> [(p.family, p.t0, p.x0, p.t1, p.x1, p.absorbed) for p in break_paths(sim)]
    [('uphill', Fraction(26, 3), Fraction(-13, 5), Fraction(10, 1), Fraction(-19, 15), False)]
    """
    _need_history(sim, "break paths")
    return sorted(sim.break_paths(), key=lambda p: (p.t0, p.x0, p.family))


def boundary_paths(sim: Simulation) -> list[BoundaryPath]:
    """The paths of the zones' boundaries so far, as ``sim.boundary_paths()`` gives them.

    Parameters
    ----------
    sim : Simulation
        A run built with ``history=True``.

    Returns
    -------
    list
        Records with ``kind`` ('front', 'tail' or 'wall') and ``points``, the exact ``(t, x)``
        vertices of a polyline. Sorted by (kind, first vertex).

    Raises
    ------
    ValueError
        The simulation does not keep its history.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, history=True)
    >>> _ = sim.run_until(10)
    >>> [(p.kind, [tuple(map(str, q)) for q in p.points]) for p in boundary_paths(sim)]
    [('front', [('0', '0'), ('26/3', '-13/5'), ('10', '-319/115')]), ('wall', [('0', '0'), ('10', '0')])]
    """
    _need_history(sim, "boundary paths")
    return sorted(sim.boundary_paths(), key=lambda b: (b.kind, b.points[0]))


@dataclass(frozen=True, slots=True)
class ZonePatch:
    """One rolling zone between two consecutive event times, exactly.

    The trapezoid with corners ``(low0, t0), (high0, t0), (high1, t1), (low1, t1)``: between events
    every boundary moves straight.

    Attributes
    ----------
    t0, t1 : number
        The two event times.
    low0, high0 : number
        The zone's lower and upper edge at t0.
    low1, high1 : number
        The same at t1.

    Examples
    --------
    >>> ZonePatch(0, 1, -1, 0, -2, 0).low1
    -2
    """

    t0: Any
    t1: Any
    low0: Any
    high0: Any
    low1: Any
    high1: Any


@dataclass(frozen=True)
class SpaceTime:
    """Everything a space-time diagram draws, exactly; recorded by ``record_spacetime``.

    Attributes
    ----------
    model : ThickFlow
        The run's model.
    t_start, t_end : number
        The time span of the recorded zones.
    zones : list of ZonePatch
        The trapezoids of the rolling zones from ``t_start`` to ``t_end``.
    breaks : list
        ``break_paths`` of the run.
    boundaries : list
        ``boundary_paths`` of the run.
    events : list of Event
        The events processed while recording.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, history=True)
    >>> rec = record_spacetime(sim, Fraction(10))
    >>> rec.t_start, rec.t_end, len(rec.zones), [e.kind.value for e in rec.events]
    (Fraction(0, 1), Fraction(10, 1), 2, ['front_A_to_B'])
    """

    model: ThickFlow
    t_start: Any
    t_end: Any
    zones: tuple
    breaks: tuple
    boundaries: tuple
    events: tuple


def record_spacetime(sim: Simulation, until: Number | None = None, *, events: int | None = None) -> SpaceTime:
    """Advance a simulation and record its space-time diagram, exactly.

    Between consecutive events every boundary moves straight, so the rolling zones ``sim.zones()``
    sampled at 1/3 and 2/3 of each interval give each zone's trapezoid exactly (extrapolated
    linearly to both ends). This is generic over whatever zones the engine reports. Zones are
    recorded from ``sim.time`` at the call on; the breaks and boundaries cover the whole history.

    Parameters
    ----------
    sim : Simulation
        A run built with ``history=True``; it is advanced.
    until : number, optional
        The time to record to.
    events : int, optional
        Instead of ``until``: a number of events, stopping at the last one's time (events at the
        same time are processed together, so a tie can add a few).

    Returns
    -------
    SpaceTime
        The zones, breaks, boundaries and events.

    Raises
    ------
    ValueError
        Neither or both of ``until`` and ``events``, or a run without history.
    TypeError
        A float time in an exact run.

    Notes
    -----
    Runtime complexity: O(E n) for E events and n live breaks.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, history=True)
    >>> rec = record_spacetime(sim, Fraction(10))
    >>> [(str(z.t0), str(z.t1), str(z.low0), str(z.low1)) for z in rec.zones]
    [('0', '26/3', '0', '-13/5'), ('26/3', '10', '-13/5', '-319/115')]
    """
    _need_history(sim, "space-time diagrams")
    if (until is None) == (events is None):
        raise ValueError("give exactly one of until (a time) or events (a number of events)")
    if events is not None and (isinstance(events, bool) or not isinstance(events, int) or events < 0):
        raise ValueError(f"events must be a whole number >= 0 (got {events!r})")
    if until is not None:
        until = sim.model.number(until, "until")
        if until < sim.time:
            raise ValueError(f"until ({until}) is before the current time ({sim.time}); "
                             f"time only moves forward: pass until >= {sim.time}")
    t_start = sim.time
    patches: list[ZonePatch]
    done: list[Any]
    patches, done = [], []
    while True:
        nxt = sim.next_event_time()
        if events is not None:
            if len(done) >= events or nxt is None:
                break
            t_b, take = nxt, True
        else:
            take = nxt is not None and nxt <= until
            t_b = nxt if take else until
        t_a = sim.time
        if t_b > t_a:
            d = t_b - t_a
            sim.run_until(t_a + d / 3)
            z1 = sim.zones()
            sim.run_until(t_a + 2 * d / 3)
            z2 = sim.zones()
            for (l1, h1), (l2, h2) in zip(z1, z2):
                patches.append(ZonePatch(t_a, t_b, 2 * l1 - l2, 2 * h1 - h2, 2 * l2 - l1, 2 * h2 - h1))
        if not take:
            sim.run_until(until)                   # type: ignore[arg-type]  # not None without events
            break
        done += sim.run_until(t_b)       # every event at t_b (ties are processed together)
    return SpaceTime(sim.model, t_start, sim.time, tuple(patches), tuple(break_paths(sim)),
                     tuple(boundary_paths(sim)), tuple(done))


def stage_times(model: ThickFlow, r0: Number, period: int = 1) -> list[Value]:
    """The five times of the stages (a)-(e) of the paper's Fig. 1 for one period, from the engine.

    With the engine's event times t_{2m-2}, t_{2m-1}, t_{2m}, t_{2m+1} (t_0 = 0): (a) the middle of
    (t_{2m-2}, t_{2m-1}); (b) t_{2m-1}, a stall; (c) the middle of (t_{2m-1}, t_{2m}); (d) t_{2m},
    the uphill break at the wall; (e) the middle of (t_{2m}, t_{2m+1}).

    Parameters
    ----------
    model : ThickFlow
        The parameters.
    r0 : number
        The constant inflow.
    period : int, optional
        The period m >= 1 (the paper shows m = 1).

    Returns
    -------
    list
        The five times, exact for an exact model.

    Raises
    ------
    ValueError
        ``period`` is not a whole number >= 1, or the run has fewer than ``2 period + 1`` events.

    Examples
    --------
    >>> from fractions import Fraction
    >>> stage_times(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), 1)
    [Fraction(13, 3), Fraction(26, 3), Fraction(299, 30), Fraction(169, 15), Fraction(299, 15)]
    """
    if isinstance(period, bool) or not isinstance(period, int) or period < 1:
        raise ValueError(f"period must be a whole number >= 1 (got {period!r})")
    probe = Simulation(model, r0=r0)
    evs = probe.run_events(2 * period + 1)
    if len(evs) < 2 * period + 1:
        raise ValueError(f"the run has only {len(evs)} events; period {period} needs {2 * period + 1}")
    t = [model.zero] + [ev.time for ev in evs]
    t0, t1, t2, t3 = t[2 * period - 2], t[2 * period - 1], t[2 * period], t[2 * period + 1]
    return [(t0 + t1) / 2, t1, (t1 + t2) / 2, t2, (t2 + t3) / 2]


def _zone_slopes(sim):
    """The distinct slopes of h on the pile [front, 0] now, from the wall down (exact)."""
    h = sim.profiles()[1]
    lo, hi = sim.front, sim.model.zero
    if not lo < hi:
        return []
    xs, ys = polyline(h, lo, hi)
    out = []
    for i in range(len(xs) - 1, 0, -1):
        dx = xs[i] - xs[i - 1]
        if dx > 0:
            s = (ys[i] - ys[i - 1]) / dx
            if not out or not _same(out[-1], s, sim.exact):
                out.append(s)
    return out


def _same(a, b, exact):
    """Equal slopes: exactly in an exact run, within 1e-9 relative otherwise."""
    return a == b if exact else abs(a - b) <= 1e-9 * (1 + abs(a) + abs(b))


def slope_runs(model: ThickFlow, r0: Number,
               periods: int = 6) -> tuple[list[tuple[Value, Value, Value]], list[tuple[Value, Value]]]:
    """The slopes of h measured from the engine's profiles, as runs.

    Between consecutive events the slopes of h on the pile are constant; each interval's slopes are
    read from ``sim.profiles()`` at its middle, and a slope present in consecutive intervals is one
    run. Runs up to t_{2N} (N = ``periods``).

    Parameters
    ----------
    model : ThickFlow
        The parameters.
    r0 : number
        The constant inflow.
    periods : int, optional
        N, the number of periods.

    Returns
    -------
    tuple of list
        ``(runs, two)``: the runs ``(slope, t_start, t_end)``, and the intervals
        ``(t_start, t_end)`` where h has two slopes (t_{2m-1} < t < t_{2m} in the paper's problem).

    Raises
    ------
    ValueError
        ``periods`` is not a whole number >= 1.

    Examples
    --------
    >>> from fractions import Fraction
    >>> runs, two = slope_runs(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), 1, periods=2)
    >>> [(str(s), str(a), str(b)) for s, a, b in runs]      # eq. (12): m = 1 on (0, t_2), ...
    [('5/13', '0', '169/15'), ('23/52', '26/3', '169/5'), ('6/13', '143/5', '169/5')]
    >>> [(str(a), str(b)) for a, b in two]
    [('26/3', '169/15'), ('143/5', '169/5')]
    """
    if isinstance(periods, bool) or not isinstance(periods, int) or periods < 1:
        raise ValueError(f"periods must be a whole number >= 1 (got {periods!r})")
    sim = Simulation(model, r0=r0)
    open_runs: list[list[Any]]
    runs: list[tuple[Any, ...]]
    two: list[tuple[Any, Any]]
    open_runs, runs, two = [], [], []
    while sim.event_count < 2 * periods:
        t_a, t_b = sim.time, sim.next_event_time()
        if t_b is None:
            break
        if t_b > t_a:
            sim.run_until((t_a + t_b) / 2)
            slopes = _zone_slopes(sim)
            if len(slopes) > 1:
                two.append((t_a, t_b))
            still = []
            for run in open_runs:
                if any(_same(run[0], s, sim.exact) for s in slopes):
                    run[2] = t_b
                    still.append(run)
                else:
                    runs.append(tuple(run))
            for s in slopes:
                if not any(_same(run[0], s, sim.exact) for run in still):
                    still.append([s, t_a, t_b])
            open_runs = still
        sim.run_until(t_b)
    runs += [tuple(run) for run in open_runs]
    runs.sort(key=lambda run: (run[1], run[2]))
    return runs, two


# --- drawing --------------------------------------------------------------------------------------

def _new_figure(figsize: tuple[float, float]) -> Figure:
    """A constrained-layout figure: pyplot's when the program uses pyplot (so that ``plt.show()``
    shows it), a bare Figure otherwise."""
    import sys
    Figure = require_matplotlib()
    if "matplotlib.pyplot" in sys.modules:
        import matplotlib.pyplot as plt
        return plt.figure(figsize=figsize, layout="constrained")
    return Figure(figsize=figsize, layout="constrained")


def _axes(ax: Any, figsize: tuple[float, float]) -> tuple[Figure, Any]:
    """The figure and axes to draw on: the caller's ``ax`` and its figure, or a new figure of
    ``figsize`` with one axes.
    """
    require_matplotlib()
    if ax is not None:
        return ax.figure, ax
    fig = _new_figure(figsize)
    return fig, fig.add_subplot()


def _legend(ax, owned, gap=0.02):
    """The legend of ``ax``: outside the axes, right of them (``gap`` of the axes' width away), on a
    figure of our own; inside where it covers the least on the caller's axes."""
    if owned:
        ax.legend(loc="upper left", bbox_to_anchor=(1 + gap, 1.0), borderaxespad=0.0, fontsize="small")
    else:
        ax.legend(loc="best", fontsize="small")


def _f(values):
    """The values as floats (for matplotlib)."""
    return [float(v) for v in values]


def spacetime(source: Simulation | SpaceTime, until: Number | None = None, *, events: int | None = None,
              ax: Axes | None = None, shade: bool = True, show_breaks: bool = True,
              show_boundaries: bool = True, mark_events: bool = False, transpose: bool = False,
              title: str | None = None, figsize: tuple[float, float] = (6.4, 4.8)) -> Figure:
    """A space-time diagram of any run.

    Rolling zones are shaded, static regions blank, the breaks and the boundaries drawn as exact
    straight segments. x is horizontal (the front on the left, the wall at x = 0 on the right) and t
    vertical. Styles (and the ``gid`` of each line, for tests): uphill breaks solid (``'uphill'``),
    downhill breaks dashed (``'downhill'``), the front thick black (``'front'``), tails dash-dot
    (``'tail'``), the wall grey (``'wall'``); the zones are one PolyCollection (``'zones'``); with
    ``mark_events`` the events are dots (``'events'``). Breaks of zero length (emitted at the last
    instant) are not drawn.

    Parameters
    ----------
    source : SpaceTime, Simulation or callable
        A ``SpaceTime`` (from ``record_spacetime``), a ``Simulation`` built with ``history=True``
        (recorded here with ``until`` or ``events``; it is advanced), or a callable returning a fresh
        such Simulation.
    until, events : optional
        What to record when ``source`` is not a ``SpaceTime`` (see ``record_spacetime``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new Figure otherwise.
    shade, show_breaks, show_boundaries, mark_events : bool, optional
        What to draw.
    transpose : bool, optional
        Put t horizontal and x vertical.
    title : str, optional
        The axes' title.
    figsize : tuple, optional
        The size of a new Figure, in inches.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ImportError
        matplotlib is not installed.

    Notes
    -----
    Runtime complexity: O(E n) to record E events with n live breaks, plus the drawing.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> m = tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))
    >>> fig = spacetime(lambda: tfe.Simulation(m, r0=1, history=True), until=Fraction(30), mark_events=True)
    >>> sorted(str(a.get_gid()) for a in fig.axes[0].get_children() if a.get_gid())
    ['downhill', 'events', 'front', 'uphill', 'uphill', 'wall', 'zones']
    """
    if isinstance(source, SpaceTime):
        if until is not None or events is not None:
            raise ValueError("a SpaceTime is already recorded: until and events apply to a Simulation")
        rec = source
    else:
        sim = source() if callable(source) and not isinstance(source, Simulation) else source
        if not isinstance(sim, Simulation):
            raise TypeError(f"source must be a SpaceTime, a Simulation or a function returning one "
                            f"(got {source!r})")
        rec = record_spacetime(sim, until, events=events)
    owned = ax is None
    fig, ax = _axes(ax, figsize)
    from matplotlib.collections import PolyCollection

    def xy(xs, ts):
        return (_f(ts), _f(xs)) if transpose else (_f(xs), _f(ts))

    seen = set()

    def label(kind):
        if kind in seen:
            return "_nolegend_"
        seen.add(kind)
        return _LABEL.get(kind, kind)

    if shade and rec.zones:
        polys = []
        for z in rec.zones:
            xs, ts = xy([z.low0, z.high0, z.high1, z.low1], [z.t0, z.t0, z.t1, z.t1])
            polys.append(list(zip(xs, ts)))
        ax.add_collection(PolyCollection(polys, facecolor="tab:orange", alpha=0.25, edgecolor="none",
                                         gid="zones", label="rolling zone (r > 0)"))
    if show_breaks:
        for p in rec.breaks:
            if p.t1 == p.t0:
                continue
            style = _STYLE.get(p.family, _STYLE["uphill"])
            ax.plot(*xy([p.x0, p.x1], [p.t0, p.t1]), gid=p.family, label=label(p.family), **style)
    if show_boundaries:
        for b in rec.boundaries:
            if len(b.points) < 2:
                continue
            ts, xs = zip(*b.points)
            ax.plot(*xy(xs, ts), gid=b.kind, label=label(b.kind), zorder=3, **_STYLE.get(b.kind, _STYLE["front"]))
    if mark_events and rec.events:
        ax.plot(*xy([e.x for e in rec.events], [e.time for e in rec.events]), linestyle="none",
                marker="o", markersize=3, color="black", gid="events", label="events")
    xs_all = [z.low0 for z in rec.zones] + [z.low1 for z in rec.zones]
    xs_all += [x for p in rec.breaks for x in (p.x0, p.x1)]
    xs_all += [x for b in rec.boundaries for _, x in b.points]
    x_lo = float(min(xs_all, default=-1))
    x_hi = float(max(xs_all + [rec.model.zero]))
    pad = 0.03 * (x_hi - x_lo or 1)
    t_lo, t_hi = float(rec.t_start), float(rec.t_end)
    t_hi = t_hi + 0.03 * (t_hi - t_lo) if t_hi > t_lo else t_lo + 1.0
    x_lim, t_lim = (x_lo - pad, x_hi + pad), (t_lo, t_hi)
    if transpose:
        ax.set_xlim(*t_lim)
        ax.set_ylim(*x_lim)
        ax.set_xlabel("t")
        ax.set_ylabel("x")
    else:
        ax.set_xlim(*x_lim)
        ax.set_ylim(*t_lim)
        ax.set_xlabel("x")
        ax.set_ylabel("t")
    if title:
        ax.set_title(title)
    _legend(ax, owned)
    return fig


def figure2(model: ThickFlow, r0: Number, periods: int = 4, *, ax: Axes | None = None, shade: bool = False,
            transpose: bool = False, figsize: tuple[float, float] = (6.4, 5.2)) -> Figure:
    """The paper's Fig. 2: the space-time diagram of the pouring problem, from the engine's events.

    Runs to t_{2N+1} (N = ``periods``; the stall x_{N+1}) and draws the front's path, the uphill
    breaks ``x = v_u (t - t_{2m})`` as solid lines and the downhill breaks ``x = -v (t - t_{2m})`` as
    dashed lines, each a straight segment between its exact end points (emission and absorption
    events), and marks the stall points ``x_m = -m lambda`` (``gid='stalls'``). The paper's caption
    swaps the two families; its text, eq. (9) and the engine agree on the assignment drawn here
    (docs/model.md §4).

    Parameters
    ----------
    model : ThickFlow
        The parameters.
    r0 : number
        The constant inflow.
    periods : int, optional
        N.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new Figure otherwise.
    shade : bool, optional
        Shade the rolling zone too.
    transpose : bool, optional
        Put t horizontal and x vertical (the front is then the "lower segmented line" of the
        caption).
    figsize : tuple, optional
        The size of a new Figure, in inches.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ImportError
        matplotlib is not installed.

    Examples
    --------
    >>> from fractions import Fraction
    >>> fig = figure2(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), 1, periods=2)
    >>> sorted({line.get_gid() for line in fig.axes[0].lines})
    ['downhill', 'front', 'stall guide', 'stalls', 'uphill', 'wall']
    """
    if isinstance(periods, bool) or not isinstance(periods, int) or periods < 1:
        raise ValueError(f"periods must be a whole number >= 1 (got {periods!r})")
    sim = Simulation(model, r0=r0, history=True)
    rec = record_spacetime(sim, events=2 * periods + 1)
    ax_given = ax
    fig = spacetime(rec, ax=ax, shade=shade, transpose=transpose, figsize=figsize,
                    title=f"Fig. 2: v/v_u = {float(laws.speed_ratio(model)):.3g}, r0 = {float(sim.r0())}")
    ax = fig.axes[0] if ax is None else ax
    stalls = [e for e in rec.events if e.kind in _STALL_KINDS]
    xs, ts = _f(e.x for e in stalls), _f(e.time for e in stalls)
    pts = (ts, xs) if transpose else (xs, ts)
    ax.plot(*pts, linestyle="none", marker="o", markersize=5, color="black", gid="stalls",
            label="stalls x_m = -m lambda", zorder=4)
    guide = ax.axhline if transpose else ax.axvline
    for x in xs:       # the stall positions are periodic: x_m = -m lambda
        guide(x, color="0.6", linestyle=":", linewidth=0.8, gid="stall guide", zorder=0)
    # The labels x_m are tick labels of a second axis along the stall positions (on top, or on the
    # right when transposed), every k-th one so that neighbours never overlap: the layout makes
    # room for them, so none is clipped or lies on the data.
    side = ax.secondary_yaxis("right") if transpose else ax.secondary_xaxis("top")
    side.set_gid("stall labels")
    bbox = ax.get_position()
    fig_w, fig_h = ax.figure.get_size_inches()     # type: ignore[union-attr]  # a Figure, or a SubFigure's
    room = (bbox.height * fig_h if transpose else bbox.width * fig_w) * 72      # points along the axis
    per_label = 14 if transpose else 10 + 5 * len(str(len(xs)))                 # points one label needs
    step = max(1, -(-len(xs) * per_label // max(int(room), 1)))
    shown = list(range(0, len(xs), step))
    axis = side.yaxis if transpose else side.xaxis
    axis.set_ticks([xs[i] for i in shown], [f"$x_{{{i + 1}}}$" for i in shown])
    axis.set_tick_params(labelsize=8, length=3)
    _legend(ax, ax_given is None, gap=0.1 if transpose else 0.02)    # clear of the labels on the right
    return fig


def _draw_profiles(ax, r, h, a, b, *, color_r="tab:blue", color_h="tab:brown", label=None):
    """Draw h and r on [a, b] through their exact vertices."""
    hx, hy = polyline(h, a, b)
    rx, ry = polyline(r, a, b)
    ax.plot(_f(hx), _f(hy), color=color_h, linestyle="-", gid="h",
            label="h (static)" if label is None else f"h, {label}")
    ax.plot(_f(rx), _f(ry), color=color_r, linestyle="--", gid="r",
            label="r (rolling)" if label is None else f"r, {label}")


def figure1(model: ThickFlow, r0: Number, *, period: int = 1, figsize: tuple[float, float] = (6.4, 9.0)) -> Figure:
    """The paper's Fig. 1: the exact profiles r and h at the five stages (a)-(e) of one period.

    For period m (the paper shows m = 1): (a) t_{2m-2} < t < t_{2m-1}, (b) t = t_{2m-1} (a stall),
    (c) t_{2m-1} < t < t_{2m} (the break of r and h moves uphill), (d) t = t_{2m} (it reaches the
    wall), (e) t_{2m} < t < t_{2m+1} (the break of r alone moves downhill). The times are the
    engine's own event times (``stage_times``); the profiles are ``sim.profiles()`` then, drawn
    through their exact vertices. One panel per stage, h solid (``gid='h'``) and r dashed
    (``gid='r'``).

    Parameters
    ----------
    model : ThickFlow
        The parameters.
    r0 : number
        The constant inflow.
    period : int, optional
        The period m >= 1.
    figsize : tuple, optional
        The size of the Figure, in inches.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, five panels.

    Raises
    ------
    ImportError
        matplotlib is not installed.

    Examples
    --------
    >>> from fractions import Fraction
    >>> fig = figure1(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), 1)
    >>> len(fig.axes), sorted({line.get_gid() for line in fig.axes[0].lines})
    (5, ['h', 'r'])
    """
    require_matplotlib()
    times = stage_times(model, r0, period)
    sim = Simulation(model, r0=r0)
    profiles: list[tuple[Any, Any, PiecewiseLinear, PiecewiseLinear]] = []
    for t in times:
        sim.run_until(t)
        profiles.append((sim.time, sim.front, *sim.profiles()))
    x_lo = min(front for _, front, _, _ in profiles)
    a = x_lo - (model.zero - x_lo) / 10
    zero = model.zero
    fig = _new_figure(figsize)
    axes = fig.subplots(5, 1, sharex=True, sharey=True)
    m = period
    names = [f"(a) $t_{{{2 * m - 2}}} < t < t_{{{2 * m - 1}}}$", f"(b) $t = t_{{{2 * m - 1}}}$",
             f"(c) $t_{{{2 * m - 1}}} < t < t_{{{2 * m}}}$", f"(d) $t = t_{{{2 * m}}}$",
             f"(e) $t_{{{2 * m}}} < t < t_{{{2 * m + 1}}}$"]
    for ax, name, (t, front, r, h) in zip(axes, names, profiles):
        _draw_profiles(ax, r, h, a, zero)
        ax.set_title(f"{name}: t = {float(t):.4g}, front at x = {float(front):.4g}", fontsize="small", loc="left")
        ax.set_ylabel("r, h")
    axes[0].legend(loc="upper left", fontsize="small")
    axes[-1].set_xlabel("x")
    fig.suptitle("Fig. 1: the profiles over one period (engine, exact)")
    return fig


def figure3(model: ThickFlow, r0: Number, periods: int = 6, *, ax: Axes | None = None, asymptote: bool = True,
            figsize: tuple[float, float] = (7.4, 4.2)) -> Figure:
    """The paper's Fig. 3: theta / theta_f against time, the slope of h measured from the engine.

    Each horizontal line (``gid='slope'``) is one slope of h on the pile, for as long as it lasts
    (``slope_runs``: t_{2m-3} < t < t_{2m} for eq. (12)'s theta_m); the intervals where h has two
    slopes (t_{2m-1} < t < t_{2m}) are shaded (``gid='two slopes'``). Up to t_{2N}, N =
    ``periods``. The repose slope theta_f (theta / theta_f = 1, ``gid='theta_f'``), which the
    slope approaches from below, is a dashed line; the paper's long-time law eq. (13) is overlaid,
    labelled as such (``gid='eq13'``; ``asymptote=False`` leaves it out).

    Parameters
    ----------
    model : ThickFlow
        The parameters.
    r0 : number
        The constant inflow.
    periods : int, optional
        N.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new Figure otherwise.
    asymptote : bool, optional
        Overlay the paper's long-time law, eq. (13), labelled as such (default True).
    figsize : tuple, optional
        The size of a new Figure, in inches.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ImportError
        matplotlib is not installed.

    Examples
    --------
    >>> from fractions import Fraction
    >>> fig = figure3(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), 1, periods=2)
    >>> sorted({str(a.get_gid()) for a in fig.axes[0].get_children() if a.get_gid()})
    ['eq13', 'slope', 'theta_f', 'two slopes']
    """
    owned = ax is None
    fig, ax = _axes(ax, figsize)
    runs, two = slope_runs(model, r0, periods)
    for i, (a, b) in enumerate(two):
        ax.axvspan(float(a), float(b), color="0.85", gid="two slopes",
                   label="h has two slopes" if i == 0 else "_nolegend_")
    for i, (s, a, b) in enumerate(runs):
        y = float(laws.relative_slope(model, s))
        ax.plot([float(a), float(b)], [y, y], color="black", linewidth=1.5, gid="slope",
                label="theta / theta_f (engine)" if i == 0 else "_nolegend_")
    t_end = float(max((b for _, _, b in runs), default=1))
    if asymptote:
        import numpy as np

        from .analytic import PouringSolution
        sol = PouringSolution.from_model(model, r0)      # type: ignore[arg-type]  # it refuses a Decimal
        ts = np.linspace(t_end / 50, t_end, 200)
        ax.plot(ts, [1 - float(laws.relative_slope(model, sol.slope_deficit_asymptotic(float(t)))) for t in ts],
                color="tab:green", linestyle=":", gid="eq13", label="eq. (13), long times (paper)")
    ax.axhline(1.0, color="tab:red", linestyle="--", linewidth=1.0, gid="theta_f",
               label="theta_f, the repose slope")
    ax.set_xlim(0, t_end)
    low = min((float(laws.relative_slope(model, s)) for s, _, _ in runs), default=0.0)
    ax.set_ylim(low - 0.05 * (1 - low), 1 + 0.05 * (1 - low))
    ax.set_xlabel("t")
    ax.set_ylabel("theta / theta_f")
    ax.set_title("Fig. 3: the slope relaxes to theta_f from below")
    _legend(ax, owned)
    return fig


def profiles_at(sim: Simulation, times: Iterable[Number], *, axes: Sequence[Axes] | None = None,
                figsize: tuple[float, float] = (6.4, 5.6)) -> Figure:
    """Draw r and h of a simulation at chosen times, advancing it through them in order.

    Two panels, h on top and r below, one line per time coloured along viridis (``gid='h'`` and
    ``gid='r'``), through the exact vertices of ``sim.profiles()``, on x from a little left of the
    lowest breakpoint to the wall.

    Parameters
    ----------
    sim : Simulation
        The run; it is advanced to the largest time.
    times : iterable of number
        Times ``>= sim.time`` (exact in an exact run).
    axes : pair of matplotlib.axes.Axes, optional
        Axes to draw into; a new Figure otherwise.
    figsize : tuple, optional
        The size of a new Figure, in inches.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ImportError
        matplotlib is not installed.
    TypeError, ValueError
        A float time in an exact run, or a time before ``sim.time``.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    >>> fig = profiles_at(sim, [Fraction(5), Fraction(10)])
    >>> len(fig.axes), [line.get_gid() for line in fig.axes[0].lines], sim.time
    (2, ['h', 'h'], Fraction(10, 1))
    """
    require_matplotlib()
    from matplotlib import colormaps
    model = sim.model
    ts = sorted(model.number(t, f"times[{i}]") for i, t in enumerate(times))
    if not ts:
        raise ValueError("times is empty; give at least one time")
    snaps = []
    for t in ts:
        sim.run_until(t)
        snaps.append((sim.time, *sim.profiles()))
    zero = model.zero
    lows = [f.breakpoints[0] for _, r, h in snaps for f in (r, h) if f.breakpoints]
    x_lo = min(lows + [zero])
    a = x_lo - ((zero - x_lo) / 10 if x_lo < zero else 1)
    if sim.far is not None:
        a = sim.far                        # nothing lies beyond the far boundary
    if axes is None:
        fig = _new_figure(figsize)
        ax_h, ax_r = fig.subplots(2, 1, sharex=True)
    else:
        ax_h, ax_r = axes
        fig = ax_h.figure                          # type: ignore[assignment]  # the caller's (Sub)Figure
    cmap = colormaps["viridis"]
    for i, (t, r, h) in enumerate(snaps):
        c = cmap(i / max(len(snaps) - 1, 1))
        hx, hy = polyline(h, a, zero)
        rx, ry = polyline(r, a, zero)
        ax_h.plot(_f(hx), _f(hy), color=c, gid="h", label=f"t = {float(t):.4g}")
        ax_r.plot(_f(rx), _f(ry), color=c, gid="r", label=f"t = {float(t):.4g}")
    ax_h.set_ylabel("h (static)")
    ax_r.set_ylabel("r (rolling)")
    ax_r.set_xlabel("x")
    ax_h.legend(loc="upper left", fontsize="small")
    return fig


def layers_figure(model: ThickFlow, r0: Number, periods: int = 6, *, times: Iterable[Number] | None = None,
                  ax: Axes | None = None, cmap: str = "viridis",
                  figsize: tuple[float, float] = (8.0, 4.0)) -> Figure:
    """The pile's internal layers: the isochrones h(., t_k) inside the final pile, by deposition time.

    By default the times are the engine's stall times t_1, t_3, ..., t_{2N+1} (N = ``periods``):
    each isochrone then ends on the floor at a stall position ``-m lambda``, so the layers have
    width lambda. The grains between two isochrones (``stratigraphy``) are filled with the colour of
    their deposition time (``gid='layer'``, a colour bar gives the scale), the isochrones are drawn
    as thin lines (``gid='isochrone'``) and the final pile's surface thick (``gid='surface'``).

    Parameters
    ----------
    model : ThickFlow
        The parameters.
    r0 : number
        The constant inflow.
    periods : int, optional
        N.
    times : iterable of number, optional
        Replaces the default times.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new Figure otherwise.
    cmap : str, optional
        The colour map of the deposition times.
    figsize : tuple, optional
        The size of a new Figure, in inches.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (the pile, and its colour bar).

    Raises
    ------
    ImportError
        matplotlib is not installed.

    Examples
    --------
    >>> from fractions import Fraction
    >>> fig = layers_figure(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), 1, periods=2)
    >>> sorted({str(a.get_gid()) for a in fig.axes[0].get_children() if a.get_gid()})
    ['isochrone', 'layer', 'layer width', 'surface']
    """
    fig, ax = _axes(ax, figsize)
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize
    if times is None:
        if isinstance(periods, bool) or not isinstance(periods, int) or periods < 1:
            raise ValueError(f"periods must be a whole number >= 1 (got {periods!r})")
        probe = Simulation(model, r0=r0)
        times = [ev.time for ev in probe.run_events(2 * periods + 1) if ev.kind in _STALL_KINDS]
    sim = Simulation(model, r0=r0)
    ts = sorted(model.number(t, f"times[{i}]") for i, t in enumerate(times))
    if not ts:
        raise ValueError("times is empty; give at least one time")
    floor = sim.profiles()[1]              # the initial pile (the empty floor), at t = 0
    iso = stratigraphy(sim, ts)
    zero = model.zero
    lows = [h.breakpoints[0] for h in iso if h.breakpoints]
    x_lo = min(lows + [zero])
    a = x_lo - ((zero - x_lo) / 20 if x_lo < zero else 1)
    colours = colormaps[cmap] if isinstance(cmap, str) else cmap
    norm = Normalize(vmin=0.0, vmax=float(ts[-1]) or 1.0)
    lower_x, lower_y = polyline(floor, a, zero)
    for t, h in zip(ts, iso):
        ux, uy = polyline(h, a, zero)
        px = _f(ux) + _f(reversed(lower_x))
        py = _f(uy) + _f(reversed(lower_y))
        ax.fill(px, py, facecolor=colours(norm(float(t))), edgecolor="none", gid="layer")
        ax.plot(_f(ux), _f(uy), color="white", linewidth=0.6, gid="isochrone")
        lower_x, lower_y = ux, uy
    ax.plot(_f(lower_x), _f(lower_y), color="black", linewidth=1.5, gid="surface",
            label=f"surface at t = {float(ts[-1]):.4g}")
    toes = [h.breakpoints[0] for h in iso if h.breakpoints and h.breakpoints[0] < zero]
    if len(toes) >= 2:    # the width of one layer on the floor: lambda in the paper's problem
        y = float(iso[-1](zero)) / 12
        ax.annotate("", xy=(float(toes[0]), y), xytext=(float(toes[1]), y),
                    arrowprops={"arrowstyle": "<->", "color": "black"})
        ax.text(float(toes[0] + toes[1]) / 2, y, f"width {float(toes[0] - toes[1]):.4g}", ha="center",
                va="bottom", fontsize="small", gid="layer width")
    fig.colorbar(ScalarMappable(norm=norm, cmap=colours), ax=ax, label="deposition time t")
    ax.set_xlim(float(a), float(zero))
    ax.set_ylim(bottom=0)
    ax.set_xlabel("x")
    ax.set_ylabel("h")
    ax.set_title("The pile's internal layers: isochrones h(x, t_k) (engine, exact)")
    ax.legend(loc="upper left", fontsize="small")
    return fig


def save(fig: Figure, path: str | os.PathLike[str]) -> str:
    """Save a figure as PNG or SVG, chosen by the suffix of the path.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or os.PathLike
        Where to write it; it must end in ``.png`` or ``.svg``.

    Returns
    -------
    str
        The path written.

    Raises
    ------
    ValueError
        Any other suffix.

    Examples
    --------
    >>> import os, tempfile
    >>> from fractions import Fraction
    >>> fig = figure3(ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), 1, periods=1)
    >>> path = save(fig, os.path.join(tempfile.mkdtemp(), "fig3.svg"))
    >>> os.path.getsize(path) > 0
    True
    >>> save(None, "figure.pdf")
    Traceback (most recent call last):
    ...
    ValueError: the output file must end in .png or .svg (got 'figure.pdf')
    """
    import os
    suffix = os.path.splitext(str(path))[1].lower()
    if suffix not in (".png", ".svg"):
        raise ValueError(f"the output file must end in .png or .svg (got {str(path)!r})")
    fig.savefig(path, format=suffix[1:], dpi=120 if suffix == ".png" else None)
    return str(path)
