"""Shared pieces of the test suite: the paper's model, convergence checks, stepping loops and
float-vs-exact comparisons. The ``tests`` folder is on the path (``pythonpath`` in pyproject.toml)."""

from fractions import Fraction as F

import thickflow_events as tfe

#: The paper's parameters ("How sandpiles spill", Figs. 1-3): v = 3/10, v_u = 1, theta_f = 1/2.
PAPER = tfe.ThickFlow(v=F(3, 10), v_u=1, theta_f=F(1, 2))
#: The same in float mode.
PAPER_FLOAT = tfe.ThickFlow(v=F(3, 10), v_u=1, theta_f=F(1, 2), exact=False)
V, V_U, THETA = PAPER.v, PAPER.v_u, PAPER.theta_f

#: Each halving of dx must cut a grid error to at most FALL times its value.
FALL = 0.9


def assert_converges(errors, tol, what, fall=FALL, slack=0.0):
    """Each halving of dx cuts the error to ``fall`` times its value or better (plus ``slack``: one
    number, or one per resolution), and the finest error is below ``tol``."""
    slacks = list(slack) if isinstance(slack, (list, tuple)) else [slack] * len(errors)
    slacks = slacks or [0.0] * len(errors)
    for i, (a, b) in enumerate(zip(errors, errors[1:])):
        s = slacks[i + 1]
        assert b <= fall * a + s, (
            f"{what}: error {b:.4g} did not fall below {fall} x {a:.4g} + {s:.3g}; "
            f"errors at {len(errors)} resolutions: {errors}")
    assert errors[-1] <= tol, f"{what}: finest error {errors[-1]:.4g} above the tolerance {tol}; {errors}"


def step_through(sim, t, on_event=None):
    """Process every event up to time t one at a time, calling ``on_event(event, regime_before)``
    after each, then move the run to t."""
    while sim.next_event_time() is not None and sim.next_event_time() <= t:
        before = sim.regime
        ev = sim.step()
        if ev is not None and on_event is not None:
            on_event(ev, before)
    sim.run_until(t)


def close(a, b, rel=1e-9):
    """a (a float) is b (exact or float) to ``rel`` relative, or ``rel`` absolute near 0."""
    return abs(a - b) <= rel * max(1.0, abs(float(b)))


def floated(kw):
    """Simulation keyword arguments (r0, inflow, pile) with every number passed through float()."""
    out = {}
    for key, val in kw.items():
        out[key] = float(val) if key == "r0" else [tuple(float(c) for c in p) for p in val]
    return out


def agree(exact_events, float_events, rel=1e-9):
    """The float events are the exact ones: same count, and at each instant the same kinds at the
    same places to ``rel`` (relative to the run's time span); events at (nearly) equal times may
    come in either order."""
    assert len(exact_events) == len(float_events)
    scale = 1 + max(abs(float(e.time)) for e in exact_events) if exact_events else 1
    i = 0
    while i < len(exact_events):
        t = float(exact_events[i].time)
        j = i
        while j < len(exact_events) and abs(float(exact_events[j].time) - t) <= rel * scale:
            j += 1
        group = sorted((e.kind.value, float(e.x)) for e in exact_events[i:j])
        fgroup = sorted((f.kind.value, f.x) for f in float_events[i:j])
        assert [k for k, _ in group] == [k for k, _ in fgroup], (i, group, fgroup)
        for (_, xe), (_, xf) in zip(group, fgroup):
            assert abs(xe - xf) <= rel * scale, (i, group, fgroup)
        for f in float_events[i:j]:
            assert isinstance(f.time, float) and abs(f.time - t) <= rel * scale
        i = j
