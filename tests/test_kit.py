"""``thickflow_events.testing``: the strategies draw valid, simple-shrinking inputs; ``Scenario``
rebuilds from its repr; ``st.from_type(ThickFlow)`` works through the entry point alone; the
README's example runs."""

import os
import pathlib
import re
import subprocess
import sys
from dataclasses import replace as _replace
from fractions import Fraction as F

import pytest
from hypothesis import HealthCheck, find, given, reject, settings, strategies as st

import thickflow_events as tfe
import thickflow_events.testing as tt
from thickflow_events.far import ClosedWall, OpenEdge

from helpers import PAPER

ROOT = pathlib.Path(__file__).resolve().parent.parent
QUIET = settings(database=None, suppress_health_check=list(HealthCheck), deadline=None)


# --- the strategies draw what the docstrings promise -----------------------------------------------

@given(tt.models())
def test_models_are_exact_with_small_denominators(m):
    assert m.exact and all(isinstance(x, F) and x > 0 and x.denominator <= 40 for x in (m.v, m.v_u, m.theta_f))
    assert F(1, 20) <= m.v / m.v_u <= 5 and F(1, 10) <= m.theta_f <= 3


@given(tt.models(exact=False, ratio=F(3, 10)))
def test_float_models_and_a_fixed_ratio(m):
    assert not m.exact and isinstance(m.v, float)
    assert m.v / m.v_u == pytest.approx(0.3, rel=1e-15)


@given(st.data())
def test_piles_are_valid_and_below_repose(data):
    m = data.draw(tt.models())
    pile = data.draw(tt.piles(m, max_pieces=5))
    assert pile[-1][0] == 0 and len(pile) <= 6 and min(h for _, h in pile) >= 0
    xs = [x for x, _ in pile]
    assert xs == sorted(set(xs))                              # ascending, no cliff
    for (xa, ha), (xb, hb) in zip(pile, pile[1:]):
        assert (hb - ha) / (xb - xa) <= F(9, 10) * m.theta_f
    tfe.Simulation(m, r0=1, pile=pile)                        # accepted


@given(st.data())
def test_inflows_are_valid_and_never_ramp_up_from_zero(data):
    m = data.draw(tt.models())
    flow = data.draw(tt.inflows(m, max_pieces=6))
    assert flow[0][0] == 0 and flow[0][1] > 0
    for (ta, qa), (tb, qb) in zip(flow, flow[1:]):
        assert tb >= ta and qb >= 0
        assert not (qa == 0 and qb > 0 and tb > ta), f"a ramp up from 0 in {flow}"
    tfe.Simulation(m, inflow=flow)                            # accepted


@given(st.data())
def test_far_boundaries_lie_at_or_left_of_the_pile(data):
    m = data.draw(tt.models())
    pile = data.draw(tt.piles(m))
    far = data.draw(tt.far_boundaries(m, pile, edge_cases=True))
    assert isinstance(far, (OpenEdge, ClosedWall)) and far.at <= pile[0][0] and far.at < 0
    tfe.Simulation(m, r0=1, pile=pile, far=far)


@given(tt.scenarios(edge_cases=True))
def test_every_scenario_is_accepted(s):
    sim = s.simulation()
    assert sim.model == s.model and s.horizon > 0
    assert ("r0" in s.kwargs) == (len(s.inflow) == 1)
    assert sim.initial_pile == tfe.Simulation(s.model, r0=1, **({"pile": s.kwargs["pile"]} if s.pile else {})).initial_pile


@QUIET
@given(tt.scenarios())
def test_scenario_repr_rebuilds_it(s):
    again = eval(repr(s), {"Fraction": F, "OpenEdge": OpenEdge, "ClosedWall": ClosedWall, "Scenario": tt.Scenario})
    assert again == s and repr(again) == repr(s)
    a, b = s.simulation(), again.simulation()
    try:
        assert a.run_events(5) == b.run_events(5)
    except tfe.UnsupportedRegimeError:
        reject()


def test_floated_scenarios_run_in_floats():
    s = find(tt.scenarios(), lambda s: s.pile is not None)
    sim = s.floated().simulation()
    assert not sim.exact and "exact=False" in repr(s.floated())
    assert isinstance(sim.run_events(1)[0].time, float)


# --- shrinking -------------------------------------------------------------------------------------

def test_the_simplest_scenario_is_the_simplest_problem():
    s = find(tt.scenarios(), lambda s: True)
    assert s == tt.Scenario(v=1, v_u=1, theta_f=1, inflow=((0, 1),), horizon=4)
    assert s.kwargs == {"r0": 1}


def test_scenarios_shrink_to_few_simple_pieces():
    """Asked for a stop and a pile, the minimal draw has one stop, one flat piece, nothing else."""
    s = find(tt.scenarios(), lambda s: s.pile is not None and any(q == 0 for _, q in s.inflow))
    assert (s.v, s.v_u, s.theta_f) == (1, 1, 1) and s.far is None
    assert s.inflow == ((0, 1), (2, 0)) or s.inflow == ((0, 1), (2, 1), (2, 0)), s.inflow
    assert s.pile == ((0, 2),), s.pile                       # a raised flat floor, one layer of (v + v_u) / v_u


def test_piles_shrink_to_flat_unit_pieces():
    pile = find(tt.piles(PAPER), lambda p: len(p) >= 3)
    lam = F(13, 5)                                            # the layer width of r0 = 1
    assert pile == [(-2 * lam, 0), (-lam, 0), (0, 0)]


def test_inflows_shrink_to_round_levels():
    flow = find(tt.inflows(PAPER), lambda f: len({q for _, q in f}) >= 2)
    assert {q for _, q in flow} <= {0, 1, 2} and len(flow) <= 3, flow


def test_edge_cases_draw_near_critical_slopes_and_close_events():
    def near_critical(s):
        return s.pile is not None and any(
            (hb - ha) / (xb - xa) > F(99, 100) * s.theta_f for (xa, ha), (xb, hb) in zip(s.pile, s.pile[1:]))
    assert near_critical(find(tt.scenarios(edge_cases=True), near_critical))
    tau = lambda s: (s.v + s.v_u) / (s.v * s.v_u * s.theta_f)
    close = lambda s: any(0 < tb - ta <= tau(s) / 100 for (ta, _), (tb, _) in zip(s.inflow, s.inflow[1:]))
    assert close(find(tt.scenarios(edge_cases=True), close))


# --- the invariants hold on drawn scenarios ---------------------------------------------------------

def run_checked(s, cap=60, **options):
    """Run s to its horizon (at most ``cap`` events), checking every invariant after each event."""
    sim = s.simulation(**options)
    try:
        while sim.event_count < cap:
            nxt = sim.next_event_time()
            if nxt is None or nxt > s.horizon:
                break
            sim.step()
            tt.check_invariants(sim)
    except tfe.UnsupportedRegimeError:
        reject()
    return sim


@QUIET
@given(tt.scenarios(edge_cases=True))
def test_drawn_scenarios_keep_every_invariant(s):
    run_checked(s)


@QUIET
@given(tt.scenarios(exact=False, pile=False, far=False))
def test_drawn_float_scenarios_keep_every_invariant(s):
    """Float runs of drawn schedules keep the invariants within the number policy, as far as the
    exact run of the same problem goes (piles and far boundaries: see the two tests below)."""
    exact = _replace(s, exact=True).simulation()
    try:
        while exact.event_count < 60 and (exact.next_event_time() or s.horizon + 1) <= s.horizon:
            exact.step()
    except tfe.UnsupportedRegimeError:
        pass
    sim = s.simulation()
    try:
        for _ in range(exact.event_count):
            sim.step()
            tt.check_invariants(sim)
    except tfe.UnsupportedRegimeError:
        reject()


#: A ramp down to 0 leaves a regime-B tail with r = 0 and r_x = 0 below it: nothing rolls on that
#: segment. Float mode once froze the whole zone there and lost the grains rolling further down.
FLOAT_LOSES_MASS = tt.Scenario(
    v=F(3, 5), v_u=1, theta_f=1, inflow=((0, 1), (F(200, 27), 1), (F(344, 27), 0)),
    pile=((F(-164, 21), F(12, 5)), (F(-152, 35), F(12, 5)), (0, F(12, 5))), horizon=F(7328, 189), exact=False)


#: In floats a detachment lands two ulps from a static break. Its front used to snap onto the
#: break alone, two ulps above the new tail: it read the bare pile between them as the ground
#: ahead, and the upper zone's h jumped by 0.5 at its front.
FLOAT_SLIVER = tt.Scenario(v=1, v_u=1, theta_f=3, inflow=((0, 2), (F(2, 3), 1)),
                           pile=((-2, 0), (F(-4, 3), 1), (0, 3)), horizon=F(14, 3), exact=False)


def test_float_detachment_at_a_static_break_leaves_no_sliver():
    """The float run keeps every invariant and follows the exact one event by event: the same
    kinds, times and places within rounding, the detachment exactly on the static break."""
    exact = _replace(FLOAT_SLIVER, exact=True).simulation()
    events = exact.run_until(FLOAT_SLIVER.horizon)
    assert [e.kind for e in events][2] is tfe.EventKind.DETACHMENT and events[2].x == F(-4, 3)
    sim = FLOAT_SLIVER.simulation()
    floats = []
    for e in events:
        floats.append(sim.step())
        tt.check_invariants(sim)
        assert floats[-1].kind is e.kind
        assert floats[-1].time == pytest.approx(float(e.time), rel=1e-12)
        assert floats[-1].x == pytest.approx(float(e.x), abs=1e-12)
    assert floats[2].x == float(F(-4, 3))                  # on the static break, not two ulps off
    sim.run_until(float(FLOAT_SLIVER.horizon))
    assert sim.mass() == pytest.approx(float(exact.mass()), rel=1e-12)


def test_float_follows_exact_where_a_tail_finds_nothing_rolling_below_it():
    """Where r = 0 and r_x = 0 below a tail, exact and float both make that stretch static at once, and keep every invariant."""
    exact = _replace(FLOAT_LOSES_MASS, exact=True).simulation()
    events = exact.run_until(FLOAT_LOSES_MASS.horizon)
    tt.check_invariants(exact)
    sim = FLOAT_LOSES_MASS.simulation()
    for _ in sim.events():
        tt.check_invariants(sim)
        if sim.time > FLOAT_LOSES_MASS.horizon:
            break
    assert sim.event_count >= len(events)
    assert sim.mass() == pytest.approx(float(exact.mass()), rel=1e-9)


@QUIET
@given(tt.scenarios())
def test_sparse_checks_with_history_keep_every_invariant(s):
    sim = s.simulation(history=True)
    try:
        for k in range(1, 4):
            sim.run_until(F(s.horizon) * k / 3)
            tt.check_invariants(sim)
    except tfe.UnsupportedRegimeError:
        reject()


# --- st.from_type and the README -------------------------------------------------------------------

USER_TEST = """
from hypothesis import given, settings, strategies as st
import sys
import thickflow_events as tfe

@settings(max_examples=20, database=None)
@given(st.from_type(tfe.ThickFlow))
def test(model):
    assert isinstance(model, tfe.ThickFlow) and model.exact
    assert tfe.Simulation(model, r0=1).step().kind is tfe.EventKind.FRONT_A_TO_B

test()
assert "thickflow_events.testing" in sys.modules      # imported by Hypothesis's entry point only
print("ok")
"""


def test_from_type_works_without_importing_the_kit():
    env = dict(os.environ)
    proc = subprocess.run([sys.executable, "-c", USER_TEST], capture_output=True, text=True, env=env, cwd="/")
    assert proc.returncode == 0 and proc.stdout.strip() == "ok", proc.stderr
    env["HYPOTHESIS_NO_PLUGINS"] = "1"                        # without the entry point it cannot work
    no_shrink = ("from hypothesis import Phase, settings\n"  # (fail at once: shrinking the failure is slow)
                 "settings.register_profile('quick', phases=[Phase.generate]); settings.load_profile('quick')\n")
    proc = subprocess.run([sys.executable, "-c", no_shrink + USER_TEST], capture_output=True, text=True, env=env,
                          cwd="/")
    assert proc.returncode != 0 and "ThickFlow" in proc.stderr


def test_the_core_imports_without_hypothesis():
    code = ("import sys; sys.modules['hypothesis'] = None\n"
            "import thickflow_events as tfe\n"
            "assert tfe.Simulation(tfe.ThickFlow(1, 1, 1), r0=1).step() is not None\n"
            "try:\n    import thickflow_events.testing\nexcept ImportError as e:\n    print(e)\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**os.environ, "HYPOTHESIS_NO_PLUGINS": "1"})
    assert proc.returncode == 0, proc.stderr
    assert "pip install 'thickflow_events[hypothesis]'" in proc.stdout


def test_readme_property_test_example_runs():
    text = (ROOT / "README.md").read_text()
    section = text.split("## Property-based tests of your own", 1)[1].split("\n## ", 1)[0]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
