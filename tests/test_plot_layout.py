"""The figures read well: labels never overlap or clip, legends never cover the data, Fig. 3 shows
theta_f and the asymptote, and a program that uses pyplot gets pyplot figures."""

import subprocess
import sys
from fractions import Fraction

import numpy as np
import pytest

import thickflow_events as tfe
from thickflow_events import plot

MODEL = tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))


def _drawn(fig):
    """Lay the figure out and draw it through Agg, as saving a PNG does; return the renderer."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def _overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


@pytest.mark.parametrize("periods,transpose", [(4, False), (30, False), (4, True), (30, True)])
def test_stall_labels_never_overlap_or_clip(periods, transpose):
    """Fig. 2's labels x_m: visible, each at its own stall, no two overlapping, all inside the figure."""
    fig = plot.figure2(MODEL, 1, periods=periods, transpose=transpose)
    renderer = _drawn(fig)
    ax = fig.axes[0]
    side = [c for c in ax.child_axes if c.get_gid() == "stall labels"]
    assert len(side) == 1
    axis = side[0].yaxis if transpose else side[0].xaxis
    labels = [t for t in axis.get_ticklabels() if t.get_text() and t.get_visible()]
    assert len(labels) >= min(periods + 1, 10)
    boxes = [t.get_window_extent(renderer) for t in labels]
    whole = fig.bbox
    for i, a in enumerate(boxes):
        assert whole.x0 <= a.x0 and a.x1 <= whole.x1 and whole.y0 <= a.y0 and a.y1 <= whole.y1, labels[i].get_text()
        for b in boxes[i + 1:]:
            assert not _overlap(a, b)
    stalls = [e.x for e in tfe.Simulation(MODEL, r0=1).run_events(2 * periods + 1) if e.index % 2]
    for label, tick in zip(labels, axis.get_ticklocs()):
        m = int(label.get_text().strip("$x_{}"))
        assert tick == pytest.approx(float(stalls[m - 1]))
    legend = ax.get_legend().get_window_extent(renderer)
    assert not any(_overlap(legend, b) for b in boxes)


def _points_on_lines(ax, per_segment=40):
    """Display coordinates of points along every line of ``ax`` (its vertices and between them)."""
    out = []
    for line in ax.get_lines():
        xy = np.column_stack([np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)])
        if len(xy) == 1:
            pts = xy
        else:
            s = np.linspace(0, 1, per_segment)[:, None]
            pts = np.concatenate([a + s * (b - a) for a, b in zip(xy[:-1], xy[1:])])
        out.append(line.get_transform().transform(pts))
    return np.concatenate(out) if out else np.zeros((0, 2))


FIGURES = {
    "figure1": lambda: plot.figure1(MODEL, 1),
    "figure2": lambda: plot.figure2(MODEL, 1, periods=4),
    "figure2 x30": lambda: plot.figure2(MODEL, 1, periods=30),
    "figure3": lambda: plot.figure3(MODEL, 1, periods=6),
    "layers": lambda: plot.layers_figure(MODEL, 1, periods=6),
    "profiles_at": lambda: plot.profiles_at(tfe.Simulation(MODEL, r0=1), [Fraction(5), Fraction(20), Fraction(60)]),
    "spacetime of a pile": lambda: plot.spacetime(
        lambda: tfe.Simulation(MODEL, r0=1, pile=[(-4, 0), (0, 2)], history=True), Fraction(80)),
}


@pytest.mark.parametrize("name", list(FIGURES))
def test_legends_never_cover_the_data(name):
    """No point of any drawn line lies under a legend."""
    fig = FIGURES[name]()
    renderer = _drawn(fig)
    checked = 0
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is None:
            continue
        box = legend.get_window_extent(renderer)
        pts = _points_on_lines(ax)
        inside = (pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & (pts[:, 1] > box.y0) & (pts[:, 1] < box.y1)
        clip = ax.bbox
        on_axes = (pts[:, 0] >= clip.x0) & (pts[:, 0] <= clip.x1) & (pts[:, 1] >= clip.y0) & (pts[:, 1] <= clip.y1)
        assert not np.any(inside & on_axes), f"{name}: the legend of {ax.get_title()!r} covers data"
        checked += 1
    assert checked >= 1


def test_figure3_shows_theta_f_and_the_asymptote():
    """Fig. 3 draws the repose slope at theta / theta_f = 1 and eq. (13) by default, with the slope below 1."""
    fig = plot.figure3(MODEL, 1, periods=6)
    ax = fig.axes[0]
    theta = [line for line in ax.get_lines() if line.get_gid() == "theta_f"]
    eq13 = [line for line in ax.get_lines() if line.get_gid() == "eq13"]
    assert len(theta) == 1 and set(theta[0].get_ydata()) == {1.0} and "theta_f" in theta[0].get_label()
    assert len(eq13) == 1 and np.all(np.diff(eq13[0].get_ydata()) > 0) and max(eq13[0].get_ydata()) < 1
    low, high = ax.get_ylim()
    assert high > 1.0 > low
    assert [line.get_label() for line in ax.get_legend().get_lines()][-1] == "theta_f, the repose slope"


def test_figures_are_pyplot_figures_when_the_program_uses_pyplot():
    """After `import matplotlib.pyplot`, every figure is pyplot's (plt.show() shows it); before, none is."""
    code = ("import matplotlib; matplotlib.use('Agg')\n"
            "from fractions import Fraction as F\n"
            "import thickflow_events as tfe\n"
            "from thickflow_events import plot\n"
            "m = tfe.ThickFlow(F(3, 10), 1, F(1, 2))\n"
            "bare = plot.figure2(m, 1, periods=1)\n"
            "import matplotlib.pyplot as plt\n"
            "figs = [plot.figure1(m, 1), plot.figure2(m, 1, periods=1), plot.figure3(m, 1, periods=2),\n"
            "        plot.layers_figure(m, 1, periods=2), plot.profiles_at(tfe.Simulation(m, r0=1), [1])]\n"
            "managed = [plt.figure(n) for n in plt.get_fignums()]\n"
            "print(all(any(f is g for g in managed) for f in figs), any(bare is g for g in managed))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["True", "False"]


def _scenario_figure():
    from thickflow_events import cli
    parser, _ = cli._parser()
    args = parser.parse_args(["figure", "scenario", "--pile=-4:0,0:2", "--inflow", "0:1,20:1,20:0",
                              "--far=edge:-10", "--until", "60", "-o", "unused.png"])
    return cli._scenario_figure(args)


@pytest.mark.parametrize("name", [*FIGURES, "thickflow figure scenario"])
def test_no_text_is_clipped(name):
    """What the figure draws (titles, axis and tick labels, legends, colour bars) lies inside it."""
    fig = _scenario_figure() if name == "thickflow figure scenario" else FIGURES[name]()
    renderer = _drawn(fig)
    tight = fig.get_tightbbox(renderer)            # in inches
    width, height = fig.get_size_inches()
    assert tight.x0 >= -0.01 and tight.y0 >= -0.01 and tight.x1 <= width + 0.01 and tight.y1 <= height + 0.01, \
        (name, tight, (width, height))
    titles = [ax.title for ax in fig.axes if ax.get_title()]
    boxes = [t.get_window_extent(renderer) for t in titles]
    assert all(not _overlap(a, b) for i, a in enumerate(boxes) for b in boxes[i + 1:])
