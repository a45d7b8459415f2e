"""The ``thickflow`` command line.

``thickflow run`` pours onto an empty floor with the parameters of the paper's figures
(v = 3/10, v_u = 1, theta_f = 1/2, r0 = 1, so v/v_u = 0.3), prints the event table of the first
10 periods in exact arithmetic, then a summary of what it measured: the events by kind, the state
at the end and the mass balance, and, in the paper's problem, the layer width lambda, the stall
positions and the slopes against the paper's closed forms (eqs. 8 and 12), with a verdict. Every
measured number comes from the engine; the closed forms (``thickflow_events.analytic``) appear
only in the columns that compare with them. ``--format csv`` and ``--format json`` stream every
event as it comes (to standard output or to ``-o FILE``).

``thickflow figure {1,2,3,layers} -o FILE`` draws the paper's Figs. 1-3 or the pile's internal
layers from the engine, and ``thickflow figure scenario`` the space-time diagram, the profiles
and the layers of any scenario (``--pile``, ``--inflow``, ``--far``, ``--until``); PNG, SVG or
PDF by the suffix; needs ``pip install 'thickflow_events[plot]'``.

``thickflow sweep --v 1/10,3/10 --r0 1,2 --stall 100 -o out.csv`` runs a grid of parameters (the
product of the comma-separated lists) and writes a CSV of what the engine measures at the Nth
stall: the layer width lambda (the spacing of the last two stalls), the front, the slopes and the
height at the wall, the time; exact values as p/q strings. ``--workers N`` runs the points in a
pool of N processes.

Numbers are written ``3/10`` (exact) or ``0.3`` (a decimal point or an exponent makes a float, and
a float anywhere makes the run a float run). A bad value exits with code 2 and one line naming the
flag, the value and the fix; an unsupported regime exits with code 3; Ctrl-C writes a last
checkpoint (with ``--checkpoint``) and exits with code 130.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import re
import signal
import sys
import tempfile
import threading
from collections import Counter, deque
from fractions import Fraction
from typing import IO, TYPE_CHECKING, Any, Callable, Iterable, Sequence, Union

from .errors import UnsupportedRegimeError
from .events import Event, EventKind
from .far import ClosedWall, OpenEdge

if TYPE_CHECKING:                      # the engine imports numpy: loaded only when a command runs
    from .engine import Simulation
    from .model import ThickFlow

def _optional_orjson() -> Any:
    """orjson (the extra 'fast', with which the float exports are written about twice as fast),
    or None when it is not installed (the exports then fall back to repr)."""
    try:
        return importlib.import_module("orjson")
    except ImportError:                # pragma: no cover - depends on the install
        return None


_orjson: Any = _optional_orjson()

__all__ = ["main"]

Number = Union[Fraction, float]

_PLOT_HINT = "pip install 'thickflow_events[plot]'"

PAPER: dict[str, Fraction] = {"v": Fraction(3, 10), "vu": Fraction(1), "theta": Fraction(1, 2), "r0": Fraction(1)}

#: The relative tolerance of the float verdicts (``--rtol``): float runs agree with exact ones to it.
RTOL = 1e-9

KEEP = 20          # events shown at each end of a long table
BATCH = 1024       # events stepped between two writes of the rows
SHOW = 3           # rows of each check shown at each end of a long run

#: Event kinds at which the front changes speed: the stalls of the paper's problem.
_STALLS = frozenset((EventKind.FRONT_A_TO_B, EventKind.DOWNHILL_AT_FRONT))


class CliError(Exception):
    """A bad command line: the message names the flag, the value and the fix (exit code 2)."""


# --- parsing numbers ------------------------------------------------------------------------------

def _number(text: str) -> Number:
    """Parse '3/10', '2' or '0.3': exact when written as an integer or a fraction.

    >>> _number("3/10"), _number("2"), _number("0.3"), _number("-3/10")
    (Fraction(3, 10), Fraction(2, 1), 0.3, Fraction(-3, 10))
    """
    text = text.strip()
    try:
        if any(c in text.lower() for c in ".e") and "/" not in text:
            value = float(text)
            if not math.isfinite(value):
                raise ValueError(text)
            return value
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a finite number; write a rational like 3/10 or a float like 0.3") from None


def _number_list(text: str) -> list[Number]:
    """Parse a comma-separated list of numbers: '1/10,3/10,0.5'.

    >>> _number_list("1/10, 2")
    [Fraction(1, 10), Fraction(2, 1)]
    """
    items = [item.strip() for item in text.split(",")]
    if not all(items):
        raise argparse.ArgumentTypeError(f"{text!r} has an empty item; write a list like 1/10,3/10,1/2")
    return [_number(item) for item in items]


def _whole(text: str) -> int:
    """argparse type: a whole number >= 1 (ArgumentTypeError otherwise)."""
    try:
        n = int(text.strip())
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"{text.strip()!r} is not a whole number >= 1")
    return n


def _stall_list(text: str) -> list[int]:
    """Parse a comma-separated list of stall numbers >= 1: '10,100'."""
    return [_whole(item) for item in text.split(",")]


def _positive_int(text: str) -> int:
    """argparse type of the counts (``--events``, ``--every`` ...): a whole number >= 1."""
    return _whole(text)


def _rtol(text: str) -> float:
    """argparse type of ``--rtol``: a finite relative tolerance >= 0."""
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"{text!r} is not a relative tolerance >= 0; write e.g. 1e-9")
    return value


def _pairs(text: str) -> list[tuple[Number, Number]]:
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


def _far(text: str) -> OpenEdge | ClosedWall:
    """Parse 'edge:-10' or 'wall:-5' into an OpenEdge or a ClosedWall.

    >>> _far("wall:-5")
    ClosedWall(at=Fraction(-5, 1))
    """
    kind, sep, at = text.partition(":")
    if not sep or kind not in ("edge", "wall"):
        raise argparse.ArgumentTypeError(f"{text!r} is not a far boundary; write edge:-10 or wall:-5")
    return (OpenEdge if kind == "edge" else ClosedWall)(at=_number(at))


def _numbers_in(value: Any) -> list[Number]:
    """Every number a parsed flag value holds (a number, a list, pairs, a far boundary)."""
    if value is None:
        return []
    if isinstance(value, (OpenEdge, ClosedWall)):
        return [value.at]
    if isinstance(value, (list, tuple)):
        return [x for item in value for x in _numbers_in(item)]
    return [value]


def _exact_fix(value: float) -> str:
    """The rational a float was written for: 0.3 -> '3/10'."""
    return str(Fraction(repr(value)))


def _cli_text(message: str) -> str:
    """An error message of the library in the command line's words: Fraction(13, 5) -> 13/5.

    >>> _cli_text("v must be a positive number (got Fraction(-3, 10)); pass Fraction('2.5') instead")
    'v must be a positive number (got -3/10); pass 5/2 instead'
    """
    message = re.sub(r"Fraction\((-?\d+), (\d+)\)", lambda m: str(Fraction(int(m[1]), int(m[2]))), message)

    def quoted(m: re.Match[str]) -> str:
        try:
            return str(Fraction(m[1]))
        except (ValueError, ZeroDivisionError):
            return m[1]
    return re.sub(r"Fraction\('([^']*)'\)", quoted, message)


def _show(value: Any) -> str:
    """A value as the tables print it: ``p/q`` for a Fraction, ``repr`` for a float, ``-`` for None."""
    if value is None:
        return "-"
    if isinstance(value, Fraction):
        return str(value)
    return repr(value)


def _approx(value: Any) -> str:
    """A value to 6 significant digits, ``-`` for None."""
    return "-" if value is None else f"{float(value):.6g}"


# --- the parser -------------------------------------------------------------------------------------

def _number_type_flags(parser: argparse.ArgumentParser, float_when: str = "any value has a decimal point") -> None:
    """``--exact`` / ``--float``, one of the two, into ``exact`` (None: decided by the values)."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--exact", dest="exact", action="store_const", const=True, default=None,
                       help="exact rational arithmetic (the default when every value is rational)")
    group.add_argument("--float", dest="exact", action="store_const", const=False,
                       help=f"float arithmetic (the default when {float_when})")


def _parser() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    """The argument parser of ``thickflow`` and the parsers of its commands, by name."""
    from . import __version__
    p = argparse.ArgumentParser(prog="thickflow", description=(__doc__ or "").splitlines()[0],
                epilog="Rationals are written 3/10; a number with a decimal point is a float.")
    p.add_argument("--version", action="version", version=f"thickflow {__version__}",
                   help="print the version of thickflow_events and exit")
    sub = p.add_subparsers(dest="command", metavar="{run,figure,sweep}")
    run = sub.add_parser("run", help="pour (by default onto an empty floor) and print the events and a summary",
                         description="Run one scenario and print its events and a summary of what was measured.")
    run.add_argument("--v", type=_number, help="rolling speed v (default 3/10)")
    run.add_argument("--vu", type=_number, help="uphill speed v_u (default 1)")
    run.add_argument("--theta", type=_number, help="repose slope theta_f (default 1/2)")
    run.add_argument("--r0", type=_number, help="constant inflow thickness r0 (default 1)")
    run.add_argument("--inflow", type=_pairs, help="inflow schedule t:r0,t:r0,... (a repeated t is a jump), "
                                                   "e.g. 0:1,20:1,20:0 to stop at t = 20")
    run.add_argument("--pile", type=_pairs, help="initial static pile x:h,...,0:h (x ascending, ending at 0), "
                                                 "e.g. --pile -4:0,0:2")
    run.add_argument("--far", type=_far, help="far boundary: edge:-L (an open edge) or wall:-L (a closed cell), "
                                              "e.g. --far edge:-10")
    run.add_argument("--theta-max", dest="theta_max", type=_number,
                     help="the steepest slope a static pile stands at (default theta_f); the pile's slopes "
                          "above theta_f are metastable, e.g. --theta-max 4/5 --pile=-10:0,0:7")
    run.add_argument("--rolling", type=_pairs,
                     help="a rolling layer at t = 0, x:r,... (x ascending, <= 0; a repeated x is a jump; r = 0 "
                          "outside), e.g. --rolling=-3:1,-2:1; with neither --r0 nor --inflow nothing is poured")
    run.add_argument("--checkpoint", metavar="FILE",
                     help="write a checkpoint to FILE (atomically) every --every events, at the end and on Ctrl-C")
    run.add_argument("--every", type=_positive_int, metavar="N",
                     help="events between checkpoints (default 100000; needs --checkpoint)")
    run.add_argument("--resume", metavar="FILE", help="resume from a checkpoint; --events/--periods count from there")
    _number_type_flags(run)
    span = run.add_mutually_exclusive_group()
    span.add_argument("--periods", type=_positive_int, help="number of periods (two events each; default 10)")
    span.add_argument("--events", type=_positive_int, help="number of events")
    span.add_argument("--until", type=_number, metavar="T", help="run until the time T")
    run.add_argument("--format", choices=("table", "csv", "json"), default="table",
                     help="table (default): the two ends of the event table and a summary, for reading; "
                          "csv or json: every event, for machines (json adds the summary)")
    run.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of standard output")
    run.add_argument("--rtol", type=_rtol, default=RTOL,
                     help=f"relative tolerance of the float verdicts against the closed forms and the mass "
                          f"balance (default {RTOL:g})")

    fig = sub.add_parser("figure", help="draw the paper's Figs. 1-3, the pile's layers, or any scenario",
                         description="Draw a figure from the engine's exact events, to PNG, SVG or PDF.")
    fig.add_argument("which", choices=("1", "2", "3", "layers", "scenario"),
                     help="1: profiles over one period; 2: space-time diagram; 3: slope against time; "
                          "layers: the isochrones inside the pile; scenario: the space-time diagram, the "
                          "profiles and the layers of the scenario given by the flags")
    fig.add_argument("-o", "--output", required=True, metavar="FILE",
                     help="the image file, ending in .png, .svg or .pdf")
    fig.add_argument("--v", type=_number, help="rolling speed v (default 3/10)")
    fig.add_argument("--vu", type=_number, help="uphill speed v_u (default 1)")
    fig.add_argument("--theta", type=_number, help="repose slope theta_f (default 1/2)")
    fig.add_argument("--r0", type=_number, help="inflow thickness r0 (default 1)")
    fig.add_argument("--inflow", type=_pairs, help="scenario only: inflow schedule t:r0,t:r0,...")
    fig.add_argument("--pile", type=_pairs, help="scenario only: initial static pile x:h,...,0:h")
    fig.add_argument("--far", type=_far, help="scenario only: far boundary edge:-L or wall:-L")
    fig.add_argument("--theta-max", dest="theta_max", type=_number,
                     help="scenario only: the steepest slope a static pile stands at (default theta_f)")
    fig.add_argument("--rolling", type=_pairs,
                     help="scenario only: a rolling layer at t = 0, x:r,...; with neither --r0 nor --inflow "
                          "nothing is poured")
    fig.add_argument("--until", type=_number, metavar="T",
                     help="scenario only: draw up to the time T (default: the time of 6 periods of the "
                          "paper's problem with this r0)")
    _number_type_flags(fig)
    fig.add_argument("--periods", type=_positive_int,
                     help="periods drawn by figures 2, 3 and layers (defaults 4, 6, 6)")
    fig.add_argument("--period", type=_positive_int, help="the period figure 1 shows (default 1)")

    sw = sub.add_parser("sweep", help="measure the engine at the Nth stall over a grid of parameters; write CSV",
                        description="Measure the paper's problem at its Nth stall over a grid of parameters.")
    sw.add_argument("--v", type=_number_list, default=[PAPER["v"]], help="list of v (default 3/10)")
    sw.add_argument("--vu", type=_number_list, default=[PAPER["vu"]], help="list of v_u (default 1)")
    sw.add_argument("--theta", type=_number_list, default=[PAPER["theta"]], help="list of theta_f (default 1/2)")
    sw.add_argument("--r0", type=_number_list, default=[PAPER["r0"]], help="list of r0 (default 1)")
    sw.add_argument("--stall", type=_stall_list, default=[10], help="list of stall numbers N (default 10)")
    sw.add_argument("--observables", help="comma-separated observables (default: layer_width, front, "
                                          "wall_slope, emitted_slope, wall_height, time)")
    _number_type_flags(sw, "any value is a float")
    sw.add_argument("--workers", type=_positive_int, help="run the points in a pool of this many processes")
    sw.add_argument("-o", "--output", metavar="FILE", help="write the CSV to FILE instead of standard output")
    return p, {"run": run, "figure": fig, "sweep": sw}


def _value_options(subs: dict[str, argparse.ArgumentParser]) -> set[str]:
    """The option strings that take a value."""
    return {opt for sp in subs.values() for a in sp._actions if a.nargs != 0 for opt in a.option_strings}


_NEGATIVE = re.compile(r"^-[0-9.]")


def _join_negatives(argv: Sequence[str], takes_value: set[str]) -> list[str]:
    """``--v -3/10`` as ``--v=-3/10``: argparse reads a value that starts with a minus as a flag.

    >>> _join_negatives(["run", "--v", "-3/10", "--pile", "-4:0,0:2", "--float"], {"--v", "--pile"})
    ['run', '--v=-3/10', '--pile=-4:0,0:2', '--float']
    """
    out: list[str] = []
    for token in argv:
        if out and out[-1] in takes_value and _NEGATIVE.match(token):
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


# --- paths --------------------------------------------------------------------------------------

def _check_output(flag: str, path: str) -> None:
    """Refuse, before any work, an output path that cannot be written."""
    if os.path.isdir(path):
        raise CliError(f"argument {flag}: {path!r} is a folder; give a file name, e.g. {os.path.join(path, 'out')!r}")
    folder = os.path.dirname(path) or "."
    if not os.path.isdir(folder):
        raise CliError(f"argument {flag}: the folder {folder!r} of {path!r} does not exist; "
                       f"create it first or write somewhere else")
    if not os.access(folder, os.W_OK | os.X_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise CliError(f"argument {flag}: {path!r} cannot be written (permission denied); choose another path")


def _check_input(flag: str, path: str) -> None:
    """Check that an input file exists, is a file and can be read (CliError naming the flag and the
    path).
    """
    if not os.path.exists(path):
        raise CliError(f"argument {flag}: no such file: {path!r}; give the path of a checkpoint "
                       f"written with --checkpoint")
    if os.path.isdir(path):
        raise CliError(f"argument {flag}: {path!r} is a folder, not a checkpoint file")
    if not os.access(path, os.R_OK):
        raise CliError(f"argument {flag}: {path!r} cannot be read (permission denied)")


def _umask() -> int:
    """The process's umask (read without changing it), which the checkpoint files follow."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _write_atomically(path: str, text: str) -> None:
    """Write text to path through a temporary file and a rename, so a crash never leaves half a file.

    The file gets the permissions of any new file (0666 less the umask), like ``open``."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".thickflow-", suffix=".tmp", dir=folder)
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


# --- the number type of a run ---------------------------------------------------------------------

_MODEL_FLAGS = (("v", "--v", "v"), ("vu", "--vu", "v_u"), ("theta", "--theta", "theta_f"))
_SCENARIO_FLAGS = ("r0", "inflow", "pile", "far", "until", "theta_max", "rolling")


def _decide_exact(args: argparse.Namespace, names: Iterable[str]) -> bool:
    """The README's rule: a number with a decimal point is a float, and makes the run a float run.

    ``--exact`` with a float anywhere is refused, naming the flag and the rational to write."""
    floats = [(name, x) for name in names for x in _numbers_in(getattr(args, name)) if isinstance(x, float)]
    if args.exact is True and floats:
        name, x = floats[0]
        raise CliError(f"argument --{name}: {x!r} has a decimal point, so it is a float, but --exact asks "
                       f"for an exact run; write {_exact_fix(x)} or drop --exact")
    if args.exact is False or floats:
        return False
    return True


def _model(args: argparse.Namespace) -> ThickFlow:
    """The ``ThickFlow`` of the flags ``--v``, ``--vu`` and ``--theta`` (the paper's values by
    default), exact or float.
    """
    from .model import ThickFlow
    exact = _decide_exact(args, [a for a, _, _ in _MODEL_FLAGS] + list(_SCENARIO_FLAGS))
    values = {}
    for attr, flag, name in _MODEL_FLAGS:
        value = getattr(args, attr)
        value = PAPER[attr] if value is None else value
        if not value > 0:
            raise CliError(f"argument {flag}: {name} must be a positive number (got {_show(value)})")
        values[name] = value
    theta_max = getattr(args, "theta_max", None)
    if theta_max is not None and not theta_max >= values["theta_f"]:
        raise CliError(f"argument --theta-max: theta_max = {_show(theta_max)} is below theta_f = "
                       f"{_show(values['theta_f'])}; give a value >= theta_f, or leave it out")
    return ThickFlow(values["v"], values["v_u"], values["theta_f"], theta_max=theta_max, exact=exact)


def _in_run(model: ThickFlow, flag: str, value: Number, where: str = "this run") -> Number:
    """A flag's value in the run's number type; a float for an exact run is refused in CLI words."""
    if isinstance(value, float) and model.exact:
        raise CliError(f"argument {flag}: {value!r} has a decimal point, so it is a float, but {where} is "
                       f"exact; write {_exact_fix(value)} (or use --float for a new run)")
    result: Number = model.number(value, flag)
    return result


# --- the run ----------------------------------------------------------------------------------------

def _build(args: argparse.Namespace) -> Simulation:
    """The simulation the flags ask for: resumed from a checkpoint, or new."""
    from .engine import Simulation
    if args.resume:
        given = [f"--{n.replace('_', '-')}" for n in ("v", "vu", "theta", "r0", "inflow", "pile", "far",
                                                        "theta_max", "rolling") if getattr(args, n) is not None]
        if args.exact is not None:
            given.append("--exact" if args.exact else "--float")
        if given:
            raise CliError(f"argument --resume: {', '.join(given)} cannot be combined with --resume: "
                           f"the checkpoint holds the model, the scenario and the number type; drop "
                           f"{'it' if len(given) == 1 else 'them'}")
        try:
            with open(args.resume, encoding="utf-8") as fh:
                text = fh.read()
        except (OSError, UnicodeDecodeError) as exc:
            raise CliError(f"argument --resume: {args.resume!r} cannot be read ({exc})") from None
        try:
            return Simulation.from_json(text)
        except (ValueError, TypeError, KeyError) as exc:
            raise CliError(f"argument --resume: {args.resume!r} is not a valid checkpoint: "
                           f"{_cli_text(str(exc))}") from None
    if args.r0 is not None and args.inflow is not None:
        raise CliError("argument --inflow: give either --r0 or --inflow, not both")
    model = _model(args)
    if args.inflow is not None:
        flow: dict[str, Any] = {"inflow": [(_in_run(model, "--inflow", t), _in_run(model, "--inflow", q))
                                           for t, q in args.inflow]}
    elif args.rolling is not None and args.r0 is None:
        flow = {}                                  # an avalanche started by a pulse: nothing is poured
    else:
        r0 = PAPER["r0"] if args.r0 is None else args.r0
        if not r0 > 0:
            raise CliError(f"argument --r0: r0 must be a positive number (got {_show(r0)}); for an inflow "
                           f"that starts later or stops, give --inflow t:r0,... instead")
        flow = {"r0": r0}
    pile = None if args.pile is None else [(_in_run(model, "--pile", x), _in_run(model, "--pile", h))
                                           for x, h in args.pile]
    if args.rolling is not None:
        flow["rolling"] = [(_in_run(model, "--rolling", x), _in_run(model, "--rolling", r)) for x, r in args.rolling]
    try:
        return Simulation(model, pile=pile, far=args.far, **flow)
    except (ValueError, TypeError) as exc:
        raise CliError(_cli_text(str(exc))) from None


class _Check:
    """One measured quantity against its closed form, at every event where it is measured."""

    def __init__(self, what: str, formula: str, exact: bool, rtol: float):
        self.what, self.formula, self.exact, self.rtol = what, formula, exact, rtol
        self.count = 0
        self.equal = 0
        self.worst = 0.0
        self.worst_m: int | None = None
        self.first: list[tuple[int, Any, Any]] = []
        self.last: deque[tuple[int, Any, Any]] = deque(maxlen=SHOW)

    def add(self, m: int, measured: Any, formula: Any) -> None:
        """Count one comparison of a measured value with the formula at stall m, and keep it if it
        is among the rows shown.
        """
        self.count += 1
        if self.exact:
            self.equal += measured == formula
        else:
            rel = abs(measured - formula)
            if formula:
                rel /= abs(formula)
            if rel > self.worst or self.worst_m is None:
                self.worst, self.worst_m = rel, m
        if self.count <= SHOW:
            self.first.append((m, measured, formula))
        else:
            self.last.append((m, measured, formula))

    def add_floats(self, ms: Any, measured: Any, formula: Any) -> None:
        """``add`` for each entry of three numpy arrays, in float mode (one pass, no loop per row)."""
        import numpy as np
        n = len(ms)
        if not n:
            return
        scale = np.abs(formula)
        rel = np.abs(measured - formula) / np.where(scale == 0, 1.0, scale)
        i = int(np.argmax(rel))
        if rel[i] > self.worst or self.worst_m is None:
            self.worst, self.worst_m = float(rel[i]), int(ms[i])
        room = max(SHOW - self.count, 0)
        self.count += n
        for j in [*range(min(room, n)), *range(max(room, n - SHOW), n)]:
            (self.first if j < room else self.last).append(
                (int(ms[j]), float(measured[j]), float(formula[j])))

    @property
    def agrees(self) -> bool:
        """True when every value equals the formula (exact), or the worst relative difference is
        within the tolerance (float).
        """
        return self.equal == self.count if self.exact else self.worst <= self.rtol

    def verdict(self) -> str:
        """The one-line verdict: how many are equal, or the worst relative difference against the
        tolerance.
        """
        if self.exact:
            return f"{self.equal} of {self.count} equal"
        where = f" at m = {self.worst_m}" if self.worst_m is not None else ""
        return (f"worst relative difference {self.worst:.3g}{where}, tolerance {self.rtol:g}: "
                f"{'agree' if self.agrees else 'DISAGREE'}")

    def rows(self) -> list[tuple[int, Any, Any]]:
        """The rows kept to show: the first and the last comparisons."""
        return self.first + list(self.last)

    def report(self) -> dict[str, Any]:
        """The check as a dict for the summary: what was measured, against what, the verdict and the
        rows.
        """
        out: dict[str, Any] = {"measured": self.what, "against": self.formula, "count": self.count,
                               "agree": self.agrees}
        if self.exact:
            out["equal"] = self.equal
        else:
            out.update({"worst_relative_difference": self.worst, "worst_at_m": self.worst_m,
                        "tolerance": self.rtol})
        out["rows"] = [{"m": m, "measured": a, "formula": b} for m, a, b in self.rows()]
        return out


class _Paper:
    """The paper's measures along a run of its problem, each against the paper's closed form.

    In the paper's problem the odd events 2m - 1 are the stalls m, at the stall positions x_m; the
    layer width is measured as the spacing x_{m-1} - x_m of consecutive stalls of this run (x_0 = 0,
    the wall), and the slope of h the front emits at stall m (it reaches the wall at t_2m) is eq.
    (12) for m + 1."""

    def __init__(self, sim: Simulation, rtol: float):
        from .analytic import PouringSolution
        self.oracle = PouringSolution.from_model(sim.model, sim.r0())
        self.lam = self.oracle.layer_width
        exact = sim.exact
        self.prev: tuple[int, Any] | None = (0, sim.model.zero) if sim.event_count == 0 else None
        self.positions = _Check("the stall position x_m, at each stall", "-m lambda (eq. 8)", exact, rtol)
        self.widths = _Check("the layer width x_{m-1} - x_m, the spacing of consecutive stalls",
                             "lambda = (v + v_u) r0 / (v_u theta_f)", exact, rtol)
        self.slopes = _Check("the slope of h the front emits at stall m (the wall's slope from t_2m on)",
                             "eq. (12) for m + 1", exact, rtol)
        self.out_of_step = 0

    def add(self, ev: Event) -> None:
        """Compare a stall event of the paper's problem with eqs. (8) and (12); events between
        stalls are counted out of step.
        """
        if ev.index % 2 == 0:                   # not where the paper's problem has its stalls
            self.out_of_step += 1
            return
        oracle = self.oracle
        m = (ev.index + 1) // 2
        lam = self.lam
        self.positions.add(m, ev.x, -m * lam)          # eq. (8): x_m = -m lambda
        prev = self.prev
        if prev is not None and prev[0] == m - 1:
            self.widths.add(m, prev[1] - ev.x, lam)
        self.prev = (m, ev.x)
        if ev.emitted is not None:
            self.slopes.add(m, ev.emitted, oracle.slope(m + 1))

    def add_batch(self, batch: list[Event]) -> None:
        """``add`` for every stall of a batch of events; in float mode, on arrays."""
        stalls = [ev for ev in batch if ev.kind in _STALLS]
        if self.slopes.exact:
            for ev in stalls:
                self.add(ev)
            return
        import numpy as np
        odd = [ev for ev in stalls if ev.index % 2]
        self.out_of_step += len(stalls) - len(odd)
        if not odd:
            return
        ms = np.array([(ev.index + 1) // 2 for ev in odd])
        xs = np.array([ev.x for ev in odd], dtype=float)
        lam = float(self.lam)
        self.positions.add_floats(ms, xs, -ms * lam)           # eq. (8): x_m = -m lambda
        prev = self.prev if self.prev is not None else (-1, 0.0)
        before_m = np.concatenate(([prev[0]], ms[:-1]))
        before_x = np.concatenate(([float(prev[1])], xs[:-1]))
        follows = before_m == ms - 1
        widths = (before_x - xs)[follows]
        self.widths.add_floats(ms[follows], widths, np.full(len(widths), lam))
        self.prev = (int(ms[-1]), float(xs[-1]))
        emits = [j for j, ev in enumerate(odd) if ev.emitted is not None]
        if emits:
            em = ms[emits]
            self.slopes.add_floats(em, np.array([odd[j].emitted for j in emits], dtype=float),
                                   self.oracle.slopes(em + 1))

    def checks(self) -> list[_Check]:
        """The three checks: layer widths, stall positions, emitted slopes."""
        return [self.widths, self.positions, self.slopes]


def _is_paper_problem(sim: Simulation) -> bool:
    """True when the run is the paper's problem: a constant inflow onto an empty flat floor, no far
    boundary.
    """
    return (not sim.inflow.breakpoints and not sim.initial_pile.breakpoints and sim.initial_pile.constant_left == 0
            and sim.far is None and sim.r0() > 0 and sim.initial_mass == 0)


def _scenario_words(sim: Simulation) -> str:
    """What makes the run another scenario than the paper's, in words (``a pile and a far
    boundary``).
    """
    parts = []
    if sim.initial_pile.breakpoints or sim.initial_pile.constant_left != 0:
        parts.append("a pile")
    if sim.initial_layer is not None:
        parts.append("a rolling layer")
    if sim.inflow.breakpoints:
        parts.append("an inflow schedule")
    elif not sim.r0() > 0:
        parts.append("no inflow")
    if sim.far is not None:
        parts.append("a far boundary")
    return " and ".join(parts) or "another scenario"


# --- outputs ----------------------------------------------------------------------------------------

class _CsvOut:
    """Every event as a CSV row, as it comes: exact values as p/q, floats as repr, None as empty."""

    def __init__(self, fh: IO[str]):
        self.fh = fh
        self.write = fh.write
        fh.write("n,kind,time,x,emitted,front_speed\n")

    def event(self, ev: Event) -> None:
        """Write one event row."""
        self.events([ev])

    def events(self, batch: list[Event]) -> None:
        """Write a batch of event rows at once."""
        fast = _fast_json(batch)
        if fast is not None:
            # [[1,"front_a_to_b",2.5,-2.6,null,-0.13],[...]] -> one row per event, None empty.
            self.write(fast[2:-2].replace(b"],[", b"\n").replace(b'"', b"").replace(b"null", b"")
                       .decode("ascii") + "\n")
            return
        # No cell needs quoting: kinds are identifiers and numbers print as 13/5 or 2.6 (format()
        # of a Fraction is its p/q, of a float its repr).
        self.write("".join([f"{e.index},{e.kind.value},{e.time},{e.x},"
                            f"{'' if e.emitted is None else e.emitted},"
                            f"{'' if e.front_speed is None else e.front_speed}\n" for e in batch]))

    def finish(self, summary: dict[str, Any], text: str) -> None:
        """Nothing to add: a CSV export holds the events only."""
        pass


def _fast_json(batch: list[Event]) -> bytes | None:
    """A float batch's events as the JSON array of their rows ``[n, kind, time, x, emitted,
    front_speed]``, written by orjson (the extra ``fast``), or None: without orjson, for an empty
    batch, or when a value is not a float, an int or None (an exact run's rationals).

    orjson writes each float in its shortest round-trip form, as ``repr`` does (``1e-5`` may read
    ``0.00001``: the same float), about twenty times faster; a float run's events are finite (the
    model refuses non-finite input and the number policy keeps them so), and no kind's name holds
    a comma, a quote or ``null``, so the array maps onto CSV and JSON rows by text alone.
    """
    if _orjson is None or not batch or isinstance(batch[0].time, Fraction):
        return None
    try:
        data: bytes = _orjson.dumps([(e.index, e.kind, e.time, e.x, e.emitted, e.front_speed) for e in batch])
    except TypeError:                   # a value orjson cannot write: the exact path writes it
        return None
    return data


def _jnum(value: Any) -> str:
    """A number as a JSON value: a float as itself (null if not finite), an int bare, an exact
    rational as ``"p/q"``.
    """
    if value is None:
        return "null"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else "null"
    if isinstance(value, int):
        return str(value)
    return f'"{value}"'                     # an exact rational, as "p/q"


class _JsonOut:
    """``{"events": [...], "summary": {...}}``, the events streamed as they come."""

    def __init__(self, fh: IO[str]):
        self.fh = fh
        self.sep = "\n "
        fh.write('{"events": [')

    def event(self, ev: Event) -> None:
        """Write one event as a JSON object of the ``events`` list."""
        self.fh.write(f'{self.sep}{{"n": {ev.index}, "kind": "{ev.kind.value}", "time": {_jnum(ev.time)}, '
                      f'"x": {_jnum(ev.x)}, "emitted": {_jnum(ev.emitted)}, '
                      f'"front_speed": {_jnum(ev.front_speed)}}}')
        self.sep = ",\n "

    def events(self, batch: list[Event]) -> None:
        """Write a batch of events."""
        fast = _fast_json(batch)
        if fast is None:
            for ev in batch:
                self.event(ev)
            return
        # [[n,kind,time,x,emitted,front_speed],...] -> {"n": n, "kind": kind, ...} objects.
        rows = fast[2:-2].decode("ascii").split("],[")
        objects = [f'{{"n": {n}, "kind": {k}, "time": {t}, "x": {x}, "emitted": {e}, "front_speed": {f}}}'
                   for n, k, t, x, e, f in [row.split(",") for row in rows]]
        self.fh.write(self.sep + ",\n ".join(objects))
        self.sep = ",\n "

    def finish(self, summary: dict[str, Any], text: str) -> None:
        """Close the ``events`` list and write the summary."""
        self.fh.write(f'\n],\n"summary": {json.dumps(_jsonable(summary), indent=1)}\n}}\n')


class _TableOut:
    """The human table: the first and the last KEEP events, saying how many it leaves out."""

    def __init__(self, fh: IO[str]):
        self.fh = fh
        self.head: list[Event] = []
        self.tail: deque[Event] = deque(maxlen=KEEP)
        self.count = 0

    def event(self, ev: Event) -> None:
        """Keep an event: the first rows in ``head``, the last ones in ``tail``."""
        self.count += 1
        (self.head if len(self.head) < KEEP else self.tail).append(ev)

    def events(self, batch: list[Event]) -> None:
        """Keep a batch of events, as ``event`` does for each."""
        room = KEEP - len(self.head)
        if room > 0:
            self.head.extend(batch[:room])
        self.tail.extend(batch[max(room, 0):])
        self.count += len(batch)

    def finish(self, summary: dict[str, Any], text: str) -> None:
        """Print the header text, the table (saying how many rows it leaves out) and the summary."""
        head = ("n", "kind", "time", "time ~", "x", "x ~", "emitted slope", "front speed")
        rows = self.head + list(self.tail)
        table = [head] + [
            (str(ev.index), ev.kind.value, _show(ev.time), _approx(ev.time), _show(ev.x), _approx(ev.x),
             _show(ev.emitted), _show(ev.front_speed)) for ev in rows]
        widths = [max(len(row[i]) for row in table) for i in range(len(head))]
        out = self.fh
        out.write(text)
        for i, row in enumerate(table):
            if i == len(self.head) + 1 and self.count > len(rows):
                out.write(f"  ... {self.count - len(rows)} events left out of this table "
                          f"(--format csv or json writes them all) ...\n")
            out.write("  ".join(cell.rjust(w) for cell, w in zip(row, widths)).rstrip() + "\n")
        if "stopped" in summary and "time" not in summary:          # the run was refused mid-way
            out.write(f"\nstopped after {summary['events']} events: {summary['stopped']}\n")
        else:
            out.write(_render_summary(summary))


def _jsonable(value: Any) -> Any:
    """A summary value as JSON can hold it: exact rationals as ``"p/q"`` text, kinds by value,
    non-finite floats as None.
    """
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, EventKind):
        return value.value
    return str(value)                       # an exact rational (Fraction or mpq), as "p/q"


# --- the summary ----------------------------------------------------------------------------------

def _summary(sim: Simulation, counts: dict[EventKind, int], first: int | None, paper: _Paper | None,
             rtol: float, stopped: str | None) -> dict[str, Any]:
    """The summary of a run: events by kind, the time and the front now, the mass balance, and the
    paper's checks when they apply.
    """
    count = sum(counts.values())
    mass, outflow = sim.mass(), sim.outflow()
    fed = sim.initial_mass + sim.inflow_mass()
    balance: dict[str, Any] = {"mass_plus_outflow": mass + outflow, "initial_plus_inflow": fed}
    if sim.exact:
        balance["equal"] = mass + outflow == fed
    else:
        diff = abs(mass + outflow - fed)
        balance["relative_difference"] = diff / abs(fed) if fed else diff
        balance["tolerance"] = rtol
        balance["equal"] = balance["relative_difference"] <= rtol
    out: dict[str, Any] = {
        "exact": sim.exact,
        "events": count,
        "first_event": first,
        "last_event": sim.event_count if count else None,
        "events_by_kind": {kind.value: counts[kind] for kind in EventKind if counts.get(kind)},
        "time": sim.time,
        "front": sim.front,
        "regime": None if sim.regime is None else str(getattr(sim.regime, "value", sim.regime)),
        "zones": sim.zones(),
        "mass": mass,
        "mass_balance": balance,
        "outflow": outflow if sim.spills else None,
        "outflow_rate": sim.outflow_rate() if sim.spills else None,
        "stopped": stopped,
    }
    if paper is not None:
        out["paper"] = {"r0": paper.oracle.r0, "lambda_formula": paper.oracle.layer_width,
                        "layer_width": paper.widths.report(), "stall_positions": paper.positions.report(),
                        "emitted_slopes": paper.slopes.report(), "events_off_the_pattern": paper.out_of_step}
        out["lambda_formula"] = paper.oracle.layer_width
    else:
        out["paper"] = None
    return out


def _render_check(check: dict[str, Any], exact: bool) -> list[str]:
    """The lines of the summary for one check of the paper's laws."""
    lines = [f"    {check['measured']}, against {check['against']}: "]
    if exact:
        lines[0] += f"{check['equal']} of {check['count']} equal"
    else:
        where = f" at m = {check['worst_at_m']}" if check["worst_at_m"] is not None else ""
        lines[0] += (f"worst relative difference {check['worst_relative_difference']:.3g}{where} over "
                     f"{check['count']} stalls, tolerance {check['tolerance']:g}: "
                     f"{'agree' if check['agree'] else 'DISAGREE'}")
    rows = check["rows"]
    if rows and check["count"] > len(rows):
        lines[0] += f"; the first and the last {SHOW}:"
    for i, row in enumerate(rows):
        if i == SHOW and check["count"] > len(rows):
            lines.append(f"      ... {check['count'] - len(rows)} more ...")
        a, b = row["measured"], row["formula"]
        if exact:
            mark = "equal" if a == b else f"differs by {_show(a - b)}"
        else:
            mark = f"relative difference {abs(a - b) / abs(b) if b else abs(a - b):.3g}"
        lines.append(f"      m = {row['m']}: {_show(a)}   formula: {_show(b)}   {mark}")
    return lines


def _render_summary(s: dict[str, Any]) -> str:
    """The summary as the text the table format prints."""
    lines = ["", "summary"]
    if s["events"]:
        kinds = ", ".join(f"{k} {n}" for k, n in s["events_by_kind"].items())
        lines.append(f"  events {s['first_event']} to {s['last_event']} ({s['events']} in this run): {kinds}")
    else:
        lines.append("  no event in this run")
    if s["stopped"]:
        lines.append(f"  stopped: {s['stopped']}")
    front = "nothing rolls" if s["front"] is None else \
        f"the front at x = {_show(s['front'])} (~{_approx(s['front'])}), regime {s['regime']}"
    lines.append(f"  now: t = {_show(s['time'])} (~{_approx(s['time'])}), {front}, "
                 f"{len(s['zones'])} rolling zone{'s' if len(s['zones']) != 1 else ''}")
    b = s["mass_balance"]
    if s["exact"]:
        verdict = "equal" if b["equal"] else "DIFFERENT"
    else:
        verdict = (f"relative difference {b['relative_difference']:.3g}, tolerance {b['tolerance']:g}: "
                   f"{'agree' if b['equal'] else 'DISAGREE'}")
    lines.append(f"  mass balance, mass + outflow {_show(b['mass_plus_outflow'])} against initial mass + "
                 f"inflow {_show(b['initial_plus_inflow'])}: {verdict}")
    if s.get("outflow") is not None:
        lines.append(f"  spilled over the edge: {_show(s['outflow'])}, now at the rate {_show(s['outflow_rate'])}")
    paper = s["paper"]
    if paper is not None:
        lines.append(f"  the paper's problem (constant r0 = {_show(paper['r0'])} on an empty floor), "
                     f"measured by the engine against the paper's closed forms:")
        for key in ("layer_width", "stall_positions", "emitted_slopes"):
            if paper[key]["count"]:
                lines += _render_check(paper[key], s["exact"])
        if not any(paper[key]["count"] for key in ("layer_width", "stall_positions", "emitted_slopes")):
            lines.append("  (no stall in this run, so nothing to compare)")
        if paper["events_off_the_pattern"]:
            lines.append(f"  {paper['events_off_the_pattern']} stall events fell off the paper's pattern "
                         f"(stalls are the odd events)")
    else:
        lines.append(f"  (lambda, the stall positions and eq. (12) are measures of the paper's problem: "
                     f"constant r0 on an empty floor with no far boundary; this run has {s['scenario']})")
    return "\n".join(lines) + "\n"


# --- the loop -------------------------------------------------------------------------------------

class _Progress:
    """A tqdm bar on stderr with the rate and the ETA, on a terminal only (shown after half a second),
    when tqdm is installed (the extra ``progress``)."""

    def __init__(self, total: float | None, unit: str, start: float = 0.0):
        self.bar: Any = None
        self.done = start
        if total is None or total <= 0 or not sys.stderr.isatty():
            return
        try:
            from tqdm import tqdm
        except ImportError:                  # the bar is optional: the extra 'progress'
            return
        self.bar = tqdm(total=total, unit=unit, unit_scale=True, file=sys.stderr, dynamic_ncols=True,
                        delay=0.5, mininterval=0.25, leave=False)

    def update(self, done: float, events: int) -> None:
        """Move the bar to ``done`` (events or time) and show the event count."""
        if self.bar is not None:
            self.bar.update(done - self.done)
            self.done = done
            if self.bar.unit != "event":
                self.bar.set_postfix_str(f"{events} events", refresh=False)

    def close(self) -> None:
        """Close the bar, if there is one."""
        if self.bar is not None:
            self.bar.close()


class _Interrupt:
    """Ctrl-C during the loop: remembered, and acted on between two events (the state stays whole)."""

    def __init__(self) -> None:
        self.hit = False
        self.old: Any = None

    def __enter__(self) -> "_Interrupt":
        if threading.current_thread() is threading.main_thread():
            self.old = signal.signal(signal.SIGINT, self._handle)
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        """The SIGINT handler: remember the interrupt, which the loop acts on between two events."""
        self.hit = True

    def __exit__(self, *exc: Any) -> None:
        if self.old is not None:
            signal.signal(signal.SIGINT, self.old)


def _open_output(path: str | None) -> IO[str]:
    """The text file to write to: ``path``, or stdout for None."""
    if path is None:
        return sys.stdout
    return open(path, "w", encoding="utf-8", newline="")


def _cmd_run(args: argparse.Namespace) -> int:
    """The ``run`` command: check the paths, build or resume the run, stream its events, print the
    summary, write the checkpoints; the exit status.
    """
    if args.every is not None and not args.checkpoint:
        raise CliError(f"argument --every: {args.every} events between checkpoints needs --checkpoint FILE "
                       f"(where to write them); add --checkpoint run.json or drop --every")
    if args.resume:
        _check_input("--resume", args.resume)
    if args.output:
        _check_output("-o/--output", args.output)
    if args.checkpoint:
        _check_output("--checkpoint", args.checkpoint)
        if args.output and os.path.abspath(args.output) == os.path.abspath(args.checkpoint):
            raise CliError(f"argument --checkpoint: {args.checkpoint!r} is also the -o/--output file; "
                           f"give them different names")
    sim = _build(args)
    every = args.every or 100000
    until = None
    if args.until is not None:
        until = _in_run(sim.model, "--until", args.until,
                        f"the run in {args.resume!r}" if args.resume else "this run")
        if until < sim.time:
            raise CliError(f"argument --until: {_show(until)} is before the run's time {_show(sim.time)}; "
                           f"give a time >= {_show(sim.time)}")
    total = None if until is not None else (args.events if args.events is not None else 2 * (args.periods or 10))
    paper = _Paper(sim, args.rtol) if _is_paper_problem(sim) else None
    counts: dict[EventKind, int] = {}
    first = sim.event_count + 1
    fh = _open_output(args.output)
    writers: dict[str, type[_CsvOut] | type[_JsonOut] | type[_TableOut]] = {
        "csv": _CsvOut, "json": _JsonOut, "table": _TableOut}
    out = writers[args.format](fh)
    stopped = None
    error: UnsupportedRegimeError | None = None
    if until is not None:
        progress = _Progress(float(until - sim.time), "t")
    else:
        progress = _Progress(total, "event")
    t0 = sim.time
    step, emit, ckpt = sim.step, out.event, args.checkpoint
    paper_add = paper.add if paper is not None else None
    done = 0
    try:
        with _Interrupt() as interrupt:
            if until is None:
                # In batches: the events of a batch are stepped, then written and measured together
                # (Ctrl-C is acted on between batches, at most BATCH events later). A batch ends at
                # each checkpoint, so a checkpoint holds exactly the events written before it.
                assert total is not None
                while done < total and not interrupt.hit:
                    n = min(BATCH, total - done)
                    if ckpt:
                        n = min(n, every - done % every)
                    batch: list[Event] = []
                    append = batch.append
                    try:
                        for _ in range(n):
                            ev = step()
                            if ev is None:
                                break
                            append(ev)
                    finally:                   # a refusal mid-batch keeps the batch's events
                        done += len(batch)
                        out.events(batch)
                        for kind, c in Counter([ev.kind for ev in batch]).items():
                            counts[kind] = counts.get(kind, 0) + c
                        if paper is not None:
                            paper.add_batch(batch)
                    if len(batch) < n:
                        stopped = f"no event is left after event {sim.event_count}"
                        break
                    if ckpt and done % every == 0:
                        _write_atomically(ckpt, sim.to_json())
                    progress.update(done, done)
            while until is not None:
                if interrupt.hit:
                    break
                nxt = sim.next_event_time()
                if nxt is None or nxt > until:
                    break
                ev = step()
                if ev is None:
                    stopped = f"no event is left after event {sim.event_count}"
                    break
                done += 1
                emit(ev)
                kind = ev.kind
                counts[kind] = counts.get(kind, 0) + 1
                if paper_add is not None and kind in _STALLS:
                    paper_add(ev)
                if ckpt and done % every == 0:
                    _write_atomically(ckpt, sim.to_json())
                if not done & 1023:
                    progress.update(float(sim.time - t0), done)
            if until is not None and not interrupt.hit:
                sim.run_until(until)
    except UnsupportedRegimeError as exc:
        error = exc
        stopped = f"unsupported: {_cli_text(str(exc))}"
    finally:
        progress.close()
    if error is None and ckpt:
        _write_atomically(ckpt, sim.to_json())
    if interrupt.hit:
        stopped = f"interrupted (Ctrl-C) after event {sim.event_count}"
    model = sim.model
    mode = "exact" if sim.exact else "float"
    header = (f"thickflow run: v = {_show(model.v)}, v_u = {_show(model.v_u)}, "
              f"theta_f = {_show(model.theta_f)}, {mode} arithmetic"
              f"{f', resumed from {args.resume}' if args.resume else ''}\n\n")
    if error is not None:                  # the state may be half-updated: no summary of it
        out.finish({"events": done, "stopped": stopped}, header)
    else:
        summary = _summary(sim, counts, first if done else None, paper, args.rtol, stopped)
        summary["scenario"] = None if paper is not None else _scenario_words(sim)
        out.finish(summary, header)
    fh.flush()
    if fh is not sys.stdout:
        fh.close()
    if error is not None:
        raise error
    if interrupt.hit:
        saved = (f"; checkpoint {ckpt!r} holds them: go on with thickflow run --resume {ckpt}" if ckpt
                 else "; nothing saved to resume from (use --checkpoint FILE)")
        written = f", the events so far are in {args.output!r}" if args.output and args.format != "table" else ""
        sys.stderr.write(f"thickflow run: interrupted after event {sim.event_count} (t = {_show(sim.time)})"
                         f"{written}{saved}\n")
        return 130
    return 0


# --- figures and sweeps -------------------------------------------------------------------------

_FIGURE_SUFFIXES = (".png", ".svg", ".pdf")


def _save_figure(fig: Any, path: str) -> None:
    """Write a figure in the format its path's suffix names."""
    suffix = os.path.splitext(path)[1].lower()
    fig.savefig(path, format=suffix[1:], dpi=120 if suffix == ".png" else None)


def _cmd_figure(args: argparse.Namespace) -> int:
    """The ``figure`` command: check the flags, draw the figure asked for and save it; the exit
    status.
    """
    suffix = os.path.splitext(args.output)[1].lower()
    if suffix not in _FIGURE_SUFFIXES:
        raise CliError(f"argument -o/--output: {args.output!r} must end in .png, .svg or .pdf")
    if args.which == "1" and args.periods is not None:
        raise CliError("argument --periods: figure 1 shows one period; choose it with --period")
    if args.which != "1" and args.period is not None:
        raise CliError(f"argument --period: only figure 1 shows one period; figure {args.which} takes --periods")
    if args.which != "scenario":
        extra = [f"--{n.replace('_', '-')}" for n in ("inflow", "pile", "far", "until", "theta_max", "rolling")
                 if getattr(args, n) is not None]
        if extra:
            raise CliError(f"argument {extra[0]}: figure {args.which} is the paper's problem; "
                           f"draw another scenario with: thickflow figure scenario {extra[0]} ...")
    elif args.periods is not None:
        raise CliError("argument --periods: figure scenario runs to a time; choose it with --until")
    _check_output("-o/--output", args.output)
    try:
        from . import plot
        plot.require_matplotlib()
    except ImportError:
        raise CliError(f"drawing needs matplotlib; install it with: {_PLOT_HINT}") from None
    if args.which == "scenario":
        fig = _scenario_figure(args)
    else:
        model = _model(args)
        r0 = _in_run(model, "--r0", PAPER["r0"] if args.r0 is None else args.r0)
        if not r0 > 0:
            raise CliError(f"argument --r0: r0 must be a positive number (got {_show(r0)})")
        if args.which == "1":
            fig = plot.figure1(model, r0, period=args.period or 1)
        elif args.which == "2":
            fig = plot.figure2(model, r0, periods=args.periods or 4)
        elif args.which == "3":
            fig = plot.figure3(model, r0, periods=args.periods or 6)
        else:
            fig = plot.layers_figure(model, r0, periods=args.periods or 6)
    _save_figure(fig, args.output)
    sys.stdout.write(f"wrote {args.output}\n")
    return 0


def _scenario_figure(args: argparse.Namespace) -> Any:
    """The space-time diagram, the profiles h and r at four times and the layers of one scenario."""
    from matplotlib.figure import Figure

    from . import plot
    from .analytic import PouringSolution
    from .engine import Simulation
    run_args = argparse.Namespace(**vars(args), resume=None)
    sim = _build(run_args)
    model = sim.model
    if args.until is not None:
        until = _in_run(model, "--until", args.until)
        if not until > 0:
            raise CliError(f"argument --until: the time must be > 0 (got {_show(until)})")
    else:
        scale = max([sim.r0(), *(q for _, q in (args.inflow or []))]) or model.number(1, "r0")
        until = PouringSolution.from_model(model, scale).event_time(12)
    fig = Figure(figsize=(11.0, 8.0), layout="constrained")
    grid = fig.add_gridspec(2, 2)
    ax_st = fig.add_subplot(grid[:, 0])
    ax_h, ax_layers = fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 1])
    flow = _scenario_kwargs(args, model, sim)
    plot.spacetime(Simulation(model, history=True, **flow), until, ax=ax_st,
                   title=f"space-time diagram up to t = {float(until):.4g}")
    probe = Simulation(model, **flow)
    times = [until * k / 4 for k in range(1, 5)]
    profiles = probe.stratigraphy(times)
    rolling = Simulation(model, **flow)
    layers_r = []
    for t in times:
        rolling.run_until(t)
        layers_r.append(rolling.profiles()[0])
    zero = model.zero
    lows = [h.breakpoints[0] for h in profiles if h.breakpoints]
    far = probe.far
    a = far if far is not None else min(lows + [zero]) - (abs(min(lows + [zero])) / 10 or 1)
    floor = Simulation(model, **flow).profiles()[1]
    lower_x, lower_y = plot.polyline(floor, a, zero)
    xs = [float(x) for x in lower_x]
    ax_layers.fill(xs + [xs[-1], xs[0]], [float(y) for y in lower_y] + [0.0, 0.0], facecolor="0.8",
                   edgecolor="0.5", linewidth=0.5, label="the pile at t = 0")
    from matplotlib import colormaps
    cmap = colormaps["viridis"]
    start = model.zero
    for i, (t, h) in enumerate(zip(times, profiles)):
        ux, uy = plot.polyline(h, a, zero)
        colour = cmap(i / 3)
        ax_h.plot([float(x) for x in ux], [float(y) for y in uy], color=colour, label=f"h, t = {float(t):.4g}")
        rx, ry = plot.polyline(layers_r[i], a, zero)
        ax_h.plot([float(x) for x in rx], [float(y) for y in ry], color=colour, linestyle="--",
                  label=f"r, t = {float(t):.4g}")
        ax_layers.fill([float(x) for x in ux] + [float(x) for x in reversed(lower_x)],
                       [float(y) for y in uy] + [float(y) for y in reversed(lower_y)],
                       facecolor=colour, edgecolor="white", linewidth=0.5,
                       label=f"deposited {float(start):.4g} < t <= {float(t):.4g}")
        lower_x, lower_y = ux, uy
        start = t
    ax_st.legend(loc="upper center", bbox_to_anchor=(0.5, -0.07), ncol=2, fontsize="small")
    ax_h.set_title("h (static, solid) and r (rolling, dashed) at four times")
    ax_h.set_xlabel("x")
    ax_h.set_ylabel("h, r")
    ax_h.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=4, fontsize="small")
    ax_layers.set_title("layers: the grains deposited in each quarter of the run")
    ax_layers.set_xlabel("x")
    ax_layers.set_ylabel("h")
    ax_layers.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2, fontsize="small")
    return fig


def _scenario_kwargs(args: argparse.Namespace, model: ThickFlow, sim: Simulation) -> dict[str, Any]:
    """The ``Simulation`` keyword arguments of the scenario flags (inflow or r0, pile, far
    boundary).
    """
    flow: dict[str, Any] = {}
    if args.inflow is not None:
        flow["inflow"] = [(_in_run(model, "--inflow", t), _in_run(model, "--inflow", q)) for t, q in args.inflow]
    elif args.rolling is None or args.r0 is not None:
        flow["r0"] = sim.r0()
    if args.rolling is not None:
        flow["rolling"] = [(_in_run(model, "--rolling", x), _in_run(model, "--rolling", r)) for x, r in args.rolling]
    if args.pile is not None:
        flow["pile"] = [(_in_run(model, "--pile", x), _in_run(model, "--pile", h)) for x, h in args.pile]
    if args.far is not None:
        flow["far"] = args.far
    return flow


def _cmd_sweep(args: argparse.Namespace) -> int:
    """The ``sweep`` command: run the grid of the flags (in worker processes with ``--workers``) and
    write the rows as CSV; the exit status.
    """
    import importlib
    sweeping = importlib.import_module(".sweep", __package__)   # the module, not tfe.sweep
    grid = {"v": args.v, "v_u": args.vu, "theta_f": args.theta, "r0": args.r0, "stall": args.stall}
    exact = args.exact
    floats = [(flag, x) for flag, vals in (("--v", args.v), ("--vu", args.vu), ("--theta", args.theta),
                                           ("--r0", args.r0)) for x in vals if isinstance(x, float)]
    if exact is True and floats:
        flag, x = floats[0]
        raise CliError(f"argument {flag}: {x!r} has a decimal point, so it is a float, but --exact asks for "
                       f"an exact run; write {_exact_fix(x)} or drop --exact")
    if exact is None and floats:
        exact = False
    for flag, name, vals in (("--v", "v", args.v), ("--vu", "v_u", args.vu), ("--theta", "theta_f", args.theta)):
        for x in vals:
            if not x > 0:
                raise CliError(f"argument {flag}: {name} must be a positive number (got {_show(x)})")
    for x in args.r0:
        if not x > 0:
            raise CliError(f"argument --r0: r0 must be a positive number (got {_show(x)})")
    observables = sweeping.DEFAULT_OBSERVABLES
    if args.observables:
        observables = [name.strip() for name in args.observables.split(",")]
        unknown = [name for name in observables if name not in sweeping.OBSERVABLES]
        if unknown:
            raise CliError(f"argument --observables: unknown {unknown[0]!r}; "
                           f"choose from {', '.join(sweeping.OBSERVABLES)}")
    if args.output:
        _check_output("-o/--output", args.output)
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


# --- the entry point --------------------------------------------------------------------------------

def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``thickflow`` console script and of ``python -m thickflow_events``.

    Returns 0 on success; a bad command line exits with code 2 and one line naming the flag, the
    value and the fix; an unsupported regime exits with code 3; Ctrl-C with code 130."""
    parser, subs = _parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    command = "thickflow"
    try:
        args, extra = parser.parse_known_args(_join_negatives(argv, _value_options(subs)))
        if args.command is None:
            parser.print_help(sys.stderr)
            return 2
        command = f"thickflow {args.command}"
        if extra:
            subs[args.command].error(f"unrecognized arguments: {' '.join(extra)}")
        commands: dict[str, Callable[[argparse.Namespace], int]] = {
            "run": _cmd_run, "figure": _cmd_figure, "sweep": _cmd_sweep}
        return commands[args.command](args)
    except CliError as exc:
        parser.exit(2, f"{command}: error: {exc}\n")
    except (ValueError, TypeError) as exc:
        parser.exit(2, f"{command}: error: {_cli_text(str(exc))}\n")
    except UnsupportedRegimeError as exc:
        parser.exit(3, f"{command}: unsupported: {_cli_text(str(exc))}\n")
    except KeyboardInterrupt:
        parser.exit(130, f"{command}: interrupted (Ctrl-C)\n")
    except BrokenPipeError:                # the reader went away (e.g. `| head`): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    except OSError as exc:
        where = f" {exc.filename!r}" if exc.filename else ""
        parser.exit(2, f"{command}: error: cannot read or write{where}: {exc.strerror or exc}\n")
    return 0                                # pragma: no cover - every branch above returns or exits


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
