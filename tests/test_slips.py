"""Each slip of the paper (docs/model.md §4) is pinned: the engine and the oracle do not copy it."""

from fractions import Fraction


import thickflow_events as tfe
from thickflow_events.analytic import PouringSolution

V, V_U, THETA, R0 = Fraction(3, 10), Fraction(1), Fraction(1, 2), Fraction(1)


def make(v=V, v_u=V_U):
    return tfe.Simulation(tfe.ThickFlow(v, v_u, THETA), r0=R0), PouringSolution(v, v_u, THETA, R0)


def test_front_speed_after_the_switch_is_v_vu_over_v_plus_2vu():
    """On t_1 < t < t_3 the front moves at -v v_u/(v + 2 v_u), not at the paper's -v_u/(v + 2 v_u)."""
    v, v_u = Fraction(3, 10), Fraction(2)
    sim, sol = make(v, v_u)
    ev = sim.run_events(1)[0]
    assert ev.front_speed == -v * v_u / (v + 2 * v_u)
    assert ev.front_speed != -v_u / (v + 2 * v_u)
    assert sol.v_d() == v * v_u / (v + 2 * v_u)
    t = (sol.event_time(1) + sol.event_time(3)) / 2
    sim.run_until(t)
    assert sim.front == sol.event_x(1) - sol.v_d() * (t - sol.event_time(1))


def test_uphill_breaks_follow_vu_and_downhill_breaks_follow_minus_v():
    """Uphill breaks lie on x = v_u (t - t_2m), downhill ones on x = -v (t - t_2m) (the caption swaps them)."""
    sim, sol = make()
    for m in range(1, 6):
        t_up = (sol.event_time(2 * m - 1) + sol.event_time(2 * m)) / 2       # an uphill break in flight
        sim.run_until(t_up)
        assert sim.breaks() == {"uphill": [V_U * (t_up - sol.event_time(2 * m))], "downhill": []}
        assert sim.breaks()["uphill"] != [V * (t_up - sol.event_time(2 * m))]
        t_down = (sol.event_time(2 * m) + sol.event_time(2 * m + 1)) / 2    # a downhill break in flight
        sim.run_until(t_down)
        assert sim.breaks() == {"uphill": [], "downhill": [-V * (t_down - sol.event_time(2 * m))]}


def test_long_time_front_is_at_minus_sqrt():
    """At long times the front is at -sqrt(2 v r0 t / theta_f): negative, and the sign is not the paper's."""
    sim, sol = make()
    sim.run_events(2 * 2000)
    t = sim.time
    predicted = sol.front_asymptotic(t)
    assert predicted < 0 and sim.front < 0
    assert abs(float(sim.front) / predicted - 1) < 1e-3
    assert abs(float(sim.front) + predicted) > abs(predicted)      # the paper's +sqrt is far off
