"""``check_invariants``: each check fires, with its own name, on a state broken in that one way.

Each test builds a run of the paper's problem, checks that it passes, then breaks one thing through
the run's state objects (or by replacing one of its methods) and shows that exactly the check of
that invariant fires, naming the time and the place.
"""

from fractions import Fraction as F

import pytest

import thickflow_events as tfe
from thickflow_events import laws
from thickflow_events.checks import INVARIANTS
from thickflow_events.events import Regime
from thickflow_events.piecewise import PiecewiseLinear

from helpers import PAPER, PAPER_FLOAT


def paper_run(events, **kw):
    """The paper's problem after ``events`` events, checked after each one."""
    sim = tfe.Simulation(PAPER, r0=1, fast=False, **kw)
    for _ in range(events):
        sim.step()
        tfe.check_invariants(sim)
    return sim


def fires(sim, name):
    """check_invariants(sim) raises InvariantError for the invariant ``name`` at the run's time."""
    assert name in INVARIANTS
    with pytest.raises(tfe.InvariantError) as info:
        tfe.check_invariants(sim)
    err = info.value
    assert err.invariant == name, f"expected {name!r}, got {err}"
    assert isinstance(err, AssertionError)
    assert str(err).startswith(f"{name} broken at t = ")
    return err


def test_the_error_names_the_invariant_the_time_and_the_place():
    err = tfe.InvariantError("r >= 0", "min r = -1", time=F(3), x=F(-2))
    assert (err.invariant, err.time, err.x, err.detail) == ("r >= 0", 3, -2, "min r = -1")
    assert str(err) == "r >= 0 broken at t = 3, x = -2: min r = -1"


def test_mass_balance():
    """An inflow schedule that fed more in the past than the pile holds: only the balance is off."""
    sim = paper_run(3)
    t = sim.time
    sim.state.inflow = PiecewiseLinear([(0, 1), (1, 1, 2), (2, 2, 1)])     # same r0 now
    err = fires(sim, "mass balance")
    assert err.time == t and err.x is None and "- inflow mass 222/25 = -3/10" in err.detail


def test_mass_balance_in_float_mode_is_within_the_policy():
    """In floats the balance holds within the number policy and no closer: a rounding-sized error
    passes, a larger one fires."""
    sim = tfe.Simulation(PAPER_FLOAT, r0=1)
    sim.run_events(30)
    tfe.check_invariants(sim)
    true_mass = sim.inflow_mass
    sim.inflow_mass = lambda t=None: true_mass(t) * (1 + 1e-13)
    tfe.check_invariants(sim)
    sim.inflow_mass = lambda t=None: true_mass(t) * (1 + 1e-6)
    fires(sim, "mass balance")


def test_r_nonnegative():
    """A steeper downhill slope on the segment at the wall (r0 still holds there): r < 0 inside."""
    sim = paper_run(2)
    sim.run_until((sim.time + sim.next_event_time()) / 2)      # the downhill break halfway down
    tfe.check_invariants(sim)
    z = sim.state.zones[0]
    down, t = z.down, sim.time
    assert len(down.breaks) == 1
    q_wall = down.q_of(F(0), t)
    value = down.value(-1, q_wall)
    slope = 10 * down.slope(-1)
    offset = slope - laws.slope_from_excess(PAPER, 0)
    down.segments[-1] = (slope, value - slope * q_wall, offset)
    sim.run_until(sim.time)
    err = fires(sim, "r >= 0")
    assert err.x == down.x_of(down.breaks[0], t)          # r is least at the break


def _tent(sim, a, b, rise):
    """Raise the static ground over [a, b] by a tent of height ``rise`` (continuous)."""
    g = sim.state.ground
    mid = (a + b) / 2
    base_a, base_m, base_b = g.value_left(a), g.value_left(mid), g.value_left(b)
    g.assign(a, mid, base_a, base_m + rise)
    g.assign(mid, b, base_m + rise, base_b)
    sim.run_until(sim.time)                               # the profiles are rebuilt from the state


def test_h_never_below_the_initial_pile():
    sim = paper_run(3)
    front = sim.front
    _tent(sim, front - 4, front - 2, F(-1, 10))
    err = fires(sim, "h >= initial pile")
    assert err.x == front - 3


def test_static_ground_unchanged_where_nothing_rolls():
    """Ground raised (gently, continuously) far below the front, where no zone has been."""
    sim = paper_run(3)
    front = sim.front
    _tent(sim, front - 4, front - 2, F(1, 10))
    err = fires(sim, "static ground")
    assert err.time == sim.time and front - 4 < err.x <= front - 2


def test_static_ground_is_checked_against_the_pile_with_history():
    """With the history kept, the ground far away is compared with the initial pile, however many
    events passed since the previous check."""
    sim = tfe.Simulation(PAPER, r0=1, history=True)
    sim.run_events(9)
    tfe.check_invariants(sim)
    sim.run_events(9)
    front = sim.front
    _tent(sim, front - 4, front - 2, F(1, 10))
    err = fires(sim, "static ground")
    assert "the initial pile" in err.detail


def test_slopes_within_the_laws():
    sim = paper_run(3)
    front = sim.front
    _tent(sim, front - F(21, 10), front - 2, F(1, 10))   # slope 2 > theta_f = 1/2
    err = fires(sim, "slopes")
    assert "above theta_f = 1/2" in err.detail and err.x == front - F(21, 10)


def test_slopes_in_float_mode_are_judged_to_the_rounding_of_their_reading():
    """In floats a slope read off two heights w apart is known to twice their allowance over w: a
    bump of h within that allowance, over a stretch narrow enough to read steeper than theta_f,
    passes; a bump far beyond it, as narrow, fires (control), and so does a steep stretch wide
    enough to read its slope well."""
    sim = tfe.Simulation(PAPER_FLOAT, r0=1, fast=False)
    sim.run_events(3)
    tfe.check_invariants(sim)
    front, width = sim.front, 1e-8                                 # heights are known to 1e-8 here
    _tent(sim, front - 2, front - 2 + width, 5e-9)                 # slope 1 > theta_f, off by 5e-9
    assert max(abs(s) for s in sim.profiles()[1].slopes()) > 0.99
    tfe.check_invariants(sim)
    _tent(sim, front - 3, front - 3 + width, 1e-3)                 # a spike 1e-3 tall
    assert "above theta_f = 0.5" in fires(sim, "slopes").detail
    sim = tfe.Simulation(PAPER_FLOAT, r0=1, fast=False)
    sim.run_events(3)
    _tent(sim, sim.front - 2.1, sim.front - 2, 0.1)                # slope 2 over 0.05
    assert fires(sim, "slopes").x == pytest.approx(sim.front - 2.1)
    # a staircase of pieces each within the allowance of its own reading, which together rise
    # 200 allowances above theta_f: the stretch is judged whole
    sim = tfe.Simulation(PAPER_FLOAT, r0=1, fast=False)
    sim.run_events(3)
    g, x, allowance = sim.state.ground, sim.front - 2.0, 1e-8      # twice that of the heights
    start = y = g.value_left(x)
    for i in range(200):                                           # slopes 1.1 and 1.4: no two alike
        rise = 0.5e-8 + (0.6 if i % 2 else 0.9) * allowance
        g.assign(x, x + 1e-8, y, y + rise)
        x, y = x + 1e-8, y + rise
    g.assign(x, x + 1.0, y, g.value_left(x + 1.0))
    sim.run_until(sim.time)
    assert y - start > 100 * allowance
    assert fires(sim, "slopes").x == pytest.approx(sim.front - 2.0)


def test_h_continuous():
    sim = paper_run(3)
    g, front = sim.state.ground, sim.front
    g.assign(front - 3, front - 2, F(1, 10), F(1, 10))   # a flat shelf: steps up and down
    sim.run_until(sim.time)
    err = fires(sim, "h continuous")
    assert err.x == front - 3


def test_zones_inside_the_domain():
    sim = paper_run(3)
    lower = sim.state.zones[0].lower
    lower.x0, lower.t0 = F(1, 2), sim.time                # the front past the wall
    fires(sim, "zones")


def test_zones_inside_a_far_boundary():
    sim = tfe.Simulation(PAPER, r0=1, far=tfe.OpenEdge(at=-10), fast=False)
    sim.run_events(2)
    tfe.check_invariants(sim)
    lower = sim.state.zones[0].lower
    lower.x0, lower.t0 = F(-11), sim.time
    err = fires(sim, "zones")
    assert "beyond the far boundary at -10" in err.detail and err.x == -11


def test_zones_ordered():
    """A second zone over the same interval as the first: the zones overlap."""
    sim = tfe.Simulation(PAPER, r0=1, fast=False)
    sim.run_events(3)
    z = sim.state.zones[0]
    twin = sim.state.new_zone(*sim.state.new_families(), z.lower, z.upper)
    sim.state.zones.insert(0, twin)                       # two zones over the same interval
    twin.lower, twin.upper = z.lower, z.upper
    for fam, src in ((twin.up, z.up), (twin.down, z.down)):
        fam.segments.extend(src.segments)
        fam.breaks.extend(src.breaks)
    twin.looked_to = twin.horizon(sim.state)              # certified as far as its edges' next events
    err = fires(sim, "zones")
    assert "overlaps" in err.detail


def test_zones_certified_to_their_watchers_next_event():
    """A zone whose certificate looked no further than an edge's event that has since moved later:
    a detachment between the two would be missed."""
    sim = tfe.Simulation(PAPER, r0=1, fast=False)
    sim.run_events(3)
    z = sim.state.zones[0]
    assert z.looked_to == z.horizon(sim.state) is not None
    z.looked_to = z.looked_to - 1
    err = fires(sim, "zones")
    assert "re-certified" in err.detail and err.x == z.lower.x(sim.time)


def test_characteristics_consistent_along_each_family():
    """The uphill invariant made to jump across a break (h would step where no law steps it)."""
    sim = paper_run(3)
    up = sim.state.zones[0].up
    slope, b, deficit = up.segments[0]
    up.segments[0] = (slope, b + 1, deficit)
    err = fires(sim, "characteristics")
    assert err.x == up.x_of(up.breaks[0], sim.time) and "jumps by -1" in err.detail


def test_characteristics_offsets_match_their_slopes():
    sim = paper_run(3)
    down = sim.state.zones[0].down
    slope, b, excess = down.segments[-1]
    down.segments[-1] = (slope, b, excess + F(1, 100))
    err = fires(sim, "characteristics")
    assert "carries the offset" in err.detail


def test_edge_laws_speed():
    """A regime-B front moving at another speed than its law gives (from where it is now)."""
    sim = paper_run(3)
    front = sim.state.zones[0].lower
    assert front.regime is Regime.B
    front.anchor(front.x(sim.time), sim.time, front.speed * 2)
    err = fires(sim, "edge laws")
    assert err.x == sim.front and "its law gives" in err.detail


def test_edge_laws_r_at_the_wall():
    """The inflow now differs from the r the wall holds."""
    sim = paper_run(3)
    sim.state.inflow = PiecewiseLinear([(0, 1), (1, 1, 2)])
    err = fires(sim, "edge laws")
    assert err.x == 0 and "at the wall, r0 = 2" in err.detail


def test_event_times_never_go_back():
    sim = paper_run(3)
    sim.time = sim.time - 1
    err = fires(sim, "event times")
    assert "time went back" in err.detail


def test_event_times_no_live_event_in_the_past():
    sim = paper_run(3)
    live = sim.scheduled()
    sim.scheduled = lambda: [(sim.time - 1, kind, owner) for _, kind, owner in live]
    err = fires(sim, "event times")
    assert err.time == sim.time - 1


def test_event_times_in_the_history():
    sim = paper_run(5, history=True)
    first, second = sim.history[0], sim.history[1]
    sim.history[0], sim.history[1] = second, first
    err = fires(sim, "event times")
    assert err.time == first.time


def test_every_invariant_has_a_test_here():
    """Each name in INVARIANTS is fired by one of the tests above."""
    import inspect
    import sys
    source = inspect.getsource(sys.modules[__name__])
    for name in INVARIANTS:
        assert f'"{name}"' in source.split("def test_every_invariant_has_a_test_here")[0], name


def test_check_true_runs_the_same_checks():
    """Simulation(check=True) asserts these invariants after every event: a broken state fails the
    next step."""
    sim = tfe.Simulation(PAPER, r0=1, check=True)
    sim.run_events(3)
    front = sim.front
    _tent(sim, front - 4, front - 2, F(1, 10))
    with pytest.raises(tfe.InvariantError, match="static ground"):
        sim.step()
