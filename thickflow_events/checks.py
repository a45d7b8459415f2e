"""The invariants of a run, asserted after any event (``Simulation(..., check=True)``).

They are those of docs/model.md §5 and the engine's own bookkeeping: zones ordered and inside the
domain, each edge's law on the zone's side, r >= 0, h never below the initial pile, no static
slope above theta_f, h continuous but for the steps a closed wall reflects, the exact mass
balance, and no live event in the past. In float mode each comparison allows the number policy's
rounding, scaled by ``policy.CHECK_ALLOWANCE`` for the rounding that accumulates over a run.

>>> from fractions import Fraction
>>> import thickflow_events as tfe
>>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
>>> _ = sim.run_events(3); check_state(sim)                # passes silently
>>> up = sim.state.zones[0].up
>>> slope, b, deficit = up.segments[0]
>>> up.segments[0] = (slope, b + 1, deficit)               # break h at the front
>>> check_state(sim)
Traceback (most recent call last):
...
AssertionError: r = ... at a regime-B front
"""

from __future__ import annotations

from . import laws

from .policy import CHECK_ALLOWANCE as ALLOWANCE

__all__ = ["check_state"]


def check_state(sim) -> None:
    """Assert every invariant of ``sim`` now (AssertionError names the one that fails).

    Runtime complexity: O(n log n) in the number of breaks.
    """
    m = sim.model
    t = sim.time
    state = sim.state
    pol = sim.policy

    def tol(what, value):
        return ALLOWANCE * pol.slack(what, value)

    prev_hi = None
    far = state.far
    for z in state.zones:
        x_lo, x_hi = z.interval(t)
        assert x_lo <= x_hi + tol("x", x_hi) and x_hi <= tol("x", 0), f"zone [{x_lo}, {x_hi}] is inverted or past the wall"
        assert prev_hi is None or prev_hi <= x_lo + tol("x", x_lo), "zones overlap"
        prev_hi = x_hi
        for fam, of_offset in ((z.up, laws.slope_from_deficit), (z.down, laws.slope_from_excess)):
            assert len(fam.segments) == len(fam.breaks) + 1, "segments and breaks out of step"
            for slope, _, offset in fam.segments:
                assert pol.same_slope(of_offset(m, offset), slope), \
                    f"{fam.name} segment of slope {slope} carries the offset {offset} of another slope"
            qs = list(fam.breaks)
            assert all(a < b for a, b in zip(qs, qs[1:])), "breaks out of order"
            for q in qs:
                x = fam.x_of(q, t)
                assert x_lo - tol("x", x) <= x <= x_hi + tol("x", x), f"break at {x} outside its zone [{x_lo}, {x_hi}]"
        for end, edge in ((0, z.lower), (-1, z.upper)):
            _, h, _, _, r = z.edge_state(m, end, t)
            edge.check_edge(state, t, r, h, ALLOWANCE * state.r_slack(h, t))
    r, h = sim.profiles()
    value_tol = max(tol("r", r.max()), state.r_slack(h.max(), t))      # r = u - c t - k h late in a run
    assert r.min() >= -value_tol, f"r < 0: min r = {r.min()}"
    gap = h - state.initial
    assert gap.min() >= -value_tol, f"h below the initial pile by {gap.min()}"
    worst = max(h.slopes(), default=m.zero)
    assert laws.above_repose(m, worst) <= tol("slope", m.theta_f), f"slope {worst} of h above theta_f"
    closed = far is not None and far.cell_period(m) is not None
    cliffs = set(state.initial.jumps)
    assert closed or not sim.exact or all(x in cliffs for x in h.jumps), f"h jumps at {h.jumps}"
    if far is not None:
        assert all(x_lo >= far.at for x_lo, _ in sim.zones()), "a zone beyond the far boundary"
    fed, now = sim.inflow_mass(), sim.mass()
    balance = now + sim.outflow() - sim.initial_mass - fed
    size = abs(fed) + abs(now) + abs(sim.initial_mass)
    assert abs(balance) <= tol("r", size), f"mass balance off by {balance}"
    for when, kind, _ in sim.scheduled():
        assert when >= t - tol("t", t), f"live event {kind} at {when} in the past (now {t})"
