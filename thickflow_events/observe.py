"""Streaming observables for long runs: sample a running simulation without keeping its events.

``record(sim, events=N, every=k)`` or ``record(sim, until=T, per_decade=d)`` advances ``sim`` and
samples, after the chosen events, the observables named in ``observables`` (see ``OBSERVABLES``).
It returns a dict of numpy arrays, one per observable: object arrays of exact Fractions in an exact
run, float64 arrays in a float run. Memory grows with the number of samples only.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["record", "OBSERVABLES"]


def _front(sim):
    return sim.front


def _h_wall(sim):
    return sim.h(sim.model.zero)


def _slope_wall(sim):
    """Slope of h at the wall (its left side)."""
    return sim.profiles()[1].slope(sim.model.zero, side="left")


def _slope_front(sim):
    """Slope of h just behind the lowest front (None when nothing rolls)."""
    x = sim.front
    return None if x is None else sim.profiles()[1].slope(x, side="right")


OBSERVABLES = {
    "index": lambda sim: sim.event_count,
    "time": lambda sim: sim.time,
    "front": _front,
    "h_wall": _h_wall,
    "slope_wall": _slope_wall,
    "slope_front": _slope_front,
    "mass": lambda sim: sim.mass(),
}


def _sampler(every, per_decade):
    if per_decade is None:
        return lambda n: n % every == 0
    step = 10 ** (1 / per_decade)
    state = {"next": 1.0}

    def due(n):
        if n >= state["next"]:
            while state["next"] <= n:
                state["next"] = max(state["next"] * step, math.floor(state["next"]) + 1)
            return True
        return False
    return due


def record(sim, *, until=None, events=None, every=1, per_decade=None,
           observables=("index", "time", "front", "h_wall", "slope_wall", "mass"), observer=None):
    """Advance ``sim`` and return sampled observables as numpy arrays.

    Give ``events=N`` (run N more events) or ``until=T`` (run to time T, sampling the end too).
    Sample every ``every``-th event (counted by ``sim.event_count``), or with ``per_decade=d``
    about d samples per decade of the event count. ``observer(sim, event)`` is also called at each
    sample if given.

    >>> from fractions import Fraction
    >>> import thickflow_events as tfe
    >>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    >>> out = record(sim, events=8, every=4, observables=("index", "time", "h_wall"))
    >>> list(out["index"]), list(out["time"]), list(out["h_wall"])
    ([4, 8], [Fraction(169, 5), Fraction(338, 3)], [Fraction(13, 5), Fraction(26, 5)])

    Runtime complexity: the run's events, plus O(n) per sample for the profile observables.
    """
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
    columns = {name: [] for name in observables}

    def sample(ev):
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
    return {name: np.array([np.nan if v is None and not sim.exact else v for v in vals], dtype=dtype)
            for name, vals in columns.items()}
