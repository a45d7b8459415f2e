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
import sys
from fractions import Fraction

from . import analytic
from .engine import EventKind, Simulation
from .errors import UnsupportedRegimeError
from .model import ThickFlow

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
    run = sub.add_parser("run", help="pour onto an empty floor and print the events and a summary")
    run.add_argument("--v", type=_number, default=PAPER["v"], help="rolling speed v (default 3/10)")
    run.add_argument("--vu", type=_number, default=PAPER["vu"], help="uphill speed v_u (default 1)")
    run.add_argument("--theta", type=_number, default=PAPER["theta"], help="repose slope theta_f (default 1/2)")
    run.add_argument("--r0", type=_number, default=PAPER["r0"], help="inflow thickness r0 (default 1)")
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


def _simulate(args):
    model = ThickFlow(args.v, args.vu, args.theta, exact=args.exact)
    sim = Simulation(model, r0=args.r0)
    for name in ("periods", "events"):
        value = getattr(args, name)
        if value is not None and value < 1:
            raise ValueError(f"--{name} must be a whole number >= 1 (got {value})")
    rows = []
    wall_slopes = []

    def record(ev):
        rows.append(ev)
        if ev.kind is EventKind.UPHILL_AT_WALL:
            wall_slopes.append(sim.profiles()[1].slope(model.zero, side="left"))

    if args.until is not None:
        until = model.number(args.until, "--until")
        while sim.next_event_time() is not None and sim.next_event_time() <= until:
            record(sim.step())
        sim.run_until(until)
    else:
        n = args.events if args.events is not None else 2 * (args.periods or 10)
        for _ in range(n):
            record(sim.step())
    return model, sim, rows, wall_slopes


def _summary(model, sim, rows, wall_slopes, r0):
    oracle = analytic.PouringSolution.from_model(model, r0)
    stalls = [ev.x for ev in rows if ev.kind is not EventKind.UPHILL_AT_WALL]
    widths = [a - b for a, b in zip([model.zero] + stalls, stalls)]
    slopes = []
    for m, slope in enumerate(wall_slopes, start=1):
        paper = oracle.slope(m + 1)
        slopes.append({"m": m + 1, "slope": slope, "eq12": paper, "equal": slope == paper})
    return {
        "time": sim.time,
        "front": sim.front,
        "mass": sim.mass(),
        "layer_widths": widths,
        "lambda_formula": oracle.layer_width,
        "stall_positions": stalls,
        "slopes": slopes,
    }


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


def _render_table(model, rows, summary) -> str:
    out = io.StringIO()
    mode = "exact" if model.exact else "float"
    out.write(f"thickflow run: v = {_show(model.v)}, v_u = {_show(model.v_u)}, "
              f"theta_f = {_show(model.theta_f)}, {mode} arithmetic\n\n")
    head = ("n", "kind", "time", "time ~", "x", "x ~", "emitted slope", "front speed")
    table = [head] + [
        (str(ev.index), ev.kind.value, _show(ev.time), _approx(ev.time), _show(ev.x), _approx(ev.x),
         _show(ev.emitted), _show(ev.front_speed)) for ev in rows]
    widths = [max(len(row[i]) for row in table) for i in range(len(head))]
    for row in table:
        out.write("  ".join(cell.rjust(w) for cell, w in zip(row, widths)).rstrip() + "\n")
    s = summary
    out.write("\nsummary\n")
    out.write(f"  time {_show(s['time'])}, front at x = {_show(s['front'])}, mass {_show(s['mass'])}\n")
    distinct = sorted(set(s["layer_widths"]), key=float)
    out.write(f"  layer width lambda (spacing of the stalls): {', '.join(_show(w) for w in distinct)}"
              f"   [(v + v_u) r0 / (v_u theta_f) = {_show(s['lambda_formula'])}]\n")
    out.write(f"  stall positions x_m: {', '.join(_show(x) for x in s['stall_positions'])}\n")
    out.write("  slope at the wall after each uphill arrival, against eq. (12):\n")
    for row in s["slopes"]:
        mark = "equal" if row["equal"] else f"differs by {_approx(row['slope'] - row['eq12'])}"
        out.write(f"    m = {row['m']}: {_show(row['slope'])}   eq. (12): {_show(row['eq12'])}   {mark}\n")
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
    model, sim, rows, wall_slopes = _simulate(args)
    summary = _summary(model, sim, rows, wall_slopes, sim.r0())
    if args.format == "table":
        text = _render_table(model, rows, summary)
    elif args.format == "csv":
        text = _render_csv(rows)
    else:
        text = json.dumps(_jsonable({"events": [_event_dict(ev) for ev in rows], "summary": summary}),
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
