"""Sweeps: run the pouring problem over a grid of parameters and measure it at the Nth stall.

A *stall* is an event where the front changes speed (``front_A_to_B`` or ``downhill_at_front``):
in the paper's problem the m-th one happens at t_{2m-1}, with the front at the stall position
x_m = -m lambda (eq. 8). ``sweep`` runs one ``Simulation`` per parameter point up to its Nth stall
and measures *observables* there, all from the engine (the paper's closed forms are never used
here): the layer width lambda is measured as the spacing x_{N-1} - x_N of the last two stalls
(x_0 = 0 at the wall), not computed from its formula.

The work items are picklable top-level functions, so any ``concurrent.futures.Executor`` can run
them: ``ProcessPoolExecutor``, ``ThreadPoolExecutor``, or the executor of a dask cluster
(``dask.distributed.Client(...).get_executor()``). The result is the same list, in the same order,
whichever runs it.

>>> from fractions import Fraction
>>> rows = sweep({"r0": [1, 2]}, observables=["layer_width", "front"], stall=3)
>>> [(row["r0"], row["layer_width"], row["front"]) for row in rows]
[(Fraction(1, 1), Fraction(13, 5), Fraction(-39, 5)), (Fraction(2, 1), Fraction(26, 5), Fraction(-78, 5))]
>>> rows[0]["v"], rows[0]["v_u"], rows[0]["theta_f"], rows[0]["stall"]   # the paper's figures' values
(Fraction(3, 10), Fraction(1, 1), Fraction(1, 2), 3)
"""

from __future__ import annotations

import csv
import itertools
import numbers
from collections.abc import Mapping
from fractions import Fraction

from typing import TYPE_CHECKING, Any, Callable, Iterable, TextIO

from .errors import UnsupportedRegimeError
from .model import ThickFlow
from .events import Event, EventKind
from .numbers import positive

if TYPE_CHECKING:                  # the engine imports numpy: loaded when a point runs
    from concurrent.futures import Executor

    from .engine import Simulation

#: An observable: a top-level function of the simulation stopped at the Nth stall and its N stalls.
Observable = Callable[["Simulation", "list[Event]"], Any]

__all__ = ["sweep", "grid_points", "measure", "write_csv", "OBSERVABLES", "DEFAULT_OBSERVABLES",
           "PARAMETERS", "DEFAULTS"]

PARAMETERS = ("v", "v_u", "theta_f", "r0")
"""The model's parameters a grid can vary (besides ``stall``, the stall number N)."""

DEFAULTS = {"v": Fraction(3, 10), "v_u": Fraction(1), "theta_f": Fraction(1, 2), "r0": Fraction(1)}
"""The values of the paper's figures (v / v_u = 0.3), used for any parameter a grid leaves out."""

_STALL_KINDS = (EventKind.FRONT_A_TO_B, EventKind.DOWNHILL_AT_FRONT)


# --- observables: top-level functions of (sim, stalls), so that they pickle -------------------------

def time(sim: Simulation, stalls: list[Event]) -> Any:
    """t_{2N-1}: the time of the Nth stall.

    Parameters
    ----------
    sim : Simulation
        The run, stopped at its Nth stall.
    stalls : list of Event
        Its N stall events, in order.

    Returns
    -------
    number
        The time.

    Examples
    --------
    >>> measure({"r0": 1}, [time], stall=2)["time"]
    Fraction(143, 5)
    """
    return stalls[-1].time


def front(sim: Simulation, stalls: list[Event]) -> Any:
    """x_N: the front's position at the Nth stall.

    Parameters
    ----------
    sim : Simulation
        The run, stopped at its Nth stall.
    stalls : list of Event
        Its N stall events, in order.

    Returns
    -------
    number
        The place.

    Examples
    --------
    >>> measure({"r0": 1}, [front], stall=2)["front"]
    Fraction(-26, 5)
    """
    return stalls[-1].x


def layer_width(sim: Simulation, stalls: list[Event]) -> Any:
    """lambda as measured: x_{N-1} - x_N, the spacing of the last two stalls (x_0 = 0, the wall).

    Parameters
    ----------
    sim : Simulation
        The run, stopped at its Nth stall.
    stalls : list of Event
        Its N stall events, in order.

    Returns
    -------
    number
        The measured spacing.

    Examples
    --------
    >>> measure({"r0": 1}, [layer_width], stall=2)["layer_width"]
    Fraction(13, 5)
    """
    before = stalls[-2].x if len(stalls) > 1 else sim.model.zero
    return before - stalls[-1].x


def wall_slope(sim: Simulation, stalls: list[Event]) -> Any:
    """The slope of h at the wall (from the left) at the Nth stall: eq. (12) with m = N.

    Parameters
    ----------
    sim : Simulation
        The run, stopped at its Nth stall.
    stalls : list of Event
        Its N stall events, in order.

    Returns
    -------
    number
        The slope h_x(0-).

    Examples
    --------
    >>> measure({"r0": 1}, [wall_slope], stall=2)["wall_slope"]
    Fraction(23, 52)
    """
    return sim.profiles()[1].slope(sim.model.zero, side="left")


def emitted_slope(sim: Simulation, stalls: list[Event]) -> Any:
    """The slope of h the front emits from the Nth stall on: eq. (12) with m = N + 1.

    Parameters
    ----------
    sim : Simulation
        The run, stopped at its Nth stall.
    stalls : list of Event
        Its N stall events, in order.

    Returns
    -------
    number or None
        The emitted slope (``Event.emitted`` of the stall).

    Examples
    --------
    >>> measure({"r0": 1}, [emitted_slope], stall=2)["emitted_slope"]
    Fraction(6, 13)
    """
    return stalls[-1].emitted


def wall_height(sim: Simulation, stalls: list[Event]) -> Any:
    """h(0) at the Nth stall.

    Parameters
    ----------
    sim : Simulation
        The run, stopped at its Nth stall.
    stalls : list of Event
        Its N stall events, in order.

    Returns
    -------
    number
        The height.

    Examples
    --------
    >>> measure({"r0": 1}, [wall_height], stall=2)["wall_height"]
    Fraction(23, 10)
    """
    return sim.h(sim.model.zero)


def front_speed(sim: Simulation, stalls: list[Event]) -> Any:
    """The front's speed after the Nth stall: -v v_u / V_N (eq. 6).

    Parameters
    ----------
    sim : Simulation
        The run, stopped at its Nth stall.
    stalls : list of Event
        Its N stall events, in order.

    Returns
    -------
    number or None
        The speed (``Event.front_speed`` of the stall).

    Examples
    --------
    >>> measure({"r0": 1}, [front_speed], stall=2)["front_speed"]
    Fraction(-1, 12)
    """
    return stalls[-1].front_speed


def mass(sim: Simulation, stalls: list[Event]) -> Any:
    """The pile's mass (integral of r + h) at the Nth stall: v r0 t_{2N-1}.

    Parameters
    ----------
    sim : Simulation
        The run, stopped at its Nth stall.
    stalls : list of Event
        Its N stall events, in order.

    Returns
    -------
    number
        The mass.

    Examples
    --------
    >>> measure({"r0": 1}, [mass], stall=2)["mass"]
    Fraction(429, 50)
    """
    return sim.mass()


def events(sim: Simulation, stalls: list[Event]) -> Any:
    """The number of events processed up to the Nth stall (2N - 1 in the paper's problem).

    Parameters
    ----------
    sim : Simulation
        The run, stopped at its Nth stall.
    stalls : list of Event
        Its N stall events, in order.

    Returns
    -------
    int
        The event count.

    Examples
    --------
    >>> measure({"r0": 1}, [events], stall=2)["events"]
    3
    """
    return sim.event_count


OBSERVABLES = {f.__name__: f for f in (time, front, layer_width, wall_slope, emitted_slope,
                                       wall_height, front_speed, mass, events)}
"""The built-in observables by name; each is a function ``f(sim, stalls)`` of the simulation
stopped at the Nth stall and the list of its N stall events."""

DEFAULT_OBSERVABLES = ("layer_width", "front", "wall_slope", "emitted_slope", "wall_height", "time")


# --- the grid -----------------------------------------------------------------------------------

def _check_names(point: Iterable[str], where: str) -> None:
    """Raise ValueError for a name that is neither a parameter nor ``stall``."""
    for name in point:
        if name not in PARAMETERS and name != "stall":
            raise ValueError(f"{where} has an unknown parameter {name!r}; "
                             f"use {', '.join(PARAMETERS)} or stall")


def grid_points(grid: Mapping[str, Any] | Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The parameter points of ``grid``, in a deterministic order, as dicts.

    ``grid`` is either a mapping of parameter name to a list of values (the Cartesian product, in
    the mapping's key order with the last key varying fastest, as ``itertools.product``; a single
    number stands for a list of one), or an iterable of dicts (taken as given, in order). Names
    are those of ``PARAMETERS`` and ``stall``.

    Parameters
    ----------
    grid : mapping or iterable of mappings
        ``{name: values}`` for a Cartesian product, or a list of points.

    Returns
    -------
    list of dict
        One dict per point, values as given (not yet converted).

    Raises
    ------
    ValueError
        An unknown parameter name, or an empty list of values.
    TypeError
        A point of a list that is not a mapping.

    Examples
    --------
    >>> grid_points({"v": [1, 2], "r0": [3, 4]})
    [{'v': 1, 'r0': 3}, {'v': 1, 'r0': 4}, {'v': 2, 'r0': 3}, {'v': 2, 'r0': 4}]
    >>> grid_points([{"v": 1}, {"theta_f": 2}])
    [{'v': 1}, {'theta_f': 2}]
    >>> grid_points({"vu": [1]})
    Traceback (most recent call last):
    ...
    ValueError: the grid has an unknown parameter 'vu'; use v, v_u, theta_f, r0 or stall
    """
    if isinstance(grid, Mapping):
        _check_names(grid, "the grid")
        names = list(grid)
        values = []
        for name in names:
            vals = grid[name]
            if isinstance(vals, (numbers.Number, str)):
                vals = [vals]
            vals = list(vals)
            if not vals:
                raise ValueError(f"the grid's list for {name!r} is empty; give at least one value")
            values.append(vals)
        return [dict(zip(names, combo)) for combo in itertools.product(*values)]
    points = []
    for i, point in enumerate(grid):
        if not isinstance(point, Mapping):
            raise TypeError(f"grid point {i} must be a dict of parameter values (got {point!r})")
        _check_names(point, f"grid point {i}")
        points.append(dict(point))
    return points


def _observable_list(observables: Any) -> list[tuple[str, str | Observable]]:
    """Normalise to a list of (column name, name-or-function) pairs."""
    if isinstance(observables, (str, bytes)) or callable(observables):
        observables = [observables]
    items = list(observables.items()) if isinstance(observables, Mapping) else [
        (o if isinstance(o, str) else getattr(o, "__name__", repr(o)), o) for o in observables]
    for name, obs in items:
        if isinstance(obs, str):
            if obs not in OBSERVABLES:
                raise ValueError(f"unknown observable {obs!r}; choose from {', '.join(OBSERVABLES)} "
                                 f"or pass a top-level function f(sim, stalls)")
        elif not callable(obs):
            raise TypeError(f"observable {name!r} must be a name or a function f(sim, stalls) (got {obs!r})")
    names = [name for name, _ in items]
    clash = sorted({n for n in names if names.count(n) > 1} | (set(names) & {*PARAMETERS, "stall"}))
    if clash:
        raise ValueError(f"observable column names must be unique and differ from the parameters "
                         f"(got {', '.join(map(repr, clash))})")
    return items


def _check_stall(stall: Any, where: str = "stall") -> int:
    """A stall number as an int >= 1 (ValueError otherwise)."""
    if isinstance(stall, bool) or not isinstance(stall, numbers.Integral) or stall < 1:
        raise ValueError(f"{where} must be a whole number >= 1 (got {stall!r})")
    return int(stall)


def _resolve(point: Mapping[str, Any], stall: int, exact: bool | None) -> tuple[ThickFlow, Any, int, dict[str, Any]]:
    """Full parameters of one point: (ThickFlow, r0, N, row head); raises for bad values."""
    values = {**DEFAULTS, **{k: v for k, v in point.items() if k != "stall"}}
    n = _check_stall(point.get("stall", stall), "stall")
    model = ThickFlow(values["v"], values["v_u"], values["theta_f"], exact=exact)
    r0 = model.number(values["r0"], "r0")
    positive(r0, "r0")
    params: Any = model                    # ThickFlow sets its slots in __init__, unseen by a type checker
    head = {"v": params.v, "v_u": params.v_u, "theta_f": params.theta_f, "r0": r0, "stall": n}
    return model, r0, n, head


# --- the work item --------------------------------------------------------------------------------

def measure(point: Mapping[str, Any], observables: Any = DEFAULT_OBSERVABLES, stall: int = 10,
            exact: bool | None = None) -> dict[str, Any]:
    """Run one parameter point to its Nth stall and return its row: parameters, then observables.

    ``point`` is a dict of parameter values (missing ones take ``DEFAULTS``; a ``stall`` entry
    overrides ``stall``). Observables are names of ``OBSERVABLES`` or top-level functions
    ``f(sim, stalls)`` (their ``__name__`` is the column). In an exact run every value is a
    Fraction. A top-level function, so it pickles: this is the work item of ``sweep``.

    Parameters
    ----------
    point : mapping
        Parameter values by name (``PARAMETERS``, and ``stall``).
    observables : str, function, or a list or dict of them, optional
        What to measure (default ``DEFAULT_OBSERVABLES``); a dict names the columns.
    stall : int, optional
        N, the stall at which to measure (default 10).
    exact : bool or None, optional
        Passed to ``ThickFlow``.

    Returns
    -------
    dict
        ``v``, ``v_u``, ``theta_f``, ``r0`` (in the run's number type) and ``stall``, then one
        entry per observable, in order.

    Raises
    ------
    ValueError
        A bad parameter value, an unknown observable or column clash, or a run that stops
        before stall N.
    TypeError
        A parameter of the wrong type, or an observable that is neither a name nor a function.
    UnsupportedRegimeError
        The run leaves the laws before stall N.

    Notes
    -----
    Runtime complexity: O(N log n) for the events up to the Nth stall.

    Examples
    --------
    >>> row = measure({"r0": 1}, observables=["front", "layer_width", "events"], stall=2)
    >>> row["front"], row["layer_width"], row["events"]
    (Fraction(-26, 5), Fraction(13, 5), 3)
    """
    items = _observable_list(observables)
    model, r0, n, row = _resolve(point, stall, exact)
    from .engine import Simulation
    sim = Simulation(model, r0=r0)
    stalls = []
    for ev in sim.events():
        if ev.kind in _STALL_KINDS:
            stalls.append(ev)
            if len(stalls) == n:
                break
    else:
        raise ValueError(f"the run stopped after {len(stalls)} stalls, before stall {n}")
    for name, obs in items:
        fn = OBSERVABLES[obs] if isinstance(obs, str) else obs
        row[name] = fn(sim, stalls)
    return row


def _work(point: Mapping[str, Any], observables: Any, stall: int, exact: bool | None) -> dict[str, Any]:
    """The item sent to an executor: ``measure``, with the engine's refusals returned as data.

    ``UnsupportedRegimeError`` takes keyword-only arguments and does not pickle back from a
    worker process, so it travels as a plain dict and is raised again by ``sweep``.
    """
    try:
        return measure(point, observables, stall, exact)
    except UnsupportedRegimeError as exc:
        return {"__unsupported__": {"law": exc.law, "detail": exc.detail, "time": exc.time, "x": exc.x}}


def sweep(grid: Mapping[str, Any] | Iterable[Mapping[str, Any]], observables: Any = DEFAULT_OBSERVABLES, *,
          stall: int = 10, executor: Executor | None = None, exact: bool | None = None,
          on_error: str = "raise") -> list[dict[str, Any]]:
    """Measure every point of ``grid`` at its Nth stall; return one row (a dict) per point, in order.

    - ``grid``: a dict of parameter name to list of values (the Cartesian product) or a list of
      dicts; see ``grid_points``. Names: ``v``, ``v_u``, ``theta_f``, ``r0`` and ``stall``;
      parameters left out take ``DEFAULTS`` (the paper's figures).
    - ``observables``: names of ``OBSERVABLES`` and/or picklable top-level functions
      ``f(sim, stalls)``, or a dict of column name to either.
    - ``stall``: N, the stall at which to measure (a ``stall`` in the grid overrides it).
    - ``executor``: any ``concurrent.futures.Executor`` (it needs ``submit``); None runs the points
      serially in this process. Lambdas and nested functions do not pickle, so a process pool
      needs top-level observables.
    - ``exact``: passed to ``ThickFlow`` (None: rationals exact, floats float).
    - ``on_error``: ``"raise"`` re-raises an ``UnsupportedRegimeError`` of any point (naming the
      point); ``"record"`` puts its message in an ``error`` column and None in the observables.

    Every point is checked (``ThickFlow`` validates it) before any work is submitted, so a bad
    value raises ``ValueError`` or ``TypeError`` at once. Rows are returned in the order of
    ``grid_points(grid)``, whatever the executor; each holds the point's parameters in the run's
    number type, ``stall``, then the observables in order (exact ``Fraction``s in an exact run).

    Parameters
    ----------
    grid : mapping or iterable of mappings
        The parameter points (see ``grid_points``).
    observables : str, function, or a list or dict of them, optional
        What to measure at each point (default ``DEFAULT_OBSERVABLES``).
    stall : int, optional
        N (default 10).
    executor : concurrent.futures.Executor, optional
        Where the points run; None: serially, here.
    exact : bool or None, optional
        Passed to ``ThickFlow``.
    on_error : {"raise", "record"}, optional
        What an ``UnsupportedRegimeError`` of a point does.

    Returns
    -------
    list of dict
        One row per point, in the order of ``grid_points(grid)`` (see ``measure``), with an
        ``error`` column for the failed points when ``on_error="record"``.

    Raises
    ------
    ValueError
        A bad point, observable, ``stall`` or ``on_error`` (before any work is submitted); a run
        that stops before its stall.
    TypeError
        A value of the wrong type.
    UnsupportedRegimeError
        With ``on_error="raise"``, a point whose run leaves the laws (the message names the point).

    Notes
    -----
    Runtime complexity: the sum over the points of ``measure``'s, divided among the executor's
    workers.

    Examples
    --------
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> grid = {"v": [Fraction(1, 10), Fraction(1, 2)], "r0": [1, 2]}
    >>> with ThreadPoolExecutor(max_workers=2) as pool:
    ...     rows = sweep(grid, ["layer_width"], stall=2, executor=pool)
    >>> rows == sweep(grid, ["layer_width"], stall=2)
    True
    >>> [str(row["layer_width"]) for row in rows]    # (v + v_u) r0 / (v_u theta_f)
    ['11/5', '22/5', '3', '6']
    """
    if on_error not in ("raise", "record"):
        raise ValueError(f"on_error must be 'raise' or 'record' (got {on_error!r})")
    observables = _observable_list(observables)
    _check_stall(stall)
    points = grid_points(grid)
    for point in points:
        _resolve(point, stall, exact)
    args = [(point, dict(observables), stall, exact) for point in points]
    if executor is None:
        results = [_work(*a) for a in args]
    else:
        futures = [executor.submit(_work, *a) for a in args]
        results = [f.result() for f in futures]
    rows = []
    for point, result in zip(points, results):
        failure = result.get("__unsupported__") if isinstance(result, dict) else None
        if failure is None:
            rows.append(result)
            continue
        if on_error == "raise":
            raise UnsupportedRegimeError(law=failure["law"], detail=f"{failure['detail']} (sweep point {point})",
                                         time=failure["time"], x=failure["x"])
        _, _, _, row = _resolve(point, stall, exact)
        row.update({name: None for name, _ in observables})
        row["error"] = str(UnsupportedRegimeError(**failure))
        rows.append(row)
    return rows


# --- output -----------------------------------------------------------------------------------------

def _cell(value: Any) -> str:
    """A value as a CSV cell: ``p/q`` for a Fraction, ``repr`` for a float, the value of an
    EventKind, empty for None.
    """
    if value is None:
        return ""
    if isinstance(value, Fraction):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, EventKind):
        return value.value
    return str(value)


def write_csv(rows: Iterable[Mapping[str, Any]], fh: TextIO) -> None:
    """Write sweep rows as CSV to the text file ``fh``: a header, then one line per row.

    Exact values are written as ``p/q`` strings (``13/5``; integers as ``2``), floats with
    ``repr``; the columns are the union of the rows' keys, in first-seen order (a row without a
    column gets an empty cell; so does None).

    Parameters
    ----------
    rows : iterable of mappings
        The rows, as ``sweep`` returns them (it is read twice: pass a list).
    fh : text file
        Where to write (opened with ``newline=""`` for a file).

    Returns
    -------
    None

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> write_csv(sweep({"r0": [1, 2]}, ["layer_width"], stall=1), out)
    >>> print(out.getvalue(), end="")
    v,v_u,theta_f,r0,stall,layer_width
    3/10,1,1/2,1,1,13/5
    3/10,1,1/2,2,1,26/5
    """
    columns = []
    for row in rows:
        for key in row:
            if key not in columns:
                columns.append(key)
    w = csv.writer(fh, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        w.writerow([_cell(row.get(c)) for c in columns])
