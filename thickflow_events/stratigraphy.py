"""The pile's internal layers: isochrones of the static profile.

Grains that come to rest stay where they are (h never decreases, docs/model.md §5), so the static
profile ``h(., t_k)`` of an earlier time ``t_k`` is buried inside every later pile: it is an
*isochrone*, the surface of the pile as it stood at ``t_k``. The grains between the isochrones of
``t_{k-1}`` and ``t_k`` were deposited in that span. In the paper's problem the isochrones of the
stall times ``t_{2m-1}`` end on the floor at the stall positions ``-m lambda``: the pile grows in
layers of width ``lambda = (v + v_u) r0 / (v_u theta_f)`` (eq. 8).

The isochrones are the engine's own exact profiles (``sim.profiles()[1]``), nothing is sampled.

Examples
--------
>>> from fractions import Fraction
>>> from thickflow_events import Simulation, ThickFlow
>>> sim = Simulation(ThickFlow(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2)), r0=1)
>>> t1, t2 = Fraction(26, 3), Fraction(169, 15)      # the first stall and the first wall event
>>> layers = stratigraphy(sim, [t1, t2])
>>> [h(0) for h in layers]                            # eq. (4) at t_1, eq. (11) at t_2
[Fraction(1, 1), Fraction(13, 10)]
>>> [h.breakpoints[0] for h in layers]                # the toe of each isochrone: the front then
[Fraction(-13, 5), Fraction(-338, 115)]
>>> sim.time
Fraction(169, 15)
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Iterable

from .numbers import Number

if TYPE_CHECKING:
    from .engine import Simulation
    from .piecewise import PiecewiseLinear

__all__ = ["stratigraphy"]


def stratigraphy(sim: Simulation, times: Iterable[Number]) -> list[PiecewiseLinear]:
    """Advance a simulation through some times and return the isochrones ``h(., t_k)``.

    Parameters
    ----------
    sim : Simulation
        The run. It is advanced with ``sim.run_until`` through the times in ascending order (time
        only moves forward), and left at the largest one.
    times : iterable of number
        The times, each ``>= sim.time``, in any order.

    Returns
    -------
    list of PiecewiseLinear
        One static profile per time, in the order of ``times`` as given: ``result[i]`` is
        ``h(., times[i])`` (exact in an exact run). Since h never decreases in time,
        ``result[j](x) >= result[i](x)`` whenever ``times[j] >= times[i]``.

    Raises
    ------
    TypeError
        A float time in an exact run (naming it); ``sim`` is left where it was.
    ValueError
        A time before ``sim.time``, or a non-finite time; ``sim`` is left where it was.
    UnsupportedRegimeError
        The run reaches a state the laws do not cover (from the engine).

    Notes
    -----
    Runtime complexity: O(K log K) for K times, plus the events processed and O(n) per time for the
    profile (n live breaks).

    Examples
    --------
    >>> from fractions import Fraction
    >>> from thickflow_events import Simulation, ThickFlow
    >>> sim = Simulation(ThickFlow(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2)), r0=1)
    >>> late, early = stratigraphy(sim, [Fraction(20), Fraction(5)])   # any order
    >>> early(0), late(0)
    (Fraction(15, 26), Fraction(469, 260))
    >>> stratigraphy(sim, [2.5])
    Traceback (most recent call last):
    ...
    TypeError: times[0] is a float (2.5) in an exact run; pass Fraction('2.5') instead
    >>> stratigraphy(sim, [Fraction(3)])
    Traceback (most recent call last):
    ...
    ValueError: t (3) is before the current time (20); time only moves forward: pass t >= 20
    """
    model = sim.model
    ts = []
    for i, t in enumerate(times):
        t = model.number(t, f"times[{i}]")
        if isinstance(t, float) and not math.isfinite(t):
            raise ValueError(f"times[{i}] must be a finite time (got {t!r})")
        ts.append(t)
    order = sorted(range(len(ts)), key=ts.__getitem__)
    out: list[Any] = [None] * len(ts)
    for i in order:
        sim.run_until(ts[i])          # the first call raises ValueError before moving, if any t < now
        out[i] = sim.profiles()[1]
    return out
