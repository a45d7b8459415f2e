"""Streaming observables for long runs: sample a running simulation without keeping its events.

``record(sim, events=N, every=k)`` or ``record(sim, until=T, per_decade=d)`` advances ``sim`` and
samples, after the chosen events, the observables named in ``observables`` (see ``OBSERVABLES``).
It returns a dict of numpy arrays, one per observable: object arrays of exact Fractions in an exact
run, float64 arrays in a float run; ``index`` (the event count) is always int64. Memory grows with
the number of samples only.

As pandas DataFrames (pandas is not a dependency; ``pip install pandas``):

- ``to_frame(record(...))``: float64 columns (exact Fractions converted), ``index`` int64;
  ``to_frame(..., fractions="object")`` keeps the Fractions as Python objects.
- ``read_events("events.csv")`` reads an export of ``thickflow run --format csv`` or ``json``
  the same way: ``n`` int64, ``kind`` a string, the numbers float64 or, with
  ``fractions="object"``, exact Fractions (the files hold them as ``p/q``).
"""

from __future__ import annotations

import json
import math
from fractions import Fraction
from typing import TYPE_CHECKING, Any, Callable, Iterable, Mapping

if TYPE_CHECKING:
    import numpy
    import pandas

    from .engine import Simulation
    from .events import Event

__all__ = ["record", "OBSERVABLES", "to_frame", "read_events"]


def _front(sim: Simulation) -> Any:
    """The ``front`` observable."""
    return sim.front


def _h_wall(sim: Simulation) -> Any:
    """The ``h_wall`` observable: h at the wall."""
    return sim.h(sim.model.zero)


def _slope_wall(sim: Simulation) -> Any:
    """Slope of h at the wall (its left side)."""
    return sim.profiles()[1].slope(sim.model.zero, side="left")


def _slope_front(sim: Simulation) -> Any:
    """Slope of h just behind the lowest front (None when nothing rolls)."""
    x = sim.front
    return None if x is None else sim.profiles()[1].slope(x, side="right")


OBSERVABLES: dict[str, Callable[[Simulation], Any]] = {
    "index": lambda sim: sim.event_count,
    "time": lambda sim: sim.time,  # type: ignore[has-type]
    "front": _front,
    "h_wall": _h_wall,
    "slope_wall": _slope_wall,
    "slope_front": _slope_front,
    "mass": lambda sim: sim.mass(),
}


def _sampler(every: int, per_decade: int | None) -> Callable[[int], bool]:
    """The rule of which event counts are sampled: every ``every``-th, or about ``per_decade`` per
    decade.
    """
    if per_decade is None:
        return lambda n: n % every == 0
    step = 10 ** (1 / per_decade)
    state = {"next": 1.0}

    def due(n: int) -> bool:
        if n >= state["next"]:
            while state["next"] <= n:
                state["next"] = max(state["next"] * step, math.floor(state["next"]) + 1)
            return True
        return False
    return due


def record(sim: Simulation, *, until: Any = None, events: int | None = None, every: int = 1,
           per_decade: int | None = None,
           observables: Iterable[str] = ("index", "time", "front", "h_wall", "slope_wall", "mass"),
           observer: Callable[[Simulation, Event | None], Any] | None = None) -> dict[str, numpy.ndarray]:
    """Advance ``sim`` and return sampled observables as numpy arrays.

    Give ``events=N`` (run N more events) or ``until=T`` (run to time T, sampling the end too).
    Sample every ``every``-th event (counted by ``sim.event_count``), or with ``per_decade=d``
    about d samples per decade of the event count. ``observer(sim, event)`` is also called at each
    sample if given.

    Parameters
    ----------
    sim : Simulation
        The run; it is advanced.
    until : number, optional
        Run to this time (>= ``sim.time``); the end is sampled too, with event None.
    events : int, optional
        Run this many more events (fewer if nothing more is scheduled). Give exactly one of
        ``until`` and ``events``.
    every : int, optional
        Sample after every ``every``-th event (default 1: each event).
    per_decade : int, optional
        Sample about this many times per decade of the event count instead (at counts 1, 2, ...
        growing geometrically); ``every`` is then ignored.
    observables : iterable of str, optional
        Names from ``OBSERVABLES``: ``index``, ``time``, ``front``, ``h_wall``, ``slope_wall``,
        ``slope_front``, ``mass``.
    observer : callable, optional
        ``observer(sim, event)``, called at each sample after the observables are taken.

    Returns
    -------
    dict of numpy.ndarray
        One array per observable, in order: int64 for ``index``; otherwise object arrays of exact
        numbers in an exact run (None where undefined), float64 in a float run (NaN there).

    Raises
    ------
    ValueError
        Not exactly one of ``until`` and ``events``; ``every``, ``per_decade`` or ``events`` not a
        whole number in range; an unknown observable; ``until`` before the current time.
    TypeError
        A float ``until`` in an exact run.
    UnsupportedRegimeError
        The run leaves the laws (from ``step``).

    Notes
    -----
    Runtime complexity: the run's events, plus O(n) per sample for the profile observables.
    Memory grows with the number of samples only.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    >>> out = record(sim, events=8, every=4, observables=("index", "time", "h_wall"))
    >>> out["index"].tolist(), list(out["time"]), list(out["h_wall"])
    ([4, 8], [Fraction(169, 5), Fraction(338, 3)], [Fraction(13, 5), Fraction(26, 5)])

    ``to_frame(out)`` makes it a pandas DataFrame.
    """
    import numpy as np
    observables = tuple(observables)
    if (until is None) == (events is None):
        raise ValueError("give exactly one of events=N or until=T")
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise ValueError(f"every must be a whole number >= 1 (got {every!r})")
    if per_decade is not None and (isinstance(per_decade, bool) or not isinstance(per_decade, int)
                                   or per_decade < 1):
        raise ValueError(f"per_decade must be a whole number >= 1 (got {per_decade!r})")
    unknown = [name for name in observables if name not in OBSERVABLES]
    if unknown:
        raise ValueError(f"unknown observables {unknown}; choose from {sorted(OBSERVABLES)}")
    if events is not None and (isinstance(events, bool) or not isinstance(events, int) or events < 0):
        raise ValueError(f"events must be a whole number >= 0 (got {events!r})")
    limit = None if until is None else sim.time_arg(until, "until")
    if limit is not None and limit < sim.time:
        raise ValueError(f"until ({limit}) is before the current time ({sim.time})")
    due = _sampler(every, per_decade)
    columns: dict[str, list[Any]] = {name: [] for name in observables}

    def sample(ev: Event | None) -> None:
        for name in observables:
            columns[name].append(OBSERVABLES[name](sim))
        if observer is not None:
            observer(sim, ev)

    done = 0
    while events is None or done < events:
        if limit is not None:
            nxt = sim.next_event_time()
            if nxt is None or nxt > limit:
                break
        ev = sim.step()
        if ev is None:
            break
        done += 1
        if due(sim.event_count):
            sample(ev)
    if limit is not None:
        sim.run_until(limit)
        sample(None)
    dtype = object if sim.exact else float
    return {name: (np.array(vals, dtype=np.int64) if name == "index" else
                   np.array([np.nan if v is None and not sim.exact else v for v in vals], dtype=dtype))
            for name, vals in columns.items()}


_FRACTIONS = ("float", "object")


def _check_fractions(fractions: str) -> None:
    """Check the ``fractions`` argument: ``"float"`` or ``"object"``."""
    if fractions not in _FRACTIONS:
        raise ValueError(f"fractions must be 'float' (float64 columns) or 'object' (exact Fractions kept as "
                         f"Python objects) (got {fractions!r})")


def _pandas() -> Any:
    """Import pandas (ImportError saying how to install it)."""
    try:
        import pandas
    except ImportError:
        raise ImportError("a DataFrame needs pandas; install it with: pip install pandas") from None
    return pandas


def _as_float(value: Any) -> float:
    """A value as a float, NaN for None."""
    return math.nan if value is None else float(value)


def to_frame(data: Mapping[str, Any], *, fractions: str = "float") -> pandas.DataFrame:
    """The output of ``record`` (or any mapping of equal-length columns) as a pandas DataFrame.

    ``fractions="float"`` (the default) gives float64 columns, exact Fractions converted and None as
    NaN; ``fractions="object"`` keeps the Fractions as Python objects (exact, slower). ``index`` and
    ``n`` (event counts) are int64 either way. A column of other values (strings) is kept as is.

    Parameters
    ----------
    data : mapping of str to sequence
        Columns of equal length, such as ``record``'s output.
    fractions : {"float", "object"}, optional
        How to hold exact Fractions.

    Returns
    -------
    pandas.DataFrame
        One column per entry of ``data``, in order.

    Raises
    ------
    ValueError
        ``fractions`` is neither ``"float"`` nor ``"object"``.
    ImportError
        pandas is not installed.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    >>> df = to_frame(record(sim, events=4, every=2, observables=("index", "time")))
    >>> [str(t) for t in df.dtypes], df["time"].tolist()
    (['int64', 'float64'], [11.266666666666667, 33.8])
    >>> to_frame({"time": [Fraction(1, 3)]}, fractions="object")["time"][0]
    Fraction(1, 3)
    """
    _check_fractions(fractions)
    pd = _pandas()
    import numpy as np
    columns: dict[str, Any] = {}
    for name, values in data.items():
        values = list(values)
        if name in ("index", "n"):
            columns[name] = np.array(values, dtype=np.int64)
        elif fractions == "object" and any(isinstance(v, Fraction) for v in values):
            columns[name] = np.array(values, dtype=object)
        elif all(v is None or isinstance(v, (int, float, Fraction, np.number)) for v in values):
            columns[name] = np.array([_as_float(v) for v in values], dtype=np.float64)
        else:
            columns[name] = values
    return pd.DataFrame(columns)


def _cell(text: str, fractions: str) -> Any:
    """A cell of an export as a number: a Fraction (``fractions="object"`` and no decimal point) or
    a float; None or NaN when empty.
    """
    if text in ("", None):
        return None if fractions == "object" else math.nan
    if fractions == "object" and "." not in text and "e" not in text.lower():
        return Fraction(text)
    if "/" in text:
        return float(Fraction(text))
    return float(text)


def read_events(path: str, *, fractions: str = "float") -> pandas.DataFrame:
    """An export of ``thickflow run --format csv`` or ``--format json`` as a pandas DataFrame.

    Columns ``n`` (int64), ``kind`` (str), ``time``, ``x``, ``emitted``, ``front_speed``: float64
    by default, or exact ``Fraction`` objects with ``fractions="object"`` (an exact run's file holds
    them as ``p/q``; an empty cell or null is None). The format is read from the file's content.

    Parameters
    ----------
    path : str
        The file written by ``thickflow run --format csv -o ...`` (or ``--format json``).
    fractions : {"float", "object"}, optional
        How to hold the numbers.

    Returns
    -------
    pandas.DataFrame
        One row per event, in the file's order.

    Raises
    ------
    ValueError
        ``fractions`` is neither ``"float"`` nor ``"object"``, or a cell is not a number.
    ImportError
        pandas is not installed.
    OSError
        The file cannot be read.

    Examples
    --------
    >>> import os, tempfile
    >>> with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as fh:
    ...     path = fh.name
    ...     _ = fh.write("n,kind,time,x,emitted,front_speed\\n1,front_A_to_B,26/3,-13/5,23/52,-3/23\\n")
    >>> df = read_events(path, fractions="object")
    >>> df["n"].tolist(), df["kind"][0], df["time"][0], str(df["x"].dtype)
    ([1], 'front_A_to_B', Fraction(26, 3), 'object')
    >>> read_events(path)["time"].tolist()
    [8.666666666666666]
    >>> os.remove(path)
    """
    _check_fractions(fractions)
    _pandas()
    import csv
    with open(path, encoding="utf-8", newline="") as fh:
        text = fh.read()
    if text.lstrip().startswith("{"):
        events = json.loads(text)["events"]
        rows = [{k: (v if k in ("n", "kind") or v is None or isinstance(v, str) else repr(v))
                 for k, v in e.items()} for e in events]
        rows = [{k: ("" if v is None else str(v)) if k not in ("n", "kind") else v for k, v in r.items()}
                for r in rows]
    else:
        rows = list(csv.DictReader(text.splitlines()))
    names = ["n", "kind", "time", "x", "emitted", "front_speed"]
    data: dict[str, list[Any]] = {name: [] for name in names}
    for row in rows:
        data["n"].append(int(row["n"]))
        data["kind"].append(str(row["kind"]))
        for name in names[2:]:
            data[name].append(_cell(row[name], fractions))
    return to_frame(data, fractions=fractions)
