"""Plots draw the engine's exact data: the lines are the exact events, the profiles its vertices."""

import struct
import subprocess
import sys
from fractions import Fraction

import pytest
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure

import thickflow_events as tfe
from thickflow_events import plot
from thickflow_events.analytic import PouringSolution

from helpers import PAPER

V, V_U, THETA, R0 = Fraction(3, 10), Fraction(1), Fraction(1, 2), Fraction(1)
SOL = PouringSolution(V, V_U, THETA, R0)


def lines(fig_or_ax, gid):
    ax = fig_or_ax.axes[0] if isinstance(fig_or_ax, Figure) else fig_or_ax
    return [line for line in ax.lines if line.get_gid() == gid]


def data(line):
    return list(map(float, line.get_xdata())), list(map(float, line.get_ydata()))


def exact_polyline(f, a, b):
    xs, ys = plot.polyline(f, a, b)
    return [float(x) for x in xs], [float(y) for y in ys]


def test_the_core_never_imports_matplotlib():
    """`import thickflow_events` (and even its plot module) does not import matplotlib."""
    code = ("import sys, thickflow_events, thickflow_events.plot, thickflow_events.sweep, "
            "thickflow_events.stratigraphy, thickflow_events.cli; "
            "assert 'matplotlib' not in sys.modules, 'matplotlib was imported'")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_figures_need_no_display():
    """Figures are bare matplotlib Figures (no pyplot): nothing selects a GUI backend."""
    code = ("import os, sys; os.environ.pop('DISPLAY', None); "
            "from thickflow_events import plot, ThickFlow; from fractions import Fraction as F; "
            "fig = plot.figure2(ThickFlow(F(3, 10), 1, F(1, 2)), 1, periods=1); "
            "import io; b = io.BytesIO(); fig.savefig(b, format='png'); "
            "assert 'matplotlib.pyplot' not in sys.modules and b.getvalue()[:4] == b'\\x89PNG'")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_polyline_is_exact_and_keeps_both_sides_of_a_jump():
    """polyline gives the exact vertices on [a, b], both one-sided values at a jump."""
    f = tfe.PiecewiseLinear([(Fraction(-2), 0), (Fraction(-1), Fraction(1, 3), 2), (0, 3)])
    xs, ys = plot.polyline(f, Fraction(-5, 2), Fraction(-1, 2))
    assert xs == [Fraction(-5, 2), -2, -1, -1, Fraction(-1, 2)]
    assert ys == [0, 0, Fraction(1, 3), 2, Fraction(5, 2)]
    with pytest.raises(ValueError, match="a < b"):
        plot.polyline(f, 0, 0)


def test_break_and_boundary_paths_follow_the_closed_forms():
    """The break paths start and end at the paper's events; the front's path lies on eq. (6)."""
    sim = tfe.Simulation(PAPER, r0=R0, history=True)
    sim.run_until(Fraction(200))
    paths = plot.break_paths(sim)
    up = [p for p in paths if p.family == "uphill"]
    for m, p in enumerate(up, start=1):
        assert (p.t0, p.x0) == (SOL.event_time(2 * m - 1), SOL.event_x(2 * m - 1))
        if p.absorbed:
            assert (p.t1, p.x1) == (SOL.event_time(2 * m), 0)
    down = [p for p in paths if p.family == "downhill"]
    for m, p in enumerate(down, start=1):
        assert (p.t0, p.x0) == (SOL.event_time(2 * m), 0)
    assert paths[-1].absorbed is False and paths[-1].t1 == 200
    front = [b for b in plot.boundary_paths(sim) if b.kind == "front"]
    assert len(front) == 1
    pts = front[0].points
    assert pts[0] == (0, 0) and pts[-1] == (200, sim.front)
    assert all(x == SOL.front(t) for t, x in pts)


def test_break_paths_need_the_history():
    """Without history=True the paths cannot be had; the error says how to get them."""
    sim = tfe.Simulation(PAPER, r0=R0)
    with pytest.raises(ValueError, match="history=True"):
        plot.break_paths(sim)
    with pytest.raises(ValueError, match="history=True"):
        plot.record_spacetime(sim, events=1)


@pytest.mark.parametrize("periods", [1, 4])
def test_figure2_lines_are_the_exact_characteristics(periods):
    """Fig. 2: N solid uphill and N dashed downhill lines whose end points are the exact events."""
    fig = plot.figure2(PAPER, R0, periods=periods)
    up, down = lines(fig, "uphill"), lines(fig, "downhill")
    assert len(up) == len(down) == periods
    assert {line.get_linestyle() for line in up} == {"-"}
    assert {line.get_linestyle() for line in down} == {"--"}
    want_up = sorted(([float(SOL.event_x(2 * m - 1)), 0.0], [float(SOL.event_time(2 * m - 1)), float(SOL.event_time(2 * m))])
                     for m in range(1, periods + 1))
    want_down = sorted(([0.0, float(SOL.event_x(2 * m + 1))], [float(SOL.event_time(2 * m)), float(SOL.event_time(2 * m + 1))])
                       for m in range(1, periods + 1))
    assert sorted(data(line) for line in up) == want_up
    assert sorted(data(line) for line in down) == want_down
    (front,) = lines(fig, "front")
    n = 2 * periods + 1
    stalls = [0] + [2 * m - 1 for m in range(1, periods + 2)]
    assert data(front) == ([float(SOL.event_x(i)) for i in stalls], [float(SOL.event_time(i)) for i in stalls])
    (marks,) = lines(fig, "stalls")
    assert data(marks)[0] == [float(-m * SOL.layer_width) for m in range(1, periods + 2)]
    assert fig.axes[0].get_ylim()[1] >= float(SOL.event_time(n))


def test_figure2_transposed_swaps_the_axes():
    """transpose=True draws t horizontally and x vertically, the same segments."""
    straight, turned = plot.figure2(PAPER, R0, periods=2), plot.figure2(PAPER, R0, periods=2, transpose=True)
    a = sorted(data(line) for line in lines(straight, "uphill"))
    b = sorted(tuple(reversed(data(line))) for line in lines(turned, "uphill"))
    assert a == b and len(a) == 2
    assert turned.axes[0].get_xlabel() == "t"


def test_figure2_in_float_mode():
    """A float model draws the same picture to rounding."""
    exact = plot.figure2(PAPER, R0, periods=2)
    floats = plot.figure2(tfe.ThickFlow(0.3, 1.0, 0.5), 1.0, periods=2)
    for a, b in zip(sorted(data(line) for line in lines(exact, "uphill")),
                    sorted(data(line) for line in lines(floats, "uphill"))):
        assert a[0] == pytest.approx(b[0]) and a[1] == pytest.approx(b[1])


def test_spacetime_shades_the_rolling_zone_exactly():
    """The zone patches are trapezoids whose lower corners lie on the exact front path."""
    sim = tfe.Simulation(PAPER, r0=R0, history=True)
    rec = plot.record_spacetime(sim, Fraction(100))
    assert rec.t_end == 100 == sim.time
    assert len(rec.zones) == len(rec.events) + 1
    for z in rec.zones:
        assert (z.low0, z.low1) == (SOL.front(z.t0), SOL.front(z.t1)) and z.high0 == z.high1 == 0
    times = [z.t0 for z in rec.zones] + [rec.t_end]
    assert times == [0] + [SOL.event_time(n) for n in range(1, len(rec.events) + 1)] + [100]
    fig = plot.spacetime(rec)
    (zones,) = [c for c in fig.axes[0].collections if c.get_gid() == "zones"]
    assert isinstance(zones, PolyCollection) and len(zones.get_paths()) == len(rec.zones)
    assert not [c for c in plot.spacetime(rec, shade=False).axes[0].collections if c.get_gid() == "zones"]


def test_spacetime_accepts_a_simulation_or_a_factory():
    """spacetime takes a SpaceTime, a Simulation (recorded with until/events) or a factory; same lines."""
    def factory():
        return tfe.Simulation(PAPER, r0=R0, history=True)

    a = plot.spacetime(factory(), events=5, mark_events=True)
    b = plot.spacetime(factory, events=5)
    assert sorted(map(data, lines(a, "uphill"))) == sorted(map(data, lines(b, "uphill")))
    assert len(data(lines(a, "events")[0])[0]) == 5
    with pytest.raises(ValueError, match="exactly one"):
        plot.spacetime(factory(), until=1, events=1)
    with pytest.raises(ValueError, match="already recorded"):
        plot.spacetime(plot.record_spacetime(factory(), events=1), until=3)
    with pytest.raises(TypeError, match="source"):
        plot.spacetime(42)


def test_figure1_draws_the_exact_profiles_at_the_five_stages():
    """Fig. 1: five panels at the engine's stage times, each with the exact r and h vertices."""
    times = plot.stage_times(PAPER, R0)
    t1, t2, t3 = (SOL.event_time(n) for n in (1, 2, 3))
    assert times == [t1 / 2, t1, (t1 + t2) / 2, t2, (t2 + t3) / 2]
    fig = plot.figure1(PAPER, R0)
    assert len(fig.axes) == 5
    sim = tfe.Simulation(PAPER, r0=R0)
    for ax, t in zip(fig.axes, times):
        sim.run_until(t)
        r, h = sim.profiles()
        (hl,), (rl,) = lines(ax, "h"), lines(ax, "r")
        xs, ys = data(hl)
        assert (xs, ys) == exact_polyline(h, Fraction(xs[0]), Fraction(0)), t
        assert data(rl) == exact_polyline(r, Fraction(xs[0]), Fraction(0))
        assert rl.get_linestyle() == "--" and hl.get_linestyle() == "-"
    (hb,) = lines(fig.axes[1], "h")
    (rb,) = lines(fig.axes[1], "r")
    assert data(hb)[1][-1] == data(rb)[1][-1] == float(R0)        # eq. (4): r = h at t_1


def test_figure1_other_periods():
    """period=m shows t_{2m-2} .. t_{2m+1}; a bad period is refused."""
    assert plot.stage_times(PAPER, R0, period=3)[1] == SOL.event_time(5)
    assert len(plot.figure1(PAPER, R0, period=2).axes) == 5
    with pytest.raises(ValueError, match="period"):
        plot.figure1(PAPER, R0, period=0)


def test_figure3_slopes_are_eq_12_with_two_slope_spans():
    """Fig. 3: the measured slopes are eq. (12) on t_{2m-3} < t < t_{2m}; two-slope spans are shaded."""
    n = 5
    runs, two = plot.slope_runs(PAPER, R0, periods=n)
    assert [s for s, _, _ in runs] == [SOL.slope(m) for m in range(1, n + 2)]
    assert [(a, b) for _, a, b in runs[:n]] == [(SOL.event_time(max(2 * m - 3, 0)), SOL.event_time(2 * m)) for m in range(1, n + 1)]
    assert two == [(SOL.event_time(2 * m - 1), SOL.event_time(2 * m)) for m in range(1, n + 1)]
    fig = plot.figure3(PAPER, R0, periods=n, asymptote=True)
    slope_lines = lines(fig, "slope")
    assert [data(line)[1][0] for line in slope_lines] == [float(SOL.slope(m) / THETA) for m in range(1, n + 2)]
    spans = [p for p in fig.axes[0].patches if p.get_gid() == "two slopes"]
    assert len(spans) == n
    assert len(lines(fig, "eq13")) == 1 and "eq. (13)" in lines(fig, "eq13")[0].get_label()


def test_profiles_at_draws_each_time():
    """profiles_at: one h and one r line per time, through the exact vertices at that time."""
    sim = tfe.Simulation(PAPER, r0=R0)
    times = [Fraction(40), Fraction(5), Fraction(12)]
    fig = plot.profiles_at(sim, times)
    ax_h, ax_r = fig.axes
    assert len(lines(ax_h, "h")) == len(lines(ax_r, "r")) == 3
    check = tfe.Simulation(PAPER, r0=R0)
    for line_h, line_r, t in zip(lines(ax_h, "h"), lines(ax_r, "r"), sorted(times)):
        check.run_until(t)
        r, h = check.profiles()
        a = Fraction(data(line_h)[0][0])
        assert data(line_h) == exact_polyline(h, a, Fraction(0))
        assert data(line_r) == exact_polyline(r, a, Fraction(0))
    assert sim.time == 40
    with pytest.raises(TypeError, match="float"):
        plot.profiles_at(tfe.Simulation(PAPER, r0=R0), [2.5])


def test_layers_figure_fills_one_layer_per_isochrone():
    """The layers figure: one filled layer per stall time, toes at -m lambda, surface the final h."""
    periods = 4
    fig = plot.layers_figure(PAPER, R0, periods=periods)
    ax = fig.axes[0]
    layers = [p for p in ax.patches if p.get_gid() == "layer"]
    assert len(layers) == periods + 1
    iso = lines(ax, "isochrone")
    toes = [data(line)[0][1] for line in iso]          # the first vertex is the far floor, then the toe
    assert toes == [float(-m * SOL.layer_width) for m in range(1, periods + 2)]
    (surface,) = lines(ax, "surface")
    t_end = SOL.event_time(2 * periods + 1)
    xs, ys = data(surface)
    assert ys[-1] == float(SOL.h(0, t_end))
    colours = [tuple(p.get_facecolor()) for p in layers]
    assert len(set(colours)) == len(colours)           # coloured by deposition time
    custom = plot.layers_figure(PAPER, R0, times=[Fraction(10), Fraction(3)])
    assert len([p for p in custom.axes[0].patches if p.get_gid() == "layer"]) == 2


def test_save_writes_real_png_and_svg(tmp_path):
    """save() writes a valid PNG or SVG of some size, chosen by the suffix; other suffixes are refused."""
    fig = plot.figure2(PAPER, R0, periods=2)
    png, svg = tmp_path / "f.png", tmp_path / "f.svg"
    plot.save(fig, png)
    plot.save(fig, svg)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    text = svg.read_text()
    assert "<svg" in text and text.count("<path") > 10
    with pytest.raises(ValueError, match=r"\.png or \.svg"):
        plot.save(fig, tmp_path / "f.jpg")
    width, height = struct.unpack(">II", png.read_bytes()[16:24])        # the PNG's IHDR chunk
    assert (width, height) == tuple(round(d * 120) for d in fig.get_size_inches())   # saved at 120 dpi


def test_spacetime_is_generic_over_zones_and_boundaries():
    """With pouring stopped and restarted (a tail, a frozen zone, a new zone), the shaded trapezoids
    are exactly the engine's rolling zones at any time inside them, and every boundary is drawn."""
    def factory():
        return tfe.Simulation(PAPER, inflow=[(0, 1), (40, 1), (40, 0), (60, 0), (60, 2)], history=True)

    rec = plot.record_spacetime(factory(), Fraction(120))
    kinds = {b.kind for b in rec.boundaries}
    assert {"front", "tail", "wall"} <= kinds
    probe = factory()
    slabs = sorted({(z.t0, z.t1) for z in rec.zones})
    assert len(slabs) > 8
    for t0, t1 in slabs:
        t = t0 + (t1 - t0) * Fraction(2, 5)
        probe.run_until(t)
        patches = [z for z in rec.zones if (z.t0, z.t1) == (t0, t1)]
        s = (t - t0) / (t1 - t0)
        drawn = [(z.low0 + s * (z.low1 - z.low0), z.high0 + s * (z.high1 - z.high0)) for z in patches]
        assert drawn == probe.zones(), t
    fig = plot.spacetime(rec)
    assert {line.get_gid() for line in fig.axes[0].lines} >= {"front", "tail", "wall", "uphill", "downhill"}
    assert len(lines(fig, "front")) == len([b for b in rec.boundaries if b.kind == "front" and len(b.points) > 1])
