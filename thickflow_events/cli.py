"""The ``thickflow`` command line.

``thickflow run`` pours onto an empty floor with the parameters of the paper's figures
(v = 3/10, v_u = 1, theta_f = 1/2, r0 = 1, so v/v_u = 0.3), prints the event table of the first
10 periods in exact arithmetic, then a summary: the layer width lambda, the stall positions and the
slope against the paper's eq. (12). Every number comes from the engine; the paper's closed forms
(``thickflow_events.analytic``) appear only in the columns that compare with them.

``thickflow figure {1,2,3,layers} -o FILE`` draws the paper's Figs. 1-3 or the pile's internal
layers from the engine (PNG or SVG by the suffix; needs ``pip install 'thickflow_events[plot]'``).

``thickflow sweep --v 1/10,3/10 --r0 1,2 --stall 100 -o out.csv`` runs a grid of parameters (the
product of the comma-separated lists) and writes a CSV of what the engine measures at the Nth
stall: the layer width lambda (the spacing of the last two stalls), the front, the slopes and the
height at the wall, the time; exact values as p/q strings. ``--workers N`` runs the points in a
pool of N processes.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
import sys
import tempfile
import time
from collections import deque
from fractions import Fraction

from . import analytic
from .engine import EventKind, Simulation
from .errors import UnsupportedRegimeError
from .far import ClosedWall, OpenEdge
from .model import ThickFlow
from .observe import record

__all__ = ["main"]

_PLOT_HINT = "pip install 'thickflow_events[plot]'"

PAPER = {"v": Fraction(3, 10), "vu": Fraction(1), "theta": Fraction(1, 2), "r0": Fraction(1)}


def _number(text: str):
    """Parse '3/10', '2' or '0.3': exact when written as an integer or a fraction.

    >>> _number("3/10"), _number("2"), _number("0.3")
    (Fraction(3, 10), Fraction(2, 1), 0.3)
    """
    try:
        if any(c in text.lower() for c in ".e") and "/" not in text:
            return float(text)
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a number; write a rational like 3/10 or a float like 0.3") from None


def _number_list(text: str):
    """Parse a comma-separated list of numbers: '1/10,3/10,0.5'.

    >>> _number_list("1/10, 2")
    [Fraction(1, 10), Fraction(2, 1)]
    """
    items = [item.strip() for item in text.split(",")]
    if not all(items):
        raise argparse.ArgumentTypeError(f"{text!r} has an empty item; write a list like 1/10,3/10,1/2")
    return [_number(item) for item in items]


def _stall_list(text: str):
    """Parse a comma-separated list of stall numbers >= 1: '10,100'."""
    out = []
    for item in text.split(","):
        try:
            n = int(item.strip())
        except ValueError:
            n = 0
        if n < 1:
            raise argparse.ArgumentTypeError(f"{item.strip()!r} is not a whole number >= 1")
        out.append(n)
    return out


def _positive_int(text: str):
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number >= 1")
    return n


def _pairs(text: str):
    """Parse 'a:b,c:d' into [(a, b), (c, d)] of numbers.

    >>> _pairs("0:1,20:1,20:0")
    [(Fraction(0, 1), Fraction(1, 1)), (Fraction(20, 1), Fraction(1, 1)), (Fraction(20, 1), Fraction(0, 1))]
    """
    out = []
    for item in text.split(","):
        a, sep, b = item.strip().partition(":")
        if not sep:
            raise argparse.ArgumentTypeError(f"{item!r} is not a pair; write a:b, e.g. 0:1,20:1,20:0")
        out.append((_number(a), _number(b)))
    return out


def _far(text: str):
    """Parse 'edge:-10' or 'wall:-5' into an OpenEdge or a ClosedWall.

    >>> _far("wall:-5")
    ClosedWall(at=Fraction(-5, 1))
    """
    kind, sep, at = text.partition(":")
    if not sep or kind not in ("edge", "wall"):
        raise argparse.ArgumentTypeError(f"{text!r} is not a far boundary; write edge:-10 or wall:-5")
    return (OpenEdge if kind == "edge" else ClosedWall)(at=_number(at))


def _show(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, Fraction):
        return str(value)
    return repr(value)


def _approx(value) -> str:
    return "-" if value is None else f"{float(value):.6g}"


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="thickflow", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command")
    run = sub.add_parser("run", help="pour (by default onto an empty floor) and print the events and a summary")
    run.add_argument("--v", type=_number, help="rolling speed v (default 3/10)")
    run.add_argument("--vu", type=_number, help="uphill speed v_u (default 1)")
    run.add_argument("--theta", type=_number, help="repose slope theta_f (default 1/2)")
    run.add_argument("--r0", type=_number, help="constant inflow thickness r0 (default 1)")
    run.add_argument("--inflow", type=_pairs, help="inflow schedule t:r0,t:r0,... (a repeated t is a jump), "
                                                   "e.g. 0:1,20:1,20:0 to stop at t = 20")
    run.add_argument("--pile", type=_pairs, help="initial static pile x:h,...,0:h (x ascending, ending at 0); "
                                                 "write --pile=-4:0,0:2 (with =) since it starts with a minus")
    run.add_argument("--far", type=_far, help="far boundary: edge:-L (an open edge) or wall:-L (a closed cell); "
                                              "write --far=edge:-10")
    run.add_argument("--checkpoint", metavar="FILE", help="write a checkpoint to FILE (atomically) every --every events")
    run.add_argument("--every", type=_positive_int, default=100000, help="events between checkpoints (default 100000)")
    run.add_argument("--resume", metavar="FILE", help="resume from a checkpoint; --events/--periods count from there")
    mode = run.add_mutually_exclusive_group()
    mode.add_argument("--exact", dest="exact", action="store_const", const=True, default=None,
                      help="exact rational arithmetic (the default for rational inputs)")
    mode.add_argument("--float", dest="exact", action="store_const", const=False, help="float arithmetic")
    span = run.add_mutually_exclusive_group()
    span.add_argument("--periods", type=int, help="number of periods (two events each; default 10)")
    span.add_argument("--events", type=int, help="number of events")
    span.add_argument("--until", type=_number, help="run until this time")
    run.add_argument("--format", choices=("table", "csv", "json"), default="table")
    run.add_argument("-o", "--output", help="write to this file instead of standard output")

    fig = sub.add_parser("figure", help="draw the paper's Fig. 1, 2 or 3, or the pile's layers, to PNG or SVG")
    fig.add_argument("which", choices=("1", "2", "3", "layers"),
                     help="1: profiles over one period; 2: space-time diagram; 3: slope against time; "
                          "layers: the isochrones inside the pile")
    fig.add_argument("-o", "--output", required=True, help="the image file, ending in .png or .svg")
    fig.add_argument("--v", type=_number, default=PAPER["v"], help="rolling speed v (default 3/10)")
    fig.add_argument("--vu", type=_number, default=PAPER["vu"], help="uphill speed v_u (default 1)")
    fig.add_argument("--theta", type=_number, default=PAPER["theta"], help="repose slope theta_f (default 1/2)")
    fig.add_argument("--r0", type=_number, default=PAPER["r0"], help="inflow thickness r0 (default 1)")
    fig.add_argument("--periods", type=_positive_int,
                     help="periods drawn by figures 2, 3 and layers (defaults 4, 6, 6)")
    fig.add_argument("--period", type=_positive_int, default=1, help="the period figure 1 shows (default 1)")

    sw = sub.add_parser("sweep", help="measure the engine at the Nth stall over a grid of parameters; write CSV")
    sw.add_argument("--v", type=_number_list, default=[PAPER["v"]], help="list of v (default 3/10)")
    sw.add_argument("--vu", type=_number_list, default=[PAPER["vu"]], help="list of v_u (default 1)")
    sw.add_argument("--theta", type=_number_list, default=[PAPER["theta"]], help="list of theta_f (default 1/2)")
    sw.add_argument("--r0", type=_number_list, default=[PAPER["r0"]], help="list of r0 (default 1)")
    sw.add_argument("--stall", type=_stall_list, default=[10], help="list of stall numbers N (default 10)")
    sw.add_argument("--observables", help="comma-separated observables (default: layer_width, front, "
                                          "wall_slope, emitted_slope, wall_height, time)")
    mode = sw.add_mutually_exclusive_group()
    mode.add_argument("--exact", dest="exact", action="store_const", const=True, default=None,
                      help="exact rational arithmetic (the default when every value is rational)")
    mode.add_argument("--float", dest="exact", action="store_const", const=False,
                      help="float arithmetic (the default when any value is a float)")
    sw.add_argument("--workers", type=_positive_int, help="run the points in a pool of this many processes")
    sw.add_argument("-o", "--output", help="write the CSV to this file instead of standard output")
    return p


def _cmd_figure(args, parser) -> int:
    import os
    suffix = os.path.splitext(args.output)[1].lower()
    if suffix not in (".png", ".svg"):
        parser.exit(2, f"thickflow figure: error: argument -o/--output: {args.output!r} must end in .png or .svg\n")
    if args.which == "1" and args.periods is not None:
        parser.exit(2, "thickflow figure: error: argument --periods: figure 1 shows one period; "
                       "choose it with --period\n")
    try:
        from . import plot
        plot.require_matplotlib()
    except ImportError:
        parser.exit(2, f"thickflow figure: error: drawing needs matplotlib; install it with: "
                       f"{_PLOT_HINT}\n")
    values = (args.v, args.vu, args.theta, args.r0)
    exact = None if not any(isinstance(x, float) for x in values) else False
    model = ThickFlow(args.v, args.vu, args.theta, exact=exact)
    r0 = model.number(args.r0, "--r0")
    if args.which == "1":
        fig = plot.figure1(model, r0, period=args.period)
    elif args.which == "2":
        fig = plot.figure2(model, r0, periods=args.periods or 4)
    elif args.which == "3":
        fig = plot.figure3(model, r0, periods=args.periods or 6)
    else:
        fig = plot.layers_figure(model, r0, periods=args.periods or 6)
    plot.save(fig, args.output)
    sys.stdout.write(f"wrote {args.output}\n")
    return 0


def _cmd_sweep(args, parser) -> int:
    import importlib
    sweeping = importlib.import_module(".sweep", __package__)   # the module, not tfe.sweep
    grid = {"v": args.v, "v_u": args.vu, "theta_f": args.theta, "r0": args.r0, "stall": args.stall}
    exact = args.exact
    if exact is None and any(isinstance(x, float) for vals in grid.values() for x in vals):
        exact = False
    observables = sweeping.DEFAULT_OBSERVABLES
    if args.observables:
        observables = [name.strip() for name in args.observables.split(",")]
        unknown = [name for name in observables if name not in sweeping.OBSERVABLES]
        if unknown:
            parser.exit(2, f"thickflow sweep: error: argument --observables: unknown {unknown[0]!r}; "
                           f"choose from {', '.join(sweeping.OBSERVABLES)}\n")
    if args.workers:
        from concurrent.futures import ProcessPoolExecutor
        with ProcessPoolExecutor(max_workers=args.workers) as pool:
            rows = sweeping.sweep(grid, observables, executor=pool, exact=exact)
    else:
        rows = sweeping.sweep(grid, observables, exact=exact)
    if args.output:
        with open(args.output, "w", encoding="utf-8", newline="") as fh:
            sweeping.write_csv(rows, fh)
    else:
        sweeping.write_csv(rows, sys.stdout)
    return 0


KEEP = 20          # events shown at each end of a long table


class _Progress:
    """A progress bar on stderr, only when stderr is a terminal."""

    def __init__(self, total):
        self.total = total
        self.on = total is not None and total > 2000 and sys.stderr.isatty()
        self.last = 0.0

    def update(self, done):
        if not self.on:
            return
        now = time.monotonic()
        if now - self.last < 0.2 and done < self.total:
            return
        self.last = now
        frac = done / self.total
        bar = "#" * int(30 * frac)
        sys.stderr.write(f"\r[{bar:<30}] {100 * frac:5.1f}%  {done}/{self.total} events")
        sys.stderr.flush()

    def close(self):
        if self.on:
            sys.stderr.write("\n")


def _write_atomically(path, text):
    """Write text to path through a temporary file and a rename, so a crash never leaves half a file."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".thickflow-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _build(args):
    """The simulation the flags ask for: resumed from a checkpoint, or new."""
    given = [f"--{n}" for n in ("v", "vu", "theta", "r0", "inflow", "pile", "far") if getattr(args, n) is not None]
    if args.resume:
        if given:
            raise ValueError(f"{', '.join(given)} cannot be combined with --resume: the checkpoint holds them")
        with open(args.resume, encoding="utf-8") as fh:
            return Simulation.from_json(fh.read())
    if args.r0 is not None and args.inflow is not None:
        raise ValueError("give either --r0 or --inflow, not both")
    model = ThickFlow(PAPER["v"] if args.v is None else args.v, PAPER["vu"] if args.vu is None else args.vu,
                      PAPER["theta"] if args.theta is None else args.theta, exact=args.exact)
    flow = dict(inflow=args.inflow) if args.inflow is not None else dict(r0=PAPER["r0"] if args.r0 is None else args.r0)
    return Simulation(model, pile=args.pile, far=args.far, **flow)


class _Record:
    """What a run keeps for its report: the first and last events, and running summaries."""

    def __init__(self, sim):
        self.sim = sim
        self.head, self.tail = [], deque(maxlen=KEEP)
        self.count = 0
        self.stalls, self.widths = deque(maxlen=KEEP), []
        self.first_stalls = []
        self.wall_slopes = deque(maxlen=KEEP)
        self.slope_checks = 0
        self.slope_equal = 0
        self.worst = None
        self.oracle = None
        if (not sim.inflow.breakpoints and not sim.initial_pile.breakpoints and sim.initial_pile.constant_left == 0
                and sim.far is None):
            self.oracle = analytic.PouringSolution.from_model(sim.model, sim.r0())
        self.last_stall = None
        self.width_range = None

    def add(self, ev):
        self.count += 1
        (self.head if len(self.head) < KEEP else self.tail).append(ev)
        if ev.kind in (EventKind.DOWNHILL_AT_FRONT, EventKind.FRONT_A_TO_B):
            if self.last_stall is not None:
                w = self.last_stall - ev.x
                lo, hi = self.width_range or (w, w)
                self.width_range = (min(lo, w), max(hi, w))
                if len(self.widths) < 2 * KEEP:
                    self.widths.append(w)
            elif self.oracle is not None:
                w = -ev.x
                self.width_range = (w, w)
                self.widths.append(w)
            self.last_stall = ev.x
            if len(self.first_stalls) < KEEP:
                self.first_stalls.append(ev.x)
            else:
                self.stalls.append(ev.x)
        if ev.kind is EventKind.UPHILL_AT_WALL and self.oracle is not None:
            m = (ev.index + 1) // 2 if ev.index % 2 == 0 else None
            if m is not None:
                slope = self.sim.profiles()[1].slope(self.sim.model.zero, side="left")
                paper = self.oracle.slope(m + 1)
                self.slope_checks += 1
                self.slope_equal += slope == paper
                diff = abs(slope - paper)
                self.worst = diff if self.worst is None or diff > self.worst else self.worst
                self.wall_slopes.append({"m": m + 1, "slope": slope, "eq12": paper, "equal": slope == paper})

    def rows(self):
        return self.head + list(self.tail)


def _simulate(args):
    sim = _build(args)
    model = sim.model
    for name in ("periods", "events"):
        value = getattr(args, name)
        if value is not None and value < 1:
            raise ValueError(f"--{name} must be a whole number >= 1 (got {value})")
    rec = _Record(sim)
    until = model.number(args.until, "--until") if args.until is not None else None
    total = None if until is not None else (args.events if args.events is not None else 2 * (args.periods or 10))
    progress = _Progress(total)
    counted = {"done": 0}

    def observe(_, ev):
        if ev is None:                               # record's sample at the end of --until
            return
        counted["done"] += 1
        done = counted["done"]
        rec.add(ev)
        if args.checkpoint and done % args.every == 0:
            _write_atomically(args.checkpoint, sim.to_json())
        if done % 1000 == 0:
            progress.update(done)

    try:
        span = dict(until=until) if until is not None else dict(events=total)
        record(sim, **span, every=1, observables=(), observer=observe)
    finally:
        progress.close()
    if args.checkpoint:
        _write_atomically(args.checkpoint, sim.to_json())
    return model, sim, rec


def _summary(model, sim, rec):
    out = {
        "time": sim.time,
        "front": sim.front,
        "zones": sim.zones(),
        "mass": sim.mass(),
        "events": rec.count,
        "layer_widths": rec.widths,
        "layer_width_range": list(rec.width_range) if rec.width_range else None,
        "stall_positions": rec.first_stalls + list(rec.stalls),
        "outflow": sim.outflow() if sim.spills else None,
        "outflow_rate": sim.outflow_rate(),
    }
    if rec.oracle is not None:
        out["lambda_formula"] = rec.oracle.layer_width
        out["slopes"] = list(rec.wall_slopes)
        out["slopes_checked"] = rec.slope_checks
        out["slopes_equal"] = rec.slope_equal
    return out


def _jsonable(value):
    if isinstance(value, Fraction):
        return str(value)
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, EventKind):
        return value.value
    return value


def _event_dict(ev):
    return {"n": ev.index, "kind": ev.kind.value, "time": ev.time, "x": ev.x,
            "emitted": ev.emitted, "front_speed": ev.front_speed}


def _render_table(model, rec, summary) -> str:
    out = io.StringIO()
    mode = "exact" if model.exact else "float"
    out.write(f"thickflow run: v = {_show(model.v)}, v_u = {_show(model.v_u)}, "
              f"theta_f = {_show(model.theta_f)}, {mode} arithmetic\n\n")
    head = ("n", "kind", "time", "time ~", "x", "x ~", "emitted slope", "front speed")
    rows = rec.rows()
    table = [head] + [
        (str(ev.index), ev.kind.value, _show(ev.time), _approx(ev.time), _show(ev.x), _approx(ev.x),
         _show(ev.emitted), _show(ev.front_speed)) for ev in rows]
    widths = [max(len(row[i]) for row in table) for i in range(len(head))]
    for i, row in enumerate(table):
        if i == len(rec.head) + 1 and rec.count > len(rows):
            out.write(f"  ... {rec.count - len(rows)} more events ...\n")
        out.write("  ".join(cell.rjust(w) for cell, w in zip(row, widths)).rstrip() + "\n")
    s = summary
    out.write("\nsummary\n")
    out.write(f"  {s['events']} events; time {_show(s['time'])}, front at x = {_show(s['front'])}, "
              f"mass {_show(s['mass'])}\n")
    if s.get("outflow") is not None:
        out.write(f"  spilled over the edge: {_show(s['outflow'])}, now at the rate {_show(s['outflow_rate'])}\n")
    if s["layer_width_range"]:
        lo, hi = s["layer_width_range"]
        width = _show(lo) if lo == hi else f"from {_show(lo)} to {_show(hi)}"
        formula = f"   [(v + v_u) r0 / (v_u theta_f) = {_show(s['lambda_formula'])}]" if "lambda_formula" in s else ""
        out.write(f"  layer width lambda (spacing of the stalls): {width}{formula}\n")
    stalls = s["stall_positions"]
    more = ", ..." if rec.count > len(rows) and len(stalls) >= 2 * KEEP else ""
    if stalls:
        out.write(f"  stall positions x_m: {', '.join(_show(x) for x in stalls[:KEEP])}{more}\n")
    if "slopes" in s:
        out.write(f"  slope at the wall after each uphill arrival, against eq. (12): "
                  f"{s['slopes_equal']} of {s['slopes_checked']} equal\n")
        for row in s["slopes"][:10]:
            mark = "equal" if row["equal"] else f"differs by {_approx(row['slope'] - row['eq12'])}"
            out.write(f"    m = {row['m']}: {_show(row['slope'])}   eq. (12): {_show(row['eq12'])}   {mark}\n")
    else:
        out.write("  (eq. (12) and the closed forms are for the paper's problem: constant r0 on an empty floor)\n")
    return out.getvalue()


def _render_csv(rows) -> str:
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["n", "kind", "time", "x", "emitted", "front_speed"])
    for ev in rows:
        d = _event_dict(ev)
        w.writerow([_show(d[k]) if k not in ("n", "kind") else d[k] for k in d])
    return out.getvalue()


def _cmd_run(args) -> int:
    model, sim, rec = _simulate(args)
    summary = _summary(model, sim, rec)
    if args.format == "table":
        text = _render_table(model, rec, summary)
    elif args.format == "csv":
        text = _render_csv(rec.rows())
    else:
        text = json.dumps(_jsonable({"events": [_event_dict(ev) for ev in rec.rows()], "summary": summary}),
                          indent=1) + "\n"
    if args.output:
        with open(args.output, "w", encoding="utf-8") as fh:
            fh.write(text)
    else:
        sys.stdout.write(text)
    return 0


def main(argv=None) -> int:
    """Entry point of the ``thickflow`` console script."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        if args.command == "figure":
            return _cmd_figure(args, parser)
        if args.command == "sweep":
            return _cmd_sweep(args, parser)
        return _cmd_run(args)
    except (ValueError, TypeError) as exc:
        parser.exit(2, f"thickflow {args.command}: error: {exc}\n")
    except UnsupportedRegimeError as exc:
        parser.exit(3, f"thickflow {args.command}: unsupported: {exc}\n")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
