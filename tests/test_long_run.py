"""Long exact runs stay exact."""

from fractions import Fraction

import thickflow_events as tfe
from thickflow_events.analytic import PouringSolution


def test_ten_thousand_periods_exact():
    """After 10^4 periods (2 * 10^4 events) the exact run still equals the closed forms to the last digit."""
    v, v_u, theta_f, r0 = Fraction(3, 10), Fraction(1), Fraction(1, 2), Fraction(1)
    sim = tfe.Simulation(tfe.ThickFlow(v, v_u, theta_f), r0=r0)
    sol = PouringSolution(v, v_u, theta_f, r0)
    n = 2 * 10**4
    last = sim.run_events(n)[-1]
    assert last.index == n and last.time == sol.event_time(n) and last.x == 0
    t = sim.time
    assert sim.h(Fraction(0)) == sol.wall_height(10**4)
    front = sim.front
    assert front == sol.front(t)
    assert front == sol.stall_position(10**4) + sol.front_speed(t) * (t - sol.event_time(n - 1))
    for x in (front, front / 2, front / 7, Fraction(0)):
        assert sim.h(x) == sol.h(x, t)
        assert sim.r(x) == sol.r(x, t)
    assert sim.mass() == sol.mass(t)
    # one more half period, to an arbitrary time inside the next segment
    t_mid = (sol.event_time(n) + sol.event_time(n + 1)) / 2
    sim.run_until(t_mid)
    assert sim.front == sol.front(t_mid)
    assert sim.h(sim.front / 3) == sol.h(sim.front / 3, t_mid)
